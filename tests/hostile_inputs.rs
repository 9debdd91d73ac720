//! Hostile values at the model boundary (issue 13): huge but finite joint speeds and baseline
//! controls never reach an output as NaN or infinity, and a torque plant refuses a step that
//! would need more internal RK4 steps than its cap instead of running for ever.

use std::sync::mpsc;
use std::thread;
use std::time::Duration;

use corobot_safety::human::HumanDescription;
use corobot_safety::models::plant::{MAX_INTERNAL_STEP, MAX_INTERNAL_STEPS};
use corobot_safety::models::{builtin_configs, FmuModel, ModelKind, Phase};
use corobot_safety::robot::Robot;
use corobot_safety::safety::{Controller, ControllerInputs, SafetySettings, Status};

/// Controller of a built-in robot and its human (disk for the torque robot, body10 otherwise),
/// at the inputs of the human standing 1.5 m away, the arm at home and at rest.
fn controller_at_home(robot_name: &str) -> (Controller, ControllerInputs, Robot) {
    let robot = Robot::builtin(robot_name).unwrap();
    let human = if robot_name == "planar2" {
        HumanDescription::disk_default()
    } else {
        HumanDescription::body10()
    };
    let radius = human.capsules.iter().map(|c| c.radius).collect();
    let dmin = human.capsules.iter().map(|c| c.min_distance).collect();
    let settings = SafetySettings::new(radius, dmin, robot.sample_time());
    let controller = Controller::new(robot.clone(), settings).unwrap();
    let mut inputs = ControllerInputs::new(human.capsules.len());
    inputs.q = robot.home();
    for h in &mut inputs.human {
        h.a = [1.5, 0.0, 0.0].into();
        h.b = [1.5, 0.0, 1.7].into();
    }
    (controller, inputs, robot)
}

/// Every output finite and `u` within the input bounds.
fn assert_finite_and_bounded(
    robot: &Robot,
    out: &corobot_safety::safety::ControllerOutputs,
    what: &str,
) {
    let u_max = robot.u_max();
    for j in 0..robot.dof() {
        assert!(out.u[j].is_finite(), "{what}: u[{}] = {}", j + 1, out.u[j]);
        assert!(
            out.u[j].abs() <= u_max[j] * (1.0 + 1e-9),
            "{what}: u[{}] = {} beyond u_max {}",
            j + 1,
            out.u[j],
            u_max[j]
        );
    }
    for (name, x) in [("phi", out.phi), ("d", out.d), ("d_dot", out.d_dot)] {
        assert!(x.is_finite(), "{what}: {name} = {x}");
    }
}

/// `check(robot name, controller, home inputs, robot, joint)` for every joint of both built-in
/// robots, with one controller per robot started at home.
fn for_every_joint(mut check: impl FnMut(&str, &mut Controller, &ControllerInputs, &Robot, usize)) {
    for robot_name in ["planar2", "m16ib"] {
        let (mut controller, home, robot) = controller_at_home(robot_name);
        for j in 0..robot.dof() {
            check(robot_name, &mut controller, &home, &robot, j);
        }
    }
}

/// Huge finite speeds, up to the largest double, on each joint in turn, both signs, at several
/// postures: status 4 and a finite braking input within the bounds (the NaN torques of
/// finding 1 came from `M (-dq/dt - b)` overflowing in the safe stop).
#[test]
fn a_huge_finite_joint_speed_brakes_with_finite_bounded_control() {
    for_every_joint(|robot_name, controller, home, robot, j| {
        let dq_max = robot.dq_max();
        for speed in [11.0 * dq_max[j], 1e20, 1e200, 4e246, 1.7e308, f64::MAX] {
            for sign in [1.0, -1.0] {
                for offset in [0.0, 0.4, -0.7] {
                    let mut inputs = home.clone();
                    inputs.q[j] += offset;
                    inputs.dq[j] = sign * speed;
                    let out = controller.step(&inputs);
                    let what = format!("{robot_name} dq[{}] = {:e}", j + 1, sign * speed);
                    assert_eq!(out.status, Status::InvalidInput, "{what}");
                    assert_finite_and_bounded(robot, &out, &what);
                }
            }
        }
    });
}

