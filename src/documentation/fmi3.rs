//! `documentation/index.html` of an FMI 3.0 FMU: the FMI 2.0 page's sections on what the
//! model does, then how its FMI 2.0 scalar names map to the FMI 3.0 arrays, the `humans`
//! parameter and `sample` clock, the platforms, and one row per FMI 3.0 variable.

use std::fmt::Write as _;

use super::{enumeration_items, escape, page_start, section};
use crate::models::array_table::{ArrayTable, ArrayType, ArrayVariable, Dimension};
use crate::models::description3::{array_description, causality3_name};
use crate::models::{FmuConfig, ModelKind, Start, Variability};

/// The complete HTML page of one FMI 3.0 FMU. `platforms` are the `binaries/` directories
/// (FMI 3.0 platform tuples) it carries.
pub fn index_html3(config: &FmuConfig, table: &ArrayTable, platforms: &[&str]) -> String {
    let id = config.model_identifier();
    let mut html = page_start(config, 1024 * table.variables().len() + 8192);
    section(&mut html, "FMI 3.0 names", &names_section(config));
    let binaries = platforms
        .iter()
        .map(|p| format!("<code>binaries/{p}/{id}</code>"))
        .collect::<Vec<_>>()
        .join(", ");
    section(
        &mut html,
        "Platforms",
        &format!(
            "<p>FMI 3.0 co-simulation; binaries: {binaries}. Each exports only the \
             <code>fmi3*</code> functions. Several instances may live in one process and in \
             different threads; FMU state can be got, set and serialized.</p>"
        ),
    );
    html.push_str("<h2>Variables</h2>\n");
    variable_table(&mut html, table);
    html.push_str("</body>\n</html>\n");
    html
}

fn names_section(config: &FmuConfig) -> String {
    let mut text = String::from(
        "<p>The signals above are named as in the FMI 2.0 FMU. Here the scalars of one signal \
         are one array, row-major: <code>q[j]</code> is element <code>j</code> of the array \
         <code>q</code>, <code>human[i].a[k]</code> element <code>(i, k)</code> of \
         <code>human_a</code>. Enumerations are read and written with \
         <code>fmi3GetInt64</code>/<code>fmi3SetInt64</code>.</p>",
    );
    if config.kind == ModelKind::SafetyController {
        text.push_str(
            "<p>The structural parameter <code>humans</code> (set in configuration mode, \
             1 by default) sizes the capsule arrays <code>[humans, capsules per human, 3]</code>: \
             human <code>h</code> is the slice <code>[h, :, :]</code>, its terminal \
             <code>human&lt;h&gt;</code>. The input clock <code>sample</code> (interval \
             <code>dt</code>, read with <code>fmi3GetIntervalDecimal</code>) is for importers \
             that use event mode: the outputs are then computed at its ticks and held between \
             them. Without event mode the FMU behaves as the FMI 2.0 one.</p>",
        );
    }
    text
}

fn shape_text(v: &ArrayVariable) -> String {
    if v.dimensions.is_empty() {
        return "-".into();
    }
    let extents: Vec<String> = v
        .dimensions
        .iter()
        .map(|d| match d {
            Dimension::Fixed(n) => n.to_string(),
            Dimension::Humans => "humans".into(),
        })
        .collect();
    format!("[{}]", extents.join(", "))
}

fn type_text(v: &ArrayVariable) -> (String, String) {
    match v.ty {
        ArrayType::Enumeration(e) => (e.name.into(), enumeration_items(e)),
        other => (format!("{other:?}"), String::new()),
    }
}

/// The start values as the description writes them, shortened where all elements agree.
fn start_text(v: &ArrayVariable) -> String {
    let texts: Vec<String> = v
        .start
        .iter()
        .map(|s| match s {
            Start::Real(Some(x)) => format!("{x:?}"),
            Start::Integer(Some(x)) => x.to_string(),
            Start::Boolean(Some(x)) => x.to_string(),
            Start::String(Some(x)) => format!("\"{}\"", escape(x)),
            _ => "-".into(),
        })
        .collect();
    match texts.first() {
        None => "-".into(),
        Some(first) if texts.iter().all(|t| t == first) => first.clone(),
        Some(_) => texts.join(" "),
    }
}

fn variability_text(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn variable_table(html: &mut String, table: &ArrayTable) {
    html.push_str(
        "<table>\n<tr><th>name</th><th>causality</th><th>variability</th><th>type</th>\
         <th>unit</th><th>start</th><th>shape</th><th>meaning</th></tr>\n",
    );
    for v in table.variables() {
        let (type_name, items) = type_text(v);
        let clocked = if v.clocked {
            " <em>(clocked by <code>sample</code>)</em>"
        } else {
            ""
        };
        let _ = writeln!(
            html,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{type_name}</td><td>{}</td>\
             <td>{}</td><td>{}</td><td>{}{clocked}{items}</td></tr>",
            escape(&v.name),
            causality3_name(v.causality),
            variability_text(v.variability),
            escape(v.unit.unwrap_or("-")),
            start_text(v),
            shape_text(v),
            escape(&array_description(v)),
        );
    }
    html.push_str("</table>\n");
}
