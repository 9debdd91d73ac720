//! Baseline (efficiency) controller `Baseline_<robot>`: what the robot would do without the
//! safety controller.
//!
//! Torque robots (planar2): computed-torque PD to a settle point, with a new goal from a
//! deterministic sequence when the old one is reached (the paper's case A).
//! Acceleration robots (m16ib): feedback plus feedforward tracking of a horizontal circle of the
//! tool point, converted once at initialization into a joint trajectory by damped-least-squares
//! inverse kinematics (the paper's case B).

use std::ops::Range;

use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

use super::state::{self, f64_bits, Values};
use super::variables::{Causality, ScalarType, Variability, Variable, VariableTable};
use super::{check_step, FmuConfig, FmuModel, LogCategory, ModelError, Phase};
use crate::geometry::Vec3;
use crate::robot::{InputKind, JointVector, Robot};

/// Value references shared by both strategies.
#[derive(Clone, Debug)]
struct CommonVrs {
    q: Range<u32>,
    dq: Range<u32>,
    u_ref: Range<u32>,
    kp: u32,
    kd: u32,
}

/// Value references of the goal-seeking (computed-torque) strategy.
#[derive(Clone, Debug)]
struct GoalVrs {
    goal: Range<u32>,
    goal_index: u32,
    goal_seed: u32,
    goal_tolerance: u32,
    speed_tolerance: u32,
}

/// Value references of the path-tracking strategy.
#[derive(Clone, Debug)]
struct PathVrs {
    q_d: Range<u32>,
    tracking_error: u32,
    center: Range<u32>,
    radius: u32,
    period: u32,
    lead_in: u32,
}

/// Which baseline the robot gets.
enum Strategy {
    /// Computed torque to a sequence of settle points.
    Goals(GoalVrs),
    /// Tracking of a Cartesian circle; the trajectory exists after initialization.
    Path(PathVrs, Option<JointTrajectory>),
}

/// Everything that changes while the controller runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct BaselineState {
    values: Values,
    /// Current time (s).
    #[serde(with = "f64_bits")]
    time: f64,
    /// Whether initialization has been left (the path trajectory exists).
    initialized: bool,
    /// Index of the committed goal (the output may already show the next one).
    goal_index: i32,
}

/// The baseline controller FMU model.
pub struct Baseline {
    robot: Robot,
    table: VariableTable,
    common: CommonVrs,
    strategy: Strategy,
    initial: BaselineState,
    state: BaselineState,
    /// Outputs are stale: inputs, parameters or time changed since the last evaluation.
    dirty: bool,
    log: Vec<(LogCategory, String)>,
}

impl Baseline {
    /// Baseline of `robot`: goal seeking for torque input, path tracking for acceleration input.
    pub fn new(robot: Robot) -> Self {
        let n = robot.dof();
        let mut t = VariableTable::new();
        let common = common_table(&mut t, &robot);
        let strategy = match robot.input_kind() {
            InputKind::Torque => Strategy::Goals(goal_table(&mut t, &robot, &common)),
            InputKind::Acceleration => Strategy::Path(path_table(&mut t, n, &common), None),
        };
        let initial = BaselineState {
            values: Values::from_starts(&t),
            time: 0.0,
            initialized: false,
            goal_index: 0,
        };
        Baseline {
            robot,
            table: t,
            common,
            strategy,
            state: initial.clone(),
            initial,
            dirty: true,
            log: Vec::new(),
        }
    }

    fn joint_vector(&self, vrs: &Range<u32>) -> JointVector {
        let mut v = JointVector::zeros();
        self.state.values.read_reals(vrs, v.as_mut_slice());
        v
    }

    fn real(&self, vr: u32) -> f64 {
        self.state.values.reals[vr as usize]
    }

    /// Recompute the outputs from the inputs at the current time, if anything changed.
    fn evaluate(&mut self) -> Result<(), ModelError> {
        if !self.dirty {
            return Ok(());
        }
        match &self.strategy {
            Strategy::Goals(vrs) => self.evaluate_goals(&vrs.clone())?,
            Strategy::Path(vrs, _) => self.evaluate_path(&vrs.clone()),
        }
        self.dirty = false;
        Ok(())
    }

