//! Reference frames: the rotation R(ψ) of the paper's (2) from the body frame to the Earth-fixed
//! (NED) frame, spec §1.
//!
//! Trigonometry goes through `libm` so that native and wasm32 builds produce the same bits.

use nalgebra::{Matrix3, Vector3};

/// `R(ψ)`: body-fixed velocity → Earth-fixed rate, `η' = R(ψ) ν` (2).
pub fn ned_from_body(psi_rad: f64) -> Matrix3<f64> {
    let (s, c) = (libm::sin(psi_rad), libm::cos(psi_rad));
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// R(ψ) held as its sine and cosine: one evaluation of the loop rotates by the measured heading
/// y₃ three times (the PD law (7) and both lines of the observer (5)), and the sine and cosine
/// are most of the cost of a rotation. The products are the same expressions as the free
/// functions below, so the results are the same bits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rotation {
    sin: f64,
    cos: f64,
}

impl Rotation {
    /// R(ψ).
    pub fn new(psi_rad: f64) -> Self {
        Self { sin: libm::sin(psi_rad), cos: libm::cos(psi_rad) }
    }

    /// `R(ψ)ᵀ v` without forming the transpose.
    pub fn body_from_ned(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let (s, c) = (self.sin, self.cos);
        Vector3::new(c * v.x + s * v.y, -s * v.x + c * v.y, v.z)
    }

    /// `R(ψ) v` without forming the matrix.
    pub fn ned_from_body(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let (s, c) = (self.sin, self.cos);
        Vector3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z)
    }
}

/// `R(ψ)ᵀ v` without forming the transpose.
pub fn body_from_ned(psi_rad: f64, v: &Vector3<f64>) -> Vector3<f64> {
    Rotation::new(psi_rad).body_from_ned(v)
}

/// `R(ψ) v` without forming the matrix.
pub fn ned_from_body_vec(psi_rad: f64, v: &Vector3<f64>) -> Vector3<f64> {
    Rotation::new(psi_rad).ned_from_body(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_is_orthogonal_and_matches_vector_forms() {
        let r = ned_from_body(0.7);
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-15);
        let v = Vector3::new(1.0, -2.0, 0.3);
        assert!((r * v - ned_from_body_vec(0.7, &v)).norm() < 1e-15);
        assert!((r.transpose() * v - body_from_ned(0.7, &v)).norm() < 1e-15);
    }
}
