//! Min/max decimation to the plot's pixel width.
//!
//! A whole run holds up to 65 536 samples per signal; a plot is a few hundred pixels wide. For every
//! pixel column the decimator keeps the smallest and the largest value (in the order they occurred),
//! so that a drawn line looks exactly like the full one — peaks and the envelope of the
//! wave-frequency oscillation are never lost — while at most `2 × columns` points are drawn.
//!
//! Going through 65 536 samples every frame was most of a frame with the whole-run window (45 %
//! of it, measured). [`Blocks`] therefore keeps, incrementally, the extremes of every
//! [`BLOCK`] consecutive samples; when a column holds many blocks the decimator takes the blocks
//! instead of the samples. The extremes are the same values; only a block that straddles two
//! columns lands whole in the first one, which moves a point by less than a block (8 samples) in
//! time, a fraction of a pixel at that zoom.

use std::collections::VecDeque;

use crate::sim::Sample;
use crate::sim::history::History;

/// Decimates `N` signals sampled at the same, increasing times in one pass.
#[derive(Debug)]
pub struct Decimator<const N: usize> {
    lo: f64,
    per_column: f64,
    columns: usize,
    column: Option<usize>,
    buckets: [Bucket; N],
    out: [Vec<[f64; 2]>; N],
}

#[derive(Debug, Clone, Copy)]
struct Bucket {
    min: [f64; 2],
    max: [f64; 2],
}

impl<const N: usize> Decimator<N> {
    /// A decimator of the time range `[lo, hi]` into `columns` columns (at least 1).
    pub fn new(lo: f64, hi: f64, columns: usize) -> Self {
        let columns = columns.max(1);
        let span = if hi > lo { hi - lo } else { 1.0 };
        Self {
            lo,
            per_column: columns as f64 / span,
            columns,
            column: None,
            buckets: [Bucket { min: [0.0; 2], max: [0.0; 2] }; N],
            out: std::array::from_fn(|_| Vec::with_capacity(2 * columns + 2)),
        }
    }

    /// Adds the values of the `N` signals at time `t` (times must not decrease). Non-finite values
    /// are skipped for their signal's min/max (they cannot be drawn).
    pub fn push(&mut self, t: f64, values: [f64; N]) {
        let points = values.map(|v| [t, v]);
        self.push_block(t, &points, &points);
    }

    /// Adds a block of samples starting at time `t`, by each signal's extremes (with their
    /// times): the block belongs to the column of `t`, and non-finite extremes never win.
    pub fn push_block(&mut self, t: f64, min: &[[f64; 2]; N], max: &[[f64; 2]; N]) {
        let c = ((t - self.lo) * self.per_column).floor();
        // Samples left or right of the range still go to the first or last column: a line must
        // reach the plot's edge.
        let c = if c.is_finite() { c.clamp(0.0, (self.columns - 1) as f64) as usize } else { 0 };
        if self.column != Some(c) {
            self.flush();
            self.column = Some(c);
            for ((b, lo), hi) in self.buckets.iter_mut().zip(min).zip(max) {
                *b = Bucket { min: *lo, max: *hi };
            }
            return;
        }
        for ((b, lo), hi) in self.buckets.iter_mut().zip(min).zip(max) {
            if lo[1] < b.min[1] || !b.min[1].is_finite() {
                b.min = *lo;
            }
            if hi[1] > b.max[1] || !b.max[1].is_finite() {
                b.max = *hi;
            }
        }
    }

    fn flush(&mut self) {
        if self.column.is_none() {
            return;
        }
        for (b, out) in self.buckets.iter().zip(self.out.iter_mut()) {
            let (first, second) = if b.min[0] <= b.max[0] { (b.min, b.max) } else { (b.max, b.min) };
            if first[1].is_finite() {
                out.push(first);
            }
            if second != first && second[1].is_finite() {
                out.push(second);
            }
        }
    }

    /// The decimated points of every signal.
    pub fn finish(mut self) -> [Vec<[f64; 2]>; N] {
        self.flush();
        self.out
    }
}

