//! The FMI 3.0 modelDescription.xml, generated from a model's [`ArrayTable`].
//!
//! Written directly, in the element order of the FMI 3.0 XSD: CoSimulation, UnitDefinitions,
//! TypeDefinitions, LogCategories, DefaultExperiment, ModelVariables, ModelStructure. What it
//! shares with the FMI 2.0 description (units, enumeration items, log categories, header
//! metadata, default step) comes from the same writers. Names are plain identifiers
//! (`human_a`), so the naming convention is `flat`; arrays carry `<Dimension>`s, and the
//! safety controller's capsule arrays are sized by the structural parameter `humans`.

use std::fmt::Write as _;

use super::array_table::{ArrayCausality, ArrayTable, ArrayType, ArrayVariable, Dimension};
use super::config::FmuConfig;
use super::description_common::{
    distinct_types, escape, header_metadata, model_text, real, stamp_generation_time,
    write_default_experiment, write_enumeration_items, write_log_categories,
    write_unit_definitions,
};
use super::variables::{Initial, Start, Variability};

/// The FMI 3.0 modelDescription.xml of the FMU `config` describes, whose FMI 3.0 variables
/// are `table` (as `ArrayModel::new(config)?.table()` gives them).
pub fn model_description3_xml(config: &FmuConfig, table: &ArrayTable) -> String {
    let variables = table.variables();
    let mut xml = String::with_capacity(512 * variables.len() + 4096);
    write_header(&mut xml, config, has_clock(table));
    let units = variables
        .iter()
        .filter(|v| v.ty == ArrayType::Float64)
        .filter_map(|v| v.unit);
    write_unit_definitions(&mut xml, units);
    write_type_definitions(&mut xml, variables);
    write_log_categories(&mut xml);
    write_default_experiment(&mut xml, config);
    xml.push_str("  <ModelVariables>\n");
    for variable in variables {
        write_variable(&mut xml, variable);
    }
    xml.push_str("  </ModelVariables>\n");
    write_model_structure(&mut xml, variables);
    xml.push_str("</fmiModelDescription>\n");
    xml
}

/// The FMI 3.0 modelDescription.xml shipped inside an FMU: [`model_description3_xml`] with
/// `generationDateAndTime` (an xs:dateTime) after `generationTool`'s block.
pub fn shipped_model_description3_xml(
    config: &FmuConfig,
    table: &ArrayTable,
    generation_date_and_time: &str,
) -> String {
    stamp_generation_time(
        &model_description3_xml(config, table),
        "\n  variableNamingConvention=",
        generation_date_and_time,
    )
}

/// Whether the model has the input clock `sample`: only then does it support event mode.
fn has_clock(table: &ArrayTable) -> bool {
    table.variables().iter().any(|v| v.ty == ArrayType::Clock)
}

fn write_header(xml: &mut String, config: &FmuConfig, event_mode: bool) {
    let id = escape(&config.model_identifier());
    let _ = write!(
        xml,
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="{id}"
  instantiationToken="{token}"
  description="{description}"
  generationTool="corobot_safety {version}"
{metadata}
  variableNamingConvention="flat">
  <CoSimulation
    modelIdentifier="{id}"
    needsExecutionTool="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"
    providesDirectionalDerivatives="false"
    providesAdjointDerivatives="false"
    providesPerElementDependencies="false"
    canHandleVariableCommunicationStepSize="true"
    maxOutputDerivativeOrder="0"
    providesIntermediateUpdate="false"
    mightReturnEarlyFromDoStep="false"
    canReturnEarlyAfterIntermediateUpdate="false"
    hasEventMode="{event_mode}"
    providesEvaluateDiscreteStates="false"/>
"#,
        token = escape(&config.guid()),
        description = escape(&model_text(config)),
        version = env!("CARGO_PKG_VERSION"),
        metadata = header_metadata(),
    );
}

fn write_type_definitions(xml: &mut String, variables: &[ArrayVariable]) {
    let types = distinct_types(variables.iter().filter_map(|v| match v.ty {
        ArrayType::Enumeration(ty) => Some(ty),
        _ => None,
    }));
    if types.is_empty() {
        return;
    }
    xml.push_str("  <TypeDefinitions>\n");
    for ty in types {
        let _ = writeln!(
            xml,
            "    <EnumerationType name=\"{}\" description=\"{}\">",
            escape(ty.name),
            escape(ty.description)
        );
        write_enumeration_items(xml, ty, "      ");
        xml.push_str("    </EnumerationType>\n");
    }
    xml.push_str("  </TypeDefinitions>\n");
}

