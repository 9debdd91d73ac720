//! Packaging: turns FMU configurations and the built cdylib into `.fmu` archives and the
//! committed modelDescription copies. The `package_fmus` binary is a thin CLI over this; tests
//! use it to package FMUs they then import.

use std::fs;
use std::io::{Cursor, Write};
use std::path::{Path, PathBuf};

use thiserror::Error;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::documentation::index_html;
use crate::human::HumanDescription;
use crate::models::description::{
    check_variable_table, model_description_xml, shipped_model_description_xml, DescriptionError,
};
use crate::models::{FmuConfig, ModelError, ModelKind, Variable};
use crate::robot::urdf::UrdfError;
use crate::robot::{InputKind, RobotDescription};

pub mod urdf;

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

/// Platform directory and shared-library naming of the FMI 2.0 `binaries/` layout.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Platform {
    /// `binaries/<dir>`, e.g. `linux64`.
    pub dir: &'static str,
    /// File name prefix cargo gives a cdylib (`lib` on Unix).
    pub lib_prefix: &'static str,
    /// Shared-library extension without the dot, e.g. `so`.
    pub lib_ext: &'static str,
}

/// `binaries/linux64/<id>.so`.
pub const LINUX64: Platform = Platform {
    dir: "linux64",
    lib_prefix: "lib",
    lib_ext: "so",
};
/// `binaries/win64/<id>.dll`.
pub const WIN64: Platform = Platform {
    dir: "win64",
    lib_prefix: "",
    lib_ext: "dll",
};
/// `binaries/darwin64/<id>.dylib` (one universal x86_64 + arm64 binary).
pub const DARWIN64: Platform = Platform {
    dir: "darwin64",
    lib_prefix: "lib",
    lib_ext: "dylib",
};
/// Every platform FMUs are shipped for, in archive order.
pub const PLATFORMS: [Platform; 3] = [LINUX64, WIN64, DARWIN64];

/// The platform this crate is compiled for.
pub fn platform() -> Platform {
    if cfg!(target_os = "windows") {
        WIN64
    } else if cfg!(target_os = "macos") {
        DARWIN64
    } else {
        LINUX64
    }
}

/// File name cargo gives this crate's cdylib, e.g. `libcorobot_safety.so`.
pub fn cdylib_file_name() -> String {
    let p = platform();
    format!("{}corobot_safety.{}", p.lib_prefix, p.lib_ext)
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

fn pretty<T: serde::Serialize>(value: &T) -> String {
    serde_json::to_string_pretty(value).expect("descriptions serialize")
}

/// A UTC time in whole seconds since 1970, written as `generationDateAndTime`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GenerationTime {
    /// Seconds since 1970-01-01T00:00:00Z.
    pub epoch_seconds: i64,
}

impl GenerationTime {
    /// Parse `SOURCE_DATE_EPOCH`-style text: a whole number of seconds.
    pub fn parse(text: &str) -> Result<Self, PackageError> {
        let epoch_seconds = text.trim().parse().map_err(|_| {
            PackageError::GenerationTime(format!(
                "SOURCE_DATE_EPOCH must be whole seconds since 1970, not '{text}'"
            ))
        })?;
        Ok(GenerationTime { epoch_seconds })
    }

    /// From `SOURCE_DATE_EPOCH`, else the commit time of `HEAD` (`git log -1 --format=%ct`
    /// in the working directory), so that packaging one commit twice gives the same FMUs.
    pub fn from_environment() -> Result<Self, PackageError> {
        if let Ok(text) = std::env::var("SOURCE_DATE_EPOCH") {
            return GenerationTime::parse(&text);
        }
        let output = std::process::Command::new("git")
            .args(["log", "-1", "--format=%ct"])
            .output()
            .map_err(|e| PackageError::GenerationTime(format!("set SOURCE_DATE_EPOCH ({e})")))?;
        if !output.status.success() {
            return Err(PackageError::GenerationTime(
                "set SOURCE_DATE_EPOCH: no git commit to take the time from".into(),
            ));
        }
        GenerationTime::parse(&String::from_utf8_lossy(&output.stdout))
    }

    /// `YYYY-MM-DDThh:mm:ssZ` (xs:dateTime in UTC).
    pub fn xs_date_time(self) -> String {
        let days = self.epoch_seconds.div_euclid(86_400);
        let secs = self.epoch_seconds.rem_euclid(86_400);
        let (year, month, day) = civil_from_days(days);
        format!(
            "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
            secs / 3600,
            secs % 3600 / 60,
            secs % 60
        )
    }
}

/// Proleptic Gregorian (year, month, day) of a day count since 1970-01-01 (H. Hinnant's
/// `civil_from_days`).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let month = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let year = yoe + era * 400 + i64::from(month <= 2);
    (year, month, day)
}

