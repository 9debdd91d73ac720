//! The part of the FMI model interface every model shares (as in modelica/Reference-FMUs):
//! value access by reference, the "inputs changed, recompute" flag and the log. A model
//! implements [`Model`]: it declares its variables, computes its outputs in
//! [`Model::calculate`] and steps; [`FmuModel`] comes with it.

use super::state::{Slot, Values};
use super::variables::{Causality, ScalarType, Variable, VariableTable};
use super::{FmuModel, LogCategory, ModelError, Phase};

/// What every model has besides its own state: the variable table, the recompute flag and the
/// log lines not yet handed to the FMI layer.
#[derive(Debug)]
pub(crate) struct ModelCore {
    /// The variables.
    pub table: VariableTable,
    /// Outputs are stale: an input, a parameter or the time changed since the last calculation.
    pub dirty: bool,
    /// Log lines produced since the last drain.
    pub log: Vec<(LogCategory, String)>,
    /// Per [`LogCategory`] (in declaration order), whether its lines are wanted: the FMI layer
    /// switches off what its logger would drop, so nothing is formatted for it.
    enabled: [bool; LogCategory::COUNT],
}

impl ModelCore {
    /// Core of a model with this variable table; its outputs are still to be calculated.
    pub fn new(table: VariableTable) -> Self {
        Self {
            table,
            dirty: true,
            log: Vec::new(),
            enabled: [true; LogCategory::COUNT],
        }
    }

    /// Whether lines of `category` are wanted (all are, until the FMI layer says otherwise).
    /// Warnings and errors always are: the FMI layer answers fmi2Warning for them whether or
    /// not it passes them on, so a call's status never depends on the logging settings.
    pub fn logs(&self, category: LogCategory) -> bool {
        matches!(category, LogCategory::Warning | LogCategory::Error)
            || self.enabled[category as usize]
    }

    /// Queue a log line, if its category is wanted.
    pub fn log(&mut self, category: LogCategory, text: String) {
        if self.logs(category) {
            self.log.push((category, text));
        }
    }
}

/// [`Model::parts`] and [`Model::parts_mut`] of a model that keeps its core in `self.core` and
/// its values in `self.state.values` (every model here); `ModelCore` and `Values` in scope.
macro_rules! core_and_state_values {
    () => {
        fn parts(&self) -> (&ModelCore, &Values) {
            (&self.core, &self.state.values)
        }

        fn parts_mut(&mut self) -> (&mut ModelCore, &mut Values) {
            (&mut self.core, &mut self.state.values)
        }
    };
}
pub(crate) use core_and_state_values;

/// A plain-Rust FMU model: its variables, how it calculates and how it steps.
pub(crate) trait Model: Send {
    /// The core and the current variable values.
    fn parts(&self) -> (&ModelCore, &Values);
    /// The core and the current variable values, mutably.
    fn parts_mut(&mut self) -> (&mut ModelCore, &mut Values);

    /// Recompute the outputs from the current inputs, parameters and time.
    fn calculate(&mut self) -> Result<(), ModelError> {
        Ok(())
    }

    /// React to a value just written (e.g. apply a tunable parameter); on error the core puts
    /// the old value back.
    fn after_set(&mut self, _ty: ScalarType, _vr: u32, _phase: Phase) -> Result<(), ModelError> {
        Ok(())
    }

    /// Whether the Real `vr` is stored as given, even when not finite, because the model
    /// answers bad values itself (the safety controller's inputs). Such a variable must be an
    /// input (settable in every phase) that [`Model::after_set`] ignores: a batch write
    /// stores it without either.
    fn stores_any_real(&self, _vr: u32) -> bool {
        false
    }

    /// Store the leading values of a batch whose Reals [`Model::stores_any_real`] accepts,
    /// in order, up to the first it does not; how many were stored. The recompute flag is the
    /// caller's. A model with a faster way to tell its inputs overrides this.
    fn store_leading_inputs(&mut self, vrs: &[u32], values: &[f64]) -> usize {
        let mut stored = 0;
        for (&vr, &value) in vrs.iter().zip(values) {
            if !self.stores_any_real(vr) {
                break;
            }
            self.parts_mut().1.reals[vr as usize] = value;
            stored += 1;
        }
        stored
    }

    /// `fmi2ExitInitializationMode`: validate parameters, set the initial state.
    fn initialize(&mut self, start_time: f64) -> Result<(), ModelError>;
    /// Commit the current sample and advance from `time` by `step` (s), `step > 0`.
    fn step(&mut self, time: f64, step: f64) -> Result<(), ModelError>;
    /// Back to the state right after construction.
    fn reset_state(&mut self);
    /// The complete mutable state as bytes.
    fn save(&self) -> Vec<u8>;
    /// Restore what `save` wrote; on error the model is unchanged.
    fn load(&mut self, bytes: &[u8]) -> Result<(), ModelError>;

    /// Calculate if anything changed since the last time.
    fn refresh(&mut self) -> Result<(), ModelError> {
        if self.parts().0.dirty {
            self.calculate()?;
            self.parts_mut().0.dirty = false;
        }
        Ok(())
    }
}

/// Refresh before reading a calculated variable (output or local) of any type.
fn refresh_for<M: Model>(model: &mut M, ty: ScalarType, vr: u32) -> Result<(), ModelError> {
    let var = model.parts().0.table.lookup(ty, vr)?;
    if matches!(var.causality, Causality::Output | Causality::Local) {
        model.refresh()?;
    }
    Ok(())
}

