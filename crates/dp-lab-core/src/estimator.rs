//! The online wave-frequency estimator (37)–(51), spec §9 and §14 step 4.
//!
//! Any sinusoid `Y` of frequency ω satisfies `Y(t) + Y(t − 2h) = 2 cos(ωh) Y(t − h)` (42): a
//! first-order regression in `c1 = cos(ωh)`. A gradient law estimates `ĉ`, projected onto
//! `[cos ω̄h, cos ω̲h]` (50)–(51) so that `ω̂ = arccos(ĉ)/h` (49) is a bijection.
//!
//! Discrete time: forward Euler at the simulation step, delays as a ring buffer of `2N + 1` samples
//! taken on the grid (N = h/dt), so (42) holds exactly for sampled sinusoids. The buffer and filters
//! are allocated once; [`FrequencyEstimator::update`] does not allocate.

use nalgebra::Vector3;

/// Settings of the estimator in SI units, already validated (see `scenario`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorSettings {
    /// Delay h as a number of steps N (h = N·dt).
    pub delay_steps: usize,
    /// Step dt \[s\].
    pub dt_s: f64,
    /// Gradient gain K [1/s for the normalised law, 1/(m²·s) for the raw one].
    pub gain: f64,
    /// Lower bound ω̲ of the projection \[rad/s\].
    pub w_lo_rad_s: f64,
    /// Upper bound ω̄ of the projection \[rad/s\].
    pub w_hi_rad_s: f64,
    /// Initial estimate ω̂(0) \[rad/s\].
    pub w_init_rad_s: f64,
    /// Power-normalised gradient (`true`) or the paper's raw gradient (44) (`false`).
    pub normalized: bool,
    /// Time constant Tp of the power estimate P_j \[s\].
    pub tp_s: f64,
    /// Regularisation ε of the normalisation.
    pub eps: f64,
    /// Band-pass pre-filter `2ζω_c s/(s² + 2ζω_c s + ω_c²)`, ω_c = √(ω̲ω̄), on ỹ before the regression.
    pub prefilter: bool,
    /// Damping ζ of the pre-filter.
    pub prefilter_zeta: f64,
    /// Which channels of ỹ (x, y, ψ) enter the regression.
    pub channels: [bool; 3],
    /// Corner ω_w of the washout `s/(s + ω_w)` on ỹ before the delay lines \[rad/s\]; 0 = off,
    /// the paper's raw ỹ (see [`Washout`]).
    pub washout_rad_s: f64,
}

impl EstimatorSettings {
    /// Delay h \[s\].
    pub fn h_s(&self) -> f64 {
        self.delay_steps as f64 * self.dt_s
    }

    /// Projection set `[cos ω̄h, cos ω̲h]` of ĉ (50).
    pub fn c_bounds(&self) -> (f64, f64) {
        let h = self.h_s();
        (libm::cos(self.w_hi_rad_s * h), libm::cos(self.w_lo_rad_s * h))
    }

    /// What the estimator can make of a sinusoidal sea of frequency ω \[rad/s\]. The regression
    /// (37)–(48) sees the wave only through ỹ at t, t−h, t−2h, i.e. through cos(ωh): a sea above
    /// π/h has the same cos(ωh) as one at `arccos(cos ωh)/h` below it (aliasing), and (51) keeps ω̂
    /// inside [ω̲, ω̄] whatever the sea.
    pub fn sees(&self, omega_rad_s: f64) -> Sight {
        let h = self.h_s();
        let nyquist_rad_s = std::f64::consts::PI / h;
        if omega_rad_s > nyquist_rad_s {
            let apparent_rad_s = libm::acos(libm::cos(omega_rad_s * h)) / h;
            Sight::Aliased {
                nyquist_rad_s,
                apparent_rad_s,
                settles_rad_s: apparent_rad_s.clamp(self.w_lo_rad_s, self.w_hi_rad_s),
            }
        } else if omega_rad_s > self.w_hi_rad_s {
            Sight::AboveBound { bound_rad_s: self.w_hi_rad_s }
        } else if omega_rad_s < self.w_lo_rad_s {
            Sight::BelowBound { bound_rad_s: self.w_lo_rad_s }
        } else {
            Sight::Followed { nyquist_rad_s }
        }
    }
}