/// What one packaging run puts into every FMU besides its own model: one library per
/// platform and the generation time.
#[derive(Clone, Debug)]
pub struct Shipment {
    /// The cdylib of each platform, at most one per platform.
    pub libs: Vec<(Platform, Vec<u8>)>,
    /// `generationDateAndTime` of every modelDescription.xml.
    pub generated_at: GenerationTime,
}

impl Shipment {
    /// Check the libraries (at least one, one per platform) and sort them by [`PLATFORMS`].
    pub fn new(
        mut libs: Vec<(Platform, Vec<u8>)>,
        generated_at: GenerationTime,
    ) -> Result<Self, PackageError> {
        if libs.is_empty() {
            return Err(PackageError::NoLibrary);
        }
        let rank = |p: &Platform| PLATFORMS.iter().position(|q| q == p);
        libs.sort_by_key(|(p, _)| rank(p));
        if let Some(pair) = libs.windows(2).find(|w| w[0].0 == w[1].0) {
            return Err(PackageError::DuplicatePlatform(pair[0].0.dir));
        }
        Ok(Shipment { libs, generated_at })
    }
}

/// The `.fmu` archive of one FMU, in memory: modelDescription.xml (with
/// `generationDateAndTime`), `binaries/<platform>/<id>.<ext>` for every library of the
/// shipment, documentation/index.html, resources/config.json (read by fmi2Instantiate) and,
/// for information, resources/robot.json and resources/human.json. Entries are in a fixed
/// order with a fixed time stamp, so the same inputs give the same bytes.
pub fn fmu_bytes(fmu: &PreparedFmu, shipment: &Shipment) -> Result<Vec<u8>, zip::result::ZipError> {
    let xml = shipped_model_description_xml(
        &fmu.config,
        &fmu.variables,
        &shipment.generated_at.xs_date_time(),
    );
    let dirs: Vec<&str> = shipment.libs.iter().map(|(p, _)| p.dir).collect();
    let mut entries: Vec<(String, &[u8])> = vec![("modelDescription.xml".into(), xml.as_bytes())];
    for (p, lib) in &shipment.libs {
        entries.push((format!("binaries/{}/{}.{}", p.dir, fmu.id, p.lib_ext), lib));
    }
    let documentation = index_html(&fmu.config, &fmu.variables, &dirs);
    let config = fmu.config.to_json();
    entries.push(("documentation/index.html".into(), documentation.as_bytes()));
    entries.push(("resources/config.json".into(), config.as_bytes()));
    let robot = fmu.config.robot.as_ref().map(pretty);
    let human = fmu.config.human.as_ref().map(pretty);
    if let Some(robot) = &robot {
        entries.push(("resources/robot.json".into(), robot.as_bytes()));
    }
    if let Some(human) = &human {
        entries.push(("resources/human.json".into(), human.as_bytes()));
    }
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default());
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    for (name, bytes) in entries {
        let mode = if name.starts_with("binaries/") {
            0o755
        } else {
            0o644
        };
        zip.start_file(name, options.unix_permissions(mode))?;
        zip.write_all(bytes)?;
    }
    Ok(zip.finish()?.into_inner())
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<(), PackageError> {
    if let Some(dir) = path.parent() {
        fs::create_dir_all(dir).map_err(|source| PackageError::Write {
            path: dir.into(),
            source,
        })?;
    }
    fs::write(path, bytes).map_err(|source| PackageError::Write {
        path: path.into(),
        source,
    })
}

/// Read the cdylib to embed; a missing file is [`PackageError::MissingLib`].
pub fn read_lib(lib_path: &Path) -> Result<Vec<u8>, PackageError> {
    if !lib_path.is_file() {
        return Err(PackageError::MissingLib(lib_path.into()));
    }
    fs::read(lib_path).map_err(|source| PackageError::Read {
        path: lib_path.into(),
        source,
    })
}

/// Write `<dir>/<modelIdentifier>.xml` of one FMU; returns the path.
pub fn write_model_description(fmu: &PreparedFmu, dir: &Path) -> Result<PathBuf, PackageError> {
    let path = dir.join(format!("{}.xml", fmu.id));
    write_file(&path, fmu.xml.as_bytes())?;
    Ok(path)
}