    /// The goal the controller aims at now: the committed one, or the next if it is reached.
    fn active_goal_index(&self, vrs: &GoalVrs, q: &JointVector, dq: &JointVector) -> i32 {
        let index = self.state.goal_index;
        let goal = goal_point(&self.robot, self.seed(vrs), index);
        let tol_q = self.real(vrs.goal_tolerance);
        let tol_dq = self.real(vrs.speed_tolerance);
        let n = self.robot.dof();
        let reached = (0..n).all(|j| (q[j] - goal[j]).abs() < tol_q && dq[j].abs() < tol_dq);
        if reached {
            index + 1
        } else {
            index
        }
    }

    fn seed(&self, vrs: &GoalVrs) -> i32 {
        self.state.values.integers[vrs.goal_seed as usize]
    }

    fn evaluate_goals(&mut self, vrs: &GoalVrs) -> Result<(), ModelError> {
        let n = self.robot.dof();
        let q = self.joint_vector(&self.common.q);
        let dq = self.joint_vector(&self.common.dq);
        let index = self.active_goal_index(vrs, &q, &dq);
        let goal = goal_point(&self.robot, self.seed(vrs), index);
        let (kp, kd) = (self.real(self.common.kp), self.real(self.common.kd));
        let dq_max = self.robot.dq_max();
        let mut accel = JointVector::zeros();
        for j in 0..n {
            let error = goal[j] - q[j];
            accel[j] = if kd > 0.0 {
                // Kp e - Kd dq, written as a speed loop so the commanded speed stays within the
                // joint speed limit far from the goal (identical to PD near it).
                let speed = (kp / kd * error).clamp(-dq_max[j], dq_max[j]);
                kd * (speed - dq[j])
            } else {
                kp * error
            };
        }
        let to_config = |e: crate::robot::RobotError| ModelError::Config(e.to_string());
        let mass = self.robot.mass_matrix(&q).map_err(to_config)?;
        let bias = self.robot.bias_forces(&q, &dq).map_err(to_config)?;
        let mut tau = mass * accel + bias;
        let u_max = self.robot.u_max();
        for j in 0..n {
            tau[j] = tau[j].clamp(-u_max[j], u_max[j]);
        }
        let values = &mut self.state.values;
        values.write_reals(&self.common.u_ref, &tau.as_slice()[..n]);
        values.write_reals(&vrs.goal, &goal.as_slice()[..n]);
        values.integers[vrs.goal_index as usize] = index;
        Ok(())
    }

    fn evaluate_path(&mut self, vrs: &PathVrs) {
        let n = self.robot.dof();
        let Strategy::Path(_, Some(trajectory)) = &self.strategy else {
            // Before initialization there is no trajectory: hold still at the inputs.
            let q = self.joint_vector(&self.common.q);
            let values = &mut self.state.values;
            values.write_reals(&self.common.u_ref, &[0.0; crate::robot::MAX_DOF][..n]);
            values.write_reals(&vrs.q_d, &q.as_slice()[..n]);
            values.reals[vrs.tracking_error as usize] = 0.0;
            return;
        };
        let q = self.joint_vector(&self.common.q);
        let dq = self.joint_vector(&self.common.dq);
        let t = self.state.time;
        let (q_d, dq_d, ddq_d) = trajectory.sample(t);
        let (kp, kd) = (self.real(self.common.kp), self.real(self.common.kd));
        let u_max = self.robot.u_max();
        let mut u = ddq_d + (dq_d - dq) * kd + (q_d - q) * kp;
        for j in 0..n {
            u[j] = u[j].clamp(-u_max[j], u_max[j]);
        }
        let tool = self.robot.tool_point(&self.robot.forward_kinematics(&q));
        let error = (tool - trajectory.path.point(t)).norm();
        let values = &mut self.state.values;
        values.write_reals(&self.common.u_ref, &u.as_slice()[..n]);
        values.write_reals(&vrs.q_d, &q_d.as_slice()[..n]);
        values.reals[vrs.tracking_error as usize] = error;
    }

