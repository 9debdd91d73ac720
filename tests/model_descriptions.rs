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
    // Subdirectories hold other versions' descriptions (fmi3/), checked by their own test.
    let present: BTreeSet<String> = std::fs::read_dir(committed_dir())
        .expect("modelDescription/ exists")
        .map(|entry| entry.unwrap())
        .filter(|entry| entry.file_type().unwrap().is_file())
        .map(|entry| entry.file_name().to_string_lossy().into_owned())
        .collect();
    let stale: Vec<_> = present.difference(&expected).collect();
    let missing: Vec<_> = expected.difference(&present).collect();
    assert!(
        stale.is_empty() && missing.is_empty(),
        "modelDescription/ has stale files {stale:?} and lacks {missing:?}: delete the stale ones and {REGENERATE}"
    );
}

/// The value of attribute `name` in the element text `element` (the text of one start tag).
fn attribute<'a>(element: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = element.find(&key)? + key.len();
    let len = element[start..].find('"')?;
    Some(&element[start..start + len])
}

/// Start tags `<tag ...>` in `xml`, in order.
fn elements<'a>(xml: &'a str, tag: &str) -> Vec<&'a str> {
    let open = format!("<{tag} ");
    let mut found = Vec::new();
    let mut rest = xml;
    while let Some(at) = rest.find(&open) {
        let end = rest[at..].find('>').expect("tag closes") + at;
        found.push(&rest[at..=end]);
        rest = &rest[end..];
    }
    found
}

/// The enumeration types of a model description: name -> (item name, value), read from the XML.
fn declared_enumerations(xml: &str) -> Vec<(String, Vec<(String, i32)>)> {
    let mut types = Vec::new();
    for block in xml.split("<SimpleType ").skip(1) {
        let block = &block[..block.find("</SimpleType>").expect("SimpleType closes")];
        let name = attribute(&format!(" {block}"), "name").unwrap().to_owned();
        let items = elements(block, "Item")
            .into_iter()
            .map(|item| {
                assert!(
                    attribute(item, "description").is_some_and(|d| !d.is_empty()),
                    "{name}: every item has a description: {item}"
                );
                (
                    attribute(item, "name").unwrap().to_owned(),
                    attribute(item, "value").unwrap().parse().unwrap(),
                )
            })
            .collect();
        types.push((name, items));
    }
    types
}

fn generated_descriptions() -> Vec<(String, String)> {
    builtin_configs()
        .into_iter()
        .map(|config| {
            let model = config.build().expect("model builds");
            let xml = model_description_xml(&config, model.variables());
            (config.model_identifier(), xml)
        })
        .collect()
}

#[test]
fn enumeration_types_are_the_contract_and_the_rust_enums() {
    use corobot_safety::models::enumerations::{Coded, IndexForm, ScenarioKind, ALL};
    use corobot_safety::safety::{Criterion, Status, VelocitySource};
    // The contract (DESIGN.md and the Python scripts that read these names).
    let contract: [(&str, &[(&str, i32)]); 6] = [
        (
            "Status",
            &[
                ("pass_through", 0),
                ("modified", 1),
                ("relaxed", 2),
                ("no_feasible", 3),
                ("invalid_input", 4),
            ],
        ),
        (
            "Criterion",
            &[("reactive", 1), ("forward_looking", 2), ("both", 3)],
        ),
        ("VelocitySource", &[("measured", 1), ("estimated", 2)]),
        ("IndexForm", &[("quadratic", 1), ("normalized", 2)]),
        (
            "Scenario",
            &[
                ("ellipse", 1),
                ("approach", 2),
                ("random_goals", 3),
                ("replay", 4),
            ],
        ),
        (
            "Method",
            &[
                ("ssa_paper", 1),
                ("ssa", 2),
                ("cbf", 3),
                ("ssm", 4),
                ("pfm", 5),
            ],
        ),
    ];
    let mut seen = BTreeSet::new();
    for (id, xml) in generated_descriptions() {
        for (name, items) in declared_enumerations(&xml) {
            let (_, want) = contract
                .iter()
                .find(|(n, _)| *n == name)
                .unwrap_or_else(|| panic!("{id}: type {name} is not in the contract"));
            let want: Vec<(String, i32)> = want.iter().map(|(n, v)| (n.to_string(), *v)).collect();
            assert_eq!(items, want, "{id}: items of {name}");
            seen.insert(name);
        }
    }
    assert_eq!(
        seen.len(),
        contract.len(),
        "every type is declared somewhere"
    );
    // The Rust enums carry the same codes as their tables.
    let codes_of = |name: &str| -> Vec<i32> {
        let table = ALL.iter().find(|t| t.name == name).unwrap();
        table.items.iter().map(|i| i.value).collect()
    };
    // One row per enum: its variants as codes, and the name of its table.
    macro_rules! codes {
        ($enum:ty) => {
            <$enum>::VARIANTS
                .iter()
                .map(|v| *v as i32)
                .collect::<Vec<i32>>()
        };
    }
    for (variants, name) in [
        (codes!(Status), "Status"),
        (codes!(Criterion), "Criterion"),
        (codes!(VelocitySource), "VelocitySource"),
        (codes!(IndexForm), "IndexForm"),
        (codes!(ScenarioKind), "Scenario"),
        (codes!(corobot_safety::safety::Method), "Method"),
    ] {
        assert_eq!(variants, codes_of(name), "{name}");
    }
}

