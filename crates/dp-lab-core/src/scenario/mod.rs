//! Scenarios: the configuration of a run as serde structs (TOML in files, spec §13).
//!
//! - this module: the schema, one struct per part of the loop;
//! - [`presets`]: the paper's runs `paper1` and `paper2`, and `jonswap` (the table [`PRESETS`]);
//! - [`validate`]: the rules every configuration must keep, with physical bounds that keep a run
//!   meaningful and bounded in memory and time;
//! - [`file`](mod@file): reading a TOML file laid over a preset, with errors that name the key and line.
//!
//! The dotted-key vocabulary (`wave.omega`, `corrector.mode`, …) shared by the CLI's `--set`, the
//! GUI, the browser API and files is [`super::edit`].
//!
//! Units: SI, except that **angles are in degrees** here (the heading wave amplitude and the heading
//! set-points); the simulation converts them to radians.

pub mod file;
pub mod presets;
pub mod validate;

use serde::{Deserialize, Serialize};

use super::corrector::CorrectorMode;
use super::jonswap::JonswapParams;
use super::schedule::Schedule;
pub use super::thrusters::{ThrusterModel, ThrustersConfig};

pub use presets::{PRESETS, PresetInfo, force_equivalent_amplitude, preset_info, preset_list, preset_names};
pub use validate::multiple_of;

/// Which corrector drives the thrusters; `Switch` is the paper's astatic-then-dynamical run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, strum::IntoStaticStr)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
pub enum ModeSetting {
    /// Astatic (58) before `corrector.switch_time`, dynamical afterwards (paper, §5).
    Switch,
    /// Always astatic.
    Astatic,
    /// Always dynamical.
    Dynamical,
    /// Always off.
    Off,
    /// Always the fixed notch at `corrector.fixed_omega`.
    Fixed,
    /// Always the wave-filtering observer with PID (Fossen & Strand 1999), no corrector.
    WaveFilter,
}

impl ModeSetting {
    /// The word of `corrector.mode` in files, `--set` and the browser API.
    pub fn name(self) -> &'static str {
        self.into()
    }

    /// The corrector modes over time: the paper's switch is astatic from 0, dynamical from
    /// `switch_time_s`; every other setting is one mode throughout.
    pub fn schedule(self, switch_time_s: f64) -> Schedule<CorrectorMode> {
        let one = |m| Schedule::constant(m);
        match self {
            ModeSetting::Switch if switch_time_s > 0.0 => {
                Schedule::new(vec![(0.0, CorrectorMode::Astatic), (switch_time_s, CorrectorMode::Dynamical)])
                    .unwrap_or_else(|| one(CorrectorMode::Astatic))
            }
            ModeSetting::Switch | ModeSetting::Dynamical => one(CorrectorMode::Dynamical),
            ModeSetting::Astatic => one(CorrectorMode::Astatic),
            ModeSetting::Off => one(CorrectorMode::Off),
            ModeSetting::Fixed => one(CorrectorMode::Fixed),
            ModeSetting::WaveFilter => one(CorrectorMode::WaveFilter),
        }
    }
}

impl From<CorrectorMode> for ModeSetting {
    fn from(m: CorrectorMode) -> Self {
        match m {
            CorrectorMode::Astatic => ModeSetting::Astatic,
            CorrectorMode::Dynamical => ModeSetting::Dynamical,
            CorrectorMode::Off => ModeSetting::Off,
            CorrectorMode::Fixed => ModeSetting::Fixed,
            CorrectorMode::WaveFilter => ModeSetting::WaveFilter,
        }
    }
}

/// When the dynamical corrector is re-tuned (spec §10).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RetunePolicy {
    /// From ω̂ at every step.
    EveryStep,
    /// When |ω̂ − ω_tuned| exceeds `corrector.retune_threshold` or the set-point changes.
    Threshold,
    /// An oracle: tuned to the true wave frequency whenever it changes.
    Fixed,
}

/// The heading ψ_a at which the loop P(s) is linearised for the tuning (spec §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PsiA {
    /// ψ_a = ψ*, the operating point (default).
    Setpoint,
    /// ψ_a = y₃, the measured heading at the time of tuning.
    Measured,
}

