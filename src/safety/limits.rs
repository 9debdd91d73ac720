//! Input bounds (Omega) and joint limits (U_Gamma) as constraints on `u`.
//!
//! Joint limits keep every joint viable (see [`super::viability`]): within one sample its
//! speed stays within the limit and it can still stop before its position limits with the
//! deceleration its drive always has. For acceleration input they tighten the input box,
//! for torque input they are rows on `q'' = A u + b` (the control map).

use crate::geometry::Vec3;
use crate::math::SplitMix64;
use crate::robot::{InputKind, JointMatrix, JointVector, PointJacobian, Robot, MAX_DOF};

use super::constraint_rows::RowSet;
use super::qp::LinearConstraint;
use super::viability::JointRange;
use super::ControllerError;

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
    pub fn new(robot: &Robot, q: &JointVector, dq: &JointVector) -> Option<Self> {
        let n = robot.dof();
        match robot.input_kind() {
            InputKind::Acceleration => Some(Self::identity(n)),
            InputKind::Torque => {
                let m = robot.mass_matrix(q).ok()?;
                let bias = robot.bias_forces(q, dq).ok()?;
                let m_inv = invert_leading_block(&m, n)?;
                Some(Self {
                    a: m_inv,
                    b: -(m_inv * bias),
                    dof: n,
                    identity: false,
                })
            }
        }
    }

    /// [`ControlMap::new`] written into `self`: `false` (and `self` unchanged) when the mass
    /// matrix is singular. An acceleration robot's map stays the identity it already is.
    pub fn update(&mut self, robot: &Robot, q: &JointVector, dq: &JointVector) -> bool {
        if robot.input_kind() == InputKind::Acceleration && self.identity {
            debug_assert_eq!(self.dof, robot.dof());
            return true;
        }
        match Self::new(robot, q, dq) {
            Some(map) => {
                *self = map;
                true
            }
            None => false,
        }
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
}

/// The fraction of the sampled torque headroom a torque robot's braking deceleration uses:
/// the bound is taken over sampled states, so it keeps a tenth in reserve between samples.
const TORQUE_HEADROOM_SHARE: f64 = 0.9;
/// Grid points per joint for the mass-matrix bound of a robot with at most two joints.
const GRID_POINTS: usize = 65;
/// Random postures for the mass-matrix bound of a robot with more joints.
const RANDOM_POSTURES: usize = 4096;

/// Time step (s) of the finite difference that measures how fast a torque robot's
/// acceleration drifts under a held torque.
const JERK_PROBE: f64 = 1e-4;
/// Factor on the sampled drift rate: the maximum is taken over sampled states only.
const JERK_SAFETY: f64 = 2.0;
/// Largest share of a torque robot's speed limit that the drift margin of a long sample
/// takes off it.
const MAX_SPEED_MARGIN: f64 = 0.5;

/// Every joint's limits and the deceleration it can always produce, fixed per robot.
#[derive(Clone, Debug)]
pub(super) struct JointLimits {
    ranges: [JointRange; MAX_DOF],
    /// Bound on how fast each joint's acceleration drifts under a held torque (rad/s^3);
    /// zero for acceleration input, whose acceleration is the input itself.
    jerk: JointVector,
    /// The default look-ahead (s), see [`JointLimits::nominal_stopping_time`].
    nominal_stop: f64,
    dof: usize,
}

impl JointLimits {
    /// The limits of `robot`: its position limits, the speed limit and braking deceleration
    /// of [`braking_limits`], and for torque input the drift rate of the acceleration.
    pub fn of(robot: &Robot) -> Result<Self, ControllerError> {
        let braking = braking_limits(robot)?;
        let (q_min, q_max) = (robot.q_min(), robot.q_max());
        let mut ranges = [JointRange {
            q_min: 0.0,
            q_max: 0.0,
            dq_max: 0.0,
            decel: 1.0,
        }; MAX_DOF];
        for (j, range) in ranges.iter_mut().enumerate().take(robot.dof()) {
            *range = JointRange {
                q_min: q_min[j],
                q_max: q_max[j],
                dq_max: braking.dq_max[j],
                decel: braking.decel[j],
            };
        }
        let jerk = match robot.input_kind() {
            InputKind::Acceleration => JointVector::zeros(),
            InputKind::Torque => torque_jerk_bound(robot, &braking.dq_max)? * JERK_SAFETY,
        };
        let nominal_stop = nominal_stopping_time(robot, &braking.dq_max)?;
        Ok(Self {
            ranges,
            nominal_stop,
            jerk,
            dof: robot.dof(),
        })
    }

