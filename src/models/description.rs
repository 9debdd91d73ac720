//! modelDescription.xml, generated from a model's variable table.
//!
//! Written directly (no serializer) in the element order of the FMI 2.0 XSD: UnitDefinitions,
//! TypeDefinitions, LogCategories, DefaultExperiment, ModelVariables, ModelStructure. Variables appear in the
//! table's order, so a variable's `index` is its 1-based position in the table. Start values,
//! `initial` and ModelStructure follow section 2.2.7/2.2.8 of the standard; a table that breaks
//! those rules is rejected by [`check_variable_table`].

use std::fmt::Write as _;

use super::config::FmuConfig;
pub(crate) use super::description_common::escape;
use super::description_common::{
    distinct_types, header_metadata, model_text, real, stamp_generation_time,
    write_default_experiment, write_enumeration_items, write_log_categories,
    write_unit_definitions,
};
pub use super::table_check::{check_variable_table, DescriptionError};
use super::table_check::{effective_initial, real_input_indices, writes_start};
use super::variables::{Causality, Initial, ScalarType, Start, Variability, Variable};

/// The modelDescription.xml of the FMU `config` describes, whose model has `variables`.
///
/// # Panics
/// If the table breaks the standard's rules (see [`check_variable_table`]): the table is code,
/// so this is a programming error, and the packager checks first to report it cleanly.
pub fn model_description_xml(config: &FmuConfig, variables: &[Variable]) -> String {
    if let Err(e) = check_variable_table(variables) {
        panic!(
            "variable table of {} is invalid: {e}",
            config.model_identifier()
        );
    }
    let mut xml = String::with_capacity(256 * variables.len() + 4096);
    write_header(&mut xml, config);
    write_units(&mut xml, variables);
    write_type_definitions(&mut xml, variables);
    write_log_categories(&mut xml);
    write_default_experiment(&mut xml, config);
    write_model_variables(&mut xml, variables);
    write_model_structure(&mut xml, variables);
    xml.push_str("</fmiModelDescription>\n");
    xml
}

fn write_header(xml: &mut String, config: &FmuConfig) {
    let id = escape(&config.model_identifier());
    let _ = write!(
        xml,
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="{id}"
  guid="{guid}"
  description="{description}"
  generationTool="corobot_safety {version}"
{metadata}
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="{id}"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>
"#,
        guid = escape(&config.guid()),
        description = escape(&model_text(config)),
        version = env!("CARGO_PKG_VERSION"),
        metadata = header_metadata(),
    );
}

/// The modelDescription.xml shipped inside an FMU: [`model_description_xml`] with
/// `generationDateAndTime` (an xs:dateTime) after `generationTool`.
pub fn shipped_model_description_xml(
    config: &FmuConfig,
    variables: &[Variable],
    generation_date_and_time: &str,
) -> String {
    let xml = model_description_xml(config, variables);
    stamp_generation_time(
        &xml,
        "\n  variableNamingConvention=",
        generation_date_and_time,
    )
}

fn write_units(xml: &mut String, variables: &[Variable]) {
    let units = variables
        .iter()
        .filter(|v| v.scalar_type() == ScalarType::Real)
        .filter_map(|v| v.unit);
    write_unit_definitions(xml, units);
}

fn write_type_definitions(xml: &mut String, variables: &[Variable]) {
    let types = distinct_types(variables.iter().filter_map(|v| v.declared_type));
    if types.is_empty() {
        return;
    }
    xml.push_str("  <TypeDefinitions>\n");
    for ty in types {
        let _ = writeln!(
            xml,
            "    <SimpleType name=\"{}\" description=\"{}\">\n      <Enumeration>",
            escape(ty.name),
            escape(ty.description)
        );
        write_enumeration_items(xml, ty, "        ");
        xml.push_str("      </Enumeration>\n    </SimpleType>\n");
    }
    xml.push_str("  </TypeDefinitions>\n");
}

/// The causality as the XML writes it.
pub(crate) fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

