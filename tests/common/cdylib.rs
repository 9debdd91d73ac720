//! The cdylib of this checkout, for the tests that package and import FMUs.

use std::path::{Path, PathBuf};
use std::process::Command;

use corobot_safety::packaging::cdylib_file_name;

/// Whether `haystack` contains `needle`.
fn contains(haystack: &[u8], needle: &[u8]) -> bool {
    let Some((&first, rest)) = needle.split_first() else {
        return true;
    };
    let last_start = haystack.len().saturating_sub(needle.len());
    (0..=last_start)
        .filter(|&i| haystack[i] == first)
        .any(|i| haystack[i + 1..].starts_with(rest))
}

/// Whether the library was built from this checkout: its debug info (on in every profile of
/// this crate) holds the absolute source directory. Several checkouts may share one target
/// directory, and the cdylib's file name has no hash, so a file that merely exists may be
/// another checkout's.
fn built_here(lib: &Path) -> bool {
    let bytes = std::fs::read(lib).unwrap_or_default();
    contains(&bytes, env!("CARGO_MANIFEST_DIR").as_bytes())
}

/// The cdylib of this checkout. `cargo test` compiles it into `<profile>/deps/` (next to this
/// test executable) without copying it up to `<profile>/`; when it is not there, build it with
/// `cargo build --lib` in the same profile and target directory.
#[allow(dead_code)]
pub fn cdylib() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    let deps = exe.parent().expect("deps directory");
    let profile_dir = deps.parent().expect("profile directory");
    let name = cdylib_file_name();
    let candidate = deps.join(&name);
    if candidate.is_file() && built_here(&candidate) {
        return candidate;
    }
    let mut cargo = Command::new(env!("CARGO"));
    cargo
        .args(["build", "--lib", "--quiet", "--manifest-path"])
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml"))
        .arg("--target-dir")
        .arg(profile_dir.parent().expect("target directory"));
    match profile_dir.file_name().and_then(|n| n.to_str()) {
        Some("debug") => {}
        Some("release") => {
            cargo.arg("--release");
        }
        Some(other) => {
            cargo.args(["--profile", other]);
        }
        None => panic!("no profile directory above {}", exe.display()),
    }
    let status = cargo.status().expect("cargo runs");
    assert!(status.success(), "cargo build --lib failed: {status}");
    let built = profile_dir.join(&name);
    assert!(
        built_here(&built),
        "{} was not built from this checkout (another checkout shares the target directory \
         and cargo thinks it is fresh): `touch src/lib.rs` and run the tests again",
        built.display()
    );
    built
}
