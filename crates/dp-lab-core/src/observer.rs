//! The nonlinear passive observer (5) (Fossen & Strand 1999 without wave and bias states),
//! spec §2, driven by the innovation `ỹ = y − η̂`.
//!
//! ```text
//! M ν̂' = −D ν̂ + τ + Rᵀ(y₃) K1 ỹ
//! η̂'   = R(y₃) ν̂ + K2 ỹ
//! ```
//!
//! The error `(ν̃, η̃)` obeys (6) and does not depend on τ: seen from the controller, ỹ is an
//! exogenous input (the cascade argument the whole corrector design rests on).

use nalgebra::{Matrix3, SMatrix, Vector3};

use super::frames::{Rotation, ned_from_body};
use super::vessel::Vessel;

/// Observer gains of the paper (§5): `K1 = diag(0.1, 0.1, 0.01)` (erratum E27: negligible in SI
/// units, used as printed) and `K2 = diag(1.1, 1.1, 1.1)` \[1/s\].
pub const PAPER_K1: [f64; 3] = [0.1, 0.1, 0.01];
/// See [`PAPER_K1`].
pub const PAPER_K2: [f64; 3] = [1.1, 1.1, 1.1];

/// Diagonal positive gains K1, K2 of (5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverGains {
    /// K1 \[N/m, N/m, N·m/rad\].
    pub k1: Matrix3<f64>,
    /// K2 \[1/s\].
    pub k2: Matrix3<f64>,
}

impl ObserverGains {
    /// Gains from their diagonals.
    pub fn from_diagonals(k1: [f64; 3], k2: [f64; 3]) -> Self {
        Self {
            k1: Matrix3::from_diagonal(&Vector3::from(k1)),
            k2: Matrix3::from_diagonal(&Vector3::from(k2)),
        }
    }

    /// `(ν̂', η̂')` of (5) for the measured heading `y₃` (`r_y` = R(y₃)), the applied thrust τ and
    /// innovation ỹ.
    pub fn derivatives(
        &self,
        vessel: &Vessel,
        nu_hat: &Vector3<f64>,
        r_y: &Rotation,
        tau: &Vector3<f64>,
        y_tilde: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let injection = r_y.body_from_ned(&(self.k1 * y_tilde));
        let nu_hat_dot = vessel.m_inv * (tau - vessel.d * nu_hat + injection);
        let eta_hat_dot = r_y.ned_from_body(nu_hat) + self.k2 * y_tilde;
        (nu_hat_dot, eta_hat_dot)
    }

    /// The linear error system (6) at heading ψ, states `(ν̃, η̃)`: spec §2 and §8.
    pub fn error_matrix(&self, vessel: &Vessel, psi_rad: f64) -> SMatrix<f64, 6, 6> {
        let r = ned_from_body(psi_rad);
        let mut a = SMatrix::<f64, 6, 6>::zeros();
        a.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-vessel.m_inv * vessel.d));
        a.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-vessel.m_inv * r.transpose() * self.k1));
        a.fixed_view_mut::<3, 3>(3, 0).copy_from(&r);
        a.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-self.k2));
        a
    }
}
