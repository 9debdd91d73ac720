//! The safety controller: configured once, then `step(inputs) -> outputs` without allocating.

use serde::{Deserialize, Serialize};

use crate::geometry::{capsule_distance, Capsule, CapsuleContact, Vec3};
use crate::predict::{HumanPredictor, PredictorSettings};
use crate::robot::{JointMatrix, JointVector, Kinematics, PointJacobian, Robot, MAX_DOF};

use super::distance_rate::{distance_dot, pair_rate, SegmentDirection, SegmentMotion};
use super::io::{ControllerInputs, ControllerOutputs, InvalidInput, Signal, Status};
use super::limits::{self, ControlMap};
use super::qp::{LinearConstraint, QpPath, QpSettings, SafeControlQp};
use super::settings::{SafetySettings, VelocitySource};
use super::ControllerError;

/// A joint more than this beyond its limit (rad) is not a physical state.
const JOINT_RANGE_SLACK: f64 = std::f64::consts::PI;
/// A joint faster than this multiple of its speed limit is not a physical state.
const JOINT_SPEED_FACTOR: f64 = 10.0;
/// No human point is farther from the origin than this (m).
const HUMAN_POSITION_LIMIT: f64 = 1.0e3;
/// Human accelerations estimated from velocity changes are bounded by this (m/s^2): a sprint
/// start, a stumble.
const HUMAN_ACCELERATION_LIMIT: f64 = 10.0;
/// No human point moves faster than this (m/s).
const HUMAN_SPEED_LIMIT: f64 = 15.0;
/// Pairs whose pessimistic distance one sample ahead is below this (m) always get evaluated.
const NEAR_PAIR_FLOOR: f64 = 0.01;
/// How far above the least achievable value a best-effort row is put (phi per second), so
/// that several such rows leave the QP a feasible interior.
const BEST_EFFORT_SLACK: f64 = 1e-6;
/// Step of the central difference over human velocities (m/s); the rate of phi is quadratic in
/// them, so the central difference is exact up to rounding.
const VELOCITY_PROBE: f64 = 1.0;

/// Robot capsule `i` at the current state: world capsule, endpoint Jacobians and the
/// endpoint accelerations at zero joint acceleration (`J' dq`).
#[derive(Clone, Copy, Debug)]
struct RobotCapsuleState {
    capsule: Capsule,
    motion: SegmentMotion,
    jac_a: PointJacobian,
    jac_b: PointJacobian,
    bias_a: Vec3,
    bias_b: Vec3,
}

/// One candidate constraint: `phi' = c + a^T u` and the current phi of the pair.
#[derive(Clone, Copy, Debug)]
struct PairConstraint {
    phi: f64,
    rate_offset: f64,
    rate_gain: JointVector,
    /// How much the worst case over the velocity confidence set adds to phi, to the rate and to
    /// the one-step prediction `phi + dt phi'`.
    uncertainty: [f64; 3],
}

/// Human endpoint velocities at the last committed sample and the accelerations they imply.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct HumanHistory {
    /// Per capsule, the velocities of `a` and `b` at the last sample (m/s), as bit patterns so a
    /// saved state restores exactly.
    velocity: Vec<[u64; 6]>,
    /// Per capsule, the accelerations of `a` and `b` (m/s^2), bit patterns.
    acceleration: Vec<[u64; 6]>,
    /// Whether `velocity` holds a sample yet.
    started: bool,
}

impl HumanHistory {
    fn new(n_human: usize) -> Self {
        Self {
            velocity: vec![[0; 6]; n_human],
            acceleration: vec![[0; 6]; n_human],
            started: false,
        }
    }

    /// Take the velocities of a committed sample; the acceleration is their change over `dt`,
    /// bounded by what a human can do.
    fn record(&mut self, human: &[SegmentMotion], dt: f64) {
        for (j, h) in human.iter().enumerate() {
            let now = [h.va, h.vb];
            let before = unpack(&self.velocity[j]);
            let accel = if self.started {
                [0, 1].map(|e| {
                    let a = (now[e] - before[e]) / dt;
                    a * (HUMAN_ACCELERATION_LIMIT / a.norm().max(HUMAN_ACCELERATION_LIMIT))
                })
            } else {
                [Vec3::zeros(); 2]
            };
            self.velocity[j] = pack(&now);
            self.acceleration[j] = pack(&accel);
        }
        self.started = true;
    }

    /// Largest endpoint acceleration of human capsule `j` (m/s^2).
    fn peak_acceleration(&self, j: usize) -> f64 {
        let [a, b] = self.acceleration(j);
        a.norm().max(b.norm())
    }

    /// Accelerations of the endpoints of human capsule `j` (m/s^2).
    fn acceleration(&self, j: usize) -> [Vec3; 2] {
        unpack(&self.acceleration[j])
    }
}

fn pack(v: &[Vec3; 2]) -> [u64; 6] {
    std::array::from_fn(|k| v[k / 3][k % 3].to_bits())
}

