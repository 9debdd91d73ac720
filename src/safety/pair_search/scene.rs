//! The moving capsules of one step: robot capsules with their Jacobians, human capsules with
//! the velocities the controller uses, and bounds on how fast each moves.

use crate::geometry::{Ball, Capsule, CapsuleMotion, Vec3};
use crate::predict::HumanPredictor;
use crate::robot::{ChainVelocities, JointVector, Kinematics, PointJacobian, Robot, MAX_DOF};

use super::super::io::ControllerInputs;
use super::super::settings::{SafetySettings, VelocitySource};
use super::super::tolerances::{MOTION_BOUND_INFLATION, TURN_INFLATION};

/// Share by which a joint may exceed its speed limit at a sample's end: a torque robot's
/// acceleration drifts under the held torque (the controller keeps it within a few percent).
const SPEED_LIMIT_DRIFT: f64 = 1.1;

/// Robot capsule `i` at the current state: world capsule, and for a capsule whose pairs may
/// matter its endpoint Jacobians and velocities (`moving`) and accelerations at zero joint
/// acceleration (`J' dq`, `refined`); stale or zero for the others.
#[derive(Clone, Copy, Debug)]
pub(in crate::safety) struct RobotCapsuleState {
    /// World capsule.
    pub capsule: Capsule,
    /// The ball around its segment (centred at the midpoint, half the axis length).
    pub segment_ball: Ball,
    /// Its endpoints and their velocities.
    pub motion: CapsuleMotion,
    /// Jacobian of endpoint `a`.
    pub jac_a: PointJacobian,
    /// Jacobian of endpoint `b`.
    pub jac_b: PointJacobian,
    /// Acceleration of `a` at zero joint acceleration (m/s^2).
    pub bias_a: Vec3,
    /// Acceleration of `b` at zero joint acceleration (m/s^2).
    pub bias_b: Vec3,
    /// Whether this step computed the Jacobians and velocities.
    pub moving: bool,
    /// Whether this step computed the bias accelerations too.
    pub refined: bool,
}

impl RobotCapsuleState {
    /// A zero-size capsule at the origin, at rest (before the first step).
    pub(in crate::safety) fn at_rest() -> Self {
        Self {
            capsule: Capsule::sphere(Vec3::zeros(), 0.0),
            segment_ball: Ball::default(),
            motion: CapsuleMotion::default(),
            jac_a: PointJacobian::zeros(),
            jac_b: PointJacobian::zeros(),
            bias_a: Vec3::zeros(),
            bias_b: Vec3::zeros(),
            moving: false,
            refined: false,
        }
    }
}

/// Robot and human capsules of one step and bounds on their endpoint motion.
pub(in crate::safety) struct Scene {
    /// Per robot capsule.
    pub robot: Vec<RobotCapsuleState>,
    /// Per human capsule, with measured or estimated velocities.
    pub human: Vec<CapsuleMotion>,
    /// Bound on the endpoint accelerations of each robot capsule under `u_ref` (m/s^2): exact
    /// after [`Scene::refine_robot`], a cheaper upper bound after [`Scene::bound_capsules`],
    /// stale before.
    pub robot_accel: Vec<f64>,
    /// Fastest endpoint of each robot capsule (m/s): exact after [`Scene::refine_robot`], a
    /// cheaper upper bound after [`Scene::bound_capsules`], stale before.
    pub robot_speed: Vec<f64>,
    /// Upper bound on the speed of every robot capsule endpoint (m/s), from balls around the
    /// points each joint moves: what [`Scene::update_robot`] gives without per-capsule work.
    pub robot_speed_bound: f64,
    /// Upper bound on the acceleration under `u_ref` of every robot capsule endpoint (m/s^2),
    /// as `robot_speed_bound`.
    pub robot_accel_bound: f64,
    /// Upper bound on the speed of every robot capsule endpoint with every joint at its speed
    /// limit (m/s), inflated by `SPEED_LIMIT_DRIFT`: how fast a point can close after any
    /// sample, for the reach of the no-approach rows.
    pub robot_speed_limit_bound: f64,
    /// Upper bound on the turning rate of every robot capsule axis (rad/s): the sum of the
    /// joint speeds (every joint revolute), inflated against rounding.
    pub robot_turn_bound: f64,
    /// Per robot capsule, the sum of the speeds of the joints that move it (rad/s), inflated
    /// as `robot_turn_bound`: a bound on its axis's turning rate.
    pub robot_turns: Vec<f64>,
    /// Whether `robot_speed` and `robot_accel` hold this step's per-capsule bounds.
    capsules_bounded: bool,
    /// The chain's velocities at this step's `dq`, once a capsule was refined: every
    /// capsule's `J' dq` comes from them.
    chain: Option<ChainVelocities>,
    /// Fastest endpoint of each human capsule, including the velocity uncertainty (m/s).
    pub human_speed: Vec<f64>,
    /// Per human capsule, how far `vb - va` can be from the velocities used, over the
    /// confidence set of an estimate (m/s; 0 for measured velocities).
    pub human_spread: Vec<f64>,
}

