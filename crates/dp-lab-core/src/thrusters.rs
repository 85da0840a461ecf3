//! Thrusters: the layout of the supply vessel, the allocation of the generalised force τ to six
//! thrusts, the `limited` model, and the measures of what the thrusters do (wear, power,
//! saturation) over half-open windows (issue 10). The paper stops at τ (7); its motivation — that
//! thrusters following the wave frequency wear out and burn fuel for nothing — is counted here.
//!
//! ```text
//! τ = T u,   T = [t_1 … t_6] (3×6),   t_i = (cos α_i, sin α_i, x_i sin α_i − y_i cos α_i)
//!            tunnel (α = 90°): t = (0, 1, x);   main (α = 0°): t = (1, 0, −y)
//! u = W⁻¹Tᵀ(T W⁻¹Tᵀ)⁻¹ τ        (weighted pseudo-inverse: the least Σ w_i u_i² giving τ)
//! P_i = |u_i|^{3/2} / √(2 ρ A_i)  (momentum theory, ideal actuator disc of area A_i)
//! ```
//!
//! The pseudo-inverse is computed once per layout ([`Thrusters::from_config`]), so a step only
//! multiplies a fixed 6×3 matrix: it allocates nothing.
//!
//! **`ideal`** (the default, the paper): the vessel and the observer receive the commanded τ
//! exactly; `u` is logged as the allocated demand, which may exceed a thruster's maximum (counted
//! as saturation: what a real thruster could not give). Every paper number is unchanged.
//!
//! **`limited`**: each thrust is clipped at its own maximum, `u_i = clamp(u_cmd_i, ±max_i)`, and
//! the vessel and the observer receive the *achieved* `τ = T u`. Clipping per thruster, not scaling
//! the whole `u` to keep the direction of τ, is a choice: it is what each drive physically does
//! (its own limit, whatever the others do), and in this layout surge is carried only by the two
//! main propellers, so when they saturate the achieved τ loses mostly surge while sway and yaw,
//! carried by the tunnels, stay as commanded. Scaling `u` down would keep τ's direction but shrink
//! sway and yaw with surge, spreading one pair's saturation into the position error of all three
//! axes. The price of the clip is that τ's direction changes (the lost part is the saturated
//! thrusters' share, including the small yaw moment of the mains' difference). Because the
//! observer gets the same achieved τ as the vessel, τ still cancels in its error system (spec §2):
//! the cascade, and with it the corrector's input ỹ, are untouched by the saturation.
//!
//! **Lag** (`limited` with `thrusters.time_constant` T > 0): each thrust follows its clipped command
//! c through a first-order lag, `T u' = c − u`. It is discrete, so the 18-state RK4 stays as it
//! is: the command of step k−1, held over [t_{k−1}, t_k), gives exactly
//! `u_k = u_{k−1} + (1 − e^{−dt/T}) (c_{k−1} − u_{k−1})`, and u_k is held over the step (a delay of
//! at most dt = 0.05 s against a T of seconds). The thrusters start idle, u_0 = 0.

use nalgebra::{SMatrix, SVector, Vector3};
use serde::{Deserialize, Serialize};

use super::error::ConfigError;
use super::sample::Sample;

/// Number of thrusters of the layout.
pub const N_THRUSTERS: usize = 6;

/// One value per thruster (u_1 … u_6).
pub type Thrusts = SVector<f64, N_THRUSTERS>;

/// The configuration matrix T (3×6), τ = T u.
pub type Configuration = SMatrix<f64, 3, N_THRUSTERS>;

/// Density of sea water ρ \[kg/m³\].
pub const RHO_KG_M3: f64 = 1025.0;

/// Largest condition number of T W⁻¹ Tᵀ: above it the layout counts as rank-deficient (the same
/// threshold as the tuning's singular matrices).
pub const MAX_CONDITION: f64 = 1e12;

