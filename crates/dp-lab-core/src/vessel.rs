//! The vessel: the 3-DOF low-frequency model (1)–(2) of the Northern Clipper, spec §1.
//!
//! `M ν' = −D ν + τ + d`, `η' = R(ψ) ν`, with ν = (u, v, r) in the body frame and η = (x, y, ψ)
//! Earth-fixed.

use nalgebra::{Matrix3, Vector3};

use super::frames::ned_from_body_vec;

/// Mass matrix M of the Northern Clipper, including added mass \[kg, kg, kg·m²\] (paper, §5).
pub const NORTHERN_CLIPPER_M: [[f64; 3]; 3] = [[5.31e6, 0.0, 0.0], [0.0, 8.28e6, 0.0], [0.0, 0.0, 3.75e9]];

/// Linear damping matrix D of the Northern Clipper \[N·s/m, N·s, N·m·s\] (paper, §5).
pub const NORTHERN_CLIPPER_D: [[f64; 3]; 3] =
    [[5.02e4, 0.0, 0.0], [0.0, 2.72e5, -4.39e6], [0.0, -4.39e6, 4.19e8]];

/// The rigid-body + hydrodynamic model (1) with its inverse mass precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct Vessel {
    /// Mass matrix M (symmetric, positive definite).
    pub m: Matrix3<f64>,
    /// `M⁻¹`, kept because every right-hand-side evaluation needs it.
    pub m_inv: Matrix3<f64>,
    /// Damping matrix D (`D + Dᵀ > 0`).
    pub d: Matrix3<f64>,
}

impl Vessel {
    /// Builds the model; `None` if M is singular (validation rejects that before).
    pub fn new(m: Matrix3<f64>, d: Matrix3<f64>) -> Option<Self> {
        let m_inv = m.try_inverse()?;
        Some(Self { m, m_inv, d })
    }

    /// The Northern Clipper of the paper.
    pub fn northern_clipper() -> Self {
        let m = Matrix3::from_fn(|i, j| NORTHERN_CLIPPER_M[i][j]);
        let d = Matrix3::from_fn(|i, j| NORTHERN_CLIPPER_D[i][j]);
        // M is diagonal and positive: the inverse exists.
        let m_inv = Matrix3::from_diagonal(&m.diagonal().map(|x| 1.0 / x));
        Self { m, m_inv, d }
    }

    /// `ν' = M⁻¹(−Dν + τ + d)`, (1).
    #[cfg_attr(any(not(target_arch = "wasm32"), feature = "inline-stages"), inline(always))]
    pub fn acceleration(&self, nu: &Vector3<f64>, tau: &Vector3<f64>, load: &Vector3<f64>) -> Vector3<f64> {
        self.m_inv * (tau + load - self.d * nu)
    }

    /// `η' = R(ψ)ν`, (2).
    #[cfg_attr(any(not(target_arch = "wasm32"), feature = "inline-stages"), inline(always))]
    pub fn kinematics(psi_rad: f64, nu: &Vector3<f64>) -> Vector3<f64> {
        ned_from_body_vec(psi_rad, nu)
    }
}
