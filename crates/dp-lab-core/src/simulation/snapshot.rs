//! A whole run as plain bytes, and back: [`Simulation::snapshot`] and [`Simulation::restore`].
//!
//! What a run carries from step to step is in it: the 18 states and the wave filter's, the
//! low-frequency lags a switch starts from, the time grid, the held wave segment and the noise's
//! generator, the estimator's delay line, ĉ, power and filters, the held set-point and mode, K_Δ,
//! the corrector's tuning, the counters, the thrusters' states, lag and last command, the failure
//! rows applied, the events and the history. What a configuration determines is rebuilt from it
//! (the closed loop's matrices, the schedules, the estimator's settings, an irregular sea's
//! components for the peak it was built for, P(s) at the heading it was built for), so a snapshot
//! is restored only onto the configuration it was taken of: its TOML is in the snapshot and must
//! be the configuration's, line for line. The restored run steps on bit for bit as the run it was
//! taken of (`snapshot_tests.rs`); its history is a new run ([`History::run_id`]).

use super::Simulation;
use super::snapshot_parts::{
    get_error, get_events, get_sample, get_stats, get_thruster_state, mode_of, put_error, put_events,
    put_sample, put_stats, put_thruster_state,
};
use crate::corrector::CorrectorMode;
use crate::history::History;
use crate::jonswap::JonswapParams;
use crate::scenario::ScenarioConfig;
use crate::snapshot::{Field, Reader, SnapshotError, Writer};
use crate::thrusters::ThrusterState;
use crate::waves::WaveSegment;

/// The first bytes of a snapshot, and its layout's version.
const MAGIC: &[u8; 8] = b"DPSNAP01";
/// The longest configuration text and history a snapshot may hold.
const MAX_CONFIG_BYTES: usize = 1 << 20;
const MAX_HISTORY: usize = 1 << 20;

impl Simulation {
    /// The run as bytes ([`crate::snapshot`]), for [`Simulation::restore`] elsewhere (the
    /// page's compute worker brings a run to a time, the page goes on with it). About 344 bytes a
    /// sample of history (22 MB for the 65 536 samples of a full ring).
    pub fn snapshot(&self) -> Vec<u8> {
        let mut w = Writer::default();
        w.bytes.reserve(4096 + self.history.len() * (42 * 8 + 1));
        w.bytes.extend_from_slice(MAGIC);
        w.str(&self.config.to_toml());
        w.usize(self.history.capacity());
        self.put_state(&mut w);
        put_events(&self.events, &mut w);
        w.usize(self.history.len());
        for s in self.history.iter() {
            put_sample(s, &mut w);
        }
        w.bytes
    }

    /// The run `snapshot` was taken of, on `config` (the configuration it was taken of: anything
    /// else is refused, naming the first setting that differs). Refused too: bytes that are not a
    /// snapshot of this version, and a state that does not fit the configuration.
    pub fn restore(config: ScenarioConfig, snapshot: &[u8]) -> Result<Simulation, SnapshotError> {
        if snapshot.get(..MAGIC.len()) != Some(MAGIC.as_slice()) {
            return Err(SnapshotError(
                "it is not a DP Lab snapshot of this version (its first bytes)".into(),
            ));
        }
        let mut r = Reader::new(&snapshot[MAGIC.len()..]);
        let taken_of = r.str(MAX_CONFIG_BYTES, "its configuration's text")?;
        let here = config.to_toml();
        if taken_of != here {
            return Err(SnapshotError(differing_line(taken_of, &here)));
        }
        let capacity = r.usize_at_most(MAX_HISTORY, "its history's capacity")?;
        let mut sim = Simulation::with_history(config, capacity.max(1))
            .map_err(|e| SnapshotError(format!("its configuration does not build a run: {e}")))?;
        sim.get_state(&mut r)?;
        sim.events = get_events(&mut r)?;
        let n = r.usize_at_most(capacity, "its history's length")?;
        let mut history = History::new(capacity);
        for _ in 0..n {
            history.push(&get_sample(&mut r)?);
        }
        sim.history = history;
        r.finish()?;
        Ok(sim)
    }

