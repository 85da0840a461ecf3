//! The y axes of the plots: a range with room above and below the data, and labelled ticks on the
//! 1-2-5 ladder (at least three on every plot, SI prefixes for thrusts of 10⁵–10⁷ N). Shared by the
//! time plots and the frequency response.

use std::ops::RangeInclusive;

use egui_plot::GridMark;

/// Room between two labelled y ticks \[points\]: small enough that the shortest plot (60 points)
/// labels three ticks.
pub const Y_LABEL_SPACING: f32 = 10.0;

/// The tick labels' spacing for egui_plot's `AxisHints::label_spacing`: labels `min` points apart
/// or more, all at full strength. egui_plot fades the labels of a finer tick level in over its
/// spacing range (the text colour at √strength alpha): at 1280 px in presentation mode the time
/// axis's labels were drawn #B0B0B0 on #F8F8F8, 2.0:1. A range a hundredth of a point wide
/// shows a level's labels whole or not at all.
pub fn unfaded(min: f32) -> RangeInclusive<f32> {
    min..=min + 0.01
}

/// A plot's y axis: its range and the step of its labelled ticks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct YAxis {
    /// The range shown.
    pub lo: f64,
    /// The range shown.
    pub hi: f64,
    /// The step of the labelled ticks, from the 1-2-5 ladder.
    pub step: f64,
}

/// The y axis of a plot `height` points tall: the data's range, at least `min_span` wide, with
/// 10 % of it free above and below so that no line runs along an edge; then a step of the 1-2-5
/// ladder for about one labelled tick per 28 points (three at least), and the range widened to
/// whole steps and a fifth of a step more (so that the edge ticks' labels are drawn whole), which puts at
/// least three labelled ticks on every plot and at least `Y_LABEL_SPACING` points between them.
pub fn y_axis(data_lo: f64, data_hi: f64, min_span: f64, height: f32) -> YAxis {
    let (mid, span) = if data_lo.is_finite() && data_hi.is_finite() {
        (0.5 * (data_lo + data_hi), (data_hi - data_lo).max(min_span))
    } else {
        (0.0, min_span)
    };
    let span = if span > 0.0 && span.is_finite() { span } else { 1.0 };
    let (lo, hi) = (mid - 0.6 * span, mid + 0.6 * span);
    let wanted = f64::from((height / 28.0).clamp(3.0, 8.0));
    let step = step_125((hi - lo) / wanted);
    let pad = 0.2 * step;
    YAxis { lo: (lo / step).floor() * step - pad, hi: (hi / step).ceil() * step + pad, step }
}

/// The smallest step of the 1-2-5 ladder (…, 0.5, 1, 2, 5, 10, …) at or above `at_least`.
fn step_125(at_least: f64) -> f64 {
    let decade = 10f64.powf(at_least.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|s| *s >= at_least * (1.0 - 1e-9))
        .unwrap_or(10.0 * decade)
}

/// The y grid of `axis` within `bounds`: labelled ticks at whole steps, minor lines at a fifth of
/// a step (a half for a step of 2).
pub fn ticks_125(bounds: (f64, f64), step: f64) -> Vec<GridMark> {
    if !(step > 0.0 && bounds.1 > bounds.0) {
        return Vec::new();
    }
    let mantissa = step / 10f64.powf(step.log10().floor());
    let minor = if (mantissa - 2.0).abs() < 1e-6 { step / 2.0 } else { step / 5.0 };
    let first = (bounds.0 / minor).ceil() as i64;
    let last = ((bounds.1 / minor).floor() as i64).min(first + 400);
    (first..=last)
        .map(|k| {
            let value = k as f64 * minor;
            let major = (value / step).round() * step;
            if (value - major).abs() < minor * 1e-6 {
                GridMark { value: major, step_size: step }
            } else {
                GridMark { value, step_size: minor }
            }
        })
        .collect()
}

/// Tick labels with an SI prefix (2.5 M rather than 2500000): thrusts are 10⁵–10⁷ N.
pub fn si_tick(mark: GridMark, range: &RangeInclusive<f64>) -> String {
    if mark.value.abs() < mark.step_size * 1e-6 {
        return "0".into();
    }
    let scale = range.start().abs().max(range.end().abs());
    let (div, prefix) = if scale >= 1e6 {
        (1e6, "M")
    } else if scale >= 1e4 {
        (1e3, "k")
    } else {
        (1.0, "")
    };
    let step = mark.step_size / div;
    let decimals = if step >= 1.0 { 0 } else { (-step.log10()).ceil().clamp(0.0, 6.0) as usize };
    format!("{:.*}{prefix}", decimals, mark.value / div)
}
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_plot_labels_at_least_three_ticks_in_steps_of_1_2_5_with_room_at_the_edges() {
        for height in [60.0, 85.0, 120.0, 200.0, 400.0] {
            for (lo, hi) in
                [(-4.2e5, 4.4e5), (0.0, 1.0), (-1.2e6, 3.7e6), (0.28, 0.52), (-2.0, 2.0), (7.0, 9.5)]
            {
                let y = y_axis(lo, hi, 0.0, height);
                let marks = ticks_125((y.lo, y.hi), y.step);
                let labelled: Vec<f64> =
                    marks.iter().filter(|m| m.step_size == y.step).map(|m| m.value).collect();
                assert!(labelled.len() >= 3, "{lo}..{hi} at {height} px: {labelled:?}");
                let px = f64::from(height) * y.step / (y.hi - y.lo);
                assert!(px >= f64::from(Y_LABEL_SPACING), "{lo}..{hi} at {height} px: {px} px apart");
                let mantissa = y.step / 10f64.powf(y.step.log10().floor());
                assert!([1.0, 2.0, 5.0].iter().any(|m| (m - mantissa).abs() < 1e-6), "a step of {}", y.step);
                let margin = 0.1 * (hi - lo) - 1e-9;
                assert!(lo - y.lo >= margin && y.hi - hi >= margin, "{lo}..{hi}: {y:?}");
            }
        }
    }

    #[test]
    fn ticks_use_si_prefixes() {
        let mark = GridMark { value: 2_500_000.0, step_size: 500_000.0 };
        assert_eq!(si_tick(mark, &(-3e6..=3e6)), "2.5M");
        let mark = GridMark { value: 0.45, step_size: 0.05 };
        assert_eq!(si_tick(mark, &(0.2..=0.7)), "0.45");
    }
}
