//! Packager CLI: builds the `.fmu` archives (and optionally the committed modelDescription
//! copies) from the built-in configurations and user robot descriptions. The work is done by
//! [`corobot_safety::packaging`].

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use corobot_safety::models::{builtin_configs, FmuConfig};
use corobot_safety::packaging::urdf::{
    braking_summary, fit_summary, import_request, write_fitted_capsules, UrdfRequest,
};
use corobot_safety::packaging::{
    cdylib_file_name, multi_human_configs, platform, prepare_all, prepare_all3, read_lib,
    read_robot, robot_configs, write_fmu, write_fmu3, write_model_description,
    write_model_description3, GenerationTime, PackageError, Platform, Shipment, DARWIN64, LINUX64,
    WIN64,
};
use corobot_safety::robot::urdf::UrdfOptions;
use thiserror::Error;

const HELP: &str = "\
package_fmus: build the FMI 2.0 (or, with --fmi3, FMI 3.0) co-simulation FMUs of corobot_safety

USAGE:
    cargo run --release --bin package_fmus -- [OPTIONS]

OPTIONS:
    --out DIR                       where the .fmu files go (default: target/fmu, with
                                    --fmi3 target/fmu3)
    --fmi3                          package FMI 3.0 FMUs instead of FMI 2.0 ones (the same
                                    models; arrays, the structural parameter humans, the
                                    clock sample, terminals; binaries/x86_64-linux,
                                    x86_64-windows, x86_64-darwin and aarch64-darwin, the
                                    --lib-darwin64 dylib in both darwin folders)
    --robot FILE.json               also package SafetyController_<robot>, ArmPlant_<robot> and
                                    Baseline_<robot> for this robot description (repeatable).
                                    The safety controller is paired with the built-in human
                                    'body10' for an acceleration-input robot and 'disk' for a
                                    torque-input robot.
    --urdf FILE.urdf                also package the serial chain of this URDF (repeatable); the
                                    options below apply to the --urdf before them:
      --package-path NAME=DIR       resolve package://NAME/... mesh paths in DIR (repeatable)
      --capsules FILE.json          capsules per URDF link instead of fitted ones; without it,
                                    capsules are fitted to the collision geometry and written
                                    to DIR/<name>_capsules.json (edit and pass back)
      --base-link L                 first link of the chain (default: the URDF root)
      --tip-link L                  last link (default: the only leaf)
      --input acceleration|torque   what u is (default acceleration)
      --accel-limit A               |u| bound for acceleration input, rad/s^2 (default 10);
                                    torque input takes the URDF effort limits; its
                                    controller enforces the speed limits it can always brake
                                    from (printed; derated below the URDF's where needed)
      --name NAME                   robot name in the FMU names (default: the URDF robot name)
    --humans N                      also package SafetyController_<robot>_h<N> for N humans
                                    (N times the human's capsules; repeatable, N >= 2);
                                    not with --fmi3, whose humans parameter replaces them
    --write-model-descriptions DIR  also write DIR/<modelIdentifier>.xml for every FMU
                                    (the FMI 3.0 ones with --fmi3)
    --lib PATH                      the FMU binary of this host's platform, for development
                                    (default, when no --lib-* is given: the cdylib next to
                                    this executable or in its deps/ directory, whichever is
                                    newer; libcorobot_safety.so on Linux)
    --lib-linux64 PATH              the binaries/linux64 library (scripts/build_binaries.sh
    --lib-win64 PATH                builds all three); any combination, each platform once
    --lib-darwin64 PATH
    -h, --help                      this text

Each FMU holds modelDescription.xml, binaries/<platform>/<modelIdentifier>.<ext> (a copy of
each library), documentation/index.html, resources/config.json (read by fmi2Instantiate) and,
for information, resources/robot.json and resources/human.json; an FMI 3.0 FMU also
terminalsAndIcons/terminalsAndIcons.xml. generationDateAndTime is
SOURCE_DATE_EPOCH, else the time of the last git commit; the archives have fixed time stamps,
so packaging the same inputs twice gives identical files.
";

/// What can stop the CLI: bad arguments, or packaging itself.
#[derive(Debug, Error)]
enum CliError {
    #[error("{0}\n\n{HELP}")]
    Usage(String),
    #[error(transparent)]
    Package(#[from] PackageError),
}

/// Command-line options.
#[derive(Debug, PartialEq)]
struct Options {
    /// `None` for the default directory, which depends on `fmi3`.
    out: Option<PathBuf>,
    /// Package FMI 3.0 instead of FMI 2.0 (`--fmi3`).
    fmi3: bool,
    robots: Vec<PathBuf>,
    urdfs: Vec<UrdfRequest>,
    descriptions: Option<PathBuf>,
    lib: Option<PathBuf>,
    platform_libs: Vec<(Platform, PathBuf)>,
    /// Also safety controllers for this many humans each (`--humans N`, N >= 2).
    humans: Vec<usize>,
    help: bool,
}

fn parse_args(args: impl IntoIterator<Item = String>) -> Result<Options, CliError> {
    let mut options = Options {
        out: None,
        fmi3: false,
        robots: Vec::new(),
        urdfs: Vec::new(),
        descriptions: None,
        lib: None,
        platform_libs: Vec::new(),
        humans: Vec::new(),
        help: false,
    };
    let mut args = args.into_iter();
    while let Some(arg) = args.next() {
        let mut value = || {
            args.next()
                .map(PathBuf::from)
                .ok_or_else(|| CliError::Usage(format!("{arg} needs a value")))
        };
        match arg.as_str() {
            "--out" => options.out = Some(value()?),
            "--fmi3" => options.fmi3 = true,
            "--robot" => options.robots.push(value()?),
            "--write-model-descriptions" => options.descriptions = Some(value()?),
            "--lib" => options.lib = Some(value()?),
            "--lib-linux64" => options.platform_libs.push((LINUX64, value()?)),
            "--lib-win64" => options.platform_libs.push((WIN64, value()?)),
            "--lib-darwin64" => options.platform_libs.push((DARWIN64, value()?)),
            "--urdf" => options.urdfs.push(UrdfRequest {
                urdf: value()?,
                ..UrdfRequest::default()
            }),
            "--humans" => {
                let text = value()?.display().to_string();
                let n = text.parse::<usize>().ok().filter(|&n| n >= 2);
                let n = n.ok_or_else(|| {
                    CliError::Usage(format!("--humans needs a whole number >= 2, not '{text}'"))
                })?;
                options.humans.push(n);
            }
            "-h" | "--help" => options.help = true,
            other => urdf_option(&mut options.urdfs, other, value()?)?,
        }
    }
    if options.fmi3 && !options.humans.is_empty() {
        return Err(CliError::Usage(
            "--humans is for FMI 2.0: an FMI 3.0 controller's humans parameter sizes it".into(),
        ));
    }
    Ok(options)
}

impl Options {
    /// Where the FMUs go: `--out`, else `target/fmu` (FMI 2.0) or `target/fmu3` (FMI 3.0).
    fn out_dir(&self) -> PathBuf {
        self.out.clone().unwrap_or_else(|| {
            PathBuf::from(if self.fmi3 {
                "target/fmu3"
            } else {
                "target/fmu"
            })
        })
    }
}

/// Apply a URDF option to the last `--urdf`; anything else is an unknown argument.
fn urdf_option(urdfs: &mut [UrdfRequest], flag: &str, value: PathBuf) -> Result<(), CliError> {
    let unknown = || CliError::Usage(format!("unknown argument '{flag}'"));
    if flag != "--capsules" && !UrdfOptions::is_cli_option(flag) {
        return Err(unknown());
    }
    let request = urdfs
        .last_mut()
        .ok_or_else(|| CliError::Usage(format!("{flag} must follow --urdf FILE")))?;
    if flag == "--capsules" {
        request.capsules = Some(value);
        return Ok(());
    }
    let text = value.to_string_lossy();
    match request.options.apply_cli_option(flag, &text) {
        Ok(true) => Ok(()),
        Ok(false) => Err(unknown()),
        Err(message) => Err(CliError::Usage(message)),
    }
}

/// The cdylib next to this executable, or in `deps/` below it: `cargo run --bin package_fmus`
/// compiles the library there without copying it up (only `cargo build` does). The newer of
/// the two wins, so a stale copied-up library does not shadow the one just built.
fn default_lib() -> PathBuf {
    let name = cdylib_file_name();
    let Some(dir) = std::env::current_exe()
        .ok()
        .and_then(|exe| exe.parent().map(Path::to_path_buf))
    else {
        return Path::new("target/release").join(name);
    };
    let modified = |p: &Path| p.metadata().and_then(|m| m.modified()).ok();
    let (top, deps) = (dir.join(&name), dir.join("deps").join(&name));
    match (modified(&top), modified(&deps)) {
        (Some(t), Some(d)) if d > t => deps,
        (None, Some(_)) => deps,
        _ => top,
    }
}

/// The libraries to ship: `--lib` for the host platform and every `--lib-<platform>`; the
/// default host library when none is given.
fn read_libs(options: &Options) -> Result<Vec<(Platform, Vec<u8>)>, PackageError> {
    let mut paths = options.platform_libs.clone();
    match &options.lib {
        Some(lib) => paths.push((platform(), lib.clone())),
        None if paths.is_empty() => paths.push((platform(), default_lib())),
        None => {}
    }
    paths
        .into_iter()
        .map(|(p, path)| Ok((p, read_lib(&path)?)))
        .collect()
}

fn run(options: &Options) -> Result<(), PackageError> {
    let builtins = builtin_configs();
    let mut configs = builtins.clone();
    for path in &options.robots {
        configs.extend(robot_configs(&read_robot(path)?, &builtins)?);
    }
    let mut imported = Vec::new();
    for request in &options.urdfs {
        let robot = import_request(request)?;
        configs.extend(robot_configs(&robot.description, &builtins)?);
        imported.push(robot);
    }
    let single = configs.clone();
    for &humans in &options.humans {
        configs.extend(multi_human_configs(&single, humans));
    }
    let out = options.out_dir();
    if options.fmi3 {
        write_fmi3(configs, options, &out)?;
    } else {
        write_fmi2(configs, options, &out)?;
    }
    for robot in &imported {
        if let Some(line) = braking_summary(robot) {
            println!("{line}");
        }
        if let Some(path) = write_fitted_capsules(robot, &out)? {
            println!("wrote {} (fitted capsules):", path.display());
            for line in fit_summary(robot) {
                println!("    {line}");
            }
        }
    }
    Ok(())
}

fn write_fmi2(configs: Vec<FmuConfig>, options: &Options, out: &Path) -> Result<(), PackageError> {
    let prepared = prepare_all(configs)?;
    let shipment = Shipment::new(read_libs(options)?, GenerationTime::from_environment()?)?;
    for fmu in &prepared {
        if let Some(dir) = &options.descriptions {
            write_model_description(fmu, dir)?;
        }
        let path = write_fmu(fmu, &shipment, out)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn write_fmi3(configs: Vec<FmuConfig>, options: &Options, out: &Path) -> Result<(), PackageError> {
    let prepared = prepare_all3(configs)?;
    let shipment = Shipment::new(read_libs(options)?, GenerationTime::from_environment()?)?;
    for fmu in &prepared {
        if let Some(dir) = &options.descriptions {
            write_model_description3(fmu, dir)?;
        }
        let path = write_fmu3(fmu, &shipment, out)?;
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
            run(&options).map_err(CliError::from)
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
    use super::*;

    #[test]
    fn arguments_parse_and_reject_unknown_ones() {
        let args = |a: &[&str]| parse_args(a.iter().map(|s| s.to_string()));
        let o = args(&[
            "--robot", "a.json", "--out", "x", "--robot", "b.json", "--lib", "l.so",
        ])
        .unwrap();
        assert_eq!(o.robots, [PathBuf::from("a.json"), PathBuf::from("b.json")]);
        assert_eq!(
            (o.out_dir(), o.lib),
            (PathBuf::from("x"), Some(PathBuf::from("l.so")))
        );
        assert_eq!(args(&[]).unwrap().out_dir(), PathBuf::from("target/fmu"));
        assert!(
            matches!(args(&["--robot"]), Err(CliError::Usage(m)) if m.contains("--robot needs a value"))
        );
        assert!(matches!(args(&["--frobnicate"]), Err(CliError::Usage(_))));
        let o = args(&[
            "--urdf",
            "p.urdf",
            "--tip-link",
            "hand",
            "--input",
            "torque",
            "--package-path",
            "pkg=dir",
            "--capsules",
            "c.json",
            "--urdf",
            "q.urdf",
            "--name",
            "other",
        ])
        .unwrap();
        assert_eq!(o.urdfs.len(), 2);
        assert_eq!(o.urdfs[0].options.tip_link.as_deref(), Some("hand"));
        assert_eq!(o.urdfs[0].capsules, Some(PathBuf::from("c.json")));
        assert_eq!(o.urdfs[0].options.package_paths[0].0, "pkg");
        assert_eq!(o.urdfs[1].options.name.as_deref(), Some("other"));
        assert!(
            matches!(args(&["--tip-link", "x"]), Err(CliError::Usage(m)) if m.contains("must follow --urdf"))
        );
        assert!(
            matches!(args(&["--urdf", "p", "--input", "jerk"]), Err(CliError::Usage(m)) if m.contains("'jerk'"))
        );
        assert!(args(&["-h"]).unwrap().help);
        let o = args(&["--lib-win64", "w.dll", "--lib-darwin64", "d.dylib"]).unwrap();
        assert_eq!(
            o.platform_libs,
            [
                (WIN64, PathBuf::from("w.dll")),
                (DARWIN64, PathBuf::from("d.dylib"))
            ]
        );
        assert_eq!(o.lib, None);
    }

    #[test]
    fn fmi3_has_its_own_default_directory_and_no_humans_variants() {
        let args = |a: &[&str]| parse_args(a.iter().map(|s| s.to_string()));
        assert_eq!(
            args(&["--fmi3"]).unwrap().out_dir(),
            PathBuf::from("target/fmu3")
        );
        assert!(
            matches!(args(&["--fmi3", "--humans", "2"]), Err(CliError::Usage(m)) if m.contains("humans parameter"))
        );
    }
}
