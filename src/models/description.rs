//! modelDescription.xml, generated from a model's variable table.
//!
//! Written directly (no serializer) in the element order of the FMI 2.0 XSD: UnitDefinitions,
//! LogCategories, DefaultExperiment, ModelVariables, ModelStructure. Variables appear in the
//! table's order, so a variable's `index` is its 1-based position in the table. Start values,
//! `initial` and ModelStructure follow section 2.2.7/2.2.8 of the standard; a table that breaks
//! those rules is rejected by [`check_variable_table`].

use std::collections::{HashMap, HashSet};
use std::fmt::Write as _;

use thiserror::Error;

use crate::fmi2::Category;
use crate::robot::InputKind;

use super::config::{FmuConfig, ModelKind};
use super::variables::{Causality, Initial, ScalarType, Start, Variability, Variable};

/// Why a variable table cannot be described in a valid modelDescription.xml.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DescriptionError {
    /// Two variables share a name.
    #[error("variable name '{0}' is used twice")]
    DuplicateName(String),
    /// Two variables of one type share a value reference.
    #[error("value reference {vr} is used twice for type {ty:?} ('{first}' and '{second}')")]
    DuplicateValueReference {
        /// The value reference.
        vr: u32,
        /// The scalar type.
        ty: ScalarType,
        /// First variable.
        first: String,
        /// Second variable.
        second: String,
    },
    /// A combination the standard forbids (causality, variability, initial, start, bounds).
    #[error("variable '{name}': {why}")]
    Invalid {
        /// The variable.
        name: String,
        /// What is wrong.
        why: String,
    },
    /// A unit name the generator cannot express in SI base units.
    #[error("unit '{unit}' of variable '{name}' is not understood: {why}")]
    Unit {
        /// The variable.
        name: String,
        /// The unit name.
        unit: String,
        /// What part is not understood.
        why: String,
    },
}

fn invalid(var: &Variable, why: impl Into<String>) -> DescriptionError {
    DescriptionError::Invalid {
        name: var.name.clone(),
        why: why.into(),
    }
}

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
    write_log_categories(&mut xml);
    write_default_experiment(&mut xml, config);
    write_model_variables(&mut xml, variables);
    write_model_structure(&mut xml, variables);
    xml.push_str("</fmiModelDescription>\n");
    xml
}

/// Check everything the generator relies on: unique names and value references, legal
/// causality/variability/initial combinations, start values where required, finite numbers,
/// bounds, known units, and output dependencies that name Real inputs.
pub fn check_variable_table(variables: &[Variable]) -> Result<(), DescriptionError> {
    let mut names = HashSet::new();
    // Keyed by the type's discriminant: ScalarType does not derive Hash.
    let mut refs: HashMap<(u8, u32), &str> = HashMap::new();
    for var in variables {
        if !names.insert(var.name.as_str()) {
            return Err(DescriptionError::DuplicateName(var.name.clone()));
        }
        if let Some(first) = refs.insert((var.scalar_type() as u8, var.value_reference), &var.name)
        {
            return Err(DescriptionError::DuplicateValueReference {
                vr: var.value_reference,
                ty: var.scalar_type(),
                first: first.to_owned(),
                second: var.name.clone(),
            });
        }
        check_kind(var)?;
        check_start(var)?;
        check_bounds(var)?;
        if let (ScalarType::Real, Some(unit)) = (var.scalar_type(), var.unit) {
            parse_unit(unit).map_err(|why| DescriptionError::Unit {
                name: var.name.clone(),
                unit: unit.to_owned(),
                why,
            })?;
        }
    }
    let real_inputs = real_input_indices(variables);
    for var in variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
    {
        for vr in var.depends_on.iter().flatten() {
            if !real_inputs.contains_key(vr) {
                return Err(invalid(
                    var,
                    format!("depends_on names {vr}, which is not a Real input"),
                ));
            }
        }
    }
    Ok(())
}

/// `initial` where the table leaves it out: the standard's default for the causality.
fn effective_initial(var: &Variable) -> Option<Initial> {
    match (var.initial, var.causality) {
        (_, Causality::Input) => None,
        (Some(initial), _) => Some(initial),
        (None, Causality::Parameter) => Some(Initial::Exact),
        (None, Causality::Output | Causality::Local) => Some(Initial::Calculated),
    }
}

