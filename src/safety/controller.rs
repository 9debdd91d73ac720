//! The safety controller: configured once, then `step(inputs) -> outputs` without allocating.
//!
//! One step runs five stages, each reading only the previous stages' output and the constant
//! model (see docs/safety-step.md): [`Frame`] (validated inputs, kinematics, dynamics), the
//! pair search (near pairs, their distances and the critical pair), [`Assembly::assemble`]
//! (the QP problem, rows by kind), [`Assembly::decide`] (the first of
//! [`ATTEMPTS`](super::decide::ATTEMPTS) that answers) and [`report`] (the outputs). What
//! carries over between samples is the [`Memory`].

use crate::robot::{InputKind, JointVector, Robot};

use super::assemble::{Assembly, BrakingReference, Problem};
use super::braking::{unvalidated_brake, Brake};
use super::control_map::InputBox;
use super::decide::Attempt;
use super::frame::{Frame, StopReason};
use super::io::{ControllerInputs, ControllerOutputs, InvalidInput, Status};
use super::joint_limits::JointLimits;
use super::memory::Memory;
use super::methods::parameters::Method;
use super::methods::rows::MethodRows;
use super::methods::{MethodDecision, PairMotion};
use super::pair_search::{CriticalPair, PairCulling, PairSearch};
use super::qp::{QpSettings, SafeControlQp, MAX_QP_ROWS};
use super::relaxation::SolveRecord;
use super::report::{report, stop_outputs};
use super::row_set::RowSet;
use super::safety_rows::RowSources;
use super::settings::{SafetySettings, VelocitySource};
use super::validation::validate;
use super::ControllerError;

/// What stays fixed for a controller's life: the robot and its joint limits with their
/// one-time braking characterisation (shared by a rebuilt controller of the same robot).
#[derive(Clone)]
pub struct ControllerModel {
    robot: Robot,
    limits: JointLimits,
}

impl ControllerModel {
    /// The model of `robot`: its braking characterisation over sampled postures, done once.
    pub fn new(robot: Robot) -> Result<Self, ControllerError> {
        let limits = JointLimits::of(&robot)?;
        Ok(Self { robot, limits })
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }
}

/// The per-step workspace: written once per step by the stages, in order.
struct Workspace {
    frame: Frame,
    /// The moving capsules, pair distances and which pairs may need a row.
    search: PairSearch,
    problem: Problem,
    qp: SafeControlQp,
}

/// The safe set algorithm of Liu & Tomizuka for one robot and a list of human capsules.
pub struct Controller {
    model: ControllerModel,
    settings: SafetySettings,
    /// `settings` as a step uses them: `dt` the actual sample, the horizon resolved.
    effective: SafetySettings,
    /// The actual sample when it differs from `settings.dt` (s).
    sample: Option<f64>,
    memory: Memory,
    work: Workspace,
    last_invalid: Option<InvalidInput>,
    /// Whether the inputs of the last [`Controller::step`] were valid, until its commit.
    step_validity: Option<bool>,
    outputs: ControllerOutputs,
    last_solve: SolveRecord,
    /// The attempt that answered the last step and the brake of a safe stop; `None` for a
    /// stop before the pair search.
    last_attempt: Option<(Attempt, Option<Brake>)>,
}

impl Controller {
    /// A controller for `robot` with `settings` (one entry per human capsule).
    pub fn new(robot: Robot, settings: SafetySettings) -> Result<Self, ControllerError> {
        Self::with_qp_settings(robot, settings, QpSettings::default())
    }

    /// [`Controller::new`] with other QP settings (tolerance, the dual active set's step cap);
    /// the method must be [`super::qp::QpMethod::Auto`], the bounded one: the step never runs
    /// the interior-point solver.
    pub fn with_qp_settings(
        robot: Robot,
        settings: SafetySettings,
        qp_settings: QpSettings,
    ) -> Result<Self, ControllerError> {
        settings.validate()?;
        let model = ControllerModel::new(robot)?;
        Self::with_model(model, settings, qp_settings, PairCulling::Culled)
    }

    /// The reference without culling: every pair gets its exact distance and the chance of
    /// a constraint row, which the culled controller must answer bit for bit (tests).
    #[doc(hidden)]
    pub fn exhaustive_reference(
        robot: Robot,
        settings: SafetySettings,
    ) -> Result<Self, ControllerError> {
        settings.validate()?;
        let model = ControllerModel::new(robot)?;
        Self::with_model(
            model,
            settings,
            QpSettings::default(),
            PairCulling::Exhaustive,
        )
    }

    /// A controller of an already characterised `model` (a rebuild that keeps the robot).
    pub fn rebuilt(
        model: ControllerModel,
        settings: SafetySettings,
    ) -> Result<Self, ControllerError> {
        Self::with_model(model, settings, QpSettings::default(), PairCulling::Culled)
    }