/// Default layout of the supply vessel (L = 76.2 m): x of u1…u6 \[m\] (four tunnels, two mains).
pub const SUPPLY_X_M: [f64; 6] = [30.0, 22.0, -22.0, -30.0, -38.1, -38.1];
/// y of u1…u6 \[m\].
pub const SUPPLY_Y_M: [f64; 6] = [0.0, 0.0, 0.0, 0.0, 8.0, -8.0];
/// Direction of the force of u1…u6 in the body frame \[deg\]: 90 = along body y (tunnel),
/// 0 = along body x (main propeller).
pub const SUPPLY_DIRECTION_DEG: [f64; 6] = [90.0, 90.0, 90.0, 90.0, 0.0, 0.0];
/// Maximum thrust of u1…u6 \[N\].
pub const SUPPLY_MAX_N: [f64; 6] = [2e5, 2e5, 2e5, 2e5, 7.99e5, 7.99e5];
/// Disc (duct) diameters of u1…u6 \[m\]: 2.0 m tunnels and 4.0 m main propellers, typical of a
/// 76 m supply vessel with these thrusts (assumed: the issue gives none). Only the absolute power
/// depends on them; the ratio of two modes' power does not.
pub const SUPPLY_DIAMETER_M: [f64; 6] = [2.0, 2.0, 2.0, 2.0, 4.0, 4.0];

/// How the thrusters act on the vessel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ThrusterModel {
    /// τ applied exactly (the paper); u is the allocated demand.
    #[default]
    Ideal,
    /// Each |u_i| clipped at its maximum; the vessel and observer get the achieved τ = T u.
    Limited,
}

impl ThrusterModel {
    /// The configuration word (`ideal`, `limited`).
    pub fn name(self) -> &'static str {
        match self {
            ThrusterModel::Ideal => "ideal",
            ThrusterModel::Limited => "limited",
        }
    }
}

/// The thrusters as configured (scenario key `thrusters.*`; angles in degrees).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ThrustersConfig {
    /// `ideal` or `limited`.
    pub model: ThrusterModel,
    /// Allocation weights w_i (W = diag w), > 0: a larger weight makes a thruster work less.
    pub weights: [f64; 6],
    /// Positions x_i along the body x-axis (forward) \[m\].
    pub x: [f64; 6],
    /// Positions y_i along the body y-axis (starboard) \[m\].
    pub y: [f64; 6],
    /// Force directions α_i in the body frame \[deg\] (0 = forward, 90 = starboard).
    pub direction: [f64; 6],
    /// Maximum thrusts \[N\], > 0.
    #[serde(rename = "max_N")]
    pub max_n: [f64; 6],
    /// Disc diameters \[m\], > 0 (momentum-theory power).
    pub diameter_m: [f64; 6],
    /// Time constant T of the first-order thrust lag in `limited` \[s\]; 0 = none.
    pub time_constant: f64,
}

impl Default for ThrustersConfig {
    fn default() -> Self {
        Self {
            model: ThrusterModel::Ideal,
            weights: [1.0; 6],
            x: SUPPLY_X_M,
            y: SUPPLY_Y_M,
            direction: SUPPLY_DIRECTION_DEG,
            max_n: SUPPLY_MAX_N,
            diameter_m: SUPPLY_DIAMETER_M,
            time_constant: 0.0,
        }
    }
}

/// The thrusters derived from a configuration: T, its weighted pseudo-inverse, the limits and the
/// power coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct Thrusters {
    /// The model.
    pub model: ThrusterModel,
    /// T (3×6).
    pub t: Configuration,
    /// W⁻¹Tᵀ(T W⁻¹Tᵀ)⁻¹ (6×3).
    pub pinv: SMatrix<f64, N_THRUSTERS, 3>,
    /// Maximum thrusts \[N\].
    pub max_n: Thrusts,
    /// 1/√(2 ρ A_i) \[1/√(kg/m)\]: P_i = c_i |u_i|^{3/2} \[W\].
    pub power_coeff: Thrusts,
    /// x_i \[m\].
    pub x_m: [f64; 6],
    /// y_i \[m\].
    pub y_m: [f64; 6],
    /// α_i \[rad\].
    pub direction_rad: [f64; 6],
    /// Time constant of the thrust lag \[s\] (0: none).
    pub time_constant_s: f64,
}

/// Column i of T for a force along α at (x, y): (cos α, sin α, x sin α − y cos α).
fn column(x_m: f64, y_m: f64, alpha_rad: f64) -> Vector3<f64> {
    let (s, c) = (libm::sin(alpha_rad), libm::cos(alpha_rad));
    // Exact for the tunnel and main directions, so that T has the issue's (0, 1, x) and (1, 0, −y).
    let (s, c) = (snap(s), snap(c));
    Vector3::new(c, s, x_m * s - y_m * c)
}

