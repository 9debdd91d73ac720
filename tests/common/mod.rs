//! Fixtures shared by the integration tests.

use corobot_safety::geometry::{CapsuleMotion, Vec3};
use corobot_safety::human::HumanDescription;
use corobot_safety::robot::{JointVector, Robot};
use corobot_safety::safety::{Controller, ControllerInputs, SafetyIndex, SafetySettings};

/// `(dmin, gamma, k_d)` of the case-B run the hopeless-pair fixture was recorded in.
#[allow(dead_code)]
pub const HOPELESS_PAIR_INDEX: (f64, f64, f64) = (0.2, 1.0, 0.5);

/// The m16ib controller with body10 human and the settings of the hopeless-pair fixture.
#[allow(dead_code)]
pub fn hopeless_pair_controller() -> Controller {
    let robot = Robot::builtin("m16ib").unwrap();
    let human = HumanDescription::body10();
    let radius = human.capsules.iter().map(|c| c.radius).collect();
    let dmin = human.capsules.iter().map(|c| c.min_distance).collect();
    let (uniform_dmin, gamma, k_d) = HOPELESS_PAIR_INDEX;
    let settings = SafetySettings::new(radius, dmin, robot.sample_time())
        .dmin(uniform_dmin)
        .gamma(gamma)
        .index(SafetyIndex::Quadratic { k_d });
    Controller::new(robot, settings).unwrap()
}

#[allow(dead_code)]
/// The two recorded controller inputs of `tests/data/hopeless_pair_step.json`.
pub fn hopeless_pair_fixture() -> Vec<ControllerInputs> {
    let text = include_str!("../data/hopeless_pair_step.json");
    let doc: serde_json::Value = serde_json::from_str(text).unwrap();
    let vec3 = |v: &serde_json::Value| Vec3::from_iterator((0..3).map(|k| v[k].as_f64().unwrap()));
    let joints = |v: &serde_json::Value| {
        let mut out = JointVector::zeros();
        for j in 0..6 {
            out[j] = v[j].as_f64().unwrap();
        }
        out
    };
    doc["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|step| {
            let mut inputs = ControllerInputs::new(10);
            inputs.q = joints(&step["q"]);
            inputs.dq = joints(&step["dq"]);
            inputs.u_ref = joints(&step["u_ref"]);
            for (slot, h) in inputs
                .human
                .iter_mut()
                .zip(step["human"].as_array().unwrap())
            {
                *slot = CapsuleMotion {
                    a: vec3(&h["a"]),
                    b: vec3(&h["b"]),
                    va: vec3(&h["va"]),
                    vb: vec3(&h["vb"]),
                };
            }
            inputs
        })
        .collect()
}
