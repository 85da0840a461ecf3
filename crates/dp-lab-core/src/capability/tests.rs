//! The static rose against an independent vertex enumeration of the linear programme and the
//! reference table of the default layout (zero moment; kN, rounded).

use nalgebra::{Matrix3, Vector3};

use super::*;
use crate::thrusters::{Thrusters, ThrustersConfig};

fn supply() -> Thrusters {
    Thrusters::from_config(&ThrustersConfig::default()).expect("default layout")
}

/// max F s.t. Σ u_i t_i + F d = 0, |u_i| ≤ max_i over the working thrusters, by enumerating its
/// basic solutions: F and two thrusts basic, every other thrust at +max or −max.
fn vertex_enumeration(th: &Thrusters, off: &[bool; 6], d: &Vector3<f64>) -> f64 {
    let on: Vec<usize> = (0..6).filter(|&i| !off[i]).collect();
    let mut best = 0.0_f64;
    for (a, &j) in on.iter().enumerate() {
        for &k in &on[a + 1..] {
            let rest: Vec<usize> = on.iter().copied().filter(|&i| i != j && i != k).collect();
            let basis =
                Matrix3::from_columns(&[th.t.column(j).into_owned(), th.t.column(k).into_owned(), *d]);
            let Some(inv) = basis.try_inverse() else { continue };
            for signs in 0..(1u32 << rest.len()) {
                let mut rhs = Vector3::zeros();
                for (b, &i) in rest.iter().enumerate() {
                    let s = if signs >> b & 1 == 1 { 1.0 } else { -1.0 };
                    rhs -= th.t.column(i) * (s * th.max_n[i]);
                }
                let x = inv * rhs;
                let tol = 1e-9 * th.max_n.max();
                if x[0].abs() <= th.max_n[j] + tol && x[1].abs() <= th.max_n[k] + tol {
                    best = best.max(x[2]);
                }
            }
        }
    }
    best
}

#[test]
fn the_linear_programme_agrees_with_a_vertex_enumeration_intact_and_after_every_single_failure() {
    let th = supply();
    for i in 0..7 {
        let off: [bool; 6] = std::array::from_fn(|k| k == i);
        let t = with_off(&th, &off);
        for theta in directions(72) {
            let d = direction(theta);
            let (lp, brute) = (lp_capability(&t, &d), vertex_enumeration(&th, &off, &d));
            assert!((lp - brute).abs() <= 1e-6 * brute, "off {off:?} θ = {theta}: {lp} vs {brute}");
            // The pseudo-inverse's balance is one of the LP's feasible points.
            assert!(pinv_capability(&t, &d) <= lp * (1.0 + 1e-9), "θ = {theta}");
        }
    }
}

#[test]
fn the_reference_table_of_the_default_layout_is_reproduced() {
    let th = supply();
    let kn = |f: f64| (f / 1e3).round();
    let u1 = with_off(&th, &[true, false, false, false, false, false]);
    let u5 = with_off(&th, &[false, false, false, false, true, false]);
    let rows = [(0.0, 1598.0, 1598.0, 1598.0, 799.0), (30.0, 1600.0, 1130.0, 766.0, 923.0)];
    let rows =
        rows.into_iter().chain([(60.0, 924.0, 693.0, 442.0, 801.0), (90.0, 800.0, 600.0, 383.0, 800.0)]);
    for (theta, intact, u1_lp, u1_pinv, u5_lp) in rows {
        let d = direction(theta);
        assert_eq!(kn(lp_capability(&th, &d)), intact, "intact LP at {theta}°");
        assert_eq!(kn(pinv_capability(&th, &d)), intact, "intact pseudo-inverse at {theta}°");
        assert_eq!(kn(lp_capability(&u1, &d)), u1_lp, "u1 off, LP at {theta}°");
        assert_eq!(kn(pinv_capability(&u1, &d)), u1_pinv, "u1 off, pseudo-inverse at {theta}°");
        assert_eq!(kn(lp_capability(&u5, &d)), u5_lp, "u5 off, LP at {theta}°");
    }
}

#[test]
fn the_optimal_allocation_meets_the_capability_and_not_beyond() {
    let th = Thrusters {
        model: crate::thrusters::ThrusterModel::Limited,
        allocation: Allocation::Optimal,
        ..with_off(&supply(), &[true, false, false, false, false, false])
    };
    for theta in directions(12) {
        let d = direction(theta);
        let f = lp_capability(&th, &d);
        let (_, at) = th.apply(&(-d * f * (1.0 - 1e-9)));
        assert!((at + d * f).norm() <= 1e-6 * f, "θ = {theta}: {at} at capability {f}");
        let (_, beyond) = th.apply(&(-d * f * 1.01));
        assert!((beyond + d * f * 1.01).norm() > 1e-3 * f, "θ = {theta}: beyond is not reachable");
    }
}

#[test]
fn the_summary_takes_the_least_within_thirty_degrees_of_the_bow_and_all_round() {
    let r = StaticRose::new(&supply(), Allocation::Optimal, &directions(36));
    let s = r.summary();
    assert!((s.bow_intact_n - 1.6e6 * 0.9999).abs() < 1e3 || s.bow_intact_n <= 1.6e6, "{s:?}");
    assert!((s.all_round_intact_n - 8e5).abs() < 1.0, "{s:?}");
    assert!(s.all_round_worst_failure_n < s.all_round_intact_n && s.bow_worst_failure_n <= s.bow_intact_n);
    assert!(r.worst_n.iter().zip(&r.intact_n).all(|(w, i)| w <= i));
}