/// The points of a time line that its pixels show: every point whose omission moves the line by
/// less than `tolerance_px` vertically is dropped. `px_per` is the plot's scale, pixels per unit of
/// `[t, value]`; times must not decrease.
///
/// Min/max decimation keeps two points per pixel column; where the line is smooth (a held
/// position, a set-point, thrust with the wave frequency filtered out) most of them lie on the
/// straight line between their neighbours. Software WebGL pays per triangle (egui draws six per
/// segment of a 1.6 px line): the time plots drew more than 28 000 of the page's 59 000
/// triangles a frame (`web/trace.mjs --draws`).
/// This is the sleeve algorithm (Zhao & Saalfeld 1997): from the last kept point, the slopes that
/// pass within the tolerance of every point since narrow to a cone; the first point outside it
/// ends the segment at the point before. One pass, and every dropped point is within the
/// tolerance of the drawn line; the wave's every extreme breaks the cone and stays.
pub fn simplify(points: &[[f64; 2]], px_per: [f64; 2], tolerance_px: f64) -> Vec<[f64; 2]> {
    let [sx, sy] = px_per;
    if points.len() <= 2 || !(sx > 0.0 && sy > 0.0 && sx.is_finite() && sy.is_finite()) {
        return points.to_vec();
    }
    let mut out = Vec::with_capacity(points.len().min(64));
    let mut anchor = points[0];
    out.push(anchor);
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    let mut last = anchor;
    let cone = |from: [f64; 2], p: [f64; 2]| {
        let (dx, dy) = ((p[0] - from[0]) * sx, (p[1] - from[1]) * sy);
        (dx > 0.0).then(|| (dy / dx, (dy - tolerance_px) / dx, (dy + tolerance_px) / dx))
    };
    for &p in &points[1..] {
        match cone(anchor, p) {
            Some((slope, p_lo, p_hi)) if (lo..=hi).contains(&slope) => {
                (lo, hi) = (lo.max(p_lo), hi.min(p_hi));
            }
            _ => {
                // `last` ends the segment and starts the next; p opens the next cone.
                if last != anchor {
                    out.push(last);
                    anchor = last;
                }
                (lo, hi) = match cone(anchor, p) {
                    Some((_, p_lo, p_hi)) => (p_lo, p_hi),
                    None => {
                        // No time between them (or p before it): p is kept as it is.
                        out.push(p);
                        anchor = p;
                        (f64::NEG_INFINITY, f64::INFINITY)
                    }
                };
            }
        }
        last = p;
    }
    if last != anchor {
        out.push(last);
    }
    out
}

/// Samples per block of [`Blocks`].
pub const BLOCK: usize = 8;

/// The extremes of up to [`BLOCK`] consecutive samples, per signal, with their times.
#[derive(Debug, Clone, Copy)]
struct Block<const N: usize> {
    t0: f64,
    count: usize,
    min: [[f64; 2]; N],
    max: [[f64; 2]; N],
}

impl<const N: usize> Block<N> {
    fn new(t: f64, values: [f64; N]) -> Self {
        Self { t0: t, count: 1, min: values.map(|v| [t, v]), max: values.map(|v| [t, v]) }
    }

    fn add(&mut self, t: f64, values: [f64; N]) {
        for ((lo, hi), v) in self.min.iter_mut().zip(self.max.iter_mut()).zip(values) {
            if v < lo[1] || !lo[1].is_finite() {
                *lo = [t, v];
            }
            if v > hi[1] || !hi[1].is_finite() {
                *hi = [t, v];
            }
        }
        self.count += 1;
    }
}

/// The history's samples as blocks of [`BLOCK`], kept up to date frame by frame: each sample is
/// read once when it arrives, not once per frame. A new run (a reset, a preset, a link, an import,
/// a restart, an undo) is told by the history's identity ([`History::run_id`]), not by what the
/// samples hold, and starts over.
#[derive(Debug, Default)]
pub struct Blocks<const N: usize> {
    blocks: VecDeque<Block<N>>,
    /// The run taken in, and the time of the last sample taken in from it.
    last: Option<(u64, f64)>,
}

