//! The rules a configuration must keep. Every key has physical bounds that make a run meaningful
//! and bounded in memory and time: the step dt and the delays h/dt, t_end/dt (buffers and step
//! counts), frequencies, gains, set-points and the conditioning of the matrices. The same rules
//! apply to every input — the GUI, `dpLab.set`, `--set`, files and links — because every change
//! reaches the simulation through [`ScenarioConfig::validate`].
//!
//! A broken rule is a [`ConfigError::Invalid`] naming the dotted key, the rule (with its bound and
//! unit) and the value.

use nalgebra::Matrix3;

use super::super::error::{ConfigError, Field, num};
use super::ScenarioConfig;
use crate::key::Key;

pub mod bounds;

pub use bounds::{BoundInfo, BoundsTable, bounds_table};

/// `Some(n)` if `value = n·dt` for an integer n ≥ 1 (to 1e-9 relative).
pub fn multiple_of(value: f64, dt: f64) -> Option<u64> {
    if !(value > 0.0 && dt > 0.0 && value.is_finite() && dt.is_finite()) {
        return None;
    }
    let n = (value / dt).round();
    ((1.0..1e15).contains(&n) && ((value / dt) - n).abs() <= 1e-9 * n.max(1.0)).then_some(n as u64)
}

fn rule(
    ok: bool,
    field: impl Into<Field>,
    rule: &str,
    value: &dyn std::fmt::Debug,
) -> Result<(), ConfigError> {
    if ok { Ok(()) } else { Err(ConfigError::invalid(field, rule, value)) }
}

fn finite(field: impl Into<Field>, values: &[f64]) -> Result<(), ConfigError> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(v) => Err(ConfigError::invalid(field, "must be a finite number (no NaN or infinity)", v)),
        None => Ok(()),
    }
}

/// `lo ≤ v ≤ hi`, finite, with a message that gives the bounds and the unit.
fn within(field: impl Into<Field>, v: f64, lo: f64, hi: f64, unit: &str) -> Result<(), ConfigError> {
    let field = field.into();
    finite(field, &[v])?;
    if lo <= v && v <= hi {
        Ok(())
    } else {
        Err(ConfigError::invalid_num(
            field,
            format!("must be in [{}, {}]{}", num(lo), num(hi), unit_sep(unit)),
            v,
        ))
    }
}

fn unit_sep(unit: &str) -> String {
    if unit.is_empty() { String::new() } else { format!(" {unit}") }
}

fn all_within(field: impl Into<Field>, v: &[f64], lo: f64, hi: f64, unit: &str) -> Result<(), ConfigError> {
    let field = field.into();
    v.iter().try_for_each(|&x| within(field, x, lo, hi, unit))
}

