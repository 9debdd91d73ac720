//! Forward-kinematics results and point Jacobians of a revolute chain.

use nalgebra::Isometry3;

use super::{JointVector, PointJacobian, MAX_DOF};
use crate::geometry::Vec3;

/// World poses of the base frame (index 0) and of every link frame (1..=dof), with the world
/// axis and a world point of every joint.
#[derive(Clone, Copy, Debug)]
pub struct Kinematics {
    /// `frames[i]` is link frame i in the world; only `0..=dof` are meaningful.
    pub frames: [Isometry3<f64>; MAX_DOF + 1],
    /// `joint_axes[j]` is the unit axis of joint j+1 (1-based) in the world.
    pub joint_axes: [Vec3; MAX_DOF],
    /// `joint_origins[j]` is a point on the axis of joint j+1, fixed in links j and j+1 (m).
    pub joint_origins: [Vec3; MAX_DOF],
    /// Number of joints.
    pub dof: usize,
}

impl Kinematics {
    /// Origin of frame `index` in the world (m).
    pub fn origin(&self, index: usize) -> Vec3 {
        self.frames[index].translation.vector
    }

    /// Unit z axis of frame `index` in the world (for a DH chain the axis of joint index + 1).
    pub fn z_axis(&self, index: usize) -> Vec3 {
        self.frames[index].rotation * Vec3::z()
    }

    /// Unit world axis of joint `j` (0-based).
    pub fn joint_axis(&self, j: usize) -> Vec3 {
        self.joint_axes[j]
    }

    /// World point on the axis of joint `j` (0-based) (m).
    pub fn joint_origin(&self, j: usize) -> Vec3 {
        self.joint_origins[j]
    }
}

/// Translational Jacobian of the point `p` fixed in frame `link` (see [`super::Robot::point_jacobian`]).
pub(crate) fn point_jacobian(kin: &Kinematics, link: usize, p: &Vec3) -> PointJacobian {
    let mut jacobian = PointJacobian::zeros();
    point_jacobian_into(kin, link, p, &mut jacobian);
    jacobian
}

/// [`point_jacobian`] written into `jacobian` (no 192-byte value to copy out on the per-step
/// path).
pub(crate) fn point_jacobian_into(
    kin: &Kinematics,
    link: usize,
    p: &Vec3,
    jacobian: &mut PointJacobian,
) {
    assert!(
        link <= kin.dof,
        "frame {link} beyond the {} joints",
        kin.dof
    );
    jacobian.fill(0.0);
    for j in 0..link {
        let column = kin.joint_axis(j).cross(&(p - kin.joint_origin(j)));
        jacobian.set_column(j, &column);
    }
}

/// Time derivative of [`point_jacobian`] along joint velocities `dq` (rad/s), same material point.
///
/// Column j is a_j x (p - o_j); its rate is (w_j x a_j) x (p - o_j) + a_j x (p' - o_j'), with
/// w_j the angular velocity of link j (which carries a_j) and o_j', p' the velocities of the
/// joint point and of the material point. Both follow from o_j' = o_{j-1}' + w_j x (o_j - o_{j-1}),
/// which holds because o_{j-1} and o_j are both fixed in link j (1-based joints, links 0..=dof).
pub(crate) fn point_jacobian_dot(
    kin: &Kinematics,
    dq: &JointVector,
    link: usize,
    p: &Vec3,
) -> PointJacobian {
    check_link(kin, link);
    let mut jacobian_dot = PointJacobian::zeros();
    if link == 0 {
        // A point on the base does not move.
        return jacobian_dot;
    }
    let velocities = ChainVelocities::new(kin, dq, link);
    let point_velocity = velocities.point(kin, link, p);
    for j in 0..link {
        let column = velocities.jacobian_dot_column(kin, j, p, &point_velocity);
        jacobian_dot.set_column(j, &column);
    }
    jacobian_dot
}

