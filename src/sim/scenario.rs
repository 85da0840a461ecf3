//! Scenarios: the configuration of a run as serde structs (TOML in files), its validation, the
//! paper presets of spec §13, and the dotted-key vocabulary shared by the CLI's `--set`, the GUI
//! and the browser API (`wave.omega`, `corrector.mode`, …).
//!
//! Units: SI, except that **angles are in degrees** here (the heading wave amplitude and the heading
//! set-points); the simulation converts them to radians.

use serde::{Deserialize, Serialize};

use super::controller::{PAPER_KD, PAPER_KP};
use super::corrector::{CorrectorMode, PAPER_ALPHA, PAPER_GAMMA};
use super::error::ConfigError;
use super::observer::{PAPER_K1, PAPER_K2};
use super::vessel::{NORTHERN_CLIPPER_D, NORTHERN_CLIPPER_M};

/// Which corrector drives the thrusters; `Switch` is the paper's astatic-then-dynamical run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModeSetting {
    /// Astatic (58) before `corrector.switch_time`, dynamical afterwards (paper, §5).
    Switch,
    /// Always astatic.
    Astatic,
    /// Always dynamical.
    Dynamical,
    /// Always off.
    Off,
    /// Always the fixed notch at `corrector.fixed_omega`.
    Fixed,
}

impl ModeSetting {
    /// The mode active at time t.
    pub fn at(self, t_s: f64, switch_time_s: f64) -> CorrectorMode {
        match self {
            ModeSetting::Switch if t_s < switch_time_s => CorrectorMode::Astatic,
            ModeSetting::Switch => CorrectorMode::Dynamical,
            ModeSetting::Astatic => CorrectorMode::Astatic,
            ModeSetting::Dynamical => CorrectorMode::Dynamical,
            ModeSetting::Off => CorrectorMode::Off,
            ModeSetting::Fixed => CorrectorMode::Fixed,
        }
    }
}

impl From<CorrectorMode> for ModeSetting {
    fn from(m: CorrectorMode) -> Self {
        match m {
            CorrectorMode::Astatic => ModeSetting::Astatic,
            CorrectorMode::Dynamical => ModeSetting::Dynamical,
            CorrectorMode::Off => ModeSetting::Off,
            CorrectorMode::Fixed => ModeSetting::Fixed,
        }
    }
}

/// When the dynamical corrector is re-tuned (spec §10).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RetunePolicy {
    /// From ω̂ at every step.
    EveryStep,
    /// When |ω̂ − ω_tuned| exceeds `corrector.retune_threshold` or the set-point changes.
    Threshold,
    /// An oracle: tuned to the true wave frequency whenever it changes.
    Fixed,
}

/// The heading ψ_a at which the loop P(s) is linearised for the tuning (spec §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PsiA {
    /// ψ_a = ψ*, the operating point (default).
    Setpoint,
    /// ψ_a = y₃, the measured heading at the time of tuning.
    Measured,
}

/// The vessel model (1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VesselConfig {
    /// M \[kg, kg·m, kg·m²\], symmetric positive definite.
    pub mass: [[f64; 3]; 3],
    /// D \[N·s/m …\], with D + Dᵀ positive definite.
    pub damping: [[f64; 3]; 3],
}

/// The observer gains of (5), diagonals.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObserverConfig {
    /// diag K1 \[N/m, N/m, N·m/rad\], > 0.
    pub k1: [f64; 3],
    /// diag K2 \[1/s\], > 0.
    pub k2: [f64; 3],
}

/// The PD law (7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerConfig {
    /// Kd, symmetric positive definite.
    pub kd: [[f64; 3]; 3],
    /// Kp, symmetric positive definite.
    pub kp: [[f64; 3]; 3],
}

