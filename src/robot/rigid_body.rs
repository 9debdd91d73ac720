//! Mass properties of a general chain, and their world-frame form at one posture, shared by
//! the composite rigid-body algorithm ([`super::crba`]) and Newton-Euler ([`super::rnea`]);
//! [`super::chain_dynamics`] runs them on a [`RigidBodyModel`].

use nalgebra::Matrix3;

use super::description::RigidBodyDynamics;
use super::kinematics::Kinematics;
use super::MAX_DOF;
use crate::geometry::Vec3;

/// Mass, centre of mass and inertia of one link, in its link frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LinkMass {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the link frame (m).
    pub com: Vec3,
    /// Inertia about the centre of mass, link axes (kg m^2).
    pub inertia: Matrix3<f64>,
}

/// World-frame mass properties of every moving link at one posture.
#[derive(Clone, Copy, Debug)]
pub(crate) struct WorldMasses {
    /// `mass[b]`, `com[b]`, `inertia[b]` belong to link b+1 (the one moved by joint b+1).
    pub mass: [f64; MAX_DOF],
    /// Centres of mass in the world (m).
    pub com: [Vec3; MAX_DOF],
    /// Inertias about the centres of mass in world axes (kg m^2).
    pub inertia: [Matrix3<f64>; MAX_DOF],
}

/// The rigid-body model of a chain: one [`LinkMass`] per moving link, and gravity.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct RigidBodyModel {
    links: Vec<LinkMass>,
    /// Gravitational acceleration in the world (m/s^2).
    pub gravity: Vec3,
}

impl RigidBodyModel {
    /// The model of a (validated) description.
    pub fn new(dynamics: &RigidBodyDynamics) -> Self {
        let links = dynamics
            .links
            .iter()
            .map(|link| {
                let [xx, xy, xz, yy, yz, zz] = link.inertia;
                LinkMass {
                    mass: link.mass,
                    com: Vec3::from(link.com),
                    inertia: Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz),
                }
            })
            .collect();
        RigidBodyModel {
            links,
            gravity: Vec3::from(dynamics.gravity),
        }
    }

    /// The link masses placed at the posture of `kin`.
    pub fn world_masses(&self, kin: &Kinematics) -> WorldMasses {
        let mut world = WorldMasses {
            mass: [0.0; MAX_DOF],
            com: [Vec3::zeros(); MAX_DOF],
            inertia: [Matrix3::zeros(); MAX_DOF],
        };
        for (b, link) in self.links.iter().enumerate() {
            let frame = &kin.frames[b + 1];
            let rotation = frame.rotation.to_rotation_matrix();
            world.mass[b] = link.mass;
            world.com[b] = (frame * nalgebra::Point3::from(link.com)).coords;
            world.inertia[b] = rotation.matrix() * link.inertia * rotation.matrix().transpose();
        }
        world
    }
}

/// Mass (kg), centre of mass (m) and inertia about it (kg m^2) of one body or a union of them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct MassProperties {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass (m).
    pub com: Vec3,
    /// Inertia about the centre of mass (kg m^2).
    pub inertia: Matrix3<f64>,
}

impl MassProperties {
    /// Nothing: the start of a union.
    pub const NONE: MassProperties = MassProperties {
        mass: 0.0,
        com: Vec3::new(0.0, 0.0, 0.0),
        inertia: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// The union of `self` and `other` (both in the same frame).
    pub fn absorb(&self, other: &MassProperties) -> MassProperties {
        let total = self.mass + other.mass;
        if total <= 0.0 {
            // Massless bodies: no centre of mass exists; only rotational inertia adds up.
            return MassProperties {
                mass: 0.0,
                com: Vec3::zeros(),
                inertia: self.inertia + other.inertia,
            };
        }
        let centre = (self.com * self.mass + other.com * other.mass) / total;
        let inertia = self.inertia
            + parallel_axis(&(self.com - centre)) * self.mass
            + other.inertia
            + parallel_axis(&(other.com - centre)) * other.mass;
        MassProperties {
            mass: total,
            com: centre,
            inertia,
        }
    }
}

/// `|r|^2 I - r r^T`: the inertia about a point at `-r` of a unit mass at the origin.
pub(crate) fn parallel_axis(r: &Vec3) -> Matrix3<f64> {
    Matrix3::identity() * r.norm_squared() - r * r.transpose()
}
