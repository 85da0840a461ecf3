//! The event markers of the time plots: a vertical line at each event, with its legend group and
//! hover text.

use egui::Color32;

use super::{BLUE, GREEN, GREY, PURPLE, RED};
use crate::sim::events::{Event, EventKind};
use crate::sim::simulation::BLEND_PERIODS;
use crate::sim::{CorrectorMode, Key};

/// A marker: a vertical line at an event.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Simulated time \[s\].
    pub t: f64,
    /// Legend group.
    pub group: &'static str,
    /// What happened, for the hover text.
    pub text: String,
    pub(super) color: Color32,
}

/// The markers of the events in `[lo, hi]`. Configuration changes of one key that follow each other
/// closely (a slider being dragged) become one marker, the first.
pub fn markers<'a>(events: impl Iterator<Item = &'a Event>, lo: f64, hi: f64) -> Vec<Marker> {
    let merge_within = (hi - lo) / 200.0;
    let mut out: Vec<Marker> = Vec::new();
    let mut last_config: Vec<(Key, f64)> = Vec::new();
    for e in events.filter(|e| e.t >= lo && e.t <= hi) {
        let (group, text, color) = match &e.kind {
            EventKind::Mode(CorrectorMode::WaveFilter) => (
                "mode switch",
                format!(
                    "corrector → wave_filter, switching over {BLEND_PERIODS} of its wave periods \
                     (the old law eased out, so the vessel is not left drifting)"
                ),
                RED,
            ),
            EventKind::Mode(m) => ("mode switch", format!("corrector → {}", m.name()), RED),
            EventKind::Omega(w) => ("ω change", format!("wave ω → {w} rad/s"), BLUE),
            EventKind::Setpoint(sp) => (
                "set-point",
                format!("set-point → ({:.1} m, {:.1} m, {:.1}°)", sp.x, sp.y, sp.z.to_degrees()),
                GREEN,
            ),
            EventKind::Edited(edit) => {
                let key = edit.key();
                let recent = last_config.iter_mut().find(|(k, _)| *k == key);
                match recent {
                    Some((_, t)) if e.t - *t <= merge_within => {
                        *t = e.t;
                        continue;
                    }
                    Some((_, t)) => *t = e.t,
                    None => last_config.push((key, e.t)),
                }
                ("config change", format!("{} = {}", key.name(), edit.value_text()), GREY)
            }
            EventKind::TuningFailed => {
                ("tuning failed", "tuning failed; the last good tuning is kept".to_string(), RED)
            }
            EventKind::EstimatorReset => ("ω̂ reset", "estimator reset".to_string(), PURPLE),
            EventKind::Thruster(t) => ("thruster", t.describe(), RED),
        };
        out.push(Marker { t: e.t, group, text, color });
    }
    out
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use super::*;
    use crate::sim::Edit;

    fn ev(t: f64, kind: EventKind) -> Event {
        Event { t, kind }
    }

    #[test]
    fn dragging_a_slider_makes_one_marker_and_other_events_are_kept() {
        let events = [
            ev(1.0, EventKind::Edited(Edit::WaveOmega(0.40))),
            ev(1.05, EventKind::Edited(Edit::WaveOmega(0.41))),
            ev(1.10, EventKind::Edited(Edit::WaveOmega(0.42))),
            ev(1.10, EventKind::Edited(Edit::EstimatorH(3.0))),
            ev(2.0, EventKind::Mode(CorrectorMode::Off)),
            ev(3.0, EventKind::Setpoint(Vector3::new(1.0, 2.0, 0.5))),
            ev(50.0, EventKind::Edited(Edit::WaveOmega(0.5))),
            ev(150.0, EventKind::Omega(0.3)),
        ];
        let m = markers(events.iter(), 0.0, 100.0);
        let groups: Vec<_> = m.iter().map(|m| (m.t, m.group)).collect();
        assert_eq!(
            groups,
            vec![
                (1.0, "config change"),
                (1.10, "config change"),
                (2.0, "mode switch"),
                (3.0, "set-point"),
                (50.0, "config change"),
            ]
        );
        assert!(m[2].text.contains("off"));
        let switch = markers([ev(4.0, EventKind::Mode(CorrectorMode::WaveFilter))].iter(), 0.0, 10.0);
        assert!(switch[0].text.contains("switching over 2 of its wave periods"), "{}", switch[0].text);
        assert_eq!(m[0].text, "wave.omega = 0.4");
    }
}
