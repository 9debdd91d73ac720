//! The safety index of one pair as a function of the full robot and human state, and its
//! exact gradient (for analysis, tests and users who build their own constraints).

use crate::geometry::{capsule_distance, Capsule, CapsuleMotion, Vec3};
use crate::robot::{JointVector, Kinematics, Robot};

use super::distance_rate::{distance_dot, pair_rate, SegmentDirection};
use super::index::SafetyIndex;

/// Gradient of phi with respect to every state variable of one pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhiGradient {
    /// d phi / d q (per rad).
    pub q: JointVector,
    /// d phi / d dq (per rad/s).
    pub dq: JointVector,
    /// d phi / d (human endpoint a) (per m).
    pub human_a: Vec3,
    /// d phi / d (human endpoint b) (per m).
    pub human_b: Vec3,
    /// d phi / d (velocity of a) (per m/s).
    pub human_va: Vec3,
    /// d phi / d (velocity of b) (per m/s).
    pub human_vb: Vec3,
}

/// Where a pair is evaluated: robot capsule, robot state, human capsule and index parameters.
#[derive(Clone, Copy, Debug)]
pub struct PairState<'a> {
    /// The robot.
    pub robot: &'a Robot,
    /// 0-based robot capsule.
    pub capsule: usize,
    /// Joint positions (rad).
    pub q: JointVector,
    /// Joint velocities (rad/s).
    pub dq: JointVector,
    /// Human capsule endpoints and velocities.
    pub human: CapsuleMotion,
    /// Human capsule radius (m).
    pub human_radius: f64,
    /// Safety index form.
    pub index: SafetyIndex,
    /// Minimum distance of the pair (m).
    pub dmin: f64,
    /// Margin gamma.
    pub gamma: f64,
}

struct PairGeometry {
    kin: Kinematics,
    link: usize,
    motion: CapsuleMotion,
    contact: crate::geometry::CapsuleContact,
}

fn geometry(state: &PairState) -> PairGeometry {
    let robot = state.robot;
    let kin = robot.forward_kinematics(&state.q);
    let capsule = robot.capsule_world(&kin, state.capsule);
    let link = robot.capsule(state.capsule).link;
    let (a, b) = (capsule.segment.a, capsule.segment.b);
    let va = robot.point_jacobian(&kin, link, &a) * state.dq;
    let vb = robot.point_jacobian(&kin, link, &b) * state.dq;
    let human = Capsule::new(state.human.a, state.human.b, state.human_radius);
    let contact = capsule_distance(&capsule, &human);
    PairGeometry {
        kin,
        link,
        motion: CapsuleMotion { a, b, va, vb },
        contact,
    }
}

/// phi of one pair (eq. 7) at the given state.
pub fn pair_phi(state: &PairState) -> f64 {
    let g = geometry(state);
    let d_dot = distance_dot(&g.contact, &g.motion, &state.human);
    state
        .index
        .evaluate(g.contact.distance, d_dot, state.dmin, state.gamma)
        .phi
}

/// Exact gradient of [`pair_phi`], including the sliding of the closest points.
pub fn phi_gradient(state: &PairState) -> PhiGradient {
    let g = geometry(state);
    let robot = state.robot;
    let d_dot = distance_dot(&g.contact, &g.motion, &state.human);
    let value = state
        .index
        .evaluate(g.contact.distance, d_dot, state.dmin, state.gamma);
    let along = |dp: SegmentDirection, dh: SegmentDirection| {
        let rate = pair_rate(&g.contact, &g.motion, &state.human, &dp, &dh);
        value.dphi_dd * rate.d + value.dphi_ddot * rate.d_dot
    };
    let none = SegmentDirection::default();
    let (a, b) = (g.motion.a, g.motion.b);
    let jac_a = robot.point_jacobian(&g.kin, g.link, &a);
    let jac_b = robot.point_jacobian(&g.kin, g.link, &b);
    let mut grad = PhiGradient {
        q: JointVector::zeros(),
        dq: JointVector::zeros(),
        human_a: Vec3::zeros(),
        human_b: Vec3::zeros(),
        human_va: Vec3::zeros(),
        human_vb: Vec3::zeros(),
    };
    for i in 0..robot.dof() {
        let moved = SegmentDirection {
            rho_a: jac_a.column(i).into(),
            rho_b: jac_b.column(i).into(),
            alpha_a: velocity_partial(&g.kin, g.link, &a, &state.dq, i),
            alpha_b: velocity_partial(&g.kin, g.link, &b, &state.dq, i),
        };
        grad.q[i] = along(moved, none);
        let sped = SegmentDirection {
            alpha_a: jac_a.column(i).into(),
            alpha_b: jac_b.column(i).into(),
            ..none
        };
        grad.dq[i] = along(sped, none);
    }
    for k in 0..3 {
        let e = Vec3::ith(k, 1.0);
        grad.human_a[k] = along(none, SegmentDirection { rho_a: e, ..none });
        grad.human_b[k] = along(none, SegmentDirection { rho_b: e, ..none });
        grad.human_va[k] = along(none, SegmentDirection { alpha_a: e, ..none });
        grad.human_vb[k] = along(none, SegmentDirection { alpha_b: e, ..none });
    }
    grad
}

/// d/dq_i of the velocity `J(q) dq` of the material point at `p` fixed in frame `link`.
///
/// Joint j turns about `z_j` through `o_j` (frame j, 0-based; frame 0 is the base); turning
/// joint i rotates every frame after it, so `dz_j = z_i x z_j` and `d(p - o_j) = z_i x (p - o_j)`
/// for j > i, and `d(p - o_j) = z_i x (p - o_i)` for j <= i.
fn velocity_partial(kin: &Kinematics, link: usize, p: &Vec3, dq: &JointVector, i: usize) -> Vec3 {
    if i >= link {
        return Vec3::zeros();
    }
    let axis = |j: usize| kin.frames[j].rotation * Vec3::z();
    let origin = |j: usize| kin.frames[j].translation.vector;
    let (z_i, o_i) = (axis(i), origin(i));
    let mut partial = Vec3::zeros();
    for j in 0..link {
        let (z_j, r_j) = (axis(j), p - origin(j));
        let term = if j > i {
            z_i.cross(&z_j).cross(&r_j) + z_j.cross(&z_i.cross(&r_j))
        } else {
            z_j.cross(&z_i.cross(&(p - o_i)))
        };
        partial += term * dq[j];
    }
    partial
}
