//! Closed-loop Rust runs of the paper's two case studies: with the safety controller the
//! minimum distance never goes below `dmin`; the same loop with the controller bypassed does.

mod common;

use corobot_safety::geometry::{capsule_distance, Vec3};
use corobot_safety::human::{
    body10_motion, disk_motion, CapsuleMotion, EllipseParams, HumanDescription, Scenario,
};
use corobot_safety::robot::{JointVector, Robot};
use corobot_safety::safety::{
    Controller, ControllerInputs, Criterion, SafetySettings, Status, VelocitySource,
};

/// What a run measured.
#[derive(Debug)]
struct RunSummary {
    min_distance: f64,
    steps: usize,
    active_steps: usize,
    statuses: [usize; 5],
    goals_reached: usize,
    /// Largest joint speed over its limit, max_j |dq_j| / dq_max_j.
    speed_ratio: f64,
}

impl RunSummary {
    /// Nothing measured yet.
    fn new() -> Self {
        Self {
            min_distance: f64::INFINITY,
            steps: 0,
            active_steps: 0,
            statuses: [0; 5],
            goals_reached: 0,
            speed_ratio: 0.0,
        }
    }
}

fn min_distance(
    robot: &Robot,
    q: &JointVector,
    human: &[CapsuleMotion],
    spec: &HumanDescription,
) -> f64 {
    let kin = robot.forward_kinematics(q);
    let mut best = f64::INFINITY;
    for i in 0..robot.capsule_count() {
        let c = robot.capsule_world(&kin, i);
        for (h, s) in human.iter().zip(&spec.capsules) {
            best = best.min(capsule_distance(&c, &h.capsule(s.radius)).distance);
        }
    }
    best
}

fn settings_for(robot: &Robot, human: &HumanDescription) -> SafetySettings {
    common::human_settings(human, robot.sample_time())
}

/// Case B: m16ib double integrator working on the +y side while the human walks the authors'
/// ellipse around the base.
fn run_m16ib(with_safety: bool, source: VelocitySource) -> RunSummary {
    let robot = Robot::builtin("m16ib").unwrap();
    let human = HumanDescription::body10();
    let settings = settings_for(&robot, &human)
        .criterion(Criterion::ForwardLooking)
        .velocity_source(source);
    let mut controller = Controller::new(robot.clone(), settings).unwrap();
    let scenario = Scenario::ellipse();
    let dt = robot.sample_time();
    let (mut q, mut dq) = (robot.home(), JointVector::zeros());
    let mut inputs = ControllerInputs::new(human.capsules.len());
    let mut summary = RunSummary::new();
    for k in 0..400 {
        let t = k as f64 * dt;
        let (pose, rate) = scenario.sample(t);
        let capsules = body10_motion(&pose, &rate);
        summary.min_distance = summary
            .min_distance
            .min(min_distance(&robot, &q, &capsules, &human));
        // Baseline: joint PD to a working posture facing +y, swinging joint 1.
        let mut goal = robot.home();
        goal[0] = std::f64::consts::FRAC_PI_2 + 0.4 * (0.5 * t).sin();
        let u_ref = (goal - q) * 4.0 - dq * 4.0;
        inputs.q = q;
        inputs.dq = dq;
        inputs.u_ref = u_ref;
        for (slot, c) in inputs.human.iter_mut().zip(&capsules) {
            *slot = *c;
        }
        let u = if with_safety {
            let out = controller.step(&inputs);
            controller.commit(&inputs);
            assert!(
                out.u.iter().all(|x| x.is_finite()) && out.phi.is_finite() && out.d.is_finite()
            );
            summary.statuses[out.status as usize] += 1;
            summary.active_steps += out.active as usize;
            out.u
        } else {
            let mut u = u_ref;
            for j in 0..robot.dof() {
                u[j] = u[j].clamp(-robot.u_max()[j], robot.u_max()[j]);
            }
            u
        };
        q += dq * dt + u * (0.5 * dt * dt);
        dq += u * dt;
        for j in 0..robot.dof() {
            summary.speed_ratio = summary.speed_ratio.max(dq[j].abs() / robot.dq_max()[j]);
        }
        summary.steps += 1;
    }
    summary
}

