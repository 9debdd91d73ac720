//! The safety controller: configured once, then `step(inputs) -> outputs` without allocating.
//!
//! One step: validate the inputs, move the robot and human capsules, find the near pairs and
//! the critical one, write their safety rows and the joint limits, and solve with the
//! relaxation ladder; brake where that fails.

use serde::{Deserialize, Serialize};

use crate::geometry::Vec3;
use crate::predict::{HumanPredictor, PredictorSettings};
use crate::robot::{InputKind, JointVector, Kinematics, Robot};

use super::braking::{brake, proportional_brake, safe_stop, HardRows};
use super::constraint_rows::{RowSet, RowSources, NO_APPROACH_SLACK};
use super::human_history::HumanHistory;
use super::io::{ControllerInputs, ControllerOutputs, InvalidInput, Status};
use super::limits::{ControlMap, InputBox, JointLimits};
use super::pair_search::{CriticalPair, PairCulling, PairSearch};
use super::predictor_feed::PredictorFeed;
use super::qp::{QpPath, QpSettings, SafeControlQp, MAX_QP_ROWS};
use super::relaxation::{qp_weight, solve_relaxing, QpTerms, SafeControl, SolveRecord};
use super::settings::{SafetySettings, VelocitySource};
use super::validation::validate;
use super::ControllerError;

/// What the controller carries from one step to the next.
#[derive(Serialize, Deserialize)]
struct SavedState {
    predictor: PredictorFeed,
    human_history: HumanHistory,
}