/// The wave disturbance η_w (57), (59).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaveConfig {
    /// Amplitudes A (x \[m\], y \[m\], ψ \[deg\]), ≥ 0.
    pub amplitude: [f64; 3],
    /// Rows `[t_start s, ω rad/s]`, strictly increasing in time. `--set wave.omega=W` makes it `[[0, W]]`.
    pub schedule: Vec<[f64; 2]>,
    /// Keep the phase continuous when ω changes (otherwise `A sin(ω_new t)`, the paper's jump).
    pub phase_continuous: bool,
    /// Noise level: δ_i uniform in \[−noise·A_i, noise·A_i\], ≥ 0.
    pub noise: f64,
    /// Time a noise sample is held \[s\], a positive multiple of dt.
    pub noise_hold: f64,
}

/// A slowly varying load d (1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadConfig {
    /// Constant load d0 \[N, N, N·m\] (current, wind).
    pub d0: [f64; 3],
}

/// The corrector (7), its mode and tuning policy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CorrectorConfig {
    /// Mode, or `switch` for the paper's astatic → dynamical run.
    pub mode: ModeSetting,
    /// Time of the switch in `switch` mode \[s\].
    pub switch_time: f64,
    /// Notch frequency of the `fixed` mode \[rad/s\].
    pub fixed_omega: f64,
    /// Re-tuning policy of the dynamical corrector.
    pub retune: RetunePolicy,
    /// Threshold of the `threshold` policy \[rad/s\].
    pub retune_threshold: f64,
    /// Heading of the linearisation used by the tuning.
    pub psi_a: PsiA,
    /// α_i (2×2 Hurwitz, rows), per channel.
    pub alpha: [[[f64; 2]; 2]; 3],
    /// γ_i (1×2), per channel; (α_i, γ_i) observable.
    pub gamma: [[f64; 2]; 3],
}

/// The frequency estimator (37)–(51).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EstimatorConfig {
    /// Delay h \[s\], a multiple of dt, with ω̄h < π.
    pub h: f64,
    /// Gradient gain K (> 0).
    pub gain: f64,
    /// ω̲ \[rad/s\], 0 < ω̲ < ω̄.
    pub w_lo: f64,
    /// ω̄ \[rad/s\].
    pub w_hi: f64,
    /// ω̂(0) \[rad/s\], within \[ω̲, ω̄\].
    pub w_init: f64,
    /// Power-normalised gradient (true) or the paper's raw gradient (44).
    pub normalized: bool,
    /// Time constant of the power estimate \[s\] (> 0).
    pub tp: f64,
    /// Regularisation ε (≥ 0).
    pub eps: f64,
    /// Band-pass pre-filter on ỹ.
    pub prefilter: bool,
    /// Damping ζ of the pre-filter (> 0).
    pub prefilter_zeta: f64,
    /// Channels of ỹ used (x, y, ψ); at least one.
    pub channels: [bool; 3],
}

/// Everything a run needs (spec §13). Build one with [`ScenarioConfig::preset`] or from TOML.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioConfig {
    /// Name, for display.
    pub name: String,
    /// Duration of a headless run \[s\].
    pub t_end: f64,
    /// Fixed step of RK4 and of the estimator \[s\].
    pub dt: f64,
    /// Seed of the measurement noise.
    pub seed: u64,
    /// Rows `[t s, x m, y m, ψ deg]`, strictly increasing in time.
    pub setpoints: Vec<[f64; 4]>,
    /// The vessel.
    pub vessel: VesselConfig,
    /// The observer.
    pub observer: ObserverConfig,
    /// The PD law.
    pub controller: ControllerConfig,
    /// The wave.
    pub wave: WaveConfig,
    /// The slowly varying load.
    pub load: LoadConfig,
    /// The corrector.
    pub corrector: CorrectorConfig,
    /// The frequency estimator.
    pub estimator: EstimatorConfig,
}

/// Names of the presets.
pub const PRESETS: [&str; 2] = ["paper1", "paper2"];