/// Case A: planar arm, computed-torque baseline to alternating goals, disk human crossing the
/// workspace; both criteria, Q = M(q).
fn run_planar2(with_safety: bool) -> RunSummary {
    let robot = Robot::builtin("planar2").unwrap();
    let human = HumanDescription::disk_default();
    let settings = settings_for(&robot, &human).criterion(Criterion::Both);
    let mut controller = Controller::new(robot.clone(), settings).unwrap();
    // The disk walks back and forth across the arm's sweep, in and out of its reach, at up to
    // 0.3 m/s: the arm has to wait or fold to let it pass.
    let scenario = Scenario::Ellipse(EllipseParams {
        center: [0.2, -0.6],
        semi_axes: [0.05, 0.6],
        angular_rate: 0.5,
    });
    let dt = robot.sample_time();
    let goals = [
        robot.home(),
        JointVector::from_column_slice(&[-1.2, 1.0, 0., 0., 0., 0., 0., 0.]),
    ];
    let mut goal = 1;
    let (mut q, mut dq) = (robot.home(), JointVector::zeros());
    let mut inputs = ControllerInputs::new(1);
    let mut summary = RunSummary::new();
    for k in 0..800 {
        let t = k as f64 * dt;
        let (pose, rate) = scenario.sample(t);
        let disk = [disk_motion(pose.x, pose.y, rate.x, rate.y)];
        summary.min_distance = summary
            .min_distance
            .min(min_distance(&robot, &q, &disk, &human));
        if (q - goals[goal]).norm() < 0.05 && dq.norm() < 0.05 {
            goal = 1 - goal;
            summary.goals_reached += 1;
        }
        let m = robot.mass_matrix(&q).unwrap();
        let n = robot.bias_forces(&q, &dq).unwrap();
        // Computed torque on a speed loop (commanded speed within the joint speed limit),
        // saturated at the torque bounds, as a real baseline does.
        let speed_cmd = ((goals[goal] - q) * 1.5).map(|v| v.clamp(-0.8, 0.8));
        let mut u_ref = m * ((speed_cmd - dq) * 6.0) + n;
        for j in 0..2 {
            u_ref[j] = u_ref[j].clamp(-robot.u_max()[j], robot.u_max()[j]);
        }
        inputs.q = q;
        inputs.dq = dq;
        inputs.u_ref = u_ref;
        inputs.human[0] = disk[0];
        let u = if with_safety {
            let out = controller.step(&inputs);
            controller.commit(&inputs);
            summary.statuses[out.status as usize] += 1;
            summary.active_steps += out.active as usize;
            out.u
        } else {
            let mut u = u_ref;
            for j in 0..2 {
                u[j] = u[j].clamp(-robot.u_max()[j], robot.u_max()[j]);
            }
            u
        };
        // RK4 with 1 ms internal steps, torque held over the sample.
        let h = 1e-3;
        for _ in 0..(dt / h).round() as usize {
            common::rk4_step(&mut q, &mut dq, h, |q, dq| {
                robot.forward_dynamics(q, dq, &u).unwrap()
            });
        }
        for j in 0..2 {
            summary.speed_ratio = summary.speed_ratio.max(dq[j].abs() / robot.dq_max()[j]);
        }
        summary.steps += 1;
    }
    summary
}

/// The bypassed run came closer than `dmin` (m) and the safe one did not.
fn assert_safe_keeps_dmin_and_bypass_does_not(safe: &RunSummary, bypass: &RunSummary, dmin: f64) {
    assert!(
        bypass.min_distance < dmin,
        "the scenario must be dangerous: {bypass:?}"
    );
    assert!(
        safe.min_distance >= dmin,
        "safety controller let the distance drop: {safe:?}"
    );
}