    /// A controller of `model` whose pair search culls as `culling` says.
    fn with_model(
        model: ControllerModel,
        settings: SafetySettings,
        qp_settings: QpSettings,
        culling: PairCulling,
    ) -> Result<Self, ControllerError> {
        settings.validate()?;
        if qp_settings.uses_interior_point() {
            return Err(ControllerError::Qp(
                "the controller solves with QpMethod::Auto only (bounded work)".into(),
            ));
        }
        let n_human = settings.human_radius.len();
        // The other methods read every pair: their rows are not the ones the culling bounds.
        let culling = match settings.method.method {
            Method::Ssa => culling,
            _ => PairCulling::Exhaustive,
        };
        let work = Workspace::new(&model.robot, n_human, qp_settings, culling)?;
        Ok(Self {
            effective: resolve(&settings, None, &model.limits),
            sample: None,
            memory: Memory::new(n_human, settings.dt)?,
            work,
            last_invalid: None,
            step_validity: None,
            outputs: ControllerOutputs::default(),
            last_solve: SolveRecord::default(),
            last_attempt: None,
            model,
            settings,
        })
    }

    /// Whether the step uses the predictor's velocity estimates (`velocity_source` 2).
    fn uses_estimate(&self) -> bool {
        self.settings.velocity_source == VelocitySource::Estimated
    }

    /// The robot this controller protects.
    pub fn robot(&self) -> &Robot {
        &self.model.robot
    }

    /// The constant model: the robot and its braking characterisation.
    pub fn model(&self) -> &ControllerModel {
        &self.model
    }

    /// The current settings.
    pub fn settings(&self) -> &SafetySettings {
        &self.settings
    }

    /// Replace the settings (tunable during the run); the old ones stay on error.
    pub fn set_settings(&mut self, settings: SafetySettings) -> Result<(), ControllerError> {
        settings.validate()?;
        if settings.human_radius.len() != self.settings.human_radius.len() {
            return Err(ControllerError::Settings(
                "the number of human capsules is fixed".into(),
            ));
        }
        if settings.method.method != self.settings.method.method {
            return Err(ControllerError::Settings(
                "the method is structural: fixed when the controller is built".into(),
            ));
        }
        let effective = resolve(&settings, self.sample, &self.model.limits);
        if effective.dt != self.effective.dt {
            self.memory.resample(effective.dt)?;
        }
        self.settings = settings;
        self.effective = effective;
        self.step_validity = None;
        if self.uses_estimate() {
            self.memory.predictor.catch_up();
        }
        Ok(())
    }

    /// Use `sample` (s) as the actual time between steps when it differs from `dt` (a
    /// communication step other than the controller's sample time).
    pub fn set_sample_time(&mut self, sample: f64) -> Result<(), ControllerError> {
        if !(sample.is_finite() && sample > 0.0) {
            return Err(ControllerError::Settings(format!(
                "sample time {sample} s: must be finite and > 0"
            )));
        }
        if self.sample == Some(sample) || (self.sample.is_none() && sample == self.settings.dt) {
            return Ok(());
        }
        let effective = resolve(&self.settings, Some(sample), &self.model.limits);
        self.memory.resample(effective.dt)?;
        self.sample = Some(sample);
        self.effective = effective;
        Ok(())
    }

    /// The settings a step uses: `dt` the actual sample, `horizon` resolved.
    pub fn effective_settings(&self) -> &SafetySettings {
        &self.effective
    }

    /// The online human motion predictor. While the measured velocities are used it is not
    /// fed; it catches up on the last samples when `velocity_source` becomes 2.
    pub fn predictor(&self) -> &crate::predict::HumanPredictor {
        self.memory.predictor.predictor()
    }

    /// Why the last step answered status 4, if it did.
    pub fn last_invalid_input(&self) -> Option<InvalidInput> {
        self.last_invalid
    }

    /// How the last step's QP was solved and how many solves the margin relaxation took.
    pub fn last_solve(&self) -> SolveRecord {
        self.last_solve
    }

    /// Which of [`ATTEMPTS`](super::ATTEMPTS) answered the last step, and the brake of a safe
    /// stop; `None` when the step stopped before the pair search (invalid input, singular
    /// mass matrix).
    pub fn last_attempt(&self) -> Option<(Attempt, Option<Brake>)> {
        self.last_attempt
    }

    /// The outputs of the last step.
    pub fn outputs(&self) -> &ControllerOutputs {
        &self.outputs
    }

