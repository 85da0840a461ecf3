//! Corrector tuning: the wave-to-thrust loop P(s) (18)–(20), the zero-thrust target
//! F* = −P2⁻¹P1 (21)–(23) and the per-channel solution for β, μ (27)–(33), spec §4, §6 and §7.
//!
//! ```text
//! τ = P1(s) ỹ + P2(s) τ_f,   P(s) = C (sI₆ − A)⁻¹ B + Dm = \[P1 P2\]                    (20), (22)
//! F(0) = K_Δ  and  F(jω0) = F*(ω0)                                                   (24), (16)
//! β_i = N_i⁻¹ [Re F*_i − K_Δ,i ; Im F*_i],  μ_i = K_Δ,i + γ_i α_i⁻¹ β_i                 (31), (32)
//! ```
//!
//! Every function here is pure and allocation-free; a singular or ill-conditioned system is an
//! error, never a NaN.

use nalgebra::{Complex, Matrix2, Matrix3, RowVector3, SMatrix};

use super::controller::PdGains;
use super::corrector::{CorrectorCoeffs, CorrectorStructure, resolvent_2x2};
use super::error::TuningError;
use super::frames::ned_from_body;
use super::observer::ObserverGains;
use super::vessel::Vessel;

/// Condition numbers above this are treated as singular: the result would carry too few correct
/// digits to be applied to the thrusters.
pub const MAX_CONDITION: f64 = 1e12;

type C64 = Complex<f64>;

fn c(x: f64) -> C64 {
    Complex::new(x, 0.0)
}

/// The controller-side loop (18)–(19) linearised at heading ψ_a, with inputs `[ỹ | τ_f]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveToThrust {
    /// A (6×6), states `(ν̂, e = η̂ − η*)` (erratum E7).
    pub a: SMatrix<f64, 6, 6>,
    /// B (6×6), columns `ỹ | τ_f` (errata E8, E9).
    pub b: SMatrix<f64, 6, 6>,
    /// C (3×6).
    pub c: SMatrix<f64, 3, 6>,
    /// The heading the loop is linearised at \[rad\].
    pub psi_a_rad: f64,
    /// The real matrices of the closed form of F* (spec §6) at ψ_a.
    closed: ClosedFormParts,
}

/// `M, D, Kd, RᵀKpR, RᵀK1, RᵀKpK2` at ψ_a: everything of the closed form of F* that does not
/// depend on ω, computed once per heading.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ClosedFormParts {
    m: Matrix3<f64>,
    d: Matrix3<f64>,
    kd: Matrix3<f64>,
    rt_kp_r: Matrix3<f64>,
    rt_k1: Matrix3<f64>,
    rt_kp_k2: Matrix3<f64>,
    /// Surge is decoupled from sway and yaw: M and D are zero, exactly, off their surge and
    /// sway–yaw blocks (the Northern Clipper's), so `jωM + D` and its inverse have those zeros.
    surge_decoupled: bool,
}

