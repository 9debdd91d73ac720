//! modelDescription.xml, generated from a model's variable table.
//!
//! Written directly (no serializer) in the element order of the FMI 2.0 XSD: UnitDefinitions,
//! TypeDefinitions, LogCategories, DefaultExperiment, ModelVariables, ModelStructure. Variables appear in the
//! table's order, so a variable's `index` is its 1-based position in the table. Start values,
//! `initial` and ModelStructure follow section 2.2.7/2.2.8 of the standard; a table that breaks
//! those rules is rejected by [`check_variable_table`].

use std::fmt::Write as _;

use crate::fmi2::Category;
use crate::robot::InputKind;

use super::config::{FmuConfig, ModelKind};
use super::enumerations::EnumerationType;
use super::human_source::DEFAULT_STEP_SIZE as HUMAN_STEP_SIZE;
pub use super::table_check::{check_variable_table, DescriptionError};
use super::table_check::{effective_initial, real_input_indices, writes_start};
use super::units::{parse_unit, BASE_NAMES};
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
    write_unit_definitions(&mut xml, variables);
    write_type_definitions(&mut xml, variables);
    write_log_categories(&mut xml);
    write_default_experiment(&mut xml, config);
    write_model_variables(&mut xml, variables);
    write_model_structure(&mut xml, variables);
    xml.push_str("</fmiModelDescription>\n");
    xml
}

/// XML-escape text for an attribute value (also fine as element text, and as HTML).
pub(crate) fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => {
                let _ = write!(out, "&#{};", c as u32);
            }
            // Other control characters are not allowed in XML 1.0 at all.
            c if (c as u32) < 0x20 => {}
            c => out.push(c),
        }
    }
    out
}

/// A Real as xs:double (shortest round-trip form).
fn real(v: f64) -> String {
    format!("{v:?}")
}

fn model_text(config: &FmuConfig) -> String {
    let robot = config.robot.as_ref().map_or("?", |r| r.name.as_str());
    let human = config.human.as_ref().map_or("?", |h| h.name.as_str());
    match config.kind {
        ModelKind::SafetyController => format!(
            "Safe set algorithm safety controller (Liu & Tomizuka) for robot {robot} and human {human}"
        ),
        ModelKind::ArmPlant => match config.robot.as_ref().map(|r| r.input) {
            Some(InputKind::Torque) => format!("Rigid-body dynamics plant of robot {robot}"),
            _ => format!("Double-integrator plant of robot {robot}"),
        },
        ModelKind::Baseline => format!("Baseline (efficiency) controller of robot {robot}"),
        ModelKind::Human => format!("Human motion source {human}"),
    }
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

/// `author`, `version`, `copyright` and `license` of the header. `generationDateAndTime` is
/// added only to the copy shipped in an FMU ([`shipped_model_description_xml`]), so that the
/// committed copies do not change with every commit.
fn header_metadata() -> String {
    format!(
        "  author=\"{AUTHOR}\"\n  version=\"{}\"\n  copyright=\"Copyright the {AUTHOR}\"\n  license=\"{}\"",
        env!("CARGO_PKG_VERSION"),
        escape(env!("CARGO_PKG_LICENSE")),
    )
}

const AUTHOR: &str = "corobot_safety contributors";

/// The modelDescription.xml shipped inside an FMU: [`model_description_xml`] with
/// `generationDateAndTime` (an xs:dateTime) after `generationTool`.
pub fn shipped_model_description_xml(
    config: &FmuConfig,
    variables: &[Variable],
    generation_date_and_time: &str,
) -> String {
    let xml = model_description_xml(config, variables);
    let anchor = "\n  variableNamingConvention=";
    assert!(xml.contains(anchor), "the header writer writes {anchor:?}");
    let stamped = format!(
        "\n  generationDateAndTime=\"{}\"{anchor}",
        escape(generation_date_and_time)
    );
    xml.replacen(anchor, &stamped, 1)
}

fn write_unit_definitions(xml: &mut String, variables: &[Variable]) {
    let mut units: Vec<&str> = variables
        .iter()
        .filter(|v| v.scalar_type() == ScalarType::Real)
        .filter_map(|v| v.unit)
        .collect();
    units.sort_unstable();
    units.dedup();
    if units.is_empty() {
        return;
    }
    xml.push_str("  <UnitDefinitions>\n");
    for unit in units {
        let base = parse_unit(unit).expect("units were checked");
        let _ = write!(xml, "    <Unit name=\"{}\">\n      <BaseUnit", escape(unit));
        for (name, exponent) in BASE_NAMES.iter().zip(base.exponents) {
            if exponent != 0 {
                let _ = write!(xml, " {name}=\"{exponent}\"");
            }
        }
        if base.factor != 1.0 {
            let _ = write!(xml, " factor=\"{}\"", real(base.factor));
        }
        xml.push_str("/>\n    </Unit>\n");
    }
    xml.push_str("  </UnitDefinitions>\n");
}

/// The enumeration types the variables declare, each once, in order of first use.
fn declared_types(variables: &[Variable]) -> Vec<&'static EnumerationType> {
    let mut types: Vec<&'static EnumerationType> = Vec::new();
    for ty in variables.iter().filter_map(|v| v.declared_type) {
        if !types.iter().any(|t| t.name == ty.name) {
            types.push(ty);
        }
    }
    types
}

fn write_type_definitions(xml: &mut String, variables: &[Variable]) {
    let types = declared_types(variables);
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
        for item in ty.items {
            let _ = writeln!(
                xml,
                "        <Item name=\"{}\" value=\"{}\" description=\"{}\"/>",
                escape(item.name),
                item.value,
                escape(item.description)
            );
        }
        xml.push_str("      </Enumeration>\n    </SimpleType>\n");
    }
    xml.push_str("  </TypeDefinitions>\n");
}

fn write_log_categories(xml: &mut String) {
    xml.push_str("  <LogCategories>\n");
    for category in Category::ALL {
        let _ = writeln!(
            xml,
            "    <Category name=\"{}\" description=\"{}\"/>",
            category.name(),
            escape(category.description())
        );
    }
    xml.push_str("  </LogCategories>\n");
}

fn write_default_experiment(xml: &mut String, config: &FmuConfig) {
    let step = config
        .robot
        .as_ref()
        .map_or(HUMAN_STEP_SIZE, |robot| robot.sample_time);
    let _ = writeln!(
        xml,
        "  <DefaultExperiment startTime=\"0.0\" stepSize=\"{}\"/>",
        real(step)
    );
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping_covers_markup_and_whitespace() {
        assert_eq!(
            escape("a<b & \"c\" 'd'>"),
            "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;"
        );
        assert_eq!(escape("x\ny\u{1}"), "x&#10;y");
    }
}