/// sin/cos of a multiple of 90° exactly 0 or ±1 (sin(π) is 1.2e-16 in floating point).
fn snap(v: f64) -> f64 {
    if v.abs() < 1e-15 {
        0.0
    } else if (v.abs() - 1.0).abs() < 1e-15 {
        v.signum()
    } else {
        v
    }
}

impl Thrusters {
    /// From a configuration whose entries are finite and positive where required (see
    /// [`crate::ScenarioConfig::validate`]); a rank-deficient layout is an error naming it.
    pub fn from_config(c: &ThrustersConfig) -> Result<Self, ConfigError> {
        let direction_rad = c.direction.map(f64::to_radians);
        let t = Configuration::from_fn(|r, i| column(c.x[i], c.y[i], direction_rad[i])[r]);
        let w_inv = Thrusts::from_fn(|i, _| 1.0 / c.weights[i]);
        let wt = SMatrix::<f64, N_THRUSTERS, 3>::from_fn(|i, r| w_inv[i] * t[(r, i)]);
        let gram = t * wt;
        let layout =
            || format!("the layout x = {:?} m, y = {:?} m, direction = {:?} deg", c.x, c.y, c.direction);
        let eig = gram.symmetric_eigenvalues();
        let cond = eig.max() / eig.min();
        let inv = gram.try_inverse().filter(|_| eig.min() > 0.0 && cond.is_finite() && cond <= MAX_CONDITION);
        let Some(inv) = inv else {
            return Err(ConfigError::invalid(
                "thrusters.direction",
                format!(
                    "the configuration matrix T of {} must have full row rank 3 (every τ reachable; \
                     cond(T W⁻¹ Tᵀ) ≤ 1e12)",
                    layout()
                ),
                cond,
            ));
        };
        let area = c.diameter_m.map(|d| std::f64::consts::FRAC_PI_4 * d * d);
        Ok(Self {
            model: c.model,
            t,
            pinv: wt * inv,
            max_n: Thrusts::from(c.max_n),
            power_coeff: Thrusts::from(area.map(|a| 1.0 / f64::sqrt(2.0 * RHO_KG_M3 * a))),
            x_m: c.x,
            y_m: c.y,
            direction_rad,
            time_constant_s: c.time_constant,
        })
    }

    /// The gain 1 − e^{−dt/T} of one step of the thrust lag, if there is one (`limited`, T > 0).
    pub fn lag_gain(&self, dt_s: f64) -> Option<f64> {
        (self.model == ThrusterModel::Limited && self.time_constant_s > 0.0)
            .then(|| 1.0 - libm::exp(-dt_s / self.time_constant_s))
    }

    /// The allocated thrusts of a commanded τ: u = W⁻¹Tᵀ(T W⁻¹Tᵀ)⁻¹ τ (T u = τ exactly).
    pub fn allocate(&self, tau: &Vector3<f64>) -> Thrusts {
        self.pinv * tau
    }

    /// What the thrusters give for a command: the demand itself (`ideal`) or each clipped at its
    /// maximum (`limited`).
    pub fn achieve(&self, demand: &Thrusts) -> Thrusts {
        match self.model {
            ThrusterModel::Ideal => *demand,
            ThrusterModel::Limited => demand.zip_map(&self.max_n, |u, m| u.clamp(-m, m)),
        }
    }

    /// The generalised force of thrusts: τ = T u.
    pub fn tau_of(&self, u: &Thrusts) -> Vector3<f64> {
        self.t * u
    }

    /// The thrusts of a commanded τ and the τ the vessel receives: the commanded one in `ideal`
    /// (bit for bit), T u in `limited`.
    pub fn apply(&self, tau: &Vector3<f64>) -> (Thrusts, Vector3<f64>) {
        let u = self.achieve(&self.allocate(tau));
        match self.model {
            ThrusterModel::Ideal => (u, *tau),
            ThrusterModel::Limited => (u, self.tau_of(&u)),
        }
    }