/// Angular velocities of links `0..=link` and velocities of the joint points `0..link` at
/// joint speeds `dq` (rad/s): `w_{j+1} = w_j + a_j dq_j`, `o_j' = o_{j-1}' + w_j x (o_j - o_{j-1})`.
/// Each entry depends only on the joints before it, so the whole chain's serve every link.
#[derive(Clone, Copy, Debug)]
pub struct ChainVelocities {
    /// `angular[b]`: angular velocity of link b (rad/s).
    angular: [Vec3; MAX_DOF + 1],
    /// `origin[j]`: velocity of the point of joint j (m/s).
    origin: [Vec3; MAX_DOF],
}

impl ChainVelocities {
    /// The velocities of the whole chain of `kin` at joint speeds `dq` (rad/s).
    pub fn of_chain(kin: &Kinematics, dq: &JointVector) -> Self {
        Self::new(kin, dq, kin.dof)
    }

    /// The velocities up to `link` (`1..=dof`).
    fn new(kin: &Kinematics, dq: &JointVector, link: usize) -> Self {
        let mut v = Self {
            angular: [Vec3::zeros(); MAX_DOF + 1],
            origin: [Vec3::zeros(); MAX_DOF],
        };
        for j in 0..link {
            v.angular[j + 1] = v.angular[j] + kin.joint_axis(j) * dq[j];
            if j > 0 {
                let lever = kin.joint_origin(j) - kin.joint_origin(j - 1);
                v.origin[j] = v.origin[j - 1] + v.angular[j].cross(&lever);
            }
        }
        v
    }

    /// Velocity of the material point `p` fixed to `link` (m/s).
    fn point(&self, kin: &Kinematics, link: usize, p: &Vec3) -> Vec3 {
        let last = link - 1;
        self.origin[last] + self.angular[link].cross(&(p - kin.joint_origin(last)))
    }

    /// Column j of the Jacobian rate of `p` moving at `point_velocity` (m/s).
    fn jacobian_dot_column(
        &self,
        kin: &Kinematics,
        j: usize,
        p: &Vec3,
        point_velocity: &Vec3,
    ) -> Vec3 {
        self.column_rate(kin, j, &self.axis_rate(kin, j), p, point_velocity)
    }

    /// The rate `w_j x a_j` of joint j's axis (1/s).
    fn axis_rate(&self, kin: &Kinematics, j: usize) -> Vec3 {
        self.angular[j].cross(&kin.joint_axis(j))
    }

    /// [`Self::jacobian_dot_column`] with the axis rate given.
    fn column_rate(
        &self,
        kin: &Kinematics,
        j: usize,
        axis_rate: &Vec3,
        p: &Vec3,
        point_velocity: &Vec3,
    ) -> Vec3 {
        let axis = kin.joint_axis(j);
        axis_rate.cross(&(p - kin.joint_origin(j))) + axis.cross(&(point_velocity - self.origin[j]))
    }
}

/// `J' dq` (m/s^2) of several points fixed to `link`: their accelerations at zero joint
/// acceleration, summed column by column in joint order without forming `J'`.
/// `velocities` are those of the whole chain ([`ChainVelocities::of_chain`]) at `dq`.
pub(crate) fn point_bias_accelerations<const N: usize>(
    kin: &Kinematics,
    velocities: &ChainVelocities,
    dq: &JointVector,
    link: usize,
    points: [&Vec3; N],
) -> [Vec3; N] {
    check_link(kin, link);
    let mut accelerations = [Vec3::zeros(); N];
    if link == 0 {
        return accelerations;
    }
    let point_velocities = points.map(|p| velocities.point(kin, link, p));
    // Joint by joint, each point's sum in joint order; the axis' turning serves every point.
    for j in 0..link {
        let axis_rate = velocities.axis_rate(kin, j);
        for ((p, v), acceleration) in points.iter().zip(&point_velocities).zip(&mut accelerations) {
            *acceleration += velocities.column_rate(kin, j, &axis_rate, p, v) * dq[j];
        }
    }
    accelerations
}

/// Panics if `link` is beyond the chain's frames.
fn check_link(kin: &Kinematics, link: usize) {
    assert!(
        link <= kin.dof,
        "frame {link} beyond the {} joints",
        kin.dof
    );
}
