//! The control map `q'' = A u + b` of one state and the input box (Omega).
//!
//! For acceleration input the map is the identity; for torque input it is `M^-1 (u - N)`,
//! computed once per step from the mass matrix the step's frame holds.

use crate::geometry::Vec3;
use crate::robot::{InputKind, JointMatrix, JointVector, PointJacobian, Robot, MAX_DOF};

/// `q'' = a u + b`: identity for acceleration input, `M^-1 (u - N)` for torque input.
#[derive(Clone, Copy, Debug)]
pub(super) struct ControlMap {
    /// Acceleration per unit input.
    pub a: JointMatrix,
    /// Acceleration at zero input (rad/s^2).
    pub b: JointVector,
    /// Joints of the robot (the rest of `a` and `b` is zero padding).
    dof: usize,
    /// Whether `a` is the identity on the joints and `b` zero (acceleration input): the
    /// products below are then the vectors themselves, without 8 x 8 arithmetic per row.
    identity: bool,
}

impl ControlMap {
    /// The map of `robot` at state (`q`, `dq`); `None` when the mass matrix is singular.
    #[cfg(test)]
    pub fn new(robot: &Robot, q: &JointVector, dq: &JointVector) -> Option<Self> {
        Dynamics::at(robot, q, dq).map(|d| d.map)
    }

    /// The map of a torque robot whose mass matrix at `q` is `m`: `M^-1 (u - N(q, dq))`;
    /// `None` when `m` is singular or the bias forces cannot be computed.
    fn of_mass_matrix(
        robot: &Robot,
        m: &JointMatrix,
        q: &JointVector,
        dq: &JointVector,
    ) -> Option<Self> {
        let n = robot.dof();
        let bias = robot.bias_forces(q, dq).ok()?;
        let m_inv = invert_leading_block(m, n)?;
        Some(Self {
            a: m_inv,
            b: -(m_inv * bias),
            dof: n,
            identity: false,
        })
    }

    /// The map `q'' = a u + b` of a `dof`-joint robot, taken as general (tests).
    #[cfg(test)]
    pub fn general(a: JointMatrix, b: JointVector, dof: usize) -> Self {
        Self {
            a,
            b,
            dof,
            identity: false,
        }
    }

    /// The map of a `dof`-joint acceleration robot: `q'' = u`.
    pub fn identity(dof: usize) -> Self {
        let mut a = JointMatrix::zeros();
        for j in 0..dof {
            a[(j, j)] = 1.0;
        }
        Self {
            a,
            b: JointVector::zeros(),
            dof,
            identity: true,
        }
    }

    /// `A v`: the joint accelerations (rad/s^2) that input `v` adds.
    pub fn input_acceleration(&self, v: &JointVector) -> JointVector {
        if self.identity {
            self.on_joints(v)
        } else {
            self.a * v
        }
    }

    /// `|A| v` (`v` of non-negative entries): a bound on every partial sum of `A v`.
    pub fn abs_input_acceleration(&self, v: &JointVector) -> JointVector {
        if self.identity {
            self.on_joints(v)
        } else {
            self.a.abs() * v
        }
    }

    /// `A^T g`: the gain on `u` of a row whose gain on `q''` is `g`.
    pub fn input_gain(&self, g: &JointVector) -> JointVector {
        if self.identity {
            self.on_joints(g)
        } else {
            self.a.transpose() * g
        }
    }

    /// `bias + J b` (m/s^2): the acceleration at zero input of a point whose Jacobian is `jac`
    /// and whose bias acceleration (`J' dq`) is `bias`.
    pub fn drift_acceleration(&self, bias: &Vec3, jac: &PointJacobian) -> Vec3 {
        if self.identity {
            *bias
        } else {
            bias + jac * self.b
        }
    }

    /// `bias + J b` (m/s^2) with `J b` given as `input_drift` (from [`Self::drift_acceleration`]'s
    /// product, or anything for acceleration input, where it is zero and `bias` is returned).
    pub fn with_input_drift(&self, bias: &Vec3, input_drift: &Vec3) -> Vec3 {
        if self.identity {
            *bias
        } else {
            bias + input_drift
        }
    }