impl<const N: usize> Blocks<N> {
    /// Takes in the samples that arrived since the last call (`read` gives a sample's `N` values)
    /// and drops the blocks that left the ring.
    pub fn update(&mut self, history: &History, read: impl Fn(&Sample) -> [f64; N]) {
        let run = history.run_id();
        // The same run only goes forward; a latest sample before the last one taken in would be
        // another run, so it starts over too.
        let same_run = self.last.is_some_and(|(r, t)| r == run && history.latest().is_some_and(|s| s.t >= t));
        if !same_run {
            self.blocks.clear();
            self.last = None;
        }
        let (from, taken) = (self.last.map_or(f64::NEG_INFINITY, |(_, t)| t), self.last.is_some());
        for s in history.since(from).skip_while(|s| taken && s.t <= from) {
            let values = read(s);
            match self.blocks.back_mut() {
                Some(b) if b.count < BLOCK => b.add(s.t, values),
                _ => self.blocks.push_back(Block::new(s.t, values)),
            }
            self.last = Some((run, s.t));
        }
        // A block goes when its first sample has left the ring (at most BLOCK − 1 samples early).
        let first = history.get(0).map_or(f64::INFINITY, |s| s.t);
        while self.blocks.front().is_some_and(|b| b.t0 < first) {
            self.blocks.pop_front();
        }
    }

    /// Feeds the blocks that start at or after `t_from` to `d`.
    pub fn feed(&self, t_from: f64, d: &mut Decimator<N>) {
        let start = self.blocks.partition_point(|b| b.t0 < t_from);
        for b in self.blocks.range(start..) {
            d.push_block(b.t0, &b.min, &b.max);
        }
    }

    /// Blocks held.
    pub fn len(&self) -> usize {
        self.blocks.len()
    }

