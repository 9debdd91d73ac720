//! Saved model state: the values of every variable plus each model's own state, as JSON.
//!
//! Reals are stored as their IEEE bit patterns, so a round trip is exact for every value
//! (including NaN and infinities, which plain JSON numbers cannot hold).

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::variables::{Causality, ScalarType, Start, VariableTable};
use super::{ModelError, Phase};

/// Serialize a state struct to bytes.
pub(crate) fn to_bytes<T: Serialize>(state: &T) -> Vec<u8> {
    serde_json::to_vec(state).expect("model state serializes")
}

/// Parse bytes written by [`to_bytes`].
pub(crate) fn from_bytes<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, ModelError> {
    serde_json::from_slice(bytes).map_err(|e| ModelError::State(format!("cannot restore: {e}")))
}

/// Parse bytes written by [`to_bytes`] into a model state whose `values` must fit `table`.
pub(crate) fn restore<T: DeserializeOwned>(
    bytes: &[u8],
    table: &VariableTable,
    values: fn(&T) -> &Values,
) -> Result<T, ModelError> {
    let restored: T = from_bytes(bytes)?;
    values(&restored).check_restorable(table)?;
    Ok(restored)
}

/// Serde adapter: an `f64` as its `u64` bit pattern.
pub(crate) mod f64_bits {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Write the bit pattern.
    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        x.to_bits().serialize(s)
    }

    /// Read the bit pattern.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        u64::deserialize(d).map(f64::from_bits)
    }
}

/// Serde adapter: a `Vec<f64>` as `u64` bit patterns.
pub(crate) mod vec_f64_bits {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Write the bit patterns.
    pub fn serialize<S: Serializer>(xs: &[f64], s: S) -> Result<S::Ok, S::Error> {
        let bits: Vec<u64> = xs.iter().map(|x| x.to_bits()).collect();
        bits.serialize(s)
    }

    /// Read the bit patterns.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        Vec::<u64>::deserialize(d).map(|v| v.into_iter().map(f64::from_bits).collect())
    }
}

/// The current value of every variable, indexed by value reference per scalar type.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct Values {
    /// Real values (bit-exact in the saved state).
    #[serde(with = "vec_f64_bits")]
    pub reals: Vec<f64>,
    /// Integer values.
    pub integers: Vec<i32>,
    /// Boolean values.
    pub booleans: Vec<bool>,
    /// String values.
    pub strings: Vec<String>,
}

impl Values {
    /// Start values of a table; calculated variables (no start) begin at zero.
    pub fn from_starts(table: &VariableTable) -> Self {
        let mut values = Values {
            reals: vec![0.0; table.count(ScalarType::Real)],
            integers: vec![0; table.count(ScalarType::Integer)],
            booleans: vec![false; table.count(ScalarType::Boolean)],
            strings: vec![String::new(); table.count(ScalarType::String)],
        };
        for var in table.variables() {
            let vr = var.value_reference as usize;
            match &var.start {
                Start::Real(x) => values.reals[vr] = x.unwrap_or(0.0),
                Start::Integer(x) => values.integers[vr] = x.unwrap_or(0),
                Start::Boolean(x) => values.booleans[vr] = x.unwrap_or(false),
                Start::String(x) => values.strings[vr] = x.clone().unwrap_or_default(),
            }
        }
        values
    }

    /// Check that saved values fit a table (same number of variables of each type) and could
    /// have come from the model: every Real but the inputs finite and within its declared
    /// bounds (a forged state must not put a NaN or an overflowing value into an output).
    /// Inputs are left to each model's own input checks, as when they are set.
    pub fn check_restorable(&self, table: &VariableTable) -> Result<(), ModelError> {
        let same = self.reals.len() == table.count(ScalarType::Real)
            && self.integers.len() == table.count(ScalarType::Integer)
            && self.booleans.len() == table.count(ScalarType::Boolean)
            && self.strings.len() == table.count(ScalarType::String);
        if !same {
            return Err(ModelError::State(
                "saved variables do not match this model".into(),
            ));
        }
        let reals = table
            .variables()
            .iter()
            .filter(|v| v.scalar_type() == ScalarType::Real && v.causality != Causality::Input);
        for var in reals {
            let x = self.reals[var.value_reference as usize];
            let inside =
                x.is_finite() && var.min.is_none_or(|m| x >= m) && var.max.is_none_or(|m| x <= m);
            if !inside {
                return Err(ModelError::State(format!(
                    "saved value {x} of '{}' is not finite or outside its bounds",
                    var.name
                )));
            }
        }
        Ok(())
    }