/// The vessel model (1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VesselConfig {
    /// M \[kg, kg·m, kg·m²\], symmetric positive definite.
    pub mass: [[f64; 3]; 3],
    /// D \[N·s/m …\], with D + Dᵀ positive definite.
    pub damping: [[f64; 3]; 3],
}

fn default_lambda() -> f64 {
    super::wave_filter::DEFAULT_LAMBDA
}
fn default_bias_time() -> f64 {
    super::wave_filter::DEFAULT_BIAS_TIME_S
}
fn default_k3() -> [f64; 3] {
    super::wave_filter::DEFAULT_K3
}
fn default_ki() -> [f64; 3] {
    super::wave_filter::DEFAULT_KI
}

/// The observer gains of (5), diagonals, and the wave-filtering observer's own parameters (mode
/// `wave_filter`; absent in older files, which get MSS's defaults).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObserverConfig {
    /// diag K1 \[N/m, N/m, N·m/rad\], > 0.
    pub k1: [f64; 3],
    /// diag K2 \[1/s\], > 0 (also the wave filter's cut-off ω_c).
    pub k2: [f64; 3],
    /// λ, the relative damping of the wave filter's wave model.
    #[serde(default = "default_lambda")]
    pub lambda: f64,
    /// T_b \[s\], the time constant of the wave filter's leaky bias.
    #[serde(default = "default_bias_time")]
    pub bias_time_s: f64,
    /// diag K3 \[N/(m·s), N/(m·s), N·m/(rad·s)\], ≥ 0: the wave filter's bias gain.
    #[serde(default = "default_k3")]
    pub k3: [f64; 3],
}

/// The PD law (7), and the integral gain of the wave filter's PID.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerConfig {
    /// Kd, symmetric positive definite.
    pub kd: [[f64; 3]; 3],
    /// Kp, symmetric positive definite.
    pub kp: [[f64; 3]; 3],
    /// diag Ki \[N/(m·s), N/(m·s), N·m/(rad·s)\], ≥ 0 (0: PD on the wave filter's estimate).
    #[serde(default = "default_ki")]
    pub ki: [f64; 3],
}

/// The kind of sea: the paper's sinusoid, or an irregular JONSWAP sea around the same ω.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, strum::IntoStaticStr)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
pub enum SeaSpectrum {
    /// One sinusoid `A sin(ω t)` (57): the paper.
    #[default]
    Regular,
    /// JONSWAP with peak ω_p = the scheduled ω, realised by `wave.components` sinusoids.
    Jonswap,
}

impl SeaSpectrum {
    /// The name used in files and keys.
    pub fn name(self) -> &'static str {
        self.into()
    }
}

fn default_gamma() -> f64 {
    3.3
}
fn default_components() -> u32 {
    100
}
fn default_band() -> [f64; 2] {
    [0.3, 3.0]
}

/// The wave disturbance η_w (57), (59).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaveConfig {
    /// Amplitudes A (x \[m\], y \[m\], ψ \[deg\]), ≥ 0.
    pub amplitude: [f64; 3],
    /// Rows `[t_start s, ω rad/s]`, strictly increasing in time. `--set wave.omega=W` makes it `[[0, W]]`.
    pub schedule: Schedule<f64>,
    /// Keep the phase continuous when ω changes (otherwise `A sin(ω_new t)`, the paper's jump).
    pub phase_continuous: bool,
    /// Noise level: δ_i uniform in \[−noise·A_i, noise·A_i\], ≥ 0.
    pub noise: f64,
    /// Time a noise sample is held \[s\], a positive multiple of dt.
    pub noise_hold: f64,
    /// `regular` (the paper) or `jonswap` (irregular, peak = the scheduled ω).
    #[serde(default)]
    pub spectrum: SeaSpectrum,
    /// JONSWAP peak enhancement γ, 1 ≤ γ ≤ 10 (1 = Pierson–Moskowitz).
    #[serde(default = "default_gamma")]
    pub gamma: f64,
    /// Number of sinusoids of a JONSWAP sea.
    #[serde(default = "default_components")]
    pub components: u32,
    /// The band of a JONSWAP sea as multiples of the peak, `[lo, hi]`.
    #[serde(default = "default_band")]
    pub band: [f64; 2],
}

