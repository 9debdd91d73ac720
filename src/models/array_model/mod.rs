//! A model as an FMI 3.0 co-simulation FMU sees it: arrays over the model's scalars
//! ([`super::array_table`]), the structural parameter `humans` that sizes the safety
//! controller's capsule arrays, and its input clock `sample`.
//!
//! The FMI 3.0 layer ([`crate::fmi3`]) drives this type; it knows nothing of the C ABI. An
//! importer that does not use event mode sees exactly the FMI 2.0 model stepped at its
//! communication steps. One that does ticks `sample` in event mode: the outputs are then
//! computed for the inputs of that tick and held until the next, and the sample is committed
//! (the predictor fed) once per tick, with the clock's interval as the step.

use super::array_table::{ArrayTable, ArrayType, ArrayVariable, HumanSplit};
use super::{FmuConfig, FmuModel, LogCategory, ModelError, ModelKind, Phase};
use crate::human::HumanDescription;

mod access;
mod clock;
mod values;

use clock::{Commit, SampleClock};

/// Where the FMI 3.0 call sequence is, as far as setting variables is concerned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// After instantiation or reset.
    Instantiated,
    /// Configuration mode: structural parameters may change.
    Configuration,
    /// Initialization mode.
    Initialization,
    /// Event mode (clocks tick here).
    Event,
    /// Step mode.
    Step,
}

impl Mode {
    /// The FMI 2.0 phase whose setting rules apply.
    fn phase(self) -> Phase {
        match self {
            Mode::Instantiated | Mode::Configuration => Phase::Instantiated,
            Mode::Initialization => Phase::Initialization,
            Mode::Event | Mode::Step => Phase::Running,
        }
    }
}

/// What `fmi3UpdateDiscreteStates` reports.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DiscreteStates {
    /// Another update is needed before leaving event mode (never here).
    pub discrete_states_need_update: bool,
    /// The model asks to stop (never here).
    pub terminate_simulation: bool,
    /// Nominal values changed (never: no continuous states).
    pub nominals_changed: bool,
    /// Continuous-state values changed (never: no continuous states).
    pub values_changed: bool,
    /// The next time event, if known (time-based clocks are the importer's to schedule).
    pub next_event_time: Option<f64>,
}

/// An FMU model behind the FMI 3.0 interface.
pub struct ArrayModel {
    /// The configuration with one human: `humans` copies of its human make the model.
    config: FmuConfig,
    /// Capsules per human and humans, for the safety controller.
    split: Option<HumanSplit>,
    model: Box<dyn FmuModel>,
    table: ArrayTable,
    /// Index into the table of each value reference.
    by_vr: Vec<Option<usize>>,
    clock: SampleClock,
    /// Per [`LogCategory`], whether the importer wants its lines (kept across rebuilds).
    log_wanted: [bool; LogCategory::COUNT],
}

impl ArrayModel {
    /// The model of `config` with one human.
    pub fn new(config: FmuConfig) -> Result<ArrayModel, ModelError> {
        let split = (config.kind == ModelKind::SafetyController)
            .then(|| config.human.as_ref().map(|h| h.capsules.len()))
            .flatten()
            .map(|capsules_per_human| HumanSplit {
                capsules_per_human,
                humans: 1,
            });
        let model = config.build()?;
        let table = ArrayTable::from_scalars(model.variables(), split)?;
        let by_vr = index_by_vr(&table);
        let clock = SampleClock::new(model.as_ref());
        Ok(ArrayModel {
            config,
            split,
            model,
            table,
            by_vr,
            clock,
            log_wanted: [true; LogCategory::COUNT],
        })
    }

    /// The FMI 3.0 variables, in value-reference order.
    pub fn variables(&self) -> &[ArrayVariable] {
        self.table.variables()
    }

    /// The FMI 3.0 variable table.
    pub fn table(&self) -> &ArrayTable {
        &self.table
    }

    /// How many humans the model is sized for (1 for models without `humans`).
    pub fn humans(&self) -> usize {
        self.split.map_or(1, |s| s.humans)
    }

    /// Check that `values` has as many elements as the variables of `vrs` together.
    fn check_count(
        &self,
        vrs: &[u32],
        values: usize,
        accepted: &[ArrayType],
        what: &str,
    ) -> Result<(), ModelError> {
        let mut expected = 0;
        for &vr in vrs {
            expected += access::find(&self.table, &self.by_vr, vr, accepted, what)?.value_count();
        }
        if expected == values {
            Ok(())
        } else {
            Err(ModelError::InvalidValue {
                name: format!("{} {what} value references", vrs.len()),
                value: format!("nValues = {values}"),
                why: format!("their elements are {expected} values"),
            })
        }
    }

    /// Whether `humans = n` may be set in `mode`: the split it changes, or why not.
    fn check_humans(&self, humans: u64, mode: Mode) -> Result<HumanSplit, ModelError> {
        let Some(split) = self.split else {
            return Err(refused("humans", "this model has no humans parameter"));
        };
        if !matches!(mode, Mode::Instantiated | Mode::Configuration) {
            return Err(refused(
                "humans",
                "a structural parameter is set before initialization (configuration mode)",
            ));
        }
        if humans == 0 || humans > super::MAX_HUMANS as u64 {
            return Err(ModelError::InvalidValue {
                name: "humans".into(),
                value: humans.to_string(),
                why: format!("must be 1 to {}", super::MAX_HUMANS),
            });
        }
        Ok(split)
    }