    /// Build the joint trajectory from the path parameters (at exit of initialization).
    fn build_trajectory(&mut self) -> Result<(), ModelError> {
        let Strategy::Path(vrs, _) = &self.strategy else {
            return Ok(());
        };
        let c = &vrs.center;
        let (trajectory, mismatch) = JointTrajectory::new(
            &self.robot,
            Vec3::new(
                self.real(c.start),
                self.real(c.start + 1),
                self.real(c.start + 2),
            ),
            self.real(vrs.radius),
            self.real(vrs.period),
            self.real(vrs.lead_in),
        )?;
        if mismatch > 1e-6 {
            self.log.push((
                LogCategory::Warning,
                format!("joint path is not periodic: {mismatch:.3e} rad jump after each loop"),
            ));
        }
        if let Strategy::Path(_, slot) = &mut self.strategy {
            *slot = Some(trajectory);
        }
        Ok(())
    }
}

/// Inputs q, dq, output u_ref and the gains, for every robot.
fn common_table(t: &mut VariableTable, robot: &Robot) -> CommonVrs {
    let n = robot.dof();
    // Gains: critically damped joint loops, natural frequency 3 rad/s (torque, 20 Hz goals) and
    // 4 rad/s (path tracking), both well inside the 20 Hz sampling.
    let (u_unit, u_what, kp_start, kd_start) = match robot.input_kind() {
        InputKind::Torque => ("N.m", "baseline torque of joint", 9.0, 6.0),
        InputKind::Acceleration => ("rad/s2", "baseline acceleration of joint", 16.0, 8.0),
    };
    let q = t.real_vector(
        "q",
        n,
        Causality::Input,
        "rad",
        "measured position of joint",
    );
    let dq = t.real_vector(
        "dq",
        n,
        Causality::Input,
        "rad/s",
        "measured speed of joint",
    );
    let u_ref = t.real_vector("u_ref", n, Causality::Output, u_unit, u_what);
    match robot.input_kind() {
        // Computed torque couples the joints through M(q) and N(q, dq).
        InputKind::Torque => {
            t.set_depends_on(ScalarType::Real, u_ref.clone(), &[q.clone(), dq.clone()]);
        }
        // Independent joint loops: u_ref[j] depends on q[j] and dq[j] only.
        InputKind::Acceleration => {
            for j in 0..n as u32 {
                let own = |r: &Range<u32>| r.start + j..r.start + j + 1;
                t.set_depends_on(ScalarType::Real, own(&u_ref), &[own(&q), own(&dq)]);
            }
        }
    }
    let kp = tunable_gain(
        t,
        "Kp",
        "1/s2",
        "proportional gain of the joint loop",
        kp_start,
    );
    let kd = tunable_gain(
        t,
        "Kd",
        "1/s",
        "derivative gain of the joint loop",
        kd_start,
    );
    CommonVrs {
        q,
        dq,
        u_ref,
        kp,
        kd,
    }
}

/// A non-negative tunable Real parameter.
fn tunable_gain(
    t: &mut VariableTable,
    name: &str,
    unit: &'static str,
    what: &str,
    start: f64,
) -> u32 {
    let vr = t.real(name, Causality::Parameter, unit, what);
    t.set_real_starts(vr..vr + 1, &[start]);
    t.set_variability(ScalarType::Real, vr..vr + 1, Variability::Tunable);
    t.set_bounds(ScalarType::Real, vr..vr + 1, &[(0.0, f64::INFINITY)]);
    vr
}

/// A fixed Real parameter with a start value and bounds.
fn fixed_real(
    t: &mut VariableTable,
    name: &str,
    unit: &'static str,
    what: &str,
    start: f64,
    bounds: (f64, f64),
) -> u32 {
    let vr = t.real(name, Causality::Parameter, unit, what);
    t.set_real_starts(vr..vr + 1, &[start]);
    t.set_bounds(ScalarType::Real, vr..vr + 1, &[bounds]);
    vr
}

