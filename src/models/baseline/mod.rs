//! Baseline (efficiency) controller `Baseline_<robot>`: what the robot would do without the
//! safety controller.
//!
//! Torque robots (planar2): computed-torque PD to a settle point, with a new goal from a
//! deterministic sequence when the old one is reached (the paper's case A).
//! Acceleration robots (m16ib): feedback plus feedforward tracking of a horizontal circle of the
//! tool point, converted once at initialization into a joint trajectory by damped-least-squares
//! inverse kinematics (the paper's case B).

use std::ops::Range;

use serde::{Deserialize, Serialize};

use super::model_core::{core_and_state_values, Model, ModelCore};
use super::state::{self, f64_bits, Values};
use super::variables::VariableTable;
use super::{FmuConfig, FmuModel, LogCategory, ModelError};
use crate::geometry::Vec3;
use crate::math::{splitmix64_mix, unit_interval, SplitMix64};
use crate::robot::{InputKind, JointVector, Robot};

mod table;
mod trajectory;

use table::{common_table, goal_table, path_table};
pub use trajectory::{CirclePath, CircleSpec, JointTrajectory};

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
    core: ModelCore,
    common: CommonVrs,
    strategy: Strategy,
    initial: BaselineState,
    state: BaselineState,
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
            core: ModelCore::new(t),
            common,
            strategy,
            state: initial.clone(),
            initial,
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
        // clamp would pass a NaN on: inputs this far out (huge q, dq or gains) get an error.
        if let Some(j) = (0..n).find(|&j| !tau[j].is_finite()) {
            return Err(ModelError::InvalidValue {
                name: format!("q[{0}], dq[{0}]", j + 1),
                value: format!("{}, {}", q[j], dq[j]),
                why: "the computed torque overflows: not a physical state".into(),
            });
        }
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
        let spec = CircleSpec {
            center: Vec3::new(
                self.real(c.start),
                self.real(c.start + 1),
                self.real(c.start + 2),
            ),
            radius: self.real(vrs.radius),
            period: self.real(vrs.period),
            lead_in: self.real(vrs.lead_in),
        };
        let (trajectory, mismatch) = JointTrajectory::new(&self.robot, spec)?;
        if mismatch > 1e-6 {
            self.core.log(
                LogCategory::Warning,
                format!("joint path is not periodic: {mismatch:.3e} rad jump after each loop"),
            );
        }
        if let Strategy::Path(_, slot) = &mut self.strategy {
            *slot = Some(trajectory);
        }
        Ok(())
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
    let key = (seed as u32 as u64) << 32 ^ (index as u32 as u64);
    let z = key
        .wrapping_mul(SplitMix64::GAMMA)
        .wrapping_add(joint as u64 + 1);
    unit_interval(splitmix64_mix(z))
}

impl Model for Baseline {
    core_and_state_values!();

    /// The outputs for the inputs at the current time.
    fn calculate(&mut self) -> Result<(), ModelError> {
        match &self.strategy {
            Strategy::Goals(vrs) => self.evaluate_goals(&vrs.clone()),
            Strategy::Path(vrs, _) => {
                self.evaluate_path(&vrs.clone());
                Ok(())
            }
        }
    }

    fn initialize(&mut self, start_time: f64) -> Result<(), ModelError> {
        self.build_trajectory()?;
        self.state.time = start_time;
        self.state.initialized = true;
        Ok(())
    }

    fn step(&mut self, time: f64, step: f64) -> Result<(), ModelError> {
        // Commit the goal switch the outputs at `time` already showed.
        self.refresh()?;
        if let Strategy::Goals(vrs) = &self.strategy {
            self.state.goal_index = self.state.values.integers[vrs.goal_index as usize];
        }
        self.state.time = time + step;
        Ok(())
    }

    fn reset_state(&mut self) {
        self.state = self.initial.clone();
        if let Strategy::Path(_, trajectory) = &mut self.strategy {
            *trajectory = None;
        }
    }

    fn save(&self) -> Vec<u8> {
        state::to_bytes(&self.state)
    }

    fn load(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let restored = state::restore(bytes, &self.core.table, |s: &BaselineState| &s.values)?;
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
        Ok(())
    }
}

/// Build the baseline of a configuration (which must name a robot).
pub(super) fn build(config: &FmuConfig) -> Result<Box<dyn FmuModel>, ModelError> {
    Ok(Box::new(Baseline::new(config.required_robot()?)))
}
