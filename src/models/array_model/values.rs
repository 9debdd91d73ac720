//! Values carried from a model into the same model rebuilt for another number of humans.

use crate::models::variables::{Causality, ScalarType};
use crate::models::{FmuModel, ModelError, Phase};

/// Write into `new` every parameter and input value of `old` whose variable `new` has too
/// (same name and type): what the importer set before changing `humans` stays set.
pub(super) fn carry_over(old: &mut dyn FmuModel, new: &mut dyn FmuModel) -> Result<(), ModelError> {
    let wanted: Vec<(String, ScalarType, u32)> = new
        .variables()
        .iter()
        .filter(|v| matches!(v.causality, Causality::Parameter | Causality::Input))
        .map(|v| (v.name.clone(), v.scalar_type(), v.value_reference))
        .collect();
    for (name, ty, vr) in wanted {
        let Some(from) = old
            .variables()
            .iter()
            .find(|v| v.name == name && v.scalar_type() == ty)
            .map(|v| v.value_reference)
        else {
            continue;
        };
        let phase = Phase::Instantiated;
        match ty {
            ScalarType::Real => new.set_real(vr, old.get_real(from)?, phase)?,
            ScalarType::Integer => new.set_integer(vr, old.get_integer(from)?, phase)?,
            ScalarType::Boolean => new.set_boolean(vr, old.get_boolean(from)?, phase)?,
            ScalarType::String => {
                let text = old.get_string(from)?.to_owned();
                new.set_string(vr, &text, phase)?
            }
        }
    }
    Ok(())
}
