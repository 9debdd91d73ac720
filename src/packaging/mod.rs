//! Packaging: turns FMU configurations and the built cdylib into `.fmu` archives and the
//! committed modelDescription copies. The `package_fmus` binary is a thin CLI over this; tests
//! use it to package FMUs they then import.
//!
//! Its parts: [`platform`] (the `binaries/` layout and the libraries one run ships),
//! [`generation_time`] (the reproducible `generationDateAndTime`), [`archive`] (the `.fmu`
//! zip and the files written), [`fmi3`] (the FMI 3.0 archives); this file holds the configurations and their preparation.

use std::fs;
use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::human::HumanDescription;
use crate::models::description::{check_variable_table, model_description_xml, DescriptionError};
use crate::models::{FmuConfig, ModelError, ModelKind, Variable};
use crate::robot::urdf::UrdfError;
use crate::robot::{InputKind, RobotDescription};

pub mod archive;
pub mod fmi3;
pub mod generation_time;
pub mod platform;
pub mod urdf;

pub use archive::{fmu_bytes, read_lib, write_fmu, write_model_description};
pub use fmi3::{
    fmu3_bytes, prepare3, prepare_all3, write_fmu3, write_model_description3, PreparedFmu3,
};
pub use generation_time::GenerationTime;
pub use platform::{
    cdylib_file_name, platform, Platform, Shipment, DARWIN64, LINUX64, PLATFORMS, WIN64,
};