    /// Everything but the events and the history, in the order of the fields.
    fn put_state(&self, w: &mut Writer) {
        // Every field named: a new one does not compile until it is carried or rebuilt here.
        let Simulation {
            config: _,
            model,
            modes: _,
            x,
            filter,
            low_frequency,
            step,
            base_t,
            base_step,
            waves,
            noise,
            estimator,
            eta_star,
            mode,
            k_delta,
            wave_to_thrust,
            coeffs,
            force_retune,
            stats,
            history: _,
            events: _,
            error,
            thrust_lag,
            last_demand,
            failure_rows_done,
            failures_dirty,
            easing,
            // A cache of the last RK4 stage's wave motion: the next step evaluates it again.
            wave_ahead: _,
        } = self;
        model.load.put(w);
        for s in &model.thrusters.states {
            put_thruster_state(*s, w);
        }
        x.put(w);
        filter.put(w);
        low_frequency.gain.put(w);
        low_frequency.first.put(w);
        low_frequency.second.put(w);
        for v in [step, base_step] {
            v.put(w);
        }
        base_t.put(w);
        waves.active.map(|a| [a.omega_rad_s, a.phase_rad]).put(w);
        w.bool(waves.built.is_some());
        if let Some((omega, p)) = &waves.built {
            put_jonswap(*omega, p, w);
        }
        noise.rng.state.put(w);
        noise.hold_steps.put(w);
        noise.unit.put(w);
        put_estimator(estimator, w);
        eta_star.put(w);
        w.u8(mode.map_or(u8::MAX, CorrectorMode::code));
        k_delta.put(w);
        wave_to_thrust.psi_a_rad.put(w);
        coeffs.beta.put(w);
        coeffs.mu.put(w);
        coeffs.omega_rad_s.put(w);
        force_retune.put(w);
        put_stats(stats, w);
        put_error(error.as_ref(), w);
        thrust_lag.put(w);
        last_demand.put(w);
        w.usize(*failure_rows_done);
        failures_dirty.put(w);
        w.bool(easing.is_some());
        if let Some(e) = easing {
            w.u8(e.from.code());
            w.u64(e.first);
            w.u64(e.steps);
        }
    }

    /// [`Simulation::put_state`] read back over a run built from the configuration.
    fn get_state(&mut self, r: &mut Reader<'_>) -> Result<(), SnapshotError> {
        self.model.load = Field::read(r)?;
        let mut states = [ThrusterState::Working; 6];
        for s in &mut states {
            *s = get_thruster_state(r)?;
        }
        self.model.thrusters.impair(&states);
        self.x = Field::read(r)?;
        self.filter = Field::read(r)?;
        self.low_frequency.gain = Field::read(r)?;
        self.low_frequency.first = Field::read(r)?;
        self.low_frequency.second = Field::read(r)?;
        self.step = Field::read(r)?;
        self.base_step = Field::read(r)?;
        if self.base_step > self.step {
            return Err(SnapshotError(format!(
                "its time grid starts at step {} after step {}",
                self.base_step, self.step
            )));
        }
        self.base_t = Field::read(r)?;
        let active: Option<[f64; 2]> = Field::read(r)?;
        self.waves.active = active.map(|[omega_rad_s, phase_rad]| WaveSegment { omega_rad_s, phase_rad });
        self.waves.built = if r.bool()? { Some(get_jonswap(r)?) } else { None };
        if let Some((omega, p)) = &self.waves.built {
            self.waves.sea.rebuild(*omega, p);
        }
        self.noise.rng.state = Field::read(r)?;
        self.noise.hold_steps = Field::read(r)?;
        self.noise.unit = Field::read(r)?;
        get_estimator(&mut self.estimator, r)?;
        self.eta_star = Field::read(r)?;
        self.mode = match r.u8()? {
            u8::MAX => None,
            code => Some(mode_of(code)?),
        };
        self.k_delta = Field::read(r)?;
        self.wave_to_thrust = self.model.wave_to_thrust(Field::read(r)?);
        self.coeffs.beta = Field::read(r)?;
        self.coeffs.mu = Field::read(r)?;
        self.coeffs.omega_rad_s = Field::read(r)?;
        self.force_retune = Field::read(r)?;
        self.stats = get_stats(r)?;
        self.error = get_error(r)?;
        self.thrust_lag = Field::read(r)?;
        self.last_demand = Field::read(r)?;
        let rows = self.config.thrusters.failures.len();
        self.failure_rows_done = r.usize_at_most(rows, "the failure rows it applied")?;
        self.failures_dirty = Field::read(r)?;
        self.easing = if r.bool()? {
            Some(super::step::Easing { from: mode_of(r.u8()?)?, first: r.u64()?, steps: r.u64()? })
        } else {
            None
        };
        Ok(())
    }
}

