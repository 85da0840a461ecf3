//! A piecewise-constant schedule: rows `(t_start, value)` in strictly increasing time (spec §13).
//!
//! One type answers "what is active at time t" everywhere: the wave frequency (57), (59), the
//! set-points η*, the corrector mode of the paper's switch, `get`, the GUI and the readouts. The
//! value active at t is that of the last row whose start is ≤ t; the first row also covers
//! earlier times, so a schedule always has an answer (it is never empty).
//!
//! In files a schedule is a list of rows of numbers, `[[t, ω], …]` for the wave and
//! `[[t, x, y, ψ_deg], …]` for the set-points; [`ScheduleRow`] says how a value is spelled.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Rows `(t_start [s], value)`, never empty. Times are checked by the scenario's validation
/// (strictly increasing, ≥ 0), not here, so that a refused file still names the field.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule<T> {
    rows: Vec<(f64, T)>,
}

impl<T> Schedule<T> {
    /// A schedule with one row at t = 0: the value holds for the whole run.
    pub fn constant(value: T) -> Self {
        Self { rows: vec![(0.0, value)] }
    }

    /// A schedule of rows; `None` if there are none.
    pub fn new(rows: Vec<(f64, T)>) -> Option<Self> {
        (!rows.is_empty()).then_some(Self { rows })
    }

    /// The rows, in time order.
    pub fn rows(&self) -> &[(f64, T)] {
        &self.rows
    }

    /// The index of the row active at t: the last row that has started, else the first.
    pub fn index_at(&self, t_s: f64) -> usize {
        self.rows.partition_point(|r| r.0 <= t_s).saturating_sub(1)
    }

    /// The value active at t.
    pub fn at(&self, t_s: f64) -> &T {
        &self.rows[self.index_at(t_s)].1
    }

    /// The first row that starts after t, if any (what is "scheduled" next).
    pub fn next_after(&self, t_s: f64) -> Option<&(f64, T)> {
        self.rows.iter().find(|r| r.0 > t_s)
    }

    /// The value of the first row (the one at the start of a run).
    pub fn first(&self) -> &T {
        &self.rows[0].1
    }

    /// The start times, in order.
    pub fn times(&self) -> impl Iterator<Item = f64> + '_ {
        self.rows.iter().map(|r| r.0)
    }

    /// Number of rows (≥ 1).
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Always false: a schedule has at least one row.
    pub fn is_empty(&self) -> bool {
        false
    }
}

/// How a scheduled value is written as the numbers after `t` in a row.
pub trait ScheduleRow: Sized + Copy {
    /// Numbers per value (the row has one more: its time).
    const WIDTH: usize;
    /// What a row looks like, for messages.
    const SHAPE: &'static str;
    /// The value from exactly [`Self::WIDTH`] numbers.
    fn from_numbers(x: &[f64]) -> Self;
    /// The value's numbers.
    fn numbers(&self) -> Vec<f64>;
}

impl ScheduleRow for f64 {
    const WIDTH: usize = 1;
    const SHAPE: &'static str = "[t s, ω rad/s]";
    fn from_numbers(x: &[f64]) -> Self {
        x[0]
    }
    fn numbers(&self) -> Vec<f64> {
        vec![*self]
    }
}

impl ScheduleRow for [f64; 3] {
    const WIDTH: usize = 3;
    const SHAPE: &'static str = "[t s, x m, y m, ψ deg]";
    fn from_numbers(x: &[f64]) -> Self {
        [x[0], x[1], x[2]]
    }
    fn numbers(&self) -> Vec<f64> {
        self.to_vec()
    }
}

impl<T: ScheduleRow> Serialize for Schedule<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let rows: Vec<Vec<f64>> =
            self.rows.iter().map(|(t, v)| std::iter::once(*t).chain(v.numbers()).collect()).collect();
        rows.serialize(s)
    }
}

impl<'de, T: ScheduleRow> Deserialize<'de> for Schedule<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let raw = Vec::<Vec<f64>>::deserialize(d)?;
        let mut rows = Vec::with_capacity(raw.len());
        for (i, r) in raw.iter().enumerate() {
            if r.len() != T::WIDTH + 1 {
                return Err(D::Error::custom(format!(
                    "row {} has {} numbers; each row is {} ({} numbers)",
                    i + 1,
                    r.len(),
                    T::SHAPE,
                    T::WIDTH + 1
                )));
            }
            rows.push((r[0], T::from_numbers(&r[1..])));
        }
        Schedule::new(rows).ok_or_else(|| D::Error::custom(format!("needs at least one row {}", T::SHAPE)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_active_row_is_the_last_started_one_and_the_first_covers_earlier_times() {
        let s = Schedule::new(vec![(10.0, 1.0), (300.0, 2.0), (500.0, 3.0)]).expect("rows");
        assert_eq!(*s.at(0.0), 1.0, "before the first row");
        assert_eq!(*s.at(299.95), 1.0);
        assert_eq!(*s.at(300.0), 2.0, "a row is active from its start time on");
        assert_eq!(*s.at(1e9), 3.0);
        assert_eq!(s.next_after(300.0), Some(&(500.0, 3.0)));
        assert_eq!(s.next_after(500.0), None);
    }

    #[test]
    fn rows_round_trip_through_toml_and_bad_shapes_are_named() {
        #[derive(Debug, PartialEq, Serialize, Deserialize)]
        struct W {
            s: Schedule<[f64; 3]>,
        }
        let w = W { s: Schedule::new(vec![(0.0, [1.0, 2.0, 3.0]), (5.0, [4.0, 5.0, 6.0])]).expect("rows") };
        let text = toml::to_string(&w).expect("toml");
        assert_eq!(toml::from_str::<W>(&text).expect("parse"), w);
        let err = toml::from_str::<W>("s = [[0, 1, 2]]").expect_err("short row");
        assert!(err.message().contains("row 1 has 3 numbers"), "{}", err.message());
        let err = toml::from_str::<W>("s = []").expect_err("empty");
        assert!(err.message().contains("at least one row"), "{}", err.message());
    }
}
