//! Property tests over random but valid configurations: a run never panics; it either stays
//! finite or stops with a clean divergence error.
#![cfg(not(target_arch = "wasm32"))]

use dp_lab::sim::{ScenarioConfig, Simulation};
use proptest::prelude::*;

fn config() -> impl Strategy<Value = ScenarioConfig> {
    (
        (prop_oneof![Just(0.02), Just(0.05), Just(0.1)], 1u64..=60, 0.2f64..5.0, 0.0f64..1.0),
        (0.05f64..2.0, 0.0f64..8.0, 0.0f64..3.0, 0.0f64..1.0),
        (0usize..5, 0usize..3, any::<bool>(), any::<bool>(), any::<bool>(), 0.001f64..2.0),
        (-1e6f64..1e6, -1e6f64..1e6, -1e8f64..1e8, any::<u32>(), -50.0f64..50.0, 0.05f64..1.5),
    )
        .prop_filter_map(
            "a valid configuration",
            |(
                (dt, h_steps, amp_xy, noise),
                (omega, amp_psi, switch, w_frac),
                (mode, retune, norm, pre, cont, gain),
                (dx, dy, dn, seed, sp, fixed),
            )| {
                let mut c = ScenarioConfig::paper1();
                c.t_end = 60.0;
                c.dt = dt;
                c.seed = u64::from(seed);
                c.estimator.h = h_steps as f64 * dt;
                c.estimator.w_lo = 0.1;
                c.estimator.w_hi = (0.95 * std::f64::consts::PI / c.estimator.h).min(3.0);
                c.estimator.w_init = c.estimator.w_lo + w_frac * (c.estimator.w_hi - c.estimator.w_lo);
                c.estimator.normalized = norm;
                c.estimator.prefilter = pre;
                c.estimator.gain = gain;
                c.wave.amplitude = [amp_xy, amp_xy * 0.5, amp_psi];
                c.wave.schedule = vec![[0.0, omega], [30.0, omega * 1.3]];
                c.wave.phase_continuous = cont;
                c.wave.noise = noise;
                c.wave.noise_hold = dt * 2.0;
                c.load.d0 = [dx, dy, dn];
                c.setpoints = vec![[0.0, sp, -sp, sp], [40.0, 0.0, 0.0, 0.0]];
                c.corrector.switch_time = switch * 10.0;
                c.corrector.fixed_omega = fixed;
                c.corrector.mode = ["switch", "astatic", "dynamical", "off", "fixed"][mode].parse_mode();
                c.corrector.retune = ["every_step", "threshold", "fixed"][retune].parse_retune();
                c.validate().ok().map(|()| c)
            },
        )
}

trait ParseEnum {
    fn parse_mode(&self) -> dp_lab::sim::scenario::ModeSetting;
    fn parse_retune(&self) -> dp_lab::sim::scenario::RetunePolicy;
}

impl ParseEnum for str {
    fn parse_mode(&self) -> dp_lab::sim::scenario::ModeSetting {
        ScenarioConfig::paper1().with_set("corrector.mode", self).expect("mode").corrector.mode
    }
    fn parse_retune(&self) -> dp_lab::sim::scenario::RetunePolicy {
        ScenarioConfig::paper1().with_set("corrector.retune", self).expect("policy").corrector.retune
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn any_valid_config_runs_finite_or_stops_cleanly(c in config()) {
        let mut sim = Simulation::with_history(c, 64).expect("validated config builds");
        match sim.run(|s| {
            assert!(s.tau.iter().chain(s.eta.iter()).all(|x| x.is_finite()), "non-finite output at t = {}", s.t);
            assert!(s.omega_hat.is_finite());
        }) {
            Ok(()) => prop_assert!(sim.state().iter().all(|x| x.is_finite())),
            Err(e) => prop_assert!(e.to_string().contains("diverged")),
        }
    }

    #[test]
    fn arbitrary_set_values_never_panic(key in prop::sample::select(ScenarioConfig::keys()), value in ".{0,24}") {
        let mut sim = Simulation::with_history(ScenarioConfig::paper1(), 8).expect("sim");
        let before = sim.config().clone();
        match sim.set(&key, &value) {
            Ok(()) => prop_assert!(sim.config().validate().is_ok()),
            Err(e) => {
                prop_assert!(!e.to_string().is_empty());
                prop_assert_eq!(sim.config(), &before);
            }
        }
        let _ = sim.step();
    }
}
