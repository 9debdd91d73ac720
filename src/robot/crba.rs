//! Joint-space mass matrix M(q) by the composite rigid-body algorithm, in world coordinates.
//!
//! The links past joint j move as one rigid composite C_j (mass m, centre c, inertia I_c about
//! c) when only joint j accelerates. Turning it at unit rate about axis a_j through o_j takes
//! the momentum rate whose moment about joint i's point o_i is I_c a_j + m (c - o_i) x
//! (a_j x (c - o_j)); its component along a_i is M_ij for i <= j.

use nalgebra::Matrix3;

use super::kinematics::Kinematics;
use super::rigid_body::{parallel_axis, WorldMasses};
use super::JointMatrix;
use crate::geometry::Vec3;

/// One composite rigid body: mass (kg), centre of mass (m), inertia about it (kg m^2).
#[derive(Clone, Copy, Debug)]
struct Composite {
    mass: f64,
    com: Vec3,
    inertia: Matrix3<f64>,
}

impl Composite {
    /// The union of `self` and a body of `mass` at `com` with `inertia` about its centre.
    fn absorb(&self, mass: f64, com: &Vec3, inertia: &Matrix3<f64>) -> Composite {
        let total = self.mass + mass;
        if total <= 0.0 {
            // Massless bodies: no centre of mass exists; only rotational inertia adds up.
            return Composite {
                mass: 0.0,
                com: Vec3::zeros(),
                inertia: self.inertia + inertia,
            };
        }
        let centre = (self.com * self.mass + com * mass) / total;
        let inertia = self.inertia
            + parallel_axis(&(self.com - centre)) * self.mass
            + inertia
            + parallel_axis(&(com - centre)) * mass;
        Composite {
            mass: total,
            com: centre,
            inertia,
        }
    }
}

/// M(q) at the posture of `kin` with the link masses `masses` placed there.
pub(crate) fn mass_matrix(kin: &Kinematics, masses: &WorldMasses) -> JointMatrix {
    let dof = kin.dof;
    let mut mass_matrix = JointMatrix::zeros();
    let mut composite = Composite {
        mass: 0.0,
        com: Vec3::zeros(),
        inertia: Matrix3::zeros(),
    };
    for j in (0..dof).rev() {
        composite = composite.absorb(masses.mass[j], &masses.com[j], &masses.inertia[j]);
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
