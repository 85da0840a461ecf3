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

/// Diagonal positive gains K1, K2 of (5), held as their diagonals: the observer's evaluation,
/// four times a step, multiplies ỹ by them element by element, which is the dense product's
/// value (each row has one term that is not an exact zero), and the linear models
/// take the matrices ([`ObserverGains::k1`], [`ObserverGains::k2`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverGains {
    /// diag K1 \[N/m, N/m, N·m/rad\].
    k1: Vector3<f64>,
    /// diag K2 \[1/s\].
    k2: Vector3<f64>,
}

impl ObserverGains {
    /// Gains from their diagonals.
    pub fn from_diagonals(k1: [f64; 3], k2: [f64; 3]) -> Self {
        Self { k1: Vector3::from(k1), k2: Vector3::from(k2) }
    }

    /// K1 \[N/m, N/m, N·m/rad\].
    pub fn k1(&self) -> Matrix3<f64> {
        Matrix3::from_diagonal(&self.k1)
    }

    /// K2 \[1/s\].
    pub fn k2(&self) -> Matrix3<f64> {
        Matrix3::from_diagonal(&self.k2)
    }

    /// diag K1 \[N/m, N/m, N·m/rad\].
    pub fn k1_diagonal(&self) -> Vector3<f64> {
        self.k1
    }

    /// diag K2 \[1/s\].
    pub fn k2_diagonal(&self) -> Vector3<f64> {
        self.k2
    }

    /// `(ν̂', η̂')` of (5) for the measured heading `y₃` (`r_y` = R(y₃)), the applied thrust τ and
    /// innovation ỹ.
    #[cfg_attr(any(not(target_arch = "wasm32"), feature = "inline-stages"), inline(always))]
    pub fn derivatives(
        &self,
        vessel: &Vessel,
        nu_hat: &Vector3<f64>,
        r_y: &Rotation,
        tau: &Vector3<f64>,
        y_tilde: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let injection = r_y.body_from_ned(&self.k1.component_mul(y_tilde));
        let nu_hat_dot = vessel.m_inv * (tau - vessel.d * nu_hat + injection);
        let eta_hat_dot = r_y.ned_from_body(nu_hat) + self.k2.component_mul(y_tilde);
        (nu_hat_dot, eta_hat_dot)
    }

    /// The linear error system (6) at heading ψ, states `(ν̃, η̃)`: spec §2 and §8.
    pub fn error_matrix(&self, vessel: &Vessel, psi_rad: f64) -> SMatrix<f64, 6, 6> {
        let r = ned_from_body(psi_rad);
        let mut a = SMatrix::<f64, 6, 6>::zeros();
        a.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-vessel.m_inv * vessel.d));
        a.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-vessel.m_inv * r.transpose() * self.k1()));
        a.fixed_view_mut::<3, 3>(3, 0).copy_from(&r);
        a.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-self.k2()));
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gains_by_their_diagonals_give_the_dense_products() {
        let vessel = Vessel::northern_clipper();
        let mut s = 0x9e37_79b9_7f4a_7c15_u64;
        let mut v = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 10f64.powi((s % 9) as i32 - 4)
        };
        for _ in 0..2000 {
            let gains = ObserverGains::from_diagonals([v(), v(), v()], [v(), v(), v()]);
            let (nu_hat, tau, y) =
                (Vector3::new(v(), v(), v()), Vector3::new(v(), v(), v()), Vector3::new(v(), v(), v()));
            let r_y = Rotation::new(v());
            let dense_nu = vessel.m_inv * (tau - vessel.d * nu_hat + r_y.body_from_ned(&(gains.k1() * y)));
            let dense_eta = r_y.ned_from_body(&nu_hat) + gains.k2() * y;
            // `==` on f64: the same value, +0 and −0 alike.
            assert_eq!(gains.derivatives(&vessel, &nu_hat, &r_y, &tau, &y), (dense_nu, dense_eta));
        }
    }
}
