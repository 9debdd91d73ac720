//! The rules a variable table must follow to be described in a valid modelDescription.xml
//! (FMI 2.0 sections 2.2.7 and 2.2.8): checked before anything is written.

use std::collections::{HashMap, HashSet};

use thiserror::Error;

use super::units::parse_unit;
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
        check_enumeration(var)?;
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
pub(super) fn effective_initial(var: &Variable) -> Option<Initial> {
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
pub(super) fn writes_start(var: &Variable) -> bool {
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

/// An enumeration variable is an Integer whose start and bounds are items of its type.
fn check_enumeration(var: &Variable) -> Result<(), DescriptionError> {
    let Some(ty) = var.declared_type else {
        return Ok(());
    };
    if var.scalar_type() != ScalarType::Integer {
        return Err(invalid(
            var,
            "only Integer variables have an enumeration type",
        ));
    }
    let start = match var.start {
        Start::Integer(Some(v)) if writes_start(var) => Some(f64::from(v)),
        _ => None,
    };
    for (what, value) in [("start", start), ("min", var.min), ("max", var.max)] {
        let Some(value) = value else { continue };
        let is_item = value.fract() == 0.0 && ty.item(value as i32).is_some();
        if !is_item {
            return Err(invalid(
                var,
                format!(
                    "{what} {value} is not an item of {} ({})",
                    ty.name,
                    ty.listing()
                ),
            ));
        }
    }
    Ok(())
}

/// Value reference of each Real input -> its 1-based index in ModelVariables.
pub(super) fn real_input_indices(variables: &[Variable]) -> HashMap<u32, usize> {
    variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Input && v.scalar_type() == ScalarType::Real)
        .map(|(i, v)| (v.value_reference, i + 1))
        .collect()
}
