//! The modelDescription.xml generator against a hand-written variable table, read back with an
//! independent parser (fmi-schema, strict about unknown attributes).

mod common;

use common::variable as var;
use corobot_safety::human::{HumanCapsuleSpec, HumanDescription};
use corobot_safety::models::description::{
    check_variable_table, model_description_xml, DescriptionError,
};
use corobot_safety::models::{
    Causality, FmuConfig, Initial, ModelKind, Start, Variability, Variable,
};
use corobot_safety::robot::{DhJoint, InputKind, RobotDescription};
use fmi::schema::fmi2::{Causality as XCausality, Fmi2ModelDescription, ScalarVariableElement};
use fmi::schema::traits::FmiModelDescription;

fn robot() -> RobotDescription {
    let joint = DhJoint {
        d: 0.0,
        a: 0.5,
        alpha: 0.0,
        q_min: -3.0,
        q_max: 3.0,
        dq_max: 2.0,
        u_max: 10.0,
    };
    RobotDescription {
        name: "testarm".into(),
        description: "two links".into(),
        base: [0.0; 3],
        joints: vec![joint.clone(), joint],
        capsules: vec![],
        input: InputKind::Torque,
        dynamics: None,
        home: vec![0.0, 0.0],
        sample_time: 0.002,
    }
}

fn config() -> FmuConfig {
    FmuConfig {
        kind: ModelKind::SafetyController,
        robot: Some(robot()),
        human: Some(HumanDescription {
            name: "disk".into(),
            capsules: vec![HumanCapsuleSpec {
                part: "body".into(),
                radius: 0.2,
                min_distance: 0.1,
            }],
        }),
    }
}

/// A small safety-controller-like table: 3 Real inputs (vr 0..2), outputs with and without
/// feedthrough, parameters of every type, a local.
fn table() -> Vec<Variable> {
    use Causality::*;
    use Variability::*;
    let input = |name: &str, vr, unit| Variable {
        unit: Some(unit),
        ..var(name, vr, Start::Real(Some(0.0)), Input, Continuous)
    };
    vec![
        input("q[1]", 0, "rad"),
        input("dq[1]", 1, "rad/s"),
        input("u_ref[1]", 2, "N.m"),
        Variable {
            unit: Some("N.m"),
            // Deliberately unsorted and repeated: the XML lists sorted indices once each.
            depends_on: Some(vec![2, 0, 1, 0]),
            ..var("u[1]", 3, Start::Real(None), Output, Continuous)
        },
        Variable {
            unit: Some("m"),
            depends_on: Some(vec![0]),
            description: "distance <robot & human> \"d\"".into(),
            ..var("d", 4, Start::Real(Some(1.0)), Output, Continuous)
        },
        Variable {
            initial: Some(Initial::Exact),
            unit: Some("m"),
            ..var("q_plant", 5, Start::Real(Some(0.5)), Output, Continuous)
        },
        var("status", 0, Start::Integer(None), Output, Discrete),
        var("active", 0, Start::Boolean(None), Output, Discrete),
        Variable {
            unit: Some("m"),
            min: Some(0.0),
            max: Some(f64::INFINITY),
            ..var("dmin", 6, Start::Real(Some(0.05)), Parameter, Fixed)
        },
        Variable {
            min: Some(1.0),
            max: Some(3.0),
            ..var("criterion", 1, Start::Integer(Some(3)), Parameter, Fixed)
        },
        var(
            "use_predictor",
            1,
            Start::Boolean(Some(false)),
            Parameter,
            Tunable,
        ),
        var(
            "replay_file",
            0,
            Start::String(Some("a&b.csv".into())),
            Parameter,
            Fixed,
        ),
        Variable {
            unit: Some("m/s2"),
            ..var("scratch", 7, Start::Real(None), Local, Continuous)
        },
    ]
}

fn parse(xml: &str) -> Fmi2ModelDescription {
    Fmi2ModelDescription::deserialize(xml).unwrap_or_else(|e| panic!("{e}\n{xml}"))
}

fn index_of(md: &Fmi2ModelDescription, name: &str) -> u32 {
    let i = md
        .model_variables
        .variables
        .iter()
        .position(|v| v.name == name)
        .unwrap();
    i as u32 + 1
}