/// Where the estimate of a sinusoidal sea goes ([`EstimatorSettings::sees`]), for the app to say
/// so beside ω̂.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sight {
    /// ω is in [ω̲, ω̄] and below π/h: ω̂ converges to ω.
    Followed {
        /// π/h \[rad/s\].
        nyquist_rad_s: f64,
    },
    /// ω < ω̲: ω̂ stops at the bound.
    BelowBound {
        /// ω̲ \[rad/s\].
        bound_rad_s: f64,
    },
    /// ω̄ < ω ≤ π/h: ω̂ stops at the bound.
    AboveBound {
        /// ω̄ \[rad/s\].
        bound_rad_s: f64,
    },
    /// ω > π/h: the estimator sees `apparent_rad_s` and ω̂ settles there, inside [ω̲, ω̄].
    Aliased {
        /// π/h \[rad/s\].
        nyquist_rad_s: f64,
        /// `arccos(cos ωh)/h`, in [0, π/h] \[rad/s\].
        apparent_rad_s: f64,
        /// The apparent frequency projected onto [ω̲, ω̄] (51) \[rad/s\].
        settles_rad_s: f64,
    },
}

/// A Tustin-discretised second-order band-pass, in transposed direct form II.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BandPass {
    pub(crate) b0: f64,
    pub(crate) a1: f64,
    pub(crate) a2: f64,
    pub(crate) s1: [f64; 3],
    pub(crate) s2: [f64; 3],
}

impl BandPass {
    /// `2ζω_c s/(s² + 2ζω_c s + ω_c²)` with `s = (2/dt)(1 − z⁻¹)/(1 + z⁻¹)`.
    pub fn new(omega_c_rad_s: f64, zeta: f64, dt_s: f64) -> Self {
        let k = 2.0 / dt_s;
        let bw = 2.0 * zeta * omega_c_rad_s;
        let w2 = omega_c_rad_s * omega_c_rad_s;
        let a0 = k * k + bw * k + w2;
        Self {
            b0: bw * k / a0,
            a1: (2.0 * w2 - 2.0 * k * k) / a0,
            a2: (k * k - bw * k + w2) / a0,
            s1: [0.0; 3],
            s2: [0.0; 3],
        }
    }

    /// One sample of channel `j`; the numerator is `b0 (1 − z⁻²)`.
    pub fn filter(&mut self, j: usize, x: f64) -> f64 {
        let y = self.b0 * x + self.s1[j];
        self.s1[j] = -self.a1 * y + self.s2[j];
        self.s2[j] = -self.b0 * x - self.a2 * y;
        y
    }
}

/// A Tustin-discretised first-order washout (high-pass) `s/(s + ω_w)`, per channel.
///
/// Under a constant load ỹ keeps a constant part (the observer's error system settles off zero),
/// and a constant `Y = d` satisfies (42) only for `ĉ = 1` (ω = 0): the regression's answer for a
/// sinusoid plus an offset lies between cos(ωh) and 1, so ω̂ is pulled down. The washout removes the offset (its gain at DC is 0) and passes a sinusoid of any
/// frequency as a sinusoid of the same frequency, for which (42) is still exact: ω̂ stays unbiased.
/// A first order is enough for a constant; a ramp in ỹ would leave a constant `rate/ω_w`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Washout {
    /// (k − ω_w)/(k + ω_w), k = 2/dt: the pole.
    pub(crate) pole: f64,
    /// k/(k + ω_w): the gain of the difference x_k − x_{k−1}.
    pub(crate) gain: f64,
    pub(crate) x1: [f64; 3],
    pub(crate) y1: [f64; 3],
}

impl Washout {
    /// `s/(s + ω_w)` with `s = (2/dt)(1 − z⁻¹)/(1 + z⁻¹)`: `y_k = g (x_k − x_{k−1}) + p y_{k−1}`.
    pub fn new(omega_w_rad_s: f64, dt_s: f64) -> Self {
        let k = 2.0 / dt_s;
        Self {
            pole: (k - omega_w_rad_s) / (k + omega_w_rad_s),
            gain: k / (k + omega_w_rad_s),
            ..Self::default()
        }
    }

    /// One sample of channel `j`. The filter starts at rest (x₋₁ = y₋₁ = 0).
    pub fn filter(&mut self, j: usize, x: f64) -> f64 {
        let y = self.gain * (x - self.x1[j]) + self.pole * self.y1[j];
        self.x1[j] = x;
        self.y1[j] = y;
        y
    }
}

/// Whether a washout corner means "no washout" (the paper's raw ỹ): a scenario leaves the key
/// out then, so that the paper's presets read and write as they always did.
pub fn washout_is_off(corner_rad_s: &f64) -> bool {
    *corner_rad_s == 0.0
}