impl WaveToThrust {
    /// Builds A, B, C of (19) at heading ψ_a; `Dm = [0₃ I₃]` (erratum E10) is implicit.
    pub fn new(vessel: &Vessel, observer: &ObserverGains, pd: &PdGains, psi_a_rad: f64) -> Self {
        let r = ned_from_body(psi_a_rad);
        let rt = r.transpose();
        let mut a = SMatrix::<f64, 6, 6>::zeros();
        a.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-vessel.m_inv * (vessel.d + pd.kd)));
        a.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-vessel.m_inv * rt * pd.kp));
        a.fixed_view_mut::<3, 3>(3, 0).copy_from(&r);
        let mut b = SMatrix::<f64, 6, 6>::zeros();
        b.fixed_view_mut::<3, 3>(0, 0).copy_from(&(vessel.m_inv * rt * observer.k1()));
        b.fixed_view_mut::<3, 3>(0, 3).copy_from(&vessel.m_inv);
        b.fixed_view_mut::<3, 3>(3, 0).copy_from(&observer.k2());
        let mut cm = SMatrix::<f64, 3, 6>::zeros();
        cm.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-pd.kd));
        cm.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-rt * pd.kp));
        let closed = ClosedFormParts {
            m: vessel.m,
            d: vessel.d,
            kd: pd.kd,
            rt_kp_r: rt * pd.kp * r,
            rt_k1: rt * observer.k1(),
            rt_kp_k2: rt * pd.kp * observer.k2(),
            surge_decoupled: [vessel.m, vessel.d]
                .iter()
                .all(|a| OFF_BLOCK.iter().all(|&(i, j)| a[(i, j)] == 0.0)),
        };
        Self { a, b, c: cm, psi_a_rad, closed }
    }

    /// `(P1(jω), P2(jω))` of (20).
    pub fn p(&self, omega_rad_s: f64) -> Result<(Matrix3<C64>, Matrix3<C64>), TuningError> {
        let s = Complex::new(0.0, omega_rad_s);
        let si_a =
            SMatrix::<C64, 6, 6>::from_fn(
                |i, j| if i == j { s - self.a[(i, j)] } else { c(-self.a[(i, j)]) },
            );
        let x = si_a.lu().solve(&self.b.map(c)).ok_or(TuningError::SingularLoop { omega: omega_rad_s })?;
        let p = self.c.map(c) * x;
        let p1 = p.fixed_view::<3, 3>(0, 0).into_owned();
        let p2 = p.fixed_view::<3, 3>(0, 3).into_owned() + Matrix3::identity();
        Ok((p1, p2))
    }

    /// `F*(ω)` (23), the corrector value at jω that zeroes the wave thrust, by the closed form of
    /// spec §6: `F* = (Kd + RᵀKpR/(jω)) (jωM + D)⁻¹ RᵀK1 + RᵀKpK2/(jω)`. This is what the
    /// corrector is tuned with: one complex 3×3 inverse instead of the 6×6 complex LU with six
    /// right-hand sides of [`WaveToThrust::f_star_from_loop`] (which the tests hold it to, to 1e-12).
    #[cfg_attr(any(not(target_arch = "wasm32"), feature = "inline-stages"), inline)]
    pub fn f_star(&self, omega_rad_s: f64) -> Result<Matrix3<C64>, TuningError> {
        if !(omega_rad_s.is_finite() && omega_rad_s > 0.0) {
            return Err(TuningError::BadFrequency(omega_rad_s));
        }
        let k = &self.closed;
        let jw = Complex::new(0.0, omega_rad_s);
        let z = Matrix3::from_fn(|i, j| Complex::new(k.d[(i, j)], omega_rad_s * k.m[(i, j)]));
        let singular = |cond| TuningError::SingularImpedance { omega: omega_rad_s, cond };
        let (z_inv, conditioned) = if k.surge_decoupled {
            let z_inv = inverse_decoupled(&z).ok_or(singular(f64::INFINITY))?;
            (z_inv, bound_decoupled(&z) * bound_decoupled(&z_inv) < MAX_CONDITION * (1.0 - 1e-6))
        } else {
            let z_inv = z.try_inverse().ok_or(singular(f64::INFINITY))?;
            (z_inv, well_conditioned(&z, &z_inv))
        };
        if !conditioned {
            let cond = norm1(&z) * norm1(&z_inv);
            if !(cond.is_finite() && cond < MAX_CONDITION) {
                return Err(singular(cond));
            }
        }
        let inv_jw = jw.inv();
        let left = Matrix3::from_fn(|i, j| c(k.kd[(i, j)]) + inv_jw * k.rt_kp_r[(i, j)]);
        let left_z_inv =
            if k.surge_decoupled { mul_complex_decoupled(&left, &z_inv) } else { mul_complex(&left, &z_inv) };
        let f = mul_complex_real(&left_z_inv, &k.rt_k1) + k.rt_kp_k2.map(|x| inv_jw * x);
        if f.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
            Ok(f)
        } else {
            Err(TuningError::NonFinite { omega: omega_rad_s })
        }
    }

    /// `F*(ω) = −P2⁻¹(jω) P1(jω)` (23) from the loop P(s) itself, the paper's definition.
    pub fn f_star_from_loop(&self, omega_rad_s: f64) -> Result<Matrix3<C64>, TuningError> {
        if !(omega_rad_s.is_finite() && omega_rad_s > 0.0) {
            return Err(TuningError::BadFrequency(omega_rad_s));
        }
        let (p1, p2) = self.p(omega_rad_s)?;
        let singular = TuningError::SingularP2 { omega: omega_rad_s, cond: f64::INFINITY };
        let p2_inv = p2.try_inverse().ok_or(singular.clone())?;
        let cond = norm1(&p2) * norm1(&p2_inv);
        if !(cond.is_finite() && cond < MAX_CONDITION) {
            return Err(TuningError::SingularP2 { omega: omega_rad_s, cond });
        }
        Ok(-(p2_inv * p1))
    }
}