/// The force-equivalent motion amplitude `A_i = F_i/(ω0² M_ii)` of spec §10 (erratum E22), with the
/// heading in degrees.
pub fn force_equivalent_amplitude(force: [f64; 3], omega0: f64) -> [f64; 3] {
    let a = |i: usize| force[i] / (omega0 * omega0 * NORTHERN_CLIPPER_M[i][i]);
    [a(0), a(1), a(2).to_degrees()]
}

impl ScenarioConfig {
    /// `paper1`: constant ω = 0.455 rad/s, no noise, switch at 200 s (spec §13).
    pub fn paper1() -> Self {
        Self {
            name: "paper1".into(),
            t_end: 1000.0,
            dt: 0.05,
            seed: 1,
            setpoints: vec![[0.0, 10.0, 20.0, 30.0], [500.0, 30.0, 30.0, 15.0]],
            vessel: VesselConfig { mass: NORTHERN_CLIPPER_M, damping: NORTHERN_CLIPPER_D },
            observer: ObserverConfig { k1: PAPER_K1, k2: PAPER_K2 },
            controller: ControllerConfig { kd: PAPER_KD, kp: PAPER_KP },
            wave: WaveConfig {
                amplitude: force_equivalent_amplitude([3e6, 3e6, 2e7], 0.455),
                schedule: vec![[0.0, 0.455]],
                phase_continuous: false,
                noise: 0.0,
                noise_hold: 0.1,
            },
            load: LoadConfig { d0: [0.0; 3] },
            corrector: CorrectorConfig {
                mode: ModeSetting::Switch,
                switch_time: 200.0,
                fixed_omega: 0.455,
                retune: RetunePolicy::EveryStep,
                retune_threshold: 1e-4,
                psi_a: PsiA::Setpoint,
                alpha: PAPER_ALPHA,
                gamma: PAPER_GAMMA,
            },
            estimator: EstimatorConfig {
                h: 4.0,
                gain: 0.1,
                w_lo: 0.2,
                w_hi: 0.7,
                w_init: 0.6,
                normalized: true,
                tp: 15.0,
                eps: 1e-12,
                prefilter: false,
                prefilter_zeta: 0.5,
                channels: [true; 3],
            },
        }
    }

    /// `paper2`: ω = 0.455 → 0.3 at 300 s (phase jump), sway force 5e6 N, 20 % uniform noise held
    /// 0.1 s, seed 1 (spec §13).
    pub fn paper2() -> Self {
        let mut c = Self::paper1();
        c.name = "paper2".into();
        c.wave.amplitude = force_equivalent_amplitude([3e6, 5e6, 2e7], 0.455);
        c.wave.schedule = vec![[0.0, 0.455], [300.0, 0.3]];
        c.wave.noise = 0.2;
        c
    }

    /// A preset by name (`paper1`, `paper2`).
    pub fn preset(name: &str) -> Result<Self, ConfigError> {
        match name {
            "paper1" => Ok(Self::paper1()),
            "paper2" => Ok(Self::paper2()),
            other => Err(ConfigError::UnknownPreset(other.to_string())),
        }
    }

    /// Reads and validates a TOML scenario.
    pub fn from_toml(text: &str) -> Result<Self, ConfigError> {
        let c: Self = toml::from_str(text).map_err(|e| ConfigError::Parse(e.message().to_string()))?;
        c.validate()?;
        Ok(c)
    }

    /// This scenario with a (possibly partial) TOML file laid over it: the file's keys replace
    /// this scenario's, the others stay. Unknown keys are errors.
    pub fn overlay_toml(&self, text: &str) -> Result<Self, ConfigError> {
        let overlay: toml::Table =
            toml::from_str(text).map_err(|e| ConfigError::Parse(e.message().to_string()))?;
        let mut root = self.as_value();
        merge(&mut root, toml::Value::Table(overlay));
        let c: Self =
            root.try_into().map_err(|e: toml::de::Error| ConfigError::Parse(e.message().to_string()))?;
        c.validate()?;
        Ok(c)
    }

