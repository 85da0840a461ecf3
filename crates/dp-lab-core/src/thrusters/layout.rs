//! The layout and the allocation: T, its weighted pseudo-inverse, the limits and the power
//! coefficients of the six thrusters (the equations are in [`super`]). It depends on nothing of the
//! loop, so that a [`crate::Sample`] can carry [`Thrusts`] and the window measures
//! ([`super::window`]) can read samples without a cycle.

use crate::key::Key;
use nalgebra::{Matrix3, SMatrix, Vector3};

use super::config::{
    Allocation, Configuration, N_THRUSTERS, RHO_KG_M3, ThrusterModel, ThrusterState, ThrustersConfig, Thrusts,
};
use super::optimal::Problem;
use crate::error::ConfigError;
use crate::tuning::MAX_CONDITION;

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
    pub x_m: [f64; N_THRUSTERS],
    /// y_i \[m\].
    pub y_m: [f64; N_THRUSTERS],
    /// α_i \[rad\].
    pub direction_rad: [f64; N_THRUSTERS],
    /// Time constant of the thrust lag \[s\] (0: none).
    pub time_constant_s: f64,
    /// The allocation.
    pub allocation: Allocation,
    /// The weights w_i.
    pub weights: Thrusts,
    /// What each thruster does now (all working unless [`Thrusters::impair`]ed).
    pub states: [ThrusterState; N_THRUSTERS],
    /// The optimal allocation's problem, with the failed thrusters' bounds.
    pub problem: Problem,
    /// The weighted pseudo-inverse over the working thrusters (zero rows for the failed ones;
    /// [`Thrusters::pinv`] while all work).
    pub remainder: SMatrix<f64, N_THRUSTERS, 3>,
    /// The failed thrusters' thrusts (0 or the stuck thrust; 0 for the working ones).
    pub fixed_u: Thrusts,
    /// T times [`Thrusters::fixed_u`].
    pub tau_fixed: Vector3<f64>,
    /// The DOFs the working thrusters can no longer produce.
    pub lost: [bool; 3],
}

/// What a rank-deficient T W⁻¹ Tᵀ cannot produce, in words: the DOFs of its (near) null space,
/// with the moment divided by the thrusters' lever so that N and N·m compare: `surge`,
/// `surge and yaw` (two lost), `a combination of sway and yaw` (one direction mixing them).
fn unreachable(gram: &Matrix3<f64>) -> String {
    let eigen = gram.symmetric_eigen();
    let top = eigen.eigenvalues.amax();
    let force = gram[(0, 0)].max(gram[(1, 1)]);
    let lever = if force > 0.0 && gram[(2, 2)] > 0.0 { (gram[(2, 2)] / force).sqrt() } else { 1.0 };
    let least = eigen.eigenvalues.imin();
    let null: Vec<usize> =
        (0..3).filter(|&k| k == least || eigen.eigenvalues[k] <= top / MAX_CONDITION).collect();
    let mut lost = [false; 3];
    for &k in &null {
        let v = eigen.eigenvectors.column(k);
        let v = Vector3::new(v[0], v[1], v[2] * lever);
        let big = v.amax();
        (0..3).filter(|&d| v[d].abs() > 0.1 * big).for_each(|d| lost[d] = true);
    }
    let names = super::failures::lost_names(&lost);
    if null.len() == 1 && lost.iter().filter(|&&l| l).count() > 1 {
        format!("a combination of {names}")
    } else {
        names
    }
}

