//! Scripted human motions: a pose and its exact rate at any time.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::checks::{
    check_finite, check_finite_point, check_not_below, check_positive, check_walk,
};
use super::profile::{smoothstep, SmoothMove, WALK_SPEED};
use super::random_goals::{RandomGoals, RandomGoalsParams};
use super::replay::Trajectory;
use super::{HumanError, HumanPose, HumanPoseRate};

/// An elliptic path at constant angular rate: offset `(a cos(w t), b sin(w t))` from `center`.
///
/// The heading stays 0 (the body keeps facing world +x, as the authors' recorded run only moves
/// the human's planar offset) and the arm hangs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EllipseParams {
    /// Centre of the ellipse (m).
    pub center: [f64; 2],
    /// Semi-axes along world x and y (m).
    pub semi_axes: [f64; 2],
    /// Angular rate w of the parameter (rad/s).
    pub angular_rate: f64,
}

impl Default for EllipseParams {
    /// The authors' recorded run: `(2 cos(0.02 k), sin(0.02 k))` m at step k of 20 Hz, i.e.
    /// semi-axes (2, 1) m and 0.4 rad/s around the robot base at the origin.
    fn default() -> Self {
        Self {
            center: [0.0, 0.0],
            semi_axes: [2.0, 1.0],
            angular_rate: 0.4,
        }
    }
}

impl EllipseParams {
    /// A disk path crossing the planar arm's workspace (case A, base at (-0.3, -0.3), reach
    /// 0.535 m): centred on the base, semi-axes (0.7, 0.35) m, so it passes 0.35 m from the base
    /// twice a lap, at 0.4 rad/s (at most 0.28 m/s).
    pub fn planar_crossing() -> Self {
        Self {
            center: [-0.3, -0.3],
            semi_axes: [0.7, 0.35],
            angular_rate: 0.4,
        }
    }

    fn sample(&self, t: f64) -> (HumanPose, HumanPoseRate) {
        let (s, c) = (self.angular_rate * t).sin_cos();
        let [a, b] = self.semi_axes;
        let w = self.angular_rate;
        let pose = HumanPose {
            x: self.center[0] + a * c,
            y: self.center[1] + b * s,
            yaw: 0.0,
            arm_reach: 0.0,
        };
        let rate = HumanPoseRate {
            x: -a * w * s,
            y: b * w * c,
            yaw: 0.0,
            arm_reach: 0.0,
        };
        (pose, rate)
    }
}

/// Walk up to a target, reach into it with the right arm, turn round and walk away.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ApproachParams {
    /// The point approached, e.g. the robot base (m).
    pub target: [f64; 2],
    /// Direction from the target to the start point (rad): 0 comes from +x.
    pub from_direction: f64,
    /// Start distance from the target (m).
    pub start_distance: f64,
    /// Stopping distance from the target, arm's length (m).
    pub stop_distance: f64,
    /// Distance from the target where the walk away ends (m).
    pub leave_distance: f64,
    /// Cruise walking speed (m/s).
    pub walk_speed: f64,
    /// Duration of each speed ramp, from rest to cruise and back (s).
    pub ramp_time: f64,
    /// Time to raise the arm from hanging to horizontal, and to lower it again (s).
    pub reach_time: f64,
    /// Time the arm stays raised (s).
    pub hold_time: f64,
    /// Time to turn round by pi before leaving (s).
    pub turn_time: f64,
}

impl Default for ApproachParams {
    /// From 3 m on +x towards the origin at 1.6 m/s (ISO 13855), stop at 0.9 m, reach over 1 s,
    /// hold 1 s, lower over 1 s, turn over 1 s, leave back to 3 m. The 1 s ramps peak at
    /// 2.5 m/s^2, a brisk human start.
    fn default() -> Self {
        Self {
            target: [0.0, 0.0],
            from_direction: 0.0,
            start_distance: 3.0,
            stop_distance: 0.9,
            leave_distance: 3.0,
            walk_speed: WALK_SPEED,
            ramp_time: 1.0,
            reach_time: 1.0,
            hold_time: 1.0,
            turn_time: 1.0,
        }
    }
}