/// Goal outputs and parameters of the computed-torque baseline.
fn goal_table(t: &mut VariableTable, robot: &Robot, common: &CommonVrs) -> GoalVrs {
    let n = robot.dof();
    let goal = t.real_vector(
        "goal",
        n,
        Causality::Output,
        "rad",
        "current goal position of joint",
    );
    t.set_variability(ScalarType::Real, goal.clone(), Variability::Discrete);
    // The goal switches as soon as the measured state reaches the old one.
    let inputs = [common.q.clone(), common.dq.clone()];
    t.set_depends_on(ScalarType::Real, goal.clone(), &inputs);
    let goal_index = t.integer(
        "goal_index",
        Causality::Output,
        (0, i32::MAX),
        "index of the current goal in the goal sequence (0-based)",
    );
    t.set_depends_on(ScalarType::Integer, goal_index..goal_index + 1, &inputs);
    let goal_seed = t.integer(
        "goal_seed",
        Causality::Parameter,
        (i32::MIN, i32::MAX),
        "seed of the deterministic goal sequence",
    );
    t.set_integer_start(goal_seed, 1);
    let goal_tolerance = fixed_real(
        t,
        "goal_tolerance",
        "rad",
        "a goal is reached when every joint is this close to it",
        0.02,
        (0.0, f64::INFINITY),
    );
    let speed_tolerance = fixed_real(
        t,
        "speed_tolerance",
        "rad/s",
        "and every joint is slower than this",
        0.05,
        (0.0, f64::INFINITY),
    );
    GoalVrs {
        goal,
        goal_index,
        goal_seed,
        goal_tolerance,
        speed_tolerance,
    }
}

/// Path outputs and parameters of the tracking baseline.
fn path_table(t: &mut VariableTable, n: usize, common: &CommonVrs) -> PathVrs {
    let q_d = t.real_vector(
        "q_d",
        n,
        Causality::Output,
        "rad",
        "desired position of joint",
    );
    let tracking_error = t.real(
        "tracking_error",
        Causality::Output,
        "m",
        "distance of the tool point from the desired path point",
    );
    let error_vr = tracking_error..tracking_error + 1;
    t.set_depends_on(ScalarType::Real, error_vr, std::slice::from_ref(&common.q));
    let axis = ["x", "y", "z"];
    let center = t.real_vector_with("path_center", 3, Causality::Parameter, "m", |k| {
        format!(
            "{} coordinate of the centre of the tool circle (world frame)",
            axis[k - 1]
        )
    });
    t.set_real_starts(center.clone(), &DEFAULT_PATH_CENTER);
    let radius = fixed_real(
        t,
        "path_radius",
        "m",
        "radius of the horizontal tool circle",
        DEFAULT_PATH_RADIUS,
        (0.0, f64::INFINITY),
    );
    let period = fixed_real(
        t,
        "path_period",
        "s",
        "time of one loop of the tool circle",
        DEFAULT_PATH_PERIOD,
        (0.0, f64::INFINITY),
    );
    let lead_in = fixed_real(
        t,
        "lead_in_time",
        "s",
        "time to blend from the home posture onto the circle",
        DEFAULT_LEAD_IN,
        (0.0, f64::INFINITY),
    );
    PathVrs {
        q_d,
        tracking_error,
        center,
        radius,
        period,
        lead_in,
    }
}

/// Default centre of the tool circle (m): in front of the robot, at about hip height of the
/// walking human, so the human of the ellipse-walk scenario passes close to the arm.
pub const DEFAULT_PATH_CENTER: [f64; 3] = [0.9, 0.0, 1.0];
/// Default radius of the tool circle (m).
pub const DEFAULT_PATH_RADIUS: f64 = 0.4;
/// Default period of the tool circle (s).
pub const DEFAULT_PATH_PERIOD: f64 = 8.0;
/// Default lead-in time from home onto the circle (s).
pub const DEFAULT_LEAD_IN: f64 = 3.0;

/// Goal number `index` of the sequence `seed`: every joint uniform in the middle 80 % of its
/// range, and at most 0.8 pi from zero so a revolute elbow is never folded onto itself.
pub fn goal_point(robot: &Robot, seed: i32, index: i32) -> JointVector {
    let mut goal = JointVector::zeros();
    let (q_min, q_max) = (robot.q_min(), robot.q_max());
    let limit = 0.8 * std::f64::consts::PI;
    for j in 0..robot.dof() {
        let margin = 0.1 * (q_max[j] - q_min[j]);
        let lo = (q_min[j] + margin).max(-limit);
        let hi = (q_max[j] - margin).min(limit);
        let (lo, hi) = if lo <= hi {
            (lo, hi)
        } else {
            (q_min[j] + margin, q_max[j] - margin)
        };
        goal[j] = lo + (hi - lo) * unit_random(seed, index, j);
    }
    goal
}