/// A slowly varying load d (1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadConfig {
    /// Constant load d0 \[N, N, N·m\] (current, wind).
    pub d0: [f64; 3],
}

/// The corrector (7), its mode and tuning policy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CorrectorConfig {
    /// Mode, or `switch` for the paper's astatic → dynamical run.
    pub mode: ModeSetting,
    /// Time of the switch in `switch` mode \[s\].
    pub switch_time: f64,
    /// Notch frequency of the `fixed` mode \[rad/s\].
    pub fixed_omega: f64,
    /// The wave filter's ω_o \[rad/s\]: 0 (default) follows the tuning in use (ω̂ through
    /// `retune`, as the dynamical notch does); otherwise held at this value, as `fixed_omega` holds
    /// the fixed notch (which it does not touch). Absent in older files.
    #[serde(default)]
    pub wave_filter_omega_rad_s: f64,
    /// Re-tuning policy of the dynamical corrector.
    pub retune: RetunePolicy,
    /// Threshold of the `threshold` policy \[rad/s\].
    pub retune_threshold: f64,
    /// Heading of the linearisation used by the tuning.
    pub psi_a: PsiA,
    /// α_i (2×2 Hurwitz, rows), per channel.
    pub alpha: [[[f64; 2]; 2]; 3],
    /// γ_i (1×2), per channel; (α_i, γ_i) observable.
    pub gamma: [[f64; 2]; 3],
}

/// The frequency estimator (37)–(51).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EstimatorConfig {
    /// Delay h \[s\], a multiple of dt, with ω̄h < π.
    pub h: f64,
    /// Gradient gain K (> 0).
    pub gain: f64,
    /// ω̲ \[rad/s\], 0 < ω̲ < ω̄.
    pub w_lo: f64,
    /// ω̄ \[rad/s\].
    pub w_hi: f64,
    /// ω̂(0) \[rad/s\], within \[ω̲, ω̄\].
    pub w_init: f64,
    /// Power-normalised gradient (true) or the paper's raw gradient (44).
    pub normalized: bool,
    /// Time constant of the power estimate \[s\] (> 0).
    pub tp: f64,
    /// Regularisation ε (≥ 0).
    pub eps: f64,
    /// Band-pass pre-filter on ỹ.
    pub prefilter: bool,
    /// Damping ζ of the pre-filter (> 0).
    pub prefilter_zeta: f64,
    /// Channels of ỹ used (x, y, ψ); at least one.
    pub channels: [bool; 3],
    /// Corner ω_w of a washout `s/(s + ω_w)` on ỹ before the delay lines \[rad/s\]: 0 = off, the
    /// paper's raw ỹ; else within (0, ω̲]. Absent in older files, and left out of written ones, when off.
    #[serde(default, skip_serializing_if = "crate::estimator::washout_is_off")]
    pub washout_rad_s: f64,
}

/// Everything a run needs (spec §13). Build one with [`ScenarioConfig::preset`] or from TOML.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioConfig {
    /// Name, for display.
    pub name: String,
    /// Duration of a headless run \[s\].
    pub t_end: f64,
    /// Fixed step of RK4 and of the estimator \[s\].
    pub dt: f64,
    /// Seed of the measurement noise.
    pub seed: u64,
    /// Rows `[t s, x m, y m, ψ deg]`, strictly increasing in time.
    pub setpoints: Schedule<[f64; 3]>,
    /// The vessel.
    pub vessel: VesselConfig,
    /// The observer.
    pub observer: ObserverConfig,
    /// The PD law.
    pub controller: ControllerConfig,
    /// The wave.
    pub wave: WaveConfig,
    /// The slowly varying load.
    pub load: LoadConfig,
    /// The corrector.
    pub corrector: CorrectorConfig,
    /// The frequency estimator.
    pub estimator: EstimatorConfig,
    /// The thrusters; absent in older files, which get the supply vessel's layout.
    #[serde(default)]
    pub thrusters: ThrustersConfig,
    /// The capability rose's settings; absent in older files, and left out when the defaults.
    #[serde(default, skip_serializing_if = "CapabilityConfig::is_default")]
    pub capability: CapabilityConfig,
}