impl ApproachParams {
    /// Check every parameter's range.
    pub fn validate(&self) -> Result<(), HumanError> {
        check_finite_point(["target.x", "target.y"], self.target)?;
        check_finite("from_direction", self.from_direction)?;
        check_positive("stop_distance", self.stop_distance, true)?;
        check_walk("walk_speed", self.walk_speed, self.ramp_time)?;
        check_positive("reach_time", self.reach_time, false)?;
        check_positive("hold_time", self.hold_time, true)?;
        check_positive("turn_time", self.turn_time, false)?;
        check_finite("start_distance", self.start_distance)?;
        check_finite("leave_distance", self.leave_distance)?;
        check_not_below(
            "start_distance",
            self.start_distance,
            self.stop_distance,
            "must be >= stop_distance",
        )?;
        check_not_below(
            "leave_distance",
            self.leave_distance,
            self.stop_distance,
            "must be >= stop_distance",
        )?;
        Ok(())
    }
}

/// The approach scenario with its phase times precomputed.
#[derive(Clone, Debug, PartialEq)]
pub struct Approach {
    params: ApproachParams,
    walk_in: SmoothMove,
    walk_out: SmoothMove,
    /// End times of: walk in, reach, hold, lower, turn, walk out (s).
    phase_ends: [f64; 6],
}