impl Scene {
    /// Whether the last search refined some robot capsule (every capsule in a pair below
    /// its `dmin` is, so without one there is no no-approach row).
    pub fn any_refined(&self) -> bool {
        self.robot.iter().any(|r| r.refined)
    }

    /// `n_robot` robot and `n_human` human capsules, all at rest at the origin.
    pub fn new(n_robot: usize, n_human: usize) -> Self {
        Self {
            robot: vec![RobotCapsuleState::at_rest(); n_robot],
            human: vec![CapsuleMotion::default(); n_human],
            robot_accel: vec![0.0; n_robot],
            robot_speed: vec![0.0; n_robot],
            robot_speed_bound: 0.0,
            robot_speed_limit_bound: 0.0,
            robot_accel_bound: 0.0,
            robot_turn_bound: 0.0,
            robot_turns: vec![0.0; n_robot],
            capsules_bounded: false,
            chain: None,
            human_speed: vec![0.0; n_human],
            human_spread: vec![0.0; n_human],
        }
    }

    /// World capsules of the robot and one upper bound on the speed and one on the
    /// acceleration (under the baseline control) of all their endpoints, from a ball around
    /// the points each joint moves: enough to prove a far human capsule far.
    /// [`Scene::bound_capsules`] bounds each capsule, [`Scene::refine_robot`] computes the
    /// Jacobians, velocities, bias accelerations and exact bounds of a capsule whose pairs may
    /// matter.
    pub fn update_robot(
        &mut self,
        robot: &Robot,
        kin: &Kinematics,
        dq: &JointVector,
        ddq_ref: &JointVector,
    ) {
        // The joint speeds' running sums: a capsule's joints are the first `link`.
        let mut turn_sums = [0.0; MAX_DOF + 1];
        for (l, x) in dq.iter().enumerate() {
            turn_sums[l + 1] = turn_sums[l] + x.abs();
        }
        for i in 0..self.robot.len() {
            let capsule = robot.capsule_world(kin, i);
            let state = &mut self.robot[i];
            let (a, b) = (capsule.segment.a, capsule.segment.b);
            state.capsule = capsule;
            state.segment_ball = Ball::around_segment(&a, &b);
            state.motion = CapsuleMotion {
                a,
                b,
                va: Vec3::zeros(),
                vb: Vec3::zeros(),
            };
            state.moving = false;
            state.refined = false;
            self.robot_turns[i] = turn_sums[robot.capsule(i).link] * TURN_INFLATION;
        }
        self.robot_turn_bound = turn_sums[MAX_DOF] * TURN_INFLATION;
        self.capsules_bounded = false;
        self.chain = None;
        (self.robot_speed_bound, self.robot_accel_bound) =
            whole_robot_bounds(robot, kin, &self.robot, (dq, ddq_ref));
        let at_limits = robot.dq_max() * SPEED_LIMIT_DRIFT;
        self.robot_speed_limit_bound =
            whole_robot_bounds(robot, kin, &self.robot, (&at_limits, &JointVector::zeros())).0;
    }

    /// Cheap upper bounds on the speed and the acceleration (under the baseline control) of
    /// each robot capsule's endpoints, without Jacobians; once per step (a second call does
    /// nothing), after [`Scene::update_robot`].
    pub fn bound_capsules(
        &mut self,
        robot: &Robot,
        kin: &Kinematics,
        (dq, ddq_ref): (&JointVector, &JointVector),
    ) {
        if self.capsules_bounded {
            return;
        }
        self.capsules_bounded = true;
        for i in 0..self.robot.len() {
            let link = robot.capsule(i).link;
            let (a, b) = (self.robot[i].motion.a, self.robot[i].motion.b);
            let [(speed_a, driven_a, bias_a), (speed_b, driven_b, bias_b)] =
                endpoints_bounds(kin, link, (dq, ddq_ref), [&a, &b]);
            self.robot_speed[i] = speed_a.max(speed_b);
            let bias = bias_a.max(bias_b);
            self.robot_accel[i] = driven_a.max(driven_b) + bias;
        }
    }