#[test]
fn header_and_capabilities_are_what_the_fmi_layer_implements() {
    let config = config();
    let md = parse(&model_description_xml(&config, &table()));
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.model_name, "SafetyController_testarm");
    assert_eq!(md.guid, config.guid());
    assert_eq!(md.variable_naming_convention.as_deref(), Some("structured"));
    assert_eq!(md.number_of_event_indicators, Some(0));
    assert!(md.model_exchange.is_none());
    let cs = md.co_simulation.expect("CoSimulation element");
    assert_eq!(cs.model_identifier, "SafetyController_testarm");
    let flags = [
        (cs.can_handle_variable_communication_step_size, true),
        (cs.can_get_and_set_fmu_state, true),
        (cs.can_serialize_fmu_state, true),
        (cs.can_not_use_memory_management_functions, true),
        (cs.can_interpolate_inputs, false),
        (cs.can_run_asynchronuously, false),
        (cs.provides_directional_derivative, false),
        (cs.needs_execution_tool, false),
    ];
    for (i, (value, expected)) in flags.into_iter().enumerate() {
        assert_eq!(value, Some(expected), "flag {i}");
    }
    assert_eq!(cs.max_output_derivative_order, Some(0));
    let step = md.default_experiment.expect("DefaultExperiment").step_size;
    assert_eq!(step, Some(0.002), "the robot's sample time");
    let names: Vec<_> = md
        .log_categories
        .unwrap()
        .categories
        .into_iter()
        .map(|c| c.name)
        .collect();
    assert_eq!(
        names,
        [
            "logStatusWarning",
            "logStatusError",
            "logAll",
            "logSafetyIntervention"
        ]
    );
}

#[test]
fn elements_follow_the_xsd_order() {
    let xml = model_description_xml(&config(), &table());
    let order = [
        "<CoSimulation",
        "<UnitDefinitions>",
        "<LogCategories>",
        "<DefaultExperiment",
        "<ModelVariables>",
        "<ModelStructure>",
        "<Outputs>",
        "<InitialUnknowns>",
    ];
    let positions: Vec<usize> = order
        .iter()
        .map(|tag| xml.find(tag).unwrap_or_else(|| panic!("{tag} missing")))
        .collect();
    assert!(positions.windows(2).all(|w| w[0] < w[1]), "{positions:?}");
    assert!(xml.trim_end().ends_with("</fmiModelDescription>"));
}

#[test]
fn variables_keep_table_order_types_and_start_rules() {
    let table = table();
    let md = parse(&model_description_xml(&config(), &table));
    assert_eq!(md.model_variables.variables.len(), table.len());
    for (xml_var, var) in md.model_variables.variables.iter().zip(&table) {
        assert_eq!(xml_var.name, var.name);
        assert_eq!(xml_var.value_reference, var.value_reference);
        assert_eq!(
            xml_var.description.as_deref(),
            Some(var.description.as_str())
        );
    }
    let by_name = |n: &str| {
        md.model_variables
            .variables
            .iter()
            .find(|v| v.name == n)
            .unwrap()
    };
    let real_start = |n: &str| match &by_name(n).elem {
        ScalarVariableElement::Real(r) => r.start,
        other => panic!("{n} is {other:?}"),
    };
    assert_eq!(real_start("q[1]"), Some(0.0), "inputs need a start");
    assert_eq!(real_start("u[1]"), None);
    // "d" has a start in the table, but a calculated output must not carry one.
    assert_eq!(real_start("d"), None);
    assert_eq!(
        real_start("q_plant"),
        Some(0.5),
        "initial exact keeps its start"
    );
    assert_eq!(real_start("scratch"), None);
    assert!(
        matches!(&by_name("criterion").elem, ScalarVariableElement::Integer(i) if i.start == Some(3))
    );
    assert!(
        matches!(&by_name("use_predictor").elem, ScalarVariableElement::Boolean(b) if b.start == Some(false))
    );
    assert!(
        matches!(&by_name("status").elem, ScalarVariableElement::Integer(i) if i.start.is_none())
    );
    assert!(matches!(by_name("dmin").causality, XCausality::Parameter));
    assert_eq!(
        by_name("d").description.as_deref(),
        Some("distance <robot & human> \"d\"")
    );
}

