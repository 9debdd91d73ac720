//! Link settings of the cross-built cdylib.
//!
//! Exports: rustc's own export list holds exactly the crate's `#[no_mangle]` functions, the
//! `fmi2*` functions of `src/fmi2/` with the Cargo feature `fmi2` and the `fmi3*` ones of
//! `src/fmi3/` with `fmi3`. On Linux (zig) and macOS (rust-lld, see scripts/build_binaries.sh)
//! it reaches the linker. For windows-gnu rustc passes it as a `.def` file that cargo-zigbuild
//! drops (zig refuses it as a linker flag), and the linker then exports every symbol; zig
//! takes a `.def` file as a plain input, so this writes one from the exported function names.
//!
//! macOS install name (linker flavor ld64.lld): the linker would record the absolute build
//! path as the dylib's id; an FMU binary is loaded by path, so `@rpath/<file>` is correct and
//! free of the build machine.

use std::env;
use std::fs;
use std::path::PathBuf;

/// Per layer: its Cargo feature's variable, the prefix of its functions, the files that
/// declare them and how many there are (the standard's count).
const LAYERS: [(&str, &str, &[&str], usize); 2] = [
    ("CARGO_FEATURE_FMI2", "fmi2", &["src/fmi2/exports.rs"], 34),
    (
        "CARGO_FEATURE_FMI3",
        "fmi3",
        &[
            "src/fmi3/exports.rs",
            "src/fmi3/exports_values.rs",
            "src/fmi3/exports_other.rs",
        ],
        75,
    ),
];

/// Names of the functions with `prefix` that the exports source declares, each at the start
/// of a line as `pub unsafe extern "C" fn <name>(` or, inside the macros that generate
/// accessors, `fn <name>(`.
fn exported_functions<'a>(source: &'a str, prefix: &str) -> Vec<&'a str> {
    source
        .lines()
        .map(str::trim)
        .filter_map(|line| {
            let rest = line
                .strip_prefix("pub unsafe extern \"C\" ")
                .unwrap_or(line);
            rest.strip_prefix("fn ")
        })
        .filter_map(|rest| rest.split('(').next())
        .filter(|name| name.starts_with(prefix))
        .collect()
}

fn main() {
    for (_, _, files, _) in LAYERS {
        for file in files {
            println!("cargo:rerun-if-changed={file}");
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
    match env::var("CARGO_CFG_TARGET_OS").as_deref() {
        Ok("windows") => write_windows_exports(),
        Ok("macos") => {
            println!("cargo:rustc-cdylib-link-arg=-install_name");
            println!("cargo:rustc-cdylib-link-arg=@rpath/libcorobot_safety.dylib");
        }
        _ => {}
    }
}

fn write_windows_exports() {
    let mut def = String::from("EXPORTS\n");
    for (feature, prefix, files, count) in LAYERS {
        if env::var_os(feature).is_none() {
            continue;
        }
        let mut names = Vec::new();
        let sources: Vec<String> = files
            .iter()
            .map(|f| fs::read_to_string(f).unwrap_or_else(|e| panic!("{f}: {e}")))
            .collect();
        for source in &sources {
            names.extend(exported_functions(source, prefix));
        }
        assert_eq!(names.len(), count, "{prefix} functions found in {files:?}");
        for name in names {
            def.push_str("    ");
            def.push_str(name);
            def.push('\n');
        }
    }
    let out = PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("exports.def");
    fs::write(&out, def).expect("OUT_DIR is writable");
    println!("cargo:rustc-cdylib-link-arg={}", out.display());
}
