//! The snapshot's parts that are not the stepper's own fields: the counters and the divergence,
//! the events, one sample of the history ([`super::snapshot`]).

use nalgebra::Vector3;

use super::Stats;
use crate::closed_loop::STATE_NAMES;
use crate::corrector::CorrectorMode;
use crate::edit::{Edit, MAX_VALUE_LEN};
use crate::error::{SimError, TuningError};
use crate::events::{EVENT_CAPACITY, Event, EventKind, EventLog};
use crate::sample::Sample;
use crate::signals::SIGNALS;
use crate::snapshot::{Field, Reader, SnapshotError, Writer};
use crate::thrusters::{ThrusterEvent, ThrusterState};

pub(super) fn put_stats(s: &Stats, w: &mut Writer) {
    s.retunes.put(w);
    s.tuning_failures.put(w);
    let (tag, numbers) = match s.last_tuning_error {
        None => (0, [0.0; 3]),
        Some(TuningError::BadFrequency(x)) => (1, [x, 0.0, 0.0]),
        Some(TuningError::SingularLoop { omega }) => (2, [omega, 0.0, 0.0]),
        Some(TuningError::SingularImpedance { omega, cond }) => (3, [omega, cond, 0.0]),
        Some(TuningError::SingularP2 { omega, cond }) => (4, [omega, cond, 0.0]),
        Some(TuningError::NonFinite { omega }) => (5, [omega, 0.0, 0.0]),
        Some(TuningError::SingularN { channel, omega, cond }) => (6, [omega, cond, channel as f64]),
    };
    w.u8(tag);
    numbers.put(w);
}

pub(super) fn get_stats(r: &mut Reader<'_>) -> Result<Stats, SnapshotError> {
    let retunes = r.u64()?;
    let tuning_failures = r.u64()?;
    let tag = r.u8()?;
    let [omega, cond, channel]: [f64; 3] = Field::read(r)?;
    let last_tuning_error = match tag {
        0 => None,
        1 => Some(TuningError::BadFrequency(omega)),
        2 => Some(TuningError::SingularLoop { omega }),
        3 => Some(TuningError::SingularImpedance { omega, cond }),
        4 => Some(TuningError::SingularP2 { omega, cond }),
        5 => Some(TuningError::NonFinite { omega }),
        6 => Some(TuningError::SingularN { channel: channel as usize, omega, cond }),
        t => return Err(SnapshotError(format!("{t} is no tuning error"))),
    };
    Ok(Stats { retunes, tuning_failures, last_tuning_error })
}

pub(super) fn put_error(e: Option<&SimError>, w: &mut Writer) {
    let Some(e) = e else { return w.u8(0) };
    let (tag, t, step, quantity, numbers) = match e {
        SimError::NonFinite { t, step, quantity } => (1, t, step, quantity, [0.0; 2]),
        SimError::OutOfBounds { t, step, quantity, value, bound } => (2, t, step, quantity, [*value, *bound]),
    };
    w.u8(tag);
    t.put(w);
    step.put(w);
    w.str(quantity);
    numbers.put(w);
}

pub(super) fn get_error(r: &mut Reader<'_>) -> Result<Option<SimError>, SnapshotError> {
    let tag = r.u8()?;
    if tag == 0 {
        return Ok(None);
    }
    let (t, step) = (r.f64()?, r.u64()?);
    let name = r.str(64, "the quantity that diverged")?;
    let names = SIGNALS.iter().map(|s| s.name).chain(STATE_NAMES);
    let quantity = names
        .into_iter()
        .find(|n| *n == name)
        .ok_or_else(|| SnapshotError(format!("`{name}` is no signal or state that can diverge")))?;
    let [value, bound]: [f64; 2] = Field::read(r)?;
    match tag {
        1 => Ok(Some(SimError::NonFinite { t, step, quantity })),
        2 => Ok(Some(SimError::OutOfBounds { t, step, quantity, value, bound })),
        t => Err(SnapshotError(format!("{t} is no divergence"))),
    }
}

