//! Robot description (serde), forward kinematics, point Jacobians and rigid-body dynamics.
//!
//! Joint vectors are fixed-size ([`MAX_DOF`]) so the hot path never allocates; entries past
//! [`Robot::dof`] are zero and ignored.

mod builtin;
pub mod capsule_fit;
mod chain;
mod chain_dynamics;
mod crba;
mod description;
mod dynamics;
mod inverse_kinematics;
mod kinematics;
mod rigid_body;
mod rnea;
pub mod stl;
pub mod urdf;
pub mod urdf_capsules;

pub use builtin::BUILTIN_NAMES;
pub use chain::{Chain, ChainJoint};
pub use description::{
    CapsuleOn, DhJoint, Dynamics, InputKind, JointDescription, JointGeometry, LinkCapsule,
    LinkInertial, Planar2Dynamics, RigidBodyDynamics, RobotDescription,
};
pub use kinematics::{ChainVelocities, Kinematics};

use nalgebra::{Point3, SMatrix, SVector};
use thiserror::Error;

use crate::geometry::{Capsule, Vec3};
use dynamics::Planar2Model;
use rigid_body::RigidBodyModel;

/// Largest number of joints a robot description may have.
pub const MAX_DOF: usize = 8;

/// Joint-space vector (rad, rad/s, rad/s^2 or N.m); entries past `dof` are zero.
pub type JointVector = SVector<f64, MAX_DOF>;

/// Joint-space matrix (e.g. the mass matrix); rows and columns past `dof` are zero.
pub type JointMatrix = SMatrix<f64, MAX_DOF, MAX_DOF>;

/// Translational Jacobian of a point: world velocity (m/s) per joint velocity (rad/s).
pub type PointJacobian = SMatrix<f64, 3, MAX_DOF>;

/// Why a robot description was rejected.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RobotError {
    /// The description is inconsistent; the text says where.
    #[error("invalid robot description: {0}")]
    Invalid(String),
    /// No built-in robot of that name.
    #[error("unknown built-in robot '{0}' (known: m16ib, planar2)")]
    UnknownBuiltin(String),
    /// The JSON could not be parsed.
    #[error("robot description JSON: {0}")]
    Json(String),
    /// No joint angles put the tool point on the target (inverse kinematics).
    #[error(
        "the tool path is not reachable: {residual:.3e} m from ({:.3}, {:.3}, {:.3})",
        target[0],
        target[1],
        target[2]
    )]
    Unreachable {
        /// Distance left between the tool point and the target (m).
        residual: f64,
        /// The target (m, world frame).
        target: [f64; 3],
    },
    /// The robot has no dynamics (it is acceleration-driven).
    #[error("robot '{0}' has no rigid-body dynamics")]
    NoDynamics(String),
}

/// The rigid-body model of a torque-input robot.
#[derive(Clone, Debug)]
enum RobotDynamics {
    /// Closed form of the planar arm (case A).
    Planar2(Planar2Model),
    /// General chain: CRBA and Newton-Euler.
    RigidBody(RigidBodyModel),
}

/// A validated robot: description plus what is precomputed from it.
#[derive(Clone, Debug)]
pub struct Robot {
    description: RobotDescription,
    /// The joint chain.
    chain: Chain,
    /// Tool point in the last link frame (m).
    tool: Point3<f64>,
    /// Capsule endpoints in their link frames (m).
    capsule_points: Vec<[Point3<f64>; 2]>,
    /// `(link, capsule index)` of every capsule, by link from the tip down, by index within
    /// a link.
    capsules_tip_first: Vec<(usize, usize)>,
    /// Per-joint limits, zero past dof.
    limits: JointLimits,
    /// Home posture (rad), zero past dof.
    home: JointVector,
    /// Rigid-body model, present exactly when the input is torque.
    dynamics: Option<RobotDynamics>,
}

/// Per-joint bounds as joint vectors (zero past dof).
#[derive(Clone, Copy, Debug)]
struct JointLimits {
    q_min: JointVector,
    q_max: JointVector,
    dq_max: JointVector,
    u_max: JointVector,
}

