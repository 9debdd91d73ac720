//! One-time braking characterisation of a robot over sampled postures: the speed limit the
//! controller enforces, the deceleration every joint can always brake with, how fast a held
//! torque's acceleration drifts, and the default look-ahead. Computed once when a controller
//! is built, never per step.

use crate::math::SplitMix64;
use crate::robot::{InputKind, JointMatrix, JointVector, Robot, MAX_DOF};

use super::ControllerError;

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
    braking_limits_sampled(robot, &mut None)
}

/// Entry-wise bounds of `|M|` and `|N|` over the sampled postures ([`dynamics_bounds`]),
/// sampled at the first use and kept for the next.
type SampledDynamics = Option<(JointMatrix, JointVector)>;

/// [`dynamics_bounds`] of `robot`, from `sampled` when already computed.
fn sampled_dynamics<'a>(
    robot: &Robot,
    sampled: &'a mut SampledDynamics,
) -> Result<&'a (JointMatrix, JointVector), ControllerError> {
    if sampled.is_none() {
        *sampled = Some(dynamics_bounds(robot)?);
    }
    Ok(sampled.as_ref().expect("sampled above"))
}

/// [`braking_limits`] with the dynamics bounds shared through `sampled`.
fn braking_limits_sampled(
    robot: &Robot,
    sampled: &mut SampledDynamics,
) -> Result<Braking, ControllerError> {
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
            Ok(torque_decelerations(robot, sampled)?.map_or(derated, full_speed))
        }
    }
}

/// What a controller's joint limits take from the robot's braking characterisation.
#[derive(Clone, Copy, Debug)]
pub(super) struct Characterisation {
    /// Enforced speed limits and braking decelerations.
    pub braking: Braking,
    /// Bound on how fast each joint's acceleration drifts under a held torque, with its
    /// safety factor (rad/s^3); zero for acceleration input.
    pub jerk: JointVector,
    /// The default look-ahead (s): the stop from the enforced speed limit at the input bound.
    pub nominal_stop: f64,
}

/// The characterisation of `robot` over its sampled postures, each sampling done once.
pub(super) fn characterise(robot: &Robot) -> Result<Characterisation, ControllerError> {
    let mut sampled = None;
    let braking = braking_limits_sampled(robot, &mut sampled)?;
    let jerk = match robot.input_kind() {
        InputKind::Acceleration => JointVector::zeros(),
        InputKind::Torque => torque_jerk_bound(robot, &braking.dq_max)? * JERK_SAFETY,
    };
    let nominal_stop = nominal_stopping_time(robot, &braking.dq_max, &mut sampled)?;
    Ok(Characterisation {
        braking,
        jerk,
        nominal_stop,
    })
}

/// The time to stop from the enforced speed limits `dq_max` at each joint's own input bound,
/// slowest joint (s); for torque input at `u_max_j / max M_jj` over the sampled postures.
fn nominal_stopping_time(
    robot: &Robot,
    dq_max: &JointVector,
    sampled: &mut SampledDynamics,
) -> Result<f64, ControllerError> {
    let u_max = robot.u_max();
    let inertia = match robot.input_kind() {
        InputKind::Acceleration => JointMatrix::identity(),
        InputKind::Torque => sampled_dynamics(robot, sampled)?.0,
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
fn torque_decelerations(
    robot: &Robot,
    sampled: &mut SampledDynamics,
) -> Result<Option<JointVector>, ControllerError> {
    let n = robot.dof();
    let (mass_bound, bias_bound) = *sampled_dynamics(robot, sampled)?;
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
mod tests {
    use super::*;

    /// planar2 brakes from its own speed limit with the entry-wise bound's decelerations.
    #[test]
    fn planar2_keeps_its_speed_limit_and_the_braking_of_the_entry_wise_bound() {
        let robot = Robot::builtin("planar2").unwrap();
        let braking = braking_limits(&robot).unwrap();
        assert_eq!(braking.speed_fraction, 1.0);
        assert_eq!(braking.dq_max, robot.dq_max());
        assert_eq!(
            Some(braking.decel),
            torque_decelerations(&robot, &mut None).unwrap()
        );
    }
}
