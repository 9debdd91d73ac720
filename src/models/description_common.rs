//! What the FMI 2.0 and FMI 3.0 modelDescription.xml writers share: escaping, number format,
//! the model's description text and header metadata, unit definitions, enumeration items, log
//! categories, the default step and the generation time stamp. Both standards spell these the
//! same way, so one writer keeps the two descriptions of an FMU in agreement.

use std::fmt::Write as _;

use crate::fmi2::Category;
use crate::robot::InputKind;

use super::config::{FmuConfig, ModelKind};
use super::enumerations::EnumerationType;
use super::human_source::DEFAULT_STEP_SIZE as HUMAN_STEP_SIZE;
use super::units::{parse_unit, BASE_NAMES};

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
pub(crate) fn real(v: f64) -> String {
    format!("{v:?}")
}

/// The `description` attribute of the header: what the model is.
pub(crate) fn model_text(config: &FmuConfig) -> String {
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

/// `author`, `version`, `copyright` and `license` of the header. `generationDateAndTime` is
/// added only to the copy shipped in an FMU ([`stamp_generation_time`]), so that the
/// committed copies do not change with every commit.
pub(crate) fn header_metadata() -> String {
    format!(
        "  author=\"{AUTHOR}\"\n  version=\"{}\"\n  copyright=\"Copyright the {AUTHOR}\"\n  license=\"{}\"",
        env!("CARGO_PKG_VERSION"),
        escape(env!("CARGO_PKG_LICENSE")),
    )
}

const AUTHOR: &str = "corobot_safety contributors";

/// `generationDateAndTime` (an xs:dateTime) inserted before the header attribute `anchor`
/// (e.g. `"\n  variableNamingConvention="`), which the header writer is known to write.
pub(crate) fn stamp_generation_time(xml: &str, anchor: &str, date_and_time: &str) -> String {
    assert!(xml.contains(anchor), "the header writer writes {anchor:?}");
    let stamped = format!(
        "\n  generationDateAndTime=\"{}\"{anchor}",
        escape(date_and_time)
    );
    xml.replacen(anchor, &stamped, 1)
}

/// `<UnitDefinitions>` of the given unit names (sorted, each once; nothing when empty). The
/// units were checked to parse when the variable table was.
pub(crate) fn write_unit_definitions<'a>(xml: &mut String, units: impl Iterator<Item = &'a str>) {
    let mut units: Vec<&str> = units.collect();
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

/// The enumeration types `types` declares, each once, in order of first use.
pub(crate) fn distinct_types(
    types: impl Iterator<Item = &'static EnumerationType>,
) -> Vec<&'static EnumerationType> {
    let mut distinct: Vec<&'static EnumerationType> = Vec::new();
    for ty in types {
        if !distinct.iter().any(|t| t.name == ty.name) {
            distinct.push(ty);
        }
    }
    distinct
}

/// The `<Item>` lines of an enumeration type, each line starting with `indent`.
pub(crate) fn write_enumeration_items(xml: &mut String, ty: &EnumerationType, indent: &str) {
    for item in ty.items {
        let _ = writeln!(
            xml,
            "{indent}<Item name=\"{}\" value=\"{}\" description=\"{}\"/>",
            escape(item.name),
            item.value,
            escape(item.description)
        );
    }
}

/// `<LogCategories>`: the categories the FMI layers log under.
pub(crate) fn write_log_categories(xml: &mut String) {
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

/// `<DefaultExperiment>`: the robot's sample time, or the human source's default step.
pub(crate) fn write_default_experiment(xml: &mut String, config: &FmuConfig) {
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
