//! No-approach rows: below its `dmin` no pair may be brought closer by the robot's own
//! motion, and above it no pair may be approached faster than the robot can still brake
//! before `dmin` (speed and separation monitoring as in ISO/TS 15066).

use crate::geometry::CapsuleContact;
use crate::robot::JointVector;

use super::control_map::InputBox;
use super::pair_search::near_pairs::PairIndex;
use super::qp::LinearConstraint;
use super::row_set::{NormalGain, RowSet};
use super::safety_rows::RowSources;

/// Share of the best deceleration along a pair normal this sample that the no-approach rows
/// above `d_min` count on for the samples to come (the configuration, and so that best,
/// changes as the arm brakes).
const BRAKING_SHARE: f64 = 0.5;

/// Closing speed (m/s) the robot may have along a pair normal at the end of this sample, at
/// `gap` (m) over `d_min` now, and still stop closing before `d_min`, braking at `decel`
/// (m/s^2) from the next sample on (samples of `dt`, s) while the human approaches along the
/// normal at `human` (m/s, >= 0): the largest `v` with
/// `v^2 + 2 human v <= 2 decel (gap - dt (human + max(v, (closing_now + v) / 2)))`, the
/// robot's braking distance plus what the human covers meanwhile within what is left of the
/// gap after this sample. This sample is covered at its end speed, or at the mean of the
/// closing speed now (`closing_now`, m/s, counted as >= 0) and at its end where that is more:
/// an arm braking hard to the curve still covers more than its end speed would, and would
/// arrive inside `d_min` faster than one sample there can brake. Zero where this sample uses
/// up the gap, or with no deceleration.
pub(super) fn braking_allowance(
    gap: f64,
    decel: f64,
    human: f64,
    closing_now: f64,
    dt: f64,
) -> f64 {
    let (decel, human, closing_now) = (decel.max(0.0), human.max(0.0), closing_now.max(0.0));
    let at_end = braking_curve(gap - dt * human, decel, human + decel * dt);
    let at_mean = braking_curve(
        gap - dt * (human + 0.5 * closing_now),
        decel,
        human + 0.5 * decel * dt,
    );
    at_end.min(at_mean)
}

/// The largest `v >= 0` with `v^2 + 2 half_b v <= 2 decel reach` (0 where `reach <= 0`).
fn braking_curve(reach: f64, decel: f64, half_b: f64) -> f64 {
    ((half_b * half_b + 2.0 * decel * reach.max(0.0)).sqrt() - half_b).max(0.0)
}

/// The robot's own separating speed along a pair normal after one sample, `r(u) = r0 + g . u`
/// (m/s), the human held still and the closest point fixed on its link; the current one; the
/// human's approach speed along the normal (m/s, >= 0).
struct NormalRate {
    r0: f64,
    g: JointVector,
    now: f64,
    human_approach: f64,
}

impl RowSources<'_> {
    /// No-approach rows (`no_approach`), hard rows after the safety rows. For every measured
    /// pair below dmin, and above it every pair within its row reach
    /// (`NearPairs::row_reach`, the gap in which braking may have to begin) or with a safety
    /// row, whatever its criterion says (a human moving away does not let the robot chase it
    /// up to `dmin` at speed), the robot's own separating speed along the pair normal
    /// after this sample, the human held still and the closest point fixed on its link,
    /// `r(u) = -n . (v_c + dt a_c(u))` (m/s), must be `>= -allowance`: below `d_min` the
    /// allowance is zero (the robot only moves away or sideways); above it, the closing speed
    /// from which the robot still stops before `d_min` while the human keeps approaching
    /// ([`braking_allowance`], speed and separation monitoring as in ISO/TS 15066), so that it
    /// does not arrive at `d_min` closing faster than one sample can brake. A robot that
    /// cannot meet them within the sample is then held to a common braking input by
    /// [`RowSet::loosen_no_approach_rows_for`]. Rows no input in `bounds` can violate are left out.
    pub fn push_no_approach_rows(&self, dt: f64, bounds: &InputBox, rows: &mut RowSet) {
        for robot in 0..self.scene.robot.len() {
            // A capsule with no pair within its row reach and no safety row has no such row
            // (rows are only ever dropped here, never added).
            let none = !self.pairs.robot_in_row_reach(robot) && !rows.has_safety_row_of(robot);
            if !self.scene.robot[robot].refined || none {
                continue;
            }
            for &human in self.pairs.near_humans() {
                let pair = PairIndex { robot, human };
                let Some(contact) = self.pairs.measured_contact(pair) else {
                    continue;
                };
                let gap = contact.distance - self.pairs.dmin(human);
                // Beyond the row reach only pairs that met the criterion: both sets are ones
                // culling provably measures, so a culled controller answers as one measuring
                // every pair.
                let within = contact.distance < self.pairs.row_reach(human);
                if gap >= 0.0 && !within && !rows.has_safety_row(pair) {
                    continue;
                }
                let known = rows.pair_gain(pair);
                let rate = self.normal_rate(pair, contact, dt, known);
                let lowest = rate.r0 - bounds.highest(&-rate.g);
                let floor = if gap < 0.0 {
                    // Below dmin, the robot's motion over the sample, not only its end, may
                    // not close: the mean separating speed (now + r(u)) / 2 >= 0 asks an arm
                    // still closing to reverse, r(u) >= -now.
                    (-rate.now).max(0.0)
                } else {
                    // The allowance is >= 0 (never NaN): a row no input makes negative is
                    // out without it.
                    if lowest >= 0.0 {
                        continue;
                    }
                    let best = rate.r0 + bounds.highest(&rate.g);
                    let decel = BRAKING_SHARE * (best - rate.now) / dt;
                    -braking_allowance(gap, decel, rate.human_approach, -rate.now, dt)
                };
                if lowest >= floor {
                    continue;
                }
                // r(u) = r0 + g . u >= floor, i.e. -g . u <= r0 - floor.
                // Below dmin, a pair separating now may end the sample closing at up to
                // that speed with the mean over the sample not closing.
                let mean_credit = if gap < 0.0 { rate.now.max(0.0) } else { 0.0 };
                let row = LinearConstraint {
                    a: -rate.g,
                    b: rate.r0 - floor,
                };
                rows.push_no_approach(row, mean_credit);
            }
        }
    }

    /// The robot's separating speed along the normal of `contact` (robot capsule `robot`,
    /// refined, and human capsule `human`) after a sample of `dt` (s) as an affine function of
    /// `u`, the current one, and the human's approach speed along the normal. The Jacobian
    /// and gain along the normal come from `known` when the safety rows built them.
    fn normal_rate(
        &self,
        pair: PairIndex,
        contact: &CapsuleContact,
        dt: f64,
        known: Option<&NormalGain>,
    ) -> NormalRate {
        let state = &self.scene.robot[pair.robot];
        debug_assert!(state.refined, "capsule of a no-approach row not refined");
        let (s, n) = (contact.s, contact.normal);
        let velocity = state.motion.velocity_at(s);
        let bias = state.bias_a * (1.0 - s) + state.bias_b * s;
        let built;
        let normal = match known {
            Some(normal) => normal,
            None => {
                built = self.normal_gain(pair);
                &built
            }
        };
        let drift = self.map.with_input_drift(&bias, &normal.input_drift);
        NormalRate {
            r0: -n.dot(&(velocity + drift * dt)),
            g: normal.gain * -dt,
            now: -n.dot(&velocity),
            human_approach: (-n.dot(&self.scene.human[pair.human].velocity_at(contact.t))).max(0.0),
        }
    }
}