    /// Copy consecutive Reals into a joint-style array (entries past the range untouched).
    pub fn read_reals(&self, vrs: &std::ops::Range<u32>, out: &mut [f64]) {
        let stored = &self.reals[vrs.start as usize..vrs.end as usize];
        for (o, &x) in out.iter_mut().zip(stored) {
            *o = x;
        }
    }

    /// Write consecutive Reals from a slice.
    pub fn write_reals(&mut self, vrs: &std::ops::Range<u32>, values: &[f64]) {
        for (vr, &x) in vrs.clone().zip(values) {
            self.reals[vr as usize] = x;
        }
    }
}

impl Values {
    /// Read a Real by value reference.
    pub fn get_real(&self, table: &VariableTable, vr: u32) -> Result<f64, ModelError> {
        table.lookup(ScalarType::Real, vr)?;
        Ok(self.reals[vr as usize])
    }

    /// Write a Real input or parameter; non-finite values are refused, nothing is clamped.
    pub fn set_real(
        &mut self,
        table: &VariableTable,
        vr: u32,
        x: f64,
        phase: Phase,
    ) -> Result<(), ModelError> {
        let var = table.check_set(ScalarType::Real, vr, phase, Some(x))?;
        if !x.is_finite() {
            return Err(ModelError::InvalidValue {
                name: var.name.clone(),
                value: x.to_string(),
                why: "not a finite number".into(),
            });
        }
        self.reals[vr as usize] = x;
        Ok(())
    }

    /// Read an Integer or a Boolean by value reference.
    pub fn get<T: Slot>(&self, table: &VariableTable, vr: u32) -> Result<T, ModelError> {
        table.lookup(T::TYPE, vr)?;
        Ok(T::slots(self)[vr as usize])
    }

    /// Write an Integer or Boolean input or parameter.
    pub fn set<T: Slot>(
        &mut self,
        table: &VariableTable,
        vr: u32,
        x: T,
        phase: Phase,
    ) -> Result<(), ModelError> {
        table.check_set(T::TYPE, vr, phase, x.bounded())?;
        T::slots_mut(self)[vr as usize] = x;
        Ok(())
    }

    /// Read a String by value reference.
    pub fn get_string(&self, table: &VariableTable, vr: u32) -> Result<&str, ModelError> {
        table.lookup(ScalarType::String, vr)?;
        Ok(&self.strings[vr as usize])
    }

    /// Write a String input or parameter.
    pub fn set_string(
        &mut self,
        table: &VariableTable,
        vr: u32,
        x: &str,
        phase: Phase,
    ) -> Result<(), ModelError> {
        table.check_set(ScalarType::String, vr, phase, None)?;
        x.clone_into(&mut self.strings[vr as usize]);
        Ok(())
    }
}

/// A scalar type [`Values`] keeps in a vector of its own and stores as it is set: Integer or
/// Boolean.
pub trait Slot: Copy {
    /// Its FMI type.
    const TYPE: ScalarType;
    /// Its values.
    fn slots(values: &Values) -> &[Self];
    /// Its values, to write.
    fn slots_mut(values: &mut Values) -> &mut [Self];
    /// The value a declared `[min, max]` is checked against; `None`: a type without bounds.
    fn bounded(self) -> Option<f64>;
}

/// [`Slot`] of a type: its FMI type, the field of [`Values`] holding it, and its bounded value.
macro_rules! slot {
    ($ty:ty, $scalar:ident, $field:ident, |$x:ident| $bounded:expr) => {
        impl Slot for $ty {
            const TYPE: ScalarType = ScalarType::$scalar;
            fn slots(values: &Values) -> &[Self] {
                &values.$field
            }
            fn slots_mut(values: &mut Values) -> &mut [Self] {
                &mut values.$field
            }
            fn bounded(self) -> Option<f64> {
                let $x = self;
                $bounded
            }
        }
    };
}

slot!(i32, Integer, integers, |x| Some(f64::from(x)));
slot!(bool, Boolean, booleans, |_x| None);