#[test]
fn m16ib_ellipse_walk_keeps_dmin_and_bypass_does_not() {
    let dmin = 0.2;
    let safe = run_m16ib(true, VelocitySource::Measured);
    let bypass = run_m16ib(false, VelocitySource::Measured);
    println!("m16ib with safety: {safe:?}\nm16ib bypassed: {bypass:?}");
    assert_safe_keeps_dmin_and_bypass_does_not(&safe, &bypass, dmin);
    assert!(
        safe.active_steps > 0 && safe.active_steps < safe.steps / 2,
        "{safe:?}"
    );
    assert_eq!(safe.statuses[Status::InvalidInput as usize], 0);
    // The baseline's own swing stays within the speed limits; the modified control must too.
    assert!(
        safe.speed_ratio <= 1.0 + 1e-9,
        "joint speed limit exceeded: {safe:?}"
    );
}

/// Safe Exploration: the velocities come from the online predictor (positions only) and eq. (9)
/// must hold over its confidence set.
#[test]
fn m16ib_with_predicted_velocities_keeps_dmin() {
    let safe = run_m16ib(true, VelocitySource::Estimated);
    println!("m16ib with predicted velocities: {safe:?}");
    assert!(safe.min_distance >= 0.2, "{safe:?}");
    assert!(safe.active_steps < safe.steps * 7 / 10, "{safe:?}");
}

#[test]
fn planar2_disk_crossing_keeps_dmin_and_bypass_does_not() {
    let dmin = HumanDescription::disk_default().capsules[0].min_distance;
    let safe = run_planar2(true);
    let bypass = run_planar2(false);
    println!("planar2 with safety: {safe:?}\nplanar2 bypassed: {bypass:?}");
    assert_safe_keeps_dmin_and_bypass_does_not(&safe, &bypass, dmin);
    // The arm waits while the disk blocks its way, so it is active for long stretches.
    assert!(
        safe.active_steps > 0 && safe.active_steps * 10 < safe.steps * 7,
        "{safe:?}"
    );
    assert!(
        safe.goals_reached >= 2,
        "the arm must still do its job: {safe:?}"
    );
}

/// The built-in robot `name` and its controller for `human` with the case-study settings.
fn robot_and_controller(name: &str, human: &HumanDescription) -> (Robot, Controller) {
    let robot = Robot::builtin(name).unwrap();
    let controller = Controller::new(robot.clone(), settings_for(&robot, human)).unwrap();
    (robot, controller)
}

/// A way to spoil valid inputs.
type Spoiler = Box<dyn Fn(&mut ControllerInputs)>;

#[test]
fn invalid_inputs_give_a_safe_stop_and_no_nan() {
    let (robot, mut controller) = robot_and_controller("m16ib", &HumanDescription::body10());
    let mut inputs = ControllerInputs::new(10);
    inputs.q = robot.home();
    inputs.dq[0] = 0.5;
    for h in inputs.human.iter_mut() {
        h.a = Vec3::new(3.0, 0.0, 1.0);
        h.b = Vec3::new(3.0, 0.0, 1.2);
    }
    let cases: Vec<(&str, Spoiler)> = vec![
        ("NaN joint", Box::new(|i| i.q[2] = f64::NAN)),
        ("infinite speed", Box::new(|i| i.dq[1] = f64::INFINITY)),
        ("NaN u_ref", Box::new(|i| i.u_ref[0] = f64::NAN)),
        ("NaN human point", Box::new(|i| i.human[3].a.y = f64::NAN)),
        ("human at 40 m/s", Box::new(|i| i.human[0].va.x = 40.0)),
        (
            "joint absurdly far past its limit",
            Box::new(|i| i.q[4] = 500.0),
        ),
    ];
    for (what, spoil) in cases {
        let mut bad = inputs.clone();
        spoil(&mut bad);
        let out = controller.step(&bad);
        assert_eq!(out.status, Status::InvalidInput, "{what}");
        assert!(controller.last_invalid_input().is_some(), "{what}");
        assert!(
            out.u
                .iter()
                .chain([out.phi, out.d, out.d_dot].iter())
                .all(|x| x.is_finite()),
            "{what}: {out:?}"
        );
        assert!(
            out.u
                .iter()
                .zip(robot.u_max().iter())
                .all(|(u, m)| u.abs() <= *m),
            "{what}"
        );
    }
    let good = controller.step(&inputs);
    assert_ne!(good.status, Status::InvalidInput);
    assert!(controller.last_invalid_input().is_none());
}