    /// Joint `j`'s range for the viability rows of a torque robot over a sample `dt`: the
    /// position and speed limits moved in by how far the plant can end up from the predicted
    /// state. The rows hold the acceleration of the sample's start; under the held torque it
    /// drifts by at most `J t`, so the end of the sample is off by `J dt^3/6` in position and
    /// `J dt^2/2` in speed, which moves `q + S(v)` by at most
    /// `J dt^3/6 + (v_max/D + dt/2) J dt^2/2`. The speed limit moves in by `J dt^2/2`, at most
    /// by [`MAX_SPEED_MARGIN`] of it (the drift shrinks with the speed, `J` is its bound at
    /// the speed limit).
    fn drift_safe_range(&self, j: usize, dt: f64) -> JointRange {
        let range = self.ranges[j];
        let (jerk, dt2) = (self.jerk[j], dt * dt);
        let slope = range.dq_max / range.decel + 0.5 * dt;
        let margin = (jerk * dt2 * dt / 6.0 + slope * jerk * dt2 / 2.0)
            .min(0.25 * (range.q_max - range.q_min));
        JointRange {
            q_min: range.q_min + margin,
            q_max: range.q_max - margin,
            dq_max: range.dq_max - (0.5 * jerk * dt2).min(MAX_SPEED_MARGIN * range.dq_max),
            ..range
        }
    }

    /// The time to stop from the enforced speed limit at each joint's own input bound,
    /// slowest joint (s): the default look-ahead. For torque input at `u_max_j / max M_jj`
    /// over the sampled postures, without the reserve for coupling and bias forces that the
    /// guaranteed deceleration keeps (which makes that one several times longer, and a
    /// forward-looking row over it several times weaker).
    pub fn nominal_stopping_time(&self) -> f64 {
        self.nominal_stop
    }

    /// The time to stop from the speed limit at the guaranteed deceleration, slowest joint (s).
    #[cfg(test)]
    pub fn stopping_time(&self) -> f64 {
        self.ranges[..self.dof]
            .iter()
            .map(|r| r.dq_max / r.decel)
            .fold(0.0, f64::max)
    }

    /// Tighten the box of an acceleration-driven robot to the viable accelerations over the
    /// sample `dt` (never empty: past a limit it shrinks to the returning acceleration).
    pub fn tighten_box(&self, q: &JointVector, dq: &JointVector, dt: f64, bounds: &mut InputBox) {
        for j in 0..self.dof {
            (bounds.lo[j], bounds.hi[j]) =
                self.ranges[j].acceleration_range(q[j], dq[j], dt, bounds.lo[j], bounds.hi[j]);
        }
    }

    /// Rows of a torque-driven robot, appended to `rows` after its safety rows: every joint's
    /// acceleration `A_j u + b_j` within its viable range over the sample `dt`, a return from
    /// past a limit asked at no more than the guaranteed deceleration `D` (so always met).
    pub fn push_rows(
        &self,
        q: &JointVector,
        dq: &JointVector,
        dt: f64,
        map: &ControlMap,
        rows: &mut RowSet,
    ) {
        for j in 0..self.dof {
            let range = self.drift_safe_range(j, dt);
            let (lo, hi) =
                range.acceleration_range(q[j], dq[j], dt, f64::NEG_INFINITY, f64::INFINITY);
            // Past a limit (a plant that overshot) the return may ask for more than the drive
            // has: ask for the deceleration it always has, which every joint gets at once.
            let (lo, hi) = (lo.min(range.decel), hi.max(-range.decel));
            let a_row: JointVector = map.a.row(j).transpose();
            rows.push_limit(LinearConstraint {
                a: a_row,
                b: hi - map.b[j],
            });
            rows.push_limit(LinearConstraint {
                a: -a_row,
                b: map.b[j] - lo,
            });
        }
    }
}

