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
//! unit²/(rad/s) (m²·s/rad for η_w, N²·s/rad for τ).
//!
//! The FFT is the textbook one, written here ([`RealFft`]): segments are a power of two long, a
//! real segment of `L` samples is one complex radix-2 FFT of `L/2` points and a split. A general
//! FFT crate (rustfft, any length, SIMD kernels per length) made the page 181 KB larger (69 KB gzip) for six
//! spectra redrawn four times a second. The twiddles and all buffers are made once, so
//! [`Welch::psd`] does not allocate.

use std::f64::consts::TAU;

use nalgebra::Complex;

/// The shortest segment accepted (a Hann window of fewer samples resolves nothing).
pub const MIN_SEGMENT: usize = 8;
/// The longest segment accepted (bounds the buffers: 1 MiB of samples).
pub const MAX_SEGMENT: usize = 1 << 17;

/// The discrete Fourier transform `X_k = Σ_n x_n e^{−j2πkn/L}`, k = 0 … L/2, of a real sequence
/// of a fixed power-of-two length `L ≥ 4`.
///
/// With `z_n = x_{2n} + j x_{2n+1}` (n < M = L/2) and `Z` its M-point DFT, the DFTs of the even
/// and odd samples are `E_k = (Z_k + Z*_{M−k})/2` and `O_k = (Z_k − Z*_{M−k})/(2j)`, and
/// `X_k = E_k + e^{−j2πk/L} O_k`. The M-point DFT is the iterative radix-2 Cooley–Tukey one
/// (bit-reversed order, then log₂M passes of butterflies).
#[derive(Debug, Clone)]
pub struct RealFft {
    /// `e^{−j2πk/L}`, k < M: the split's factors, and (every other one) the M-point FFT's.
    twiddles: Vec<Complex<f64>>,
    /// The M-point work buffer.
    z: Vec<Complex<f64>>,
}

impl RealFft {
    /// A transform of `len` real samples; `None` unless `len` is a power of two ≥ 4.
    pub fn new(len: usize) -> Option<Self> {
        if !(len >= 4 && len.is_power_of_two()) {
            return None;
        }
        let m = len / 2;
        // Each factor from its own angle (libm: the same bits on every target), not by repeated
        // multiplication, whose rounding errors would grow along k.
        let twiddles = (0..m)
            .map(|k| {
                let a = -TAU * k as f64 / len as f64;
                Complex::new(libm::cos(a), libm::sin(a))
            })
            .collect();
        Some(Self { twiddles, z: vec![Complex::new(0.0, 0.0); m] })
    }

    /// The number of real samples `L`.
    pub fn len(&self) -> usize {
        2 * self.z.len()
    }

    /// Never: a transform has at least 4 samples (for clippy's `len_without_is_empty`).
    pub fn is_empty(&self) -> bool {
        self.z.is_empty()
    }

    /// `X_0 … X_{L/2}` of `x` into `out`. Both lengths are checked: `false` (and nothing written)
    /// unless `x` has `L` samples and `out` `L/2 + 1` entries.
    pub fn forward(&mut self, x: &[f64], out: &mut [Complex<f64>]) -> bool {
        let m = self.z.len();
        if x.len() != 2 * m || out.len() != m + 1 {
            return false;
        }
        // z in bit-reversed order: index i goes to reverse(i) over log₂M bits.
        let bits = m.trailing_zeros();
        for (i, pair) in x.chunks_exact(2).enumerate() {
            let r = if bits == 0 { 0 } else { i.reverse_bits() >> (usize::BITS - bits) };
            self.z[r] = Complex::new(pair[0], pair[1]);
        }
        // Butterflies over blocks of 2, 4, …, M; the factor e^{−j2πk/len} is twiddles[k·L/len].
        let mut len = 2;
        while len <= m {
            let stride = 2 * m / len;
            for block in self.z.chunks_exact_mut(len) {
                let (lo, hi) = block.split_at_mut(len / 2);
                for (k, (a, b)) in lo.iter_mut().zip(hi.iter_mut()).enumerate() {
                    let v = *b * self.twiddles[k * stride];
                    *b = *a - v;
                    *a += v;
                }
            }
            len *= 2;
        }
        // The split into the L-point spectrum of the real sequence.
        let z0 = self.z[0];
        out[0] = Complex::new(z0.re + z0.im, 0.0);
        out[m] = Complex::new(z0.re - z0.im, 0.0);
        for (k, x_k) in out.iter_mut().enumerate().take(m).skip(1) {
            let zk = self.z[k];
            let zc = self.z[m - k].conj();
            let even = (zk + zc) * 0.5;
            // (zk − zc)/(2j) = −j (zk − zc)/2
            let d = (zk - zc) * 0.5;
            let odd = Complex::new(d.im, -d.re);
            *x_k = even + self.twiddles[k] * odd;
        }
        true
    }
}

/// A Welch estimator for segments of a fixed length and sample time.
pub struct Welch {
    fft: RealFft,
    window: Vec<f64>,
    window_power: f64,
    input: Vec<f64>,
    spectrum: Vec<Complex<f64>>,
    dt_s: f64,
}

impl std::fmt::Debug for Welch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Welch").field("segment", &self.window.len()).field("dt_s", &self.dt_s).finish()
    }
}