impl JointLimits {
    /// Limits gathered from the joints of a description.
    fn new(joints: &[DhJoint]) -> Self {
        let gather = |field: fn(&DhJoint) -> f64| {
            let mut vector = JointVector::zeros();
            for (k, joint) in joints.iter().enumerate() {
                vector[k] = field(joint);
            }
            vector
        };
        Self {
            q_min: gather(|j| j.q_min),
            q_max: gather(|j| j.q_max),
            dq_max: gather(|j| j.dq_max),
            u_max: gather(|j| j.u_max),
        }
    }
}

impl Robot {
    /// Validate `description` and precompute what the hot path needs.
    pub fn new(description: RobotDescription) -> Result<Robot, RobotError> {
        description.validate()?;
        let chain = Chain::new(&description);
        let capsule_points = description
            .capsules
            .iter()
            .map(|c| [Point3::from(c.p1), Point3::from(c.p2)])
            .collect();
        let mut capsules_tip_first: Vec<(usize, usize)> = (description.capsules.iter())
            .enumerate()
            .map(|(i, c)| (c.link, i))
            .collect();
        capsules_tip_first.sort_by_key(|&(link, i)| (std::cmp::Reverse(link), i));
        let mut home = JointVector::zeros();
        home.rows_mut(0, description.home.len())
            .copy_from_slice(&description.home);
        let dynamics = match (description.input, &description.dynamics) {
            (InputKind::Torque, Some(Dynamics::Planar2(d))) => Some(RobotDynamics::Planar2(
                Planar2Model::new(d.inertia_parameters()),
            )),
            (InputKind::Torque, Some(Dynamics::RigidBody(d))) => {
                Some(RobotDynamics::RigidBody(RigidBodyModel::new(d)))
            }
            _ => None,
        };
        let robot = Robot {
            chain,
            tool: Point3::from(description.tool),
            capsule_points,
            capsules_tip_first,
            limits: JointLimits::new(&description.joints),
            home,
            dynamics,
            description,
        };
        robot.check_mass_matrix_at_home()?;
        Ok(robot)
    }

    /// A general chain's M must be positive definite: a link with no mass or inertia about
    /// its joint axis would make q'' = M^-1 (u - N) undefined.
    fn check_mass_matrix_at_home(&self) -> Result<(), RobotError> {
        if !matches!(self.dynamics, Some(RobotDynamics::RigidBody(_))) {
            return Ok(());
        }
        let n = self.dof();
        let mass = self.mass_matrix(&self.home)?;
        let block = mass.view((0, 0), (n, n)).clone_owned();
        if block.clone().cholesky().is_none() {
            return Err(RobotError::Invalid(format!(
                "dynamics: the mass matrix at the home posture is not positive definite \
                 (a joint moves no mass or inertia): {block}"
            )));
        }
        Ok(())
    }

    /// The joint chain (one code path for DH and URDF robots).
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// Parse and validate a JSON robot description.
    pub fn from_json(text: &str) -> Result<Robot, RobotError> {
        let description: RobotDescription =
            serde_json::from_str(text).map_err(|e| RobotError::Json(e.to_string()))?;
        Robot::new(description)
    }

    /// A built-in robot: `"m16ib"` or `"planar2"` (see [`BUILTIN_NAMES`]).
    pub fn builtin(name: &str) -> Result<Robot, RobotError> {
        let text =
            builtin::builtin_json(name).ok_or_else(|| RobotError::UnknownBuiltin(name.into()))?;
        Robot::from_json(text)
    }

    /// The validated description this robot was built from.
    pub fn description(&self) -> &RobotDescription {
        &self.description
    }

    /// Short identifier of the robot.
    pub fn name(&self) -> &str {
        &self.description.name
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.chain.dof()
    }

    /// What the control input u is.
    pub fn input_kind(&self) -> InputKind {
        self.description.input
    }

    /// Controller sample time (s).
    pub fn sample_time(&self) -> f64 {
        self.description.sample_time
    }

    /// Number of collision capsules.
    pub fn capsule_count(&self) -> usize {
        self.description.capsules.len()
    }

