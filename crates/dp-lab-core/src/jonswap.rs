//! An irregular sea: the JONSWAP spectrum around a peak frequency and its realisation as a sum of
//! sinusoids (the paper and spec §10 use one sinusoid, [`super::waves`]).
//!
//! ```text
//! S(ω) ∝ ω⁻⁵ exp(−1.25 (ω_p/ω)⁴) · γ^exp(−(ω − ω_p)² / (2 σ² ω_p²)),  σ = 0.07 (ω ≤ ω_p), 0.09 above
//! s(t) = Σ_k a_k cos(ω_k t + φ_k),   a_k ∝ √(2 S(ω_k) Δω),   std s = √(Σ a_k²/2) = 0.5
//! η_w,i(t) = A_i s(t)   (so 4σ = 2A: A keeps its meaning as a significant wave's amplitude)
//! ```
//!
//! The band `[b_lo ω_p, b_hi ω_p]` is split into equal bins; bin k gets one frequency drawn
//! uniformly inside it and one phase uniform in `[0, 2π)`, from the run's seed (SplitMix64, so the
//! sea is the same on every target). A random frequency per bin keeps the sum from repeating with
//! the period 2π/Δω of an equally spaced comb. The constant of S does not matter: the amplitudes
//! are scaled to the standard deviation 0.5. γ = 1 is the Pierson–Moskowitz spectrum.

use std::f64::consts::TAU;

use super::rng::SplitMix64;

/// Peak width σ below the peak.
pub const SIGMA_BELOW: f64 = 0.07;
/// Peak width σ above the peak.
pub const SIGMA_ABOVE: f64 = 0.09;
/// Standard deviation of the unit signal s(t): a wave of amplitude A has 4σ = 2A.
pub const UNIT_STD: f64 = 0.5;
/// Mixed into the seed so that the sea's draws are independent of the noise's (same seed).
const SEED_SALT: u64 = 0x4A4F_4E53_5741_5021;

/// What the realisation of a JONSWAP sea depends on, besides its peak.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JonswapParams {
    /// Peak enhancement γ (1 = Pierson–Moskowitz).
    pub gamma: f64,
    /// Number of sinusoids.
    pub components: usize,
    /// The band as multiples of ω_p, `[lo, hi]`.
    pub band: [f64; 2],
    /// Seed of the frequencies and phases.
    pub seed: u64,
}

/// The JONSWAP spectral shape S(ω) at ω for a peak ω_p, without its constant factor.
pub fn spectral_shape(omega_rad_s: f64, omega_p_rad_s: f64, gamma: f64) -> f64 {
    if omega_rad_s <= 0.0 {
        return 0.0;
    }
    let sigma = if omega_rad_s <= omega_p_rad_s { SIGMA_BELOW } else { SIGMA_ABOVE };
    let d = omega_rad_s - omega_p_rad_s;
    let r = libm::exp(-d * d / (2.0 * sigma * sigma * omega_p_rad_s * omega_p_rad_s));
    let q = omega_p_rad_s / omega_rad_s;
    libm::pow(omega_rad_s, -5.0) * libm::exp(-1.25 * q * q * q * q) * libm::pow(gamma, r)
}

/// One sinusoid of the sea: `a cos(ω t + φ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Component {
    /// ω_k \[rad/s\].
    pub omega_rad_s: f64,
    /// a_k (of the unit signal; multiply by A_i).
    pub amplitude: f64,
    /// φ_k \[rad\].
    pub phase_rad: f64,
}

/// The unit signal s(t) of a JONSWAP sea with a given peak.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IrregularSea {
    omega_p_rad_s: f64,
    components: Vec<Component>,
}

impl IrregularSea {
    /// The realisation for peak `omega_p_rad_s` (see the module documentation).
    pub fn new(omega_p_rad_s: f64, params: &JonswapParams) -> Self {
        let mut sea = Self::default();
        sea.rebuild(omega_p_rad_s, params);
        sea
    }

    /// Rebuilds the components for a new peak or new parameters, from the same seed; reuses the
    /// buffer, so a change of ω_p while running allocates nothing once the count is reached.
    pub fn rebuild(&mut self, omega_p_rad_s: f64, params: &JonswapParams) {
        let n = params.components.max(1);
        let lo = params.band[0] * omega_p_rad_s;
        let width = (params.band[1] - params.band[0]) * omega_p_rad_s / n as f64;
        let mut rng = SplitMix64::new(params.seed ^ SEED_SALT);
        self.omega_p_rad_s = omega_p_rad_s;
        self.components.clear();
        let mut power = 0.0;
        for k in 0..n {
            let omega = lo + (k as f64 + rng.next_unit()) * width;
            let phase = TAU * rng.next_unit();
            let a = f64::sqrt(2.0 * spectral_shape(omega, omega_p_rad_s, params.gamma) * width);
            power += 0.5 * a * a;
            self.components.push(Component { omega_rad_s: omega, amplitude: a, phase_rad: phase });
        }
        // Validation keeps the peak inside the band, so `power` is positive.
        let scale = if power > 0.0 { UNIT_STD / f64::sqrt(power) } else { 0.0 };
        for c in &mut self.components {
            c.amplitude *= scale;
        }
    }