    /// Forget the motion history (back to the state after construction).
    pub fn reset(&mut self) {
        self.memory.forget();
        self.last_invalid = None;
        self.step_validity = None;
        self.outputs = ControllerOutputs::default();
    }

    /// The state that evolves between steps (the [`Memory`]), as JSON bytes.
    pub fn save_state(&self) -> Vec<u8> {
        self.memory.to_bytes()
    }

    /// Restore what [`Controller::save_state`] wrote; unchanged on error.
    pub fn load_state(&mut self, bytes: &[u8]) -> Result<(), ControllerError> {
        self.memory = Memory::from_bytes(bytes, self.settings.human_radius.len())?;
        self.step_validity = None;
        Ok(())
    }

    /// Commit a sample: feed the human positions to the predictor (called once per step, after
    /// the [`Controller::step`] of the same `inputs`, whose validation and human capsules it
    /// takes; without a step since the last commit the inputs are validated again).
    pub fn commit(&mut self, inputs: &ControllerInputs) {
        let robot = &self.model.robot;
        let valid = match self.step_validity.take() {
            Some(valid) => valid,
            None => validate(robot, &self.effective, inputs).is_ok(),
        };
        debug_assert_eq!(
            valid,
            validate(robot, &self.effective, inputs).is_ok(),
            "commit of other inputs than the last step's"
        );
        if valid {
            let used = self.uses_estimate();
            let human = &self.work.search.scene().human;
            self.memory.commit(inputs, human, used, self.effective.dt);
        }
    }

    /// The frame and pair-search stages alone (no control): the critical pair of these
    /// inputs, with the smallest `d / dmin`; `None` for invalid inputs or without humans.
    pub fn search_pairs(&mut self, inputs: &ControllerInputs) -> Option<CriticalPair> {
        let frame = &mut self.work.frame;
        frame
            .update(&self.model.robot, &self.effective, inputs)
            .ok()?;
        self.search(inputs);
        self.work.search.critical_pair()
    }

    /// The frame and pair-search stages alone (no control, nothing committed): the motion of
    /// every measured pair whose robot capsule has its Jacobians, as the methods read it,
    /// `((robot, human), motion)` robot-major (0-based); empty for invalid inputs. For the
    /// tests, which check it against finite differences of independent distances.
    #[doc(hidden)]
    pub fn pair_motions(&mut self, inputs: &ControllerInputs) -> Vec<((usize, usize), PairMotion)> {
        let robot = &self.model.robot;
        if self
            .work
            .frame
            .update(robot, &self.effective, inputs)
            .is_err()
        {
            return Vec::new();
        }
        self.search(inputs);
        let (search, frame) = (&self.work.search, &self.work.frame);
        let sources = row_sources(&self.effective, (search, frame), &self.memory);
        sources
            .measured_pairs()
            .filter(|pair| sources.scene.robot[pair.robot].refined)
            .map(|pair| ((pair.robot, pair.human), sources.pair_motion(pair)))
            .collect()
    }

    /// Stage 1: validate `inputs`, their kinematics and dynamics into the frame.
    fn build_frame(&mut self, inputs: &ControllerInputs) -> Result<(), StopReason> {
        let frame = &mut self.work.frame;
        let built = frame.update(&self.model.robot, &self.effective, inputs);
        let invalid = match built {
            Err(StopReason::InvalidInput(bad)) => Some(bad),
            _ => None,
        };
        (self.step_validity, self.last_invalid) = (Some(invalid.is_none()), invalid);
        built
    }

    /// Stage 2: robot and human capsules of the frame and the pair search over them.
    #[inline]
    fn search(&mut self, inputs: &ControllerInputs) {
        let (robot, work) = (&self.model.robot, &mut self.work);
        let frame = &work.frame;
        if self.settings.velocity_source == VelocitySource::Estimated {
            // Only after a state restore can samples still be held here (bounded work).
            self.memory.predictor.catch_up();
        }
        let (settings, predictor) = (&self.effective, self.memory.predictor.predictor());
        let robot_at = (robot, &frame.kin);
        work.search
            .update_scene(robot_at, inputs, &frame.ddq_ref, (settings, predictor));
        let (history, motion) = (&mut self.memory.human_history, (&inputs.dq, &frame.ddq_ref));
        work.search
            .run(robot, &frame.kin, settings, history, motion);
    }

    /// One safety step: the minimally modified safe control for these inputs.
    pub fn step(&mut self, inputs: &ControllerInputs) -> ControllerOutputs {
        self.outputs = match self.build_frame(inputs) {
            Err(reason) => {
                self.last_attempt = None;
                self.stop(inputs, reason)
            }
            Ok(()) => {
                self.search(inputs);
                self.control(inputs)
            }
        };
        self.outputs
    }