    /// Whether `A` is the identity on the joints and `b` zero (acceleration input).
    pub fn is_identity(&self) -> bool {
        self.identity
    }

    /// The robot's joints (the rest of every vector is zero padding).
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// `v` on the robot's joints, zero on the padding (as the identity's product gives it,
    /// up to the sign of a zero).
    fn on_joints(&self, v: &JointVector) -> JointVector {
        let mut out = *v;
        out.rows_mut(self.dof, MAX_DOF - self.dof).fill(0.0);
        out
    }
}

/// The dynamics of one state that a step needs, from one evaluation of the mass matrix: the
/// control map and the input per unit joint acceleration.
#[derive(Clone, Copy, Debug)]
pub(super) struct Dynamics {
    /// `q'' = A u + b`.
    pub map: ControlMap,
    /// `M(q)` for torque input, the identity for acceleration input: `u = inertia (q'' - b)`.
    pub inertia: JointMatrix,
    /// The QP weight: `M(q)`'s leading block in an identity for torque input (the Hessian of
    /// the baseline's cost), else `I`.
    weight: JointMatrix,
}

impl Dynamics {
    /// The dynamics of `robot` at (`q`, `dq`); `None` when the mass matrix cannot be
    /// computed or is singular.
    pub fn at(robot: &Robot, q: &JointVector, dq: &JointVector) -> Option<Self> {
        match robot.input_kind() {
            InputKind::Acceleration => Some(Self::identity(robot.dof())),
            InputKind::Torque => {
                let m = robot.mass_matrix(q).ok()?;
                let map = ControlMap::of_mass_matrix(robot, &m, q, dq)?;
                let n = robot.dof();
                let mut weight = JointMatrix::identity();
                weight
                    .view_mut((0, 0), (n, n))
                    .copy_from(&m.view((0, 0), (n, n)));
                Some(Self {
                    map,
                    inertia: m,
                    weight,
                })
            }
        }
    }

    /// The dynamics of a `dof`-joint acceleration robot: `q'' = u`.
    pub fn identity(dof: usize) -> Self {
        Self {
            map: ControlMap::identity(dof),
            inertia: JointMatrix::identity(),
            weight: JointMatrix::identity(),
        }
    }

    /// [`Dynamics::at`] written into `self`: `false` (and `self` unchanged) when the mass
    /// matrix is singular. An acceleration robot's stays the identity it already is.
    #[inline]
    pub fn update(&mut self, robot: &Robot, q: &JointVector, dq: &JointVector) -> bool {
        if robot.input_kind() == InputKind::Acceleration && self.map.identity {
            debug_assert_eq!(self.map.dof, robot.dof());
            return true;
        }
        match Self::at(robot, q, dq) {
            Some(dynamics) => {
                *self = dynamics;
                true
            }
            None => false,
        }
    }

    /// The QP weight: `M(q)`'s leading block in an identity for torque input (the Hessian of
    /// the baseline's cost), else `I`.
    pub fn qp_weight(&self) -> &JointMatrix {
        &self.weight
    }
}

/// Inverse of the leading `n x n` block of a symmetric positive definite matrix, zero elsewhere.
fn invert_leading_block(m: &JointMatrix, n: usize) -> Option<JointMatrix> {
    let mut padded = *m;
    for j in n..padded.nrows() {
        padded[(j, j)] = 1.0;
    }
    let inv = padded.cholesky()?.inverse();
    let mut out = JointMatrix::zeros();
    out.view_mut((0, 0), (n, n))
        .copy_from(&inv.view((0, 0), (n, n)));
    Some(out)
}

/// Bounds on the input, `lo <= u <= hi` (same unit as `u`).
#[derive(Clone, Copy, Debug)]
pub(super) struct InputBox {
    /// Lower bound.
    pub lo: JointVector,
    /// Upper bound.
    pub hi: JointVector,
}