impl Approach {
    /// Validate the parameters and lay out the phases (walk in starts at t = 0).
    pub fn new(params: ApproachParams) -> Result<Self, HumanError> {
        params.validate()?;
        let walk_in = SmoothMove::new(
            params.start_distance - params.stop_distance,
            params.walk_speed,
            params.ramp_time,
        );
        let walk_out = SmoothMove::new(
            params.leave_distance - params.stop_distance,
            params.walk_speed,
            params.ramp_time,
        );
        let durations = [
            walk_in.duration(),
            params.reach_time,
            params.hold_time,
            params.reach_time,
            params.turn_time,
            walk_out.duration(),
        ];
        let mut phase_ends = [0.0; 6];
        let mut end = 0.0;
        for (slot, duration) in phase_ends.iter_mut().zip(durations) {
            end += duration;
            *slot = end;
        }
        Ok(Self {
            params,
            walk_in,
            walk_out,
            phase_ends,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &ApproachParams {
        &self.params
    }

    /// End times (s) of the phases: walk in, arm up, hold, arm down, turn, walk out.
    pub fn phase_ends(&self) -> [f64; 6] {
        self.phase_ends
    }

    fn sample(&self, t: f64) -> (HumanPose, HumanPoseRate) {
        let p = &self.params;
        let (dy, dx) = p.from_direction.sin_cos();
        let facing_in = p.from_direction + PI;
        let at = |distance: f64, speed_out: f64, yaw: f64, yaw_rate: f64, reach: (f64, f64)| {
            let pose = HumanPose {
                x: p.target[0] + distance * dx,
                y: p.target[1] + distance * dy,
                yaw,
                arm_reach: reach.0,
            };
            let rate = HumanPoseRate {
                x: speed_out * dx,
                y: speed_out * dy,
                yaw: yaw_rate,
                arm_reach: reach.1,
            };
            (pose, rate)
        };
        // The arm-up smoothstep saturates at 1, so it also covers the hold phase.
        let [walked, _, held, lowered, turned, _] = self.phase_ends;
        if t < walked {
            let (s, v) = self.walk_in.eval(t);
            return at(p.start_distance - s, -v, facing_in, 0.0, (0.0, 0.0));
        }
        if t < held {
            let (r, dr) = smoothstep((t - walked) / p.reach_time);
            return at(p.stop_distance, 0.0, facing_in, 0.0, (r, dr / p.reach_time));
        }
        if t < lowered {
            let (r, dr) = smoothstep((t - held) / p.reach_time);
            return at(
                p.stop_distance,
                0.0,
                facing_in,
                0.0,
                (1.0 - r, -dr / p.reach_time),
            );
        }
        if t < turned {
            let (u, du) = smoothstep((t - lowered) / p.turn_time);
            return at(
                p.stop_distance,
                0.0,
                facing_in - PI * u,
                -PI * du / p.turn_time,
                (0.0, 0.0),
            );
        }
        let (s, v) = self.walk_out.eval(t - turned);
        at(p.stop_distance + s, v, p.from_direction, 0.0, (0.0, 0.0))
    }
}

/// A scripted human motion, sampled as a pose and its exact rate at time t (s).
#[derive(Clone, Debug, PartialEq)]
pub enum Scenario {
    /// Constant-rate ellipse (default: the authors' recorded run).
    Ellipse(EllipseParams),
    /// Walk up, reach, turn, leave.
    Approach(Approach),
    /// Random goals in an annulus, precomputed for a horizon.
    RandomGoals(RandomGoals),
    /// Linear interpolation of a recorded trajectory.
    Replay(Trajectory),
}

impl Scenario {
    /// The authors' recorded ellipse around the origin.
    pub fn ellipse() -> Self {
        Scenario::Ellipse(EllipseParams::default())
    }

    /// The disk crossing the planar arm's workspace ([`EllipseParams::planar_crossing`]).
    pub fn planar_crossing() -> Self {
        Scenario::Ellipse(EllipseParams::planar_crossing())
    }

    /// The default approach towards the origin from +x.
    pub fn approach() -> Self {
        Scenario::Approach(
            Approach::new(ApproachParams::default())
                .expect("default approach parameters are valid"),
        )
    }

    /// Random goals around the origin for `seed`, over [`super::DEFAULT_HORIZON_S`].
    pub fn random_goals(seed: u64) -> Self {
        Scenario::RandomGoals(RandomGoals::new(seed, super::DEFAULT_HORIZON_S))
    }

    /// The same motion moved rigidly by `offset` (m): ellipse centre, approach target, goal
    /// annulus centre or every replayed sample. Use it to centre a scenario on a robot base.
    pub fn translated(self, offset: [f64; 2]) -> Self {
        match self {
            Scenario::Ellipse(mut e) => {
                e.center = [e.center[0] + offset[0], e.center[1] + offset[1]];
                Scenario::Ellipse(e)
            }
            Scenario::Approach(a) => {
                let mut params = a.params;
                params.target = [params.target[0] + offset[0], params.target[1] + offset[1]];
                Scenario::Approach(
                    Approach::new(params).expect("translation keeps valid parameters valid"),
                )
            }
            Scenario::RandomGoals(g) => Scenario::RandomGoals(g.translated(offset)),
            Scenario::Replay(r) => Scenario::Replay(r.translated(offset)),
        }
    }

    /// Pose and exact rate at time `t` (s). A NaN time gives a NaN pose and rate.
    pub fn sample(&self, t: f64) -> (HumanPose, HumanPoseRate) {
        if t.is_nan() {
            return (HumanPose::NAN, HumanPoseRate::NAN);
        }
        match self {
            Scenario::Ellipse(e) => e.sample(t),
            Scenario::Approach(a) => a.sample(t),
            Scenario::RandomGoals(g) => g.sample(t),
            Scenario::Replay(r) => r.sample(t),
        }
    }
}

/// Serializable description of a scenario (e.g. for a configuration file); [`ScenarioSpec::build`]
/// turns it into a [`Scenario`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ScenarioSpec {
    /// See [`Scenario::Ellipse`].
    Ellipse(EllipseParams),
    /// See [`Scenario::Approach`].
    Approach(ApproachParams),
    /// See [`Scenario::RandomGoals`].
    RandomGoals {
        /// Annulus, speeds and pauses.
        params: RandomGoalsParams,
        /// PRNG seed.
        seed: u64,
        /// Horizon the goals are drawn for (s).
        horizon_s: f64,
    },
    /// See [`Scenario::Replay`]: CSV text with header `time,x,y,yaw[,arm_reach]`.
    ReplayCsv(String),
}

impl ScenarioSpec {
    /// Validate and build the scenario.
    pub fn build(&self) -> Result<Scenario, HumanError> {
        Ok(match self {
            ScenarioSpec::Ellipse(e) => {
                check_finite_point(["center.x", "center.y"], e.center)?;
                check_finite_point(["semi_axes.x", "semi_axes.y"], e.semi_axes)?;
                check_finite("angular_rate", e.angular_rate)?;
                Scenario::Ellipse(*e)
            }
            ScenarioSpec::Approach(p) => Scenario::Approach(Approach::new(*p)?),
            ScenarioSpec::RandomGoals {
                params,
                seed,
                horizon_s,
            } => Scenario::RandomGoals(RandomGoals::with_params(*params, *seed, *horizon_s)?),
            ScenarioSpec::ReplayCsv(text) => Scenario::Replay(Trajectory::from_csv(text)?),
        })
    }
}