    /// Momentum-theory power of each thruster, P_i = |u_i|^{3/2}/√(2ρA_i) \[W\].
    pub fn power_w(&self, u: &Thrusts) -> Thrusts {
        u.zip_map(&self.power_coeff, |u, c| c * u.abs() * f64::sqrt(u.abs()))
    }

    /// Whether thruster i is at or beyond its maximum (in `ideal`: the demand a real thruster
    /// could not give; in `limited`: clipped).
    pub fn saturated(&self, u: &Thrusts, i: usize) -> bool {
        u[i].abs() >= self.max_n[i]
    }
}

/// The measures of one window, per thruster (arrays in thruster order).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ThrusterMeasures {
    /// Samples counted.
    pub samples: usize,
    /// Σ |u_i(k+1) − u_i(k)| over consecutive pairs inside the window \[N\].
    pub variation_n: [f64; 6],
    /// Variation divided by the window length \[N/s\].
    pub wear_n_per_s: [f64; 6],
    /// Mean momentum-theory power \[kW\].
    pub power_kw: [f64; 6],
    /// Energy Σ P_i dt \[kWh\].
    pub energy_kwh: [f64; 6],
    /// Samples at or beyond the maximum \[% of the window's samples\].
    pub saturation_pct: [f64; 6],
}

impl ThrusterMeasures {
    /// Sum over the thrusters of one per-thruster array.
    pub fn total(values: &[f64; 6]) -> f64 {
        values.iter().sum()
    }
}

/// Accumulates the measures of a half-open window `[from, to)` sample by sample: the CLI feeds it
/// every step, the GUI the history; the same code answers both.
#[derive(Debug, Clone, PartialEq)]
pub struct ThrusterWindow {
    /// Start \[s\].
    pub from_s: f64,
    /// End \[s\] (excluded; may be infinite for a running counter).
    pub to_s: f64,
    dt_s: f64,
    max_n: Thrusts,
    power_coeff: Thrusts,
    samples: usize,
    saturated: [usize; 6],
    previous: Option<Thrusts>,
    variation_n: Thrusts,
    energy_j: Thrusts,
}

impl ThrusterWindow {
    /// An empty window `[from_s, to_s)` of samples `dt_s` apart.
    pub fn new(thrusters: &Thrusters, from_s: f64, to_s: f64, dt_s: f64) -> Self {
        Self {
            from_s,
            to_s,
            dt_s,
            max_n: thrusters.max_n,
            power_coeff: thrusters.power_coeff,
            samples: 0,
            saturated: [0; 6],
            previous: None,
            variation_n: Thrusts::zeros(),
            energy_j: Thrusts::zeros(),
        }
    }

    /// Counts a sample if `from ≤ t < to`. The wear counts the pair (previous, this) only if the
    /// previous sample was inside too: a pair straddling a window edge is not counted.
    pub fn add(&mut self, s: &Sample) {
        if !(self.from_s <= s.t && s.t < self.to_s) {
            self.previous = None;
            return;
        }
        let u = s.u;
        if let Some(p) = self.previous {
            self.variation_n += (u - p).abs();
        }
        self.previous = Some(u);
        self.samples += 1;
        let power = u.zip_map(&self.power_coeff, |u, c| c * u.abs() * f64::sqrt(u.abs()));
        self.energy_j += power * self.dt_s;
        for i in 0..N_THRUSTERS {
            if u[i].abs() >= self.max_n[i] {
                self.saturated[i] += 1;
            }
        }
    }

    /// Samples counted so far.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Time covered by the samples counted \[s\] (samples · dt).
    pub fn covered_s(&self) -> f64 {
        self.samples as f64 * self.dt_s
    }

    /// The measures; wear is divided by the window length `to − from`, or by the time covered if
    /// the window is open-ended (a running counter).
    pub fn measures(&self) -> ThrusterMeasures {
        let length = if self.to_s.is_finite() { self.to_s - self.from_s } else { self.covered_s() };
        let per = |x: f64, d: f64| if d > 0.0 { x / d } else { 0.0 };
        let covered = self.covered_s();
        ThrusterMeasures {
            samples: self.samples,
            variation_n: self.variation_n.into(),
            wear_n_per_s: self.variation_n.map(|v| per(v, length)).into(),
            power_kw: self.energy_j.map(|e| per(e, covered) / 1e3).into(),
            energy_kwh: self.energy_j.map(|e| e / 3.6e6).into(),
            saturation_pct: std::array::from_fn(|i| {
                per(100.0 * self.saturated[i] as f64, self.samples as f64)
            }),
        }
    }
}

