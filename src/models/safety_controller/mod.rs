//! SafetyController: the safe set algorithm as an FMU model (`SafetyController_<robot>`).
//!
//! Outputs are direct feedthrough: they are recomputed from the inputs on the first get after
//! a set. `do_step` commits the sample (the predictor learns the human motion) and advances
//! time. An input that is not a finite, physical value is stored as it is, so the next
//! evaluation answers the safe stop of status 4 and says why through the log.

use std::fmt::Write as _;
use std::ops::Range;

use serde::{Deserialize, Serialize};

use super::enumerations::Coded;
use super::model_core::{core_and_state_values, Model, ModelCore};
use super::state::{self, f64_bits, Values};
use super::variables::ScalarType;
use super::{FmuConfig, FmuModel, LogCategory, ModelError, Phase};
use crate::geometry::Vec3;
use crate::human::HumanDescription;
use crate::robot::{Robot, RobotDescription};
use crate::safety::{
    Controller, ControllerInputs, ControllerModel, ControllerOutputs, InvalidInput, Status,
};
use settings::settings_from;
use table::{controller_table, ControllerVrs, HUMAN_INPUTS};

mod method_table;
mod settings;
mod table;

/// Everything that changes while the controller runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct ControllerState {
    values: Values,
    #[serde(with = "f64_bits")]
    time: f64,
    /// Saved predictor state of the controller.
    predictor: Vec<u8>,
    /// Status of the last evaluation (for logging changes).
    last_status: i32,
    /// The communication step (s, as bits) the last `fmi2DoStep` predicted over, which the
    /// next outputs are made for; `None` before the first step (then `communication_step`
    /// or `dt` decides). Part of the state: a restore must predict over the same step.
    #[serde(default)]
    sample_time: Option<u64>,
}

/// The safety controller FMU model.
pub struct SafetyControllerModel {
    description: RobotDescription,
    core: ModelCore,
    vr: ControllerVrs,
    controller: Controller,
    inputs: ControllerInputs,
    state: ControllerState,
    initial: ControllerState,
    /// The rejected input logged last, so a bad input is reported once, not every step.
    last_invalid: Option<InvalidInput>,
    /// Per Real value reference, whether it is an input: built once, so `fmi2SetReal` asks a
    /// slot instead of searching every human's ranges for every value.
    is_input_real: Vec<bool>,
    /// The Real inputs' value references when they are one consecutive block (as the table
    /// declares them): a batch of them in order is stored with one copy.
    input_block: Option<Range<usize>>,
    /// The references of `input_block` in order, for a batch to be compared with at once.
    block_references: Vec<u32>,
    /// Whether a communication step other than `dt` has been reported.
    step_warned: bool,
    /// Parameters were set before initialization ended and the controller is not yet built
    /// from them: the next outputs build it first, so what initialization mode reads (and
    /// what a state saved there restores) is made with the parameters set.
    parameters_pending: bool,
}

impl SafetyControllerModel {
    /// Controller of `robot` protecting the capsules of `human`, parameters at their defaults.
    pub fn new(robot: Robot, human: &HumanDescription) -> Result<Self, ModelError> {
        let (table, vr) = controller_table(&robot, human);
        let values = Values::from_starts(&table);
        let settings = settings_from(&values, &vr, human.capsules.len())?;
        let controller = Controller::new(robot.clone(), settings).map_err(config_error)?;
        let initial = ControllerState {
            values,
            time: 0.0,
            predictor: controller.save_state(),
            last_status: Status::PassThrough.code(),
            sample_time: None,
        };
        Ok(Self {
            description: robot.description().clone(),
            core: ModelCore::new(table),
            inputs: ControllerInputs::new(human.capsules.len()),
            controller,
            state: initial.clone(),
            initial,
            is_input_real: input_mask(&vr, values_len(&vr)),
            input_block: consecutive_block(&input_mask(&vr, values_len(&vr))),
            block_references: Vec::new(),
            vr,
            last_invalid: None,
            step_warned: false,
            parameters_pending: false,
        }
        .with_block_references())
    }

