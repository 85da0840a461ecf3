//! Measured spectra: the one-sided power spectral density of a logged signal by Welch's method, on
//! an ω axis in rad/s, so that the spectra of η_w and τ can be drawn against the closed-loop
//! response `G(jω)` of [`super::frequency_response`] (spec §6: the dynamical corrector removes the
//! ω0 component of τ).
//!
//! Each segment of `L` samples (50 % overlap) has its mean removed and is weighted by a periodic
//! Hann window `w_n = ½(1 − cos 2πn/L)`; with `X_k = Σ w_n x_n e^{−j2πkn/L}`,
//!
//! ```text
//! S(ω_k) = c_k · dt |X_k|² / (2π Σ w_n²),   ω_k = 2πk/(L dt),   c_k = 2 except c_0 = c_{L/2} = 1
//! ```
//!
//! averaged over the segments. The scaling makes `Σ_k S(ω_k) Δω` equal the windowed mean square
//! of a segment exactly (Parseval), so a sinusoid of amplitude a integrates to a²/2 and the units are
//! unit²/(rad/s) (m²·s/rad for η_w, N²·s/rad for τ). The FFT is `realfft` (over `rustfft`); the plan
//! and all buffers are made once, so [`Welch::psd`] does not allocate.

use std::f64::consts::TAU;
use std::sync::Arc;

use nalgebra::Complex;
use realfft::{RealFftPlanner, RealToComplex};

/// The shortest segment accepted (a Hann window of fewer samples resolves nothing).
pub const MIN_SEGMENT: usize = 8;
/// The longest segment accepted (bounds the buffers: 1 MiB of samples).
pub const MAX_SEGMENT: usize = 1 << 17;

/// A Welch estimator for segments of a fixed length and sample time.
pub struct Welch {
    fft: Arc<dyn RealToComplex<f64>>,
    window: Vec<f64>,
    window_power: f64,
    input: Vec<f64>,
    spectrum: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
    dt_s: f64,
}

impl std::fmt::Debug for Welch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Welch").field("segment", &self.window.len()).field("dt_s", &self.dt_s).finish()
    }
}

impl Welch {
    /// An estimator for segments of `segment_len` samples taken every `dt_s` seconds; `None` if
    /// the length is outside [`MIN_SEGMENT`]`..=`[`MAX_SEGMENT`] or dt is not a positive number.
    pub fn new(segment_len: usize, dt_s: f64) -> Option<Self> {
        if !((MIN_SEGMENT..=MAX_SEGMENT).contains(&segment_len) && dt_s.is_finite() && dt_s > 0.0) {
            return None;
        }
        let fft = RealFftPlanner::<f64>::new().plan_fft_forward(segment_len);
        let window: Vec<f64> =
            (0..segment_len).map(|n| 0.5 * (1.0 - libm::cos(TAU * n as f64 / segment_len as f64))).collect();
        let window_power = window.iter().map(|w| w * w).sum();
        Some(Self {
            input: fft.make_input_vec(),
            spectrum: fft.make_output_vec(),
            scratch: fft.make_scratch_vec(),
            fft,
            window,
            window_power,
            dt_s,
        })
    }

    /// Samples per segment.
    pub fn segment_len(&self) -> usize {
        self.window.len()
    }

    /// The sample time \[s\].
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// Number of frequency bins, `L/2 + 1` (ω from 0 to the Nyquist frequency π/dt).
    pub fn bins(&self) -> usize {
        self.window.len() / 2 + 1
    }

    /// The bin spacing Δω = 2π/(L dt) \[rad/s\].
    pub fn omega_step_rad_s(&self) -> f64 {
        TAU / (self.window.len() as f64 * self.dt_s)
    }

    /// ω of bin k \[rad/s\].
    pub fn omega_rad_s(&self, k: usize) -> f64 {
        k as f64 * self.omega_step_rad_s()
    }

