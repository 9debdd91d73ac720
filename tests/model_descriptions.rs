//! The committed modelDescription/<modelIdentifier>.xml files are exactly what the code
//! generates from the variable tables, and the directory holds nothing else.

use std::collections::BTreeSet;
use std::path::PathBuf;

use corobot_safety::models::builtin_configs;
use corobot_safety::models::description::model_description_xml;

const REGENERATE: &str =
    "regenerate with `cargo run --release --bin package_fmus -- --write-model-descriptions modelDescription`";

fn committed_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("modelDescription")
}

/// First line where two texts differ (1-based), with both versions, for a readable failure.
fn first_difference(want: &str, got: &str) -> String {
    let mut want_lines = want.lines();
    let mut got_lines = got.lines();
    for line in 1.. {
        match (want_lines.next(), got_lines.next()) {
            (Some(w), Some(g)) if w == g => continue,
            (None, None) => return "texts differ only in line endings".into(),
            (w, g) => {
                return format!(
                    "line {line}:\n  generated: {}\n  committed: {}",
                    w.unwrap_or("<end of file>"),
                    g.unwrap_or("<end of file>")
                )
            }
        }
    }
    unreachable!("the loop returns")
}

#[test]
fn committed_model_descriptions_equal_the_generated_ones() {
    let dir = committed_dir();
    for config in builtin_configs() {
        let id = config.model_identifier();
        let model = config
            .build()
            .unwrap_or_else(|e| panic!("{id} does not build: {e}"));
        let generated = model_description_xml(&config, model.variables());
        let path = dir.join(format!("{id}.xml"));
        let committed = std::fs::read(&path)
            .unwrap_or_else(|e| panic!("{} cannot be read ({e}): {REGENERATE}", path.display()));
        if committed != generated.as_bytes() {
            let committed = String::from_utf8_lossy(&committed);
            panic!(
                "modelDescription/{id}.xml differs from the generated description, {}\n{REGENERATE}",
                first_difference(&generated, &committed)
            );
        }
    }
}

#[test]
fn committed_directory_holds_no_stale_file() {
    let expected: BTreeSet<String> = builtin_configs()
        .iter()
        .map(|c| format!("{}.xml", c.model_identifier()))
        .collect();
    assert_eq!(
        expected.len(),
        builtin_configs().len(),
        "model identifiers are unique"
    );
    let present: BTreeSet<String> = std::fs::read_dir(committed_dir())
        .expect("modelDescription/ exists")
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    let stale: Vec<_> = present.difference(&expected).collect();
    let missing: Vec<_> = expected.difference(&present).collect();
    assert!(
        stale.is_empty() && missing.is_empty(),
        "modelDescription/ has stale files {stale:?} and lacks {missing:?}: delete the stale ones and {REGENERATE}"
    );
}