/// The critical-pair search skips pairs proven far by bounding spheres; it must still find the
/// pair a brute-force search over every pair finds.
#[test]
fn culled_critical_pair_search_equals_brute_force() {
    use rand::{Rng, SeedableRng};
    let robot = Robot::builtin("m16ib").unwrap();
    let human = HumanDescription::body10();
    let mut controller = Controller::new(robot.clone(), settings_for(&robot, &human)).unwrap();
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    let mut inputs = ControllerInputs::new(10);
    for _ in 0..500 {
        for j in 0..6 {
            inputs.q[j] = rng.gen_range(robot.q_min()[j]..robot.q_max()[j]);
        }
        let pose = corobot_safety::human::HumanPose {
            x: rng.gen_range(-2.0..2.0),
            y: rng.gen_range(-2.0..2.0),
            yaw: rng.gen_range(-3.0..3.0),
            arm_reach: rng.gen_range(0.0..1.0),
        };
        let capsules = corobot_safety::human::body10_capsules(&pose);
        for (slot, c) in inputs.human.iter_mut().zip(&capsules) {
            *slot = *c;
        }
        let critical = controller.search_pairs(&inputs).unwrap();
        let (i, j, d) = (critical.robot, critical.human, critical.distance);
        let kin = robot.forward_kinematics(&inputs.q);
        let mut best = (0, 0, f64::INFINITY);
        for ri in 0..robot.capsule_count() {
            for (hj, (c, spec)) in capsules.iter().zip(&human.capsules).enumerate() {
                let dist =
                    capsule_distance(&robot.capsule_world(&kin, ri), &c.capsule(spec.radius))
                        .distance;
                if dist < best.2 {
                    best = (ri, hj, dist);
                }
            }
        }
        assert_eq!(d, best.2, "distance of the critical pair");
        assert_eq!((i, j), (best.0, best.1));
    }
}

/// Regression: braking a torque robot by clamping each joint's torque let the coupling of the
/// arm drive the elbow from 1.0 to 1.9 rad/s during a safe stop. The bounded braking torque must
/// slow every joint down.
#[test]
fn braking_a_torque_robot_slows_every_joint() {
    let (robot, mut controller) =
        robot_and_controller("planar2", &HumanDescription::disk_default());
    let mut inputs = ControllerInputs::new(1);
    inputs.q = JointVector::from_column_slice(&[-3.13, 0.06, 0., 0., 0., 0., 0., 0.]);
    inputs.dq = JointVector::from_column_slice(&[-1.0, 1.0, 0., 0., 0., 0., 0., 0.]);
    inputs.human[0].a = Vec3::new(f64::NAN, 0.0, 0.0);
    let out = controller.step(&inputs);
    assert_eq!(out.status, Status::InvalidInput);
    assert!(
        out.u[0].abs() <= 5.0 && out.u[1].abs() <= 2.0,
        "{:?}",
        out.u
    );
    // One sample of the braking torque, integrated finely.
    let (mut q, mut dq) = (inputs.q, inputs.dq);
    let h = 1e-4;
    for _ in 0..500 {
        let ddq = robot.forward_dynamics(&q, &dq, &out.u).unwrap();
        q += dq * h;
        dq += ddq * h;
    }
    for j in 0..2 {
        assert!(
            dq[j].abs() < inputs.dq[j].abs(),
            "joint {j} sped up: {} -> {}",
            inputs.dq[j],
            dq[j]
        );
    }
}