/// The element name of a type.
fn element_name(ty: ArrayType) -> &'static str {
    match ty {
        ArrayType::Float64 => "Float64",
        ArrayType::Int32 => "Int32",
        ArrayType::Enumeration(_) => "Enumeration",
        ArrayType::Boolean => "Boolean",
        ArrayType::String => "String",
        ArrayType::UInt64 => "UInt64",
        ArrayType::Clock => "Clock",
    }
}

/// The FMI 3.0 causality as the XML writes it.
pub(crate) fn causality3_name(c: ArrayCausality) -> &'static str {
    match c {
        ArrayCausality::Independent => "independent",
        ArrayCausality::StructuralParameter => "structuralParameter",
        ArrayCausality::Parameter => "parameter",
        ArrayCausality::Input => "input",
        ArrayCausality::Output => "output",
        ArrayCausality::Local => "local",
    }
}

/// The variability as the XML writes it.
fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// `initial` as the standard defaults it where the table leaves it out (section 2.4.7.5):
/// none for `time` and inputs (whose start is their value), exact for parameters, calculated
/// for outputs and locals.
fn effective_initial(variable: &ArrayVariable) -> Option<Initial> {
    match (variable.initial, variable.causality) {
        (_, ArrayCausality::Independent | ArrayCausality::Input) => None,
        (Some(initial), _) => Some(initial),
        (None, ArrayCausality::Parameter | ArrayCausality::StructuralParameter) => {
            Some(Initial::Exact)
        }
        (None, ArrayCausality::Output | ArrayCausality::Local) => Some(Initial::Calculated),
    }
}

/// Whether the variable declares start values: every one that is not calculated, except
/// `time` (which the importer sets) and clocks (which have none).
fn writes_start(variable: &ArrayVariable) -> bool {
    variable.causality != ArrayCausality::Independent
        && variable.ty != ArrayType::Clock
        && effective_initial(variable) != Some(Initial::Calculated)
}

fn write_variable(xml: &mut String, v: &ArrayVariable) {
    let _ = write!(
        xml,
        "    <{}\n      name=\"{}\"\n      valueReference=\"{}\"\n      description=\"{}\"\n      causality=\"{}\"\n      variability=\"{}\"",
        element_name(v.ty),
        escape(&v.name),
        v.value_reference,
        escape(&array_description(v)),
        causality3_name(v.causality),
        variability_name(v.variability),
    );
    if let (Some(initial), true) = (v.initial, v.causality != ArrayCausality::Input) {
        let _ = write!(xml, "\n      initial=\"{}\"", initial_name(initial));
    }
    if v.clocked {
        let _ = write!(xml, "\n      clocks=\"{}\"", super::array_table::SAMPLE_VR);
    }
    write_type_attributes(xml, v);
    let strings = match (&v.ty, writes_start(v)) {
        (ArrayType::String, true) => v.start.iter().collect(),
        _ => Vec::new(),
    };
    if v.dimensions.is_empty() && strings.is_empty() {
        xml.push_str("/>\n");
        return;
    }
    xml.push_str(">\n");
    for dimension in &v.dimensions {
        let _ = match dimension {
            Dimension::Fixed(n) => writeln!(xml, "      <Dimension start=\"{n}\"/>"),
            Dimension::Humans => writeln!(
                xml,
                "      <Dimension valueReference=\"{}\"/>",
                super::array_table::HUMANS_VR
            ),
        };
    }
    for start in strings {
        if let Start::String(Some(text)) = start {
            let _ = writeln!(xml, "      <Start value=\"{}\"/>", escape(text));
        }
    }
    let _ = writeln!(xml, "    </{}>", element_name(v.ty));
}

/// The description of a variable: an array's is its first element's with the index words
/// made general (`position of joint 1` is `position of each joint`), so that it describes
/// every element.
pub(crate) fn array_description(v: &ArrayVariable) -> String {
    if v.dimensions.is_empty() {
        return v.description.clone();
    }
    let text = v.description.replace("of joint 1", "of each joint");
    let text = general_capsule(&text);
    let text = match (
        text.strip_prefix("x coordinate of "),
        text.strip_prefix("x of "),
    ) {
        (Some(rest), _) => format!("x, y, z coordinates of {rest}"),
        (None, Some(rest)) => format!("x, y, z of {rest}"),
        (None, None) => text,
    };
    match text.strip_suffix(", world x") {
        Some(head) => format!("{head}, world x, y, z"),
        None => text,
    }
}

