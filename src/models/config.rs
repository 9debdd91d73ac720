//! What an FMU is: model kind plus the robot and human descriptions it was packaged with.
//!
//! The packaging step writes this as `resources/config.json`; `fmi2Instantiate` reads it back
//! and checks the GUID, which is a hash of it, so a modelDescription and a binary built from
//! different descriptions are never mixed up.

use serde::{Deserialize, Serialize};

use crate::human::HumanDescription;
use crate::robot::{Robot, RobotDescription};

use super::{FmuModel, ModelError};

/// The four kinds of model the library ships.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ModelKind {
    /// The safe set algorithm: the product.
    SafetyController,
    /// Robot plant: double integrator or rigid-body dynamics.
    ArmPlant,
    /// Baseline (efficiency) controller.
    Baseline,
    /// Human motion source.
    Human,
}

impl ModelKind {
    /// Prefix of the model identifier, e.g. `SafetyController`.
    pub fn prefix(self) -> &'static str {
        match self {
            ModelKind::SafetyController => "SafetyController",
            ModelKind::ArmPlant => "ArmPlant",
            ModelKind::Baseline => "Baseline",
            ModelKind::Human => "Human",
        }
    }
}

/// Everything needed to build one FMU model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FmuConfig {
    /// Which model.
    pub kind: ModelKind,
    /// Robot description (safety controller, plant, baseline).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<RobotDescription>,
    /// Human description (safety controller, human).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub human: Option<HumanDescription>,
}

impl FmuConfig {
    /// `modelIdentifier`: `<Kind>_<robot>` or, for the human source, `Human_<human>`.
    pub fn model_identifier(&self) -> String {
        let suffix = match (self.kind, &self.robot, &self.human) {
            (ModelKind::Human, _, Some(h)) => h.name.as_str(),
            (_, Some(r), _) => r.name.as_str(),
            (_, None, Some(h)) => h.name.as_str(),
            (_, None, None) => "unconfigured",
        };
        format!("{}_{}", self.kind.prefix(), suffix)
    }

    /// Canonical JSON (what goes into `resources/config.json`).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("config serializes")
    }

    /// Parse the JSON written by [`FmuConfig::to_json`].
    pub fn from_json(text: &str) -> Result<Self, ModelError> {
        serde_json::from_str(text).map_err(|e| ModelError::Config(format!("config.json: {e}")))
    }

    /// GUID: a 128-bit FNV-1a hash of the canonical JSON, formatted as a UUID in braces.
    pub fn guid(&self) -> String {
        let json = self.to_json();
        let hi = fnv1a64(json.as_bytes(), 0xcbf2_9ce4_8422_2325);
        let lo = fnv1a64(json.as_bytes(), 0x6c62_272e_07bb_0142);
        let h = ((hi as u128) << 64) | lo as u128;
        format!(
            "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
            (h >> 96) as u32,
            (h >> 80) as u16,
            (h >> 64) as u16,
            (h >> 48) as u16,
            h & 0xffff_ffff_ffff
        )
    }

    /// The robot of this configuration, whose model kind needs one.
    pub(super) fn required_robot(&self) -> Result<Robot, ModelError> {
        let description = self.robot.clone().ok_or_else(|| {
            ModelError::Config(format!("{} needs a robot description", self.kind.prefix()))
        })?;
        Robot::new(description).map_err(|e| ModelError::Config(e.to_string()))
    }

    /// Build the model this configuration describes.
    pub fn build(&self) -> Result<Box<dyn FmuModel>, ModelError> {
        super::build_model(self)
    }
}

fn fnv1a64(bytes: &[u8], seed: u64) -> u64 {
    bytes.iter().fold(seed, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}
