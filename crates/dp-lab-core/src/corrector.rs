//! The corrector `τ_f = F(s) ỹ` of (7)–(8) and its four modes, spec §3, and the mode without
//! one, `wave_filter` ([`super::wave_filter`]).
//!
//! ```text
//! x_f' = α x_f + β ỹ,   τ_f = γ x_f + μ ỹ,   F(s) = γ (sI₆ − α)⁻¹ β + μ       (8)
//! ```
//!
//! `α = blkdiag(α_1, α_2, α_3)` and `γ = blkdiag(γ_1, γ_2, γ_3)` (33) are fixed by design; β and μ
//! come from [`super::tuning`]. The state `x_f` is integrated in every mode (erratum E25), so that a
//! switch to the dynamical corrector finds the state it would have had if connected from t = 0.

use nalgebra::{Complex, Matrix2, Matrix3, RowVector2, SMatrix, SVector, Vector3};
use serde::{Deserialize, Serialize};

/// Companion-form α_i of the paper (§5), rows `[[0, 1], [−a0, −a1]]`. α_2(2,2) is −0.248, not the
/// printed −0.0248 (erratum E13).
pub const PAPER_ALPHA: [[[f64; 2]; 2]; 3] =
    [[[0.0, 1.0], [-0.0228, -0.302]], [[0.0, 1.0], [-0.0154, -0.248]], [[0.0, 1.0], [-0.0320, -0.358]]];
/// γ_i = \[0 1\] of the paper (§5).
pub const PAPER_GAMMA: [[f64; 2]; 3] = [[0.0, 1.0], [0.0, 1.0], [0.0, 1.0]];

/// What the corrector feeds to the thrusters (spec §13).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, strum::IntoStaticStr)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
pub enum CorrectorMode {
    /// (58): `τ_f = K_Δ ỹ`, the static gain equal to F(0). Rejects constant loads, passes waves.
    Astatic,
    /// `τ_f = γ x_f + μ ỹ`, re-tuned from the online estimate ω̂: rejects loads and the wave.
    Dynamical,
    /// `τ_f = 0`: plain PD on the observer (implementation extra).
    Off,
    /// The dynamical corrector tuned once to a frequency the user gives (a fixed notch).
    Fixed,
    /// No corrector: the wave-filtering observer of Fossen & Strand (1999) and PID on its
    /// low-frequency estimate ([`super::wave_filter`]), its wave model at the tuning frequency.
    WaveFilter,
}

impl CorrectorMode {
    /// All modes, in the order of their CSV codes.
    pub const ALL: [CorrectorMode; 5] = [
        CorrectorMode::Astatic,
        CorrectorMode::Dynamical,
        CorrectorMode::Off,
        CorrectorMode::Fixed,
        CorrectorMode::WaveFilter,
    ];

    /// The modes of the paper's loop `τ = τ_dp + τ_f` (every mode but `wave_filter`): the ones the
    /// 18-state linearisation of spec §8 realises.
    pub const CORRECTORS: [CorrectorMode; 4] =
        [CorrectorMode::Astatic, CorrectorMode::Dynamical, CorrectorMode::Off, CorrectorMode::Fixed];

    /// The CSV code of spec §15: 0 astatic, 1 dynamical, 2 off, 3 fixed notch, 4 wave filter.
    pub fn code(self) -> u8 {
        match self {
            CorrectorMode::Astatic => 0,
            CorrectorMode::Dynamical => 1,
            CorrectorMode::Off => 2,
            CorrectorMode::Fixed => 3,
            CorrectorMode::WaveFilter => 4,
        }
    }

    /// The name used in configuration files, `--set` and the browser API.
    pub fn name(self) -> &'static str {
        self.into()
    }

    /// The mode after this one, for a "cycle" shortcut.
    pub fn next(self) -> Self {
        Self::ALL[(self.code() as usize + 1) % Self::ALL.len()]
    }
}