/// The constants of [`FrequencyEstimator::update`] (the projection bounds, dt/Tp, the gain over
/// the active channels), the same expressions once from the settings instead of every step.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Derived {
    c_bounds: (f64, f64),
    power_gain: f64,
    gradient_gain: f64,
}

impl Derived {
    fn of(s: &EstimatorSettings) -> Self {
        let active = s.channels.iter().filter(|&&c| c).count().max(1) as f64;
        Self {
            c_bounds: s.c_bounds(),
            power_gain: s.dt_s / s.tp_s,
            gradient_gain: if s.normalized { s.gain / active } else { s.gain },
        }
    }
}

/// The estimator state: delay line, ĉ, power estimates and the optional pre-filter.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyEstimator {
    settings: EstimatorSettings,
    /// Ring buffer of the last 2N + 1 regression inputs Y (per channel).
    pub(crate) buffer: Vec<[f64; 3]>,
    /// Number of samples pushed since the last reset.
    pub(crate) count: usize,
    /// `count % buffer.len()`, the slot of the next sample, kept without a division.
    pub(crate) head: usize,
    /// What the update reads of the settings, computed when they are set.
    derived: Derived,
    pub(crate) c_hat: f64,
    pub(crate) power: [f64; 3],
    pub(crate) filter: BandPass,
    pub(crate) washout: Washout,
}

impl FrequencyEstimator {
    /// A fresh estimator with `ĉ = cos(ω̂(0) h)`.
    pub fn new(settings: EstimatorSettings) -> Self {
        let mut e = Self {
            settings,
            buffer: vec![[0.0; 3]; 2 * settings.delay_steps + 1],
            count: 0,
            head: 0,
            derived: Derived::of(&settings),
            c_hat: 0.0,
            power: [0.0; 3],
            filter: Self::make_filter(&settings),
            washout: Washout::new(settings.washout_rad_s, settings.dt_s),
        };
        e.reset();
        e
    }

    fn make_filter(s: &EstimatorSettings) -> BandPass {
        BandPass::new(f64::sqrt(s.w_lo_rad_s * s.w_hi_rad_s), s.prefilter_zeta, s.dt_s)
    }

    /// Back to ω̂(0), with an empty delay line: no adaptation for the next 2h.
    pub fn reset(&mut self) {
        self.count = 0;
        self.head = 0;
        self.power = [0.0; 3];
        self.buffer.iter_mut().for_each(|b| *b = [0.0; 3]);
        self.filter = Self::make_filter(&self.settings);
        self.washout = Washout::new(self.settings.washout_rad_s, self.settings.dt_s);
        let (lo, hi) = self.settings.c_bounds();
        self.c_hat = libm::cos(self.settings.w_init_rad_s * self.settings.h_s()).clamp(lo, hi);
    }

    /// Takes new settings while running. The estimate ω̂ is kept (re-projected onto the new bounds);
    /// the delay line starts again when the delay, the step, the washout or the pre-filter changes, because its
    /// content no longer fits the regression (42).
    pub fn reconfigure(&mut self, settings: EstimatorSettings) {
        let old = self.settings;
        let omega_hat = self.omega_hat_rad_s();
        self.settings = settings;
        self.derived = Derived::of(&settings);
        let restart = old.delay_steps != settings.delay_steps
            || old.dt_s != settings.dt_s
            || old.prefilter != settings.prefilter
            || old.channels != settings.channels
            || old.washout_rad_s != settings.washout_rad_s
            || (settings.prefilter
                && (old.w_lo_rad_s != settings.w_lo_rad_s
                    || old.w_hi_rad_s != settings.w_hi_rad_s
                    || old.prefilter_zeta != settings.prefilter_zeta));
        if restart {
            let w_init = omega_hat;
            self.buffer = vec![[0.0; 3]; 2 * settings.delay_steps + 1];
            self.count = 0;
            self.head = 0;
            self.power = [0.0; 3];
            self.filter = Self::make_filter(&settings);
            self.washout = Washout::new(settings.washout_rad_s, settings.dt_s);
            let (lo, hi) = settings.c_bounds();
            self.c_hat = libm::cos(w_init * settings.h_s()).clamp(lo, hi);
        } else {
            let (lo, hi) = settings.c_bounds();
            self.c_hat = libm::cos(omega_hat * settings.h_s()).clamp(lo, hi);
        }
    }

    /// The settings in use.
    pub fn settings(&self) -> &EstimatorSettings {
        &self.settings
    }