pub(super) fn put_events(log: &EventLog, w: &mut Writer) {
    for ring in [&log.loop_events, &log.edits] {
        w.usize(ring.len());
        for e in ring {
            e.t.put(w);
            match &e.kind {
                EventKind::Mode(m) => {
                    w.u8(0);
                    w.u8(m.code());
                }
                EventKind::Omega(omega) => {
                    w.u8(1);
                    omega.put(w);
                }
                EventKind::Setpoint(p) => {
                    w.u8(2);
                    p.put(w);
                }
                // The edit as the text that `Edit::parse` reads back exactly.
                EventKind::Edited(edit) => {
                    w.u8(3);
                    w.str(edit.key().name());
                    w.str(&edit.value_text());
                }
                EventKind::TuningFailed => w.u8(4),
                EventKind::EstimatorReset => w.u8(5),
                EventKind::Thruster(ThrusterEvent { thruster, state, lost }) => {
                    w.u8(6);
                    w.u8(*thruster);
                    put_thruster_state(*state, w);
                    lost.put(w);
                }
            }
        }
    }
}

pub(super) fn get_events(r: &mut Reader<'_>) -> Result<EventLog, SnapshotError> {
    let mut log = EventLog::default();
    for ring in [&mut log.loop_events, &mut log.edits] {
        let n = r.usize_at_most(EVENT_CAPACITY, "its events")?;
        for _ in 0..n {
            let t = r.f64()?;
            let kind = match r.u8()? {
                0 => EventKind::Mode(mode_of(r.u8()?)?),
                1 => EventKind::Omega(r.f64()?),
                2 => EventKind::Setpoint(Field::read(r)?),
                3 => {
                    let key = r.str(64, "an edit's key")?;
                    let value = r.str(MAX_VALUE_LEN, "an edit's value")?;
                    let edit = Edit::parse(key, value).map_err(|e| {
                        SnapshotError(format!("an edit of its events does not read back: {e}"))
                    })?;
                    EventKind::Edited(edit)
                }
                4 => EventKind::TuningFailed,
                5 => EventKind::EstimatorReset,
                6 => EventKind::Thruster(ThrusterEvent {
                    thruster: r.u8()?,
                    state: get_thruster_state(r)?,
                    lost: Field::read(r)?,
                }),
                tag => return Err(SnapshotError(format!("{tag} is no kind of event"))),
            };
            ring.push_back(Event { t, kind });
        }
    }
    Ok(log)
}

pub(super) fn put_sample(s: &Sample, w: &mut Writer) {
    let Sample {
        t,
        eta,
        eta_hat,
        nu,
        nu_hat,
        tau,
        tau_f,
        y,
        y_tilde,
        eta_w,
        eta_star,
        w_true,
        omega_hat,
        w_tuned,
        mode,
        wave_phase,
        u,
    } = s;
    t.put(w);
    for v in [eta, eta_hat, nu, nu_hat, tau, tau_f, y, y_tilde, eta_w, eta_star] {
        v.put(w);
    }
    [*w_true, *omega_hat, *w_tuned, *wave_phase].put(w);
    w.u8(mode.code());
    u.put(w);
}

pub(super) fn get_sample(r: &mut Reader<'_>) -> Result<Sample, SnapshotError> {
    let t = r.f64()?;
    let mut v = [Vector3::zeros(); 10];
    for x in &mut v {
        *x = Field::read(r)?;
    }
    let [eta, eta_hat, nu, nu_hat, tau, tau_f, y, y_tilde, eta_w, eta_star] = v;
    let [w_true, omega_hat, w_tuned, wave_phase]: [f64; 4] = Field::read(r)?;
    let mode = mode_of(r.u8()?)?;
    let u = Field::read(r)?;
    Ok(Sample {
        t,
        eta,
        eta_hat,
        nu,
        nu_hat,
        tau,
        tau_f,
        y,
        y_tilde,
        eta_w,
        eta_star,
        w_true,
        omega_hat,
        w_tuned,
        mode,
        wave_phase,
        u,
    })
}

pub(super) fn mode_of(code: u8) -> Result<CorrectorMode, SnapshotError> {
    CorrectorMode::ALL
        .get(usize::from(code))
        .copied()
        .ok_or_else(|| SnapshotError(format!("{code} is no corrector mode's code (0–4)")))
}

pub(super) fn put_thruster_state(s: ThrusterState, w: &mut Writer) {
    match s {
        ThrusterState::Working => w.u8(0),
        ThrusterState::Off => w.u8(1),
        ThrusterState::Stuck(u) => {
            w.u8(2);
            w.f64(u);
        }
    }
}

pub(super) fn get_thruster_state(r: &mut Reader<'_>) -> Result<ThrusterState, SnapshotError> {
    Ok(match r.u8()? {
        0 => ThrusterState::Working,
        1 => ThrusterState::Off,
        2 => ThrusterState::Stuck(r.f64()?),
        t => return Err(SnapshotError(format!("{t} is no thruster state"))),
    })
}