/// The independent closed form of F* (spec §6), used to check (23):
/// `F* = (Kd + RᵀKpR/(jω)) (jωM + D)⁻¹ RᵀK1 + RᵀKpK2/(jω)`.
pub fn f_star_closed_form(
    vessel: &Vessel,
    observer: &ObserverGains,
    pd: &PdGains,
    psi_a_rad: f64,
    omega_rad_s: f64,
) -> Option<Matrix3<C64>> {
    let jw = Complex::new(0.0, omega_rad_s);
    let r = ned_from_body(psi_a_rad).map(c);
    let rt = r.transpose();
    let inner = (vessel.m.map(c) * jw + vessel.d.map(c)).try_inverse()?;
    let kp = pd.kp.map(c);
    Some(
        (pd.kd.map(c) + rt * kp * r / jw) * inner * rt * observer.k1().map(c)
            + rt * kp * observer.k2().map(c) / jw,
    )
}

/// Solves (27)–(33) for β and μ so that `F(0) = K_Δ` and `F(jω0) = F*` in every output channel.
#[cfg_attr(any(not(target_arch = "wasm32"), feature = "inline-stages"), inline)]
pub fn tune(
    structure: &CorrectorStructure,
    k_delta: &Matrix3<f64>,
    f_star: &Matrix3<C64>,
    omega_rad_s: f64,
) -> Result<CorrectorCoeffs, TuningError> {
    if !(omega_rad_s.is_finite() && omega_rad_s > 0.0) {
        return Err(TuningError::BadFrequency(omega_rad_s));
    }
    let s = Complex::new(0.0, omega_rad_s);
    let mut beta = SMatrix::<f64, 6, 3>::zeros();
    let mut mu = Matrix3::zeros();
    for i in 0..3 {
        let alpha = &structure.alpha_i[i];
        let gamma = &structure.gamma_i[i];
        let g = resolvent_2x2(alpha, s);
        let (alpha_inv, gamma_alpha_inv) = structure.alpha_inv_i[i].ok_or(TuningError::SingularN {
            channel: i + 1,
            omega: omega_rad_s,
            cond: f64::INFINITY,
        })?;
        let re_g = g.map(|z| z.re);
        let im_g = g.map(|z| z.im);
        let top = gamma * (re_g + alpha_inv);
        let bottom = gamma * im_g;
        let n = Matrix2::new(top[0], top[1], bottom[0], bottom[1]);
        let det = n.determinant();
        let cond = n.norm_squared() / det.abs();
        if !(det != 0.0 && cond.is_finite() && cond < MAX_CONDITION) {
            return Err(TuningError::SingularN { channel: i + 1, omega: omega_rad_s, cond });
        }
        let n_inv = Matrix2::new(n[(1, 1)], -n[(0, 1)], -n[(1, 0)], n[(0, 0)]) / det;
        let k_row: RowVector3<f64> = k_delta.row(i).into_owned();
        let f_row = f_star.row(i);
        let rhs =
            SMatrix::<f64, 2, 3>::from_fn(|r, j| if r == 0 { f_row[j].re - k_row[j] } else { f_row[j].im });
        let beta_i = n_inv * rhs;
        let mu_i = k_row + gamma_alpha_inv * beta_i;
        beta.fixed_rows_mut::<2>(2 * i).copy_from(&beta_i);
        mu.row_mut(i).copy_from(&mu_i);
    }
    if !(beta.iter().all(|x| x.is_finite()) && mu.iter().all(|x| x.is_finite())) {
        return Err(TuningError::NonFinite { omega: omega_rad_s });
    }
    Ok(CorrectorCoeffs { beta, mu, omega_rad_s })
}

/// Tuning of the whole corrector at ω0: F*(ω0) from the loop, then (31)–(32).
#[cfg_attr(any(not(target_arch = "wasm32"), feature = "inline-stages"), inline)]
pub fn tune_at(
    wave_to_thrust: &WaveToThrust,
    structure: &CorrectorStructure,
    k_delta: &Matrix3<f64>,
    omega_rad_s: f64,
) -> Result<CorrectorCoeffs, TuningError> {
    let f_star = wave_to_thrust.f_star(omega_rad_s)?;
    tune(structure, k_delta, &f_star, omega_rad_s)
}