/// The measures of the samples in `[from_s, to_s)` (a pure function over history samples).
pub fn measure<'a>(
    thrusters: &Thrusters,
    samples: impl IntoIterator<Item = &'a Sample>,
    from_s: f64,
    to_s: f64,
    dt_s: f64,
) -> ThrusterMeasures {
    let mut w = ThrusterWindow::new(thrusters, from_s, to_s, dt_s);
    for s in samples {
        w.add(s);
    }
    w.measures()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn supply() -> Thrusters {
        Thrusters::from_config(&ThrustersConfig::default()).expect("default layout")
    }

    /// A deterministic pseudo-random number in [−1, 1) (SplitMix64).
    fn rand(state: &mut u64) -> f64 {
        *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    #[test]
    fn the_default_columns_are_the_issues_tunnel_and_main_columns() {
        let th = supply();
        for (i, x) in SUPPLY_X_M.iter().enumerate().take(4) {
            assert_eq!(th.t.column(i).into_owned(), Vector3::new(0.0, 1.0, *x));
        }
        assert_eq!(th.t.column(4).into_owned(), Vector3::new(1.0, 0.0, -8.0));
        assert_eq!(th.t.column(5).into_owned(), Vector3::new(1.0, 0.0, 8.0));
    }

    #[test]
    fn allocation_reproduces_random_tau_to_1e_9_for_several_weightings() {
        let mut seed = 7;
        let mut unsaturated = 0;
        for weights in [[1.0; 6], [1.0, 2.0, 3.0, 0.5, 4.0, 0.25]] {
            let th = Thrusters::from_config(&ThrustersConfig { weights, ..ThrustersConfig::default() })
                .expect("layout");
            for _ in 0..1000 {
                let tau = Vector3::new(3e5 * rand(&mut seed), 3e5 * rand(&mut seed), 6e6 * rand(&mut seed));
                let u = th.allocate(&tau);
                let back = th.tau_of(&u);
                for r in 0..3 {
                    assert!((back[r] - tau[r]).abs() <= 1e-9 * tau.norm(), "{back} vs {tau}");
                }
                // Unsaturated, the limited model gives the same thrusts and τ = T u.
                if u.iter().zip(th.max_n.iter()).all(|(u, m)| u.abs() < *m) {
                    let limited = Thrusters { model: ThrusterModel::Limited, ..th.clone() };
                    let (ul, tau_l) = limited.apply(&tau);
                    assert_eq!(ul, u);
                    assert!((tau_l - tau).norm() <= 1e-9 * tau.norm());
                    unsaturated += 1;
                }
            }
        }
        assert!(unsaturated > 1000, "{unsaturated} unsaturated cases checked");
    }

    #[test]
    fn a_pure_surge_force_uses_only_the_main_propellers() {
        let th = supply();
        let u = th.allocate(&Vector3::new(1e6, 0.0, 0.0));
        for i in 0..4 {
            assert!(u[i].abs() < 1e-9, "tunnel {} gives {} N", i + 1, u[i]);
        }
        assert!((u[4] - 5e5).abs() < 1e-6 && (u[5] - 5e5).abs() < 1e-6, "{u}");
    }

    #[test]
    fn limited_thrust_never_exceeds_a_maximum_and_ideal_passes_tau_through() {
        let th = supply();
        let limited = Thrusters { model: ThrusterModel::Limited, ..th.clone() };
        let mut seed = 11;
        for _ in 0..1000 {
            let tau = Vector3::new(5e6 * rand(&mut seed), 5e6 * rand(&mut seed), 1e9 * rand(&mut seed));
            let (u, achieved) = limited.apply(&tau);
            assert!(u.iter().zip(th.max_n.iter()).all(|(u, m)| u.abs() <= *m), "{u}");
            assert_eq!(achieved, th.t * u);
            let (demand, passed) = th.apply(&tau);
            assert_eq!(passed, tau, "ideal: τ bit for bit");
            assert_eq!(demand, th.allocate(&tau));
        }
    }

    #[test]
    fn a_rank_deficient_layout_is_refused_naming_it() {
        // Every thruster along y: no surge force possible.
        let c = ThrustersConfig { direction: [90.0; 6], ..ThrustersConfig::default() };
        let msg = Thrusters::from_config(&c).expect_err("rank 2").to_string();
        assert!(msg.starts_with("thrusters.direction:") && msg.contains("full row rank"), "{msg}");
        assert!(msg.contains("x = [30.0, 22.0") && msg.contains("direction = [90.0"), "{msg}");
    }

    fn sample_at(t: f64, u: Thrusts) -> Sample {
        let z = Vector3::zeros();
        Sample {
            t,
            eta: z,
            eta_hat: z,
            nu: z,
            nu_hat: z,
            tau: z,
            tau_f: z,
            y: z,
            y_tilde: z,
            eta_w: z,
            eta_star: z,
            w_true: 0.455,
            omega_hat: 0.455,
            w_tuned: 0.455,
            mode: crate::CorrectorMode::Astatic,
            wave_phase: 0.0,
            u,
        }
    }

    #[test]
    fn wear_and_power_of_a_sinusoid_match_their_closed_forms() {
        // u_i = A_i sin(ωt) over whole periods: Σ|Δu|/L → 2Aω/π (4A per period), and the mean of
        // |sin|^{3/2} is Γ(5/4)/(√π Γ(7/4)).
        let th = supply();
        let (w, dt) = (0.5, 0.001);
        let amp = Thrusts::from([1e5, 2e5, 5e4, 1e5, 6e5, 9e5]);
        let period = std::f64::consts::TAU / w;
        let (from, to) = (10.0, 10.0 + 20.0 * period);
        let n = (40.0 * period / dt) as usize;
        let samples: Vec<Sample> =
            (0..n).map(|k| k as f64 * dt).map(|t| sample_at(t, amp * libm::sin(w * t))).collect();
        let m = measure(&th, &samples, from, to, dt);
        let mean_sin_15 = libm::tgamma(1.25) / (f64::sqrt(std::f64::consts::PI) * libm::tgamma(1.75));
        for i in 0..N_THRUSTERS {
            let wear = 2.0 * amp[i] * w / std::f64::consts::PI;
            assert!(
                (m.wear_n_per_s[i] - wear).abs() < 1e-4 * wear,
                "wear {i}: {} vs {wear}",
                m.wear_n_per_s[i]
            );
            let p_kw = th.power_coeff[i] * amp[i].powf(1.5) * mean_sin_15 / 1e3;
            assert!((m.power_kw[i] - p_kw).abs() < 1e-4 * p_kw, "power {i}: {} vs {p_kw}", m.power_kw[i]);
            let e_kwh = p_kw * (to - from) / 3600.0;
            assert!((m.energy_kwh[i] - e_kwh).abs() < 1e-3 * e_kwh, "energy {i}");
        }
        // 9e5 N exceeds the main's 7.99e5 N for the fraction (2/π)·arccos(7.99/9) of the time.
        let sat = 100.0 * 2.0 / std::f64::consts::PI * libm::acos(7.99 / 9.0);
        assert!((m.saturation_pct[5] - sat).abs() < 0.1, "{} vs {sat}", m.saturation_pct[5]);
        assert!(m.saturation_pct[..5].iter().all(|&p| p == 0.0));
    }

    #[test]
    fn a_pair_straddling_the_window_edge_is_not_wear() {
        let th = supply();
        let step = |t: f64| sample_at(t, Thrusts::repeat(if t < 2.0 { 0.0 } else { 1e5 }));
        let samples: Vec<Sample> = (0..40).map(|k| step(k as f64 * 0.1)).collect();
        // [0, 2): the jump at t = 2 s pairs 1.9 (inside) with 2.0 (outside): not counted.
        assert_eq!(measure(&th, &samples, 0.0, 2.0, 0.1).variation_n, [0.0; 6]);
        // [1, 3): both inside.
        let m = measure(&th, &samples, 1.0, 3.0, 0.1);
        assert_eq!(m.variation_n, [1e5; 6]);
        assert!((m.wear_n_per_s[0] - 5e4).abs() < 1e-9);
        assert_eq!(m.samples, 20);
    }
}
