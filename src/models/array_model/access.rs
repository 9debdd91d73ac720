//! The typed getters and setters of [`ArrayModel`]: each value reference names a whole array,
//! whose elements are the model's scalars, row-major.

use super::{refused, ArrayModel, Mode};
use crate::models::array_table::{
    ArrayTable, ArrayType, ArrayVariable, HUMANS_VR, SAMPLE_VR, TIME_VR,
};
use crate::models::ModelError;

const FLOAT64: &[ArrayType] = &[ArrayType::Float64];
const INT32: &[ArrayType] = &[ArrayType::Int32];
const INT64: &[ArrayType] = &[ArrayType::Enumeration(&crate::models::enumerations::STATUS)];
const UINT64: &[ArrayType] = &[ArrayType::UInt64];
const BOOLEAN: &[ArrayType] = &[ArrayType::Boolean];
const STRING: &[ArrayType] = &[ArrayType::String];
const CLOCK: &[ArrayType] = &[ArrayType::Clock];

/// The variable of a value reference, checked to be of one of the types `accepted` (every
/// enumeration is accepted as the one Int64 kind).
pub(super) fn find<'a>(
    table: &'a ArrayTable,
    by_vr: &[Option<usize>],
    vr: u32,
    accepted: &[ArrayType],
    what: &str,
) -> Result<&'a ArrayVariable, ModelError> {
    let index = by_vr
        .get(vr as usize)
        .copied()
        .flatten()
        .ok_or(ModelError::UnknownValueReference { vr, ty: "any" })?;
    let variable = &table.variables()[index];
    let same_kind = |ty: &ArrayType| {
        *ty == variable.ty
            || matches!(
                (ty, variable.ty),
                (ArrayType::Enumeration(_), ArrayType::Enumeration(_))
            )
    };
    if accepted.iter().any(same_kind) {
        Ok(variable)
    } else {
        Err(ModelError::InvalidValue {
            name: variable.name.clone(),
            value: format!("value reference {vr}"),
            why: format!("it is not a {what} variable"),
        })
    }
}

/// Walk the variables of `vrs` with the slice of `values` each one moves, the count checked
/// first; `each` gets the variable and its slice.
macro_rules! for_each_array {
    ($self:ident, $vrs:ident, $values:ident, $accepted:expr, $what:literal, |$var:ident, $slice:ident| $body:block) => {{
        $self.check_count($vrs, $values.len(), $accepted, $what)?;
        let mut at = 0;
        for &vr in $vrs {
            let $var = find(&$self.table, &$self.by_vr, vr, $accepted, $what)?;
            let n = $var.value_count();
            let $slice = &mut $values[at..at + n];
            at += n;
            $body
        }
        Ok(())
    }};
}

/// Configuration mode is for structural parameters (`humans`) only.
fn only_structural_in_configuration(mode: Mode) -> Result<(), ModelError> {
    if mode == Mode::Configuration {
        Err(refused(
            "a variable other than humans",
            "only structural parameters are set in configuration mode",
        ))
    } else {
        Ok(())
    }
}

impl ArrayModel {
    /// `fmi3GetFloat64`.
    pub fn get_float64(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), ModelError> {
        for_each_array!(self, vrs, values, FLOAT64, "Float64", |var, out| {
            if var.value_reference == TIME_VR {
                out[0] = self.clock.time();
                continue;
            }
            let held = var.clocked && self.clock.holds();
            for (slot, &e) in out.iter_mut().zip(&var.elements) {
                *slot = if held {
                    self.clock.held_real(e)
                } else {
                    self.model.get_real(e)?
                };
            }
        })
    }

    /// `fmi3SetFloat64`; `time` is not settable.
    pub fn set_float64(
        &mut self,
        vrs: &[u32],
        values: &[f64],
        mode: Mode,
    ) -> Result<(), ModelError> {
        only_structural_in_configuration(mode)?;
        self.check_count(vrs, values.len(), FLOAT64, "Float64")?;
        let mut at = 0;
        for &vr in vrs {
            let var = find(&self.table, &self.by_vr, vr, FLOAT64, "Float64")?;
            if var.value_reference == TIME_VR {
                return Err(refused("time", "the independent variable is not settable"));
            }
            let n = var.value_count();
            self.model
                .set_reals(&var.elements, &values[at..at + n], mode.phase())?;
            at += n;
        }
        Ok(())
    }