    /// The full TOML of this scenario, for a user to copy and edit.
    pub fn to_toml(&self) -> String {
        // Every field is a plain number, bool, string or array: serialisation cannot fail.
        toml::to_string(self).unwrap_or_else(|e| format!("# cannot serialise: {e}\n"))
    }

    /// The number of fixed steps in a headless run, `round(t_end/dt)`.
    pub fn steps(&self) -> u64 {
        (self.t_end / self.dt).round() as u64
    }

    /// Checks every rule; the error names the first field that breaks one.
    pub fn validate(&self) -> Result<(), ConfigError> {
        check_finite(&self.as_value(), "")?;
        let rule = |ok: bool, field: &str, rule: &str, value: &dyn std::fmt::Debug| {
            if ok { Ok(()) } else { Err(ConfigError::invalid(field, rule, value)) }
        };
        rule(self.dt > 0.0, "dt", "must be > 0 s", &self.dt)?;
        rule(self.dt <= 1.0, "dt", "must be ≤ 1 s (the fastest closed-loop pole is −1.1 1/s)", &self.dt)?;
        rule(self.t_end >= self.dt, "t_end", "must be ≥ dt", &self.t_end)?;
        rule(self.t_end <= 1e7, "t_end", "must be ≤ 1e7 s", &self.t_end)?;
        rule(self.seed <= i64::MAX as u64, "seed", "must be ≤ 9223372036854775807", &self.seed)?;

        rule(
            !self.setpoints.is_empty(),
            "setpoints",
            "needs at least one row [t, x, y, psi_deg]",
            &self.setpoints,
        )?;
        rule(self.setpoints[0][0] >= 0.0, "setpoints", "times must be ≥ 0", &self.setpoints[0][0])?;
        for w in self.setpoints.windows(2) {
            rule(w[1][0] > w[0][0], "setpoints", "times must be strictly increasing", &[w[0][0], w[1][0]])?;
        }

        positive_definite(&self.vessel.mass, "vessel.mass", true)?;
        let d = self.vessel.damping;
        let d_sym: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| d[i][j] + d[j][i]));
        positive_definite(&d_sym, "vessel.damping", false)
            .map_err(|_| ConfigError::invalid("vessel.damping", "D + Dᵀ must be positive definite", d))?;
        for (name, k) in [("observer.k1", self.observer.k1), ("observer.k2", self.observer.k2)] {
            rule(k.iter().all(|&x| x > 0.0), name, "diagonal gains must be > 0", &k)?;
        }
        positive_definite(&self.controller.kd, "controller.kd", true)?;
        positive_definite(&self.controller.kp, "controller.kp", true)?;

        let w = &self.wave;
        rule(
            w.amplitude.iter().all(|&a| a >= 0.0),
            "wave.amplitude",
            "amplitudes must be ≥ 0",
            &w.amplitude,
        )?;
        rule(
            w.amplitude[2] < 90.0,
            "wave.amplitude",
            "the heading amplitude must be < 90 deg",
            &w.amplitude[2],
        )?;
        rule(!w.schedule.is_empty(), "wave.schedule", "needs at least one row [t, omega]", &w.schedule)?;
        rule(w.schedule[0][0] >= 0.0, "wave.schedule", "times must be ≥ 0", &w.schedule[0][0])?;
        for row in &w.schedule {
            rule(row[1] > 0.0 && row[1] <= 10.0, "wave.schedule", "omega must be in (0, 10] rad/s", &row[1])?;
        }
        for p in w.schedule.windows(2) {
            rule(
                p[1][0] > p[0][0],
                "wave.schedule",
                "times must be strictly increasing",
                &[p[0][0], p[1][0]],
            )?;
        }
        rule(w.noise >= 0.0, "wave.noise", "must be ≥ 0 (a fraction of the amplitude)", &w.noise)?;
        rule(w.noise <= 10.0, "wave.noise", "must be ≤ 10 (1000 % of the amplitude)", &w.noise)?;
        rule(
            multiple_of(w.noise_hold, self.dt).is_some(),
            "wave.noise_hold",
            "must be a positive multiple of dt",
            &w.noise_hold,
        )?;

        let c = &self.corrector;
        rule(c.switch_time >= 0.0, "corrector.switch_time", "must be ≥ 0 s", &c.switch_time)?;
        rule(c.fixed_omega > 0.0, "corrector.fixed_omega", "must be > 0 rad/s", &c.fixed_omega)?;
        rule(
            c.retune_threshold >= 0.0,
            "corrector.retune_threshold",
            "must be ≥ 0 rad/s",
            &c.retune_threshold,
        )?;
        for i in 0..3 {
            let a = c.alpha[i];
            let (tr, det) = (a[0][0] + a[1][1], a[0][0] * a[1][1] - a[0][1] * a[1][0]);
            rule(
                tr < 0.0 && det > 0.0,
                &format!("corrector.alpha[{i}]"),
                "must be Hurwitz (trace < 0, det > 0)",
                &a,
            )?;
            let g = c.gamma[i];
            let ga = [g[0] * a[0][0] + g[1] * a[1][0], g[0] * a[0][1] + g[1] * a[1][1]];
            let obs = g[0] * ga[1] - g[1] * ga[0];
            rule(obs != 0.0, &format!("corrector.gamma[{i}]"), "(alpha_i, gamma_i) must be observable", &g)?;
        }

        let e = &self.estimator;
        rule(e.w_lo > 0.0, "estimator.w_lo", "must be > 0 rad/s", &e.w_lo)?;
        rule(e.w_lo < e.w_hi, "estimator.w_lo", "must be < estimator.w_hi", &[e.w_lo, e.w_hi])?;
        rule(e.h > 0.0, "estimator.h", "must be > 0 s", &e.h)?;
        rule(
            multiple_of(e.h, self.dt).is_some(),
            "estimator.h",
            "must be a multiple of dt",
            &[e.h, self.dt],
        )?;
        rule(
            e.w_hi * e.h < std::f64::consts::PI,
            "estimator.w_hi",
            "w_hi·h must be < π (arccos must stay a bijection)",
            &(e.w_hi * e.h),
        )?;
        rule(
            e.w_init >= e.w_lo && e.w_init <= e.w_hi,
            "estimator.w_init",
            "must lie in [w_lo, w_hi]",
            &e.w_init,
        )?;
        rule(e.gain > 0.0, "estimator.gain", "must be > 0", &e.gain)?;
        rule(e.tp > 0.0, "estimator.tp", "must be > 0 s", &e.tp)?;
        rule(e.eps >= 0.0, "estimator.eps", "must be ≥ 0", &e.eps)?;
        rule(e.prefilter_zeta > 0.0, "estimator.prefilter_zeta", "must be > 0", &e.prefilter_zeta)?;
        rule(
            e.channels.iter().any(|&c| c),
            "estimator.channels",
            "at least one channel must be used",
            &e.channels,
        )?;
        Ok(())
    }

    fn as_value(&self) -> toml::Value {
        toml::Value::try_from(self).unwrap_or(toml::Value::Table(toml::Table::new()))
    }

    /// Every key that [`ScenarioConfig::with_set`] accepts.
    pub fn keys() -> Vec<String> {
        let mut keys = Vec::new();
        if let toml::Value::Table(t) = Self::paper1().as_value() {
            collect_keys(&t, "", &mut keys);
        }
        keys.push("wave.omega".into());
        keys.sort();
        keys
    }

    /// This configuration with one dotted key set from text, validated. Values are TOML
    /// (`0.3`, `true`, `off`, `[1, 2, 3]` or `1,2,3`, `[[0, 0.455], [300, 0.3]]`).
    pub fn with_set(&self, key: &str, value: &str) -> Result<Self, ConfigError> {
        let bad = |reason: &str| ConfigError::BadValue {
            key: key.into(),
            value: value.into(),
            reason: reason.into(),
        };
        let mut root = self.as_value();
        let (path, parsed): (&str, toml::Value) = if key == "wave.omega" {
            let w: f64 = value.trim().parse().map_err(|_| bad("expected a number [rad/s]"))?;
            ("wave.schedule", toml::Value::Array(vec![toml::Value::Array(vec![0.0.into(), w.into()])]))
        } else {
            let template = lookup(&root, key).ok_or_else(|| ConfigError::UnknownKey {
                key: key.into(),
                allowed: Self::keys().join(", "),
            })?;
            let v = parse_like(template, value)
                .ok_or_else(|| bad(&format!("expected {}", describe(template))))?;
            (key, v)
        };
        let slot = lookup_mut(&mut root, path).ok_or_else(|| bad("no such key"))?;
        *slot = parsed;
        let next: Self = root.try_into().map_err(|e: toml::de::Error| bad(e.message()))?;
        next.validate()?;
        Ok(next)
    }

    /// The value of one dotted key, as TOML text.
    pub fn get(&self, key: &str) -> Result<String, ConfigError> {
        if key == "wave.omega" {
            return Ok(self.wave.schedule.last().map_or(0.0, |r| r[1]).to_string());
        }
        let root = self.as_value();
        lookup(&root, key)
            .map(|v| v.to_string())
            .ok_or_else(|| ConfigError::UnknownKey { key: key.into(), allowed: Self::keys().join(", ") })
    }
}

