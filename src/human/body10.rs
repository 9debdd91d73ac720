//! The 10-capsule standing human of the paper (VRsim `HumanCap.m`, REFERENCE.md table).
//!
//! Body frame: z up, feet at z = 0, the body axis at x = y = 0, facing +x, so the right side is
//! -y. A limb capsule runs from its start point along `Rx(tilt) (0, 0, length)`. The pose then
//! rotates the body by yaw about z and translates it by (x, y).

use std::f64::consts::{FRAC_PI_2, PI};

use super::{CapsuleMotion, HumanCapsuleSpec, HumanDescription, HumanPose, HumanPoseRate};
use crate::geometry::Vec3;

/// Part names of the 10 capsules, in order (capsule i of the paper is index i - 1).
pub const BODY10_PARTS: [&str; 10] = [
    "head",
    "trunk",
    "right upper arm",
    "right forearm",
    "left upper arm",
    "left forearm",
    "right thigh",
    "right calf",
    "left thigh",
    "left calf",
];

/// Capsule radii (m), same order as [`BODY10_PARTS`].
const RADII: [f64; 10] = [0.30, 0.22, 0.07, 0.07, 0.07, 0.07, 0.10, 0.08, 0.10, 0.08];

/// Case B's uniform minimum distance (m).
const MIN_DISTANCE: f64 = 0.2;

/// Head centre (m), a sphere.
const HEAD: [f64; 3] = [0.0, 0.0, 1.5];
/// Trunk axis endpoints (m).
const TRUNK: [[f64; 3]; 2] = [[0.0, 0.0, 0.80], [0.0, 0.0, 1.15]];

/// A limb: start point (m), tilt about x (rad), length (m).
struct Limb {
    start: [f64; 3],
    tilt: f64,
    length: f64,
}

impl Limb {
    /// The limb from `start` (m), tilted by `tilt` (rad) about x, `length` (m) long.
    const fn new(start: [f64; 3], tilt: f64, length: f64) -> Self {
        Limb {
            start,
            tilt,
            length,
        }
    }
}

/// Limbs of capsules 3..10 in order: right arm, left arm, right leg, left leg (upper first).
const LIMBS: [Limb; 8] = [
    Limb::new([0.0, -0.2, 1.2], PI - 0.3, 0.25),
    Limb::new([0.0, -0.3, 0.88], PI - 0.3, 0.23),
    Limb::new([0.0, 0.2, 1.2], PI + 0.3, 0.25),
    Limb::new([0.0, 0.3, 0.88], PI + 0.3, 0.23),
    Limb::new([0.0, -0.08, 0.65], PI - 0.2, 0.30),
    Limb::new([0.0, -0.16, 0.30], PI - 0.2, 0.27),
    Limb::new([0.0, 0.08, 0.65], PI + 0.2, 0.30),
    Limb::new([0.0, 0.16, 0.30], PI + 0.2, 0.27),
];

/// Index in [`LIMBS`] of the right upper arm and right forearm.
const RIGHT_UPPER: usize = 0;
const RIGHT_FORE: usize = 1;

/// Description of the body10 human.
pub(super) fn description() -> HumanDescription {
    let capsules = BODY10_PARTS
        .iter()
        .zip(RADII)
        .map(|(part, radius)| HumanCapsuleSpec {
            part: (*part).to_string(),
            radius,
            min_distance: MIN_DISTANCE,
        })
        .collect();
    HumanDescription {
        name: "body10".to_string(),
        capsules,
    }
}

fn vec(p: [f64; 3]) -> Vec3 {
    Vec3::new(p[0], p[1], p[2])
}

/// `Rx(tilt) (0, 0, 1)`: unit direction of a limb.
fn limb_direction(tilt: f64) -> Vec3 {
    Vec3::new(0.0, -tilt.sin(), tilt.cos())
}

/// A body-frame point and its derivative with respect to `arm_reach`.
#[derive(Clone, Copy)]
struct BodyPoint {
    p: Vec3,
    dp_dreach: Vec3,
}

impl BodyPoint {
    fn fixed(p: Vec3) -> Self {
        Self {
            p,
            dp_dreach: Vec3::zeros(),
        }
    }
}

/// Rodrigues rotation of `v` about the unit axis `n` by `angle`, and its derivative in `angle`.
fn rotate_about(n: &Vec3, v: &Vec3, angle: f64) -> (Vec3, Vec3) {
    let (s, c) = angle.sin_cos();
    let n_cross_v = n.cross(v);
    let n_dot_v = n.dot(v);
    let rotated = v * c + n_cross_v * s + n * (n_dot_v * (1.0 - c));
    let derivative = -v * s + n_cross_v * c + n * (n_dot_v * s);
    (rotated, derivative)
}