/// A deterministic number in [0, 1) from (seed, index, joint): SplitMix64 of their mix.
fn unit_random(seed: i32, index: i32, joint: usize) -> f64 {
    let mut z = (seed as u32 as u64) << 32 ^ (index as u32 as u64);
    z = z
        .wrapping_mul(0x9e37_79b9_7f4a_7c15)
        .wrapping_add(joint as u64 + 1);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

/// The tool path: a smooth blend from the home tool point onto a horizontal circle.
#[derive(Clone, Debug)]
pub struct CirclePath {
    /// Tool point at the home posture (m).
    home_point: Vec3,
    /// Circle centre (m).
    center: Vec3,
    /// Circle radius (m).
    radius: f64,
    /// Angular rate on the circle (rad/s).
    omega: f64,
    /// Circle angle at t = 0 (rad), chosen so the blend ends nearest the home tool point.
    phase: f64,
    /// Blend time (s).
    lead_in: f64,
}

impl CirclePath {
    /// Path of `robot`'s tool point; the radius and period must be positive.
    pub fn new(
        robot: &Robot,
        center: Vec3,
        radius: f64,
        period: f64,
        lead_in: f64,
    ) -> Result<Self, ModelError> {
        let invalid = |name: &str, value: f64| ModelError::InvalidValue {
            name: name.into(),
            value: value.to_string(),
            why: "must be positive and finite".into(),
        };
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(invalid("path_radius", radius));
        }
        if !(period > 0.0 && period.is_finite()) {
            return Err(invalid("path_period", period));
        }
        if !(lead_in >= 0.0 && lead_in.is_finite()) {
            return Err(invalid("lead_in_time", lead_in));
        }
        let home_point = robot.tool_point(&robot.forward_kinematics(&robot.home()));
        let omega = 2.0 * std::f64::consts::PI / period;
        let toward_home = home_point - center;
        let phase = toward_home.y.atan2(toward_home.x) - omega * lead_in;
        Ok(CirclePath {
            home_point,
            center,
            radius,
            omega,
            phase,
            lead_in,
        })
    }

    /// Point on the circle at time `t` (s).
    fn circle(&self, t: f64) -> Vec3 {
        let (s, c) = (self.omega * t + self.phase).sin_cos();
        self.center + Vec3::new(self.radius * c, self.radius * s, 0.0)
    }

    /// Desired tool point at time `t` (s): C2 everywhere, at rest at home for t <= 0.
    pub fn point(&self, t: f64) -> Vec3 {
        if t >= self.lead_in {
            return self.circle(t);
        }
        if t <= 0.0 {
            return self.home_point;
        }
        let x = t / self.lead_in;
        // Quintic smoothstep: s, s' and s'' vanish at both ends, so the blend starts at rest and
        // joins the circle with its velocity and acceleration.
        let s = x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
        self.home_point * (1.0 - s) + self.circle(t) * s
    }
}

/// Iterations allowed per IK sample.
const IK_MAX_ITERATIONS: usize = 500;
/// Damping of the least-squares IK (m).
const IK_DAMPING: f64 = 1e-4;
/// Fraction of the posture error toward home removed per IK iteration (null space).
const IK_POSTURE_GAIN: f64 = 0.5;
/// Largest Cartesian correction per IK iteration (m).
const IK_MAX_STEP: f64 = 0.05;

/// The joint trajectory of the path: samples at a fixed spacing (lead-in, then one periodic
/// loop), interpolated by quintic Hermite splines (C2).
#[derive(Clone, Debug)]
pub struct JointTrajectory {
    /// The Cartesian path it realizes.
    pub path: CirclePath,
    /// Sample spacing (s).
    spacing: f64,
    /// Samples of the lead-in (the loop starts at sample `lead_samples`).
    lead_samples: usize,
    /// Samples of one loop.
    loop_samples: usize,
    q: Vec<JointVector>,
    dq: Vec<JointVector>,
    ddq: Vec<JointVector>,
}