/// `A B` of complex 3×3 matrices, each entry summed over k = 0, 1, 2 in that order. Written out
/// because nalgebra's generic product runs complex entries through its gemm loop: F*'s two
/// products were a sixth of a re-tuned step's instructions.
fn mul_complex(a: &Matrix3<C64>, b: &Matrix3<C64>) -> Matrix3<C64> {
    Matrix3::from_fn(|i, j| a[(i, 0)] * b[(0, j)] + a[(i, 1)] * b[(1, j)] + a[(i, 2)] * b[(2, j)])
}

/// The entries that couple surge with sway and yaw.
const OFF_BLOCK: [(usize, usize); 4] = [(0, 1), (0, 2), (1, 0), (2, 0)];

/// The inverse of a complex 3×3 matrix that is zero at [`OFF_BLOCK`]: nalgebra's cofactor
/// formulas (`try_inverse`) with the products of those exact zeros left out, which adds or
/// subtracts nothing but zeros, so the same bits (`the_decoupled_forms_are_the_general_ones`
/// below) with five complex divisions instead of nine.
fn inverse_decoupled(z: &Matrix3<C64>) -> Option<Matrix3<C64>> {
    let (m11, m22, m23, m32, m33) = (z[(0, 0)], z[(1, 1)], z[(1, 2)], z[(2, 1)], z[(2, 2)]);
    let minor_m12_m23 = m22 * m33 - m32 * m23;
    let determinant = m11 * minor_m12_m23;
    if determinant.re == 0.0 && determinant.im == 0.0 {
        return None;
    }
    let o = c(0.0);
    #[rustfmt::skip]
    let inv = Matrix3::new(
        minor_m12_m23 / determinant, o, o,
        o, (m11 * m33) / determinant, -(m23 * m11) / determinant,
        o, -(m32 * m11) / determinant, (m11 * m22) / determinant,
    );
    Some(inv)
}

/// [`mul_complex`] with a right factor that is zero at [`OFF_BLOCK`], those terms left out.
fn mul_complex_decoupled(a: &Matrix3<C64>, b: &Matrix3<C64>) -> Matrix3<C64> {
    Matrix3::from_fn(|i, j| match j {
        0 => a[(i, 0)] * b[(0, 0)],
        _ => a[(i, 1)] * b[(1, j)] + a[(i, 2)] * b[(2, j)],
    })
}

/// `A B` of a complex and a real 3×3 matrix: the real and imaginary parts of A each times B
/// (half the multiplications of lifting B to complex entries).
fn mul_complex_real(a: &Matrix3<C64>, b: &Matrix3<f64>) -> Matrix3<C64> {
    Matrix3::from_fn(|i, j| {
        let (a0, a1, a2) = (a[(i, 0)], a[(i, 1)], a[(i, 2)]);
        let (b0, b1, b2) = (b[(0, j)], b[(1, j)], b[(2, j)]);
        Complex::new(a0.re * b0 + a1.re * b1 + a2.re * b2, a0.im * b0 + a1.im * b1 + a2.im * b2)
    })
}

/// Whether `norm1(a) · norm1(b)` is surely below [`MAX_CONDITION`], from `|re| + |im| ≥ |z|`
/// (no square roots, a tuning's eighteen): the bound holds within the rounding of a few
/// operations, so it is taken only a millionth below the limit, with every entry small enough
/// that its square cannot overflow. Otherwise the caller computes the condition number itself,
/// so the decision and the reported number are those of `norm1`.
fn well_conditioned(a: &Matrix3<C64>, b: &Matrix3<C64>) -> bool {
    l1_bound(a) * l1_bound(b) < MAX_CONDITION * (1.0 - 1e-6)
}

/// The bound of [`well_conditioned`] on one matrix: its norm from `|re| + |im|`, or ∞ if an entry
/// is too large to square.
fn l1_bound(m: &Matrix3<C64>) -> f64 {
    let small = m.iter().all(|z| z.re.abs() < 1e150 && z.im.abs() < 1e150);
    let norm = (0..3).map(|j| (0..3).map(|i| m[(i, j)].l1_norm()).sum::<f64>()).fold(0.0, f64::max);
    if small { norm } else { f64::INFINITY }
}

/// [`l1_bound`] of a matrix that is zero at [`OFF_BLOCK`]: the zeros add nothing to the sums.
fn bound_decoupled(m: &Matrix3<C64>) -> f64 {
    let entries = [(0, 0), (1, 1), (2, 1), (1, 2), (2, 2)].map(|ij| m[ij]);
    let small = entries.iter().all(|z| z.re.abs() < 1e150 && z.im.abs() < 1e150);
    let [m00, m11, m21, m12, m22] = entries.map(|z| z.l1_norm());
    let norm = [m00, m11 + m21, m12 + m22].into_iter().fold(0.0, f64::max);
    if small { norm } else { f64::INFINITY }
}