/// `human capsule 1 (head)` as `each human capsule`, `the head capsule` as `each capsule`.
fn general_capsule(text: &str) -> String {
    const FIRST: &str = "human capsule 1";
    if let Some(at) = text.find(FIRST) {
        let mut end = at + FIRST.len();
        if text[end..].starts_with(" (") {
            end += text[end..].find(')').map_or(0, |close| close + 1);
        }
        return format!("{}each human capsule{}", &text[..at], &text[end..]);
    }
    let words: Vec<&str> = text.split(' ').collect();
    let the_part = (0..words.len().saturating_sub(2))
        .find(|&i| words[i] == "the" && words[i + 2].starts_with("capsule"));
    match the_part {
        Some(i) => [&words[..i], &["each"], &words[i + 2..]].concat().join(" "),
        None => text.to_owned(),
    }
}

fn initial_name(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// Type attributes: declared type, unit, bounds, the clock's interval kind and start values.
fn write_type_attributes(xml: &mut String, v: &ArrayVariable) {
    if let ArrayType::Enumeration(ty) = v.ty {
        let _ = write!(xml, "\n      declaredType=\"{}\"", escape(ty.name));
    }
    if let Some(unit) = v.unit.filter(|_| v.ty == ArrayType::Float64) {
        let _ = write!(xml, "\n      unit=\"{}\"", escape(unit));
    }
    let integer = !matches!(v.ty, ArrayType::Float64);
    for (attr, value) in [("min", v.min), ("max", v.max)] {
        match value {
            // An infinite bound is no bound.
            Some(b) if b.is_finite() && integer => {
                let _ = write!(xml, "\n      {attr}=\"{}\"", b as i64);
            }
            Some(b) if b.is_finite() => {
                let _ = write!(xml, "\n      {attr}=\"{}\"", real(b));
            }
            _ => {}
        }
    }
    if v.ty == ArrayType::Clock {
        // The interval is the controller's `dt`, a parameter: the FMU reports it with
        // fmi3GetIntervalDecimal once initialization has fixed it.
        xml.push_str("\n      intervalVariability=\"fixed\"");
    }
    if writes_start(v) && v.ty != ArrayType::String {
        if let Some(list) = start_list(&v.start) {
            let _ = write!(xml, "\n      start=\"{list}\"");
        }
    }
}

/// The start values as an xs:list, or none if an element has none.
fn start_list(start: &[Start]) -> Option<String> {
    let texts: Option<Vec<String>> = start
        .iter()
        .map(|s| match s {
            Start::Real(v) => v.map(real),
            Start::Integer(v) => v.map(|v| v.to_string()),
            Start::Boolean(v) => v.map(|v| v.to_string()),
            Start::String(v) => v.clone().map(|v| escape(&v)),
        })
        .collect();
    texts.filter(|t| !t.is_empty()).map(|t| t.join(" "))
}

/// ModelStructure: every output with the variables it depends on directly (`dependencies`
/// lists value references in FMI 3.0), then the initial unknowns: outputs computed in
/// initialization that no clock holds (a clocked output is only defined at its ticks).
fn write_model_structure(xml: &mut String, variables: &[ArrayVariable]) {
    xml.push_str("  <ModelStructure>\n");
    let outputs: Vec<&ArrayVariable> = variables
        .iter()
        .filter(|v| v.causality == ArrayCausality::Output)
        .collect();
    for output in &outputs {
        let mut deps: Vec<u32> = output.depends_on.iter().flatten().copied().collect();
        deps.sort_unstable();
        deps.dedup();
        let list: Vec<String> = deps.iter().map(u32::to_string).collect();
        let _ = write!(
            xml,
            "    <Output valueReference=\"{}\" dependencies=\"{}\"",
            output.value_reference,
            list.join(" ")
        );
        if !deps.is_empty() {
            let kinds = vec!["dependent"; deps.len()].join(" ");
            let _ = write!(xml, " dependenciesKind=\"{kinds}\"");
        }
        xml.push_str("/>\n");
    }
    // In initialization mode an output may also depend on parameters, which `depends_on` does
    // not list; leaving `dependencies` out declares "depends on all knowns", always correct.
    for output in outputs.iter().filter(|v| !v.clocked) {
        if matches!(
            effective_initial(output),
            Some(Initial::Calculated | Initial::Approx)
        ) {
            let _ = writeln!(
                xml,
                "    <InitialUnknown valueReference=\"{}\"/>",
                output.value_reference
            );
        }
    }
    xml.push_str("  </ModelStructure>\n");
}