/// `Some(n)` if `value = n·dt` for an integer n ≥ 1 (to 1e-9 relative).
pub fn multiple_of(value: f64, dt: f64) -> Option<u64> {
    if !(value > 0.0 && dt > 0.0) {
        return None;
    }
    let n = (value / dt).round();
    (n >= 1.0 && ((value / dt) - n).abs() <= 1e-9 * n.max(1.0)).then_some(n as u64)
}

fn positive_definite(m: &[[f64; 3]; 3], field: &str, symmetric: bool) -> Result<(), ConfigError> {
    if symmetric {
        for i in 0..3 {
            for j in 0..i {
                let scale = m[i][j].abs().max(m[j][i].abs()).max(f64::MIN_POSITIVE);
                if (m[i][j] - m[j][i]).abs() > 1e-12 * scale {
                    return Err(ConfigError::invalid(field, "must be symmetric", m));
                }
            }
        }
    }
    let mat = nalgebra::Matrix3::from_fn(|i, j| m[i][j]);
    if mat.cholesky().is_none() {
        return Err(ConfigError::invalid(field, "must be positive definite", m));
    }
    Ok(())
}

fn check_finite(v: &toml::Value, path: &str) -> Result<(), ConfigError> {
    match v {
        toml::Value::Float(x) if !x.is_finite() => {
            Err(ConfigError::invalid(path, "must be a finite number (no NaN or infinity)", x))
        }
        toml::Value::Table(t) => t.iter().try_for_each(|(k, v)| {
            let p = if path.is_empty() { k.clone() } else { format!("{path}.{k}") };
            check_finite(v, &p)
        }),
        toml::Value::Array(a) => a.iter().try_for_each(|v| check_finite(v, path)),
        _ => Ok(()),
    }
}

