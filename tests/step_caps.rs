//! The caps of a step's iterative parts, hit on purpose: a dual active set capped at a step or
//! two (every multi-row level then counts as unsolved, the relaxation ladder runs out and the
//! safe stop's own QP gives up too), and ten humans walking at the arm (more pairs than the
//! QP's 128 rows). Every control is checked against an independent truth: the input box and
//! the joint limits one sample later, and the critical pair's safety index by the exact capsule
//! geometry and finite differences along the motion the control produces. The ladder's step
//! budget is lowered until it is spent (the production value is `LADDER_STEP_BUDGET`), and a
//! counting allocator checks that a spent budget allocates nothing either.

mod common;
#[path = "common/counting_allocator.rs"]
mod counting_allocator;

use corobot_safety::geometry::{capsule_distance, CapsuleMotion};
use corobot_safety::human::{body10_motion, HumanDescription, HumanPose, HumanPoseRate};
use corobot_safety::robot::{JointVector, Robot};
use corobot_safety::safety::qp::{QpMethod, QpSettings, LADDER_STEP_BUDGET, MAX_QP_ROWS};
use corobot_safety::safety::{
    Controller, ControllerInputs, ControllerOutputs, SafetySettings, Status,
};
use counting_allocator::allocations;

/// One controller step and commit, its outputs and the allocations it made; asserts that the
/// ladder kept within `budget` steps and that no NaN reached the control.
fn counted_step(
    controller: &mut Controller,
    inputs: &ControllerInputs,
    budget: u32,
    seen: &mut Seen,
) -> ControllerOutputs {
    let before = allocations();
    let out = controller.step(inputs);
    controller.commit(inputs);
    seen.allocations += allocations() - before;
    let record = controller.last_solve();
    assert!(
        record.total_steps <= budget,
        "{record:?} over the budget {budget}"
    );
    assert!(out.u.iter().all(|u| u.is_finite()), "control {:?}", out.u);
    seen.capped_solves += record.capped;
    seen.most_steps = seen.most_steps.max(record.most_steps);
    // Spent: the last solve was stopped by what was left of the budget.
    seen.budget_spent += (record.capped > 0 && record.total_steps == budget) as usize;
    seen.stopped += (out.status == Status::NoFeasible) as usize;
    out
}

/// Time step of the finite differences along the motion (s).
const PROBE: f64 = 1e-4;

/// Tolerance of the finite-difference check of `phi + h phi'` (phi units).
const INDEX_TOLERANCE: f64 = 1e-5;

/// What one pair's safety index does under a control `u` of an acceleration robot, from the
/// exact distance along `q(s) = q + dq s + u s^2/2` and the humans moving at their velocities.
struct PairIndex {
    /// Distance over the pair's minimum distance.
    closeness: f64,
    /// Safety index now.
    phi: f64,
    /// `phi + h phi'` with the look-ahead `h` of the forward-looking rows.
    forward: f64,
}

/// The exact distance of robot capsule `r` and human capsule `j` at time `s` along the motion.
fn distance_at(
    robot: &Robot,
    settings: &SafetySettings,
    inputs: &ControllerInputs,
    u: &JointVector,
    (r, j): (usize, usize),
    s: f64,
) -> f64 {
    let q = inputs.q + inputs.dq * s + u * (0.5 * s * s);
    let arm = robot.capsule_world(&robot.forward_kinematics(&q), r);
    let m = inputs.human[j];
    let moved = CapsuleMotion {
        a: m.a + m.va * s,
        b: m.b + m.vb * s,
        ..m
    };
    capsule_distance(&arm, &moved.capsule(settings.human_radius[j])).distance
}

/// [`PairIndex`] of robot capsule `r` and human capsule `j` under `u`, by central differences.
fn pair_index(
    controller: &Controller,
    inputs: &ControllerInputs,
    u: &JointVector,
    pair: (usize, usize),
) -> PairIndex {
    let (robot, settings) = (controller.robot(), controller.effective_settings());
    let d = |s| distance_at(robot, settings, inputs, u, pair, s);
    let (before, now, after) = (d(-PROBE), d(0.0), d(PROBE));
    let rate = (after - before) / (2.0 * PROBE);
    let curvature = (after - 2.0 * now + before) / (PROBE * PROBE);
    let dmin = settings.capsule_dmin(pair.1);
    let value = settings.index.evaluate(now, rate, dmin, settings.gamma);
    let phi_rate = value.dphi_dd * rate + value.dphi_ddot * curvature;
    PairIndex {
        closeness: now / dmin,
        phi: value.phi,
        forward: value.phi + settings.look_ahead() * phi_rate,
    }
}

