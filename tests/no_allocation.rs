//! The safety step allocates nothing after construction: a counting global allocator watches
//! a closed loop of the m16ib case study.

mod common;
#[path = "common/counting_allocator.rs"]
mod counting_allocator;

use corobot_safety::human::{body10_motion, HumanDescription, Scenario};
use corobot_safety::models::{FmuConfig, LogCategory, ModelKind, Phase};
use corobot_safety::robot::{JointVector, Robot};
use corobot_safety::safety::qp::QpPath;
use corobot_safety::safety::{Controller, ControllerInputs, ControllerOutputs, SolveRecord};
use counting_allocator::allocations;

/// One controller step and commit: its outputs, the allocations it made and how it solved.
fn counted_step(
    controller: &mut Controller,
    inputs: &ControllerInputs,
) -> (ControllerOutputs, usize, SolveRecord) {
    let before = allocations();
    let out = controller.step(inputs);
    controller.commit(inputs);
    (out, allocations() - before, controller.last_solve())
}

/// A closed loop must have exercised the constraints (`modified` steps) and allocated nothing.
fn assert_constrained_and_allocation_free(modified: usize, step_allocations: usize) {
    assert!(
        modified > 50,
        "the loop must exercise the constraints: {modified} modified steps"
    );
    assert_eq!(step_allocations, 0, "allocations in safety steps");
}

#[test]
fn counter_sees_allocations_of_this_thread_only() {
    let before = allocations();
    let boxed = std::hint::black_box(Box::new(7_u64));
    assert_eq!(allocations(), before + 1, "one box is one allocation");
    drop(boxed);
    // What this thread pays for spawning must not depend on what the other thread allocates.
    let cost_of_spawning_one_that_allocates = |boxes: usize| {
        let before = allocations();
        std::thread::spawn(move || {
            (0..boxes)
                .map(|k| *std::hint::black_box(Box::new(k)))
                .sum::<usize>()
        })
        .join()
        .unwrap();
        allocations() - before
    };
    assert_eq!(
        cost_of_spawning_one_that_allocates(1),
        cost_of_spawning_one_that_allocates(200)
    );
}

#[test]
fn safety_steps_allocate_nothing_after_construction() {
    let robot = Robot::builtin("m16ib").unwrap();
    let human = HumanDescription::body10();
    let mut controller =
        Controller::new(robot.clone(), common::human_settings(&human, 0.05)).unwrap();
    let scenario = Scenario::ellipse();
    let mut inputs = ControllerInputs::new(10);
    let (mut q, mut dq) = (robot.home(), JointVector::zeros());
    let (mut modified, mut interior, mut step_allocations) = (0, 0, 0);
    let mut relaxed_steps = 0;
    for k in 0..400 {
        let t = k as f64 * 0.05;
        let (pose, rate) = scenario.sample(t);
        inputs.human.copy_from_slice(&body10_motion(&pose, &rate));
        let mut goal = robot.home();
        goal[0] = std::f64::consts::FRAC_PI_2 + 0.4 * (0.5 * t).sin();
        inputs.q = q;
        inputs.dq = dq;
        inputs.u_ref = (goal - q) * 4.0 - dq * 4.0;
        let (out, allocated, SolveRecord { path, solves, .. }) =
            counted_step(&mut controller, &inputs);
        modified += out.active as usize;
        relaxed_steps += (solves > 1) as usize;
        // The step never runs Clarabel (it may allocate); everything allocates nothing,
        // relaxation included (its infeasible attempts end in the dual active set).
        interior += (path == Some(QpPath::InteriorPoint)) as usize;
        step_allocations += allocated;
        q += dq * 0.05 + out.u * (0.5 * 0.05 * 0.05);
        dq += out.u * 0.05;
    }
    println!("{modified} modified steps, {relaxed_steps} relaxed, {interior} through Clarabel");
    assert_eq!(interior, 0, "the step ran Clarabel");
    assert_constrained_and_allocation_free(modified, step_allocations);
}