/// Write `<out>/<modelIdentifier>.fmu` of one FMU with the libraries of `shipment`; returns
/// the path.
pub fn write_fmu(
    fmu: &PreparedFmu,
    shipment: &Shipment,
    out: &Path,
) -> Result<PathBuf, PackageError> {
    let path = out.join(format!("{}.fmu", fmu.id));
    let bytes = fmu_bytes(fmu, shipment).map_err(|source| PackageError::Zip {
        path: path.clone(),
        source,
    })?;
    write_file(&path, &bytes)?;
    Ok(path)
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
    use std::io::Read;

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

    fn shipment() -> Shipment {
        let libs = vec![
            (WIN64, b"MZ not really a library".to_vec()),
            (LINUX64, b"\x7fELF not really a library".to_vec()),
        ];
        Shipment::new(libs, GenerationTime { epoch_seconds: 0 }).unwrap()
    }

    #[test]
    fn the_archive_has_the_fmi_layout() {
        let config = crate::models::builtin_configs()
            .into_iter()
            .find(|c| c.kind == ModelKind::SafetyController)
            .unwrap();
        let fmu = prepare(config).unwrap();
        let shipment = shipment();
        let bytes = fmu_bytes(&fmu, &shipment).unwrap();
        let mut archive = zip::ZipArchive::new(Cursor::new(bytes)).unwrap();
        let names: Vec<String> = archive.file_names().map(str::to_owned).collect();
        let mut read = |name: &str| {
            let mut text = Vec::new();
            archive
                .by_name(name)
                .unwrap_or_else(|e| panic!("{name}: {e}"))
                .read_to_end(&mut text)
                .unwrap();
            text
        };
        let id = &fmu.id;
        assert_eq!(
            names,
            [
                "modelDescription.xml".to_owned(),
                format!("binaries/linux64/{id}.so"),
                format!("binaries/win64/{id}.dll"),
                "documentation/index.html".into(),
                "resources/config.json".into(),
                "resources/robot.json".into(),
                "resources/human.json".into(),
            ],
            "platforms in PLATFORMS order, whatever order they were given in"
        );
        for (p, lib) in &shipment.libs {
            assert_eq!(
                &read(&format!("binaries/{}/{id}.{}", p.dir, p.lib_ext)),
                lib
            );
        }
        let xml = String::from_utf8(read("modelDescription.xml")).unwrap();
        assert_eq!(
            xml.replacen("\n  generationDateAndTime=\"1970-01-01T00:00:00Z\"", "", 1),
            fmu.xml,
            "the shipped description is the committed one plus the generation time"
        );
        let html = String::from_utf8(read("documentation/index.html")).unwrap();
        for var in &fmu.variables {
            assert!(
                html.contains(&format!("<code>{}</code>", var.name)),
                "{}",
                var.name
            );
        }
        let config =
            FmuConfig::from_json(std::str::from_utf8(&read("resources/config.json")).unwrap())
                .unwrap();
        assert_eq!(
            config, fmu.config,
            "fmi2Instantiate reads back exactly the packaged config"
        );
        let robot: RobotDescription =
            serde_json::from_slice(&read("resources/robot.json")).unwrap();
        assert_eq!(Some(robot), fmu.config.robot);
    }

    #[test]
    fn a_shipment_needs_one_library_per_platform() {
        let t = GenerationTime { epoch_seconds: 0 };
        assert!(matches!(
            Shipment::new(vec![], t),
            Err(PackageError::NoLibrary)
        ));
        let twice = vec![(DARWIN64, vec![1]), (LINUX64, vec![2]), (DARWIN64, vec![3])];
        assert!(matches!(
            Shipment::new(twice, t),
            Err(PackageError::DuplicatePlatform("darwin64"))
        ));
    }

    /// Oracle: count whole years and months from 1970 (or back from it) with the Gregorian
    /// leap rule, a day at a time within the month.
    fn naive_date(days: i64) -> (i64, u32, u32) {
        let leap = |y: i64| (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
        let year_len = |y: i64| if leap(y) { 366 } else { 365 };
        let (mut year, mut rest) = (1970, days);
        while rest < 0 {
            year -= 1;
            rest += year_len(year);
        }
        while rest >= year_len(year) {
            rest -= year_len(year);
            year += 1;
        }
        let months = [
            31,
            if leap(year) { 29 } else { 28 },
            31,
            30,
            31,
            30,
            31,
            31,
            30,
            31,
            30,
            31,
        ];
        let mut month = 0;
        while rest >= months[month] {
            rest -= months[month];
            month += 1;
        }
        (year, month as u32 + 1, rest as u32 + 1)
    }

    #[test]
    fn generation_time_is_the_gregorian_utc_date() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand::rngs::StdRng::seed_from_u64(12);
        // 1900..2400, with the century and leap-day edges.
        let mut seconds: Vec<i64> = (0..2000)
            .map(|_| rng.gen_range(-2_208_988_800..13_569_465_600))
            .collect();
        seconds.extend([
            0,
            -1,
            951_782_400,
            951_868_799,
            4_107_456_000,
            4_107_542_399,
        ]);
        for s in seconds {
            let (y, m, d) = naive_date(s.div_euclid(86_400));
            let r = s.rem_euclid(86_400);
            let want = format!(
                "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
                r / 3600,
                r / 60 % 60,
                r % 60
            );
            assert_eq!(
                GenerationTime { epoch_seconds: s }.xs_date_time(),
                want,
                "{s}"
            );
        }
        assert_eq!(GenerationTime::parse(" 42\n").unwrap().epoch_seconds, 42);
        for bad in ["", "1.5", "yesterday"] {
            assert!(GenerationTime::parse(bad).is_err(), "{bad}");
        }
    }
}