/// The pair with the smallest distance over its minimum distance, by brute force.
fn critical_pair(controller: &Controller, inputs: &ControllerInputs) -> (usize, usize) {
    let robot = controller.robot();
    let mut best = (f64::INFINITY, (0, 0));
    for r in 0..robot.capsule_count() {
        for j in 0..inputs.human.len() {
            let c = pair_index(controller, inputs, &inputs.u_ref, (r, j)).closeness;
            if c < best.0 {
                best = (c, (r, j));
            }
        }
    }
    best.1
}

/// The least `phi + h phi'` of `pair` over the robot's input box: the index is affine in the
/// acceleration, so its gradient comes from one difference per joint.
fn least_forward_in_box(
    controller: &Controller,
    inputs: &ControllerInputs,
    pair: (usize, usize),
) -> f64 {
    let robot = controller.robot();
    let base = JointVector::zeros();
    let at_base = pair_index(controller, inputs, &base, pair).forward;
    let u_max = robot.u_max();
    (0..robot.dof())
        .map(|j| {
            let mut unit = base;
            unit[j] = 1.0;
            let slope = pair_index(controller, inputs, &unit, pair).forward - at_base;
            -slope.abs() * u_max[j]
        })
        .sum::<f64>()
        + at_base
}

/// Counts of what the checked steps were.
#[derive(Default, Debug)]
struct Seen {
    modified: usize,
    stopped: usize,
    capped_solves: u32,
    most_steps: u32,
    /// Steps whose ladder spent its whole step budget and still had a level to solve.
    budget_spent: usize,
    /// Allocations of all steps and commits.
    allocations: usize,
}

/// Asserts that `out` is a safe control for `inputs` of an acceleration robot; returns its
/// status. Input box and joint limits one sample later always; for a modified control the
/// critical pair (found by brute force) does not get worse over the look-ahead unless no input
/// in the box can keep it from it; a safe stop brakes (no joint speeds up).
fn assert_safe(controller: &Controller, inputs: &ControllerInputs, out: &ControllerOutputs) {
    let robot = controller.robot();
    let dt = controller.effective_settings().dt;
    let (u_max, q_min, q_max, dq_max) =
        (robot.u_max(), robot.q_min(), robot.q_max(), robot.dq_max());
    for j in 0..robot.dof() {
        assert!(
            out.u[j].abs() <= u_max[j] * (1.0 + 1e-12),
            "u[{j}] = {} outside the box",
            out.u[j]
        );
        let (v, next) = (
            inputs.dq[j] + out.u[j] * dt,
            inputs.q[j] + inputs.dq[j] * dt + out.u[j] * (0.5 * dt * dt),
        );
        assert!(
            next >= q_min[j] - 1e-9 && next <= q_max[j] + 1e-9,
            "joint {j} leaves its range"
        );
        assert!(
            v.abs() <= dq_max[j] + 1e-9,
            "joint {j} exceeds its speed limit"
        );
    }
    match out.status {
        Status::PassThrough => assert_eq!(out.u, inputs.u_ref),
        Status::Modified | Status::Relaxed => {
            let pair = critical_pair(controller, inputs);
            let with_ref = pair_index(controller, inputs, &inputs.u_ref, pair);
            if with_ref.forward < 0.0 {
                return; // The critical pair asked for no row.
            }
            let got = pair_index(controller, inputs, &out.u, pair);
            let allowed = got
                .phi
                .max(0.0)
                .max(least_forward_in_box(controller, inputs, pair));
            assert!(
                got.forward <= allowed + INDEX_TOLERANCE,
                "status {:?}: critical pair {pair:?} goes to phi + h phi' = {} > {allowed}",
                out.status,
                got.forward
            );
        }
        Status::NoFeasible => {
            for j in 0..robot.dof() {
                let v = inputs.dq[j] + out.u[j] * dt;
                assert!(
                    v.abs() <= inputs.dq[j].abs() + 1e-9,
                    "the safe stop speeds joint {j} up"
                );
            }
        }
        Status::InvalidInput => panic!("valid inputs answered status 4"),
    }
}

