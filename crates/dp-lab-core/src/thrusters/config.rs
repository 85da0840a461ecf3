//! The thrusters' plain data: how many, the types of one value per thruster and of T, the supply
//! vessel's default layout, the configuration (`thrusters.*`) and the words it is written in
//! (the model, the allocation, the failure rows and states). A leaf: the layout, the allocation,
//! the optimal allocation and the failures all build on it, and on nothing of each other's below.

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// Number of thrusters of the layout.
pub const N_THRUSTERS: usize = 6;

/// One value per thruster (u_1 … u_6).
pub type Thrusts = SVector<f64, N_THRUSTERS>;

/// The configuration matrix T (3×6), τ = T u.
pub type Configuration = SMatrix<f64, 3, N_THRUSTERS>;

/// Density of sea water ρ \[kg/m³\].
pub const RHO_KG_M3: f64 = 1025.0;

/// Default layout of the supply vessel (L = 76.2 m): x of u1…u6 \[m\] (four tunnels, two mains).
pub const SUPPLY_X_M: [f64; N_THRUSTERS] = [30.0, 22.0, -22.0, -30.0, -38.1, -38.1];
/// y of u1…u6 \[m\].
pub const SUPPLY_Y_M: [f64; N_THRUSTERS] = [0.0, 0.0, 0.0, 0.0, 8.0, -8.0];
/// Direction of the force of u1…u6 in the body frame \[deg\]: 90 = along body y (tunnel),
/// 0 = along body x (main propeller).
pub const SUPPLY_DIRECTION_DEG: [f64; N_THRUSTERS] = [90.0, 90.0, 90.0, 90.0, 0.0, 0.0];
/// Maximum thrust of u1…u6 \[N\].
pub const SUPPLY_MAX_N: [f64; N_THRUSTERS] = [2e5, 2e5, 2e5, 2e5, 7.99e5, 7.99e5];
/// Disc (duct) diameters of u1…u6 \[m\]: 2.0 m tunnels and 4.0 m main propellers, typical of a
/// 76 m supply vessel with these thrusts (assumed: the layout's source gives none). Only the absolute power
/// depends on them; the ratio of two modes' power does not.
pub const SUPPLY_DIAMETER_M: [f64; N_THRUSTERS] = [2.0, 2.0, 2.0, 2.0, 4.0, 4.0];

/// How the thrusters act on the vessel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, strum::IntoStaticStr)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
pub enum ThrusterModel {
    /// τ applied exactly (the paper); u is the allocated demand.
    #[default]
    Ideal,
    /// Each |u_i| clipped at its maximum; the vessel and observer get the achieved τ = T u.
    Limited,
}

impl ThrusterModel {
    /// The configuration word (`ideal`, `limited`).
    pub fn name(self) -> &'static str {
        self.into()
    }
}

/// The thrusters as configured (scenario key `thrusters.*`; angles in degrees).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ThrustersConfig {
    /// `ideal` or `limited`.
    pub model: ThrusterModel,
    /// Allocation weights w_i (W = diag w), > 0: a larger weight makes a thruster work less.
    pub weights: [f64; N_THRUSTERS],
    /// Positions x_i along the body x-axis (forward) \[m\].
    pub x: [f64; N_THRUSTERS],
    /// Positions y_i along the body y-axis (starboard) \[m\].
    pub y: [f64; N_THRUSTERS],
    /// Force directions α_i in the body frame \[deg\] (0 = forward, 90 = starboard).
    pub direction: [f64; N_THRUSTERS],
    /// Maximum thrusts \[N\], > 0.
    #[serde(rename = "max_N")]
    pub max_n: [f64; N_THRUSTERS],
    /// Disc diameters \[m\], > 0 (momentum-theory power).
    pub diameter_m: [f64; N_THRUSTERS],
    /// Time constant T of the first-order thrust lag in `limited` \[s\]; 0 = none.
    pub time_constant: f64,
    /// `pseudo_inverse` (the default) or `optimal`; left out of written files when the default.
    #[serde(skip_serializing_if = "Allocation::is_default")]
    pub allocation: Allocation,
    /// Thrusters failed off from t = 0, numbers 1…6 (u1…u6).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub failed: Vec<u32>,
    /// Scheduled failures and restorations, rows `[t s, thruster 1…6, "off" | "stuck" | "restore"]`
    /// in time order.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub failures: Vec<FailureRow>,
}