/// Largest `|d q''/dt|` of every joint (rad/s^3) under a held torque at a corner of the torque
/// box, over the postures of [`dynamics_bounds`] and speeds at the corners of `dq_max`: `q''`
/// at the state and at the state a short time `JERK_PROBE` later, by finite difference.
fn torque_jerk_bound(robot: &Robot, dq_max: &JointVector) -> Result<JointVector, ControllerError> {
    let n = robot.dof();
    let u_max = robot.u_max();
    let mut jerk = JointVector::zeros();
    let h = JERK_PROBE;
    let mut rng = SplitMix64::new(0x7e4c_d41f);
    // Few joints: every speed and torque corner per posture; more: one random corner of each.
    let corners = if n <= 2 { 1usize << (2 * n) } else { 1 };
    let sign = |bit: bool| if bit { 1.0 } else { -1.0 };
    for p in 0..posture_count(n) {
        let q = sampled_posture(robot, p, &mut rng);
        for c in 0..corners {
            let code = if n <= 2 { c } else { rng.next_u64() as usize };
            let (mut dq, mut u) = (JointVector::zeros(), JointVector::zeros());
            for j in 0..n {
                dq[j] = sign(code >> j & 1 == 1) * dq_max[j];
                u[j] = sign(code >> (j + n) & 1 == 1) * u_max[j];
            }
            let ddq = robot.forward_dynamics(&q, &dq, &u).map_err(failed)?;
            let (q_h, dq_h) = (q + dq * h + ddq * (0.5 * h * h), dq + ddq * h);
            let ddq_h = robot.forward_dynamics(&q_h, &dq_h, &u).map_err(failed)?;
            jerk = jerk.zip_map(&((ddq_h - ddq) / h), |a, b| a.max(b.abs()));
        }
    }
    Ok(jerk)
}

/// A robot error met while bounding the dynamics, as a controller settings error.
fn failed(e: crate::robot::RobotError) -> ControllerError {
    ControllerError::Settings(e.to_string())
}

/// The speed limit a robot's controller enforces and the deceleration every joint can always
/// brake with from it, all joints at once (see [`braking_limits`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Braking {
    /// Speed limit the controller enforces (rad/s): `speed_fraction` of the robot's.
    pub dq_max: JointVector,
    /// Deceleration every joint can produce at once in every state within the position
    /// limits and `dq_max` (rad/s^2).
    pub decel: JointVector,
    /// The enforced speed limit over the robot's, in (0, 1]; below 1 only for a torque robot
    /// that cannot brake from its own speed limit.
    pub speed_fraction: f64,
}

impl Braking {
    /// One line for users: the enforced speed limits of the first `dof` joints, what fraction
    /// of the robot's they are, and the braking decelerations.
    pub fn summary(&self, dof: usize) -> String {
        let list = |v: &JointVector, digits: usize| {
            let items: Vec<String> = v.as_slice()[..dof]
                .iter()
                .map(|x| format!("{x:.digits$}"))
                .collect();
            format!("[{}]", items.join(", "))
        };
        let derated = if self.speed_fraction < 1.0 {
            format!(
                "derated to {:.3} of the robot's: braking from it is always available",
                self.speed_fraction
            )
        } else {
            "the robot's own".to_string()
        };
        format!(
            "speed limits {} rad/s ({derated}); braking decelerations {} rad/s^2",
            list(&self.dq_max, 3),
            list(&self.decel, 2)
        )
    }
}

/// The braking limits of `robot`. Acceleration input: the robot's speed limit and `u_max`.
/// Torque input: the per-posture bound of [`torque_braking_derated`] where it derates the
/// speed limit; else, at the robot's own speed limit, the entry-wise bound of
/// [`torque_decelerations`] (the robots before the URDF import keep their numbers), or the
/// per-posture one where that finds no deceleration.
pub fn braking_limits(robot: &Robot) -> Result<Braking, ControllerError> {
    let full_speed = |decel| Braking {
        dq_max: robot.dq_max(),
        decel,
        speed_fraction: 1.0,
    };
    match robot.input_kind() {
        InputKind::Acceleration => Ok(full_speed(robot.u_max())),
        InputKind::Torque => {
            let derated = torque_braking_derated(robot)?;
            if derated.speed_fraction < 1.0 {
                return Ok(derated);
            }
            Ok(torque_decelerations(robot)?.map_or(derated, full_speed))
        }
    }
}

/// [`JointLimits::nominal_stopping_time`] of `robot` with the enforced speed limits `dq_max`.
fn nominal_stopping_time(robot: &Robot, dq_max: &JointVector) -> Result<f64, ControllerError> {
    let u_max = robot.u_max();
    let inertia = match robot.input_kind() {
        InputKind::Acceleration => JointMatrix::identity(),
        InputKind::Torque => dynamics_bounds(robot)?.0,
    };
    Ok((0..robot.dof())
        .map(|j| dq_max[j] * inertia[(j, j)] / u_max[j])
        .fold(0.0, f64::max))
}