/// A closed loop of the m16ib following a moving goal while `humans` walk (poses at `t`), with
/// the controller (ladder step budget `budget`) checked at every step by [`assert_safe`].
fn closed_loop(
    mut controller: Controller,
    budget: u32,
    steps: usize,
    humans: impl Fn(f64) -> Vec<CapsuleMotion>,
) -> Seen {
    let robot = controller.robot().clone();
    let dt = controller.effective_settings().dt;
    let mut inputs = ControllerInputs::new(controller.settings().human_radius.len());
    let (mut q, mut dq) = (robot.home(), JointVector::zeros());
    let mut seen = Seen::default();
    for k in 0..steps {
        let t = k as f64 * dt;
        inputs.human.copy_from_slice(&humans(t));
        let mut goal = robot.home();
        goal[0] = std::f64::consts::FRAC_PI_2 + 0.6 * (0.5 * t).sin();
        goal[1] += 0.3 * (0.3 * t).sin();
        inputs.q = q;
        inputs.dq = dq;
        inputs.u_ref = ((goal - q) * 6.0 - dq * 4.0).zip_map(&robot.u_max(), |u, m| u.clamp(-m, m));
        let out = counted_step(&mut controller, &inputs, budget, &mut seen);
        assert_safe(&controller, &inputs, &out);
        seen.modified += matches!(out.status, Status::Modified | Status::Relaxed) as usize;
        q += dq * dt + out.u * (0.5 * dt * dt);
        dq += out.u * dt;
    }
    seen
}

/// The m16ib controller with the body10 human `copies` times and the given QP settings.
fn m16ib_controller(copies: usize, qp: QpSettings) -> Controller {
    let robot = Robot::builtin("m16ib").unwrap();
    let body = HumanDescription::body10();
    let mut settings = common::human_settings(&body, robot.sample_time());
    settings.human_radius = settings.human_radius.repeat(copies);
    settings.min_distance = settings.min_distance.repeat(copies);
    Controller::with_qp_settings(robot, settings, qp).unwrap()
}

/// A walker passing in front of the arm in a straight line at constant speed: the exact
/// future of every human capsule is its velocity, as the finite differences assume.
fn passing_walker(t: f64) -> Vec<CapsuleMotion> {
    let speed = 0.45;
    let pose = HumanPose {
        x: -3.0 + speed * t,
        y: 0.9,
        yaw: 0.0,
        arm_reach: 0.6,
    };
    let rate = HumanPoseRate {
        x: speed,
        ..HumanPoseRate::default()
    };
    body10_motion(&pose, &rate).to_vec()
}

#[test]
fn a_dual_active_set_capped_at_one_or_two_steps_still_gives_safe_controls() {
    for cap in [1, 2] {
        let qp = QpSettings::default().max_active_set_steps(Some(cap));
        let seen = closed_loop(
            m16ib_controller(1, qp),
            LADDER_STEP_BUDGET,
            1500,
            passing_walker,
        );
        println!("cap {cap}: {seen:?}");
        // The caps were hit, the ladder ran out (safe stops), and it still solved elsewhere.
        assert!(seen.capped_solves > 20, "cap {cap}: {seen:?}");
        assert!(
            seen.stopped > 5 && seen.modified > 20,
            "cap {cap}: {seen:?}"
        );
    }
}

#[test]
fn the_default_cap_gives_safe_controls_without_stopping_more() {
    let capped = closed_loop(
        m16ib_controller(1, QpSettings::default().max_active_set_steps(Some(1))),
        LADDER_STEP_BUDGET,
        1500,
        passing_walker,
    );
    let default = closed_loop(
        m16ib_controller(1, QpSettings::default()),
        LADDER_STEP_BUDGET,
        1500,
        passing_walker,
    );
    println!("default cap: {default:?}; one step: {capped:?}");
    assert_eq!(
        default.capped_solves, 0,
        "the default cap was reached: {default:?}"
    );
    assert!(default.modified > 50, "{default:?}");
    assert!(
        default.stopped < capped.stopped,
        "{default:?} vs {capped:?}"
    );
}