#[test]
fn model_structure_lists_outputs_with_sorted_input_dependencies() {
    let md = parse(&model_description_xml(&config(), &table()));
    let outputs = &md.model_structure.outputs.unknowns;
    let expected: Vec<u32> = ["u[1]", "d", "q_plant", "status", "active"]
        .iter()
        .map(|n| index_of(&md, n))
        .collect();
    assert_eq!(
        outputs.iter().map(|u| u.index).collect::<Vec<_>>(),
        expected
    );
    let inputs: Vec<u32> = ["q[1]", "dq[1]", "u_ref[1]"]
        .iter()
        .map(|n| index_of(&md, n))
        .collect();
    assert_eq!(outputs[0].dependencies, inputs);
    assert_eq!(outputs[0].dependencies_kind.len(), 3);
    assert_eq!(outputs[1].dependencies, [index_of(&md, "q[1]")]);
    assert!(outputs[2].dependencies.is_empty() && outputs[2].dependencies_kind.is_empty());
    // Initial unknowns: outputs that are calculated (or approx) — not the exact one.
    let initial: Vec<u32> = md
        .model_structure
        .initial_unknowns
        .unknowns
        .iter()
        .map(|u| u.index)
        .collect();
    let expected: Vec<u32> = ["u[1]", "d", "status", "active"]
        .iter()
        .map(|n| index_of(&md, n))
        .collect();
    assert_eq!(initial, expected);
    assert!(md.model_structure.derivatives.unknowns.is_empty());
}

#[test]
fn units_are_declared_once_with_si_exponents() {
    let xml = model_description_xml(&config(), &table());
    let md = parse(&xml);
    let units = md.unit_definitions.expect("UnitDefinitions").units;
    let names: Vec<&str> = units.iter().map(|u| u.name.as_str()).collect();
    assert_eq!(names, ["N.m", "m", "m/s2", "rad", "rad/s"]);
    let base = |n: &str| {
        units
            .iter()
            .find(|u| u.name == n)
            .unwrap()
            .base_unit
            .as_ref()
            .unwrap()
    };
    // SI: N.m = kg m^2 s^-2, m/s2 = m s^-2, rad/s = rad s^-1.
    let torque = base("N.m");
    assert_eq!(
        (torque.kg, torque.m, torque.s, torque.rad),
        (Some(1), Some(2), Some(-2), None)
    );
    let acc = base("m/s2");
    assert_eq!((acc.kg, acc.m, acc.s), (None, Some(1), Some(-2)));
    assert_eq!((base("rad/s").rad, base("rad/s").s), (Some(1), Some(-1)));
    assert!(
        xml.contains(r#"<Real unit="m" min="0.0" start="0.05"/>"#),
        "infinite max omitted"
    );
    assert!(xml.contains(r#"start="a&amp;b.csv""#));
}

#[test]
fn empty_structure_parts_are_omitted() {
    let params = vec![var(
        "k",
        0,
        Start::Real(Some(1.0)),
        Causality::Parameter,
        Variability::Fixed,
    )];
    let xml = model_description_xml(&config(), &params);
    assert!(!xml.contains("<Outputs"));
    assert!(!xml.contains("<InitialUnknowns"));
    assert!(!xml.contains("<UnitDefinitions"), "no units used");
    parse(&xml);
}

#[test]
fn invalid_tables_are_rejected_with_the_variable_named() {
    use Causality::*;
    use Variability::*;
    let mut no_start = table();
    no_start[0].start = Start::Real(None);
    assert!(
        matches!(check_variable_table(&no_start), Err(DescriptionError::Invalid { name, .. }) if name == "q[1]")
    );

    let mut dup = table();
    dup[1].value_reference = 0;
    assert!(matches!(
        check_variable_table(&dup),
        Err(DescriptionError::DuplicateValueReference { vr: 0, .. })
    ));

    let mut dep_on_param = table();
    dep_on_param[3].depends_on = Some(vec![6]); // vr 6 is the parameter dmin
    assert!(check_variable_table(&dep_on_param).is_err());

    let mut bad_unit = table();
    bad_unit[0].unit = Some("furlong");
    assert!(matches!(
        check_variable_table(&bad_unit),
        Err(DescriptionError::Unit { .. })
    ));

    let continuous_int = vec![var("n", 0, Start::Integer(Some(1)), Input, Continuous)];
    assert!(check_variable_table(&continuous_int).is_err());

    let input_with_initial = vec![Variable {
        initial: Some(Initial::Exact),
        ..var("x", 0, Start::Real(Some(0.0)), Input, Continuous)
    }];
    assert!(check_variable_table(&input_with_initial).is_err());

    let out_of_bounds = vec![Variable {
        max: Some(1.0),
        ..var("p", 0, Start::Real(Some(2.0)), Parameter, Fixed)
    }];
    assert!(check_variable_table(&out_of_bounds).is_err());

    assert_eq!(check_variable_table(&table()), Ok(()));
}