/// Write with `write`, then run the model's hook; if it refuses, `restore` puts the old value
/// back and the outputs stay as they were.
fn set_with<M: Model>(
    model: &mut M,
    (ty, vr, phase): (ScalarType, u32, Phase),
    write: impl FnOnce(&VariableTable, &mut Values) -> Result<(), ModelError>,
    restore: impl FnOnce(&mut Values),
) -> Result<(), ModelError> {
    let (core, values) = model.parts_mut();
    write(&core.table, values)?;
    if let Err(e) = model.after_set(ty, vr, phase) {
        restore(model.parts_mut().1);
        return Err(e);
    }
    model.parts_mut().0.dirty = true;
    Ok(())
}

/// An Integer or Boolean value, refreshed first when it is an output.
fn get_slot<M: Model, T: Slot>(model: &mut M, vr: u32) -> Result<T, ModelError> {
    refresh_for(model, T::TYPE, vr)?;
    let (core, values) = model.parts();
    values.get(&core.table, vr)
}

/// Set an Integer or Boolean through [`set_with`], the old value restored on refusal.
fn set_slot<M: Model, T: Slot>(
    model: &mut M,
    vr: u32,
    value: T,
    phase: Phase,
) -> Result<(), ModelError> {
    let (core, values) = model.parts();
    let old: T = values.get(&core.table, vr)?;
    let write = |table: &VariableTable, values: &mut Values| values.set(table, vr, value, phase);
    set_with(model, (T::TYPE, vr, phase), write, |values| {
        T::slots_mut(values)[vr as usize] = old;
    })
}

impl<M: Model> FmuModel for M {
    fn variables(&self) -> &[Variable] {
        self.parts().0.table.variables()
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, ModelError> {
        // The lookup in refresh_for checked the reference: read the value directly.
        refresh_for(self, ScalarType::Real, vr)?;
        Ok(self.parts().1.reals[vr as usize])
    }

    fn set_real(&mut self, vr: u32, value: f64, phase: Phase) -> Result<(), ModelError> {
        let any = self.stores_any_real(vr);
        let (core, values) = self.parts();
        let old = values.get_real(&core.table, vr)?;
        let write = |table: &VariableTable, values: &mut Values| {
            if any {
                table.check_set(ScalarType::Real, vr, phase, None)?;
                values.reals[vr as usize] = value;
                Ok(())
            } else {
                values.set_real(table, vr, value, phase)
            }
        };
        set_with(self, (ScalarType::Real, vr, phase), write, |values| {
            values.reals[vr as usize] = old;
        })
    }

    /// Inputs the model stores as given (settable in every phase, no hook) are written
    /// directly: a mask lookup and a store per value and the recompute flag set once, up to
    /// the first value that is not one (an importer setting its inputs writes only those); from
    /// there value by value, in order, as `set_real` would.
    fn set_reals(&mut self, vrs: &[u32], values: &[f64], phase: Phase) -> Result<(), ModelError> {
        let n = vrs.len().min(values.len());
        let (vrs, values) = (&vrs[..n], &values[..n]);
        let stored_directly = self.store_leading_inputs(vrs, values);
        self.parts_mut().0.dirty |= stored_directly > 0;
        let rest = stored_directly..n;
        for (&vr, &value) in vrs[rest.clone()].iter().zip(&values[rest]) {
            self.set_real(vr, value, phase)?;
        }
        Ok(())
    }

    fn get_integer(&mut self, vr: u32) -> Result<i32, ModelError> {
        get_slot(self, vr)
    }

    fn set_integer(&mut self, vr: u32, value: i32, phase: Phase) -> Result<(), ModelError> {
        set_slot(self, vr, value, phase)
    }

    fn get_boolean(&mut self, vr: u32) -> Result<bool, ModelError> {
        get_slot(self, vr)
    }

    fn set_boolean(&mut self, vr: u32, value: bool, phase: Phase) -> Result<(), ModelError> {
        set_slot(self, vr, value, phase)
    }

    fn get_string(&mut self, vr: u32) -> Result<&str, ModelError> {
        refresh_for(self, ScalarType::String, vr)?;
        let (core, values) = self.parts();
        values.get_string(&core.table, vr)
    }

    fn set_string(&mut self, vr: u32, value: &str, phase: Phase) -> Result<(), ModelError> {
        let (core, values) = self.parts();
        let old = values.get_string(&core.table, vr)?.to_owned();
        let write =
            |table: &VariableTable, values: &mut Values| values.set_string(table, vr, value, phase);
        set_with(self, (ScalarType::String, vr, phase), write, |values| {
            values.strings[vr as usize] = old;
        })
    }

    fn exit_initialization(&mut self, start_time: f64) -> Result<(), ModelError> {
        self.initialize(start_time)?;
        self.parts_mut().0.dirty = true;
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError> {
        super::check_step(step)?;
        self.step(time, step)?;
        self.parts_mut().0.dirty = true;
        Ok(())
    }

    fn reset(&mut self) {
        self.reset_state();
        let core = self.parts_mut().0;
        core.dirty = true;
        core.log.clear();
    }

    fn save_state(&self) -> Vec<u8> {
        self.save()
    }

    fn load_state(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        self.load(bytes)?;
        self.parts_mut().0.dirty = true;
        Ok(())
    }

    fn set_log_categories(&mut self, wanted: &dyn Fn(LogCategory) -> bool) {
        let core = self.parts_mut().0;
        for category in LogCategory::ALL {
            core.enabled[category as usize] = wanted(category);
        }
    }

    fn drain_log(&mut self, sink: &mut dyn FnMut(LogCategory, &str)) {
        let log = &mut self.parts_mut().0.log;
        // Every FMI call drains; nearly always there is nothing (no drain to set up and drop).
        if log.is_empty() {
            return;
        }
        for (category, text) in log.drain(..) {
            sink(category, &text);
        }
    }
}