/// Ten humans walking at the arm from all sides: more pairs ask for a row than the QP holds.
fn ten_humans_closing_in(t: f64) -> Vec<CapsuleMotion> {
    (0..10)
        .flat_map(|h| {
            let azimuth = std::f64::consts::TAU * h as f64 / 10.0 + 0.2;
            let (start, speed) = (2.2 + 0.1 * (h % 3) as f64, 0.8);
            let radius = (start - speed * t).max(0.55);
            let walking = if radius > 0.55 { speed } else { 0.0 };
            let pose = HumanPose {
                x: radius * azimuth.cos(),
                y: radius * azimuth.sin(),
                yaw: azimuth + std::f64::consts::PI,
                arm_reach: 0.5,
            };
            let rate = HumanPoseRate {
                x: -walking * azimuth.cos(),
                y: -walking * azimuth.sin(),
                ..HumanPoseRate::default()
            };
            body10_motion(&pose, &rate)
        })
        .collect()
}

#[test]
fn ten_humans_near_fill_the_qp_and_still_get_safe_controls() {
    let controller = m16ib_controller(10, QpSettings::default());
    // How many pairs would ask for a forward-looking row, counted independently at the
    // moment the humans stop around the arm.
    let robot = controller.robot().clone();
    let mut inputs = ControllerInputs::new(100);
    inputs.q = robot.home();
    inputs.human.copy_from_slice(&ten_humans_closing_in(2.0));
    inputs.u_ref = JointVector::zeros();
    let asking = (0..robot.capsule_count())
        .flat_map(|r| (0..100).map(move |j| (r, j)))
        .filter(|&pair| pair_index(&controller, &inputs, &inputs.u_ref, pair).forward >= 0.0)
        .count();
    println!("{asking} pairs ask for a row");
    assert!(asking > MAX_QP_ROWS, "only {asking} pairs ask for a row");
    let seen = closed_loop(controller, LADDER_STEP_BUDGET, 300, ten_humans_closing_in);
    println!("{seen:?}");
    assert!(seen.modified + seen.stopped > 50, "{seen:?}");
}

#[test]
fn the_controller_refuses_the_interior_point_method() {
    let robot = Robot::builtin("m16ib").unwrap();
    let settings = common::human_settings(&HumanDescription::body10(), robot.sample_time());
    let qp = QpSettings::default().method(QpMethod::InteriorPointOnly);
    assert!(Controller::with_qp_settings(robot, settings, qp).is_err());
}

/// The planar2 torque robot following a goal that sends joint 1 past its upper limit and back
/// while the disk human walks an ellipse through it, with the QP settings `qp` (ladder step
/// budget `budget`). Checked by the plant itself at every step: the torque within the box, and
/// the joints, integrated over the sample (RK4), within their position limits.
fn torque_closed_loop(qp: QpSettings, budget: u32, steps: usize) -> Seen {
    use corobot_safety::human::{disk_motion, EllipseParams, Scenario};
    let robot = Robot::builtin("planar2").unwrap();
    let human = HumanDescription::disk_default();
    let scenario = Scenario::Ellipse(EllipseParams {
        center: [0.2, -0.6],
        semi_axes: [0.05, 0.6],
        angular_rate: 0.5,
    });
    let dt = robot.sample_time();
    let (u_max, q_min, q_max, dq_max) =
        (robot.u_max(), robot.q_min(), robot.q_max(), robot.dq_max());
    let settings = common::human_settings(&human, dt);
    let mut controller = Controller::with_qp_settings(robot.clone(), settings, qp.clone()).unwrap();
    let mut inputs = ControllerInputs::new(1);
    let (mut q, mut dq) = (robot.home(), JointVector::zeros());
    let (mut seen, mut overshoot) = (Seen::default(), f64::NEG_INFINITY);
    for k in 0..steps {
        let t = k as f64 * dt;
        let (pose, rate) = scenario.sample(t);
        inputs.human[0] = disk_motion(pose.x, pose.y, rate.x, rate.y);
        // Joint 1 is sent past its upper limit and back, joint 2 swings.
        let mut goal = JointVector::zeros();
        goal[0] = if (t / 20.0).fract() < 0.5 {
            q_max[0] + 0.5
        } else {
            0.0
        };
        goal[1] = 1.0 * (0.4 * t).sin();
        let mass = robot.mass_matrix(&q).unwrap();
        let bias = robot.bias_forces(&q, &dq).unwrap();
        let u_ref = mass * ((goal - q) * 4.0 - dq * 4.0) + bias;
        inputs.u_ref = u_ref.zip_map(&u_max, |u, m| u.clamp(-m, m));
        inputs.q = q;
        inputs.dq = dq;
        let out = counted_step(&mut controller, &inputs, budget, &mut seen);
        seen.modified += matches!(out.status, Status::Modified | Status::Relaxed) as usize;
        for j in 0..robot.dof() {
            assert!(
                out.u[j].abs() <= u_max[j] * (1.0 + 1e-12),
                "{qp:?}: torque {j} outside the box"
            );
        }
        for _ in 0..50 {
            let u = out.u;
            common::rk4_step(&mut q, &mut dq, dt / 50.0, |q, dq| {
                robot.forward_dynamics(q, dq, &u).unwrap()
            });
            for j in 0..robot.dof() {
                assert!(
                    q[j] >= q_min[j] - 1e-6 && q[j] <= q_max[j] + 1e-6,
                    "{qp:?}: joint {j} at {} leaves its range",
                    q[j]
                );
                overshoot = overshoot.max(dq[j].abs() - dq_max[j]);
            }
        }
    }
    // Not asserted: the speed limit is held at the sample's start acceleration and drifts
    // under the held torque (src/safety/limits.rs); observed up to 1.5e-2 rad/s over
    // planar2's 1 rad/s in this loop, with the default cap too.
    println!("{qp:?}: {seen:?}, speed overshoot {overshoot:.1e} rad/s");
    seen
}