fn unpack(bits: &[u64; 6]) -> [Vec3; 2] {
    [0, 1].map(|e| {
        Vec3::new(
            f64::from_bits(bits[3 * e]),
            f64::from_bits(bits[3 * e + 1]),
            f64::from_bits(bits[3 * e + 2]),
        )
    })
}

/// What the controller carries from one step to the next.
#[derive(Serialize, Deserialize)]
struct SavedState {
    predictor: HumanPredictor,
    human_history: HumanHistory,
}

/// What a safety row asks of `phi' = c + a^T u`, its right-hand side set per relaxation level.
#[derive(Clone, Copy, Debug)]
enum SafetyRow {
    /// Criterion I: `phi' <= -margin`; `rate_offset` is `c` (worst case).
    Reactive { rate_offset: f64 },
    /// Criterion II: `phi + dt phi' <= target`; `phi` and `rate_offset` as in the worst case.
    Forward { phi: f64, rate_offset: f64 },
}

/// The fixed terms of one step's QP: weight, baseline control and input box.
#[derive(Clone, Copy)]
struct QpTerms<'a> {
    weight: &'a JointMatrix,
    u_ref: &'a JointVector,
    lo: &'a JointVector,
    hi: &'a JointVector,
}

/// A safety row's request and how close its pair is.
#[derive(Clone, Copy, Debug)]
struct SafetyRequest {
    row: SafetyRow,
    /// Distance of the row's pair over its `d_min` (the measure of the critical pair).
    closeness: f64,
}

/// The safe set algorithm of Liu & Tomizuka for one robot and a list of human capsules.
pub struct Controller {
    robot: Robot,
    settings: SafetySettings,
    qp: SafeControlQp,
    predictor: HumanPredictor,
    robot_state: Vec<RobotCapsuleState>,
    human: Vec<SegmentMotion>,
    contacts: Vec<CapsuleContact>,
    /// Bounding-sphere lower bounds of the pair distances (m).
    lower_bounds: Vec<f64>,
    /// Bound on the endpoint accelerations of each robot capsule under `u_ref` (m/s^2).
    robot_accel: Vec<f64>,
    /// Fastest endpoint of each robot capsule (m/s).
    robot_speed: Vec<f64>,
    /// Fastest endpoint of each human capsule, including the velocity uncertainty (m/s).
    human_speed: Vec<f64>,
    /// Human endpoint velocities and accelerations between committed samples.
    human_history: HumanHistory,
    /// Pairs that get a constraint row if they meet the criterion: those within the band of the
    /// critical pair and those whose phi could reach zero within a sample.
    candidate: Vec<bool>,
    positions: Vec<Vec3>,
    rows: Vec<LinearConstraint>,
    /// What each safety row asks, so its right-hand side can be relaxed level by level.
    safety_rhs: Vec<SafetyRequest>,
    last_invalid: Option<InvalidInput>,
    outputs: ControllerOutputs,
    /// How the last step's QP was solved and how many solves it took (diagnostics).
    last_solve: (Option<QpPath>, u32),
}

impl Controller {
    /// A controller for `robot` with `settings` (one entry per human capsule).
    pub fn new(robot: Robot, settings: SafetySettings) -> Result<Self, ControllerError> {
        settings.validate()?;
        let n_human = settings.human_radius.len();
        let n_robot = robot.capsule_count();
        // Up to one reactive and one forward-looking row per pair (the criterion is tunable).
        let rows_per_pair = 2;
        let limit_rows = match robot.input_kind() {
            crate::robot::InputKind::Torque => 4 * robot.dof(),
            crate::robot::InputKind::Acceleration => 0,
        };
        let max_rows = n_robot * n_human * rows_per_pair + limit_rows;
        let qp = SafeControlQp::new(robot.dof(), max_rows, QpSettings::default())
            .map_err(|e| ControllerError::Qp(e.to_string()))?;
        let predictor = Self::make_predictor(n_human, &settings)?;
        let empty = RobotCapsuleState {
            capsule: Capsule::sphere(Vec3::zeros(), 0.0),
            motion: SegmentMotion::default(),
            jac_a: PointJacobian::zeros(),
            jac_b: PointJacobian::zeros(),
            bias_a: Vec3::zeros(),
            bias_b: Vec3::zeros(),
        };
        let placeholder = capsule_distance(&empty.capsule, &empty.capsule);
        Ok(Self {
            robot_state: vec![empty; n_robot],
            human: vec![SegmentMotion::default(); n_human],
            contacts: vec![placeholder; n_robot * n_human],
            lower_bounds: vec![0.0; n_robot * n_human],
            robot_accel: vec![0.0; n_robot],
            robot_speed: vec![0.0; n_robot],
            human_speed: vec![0.0; n_human],
            human_history: HumanHistory::new(n_human),
            candidate: vec![false; n_robot * n_human],
            positions: vec![Vec3::zeros(); 2 * n_human],
            rows: Vec::with_capacity(max_rows),
            safety_rhs: Vec::with_capacity(max_rows),
            last_invalid: None,
            outputs: ControllerOutputs::default(),
            last_solve: (None, 0),
            robot,
            settings,
            qp,
            predictor,
        })
    }