impl JointTrajectory {
    /// Solve the IK of the circle path at (about) the controller sample time. The lead-in is
    /// rounded up to whole samples. Also returns the joint jump (rad) between the end and the
    /// start of a loop, which is zero for a periodic solution.
    pub fn new(
        robot: &Robot,
        center: Vec3,
        radius: f64,
        period: f64,
        lead_in: f64,
    ) -> Result<(Self, f64), ModelError> {
        CirclePath::new(robot, center, radius, period, lead_in)?; // validate before sizing the grid
        let loop_samples = (period / robot.sample_time()).ceil().max(3.0) as usize;
        let spacing = period / loop_samples as f64;
        let lead_samples = (lead_in / spacing - 1e-9).ceil().max(0.0) as usize;
        let path = CirclePath::new(robot, center, radius, period, lead_samples as f64 * spacing)?;
        let total = lead_samples + loop_samples;
        let mut q = Vec::with_capacity(total + 1);
        let mut posture = robot.home();
        for k in 0..=total {
            posture = solve_ik(robot, &posture, &path.point(k as f64 * spacing))?;
            q.push(posture);
        }
        let after_loop = q.pop().expect("one sample past the loop");
        let mismatch = (after_loop - q[lead_samples]).amax();
        let mut trajectory = JointTrajectory {
            path,
            spacing,
            lead_samples,
            loop_samples,
            dq: vec![JointVector::zeros(); total],
            ddq: vec![JointVector::zeros(); total],
            q,
        };
        trajectory.differentiate();
        Ok((trajectory, mismatch))
    }

    /// Stored index of sample `k` of the unrolled time grid (the loop repeats forever).
    fn wrap(&self, k: usize) -> usize {
        if k < self.lead_samples {
            k
        } else {
            self.lead_samples + (k - self.lead_samples) % self.loop_samples
        }
    }

    /// Central differences; the loop is treated as periodic and the home sample is at rest.
    fn differentiate(&mut self) {
        let total = self.q.len();
        let h = self.spacing;
        for i in 0..total {
            if i == 0 && self.lead_samples > 0 {
                continue;
            }
            let prev = if i == self.lead_samples {
                total - 1
            } else {
                i - 1
            };
            let next = self.wrap(i + 1);
            let (qp, q, qn) = (self.q[prev], self.q[i], self.q[next]);
            self.dq[i] = (qn - qp) / (2.0 * h);
            self.ddq[i] = (qn - q * 2.0 + qp) / (h * h);
        }
    }

    /// Desired joint position (rad), speed (rad/s) and acceleration (rad/s^2) at time `t` (s).
    pub fn sample(&self, t: f64) -> (JointVector, JointVector, JointVector) {
        if t <= 0.0 {
            return (self.q[0], self.dq[0], self.ddq[0]);
        }
        let loop_start = self.lead_samples as f64 * self.spacing;
        let period = self.loop_samples as f64 * self.spacing;
        let t = if t < loop_start {
            t
        } else {
            loop_start + (t - loop_start) % period
        };
        let position = t / self.spacing;
        let k = (position.floor() as usize).min(self.q.len() - 1);
        let tau = (position - k as f64).clamp(0.0, 1.0);
        let (a, b) = (k, self.wrap(k + 1));
        let h = self.spacing;
        let weights = hermite5(tau);
        let mut out = [JointVector::zeros(); 3];
        for (order, (o, w)) in out.iter_mut().zip(weights).enumerate() {
            let value = self.q[a] * w[0]
                + self.dq[a] * (h * w[1])
                + self.ddq[a] * (h * h * w[2])
                + self.ddq[b] * (h * h * w[3])
                + self.dq[b] * (h * w[4])
                + self.q[b] * w[5];
            *o = value / h.powi(order as i32);
        }
        (out[0], out[1], out[2])
    }
}