#[test]
fn integer_variables_are_bounded_and_enumerations_stay_within_their_items() {
    let mut enumerations = 0;
    for (id, xml) in generated_descriptions() {
        let types = declared_enumerations(&xml);
        for block in xml.split("<ScalarVariable").skip(1) {
            let name = attribute(block, "name").unwrap();
            let Some(element) = elements(block, "Integer")
                .into_iter()
                .chain(elements(block, "Enumeration"))
                .next()
            else {
                continue;
            };
            let bound = |attr: &str| -> i64 {
                attribute(element, attr)
                    .unwrap_or_else(|| panic!("{id} {name}: no {attr}"))
                    .parse()
                    .unwrap()
            };
            let (min, max) = (bound("min"), bound("max"));
            assert!(min <= max, "{id} {name}");
            if name.starts_with("critical_") {
                assert_eq!(min, 0, "{id} {name}: 0 means no pair");
                assert!(attribute(block, "description")
                    .unwrap()
                    .contains("0: no pair"));
            }
            let Some(declared) = attribute(element, "declaredType") else {
                continue;
            };
            enumerations += 1;
            let (_, items) = types
                .iter()
                .find(|(n, _)| n == declared)
                .unwrap_or_else(|| panic!("{id} {name}: type {declared} is not declared"));
            let is_item = |v: i64| items.iter().any(|(_, value)| i64::from(*value) == v);
            assert!(
                is_item(min) && is_item(max),
                "{id} {name}: bounds are items"
            );
            if let Some(start) = attribute(element, "start") {
                assert!(is_item(start.parse().unwrap()), "{id} {name}: start");
            }
        }
    }
    // status x2, criterion/velocity_source/index_form x2, method x2, scenario x2.
    assert_eq!(enumerations, 12);
}

#[test]
fn enumeration_parameters_take_exactly_their_items() {
    use corobot_safety::models::{Phase, ScalarType};
    for config in builtin_configs() {
        let mut model = config.build().expect("model builds");
        let parameters: Vec<_> = model
            .variables()
            .iter()
            .filter(|v| v.declared_type.is_some() && v.scalar_type() == ScalarType::Integer)
            .filter(|v| v.causality == corobot_safety::models::Causality::Parameter)
            .cloned()
            .collect();
        for var in parameters {
            let ty = var.declared_type.unwrap();
            let vr = var.value_reference;
            for value in ty.items.iter().map(|i| i.value) {
                model
                    .set_integer(vr, value, Phase::Instantiated)
                    .unwrap_or_else(|e| panic!("{}: {value} refused: {e}", var.name));
            }
            for value in [ty.min() - 1, ty.max() + 1] {
                assert!(
                    model.set_integer(vr, value, Phase::Instantiated).is_err(),
                    "{}: {value} accepted",
                    var.name
                );
            }
        }
    }
}

#[test]
fn every_default_experiment_has_a_step_size() {
    for (id, xml) in generated_descriptions() {
        let experiment = elements(&xml, "DefaultExperiment")[0];
        let step: f64 = attribute(experiment, "stepSize")
            .unwrap_or_else(|| panic!("{id}: no stepSize"))
            .parse()
            .unwrap();
        assert!(step > 0.0, "{id}");
    }
}
