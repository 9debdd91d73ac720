//! Speed and separation monitoring (ISO/TS 15066:2016, 5.5.4): every pair keeps the
//! protective separation distance `S_p = v_h (T_r + T_s) + v_r T_r + S_s + C + Z_d + Z_r`,
//! `v_r` the robot's speed towards the human at the pair and `S_s = v_r T_s / 2` its stopping
//! distance at constant deceleration within `T_s`. Where the separation allows it the baseline
//! is followed, the robot's speed towards the human capped at what the separation allows;
//! below `S_p` at standstill the robot brakes (a category 2 stop) and may only move away.

use super::super::assemble::{Assembly, Problem};
use super::super::decide::Attempt;
use super::super::qp::{LinearConstraint, SafeControlQp};
use super::pair_motion::PairMotion;
use super::solve::found;
use super::{MethodDecision, SsmParameters};

/// `S_p` (m) for the robot's speed `v_r` towards the human (m/s; a speed away counts as 0)
/// and stopping time `t_s` (s).
pub fn protective_separation(p: &SsmParameters, v_r: f64, t_s: f64) -> f64 {
    let v_r = v_r.max(0.0);
    p.v_h * (p.t_r + t_s) + v_r * p.t_r + v_r * t_s / 2.0 + p.c + p.z_d + p.z_r
}

/// The largest speed towards the human (m/s) whose `S_p` the separation `d` still keeps;
/// `None` below `S_p` at standstill (the protective stop).
pub fn allowed_approach_speed(p: &SsmParameters, d: f64, t_s: f64) -> Option<f64> {
    let at_rest = protective_separation(p, 0.0, t_s);
    (d >= at_rest).then(|| (d - at_rest) / (p.t_r + t_s / 2.0))
}

impl Assembly<'_> {
    /// `ssm`: the rows cap every pair's speed towards the human after this sample; the target
    /// is `u_ref`, or the full brake while a pair is below its `S_p` at standstill (status 3).
    /// Where the caps cannot all be met, no pair's speed towards the human may grow (status 2,
    /// or 3 in a stop); else the safe stop.
    pub(super) fn ssm(
        &self,
        p: &SsmParameters,
        problem: &mut Problem,
        qp: &mut SafeControlQp,
    ) -> MethodDecision {
        let t_s = p.t_s.unwrap_or(self.limits.stopping_time());
        let stopping = self.push_speed_caps(p, t_s, problem, false);
        let margin =
            self.critical_margin(|m| protective_separation(p, m.robot_approach, t_s) - m.d);
        let target = if stopping {
            self.full_brake(problem, qp).u
        } else {
            self.inputs.u_ref
        };
        let attempt = |relaxed| match (stopping, relaxed) {
            (true, _) => Attempt::SafeStop,
            (false, false) => Attempt::AllRows,
            (false, true) => Attempt::ClosestPair,
        };
        let mut decision = self
            .closest_keeping(&target, problem, qp)
            .map(|u| found(u, attempt(false), false));
        if decision.is_none() {
            self.push_speed_caps(p, t_s, problem, true);
            decision = self
                .closest_keeping(&target, problem, qp)
                .map(|u| found(u, attempt(true), true));
        }
        let decision = decision.unwrap_or_else(|| self.full_brake(problem, qp));
        MethodDecision { decision, margin }
    }

    /// The viability rows and every pair's cap on its speed towards the human after the
    /// sample: what its separation allows (0 below `S_p` at standstill), or where `relaxed`
    /// at least its speed now (no pair approaches faster). Whether some pair is below its
    /// `S_p` at standstill.
    fn push_speed_caps(
        &self,
        p: &SsmParameters,
        t_s: f64,
        problem: &mut Problem,
        relaxed: bool,
    ) -> bool {
        self.viability(problem);
        let mut stopping = false;
        for pair in self.sources.measured_pairs() {
            let motion = self.sources.pair_motion(pair);
            let allowed = allowed_approach_speed(p, motion.d, t_s);
            stopping |= allowed.is_none();
            let mut cap = allowed.unwrap_or(0.0);
            if relaxed {
                cap = cap.max(motion.robot_approach);
            }
            let row = self.approach_row(&motion, cap);
            // A row that every input in the box keeps changes nothing.
            if problem.bounds.highest(&row.a) > row.b {
                problem.method_rows.propose(motion.d, row);
            }
        }
        problem.method_rows.commit();
        stopping
    }

    /// The row `v_r(next) <= cap`: the robot point's speed towards the human after the sample,
    /// `n . J_c (dq + dt (A u + b))` with the Jacobian of now.
    fn approach_row(&self, motion: &PairMotion, cap: f64) -> LinearConstraint {
        let dt = self.sources.settings.dt;
        let drift = motion.speed_gain.dot(&self.dynamics.map.b);
        LinearConstraint::new(motion.gain * dt, cap - motion.robot_approach - dt * drift)
    }
}