    fn make_predictor(
        n_human: usize,
        settings: &SafetySettings,
    ) -> Result<HumanPredictor, ControllerError> {
        let predictor_settings = PredictorSettings::default().dt(settings.dt);
        HumanPredictor::new(2 * n_human, predictor_settings)
            .map_err(|e| ControllerError::Predictor(e.to_string()))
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
        if settings.dt != self.settings.dt {
            self.predictor = Self::make_predictor(self.human.len(), &settings)?;
        }
        self.settings = settings;
        Ok(())
    }

    /// The online human motion predictor.
    pub fn predictor(&self) -> &HumanPredictor {
        &self.predictor
    }

    /// Why the last step answered status 4, if it did.
    pub fn last_invalid_input(&self) -> Option<InvalidInput> {
        self.last_invalid
    }

    /// How the last step's QP was solved (`None`: no QP, e.g. a safe stop) and how many solves
    /// the margin relaxation took.
    pub fn last_solve(&self) -> (Option<QpPath>, u32) {
        self.last_solve
    }

    /// The outputs of the last step.
    pub fn outputs(&self) -> &ControllerOutputs {
        &self.outputs
    }

    /// Forget the motion history (back to the state after construction).
    pub fn reset(&mut self) {
        self.predictor.reset();
        self.human_history = HumanHistory::new(self.human.len());
        self.last_invalid = None;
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
        if state.human_history.velocity.len() != self.human.len() {
            return Err(ControllerError::State(
                "saved human history has the wrong size".into(),
            ));
        }
        self.predictor = state.predictor;
        self.human_history = state.human_history;
        Ok(())
    }

    /// Commit a sample: feed the human positions to the predictor (called once per step).
    pub fn commit(&mut self, inputs: &ControllerInputs) {
        if self.validate(inputs).is_err() {
            return;
        }
        for (j, h) in inputs.human.iter().enumerate() {
            self.positions[2 * j] = h.a;
            self.positions[2 * j + 1] = h.b;
        }
        // A rejected sample only means a gap in the history; the step itself stays valid.
        let _ = self.predictor.update(&self.positions);
        self.human_history.record(&self.human, self.settings.dt);
    }

    /// Critical-pair search: forward kinematics and all capsule distances. Returns the 0-based
    /// (robot, human) capsule indices of the pair with the smallest `d / dmin`, and its `d`.
    pub fn critical_pair(&mut self, inputs: &ControllerInputs) -> Option<(usize, usize, f64)> {
        self.prepare(inputs)?;
        self.argmin_normalized()
            .map(|(i, j)| (i, j, self.contacts[i * self.human.len() + j].distance))
    }

    /// Control map, robot and human motion and the pair distances of a step; `None` when the
    /// mass matrix is singular.
    fn prepare(&mut self, inputs: &ControllerInputs) -> Option<ControlMap> {
        let kin = self.robot.forward_kinematics(&inputs.q);
        let map = ControlMap::new(&self.robot, &inputs.q, &inputs.dq)?;
        let ddq_ref = map.a * inputs.u_ref + map.b;
        self.update_robot(&kin, &inputs.dq, &ddq_ref);
        self.update_human(inputs);
        self.update_contacts();
        Some(map)
    }