/// Distance (m) of robot capsule `i` at `q` to human capsule `j` moved on by `t` seconds at
/// its endpoint velocities.
fn pair_distance_after(
    robot: &Robot,
    q: &JointVector,
    inputs: &ControllerInputs,
    (i, j): (usize, usize),
    radius: f64,
    t: f64,
) -> f64 {
    let kin = robot.forward_kinematics(q);
    let h = &inputs.human[j];
    let human = corobot_safety::geometry::Capsule::new(h.a + h.va * t, h.b + h.vb * t, radius);
    capsule_distance(&robot.capsule_world(&kin, i), &human).distance
}

/// phi = D - d^2 - k_d d' of pair (i, j) one sample after applying `u` to the double
/// integrator, by exact geometry and a central difference in time (independent of the
/// controller's analytic rates).
fn phi_one_sample_later(
    robot: &Robot,
    inputs: &ControllerInputs,
    u: &JointVector,
    pair: (usize, usize),
    (radius, dmin, gamma, k_d): (f64, f64, f64, f64),
) -> f64 {
    let dt = 0.05;
    let q1 = inputs.q + inputs.dq * dt + u * (0.5 * dt * dt);
    let dq1 = inputs.dq + u * dt;
    let h = 1e-6;
    let d = pair_distance_after(robot, &q1, inputs, pair, radius, dt);
    let d_plus = pair_distance_after(robot, &(q1 + dq1 * h), inputs, pair, radius, dt + h);
    let d_minus = pair_distance_after(robot, &(q1 - dq1 * h), inputs, pair, radius, dt - h);
    let d_dot = (d_plus - d_minus) / (2.0 * h);
    dmin * dmin * (1.0 + gamma) - d * d - k_d * d_dot
}

/// Regression: a pair the robot cannot keep from getting worse (the walker heading for the
/// base) made every relaxation level hopeless; the fallback then kept that pair's row alone,
/// which the baseline already met, and passed `u_ref` through: joint 1 accelerated at
/// 10 rad/s^2 into the walker's torso and the campaign run went 0.33 m deep. The critical pair
/// must still be protected.
#[test]
fn a_pair_the_robot_cannot_help_does_not_release_the_baseline_into_the_critical_pair() {
    let robot = Robot::builtin("m16ib").unwrap();
    let human = HumanDescription::body10();
    let (dmin, gamma, k_d) = common::HOPELESS_PAIR_INDEX;
    let mut controller = common::hopeless_pair_controller();
    let steps = common::hopeless_pair_fixture();
    controller.step(&steps[0]);
    controller.commit(&steps[0]);
    let inputs = &steps[1];
    let out = controller.step(inputs);
    let pair = (
        out.critical_robot as usize - 1,
        out.critical_human as usize - 1,
    );
    let radius = human.capsules[pair.1].radius;
    let dmin_pair = dmin.max(human.capsules[pair.1].min_distance);
    let params = (radius, dmin_pair, gamma, k_d);
    let phi_ref = phi_one_sample_later(&robot, inputs, &inputs.u_ref, pair, params);
    let phi_safe = phi_one_sample_later(&robot, inputs, &out.u, pair, params);
    assert!(
        phi_ref > 0.1,
        "the fixture no longer tests the bug: {phi_ref}"
    );
    assert_ne!(out.status, Status::PassThrough);
    // The forward-looking criterion for the critical pair: phi(t + dt) <= 0 (the first-order
    // prediction the controller uses is met exactly; the second-order remainder is small).
    assert!(
        phi_safe < 2e-3,
        "critical pair {pair:?}: phi one sample later {phi_safe} (u_ref would give {phi_ref}), u = {:?}",
        out.u.as_slice()
    );
}