/// The variability as the XML writes it.
pub(crate) fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn initial_name(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

fn write_model_variables(xml: &mut String, variables: &[Variable]) {
    xml.push_str("  <ModelVariables>\n");
    for (i, var) in variables.iter().enumerate() {
        let _ = write!(
            xml,
            "    <!-- index {} -->\n    <ScalarVariable\n      name=\"{}\"\n      valueReference=\"{}\"\n      description=\"{}\"\n      causality=\"{}\"\n      variability=\"{}\"",
            i + 1,
            escape(&var.name),
            var.value_reference,
            escape(&var.description),
            causality_name(var.causality),
            variability_name(var.variability),
        );
        if let Some(initial) = var.initial {
            let _ = write!(xml, "\n      initial=\"{}\"", initial_name(initial));
        }
        xml.push_str(">\n      ");
        write_type_element(xml, var);
        xml.push_str("\n    </ScalarVariable>\n");
    }
    xml.push_str("  </ModelVariables>\n");
}

fn write_type_element(xml: &mut String, var: &Variable) {
    let start = writes_start(var);
    let bounds = |xml: &mut String, integer: bool| {
        for (attr, value) in [("min", var.min), ("max", var.max)] {
            match value {
                Some(v) if v.is_finite() && integer => {
                    let _ = write!(xml, " {attr}=\"{}\"", v as i64);
                }
                Some(v) if v.is_finite() => {
                    let _ = write!(xml, " {attr}=\"{}\"", real(v));
                }
                // An infinite bound is no bound.
                _ => {}
            }
        }
    };
    match &var.start {
        Start::Real(value) => {
            xml.push_str("<Real");
            if let Some(unit) = var.unit {
                let _ = write!(xml, " unit=\"{}\"", escape(unit));
            }
            bounds(xml, false);
            if let (true, Some(v)) = (start, value) {
                let _ = write!(xml, " start=\"{}\"", real(*v));
            }
        }
        Start::Integer(value) => {
            match var.declared_type {
                Some(ty) => {
                    let _ = write!(xml, "<Enumeration declaredType=\"{}\"", escape(ty.name));
                }
                None => xml.push_str("<Integer"),
            }
            bounds(xml, true);
            if let (true, Some(v)) = (start, value) {
                let _ = write!(xml, " start=\"{v}\"");
            }
        }
        Start::Boolean(value) => {
            xml.push_str("<Boolean");
            if let (true, Some(v)) = (start, value) {
                let _ = write!(xml, " start=\"{v}\"");
            }
        }
        Start::String(value) => {
            xml.push_str("<String");
            if let (true, Some(v)) = (start, value) {
                let _ = write!(xml, " start=\"{}\"", escape(v));
            }
        }
    }
    xml.push_str("/>");
}

fn write_model_structure(xml: &mut String, variables: &[Variable]) {
    let inputs = real_input_indices(variables);
    let outputs: Vec<(usize, &Variable)> = variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| (i + 1, v))
        .collect();
    xml.push_str("  <ModelStructure>\n");
    if !outputs.is_empty() {
        xml.push_str("    <Outputs>\n");
        for (index, var) in &outputs {
            let mut deps: Vec<usize> = var
                .depends_on
                .iter()
                .flatten()
                .map(|vr| inputs[vr])
                .collect();
            deps.sort_unstable();
            deps.dedup();
            let list: Vec<String> = deps.iter().map(usize::to_string).collect();
            let _ = write!(
                xml,
                "      <Unknown index=\"{index}\" dependencies=\"{}\"",
                list.join(" ")
            );
            if !deps.is_empty() {
                let kinds = vec!["dependent"; deps.len()].join(" ");
                let _ = write!(xml, " dependenciesKind=\"{kinds}\"");
            }
            xml.push_str("/>\n");
        }
        xml.push_str("    </Outputs>\n");
    }
    // In initialization mode an output may also depend on parameters, which `depends_on` does
    // not list; leaving `dependencies` out declares "depends on all knowns", always correct.
    let initial: Vec<usize> = outputs
        .iter()
        .filter(|(_, v)| {
            matches!(
                effective_initial(v),
                Some(Initial::Calculated | Initial::Approx)
            )
        })
        .map(|(i, _)| *i)
        .collect();
    if !initial.is_empty() {
        xml.push_str("    <InitialUnknowns>\n");
        for index in initial {
            let _ = writeln!(xml, "      <Unknown index=\"{index}\"/>");
        }
        xml.push_str("    </InitialUnknowns>\n");
    }
    xml.push_str("  </ModelStructure>\n");
}