/// Quintic Hermite basis at `tau` in [0, 1] and its first two derivatives in `tau`, for the
/// data (p0, h v0, h^2 a0, h^2 a1, h v1, p1).
pub fn hermite5(tau: f64) -> [[f64; 6]; 3] {
    let (t, t2, t3, t4, t5) = (tau, tau * tau, tau.powi(3), tau.powi(4), tau.powi(5));
    let value = [
        1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5,
        t - 6.0 * t3 + 8.0 * t4 - 3.0 * t5,
        0.5 * t2 - 1.5 * t3 + 1.5 * t4 - 0.5 * t5,
        0.5 * t3 - t4 + 0.5 * t5,
        -4.0 * t3 + 7.0 * t4 - 3.0 * t5,
        10.0 * t3 - 15.0 * t4 + 6.0 * t5,
    ];
    let first = [
        -30.0 * t2 + 60.0 * t3 - 30.0 * t4,
        1.0 - 18.0 * t2 + 32.0 * t3 - 15.0 * t4,
        t - 4.5 * t2 + 6.0 * t3 - 2.5 * t4,
        1.5 * t2 - 4.0 * t3 + 2.5 * t4,
        -12.0 * t2 + 28.0 * t3 - 15.0 * t4,
        30.0 * t2 - 60.0 * t3 + 30.0 * t4,
    ];
    let second = [
        -60.0 * t + 180.0 * t2 - 120.0 * t3,
        -36.0 * t + 96.0 * t2 - 60.0 * t3,
        1.0 - 9.0 * t + 18.0 * t2 - 10.0 * t3,
        3.0 * t - 12.0 * t2 + 10.0 * t3,
        -24.0 * t + 84.0 * t2 - 60.0 * t3,
        60.0 * t - 180.0 * t2 + 120.0 * t3,
    ];
    [value, first, second]
}

/// Joint angles putting the tool point at `target` (m), starting from `start`: damped least
/// squares on the tool Jacobian, with the redundancy pulled toward the home posture; a joint
/// that a step would push past its limit is locked for that step. The solution is a function of
/// the target, so a closed path gives a closed joint path.
fn solve_ik(robot: &Robot, start: &JointVector, target: &Vec3) -> Result<JointVector, ModelError> {
    let n = robot.dof();
    let (q_min, q_max) = (robot.q_min(), robot.q_max());
    let mut q = *start;
    for _ in 0..IK_MAX_ITERATIONS {
        let step = ik_step(robot, &q, target);
        let next = q + step;
        let mut clamped = next;
        for j in 0..n {
            clamped[j] = next[j].clamp(q_min[j], q_max[j]);
        }
        let moved = (clamped - q).amax();
        q = clamped;
        if moved < 1e-13 {
            break;
        }
    }
    let residual = (target - robot.tool_point(&robot.forward_kinematics(&q))).norm();
    if residual > 1e-6 {
        return Err(ModelError::Config(format!(
            "the tool path is not reachable: {residual:.3e} m from ({:.3}, {:.3}, {:.3})",
            target.x, target.y, target.z
        )));
    }
    Ok(q)
}

/// One IK step from `q`. A joint the step would push past a limit is moved exactly onto the
/// limit and the other joints are solved again for the remaining error.
fn ik_step(robot: &Robot, q: &JointVector, target: &Vec3) -> JointVector {
    let n = robot.dof();
    let (q_min, q_max, home) = (robot.q_min(), robot.q_max(), robot.home());
    let kin = robot.forward_kinematics(q);
    let tool = robot.tool_point(&kin);
    let mut error = target - tool;
    if error.norm() > IK_MAX_STEP {
        error *= IK_MAX_STEP / error.norm();
    }
    let full_jacobian = robot.point_jacobian(&kin, n, &tool);
    // Steps of the joints locked on a limit (NaN: the joint is free).
    let mut locked = JointVector::repeat(f64::NAN);
    let mut step = JointVector::zeros();
    for _ in 0..=n {
        let mut jac = full_jacobian;
        let mut posture = (home - q) * IK_POSTURE_GAIN;
        let mut remaining = error;
        for j in (0..n).filter(|&j| !locked[j].is_nan()) {
            remaining -= full_jacobian.column(j) * locked[j];
            jac.column_mut(j).fill(0.0);
            posture[j] = 0.0;
        }
        let gram = jac * jac.transpose() + Matrix3::identity() * (IK_DAMPING * IK_DAMPING);
        let Some(gram_inv) = gram.try_inverse() else {
            return JointVector::zeros();
        };
        let pinv = jac.transpose() * gram_inv;
        step = pinv * remaining + posture - pinv * (jac * posture);
        for j in (0..n).filter(|&j| !locked[j].is_nan()) {
            step[j] = locked[j];
        }
        let outside = (0..n)
            .filter(|&j| locked[j].is_nan())
            .find(|&j| q[j] + step[j] < q_min[j] || q[j] + step[j] > q_max[j]);
        match outside {
            Some(j) => locked[j] = (q[j] + step[j]).clamp(q_min[j], q_max[j]) - q[j],
            None => break,
        }
    }
    step
}

