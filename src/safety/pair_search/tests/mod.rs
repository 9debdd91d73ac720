//! Tests of the pair search: its bounds hold against exact distances and rates, and its
//! culling never drops a pair whose row the controller would write.

mod culling_tests;
mod reach_tests;
mod scene_tests;
mod walker_tests;

use crate::geometry::{CapsuleMotion, Vec3};
use crate::math::SplitMix64;
use crate::predict::{HumanPredictor, PredictorSettings};
use crate::robot::{JointVector, Robot};
use crate::safety::control_map::InputBox;
use crate::safety::index::SafetyIndex;
use crate::safety::io::ControllerInputs;
use crate::safety::settings::{Criterion, SafetySettings};

use super::near_pairs::NearPairs;
use super::scene::Scene;
use super::PairCulling;

/// A random unit vector.
pub(super) fn direction(rng: &mut SplitMix64) -> Vec3 {
    loop {
        let v = Vec3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        );
        if v.norm() > 0.1 && v.norm() <= 1.0 {
            return v.normalize();
        }
    }
}

/// Random index form, criterion, look-ahead and sample time.
pub(super) fn settings(rng: &mut SplitMix64, radius: f64) -> SafetySettings {
    let index = if rng.uniform(0.0, 1.0) < 0.5 {
        SafetyIndex::Quadratic {
            k_d: rng.uniform(0.02, 2.0),
        }
    } else {
        SafetyIndex::General {
            c: [1.5, 2.0, 3.0][(rng.next_u64() % 3) as usize],
            k1: rng.uniform(0.02, 2.0),
        }
    };
    let criterion = [
        Criterion::Reactive,
        Criterion::ForwardLooking,
        Criterion::Both,
    ][(rng.next_u64() % 3) as usize];
    let dt = [0.001, 0.01, 0.05][(rng.next_u64() % 3) as usize];
    let horizon = [dt, 0.1, 0.3, 0.6, 1.0][(rng.next_u64() % 5) as usize];
    SafetySettings::new(vec![radius], vec![rng.uniform(0.05, 0.4)], dt)
        .index(index)
        .criterion(criterion)
        .horizon(Some(horizon))
}

/// Robot state with `u_ref` in the input box, joints up to `joint_speed` (rad/s), and one
/// human capsule near a random robot capsule, closing fast or slow.
pub(super) fn case(
    robot: &Robot,
    rng: &mut SplitMix64,
    joint_speed: f64,
) -> (ControllerInputs, f64) {
    let mut inputs = ControllerInputs::new(1);
    let bounds = InputBox::of(robot);
    let speed = [0.2, 1.0, joint_speed][(rng.next_u64() % 3) as usize];
    for j in 0..robot.dof() {
        inputs.q[j] = rng.uniform(-2.5, 2.5);
        inputs.dq[j] = rng.uniform(-speed, speed);
        inputs.u_ref[j] = rng.uniform(bounds.lo[j], bounds.hi[j]);
    }
    let kin = robot.forward_kinematics(&inputs.q);
    let i = (rng.next_u64() % robot.capsule_count() as u64) as usize;
    let capsule = robot.capsule_world(&kin, i);
    let centre = (capsule.segment.a + capsule.segment.b) * 0.5;
    let out = direction(rng);
    let a = centre + out * (capsule.radius + rng.uniform(0.0, 3.0));
    let b = a + direction(rng) * rng.uniform(0.0, 0.5);
    let human_speed = rng.uniform(0.0, 3.0);
    let toward = -out * human_speed + direction(rng) * rng.uniform(0.0, 0.5);
    inputs.human[0] = CapsuleMotion {
        a,
        b,
        va: toward,
        vb: toward + direction(rng) * rng.uniform(0.0, 0.3),
    };
    (inputs, rng.uniform(0.0, 0.2))
}

/// The scene of `robot` at `inputs` (joint accelerations `ddq_ref`, the humans' measured
/// velocities) and a culled pair search over it after [`NearPairs::bound`].
pub(super) fn bounded_search(
    robot: &Robot,
    inputs: &ControllerInputs,
    settings: &SafetySettings,
    ddq_ref: &JointVector,
) -> (Scene, NearPairs) {
    let (n_robot, n_human) = (robot.capsule_count(), inputs.human.len());
    let kin = robot.forward_kinematics(&inputs.q);
    let mut scene = Scene::new(n_robot, n_human);
    scene.update_robot(robot, &kin, &inputs.dq, ddq_ref);
    let predictor = HumanPredictor::new(2 * n_human, PredictorSettings::default()).unwrap();
    scene.update_human(inputs, settings, &predictor);
    let mut pairs = NearPairs::new(n_robot, n_human, PairCulling::Culled);
    pairs.bound(&scene, settings);
    (scene, pairs)
}
