//! The wave disturbance `η_w` added to the measurement (57), (59), spec §10 and §13.
//!
//! `η_w,i(t) = A_i sin(ω t + φ) + δ_i(t)`: one sinusoid with the same phase in all channels, a
//! frequency schedule, and seeded uniform noise δ held for a chosen time. When ω changes, the
//! phase either jumps (`A sin(ω1 t)`, as in (59)) or stays continuous.
//!
//! With `wave.spectrum = "jonswap"` the sinusoid is replaced by an irregular sea
//! `η_w,i = A_i s(t)` ([`super::jonswap`]) whose peak is the scheduled ω: the schedule, the ω
//! slider and the "true ω" keep their meaning as the peak, and the components are rebuilt from the
//! same seed whenever the peak changes. The held segment still carries ω_p and its phase, which the
//! wave-frequency fit uses.

use nalgebra::Vector3;

use super::jonswap::{IrregularSea, JonswapParams};
use super::rng::SplitMix64;
use super::schedule::Schedule;

/// The frequency and phase of the sinusoid over one step (held, spec §14 step 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveSegment {
    /// ω \[rad/s\].
    pub omega_rad_s: f64,
    /// φ \[rad\], so that the wave is `A sin(ω t + φ)`.
    pub phase_rad: f64,
}

impl WaveSegment {
    /// The phase of the sinusoid at time t \[rad\].
    pub fn phase_at(&self, t_s: f64) -> f64 {
        self.omega_rad_s * t_s + self.phase_rad
    }
}

/// The sinusoid's schedule and the segment active now; for an irregular sea, its realisation.
#[derive(Debug, Clone, PartialEq)]
pub struct Waves {
    /// ω (the peak ω_p of an irregular sea) over time \[rad/s\].
    schedule: Schedule<f64>,
    /// Keep the phase continuous when ω changes (otherwise `A sin(ω_new t)`).
    pub phase_continuous: bool,
    pub(crate) active: Option<WaveSegment>,
    /// `Some` for a JONSWAP sea.
    irregular: Option<JonswapParams>,
    /// The realisation for the active peak, valid when `built` says so.
    pub(crate) sea: IrregularSea,
    pub(crate) built: Option<(f64, JonswapParams)>,
}

impl Waves {
    /// A schedule (validated: non-empty, increasing times, ω > 0); `irregular` for a JONSWAP sea.
    pub fn new(schedule: Schedule<f64>, phase_continuous: bool, irregular: Option<JonswapParams>) -> Self {
        Self {
            schedule,
            phase_continuous,
            active: None,
            irregular,
            sea: IrregularSea::default(),
            built: None,
        }
    }

    /// Replaces the schedule and the sea while running; the current phase is kept as the starting
    /// point. An irregular sea is rebuilt at the next [`Waves::hold`] if its parameters changed.
    pub fn set_schedule(
        &mut self,
        schedule: Schedule<f64>,
        phase_continuous: bool,
        irregular: Option<JonswapParams>,
    ) {
        self.schedule = schedule;
        self.phase_continuous = phase_continuous;
        self.irregular = irregular;
    }

    /// The irregular sea held now, `None` for the paper's sinusoid.
    pub fn irregular(&self) -> Option<&IrregularSea> {
        self.irregular.is_some().then_some(&self.sea)
    }

    /// The ω the schedule asks for at time t.
    pub fn scheduled_omega(&self, t_s: f64) -> f64 {
        *self.schedule.at(t_s)
    }

    /// Selects the segment to hold over the step starting at `t_k`; returns it and whether ω changed.
    /// An irregular sea is (re)built here for the segment's peak.
    pub fn hold(&mut self, t_k: f64) -> (WaveSegment, bool) {
        let held = self.hold_segment(t_k);
        if let Some(p) = self.irregular {
            let key = (held.0.omega_rad_s, p);
            if self.built != Some(key) {
                self.sea.rebuild(key.0, &p);
                self.built = Some(key);
            }
        }
        held
    }

