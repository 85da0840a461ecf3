//! Property tests over random but valid configurations: a run never panics; it either stays
//! finite or stops with a clean divergence error.

use dp_lab::sim::{Edit, ScenarioConfig, Schedule, Simulation};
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
                c.wave.schedule = Schedule::new(vec![(0.0, omega), (30.0, omega * 1.3)])?;
                c.wave.phase_continuous = cont;
                c.wave.noise = noise;
                c.wave.noise_hold = dt * 2.0;
                c.load.d0 = [dx, dy, dn];
                c.setpoints = Schedule::new(vec![(0.0, [sp, -sp, sp]), (40.0, [0.0, 0.0, 0.0])])?;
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
        let (lo, hi) = (c.estimator.w_lo, c.estimator.w_hi);
        let mut sim = Simulation::with_history(c, 64).expect("validated config builds");
        match sim.run(|s| {
            assert!(s.tau.iter().chain(s.eta.iter()).all(|x| x.is_finite()), "non-finite output at t = {}", s.t);
            assert!(s.omega_hat >= lo && s.omega_hat <= hi, "ω̂ = {} outside [{lo}, {hi}]", s.omega_hat);
        }) {
            Ok(()) => prop_assert!(sim.state().iter().all(|x| x.is_finite())),
            Err(e) => prop_assert!(e.to_string().contains("diverged")),
        }
    }

    #[test]
    fn arbitrary_set_values_never_panic(key in prop::sample::select(ScenarioConfig::keys()), value in ".{0,24}") {
        let mut sim = Simulation::with_history(ScenarioConfig::paper1(), 8).expect("sim");
        let before = sim.config().clone();
        let accepted = match sim.set(&key, &value) {
            Ok(()) => {
                prop_assert!(sim.config().validate().is_ok());
                true
            }
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(!msg.is_empty() && msg.chars().count() < 400, "{}", msg);
                prop_assert!(!msg.chars().any(|c| c.is_control()), "unescaped: {:?}", msg);
                prop_assert_eq!(sim.config(), &before);
                false
            }
        };
        // The next step runs on what was accepted (or on the unchanged configuration): it either
        // gives a finite sample at the next time or a clean divergence error.
        let t0 = sim.time();
        match sim.step() {
            Ok(s) => {
                prop_assert!(s.eta.iter().chain(s.tau.iter()).all(|x| x.is_finite()), "{}={}", key, value);
                prop_assert!(sim.time() > t0);
            }
            Err(e) => prop_assert!(accepted && e.to_string().contains("diverged"), "{}={}: {}", key, value, e),
        }
    }

    /// Several `--set`s are validated together: their order never changes the outcome, and no
    /// value, however hostile, panics.
    #[test]
    fn the_order_of_edits_does_not_matter(picks in prop::collection::vec((0usize..POOL.len(), 0usize..4), 1..6)) {
        let mut seen = std::collections::BTreeSet::new();
        let sets: Vec<(String, String)> = picks
            .into_iter()
            .filter(|(k, _)| seen.insert(*k))
            .map(|(k, v)| (POOL[k].0.to_string(), POOL[k].1[v].to_string()))
            .collect();
        let mut reversed = sets.clone();
        reversed.reverse();
        let layers = |sets: &[(String, String)]| {
            let edits = sets.iter().map(|(k, v)| Edit::parse(k, v)).collect::<Result<Vec<_>, _>>()?;
            ScenarioConfig::from_layers("paper1", &[], &edits)
        };
        let (a, b) = (layers(&sets), layers(&reversed));
        match (&a, &b) {
            (Ok(x), Ok(y)) => prop_assert_eq!(x, y),
            // A value that cannot be read is named by the first such option, as given; once all
            // of them read, validation runs once on the same configuration, so the error is the
            // same whatever the order.
            (Err(x), Err(y)) if parse_error(&sets).is_none() => prop_assert_eq!(x, y),
            (Err(x), Err(y)) => {
                let (first, first_reversed) = (parse_error(&sets), parse_error(&reversed));
                prop_assert_eq!(Some(x), first.as_ref());
                prop_assert_eq!(Some(y), first_reversed.as_ref());
            }
            _ => prop_assert!(false, "order changed the outcome: {:?} vs {:?}", a, b),
        }
    }

    /// `--config FILE` and `--set` options in any interleaving on the command line give what the
    /// equivalent file gives: the file without the keys a `--set` gives (or the schedule a single
    /// value stands for), plus those keys.
    #[test]
    fn config_and_set_interleavings_equal_the_equivalent_file(
        file_keys in prop::sample::subsequence((0..FILE_POOL.len()).collect::<Vec<_>>(), 0..=FILE_POOL.len()),
        set_keys in prop::sample::subsequence((0..SET_POOL.len()).collect::<Vec<_>>(), 0..=SET_POOL.len()),
        rotate in any::<prop::sample::Index>(),
        at in any::<prop::sample::Index>(),
    ) {
        let dir = tempfile::tempdir().expect("tmp");
        let lines = |keys: &[usize]| keys.iter().map(|&i| FILE_POOL[i]).collect::<Vec<_>>();
        let file = dir.path().join("my.toml");
        std::fs::write(&file, lines(&file_keys).join("\n")).expect("write");
        let mut sets: Vec<usize> = set_keys.clone();
        if !sets.is_empty() {
            let k = rotate.index(sets.len());
            sets.rotate_left(k);
        }
        // The command line: every --set, with --config FILE at any place among them.
        let mut args: Vec<String> = vec!["config".into()];
        let at = at.index(sets.len() + 1);
        for (n, &i) in sets.iter().enumerate() {
            if n == at {
                args.extend(["--config".into(), file.display().to_string()]);
            }
            args.extend(["--set".into(), format!("{}={}", SET_POOL[i].0, SET_POOL[i].1)]);
        }
        if at == sets.len() {
            args.extend(["--config".into(), file.display().to_string()]);
        }
        // The equivalent file.
        let overridden = |line: &&str| {
            let key = line.split('=').next().unwrap_or("").trim();
            set_keys.iter().any(|&i| SET_POOL[i].2.contains(&key))
        };
        let mut equivalent: Vec<String> =
            lines(&file_keys).into_iter().filter(|l| !overridden(l)).map(String::from).collect();
        equivalent.extend(set_keys.iter().map(|&i| SET_POOL[i].3.to_string()));
        let eq_file = dir.path().join("equivalent.toml");
        std::fs::write(&eq_file, equivalent.join("\n")).expect("write");
        let run = |args: &[String]| {
            std::process::Command::new(env!("CARGO_BIN_EXE_dp-sim")).args(args).output().expect("dp-sim")
        };
        let (a, b) = (run(&args), run(&["config".into(), "--config".into(), eq_file.display().to_string()]));
        prop_assert!(a.status.success(), "{:?}: {}", args, String::from_utf8_lossy(&a.stderr));
        prop_assert!(b.status.success(), "{:?}: {}", equivalent, String::from_utf8_lossy(&b.stderr));
        prop_assert_eq!(String::from_utf8_lossy(&a.stdout), String::from_utf8_lossy(&b.stdout), "{:?}", args);
    }
}

