//! The pairs of the near human capsules that may need a constraint row: marked with each
//! robot capsule's cheap bounds, then again with the exact bounds of the refined capsules.

use crate::geometry::{approach_speed_bound, Ball, CapsuleMotion};

use super::super::settings::{SafetySettings, VelocitySource};
use super::near_pairs::{NearHuman, NearPairs};
use super::reach::{reach_limit, turning_bound, Closing, PairReach, Turning};
use super::scene::{RobotCapsuleState, Scene};

impl NearPairs {
    /// A distance (m) beyond which no pair of a robot capsule with endpoint speed bound
    /// `speed` (m/s), acceleration bound `accel` (m/s^2), axis turning bound `turn` (rad/s)
    /// and `radius` (m) and a near human capsule can reach zero, so [`Self::mark_pairs_of`]
    /// skips the pair's [`PairReach::could_reach_zero`]: the [`reach_limit`] of the near
    /// humans' largest bounds, which every pair's are at most.
    pub(super) fn pair_reach_limit(
        &self,
        settings: &SafetySettings,
        (speed, accel, turn, radius): (f64, f64, f64, f64),
    ) -> f64 {
        let most = &self.near_most;
        let turn = Turning {
            rate: turn + most.turn,
            radii: radius + most.radius,
        };
        let (closing, accel) = (speed + most.speed, accel + most.accel);
        reach_limit(settings, self.look_ahead, closing, accel, turn, most.dmin)
    }

    /// Mark, with the scene's per-capsule bounds (after [`Scene::bound_capsules`]), the
    /// pairs of the near human capsules whose phi could reach zero within a sample, per robot
    /// capsule up to its first marked pair: enough for [`Self::robot_may_need_row`], and every
    /// capsule with a marked pair is then refined and marked again with
    /// [`Self::mark_refined_pairs`] (its later pairs hold stale marks until then). Larger
    /// bounds mark a superset.
    pub fn mark_pairs(&mut self, scene: &Scene, settings: &SafetySettings) {
        for i in 0..self.robot_spheres.len() {
            self.mark_pairs_of(i, scene, settings, false);
        }
    }

    /// Every pair of the robot capsules refined since [`Self::mark_pairs`], with their exact
    /// bounds: the other capsules' bounds, hence their marks, are unchanged.
    pub fn mark_refined_pairs(&mut self, scene: &Scene, settings: &SafetySettings) {
        for i in 0..self.robot_spheres.len() {
            if scene.robot[i].refined {
                self.mark_pairs_of(i, scene, settings, true);
            }
        }
    }

    /// The pairs of robot capsule `i` and the near human capsules, all of them (`complete`)
    /// or up to the first marked one.
    fn mark_pairs_of(
        &mut self,
        i: usize,
        scene: &Scene,
        settings: &SafetySettings,
        complete: bool,
    ) {
        let robot = self.robot_pair_bounds(i, scene, settings, complete);
        let row = i * self.n_human;
        for near in &self.near_bounds {
            let k = row + near.j;
            let (lower_bound, marked) = robot.mark(near, &scene.human, settings);
            self.lower_bounds[k] = lower_bound;
            self.may_reach_zero[k] = marked;
            if marked && !complete {
                return;
            }
        }
    }

    /// The bounds of robot capsule `i` that the marking of its pairs reads.
    fn robot_pair_bounds<'a>(
        &self,
        i: usize,
        scene: &'a Scene,
        settings: &SafetySettings,
        complete: bool,
    ) -> RobotPairBounds<'a> {
        let (speed, accel) = (scene.robot_speed[i], scene.robot_accel[i]);
        let state = &scene.robot[i];
        // Exact once the capsule moved, else from the endpoint speed bound.
        let spread = if state.moving {
            (state.motion.vb - state.motion.va).norm()
        } else {
            2.0 * speed
        };
        let turn = turning_bound(spread, self.robot_lengths[i]).min(scene.robot_turns[i]);
        let radius = state.capsule.radius;
        let limit = self.pair_reach_limit(settings, (speed, accel, turn, radius));
        // With its endpoint velocities (and the humans' measured ones), the cone between the
        // axes bounds how fast each pair closes.
        let cone =
            complete && state.moving && settings.velocity_source != VelocitySource::Estimated;
        RobotPairBounds {
            state,
            speed,
            accel,
            turn,
            radius,
            sphere: self.robot_spheres[i],
            limit,
            cone,
            look_ahead: self.look_ahead,
        }
    }

    /// Whether some pair of robot capsule `i` may need a constraint row.
    pub fn robot_may_need_row(&self, i: usize) -> bool {
        let row = i * self.n_human;
        self.near_humans
            .iter()
            .any(|&j| self.may_reach_zero[row + j])
    }
}

/// The bounds of one robot capsule that the marking of its pairs reads (of
/// [`NearPairs::robot_pair_bounds`]).
struct RobotPairBounds<'a> {
    /// The capsule's state.
    state: &'a RobotCapsuleState,
    /// Its endpoint speed bound (m/s).
    speed: f64,
    /// Its endpoint acceleration bound (m/s^2).
    accel: f64,
    /// Its axis turning bound (rad/s).
    turn: f64,
    /// Its radius (m).
    radius: f64,
    /// Its bounding ball.
    sphere: Ball,
    /// The gap beyond which none of its pairs can reach zero (m).
    limit: f64,
    /// Whether the approach cone bounds each pair's closing.
    cone: bool,
    /// The look-ahead of the forward-looking criterion (s).
    look_ahead: f64,
}

impl RobotPairBounds<'_> {
    /// The ball lower bound of the distance of this capsule and the near human capsule
    /// `near` (`humans`: every human capsule's motion), and whether their phi could reach
    /// zero within a sample.
    #[inline(always)]
    fn mark(
        &self,
        near: &NearHuman,
        humans: &[CapsuleMotion],
        settings: &SafetySettings,
    ) -> (f64, bool) {
        let (robot_sphere, human_sphere) = (&self.sphere, &near.sphere);
        // Bit for bit `Ball::gap`: the norm of the negated difference is the same.
        let toward = human_sphere.centre - robot_sphere.centre;
        let centres = toward.norm();
        let lb = centres - robot_sphere.radius - human_sphere.radius;
        if lb > self.limit {
            return (lb, false);
        }
        let speed = self.speed + near.speed;
        let closing = if self.cone {
            // The balls' radii less the capsules' are the half axis lengths.
            let rho = (robot_sphere.radius - self.radius) + (human_sphere.radius - near.radius);
            let (motion, human) = (&self.state.motion, &humans[near.j]);
            let approach = approach_speed_bound(motion, human, (&toward, centres), rho, speed);
            Closing { approach, speed }
        } else {
            Closing::at_most(speed)
        };
        let accel = self.accel + near.accel;
        let turn = Turning {
            rate: self.turn + near.turn,
            radii: self.radius + near.radius,
        };
        let pair = PairReach {
            h: self.look_ahead,
            closing,
            accel,
            turn,
            dmin: near.dmin,
        };
        let marked = near.reaches && pair.could_reach_zero(settings, lb);
        (lb, marked)
    }
}
