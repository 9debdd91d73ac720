//! Folding the URDF inertials of every link rigidly part of a chain link into one.

use nalgebra::{Isometry3, Matrix3};

use super::{pose, LinkPlacement, Tree};
use crate::geometry::Vec3;
use crate::robot::description::LinkInertial;
use crate::robot::rigid_body::MassProperties;

/// The inertials of every URDF link rigidly part of chain link `body`, merged, in its frame.
pub(super) fn merged_inertial(tree: &Tree, links: &[LinkPlacement], body: usize) -> LinkInertial {
    let merged = links
        .iter()
        .filter(|l| l.body == body)
        .filter_map(|l| {
            tree.urdf
                .links
                .iter()
                .find(|u| u.name == l.name)
                .map(|u| (l, u))
        })
        .map(|(placement, link)| link_mass(&placement.offset, &link.inertial))
        .fold(MassProperties::NONE, |sum, part| sum.absorb(&part));
    let i = merged.inertia;
    LinkInertial {
        mass: merged.mass,
        com: merged.com.into(),
        inertia: [
            i[(0, 0)],
            i[(0, 1)],
            i[(0, 2)],
            i[(1, 1)],
            i[(1, 2)],
            i[(2, 2)],
        ],
    }
}

/// One URDF inertial expressed in a frame where its link sits at `offset`.
fn link_mass(offset: &Isometry3<f64>, inertial: &urdf_rs::Inertial) -> MassProperties {
    let frame = offset * pose(&inertial.origin);
    let c = &inertial.inertia;
    let local = Matrix3::new(
        c.ixx, c.ixy, c.ixz, c.ixy, c.iyy, c.iyz, c.ixz, c.iyz, c.izz,
    );
    let rotation = frame.rotation.to_rotation_matrix();
    MassProperties {
        mass: inertial.mass.value,
        com: Vec3::from(frame.translation.vector),
        inertia: rotation.matrix() * local * rotation.matrix().transpose(),
    }
}