    /// Capsule `index` (0-based) as described, in its link frame.
    pub fn capsule(&self, index: usize) -> &LinkCapsule {
        &self.description.capsules[index]
    }

    /// Lower joint limits (rad), zero past dof.
    pub fn q_min(&self) -> JointVector {
        self.limits.q_min
    }

    /// Upper joint limits (rad), zero past dof.
    pub fn q_max(&self) -> JointVector {
        self.limits.q_max
    }

    /// Joint speed limits (rad/s), zero past dof.
    pub fn dq_max(&self) -> JointVector {
        self.limits.dq_max
    }

    /// Input bounds (rad/s^2 or N.m), zero past dof.
    pub fn u_max(&self) -> JointVector {
        self.limits.u_max
    }

    /// Home posture (rad), zero past dof.
    pub fn home(&self) -> JointVector {
        self.home
    }

    /// World poses of the base (frame 0) and of frame i after joint i, at joint angles `q` (rad).
    pub fn forward_kinematics(&self, q: &JointVector) -> Kinematics {
        self.chain.forward_kinematics(q)
    }

    /// [`Robot::forward_kinematics`] written into `kin` (one of this robot's), without a
    /// fresh value.
    pub fn forward_kinematics_into(&self, q: &JointVector, kin: &mut Kinematics) {
        self.chain.forward_kinematics_into(q, kin);
    }

    /// `(link, capsule index)` of every capsule, by link from the tip down, by index within a
    /// link.
    pub fn capsules_tip_first(&self) -> &[(usize, usize)] {
        &self.capsules_tip_first
    }

    /// Capsule `index` (0-based) in the world frame at the posture of `kin`.
    pub fn capsule_world(&self, kin: &Kinematics, index: usize) -> Capsule {
        let frame = &kin.frames[self.description.capsules[index].link];
        let [p1, p2] = &self.capsule_points[index];
        Capsule::new(
            (frame * p1).coords,
            (frame * p2).coords,
            self.description.capsules[index].radius,
        )
    }

    /// Tool point (m): the description's `tool` in the last frame (its origin by default).
    pub fn tool_point(&self, kin: &Kinematics) -> Vec3 {
        (kin.frames[self.dof()] * self.tool).coords
    }

    /// Jacobian of the material point at `p_world` (m) fixed in frame `link` (0..=dof):
    /// column j (0-based) is a_j x (p - o_j) for j < link (a_j, o_j the world axis and a point
    /// of joint j), zero otherwise. Panics if link > dof.
    pub fn point_jacobian(&self, kin: &Kinematics, link: usize, p_world: &Vec3) -> PointJacobian {
        kinematics::point_jacobian(kin, link, p_world)
    }

    /// [`Robot::point_jacobian`] written into `jacobian`.
    pub fn point_jacobian_into(
        &self,
        kin: &Kinematics,
        link: usize,
        p_world: &Vec3,
        jacobian: &mut PointJacobian,
    ) {
        kinematics::point_jacobian_into(kin, link, p_world, jacobian);
    }

    /// Time derivative of [`Robot::point_jacobian`] for the same material point moving with joint
    /// speeds `dq` (rad/s). Panics if link > dof.
    pub fn point_jacobian_dot(
        &self,
        kin: &Kinematics,
        dq: &JointVector,
        link: usize,
        p_world: &Vec3,
    ) -> PointJacobian {
        kinematics::point_jacobian_dot(kin, dq, link, p_world)
    }

    /// The links' angular velocities and the joint points' velocities at joint speeds `dq`
    /// (rad/s) in the posture of `kin`: what `J' dq` of any point needs, once per sample.
    pub fn chain_velocities(&self, kin: &Kinematics, dq: &JointVector) -> ChainVelocities {
        ChainVelocities::of_chain(kin, dq)
    }

    /// `J' dq` (m/s^2) of both endpoints of a segment fixed to `link`: their accelerations at
    /// zero joint acceleration, without forming `J'`, from the [`Robot::chain_velocities`]
    /// `chain` at the same `dq`. Panics if link > dof.
    pub fn segment_bias_accelerations(
        &self,
        kin: &Kinematics,
        chain: &ChainVelocities,
        dq: &JointVector,
        link: usize,
        [a, b]: [&Vec3; 2],
    ) -> [Vec3; 2] {
        kinematics::point_bias_accelerations(kin, chain, dq, link, [a, b])
    }