#[test]
fn torque_robot_safety_steps_allocate_nothing_after_construction() {
    use corobot_safety::human::{disk_motion, EllipseParams};
    let robot = Robot::builtin("planar2").unwrap();
    let human = HumanDescription::disk_default();
    let settings =
        common::human_settings(&human, 0.05).criterion(corobot_safety::safety::Criterion::Both);
    let mut controller = Controller::new(robot.clone(), settings).unwrap();
    let scenario = Scenario::Ellipse(EllipseParams {
        center: [0.2, -0.6],
        semi_axes: [0.05, 0.6],
        angular_rate: 0.5,
    });
    let mut inputs = ControllerInputs::new(1);
    let (mut q, mut dq) = (robot.home(), JointVector::zeros());
    let goal = JointVector::from_column_slice(&[-1.2, 1.0, 0., 0., 0., 0., 0., 0.]);
    let (mut modified, mut step_allocations, mut relaxed_steps) = (0, 0, 0);
    for k in 0..400 {
        let (pose, rate) = scenario.sample(k as f64 * 0.05);
        inputs.human[0] = disk_motion(pose.x, pose.y, rate.x, rate.y);
        let mass = robot.mass_matrix(&q).unwrap();
        let bias = robot.bias_forces(&q, &dq).unwrap();
        let mut u_ref = mass * ((goal - q) * 4.0 - dq * 4.0) + bias;
        for j in 0..2 {
            u_ref[j] = u_ref[j].clamp(-robot.u_max()[j], robot.u_max()[j]);
        }
        inputs.q = q;
        inputs.dq = dq;
        inputs.u_ref = u_ref;
        let (out, allocated, SolveRecord { path, solves, .. }) =
            counted_step(&mut controller, &inputs);
        modified += out.active as usize;
        relaxed_steps += (solves > 1) as usize;
        assert_ne!(path, Some(QpPath::InteriorPoint), "the step ran Clarabel");
        step_allocations += allocated;
        for _ in 0..50 {
            let ddq = robot.forward_dynamics(&q, &dq, &out.u).unwrap();
            q += dq * 1e-3;
            dq += ddq * 1e-3;
        }
    }
    println!("{modified} modified steps, {relaxed_steps} relaxed");
    assert_constrained_and_allocation_free(modified, step_allocations);
}

/// The relaxation ladder and its fallback (several QP solves, infeasible ones proved by the dual
/// active set) allocate nothing either: the recorded step where a pair beyond help forced both.
#[test]
fn relaxed_safety_steps_allocate_nothing() {
    let mut controller = common::hopeless_pair_controller();
    let steps = common::hopeless_pair_fixture();
    controller.step(&steps[0]);
    controller.commit(&steps[0]);
    let before = allocations();
    let out = controller.step(&steps[1]);
    let allocated = allocations() - before;
    let SolveRecord { path, solves, .. } = controller.last_solve();
    assert!(
        solves > 1,
        "the fixture must need relaxation: {solves} solve(s)"
    );
    assert_ne!(path, Some(QpPath::InteriorPoint));
    assert!(out.active);
    assert_eq!(allocated, 0, "allocations in a relaxed step");
}

/// The general rigid-body path of a URDF-style torque robot (forward kinematics, point
/// Jacobians and their rates, CRBA, Newton-Euler, forward dynamics) allocates nothing.
#[test]
fn rigid_body_dynamics_of_a_urdf_style_chain_allocate_nothing() {
    use corobot_safety::robot::{
        DhJoint, Dynamics, InputKind, JointGeometry, LinkCapsule, LinkInertial, RigidBodyDynamics,
        RobotDescription,
    };
    let dof = 7;
    let joint = |k: usize| DhJoint {
        name: format!("j{k}"),
        geometry: JointGeometry::Origin {
            xyz: [0.05, 0.0, 0.2],
            rpy: [0.3 * k as f64, 0.2, -0.1],
            axis: [0.0, (k % 2) as f64, 1.0],
        },
        q_min: -2.0,
        q_max: 2.0,
        dq_max: 2.0,
        u_max: 50.0,
    };
    let link = LinkInertial {
        mass: 1.5,
        com: [0.02, -0.01, 0.1],
        inertia: [0.02, 0.001, 0.0, 0.03, 0.002, 0.01],
    };
    let robot = Robot::new(RobotDescription {
        name: "chain7".into(),
        description: String::new(),
        base: [0.0; 3],
        joints: (0..dof).map(joint).collect(),
        capsules: vec![LinkCapsule {
            link: dof,
            p1: [0.0; 3],
            p2: [0.0, 0.0, 0.1],
            radius: 0.05,
        }],
        input: InputKind::Torque,
        dynamics: Some(Dynamics::RigidBody(RigidBodyDynamics {
            gravity: [0.0, 0.0, -9.81],
            links: vec![link; dof],
        })),
        home: vec![0.0; dof],
        sample_time: 0.01,
        tool: [0.0, 0.0, 0.1],
    })
    .unwrap();
    let mut q = JointVector::zeros();
    let dq = JointVector::from_element(0.3);
    let u = JointVector::from_element(1.0);
    let before = allocations();
    let mut sink = 0.0;
    for k in 0..100 {
        q[k % dof] += 0.01;
        let kin = robot.forward_kinematics(&q);
        let p = robot.tool_point(&kin);
        sink += robot.point_jacobian(&kin, dof, &p).norm();
        sink += robot.point_jacobian_dot(&kin, &dq, dof, &p).norm();
        sink += robot.mass_matrix(&q).unwrap().norm();
        sink += robot.bias_forces(&q, &dq).unwrap().norm();
        sink += robot.forward_dynamics(&q, &dq, &u).unwrap().norm();
    }
    assert_eq!(
        allocations() - before,
        0,
        "allocations in the rigid-body path"
    );
    assert!(std::hint::black_box(sink).is_finite());
}