    /// The PSD of `x` into `out` (its first [`Welch::bins`] entries) \[unit²·s/rad\], averaged over
    /// every whole segment with 50 % overlap, the last segment ending at the last sample. Returns
    /// the number of segments averaged: 0 (and `out` zeroed) if `x` is shorter than one segment.
    pub fn psd(&mut self, x: &[f64], out: &mut [f64]) -> usize {
        let l = self.window.len();
        let bins = self.bins().min(out.len());
        out.iter_mut().for_each(|v| *v = 0.0);
        if x.len() < l {
            return 0;
        }
        let hop = (l / 2).max(1);
        let segments = (x.len() - l) / hop + 1;
        // The newest data matter most (a running simulation): align the last segment with the end.
        let first = x.len() - l - (segments - 1) * hop;
        let scale = self.dt_s / (TAU * self.window_power * segments as f64);
        for s in 0..segments {
            let seg = &x[first + s * hop..first + s * hop + l];
            let mean = seg.iter().sum::<f64>() / l as f64;
            for ((dst, &v), &w) in self.input.iter_mut().zip(seg).zip(&self.window) {
                *dst = (v - mean) * w;
            }
            if self.fft.process_with_scratch(&mut self.input, &mut self.spectrum, &mut self.scratch).is_err()
            {
                // Only a length mismatch fails, and the buffers come from the plan itself.
                out.iter_mut().for_each(|v| *v = 0.0);
                return 0;
            }
            for (k, (dst, z)) in out.iter_mut().zip(&self.spectrum).take(bins).enumerate() {
                let one_sided = if k == 0 || 2 * k == l { 1.0 } else { 2.0 };
                *dst += one_sided * z.norm_sqr() * scale;
            }
        }
        segments
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn integral(w: &Welch, s: &[f64]) -> f64 {
        s.iter().take(w.bins()).sum::<f64>() * w.omega_step_rad_s()
    }

    #[test]
    fn parseval_one_segment_integrates_to_the_windowed_mean_square() {
        let l = 256;
        let mut w = Welch::new(l, 0.05).expect("welch");
        // A deterministic, broadband signal with a mean.
        let x: Vec<f64> = (0..l).map(|n| 3.0 + libm::sin(0.37 * (n * n) as f64) + 0.01 * n as f64).collect();
        let mut s = vec![0.0; w.bins()];
        assert_eq!(w.psd(&x, &mut s), 1);
        let mean = x.iter().sum::<f64>() / l as f64;
        let windowed: f64 =
            x.iter().zip(&w.window).map(|(v, h)| ((v - mean) * h).powi(2)).sum::<f64>() / w.window_power;
        let got = integral(&w, &s);
        assert!((got - windowed).abs() < 1e-12 * windowed, "{got} vs {windowed}");
    }

    #[test]
    fn a_sinusoid_of_amplitude_a_integrates_to_a_squared_over_two_at_its_frequency() {
        let dt = 0.05;
        let mut w = Welch::new(2048, dt).expect("welch");
        for (a, omega) in [(2.0, 0.455), (0.1, 0.3), (5e6, 1.1)] {
            let x: Vec<f64> = (0..8192).map(|n| 7.0 + a * libm::sin(omega * n as f64 * dt + 0.3)).collect();
            let mut s = vec![0.0; w.bins()];
            assert_eq!(w.psd(&x, &mut s), 7, "8192 samples, 2048 a segment, half overlap");
            let p = integral(&w, &s);
            assert!((p / (a * a / 2.0) - 1.0).abs() < 2e-3, "a = {a}, ω = {omega}: ∫S dω = {p}");
            let peak = (0..w.bins()).max_by(|&i, &j| s[i].total_cmp(&s[j])).expect("peak");
            assert!((w.omega_rad_s(peak) - omega).abs() <= w.omega_step_rad_s(), "peak at bin {peak}");
        }
    }

    #[test]
    fn short_input_and_bad_arguments_give_nothing_not_a_panic() {
        assert!(Welch::new(4, 0.05).is_none());
        assert!(Welch::new(64, 0.0).is_none());
        assert!(Welch::new(64, f64::NAN).is_none());
        let mut w = Welch::new(64, 0.05).expect("welch");
        let mut s = vec![1.0; w.bins()];
        assert_eq!(w.psd(&[1.0; 10], &mut s), 0);
        assert!(s.iter().all(|v| *v == 0.0));
        // A short output buffer is filled as far as it goes.
        let mut short = vec![0.0; 3];
        assert_eq!(w.psd(&[0.5; 200], &mut short), 5);
    }
}