    /// `humans = n`: the model rebuilt for `n` copies of its human, the values set so far kept.
    fn resize(&mut self, humans: u64, mode: Mode) -> Result<(), ModelError> {
        let split = self.check_humans(humans, mode)?;
        if humans as usize == split.humans {
            return Ok(());
        }
        let mut config = self.config.clone();
        let one = self.config.human.as_ref().expect("a split has a human");
        if humans > 1 {
            config.human = Some(HumanDescription::repeated(one, humans as usize));
        }
        let split = HumanSplit {
            humans: humans as usize,
            ..split
        };
        let mut model = config.build()?;
        values::carry_over(self.model.as_mut(), model.as_mut())?;
        let table = ArrayTable::from_scalars(model.variables(), Some(split))?;
        self.by_vr = index_by_vr(&table);
        self.clock = SampleClock::new(model.as_ref());
        (self.model, self.table, self.split) = (model, table, Some(split));
        self.tell_model_the_log_categories();
        Ok(())
    }

    /// `fmi3ExitInitializationMode`: the model validates its parameters and starts.
    pub fn exit_initialization(
        &mut self,
        start_time: f64,
        event_mode_used: bool,
    ) -> Result<(), ModelError> {
        self.model.exit_initialization(start_time)?;
        self.clock
            .start(start_time, event_mode_used && self.split.is_some());
        if self.clock.holds() {
            self.clock.hold(self.model.as_mut(), &self.table)?;
        }
        Ok(())
    }

    /// `fmi3UpdateDiscreteStates`: nothing to iterate; the outputs of a tick are computed when read.
    pub fn update_discrete_states(&mut self) -> Result<DiscreteStates, ModelError> {
        Ok(DiscreteStates::default())
    }

    /// `fmi3EnterStepMode`: the outputs of this event's tick are held until the next one.
    pub fn enter_step_mode(&mut self) {
        self.clock.leave_event_mode();
        if self.clock.holds() {
            // Reading outputs only fails for bad inputs, which give a safe stop, not an error.
            let _ = self.clock.hold(self.model.as_mut(), &self.table);
        }
    }

    /// `fmi3EnterEventMode`.
    pub fn enter_event_mode(&mut self) {
        self.clock.enter_event_mode();
    }

    /// `fmi3DoStep` from `time` by `step` (s): the sample committed, unless the clock decides it.
    pub fn do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError> {
        super::check_step(step)?;
        match self.clock.commit_due() {
            Commit::Step => self.model.do_step(time, step)?,
            Commit::Tick { time, interval } => self.model.do_step(time, interval)?,
            // A clocked model between ticks: only time passes.
            Commit::None => {}
        }
        self.clock.advance(time + step);
        Ok(())
    }

    /// Back to the state after instantiation, with one human.
    pub fn reset(&mut self) {
        if self.humans() != 1 {
            // The one-human model built at instantiation builds again.
            let _ = self.resize(1, Mode::Instantiated);
        }
        self.model.reset();
        self.clock = SampleClock::new(self.model.as_ref());
    }

    /// The complete state: humans, the clock and the model's own bytes.
    pub fn save_state(&self) -> Vec<u8> {
        let mut bytes = (self.humans() as u64).to_le_bytes().to_vec();
        bytes.extend(self.clock.save());
        bytes.extend(self.model.save_state());
        bytes
    }

    /// Restore what [`ArrayModel::save_state`] wrote; on error nothing changes.
    pub fn load_state(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let (humans, rest) = bytes
            .split_first_chunk::<8>()
            .ok_or_else(|| ModelError::State("truncated: no human count".into()))?;
        let humans = u64::from_le_bytes(*humans);
        let (clock, rest) = SampleClock::load(rest)?;
        if humans as usize != self.humans() {
            let mut other = ArrayModel::new(self.config.clone())?;
            other.resize(humans, Mode::Configuration)?;
            other.clock = clock.rebuilt_for(other.model.as_ref())?;
            other.model.load_state(rest)?;
            other.log_wanted = self.log_wanted;
            other.tell_model_the_log_categories();
            *self = other;
            return Ok(());
        }
        let clock = clock.rebuilt_for(self.model.as_ref())?;
        self.model.load_state(rest)?;
        self.clock = clock;
        Ok(())
    }

    /// Which log categories are wanted.
    pub fn set_log_categories(&mut self, wanted: &dyn Fn(LogCategory) -> bool) {
        for category in LogCategory::ALL {
            self.log_wanted[category as usize] = wanted(category);
        }
        self.tell_model_the_log_categories();
    }

    fn tell_model_the_log_categories(&mut self) {
        let wanted = self.log_wanted;
        self.model.set_log_categories(&|c| wanted[c as usize]);
    }

    /// Hand over the log lines produced since the last call.
    pub fn drain_log(&mut self, sink: &mut dyn FnMut(LogCategory, &str)) {
        self.model.drain_log(sink);
    }
}

fn refused(name: &str, why: &'static str) -> ModelError {
    ModelError::NotSettable {
        name: name.into(),
        why,
    }
}

fn index_by_vr(table: &ArrayTable) -> Vec<Option<usize>> {
    let end = table
        .variables()
        .iter()
        .map(|v| v.value_reference as usize + 1)
        .max()
        .unwrap_or(0);
    let mut by_vr = vec![None; end];
    for (index, variable) in table.variables().iter().enumerate() {
        by_vr[variable.value_reference as usize] = Some(index);
    }
    by_vr
}