/// The dynamic capability rose (`crate::capability`): what counts as holding position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CapabilityConfig {
    /// Largest distance from the set-point's position over the judged part of a run \[m\].
    pub footprint_m: f64,
    /// Largest heading error over the judged part of a run \[deg\].
    pub footprint_deg: f64,
    /// Length of one run \[s\]: on station at t = 0, the load built up over `ramp_s`, the rest
    /// judged (see `capability::dynamic`).
    pub run_s: f64,
    /// Time over which the load builds up linearly from 0 to its full value \[s\]; judged from
    /// its end to `run_s`. Absent in older files, which get the default.
    pub ramp_s: f64,
}

impl Default for CapabilityConfig {
    fn default() -> Self {
        Self { footprint_m: 5.0, footprint_deg: 3.0, run_s: 2400.0, ramp_s: 1800.0 }
    }
}

impl CapabilityConfig {
    /// The defaults, which files leave out.
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

impl ScenarioConfig {
    /// The number of fixed steps of a headless run: `t_end/dt` when `t_end` is a multiple of `dt`
    /// (to 1e-9 relative, as [`multiple_of`] judges), otherwise the whole steps that fit, so that a
    /// run never goes past `t_end` (10.03 s at dt = 0.05 s runs 200 steps, to 10 s).
    pub fn steps(&self) -> u64 {
        // `as` saturates; validation bounds t_end/dt.
        multiple_of(self.t_end, self.dt).unwrap_or_else(|| (self.t_end / self.dt).floor().max(0.0) as u64)
    }

    /// The time a headless run ends at: `steps() · dt` (≤ `t_end`).
    pub fn end_time(&self) -> f64 {
        self.steps() as f64 * self.dt
    }

    /// The cost of one step in steps of paper1: one, plus [`validate::bounds::COMPONENT_STEP_COST`]
    /// per sinusoid of an irregular sea (each costs a cosine per RK4 stage). Bounds the work of a
    /// command and of a link's start-up, which grow with the components as well as the steps.
    pub fn step_cost(&self) -> f64 {
        let sinusoids = match self.wave.spectrum {
            SeaSpectrum::Regular => 0.0,
            SeaSpectrum::Jonswap => f64::from(self.wave.components),
        };
        1.0 + sinusoids * validate::bounds::COMPONENT_STEP_COST
    }

    /// The set-point η* active at time t (x, y \[m\], ψ \[deg\] as configured).
    pub fn setpoint_at(&self, t_s: f64) -> [f64; 3] {
        *self.setpoints.at(t_s)
    }

    /// The wave frequency the schedule asks for at time t \[rad/s\].
    pub fn omega_at(&self, t_s: f64) -> f64 {
        *self.wave.schedule.at(t_s)
    }

    /// The parameters of the irregular sea, or `None` for the paper's sinusoid.
    pub fn irregular_sea(&self) -> Option<JonswapParams> {
        (self.wave.spectrum == SeaSpectrum::Jonswap).then_some(JonswapParams {
            gamma: self.wave.gamma,
            components: self.wave.components as usize,
            band: self.wave.band,
            seed: self.seed,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_valid_and_round_trip_through_toml() {
        for name in preset_names() {
            let c = ScenarioConfig::preset(name).expect("preset");
            c.validate().expect("valid");
            assert_eq!(ScenarioConfig::from_toml(&c.to_toml()).expect("parse"), c);
        }
    }

    #[test]
    fn amplitudes_are_the_force_equivalent_ones_of_spec_10() {
        let a = ScenarioConfig::paper1().wave.amplitude;
        assert!((a[0] - 2.729).abs() < 1e-3 && (a[1] - 1.750).abs() < 1e-3);
        assert!((a[2].to_radians() - 0.02576).abs() < 1e-5);
        assert!((ScenarioConfig::paper2().wave.amplitude[1] - 2.917).abs() < 1e-3);
    }
}
