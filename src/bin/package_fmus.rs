//! Packager CLI: builds the `.fmu` archives (and optionally the committed modelDescription
//! copies) from the built-in configurations and user robot descriptions. The work is done by
//! [`corobot_safety::packaging`].

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use corobot_safety::models::builtin_configs;
use corobot_safety::packaging::{
    cdylib_file_name, multi_human_configs, prepare_all, read_lib, read_robot, robot_configs,
    write_fmu, write_model_description, PackageError,
};
use thiserror::Error;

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
    --humans N                      also package SafetyController_<robot>_h<N> for N humans
                                    (N times the human's capsules; repeatable, N >= 2)
    --write-model-descriptions DIR  also write DIR/<modelIdentifier>.xml for every FMU
    --lib PATH                      the FMU binary to embed (default: the cdylib next to this
                                    executable or in its deps/ directory, whichever is newer;
                                    libcorobot_safety.so on Linux)
    -h, --help                      this text

Each FMU holds modelDescription.xml, binaries/<platform>/<modelIdentifier>.<ext> (a copy of
the cdylib), resources/config.json (read by fmi2Instantiate) and, for information,
resources/robot.json and resources/human.json.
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
    out: PathBuf,
    robots: Vec<PathBuf>,
    descriptions: Option<PathBuf>,
    lib: Option<PathBuf>,
    /// Also safety controllers for this many humans each (`--humans N`, N >= 2).
    humans: Vec<usize>,
    help: bool,
}

fn parse_args(args: impl IntoIterator<Item = String>) -> Result<Options, CliError> {
    let mut options = Options {
        out: PathBuf::from("target/fmu"),
        robots: Vec::new(),
        descriptions: None,
        lib: None,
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
            "--out" => options.out = value()?,
            "--robot" => options.robots.push(value()?),
            "--write-model-descriptions" => options.descriptions = Some(value()?),
            "--lib" => options.lib = Some(value()?),
            "--humans" => {
                let text = value()?.display().to_string();
                let n = text.parse::<usize>().ok().filter(|&n| n >= 2);
                let n = n.ok_or_else(|| {
                    CliError::Usage(format!("--humans needs a whole number >= 2, not '{text}'"))
                })?;
                options.humans.push(n);
            }
            "-h" | "--help" => options.help = true,
            other => return Err(CliError::Usage(format!("unknown argument '{other}'"))),
        }
    }
    Ok(options)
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

fn run(options: &Options) -> Result<(), PackageError> {
    let builtins = builtin_configs();
    let mut configs = builtins.clone();
    for path in &options.robots {
        configs.extend(robot_configs(&read_robot(path)?, &builtins)?);
    }
    let single = configs.clone();
    for &humans in &options.humans {
        configs.extend(multi_human_configs(&single, humans));
    }
    let prepared = prepare_all(configs)?;
    let lib = read_lib(&options.lib.clone().unwrap_or_else(default_lib))?;
    for fmu in &prepared {
        if let Some(dir) = &options.descriptions {
            write_model_description(fmu, dir)?;
        }
        let path = write_fmu(fmu, &lib, &options.out)?;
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
            (o.out, o.lib),
            (PathBuf::from("x"), Some(PathBuf::from("l.so")))
        );
        assert_eq!(args(&[]).unwrap().out, PathBuf::from("target/fmu"));
        assert!(
            matches!(args(&["--robot"]), Err(CliError::Usage(m)) if m.contains("--robot needs a value"))
        );
        assert!(matches!(args(&["--frobnicate"]), Err(CliError::Usage(_))));
        assert!(args(&["-h"]).unwrap().help);
    }
}