/// The fixed part of the corrector: α (Hurwitz, block diagonal) and γ (33).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorrectorStructure {
    /// α_i, one 2×2 block per output channel.
    pub alpha_i: [Matrix2<f64>; 3],
    /// γ_i, one 1×2 row per output channel.
    pub gamma_i: [RowVector2<f64>; 3],
    /// `α = blkdiag(α_i)`, 6×6.
    pub alpha: SMatrix<f64, 6, 6>,
    /// `γ = blkdiag(γ_i)`, 3×6 (erratum E12: the off-diagonal blocks are 1×2).
    pub gamma: SMatrix<f64, 3, 6>,
    /// `α_i⁻¹` and `γ_i α_i⁻¹` per channel (`None` where α_i is singular): (31)–(32) use them at
    /// every re-tuning, and they do not depend on ω.
    pub(crate) alpha_inv_i: [Option<(Matrix2<f64>, RowVector2<f64>)>; 3],
}

impl CorrectorStructure {
    /// Assembles (33) from per-channel blocks.
    pub fn new(alpha_i: [[[f64; 2]; 2]; 3], gamma_i: [[f64; 2]; 3]) -> Self {
        let alpha_i = alpha_i.map(|a| Matrix2::new(a[0][0], a[0][1], a[1][0], a[1][1]));
        let gamma_i = gamma_i.map(|g| RowVector2::new(g[0], g[1]));
        let mut alpha = SMatrix::<f64, 6, 6>::zeros();
        let mut gamma = SMatrix::<f64, 3, 6>::zeros();
        for i in 0..3 {
            alpha.fixed_view_mut::<2, 2>(2 * i, 2 * i).copy_from(&alpha_i[i]);
            gamma.fixed_view_mut::<1, 2>(i, 2 * i).copy_from(&gamma_i[i]);
        }
        let alpha_inv_i =
            std::array::from_fn(|i| inverse_2x2(&alpha_i[i]).map(|inv| (inv, gamma_i[i] * inv)));
        Self { alpha_i, gamma_i, alpha, gamma, alpha_inv_i }
    }

    /// The paper's structure (companion α_i, γ_i = \[0 1\]).
    pub fn paper() -> Self {
        Self::new(PAPER_ALPHA, PAPER_GAMMA)
    }
}

/// `A⁻¹` of a 2×2 matrix by its adjugate; `None` if the determinant is 0 or not finite.
pub(crate) fn inverse_2x2(a: &Matrix2<f64>) -> Option<Matrix2<f64>> {
    let det = a.determinant();
    (det != 0.0 && det.is_finite()).then(|| Matrix2::new(a[(1, 1)], -a[(0, 1)], -a[(1, 0)], a[(0, 0)]) / det)
}

/// The tuned part of the corrector: β (6×3) and μ (3×3), and the frequency they were tuned for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorrectorCoeffs {
    /// β = \[β_1; β_2; β_3\] (33).
    pub beta: SMatrix<f64, 6, 3>,
    /// μ = \[μ_1; μ_2; μ_3\] (33).
    pub mu: Matrix3<f64>,
    /// The notch frequency ω0 these coefficients satisfy `F(jω0) = F*(ω0)` at \[rad/s\].
    pub omega_rad_s: f64,
}

/// `x_f' = α x_f + β ỹ` (7).
///
/// α is block diagonal (33), so `α x_f` is taken block by block, 12 products instead of the dense
/// 6×6 product's 36: each row has two terms that are not exact zeros, and those two sum to the same
/// bits whatever the zeros around them (up to the sign of a zero result). The step's evaluations
/// call this four times, and in the page it was one of the core's slowest parts against native
/// (measured in Chromium); `block_products_equal_the_dense_ones` below checks it against the dense product.
#[cfg_attr(any(not(target_arch = "wasm32"), feature = "inline-stages"), inline(always))]
pub fn state_derivative(
    structure: &CorrectorStructure,
    coeffs: &CorrectorCoeffs,
    x_f: &SVector<f64, 6>,
    y_tilde: &Vector3<f64>,
) -> SVector<f64, 6> {
    let mut d = coeffs.beta * y_tilde;
    for (i, a) in structure.alpha_i.iter().enumerate() {
        let (x0, x1) = (x_f[2 * i], x_f[2 * i + 1]);
        d[2 * i] += a[(0, 0)] * x0 + a[(0, 1)] * x1;
        d[2 * i + 1] += a[(1, 0)] * x0 + a[(1, 1)] * x1;
    }
    d
}

