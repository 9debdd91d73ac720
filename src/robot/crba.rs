//! Joint-space mass matrix M(q) by the composite rigid-body algorithm, in world coordinates.
//!
//! The links past joint j move as one rigid composite C_j (mass m, centre c, inertia I_c about
//! c) when only joint j accelerates. Turning it at unit rate about axis a_j through o_j takes
//! the momentum rate whose moment about joint i's point o_i is I_c a_j + m (c - o_i) x
//! (a_j x (c - o_j)); its component along a_i is M_ij for i <= j.

use super::kinematics::Kinematics;
use super::rigid_body::{MassProperties, WorldMasses};
use super::JointMatrix;

/// M(q) at the posture of `kin` with the link masses `masses` placed there.
pub(crate) fn mass_matrix(kin: &Kinematics, masses: &WorldMasses) -> JointMatrix {
    let dof = kin.dof;
    let mut mass_matrix = JointMatrix::zeros();
    let mut composite = MassProperties::NONE;
    for j in (0..dof).rev() {
        composite = composite.absorb(&MassProperties {
            mass: masses.mass[j],
            com: masses.com[j],
            inertia: masses.inertia[j],
        });
        let axis_j = kin.joint_axis(j);
        let linear = axis_j.cross(&(composite.com - kin.joint_origin(j))) * composite.mass;
        let angular = composite.inertia * axis_j;
        for i in 0..=j {
            let moment = angular + (composite.com - kin.joint_origin(i)).cross(&linear);
            let entry = kin.joint_axis(i).dot(&moment);
            mass_matrix[(i, j)] = entry;
            mass_matrix[(j, i)] = entry;
        }
    }
    mass_matrix
}