impl FmuModel for Baseline {
    fn variables(&self) -> &[Variable] {
        self.table.variables()
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, ModelError> {
        self.evaluate()?;
        self.state.values.get_real(&self.table, vr)
    }

    fn set_real(&mut self, vr: u32, value: f64, phase: Phase) -> Result<(), ModelError> {
        self.state.values.set_real(&self.table, vr, value, phase)?;
        self.dirty = true;
        Ok(())
    }

    fn get_integer(&mut self, vr: u32) -> Result<i32, ModelError> {
        self.evaluate()?;
        self.state.values.get_integer(&self.table, vr)
    }

    fn set_integer(&mut self, vr: u32, value: i32, phase: Phase) -> Result<(), ModelError> {
        self.state
            .values
            .set_integer(&self.table, vr, value, phase)?;
        self.dirty = true;
        Ok(())
    }

    fn get_boolean(&mut self, vr: u32) -> Result<bool, ModelError> {
        self.state.values.get_boolean(&self.table, vr)
    }

    fn set_boolean(&mut self, vr: u32, value: bool, phase: Phase) -> Result<(), ModelError> {
        self.state.values.set_boolean(&self.table, vr, value, phase)
    }

    fn get_string(&mut self, vr: u32) -> Result<&str, ModelError> {
        self.state.values.get_string(&self.table, vr)
    }

    fn set_string(&mut self, vr: u32, value: &str, phase: Phase) -> Result<(), ModelError> {
        self.state.values.set_string(&self.table, vr, value, phase)
    }

    fn exit_initialization(&mut self, start_time: f64) -> Result<(), ModelError> {
        self.build_trajectory()?;
        self.state.time = start_time;
        self.state.initialized = true;
        self.dirty = true;
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError> {
        check_step(step)?;
        // Commit the goal switch the outputs at `time` already showed.
        self.evaluate()?;
        if let Strategy::Goals(vrs) = &self.strategy {
            self.state.goal_index = self.state.values.integers[vrs.goal_index as usize];
        }
        self.state.time = time + step;
        self.dirty = true;
        Ok(())
    }

    fn reset(&mut self) {
        self.state = self.initial.clone();
        if let Strategy::Path(_, trajectory) = &mut self.strategy {
            *trajectory = None;
        }
        self.dirty = true;
    }

    fn save_state(&self) -> Vec<u8> {
        state::to_bytes(&self.state)
    }

    fn load_state(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let restored: BaselineState = state::from_bytes(bytes)?;
        restored.values.check_shape(&self.table)?;
        let previous = std::mem::replace(&mut self.state, restored);
        // The trajectory is a pure function of the fixed path parameters: rebuild it.
        let rebuilt = if self.state.initialized {
            self.build_trajectory()
        } else {
            Ok(())
        };
        if let Err(e) = rebuilt {
            self.state = previous;
            return Err(e);
        }
        if !self.state.initialized {
            if let Strategy::Path(_, trajectory) = &mut self.strategy {
                *trajectory = None;
            }
        }
        self.dirty = true;
        Ok(())
    }

    fn drain_log(&mut self, sink: &mut dyn FnMut(LogCategory, &str)) {
        for (category, message) in self.log.drain(..) {
            sink(category, &message);
        }
    }
}

/// Build the baseline of a configuration (which must name a robot).
pub(super) fn build(config: &FmuConfig) -> Result<Box<dyn FmuModel>, ModelError> {
    let description = config
        .robot
        .clone()
        .ok_or_else(|| ModelError::Config("Baseline needs a robot description".into()))?;
    let robot = Robot::new(description).map_err(|e| ModelError::Config(e.to_string()))?;
    Ok(Box::new(Baseline::new(robot)))
}
