//! Link settings of the cross-built cdylib.
//!
//! Exports: rustc's own export list holds exactly the crate's `#[no_mangle]` functions, the
//! `fmi2*` functions of `src/fmi2/exports.rs`. On Linux (zig) and macOS (rust-lld, see
//! scripts/build_binaries.sh) it reaches the linker. For windows-gnu rustc passes it as a
//! `.def` file that cargo-zigbuild drops (zig refuses it as a linker flag), and the linker
//! then exports every symbol; zig takes a `.def` file as a plain input, so this writes one
//! from the exported function names.
//!
//! macOS install name (linker flavor ld64.lld): the linker would record the absolute build
//! path as the dylib's id; an FMU binary is loaded by path, so `@rpath/<file>` is correct and
//! free of the build machine.

use std::env;
use std::fs;
use std::path::PathBuf;

const EXPORTS: &str = "src/fmi2/exports.rs";

/// Names of the `pub unsafe extern "C" fn fmi2...` items in the exports source.
fn exported_functions(source: &str) -> Vec<&str> {
    source
        .lines()
        .filter_map(|line| line.trim().strip_prefix("pub unsafe extern \"C\" fn "))
        .filter_map(|rest| rest.split('(').next())
        .filter(|name| name.starts_with("fmi2"))
        .collect()
}

fn main() {
    println!("cargo:rerun-if-changed={EXPORTS}");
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
    let source = fs::read_to_string(EXPORTS).expect("src/fmi2/exports.rs is readable");
    let names = exported_functions(&source);
    assert!(
        names.len() >= 30,
        "found only {} fmi2 functions in {EXPORTS}",
        names.len()
    );
    let mut def = String::from("EXPORTS\n");
    for name in names {
        def.push_str("    ");
        def.push_str(name);
        def.push('\n');
    }
    let out = PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("fmi2.def");
    fs::write(&out, def).expect("OUT_DIR is writable");
    println!("cargo:rustc-cdylib-link-arg={}", out.display());
}
