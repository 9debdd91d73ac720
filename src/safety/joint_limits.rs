//! Joint limits (U_Gamma) as constraints on `u`, per step.
//!
//! Joint limits keep every joint viable (see [`super::viability`]): within one sample its
//! speed stays within the limit and it can still stop before its position limits with the
//! deceleration its drive always has. For acceleration input they tighten the input box,
//! for torque input they are rows on `q'' = A u + b` (the control map). The limits
//! themselves come from the one-time characterisation of [`super::braking_limits`].

use crate::robot::{JointVector, Robot, MAX_DOF};

use super::braking_limits::characterise;
use super::control_map::{ControlMap, InputBox};
use super::qp::LinearConstraint;
use super::row_set::{RowKind, RowSet};
use super::viability::JointRange;
use super::ControllerError;

/// Largest share of a torque robot's speed limit that the drift margin of a long sample
/// takes off it.
const MAX_SPEED_MARGIN: f64 = 0.5;
/// Share of a speed limit below which the drift of a held torque over a sample is left to the
/// characterised bound (the margin it costs is negligible).
const NEGLIGIBLE_DRIFT: f64 = 1e-3;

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
    /// of its characterisation ([`characterise`]), and for torque input the drift rate of
    /// the acceleration.
    pub fn of(robot: &Robot) -> Result<Self, ControllerError> {
        let characterisation = characterise(robot)?;
        let braking = characterisation.braking;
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
        Ok(Self {
            ranges,
            nominal_stop: characterisation.nominal_stop,
            jerk: characterisation.jerk,
            dof: robot.dof(),
        })
    }

    /// The characterised bound on how fast each joint's acceleration drifts under a held
    /// torque (rad/s^3), for every state; zero for acceleration input.
    pub fn jerk_bound(&self) -> &JointVector {
        &self.jerk
    }

    /// Whether that bound moves a speed limit by more than [`NEGLIGIBLE_DRIFT`] of it over a
    /// sample of `dt` (s): then a step measures the drift of its own input instead.
    pub fn drift_matters(&self, dt: f64) -> bool {
        (0..self.dof)
            .any(|j| 0.5 * self.jerk[j] * dt * dt > NEGLIGIBLE_DRIFT * self.ranges[j].dq_max)
    }

    /// Joint `j`'s range, the joint's limits.
    pub(super) fn range(&self, j: usize) -> &JointRange {
        &self.ranges[j]
    }

    /// Joint `j`'s range for the viability rows of a torque robot over a sample `dt`, its
    /// acceleration drifting at most at `jerk` (rad/s^3): the
    /// position and speed limits moved in by how far the plant can end up from the predicted
    /// state. The rows hold the acceleration of the sample's start; under the held torque it
    /// drifts by at most `J t`, so the end of the sample is off by `J dt^3/6` in position and
    /// `J dt^2/2` in speed, which moves `q + S(v)` by at most
    /// `J dt^3/6 + (v_max/D + dt/2) J dt^2/2`. The speed limit moves in by `J dt^2/2`, at most
    /// by [`MAX_SPEED_MARGIN`] of it.
    pub(super) fn drift_safe_range(&self, j: usize, dt: f64, jerk: f64) -> JointRange {
        let range = self.ranges[j];
        let dt2 = dt * dt;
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

    /// The time to stop from the speed limit at the guaranteed deceleration, slowest joint (s):
    /// `ssm`'s default stopping time `T_s`.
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
    /// acceleration `A_j u + b_j` within its viable range over the sample `dt` (the range
    /// moved in for an acceleration drifting at `jerk`, rad/s^3), a return from
    /// past a limit asked at no more than the guaranteed deceleration `D` (so always met).
    pub fn push_rows(
        &self,
        (q, dq): (&JointVector, &JointVector),
        dt: f64,
        jerk: &JointVector,
        map: &ControlMap,
        rows: &mut RowSet,
    ) {
        for j in 0..self.dof {
            let range = self.drift_safe_range(j, dt, jerk[j]);
            let (lo, hi) =
                range.acceleration_range(q[j], dq[j], dt, f64::NEG_INFINITY, f64::INFINITY);
            // Past a limit (a plant that overshot) the return may ask for more than the drive
            // has: ask for the deceleration it always has, which every joint gets at once.
            let (lo, hi) = (lo.min(range.decel), hi.max(-range.decel));
            let a_row: JointVector = map.a.row(j).transpose();
            rows.push_hard(
                RowKind::JointLimit,
                LinearConstraint {
                    a: a_row,
                    b: hi - map.b[j],
                },
            );
            rows.push_hard(
                RowKind::JointLimit,
                LinearConstraint {
                    a: -a_row,
                    b: map.b[j] - lo,
                },
            );
        }
    }
}

#[cfg(test)]
#[path = "joint_limits_tests.rs"]
pub(super) mod tests;