/// Everything that can stop packaging, each with the file or FMU concerned.
#[derive(Debug, Error)]
pub enum PackageError {
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A robot description file is not valid JSON for a [`RobotDescription`].
    #[error("robot description {path}: {source}")]
    RobotJson {
        /// The file.
        path: PathBuf,
        /// Why.
        source: serde_json::Error,
    },
    /// A URDF robot could not be imported.
    #[error("URDF {path}: {source}")]
    Urdf {
        /// The URDF file.
        path: PathBuf,
        /// Why.
        source: UrdfError,
    },
    /// The built-in human a user robot is paired with is not among the configurations.
    #[error("no built-in human '{human}' to pair with robot '{robot}'")]
    MissingHuman {
        /// The human's name.
        human: &'static str,
        /// The robot's name.
        robot: String,
    },
    /// A model identifier that is not a C identifier.
    #[error("model identifier '{0}' must be non-empty ASCII letters, digits and '_', not starting with a digit")]
    BadIdentifier(String),
    /// Two configurations would produce the same FMU file.
    #[error("two configurations have the model identifier {0}")]
    Duplicate(String),
    /// The model of a configuration could not be built.
    #[error("{id}: the model could not be built: {source}")]
    Build {
        /// Model identifier.
        id: String,
        /// Why.
        source: ModelError,
    },
    /// The model's variable table breaks the standard's rules.
    #[error("{id}: {source}")]
    Table {
        /// Model identifier.
        id: String,
        /// Why.
        source: DescriptionError,
    },
    /// The cdylib to embed does not exist.
    #[error("the FMU binary {0} does not exist: run `cargo build --release` or pass --lib PATH")]
    MissingLib(PathBuf),
    /// A file or directory could not be written.
    #[error("cannot write {path}: {source}")]
    Write {
        /// The file or directory.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// No library for any platform was given.
    #[error("no FMU binary given: pass --lib or --lib-linux64/--lib-win64/--lib-darwin64")]
    NoLibrary,
    /// Two libraries were given for one platform.
    #[error("two FMU binaries for platform {0}")]
    DuplicatePlatform(&'static str),
    /// `SOURCE_DATE_EPOCH` is not a whole number of seconds (or the commit time is unknown).
    #[error("generation time: {0}")]
    GenerationTime(String),
    /// The zip archive could not be built.
    #[error("cannot build the archive {path}: {source}")]
    Zip {
        /// The archive.
        path: PathBuf,
        /// Why.
        source: zip::result::ZipError,
    },
}

/// The built-in human a user robot's safety controller is paired with.
pub fn default_human_name(robot: &RobotDescription) -> &'static str {
    match robot.input {
        InputKind::Acceleration => "body10",
        InputKind::Torque => "disk",
    }
}

/// SafetyController, ArmPlant and Baseline configurations for a user robot, shaped like the
/// built-in configuration of the same kind (which decides whether the model gets a human).
pub fn robot_configs(
    robot: &RobotDescription,
    builtins: &[FmuConfig],
) -> Result<Vec<FmuConfig>, PackageError> {
    let human_name = default_human_name(robot);
    let human: HumanDescription = builtins
        .iter()
        .filter(|c| c.kind == ModelKind::Human)
        .filter_map(|c| c.human.clone())
        .find(|h| h.name == human_name)
        .ok_or_else(|| PackageError::MissingHuman {
            human: human_name,
            robot: robot.name.clone(),
        })?;
    let kinds = [
        ModelKind::SafetyController,
        ModelKind::ArmPlant,
        ModelKind::Baseline,
    ];
    Ok(kinds
        .into_iter()
        .map(|kind| {
            let template = builtins.iter().filter(|c| c.kind == kind);
            let same_input = template
                .clone()
                .find(|c| c.robot.as_ref().is_some_and(|r| r.input == robot.input));
            let wants_human = match same_input.or_else(|| template.clone().next()) {
                Some(t) => t.human.is_some(),
                None => kind == ModelKind::SafetyController,
            };
            FmuConfig {
                kind,
                robot: Some(robot.clone()),
                human: wants_human.then(|| human.clone()),
            }
        })
        .collect())
}

/// For every safety controller among `configs`, one for `humans` copies of its human
/// (`SafetyController_<robot>_h<humans>`, capsules `human[1]` .. `human[humans * n]`).
pub fn multi_human_configs(configs: &[FmuConfig], humans: usize) -> Vec<FmuConfig> {
    configs
        .iter()
        .filter(|c| c.kind == ModelKind::SafetyController)
        .filter_map(|c| {
            let human = c.human.as_ref()?;
            Some(FmuConfig {
                human: Some(HumanDescription::repeated(human, humans)),
                ..c.clone()
            })
        })
        .collect()
}

/// Read a robot description (JSON) from a file.
pub fn read_robot(path: &Path) -> Result<RobotDescription, PackageError> {
    let text = fs::read_to_string(path).map_err(|source| PackageError::Read {
        path: path.into(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|source| PackageError::RobotJson {
        path: path.into(),
        source,
    })
}

/// A modelIdentifier is a C symbol prefix and a file name: keep it a C identifier.
pub fn check_identifier(id: &str) -> Result<(), PackageError> {
    let mut chars = id.chars();
    let first_ok = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    if first_ok && chars.all(|c| c.is_ascii_alphanumeric() || c == '_') {
        Ok(())
    } else {
        Err(PackageError::BadIdentifier(id.to_owned()))
    }
}

/// One FMU ready to be written: its configuration, model identifier and modelDescription.xml.
#[derive(Clone, Debug)]
pub struct PreparedFmu {
    /// What the FMU is.
    pub config: FmuConfig,
    /// Its modelIdentifier.
    pub id: String,
    /// Its modelDescription.xml as committed (without `generationDateAndTime`).
    pub xml: String,
    /// Its variable table (for the shipped description and the documentation).
    pub variables: Vec<Variable>,
}

/// Build the model of `config`, check its variable table and generate its modelDescription.
pub fn prepare(config: FmuConfig) -> Result<PreparedFmu, PackageError> {
    let id = config.model_identifier();
    check_identifier(&id)?;
    let model = config.build().map_err(|source| PackageError::Build {
        id: id.clone(),
        source,
    })?;
    let variables = model.variables();
    check_variable_table(variables).map_err(|source| PackageError::Table {
        id: id.clone(),
        source,
    })?;
    let xml = model_description_xml(&config, variables);
    Ok(PreparedFmu {
        config,
        id,
        xml,
        variables: variables.to_vec(),
    })
}

/// [`prepare`] every configuration; two with the same model identifier are an error.
pub fn prepare_all(configs: Vec<FmuConfig>) -> Result<Vec<PreparedFmu>, PackageError> {
    let mut prepared: Vec<PreparedFmu> = Vec::with_capacity(configs.len());
    for config in configs {
        let fmu = prepare(config)?;
        if prepared.iter().any(|p| p.id == fmu.id) {
            return Err(PackageError::Duplicate(fmu.id));
        }
        prepared.push(fmu);
    }
    Ok(prepared)
}

/// Package every configuration into `out` with the host cdylib at `lib_path` (the development
/// path; generation time from [`GenerationTime::from_environment`]); returns the paths of the
/// `.fmu` files in configuration order. Nothing is written unless every configuration
/// prepares and the library exists.
pub fn package(
    configs: Vec<FmuConfig>,
    lib_path: &Path,
    out: &Path,
) -> Result<Vec<PathBuf>, PackageError> {
    let prepared = prepare_all(configs)?;
    let lib = read_lib(lib_path)?;
    let shipment = Shipment::new(vec![(platform(), lib)], GenerationTime::from_environment()?)?;
    prepared
        .iter()
        .map(|fmu| write_fmu(fmu, &shipment, out))
        .collect()
}
#[cfg(test)]
mod tests {

    use crate::human::HumanCapsuleSpec;
    use crate::robot::DhJoint;

    use super::*;

    fn robot(name: &str, input: InputKind) -> RobotDescription {
        let joint = DhJoint::dh(0.0, 1.0, 0.0, [-1.0, 1.0, 1.0, 1.0]);
        RobotDescription {
            name: name.into(),
            description: String::new(),
            base: [0.0; 3],
            joints: vec![joint],
            capsules: vec![],
            input,
            dynamics: None,
            home: vec![0.0],
            sample_time: 0.01,
            tool: [0.0; 3],
        }
    }

    fn human(name: &str) -> HumanDescription {
        HumanDescription {
            name: name.into(),
            capsules: vec![HumanCapsuleSpec {
                part: "body".into(),
                radius: 0.3,
                min_distance: 0.05,
            }],
        }
    }

    fn builtins() -> Vec<FmuConfig> {
        let config = |kind, robot: Option<RobotDescription>, human: Option<HumanDescription>| {
            FmuConfig { kind, robot, human }
        };
        vec![
            config(
                ModelKind::SafetyController,
                Some(robot("big", InputKind::Acceleration)),
                Some(human("body10")),
            ),
            config(
                ModelKind::ArmPlant,
                Some(robot("big", InputKind::Acceleration)),
                None,
            ),
            config(ModelKind::Human, None, Some(human("body10"))),
            config(ModelKind::Human, None, Some(human("disk"))),
        ]
    }

    #[test]
    fn user_robots_get_the_human_matching_their_input() {
        let torque = robot_configs(&robot("mine", InputKind::Torque), &builtins()).unwrap();
        let kinds: Vec<_> = torque.iter().map(|c| c.kind).collect();
        assert_eq!(
            kinds,
            [
                ModelKind::SafetyController,
                ModelKind::ArmPlant,
                ModelKind::Baseline
            ]
        );
        assert_eq!(torque[0].human.as_ref().unwrap().name, "disk");
        assert!(torque[1].human.is_none(), "the built-in plant has no human");
        assert!(
            torque[2].human.is_none(),
            "no built-in baseline: only the controller gets one"
        );
        assert!(torque
            .iter()
            .all(|c| c.robot.as_ref().unwrap().name == "mine"));
        let acc = robot_configs(&robot("mine", InputKind::Acceleration), &builtins()).unwrap();
        assert_eq!(acc[0].human.as_ref().unwrap().name, "body10");
        assert_eq!(acc[0].model_identifier(), "SafetyController_mine");

        let no_disk: Vec<_> = builtins().into_iter().take(3).collect();
        assert!(matches!(
            robot_configs(&robot("r", InputKind::Torque), &no_disk),
            Err(PackageError::MissingHuman { human: "disk", .. })
        ));
    }

    #[test]
    fn identifiers_must_be_c_identifiers() {
        assert!(check_identifier("SafetyController_m16ib").is_ok());
        for bad in ["", "9lives", "Arm Plant", "Arm-Plant", "Bäse"] {
            assert!(check_identifier(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn duplicate_identifiers_are_refused() {
        let configs = crate::models::builtin_configs();
        let twice = vec![configs[0].clone(), configs[0].clone()];
        assert!(matches!(
            prepare_all(twice),
            Err(PackageError::Duplicate(id)) if id == "SafetyController_m16ib"
        ));
    }

    #[test]
    fn a_missing_library_writes_nothing() {
        let out = std::env::temp_dir().join(format!("corobot_pkg_missing_{}", std::process::id()));
        let configs = crate::models::builtin_configs();
        let err = package(configs, &out.join("no-such-lib.so"), &out).unwrap_err();
        assert!(matches!(err, PackageError::MissingLib(_)), "{err}");
        assert!(
            !out.exists(),
            "nothing is written before the library is read"
        );
    }
}
