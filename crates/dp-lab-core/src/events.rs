//! What changed during a run, for the markers on the plots and for fits that must not straddle a
//! change (spec §14 step 1 holds the inputs; an event is where a held input changed).
//!
//! Two bounded rings: one for the loop's own events (the mode switch, a new set-point or sea, a
//! failed tuning, an estimator reset) and one for the user's edits, so that a student dragging a
//! slider cannot evict the paper's switch and set-point markers. A drag is one event: an edit that
//! continues the previous one (same key, [`EventLog::push_edit`] with `continuing`) replaces it.

use std::collections::VecDeque;

use nalgebra::Vector3;

use super::corrector::CorrectorMode;
use super::edit::Edit;
use super::thrusters::ThrusterEvent;

/// What happened.
#[derive(Debug, Clone, PartialEq)]
pub enum EventKind {
    /// The active corrector mode changed.
    Mode(CorrectorMode),
    /// The wave frequency changed \[rad/s\].
    Omega(f64),
    /// The set-point changed (x m, y m, ψ rad).
    Setpoint(Vector3<f64>),
    /// The user changed the configuration.
    Edited(Edit),
    /// The tuning failed; the last good one is kept.
    TuningFailed,
    /// The frequency estimate was reset.
    EstimatorReset,
    /// A thruster failed or was restored (and which DOFs the rest can no longer produce).
    Thruster(ThrusterEvent),
}

/// An [`EventKind`] at a time.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Simulated time \[s\].
    pub t: f64,
    /// What happened.
    pub kind: EventKind,
}

/// Events kept per ring.
pub const EVENT_CAPACITY: usize = 256;

/// The loop's events and the user's edits, each a bounded ring in time order.
#[derive(Debug, Clone, PartialEq)]
pub struct EventLog {
    pub(crate) loop_events: VecDeque<Event>,
    pub(crate) edits: VecDeque<Event>,
}

impl Default for EventLog {
    fn default() -> Self {
        Self {
            loop_events: VecDeque::with_capacity(EVENT_CAPACITY),
            edits: VecDeque::with_capacity(EVENT_CAPACITY),
        }
    }
}

fn push_bounded(ring: &mut VecDeque<Event>, e: Event) {
    if ring.len() == EVENT_CAPACITY {
        ring.pop_front();
    }
    ring.push_back(e);
}

impl EventLog {
    /// Records one of the loop's events (never allocates: the ring is pre-sized).
    pub fn push(&mut self, t: f64, kind: EventKind) {
        push_bounded(&mut self.loop_events, Event { t, kind });
    }

    /// Records a user edit. With `continuing` (a slider still being dragged) an edit of the same
    /// key as the newest edit replaces that one's value and keeps its time.
    pub fn push_edit(&mut self, t: f64, edit: Edit, continuing: bool) {
        if continuing
            && let Some(Event { kind: EventKind::Edited(last), .. }) = self.edits.back_mut()
            && last.key() == edit.key()
        {
            *last = edit;
            return;
        }
        push_bounded(&mut self.edits, Event { t, kind: EventKind::Edited(edit) });
    }

    /// Every event, oldest first (the two rings merged by time).
    pub fn iter(&self) -> impl Iterator<Item = &Event> {
        let (mut a, mut b) = (self.loop_events.iter().peekable(), self.edits.iter().peekable());
        std::iter::from_fn(move || match (a.peek(), b.peek()) {
            (Some(x), Some(y)) if y.t < x.t => b.next(),
            (Some(_), _) => a.next(),
            (None, _) => b.next(),
        })
    }

    /// The time of the newest event of either ring.
    pub fn last_time(&self) -> Option<f64> {
        let a = self.loop_events.back().map(|e| e.t);
        let b = self.edits.back().map(|e| e.t);
        match (a, b) {
            (Some(x), Some(y)) => Some(x.max(y)),
            (x, y) => x.or(y),
        }
    }

    /// Number of events kept (both rings).
    pub fn len(&self) -> usize {
        self.loop_events.len() + self.edits.len()
    }

    /// No event yet.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edits_cannot_evict_the_loops_markers_and_a_drag_is_one_event() {
        let mut log = EventLog::default();
        log.push(200.0, EventKind::Mode(CorrectorMode::Dynamical));
        log.push(500.0, EventKind::Setpoint(Vector3::new(30.0, 30.0, 0.26)));
        for k in 0..10 * EVENT_CAPACITY {
            log.push_edit(600.0 + k as f64, Edit::WaveNoise(k as f64 * 1e-3), k % 2 == 1);
        }
        let times: Vec<f64> = log.iter().map(|e| e.t).collect();
        assert_eq!(times[..2], [200.0, 500.0], "the loop's markers stay");
        assert!(times.windows(2).all(|w| w[0] <= w[1]), "merged in time order");
        assert_eq!(log.len(), 2 + EVENT_CAPACITY);
        // Each pair (start, continuation) became one event holding the later value.
        let last = log.iter().last().expect("event");
        assert_eq!(last.kind, EventKind::Edited(Edit::WaveNoise((10 * EVENT_CAPACITY - 1) as f64 * 1e-3)));
        assert_eq!(last.t, 600.0 + (10 * EVENT_CAPACITY - 2) as f64);
    }
}