    /// s(t) = Σ a_k cos(ω_k t + φ_k).
    pub fn unit_at(&self, t_s: f64) -> f64 {
        self.components.iter().map(|c| c.amplitude * libm::cos(c.omega_rad_s * t_s + c.phase_rad)).sum()
    }

    /// The peak ω_p it was built for \[rad/s\].
    pub fn omega_p_rad_s(&self) -> f64 {
        self.omega_p_rad_s
    }

    /// The components, in increasing frequency.
    pub fn components(&self) -> &[Component] {
        &self.components
    }

    /// The standard deviation of s(t) over infinite time, `√(Σ a_k²/2)` (distinct frequencies).
    pub fn unit_std(&self) -> f64 {
        f64::sqrt(self.components.iter().map(|c| 0.5 * c.amplitude * c.amplitude).sum())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(seed: u64) -> JonswapParams {
        JonswapParams { gamma: 3.3, components: 100, band: [0.3, 3.0], seed }
    }

    #[test]
    fn the_spectrum_peaks_at_omega_p() {
        for &(wp, gamma) in &[(0.455, 3.3), (0.3, 1.0), (0.8, 10.0)] {
            let n = 200_000;
            let (best, _) = (1..n)
                .map(|k| {
                    let w = wp * (0.5 + 1.5 * k as f64 / n as f64);
                    (w, spectral_shape(w, wp, gamma))
                })
                .fold((0.0, f64::MIN), |b, x| if x.1 > b.1 { x } else { b });
            assert!((best - wp).abs() < 2e-5 * wp, "peak {best} for ω_p {wp}, γ {gamma}");
        }
    }

    #[test]
    fn gamma_raises_the_peak_by_gamma_over_pierson_moskowitz() {
        let wp = 0.455;
        let ratio = spectral_shape(wp, wp, 3.3) / spectral_shape(wp, wp, 1.0);
        assert!((ratio - 3.3).abs() < 1e-12);
        // Far from the peak the enhancement vanishes.
        let far = spectral_shape(3.0 * wp, wp, 3.3) / spectral_shape(3.0 * wp, wp, 1.0);
        assert!((far - 1.0).abs() < 1e-12);
    }

    #[test]
    fn the_unit_signal_has_standard_deviation_one_half() {
        for seed in [0, 1, 7, u64::MAX] {
            for n in [1, 2, 100, 1000] {
                let sea = IrregularSea::new(0.455, &JonswapParams { components: n, ..params(seed) });
                assert!((sea.unit_std() - UNIT_STD).abs() < 1e-9, "seed {seed}, n {n}");
                assert_eq!(sea.components().len(), n);
            }
        }
    }

    #[test]
    fn a_long_record_has_the_designed_variance() {
        // Empirical check of the closed form: 2·10⁵ s (≈ 15 000 peak periods) sampled at 0.5 s.
        let sea = IrregularSea::new(0.455, &params(3));
        let n = 400_000;
        let (mut sum, mut sq) = (0.0, 0.0);
        for k in 0..n {
            let s = sea.unit_at(k as f64 * 0.5);
            sum += s;
            sq += s * s;
        }
        let mean = sum / n as f64;
        let std = (sq / n as f64 - mean * mean).sqrt();
        assert!((std - UNIT_STD).abs() < 0.01, "{std}");
        assert!(mean.abs() < 0.01, "{mean}");
    }

    #[test]
    fn one_frequency_per_bin_one_seed_one_sea() {
        let p = params(11);
        let sea = IrregularSea::new(0.455, &p);
        let width = (p.band[1] - p.band[0]) * 0.455 / p.components as f64;
        for (k, c) in sea.components().iter().enumerate() {
            let lo = p.band[0] * 0.455 + k as f64 * width;
            assert!(lo <= c.omega_rad_s && c.omega_rad_s < lo + width + 1e-12, "bin {k}");
            assert!((0.0..TAU).contains(&c.phase_rad));
        }
        assert_eq!(sea, IrregularSea::new(0.455, &p));
        assert_ne!(sea, IrregularSea::new(0.455, &params(12)));
        // A new peak keeps the draws: every frequency scales with ω_p.
        let moved = IrregularSea::new(0.3, &p);
        for (a, b) in sea.components().iter().zip(moved.components()) {
            assert!((a.omega_rad_s / 0.455 - b.omega_rad_s / 0.3).abs() < 1e-12);
            assert_eq!(a.phase_rad, b.phase_rad);
        }
    }

    #[test]
    fn rebuilding_reuses_the_buffer() {
        let mut sea = IrregularSea::new(0.455, &params(1));
        let before = sea.components().as_ptr();
        sea.rebuild(0.3, &params(1));
        assert_eq!(before, sea.components().as_ptr());
        assert_eq!(sea, IrregularSea::new(0.3, &params(1)));
    }
}