impl InputBox {
    /// The box `[-u_max, u_max]`; zero-width past the robot's joints.
    pub fn of(robot: &Robot) -> Self {
        let hi = robot.u_max();
        Self { lo: -hi, hi }
    }

    /// The least `a . u` over the box (at a vertex).
    pub fn lowest(&self, a: &JointVector) -> f64 {
        (0..MAX_DOF)
            .map(|j| (a[j] * self.lo[j]).min(a[j] * self.hi[j]))
            .sum()
    }

    /// The largest `a . u` over the box (at a vertex).
    pub fn highest(&self, a: &JointVector) -> f64 {
        (0..MAX_DOF)
            .map(|j| (a[j] * self.lo[j]).max(a[j] * self.hi[j]))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::SplitMix64;

    /// Dynamics kept in place by `update` have the map `new` builds at every state, for both
    /// kinds of robot (the torque robot's `M^-1` changes with the state, so a map left from
    /// the last state would fail), and an acceleration robot's stays the identity.
    #[test]
    fn a_map_updated_in_place_is_the_map_of_its_state() {
        let mut rng = SplitMix64::new(41);
        for name in ["m16ib", "planar2"] {
            let robot = Robot::builtin(name).unwrap();
            let mut dynamics = Dynamics::identity(robot.dof());
            for _ in 0..200 {
                let q = JointVector::from_fn(|j, _| {
                    if j < robot.dof() {
                        rng.uniform(-2.0, 2.0)
                    } else {
                        0.0
                    }
                });
                let dq = q.map(|x| 0.5 * x);
                assert!(dynamics.update(&robot, &q, &dq));
                let map = dynamics.map;
                let fresh = ControlMap::new(&robot, &q, &dq).unwrap();
                assert_eq!((map.a, map.b), (fresh.a, fresh.b), "{name} at {q:?}");
                assert_eq!(
                    map.is_identity(),
                    robot.input_kind() == InputKind::Acceleration
                );
            }
        }
    }

    /// The control map's products (a shortcut for acceleration input) are the matrix
    /// products `A v`, `|A| v`, `A^T v` and `bias + J b` of its own `a` and `b`, for an
    /// acceleration robot (m16ib) and a torque robot (planar2) at random states and vectors.
    #[test]
    fn control_map_products_are_the_matrix_products() {
        let mut rng = SplitMix64::new(17);
        for name in ["m16ib", "planar2"] {
            let robot = Robot::builtin(name).unwrap();
            let n = robot.dof();
            let joints = |rng: &mut SplitMix64, m: f64| {
                JointVector::from_fn(|j, _| if j < n { rng.uniform(-m, m) } else { 0.0 })
            };
            for _ in 0..200 {
                let (q, dq) = (joints(&mut rng, 3.0), joints(&mut rng, 2.0));
                let map = ControlMap::new(&robot, &q, &dq).unwrap();
                let v = joints(&mut rng, 5.0);
                let jac =
                    PointJacobian::from_fn(|_, j| if j < n { rng.uniform(-1.0, 1.0) } else { 0.0 });
                let bias = Vec3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), 0.5);
                let close =
                    |x: &JointVector, y: &JointVector| (x - y).amax() <= 1e-12 * (1.0 + y.amax());
                assert!(
                    close(&map.input_acceleration(&v), &(map.a * v)),
                    "{name}: A v"
                );
                let abs_v = v.abs();
                assert!(
                    close(&map.abs_input_acceleration(&abs_v), &(map.a.abs() * abs_v)),
                    "{name}: |A| v"
                );
                assert!(
                    close(&map.input_gain(&v), &(map.a.transpose() * v)),
                    "{name}: A^T v"
                );
                let drift = map.drift_acceleration(&bias, &jac);
                assert!(
                    (drift - (bias + jac * map.b)).amax() <= 1e-12,
                    "{name}: bias + J b"
                );
                assert_eq!(map.identity, robot.input_kind() == InputKind::Acceleration);
            }
        }
    }
}