/// The braking deceleration of every joint of a torque robot from its own speed limit:
/// `D_j = s d_j` with `d_j = u_max_j / max M_jj` and the largest `s` with
/// `sum_k max|M_jk| D_k + max|N_j| <= u_max_j` for every joint (maxima over sampled postures
/// and speeds in `{-dq_max, 0, dq_max}`), times [`TORQUE_HEADROOM_SHARE`]; `None` when no
/// `s > 0` does.
fn torque_decelerations(robot: &Robot) -> Result<Option<JointVector>, ControllerError> {
    let n = robot.dof();
    let (mass_bound, bias_bound) = dynamics_bounds(robot)?;
    let u_max = robot.u_max();
    let mut scale = JointVector::zeros();
    for j in 0..n {
        scale[j] = u_max[j] / mass_bound[(j, j)];
    }
    let mut share = f64::INFINITY;
    for j in 0..n {
        let demand: f64 = (0..n).map(|k| mass_bound[(j, k)] * scale[k]).sum();
        share = share.min((u_max[j] - bias_bound[j]) / demand);
    }
    Ok((share > 0.0 && share.is_finite()).then(|| scale * (share * TORQUE_HEADROOM_SHARE)))
}

/// What braking needs of joint `j` in one sampled posture `q`: braking every joint at once
/// at `|q''_k| <= w dq_max_k` at speeds up to `f dq_max` takes at most
/// `w coupling + gravity + f^2 velocity` of its torque.
#[derive(Clone, Copy, Debug)]
struct BrakingDemand {
    /// `sum_k |M_jk(q)| dq_max_k` (N m per 1/s): the torque of braking at `w = 1`, worst signs.
    coupling: f64,
    /// `|g_j(q)|` (N m): the bias at rest.
    gravity: f64,
    /// `sum_kl |G_jkl(q)| dq_max_k dq_max_l` (N m), where `N(q, dq) = g(q) + dq^T G_j(q) dq`:
    /// the bound on the velocity-quadratic bias over every speed up to the speed limit.
    velocity: f64,
    /// `u_max_j` (N m).
    torque: f64,
}

impl BrakingDemand {
    /// The largest braking rate `w` (1/s) joint `j` affords in this posture at speed fraction
    /// `f`: `(u_max - |g| - f^2 V) / C`.
    fn rate(&self, fraction: f64) -> f64 {
        (self.torque - self.gravity - fraction * fraction * self.velocity) / self.coupling
    }

    /// The largest speed fraction at which this posture still affords the braking rate `w`.
    fn fraction_for(&self, rate: f64) -> f64 {
        let left = self.torque - self.gravity - rate * self.coupling;
        if self.velocity > 0.0 {
            (left.max(0.0) / self.velocity).sqrt()
        } else {
            f64::INFINITY
        }
    }
}

/// The braking demands of every joint of a torque robot over the sampled postures.
fn braking_demands(robot: &Robot) -> Result<Vec<BrakingDemand>, ControllerError> {
    let n = robot.dof();
    let (dq_max, u_max) = (robot.dq_max(), robot.u_max());
    let mut rng = SplitMix64::new(0x5afe_b4a6e);
    let mut demands = Vec::with_capacity(posture_count(n) * n);
    for p in 0..posture_count(n) {
        let q = sampled_posture(robot, p, &mut rng);
        let m = robot.mass_matrix(&q).map_err(failed)?;
        let g = robot
            .bias_forces(&q, &JointVector::zeros())
            .map_err(failed)?;
        // The velocity-quadratic part at the scaled unit speeds e_k dq_max_k, and by
        // polarisation its cross terms: c(a + b) - c(a) - c(b) = 2 a^T G b.
        let unit = |k: usize| JointVector::from_fn(|i, _| if i == k { dq_max[k] } else { 0.0 });
        let quadratic = |dq: &JointVector| robot.bias_forces(&q, dq).map(|b| b - g);
        let mut diagonal = [JointVector::zeros(); MAX_DOF];
        for (k, c) in diagonal.iter_mut().enumerate().take(n) {
            *c = quadratic(&unit(k)).map_err(failed)?;
        }
        let mut velocity = diagonal[..n]
            .iter()
            .fold(JointVector::zeros(), |acc, c| acc + c.abs());
        for k in 0..n {
            for l in k + 1..n {
                let both = quadratic(&(unit(k) + unit(l))).map_err(failed)?;
                velocity += (both - diagonal[k] - diagonal[l]).abs();
            }
        }
        for j in 0..n {
            demands.push(BrakingDemand {
                coupling: (0..n).map(|k| m[(j, k)].abs() * dq_max[k]).sum(),
                gravity: g[j].abs(),
                velocity: velocity[j],
                torque: u_max[j],
            });
        }
    }
    Ok(demands)
}