/// Column i of T for a force along α at (x, y): (cos α, sin α, x sin α − y cos α).
fn column(x_m: f64, y_m: f64, alpha_rad: f64) -> Vector3<f64> {
    let (s, c) = (libm::sin(alpha_rad), libm::cos(alpha_rad));
    // Exact for the tunnel and main directions, so that T has exactly (0, 1, x) and (1, 0, −y).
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
        let eig = gram.symmetric_eigenvalues();
        let cond = eig.max() / eig.min();
        let inv = gram.try_inverse().filter(|_| eig.min() > 0.0 && cond.is_finite() && cond <= MAX_CONDITION);
        let Some(inv) = inv else {
            return Err(ConfigError::invalid_num(
                Key::ThrusterDirection,
                format!(
                    "the thrusters' positions and directions cannot produce {}: every τ must be \
                     reachable (T of full row rank 3, cond(T W⁻¹ Tᵀ) ≤ 1e12)",
                    unreachable(&gram)
                ),
                cond,
            ));
        };
        let area = c.diameter_m.map(|d| std::f64::consts::FRAC_PI_4 * d * d);
        let max_n = Thrusts::from(c.max_n);
        let lever_m2 = (0..N_THRUSTERS).map(|i| c.x[i] * c.x[i] + c.y[i] * c.y[i]).sum::<f64>() / 6.0;
        let pinv = wt * inv;
        Ok(Self {
            model: c.model,
            t,
            pinv,
            max_n,
            power_coeff: Thrusts::from(area.map(|a| 1.0 / f64::sqrt(2.0 * RHO_KG_M3 * a))),
            x_m: c.x,
            y_m: c.y,
            direction_rad,
            time_constant_s: c.time_constant,
            allocation: c.allocation,
            weights: Thrusts::from(c.weights),
            states: [ThrusterState::Working; N_THRUSTERS],
            problem: Problem::new(t, Thrusts::from(c.weights), -max_n, max_n, lever_m2),
            remainder: pinv,
            fixed_u: Thrusts::zeros(),
            tau_fixed: Vector3::zeros(),
            lost: [false; 3],
        })
    }

    /// The gain 1 − e^{−dt/T} of one step of the thrust lag, if there is one (`limited`, T > 0).
    pub fn lag_gain(&self, dt_s: f64) -> Option<f64> {
        (self.model == ThrusterModel::Limited && self.time_constant_s > 0.0)
            .then(|| 1.0 - libm::exp(-dt_s / self.time_constant_s))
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::thrusters::config::SUPPLY_X_M;

    fn supply() -> Thrusters {
        Thrusters::from_config(&ThrustersConfig::default()).expect("default layout")
    }

    #[test]
    fn the_default_columns_are_the_tunnel_and_main_columns() {
        let th = supply();
        for (i, x) in SUPPLY_X_M.iter().enumerate().take(4) {
            assert_eq!(th.t.column(i).into_owned(), Vector3::new(0.0, 1.0, *x));
        }
        assert_eq!(th.t.column(4).into_owned(), Vector3::new(1.0, 0.0, -8.0));
        assert_eq!(th.t.column(5).into_owned(), Vector3::new(1.0, 0.0, 8.0));
    }

    #[test]
    fn allocation_reproduces_random_tau_to_1e_9_for_several_weightings() {
        let mut seed = crate::rng::SplitMix64::new(7);
        let mut unsaturated = 0;
        for weights in [[1.0; 6], [1.0, 2.0, 3.0, 0.5, 4.0, 0.25]] {
            let th = Thrusters::from_config(&ThrustersConfig { weights, ..ThrustersConfig::default() })
                .expect("layout");
            for _ in 0..1000 {
                let tau = Vector3::new(
                    3e5 * seed.next_symmetric(),
                    3e5 * seed.next_symmetric(),
                    6e6 * seed.next_symmetric(),
                );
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
        let mut seed = crate::rng::SplitMix64::new(11);
        for _ in 0..1000 {
            let tau = Vector3::new(
                5e6 * seed.next_symmetric(),
                5e6 * seed.next_symmetric(),
                1e9 * seed.next_symmetric(),
            );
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
        assert!(msg.contains("cannot produce surge:"), "{msg}");
        assert!(msg.len() < 200 && !msg.contains("[30.0"), "the rule and the key, not the layout: {msg}");
        // Every thruster at the origin along y: sway, but neither surge nor a moment.
        let c =
            ThrustersConfig { x: [0.0; 6], y: [0.0; 6], direction: [90.0; 6], ..ThrustersConfig::default() };
        let msg = Thrusters::from_config(&c).expect_err("rank 1").to_string();
        assert!(msg.contains("cannot produce surge and yaw:"), "{msg}");
        // Every thruster at x = 10 m on the centre line: sway and yaw only together (N = 10 m · Y).
        let direction = [90.0, 90.0, 90.0, 90.0, 0.0, 0.0];
        let c = ThrustersConfig { x: [10.0; 6], y: [0.0; 6], direction, ..ThrustersConfig::default() };
        let msg = Thrusters::from_config(&c).expect_err("rank 2").to_string();
        assert!(msg.contains("cannot produce a combination of"), "{msg}");
    }
}