    /// One safety step: the minimally modified safe control for these inputs.
    pub fn step(&mut self, inputs: &ControllerInputs) -> ControllerOutputs {
        self.outputs = match self.validate(inputs) {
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
        let Some(map) = self.prepare(inputs) else {
            return self.safe_stop(inputs, Status::NoFeasible);
        };
        let mut out = ControllerOutputs {
            u: inputs.u_ref,
            ..ControllerOutputs::default()
        };
        let critical = self.argmin_normalized();
        self.rows.clear();
        self.safety_rhs.clear();
        if let Some((ci, cj)) = critical {
            self.push_safety_rows(inputs, &map, (ci, cj), &mut out);
        }
        let n_safety = self.rows.len();
        let (mut lo, mut hi) = limits::input_box(&self.robot);
        let dt = self.settings.dt;
        let mut relaxed = match self.robot.input_kind() {
            crate::robot::InputKind::Acceleration => limits::tighten_box_by_joint_limits(
                &self.robot,
                &inputs.q,
                &inputs.dq,
                dt,
                &mut lo,
                &mut hi,
            ),
            crate::robot::InputKind::Torque => {
                limits::push_joint_limit_rows(
                    &self.robot,
                    &inputs.q,
                    &inputs.dq,
                    dt,
                    &map,
                    &mut self.rows,
                );
                false
            }
        };
        let q_weight = self.weight(&inputs.q);
        let terms = QpTerms {
            weight: &q_weight,
            u_ref: &inputs.u_ref,
            lo: &lo,
            hi: &hi,
        };
        match self.solve_relaxing(terms, n_safety) {
            Some((u, relaxation)) => {
                relaxed |= relaxation;
                out.u = u;
                out.active = (0..self.robot.dof()).any(|j| u[j] != inputs.u_ref[j]);
                out.status = match (out.active, relaxed) {
                    (false, _) => Status::PassThrough,
                    (true, false) => Status::Modified,
                    (true, true) => Status::Relaxed,
                };
                out
            }
            None => {
                let mut stop = self.safe_stop(inputs, Status::NoFeasible);
                (stop.phi, stop.d, stop.d_dot) = (out.phi, out.d, out.d_dot);
                (stop.critical_robot, stop.critical_human) =
                    (out.critical_robot, out.critical_human);
                stop
            }
        }
    }

    /// QP weight: `M(q)` for torque input (the Hessian of the baseline's cost), else `I`.
    fn weight(&self, q: &JointVector) -> JointMatrix {
        let mut w = JointMatrix::identity();
        // Only a torque robot has a mass matrix; asking an acceleration robot for one would
        // build an error (and allocate) every step.
        if self.robot.input_kind() == crate::robot::InputKind::Torque {
            if let Ok(m) = self.robot.mass_matrix(q) {
                let n = self.robot.dof();
                w.view_mut((0, 0), (n, n))
                    .copy_from(&m.view((0, 0), (n, n)));
            }
        }
        w
    }

    /// Solve with the full margin first (status 1), then relax it level by level (status 2):
    /// reactive rows ask `phi' <= -eta / 2^L`, forward-looking rows `phi(t + dt) <= rho_L phi`
    /// with `rho_L = 1 - 2^-L` (a pair already inside the unsafe set must still get better),
    /// and last only that no pair gets worse. Each row takes the strictest of these, from the
    /// current level on, that some input in the box meets, so one pair the robot cannot help
    /// does not relax the others. Where the rows still contradict each other, the critical
    /// pair's rows alone (the single constraint of the paper). Joint limits are never dropped:
    /// a drive cannot exceed them. `None`: brake (status 3).
    fn solve_relaxing(&mut self, terms: QpTerms, n_safety: usize) -> Option<(JointVector, bool)> {
        self.last_solve = (None, 0);
        if let Some(found) = self.relaxation_ladder(terms, n_safety) {
            return Some(found);
        }
        let kept = self.keep_closest_pair_rows(n_safety);
        self.relaxation_ladder(terms, kept).map(|(u, _)| (u, true))
    }

    /// The levels of [`Self::solve_relaxing`] over the first `n_safety` rows.
    fn relaxation_ladder(
        &mut self,
        terms: QpTerms,
        n_safety: usize,
    ) -> Option<(JointVector, bool)> {
        // Joint-limit rows (after the safety rows) are fixed: if no input in the box meets
        // one, no level helps.
        if self.rows[n_safety..]
            .iter()
            .any(|r| lowest_in_box(r, terms.lo, terms.hi) > r.b)
        {
            return None;
        }
        let closest = self.closest_closeness(n_safety);
        // The closest pair beyond help is held to the least growth the box allows, a corner of
        // the box that leaves no room for other rows: go straight to that pair alone.
        let mut closest_hopeless = false;
        let mut others = false;
        for r in 0..n_safety {
            let is_closest = self.safety_rhs[r].closeness <= closest;
            closest_hopeless |= is_closest && self.beyond_help(r, terms);
            others |= !is_closest;
        }
        if closest_hopeless && others {
            return None;
        }
        // Feasibility only grows with the level: strict first, then "no worse", then bisect
        // for the strictest level in between, so contradictory rows cost two solves, not six.
        if let Some(found) = self.solve_level(terms, n_safety, 0, closest) {
            return Some(found);
        }
        let mut best = self.solve_level(terms, n_safety, self.no_worse_level(), closest)?;
        let (mut infeasible, mut feasible) = (0, self.no_worse_level());
        while feasible - infeasible > 1 {
            let mid = (infeasible + feasible) / 2;
            match self.solve_level(terms, n_safety, mid, closest) {
                Some(found) => (best, feasible) = (found, mid),
                None => infeasible = mid,
            }
        }
        Some(best)
    }

    /// One solve with every safety row at its strictest reachable level from `level` on.
    fn solve_level(
        &mut self,
        terms: QpTerms,
        n_safety: usize,
        level: i32,
        closest: f64,
    ) -> Option<(JointVector, bool)> {
        let mut relaxed = level > 0;
        for r in 0..n_safety {
            let (b, row_relaxed) = self.row_bound(r, level, terms, closest);
            self.rows[r].b = b;
            relaxed |= row_relaxed;
        }
        self.solve_rows(terms, relaxed)
    }

    /// Whether no input in the box keeps the pair of safety row `r` from getting worse.
    fn beyond_help(&self, r: usize, terms: QpTerms) -> bool {
        lowest_in_box(&self.rows[r], terms.lo, terms.hi)
            > self.level_bound(r, self.no_worse_level())
    }

    /// The last relaxation level: no pair gets worse.
    fn no_worse_level(&self) -> i32 {
        self.settings.eta_relaxations as i32 + 1
    }

    /// Right-hand side of safety row `r` at relaxation `level`.
    fn level_bound(&self, r: usize, level: i32) -> f64 {
        let (eta, dt) = (self.settings.eta, self.settings.dt);
        let no_worse = level >= self.no_worse_level();
        let margin = if no_worse {
            0.0
        } else {
            eta * 0.5f64.powi(level)
        };
        let rho = if no_worse {
            1.0
        } else {
            1.0 - 0.5f64.powi(level)
        };
        match self.safety_rhs[r].row {
            SafetyRow::Reactive { rate_offset } => -rate_offset - margin,
            SafetyRow::Forward { phi, rate_offset } => {
                let target = if level == 0 { 0.0 } else { rho * phi.max(0.0) };
                (target - phi) / dt - rate_offset - margin
            }
        }
    }

    /// Right-hand side of safety row `r`: the strictest level from `level` on that some input
    /// in the box meets, and whether that is a relaxation. Where even "no worse" is out of
    /// reach, the pair closest to the human (`closeness <= closest`) asks the least growth of
    /// phi the box allows; any other pair only that the modification not make it worse than
    /// `u_ref` would.
    fn row_bound(&self, r: usize, level: i32, terms: QpTerms, closest: f64) -> (f64, bool) {
        let row = &self.rows[r];
        let lowest = lowest_in_box(row, terms.lo, terms.hi);
        for l in level..=self.no_worse_level() {
            let b = self.level_bound(r, l);
            if lowest <= b {
                return (b, l > 0);
            }
        }
        let least = if self.safety_rhs[r].closeness <= closest {
            lowest
        } else {
            row.a.dot(terms.u_ref).max(lowest)
        };
        (least + BEST_EFFORT_SLACK, true)
    }

    /// Keeps only the safety rows of the closest pair (moved to the front, joint-limit rows
    /// after them); returns how many there are.
    fn keep_closest_pair_rows(&mut self, n_safety: usize) -> usize {
        let closest = self.closest_closeness(n_safety);
        let mut kept = 0;
        for r in 0..n_safety {
            if self.safety_rhs[r].closeness <= closest {
                self.rows.swap(kept, r);
                self.safety_rhs.swap(kept, r);
                kept += 1;
            }
        }
        self.rows.drain(kept..n_safety);
        self.safety_rhs.truncate(kept);
        kept
    }

    /// The smallest `closeness` among the first `n_safety` safety rows.
    fn closest_closeness(&self, n_safety: usize) -> f64 {
        self.safety_rhs[..n_safety]
            .iter()
            .map(|r| r.closeness)
            .fold(f64::INFINITY, f64::min)
    }

    /// One QP solve of the current rows; counts the solve.
    fn solve_rows(&mut self, terms: QpTerms, relaxed: bool) -> Option<(JointVector, bool)> {
        self.last_solve.1 += 1;
        let solution = self
            .qp
            .solve(terms.weight, terms.u_ref, &self.rows, terms.lo, terms.hi)
            .ok()?;
        self.last_solve.0 = Some(solution.path);
        Some((solution.u, relaxed))
    }

    fn safe_stop(&mut self, inputs: &ControllerInputs, status: Status) -> ControllerOutputs {
        let u = limits::brake(
            &self.robot,
            &inputs.q,
            &inputs.dq,
            self.settings.dt,
            &mut self.qp,
        );
        let dmin = (0..self.human.len())
            .map(|j| self.settings.capsule_dmin(j))
            .fold(0.0, f64::max);
        ControllerOutputs {
            u,
            // No NaN reaches an output: report the index as at contact.
            phi: dmin * dmin * (1.0 + self.settings.gamma),
            d: 0.0,
            d_dot: 0.0,
            active: true,
            critical_robot: 0,
            critical_human: 0,
            status,
        }
    }

    /// World capsules of the robot, their endpoint velocities, Jacobians and bias accelerations
    /// (`J' dq`), and a bound on their endpoint accelerations under the baseline control.
    fn update_robot(&mut self, kin: &Kinematics, dq: &JointVector, ddq_ref: &JointVector) {
        for i in 0..self.robot_state.len() {
            let capsule = self.robot.capsule_world(kin, i);
            let link = self.robot.capsule(i).link;
            let state = &mut self.robot_state[i];
            let (a, b) = (capsule.segment.a, capsule.segment.b);
            state.capsule = capsule;
            state.jac_a = self.robot.point_jacobian(kin, link, &a);
            state.jac_b = self.robot.point_jacobian(kin, link, &b);
            state.bias_a = self.robot.point_jacobian_dot(kin, dq, link, &a) * dq;
            state.bias_b = self.robot.point_jacobian_dot(kin, dq, link, &b) * dq;
            state.motion = SegmentMotion {
                a,
                b,
                va: state.jac_a * dq,
                vb: state.jac_b * dq,
            };
            self.robot_speed[i] = state.motion.va.norm().max(state.motion.vb.norm());
            let accel_a = state.bias_a + state.jac_a * ddq_ref;
            let accel_b = state.bias_b + state.jac_b * ddq_ref;
            self.robot_accel[i] = accel_a.norm().max(accel_b.norm());
        }
    }

    fn update_human(&mut self, inputs: &ControllerInputs) {
        let estimated = self.settings.velocity_source == VelocitySource::Estimated;
        for (j, h) in inputs.human.iter().enumerate() {
            let (va, vb) = if estimated {
                (
                    self.predictor.velocity(2 * j),
                    self.predictor.velocity(2 * j + 1),
                )
            } else {
                (h.va, h.vb)
            };
            self.human[j] = SegmentMotion {
                a: h.a,
                b: h.b,
                va,
                vb,
            };
            let mut speed = va.norm().max(vb.norm());
            if estimated {
                // Largest deviation inside the confidence ellipsoid: scale * sqrt(largest
                // eigenvalue), bounded by the trace.
                let scale = HumanPredictor::confidence_scale(0.5 * self.settings.epsilon);
                let spread = |p: usize| {
                    self.predictor
                        .velocity_covariance(p)
                        .trace()
                        .max(0.0)
                        .sqrt()
                };
                speed += scale * spread(2 * j).max(spread(2 * j + 1));
            }
            self.human_speed[j] = speed;
        }
    }

    /// Exact distances of every pair that can be critical or within the band; the others, proven
    /// far by their bounding spheres, get an infinite distance.
    fn update_contacts(&mut self) {
        let n_human = self.human.len();
        let spheres = |c: &Capsule| {
            let (a, b) = (c.segment.a, c.segment.b);
            ((a + b) * 0.5, (b - a).norm() * 0.5 + c.radius)
        };
        let human_capsule =
            |j: usize, h: &SegmentMotion| Capsule::new(h.a, h.b, self.settings.human_radius[j]);
        // Lower bounds first, and the exact distance of the pair with the smallest one.
        let mut first = (0, f64::INFINITY);
        for (i, r) in self.robot_state.iter().enumerate() {
            let (ci, ri) = spheres(&r.capsule);
            for (j, h) in self.human.iter().enumerate() {
                let (cj, rj) = spheres(&human_capsule(j, h));
                let k = i * n_human + j;
                self.lower_bounds[k] = (ci - cj).norm() - ri - rj;
                let ratio = self.lower_bounds[k] / self.settings.capsule_dmin(j);
                if ratio < first.1 {
                    first = (k, ratio);
                }
            }
        }
        let exact = |this: &Self, k: usize| {
            let (i, j) = (k / n_human, k % n_human);
            capsule_distance(
                &this.robot_state[i].capsule,
                &human_capsule(j, &this.human[j]),
            )
        };
        let seed = exact(self, first.0);
        let seed_j = first.0 % n_human;
        let ratio_bound = seed.distance / self.settings.capsule_dmin(seed_j);
        let margin_bound =
            seed.distance - self.settings.capsule_dmin(seed_j) + self.settings.pair_band;
        for k in 0..self.contacts.len() {
            let (i, j) = (k / n_human, k % n_human);
            let dmin = self.settings.capsule_dmin(j);
            let lb = self.lower_bounds[k];
            let near = lb / dmin <= ratio_bound || lb - dmin <= margin_bound;
            let closing = self.robot_speed[i] + self.human_speed[j];
            self.candidate[k] = near
                || self.phi_could_reach_zero(
                    lb,
                    closing,
                    self.robot_accel[i] + self.human_history.peak_acceleration(j),
                    j,
                );
            self.contacts[k] = if k == first.0 {
                seed
            } else if self.candidate[k] {
                exact(self, k)
            } else {
                CapsuleContact {
                    distance: f64::INFINITY,
                    ..seed
                }
            };
        }
    }

    /// Whether phi of a pair at least `lower_bound` apart (m), closing at most at
    /// `closing_speed` (m/s) with the robot side accelerating at most at `robot_accel` (m/s^2),
    /// could be `>= 0` now or one sample ahead (the human holds its velocity, as in eq. 9).
    fn phi_could_reach_zero(
        &self,
        lower_bound: f64,
        closing_speed: f64,
        robot_accel: f64,
        j: usize,
    ) -> bool {
        let dt = self.settings.dt;
        let nearest = lower_bound - closing_speed * dt - 0.5 * robot_accel * dt * dt;
        if nearest <= NEAR_PAIR_FLOOR {
            return true;
        }
        // The rate of d' also holds the turning of the witness direction, at most v^2 / L.
        let turning = closing_speed * closing_speed / nearest;
        let speed = closing_speed + (robot_accel + turning) * dt;
        let dmin = self.settings.capsule_dmin(j);
        let index = self
            .settings
            .index
            .evaluate(nearest, -speed, dmin, self.settings.gamma);
        index.phi >= 0.0
    }

    /// The pair with the smallest `d / dmin` (eq. 6).
    fn argmin_normalized(&self) -> Option<(usize, usize)> {
        let n_human = self.human.len();
        let mut best: Option<(usize, usize, f64)> = None;
        for (k, c) in self.contacts.iter().enumerate() {
            let j = k % n_human;
            let ratio = c.distance / self.settings.capsule_dmin(j);
            if best.is_none_or(|(_, _, r)| ratio < r) {
                best = Some((k / n_human, j, ratio));
            }
        }
        best.map(|(i, j, _)| (i, j))
    }

    /// Eq. (9) rows for every pair within the band of the critical pair that meets the
    /// criterion; fills the critical pair's outputs.
    fn push_safety_rows(
        &mut self,
        inputs: &ControllerInputs,
        map: &ControlMap,
        critical: (usize, usize),
        out: &mut ControllerOutputs,
    ) {
        let n_human = self.human.len();
        let (dt, criterion) = (self.settings.dt, self.settings.criterion);
        for i in 0..self.robot_state.len() {
            for j in 0..n_human {
                let is_critical = (i, j) == critical;
                if !is_critical && !self.candidate[i * n_human + j] {
                    continue;
                }
                let pair = self.pair_constraint(i, j, map);
                let closeness =
                    self.contacts[i * n_human + j].distance / self.settings.capsule_dmin(j);
                if is_critical {
                    let contact = &self.contacts[i * n_human + j];
                    out.phi = pair.phi;
                    out.d = contact.distance;
                    out.d_dot = distance_dot(contact, &self.robot_state[i].motion, &self.human[j]);
                    out.critical_robot = i as u32 + 1;
                    out.critical_human = j as u32 + 1;
                }
                let [dev_phi, dev_rate, dev_next] = pair.uncertainty;
                if criterion.reactive() && pair.phi + dev_phi >= 0.0 {
                    // phi' = c + a u <= -eta in the worst case
                    let rate_offset = pair.rate_offset + dev_rate;
                    let row = SafetyRow::Reactive { rate_offset };
                    self.push_row(pair.rate_gain, SafetyRequest { row, closeness });
                }
                let next = pair.phi + dt * (pair.rate_offset + pair.rate_gain.dot(&inputs.u_ref));
                if criterion.forward() && next + dev_next >= 0.0 {
                    // phi + dt (c + a u) <= -eta dt in the worst case
                    let (phi, rate_offset) = (pair.phi + dev_next, pair.rate_offset);
                    let row = SafetyRow::Forward { phi, rate_offset };
                    self.push_row(pair.rate_gain, SafetyRequest { row, closeness });
                }
            }
        }
    }

    fn push_row(&mut self, a: JointVector, request: SafetyRequest) {
        self.rows.push(LinearConstraint { a, b: 0.0 });
        self.safety_rhs.push(request);
    }

    /// `phi` of pair (i, j) and the affine rate `phi' = c + a^T u` (eq. 9).
    fn pair_constraint(&self, i: usize, j: usize, map: &ControlMap) -> PairConstraint {
        let contact = &self.contacts[i * self.human.len() + j];
        let robot = &self.robot_state[i];
        let human = &self.human[j];
        let dmin = self.settings.capsule_dmin(j);
        let index = self.settings.index;
        let value = index.evaluate(
            contact.distance,
            distance_dot(contact, &robot.motion, human),
            dmin,
            self.settings.gamma,
        );
        let rate_offset = self.rate_offset(contact, robot, human, map, j);
        // u enters through -n . J_c q'' with q'' = A u + b (b is in the offset).
        let jac_c = robot.jac_a * (1.0 - contact.s) + robot.jac_b * contact.s;
        let gain: JointVector = map.a.transpose() * (jac_c.transpose() * contact.normal);
        let mut pair = PairConstraint {
            phi: value.phi,
            rate_offset,
            rate_gain: gain * -value.dphi_ddot,
            uncertainty: [0.0; 3],
        };
        if self.settings.velocity_source == VelocitySource::Estimated {
            pair.uncertainty =
                self.velocity_uncertainty(j, contact, robot, human, map, value.dphi_ddot);
        }
        pair
    }

    /// The part of `phi'` that does not depend on `u`.
    fn rate_offset(
        &self,
        contact: &CapsuleContact,
        robot: &RobotCapsuleState,
        human: &SegmentMotion,
        map: &ControlMap,
        j: usize,
    ) -> f64 {
        let dmin = self.settings.capsule_dmin(j);
        let drift_a = robot.bias_a + robot.jac_a * map.b;
        let drift_b = robot.bias_b + robot.jac_b * map.b;
        let robot_dir = SegmentDirection {
            rho_a: robot.motion.va,
            rho_b: robot.motion.vb,
            alpha_a: drift_a,
            alpha_b: drift_b,
        };
        // Human accelerations: the change of the velocities over the last sample.
        let [alpha_a, alpha_b] = self.human_history.acceleration(j);
        let human_dir = SegmentDirection {
            rho_a: human.va,
            rho_b: human.vb,
            alpha_a,
            alpha_b,
        };
        let rate = pair_rate(contact, &robot.motion, human, &robot_dir, &human_dir);
        let d_dot = distance_dot(contact, &robot.motion, human);
        let value =
            self.settings
                .index
                .evaluate(contact.distance, d_dot, dmin, self.settings.gamma);
        value.dphi_dd * rate.d + value.dphi_ddot * rate.d_dot
    }

    /// Worst-case increase of phi, of its rate and of the one-step prediction over the
    /// predictor's confidence set of the two endpoint velocities of human capsule `j` (Safe
    /// Exploration): each linear in the velocities, so the worst case is closed form.
    fn velocity_uncertainty(
        &self,
        j: usize,
        contact: &CapsuleContact,
        robot: &RobotCapsuleState,
        human: &SegmentMotion,
        map: &ControlMap,
        dphi_ddot: f64,
    ) -> [f64; 3] {
        let mut grad_rate = [Vec3::zeros(); 2];
        for (e, g) in grad_rate.iter_mut().enumerate() {
            for k in 0..3 {
                let probe = |h: f64| {
                    let mut moved = *human;
                    if e == 0 {
                        moved.va[k] += h;
                    } else {
                        moved.vb[k] += h;
                    }
                    self.rate_offset(contact, robot, &moved, map, j)
                };
                g[k] = (probe(VELOCITY_PROBE) - probe(-VELOCITY_PROBE)) / (2.0 * VELOCITY_PROBE);
            }
        }
        let grad_phi = [
            contact.normal * (dphi_ddot * (1.0 - contact.t)),
            contact.normal * (dphi_ddot * contact.t),
        ];
        let eps = 0.5 * self.settings.epsilon;
        let dt = self.settings.dt;
        let deviation = |g: [Vec3; 2]| -> f64 {
            (0..2)
                .map(|e| {
                    let point = 2 * j + e;
                    let v = self.predictor.velocity(point);
                    self.predictor.worst_case_linear(point, &g[e], eps) - g[e].dot(&v)
                })
                .sum()
        };
        let next = [
            grad_phi[0] + grad_rate[0] * dt,
            grad_phi[1] + grad_rate[1] * dt,
        ];
        [deviation(grad_phi), deviation(grad_rate), deviation(next)]
    }

    /// First bad input, if any.
    fn validate(&self, inputs: &ControllerInputs) -> Result<(), InvalidInput> {
        let n = self.robot.dof();
        let (q_min, q_max, dq_max) = (self.robot.q_min(), self.robot.q_max(), self.robot.dq_max());
        let bad = |signal, index, value, why| {
            Err(InvalidInput {
                signal,
                index,
                value,
                why,
            })
        };
        for j in 0..n {
            let (q, dq, u) = (inputs.q[j], inputs.dq[j], inputs.u_ref[j]);
            if !q.is_finite() {
                return bad(Signal::Q, j, q, "not a finite number");
            }
            if q < q_min[j] - JOINT_RANGE_SLACK || q > q_max[j] + JOINT_RANGE_SLACK {
                return bad(Signal::Q, j, q, "more than pi beyond the joint limit");
            }
            if !dq.is_finite() {
                return bad(Signal::Dq, j, dq, "not a finite number");
            }
            if dq.abs() > JOINT_SPEED_FACTOR * dq_max[j] {
                return bad(
                    Signal::Dq,
                    j,
                    dq,
                    "more than 10 times the joint speed limit",
                );
            }
            if !u.is_finite() {
                return bad(Signal::URef, j, u, "not a finite number");
            }
        }
        if inputs.human.len() != self.human.len() {
            return bad(
                Signal::HumanA,
                inputs.human.len(),
                f64::NAN,
                "wrong number of human capsules",
            );
        }
        for (i, h) in inputs.human.iter().enumerate() {
            let r = self.settings.human_radius[i];
            if !(r.is_finite() && r >= 0.0) {
                return bad(Signal::HumanRadius, i, r, "radius must be finite and >= 0");
            }
            check_human_point(Signal::HumanA, i, &h.a, HUMAN_POSITION_LIMIT)?;
            check_human_point(Signal::HumanB, i, &h.b, HUMAN_POSITION_LIMIT)?;
            check_human_point(Signal::HumanVa, i, &h.va, HUMAN_SPEED_LIMIT)?;
            check_human_point(Signal::HumanVb, i, &h.vb, HUMAN_SPEED_LIMIT)?;
        }
        Ok(())
    }
}

/// The least `a^T u` over the box `[lo, hi]` (at a vertex).
fn lowest_in_box(row: &LinearConstraint, lo: &JointVector, hi: &JointVector) -> f64 {
    (0..MAX_DOF)
        .map(|j| (row.a[j] * lo[j]).min(row.a[j] * hi[j]))
        .sum()
}

fn check_human_point(
    signal: Signal,
    index: usize,
    v: &Vec3,
    limit: f64,
) -> Result<(), InvalidInput> {
    if let Some(&x) = v.iter().find(|x| !x.is_finite()) {
        return Err(InvalidInput {
            signal,
            index,
            value: x,
            why: "not a finite number",
        });
    }
    if v.norm() > limit {
        let why = if limit == HUMAN_SPEED_LIMIT {
            "faster than 15 m/s: not a human"
        } else {
            "farther than 1 km from the origin"
        };
        return Err(InvalidInput {
            signal,
            index,
            value: v.norm(),
            why,
        });
    }
    Ok(())
}
