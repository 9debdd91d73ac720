//! Cheap upper bounds on how fast robot capsule endpoints move and accelerate, from the
//! distances of the points to the joints that move them: no Jacobian needed.

use crate::geometry::{Ball, Vec3};
use crate::robot::{JointVector, Kinematics, Robot};

use super::super::tolerances::MOTION_BOUND_INFLATION;
use super::scene::RobotCapsuleState;

/// Upper bounds on the speed (m/s) and on the acceleration under the joint acceleration
/// `ddq` (m/s^2) of every endpoint of `capsules` (the world capsules of `robot` at the posture
/// of `kin`). Joint `k` moves the capsules of links `> k`; with `R_k` the reach of a ball
/// around their endpoints from the joint's origin (`|c_k - o_k| + r_k`), every endpoint `p`
/// has `|p - o_k| <= R_k`, so the bounds of [`endpoints_bounds`] are at most
/// `sum_k |dq_k| R_k`, `sum_k |ddq_k| R_k` and `2 W^2 max_k R_k` (`W` the sum of the moving
/// joints' `|dq_k|`). One norm per capsule and per joint instead of per endpoint and joint.
pub(super) fn whole_robot_bounds(
    robot: &Robot,
    kin: &Kinematics,
    capsules: &[RobotCapsuleState],
    (dq, ddq): (&JointVector, &JointVector),
) -> (f64, f64) {
    let mut moved: Option<Ball> = None;
    let (mut speed, mut driven, mut speed_sum, mut reach_max) = (0.0, 0.0, 0.0, 0.0f64);
    let mut tip_first = robot.capsules_tip_first().iter().peekable();
    for k in (0..kin.dof).rev() {
        while let Some(&(_, i)) = tip_first.next_if(|&&(link, _)| link == k + 1) {
            let ball = capsules[i].segment_ball;
            moved = Some(moved.map_or(ball, |m| m.union(ball)));
        }
        let Some(ball) = moved else { continue };
        let (joint, frame) = (kin.joint_origin(k), kin.origin(k));
        let reach = ball.reach_from(&joint);
        // Equal for a DH chain: the joint sits at its frame's origin.
        let frame_reach = if frame == joint {
            reach
        } else {
            ball.reach_from(&frame)
        };
        speed += dq[k].abs() * reach;
        driven += ddq[k].abs() * reach;
        speed_sum += dq[k].abs();
        reach_max = reach_max.max(frame_reach);
    }
    let inflate = MOTION_BOUND_INFLATION;
    let bias = 2.0 * speed_sum * speed_sum * reach_max;
    (speed * inflate, (driven + bias) * inflate)
}

/// Upper bounds on the speed `|J dq|` (m/s), on `|J ddq|` (m/s^2) and on `|J' dq|` (m/s^2)
/// of each point `p` of `points` fixed to `link`. Column `k` of `J` is `a_k x (p - o_k)`
/// with a unit axis `a_k`, so `|J x| <= sum_k |x_k| |p - o_k|`. With `W = sum |dq_k|` and
/// `L` the largest distance of `p` from the origins of the frames that move it, both the
/// turning of each joint axis and the relative velocity of `p` about it are at most `W L`,
/// so `|J' dq| <= sum_k |dq_k| 2 W L = 2 W^2 L`. Each inflated by a part in a million
/// against rounding. A DH joint sits at its frame's origin: one distance serves both sums.
/// One pass over the joints serves every point (each point's sums in the same order as
/// alone).
pub(super) fn endpoints_bounds<const N: usize>(
    kin: &Kinematics,
    link: usize,
    (dq, ddq): (&JointVector, &JointVector),
    points: [&Vec3; N],
) -> [(f64, f64, f64); N] {
    let (mut speed, mut driven, mut reach_max) = ([0.0; N], [0.0; N], [0.0f64; N]);
    for k in 0..link {
        let joint = kin.joint_origin(k);
        let frame = kin.origin(k);
        // Equal points (up to the sign of a zero) are equally far from p.
        let at_joint = frame == joint;
        let (dq_k, ddq_k) = (dq[k].abs(), ddq[k].abs());
        for (n, p) in points.iter().enumerate() {
            let reach = (*p - joint).norm();
            speed[n] += dq_k * reach;
            driven[n] += ddq_k * reach;
            let frame_reach = if at_joint { reach } else { (*p - frame).norm() };
            reach_max[n] = reach_max[n].max(frame_reach);
        }
    }
    let speed_sum: f64 = dq.iter().take(link).map(|x| x.abs()).sum();
    let inflate = MOTION_BOUND_INFLATION;
    std::array::from_fn(|n| {
        let bias = 2.0 * speed_sum * speed_sum * reach_max[n] * inflate;
        (speed[n] * inflate, driven[n] * inflate, bias)
    })
}

/// [`endpoints_bounds`] of the one point `p` (tests).
#[cfg(test)]
pub(super) fn endpoint_bounds(
    kin: &Kinematics,
    link: usize,
    motion: (&JointVector, &JointVector),
    p: &Vec3,
) -> (f64, f64, f64) {
    endpoints_bounds(kin, link, motion, [p])[0]
}