/// The capped paths allocate nothing either: a dual active set capped at one step (levels it
/// cannot finish count as unsolved, the ladder runs out, the safe stop's QP gives up and its
/// closed form brakes) and a controller for ten humans whose pairs overflow the QP's rows.
#[test]
fn capped_and_stopping_steps_allocate_nothing() {
    use corobot_safety::safety::qp::QpSettings;
    use corobot_safety::safety::Status;
    let robot = Robot::builtin("m16ib").unwrap();
    let body = HumanDescription::body10();
    for (copies, cap) in [(1, Some(1)), (10, None)] {
        let mut settings = common::human_settings(&body, 0.05);
        settings.human_radius = settings.human_radius.repeat(copies);
        settings.min_distance = settings.min_distance.repeat(copies);
        let qp = QpSettings::default().max_active_set_steps(cap);
        let mut controller = Controller::with_qp_settings(robot.clone(), settings, qp).unwrap();
        let mut inputs = ControllerInputs::new(10 * copies);
        let (mut q, mut dq) = (robot.home(), JointVector::zeros());
        let (mut allocated, mut capped, mut stopped, mut modified) = (0, 0, 0, 0);
        for k in 0..400 {
            let t = k as f64 * 0.05;
            for h in 0..copies {
                let (mut pose, rate) = Scenario::ellipse().sample(t + 1.3 * h as f64);
                pose.yaw += 0.5 * h as f64;
                inputs.human[10 * h..10 * h + 10].copy_from_slice(&body10_motion(&pose, &rate));
            }
            let mut goal = robot.home();
            goal[0] = std::f64::consts::FRAC_PI_2 + 0.4 * (0.5 * t).sin();
            inputs.q = q;
            inputs.dq = dq;
            inputs.u_ref = (goal - q) * 4.0 - dq * 4.0;
            let (out, n, record) = counted_step(&mut controller, &inputs);
            allocated += n;
            capped += record.capped;
            stopped += (out.status == Status::NoFeasible) as usize;
            modified += out.active as usize;
            q += dq * 0.05 + out.u * (0.5 * 0.05 * 0.05);
            dq += out.u * 0.05;
        }
        println!("{copies} human(s), cap {cap:?}: {modified} modified, {capped} capped solves, {stopped} stops");
        assert_eq!(
            allocated, 0,
            "allocations with {copies} human(s), cap {cap:?}"
        );
        assert!(modified > 50, "{modified} modified steps");
        if cap.is_some() {
            assert!(
                capped > 0 && stopped > 0,
                "{capped} capped solves, {stopped} stops"
            );
        }
    }
}

/// Regression: with ten humans standing around the arm, more pairs asked for safety rows than
/// the QP's 128 and some were inside dmin; their no-approach rows were appended beyond the
/// capacity (a heap allocation in the step, and a QP that refused the rows, so the step
/// braked). Now the farthest pair's safety row gives way to a no-approach row.
#[test]
fn no_approach_rows_beyond_the_qp_capacity_allocate_nothing() {
    use corobot_safety::human::{HumanPose, HumanPoseRate};
    let robot = Robot::builtin("m16ib").unwrap();
    let body = HumanDescription::body10();
    let mut settings = common::human_settings(&body, robot.sample_time());
    settings.human_radius = settings.human_radius.repeat(10);
    settings.min_distance = settings.min_distance.repeat(10);
    let mut controller = Controller::new(robot.clone(), settings).unwrap();
    let mut inputs = ControllerInputs::new(100);
    for h in 0..10 {
        let azimuth = std::f64::consts::TAU * h as f64 / 10.0 + 0.2;
        let pose = HumanPose {
            x: 0.55 * azimuth.cos(),
            y: 0.55 * azimuth.sin(),
            yaw: azimuth + std::f64::consts::PI,
            arm_reach: 0.5,
        };
        let capsules = body10_motion(&pose, &HumanPoseRate::default());
        inputs.human[10 * h..10 * h + 10].copy_from_slice(&capsules);
    }
    inputs.q = robot.home();
    inputs.dq = JointVector::from_element(0.3);
    inputs.u_ref = JointVector::from_element(1.0);
    controller.step(&inputs);
    controller.commit(&inputs);
    let (out, allocated, _) = counted_step(&mut controller, &inputs);
    assert_eq!(allocated, 0, "allocations with ten humans around the arm");
    assert!(out.active);
}