impl Default for ThrustersConfig {
    fn default() -> Self {
        Self {
            model: ThrusterModel::Ideal,
            weights: [1.0; 6],
            x: SUPPLY_X_M,
            y: SUPPLY_Y_M,
            direction: SUPPLY_DIRECTION_DEG,
            max_n: SUPPLY_MAX_N,
            diameter_m: SUPPLY_DIAMETER_M,
            time_constant: 0.0,
            allocation: Allocation::PseudoInverse,
            failed: Vec::new(),
            failures: Vec::new(),
        }
    }
}

/// How τ is shared among the thrusters (scenario key `thrusters.allocation`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, strum::IntoStaticStr)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
pub enum Allocation {
    /// The weighted pseudo-inverse, then a clip per thruster (`limited`).
    #[default]
    PseudoInverse,
    /// The least weighted Σ u² within the limits (an exact QP).
    Optimal,
}

impl Allocation {
    /// The configuration word.
    pub fn name(self) -> &'static str {
        self.into()
    }

    /// The default, which files leave out.
    pub fn is_default(&self) -> bool {
        *self == Allocation::PseudoInverse
    }
}

/// What a row of `thrusters.failures` does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, strum::IntoStaticStr)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
pub enum FailureKind {
    /// The thruster gives nothing.
    Off,
    /// The thruster is held at its maximum in the direction of its last command.
    Stuck,
    /// The thruster works again.
    Restore,
}

impl FailureKind {
    /// The configuration word.
    pub fn name(self) -> &'static str {
        self.into()
    }
}

/// One row of `thrusters.failures`: `[t s, thruster 1…6, kind]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FailureRow(pub f64, pub u32, pub FailureKind);

/// What one thruster does now.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum ThrusterState {
    /// Allocated as usual.
    #[default]
    Working,
    /// Gives nothing.
    Off,
    /// Gives this thrust whatever the command \[N\].
    Stuck(f64),
}

impl ThrusterState {
    /// The thrust it is held at, if it has failed.
    pub fn fixed_n(self) -> Option<f64> {
        match self {
            ThrusterState::Working => None,
            ThrusterState::Off => Some(0.0),
            ThrusterState::Stuck(u) => Some(u),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Allocation, FailureKind, ThrusterModel};
    use crate::corrector::CorrectorMode;
    use crate::scenario::{ModeSetting, SeaSpectrum};

    /// The word serde writes for a unit variant.
    fn serde_word<T: serde::Serialize>(v: T) -> String {
        match toml::Value::try_from(v) {
            Ok(toml::Value::String(s)) => s,
            other => panic!("a unit variant serialises as a string, got {other:?}"),
        }
    }

    #[test]
    fn every_configuration_word_is_the_one_serde_reads_and_writes() {
        let mut pairs: Vec<(String, &str)> = Vec::new();
        pairs.extend(CorrectorMode::ALL.iter().map(|m| (serde_word(m), m.name())));
        let settings = [ModeSetting::Switch, ModeSetting::Astatic, ModeSetting::WaveFilter];
        pairs.extend(settings.map(|m| (serde_word(m), m.name())));
        pairs.extend([SeaSpectrum::Regular, SeaSpectrum::Jonswap].map(|s| (serde_word(s), s.name())));
        pairs.extend([ThrusterModel::Ideal, ThrusterModel::Limited].map(|m| (serde_word(m), m.name())));
        pairs.extend([Allocation::PseudoInverse, Allocation::Optimal].map(|a| (serde_word(a), a.name())));
        pairs.extend(
            [FailureKind::Off, FailureKind::Stuck, FailureKind::Restore].map(|k| (serde_word(k), k.name())),
        );
        for (serde, name) in &pairs {
            assert_eq!(serde, name);
        }
        assert!(pairs.iter().any(|(_, n)| *n == "wave_filter"), "two-word variants are snake_case");
        assert!(pairs.iter().any(|(_, n)| *n == "pseudo_inverse"));
    }
}