    /// `block_references` of `input_block`.
    fn with_block_references(mut self) -> Self {
        let block = self.input_block.clone().unwrap_or_default();
        self.block_references = (block.start..block.end).map(|vr| vr as u32).collect();
        self
    }

    fn read_inputs(&mut self) {
        let values = &self.state.values;
        let [q, dq, u_ref] = &self.vr.joint_inputs;
        values.read_reals(q, self.inputs.q.as_mut_slice());
        values.read_reals(dq, self.inputs.dq.as_mut_slice());
        values.read_reals(u_ref, self.inputs.u_ref.as_mut_slice());
        // One block of a, b, va, vb per capsule, capsule after capsule (the table's layout).
        let start = self.vr.human.first().map_or(0, |h| h.motion.start as usize);
        let block = &values.reals[start..start + HUMAN_INPUTS * self.inputs.human.len()];
        for (h, c) in self
            .inputs
            .human
            .iter_mut()
            .zip(block.chunks_exact(HUMAN_INPUTS))
        {
            let vec3 = |k: usize| Vec3::new(c[k], c[k + 1], c[k + 2]);
            (h.a, h.b, h.va, h.vb) = (vec3(0), vec3(3), vec3(6), vec3(9));
        }
    }

    fn write_outputs(&mut self, out: &ControllerOutputs) {
        let vr = &self.vr.outputs;
        let n = vr.u.len();
        let values = &mut self.state.values;
        values.write_reals(&vr.u, &out.u.as_slice()[..n]);
        values.reals[vr.phi as usize] = out.phi;
        values.reals[vr.d as usize] = out.d;
        values.reals[vr.d_dot as usize] = out.d_dot;
        values.booleans[vr.active as usize] = out.active;
        values.integers[vr.critical_robot as usize] = out.critical_robot as i32;
        values.integers[vr.critical_human as usize] = out.critical_human as i32;
        values.integers[vr.status as usize] = out.status.code();
    }

    /// One log line when the status changes or an input is rejected.
    fn log_status(&mut self, out: &ControllerOutputs) {
        let status = out.status.code();
        let t = self.state.time;
        let invalid = self.controller.last_invalid_input();
        // Same input, same reason: already reported. Not `==` on the value: NaN != NaN.
        let reported = |bad: &InvalidInput| {
            self.last_invalid.is_some_and(|last| {
                (last.signal, last.index, last.why) == (bad.signal, bad.index, bad.why)
            })
        };
        if let Some(bad) = invalid.filter(|bad| !reported(bad)) {
            let stop = Status::InvalidInput;
            self.core.log(
                LogCategory::Error,
                format!(
                    "t = {t} s: {bad}; safe stop (status {} {})",
                    stop.code(),
                    stop.item_name()
                ),
            );
        } else if invalid.is_none()
            && status != self.state.last_status
            && self.core.logs(LogCategory::SafetyIntervention)
        {
            let mut text = format!(
                "t = {t} s: status {} -> {status} ({}), critical pair robot capsule {} / human capsule {}, d = {:.4} m, phi = {:.4}",
                self.state.last_status,
                out.status.item_name(),
                out.critical_robot,
                out.critical_human,
                out.d,
                out.phi
            );
            if out.status == Status::NoFeasible {
                let _ = write!(text, "; {}", out.status.item_description());
            }
            self.core.log(LogCategory::SafetyIntervention, text);
        }
        self.state.last_status = status;
        self.last_invalid = invalid;
    }

    /// Apply the tunable parameters to the running controller; unchanged on error.
    fn apply_settings(&mut self) -> Result<(), ModelError> {
        let settings = settings_from(&self.state.values, &self.vr, self.inputs.human.len())?;
        self.controller.set_settings(settings).map_err(config_error)
    }

