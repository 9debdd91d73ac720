//! What the methods read of one measured pair: its distance, the rate of the distance, and
//! the distance's second derivative as an affine function of the input.

use crate::geometry::CapsuleContact;
use crate::robot::JointVector;

use super::super::distance_rate::{motion_rate, SegmentDirection};
use super::super::pair_search::near_pairs::PairIndex;
use super::super::safety_rows::RowSources;

/// One pair's motion: `d`, `d'` and `d''(u) = d_ddot_free - gain . u` (`gain = A^T J_c^T n`,
/// `J_c` the Jacobian of the robot's closest point, `n` the unit normal towards the human).
#[derive(Clone, Copy, Debug)]
pub struct PairMotion {
    /// Surface distance `d` (m).
    pub d: f64,
    /// Its rate `d'` (m/s).
    pub d_dot: f64,
    /// `d''` at zero input (m/s^2): the robot's drift and bias accelerations, the human's
    /// acceleration over the last sample and the turning of the normal.
    pub d_ddot_free: f64,
    /// The gain of `u` on the robot point's acceleration along the normal (m/s^2 per unit of
    /// input): `d''` falls by `gain . u`.
    pub gain: JointVector,
    /// `J_c^T n` (m per rad): the gain of the joint speeds on the robot point's speed towards
    /// the human.
    pub speed_gain: JointVector,
    /// The robot point's speed towards the human, `n . J_c dq` (m/s).
    pub robot_approach: f64,
    /// The pair's `d_min` (m).
    pub dmin: f64,
}

impl RowSources<'_> {
    /// The motion of `pair`, measured by the pair search (its robot capsule refined).
    pub(in super::super) fn pair_motion(&self, pair: PairIndex) -> PairMotion {
        let contact: &CapsuleContact = self.pairs.contact(pair);
        let robot = &self.scene.robot[pair.robot];
        debug_assert!(robot.refined, "a method's pair without its Jacobians");
        let human = &self.scene.human[pair.human];
        let robot_dir = SegmentDirection {
            rho_a: robot.motion.va,
            rho_b: robot.motion.vb,
            alpha_a: self.map.drift_acceleration(&robot.bias_a, &robot.jac_a),
            alpha_b: self.map.drift_acceleration(&robot.bias_b, &robot.jac_b),
        };
        let [alpha_a, alpha_b] = self.history.acceleration(pair.human);
        let human_dir = SegmentDirection {
            rho_a: human.va,
            rho_b: human.vb,
            alpha_a,
            alpha_b,
        };
        let rate = motion_rate(contact, &robot.motion, human, &robot_dir, &human_dir);
        let (w0, w1, n) = (1.0 - contact.s, contact.s, contact.normal);
        let jac_c = robot.jac_a * w0 + robot.jac_b * w1;
        let speed_gain: JointVector = jac_c.transpose() * n;
        PairMotion {
            d: contact.distance,
            d_dot: rate.d,
            d_ddot_free: rate.d_dot,
            gain: self.map.input_gain(&speed_gain),
            speed_gain,
            robot_approach: n.dot(&robot.motion.velocity_at(contact.s)),
            dmin: self.pairs.dmin(pair.human),
        }
    }

    /// Every measured pair, robot-major (the methods measure every pair).
    pub(in super::super) fn measured_pairs(&self) -> impl Iterator<Item = PairIndex> + '_ {
        let n_human = self.scene.human.len();
        (0..self.scene.robot.len())
            .flat_map(move |robot| (0..n_human).map(move |human| PairIndex { robot, human }))
            .filter(|&pair| self.pairs.measured_contact(pair).is_some())
    }
}
