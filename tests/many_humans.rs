//! Safety controllers for several humans (`package_fmus --humans N`): N times the human's
//! capsules, each with its own clearance and radius, and distances to all of them.

use corobot_safety::geometry::capsule_distance;
use corobot_safety::human::{body10_motion, HumanDescription, HumanPose, HumanPoseRate};
use corobot_safety::models::{builtin_configs, FmuConfig, FmuModel, ModelKind, Phase, Start};
use corobot_safety::packaging::{multi_human_configs, prepare};
use corobot_safety::robot::Robot;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

fn controller_h(humans: usize) -> FmuConfig {
    let m16ib = builtin_configs()
        .into_iter()
        .filter(|c| c.model_identifier() == "SafetyController_m16ib")
        .collect::<Vec<_>>();
    let mut configs = multi_human_configs(&m16ib, humans);
    assert_eq!(configs.len(), 1);
    configs.remove(0)
}

fn vr(model: &dyn FmuModel, name: &str) -> u32 {
    let v = model.variables().iter().find(|v| v.name == name);
    v.unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

fn real_start(model: &dyn FmuModel, name: &str) -> f64 {
    let v = model.variables().iter().find(|v| v.name == name).unwrap();
    match v.start {
        Start::Real(Some(x)) => x,
        ref other => panic!("{name} has start {other:?}"),
    }
}

#[test]
fn h2_controller_declares_twenty_capsules_with_the_body10_clearances() {
    let config = controller_h(2);
    assert_eq!(config.model_identifier(), "SafetyController_m16ib_h2");
    let prepared = prepare(config.clone()).unwrap();
    assert!(prepared
        .xml
        .contains("modelIdentifier=\"SafetyController_m16ib_h2\""));
    let model = config.build().unwrap();
    let body = HumanDescription::body10();
    for i in 1..=20 {
        let spec = &body.capsules[(i - 1) % 10];
        for signal in ["a", "b", "va", "vb"] {
            for k in 1..=3 {
                let name = format!("human[{i}].{signal}[{k}]");
                assert!(prepared.xml.contains(&format!("name=\"{name}\"")), "{name}");
            }
        }
        assert_eq!(
            real_start(&*model, &format!("human[{i}].radius")),
            spec.radius
        );
        assert_eq!(
            real_start(&*model, &format!("human[{i}].dmin")),
            spec.min_distance
        );
    }
    assert!(!prepared.xml.contains("name=\"human[21]"));
}

/// The critical pair and distance of an `_h2` controller against a brute force over every
/// robot capsule and all 20 human capsules, for random arm states and two random walkers.
#[test]
fn h2_controller_distance_matches_brute_force() {
    assert_distance_matches_brute_force(2, 200, 21);
}

/// The same for ten humans (100 capsules), the largest configuration the benchmark runs.
#[test]
fn h10_controller_distance_matches_brute_force() {
    assert_distance_matches_brute_force(10, 60, 22);
}

/// `states` random arm states and `humans` random walkers: the `_h<humans>` controller's `d`
/// and critical human capsule against a brute force over every capsule pair.
fn assert_distance_matches_brute_force(humans: usize, states: usize, seed: u64) {
    let robot = Robot::builtin("m16ib").unwrap();
    let body = HumanDescription::body10();
    let mut model = controller_h(humans).build().unwrap();
    model.exit_initialization(0.0).unwrap();
    let mut rng = StdRng::seed_from_u64(seed);
    for _ in 0..states {
        let mut q = robot.home();
        for j in 0..robot.dof() {
            q[j] = rng.gen_range(robot.q_min()[j]..robot.q_max()[j]);
            let name = format!("q[{}]", j + 1);
            model
                .set_real(vr(&*model, &name), q[j], Phase::Running)
                .unwrap();
        }
        let mut capsules = Vec::new();
        for _ in 0..humans {
            let pose = HumanPose {
                x: rng.gen_range(-2.5..2.5),
                y: rng.gen_range(-2.5..2.5),
                yaw: rng.gen_range(-3.0..3.0),
                arm_reach: rng.gen_range(0.0..1.0),
            };
            capsules.extend(body10_motion(&pose, &HumanPoseRate::default()));
        }
        for (i, m) in capsules.iter().enumerate() {
            for (signal, v) in [("a", m.a), ("b", m.b), ("va", m.va), ("vb", m.vb)] {
                for k in 0..3 {
                    let name = format!("human[{}].{signal}[{}]", i + 1, k + 1);
                    model
                        .set_real(vr(&*model, &name), v[k], Phase::Running)
                        .unwrap();
                }
            }
        }
        let kin = robot.forward_kinematics(&q);
        let mut best = (f64::INFINITY, 0);
        for r in 0..robot.capsule_count() {
            let arm = robot.capsule_world(&kin, r);
            for (i, m) in capsules.iter().enumerate() {
                let radius = body.capsules[i % 10].radius;
                let d = capsule_distance(&arm, &m.capsule(radius)).distance;
                if d < best.0 {
                    best = (d, i + 1);
                }
            }
        }
        let d = model.get_real(vr(&*model, "d")).unwrap();
        let critical = model.get_integer(vr(&*model, "critical_human")).unwrap();
        assert_eq!(d, best.0);
        assert_eq!(critical as usize, best.1);
    }
}

#[test]
fn human_sources_are_not_multiplied() {
    let all = builtin_configs();
    let extra = multi_human_configs(&all, 3);
    assert!(extra.iter().all(|c| c.kind == ModelKind::SafetyController));
    let ids: Vec<_> = extra.iter().map(|c| c.model_identifier()).collect();
    assert_eq!(
        ids,
        ["SafetyController_m16ib_h3", "SafetyController_planar2_h3"]
    );
}