fn check_kind(var: &Variable) -> Result<(), DescriptionError> {
    use Variability::{Continuous, Discrete, Fixed, Tunable};
    let legal_variability = match var.causality {
        Causality::Parameter => matches!(var.variability, Fixed | Tunable),
        Causality::Input | Causality::Output => matches!(var.variability, Discrete | Continuous),
        Causality::Local => true,
    };
    if !legal_variability {
        return Err(invalid(
            var,
            format!("{:?} cannot be {:?}", var.causality, var.variability),
        ));
    }
    if var.variability == Continuous && var.scalar_type() != ScalarType::Real {
        return Err(invalid(var, "only Real variables can be continuous"));
    }
    match (var.causality, var.initial) {
        (Causality::Input, Some(_)) => Err(invalid(var, "an input has no initial attribute")),
        (Causality::Parameter, Some(Initial::Approx | Initial::Calculated)) => {
            Err(invalid(var, "a parameter must have initial=\"exact\""))
        }
        _ => Ok(()),
    }
}

fn has_start(start: &Start) -> bool {
    match start {
        Start::Real(v) => v.is_some(),
        Start::Integer(v) => v.is_some(),
        Start::Boolean(v) => v.is_some(),
        Start::String(v) => v.is_some(),
    }
}

/// Whether the XML carries a start value: inputs always, others unless calculated.
fn writes_start(var: &Variable) -> bool {
    effective_initial(var) != Some(Initial::Calculated)
}

fn check_start(var: &Variable) -> Result<(), DescriptionError> {
    if writes_start(var) && !has_start(&var.start) {
        return Err(invalid(
            var,
            "needs a start value (input, parameter, or initial exact/approx)",
        ));
    }
    match var.start {
        Start::Real(Some(v)) if !v.is_finite() => {
            Err(invalid(var, format!("start {v} is not finite")))
        }
        _ => Ok(()),
    }
}

fn check_bounds(var: &Variable) -> Result<(), DescriptionError> {
    let ty = var.scalar_type();
    if matches!(ty, ScalarType::Boolean | ScalarType::String)
        && (var.min.is_some() || var.max.is_some())
    {
        return Err(invalid(var, "only Real and Integer variables have min/max"));
    }
    for bound in [var.min, var.max].into_iter().flatten() {
        if bound.is_nan() {
            return Err(invalid(var, "a bound is NaN"));
        }
        if ty == ScalarType::Integer
            && (bound.fract() != 0.0 || bound.abs() > i32::MAX as f64 + 1.0)
        {
            return Err(invalid(
                var,
                format!("Integer bound {bound} is not an integer"),
            ));
        }
    }
    let (lo, hi) = (
        var.min.unwrap_or(f64::NEG_INFINITY),
        var.max.unwrap_or(f64::INFINITY),
    );
    if lo > hi {
        return Err(invalid(var, format!("min {lo} > max {hi}")));
    }
    let start = match var.start {
        Start::Real(Some(v)) => Some(v),
        Start::Integer(Some(v)) => Some(f64::from(v)),
        _ => None,
    };
    match start {
        Some(s) if writes_start(var) && !(lo..=hi).contains(&s) => {
            Err(invalid(var, format!("start {s} is outside [{lo}, {hi}]")))
        }
        _ => Ok(()),
    }
}

/// Exponents of the SI base units (kg, m, s, A, K, mol, cd, rad) and a factor.
#[derive(Clone, Copy, Debug, PartialEq)]
struct BaseUnit {
    exponents: [i32; 8],
    factor: f64,
}

const BASE_NAMES: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

/// A unit symbol: its base exponents and factor.
fn symbol(name: &str) -> Option<BaseUnit> {
    let e = |kg, m, s, rad| BaseUnit {
        exponents: [kg, m, s, 0, 0, 0, 0, rad],
        factor: 1.0,
    };
    let base = BASE_NAMES.iter().position(|b| *b == name);
    if let Some(i) = base {
        let mut exponents = [0; 8];
        exponents[i] = 1;
        return Some(BaseUnit {
            exponents,
            factor: 1.0,
        });
    }
    Some(match name {
        "N" => e(1, 1, -2, 0),
        "J" => e(1, 2, -2, 0),
        "W" => e(1, 2, -3, 0),
        "Hz" => e(0, 0, -1, 0),
        "deg" => BaseUnit {
            factor: std::f64::consts::PI / 180.0,
            ..e(0, 0, 0, 1)
        },
        _ => return None,
    })
}