/// `τ_f` of the active mode (spec §3). `γ x_f` block by block, as `α x_f` in [`state_derivative`].
#[cfg_attr(any(not(target_arch = "wasm32"), feature = "inline-stages"), inline(always))]
pub fn output(
    mode: CorrectorMode,
    structure: &CorrectorStructure,
    coeffs: &CorrectorCoeffs,
    k_delta: &Matrix3<f64>,
    x_f: &SVector<f64, 6>,
    y_tilde: &Vector3<f64>,
) -> Vector3<f64> {
    match mode {
        CorrectorMode::Astatic => k_delta * y_tilde,
        CorrectorMode::Dynamical | CorrectorMode::Fixed => {
            let mut tau_f = coeffs.mu * y_tilde;
            for (i, g) in structure.gamma_i.iter().enumerate() {
                tau_f[i] += g[0] * x_f[2 * i] + g[1] * x_f[2 * i + 1];
            }
            tau_f
        }
        // `wave_filter` has no corrector: its thrust is the PID of `wave_filter`.
        CorrectorMode::Off | CorrectorMode::WaveFilter => Vector3::zeros(),
    }
}

/// `F(s) = γ (sI − α)⁻¹ β + μ` (8), evaluated block by block (α is block diagonal).
pub fn transfer(
    structure: &CorrectorStructure,
    coeffs: &CorrectorCoeffs,
    s: Complex<f64>,
) -> Matrix3<Complex<f64>> {
    let mut f = coeffs.mu.map(|x| Complex::new(x, 0.0));
    for i in 0..3 {
        let g = resolvent_2x2(&structure.alpha_i[i], s);
        let row = structure.gamma_i[i].map(|x| Complex::new(x, 0.0)) * g;
        let beta_i = coeffs.beta.fixed_rows::<2>(2 * i).map(|x| Complex::new(x, 0.0));
        let contribution = row * beta_i;
        for j in 0..3 {
            f[(i, j)] += contribution[j];
        }
    }
    f
}

/// `(sI − a)⁻¹` of a real 2×2 matrix by the adjugate formula.
pub fn resolvent_2x2(a: &Matrix2<f64>, s: Complex<f64>) -> Matrix2<Complex<f64>> {
    let m00 = s - a[(0, 0)];
    let m01 = Complex::new(-a[(0, 1)], 0.0);
    let m10 = Complex::new(-a[(1, 0)], 0.0);
    let m11 = s - a[(1, 1)];
    let det = m00 * m11 - m01 * m10;
    Matrix2::new(m11 / det, -m01 / det, -m10 / det, m00 / det)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A few thousand pseudo-random values, some of them exact zeros (as in the paper's α_i and
    /// γ_i), with magnitudes from 1e-6 to 1e6.
    fn values(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed;
        move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            match s % 8 {
                0 => 0.0,
                k => ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 10f64.powi(k as i32 * 2 - 8),
            }
        }
    }

    #[test]
    fn block_products_equal_the_dense_ones() {
        let mut v = values(0x2545_f491_4f6c_dd1d);
        for _ in 0..2000 {
            let alpha = [[[v(), v()], [v(), v()]], [[v(), v()], [v(), v()]], [[v(), v()], [v(), v()]]];
            let gamma = [[v(), v()], [v(), v()], [v(), v()]];
            let structure = CorrectorStructure::new(alpha, gamma);
            let coeffs = CorrectorCoeffs {
                beta: SMatrix::<f64, 6, 3>::from_fn(|_, _| v()),
                mu: Matrix3::from_fn(|_, _| v()),
                omega_rad_s: 0.5,
            };
            let x_f = SVector::<f64, 6>::from_fn(|_, _| v());
            let y = Vector3::new(v(), v(), v());
            // `==` on f64: the same value, +0 and −0 alike.
            let dense = structure.alpha * x_f + coeffs.beta * y;
            assert_eq!(state_derivative(&structure, &coeffs, &x_f, &y), dense);
            let dense = structure.gamma * x_f + coeffs.mu * y;
            let k = Matrix3::identity();
            assert_eq!(output(CorrectorMode::Dynamical, &structure, &coeffs, &k, &x_f, &y), dense);
            assert_eq!(output(CorrectorMode::Fixed, &structure, &coeffs, &k, &x_f, &y), dense);
        }
    }
}
