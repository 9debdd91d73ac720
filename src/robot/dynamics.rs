//! Rigid-body dynamics of the planar 2-link arm (REFERENCE.md case A), no gravity.
//!
//! `M(q) q'' + N(q, q') = u` with the physical (p1, p2, p3) form of the reference, not the
//! swapped form of the authors' `rbt_dyna_matrix.m`.

use nalgebra::{Matrix2, Vector2};

use super::{JointMatrix, JointVector};

/// Precomputed inertia parameters (kg m^2) of the planar 2-link arm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Planar2Model {
    /// p1 = I1 + I2 + (m1/4 + m2) l1^2 + m2 l2^2/4 + Mm1 l1^2 + Mm2 (l1^2 + l2^2).
    p1: f64,
    /// p2 = I2 + m2 l2^2/4 + Mm2 l2^2.
    p2: f64,
    /// p3 = m2 l1 l2/2 + Mm2 l1 l2.
    p3: f64,
}

impl Planar2Model {
    /// Model from its inertia parameters [p1, p2, p3] (kg m^2).
    pub fn new([p1, p2, p3]: [f64; 3]) -> Self {
        Self { p1, p2, p3 }
    }

    /// The 2x2 mass matrix at elbow angle `q2` (rad).
    fn mass2(&self, q2: f64) -> Matrix2<f64> {
        let c2 = q2.cos();
        let off_diagonal = self.p2 + self.p3 * c2;
        Matrix2::new(
            self.p1 + 2.0 * self.p3 * c2,
            off_diagonal,
            off_diagonal,
            self.p2,
        )
    }

    /// Coriolis and centrifugal forces (N.m) at elbow angle `q2` and joint speeds `dq` (rad/s).
    fn bias2(&self, q2: f64, dq: &JointVector) -> Vector2<f64> {
        let h = self.p3 * q2.sin();
        Vector2::new(-h * (2.0 * dq[0] + dq[1]) * dq[1], h * dq[0] * dq[0])
    }

    /// M(q) embedded in the top-left corner of a joint matrix.
    pub fn mass_matrix(&self, q: &JointVector) -> JointMatrix {
        let mut mass = JointMatrix::zeros();
        mass.fixed_view_mut::<2, 2>(0, 0)
            .copy_from(&self.mass2(q[1]));
        mass
    }

    /// N(q, dq) in the first two entries of a joint vector.
    pub fn bias_forces(&self, q: &JointVector, dq: &JointVector) -> JointVector {
        let mut bias = JointVector::zeros();
        bias.fixed_rows_mut::<2>(0).copy_from(&self.bias2(q[1], dq));
        bias
    }

    /// q'' = M^-1 (u - N) by Cramer's rule.
    ///
    /// Validation guarantees det M >= p1 p2 - p2^2 - p3^2 > 0 for every posture, so the
    /// division is safe for finite input; non-finite input propagates as NaN.
    pub fn forward_dynamics(
        &self,
        q: &JointVector,
        dq: &JointVector,
        u: &JointVector,
    ) -> JointVector {
        let mass = self.mass2(q[1]);
        let rhs = Vector2::new(u[0], u[1]) - self.bias2(q[1], dq);
        let det = mass[(0, 0)] * mass[(1, 1)] - mass[(0, 1)] * mass[(1, 0)];
        let mut ddq = JointVector::zeros();
        ddq[0] = (mass[(1, 1)] * rhs[0] - mass[(0, 1)] * rhs[1]) / det;
        ddq[1] = (mass[(0, 0)] * rhs[1] - mass[(1, 0)] * rhs[0]) / det;
        ddq
    }
}
