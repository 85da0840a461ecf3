//! The PD positioning law (7) and the astatic gain K_Δ(ψ*) of Proposition 1 (14), spec §3 and §5.
//!
//! ```text
//! τ_dp = −Kd ν̂ − Rᵀ(y₃) Kp (η̂ − η*)
//! K_Δ(ψ*) = −(D + Kd) Rᵀ(ψ*) K2 − Rᵀ(ψ*)(Kp + K1)        (14); the paper's (10) "F(0) = K_d" is erratum E4
//! ```

use nalgebra::{Matrix3, Vector3};

use super::frames::{Rotation, ned_from_body};
use super::observer::ObserverGains;
use super::vessel::Vessel;

/// Damping gain Kd of the paper (§5) \[N·s/m …\].
pub const PAPER_KD: [[f64; 3]; 3] =
    [[0.0207e8, 0.0, 0.0], [0.0, 0.0155e8, 0.0439e8], [0.0, 0.0439e8, 4.05e8]];
/// Position gain Kp of the paper (§5) \[N/m …\].
pub const PAPER_KP: [[f64; 3]; 3] = [[0.0213e7, 0.0, 0.0], [0.0, 0.00990e7, 0.0], [0.0, 0.0, 4.49e7]];

/// Symmetric positive definite gains of the PD law (7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PdGains {
    /// Kd: velocity (damping) gain.
    pub kd: Matrix3<f64>,
    /// Kp: position gain.
    pub kp: Matrix3<f64>,
}

impl PdGains {
    /// `τ_dp` of (7). The heading used in the rotation is the measured one, `y₃`: `r_y` = R(y₃).
    #[cfg_attr(any(not(target_arch = "wasm32"), feature = "inline-stages"), inline(always))]
    pub fn tau_dp(
        &self,
        nu_hat: &Vector3<f64>,
        eta_hat: &Vector3<f64>,
        eta_star: &Vector3<f64>,
        r_y: &Rotation,
    ) -> Vector3<f64> {
        -(self.kd * nu_hat) - r_y.body_from_ned(&(self.kp * (eta_hat - eta_star)))
    }
}

/// `K_Δ(ψ*)` of (14): the value of F(0) that makes a constant load vanish from the position error.
pub fn astatic_gain(
    vessel: &Vessel,
    observer: &ObserverGains,
    pd: &PdGains,
    psi_star_rad: f64,
) -> Matrix3<f64> {
    let rt = ned_from_body(psi_star_rad).transpose();
    -(vessel.d + pd.kd) * rt * observer.k2() - rt * (pd.kp + observer.k1())
}