    fn hold_segment(&mut self, t_k: f64) -> (WaveSegment, bool) {
        let omega = self.scheduled_omega(t_k);
        match self.active {
            Some(seg) if seg.omega_rad_s == omega => (seg, false),
            Some(seg) => {
                let phase_rad = if self.phase_continuous { seg.phase_at(t_k) - omega * t_k } else { 0.0 };
                let next = WaveSegment { omega_rad_s: omega, phase_rad };
                self.active = Some(next);
                (next, true)
            }
            None => {
                let next = WaveSegment { omega_rad_s: omega, phase_rad: 0.0 };
                self.active = Some(next);
                (next, false)
            }
        }
    }

    /// The segment held now (after the first [`Waves::hold`]).
    pub fn active(&self) -> Option<WaveSegment> {
        self.active
    }
}

/// `A ∘ sin(ω t + φ)` for a held segment, at any (RK4 stage) time.
pub fn sinusoid(amplitude: &Vector3<f64>, segment: &WaveSegment, t_s: f64) -> Vector3<f64> {
    amplitude * libm::sin(segment.phase_at(t_s))
}

/// The wave motion without noise at any (RK4 stage) time: the paper's sinusoid, or `A s(t)` of an
/// irregular sea.
pub fn wave_motion(
    amplitude: &Vector3<f64>,
    segment: &WaveSegment,
    irregular: Option<&IrregularSea>,
    t_s: f64,
) -> Vector3<f64> {
    match irregular {
        None => sinusoid(amplitude, segment, t_s),
        Some(sea) => amplitude * sea.unit_at(t_s),
    }
}

/// Measurement noise δ: i.i.d. uniform in `[−n A_i, n A_i]`, a new sample every `hold_steps` steps.
#[derive(Debug, Clone, PartialEq)]
pub struct Noise {
    pub(crate) rng: SplitMix64,
    /// Steps a sample is held (noise_hold / dt).
    pub hold_steps: u64,
    pub(crate) unit: Vector3<f64>,
}

impl Noise {
    /// A seeded noise source.
    pub fn new(seed: u64, hold_steps: u64) -> Self {
        Self { rng: SplitMix64::new(seed), hold_steps: hold_steps.max(1), unit: Vector3::zeros() }
    }

    /// Draws a new sample at step k when k is a multiple of the hold; samples are drawn whatever the
    /// noise level, so that the sequence depends only on the seed.
    pub fn hold(&mut self, step: u64) {
        if step.is_multiple_of(self.hold_steps) {
            for j in 0..3 {
                self.unit[j] = self.rng.next_symmetric();
            }
        }
    }

    /// The held δ for noise level `level` (fraction of the amplitude).
    pub fn sample(&self, level: f64, amplitude: &Vector3<f64>) -> Vector3<f64> {
        amplitude.component_mul(&self.unit) * level
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phase_jump_restarts_the_sinusoid_as_in_eq_59() {
        let mut w = Waves::new(Schedule::new(vec![(0.0, 0.455), (300.0, 0.3)]).expect("rows"), false, None);
        w.hold(299.95);
        let (seg, changed) = w.hold(300.0);
        assert!(changed);
        assert_eq!(seg.phase_at(310.0), 0.3 * 310.0);
    }

    #[test]
    fn continuous_phase_has_no_jump_at_the_switch() {
        let mut w = Waves::new(Schedule::new(vec![(0.0, 0.455), (300.0, 0.3)]).expect("rows"), true, None);
        let (before, _) = w.hold(299.95);
        let (after, _) = w.hold(300.0);
        assert!((before.phase_at(300.0) - after.phase_at(300.0)).abs() < 1e-12);
    }

    #[test]
    fn noise_is_uniform_within_the_level_and_held() {
        let mut n = Noise::new(1, 2);
        let a = Vector3::new(2.0, 1.0, 0.1);
        let mut max: f64 = 0.0;
        let mut sum = 0.0;
        let mut prev = Vector3::zeros();
        for k in 0..20_000 {
            n.hold(k);
            let d = n.sample(0.2, &a);
            if k % 2 == 1 {
                assert_eq!(d, prev, "held between draws");
            }
            prev = d;
            max = max.max((d.x / 2.0).abs());
            sum += d.x;
        }
        assert!(max <= 0.2 && max > 0.199);
        assert!((sum / 20_000.0).abs() < 0.01);
    }
}