    /// `fmi3GetInt32`.
    pub fn get_int32(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), ModelError> {
        for_each_array!(self, vrs, values, INT32, "Int32", |var, out| {
            let held = var.clocked && self.clock.holds();
            for (slot, &e) in out.iter_mut().zip(&var.elements) {
                *slot = if held {
                    self.clock.held_integer(e)
                } else {
                    self.model.get_integer(e)?
                };
            }
        })
    }

    /// `fmi3SetInt32`.
    pub fn set_int32(&mut self, vrs: &[u32], values: &[i32], mode: Mode) -> Result<(), ModelError> {
        only_structural_in_configuration(mode)?;
        self.check_count(vrs, values.len(), INT32, "Int32")?;
        let mut at = 0;
        for &vr in vrs {
            let var = find(&self.table, &self.by_vr, vr, INT32, "Int32")?;
            for (&e, &value) in var.elements.iter().zip(&values[at..]) {
                self.model.set_integer(e, value, mode.phase())?;
            }
            at += var.value_count();
        }
        Ok(())
    }

    /// `fmi3GetInt64`: the enumerations.
    pub fn get_int64(&mut self, vrs: &[u32], values: &mut [i64]) -> Result<(), ModelError> {
        for_each_array!(
            self,
            vrs,
            values,
            INT64,
            "Int64 (enumeration)",
            |var, out| {
                let held = var.clocked && self.clock.holds();
                for (slot, &e) in out.iter_mut().zip(&var.elements) {
                    let value = if held {
                        self.clock.held_integer(e)
                    } else {
                        self.model.get_integer(e)?
                    };
                    *slot = i64::from(value);
                }
            }
        )
    }

    /// `fmi3SetInt64`: the enumerations, whose values are checked against their items.
    pub fn set_int64(&mut self, vrs: &[u32], values: &[i64], mode: Mode) -> Result<(), ModelError> {
        only_structural_in_configuration(mode)?;
        self.check_count(vrs, values.len(), INT64, "Int64 (enumeration)")?;
        let mut at = 0;
        for &vr in vrs {
            let var = find(&self.table, &self.by_vr, vr, INT64, "Int64 (enumeration)")?;
            for (&e, &value) in var.elements.iter().zip(&values[at..]) {
                let narrow = i32::try_from(value).map_err(|_| ModelError::InvalidValue {
                    name: var.name.clone(),
                    value: value.to_string(),
                    why: "outside the range of every enumeration item".into(),
                })?;
                self.model.set_integer(e, narrow, mode.phase())?;
            }
            at += var.value_count();
        }
        Ok(())
    }

    /// `fmi3GetUInt64`: `humans`.
    pub fn get_uint64(&mut self, vrs: &[u32], values: &mut [u64]) -> Result<(), ModelError> {
        let humans = self.humans() as u64;
        for_each_array!(self, vrs, values, UINT64, "UInt64", |var, out| {
            debug_assert_eq!(var.value_reference, HUMANS_VR);
            out[0] = humans;
        })
    }

    /// `fmi3SetUInt64`: `humans`, which rebuilds the model for that many humans.
    pub fn set_uint64(
        &mut self,
        vrs: &[u32],
        values: &[u64],
        mode: Mode,
    ) -> Result<(), ModelError> {
        self.check_count(vrs, values.len(), UINT64, "UInt64")?;
        // Every value is checked before the first resize, so a refused list changes nothing.
        for &humans in values {
            self.check_humans(humans, mode)?;
        }
        match values.last() {
            Some(&humans) => self.resize(humans, mode),
            None => Ok(()),
        }
    }