    /// Rebuild the controller from the fixed parameters (limits) and the tunable ones.
    fn rebuild(&mut self) -> Result<(), ModelError> {
        let values = &self.state.values;
        let mut description = self.description.clone();
        for (j, joint) in description.joints.iter_mut().enumerate() {
            let at = |r: &Range<u32>| values.reals[r.start as usize + j];
            let [u_max, q_min, q_max, dq_max] = &self.vr.limits;
            joint.u_max = at(u_max);
            joint.q_min = at(q_min);
            joint.q_max = at(q_max);
            joint.dq_max = at(dq_max);
        }
        // The braking characterisation over sampled postures is done once per robot: a
        // rebuild with the same limits keeps it.
        let same_robot = &description == self.controller.robot().description();
        let robot = if same_robot {
            None
        } else {
            Some(Robot::new(description).map_err(config_error)?)
        };
        let settings = settings_from(values, &self.vr, self.inputs.human.len())?;
        settings.validate().map_err(config_error)?;
        let model = match robot {
            None => self.controller.model().clone(),
            Some(robot) => ControllerModel::new(robot).map_err(config_error)?,
        };
        self.controller = Controller::rebuilt(model, settings).map_err(config_error)?;
        let last_step = self.state.sample_time.map(f64::from_bits);
        if let Some(step) = last_step.or(self.announced_step()?) {
            self.controller
                .set_sample_time(step)
                .map_err(config_error)?;
        }
        Ok(())
    }

    /// The `communication_step` parameter: `None` when 0 (not known), an error when it is not
    /// a finite step >= 0.
    fn announced_step(&self) -> Result<Option<f64>, ModelError> {
        let step = self.state.values.reals[self.vr.communication_step as usize];
        if !(step.is_finite() && step >= 0.0) {
            return Err(ModelError::InvalidValue {
                name: "communication_step".into(),
                value: step.to_string(),
                why: "must be a finite step >= 0 s (0: not known)".into(),
            });
        }
        Ok((step > 0.0).then_some(step))
    }

    /// The communication step is the actual sample of the prediction; one warning when it
    /// differs from the step the outputs so far were computed for (`communication_step`, or
    /// `dt` when that is 0): those outputs were held longer than they were made for.
    fn use_sample(&mut self, step: f64) -> Result<(), ModelError> {
        let (dt, announced) = (self.controller.settings().dt, self.announced_step()?);
        let expected = announced.unwrap_or(dt);
        if (step - expected).abs() > 1e-9 * expected && !self.step_warned {
            self.step_warned = true;
            let t = self.state.time;
            let (name, advice) = match announced {
                Some(_) => ("communication_step", ""),
                None => ("dt", "; set communication_step to it before initialization, so the first output is made for it too"),
            };
            self.core.log(
                LogCategory::Warning,
                format!(
                    "t = {t} s: communication step {step} s differs from {name} = {expected} s; the controller predicts over the actual step{advice}"
                ),
            );
        }
        self.controller
            .set_sample_time(step)
            .map_err(config_error)?;
        self.state.sample_time = Some(step.to_bits());
        Ok(())
    }

    fn is_input(&self, vr: u32) -> bool {
        self.is_input_real
            .get(vr as usize)
            .copied()
            .unwrap_or(false)
    }
}

/// One past the largest Real input value reference.
fn values_len(vr: &ControllerVrs) -> usize {
    let human_end = vr.human.iter().map(|h| h.motion.end);
    (vr.joint_inputs.iter().map(|r| r.end))
        .chain(human_end)
        .max()
        .unwrap_or(0) as usize
}

/// The references whose `mask` entry is set, when they are one consecutive block.
fn consecutive_block(mask: &[bool]) -> Option<Range<usize>> {
    let start = mask.iter().position(|&m| m)?;
    let end = mask.iter().rposition(|&m| m)? + 1;
    mask[start..end].iter().all(|&m| m).then_some(start..end)
}

/// Per Real value reference below `len`, whether it is an input (joint state, baseline control,
/// human capsules).
fn input_mask(vr: &ControllerVrs, len: usize) -> Vec<bool> {
    let mut mask = vec![false; len];
    let human = vr.human.iter().map(|h| h.motion.clone());
    for range in (vr.joint_inputs.iter().cloned()).chain(human) {
        for v in range {
            mask[v as usize] = true;
        }
    }
    mask
}

fn config_error(e: impl std::fmt::Display) -> ModelError {
    ModelError::Config(e.to_string())
}

impl Model for SafetyControllerModel {
    core_and_state_values!();

