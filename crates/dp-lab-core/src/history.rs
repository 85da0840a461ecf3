//! A bounded history of logged samples: a ring buffer whose memory does not grow with run length.

use std::sync::atomic::{AtomicU64, Ordering};

use super::sample::Sample;

/// The last `capacity` samples, oldest first when iterated.
#[derive(Debug)]
pub struct History {
    buf: Vec<Sample>,
    capacity: usize,
    head: usize,
    run: u64,
}

/// The identity of the next history: unique in the process, so that a reader that keeps what it
/// has read (the plots' blocks of extremes) knows a replaced run from one that went on, whatever
/// the samples hold (two runs of one scenario have equal samples up to their first difference).
static NEXT_RUN: AtomicU64 = AtomicU64::new(1);

fn next_run() -> u64 {
    NEXT_RUN.fetch_add(1, Ordering::Relaxed)
}

impl Clone for History {
    /// A copy is a run of its own from here on: it may be stepped apart from the original.
    fn clone(&self) -> Self {
        Self { buf: self.buf.clone(), capacity: self.capacity, head: self.head, run: next_run() }
    }
}

impl History {
    /// A history of at most `capacity` samples (at least 1). Memory is reserved up front.
    pub fn new(capacity: usize) -> Self {
        let capacity = capacity.max(1);
        Self { buf: Vec::with_capacity(capacity), capacity, head: 0, run: next_run() }
    }

    /// This run's identity: new for every history (a new run, a reset, a copy) and at every
    /// [`History::clear`]; kept while samples are only appended (the ring dropping the oldest).
    pub fn run_id(&self) -> u64 {
        self.run
    }

    /// Maximum number of samples kept.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Number of samples kept.
    pub fn len(&self) -> usize {
        self.buf.len()
    }

    /// No sample yet.
    pub fn is_empty(&self) -> bool {
        self.buf.is_empty()
    }

    /// Appends a sample, dropping the oldest when full. Never allocates once full.
    pub fn push(&mut self, s: &Sample) {
        if self.buf.len() < self.capacity {
            self.buf.push(*s);
        } else {
            self.buf[self.head] = *s;
            // A wrap instead of `%`: a division in every step of a full history.
            self.head = if self.head + 1 == self.capacity { 0 } else { self.head + 1 };
        }
    }

    /// Forgets every sample.
    pub fn clear(&mut self) {
        self.buf.clear();
        self.head = 0;
        self.run = next_run();
    }

    /// The `i`-th oldest sample.
    pub fn get(&self, i: usize) -> Option<&Sample> {
        (i < self.buf.len()).then(|| &self.buf[(self.head + i) % self.buf.len()])
    }

    /// The newest sample.
    pub fn latest(&self) -> Option<&Sample> {
        self.buf.len().checked_sub(1).and_then(|i| self.get(i))
    }

    /// Samples, oldest first.
    pub fn iter(&self) -> impl DoubleEndedIterator<Item = &Sample> + '_ {
        let (newer, older) = self.buf.split_at(self.head.min(self.buf.len()));
        older.iter().chain(newer.iter())
    }

    /// Samples with `t ≥ t_from`, oldest first (binary search: samples are in time order).
    pub fn since(&self, t_from: f64) -> impl Iterator<Item = &Sample> + '_ {
        let (mut lo, mut hi) = (0, self.len());
        while lo < hi {
            let mid = (lo + hi) / 2;
            if self.get(mid).is_some_and(|s| s.t < t_from) {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        (lo..self.len()).filter_map(move |i| self.get(i))
    }
}

#[cfg(test)]
mod tests {
    use crate::{ScenarioConfig, Simulation};

    #[test]
    fn ring_keeps_the_newest_samples_in_time_order_without_growing() {
        let mut sim = Simulation::with_history(ScenarioConfig::paper1(), 100).expect("sim");
        for _ in 0..250 {
            sim.step().expect("step");
        }
        let h = sim.history();
        assert_eq!((h.len(), h.capacity()), (100, 100));
        let times: Vec<f64> = h.iter().map(|s| s.t).collect();
        assert_eq!(times.first().copied(), Some(150.0 * 0.05));
        assert_eq!(h.latest().map(|s| s.t), Some(249.0 * 0.05));
        assert!(times.windows(2).all(|w| w[1] > w[0]));
        assert_eq!(h.since(10.0).count(), 50);
        let mut row = String::new();
        crate::signals::write_csv_row(h.latest().expect("sample"), &mut row);
        assert_eq!(row.trim_end().split(',').count(), crate::signals::csv_header().split(',').count());
    }

    /// A run keeps its identity while it is stepped (the ring dropping samples included); a
    /// reset, a copy, a clear and another run of the same scenario each get one of their own.
    #[test]
    fn a_run_keeps_its_identity_and_every_replacement_gets_a_new_one() {
        let mut sim = Simulation::with_history(ScenarioConfig::paper1(), 10).expect("sim");
        let id = sim.history().run_id();
        for _ in 0..25 {
            sim.step().expect("step");
        }
        assert_eq!(sim.history().run_id(), id, "stepping, past a full ring, is the same run");
        let twin = Simulation::with_history(ScenarioConfig::paper1(), 10).expect("sim");
        let copy = sim.clone();
        let mut ids = vec![id, twin.history().run_id(), copy.history().run_id()];
        sim.reset();
        ids.push(sim.history().run_id());
        let mut h = copy.history().clone();
        h.clear();
        ids.push(h.run_id());
        let mut unique = ids.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), ids.len(), "identities {ids:?}");
    }
}