    /// `ĉ`, the estimate of `cos(ω h)`.
    pub fn c_hat(&self) -> f64 {
        self.c_hat
    }

    /// `ω̂ = arccos(ĉ)/h` (49) \[rad/s\], inside \[ω̲, ω̄\]: ĉ is projected onto the image of the
    /// bounds (51), but arccos of the projected bound can round one ulp outside them.
    pub fn omega_hat_rad_s(&self) -> f64 {
        let s = &self.settings;
        (libm::acos(self.c_hat) / s.h_s()).clamp(s.w_lo_rad_s, s.w_hi_rad_s)
    }

    /// Whether the delay line is full and the gradient law is running.
    pub fn adapting(&self) -> bool {
        self.count > 2 * self.settings.delay_steps
    }

    /// One step of spec §14 step 4 with the innovation `ỹ_k`.
    pub fn update(&mut self, y_tilde: &Vector3<f64>) {
        let s = &self.settings;
        let n = s.delay_steps;
        let len = self.buffer.len();
        let mut y = [0.0; 3];
        for (j, yj) in y.iter_mut().enumerate() {
            let x = if s.washout_rad_s > 0.0 { self.washout.filter(j, y_tilde[j]) } else { y_tilde[j] };
            *yj = if s.prefilter { self.filter.filter(j, x) } else { x };
        }
        let (k, head) = (self.count, self.head);
        self.buffer[head] = y;
        (self.count, self.head) = (k + 1, if head + 1 == len { 0 } else { head + 1 });
        if k < 2 * n {
            return;
        }
        // The slots of k − n and k − 2n (len = 2n + 1): head − n and head − 2n, wrapped.
        let back = |d: usize| if head >= d { head - d } else { head + len - d };
        let y1 = self.buffer[back(n)];
        let y2 = self.buffer[back(2 * n)];
        let first = k == 2 * n;
        let d = &self.derived;
        let mut zeta = 0.0;
        for j in 0..3 {
            if !s.channels[j] {
                continue;
            }
            let psi = y[j] + y2[j];
            let phi = 2.0 * y1[j];
            let residual = phi * (psi - self.c_hat * phi);
            if s.normalized {
                if first {
                    let mean_sq = self.buffer.iter().map(|b| b[j] * b[j]).sum::<f64>() / len as f64;
                    self.power[j] = 4.0 * mean_sq + s.eps;
                } else {
                    self.power[j] += d.power_gain * (phi * phi - self.power[j]);
                }
                zeta += residual / (self.power[j] + s.eps);
            } else {
                zeta += residual;
            }
        }
        zeta *= d.gradient_gain;
        let (lo, hi) = d.c_bounds;
        let next = self.c_hat + s.dt_s * zeta;
        // A non-finite gradient (an overflowing raw law) must not poison ĉ: keep the old value.
        if next.is_finite() {
            self.c_hat = next.clamp(lo, hi);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> EstimatorSettings {
        EstimatorSettings {
            delay_steps: 80,
            dt_s: 0.05,
            gain: 0.1,
            w_lo_rad_s: 0.2,
            w_hi_rad_s: 0.7,
            w_init_rad_s: 0.6,
            normalized: true,
            tp_s: 15.0,
            eps: 1e-12,
            prefilter: false,
            prefilter_zeta: 0.5,
            channels: [true; 3],
            washout_rad_s: 0.0,
        }
    }

    fn converge(s: EstimatorSettings, omega: f64) -> f64 {
        let mut e = FrequencyEstimator::new(s);
        for k in 0..12_000 {
            let t = k as f64 * s.dt_s;
            let v = libm::sin(omega * t + 0.3);
            e.update(&Vector3::new(v, 0.5 * v, -0.01 * v));
        }
        e.omega_hat_rad_s()
    }

    #[test]
    fn regression_identity_makes_the_estimate_exact_for_a_clean_sinusoid_eq_42() {
        for omega in [0.3, 0.455, 0.65] {
            assert!((converge(settings(), omega) - omega).abs() < 1e-6, "omega {omega}");
        }
    }

    #[test]
    fn prefilter_keeps_the_sinusoid_regression_exact() {
        let s = EstimatorSettings { prefilter: true, ..settings() };
        assert!((converge(s, 0.3) - 0.3).abs() < 1e-6);
    }

    #[test]
    fn projection_holds_the_estimate_inside_the_bounds_eq_50() {
        // 0.75 rad/s is above ω̄ = 0.7 (and ωh = 3 < π, no aliasing): the estimate stops at the bound.
        let w = converge(settings(), 0.75);
        assert!((w - 0.7).abs() < 1e-9, "{w}");
    }

    #[test]
    fn a_sea_above_pi_over_h_is_seen_at_its_alias_and_the_estimate_goes_there() {
        let s = settings();
        // h = 4 s: π/h = 0.785 rad/s; 0.9 rad/s has the cos(ωh) of 2π/h − 0.9 = 0.6708 rad/s.
        let Sight::Aliased { nyquist_rad_s, apparent_rad_s, settles_rad_s } = s.sees(0.9) else {
            panic!("{:?}", s.sees(0.9));
        };
        assert!((nyquist_rad_s - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
        assert!((apparent_rad_s - (std::f64::consts::FRAC_PI_2 - 0.9)).abs() < 1e-12, "{apparent_rad_s}");
        assert_eq!(settles_rad_s, apparent_rad_s, "inside [0.2, 0.7]");
        assert!((converge(s, 0.9) - apparent_rad_s).abs() < 1e-6);
        // 1.4 rad/s aliases to 2π/h − 1.4 = 0.171, below ω̲: the estimate stops at ω̲.
        let Sight::Aliased { settles_rad_s, .. } = s.sees(1.4) else { panic!("{:?}", s.sees(1.4)) };
        assert_eq!(settles_rad_s, 0.2);
        assert!((converge(s, 1.4) - 0.2).abs() < 1e-9);
        assert_eq!(s.sees(0.75), Sight::AboveBound { bound_rad_s: 0.7 });
        assert_eq!(s.sees(0.1), Sight::BelowBound { bound_rad_s: 0.2 });
        assert_eq!(s.sees(0.455), Sight::Followed { nyquist_rad_s });
    }

    #[test]
    fn band_pass_has_unit_gain_at_its_centre() {
        let dt = 0.05;
        let wc = (0.2f64 * 0.7).sqrt();
        let mut f = BandPass::new(wc, 0.5, dt);
        let mut peak: f64 = 0.0;
        for k in 0..40_000 {
            let y = f.filter(0, libm::sin(wc * k as f64 * dt));
            if k > 20_000 {
                peak = peak.max(y.abs());
            }
        }
        // Tustin warps the centre slightly; at ω_c·dt = 0.019 the warp is below 1e-3.
        assert!((peak - 1.0).abs() < 1e-3, "{peak}");
    }

    /// ω̂ of a sinusoid of frequency ω plus a constant offset in every channel.
    fn converge_with_offset(s: EstimatorSettings, omega: f64, offset: f64) -> f64 {
        let mut e = FrequencyEstimator::new(s);
        for k in 0..24_000 {
            let t = k as f64 * s.dt_s;
            let v = libm::sin(omega * t + 0.3);
            e.update(&Vector3::new(v + offset, 0.5 * v + offset, -0.01 * v + 0.01 * offset));
        }
        e.omega_hat_rad_s()
    }

    #[test]
    fn an_offset_pulls_the_raw_estimate_down_and_the_washout_removes_it() {
        let raw = converge_with_offset(settings(), 0.455, 0.5);
        assert!(raw < 0.455 * 0.95, "the raw regression is biased down by the offset: {raw}");
        for corner in [0.05, 0.1] {
            let s = EstimatorSettings { washout_rad_s: corner, ..settings() };
            let w = converge_with_offset(s, 0.455, 0.5);
            assert!((w - 0.455).abs() < 1e-6, "washout at {corner} rad/s: ω̂ = {w}");
        }
    }

    #[test]
    fn the_washout_blocks_a_constant_and_passes_the_wave_band() {
        let dt = 0.05;
        let mut f = Washout::new(0.05, dt);
        let mut last = 0.0;
        for _ in 0..4_000 {
            last = f.filter(1, 2.0);
        }
        // e^{−ω_w t} after 200 s at 0.05 rad/s: 2 e^{−10} ≈ 9e-5.
        assert!(last.abs() < 1e-4, "{last}");
        let mut peak: f64 = 0.0;
        for k in 0..40_000 {
            let y = f.filter(0, libm::sin(0.455 * k as f64 * dt));
            if k > 20_000 {
                peak = peak.max(y.abs());
            }
        }
        // |jω/(jω + ω_w)| at ω = 0.455, ω_w = 0.05.
        let gain = 0.455 / f64::hypot(0.455, 0.05);
        assert!((peak - gain).abs() < 1e-3, "{peak} vs {gain}");
    }
}
