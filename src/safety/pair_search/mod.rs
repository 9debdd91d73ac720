//! The near-pair search of one step, one stage: which robot/human capsule pairs need their
//! exact distance and may need a constraint row, and the critical pair (eq. 6).
//!
//! [`PairSearch::run`] works in a fixed order, each step only as far as the one before
//! leaves something to do:
//! 1. bound: balls around every robot capsule and the whole robot, per walker its speeds and
//!    a slab gap, so that a far walker costs one test;
//! 2. mark near humans: the human capsules whose phi could reach zero against the whole
//!    robot or that could be within their `dmin` of it (only their pairs can need a row);
//! 3. bound capsules: cheap per robot capsule speed and acceleration bounds, no Jacobians;
//! 4. mark pairs: with those bounds, per robot capsule up to its first pair that may need
//!    a row (enough to know which capsules to refine);
//! 5. refine: Jacobians, velocities and bias accelerations of those capsules only;
//! 6. re-mark: every pair of a refined capsule with its exact bounds (the cheap bounds are
//!    upper bounds and the marking is monotone, so this marks what one exact pass would);
//! 7. measure: exact distances of the marked pairs and of those possibly below `dmin`, then
//!    the critical pair by branch and bound;
//! 8. refine below dmin: a capsule in a pair below its `dmin` gets a no-approach row, which
//!    needs its bias accelerations;
//! 9. move the critical robot capsule: the critical pair's rate needs its velocities.
//!
//! With [`PairCulling::Exhaustive`] steps 2 to 6 mark every pair and refine every capsule.

mod critical;
mod marking;
pub(super) mod near_pairs;
mod reach;
pub(super) mod scene;
mod slabs;
mod walkers;

#[cfg(test)]
mod tests;

pub use critical::CriticalPair;

use crate::predict::HumanPredictor;
use crate::robot::{JointVector, Kinematics, Robot};

use super::human_history::HumanHistory;
use super::io::ControllerInputs;
use super::settings::SafetySettings;
use near_pairs::{NearPairs, PairIndex};
use scene::Scene;

/// Which pairs the search measures and gives the chance of a constraint row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum PairCulling {
    /// Only the pairs whose bounds say they could matter (the controller's search).
    Culled,
    /// Every pair: the reference without culling that the culled search must answer bit for
    /// bit (tests).
    Exhaustive,
}

/// The near-pair search stage: the moving capsules of a step and the pairs found among them.
pub(super) struct PairSearch {
    /// Robot and human capsules of the last step and how fast they move.
    scene: Scene,
    /// Pair distances and which pairs may need a constraint row.
    pairs: NearPairs,
}

impl PairSearch {
    /// A search over `n_robot` x `n_human` pairs with the policy `culling`.
    pub fn new(n_robot: usize, n_human: usize, culling: PairCulling) -> Self {
        Self {
            scene: Scene::new(n_robot, n_human),
            pairs: NearPairs::new(n_robot, n_human, culling),
        }
    }

    /// The capsules of the last step (what the rows read of them).
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The pairs of the last step (what the rows read of them).
    pub fn pairs(&self) -> &NearPairs {
        &self.pairs
    }

    /// The moving capsules of a step, before [`Self::run`]: the robot's world capsules at
    /// `kin`'s posture and its whole-robot motion bounds at `inputs.dq` and `ddq_ref` (the
    /// joint accelerations under `u_ref`), see [`Scene::update_robot`]; the human capsules
    /// with the measured velocities or the predictor's estimates, see [`Scene::update_human`].
    pub fn update_scene(
        &mut self,
        (robot, kin): (&Robot, &Kinematics),
        inputs: &ControllerInputs,
        ddq_ref: &JointVector,
        (settings, predictor): (&SafetySettings, &HumanPredictor),
    ) {
        self.scene.update_robot(robot, kin, &inputs.dq, ddq_ref);
        self.scene.update_human(inputs, settings, predictor);
    }

    /// The whole search of a step in its fixed order (see the module doc), after
    /// [`Self::update_scene`]; `motion` is `(dq, ddq_ref)`. The
    /// near human capsules get their accelerations computed in `history`.
    pub fn run(
        &mut self,
        robot: &Robot,
        kin: &Kinematics,
        settings: &SafetySettings,
        history: &mut HumanHistory,
        motion: (&JointVector, &JointVector),
    ) {
        let (scene, pairs) = (&mut self.scene, &mut self.pairs);
        pairs.bound(scene, settings);
        match pairs.culling {
            PairCulling::Culled => {
                pairs.mark_near_humans(scene, settings, history);
                if !pairs.near_humans().is_empty() {
                    mark_culled_pairs(scene, pairs, (robot, kin), settings, motion);
                }
            }
            PairCulling::Exhaustive => {
                mark_every_pair(scene, pairs, (robot, kin), (settings, history), motion);
            }
        }
        pairs.measure(scene, settings);
        // The critical pair's rate needs the robot's velocities, a no-approach row its bias
        // accelerations too.
        for i in 0..scene.robot.len() {
            if pairs.robot_in_row_reach(i) {
                scene.refine_robot(robot, kin, motion, i);
            }
        }
        if let Some(critical) = pairs.critical() {
            scene.move_robot(robot, kin, motion.0, critical.robot);
        }
    }

    /// The critical pair of the last [`Self::run`] (the first in pair order on a tie).
    pub fn critical(&self) -> Option<PairIndex> {
        self.pairs.critical()
    }

    /// [`Self::critical`] with its distance.
    pub fn critical_pair(&self) -> Option<CriticalPair> {
        self.pairs.critical_pair()
    }
}

/// Steps 3 to 6 of the culled search (some human capsule is near): the pairs with each robot
/// capsule's cheap bounds, then the capsules with a pair that may need a row refined and their
/// pairs marked again with the exact bounds.
fn mark_culled_pairs(
    scene: &mut Scene,
    pairs: &mut NearPairs,
    (robot, kin): (&Robot, &Kinematics),
    settings: &SafetySettings,
    motion: (&JointVector, &JointVector),
) {
    scene.bound_capsules(robot, kin, motion);
    pairs.mark_pairs(scene, settings);
    let mut refined = false;
    for i in 0..scene.robot.len() {
        if pairs.robot_may_need_row(i) {
            scene.refine_robot(robot, kin, motion, i);
            refined = true;
        }
    }
    // Without a refined capsule the bounds are unchanged and so would be the marks.
    if refined {
        pairs.mark_refined_pairs(scene, settings);
    }
}

/// Steps 2 to 6 of the exhaustive search: every pair marked, every robot capsule refined.
/// Out of line and cold: only the tests' reference runs it, and the culled step's code stays
/// as small as without it.
#[cold]
#[inline(never)]
fn mark_every_pair(
    scene: &mut Scene,
    pairs: &mut NearPairs,
    (robot, kin): (&Robot, &Kinematics),
    (settings, history): (&SafetySettings, &mut HumanHistory),
    motion: (&JointVector, &JointVector),
) {
    pairs.mark_every_pair(scene, settings, history);
    if pairs.near_humans().is_empty() {
        return;
    }
    scene.bound_capsules(robot, kin, motion);
    for i in 0..scene.robot.len() {
        scene.refine_robot(robot, kin, motion, i);
    }
}
