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
    ///
    /// `libm::sincos` shares the argument reduction of `sin` and `cos` and their kernels, and gives
    /// their bits (`sincos_is_sin_and_cos` below): one call instead of two, four times a step.
    #[cfg_attr(any(not(target_arch = "wasm32"), feature = "inline-stages"), inline(always))]
    pub fn new(psi_rad: f64) -> Self {
        let (sin, cos) = libm::sincos(psi_rad);
        Self { sin, cos }
    }

    /// `R(ψ)ᵀ v` without forming the transpose.
    #[cfg_attr(any(not(target_arch = "wasm32"), feature = "inline-stages"), inline(always))]
    pub fn body_from_ned(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let (s, c) = (self.sin, self.cos);
        Vector3::new(c * v.x + s * v.y, -s * v.x + c * v.y, v.z)
    }

    /// `R(ψ) v` without forming the matrix.
    #[cfg_attr(any(not(target_arch = "wasm32"), feature = "inline-stages"), inline(always))]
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
#[cfg_attr(any(not(target_arch = "wasm32"), feature = "inline-stages"), inline(always))]
pub fn ned_from_body_vec(psi_rad: f64, v: &Vector3<f64>) -> Vector3<f64> {
    Rotation::new(psi_rad).ned_from_body(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Their one difference is below |x| = 2⁻²⁶, where `sin` returns x and `sincos` its kernel,
    /// which rounds x − x³/6 back to x: the sweep covers that band, the reduced ranges of every
    /// quadrant and large arguments (a wave's ωt).
    #[test]
    fn sincos_is_sin_and_cos() {
        let mut s = 0x243f_6a88_85a3_08d3_u64;
        let mut next = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        };
        for _ in 0..200_000 {
            let r = next();
            let mantissa = (r >> 11) as f64 / (1u64 << 53) as f64;
            let x = (mantissa - 0.5) * 2f64.powi((r % 64) as i32 - 40);
            for x in [x, 2f64.powi(-27) * (1.0 + mantissa), f64::from_bits(r), -x] {
                let (sin, cos) = libm::sincos(x);
                let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
                assert!(same(sin, libm::sin(x)) && same(cos, libm::cos(x)), "x = {x:e}");
            }
        }
    }

    #[test]
    fn rotation_is_orthogonal_and_matches_vector_forms() {
        let r = ned_from_body(0.7);
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-15);
        let v = Vector3::new(1.0, -2.0, 0.3);
        assert!((r * v - ned_from_body_vec(0.7, &v)).norm() < 1e-15);
        assert!((r.transpose() * v - body_from_ned(0.7, &v)).norm() < 1e-15);
    }
}
