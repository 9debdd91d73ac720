//! The four configurations of the paper's Table I: the full safety step and the critical-pair
//! search, over a sequence of states in which the constraint is active in about half the steps.

use std::hint::black_box;
use std::time::Instant;

use corobot_safety::geometry::CapsuleMotion;
use corobot_safety::human::{body10_motion, HumanDescription, HumanPose, HumanPoseRate};
use corobot_safety::robot::{JointVector, Robot, RobotDescription};
use corobot_safety::safety::qp::QpPath;
use corobot_safety::safety::{Controller, ControllerInputs, Criterion, SafetySettings};
use criterion::{criterion_group, criterion_main, Criterion as Bench};

/// Number of states in the benchmark sequence.
const SAMPLES: usize = 256;

/// The m16ib reduced to its first `dof` joints and the capsules they carry.
fn m16ib_with(dof: usize) -> Robot {
    let full = Robot::builtin("m16ib").unwrap();
    let mut d: RobotDescription = full.description().clone();
    d.name = format!("m16ib_{dof}dof");
    d.joints.truncate(dof);
    d.capsules.retain(|c| c.link <= dof);
    d.home.truncate(dof);
    Robot::new(d).unwrap()
}

/// Human capsule inputs: the body10 pose, optionally only its first `count` capsules, or every
/// capsule shrunk to a sphere at its midpoint.
fn human_inputs(
    pose: &HumanPose,
    rate: &HumanPoseRate,
    count: usize,
    spheres: bool,
) -> Vec<CapsuleMotion> {
    body10_motion(pose, rate)
        .iter()
        .take(count)
        .map(|m| {
            if spheres {
                let (c, v) = ((m.a + m.b) * 0.5, (m.va + m.vb) * 0.5);
                CapsuleMotion {
                    a: c,
                    b: c,
                    va: v,
                    vb: v,
                }
            } else {
                *m
            }
        })
        .collect()
}

/// A controller and a state sequence where a walking human comes near the arm about half the time.
fn scenario(
    dof: usize,
    capsules: usize,
    spheres: bool,
) -> (Controller, Vec<ControllerInputs>, f64) {
    let robot = m16ib_with(dof);
    let body = HumanDescription::body10();
    let radius: Vec<f64> = body
        .capsules
        .iter()
        .take(capsules)
        .map(|c| c.radius)
        .collect();
    let settings =
        SafetySettings::new(radius, vec![0.2; capsules], 0.05).criterion(Criterion::ForwardLooking);
    let mut controller = Controller::new(robot.clone(), settings).unwrap();
    let mut states = Vec::with_capacity(SAMPLES);
    for k in 0..SAMPLES {
        let phase = k as f64 / SAMPLES as f64 * std::f64::consts::TAU;
        let mut q = robot.home();
        q[0] = 0.3 * phase.sin();
        let mut dq = JointVector::zeros();
        dq[0] = 0.3 * phase.cos();
        // Walks in and out along x in front of the arm, never touching it: the full arm reaches
        // 1.0 m, the first three links 0.5 m.
        let (centre, swing) = if dof >= 6 { (2.1, 0.65) } else { (1.3, 0.65) };
        let pose = HumanPose {
            x: centre - swing * phase.cos(),
            y: 0.1,
            yaw: std::f64::consts::PI,
            arm_reach: 0.0,
        };
        let rate = HumanPoseRate {
            x: -0.5,
            y: 0.0,
            yaw: 0.0,
            arm_reach: 0.0,
        };
        let mut inputs = ControllerInputs::new(capsules);
        inputs.q = q;
        inputs.dq = dq;
        inputs.u_ref[1] = 2.0;
        inputs.human = human_inputs(&pose, &rate, capsules, spheres);
        states.push(inputs);
    }
    let active =
        states.iter().filter(|s| controller.step(s).active).count() as f64 / SAMPLES as f64;
    (controller, states, active)
}

/// Per-step timing over the whole sequence: criterion reports means over batches, the target
/// is a median over individual steps. Also counts how each step's QP was solved.
fn per_step_statistics(name: &str, controller: &mut Controller, states: &[ControllerInputs]) {
    let rounds = 40;
    let mut full = Vec::with_capacity(rounds * states.len());
    let mut search = Vec::with_capacity(rounds * states.len());
    let mut paths = [0usize; 5];
    for _ in 0..rounds {
        for s in states {
            let t0 = Instant::now();
            black_box(controller.step(black_box(s)));
            full.push(t0.elapsed().as_nanos() as f64);
            let t1 = Instant::now();
            black_box(controller.search_pairs(black_box(s)));
            search.push(t1.elapsed().as_nanos() as f64);
            let slot = match controller.last_solve().path {
                Some(QpPath::Unconstrained) => 0,
                Some(QpPath::ClosedForm) => 1,
                Some(QpPath::ActiveSet) => 2,
                Some(QpPath::InteriorPoint) => 3,
                None => 4,
            };
            paths[slot] += 1;
        }
    }
    let quantile = |v: &mut Vec<f64>, q: f64| {
        v.sort_by(f64::total_cmp);
        v[((v.len() - 1) as f64 * q) as usize] / 1000.0
    };
    eprintln!(
        "{name}: full step median {:.2} us (p90 {:.2} us), critical-pair search median {:.2} us; QP paths: {} pass, {} closed form, {} active set, {} interior point, {} none",
        quantile(&mut full, 0.5),
        quantile(&mut full, 0.9),
        quantile(&mut search, 0.5),
        paths[0] / rounds,
        paths[1] / rounds,
        paths[2] / rounds,
        paths[3] / rounds,
        paths[4] / rounds
    );
}

fn table_one(c: &mut Bench) {
    let configs = [
        ("6dof_10capsules", 6, 10, false),
        ("3dof_10capsules", 3, 10, false),
        ("6dof_2capsules", 6, 2, false),
        ("3dof_10spheres", 3, 10, true),
    ];
    for (name, dof, capsules, spheres) in configs {
        let (mut controller, states, active) = scenario(dof, capsules, spheres);
        eprintln!(
            "{name}: constraint active in {:.0}% of the steps",
            active * 100.0
        );
        per_step_statistics(name, &mut controller, &states);
        let mut k = 0;
        c.bench_function(&format!("full_step/{name}"), |b| {
            b.iter(|| {
                k = (k + 1) % SAMPLES;
                black_box(controller.step(black_box(&states[k])))
            })
        });
        c.bench_function(&format!("critical_pair/{name}"), |b| {
            b.iter(|| {
                k = (k + 1) % SAMPLES;
                black_box(controller.search_pairs(black_box(&states[k])))
            })
        });
    }
}

criterion_group!(benches, table_one);
criterion_main!(benches);
