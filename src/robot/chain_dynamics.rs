//! M(q), N(q, dq) and q'' of a [`RigidBodyModel`]: the composite rigid-body algorithm and
//! Newton-Euler over the model's world masses at one posture.

use nalgebra::Cholesky;

use super::kinematics::Kinematics;
use super::rigid_body::RigidBodyModel;
use super::{JointMatrix, JointVector, MAX_DOF};

impl RigidBodyModel {
    /// M(q), with the composite rigid-body algorithm, at the posture of `kin`.
    pub fn mass_matrix(&self, kin: &Kinematics) -> JointMatrix {
        super::crba::mass_matrix(kin, &self.world_masses(kin))
    }

    /// N(q, dq) (gravity included), by Newton-Euler with zero acceleration.
    pub fn bias_forces(&self, kin: &Kinematics, dq: &JointVector) -> JointVector {
        let masses = self.world_masses(kin);
        super::rnea::inverse_dynamics(kin, &masses, &self.gravity, dq, &JointVector::zeros())
    }

    /// q'' = M^-1 (u - N); NaN when M is not positive definite (a validated model's is).
    pub fn forward_dynamics(
        &self,
        kin: &Kinematics,
        dq: &JointVector,
        u: &JointVector,
    ) -> JointVector {
        let dof = kin.dof;
        let mut mass = self.mass_matrix(kin);
        // Unit diagonal past dof keeps the padded matrix invertible without touching the rest.
        for j in dof..MAX_DOF {
            mass[(j, j)] = 1.0;
        }
        let mut rhs = u - self.bias_forces(kin, dq);
        rhs.rows_mut(dof, MAX_DOF - dof).fill(0.0);
        match Cholesky::new(mass) {
            Some(factor) => factor.solve(&rhs),
            None => JointVector::repeat(f64::NAN),
        }
    }
}