/// Parse a unit name such as `rad/s2`, `N.m`, `kg.m2`, `m/s^2`, `1/s` or `1`: factors
/// separated by `.`, each a symbol with an optional (possibly `^`-prefixed, signed) integer
/// exponent; everything after a `/` is in the denominator.
fn parse_unit(unit: &str) -> Result<BaseUnit, String> {
    let mut result = BaseUnit {
        exponents: [0; 8],
        factor: 1.0,
    };
    for (part_index, part) in unit.split('/').enumerate() {
        let sign = if part_index == 0 { 1 } else { -1 };
        for factor in part.split('.') {
            if factor == "1" {
                continue;
            }
            let split = factor
                .find(|c: char| !c.is_ascii_alphabetic())
                .unwrap_or(factor.len());
            let (name, exponent) = factor.split_at(split);
            let exponent = exponent.strip_prefix('^').unwrap_or(exponent);
            let exponent: i32 = if exponent.is_empty() {
                1
            } else {
                exponent
                    .parse()
                    .map_err(|_| format!("bad exponent in '{factor}'"))?
            };
            let base = symbol(name).ok_or_else(|| format!("unknown symbol '{name}'"))?;
            for (r, b) in result.exponents.iter_mut().zip(base.exponents) {
                *r += sign * exponent * b;
            }
            result.factor *= base.factor.powi(sign * exponent);
        }
    }
    Ok(result)
}

/// XML-escape text for an attribute value (also fine as element text).
fn escape(text: &str) -> String {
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
    match &config.robot {
        Some(robot) => {
            let _ = writeln!(
                xml,
                "  <DefaultExperiment startTime=\"0.0\" stepSize=\"{}\"/>",
                real(robot.sample_time)
            );
        }
        None => xml.push_str("  <DefaultExperiment startTime=\"0.0\"/>\n"),
    }
}

fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

fn variability_name(v: Variability) -> &'static str {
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
            xml.push_str("<Integer");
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

/// Value reference of each Real input -> its 1-based index in ModelVariables.
fn real_input_indices(variables: &[Variable]) -> HashMap<u32, usize> {
    variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Input && v.scalar_type() == ScalarType::Real)
        .map(|(i, v)| (v.value_reference, i + 1))
        .collect()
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
    fn units_reduce_to_si_base_exponents() {
        // Oracle: the SI definitions (N = kg m s^-2), written out by hand.
        let cases: [(&str, [i32; 8]); 9] = [
            ("rad", [0, 0, 0, 0, 0, 0, 0, 1]),
            ("rad/s", [0, 0, -1, 0, 0, 0, 0, 1]),
            ("rad/s2", [0, 0, -2, 0, 0, 0, 0, 1]),
            ("rad/s^2", [0, 0, -2, 0, 0, 0, 0, 1]),
            ("m/s", [0, 1, -1, 0, 0, 0, 0, 0]),
            ("N.m", [1, 2, -2, 0, 0, 0, 0, 0]),
            ("kg.m2", [1, 2, 0, 0, 0, 0, 0, 0]),
            ("1/s", [0, 0, -1, 0, 0, 0, 0, 0]),
            ("1", [0; 8]),
        ];
        for (unit, exponents) in cases {
            assert_eq!(parse_unit(unit).unwrap().exponents, exponents, "{unit}");
        }
        let deg = parse_unit("deg/s").unwrap();
        assert!((deg.factor - std::f64::consts::PI / 180.0).abs() < 1e-15);
        assert!(parse_unit("furlong").is_err());
        assert!(parse_unit("m^x").is_err());
    }

    #[test]
    fn escaping_covers_markup_and_whitespace() {
        assert_eq!(
            escape("a<b & \"c\" 'd'>"),
            "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;"
        );
        assert_eq!(escape("x\ny\u{1}"), "x&#10;y");
    }
}
