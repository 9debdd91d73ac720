//! Packager: builds the `.fmu` archives (and optionally the committed modelDescription copies)
//! from the built-in configurations and user robot descriptions.

use std::fs;
use std::io::{Cursor, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use corobot_safety::human::HumanDescription;
use corobot_safety::models::description::{
    check_variable_table, model_description_xml, DescriptionError,
};
use corobot_safety::models::{builtin_configs, FmuConfig, ModelError, ModelKind};
use corobot_safety::robot::{InputKind, RobotDescription};
use thiserror::Error;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

const HELP: &str = "\
package_fmus: build the FMI 2.0 co-simulation FMUs of corobot_safety

USAGE:
    cargo run --release --bin package_fmus -- [OPTIONS]

OPTIONS:
    --out DIR                       where the .fmu files go (default: target/fmu)
    --robot FILE.json               also package SafetyController_<robot>, ArmPlant_<robot> and
                                    Baseline_<robot> for this robot description (repeatable).
                                    The safety controller is paired with the built-in human
                                    'body10' for an acceleration-input robot and 'disk' for a
                                    torque-input robot.
    --write-model-descriptions DIR  also write DIR/<modelIdentifier>.xml for every FMU
    --lib PATH                      the FMU binary to embed (default: the release cdylib next to
                                    this executable, libcorobot_safety.so on Linux)
    -h, --help                      this text

Each FMU holds modelDescription.xml, binaries/<platform>/<modelIdentifier>.<ext> (a copy of
the cdylib), resources/config.json (read by fmi2Instantiate) and, for information,
resources/robot.json and resources/human.json.
";

/// Everything that can stop the packager, each with the file or FMU concerned.
#[derive(Debug, Error)]
enum PackageError {
    #[error("{0}\n\n{HELP}")]
    Usage(String),
    #[error("cannot read {path}: {source}")]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("robot description {path}: {source}")]
    RobotJson {
        path: PathBuf,
        source: serde_json::Error,
    },
    #[error("no built-in human '{human}' to pair with robot '{robot}'")]
    MissingHuman { human: &'static str, robot: String },
    #[error("model identifier '{0}' must be non-empty ASCII letters, digits and '_', not starting with a digit")]
    BadIdentifier(String),
    #[error("two configurations have the model identifier {0}")]
    Duplicate(String),
    #[error("{id}: the model could not be built: {source}")]
    Build { id: String, source: ModelError },
    #[error("{id}: {source}")]
    Table {
        id: String,
        source: DescriptionError,
    },
    #[error("the FMU binary {0} does not exist: run `cargo build --release` or pass --lib PATH")]
    MissingLib(PathBuf),
    #[error("cannot write {path}: {source}")]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot build the archive {path}: {source}")]
    Zip {
        path: PathBuf,
        source: zip::result::ZipError,
    },
}

/// Command-line options.
#[derive(Debug, PartialEq)]
struct Options {
    out: PathBuf,
    robots: Vec<PathBuf>,
    descriptions: Option<PathBuf>,
    lib: Option<PathBuf>,
    help: bool,
}

fn parse_args(args: impl IntoIterator<Item = String>) -> Result<Options, PackageError> {
    let mut options = Options {
        out: PathBuf::from("target/fmu"),
        robots: Vec::new(),
        descriptions: None,
        lib: None,
        help: false,
    };
    let mut args = args.into_iter();
    while let Some(arg) = args.next() {
        let mut value = || {
            args.next()
                .map(PathBuf::from)
                .ok_or_else(|| PackageError::Usage(format!("{arg} needs a value")))
        };
        match arg.as_str() {
            "--out" => options.out = value()?,
            "--robot" => options.robots.push(value()?),
            "--write-model-descriptions" => options.descriptions = Some(value()?),
            "--lib" => options.lib = Some(value()?),
            "-h" | "--help" => options.help = true,
            other => return Err(PackageError::Usage(format!("unknown argument '{other}'"))),
        }
    }
    Ok(options)
}

/// Platform directory and library file extension of the FMI 2.0 `binaries/` layout.
fn platform() -> (&'static str, &'static str, &'static str) {
    if cfg!(target_os = "windows") {
        ("win64", "", "dll")
    } else if cfg!(target_os = "macos") {
        ("darwin64", "lib", "dylib")
    } else {
        ("linux64", "lib", "so")
    }
}

fn default_lib() -> PathBuf {
    let (_, prefix, ext) = platform();
    let name = format!("{prefix}corobot_safety.{ext}");
    std::env::current_exe()
        .ok()
        .and_then(|exe| exe.parent().map(|dir| dir.join(&name)))
        .unwrap_or_else(|| Path::new("target/release").join(name))
}

/// The built-in human a user robot's safety controller is paired with.
fn default_human_name(robot: &RobotDescription) -> &'static str {
    match robot.input {
        InputKind::Acceleration => "body10",
        InputKind::Torque => "disk",
    }
}

/// SafetyController, ArmPlant and Baseline configurations for a user robot, shaped like the
/// built-in configuration of the same kind (which decides whether the model gets a human).
fn robot_configs(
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

fn read_robot(path: &Path) -> Result<RobotDescription, PackageError> {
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
fn check_identifier(id: &str) -> Result<(), PackageError> {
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

/// One FMU ready to be written: its configuration and modelDescription.xml.
struct Prepared {
    config: FmuConfig,
    id: String,
    xml: String,
}

fn prepare(config: FmuConfig) -> Result<Prepared, PackageError> {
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
    Ok(Prepared { config, id, xml })
}

fn pretty<T: serde::Serialize>(value: &T) -> String {
    serde_json::to_string_pretty(value).expect("descriptions serialize")
}

/// The `.fmu` archive of one FMU, in memory.
fn fmu_bytes(fmu: &Prepared, lib: &[u8]) -> Result<Vec<u8>, zip::result::ZipError> {
    let (platform_dir, _, ext) = platform();
    let options = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        ("modelDescription.xml".into(), fmu.xml.clone().into_bytes()),
        (
            format!("binaries/{platform_dir}/{}.{ext}", fmu.id),
            lib.to_vec(),
        ),
        (
            "resources/config.json".into(),
            fmu.config.to_json().into_bytes(),
        ),
    ];
    if let Some(robot) = &fmu.config.robot {
        entries.push(("resources/robot.json".into(), pretty(robot).into_bytes()));
    }
    if let Some(human) = &fmu.config.human {
        entries.push(("resources/human.json".into(), pretty(human).into_bytes()));
    }
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    for (name, bytes) in entries {
        let mode = if name.starts_with("binaries/") {
            0o755
        } else {
            0o644
        };
        zip.start_file(name, options.unix_permissions(mode))?;
        zip.write_all(&bytes)?;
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

fn run(options: &Options) -> Result<(), PackageError> {
    let builtins = builtin_configs();
    let mut configs = builtins.clone();
    for path in &options.robots {
        configs.extend(robot_configs(&read_robot(path)?, &builtins)?);
    }
    let mut prepared: Vec<Prepared> = Vec::with_capacity(configs.len());
    for config in configs {
        let fmu = prepare(config)?;
        if prepared.iter().any(|p| p.id == fmu.id) {
            return Err(PackageError::Duplicate(fmu.id));
        }
        prepared.push(fmu);
    }
    let lib_path = options.lib.clone().unwrap_or_else(default_lib);
    if !lib_path.is_file() {
        return Err(PackageError::MissingLib(lib_path));
    }
    let lib = fs::read(&lib_path).map_err(|source| PackageError::Read {
        path: lib_path.clone(),
        source,
    })?;
    for fmu in &prepared {
        if let Some(dir) = &options.descriptions {
            let path = dir.join(format!("{}.xml", fmu.id));
            write_file(&path, fmu.xml.as_bytes())?;
        }
        let path = options.out.join(format!("{}.fmu", fmu.id));
        let bytes = fmu_bytes(fmu, &lib).map_err(|source| PackageError::Zip {
            path: path.clone(),
            source,
        })?;
        write_file(&path, &bytes)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    let result = parse_args(std::env::args().skip(1)).and_then(|options| {
        if options.help {
            print!("{HELP}");
            Ok(())
        } else {
            run(&options)
        }
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("package_fmus: error: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use std::io::Read;

    use corobot_safety::human::HumanCapsuleSpec;
    use corobot_safety::robot::DhJoint;

    use super::*;

    fn robot(name: &str, input: InputKind) -> RobotDescription {
        let joint = DhJoint {
            d: 0.0,
            a: 1.0,
            alpha: 0.0,
            q_min: -1.0,
            q_max: 1.0,
            dq_max: 1.0,
            u_max: 1.0,
        };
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
    fn arguments_parse_and_reject_unknown_ones() {
        let args = |a: &[&str]| parse_args(a.iter().map(|s| s.to_string()));
        let o = args(&[
            "--robot", "a.json", "--out", "x", "--robot", "b.json", "--lib", "l.so",
        ])
        .unwrap();
        assert_eq!(o.robots, [PathBuf::from("a.json"), PathBuf::from("b.json")]);
        assert_eq!(
            (o.out, o.lib),
            (PathBuf::from("x"), Some(PathBuf::from("l.so")))
        );
        assert_eq!(args(&[]).unwrap().out, PathBuf::from("target/fmu"));
        assert!(
            matches!(args(&["--robot"]), Err(PackageError::Usage(m)) if m.contains("--robot needs a value"))
        );
        assert!(matches!(
            args(&["--frobnicate"]),
            Err(PackageError::Usage(_))
        ));
        assert!(args(&["-h"]).unwrap().help);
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
    fn the_archive_has_the_fmi_layout() {
        let config = FmuConfig {
            kind: ModelKind::SafetyController,
            robot: Some(robot("r1", InputKind::Torque)),
            human: Some(human("disk")),
        };
        let fmu = Prepared {
            id: config.model_identifier(),
            xml: "<fmiModelDescription/>".into(),
            config,
        };
        let lib = b"\x7fELF not really a library".to_vec();
        let bytes = fmu_bytes(&fmu, &lib).unwrap();
        let mut archive = zip::ZipArchive::new(Cursor::new(bytes)).unwrap();
        let mut read = |name: &str| {
            let mut text = Vec::new();
            archive
                .by_name(name)
                .unwrap_or_else(|e| panic!("{name}: {e}"))
                .read_to_end(&mut text)
                .unwrap();
            text
        };
        let (dir, _, ext) = platform();
        assert_eq!(
            read(&format!("binaries/{dir}/SafetyController_r1.{ext}")),
            lib
        );
        assert_eq!(read("modelDescription.xml"), b"<fmiModelDescription/>");
        let config =
            FmuConfig::from_json(std::str::from_utf8(&read("resources/config.json")).unwrap())
                .unwrap();
        assert_eq!(
            config, fmu.config,
            "fmi2Instantiate reads back exactly the packaged config"
        );
        let robot: RobotDescription =
            serde_json::from_slice(&read("resources/robot.json")).unwrap();
        assert_eq!(robot.name, "r1");
        let human: HumanDescription =
            serde_json::from_slice(&read("resources/human.json")).unwrap();
        assert_eq!(human.name, "disk");
        assert_eq!(archive.len(), 5);
    }
}
