//! The active-set solver against an enumeration of every active set, computed with a different
//! pseudo-inverse (nalgebra's SVD of the free columns), on random demands, for the intact layout
//! and after every single failure (off and stuck).

use nalgebra::{DMatrix, DVector, Vector3};

use super::*;
use crate::thrusters::{Thrusters, ThrustersConfig};

fn problem(weights: [f64; 6], fixed: &[(usize, f64)]) -> Problem {
    let th =
        Thrusters::from_config(&ThrustersConfig { weights, ..ThrustersConfig::default() }).expect("layout");
    let mut lo = -th.max_n;
    let mut hi = th.max_n;
    for &(i, v) in fixed {
        lo[i] = v;
        hi[i] = v;
    }
    let lever = (0..6).map(|i| th.x_m[i].powi(2) + th.y_m[i].powi(2)).sum::<f64>() / 6.0;
    Problem::new(th.t, Thrusts::from(weights), lo, hi, lever)
}

/// (‖T u − τ‖²_Q, Σ w u²).
fn objectives(p: &Problem, u: &Thrusts, tau: &Vector3<f64>) -> (f64, f64) {
    let r = p.t * u - tau;
    (r.component_mul(&r).dot(&p.q), (0..6).map(|i| p.w[i] * u[i] * u[i]).sum())
}

/// Every assignment of lower / upper / free to the thrusts that are not fixed; the free ones
/// from the SVD pseudo-inverse of `Q^½ T_F W_F^{-½}`; the feasible candidate with the least
/// residual, then the least cost.
fn brute_force(p: &Problem, tau: &Vector3<f64>) -> Thrusts {
    let mut best: Option<(f64, f64, Thrusts)> = None;
    let sq = p.q.map(f64::sqrt);
    for code in 0..3usize.pow(6) {
        let mut u = Thrusts::zeros();
        let mut free = Vec::new();
        let mut c = *tau;
        let mut k = code;
        for i in 0..6 {
            let choice = k % 3;
            k /= 3;
            if p.lo[i] == p.hi[i] {
                if choice != 0 {
                    break;
                }
                u[i] = p.lo[i];
            } else if choice == 2 {
                free.push(i);
                continue;
            } else {
                u[i] = if choice == 0 { p.lo[i] } else { p.hi[i] };
            }
            c -= p.t.column(i) * u[i];
        }
        if k != 0 || (0..6).any(|i| p.lo[i] == p.hi[i] && !(code / 3usize.pow(i as u32)).is_multiple_of(3)) {
            continue;
        }
        if !free.is_empty() {
            let a = DMatrix::from_fn(3, free.len(), |r, j| sq[r] * p.t[(r, free[j])] / p.w[free[j]].sqrt());
            let x = a.pseudo_inverse(1e-12).expect("svd") * DVector::from_fn(3, |r, _| sq[r] * c[r]);
            for (j, &i) in free.iter().enumerate() {
                u[i] = x[j] / p.w[i].sqrt();
            }
        }
        let tol = 1e-9 * p.hi.abs().max();
        if (0..6).any(|i| u[i] < p.lo[i] - tol || u[i] > p.hi[i] + tol) {
            continue;
        }
        let (r, cost) = objectives(p, &u, tau);
        let better = match &best {
            None => true,
            Some((br, bc, _)) => {
                let rtol = 1e-9 * (br.abs() + 1.0) + 1e-12 * tau.component_mul(tau).dot(&p.q);
                r < br - rtol || (r <= br + rtol && cost < *bc)
            }
        };
        if better {
            best = Some((r, cost, u));
        }
    }
    best.expect("u = bounds is always a candidate").2
}

fn check(p: &Problem, seed: &mut crate::rng::SplitMix64, n: usize, scale: f64) -> usize {
    let mut unreachable = 0;
    for _ in 0..n {
        let tau = Vector3::new(
            seed.next_symmetric() * scale,
            seed.next_symmetric() * scale,
            seed.next_symmetric() * scale * 40.0,
        );
        let u = p.solve(&tau);
        let b = brute_force(p, &tau);
        let max = p.hi.abs().max();
        assert!((u - b).amax() <= 1e-6 * max, "τ = {tau}: active set {u} vs enumeration {b}");
        assert!((0..6).all(|i| u[i] >= p.lo[i] && u[i] <= p.hi[i]), "{u} within the bounds");
        if objectives(p, &b, &tau).0 > 1e-6 * tau.component_mul(&tau).dot(&p.q) {
            unreachable += 1;
        }
    }
    unreachable
}

#[test]
fn the_active_set_agrees_with_the_enumeration_intact_and_after_every_single_failure() {
    let mut seed = crate::rng::SplitMix64::new(3);
    let mut unreachable = 0;
    for weights in [[1.0; 6], [1.0, 2.0, 3.0, 0.5, 4.0, 0.25]] {
        unreachable += check(&problem(weights, &[]), &mut seed, 150, 1.2e6);
        for i in 0..6 {
            let max = if i < 4 { 2e5 } else { 7.99e5 };
            unreachable += check(&problem(weights, &[(i, 0.0)]), &mut seed, 40, 1.2e6);
            unreachable += check(&problem(weights, &[(i, max)]), &mut seed, 25, 1.2e6);
        }
    }
    assert!(unreachable > 200, "both kinds of demand were met ({unreachable} unreachable)");
}

#[test]
fn a_reachable_demand_is_met_exactly_and_inside_the_bounds_it_is_the_pseudo_inverse() {
    let th = Thrusters::from_config(&ThrustersConfig::default()).expect("layout");
    let p = problem([1.0; 6], &[]);
    let tau = Vector3::new(2e5, -1e5, 3e6);
    let u = p.solve(&tau);
    assert!((p.t * u - tau).norm() <= 1e-9 * tau.norm());
    assert!((u - th.allocate(&tau)).amax() <= 1e-6, "{u} vs {}", th.allocate(&tau));
}

#[test]
fn a_rank_deficient_remainder_loses_surge_by_name_and_gives_the_closest_tau() {
    // Both mains off: no thruster pushes along x.
    let p = problem([1.0; 6], &[(4, 0.0), (5, 0.0)]);
    let (_, lost) = remainder_pinv(&p, &p.initial_bounds());
    assert_eq!(lost, [true, false, false]);
    let u = p.solve(&Vector3::new(3e5, 1e5, 0.0));
    let tau = p.t * u;
    assert!(tau.x.abs() < 1e-6 && (tau.y - 1e5).abs() < 1e-6 && tau.z.abs() < 1e-3, "{tau}");
}