fn flat<const N: usize, const M: usize>(m: &[[f64; N]; M]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

impl ScenarioConfig {
    /// Checks every rule; the error names the first field that breaks one.
    pub fn validate(&self) -> Result<(), ConfigError> {
        use bounds::*;
        rule(
            self.name.chars().count() <= NAME_MAX && !self.name.chars().any(char::is_control),
            Key::Name,
            &format!("must be at most {NAME_MAX} characters, without control characters"),
            &super::super::error::clip(&self.name, 40),
        )?;
        within(Key::Dt, self.dt, DT_S.0, DT_S.1, "s")?;
        within(Key::TEnd, self.t_end, self.dt, T_END_MAX_S, "s (and ≥ dt)")?;
        rule(
            self.t_end / self.dt <= STEPS_MAX,
            "t_end",
            &format!("t_end/dt must be ≤ {} steps", num(STEPS_MAX)),
            &(self.t_end / self.dt),
        )?;
        rule(self.seed <= i64::MAX as u64, Key::Seed, "must be ≤ 9223372036854775807", &self.seed)?;

        self.validate_setpoints()?;
        self.validate_model()?;
        self.validate_wave()?;
        self.validate_corrector()?;
        self.validate_estimator()?;
        self.validate_thrusters()?;
        self.validate_capability()
    }

    /// Thrusters: finite positions and directions, positive maxima, diameters and
    /// weights, and a layout of full row rank.
    fn validate_thrusters(&self) -> Result<(), ConfigError> {
        use bounds::*;
        let t = &self.thrusters;
        let p = THRUSTER_POSITION_M;
        all_within(Key::ThrusterX, &t.x, -p, p, "m")?;
        all_within(Key::ThrusterY, &t.y, -p, p, "m")?;
        let d = THRUSTER_DIRECTION_DEG;
        all_within(Key::ThrusterDirection, &t.direction, -d, d, "deg")?;
        all_within("thrusters.max_N", &t.max_n, THRUSTER_MAX_N.0, THRUSTER_MAX_N.1, "N")?;
        all_within(Key::ThrusterDiameter, &t.diameter_m, THRUSTER_DIAMETER_M.0, THRUSTER_DIAMETER_M.1, "m")?;
        all_within(Key::ThrusterWeights, &t.weights, THRUSTER_WEIGHT.0, THRUSTER_WEIGHT.1, "")?;
        within(Key::ThrusterTimeConstant, t.time_constant, 0.0, THRUSTER_TIME_CONSTANT_MAX_S, "s")?;
        self.validate_failures()?;
        super::super::thrusters::Thrusters::from_config(t).map(|_| ())
    }

    /// Failures: thruster numbers 1…6, each failed once; rows of times within the schedule
    /// bounds and in time order (a row takes effect at the first step at or after its time).
    fn validate_failures(&self) -> Result<(), ConfigError> {
        use bounds::*;
        let t = &self.thrusters;
        let (lo, hi) = THRUSTER_NUMBER;
        let number = |i: u32| (lo..=hi).contains(&i);
        for (k, &i) in t.failed.iter().enumerate() {
            rule(number(i), Key::ThrusterFailed, &format!("thruster numbers must be in [{lo}, {hi}]"), &i)?;
            rule(!t.failed[..k].contains(&i), Key::ThrusterFailed, "must name each thruster once", &i)?;
        }
        let f = Key::ThrusterFailures;
        rule(t.failures.len() <= ROWS_MAX, f, &format!("at most {ROWS_MAX} rows"), &t.failures.len())?;
        for (k, row) in t.failures.iter().enumerate() {
            within(f, row.0, 0.0, TIME_MAX_S, "s (row time)")?;
            rule(number(row.1), f, &format!("thruster numbers must be in [{lo}, {hi}]"), &row.1)?;
            if k > 0 {
                let prev = t.failures[k - 1].0;
                rule(row.0 >= prev, f, "rows must be in time order (non-decreasing t)", &row.0)?;
            }
        }
        Ok(())
    }

    /// The capability rose's footprint, run length and load ramp.
    fn validate_capability(&self) -> Result<(), ConfigError> {
        use bounds::*;
        let c = &self.capability;
        within(Key::CapabilityFootprintM, c.footprint_m, FOOTPRINT_M.0, FOOTPRINT_M.1, "m")?;
        within(Key::CapabilityFootprintDeg, c.footprint_deg, FOOTPRINT_DEG.0, FOOTPRINT_DEG.1, "deg")?;
        within(Key::CapabilityRunS, c.run_s, CAPABILITY_RUN_S.0, CAPABILITY_RUN_S.1, "s")?;
        within(Key::CapabilityRampS, c.ramp_s, CAPABILITY_RAMP_S.0, CAPABILITY_RAMP_S.1, "s")?;
        rule(
            c.run_s - c.ramp_s >= CAPABILITY_JUDGED_MIN_S,
            Key::CapabilityRampS,
            &format!(
                "must end at least {} s before capability.run_s = {} s (the part judged)",
                num(CAPABILITY_JUDGED_MIN_S),
                num(c.run_s)
            ),
            &c.ramp_s,
        )?;
        rule(
            c.run_s / self.dt <= STEPS_MAX,
            Key::CapabilityRunS,
            &format!("capability.run_s/dt must be ≤ {} steps", num(STEPS_MAX)),
            &(c.run_s / self.dt),
        )
    }

    fn validate_setpoints(&self) -> Result<(), ConfigError> {
        use bounds::*;
        let f = Field::from(Key::Setpoints);
        rule(
            self.setpoints.len() <= ROWS_MAX,
            f,
            &format!("at most {ROWS_MAX} rows"),
            &self.setpoints.len(),
        )?;
        schedule_times(f, self.setpoints.times())?;
        for (_, [x, y, psi]) in self.setpoints.rows() {
            all_within(f, &[*x, *y], -POSITION_M, POSITION_M, "m (x, y)")?;
            within(f, *psi, -HEADING_DEG, HEADING_DEG, "deg (ψ)")?;
        }
        Ok(())
    }

    fn validate_model(&self) -> Result<(), ConfigError> {
        use bounds::*;
        let m = &self.vessel.mass;
        all_within(Key::VesselMass, &flat(m), -MATRIX_ENTRY, MATRIX_ENTRY, "")?;
        symmetric_positive_definite(m, Key::VesselMass, (f64::MIN_POSITIVE, f64::INFINITY))?;
        let mm = Matrix3::from_fn(|i, j| m[i][j]);
        let eig = mm.symmetric_eigenvalues();
        let cond = eig.max() / eig.min();
        rule(
            cond <= MASS_COND,
            Key::VesselMass,
            &format!("condition number must be ≤ {}", num(MASS_COND)),
            &cond,
        )?;
        let d = &self.vessel.damping;
        all_within(Key::VesselDamping, &flat(d), -MATRIX_ENTRY, MATRIX_ENTRY, "")?;
        let d_sym: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| d[i][j] + d[j][i]));
        if Matrix3::from_fn(|i, j| d_sym[i][j]).cholesky().is_none() {
            return Err(ConfigError::invalid(Key::VesselDamping, "D + Dᵀ must be positive definite", d));
        }
        all_within(Key::ObserverK1, &self.observer.k1, K1.0, K1.1, "")?;
        all_within(Key::ObserverK2, &self.observer.k2, K2.0, K2.1, "1/s")?;
        symmetric_positive_definite(&self.controller.kd, Key::ControllerKd, GAIN_EIGEN)?;
        symmetric_positive_definite(&self.controller.kp, Key::ControllerKp, GAIN_EIGEN)?;
        within(Key::ObserverLambda, self.observer.lambda, WAVE_LAMBDA.0, WAVE_LAMBDA.1, "")?;
        within(Key::ObserverBiasTime, self.observer.bias_time_s, BIAS_TIME_S.0, BIAS_TIME_S.1, "s")?;
        all_within(Key::ObserverK3, &self.observer.k3, 0.0, K3_MAX, "")?;
        all_within(Key::ControllerKi, &self.controller.ki, 0.0, KI_MAX, "")?;
        let l = self.load.d0;
        all_within(Key::LoadD0, &l[..2], -LOAD_FORCE_N, LOAD_FORCE_N, "N (X, Y)")?;
        within(Key::LoadD0, l[2], -LOAD_MOMENT_NM, LOAD_MOMENT_NM, "N·m (N)")
    }

    fn validate_wave(&self) -> Result<(), ConfigError> {
        use bounds::*;
        let w = &self.wave;
        all_within(Key::WaveAmplitude, &w.amplitude[..2], 0.0, AMPLITUDE_M, "m (x, y)")?;
        within(Key::WaveAmplitude, w.amplitude[2], 0.0, AMPLITUDE_DEG, "deg (ψ)")?;
        let f = Field::from(Key::WaveSchedule);
        rule(w.schedule.len() <= ROWS_MAX, f, &format!("at most {ROWS_MAX} rows"), &w.schedule.len())?;
        schedule_times(f, w.schedule.times())?;
        for (_, omega) in w.schedule.rows() {
            within(f, *omega, OMEGA_RAD_S.0, OMEGA_RAD_S.1, "rad/s (ω)")?;
        }
        within(Key::WaveNoise, w.noise, 0.0, NOISE_MAX, "(a fraction of the amplitude)")?;
        within(Key::WaveGamma, w.gamma, JONSWAP_GAMMA.0, JONSWAP_GAMMA.1, "")?;
        rule(
            (COMPONENTS.0..=COMPONENTS.1).contains(&w.components),
            Key::WaveComponents,
            &format!("must be an integer in [{}, {}]", COMPONENTS.0, COMPONENTS.1),
            &w.components,
        )?;
        all_within(Key::WaveBand, &w.band, BAND.0, BAND.1, "(multiples of ω_p)")?;
        rule(
            w.band[0] < w.band[1] && w.band[0] <= 1.0 && 1.0 <= w.band[1],
            Key::WaveBand,
            "must be [lo, hi] with lo < hi and lo ≤ 1 ≤ hi (the band holds the peak ω_p)",
            &w.band,
        )?;
        if w.spectrum == super::SeaSpectrum::Jonswap {
            // A component above the Nyquist frequency of the step would alias in the measurement.
            let top = w.schedule.rows().iter().map(|(_, omega)| *omega).fold(0.0, f64::max) * w.band[1];
            rule(
                top < std::f64::consts::PI / self.dt,
                Key::WaveBand,
                &format!(
                    "its top {} · max ω = {} rad/s must be below the Nyquist frequency π/dt = {} rad/s",
                    num(w.band[1]),
                    num(top),
                    num(std::f64::consts::PI / self.dt)
                ),
                &w.band,
            )?;
        }
        within(Key::WaveNoiseHold, w.noise_hold, self.dt, NOISE_HOLD_MAX_S, "s")?;
        rule(
            multiple_of(w.noise_hold, self.dt).is_some(),
            Key::WaveNoiseHold,
            "must be a positive multiple of dt",
            &[w.noise_hold, self.dt],
        )
    }

    fn validate_corrector(&self) -> Result<(), ConfigError> {
        use bounds::*;
        let c = &self.corrector;
        within(Key::SwitchTime, c.switch_time, 0.0, TIME_MAX_S, "s")?;
        within(Key::FixedOmega, c.fixed_omega, OMEGA_RAD_S.0, OMEGA_RAD_S.1, "rad/s")?;
        let w = c.wave_filter_omega_rad_s;
        if w != 0.0 {
            within(Key::WaveFilterOmega, w, OMEGA_RAD_S.0, OMEGA_RAD_S.1, "rad/s (or 0: the tuning's)")?;
        }
        within(Key::RetuneThreshold, c.retune_threshold, 0.0, RETUNE_THRESHOLD_MAX, "rad/s")?;
        for i in 0..3 {
            let a = c.alpha[i];
            let field = Field::indexed(Key::Alpha, i);
            all_within(field, &flat(&a), -ALPHA_ENTRY, ALPHA_ENTRY, "")?;
            let (tr, det) = (a[0][0] + a[1][1], a[0][0] * a[1][1] - a[0][1] * a[1][0]);
            rule(tr < 0.0 && det > 0.0, field, "must be Hurwitz (trace < 0, det > 0)", &a)?;
            let g = c.gamma[i];
            let field = Field::indexed(Key::Gamma, i);
            all_within(field, &g, -GAMMA_ENTRY, GAMMA_ENTRY, "")?;
            // Observability of (α_i, γ_i): det [γ; γα] ≠ 0, relative to the sizes involved.
            let ga = [g[0] * a[0][0] + g[1] * a[1][0], g[0] * a[0][1] + g[1] * a[1][1]];
            let obs = g[0] * ga[1] - g[1] * ga[0];
            let scale = (g[0].abs() + g[1].abs()) * (ga[0].abs() + ga[1].abs());
            rule(
                obs.abs() > 1e-12 * scale && scale > 0.0,
                field,
                "(alpha_i, gamma_i) must be observable",
                &g,
            )?;
        }
        Ok(())
    }

    fn validate_estimator(&self) -> Result<(), ConfigError> {
        use bounds::*;
        let e = &self.estimator;
        within(Key::EstimatorWLo, e.w_lo, OMEGA_RAD_S.0, OMEGA_RAD_S.1, "rad/s")?;
        within(Key::EstimatorWHi, e.w_hi, OMEGA_RAD_S.0, OMEGA_RAD_S.1, "rad/s")?;
        rule(e.w_lo < e.w_hi, Key::EstimatorWLo, "must be < estimator.w_hi", &[e.w_lo, e.w_hi])?;
        within(Key::EstimatorH, e.h, self.dt, H_MAX_S, "s (and ≥ dt)")?;
        let steps = multiple_of(e.h, self.dt);
        rule(steps.is_some(), Key::EstimatorH, "must be a multiple of dt", &[e.h, self.dt])?;
        rule(
            steps.is_some_and(|n| n <= H_STEPS_MAX),
            Key::EstimatorH,
            &format!("h/dt must be ≤ {H_STEPS_MAX} steps"),
            &(e.h / self.dt),
        )?;
        rule(
            e.w_hi * e.h < std::f64::consts::PI,
            Key::EstimatorWHi,
            "w_hi·h must be < π (arccos must stay a bijection)",
            &(e.w_hi * e.h),
        )?;
        finite(Key::EstimatorWInit, &[e.w_init])?;
        rule(
            e.w_init >= e.w_lo && e.w_init <= e.w_hi,
            Key::EstimatorWInit,
            "must lie in [w_lo, w_hi]",
            &e.w_init,
        )?;
        within(Key::EstimatorGain, e.gain, GAIN.0, GAIN.1, "")?;
        within(Key::EstimatorTp, e.tp, TP_S.0, TP_S.1, "s")?;
        within(Key::EstimatorEps, e.eps, 0.0, EPS_MAX, "")?;
        within(Key::EstimatorPrefilterZeta, e.prefilter_zeta, ZETA.0, ZETA.1, "")?;
        // The washout passes the wave band only if its corner lies below it (zero: no washout).
        within(Key::EstimatorWashout, e.washout_rad_s, 0.0, e.w_lo, "rad/s (≤ estimator.w_lo; 0 = off)")?;
        rule(
            e.channels.iter().any(|&c| c),
            Key::EstimatorChannels,
            "at least one channel must be used",
            &e.channels,
        )
    }
}