impl Welch {
    /// An estimator for segments of `segment_len` samples taken every `dt_s` seconds; `None`
    /// unless the length is a power of two in [`MIN_SEGMENT`]`..=`[`MAX_SEGMENT`] and dt a
    /// positive number ([`segment_for`] picks the length for a duration).
    pub fn new(segment_len: usize, dt_s: f64) -> Option<Self> {
        if !((MIN_SEGMENT..=MAX_SEGMENT).contains(&segment_len) && dt_s.is_finite() && dt_s > 0.0) {
            return None;
        }
        let fft = RealFft::new(segment_len)?;
        let window: Vec<f64> =
            (0..segment_len).map(|n| 0.5 * (1.0 - libm::cos(TAU * n as f64 / segment_len as f64))).collect();
        let window_power = window.iter().map(|w| w * w).sum();
        Some(Self {
            input: vec![0.0; segment_len],
            spectrum: vec![Complex::new(0.0, 0.0); segment_len / 2 + 1],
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
            if !self.fft.forward(&self.input, &mut self.spectrum) {
                // Only a length mismatch fails, and the buffers were made for this transform.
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

/// The segment length for segments of about `seconds` at `dt_s`: the power of two nearest to
/// `seconds / dt_s` on a log scale, within `min_len ..= max_len` (both powers of two, clamped to
/// [`MIN_SEGMENT`]`..=`[`MAX_SEGMENT`]). 102.4 s at the default dt = 0.05 s is exactly 2048.
pub fn segment_for(seconds: f64, dt_s: f64, min_len: usize, max_len: usize) -> usize {
    let lo = min_len.clamp(MIN_SEGMENT, MAX_SEGMENT).next_power_of_two().trailing_zeros();
    let hi = max_len.clamp(MIN_SEGMENT, MAX_SEGMENT).next_power_of_two().trailing_zeros().max(lo);
    let samples = seconds / dt_s;
    let exp = if samples.is_finite() && samples > 1.0 { libm::log2(samples).round() } else { 0.0 };
    // exp is a whole number in [0, 2^63) or clamped below: the cast is exact where it matters.
    1 << (exp.clamp(f64::from(lo), f64::from(hi)) as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The DFT by its definition (O(L²)), each factor from its own angle.
    fn dft(x: &[f64]) -> Vec<Complex<f64>> {
        let l = x.len();
        (0..=l / 2)
            .map(|k| {
                x.iter().enumerate().fold(Complex::new(0.0, 0.0), |acc, (n, &v)| {
                    let a = -TAU * ((k * n) % l) as f64 / l as f64;
                    acc + Complex::new(libm::cos(a), libm::sin(a)) * v
                })
            })
            .collect()
    }

    #[test]
    fn the_fft_is_the_dft_for_every_power_of_two_length() {
        for bits in 2..=11 {
            let l = 1usize << bits;
            let x: Vec<f64> =
                (0..l).map(|n| libm::sin(0.37 * (n * n) as f64) + 0.5 - (n % 7) as f64 * 0.1).collect();
            let want = dft(&x);
            let mut fft = RealFft::new(l).expect("power of two");
            assert_eq!(fft.len(), l);
            let mut got = vec![Complex::new(f64::NAN, f64::NAN); l / 2 + 1];
            assert!(fft.forward(&x, &mut got));
            let scale = want.iter().map(|z| z.norm()).fold(0.0, f64::max);
            for (k, (g, w)) in got.iter().zip(&want).enumerate() {
                assert!((g - w).norm() <= 1e-13 * scale * bits as f64, "L = {l}, k = {k}: {g} vs {w}");
            }
            // A second transform reuses the buffers and gives the same bits.
            let mut again = vec![Complex::new(0.0, 0.0); l / 2 + 1];
            assert!(fft.forward(&x, &mut again));
            assert_eq!(got, again);
        }
    }

    #[test]
    fn the_fft_refuses_lengths_it_was_not_made_for() {
        for bad in [0, 1, 2, 3, 6, 12, 2047] {
            assert!(RealFft::new(bad).is_none(), "{bad}");
        }
        let mut fft = RealFft::new(16).expect("16");
        let mut out = vec![Complex::new(0.0, 0.0); 9];
        assert!(!fft.forward(&[0.0; 15], &mut out));
        assert!(!fft.forward(&[0.0; 16], &mut out[..8]));
        assert!(Welch::new(100, 0.05).is_none(), "not a power of two");
    }

    #[test]
    fn segment_lengths_are_the_nearest_power_of_two() {
        assert_eq!(segment_for(102.4, 0.05, 64, 1 << 14), 2048);
        assert_eq!(segment_for(102.4, 0.1, 64, 1 << 14), 1024);
        // 102.4 / 0.03 = 3413 samples: 2^11.74, nearest 4096.
        assert_eq!(segment_for(102.4, 0.03, 64, 1 << 14), 4096);
        assert_eq!(segment_for(102.4, 1e-6, 64, 1 << 14), 1 << 14);
        assert_eq!(segment_for(102.4, 10.0, 64, 1 << 14), 64);
        assert_eq!(segment_for(f64::NAN, 0.05, 64, 1 << 14), 64);
    }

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