    /// `fmi3GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<(), ModelError> {
        for_each_array!(self, vrs, values, BOOLEAN, "Boolean", |var, out| {
            let held = var.clocked && self.clock.holds();
            for (slot, &e) in out.iter_mut().zip(&var.elements) {
                *slot = if held {
                    self.clock.held_boolean(e)
                } else {
                    self.model.get_boolean(e)?
                };
            }
        })
    }

    /// `fmi3SetBoolean`.
    pub fn set_boolean(
        &mut self,
        vrs: &[u32],
        values: &[bool],
        mode: Mode,
    ) -> Result<(), ModelError> {
        only_structural_in_configuration(mode)?;
        self.check_count(vrs, values.len(), BOOLEAN, "Boolean")?;
        let mut at = 0;
        for &vr in vrs {
            let var = find(&self.table, &self.by_vr, vr, BOOLEAN, "Boolean")?;
            for (&e, &value) in var.elements.iter().zip(&values[at..]) {
                self.model.set_boolean(e, value, mode.phase())?;
            }
            at += var.value_count();
        }
        Ok(())
    }

    /// `fmi3GetString`: one string per element.
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, ModelError> {
        let mut out = Vec::new();
        for &vr in vrs {
            let var = find(&self.table, &self.by_vr, vr, STRING, "String")?;
            for &e in &var.elements {
                out.push(self.model.get_string(e)?.to_owned());
            }
        }
        Ok(out)
    }

    /// `fmi3SetString`.
    pub fn set_string(
        &mut self,
        vrs: &[u32],
        values: &[&str],
        mode: Mode,
    ) -> Result<(), ModelError> {
        only_structural_in_configuration(mode)?;
        self.check_count(vrs, values.len(), STRING, "String")?;
        let mut at = 0;
        for &vr in vrs {
            let var = find(&self.table, &self.by_vr, vr, STRING, "String")?;
            for (&e, &value) in var.elements.iter().zip(&values[at..]) {
                self.model.set_string(e, value, mode.phase())?;
            }
            at += var.value_count();
        }
        Ok(())
    }

    /// `fmi3GetClock`: whether `sample` ticked in this event.
    pub fn get_clock(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<(), ModelError> {
        let active = self.clock.active();
        for_each_array!(self, vrs, values, CLOCK, "Clock", |var, out| {
            debug_assert_eq!(var.value_reference, SAMPLE_VR);
            out[0] = active;
        })
    }

    /// `fmi3SetClock`: `true` ticks `sample` in event mode; its outputs then follow the inputs.
    pub fn set_clock(
        &mut self,
        vrs: &[u32],
        values: &[bool],
        mode: Mode,
    ) -> Result<(), ModelError> {
        self.check_count(vrs, values.len(), CLOCK, "Clock")?;
        if mode != Mode::Event {
            return Err(refused("sample", "an input clock ticks in event mode only"));
        }
        if values.iter().any(|&tick| tick) {
            let interval = self.clock.interval(self.model.as_mut())?;
            self.clock.tick(interval);
        }
        Ok(())
    }

    /// `fmi3GetIntervalDecimal` of `sample`: its interval `dt` (s), and whether it is new
    /// (`2` changed the first time after initialization, `1` unchanged, `0` not yet known).
    pub fn get_interval_decimal(
        &mut self,
        vrs: &[u32],
        intervals: &mut [f64],
        qualifiers: &mut [i32],
    ) -> Result<(), ModelError> {
        if intervals.len() != vrs.len() || qualifiers.len() != vrs.len() {
            return Err(ModelError::InvalidValue {
                name: "intervals".into(),
                value: format!(
                    "{} intervals, {} qualifiers",
                    intervals.len(),
                    qualifiers.len()
                ),
                why: format!("one of each per clock, {}", vrs.len()),
            });
        }
        for (i, &vr) in vrs.iter().enumerate() {
            find(&self.table, &self.by_vr, vr, CLOCK, "Clock")?;
            let interval = self.clock.interval(self.model.as_mut())?;
            (intervals[i], qualifiers[i]) = (interval, self.clock.report_interval());
        }
        Ok(())
    }
}