/// Times of a schedule: finite, in [0, 1e7] s, strictly increasing.
fn schedule_times(field: Field, times: impl Iterator<Item = f64>) -> Result<(), ConfigError> {
    let mut prev: Option<f64> = None;
    for t in times {
        within(field, t, 0.0, bounds::TIME_MAX_S, "s (row times)")?;
        if let Some(p) = prev {
            rule(t > p, field, "times must be strictly increasing", &[p, t])?;
        }
        prev = Some(t);
    }
    Ok(())
}

/// Symmetric (to 1e-12 relative) and positive definite with eigenvalues in `eig`.
fn symmetric_positive_definite(m: &[[f64; 3]; 3], field: Key, eig: (f64, f64)) -> Result<(), ConfigError> {
    finite(field, &flat(m))?;
    for i in 0..3 {
        for j in 0..i {
            let scale = m[i][j].abs().max(m[j][i].abs()).max(f64::MIN_POSITIVE);
            if (m[i][j] - m[j][i]).abs() > 1e-12 * scale {
                return Err(ConfigError::invalid(field, "must be symmetric", m));
            }
        }
    }
    let mat = Matrix3::from_fn(|i, j| m[i][j]);
    if mat.cholesky().is_none() {
        return Err(ConfigError::invalid(field, "must be positive definite", m));
    }
    let e = mat.symmetric_eigenvalues();
    rule(
        e.min() >= eig.0 && e.max() <= eig.1,
        field,
        &format!("eigenvalues must be in [{}, {}]", num(eig.0), num(eig.1)),
        &[e.min(), e.max()],
    )
}
