//! The baseline's variable table: the inputs, output and gains of every robot, then the
//! goal-seeking or path-tracking parameters.

use std::ops::Range;

use super::{
    CommonVrs, GoalVrs, PathVrs, DEFAULT_LEAD_IN, DEFAULT_PATH_CENTER, DEFAULT_PATH_PERIOD,
    DEFAULT_PATH_RADIUS,
};
use crate::models::variables::{Causality, ScalarType, Variability, VariableTable};
use crate::robot::{InputKind, Robot};

/// Shortest loop of the tool circle (s): the trajectory is sampled at the robot's sample time.
const MIN_PATH_PERIOD: f64 = 0.1;
/// Longest loop and lead-in (s): the trajectory is precomputed at initialization, one inverse
/// kinematics solve per sample, so this bounds its time and memory.
const MAX_PATH_TIME: f64 = 600.0;
/// Largest radius of the tool circle (m).
const MAX_PATH_RADIUS: f64 = 10.0;

/// Inputs q, dq, output u_ref and the gains, for every robot.
pub(super) fn common_table(t: &mut VariableTable, robot: &Robot) -> CommonVrs {
    let n = robot.dof();
    // Gains: critically damped joint loops, natural frequency 3 rad/s (torque, 20 Hz goals) and
    // 4 rad/s (path tracking), both well inside the 20 Hz sampling.
    let (u_unit, u_what, kp_start, kd_start) = match robot.input_kind() {
        InputKind::Torque => ("N.m", "baseline torque of joint", 9.0, 6.0),
        InputKind::Acceleration => ("rad/s2", "baseline acceleration of joint", 16.0, 8.0),
    };
    let (q, dq) = t.joint_state_inputs(n);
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
pub(super) fn goal_table(t: &mut VariableTable, robot: &Robot, common: &CommonVrs) -> GoalVrs {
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
pub(super) fn path_table(t: &mut VariableTable, n: usize, common: &CommonVrs) -> PathVrs {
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
        (0.0, MAX_PATH_RADIUS),
    );
    let period = fixed_real(
        t,
        "path_period",
        "s",
        "time of one loop of the tool circle",
        DEFAULT_PATH_PERIOD,
        (MIN_PATH_PERIOD, MAX_PATH_TIME),
    );
    let lead_in = fixed_real(
        t,
        "lead_in_time",
        "s",
        "time to blend from the home posture onto the circle",
        DEFAULT_LEAD_IN,
        (0.0, MAX_PATH_TIME),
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