/// The first line in which the snapshot's configuration and this one differ, in words.
fn differing_line(taken_of: &str, here: &str) -> String {
    let (mut a, mut b) = (taken_of.lines(), here.lines());
    loop {
        match (a.next(), b.next()) {
            (Some(x), Some(y)) if x == y => continue,
            (x, y) => {
                let said =
                    |l: Option<&str>| l.map_or_else(|| "nothing".to_owned(), |l| format!("`{}`", l.trim()));
                return format!(
                    "it was taken of another configuration: {} in the snapshot, {} here",
                    said(x),
                    said(y)
                );
            }
        }
    }
}

fn put_jonswap(omega: f64, p: &JonswapParams, w: &mut Writer) {
    let JonswapParams { gamma, components, band, seed } = p;
    omega.put(w);
    gamma.put(w);
    w.usize(*components);
    band.put(w);
    seed.put(w);
}

fn get_jonswap(r: &mut Reader<'_>) -> Result<(f64, JonswapParams), SnapshotError> {
    let omega = r.f64()?;
    let gamma = r.f64()?;
    let components = r.usize_at_most(1 << 16, "its sea's components")?;
    Ok((omega, JonswapParams { gamma, components, band: Field::read(r)?, seed: r.u64()? }))
}

fn put_estimator(e: &crate::estimator::FrequencyEstimator, w: &mut Writer) {
    w.usize(e.buffer.len());
    for b in &e.buffer {
        b.put(w);
    }
    w.usize(e.count);
    w.usize(e.head);
    e.c_hat.put(w);
    e.power.put(w);
    let f = &e.filter;
    [f.b0, f.a1, f.a2].put(w);
    f.s1.put(w);
    f.s2.put(w);
    let o = &e.washout;
    [o.pole, o.gain].put(w);
    o.x1.put(w);
    o.y1.put(w);
}

fn get_estimator(
    e: &mut crate::estimator::FrequencyEstimator,
    r: &mut Reader<'_>,
) -> Result<(), SnapshotError> {
    let n = e.buffer.len();
    let got = r.usize_at_most(usize::MAX, "")?;
    if got != n {
        return Err(SnapshotError(format!(
            "its estimator's delay line holds {got} samples, this configuration's h needs {n}"
        )));
    }
    for b in &mut e.buffer {
        *b = Field::read(r)?;
    }
    e.count = r.usize_at_most(usize::MAX, "")?;
    e.head = r.usize_at_most(n.saturating_sub(1), "its delay line's head")?;
    e.c_hat = r.f64()?;
    e.power = Field::read(r)?;
    [e.filter.b0, e.filter.a1, e.filter.a2] = Field::read(r)?;
    e.filter.s1 = Field::read(r)?;
    e.filter.s2 = Field::read(r)?;
    [e.washout.pole, e.washout.gain] = Field::read(r)?;
    e.washout.x1 = Field::read(r)?;
    e.washout.y1 = Field::read(r)?;
    Ok(())
}