    /// No block yet.
    pub fn is_empty(&self) -> bool {
        self.blocks.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{ScenarioConfig, Simulation};

    /// Through blocks, a long run decimates to the same extremes per column as sample by sample,
    /// and follows a ring that drops old samples and a restart.
    #[test]
    fn blocks_decimate_like_the_samples_and_follow_the_ring_and_a_restart() {
        let mut sim = Simulation::with_history(ScenarioConfig::paper1(), 4096).expect("paper1");
        let read = |s: &Sample| [s.tau.x, s.eta.y];
        let mut blocks = Blocks::<2>::default();
        for round in 0..3 {
            for _ in 0..3000 {
                sim.step().expect("step");
            }
            blocks.update(sim.history(), read);
            let h = sim.history();
            let (lo, hi) = (h.get(0).map_or(0.0, |s| s.t), h.latest().map_or(0.0, |s| s.t));
            let n = blocks.len() * BLOCK;
            assert!(n + BLOCK >= h.len() && n <= h.len() + BLOCK, "round {round}: {n} samples in blocks");
            let columns = 64; // 64 samples (8 blocks) per column
            let mut by_sample = Decimator::<2>::new(lo, hi, columns);
            for s in h.iter() {
                by_sample.push(s.t, read(s));
            }
            let mut by_block = Decimator::<2>::new(lo, hi, columns);
            blocks.feed(lo, &mut by_block);
            let (a, b) = (by_sample.finish(), by_block.finish());
            for k in 0..2 {
                let extreme =
                    |p: &Vec<[f64; 2]>, f: fn(f64, f64) -> f64| p.iter().map(|q| q[1]).fold(p[0][1], f);
                assert_eq!(extreme(&a[k], f64::max), extreme(&b[k], f64::max), "round {round}");
                assert_eq!(extreme(&a[k], f64::min), extreme(&b[k], f64::min), "round {round}");
                assert!(b[k].len() <= 2 * columns && b[k].windows(2).all(|w| w[0][0] <= w[1][0]));
                // Every point drawn is a sample of the run, and about as many points are drawn.
                for q in &b[k] {
                    let s = h.since(q[0]).next().expect("a sample at that time");
                    assert_eq!((s.t, read(s)[k]), (q[0], q[1]), "round {round}");
                }
                assert!(b[k].len().abs_diff(a[k].len()) <= a[k].len() / 10, "round {round}");
            }
        }
        sim.reset();
        for _ in 0..100 {
            sim.step().expect("step");
        }
        blocks.update(sim.history(), read);
        assert_eq!(blocks.len(), 100usize.div_ceil(BLOCK), "a restart starts the blocks over");
    }

    /// A run that replaces another is taken in afresh even when its newest sample equals the
    /// last one taken in (two runs of one scenario agree up to their first difference): the
    /// blocks then hold the new run's extremes, not the old run's.
    #[test]
    fn blocks_start_over_for_another_run_whatever_its_samples() {
        let mut sim = Simulation::with_history(ScenarioConfig::paper1(), 4096).expect("paper1");
        for _ in 0..400 {
            sim.step().expect("step");
        }
        let read = |s: &Sample| [s.tau.x];
        let mut blocks = Blocks::<1>::default();
        blocks.update(sim.history(), read);
        // Another run: the same newest sample, but a thrust of 1 GN at first.
        let mut other = History::new(4096);
        for (k, s) in sim.history().iter().enumerate() {
            let mut s = *s;
            if k < 100 {
                s.tau.x = 1e9;
            }
            other.push(&s);
        }
        blocks.update(&other, read);
        let mut d = Decimator::<1>::new(0.0, 20.0, 2);
        blocks.feed(0.0, &mut d);
        let [pts] = d.finish();
        let peak = pts.iter().map(|p| p[1]).fold(f64::MIN, f64::max);
        assert_eq!(peak, 1e9, "the new run's extremes: {pts:?}");
        assert_eq!(blocks.len(), 400usize.div_ceil(BLOCK));
        // Back to the first run, stepped on: its samples, each once.
        for _ in 0..40 {
            sim.step().expect("step");
        }
        blocks.update(sim.history(), read);
        blocks.update(sim.history(), read);
        assert_eq!(blocks.len(), 440usize.div_ceil(BLOCK), "each sample once");
    }

    #[test]
    fn keeps_the_extremes_of_each_column_in_time_order() {
        let mut d = Decimator::<1>::new(0.0, 2.0, 2);
        for (t, v) in [(0.0, 1.0), (0.3, 5.0), (0.6, -2.0), (0.9, 0.0), (1.0, 3.0), (1.5, 3.0)] {
            d.push(t, [v]);
        }
        let [pts] = d.finish();
        assert_eq!(pts, vec![[0.3, 5.0], [0.6, -2.0], [1.0, 3.0]]);
    }

    #[test]
    fn a_long_signal_shrinks_to_twice_the_width_and_keeps_its_peaks() {
        let n = 65_536;
        let cols = 500;
        let mut d = Decimator::<2>::new(0.0, n as f64 * 0.05, cols);
        let mut peak = f64::MIN;
        for k in 0..n {
            let t = k as f64 * 0.05;
            let v = (0.455 * t).sin() * (1.0 + t / 1000.0);
            peak = peak.max(v);
            d.push(t, [v, -v]);
        }
        let [a, b] = d.finish();
        assert!(a.len() <= 2 * cols && b.len() <= 2 * cols, "{} points", a.len());
        assert!(a.len() > cols, "both extremes of most columns are kept");
        let kept = a.iter().map(|p| p[1]).fold(f64::MIN, f64::max);
        assert_eq!(kept, peak, "the global peak survives decimation");
        assert!(a.windows(2).all(|w| w[0][0] <= w[1][0]), "points stay in time order");
    }

    /// The vertical distance \[px\] from `p` to the polyline `line` at p's time.
    fn off_line(line: &[[f64; 2]], p: [f64; 2], [_, sy]: [f64; 2]) -> f64 {
        let i = line.partition_point(|q| q[0] < p[0]);
        let y = if i == 0 {
            line[0][1]
        } else if i == line.len() {
            line[i - 1][1]
        } else {
            let (a, b) = (line[i - 1], line[i]);
            if b[0] == a[0] { b[1] } else { a[1] + (b[1] - a[1]) * (p[0] - a[0]) / (b[0] - a[0]) }
        };
        ((p[1] - y) * sy).abs()
    }

    /// A held value with a step, a slow ramp and a wave of a few pixels per period, decimated
    /// as the plot does: simplified, every point stays within the tolerance of the drawn line,
    /// every extreme is kept, and the smooth parts shrink to a few points.
    #[test]
    fn simplify_keeps_what_a_pixel_shows_and_drops_the_rest() {
        let (n, cols) = (20_000, 400);
        let px = [cols as f64 / (n as f64 * 0.05), 90.0 / 4.0];
        let signal = |t: f64| match t {
            t if t < 300.0 => 1.0,
            t if t < 600.0 => -1.0 + t / 1000.0,
            t => 0.5 * (0.455 * t).sin(),
        };
        let mut d = Decimator::<1>::new(0.0, n as f64 * 0.05, cols);
        for k in 0..n {
            let t = k as f64 * 0.05;
            d.push(t, [signal(t)]);
        }
        let [full] = d.finish();
        let drawn = simplify(&full, px, 0.3);
        for p in &full {
            let off = off_line(&drawn, *p, px);
            assert!(off <= 0.3 + 1e-9, "a point {p:?} is {off} px off the drawn line");
        }
        let extreme = |pts: &[[f64; 2]], f: fn(f64, f64) -> f64| pts.iter().map(|q| q[1]).fold(pts[0][1], f);
        assert_eq!(extreme(&drawn, f64::max), extreme(&full, f64::max));
        assert_eq!(extreme(&drawn, f64::min), extreme(&full, f64::min));
        let smooth = drawn.iter().filter(|p| p[0] < 600.0).count();
        let smooth_full = full.iter().filter(|p| p[0] < 600.0).count();
        assert!(smooth <= 12, "{smooth} points for a step and a ramp (of {smooth_full})");
        let wave = drawn.len() - smooth;
        assert!(wave * 10 >= (full.len() - smooth_full) * 6, "the wave keeps its shape: {wave} points");
        assert_eq!(drawn.first(), full.first());
        assert_eq!(drawn.last(), full.last());
    }

    #[test]
    fn simplify_survives_short_lines_equal_times_and_a_degenerate_scale() {
        assert_eq!(simplify(&[], [1.0, 1.0], 0.3), Vec::<[f64; 2]>::new());
        let two = [[0.0, 1.0], [1.0, 5.0]];
        assert_eq!(simplify(&two, [1.0, 1.0], 0.3), two.to_vec());
        let same_t = [[0.0, 0.0], [1.0, 0.0], [1.0, 9.0], [2.0, 9.0], [3.0, 9.0]];
        assert_eq!(simplify(&same_t, [1.0, 1.0], 0.3), vec![[0.0, 0.0], [1.0, 0.0], [1.0, 9.0], [3.0, 9.0]]);
        let flat = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
        assert_eq!(simplify(&flat, [f64::NAN, 1.0], 0.3), flat.to_vec());
        assert_eq!(simplify(&flat, [1.0, 1.0], 0.3), vec![[0.0, 0.0], [2.0, 0.0]]);
    }

    #[test]
    fn skips_non_finite_values_and_survives_degenerate_ranges() {
        let mut d = Decimator::<1>::new(5.0, 5.0, 0);
        d.push(5.0, [f64::NAN]);
        d.push(5.0, [1.0]);
        d.push(f64::NAN, [2.0]);
        let [pts] = d.finish();
        assert!(pts.iter().all(|p| p[1].is_finite()));
        assert!(!pts.is_empty());
    }
}