/// The right arm in the body frame for `reach` in [0, 1]: upper arm and forearm endpoints.
///
/// The whole arm turns about the shoulder by `angle = reach * pi/2` about the axis that takes
/// the hanging direction `d0` to the forward direction +x (they are perpendicular). The forearm
/// start slides from its table position (reach 0) to the elbow = upper arm end (reach 1), so the
/// raised arm is one continuous 0.48 m segment pointing forward; the hand's forward reach grows
/// monotonically with `reach`.
fn right_arm(reach: f64) -> [BodyPoint; 4] {
    let upper = &LIMBS[RIGHT_UPPER];
    let fore = &LIMBS[RIGHT_FORE];
    let shoulder = vec(upper.start);
    let d0 = limb_direction(upper.tilt);
    let axis = d0.cross(&Vec3::x());
    let angle = reach * FRAC_PI_2;
    let dangle = FRAC_PI_2;

    let (dir, ddir) = rotate_about(&axis, &d0, angle);
    let elbow = BodyPoint {
        p: shoulder + dir * upper.length,
        dp_dreach: ddir * (upper.length * dangle),
    };

    // Forearm start relative to the shoulder, before rotation: blend of table start and elbow.
    // The weight sin(angle) has zero slope at full reach, so the hand moves forward all the way
    // although the table's forearm starts 0.085 m beyond the elbow.
    let table_offset = vec(fore.start) - shoulder;
    let elbow_offset = d0 * upper.length;
    let weight = angle.sin();
    let dweight = angle.cos() * dangle;
    let offset = table_offset * (1.0 - weight) + elbow_offset * weight;
    let doffset = (elbow_offset - table_offset) * dweight;
    let (rot_offset, drot_offset) = rotate_about(&axis, &offset, angle);
    let (rot_doffset, _) = rotate_about(&axis, &doffset, angle);
    let fore_start = BodyPoint {
        p: shoulder + rot_offset,
        dp_dreach: drot_offset * dangle + rot_doffset,
    };
    // Forearm and upper arm share the tilt in the table, so the forearm runs along `dir` too.
    let fore_end = BodyPoint {
        p: fore_start.p + dir * fore.length,
        dp_dreach: fore_start.dp_dreach + ddir * (fore.length * dangle),
    };
    [BodyPoint::fixed(shoulder), elbow, fore_start, fore_end]
}

/// Endpoints of all 10 capsules in the body frame.
fn body_points(reach: f64) -> [[BodyPoint; 2]; 10] {
    let head = BodyPoint::fixed(vec(HEAD));
    let mut points = [[head, head]; 10];
    points[1] = [
        BodyPoint::fixed(vec(TRUNK[0])),
        BodyPoint::fixed(vec(TRUNK[1])),
    ];
    for (i, limb) in LIMBS.iter().enumerate() {
        let start = vec(limb.start);
        let end = start + limb_direction(limb.tilt) * limb.length;
        points[i + 2] = [BodyPoint::fixed(start), BodyPoint::fixed(end)];
    }
    let [shoulder, elbow, fore_start, fore_end] = right_arm(reach);
    points[RIGHT_UPPER + 2] = [shoulder, elbow];
    points[RIGHT_FORE + 2] = [fore_start, fore_end];
    points
}

/// World position and velocity of a body point under the planar pose and its rate.
fn to_world(
    point: &BodyPoint,
    pose: &HumanPose,
    rate: &HumanPoseRate,
    reach_rate: f64,
) -> (Vec3, Vec3) {
    let (s, c) = pose.yaw.sin_cos();
    let rotate = |v: &Vec3| Vec3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z);
    let rotated = rotate(&point.p);
    let position = rotated + Vec3::new(pose.x, pose.y, 0.0);
    // d/dt (Rz(yaw) p + t) = Rz p' + yaw' z x (Rz p) + t'.
    let spin = Vec3::new(-rate.yaw * rotated.y, rate.yaw * rotated.x, 0.0);
    let velocity = rotate(&(point.dp_dreach * reach_rate)) + spin + Vec3::new(rate.x, rate.y, 0.0);
    (position, velocity)
}

/// The 10 capsule axes of the body10 human at `pose` and their exact velocities under `rate`.
///
/// `arm_reach` outside [0, 1] is clamped, and then its rate does not move the arm (the clamped
/// reach is constant there). NaN in the pose propagates to NaN output, for downstream checks.
pub fn body10_motion(pose: &HumanPose, rate: &HumanPoseRate) -> [CapsuleMotion; 10] {
    let reach = pose.arm_reach.clamp(0.0, 1.0);
    let reach_rate = if pose.arm_reach < 0.0 || pose.arm_reach > 1.0 {
        0.0
    } else {
        rate.arm_reach
    };
    let points = body_points(reach);
    let mut out = [CapsuleMotion::default(); 10];
    for (motion, [pa, pb]) in out.iter_mut().zip(points.iter()) {
        let (a, va) = to_world(pa, pose, rate, reach_rate);
        let (b, vb) = to_world(pb, pose, rate, reach_rate);
        *motion = CapsuleMotion { a, b, va, vb };
    }
    out
}

/// The 10 capsule axes of the body10 human at `pose`, at rest (all velocities zero).
pub fn body10_capsules(pose: &HumanPose) -> [CapsuleMotion; 10] {
    body10_motion(pose, &HumanPoseRate::ZERO)
}