    /// The safe control for the current inputs.
    fn calculate(&mut self) -> Result<(), ModelError> {
        // Parameters that do not build a controller yet (a user midway through setting
        // them) keep the previous one; initialization reports them.
        if self.parameters_pending && self.rebuild().is_ok() {
            self.parameters_pending = false;
        }
        self.read_inputs();
        let out = self.controller.step(&self.inputs);
        self.write_outputs(&out);
        self.log_status(&out);
        Ok(())
    }

    /// A parameter changed while running reconfigures the controller.
    fn after_set(&mut self, ty: ScalarType, vr: u32, phase: Phase) -> Result<(), ModelError> {
        // The input mask is of Real references: an Integer or Boolean one is a parameter.
        let input = ty == ScalarType::Real && self.is_input(vr);
        match phase {
            _ if input => {}
            Phase::Running => self.apply_settings()?,
            Phase::Instantiated | Phase::Initialization => self.parameters_pending = true,
        }
        Ok(())
    }

    /// Inputs are stored even when not finite: the controller answers them with a safe stop.
    fn stores_any_real(&self, vr: u32) -> bool {
        self.is_input(vr)
    }

    /// A batch of consecutive inputs in order is one copy; else the input mask and the stored
    /// Reals are borrowed once for the whole batch.
    fn store_leading_inputs(&mut self, vrs: &[u32], values: &[f64]) -> usize {
        let n = vrs.len().min(values.len());
        if let (Some(block), Some(&first)) = (&self.input_block, vrs.first()) {
            let start = first as usize;
            // One comparison of the batch with the block's references from `first` on.
            let in_order = || vrs[..n] == self.block_references[start - block.start..][..n];
            if start >= block.start && start + n <= block.end && in_order() {
                self.state.values.reals[start..start + n].copy_from_slice(&values[..n]);
                return n;
            }
        }
        let (mask, reals) = (&self.is_input_real, &mut self.state.values.reals);
        let mut stored = 0;
        for (&vr, &value) in vrs.iter().zip(values) {
            // Every masked reference is a stored Real (the mask is no longer than the Reals).
            match reals.get_mut(vr as usize) {
                Some(slot) if mask.get(vr as usize) == Some(&true) => *slot = value,
                _ => break,
            }
            stored += 1;
        }
        stored
    }

    fn initialize(&mut self, start_time: f64) -> Result<(), ModelError> {
        self.rebuild()?;
        self.parameters_pending = false;
        self.state.time = start_time;
        Ok(())
    }

    fn step(&mut self, time: f64, step: f64) -> Result<(), ModelError> {
        self.refresh()?;
        self.use_sample(step)?;
        self.controller.commit(&self.inputs);
        self.state.time = time + step;
        Ok(())
    }

    fn reset_state(&mut self) {
        self.state = self.initial.clone();
        // The initial parameters always build (they did at construction).
        let _ = self.rebuild();
        self.parameters_pending = false;
        self.controller.reset();
        self.last_invalid = None;
    }

    fn save(&self) -> Vec<u8> {
        let mut saved = self.state.clone();
        saved.predictor = self.controller.save_state();
        state::to_bytes(&saved)
    }

    fn load(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let restored = state::restore(bytes, &self.core.table, |s: &ControllerState| &s.values)?;
        let previous = std::mem::replace(&mut self.state, restored);
        let rebuilt = self.rebuild().and_then(|()| {
            self.controller
                .load_state(&self.state.predictor)
                .map_err(|e| ModelError::State(e.to_string()))
        });
        if let Err(e) = rebuilt {
            self.state = previous;
            let _ = self.rebuild();
            return Err(e);
        }
        self.parameters_pending = false;
        Ok(())
    }
}

/// Build the safety controller of a configuration (robot and human required).
pub(super) fn build(config: &FmuConfig) -> Result<Box<dyn FmuModel>, ModelError> {
    let description = config
        .robot
        .clone()
        .ok_or_else(|| ModelError::Config("SafetyController needs a robot description".into()))?;
    let human = config
        .human
        .as_ref()
        .ok_or_else(|| ModelError::Config("SafetyController needs a human description".into()))?;
    let robot = Robot::new(description).map_err(config_error)?;
    Ok(Box::new(SafetyControllerModel::new(robot, human)?))
}