/// The error of the first value (in order) that cannot be read, if any.
fn parse_error(sets: &[(String, String)]) -> Option<dp_lab::sim::ConfigError> {
    sets.iter().find_map(|(k, v)| Edit::parse(k, v).err())
}

/// Lines of a scenario file (top-level dotted keys, so that any subset is a file).
const FILE_POOL: [&str; 7] = [
    "t_end = 30",
    "wave.schedule = [[0, 0.455], [10, 0.3]]",
    "setpoints = [[0, 1, 2, 3], [5, 4, 5, 6]]",
    "wave.noise = 0.1",
    "corrector.mode = \"off\"",
    "estimator.h = 3",
    "dt = 0.1",
];

/// `--set` options: key, value, the file keys each overrides (itself, or the schedule a single
/// value stands for), and the same as a line of a file.
const SET_POOL: [(&str, &str, &[&str], &str); 6] = [
    ("wave.omega", "0.3", &["wave.omega", "wave.schedule"], "wave.omega = 0.3"),
    ("setpoint", "10,20,30", &["setpoint", "setpoints"], "setpoint = [10, 20, 30]"),
    ("wave.noise", "0.2", &["wave.noise"], "wave.noise = 0.2"),
    ("t_end", "20", &["t_end"], "t_end = 20"),
    ("corrector.mode", "fixed", &["corrector.mode"], "corrector.mode = \"fixed\""),
    ("estimator.w_hi", "0.75", &["estimator.w_hi"], "estimator.w_hi = 0.75"),
];

/// Keys and values (valid and not) for the order property: pairs that only pass together are the
/// point (h = 3 needs w_hi·h < π; dt = 0.1 needs h and the noise hold to be multiples of it).
const POOL: [(&str, [&str; 4]); 10] = [
    ("estimator.h", ["3", "4", "4.01", "0"]),
    ("estimator.w_hi", ["0.9", "0.7", "1e308", "nan"]),
    ("estimator.w_lo", ["0.2", "0.8", "-1", "0.1"]),
    ("estimator.w_init", ["0.6", "0.85", "0.3", "x"]),
    ("dt", ["0.1", "0.05", "1e-9", "0.03"]),
    ("wave.noise_hold", ["0.1", "0.2", "0.15", "-1"]),
    ("wave.omega", ["0.3", "1e-320", "inf", "0.455"]),
    ("corrector.mode", ["off", "fixed", "sometimes", "switch"]),
    ("setpoints", ["[[0, 1, 2, 3]]", "[[0, 0, 0, 1e300]]", "[]", "[[0, 1, 2]]"]),
    ("t_end", ["500", "1e300", "\"long\"", "0.01"]),
];