/// Braking limits of a torque robot from the per-posture bound. Every joint gets the same
/// stopping time `f / w` from the enforced speed limit `f dq_max` (speed fraction `f`): its
/// deceleration is `D = w dq_max`, and in every sampled posture braking every joint at once
/// needs at most `w coupling + gravity + f^2 velocity <= u_max` ([`BrakingDemand`]: exact
/// in the accelerations, a bound over every speed up to `f dq_max`). With `w0` the rate at
/// rest (gravity only), `f` is the largest fraction up to 1 that still leaves the rate
/// `w0 / 2`: the velocity-dependent bias takes at most half of the torque that gravity and
/// braking leave. The rate there is used times [`TORQUE_HEADROOM_SHARE`]. A robot whose
/// torques cannot even hold it against gravity is refused.
fn torque_braking_derated(robot: &Robot) -> Result<Braking, ControllerError> {
    let demands = braking_demands(robot)?;
    let lowest =
        |f: &dyn Fn(&BrakingDemand) -> f64| demands.iter().map(f).fold(f64::INFINITY, f64::min);
    let rest_rate = lowest(&|d| d.rate(0.0));
    if !(rest_rate > 0.0 && rest_rate.is_finite()) {
        return Err(ControllerError::Settings(
            "the torque bounds cannot brake the robot against gravity even at rest".into(),
        ));
    }
    let fraction = lowest(&|d| d.fraction_for(0.5 * rest_rate)).min(1.0);
    let rate = lowest(&|d| d.rate(fraction)) * TORQUE_HEADROOM_SHARE;
    Ok(Braking {
        dq_max: robot.dq_max() * fraction,
        decel: robot.dq_max() * rate,
        speed_fraction: fraction,
    })
}

/// Entry-wise maxima of `|M(q)|` and `|N(q, dq)|` over sampled postures within the joint
/// limits and speeds in `{-dq_max, 0, dq_max}` per joint.
fn dynamics_bounds(robot: &Robot) -> Result<(JointMatrix, JointVector), ControllerError> {
    let n = robot.dof();
    let dq_max = robot.dq_max();
    let failed = |e: crate::robot::RobotError| ControllerError::Settings(e.to_string());
    let mut mass = JointMatrix::zeros();
    let mut bias = JointVector::zeros();
    let mut rng = SplitMix64::new(0x5afe_b4a6e);
    let postures = posture_count(n);
    let speed_corners = 3usize.pow(n as u32).min(729);
    for p in 0..postures {
        let q = sampled_posture(robot, p, &mut rng);
        let m = robot.mass_matrix(&q).map_err(failed)?;
        mass = mass.zip_map(&m, |a, b| a.max(b.abs()));
        for c in 0..speed_corners {
            let mut dq = JointVector::zeros();
            let mut code = c;
            for j in 0..n {
                dq[j] = (code % 3) as f64 - 1.0;
                dq[j] *= dq_max[j];
                code /= 3;
            }
            let nb = robot.bias_forces(&q, &dq).map_err(failed)?;
            bias = bias.zip_map(&nb, |a, b| a.max(b.abs()));
        }
    }
    Ok((mass, bias))
}

/// How many postures the dynamics bounds sample for a robot with `n` joints.
fn posture_count(n: usize) -> usize {
    if n <= 2 {
        GRID_POINTS.pow(n as u32)
    } else {
        RANDOM_POSTURES
    }
}

