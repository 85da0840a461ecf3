//! The exact linearisation of the closed loop at the set-point equilibrium, spec §8.
//!
//! In the states `(ν, η, ν̂, η̂, x_f)` at `ν = ν̂ = 0, η = η̂ = η*, x_f = 0` with `η_w = d = 0`, every
//! rotation is `R(ψ*)` and its derivative multiplies a zero. The matrix is block triangular in the
//! coordinates `(ν̃, η̃) → (ν̂, e)` and `x_f ← ỹ`, so `spec(A_cl) = spec(6) ∪ spec(A) ∪ spec(α)`,
//! whatever β, μ (and so ω̂) are.

use nalgebra::{Matrix3, SMatrix};

use super::closed_loop::ClosedLoop;
use super::corrector::{CorrectorCoeffs, CorrectorMode};
use super::frames::ned_from_body;

/// `A_cl` (18×18) of the nonlinear RHS [`ClosedLoop::rhs`] linearised at heading ψ*.
pub fn closed_loop_linear(
    model: &ClosedLoop,
    mode: CorrectorMode,
    coeffs: &CorrectorCoeffs,
    k_delta: &Matrix3<f64>,
    psi_star_rad: f64,
) -> SMatrix<f64, 18, 18> {
    linearise(model, mode, coeffs, k_delta, psi_star_rad).0
}

/// `(A_cl, dτ/dX)`: the linearisation of [`closed_loop_linear`] together with the thrust's
/// Jacobian (3×18) in the same states, which [`super::frequency_response`] needs as its output map.
pub fn linearise(
    model: &ClosedLoop,
    mode: CorrectorMode,
    coeffs: &CorrectorCoeffs,
    k_delta: &Matrix3<f64>,
    psi_star_rad: f64,
) -> (SMatrix<f64, 18, 18>, SMatrix<f64, 3, 18>) {
    let r = ned_from_body(psi_star_rad);
    let rt = r.transpose();
    let v = &model.vessel;
    let (kd, kp) = (model.pd.kd, model.pd.kp);
    let (k1, k2) = (model.observer.k1(), model.observer.k2());
    // τ = −Kd ν̂ − RᵀKp η̂ + F_y ỹ + F_x x_f with ỹ = η − η̂.
    let (f_y, f_x) = match mode {
        CorrectorMode::Astatic => (*k_delta, SMatrix::<f64, 3, 6>::zeros()),
        CorrectorMode::Dynamical | CorrectorMode::Fixed => (coeffs.mu, model.structure.gamma),
        // `wave_filter`'s τ reads none of these states: realised on its own states by
        // `WaveFilter::linearise`; here, as `off`, the paper's loop with no corrector.
        CorrectorMode::Off | CorrectorMode::WaveFilter => (Matrix3::zeros(), SMatrix::<f64, 3, 6>::zeros()),
    };
    // Row blocks of dτ/d(ν, η, ν̂, η̂, x_f).
    let mut dtau = SMatrix::<f64, 3, 18>::zeros();
    dtau.fixed_view_mut::<3, 3>(0, 3).copy_from(&f_y);
    dtau.fixed_view_mut::<3, 3>(0, 6).copy_from(&(-kd));
    dtau.fixed_view_mut::<3, 3>(0, 9).copy_from(&(-rt * kp - f_y));
    dtau.fixed_view_mut::<3, 6>(0, 12).copy_from(&f_x);

    let mut a = SMatrix::<f64, 18, 18>::zeros();
    // ν' = M⁻¹(−Dν + τ)
    let mut row = v.m_inv * dtau;
    {
        let mut blk = row.fixed_view_mut::<3, 3>(0, 0);
        blk += -v.m_inv * v.d;
    }
    a.fixed_view_mut::<3, 18>(0, 0).copy_from(&row);
    // η' = R ν
    a.fixed_view_mut::<3, 3>(3, 0).copy_from(&r);
    // ν̂' = M⁻¹(−Dν̂ + τ + RᵀK1 ỹ)
    let mut row = v.m_inv * dtau;
    {
        let mut blk = row.fixed_view_mut::<3, 3>(0, 6);
        blk += -v.m_inv * v.d;
    }
    {
        let mut blk = row.fixed_view_mut::<3, 3>(0, 3);
        blk += v.m_inv * rt * k1;
    }
    {
        let mut blk = row.fixed_view_mut::<3, 3>(0, 9);
        blk += -v.m_inv * rt * k1;
    }
    a.fixed_view_mut::<3, 18>(6, 0).copy_from(&row);
    // η̂' = R ν̂ + K2 ỹ
    a.fixed_view_mut::<3, 3>(9, 6).copy_from(&r);
    a.fixed_view_mut::<3, 3>(9, 3).copy_from(&k2);
    a.fixed_view_mut::<3, 3>(9, 9).copy_from(&(-k2));
    // x_f' = α x_f + β ỹ
    a.fixed_view_mut::<6, 6>(12, 12).copy_from(&model.structure.alpha);
    a.fixed_view_mut::<6, 3>(12, 3).copy_from(&coeffs.beta);
    a.fixed_view_mut::<6, 3>(12, 9).copy_from(&(-coeffs.beta));
    (a, dtau)
}
