//! The committed modelDescription/fmi3/<modelIdentifier>.xml files are exactly the FMI 3.0
//! descriptions the code generates from the models' array tables, the directory holds nothing
//! else, and the descriptions say what the contract promises (arrays and their shapes, the
//! structural parameter `humans`, the clock `sample`, the instantiation token).

use std::collections::BTreeSet;
use std::path::PathBuf;

use corobot_safety::models::array_model::ArrayModel;
use corobot_safety::models::description3::model_description3_xml;
use corobot_safety::models::terminals::terminals_xml;
use corobot_safety::models::{builtin_configs, ModelKind};

const REGENERATE: &str = "regenerate with `cargo run --release --bin package_fmus -- --fmi3 --write-model-descriptions modelDescription/fmi3`";

fn committed_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("modelDescription")
        .join("fmi3")
}

/// (model identifier, FMI 3.0 description, terminals) of every built-in FMU.
fn generated() -> Vec<(String, String, String)> {
    builtin_configs()
        .into_iter()
        .map(|config| {
            let id = config.model_identifier();
            let model = ArrayModel::new(config.clone())
                .unwrap_or_else(|e| panic!("{id} does not build: {e}"));
            let xml = model_description3_xml(&config, model.table());
            (id, xml, terminals_xml(model.table()))
        })
        .collect()
}

/// First line where two texts differ (1-based), with both versions.
fn first_difference(want: &str, got: &str) -> String {
    let pairs = want.lines().zip(got.lines()).enumerate();
    for (index, (w, g)) in pairs {
        if w != g {
            return format!("line {}:\n  generated: {w}\n  committed: {g}", index + 1);
        }
    }
    "one text is a prefix of the other, or they differ in line endings".into()
}

#[test]
fn committed_fmi3_descriptions_equal_the_generated_ones() {
    for (id, xml, _) in generated() {
        let path = committed_dir().join(format!("{id}.xml"));
        let committed = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("{} cannot be read ({e}): {REGENERATE}", path.display()));
        assert!(
            committed == xml,
            "modelDescription/fmi3/{id}.xml differs from the generated description, {}\n{REGENERATE}",
            first_difference(&xml, &committed)
        );
    }
}

#[test]
fn committed_fmi3_directory_holds_no_stale_file() {
    let expected: BTreeSet<String> = generated()
        .into_iter()
        .map(|(id, _, _)| format!("{id}.xml"))
        .collect();
    let present: BTreeSet<String> = std::fs::read_dir(committed_dir())
        .expect("modelDescription/fmi3/ exists")
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(present, expected, "{REGENERATE} and delete stale files");
}

#[test]
fn the_controller_description_has_humans_sample_and_shaped_arrays() {
    let config = builtin_configs()
        .into_iter()
        .find(|c| c.kind == ModelKind::SafetyController && c.model_identifier().ends_with("m16ib"))
        .expect("the m16ib controller is built in");
    let model = ArrayModel::new(config.clone()).unwrap();
    let xml = model_description3_xml(&config, model.table());
    assert!(xml.contains("  fmiVersion=\"3.0\"\n"));
    assert!(xml.contains(&format!("instantiationToken=\"{}\"", config.guid())));
    assert!(xml.contains("hasEventMode=\"true\""));
    assert!(xml.contains(
        "<UInt64\n      name=\"humans\"\n      valueReference=\"1\"\n      description="
    ));
    assert!(xml.contains("causality=\"structuralParameter\""));
    assert!(xml.contains("<Clock\n      name=\"sample\"\n      valueReference=\"2\""));
    assert!(xml.contains("intervalVariability=\"fixed\""));
    let human_a = &xml[xml.find("name=\"human_a\"").unwrap()..];
    let human_a = &human_a[..human_a.find("</Float64>").unwrap()];
    assert!(
        human_a.contains(
            "<Dimension valueReference=\"1\"/>\n      <Dimension start=\"10\"/>\n      <Dimension start=\"3\"/>"
        ),
        "{human_a}"
    );
    let u = &xml[xml.find("name=\"u\"").unwrap()..];
    assert!(u[..u.find("</Float64>").unwrap()].contains("clocks=\"2\""));
    assert!(xml.contains("<Float64\n      name=\"time\"\n      valueReference=\"0\""));
}

#[test]
fn only_the_controller_has_event_mode_and_every_terminal_names_existing_variables() {
    for (id, xml, terminals) in generated() {
        let controller = id.starts_with("SafetyController");
        assert_eq!(xml.contains("hasEventMode=\"true\""), controller, "{id}");
        assert_eq!(xml.contains("name=\"humans\""), controller, "{id}");
        for member in terminals.split("variableName=\"").skip(1) {
            let name = &member[..member.find('"').unwrap()];
            assert!(
                xml.contains(&format!("\n      name=\"{name}\"\n")),
                "{id}: terminal member {name} is not a variable"
            );
        }
        let wanted: &[&str] = match id.split('_').next().unwrap() {
            "SafetyController" => &["human1", "robot_state"],
            "Human" => &["human"],
            _ => &["robot_state"],
        };
        for terminal in wanted {
            assert!(
                terminals.contains(&format!("<Terminal name=\"{terminal}\"")),
                "{id}: {terminal}"
            );
        }
    }
}