    /// Jacobians and endpoint velocities of robot capsule `i` and the exact bound on its
    /// endpoint speeds; once per step (a second call does nothing).
    pub fn move_robot(&mut self, robot: &Robot, kin: &Kinematics, dq: &JointVector, i: usize) {
        let link = robot.capsule(i).link;
        let state = &mut self.robot[i];
        if state.moving {
            return;
        }
        state.moving = true;
        let (a, b) = (state.motion.a, state.motion.b);
        robot.point_jacobian_into(kin, link, &a, &mut state.jac_a);
        robot.point_jacobian_into(kin, link, &b, &mut state.jac_b);
        state.motion.va = state.jac_a * dq;
        state.motion.vb = state.jac_b * dq;
        self.robot_speed[i] = state.motion.va.norm().max(state.motion.vb.norm());
    }

    /// [`Scene::move_robot`], the bias accelerations (`J' dq`) of robot capsule `i` and the
    /// exact bound on its endpoint accelerations under the baseline control; once per step,
    /// after [`Scene::bound_capsules`].
    pub fn refine_robot(
        &mut self,
        robot: &Robot,
        kin: &Kinematics,
        (dq, ddq_ref): (&JointVector, &JointVector),
        i: usize,
    ) {
        debug_assert!(self.capsules_bounded, "refine after bound_capsules");
        // A refined capsule has moved too.
        if self.robot[i].refined {
            return;
        }
        self.move_robot(robot, kin, dq, i);
        let link = robot.capsule(i).link;
        let state = &mut self.robot[i];
        state.refined = true;
        let [a, b] = [state.motion.a, state.motion.b];
        let chain = self
            .chain
            .get_or_insert_with(|| robot.chain_velocities(kin, dq));
        [state.bias_a, state.bias_b] =
            robot.segment_bias_accelerations(kin, chain, dq, link, [&a, &b]);
        let accel_a = state.bias_a + state.jac_a * ddq_ref;
        let accel_b = state.bias_b + state.jac_b * ddq_ref;
        self.robot_accel[i] = accel_a.norm().max(accel_b.norm());
    }

    /// Human capsules with the measured velocities or the predictor's estimates, and their
    /// fastest endpoints (with an estimate, plus the spread of its confidence set).
    pub fn update_human(
        &mut self,
        inputs: &ControllerInputs,
        settings: &SafetySettings,
        predictor: &HumanPredictor,
    ) {
        // sqrt is monotone and correctly rounded: one root gives the larger norm exactly.
        let speed = |m: &CapsuleMotion| m.va.norm_squared().max(m.vb.norm_squared()).sqrt();
        if settings.velocity_source != VelocitySource::Estimated {
            self.human.copy_from_slice(&inputs.human);
            for (s, m) in self.human_speed.iter_mut().zip(&self.human) {
                *s = speed(m);
            }
            self.human_spread.fill(0.0);
            return;
        }
        // Largest deviation inside the confidence ellipsoid: scale * sqrt(largest eigenvalue),
        // bounded by the trace.
        let scale = HumanPredictor::confidence_scale(0.5 * settings.epsilon);
        let spread = |p: usize| predictor.velocity_covariance(p).trace().max(0.0).sqrt();
        for (j, h) in inputs.human.iter().enumerate() {
            let (va, vb) = (predictor.velocity(2 * j), predictor.velocity(2 * j + 1));
            self.human[j] = CapsuleMotion {
                a: h.a,
                b: h.b,
                va,
                vb,
            };
            let (spread_a, spread_b) = (scale * spread(2 * j), scale * spread(2 * j + 1));
            self.human_speed[j] = speed(&self.human[j]) + spread_a.max(spread_b);
            self.human_spread[j] = spread_a + spread_b;
        }
    }

    /// Human capsule `j` as a world capsule of `radius` (m).
    pub fn human_capsule(&self, j: usize, radius: f64) -> Capsule {
        self.human[j].capsule(radius)
    }
}