/// A baseline control beyond 1000 u_max is invalid input (status 4, finite braking); one just
/// inside that bound is a control like any other, also answered with finite outputs (the
/// +-inf torques of finding 2 came from u_ref near 1.8e308 with fmi2OK).
#[test]
fn a_baseline_control_beyond_a_thousand_times_u_max_is_invalid_input() {
    for_every_joint(|robot_name, controller, home, robot, j| {
        let u_max = robot.u_max();
        for factor in [0.5, 10.0, 999.0, 1000.5, 1e4, 1e300, f64::MAX / u_max[j]] {
            for sign in [1.0, -1.0] {
                let mut inputs = home.clone();
                inputs.u_ref[j] = sign * factor * u_max[j];
                let out = controller.step(&inputs);
                let what = format!("{robot_name} u_ref[{}] = {:e}", j + 1, inputs.u_ref[j]);
                if factor > 1000.0 {
                    assert_eq!(out.status, Status::InvalidInput, "{what}");
                } else {
                    assert_ne!(out.status, Status::InvalidInput, "{what}");
                }
                assert_finite_and_bounded(robot, &out, &what);
            }
        }
    });
}

fn planar_plant() -> Box<dyn FmuModel> {
    let config = builtin_configs()
        .into_iter()
        .find(|c| c.kind == ModelKind::ArmPlant && c.model_identifier() == "ArmPlant_planar2")
        .unwrap();
    let mut plant = config.build().unwrap();
    plant.exit_initialization(0.0).unwrap();
    plant
}

fn real_vr(model: &dyn FmuModel, name: &str) -> u32 {
    model
        .variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap()
        .value_reference
}

/// Run `f` on another thread; fail (instead of hanging the test run) if it takes minutes.
fn within_a_minute<T: Send + 'static>(what: &str, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    thread::spawn(move || tx.send(f()));
    rx.recv_timeout(Duration::from_secs(60))
        .unwrap_or_else(|_| panic!("{what} did not return within a minute"))
}

/// Finding 4: steps needing more than the cap of internal RK4 steps are refused at once (the
/// plant used to loop 1e23 times for a step of 1e20 s); the longest legal step is accepted.
#[test]
fn a_torque_plant_refuses_steps_beyond_its_internal_step_cap() {
    let longest = f64::from(MAX_INTERNAL_STEPS) * MAX_INTERNAL_STEP;
    for step in [longest * (1.0 + 1e-9), 2.0 * longest, 1e20, 1e308, f64::MAX] {
        let refused = within_a_minute("a step beyond the cap", move || {
            let mut plant = planar_plant();
            plant.do_step(0.0, step).is_err()
        });
        assert!(refused, "a step of {step:e} s must be refused");
    }
    let accepted = within_a_minute("the longest legal step", move || {
        let mut plant = planar_plant();
        plant.do_step(0.0, longest).is_ok()
    });
    assert!(accepted, "a step of {longest} s is legal");
}

/// A long legal step is cut into internal steps of at most MAX_INTERNAL_STEP: one step of
/// k ms gives bit for bit what k steps of 1 ms give (same RK4 steps in the same order).
#[test]
fn a_long_step_equals_the_same_time_in_one_millisecond_steps() {
    for (k, torque) in [(7u32, 0.3), (250, -1.0), (2000, 2.0)] {
        let mut long = planar_plant();
        let mut short = planar_plant();
        for plant in [&mut long, &mut short] {
            let vr = real_vr(plant.as_ref(), "u[1]");
            plant.set_real(vr, torque, Phase::Running).unwrap();
        }
        long.do_step(0.0, f64::from(k) * MAX_INTERNAL_STEP).unwrap();
        for i in 0..k {
            short
                .do_step(f64::from(i) * MAX_INTERNAL_STEP, MAX_INTERNAL_STEP)
                .unwrap();
        }
        for name in ["q[1]", "q[2]", "dq[1]", "dq[2]"] {
            let (a, b) = (real_vr(long.as_ref(), name), real_vr(short.as_ref(), name));
            assert_eq!(
                long.get_real(a).unwrap().to_bits(),
                short.get_real(b).unwrap().to_bits(),
                "{name} after {k} ms at u[1] = {torque}"
            );
        }
    }
}