fn merge(base: &mut toml::Value, overlay: toml::Value) {
    match (base, overlay) {
        (toml::Value::Table(b), toml::Value::Table(o)) => {
            for (k, v) in o {
                match b.get_mut(&k) {
                    Some(slot) if slot.is_table() && v.is_table() => merge(slot, v),
                    _ => {
                        // A float field given as an integer in the file (`t_end = 500`) is fine.
                        let v = match (b.get(&k), v) {
                            (Some(t), v) => coerce(t, v.clone()).unwrap_or(v),
                            (None, v) => v,
                        };
                        b.insert(k, v);
                    }
                }
            }
        }
        (b, o) => *b = o,
    }
}

fn collect_keys(t: &toml::Table, prefix: &str, out: &mut Vec<String>) {
    for (k, v) in t {
        let p = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        match v {
            toml::Value::Table(inner) => collect_keys(inner, &p, out),
            _ => out.push(p),
        }
    }
}

fn lookup<'a>(root: &'a toml::Value, key: &str) -> Option<&'a toml::Value> {
    key.split('.').try_fold(root, |v, part| v.as_table()?.get(part)).filter(|v| !v.is_table())
}

fn lookup_mut<'a>(root: &'a mut toml::Value, key: &str) -> Option<&'a mut toml::Value> {
    key.split('.').try_fold(root, |v, part| v.as_table_mut()?.get_mut(part))
}