    /// Stages 3 to 5: the problem, the decision and the outputs.
    #[inline]
    fn control(&mut self, inputs: &ControllerInputs) -> ControllerOutputs {
        let work = &mut self.work;
        let mut assembly = Assembly {
            robot: &self.model.robot,
            limits: &self.model.limits,
            dynamics: &work.frame.dynamics,
            sources: row_sources(&self.effective, (&work.search, &work.frame), &self.memory),
            inputs,
            jerk: *self.model.limits.jerk_bound(),
        };
        let (problem, qp, record) = (&mut work.problem, &mut work.qp, &mut self.last_solve);
        let MethodDecision { decision, margin } =
            assembly.decide_by(&self.effective.method, problem, qp, record);
        self.last_attempt = Some((decision.attempt, decision.brake));
        let critical = work.search.critical().map(|pair| (pair, &assembly.sources));
        let mut outputs = report(&decision, &inputs.u_ref, self.model.robot.dof(), critical);
        if let Some(margin) = margin {
            outputs.phi = margin;
        }
        // Another method that gave up one of its rows says so even where its answer is u_ref
        // (the baseline was not safe by that method's rows).
        let other = self.effective.method.method != Method::Ssa;
        if other && decision.relaxed && outputs.status == Status::PassThrough {
            outputs.status = Status::Relaxed;
        }
        outputs
    }

    /// A stop before the pair search: the brake of the state without hard rows.
    fn stop(&mut self, inputs: &ControllerInputs, reason: StopReason) -> ControllerOutputs {
        let (robot, dt) = (&self.model.robot, self.effective.dt);
        let (u, status) = match reason {
            StopReason::InvalidInput(_) => {
                let (q, dq) = (&inputs.q, &inputs.dq);
                let u = unvalidated_brake(robot, q, dq, dt, &mut self.work.qp);
                (u, Status::InvalidInput)
            }
            StopReason::SingularMassMatrix => (JointVector::zeros(), Status::NoFeasible),
        };
        stop_outputs(u, status, &self.effective)
    }
}

impl Workspace {
    /// Storage for a step of `robot` against `n_human` capsules, sized once.
    fn new(
        robot: &Robot,
        n_human: usize,
        qp_settings: QpSettings,
        culling: PairCulling,
    ) -> Result<Self, ControllerError> {
        let n_robot = robot.capsule_count();
        // Up to one reactive and one forward-looking row per pair (the criterion is tunable).
        let rows_per_pair = 2;
        let limit_rows = match robot.input_kind() {
            InputKind::Torque => 4 * robot.dof(),
            InputKind::Acceleration => 0,
        };
        // The QP holds at most MAX_QP_ROWS rows: with many humans near at once, the rows of
        // the farthest pairs beyond that are left out (see RowSet::push_safety).
        let safety_rows = (n_robot * n_human * rows_per_pair).min(MAX_QP_ROWS - limit_rows);
        let max_rows = safety_rows + limit_rows;
        let qp = SafeControlQp::new(robot.dof(), max_rows, qp_settings)
            .map_err(|e| ControllerError::Qp(e.to_string()))?;
        Ok(Self {
            frame: Frame::new(robot),
            search: PairSearch::new(n_robot, n_human, culling),
            problem: Problem {
                bounds: InputBox::of(robot),
                rows: RowSet::with_capacity(safety_rows, limit_rows, (n_robot, n_human)),
                reference: BrakingReference::NotNeeded,
                method_rows: MethodRows::with_capacity(n_robot * n_human, max_rows),
            },
            qp,
        })
    }
}

/// What the rows of a step read: its settings, the search's scene and pairs, the frame's
/// control map, and the memory's predictor and human history.
fn row_sources<'a>(
    settings: &'a SafetySettings,
    (search, frame): (&'a PairSearch, &'a Frame),
    memory: &'a Memory,
) -> RowSources<'a> {
    RowSources {
        settings,
        scene: search.scene(),
        pairs: search.pairs(),
        predictor: memory.predictor.predictor(),
        history: &memory.human_history,
        map: &frame.dynamics.map,
    }
}

/// `settings` with the actual `sample` as `dt` and the horizon resolved: the given one or the
/// robot's stopping time from its speed limit, at least the sample.
fn resolve(settings: &SafetySettings, sample: Option<f64>, limits: &JointLimits) -> SafetySettings {
    let dt = sample.unwrap_or(settings.dt);
    let horizon = settings
        .horizon
        .unwrap_or(limits.nominal_stopping_time())
        .max(dt);
    SafetySettings {
        dt,
        horizon: Some(horizon),
        braking_time: Some(limits.stopping_time()),
        ..settings.clone()
    }
}

#[cfg(test)]
#[path = "controller_tests.rs"]
mod tests;