/// Posture `p` of the sampling: a grid point for at most two joints, else a random posture
/// within the joint limits.
fn sampled_posture(robot: &Robot, p: usize, rng: &mut SplitMix64) -> JointVector {
    let n = robot.dof();
    let (q_min, q_max) = (robot.q_min(), robot.q_max());
    let mut q = JointVector::zeros();
    let mut index = p;
    for j in 0..n {
        let f = if n <= 2 {
            let k = index % GRID_POINTS;
            index /= GRID_POINTS;
            k as f64 / (GRID_POINTS - 1) as f64
        } else {
            rng.next_f64()
        };
        q[j] = q_min[j] + f * (q_max[j] - q_min[j]);
    }
    q
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    /// A map kept in place by `update` is the map `new` builds at every state, for both
    /// kinds of robot (the torque robot's `M^-1` changes with the state, so a map left from
    /// the last state would fail), and an acceleration robot's stays the identity.
    #[test]
    fn a_map_updated_in_place_is_the_map_of_its_state() {
        let mut rng = SplitMix64::new(41);
        for name in ["m16ib", "planar2"] {
            let robot = Robot::builtin(name).unwrap();
            let mut map = ControlMap::identity(robot.dof());
            for _ in 0..200 {
                let q = JointVector::from_fn(|j, _| {
                    if j < robot.dof() {
                        rng.uniform(-2.0, 2.0)
                    } else {
                        0.0
                    }
                });
                let dq = q.map(|x| 0.5 * x);
                assert!(map.update(&robot, &q, &dq));
                let fresh = ControlMap::new(&robot, &q, &dq).unwrap();
                assert_eq!((map.a, map.b), (fresh.a, fresh.b), "{name} at {q:?}");
                assert_eq!(
                    map.is_identity(),
                    robot.input_kind() == InputKind::Acceleration
                );
            }
        }
    }

    /// Integrate `q'' = f(q, q', u)` with the torque held over `dt` (fine RK4): the truth.
    pub(in crate::safety) fn held_torque_end(
        robot: &Robot,
        q: JointVector,
        dq: JointVector,
        u: &JointVector,
        dt: f64,
    ) -> (JointVector, JointVector) {
        let steps = 200;
        let h = dt / steps as f64;
        let f = |q: &JointVector, dq: &JointVector| robot.forward_dynamics(q, dq, u).unwrap();
        let (mut q, mut dq) = (q, dq);
        for _ in 0..steps {
            let (k1q, k1v) = (dq, f(&q, &dq));
            let (k2q, k2v) = (
                dq + k1v * (h / 2.0),
                f(&(q + k1q * (h / 2.0)), &(dq + k1v * (h / 2.0))),
            );
            let (k3q, k3v) = (
                dq + k2v * (h / 2.0),
                f(&(q + k2q * (h / 2.0)), &(dq + k2v * (h / 2.0))),
            );
            let (k4q, k4v) = (dq + k3v * h, f(&(q + k3q * h), &(dq + k3v * h)));
            q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (h / 6.0);
            dq += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0);
        }
        (q, dq)
    }

    /// Regression (issue 8, a 200 ms communication step on planar2): the speed rows held the
    /// start-of-sample acceleration to the full speed limit, and under the held torque the
    /// speed drifted past it by the end of the sample. A speed that the rows allow at the end
    /// of the sample (predicted with the start acceleration) must be within the limit in the
    /// fine RK4 truth of the plant, from random states up to the speed limit.
    #[test]
    fn held_torque_drift_past_the_speed_limit_within_one_long_sample() {
        let robot = Robot::builtin("planar2").unwrap();
        let limits = JointLimits::of(&robot).unwrap();
        let mut rng = SplitMix64::new(21);
        let mut checked = 0;
        for dt in [0.01, 0.05, 0.1, 0.2] {
            for _ in 0..2000 {
                let draw = |rng: &mut SplitMix64, m: f64| m * (2.0 * rng.next_f64() - 1.0);
                let q = JointVector::from_fn(|j, _| if j < 2 { draw(&mut rng, 3.0) } else { 0.0 });
                let dq = JointVector::from_fn(|j, _| {
                    if j < 2 {
                        draw(&mut rng, limits.ranges[j].dq_max)
                    } else {
                        0.0
                    }
                });
                let u = JointVector::from_fn(|j, _| {
                    if j < 2 {
                        robot.u_max()[j] * if rng.next_f64() < 0.5 { -1.0 } else { 1.0 }
                    } else {
                        0.0
                    }
                });
                let ddq = robot.forward_dynamics(&q, &dq, &u).unwrap();
                let (_, dq_end) = held_torque_end(&robot, q, dq, &u, dt);
                for j in 0..2 {
                    let allowed = limits.drift_safe_range(j, dt).dq_max;
                    if (dq[j] + ddq[j] * dt).abs() > allowed {
                        continue;
                    }
                    checked += 1;
                    let limit = limits.ranges[j].dq_max;
                    assert!(
                        dq_end[j].abs() <= limit + 1e-9,
                        "joint {j}, dt {dt}: end speed {} beyond {limit}",
                        dq_end[j]
                    );
                }
            }
        }
        assert!(checked > 4000, "only {checked} samples within the rows");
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

    #[test]
    fn planar2_keeps_its_speed_limit_and_the_braking_of_the_entry_wise_bound() {
        let robot = Robot::builtin("planar2").unwrap();
        let braking = braking_limits(&robot).unwrap();
        assert_eq!(braking.speed_fraction, 1.0);
        assert_eq!(braking.dq_max, robot.dq_max());
        assert_eq!(Some(braking.decel), torque_decelerations(&robot).unwrap());
    }

    /// The default look-ahead is the stop from the enforced speed limit at the input bound
    /// alone: `dq_max / u_max` for an acceleration robot; for a torque robot no shorter than
    /// that stop at the inertia of any sampled posture (`M_jj(q)`, by the CRBA) and no longer
    /// than the stop at the guaranteed deceleration, which keeps a reserve for coupling.
    #[test]
    fn the_default_look_ahead_is_the_stop_at_the_input_bound() {
        let m16ib = Robot::builtin("m16ib").unwrap();
        let limits = JointLimits::of(&m16ib).unwrap();
        let direct = (0..m16ib.dof())
            .map(|j| m16ib.dq_max()[j] / m16ib.u_max()[j])
            .fold(0.0, f64::max);
        assert!((limits.nominal_stopping_time() - direct).abs() < 1e-12);
        let planar = Robot::builtin("planar2").unwrap();
        let limits = JointLimits::of(&planar).unwrap();
        let braking = braking_limits(&planar).unwrap();
        let mut rng = SplitMix64::new(3);
        for _ in 0..200 {
            let q = JointVector::from_fn(|j, _| if j < 2 { rng.uniform(-3.1, 3.1) } else { 0.0 });
            let m = planar.mass_matrix(&q).unwrap();
            for j in 0..2 {
                let stop = braking.dq_max[j] * m[(j, j)] / planar.u_max()[j];
                assert!(limits.nominal_stopping_time() >= stop * (1.0 - 1e-9));
            }
        }
        assert!(limits.nominal_stopping_time() < limits.stopping_time());
        println!(
            "planar2: {:.3} s at the input bound, {:.3} s at the guaranteed deceleration",
            limits.nominal_stopping_time(),
            limits.stopping_time()
        );
    }

    #[test]
    fn the_drift_margin_covers_the_held_torque_plant_of_planar2() {
        let robot = Robot::builtin("planar2").unwrap();
        let limits = JointLimits::of(&robot).unwrap();
        let mut rng = SplitMix64::new(8);
        for dt in [0.01, 0.05, 0.1] {
            for _ in 0..300 {
                let draw = |rng: &mut SplitMix64, m: f64| m * (2.0 * rng.next_f64() - 1.0);
                let q = JointVector::from_fn(|j, _| if j < 2 { draw(&mut rng, 3.0) } else { 0.0 });
                let dq = JointVector::from_fn(|j, _| if j < 2 { draw(&mut rng, 1.0) } else { 0.0 });
                let u = JointVector::from_fn(|j, _| {
                    if j < 2 {
                        draw(&mut rng, robot.u_max()[j])
                    } else {
                        0.0
                    }
                });
                let ddq = robot.forward_dynamics(&q, &dq, &u).unwrap();
                let (q_end, dq_end) = held_torque_end(&robot, q, dq, &u, dt);
                for j in 0..2 {
                    let range = limits.ranges[j];
                    // Error of q + S(v) at the end against the constant-acceleration prediction.
                    let (q_pred, v_pred) = (
                        q[j] + dq[j] * dt + 0.5 * ddq[j] * dt * dt,
                        dq[j] + ddq[j] * dt,
                    );
                    let slope = range.dq_max / range.decel + 0.5 * dt;
                    let error = (q_end[j] - q_pred).abs() + slope * (dq_end[j] - v_pred).abs();
                    let margin = range.q_max - limits.drift_safe_range(j, dt).q_max;
                    assert!(
                        error <= margin,
                        "joint {j}, dt {dt}: error {error} > margin {margin}"
                    );
                }
            }
        }
    }
}