fn describe(template: &toml::Value) -> String {
    match template {
        toml::Value::Float(_) => "a number".into(),
        toml::Value::Integer(_) => "a non-negative integer".into(),
        toml::Value::Boolean(_) => "true or false".into(),
        toml::Value::String(s) => match s.as_str() {
            "switch" | "astatic" | "dynamical" | "off" | "fixed" => {
                "one of switch, astatic, dynamical, off, fixed".into()
            }
            "every_step" | "threshold" => "one of every_step, threshold, fixed".into(),
            "setpoint" | "measured" => "one of setpoint, measured".into(),
            _ => "a string".into(),
        },
        toml::Value::Array(a) => match a.first() {
            Some(toml::Value::Array(inner)) => {
                format!("a list of rows of {} numbers, like [[0, 1, 2, 3]]", inner.len())
            }
            _ => format!("{} values, like 1,2,3 or [1, 2, 3]", a.len()),
        },
        _ => "a value".into(),
    }
}

/// Parses `text` as TOML shaped like `template`, coercing integers to floats where the template has
/// floats and accepting bare words for strings and a bracket-less list for arrays.
fn parse_like(template: &toml::Value, text: &str) -> Option<toml::Value> {
    let text = text.trim();
    let parse =
        |t: &str| toml::from_str::<toml::Table>(&format!("v = {t}")).ok().and_then(|mut m| m.remove("v"));
    let raw = match template {
        toml::Value::String(_) => {
            parse(text).filter(|v| v.is_str()).or_else(|| Some(toml::Value::String(text.to_string())))
        }
        toml::Value::Array(_) if !text.starts_with('[') => parse(&format!("[{text}]")),
        _ => parse(text),
    }?;
    coerce(template, raw)
}

fn coerce(template: &toml::Value, v: toml::Value) -> Option<toml::Value> {
    use toml::Value as V;
    match (template, v) {
        (V::Float(_), V::Integer(i)) => Some(V::Float(i as f64)),
        (V::Float(_), V::Float(f)) => Some(V::Float(f)),
        (V::Integer(_), V::Integer(i)) if i >= 0 => Some(V::Integer(i)),
        (V::Boolean(_), V::Boolean(b)) => Some(V::Boolean(b)),
        (V::String(_), V::String(s)) => Some(V::String(s)),
        (V::Array(t), V::Array(items)) => {
            // Rows of a schedule can be longer or shorter than the template's; fixed-size arrays are
            // checked by the deserialiser, which names the expected length.
            let elem = t.first()?;
            items.into_iter().map(|x| coerce(elem, x)).collect::<Option<Vec<_>>>().map(V::Array)
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_valid_and_round_trip_through_toml() {
        for name in PRESETS {
            let c = ScenarioConfig::preset(name).expect("preset");
            c.validate().expect("valid");
            assert_eq!(ScenarioConfig::from_toml(&c.to_toml()).expect("parse"), c);
        }
    }

    #[test]
    fn amplitudes_are_the_force_equivalent_ones_of_spec_10() {
        let a = ScenarioConfig::paper1().wave.amplitude;
        assert!((a[0] - 2.729).abs() < 1e-3 && (a[1] - 1.750).abs() < 1e-3);
        assert!((a[2].to_radians() - 0.02576).abs() < 1e-5);
        assert!((ScenarioConfig::paper2().wave.amplitude[1] - 2.917).abs() < 1e-3);
    }
}
