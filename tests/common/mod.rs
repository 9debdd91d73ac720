//! Fixtures shared by the integration tests.

pub mod cdylib;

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

/// Default settings for `human`: its capsules' radii and minimum distances, sample time `dt` (s).
#[allow(dead_code)]
pub fn human_settings(human: &HumanDescription, dt: f64) -> SafetySettings {
    let radius = human.capsules.iter().map(|c| c.radius).collect();
    let dmin = human.capsules.iter().map(|c| c.min_distance).collect();
    SafetySettings::new(radius, dmin, dt)
}

/// The m16ib controller with body10 human and the settings of the hopeless-pair fixture.
#[allow(dead_code)]
pub fn hopeless_pair_controller() -> Controller {
    let robot = Robot::builtin("m16ib").unwrap();
    let human = HumanDescription::body10();
    let (uniform_dmin, gamma, k_d) = HOPELESS_PAIR_INDEX;
    let settings = human_settings(&human, robot.sample_time())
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

/// A random chain of `dof` URDF-style joints (random origins and axes) with a capsule per link.
#[allow(dead_code)]
pub fn random_origin_robot(rng: &mut rand::rngs::StdRng, dof: usize) -> Robot {
    use corobot_safety::robot::{DhJoint, InputKind, JointGeometry, LinkCapsule, RobotDescription};
    use rand::Rng;
    let mut unit = || rng.gen_range(-1.0..1.0);
    let joints = (0..dof)
        .map(|k| DhJoint {
            name: format!("j{k}"),
            geometry: JointGeometry::Origin {
                xyz: [0.3 * unit(), 0.3 * unit(), 0.3 * unit()],
                rpy: [3.0 * unit(), 1.5 * unit(), 3.0 * unit()],
                axis: [unit(), unit(), unit() + 2.0],
            },
            q_min: -3.0,
            q_max: 3.0,
            dq_max: 2.0,
            u_max: 10.0,
        })
        .collect();
    let capsules = (1..=dof)
        .map(|link| LinkCapsule {
            link,
            p1: [0.0; 3],
            p2: [0.2, 0.1, -0.1],
            radius: 0.05,
        })
        .collect();
    Robot::new(RobotDescription {
        name: "random".into(),
        description: String::new(),
        base: [0.1, -0.2, 0.3],
        joints,
        capsules,
        input: InputKind::Acceleration,
        dynamics: None,
        home: vec![0.0; dof],
        sample_time: 0.01,
        tool: [0.05, 0.0, 0.1],
    })
    .unwrap()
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
