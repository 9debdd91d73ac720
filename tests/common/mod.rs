//! Fixtures shared by the integration tests.

use corobot_safety::geometry::{CapsuleMotion, Vec3};
use corobot_safety::human::HumanDescription;
use corobot_safety::models::{Causality, FmuModel, Start, Variability, Variable};
use corobot_safety::robot::{JointVector, Robot};
use corobot_safety::safety::{
    Controller, ControllerInputs, ControllerOutputs, SafetyIndex, SafetySettings,
};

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

/// A variable with the given identity and no unit, bounds or type; described as "the NAME".
#[allow(dead_code)]
pub fn variable(
    name: &str,
    vr: u32,
    start: Start,
    causality: Causality,
    variability: Variability,
) -> Variable {
    Variable {
        name: name.into(),
        value_reference: vr,
        start,
        causality,
        variability,
        initial: None,
        unit: None,
        description: format!("the {name}"),
        min: None,
        max: None,
        declared_type: None,
        depends_on: None,
    }
}

/// Value reference of a model's variable by name.
#[allow(dead_code)]
pub fn vr(model: &dyn FmuModel, name: &str) -> u32 {
    model
        .variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

/// The discrete controller outputs (active, critical pair, status) of `got` equal `want`.
#[allow(dead_code)]
pub fn assert_same_discrete_outputs(got: &ControllerOutputs, want: &ControllerOutputs, what: &str) {
    assert_eq!(
        (
            got.active,
            got.critical_robot,
            got.critical_human,
            got.status
        ),
        (
            want.active,
            want.critical_robot,
            want.critical_human,
            want.status
        ),
        "{what}"
    );
}

/// One classical Runge-Kutta step of length `h` (s) of `q' = dq, dq' = accel(q, dq)`.
#[allow(dead_code)]
pub fn rk4_step(
    q: &mut JointVector,
    dq: &mut JointVector,
    h: f64,
    accel: impl Fn(&JointVector, &JointVector) -> JointVector,
) {
    let (k1q, k1v) = (*dq, accel(q, dq));
    let (k2q, k2v) = (
        *dq + k1v * (h / 2.0),
        accel(&(*q + k1q * (h / 2.0)), &(*dq + k1v * (h / 2.0))),
    );
    let (k3q, k3v) = (
        *dq + k2v * (h / 2.0),
        accel(&(*q + k2q * (h / 2.0)), &(*dq + k2v * (h / 2.0))),
    );
    let (k4q, k4v) = (*dq + k3v * h, accel(&(*q + k3q * h), &(*dq + k3v * h)));
    *q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (h / 6.0);
    *dq += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0);
}