/// Upper bounds on the speed (m/s) and on the acceleration under the joint acceleration
/// `ddq` (m/s^2) of every endpoint of `capsules` (the world capsules of `robot` at the posture
/// of `kin`). Joint `k` moves the capsules of links `> k`; with `R_k` the reach of a ball
/// around their endpoints from the joint's origin (`|c_k - o_k| + r_k`), every endpoint `p`
/// has `|p - o_k| <= R_k`, so the bounds of [`endpoints_bounds`] are at most
/// `sum_k |dq_k| R_k`, `sum_k |ddq_k| R_k` and `2 W^2 max_k R_k` (`W` the sum of the moving
/// joints' `|dq_k|`). One norm per capsule and per joint instead of per endpoint and joint.
pub(super) fn whole_robot_bounds(
    robot: &Robot,
    kin: &Kinematics,
    capsules: &[RobotCapsuleState],
    (dq, ddq): (&JointVector, &JointVector),
) -> (f64, f64) {
    let mut moved: Option<Ball> = None;
    let (mut speed, mut driven, mut speed_sum, mut reach_max) = (0.0, 0.0, 0.0, 0.0f64);
    let mut tip_first = robot.capsules_tip_first().iter().peekable();
    for k in (0..kin.dof).rev() {
        while let Some(&(_, i)) = tip_first.next_if(|&&(link, _)| link == k + 1) {
            let ball = capsules[i].segment_ball;
            moved = Some(moved.map_or(ball, |m| m.union(ball)));
        }
        let Some(ball) = moved else { continue };
        let (joint, frame) = (kin.joint_origin(k), kin.origin(k));
        let reach = ball.reach_from(&joint);
        // Equal for a DH chain: the joint sits at its frame's origin.
        let frame_reach = if frame == joint {
            reach
        } else {
            ball.reach_from(&frame)
        };
        speed += dq[k].abs() * reach;
        driven += ddq[k].abs() * reach;
        speed_sum += dq[k].abs();
        reach_max = reach_max.max(frame_reach);
    }
    let inflate = MOTION_BOUND_INFLATION;
    let bias = 2.0 * speed_sum * speed_sum * reach_max;
    (speed * inflate, (driven + bias) * inflate)
}

/// Upper bounds on the speed `|J dq|` (m/s), on `|J ddq|` (m/s^2) and on `|J' dq|` (m/s^2)
/// of each point `p` of `points` fixed to `link`. Column `k` of `J` is `a_k x (p - o_k)`
/// with a unit axis `a_k`, so `|J x| <= sum_k |x_k| |p - o_k|`. With `W = sum |dq_k|` and
/// `L` the largest distance of `p` from the origins of the frames that move it, both the
/// turning of each joint axis and the relative velocity of `p` about it are at most `W L`,
/// so `|J' dq| <= sum_k |dq_k| 2 W L = 2 W^2 L`. Each inflated by a part in a million
/// against rounding. A DH joint sits at its frame's origin: one distance serves both sums.
/// One pass over the joints serves every point (each point's sums in the same order as
/// alone).
pub(super) fn endpoints_bounds<const N: usize>(
    kin: &Kinematics,
    link: usize,
    (dq, ddq): (&JointVector, &JointVector),
    points: [&Vec3; N],
) -> [(f64, f64, f64); N] {
    let (mut speed, mut driven, mut reach_max) = ([0.0; N], [0.0; N], [0.0f64; N]);
    for k in 0..link {
        let joint = kin.joint_origin(k);
        let frame = kin.origin(k);
        // Equal points (up to the sign of a zero) are equally far from p.
        let at_joint = frame == joint;
        let (dq_k, ddq_k) = (dq[k].abs(), ddq[k].abs());
        for (n, p) in points.iter().enumerate() {
            let reach = (*p - joint).norm();
            speed[n] += dq_k * reach;
            driven[n] += ddq_k * reach;
            let frame_reach = if at_joint { reach } else { (*p - frame).norm() };
            reach_max[n] = reach_max[n].max(frame_reach);
        }
    }
    let speed_sum: f64 = dq.iter().take(link).map(|x| x.abs()).sum();
    let inflate = MOTION_BOUND_INFLATION;
    std::array::from_fn(|n| {
        let bias = 2.0 * speed_sum * speed_sum * reach_max[n] * inflate;
        (speed[n] * inflate, driven[n] * inflate, bias)
    })
}

/// [`endpoints_bounds`] of the one point `p` (tests).
#[cfg(test)]
pub(super) fn endpoint_bounds(
    kin: &Kinematics,
    link: usize,
    motion: (&JointVector, &JointVector),
    p: &Vec3,
) -> (f64, f64, f64) {
    endpoints_bounds(kin, link, motion, [p])[0]
}