    /// The rigid-body model, or `NoDynamics` for an acceleration-driven robot.
    fn rigid_body(&self) -> Result<&RobotDynamics, RobotError> {
        self.dynamics
            .as_ref()
            .ok_or_else(|| RobotError::NoDynamics(self.description.name.clone()))
    }

    /// Mass matrix M(q) (kg m^2) at joint angles `q` (rad); `NoDynamics` for acceleration input.
    pub fn mass_matrix(&self, q: &JointVector) -> Result<JointMatrix, RobotError> {
        Ok(match self.rigid_body()? {
            RobotDynamics::Planar2(model) => model.mass_matrix(q),
            RobotDynamics::RigidBody(model) => model.mass_matrix(&self.forward_kinematics(q)),
        })
    }

    /// Coriolis, centrifugal and gravity forces N(q, dq) (N.m); `NoDynamics` for acceleration
    /// input.
    pub fn bias_forces(
        &self,
        q: &JointVector,
        dq: &JointVector,
    ) -> Result<JointVector, RobotError> {
        Ok(match self.rigid_body()? {
            RobotDynamics::Planar2(model) => model.bias_forces(q, dq),
            RobotDynamics::RigidBody(model) => model.bias_forces(&self.forward_kinematics(q), dq),
        })
    }

    /// Joint accelerations q'' (rad/s^2) under input `u`: u itself (zero past dof) for
    /// acceleration input, M^-1 (u - N) for torque input.
    pub fn forward_dynamics(
        &self,
        q: &JointVector,
        dq: &JointVector,
        u: &JointVector,
    ) -> Result<JointVector, RobotError> {
        match self.description.input {
            InputKind::Acceleration => {
                let mut ddq = JointVector::zeros();
                ddq.rows_mut(0, self.dof())
                    .copy_from(&u.rows(0, self.dof()));
                Ok(ddq)
            }
            InputKind::Torque => Ok(match self.rigid_body()? {
                RobotDynamics::Planar2(model) => model.forward_dynamics(q, dq, u),
                RobotDynamics::RigidBody(model) => {
                    model.forward_dynamics(&self.forward_kinematics(q), dq, u)
                }
            }),
        }
    }

    /// The state `(q, dq)` after `duration` (s) under the input `u` held throughout, in `steps`
    /// equal classical Runge-Kutta steps (at least one).
    pub fn held_input_motion(
        &self,
        state: (&JointVector, &JointVector),
        u: &JointVector,
        duration: f64,
        steps: u32,
    ) -> Result<(JointVector, JointVector), RobotError> {
        let h = duration / f64::from(steps.max(1));
        let (mut q, mut dq) = (*state.0, *state.1);
        for _ in 0..steps.max(1) {
            (q, dq) = self.rk4_step(&q, &dq, u, h)?;
        }
        Ok((q, dq))
    }

    /// One classical Runge-Kutta step of `(q, dq)' = (dq, q'')` over `h` (s), `u` held.
    pub fn rk4_step(
        &self,
        q: &JointVector,
        dq: &JointVector,
        u: &JointVector,
        h: f64,
    ) -> Result<(JointVector, JointVector), RobotError> {
        let accel = |q: &JointVector, dq: &JointVector| self.forward_dynamics(q, dq, u);
        let k1v = *dq;
        let k1a = accel(q, dq)?;
        let k2v = dq + k1a * (0.5 * h);
        let k2a = accel(&(q + k1v * (0.5 * h)), &k2v)?;
        let k3v = dq + k2a * (0.5 * h);
        let k3a = accel(&(q + k2v * (0.5 * h)), &k3v)?;
        let k4v = dq + k3a * h;
        let k4a = accel(&(q + k3v * h), &k4v)?;
        let q_next = q + (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0);
        let dq_next = dq + (k1a + k2a * 2.0 + k3a * 2.0 + k4a) * (h / 6.0);
        Ok((q_next, dq_next))
    }
}
