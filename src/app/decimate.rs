//! Min/max decimation to the plot's pixel width.
//!
//! A whole run holds up to 65 536 samples per signal; a plot is a few hundred pixels wide. For every
//! pixel column the decimator keeps the smallest and the largest value (in the order they occurred),
//! so that a drawn line looks exactly like the full one — peaks and the envelope of the
//! wave-frequency oscillation are never lost — while at most `2 × columns` points are drawn.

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
        let c = ((t - self.lo) * self.per_column).floor();
        // Samples left or right of the range still go to the first or last column: a line must
        // reach the plot's edge.
        let c = if c.is_finite() { c.clamp(0.0, (self.columns - 1) as f64) as usize } else { 0 };
        if self.column != Some(c) {
            self.flush();
            self.column = Some(c);
            for (b, v) in self.buckets.iter_mut().zip(values) {
                *b = Bucket { min: [t, v], max: [t, v] };
            }
            return;
        }
        for (b, v) in self.buckets.iter_mut().zip(values) {
            if v < b.min[1] || !b.min[1].is_finite() {
                b.min = [t, v];
            }
            if v > b.max[1] || !b.max[1].is_finite() {
                b.max = [t, v];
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

#[cfg(test)]
mod tests {
    use super::*;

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