/// Through the model (the FMU's calculate, its status log and its commit), a closed loop
/// whose status changes allocates nothing while the safety-intervention log is off, and with
/// it on hands over one line per status change: the filter drops only unwanted lines.
#[test]
fn status_changes_allocate_nothing_with_their_log_off() {
    let robot = Robot::builtin("m16ib").unwrap();
    let dof = robot.dof();
    let mut counts = Vec::new();
    for intervention_log in [false, true] {
        let config = FmuConfig {
            kind: ModelKind::SafetyController,
            robot: Some(robot.description().clone()),
            human: Some(HumanDescription::body10()),
        };
        let mut model = config.build().expect("controller builds");
        model.set_log_categories(&|c| intervention_log || c != LogCategory::SafetyIntervention);
        model.exit_initialization(0.0).expect("initializes");
        let vr = |name: String| common::vr(model.as_ref(), &name);
        let joint = |signal: &str| (1..=dof).map(|j| vr(format!("{signal}[{j}]"))).collect();
        let (vq, vdq, vu_ref, vu): (Vec<u32>, Vec<u32>, Vec<u32>, Vec<u32>) =
            (joint("q"), joint("dq"), joint("u_ref"), joint("u"));
        let mut human = Vec::new();
        for i in 1..=10 {
            for signal in ["a", "b", "va", "vb"] {
                human.extend((1..=3).map(|k| vr(format!("human[{i}].{signal}[{k}]"))));
            }
        }
        let status = vr("status".into());
        let scenario = Scenario::ellipse();
        let (mut q, mut dq) = (robot.home(), JointVector::zeros());
        let (mut changes, mut last, mut allocated, mut lines) = (0, 0, 0, 0);
        for k in 0..400 {
            let t = k as f64 * 0.05;
            let (pose, rate) = scenario.sample(t);
            let motion = body10_motion(&pose, &rate);
            let mut goal = robot.home();
            goal[0] = std::f64::consts::FRAC_PI_2 + 0.4 * (0.5 * t).sin();
            let u_ref = (goal - q) * 4.0 - dq * 4.0;
            let values = motion
                .iter()
                .flat_map(|m| [m.a, m.b, m.va, m.vb])
                .flat_map(|v| [v.x, v.y, v.z]);
            let before = allocations();
            for j in 0..dof {
                model.set_real(vq[j], q[j], Phase::Running).unwrap();
                model.set_real(vdq[j], dq[j], Phase::Running).unwrap();
                model.set_real(vu_ref[j], u_ref[j], Phase::Running).unwrap();
            }
            for (&r, x) in human.iter().zip(values) {
                model.set_real(r, x, Phase::Running).unwrap();
            }
            let u = JointVector::from_fn(|j, _| {
                if j < dof {
                    model.get_real(vu[j]).unwrap()
                } else {
                    0.0
                }
            });
            let code = model.get_integer(status).unwrap();
            model.do_step(t, 0.05).unwrap();
            allocated += allocations() - before;
            changes += (code != last) as usize;
            last = code;
            model.drain_log(&mut |category, _| {
                lines += (category == LogCategory::SafetyIntervention) as usize
            });
            q += dq * 0.05 + u * (0.5 * 0.05 * 0.05);
            dq += u * 0.05;
        }
        counts.push((changes, allocated, lines));
    }
    let [(changes_off, allocated_off, lines_off), (changes_on, _, lines_on)] = counts[..] else {
        unreachable!("two runs")
    };
    assert!(
        changes_off > 5,
        "the loop must change status: {changes_off} changes"
    );
    assert_eq!(changes_on, changes_off, "the log changes nothing else");
    assert_eq!(
        allocated_off, 0,
        "allocations with the intervention log off"
    );
    assert_eq!(lines_off, 0, "intervention lines while their log is off");
    assert_eq!(
        lines_on, changes_on,
        "one intervention line per status change"
    );
}