/// The safe set algorithm of Liu & Tomizuka for one robot and a list of human capsules.
pub struct Controller {
    robot: Robot,
    settings: SafetySettings,
    /// `settings` as a step uses them: `dt` the actual sample, the horizon resolved.
    effective: SafetySettings,
    /// The actual sample when it differs from `settings.dt` (s).
    sample: Option<f64>,
    /// Joint limits and braking decelerations.
    limits: JointLimits,
    qp: SafeControlQp,
    /// The online predictor, fed only while its estimate is used.
    predictor: PredictorFeed,
    /// The robot's frames, joint axes and origins at the last step's `q`.
    kin: Kinematics,
    /// The near-pair search: capsules, pair distances, which pairs get a constraint row.
    search: PairSearch,
    /// Human endpoint velocities and accelerations between committed samples.
    human_history: HumanHistory,
    /// Human endpoints in predictor order (`a`, `b` of each capsule), m.
    positions: Vec<Vec3>,
    /// The QP's rows: safety rows with their requests, then joint limits.
    rows: RowSet,
    last_invalid: Option<InvalidInput>,
    /// Whether the inputs of the last [`Controller::step`] were valid, until its commit.
    step_validity: Option<bool>,
    /// The control map of the last prepared step.
    map: ControlMap,
    outputs: ControllerOutputs,
    last_solve: SolveRecord,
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
        if qp_settings.uses_interior_point() {
            return Err(ControllerError::Qp(
                "the controller solves with QpMethod::Auto only (bounded work)".into(),
            ));
        }
        let n_human = settings.human_radius.len();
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
        let predictor = Self::make_predictor(n_human, &settings)?;
        let limits = JointLimits::of(&robot)?;
        Ok(Self {
            effective: resolve(&settings, None, &limits),
            sample: None,
            limits,
            kin: robot.forward_kinematics(&robot.home()),
            search: PairSearch::new(n_robot, n_human, PairCulling::Culled),
            human_history: HumanHistory::new(n_human),
            positions: vec![Vec3::zeros(); 2 * n_human],
            rows: RowSet::with_capacity(safety_rows, limit_rows, (n_robot, n_human)),
            map: ControlMap::identity(robot.dof()),
            last_invalid: None,
            step_validity: None,
            outputs: ControllerOutputs::default(),
            last_solve: SolveRecord::default(),
            robot,
            settings,
            qp,
            predictor,
        })
    }

    fn make_predictor(
        n_human: usize,
        settings: &SafetySettings,
    ) -> Result<PredictorFeed, ControllerError> {
        let predictor_settings = PredictorSettings::default().dt(settings.dt);
        HumanPredictor::new(2 * n_human, predictor_settings)
            .map(PredictorFeed::new)
            .map_err(|e| ControllerError::Predictor(e.to_string()))
    }

    /// Whether the step uses the predictor's velocity estimates (`velocity_source` 2).
    fn uses_estimate(&self) -> bool {
        self.settings.velocity_source == VelocitySource::Estimated
    }

    /// With `true`, every pair gets its exact distance and the chance of a constraint row:
    /// the reference without culling that the culled step must answer bit for bit (tests).
    /// Call before the first step: the search starts anew.
    #[doc(hidden)]
    pub fn set_exhaustive_pairs(&mut self, exhaustive: bool) {
        let culling = if exhaustive {
            PairCulling::Exhaustive
        } else {
            PairCulling::Culled
        };
        let n_human = self.settings.human_radius.len();
        self.search = PairSearch::new(self.robot.capsule_count(), n_human, culling);
    }

    /// The robot this controller protects.
    pub fn robot(&self) -> &Robot {
        &self.robot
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
        let effective = resolve(&settings, self.sample, &self.limits);
        if effective.dt != self.effective.dt {
            self.predictor = Self::make_predictor(self.human_count(), &effective)?;
        }
        self.settings = settings;
        self.effective = effective;
        self.step_validity = None;
        if self.uses_estimate() {
            self.predictor.catch_up();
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
        let effective = resolve(&self.settings, Some(sample), &self.limits);
        self.predictor = Self::make_predictor(self.human_count(), &effective)?;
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
    pub fn predictor(&self) -> &HumanPredictor {
        self.predictor.predictor()
    }

    /// Why the last step answered status 4, if it did.
    pub fn last_invalid_input(&self) -> Option<InvalidInput> {
        self.last_invalid
    }

    /// How the last step's QP was solved and how many solves the margin relaxation took.
    pub fn last_solve(&self) -> SolveRecord {
        self.last_solve
    }

    /// The outputs of the last step.
    pub fn outputs(&self) -> &ControllerOutputs {
        &self.outputs
    }

    /// How many human capsules this controller watches (fixed at construction).
    fn human_count(&self) -> usize {
        self.settings.human_radius.len()
    }

    /// Forget the motion history (back to the state after construction).
    pub fn reset(&mut self) {
        self.predictor.reset();
        self.human_history = HumanHistory::new(self.human_count());
        self.last_invalid = None;
        self.step_validity = None;
        self.outputs = ControllerOutputs::default();
    }

    /// The state that evolves between steps (the predictor), as JSON bytes.
    pub fn save_state(&self) -> Vec<u8> {
        let state = SavedState {
            predictor: self.predictor.clone(),
            human_history: self.human_history.clone(),
        };
        serde_json::to_vec(&state).expect("controller state serializes")
    }

    /// Restore what [`Controller::save_state`] wrote; unchanged on error.
    pub fn load_state(&mut self, bytes: &[u8]) -> Result<(), ControllerError> {
        let state: SavedState =
            serde_json::from_slice(bytes).map_err(|e| ControllerError::State(e.to_string()))?;
        if state.human_history.capsule_count() != self.human_count()
            || !state.predictor.fits(2 * self.human_count())
        {
            return Err(ControllerError::State(
                "saved human history has the wrong size".into(),
            ));
        }
        self.predictor = state.predictor;
        self.human_history = state.human_history.restored();
        self.step_validity = None;
        Ok(())
    }

    /// Commit a sample: feed the human positions to the predictor (called once per step, after
    /// the [`Controller::step`] of the same `inputs`, whose validation and human capsules it
    /// takes; without a step since the last commit the inputs are validated again).
    pub fn commit(&mut self, inputs: &ControllerInputs) {
        let valid = match self.step_validity.take() {
            Some(valid) => valid,
            None => validate(&self.robot, &self.effective, inputs).is_ok(),
        };
        debug_assert_eq!(
            valid,
            validate(&self.robot, &self.effective, inputs).is_ok(),
            "commit of other inputs than the last step's"
        );
        if !valid {
            return;
        }
        let used = self.uses_estimate();
        let fill = |positions: &mut [Vec3]| {
            for (ends, h) in positions.chunks_exact_mut(2).zip(&inputs.human) {
                (ends[0], ends[1]) = (h.a, h.b);
            }
        };
        self.predictor.commit_with(used, &mut self.positions, fill);
        self.human_history
            .record(&self.search.scene().human, self.effective.dt);
    }

    /// Critical-pair search: forward kinematics and all capsule distances; the pair with the
    /// smallest `d / dmin`.
    pub fn critical_pair(&mut self, inputs: &ControllerInputs) -> Option<CriticalPair> {
        if !self.prepare(inputs) {
            return None;
        }
        self.search.critical_pair()
    }

    /// Control map (into `map`), robot and human motion and the pair distances of a step;
    /// `false` when the mass matrix is singular.
    fn prepare(&mut self, inputs: &ControllerInputs) -> bool {
        self.robot.forward_kinematics_into(&inputs.q, &mut self.kin);
        if !self.map.update(&self.robot, &inputs.q, &inputs.dq) {
            return false;
        }
        let map = &self.map;
        let ddq_ref = map.input_acceleration(&inputs.u_ref) + map.b;
        if self.uses_estimate() {
            // Only after a state restore can samples still be held here (bounded work).
            self.predictor.catch_up();
        }
        let (settings, predictor) = (&self.effective, self.predictor.predictor());
        let robot = (&self.robot, &self.kin);
        self.search
            .update_scene(robot, inputs, &ddq_ref, (settings, predictor));
        let (history, motion) = (&mut self.human_history, (&inputs.dq, &ddq_ref));
        self.search
            .run(&self.robot, &self.kin, settings, history, motion);
        true
    }

    /// One safety step: the minimally modified safe control for these inputs.
    pub fn step(&mut self, inputs: &ControllerInputs) -> ControllerOutputs {
        let validity = validate(&self.robot, &self.effective, inputs);
        self.step_validity = Some(validity.is_ok());
        self.outputs = match validity {
            Err(bad) => {
                self.last_invalid = Some(bad);
                self.safe_stop(inputs, Status::InvalidInput)
            }
            Ok(()) => {
                self.last_invalid = None;
                self.safe_step(inputs)
            }
        };
        self.outputs
    }

    fn safe_step(&mut self, inputs: &ControllerInputs) -> ControllerOutputs {
        if !self.prepare(inputs) {
            return self.safe_stop(inputs, Status::NoFeasible);
        }
        let map = &self.map;
        let mut out = ControllerOutputs {
            u: inputs.u_ref,
            ..ControllerOutputs::default()
        };
        self.rows.clear();
        let mut bounds = InputBox::of(&self.robot);
        let (q, dq, dt) = (&inputs.q, &inputs.dq, self.effective.dt);
        if self.robot.input_kind() == InputKind::Acceleration {
            self.limits.tighten_box(q, dq, dt, &mut bounds);
        }
        let sources = RowSources {
            settings: &self.effective,
            scene: self.search.scene(),
            pairs: self.search.pairs(),
            predictor: self.predictor.predictor(),
            history: &self.human_history,
            map,
        };
        if let Some(critical) = self.search.critical() {
            sources.push_safety_rows(&inputs.u_ref, critical, &mut self.rows, &mut out);
        }
        if self.robot.input_kind() == InputKind::Torque {
            self.limits.push_rows(q, dq, dt, map, &mut self.rows);
        }
        // The fixed rows so far are the joint-limit rows; no-approach rows follow them.
        let joint_rows = self.rows.limit_rows().len();
        let refined = self.search.any_refined();
        let (mut braking_reference, mut reference_deferred) = (None, false);
        if self.effective.no_approach && refined {
            sources.push_no_approach_rows(dt, &bounds, &mut self.rows);
            if self.rows.limit_rows().len() > joint_rows {
                // A proportional brake that keeps every row is loosened for as the reference
                // would be (each row by the slack alone): the reference, with its QP brake,
                // waits for a safe stop.
                let proportional =
                    self.joint_limited_proportional_brake(inputs, &bounds, joint_rows);
                let excess = |u: &JointVector| self.rows.worst_limit_excess(joint_rows, u);
                let keeping = proportional.filter(|p| excess(p) <= 0.0);
                reference_deferred = keeping.is_some();
                let u = keeping.unwrap_or_else(|| {
                    self.braking_reference(inputs, &bounds, joint_rows, proportional)
                });
                self.rows
                    .loosen_limit_rows_for(joint_rows, &u, NO_APPROACH_SLACK);
                braking_reference = (!reference_deferred).then_some(u);
            }
        }
        let solved = if let Some(u) = self.pass_through(&inputs.u_ref, &bounds) {
            self.last_solve = SolveRecord {
                path: Some(QpPath::Unconstrained),
                solves: 1,
                ..SolveRecord::default()
            };
            Some(SafeControl { u, relaxed: false })
        } else {
            let q_weight = qp_weight(&self.robot, q);
            let terms = QpTerms {
                weight: &q_weight,
                u_ref: &inputs.u_ref,
                bounds: &bounds,
            };
            solve_relaxing(
                &mut self.qp,
                &mut self.rows,
                &self.effective,
                terms,
                &mut self.last_solve,
            )
        };
        let Some(control) = solved else {
            if reference_deferred {
                let bounds = &bounds;
                let proportional =
                    self.joint_limited_proportional_brake(inputs, bounds, joint_rows);
                let u = self.braking_reference(inputs, bounds, joint_rows, proportional);
                braking_reference = Some(u);
            }
            // Braking, but the critical pair is still reported.
            let hard = HardRows {
                rows: self.rows.limit_rows(),
                joint_rows,
                bounds: &bounds,
                keeps_all: braking_reference,
            };
            let (robot, settings) = (&self.robot, &self.effective);
            let (q, dq) = (&inputs.q, &inputs.dq);
            let status = Status::NoFeasible;
            let stop = safe_stop(robot, settings, q, dq, &mut self.qp, status, Some(hard));
            return ControllerOutputs {
                u: stop.u,
                active: stop.active,
                status: stop.status,
                ..out
            };
        };
        let relaxed = control.relaxed;
        out.u = control.u;
        out.active = (0..self.robot.dof()).any(|j| control.u[j] != inputs.u_ref[j]);
        out.status = match (out.active, relaxed) {
            (false, _) => Status::PassThrough,
            (true, false) => Status::Modified,
            (true, true) => Status::Relaxed,
        };
        out
    }

    /// The braking input that the no-approach rows (the fixed rows from the `from`-th on)
    /// are loosened to keep, so that they never contradict each other or the joint limits:
    /// of the proportional brake (every point slows along its path), the safe stop's brake
    /// within the joint-limit rows and, for an acceleration robot, the braking corner of the
    /// row the better of those closes most on, the one that closes least beyond the rows (at
    /// long samples the bias accelerations of a fast arm can make any one close on a pair).
    /// `proportional`: that proportional brake (within the box and the joint-limit rows).
    fn braking_reference(
        &mut self,
        inputs: &ControllerInputs,
        bounds: &InputBox,
        from: usize,
        proportional: Option<JointVector>,
    ) -> JointVector {
        let (q, dq, dt) = (&inputs.q, &inputs.dq, self.effective.dt);
        let joint_rows = &self.rows.limit_rows()[..from];
        let hard = HardRows {
            rows: joint_rows,
            joint_rows: from,
            bounds,
            keeps_all: None,
        };
        let stop = brake(&self.robot, q, dq, dt, &mut self.qp, Some(hard));
        let excess = |u: &JointVector| self.rows.worst_limit_excess(from, u);
        let mut best = match proportional {
            Some(p) if excess(&p) <= excess(&stop) => p,
            _ => stop,
        };
        // An acceleration robot (its joint limits are in the box) may also take the braking
        // corner that serves the row it closes most on: what a single pair would get.
        if self.robot.input_kind() == InputKind::Acceleration {
            if let Some(worst) = self.rows.worst_limit_row(from, &best) {
                let corner = braking_corner(&worst.a, dq, dt, bounds);
                if excess(&corner) < excess(&best) {
                    best = corner;
                }
            }
        }
        best
    }

    /// The proportional brake within the box and the joint-limit rows (the fixed rows before
    /// the `from`-th); `None` where none keeps them.
    fn joint_limited_proportional_brake(
        &self,
        inputs: &ControllerInputs,
        bounds: &InputBox,
        from: usize,
    ) -> Option<JointVector> {
        let (q, dq, dt) = (&inputs.q, &inputs.dq, self.effective.dt);
        let joint_rows = &self.rows.limit_rows()[..from];
        proportional_brake(&self.robot, q, dq, dt, &self.map, joint_rows, bounds)
    }

    /// The QP's answer when it has nothing to do: no row at all and `u_ref` inside the box of
    /// an acceleration robot (weight `I`). The QP then returns its unconstrained solution
    /// `u_ref + 0` (zero past the joints) after one solve; this is that answer without the
    /// solve (a test holds the two equal).
    fn pass_through(&self, u_ref: &JointVector, bounds: &InputBox) -> Option<JointVector> {
        let n = self.robot.dof();
        let inside = (0..n).all(|j| bounds.lo[j] <= u_ref[j] && u_ref[j] <= bounds.hi[j]);
        let trivial = self.rows.rows().is_empty()
            && self.robot.input_kind() == InputKind::Acceleration
            && inside;
        trivial.then(|| JointVector::from_fn(|j, _| if j < n { u_ref[j] + 0.0 } else { 0.0 }))
    }

    fn safe_stop(&mut self, inputs: &ControllerInputs, status: Status) -> ControllerOutputs {
        let (robot, settings) = (&self.robot, &self.effective);
        safe_stop(
            robot,
            settings,
            &inputs.q,
            &inputs.dq,
            &mut self.qp,
            status,
            None,
        )
    }
}

/// The joint accelerations in `bounds` that minimise `a^T q''` among those that speed no
/// joint up over the sample (`|dq + q'' dt| <= |dq|`, a joint at rest held); where the box
/// leaves no such acceleration (a joint returning from past its limit), the box's nearest.
fn braking_corner(a: &JointVector, dq: &JointVector, dt: f64, bounds: &InputBox) -> JointVector {
    JointVector::from_fn(|j, _| {
        let full = -2.0 * dq[j] / dt;
        let (lo, hi) = (
            full.min(0.0).max(bounds.lo[j]),
            full.max(0.0).min(bounds.hi[j]),
        );
        if lo > hi {
            0.0f64.clamp(bounds.lo[j], bounds.hi[j])
        } else if a[j] > 0.0 {
            lo
        } else {
            hi
        }
    })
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
        ..settings.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::SplitMix64;

    /// The pass-through shortcut answers what the relaxation ladder and the QP answer for the
    /// same empty problem, bit for bit, with the same solve record; and it declines whenever
    /// `u_ref` leaves the box (then the QP must work).
    #[test]
    fn pass_through_is_the_qp_answer_without_rows() {
        let robot = Robot::builtin("m16ib").unwrap();
        let n_human = 1;
        let settings = SafetySettings::new(vec![0.1; n_human], vec![0.3; n_human], 0.01);
        let mut controller = Controller::new(robot.clone(), settings.clone()).unwrap();
        let mut rng = SplitMix64::new(5);
        let (mut taken, mut declined) = (0, 0);
        for _ in 0..2000 {
            let mut bounds = InputBox::of(&robot);
            let mut u_ref = JointVector::zeros();
            for j in 0..robot.dof() {
                let (a, b) = (rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
                (bounds.lo[j], bounds.hi[j]) = (a.min(b), a.max(b));
                // Inside mostly, on a bound or outside now and then; -0.0 too.
                u_ref[j] = match rng.next_u64() % 8 {
                    0 => bounds.lo[j],
                    1 => bounds.hi[j] + 1e-3,
                    2 => -0.0,
                    _ => rng.uniform(bounds.lo[j], bounds.hi[j]),
                };
            }
            controller.rows.clear();
            let shortcut = controller.pass_through(&u_ref, &bounds);
            let weight = qp_weight(&robot, &JointVector::zeros());
            let terms = QpTerms {
                weight: &weight,
                u_ref: &u_ref,
                bounds: &bounds,
            };
            let mut record = SolveRecord::default();
            let (qp, rows) = (&mut controller.qp, &mut controller.rows);
            let solved = solve_relaxing(qp, rows, &settings, terms, &mut record);
            match shortcut {
                Some(u) => {
                    let solved = solved.expect("the QP solves an empty problem");
                    let bits = |v: &JointVector| v.map(f64::to_bits);
                    assert_eq!(bits(&u), bits(&solved.u));
                    assert!(!solved.relaxed);
                    assert_eq!(record.path, Some(QpPath::Unconstrained));
                    assert_eq!(record.solves, 1);
                    taken += 1;
                }
                None => declined += 1,
            }
        }
        assert!(
            taken > 100 && declined > 100,
            "{taken} taken, {declined} declined"
        );
    }
}