/// Maximum absolute column sum, with `|z| = √(re² + im²)`.
fn norm1(m: &Matrix3<C64>) -> f64 {
    (0..3).map(|j| (0..3).map(|i| m[(i, j)].norm_sqr().sqrt()).sum::<f64>()).fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(seed: f64) -> Matrix3<C64> {
        Matrix3::from_fn(|i, j| {
            let k = (3 * i + j) as f64 + seed;
            Complex::new(libm::sin(1.3 * k) * 10f64.powi((i as i32) - 1), libm::cos(0.7 * k * k))
        })
    }

    #[test]
    fn the_bound_without_roots_accepts_only_what_norm1_accepts() {
        let mut accepted = 0;
        for k in 0..4000 {
            let (a, b) = (sample(k as f64 * 0.37), sample(k as f64 * 0.91 + 5.0));
            // Scales around the limit: products of norms from 1e9 to 1e15.
            let b = b * Complex::new(10f64.powf(k as f64 / 4000.0 * 6.0 + 8.0), 0.0);
            let exact = norm1(&a) * norm1(&b);
            if well_conditioned(&a, &b) {
                accepted += 1;
                assert!(exact < MAX_CONDITION, "k = {k}: accepted at {exact:e}");
            }
            assert!(well_conditioned(&a, &b) || exact > 0.49 * MAX_CONDITION, "k = {k}: {exact:e} refused");
        }
        assert!(accepted > 1000, "{accepted}");
        let huge = Matrix3::from_element(Complex::new(1e160, 0.0));
        assert!(!well_conditioned(&huge, &Matrix3::from_element(Complex::new(1e-170, 0.0))));
    }

    /// Bit for bit: the decoupled inverse, product and bound against nalgebra's inverse, the
    /// general product and bound, on matrices with the zeros of [`OFF_BLOCK`].
    #[test]
    fn the_decoupled_forms_are_the_general_ones() {
        let same = |a: &Matrix3<C64>, b: &Matrix3<C64>| {
            a.iter()
                .zip(b.iter())
                .all(|(x, y)| x.re.to_bits() == y.re.to_bits() && x.im.to_bits() == y.im.to_bits())
        };
        for k in 0..500 {
            let mut z = sample(k as f64 * 0.61) * Complex::new(10f64.powi(k % 9 - 4), 0.0);
            for &(i, j) in &OFF_BLOCK {
                z[(i, j)] = c(0.0);
            }
            let general = z.try_inverse().expect("invertible");
            let decoupled = inverse_decoupled(&z).expect("invertible");
            assert!(general == decoupled, "k = {k}: {general} vs {decoupled}");
            assert!(same(&general.map(|x| x + c(0.0)), &decoupled.map(|x| x + c(0.0))), "k = {k}");
            assert_eq!(l1_bound(&z).to_bits(), bound_decoupled(&z).to_bits(), "k = {k}");
            assert_eq!(l1_bound(&general).to_bits(), bound_decoupled(&decoupled).to_bits(), "k = {k}");
            let a = sample(k as f64 * 0.29 + 7.0);
            assert!(same(&mul_complex(&a, &general), &mul_complex_decoupled(&a, &decoupled)), "k = {k}");
        }
        let mut singular = sample(1.0);
        singular[(0, 0)] = c(0.0);
        for &(i, j) in &OFF_BLOCK {
            singular[(i, j)] = c(0.0);
        }
        assert!(inverse_decoupled(&singular).is_none() && singular.try_inverse().is_none());
    }

    #[test]
    fn the_written_out_products_are_nalgebras() {
        for seed in [0.0, 0.5, 3.25] {
            let (a, b) = (sample(seed), sample(seed + 10.0));
            let real = b.map(|z| z.re - 2.0 * z.im);
            for (got, want) in [(mul_complex(&a, &b), a * b), (mul_complex_real(&a, &real), a * real.map(c))]
            {
                let scale = want.iter().map(|z| z.norm()).fold(0.0, f64::max);
                let err = (got - want).iter().map(|z| z.norm()).fold(0.0, f64::max);
                assert!(err <= 1e-15 * scale, "seed {seed}: {err:e} of {scale:e}");
            }
        }
    }
}