#[test]
fn the_controller_refuses_an_empty_ladder_step_budget() {
    let qp = QpSettings::default().ladder_step_budget(0);
    let Err(err) = Controller::with_qp_settings(
        Robot::builtin("m16ib").unwrap(),
        common::human_settings(&HumanDescription::body10(), 0.01),
        qp,
    ) else {
        panic!("an empty ladder step budget was accepted");
    };
    assert!(err.to_string().contains("ladder_step_budget"), "{err}");
}

/// The torque robot under the same caps: its safe stop's QP (joint-limit rows in the inertia
/// metric) gives up too and the closed-form brake answers, while the baseline drives joint 1
/// into its limit.
#[test]
fn a_capped_torque_robot_keeps_its_box_and_joint_limits() {
    for cap in [Some(1), None] {
        let qp = QpSettings::default().max_active_set_steps(cap);
        let seen = torque_closed_loop(qp, LADDER_STEP_BUDGET, 1200);
        if cap.is_some() {
            assert!(
                seen.capped_solves > 20 && seen.stopped > 5,
                "cap {cap:?}: {seen:?}"
            );
        }
    }
}

/// The ladder's step budget spent: every step's solves together stop at the budget, the level
/// the budget stops counts as not solved, and the control is still safe (checked as above by
/// the exact geometry, the joint limits and, for the torque robot, the plant), finite and made
/// without allocation. Lowered budgets on both robots with one walker and ten humans, and the
/// production budget.
#[test]
fn a_spent_ladder_step_budget_still_gives_safe_controls() {
    for budget in [1, 2, 4, LADDER_STEP_BUDGET] {
        let qp = QpSettings::default().ladder_step_budget(budget);
        let walker = closed_loop(
            m16ib_controller(1, qp.clone()),
            budget,
            1500,
            passing_walker,
        );
        let crowd = closed_loop(
            m16ib_controller(10, qp.clone()),
            budget,
            300,
            ten_humans_closing_in,
        );
        let torque = torque_closed_loop(qp, budget, 1200);
        println!("budget {budget}: walker {walker:?}\n crowd {crowd:?}\n torque {torque:?}");
        for (name, seen) in [("walker", &walker), ("crowd", &crowd), ("torque", &torque)] {
            assert_eq!(seen.allocations, 0, "budget {budget}, {name}: {seen:?}");
        }
        assert!(
            crowd.modified + crowd.stopped > 250,
            "budget {budget}: {crowd:?}"
        );
        if budget < LADDER_STEP_BUDGET {
            // The ten humans spend a lowered budget (a ladder of up to 128 rows at every step).
            assert!(crowd.budget_spent > 10, "budget {budget}: crowd {crowd:?}");
            // The one walker's ladder spends a lowered budget, and still solves where it
            // suffices; the torque robot's (two joints, one disk) rarely needs two steps.
            assert!(walker.budget_spent > 5, "budget {budget}: {walker:?}");
            assert!(walker.modified > 20, "budget {budget}: {walker:?}");
            assert!(torque.modified > 20, "budget {budget}: {torque:?}");
        }
        if budget == 1 {
            assert!(torque.budget_spent > 10, "budget {budget}: {torque:?}");
        }
    }
}
