//! Goal-seeking random motion: walk to random goals in an annulus, pause, repeat.
//!
//! The human starts on the annulus's outer circle, entering the goal region from its edge: a
//! start drawn inside it could put the human on top of the robot at time zero, where no
//! controller has a say.
//!
//! The goals are drawn at construction for a horizon with a small deterministic PRNG
//! (splitmix64), so sampling at any time is a binary search and allocates nothing. The walk to a
//! goal is a straight line, which may pass inside the inner radius (past the robot base): the
//! annulus bounds where the human stops, not where it walks.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::checks::{
    check_finite, check_finite_point, check_not_below, check_positive, check_walk,
};
use super::profile::{bump, smoothstep, SmoothMove, WALK_SPEED};
use super::{HumanError, HumanPose, HumanPoseRate};
use crate::math::{wrap_angle, SplitMix64};

/// Default horizon the goals are drawn for (s).
pub const DEFAULT_HORIZON_S: f64 = 3600.0;

/// Longest horizon accepted (s, one day); longer ones are cut to it. Beyond the horizon the
/// human stands still at its last goal.
pub const MAX_HORIZON_S: f64 = 86_400.0;

/// Shortest turn (s), even for a tiny change of heading.
const MIN_TURN_TIME: f64 = 0.3;

/// Parameters of the random-goal motion.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RandomGoalsParams {
    /// Centre of the goal annulus, e.g. the robot base (m).
    pub center: [f64; 2],
    /// Inner radius of the goal annulus (m).
    pub inner_radius: f64,
    /// Outer radius of the goal annulus (m).
    pub outer_radius: f64,
    /// Peak walking speed (m/s).
    pub max_speed: f64,
    /// Duration of each speed ramp (s).
    pub ramp_time: f64,
    /// Peak turning rate when turning towards the next goal (rad/s).
    pub max_yaw_rate: f64,
    /// Shortest pause at a goal (s).
    pub min_pause: f64,
    /// Longest pause at a goal (s).
    pub max_pause: f64,
    /// Goals closer to the centre than this get an arm reach during the pause (m).
    pub reach_radius: f64,
}

impl Default for RandomGoalsParams {
    /// Annulus 0.5..2.5 m around the origin, 1.6 m/s (ISO 13855) with 1 s ramps, 2 rad/s turns,
    /// pauses of 0.5..2 s, arm reach at goals within 1.2 m.
    fn default() -> Self {
        Self {
            center: [0.0, 0.0],
            inner_radius: 0.5,
            outer_radius: 2.5,
            max_speed: WALK_SPEED,
            ramp_time: 1.0,
            max_yaw_rate: 2.0,
            min_pause: 0.5,
            max_pause: 2.0,
            reach_radius: 1.2,
        }
    }
}

impl RandomGoalsParams {
    /// Check every parameter's range.
    pub fn validate(&self) -> Result<(), HumanError> {
        check_finite_point(["center.x", "center.y"], self.center)?;
        check_positive("inner_radius", self.inner_radius, true)?;
        check_positive("outer_radius", self.outer_radius, false)?;
        check_walk("max_speed", self.max_speed, self.ramp_time)?;
        check_positive("max_yaw_rate", self.max_yaw_rate, false)?;
        check_positive("min_pause", self.min_pause, false)?;
        check_positive("max_pause", self.max_pause, false)?;
        check_finite("reach_radius", self.reach_radius)?;
        check_not_below(
            "outer_radius",
            self.outer_radius,
            self.inner_radius,
            "must be >= inner_radius",
        )?;
        check_not_below(
            "max_pause",
            self.max_pause,
            self.min_pause,
            "must be >= min_pause",
        )?;
        Ok(())
    }
}

/// One leg: turn towards the goal, walk to it, pause (maybe reaching).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Leg {
    start_time: f64,
    from: [f64; 2],
    /// Unit walking direction.
    direction: [f64; 2],
    yaw_from: f64,
    yaw_change: f64,
    turn_time: f64,
    walk: SmoothMove,
    pause_time: f64,
    reach: bool,
}

impl Leg {
    fn end_time(&self) -> f64 {
        self.start_time + self.turn_time + self.walk.duration() + self.pause_time
    }

    fn sample(&self, t: f64) -> (HumanPose, HumanPoseRate) {
        let tau = t - self.start_time;
        let yaw_to = self.yaw_from + self.yaw_change;
        let pose_at = |s: f64, yaw: f64, arm: f64| HumanPose {
            x: self.from[0] + s * self.direction[0],
            y: self.from[1] + s * self.direction[1],
            yaw,
            arm_reach: arm,
        };
        if tau < self.turn_time {
            let (u, du) = smoothstep(tau / self.turn_time);
            let yaw_rate = self.yaw_change * du / self.turn_time;
            let rate = HumanPoseRate {
                yaw: yaw_rate,
                ..HumanPoseRate::ZERO
            };
            return (pose_at(0.0, self.yaw_from + self.yaw_change * u, 0.0), rate);
        }
        let tau = tau - self.turn_time;
        if tau < self.walk.duration() {
            let (s, v) = self.walk.eval(tau);
            let rate = HumanPoseRate {
                x: v * self.direction[0],
                y: v * self.direction[1],
                ..HumanPoseRate::ZERO
            };
            return (pose_at(s, yaw_to, 0.0), rate);
        }
        let tau = tau - self.walk.duration();
        let (s, _) = self.walk.eval(self.walk.duration());
        let (arm, darm) = if self.reach {
            bump(tau / self.pause_time)
        } else {
            (0.0, 0.0)
        };
        let rate = HumanPoseRate {
            arm_reach: darm / self.pause_time,
            ..HumanPoseRate::ZERO
        };
        (pose_at(s, yaw_to, arm), rate)
    }
}

/// Random goals, precomputed for a horizon; deterministic for a seed.
#[derive(Clone, Debug, PartialEq)]
pub struct RandomGoals {
    params: RandomGoalsParams,
    seed: u64,
    start: HumanPose,
    legs: Vec<Leg>,
}

/// How many goals are drawn at most for a leg that keeps out of the inner circle.
const GOAL_TRIES: usize = 32;

/// Whether the segment `from`-`to` stays at least `radius` from `center` (m).
fn segment_clears_circle(from: [f64; 2], to: [f64; 2], center: [f64; 2], radius: f64) -> bool {
    let d = [to[0] - from[0], to[1] - from[1]];
    let w = [center[0] - from[0], center[1] - from[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let t = if len2 > 0.0 {
        ((w[0] * d[0] + w[1] * d[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let closest = [
        from[0] + t * d[0] - center[0],
        from[1] + t * d[1] - center[1],
    ];
    closest[0].hypot(closest[1]) >= radius
}

impl RandomGoals {
    /// Default parameters for `seed` over `horizon_s` (s; NaN or negative means 0, above
    /// [`MAX_HORIZON_S`] is cut to it).
    pub fn new(seed: u64, horizon_s: f64) -> Self {
        Self::with_params(RandomGoalsParams::default(), seed, horizon_s)
            .expect("default parameters are valid")
    }

    /// Validated parameters for `seed` over `horizon_s` (see [`RandomGoals::new`]).
    pub fn with_params(
        params: RandomGoalsParams,
        seed: u64,
        horizon_s: f64,
    ) -> Result<Self, HumanError> {
        params.validate()?;
        let horizon = if horizon_s.is_nan() || horizon_s < 0.0 {
            0.0
        } else {
            horizon_s.min(MAX_HORIZON_S)
        };
        let mut rng = SplitMix64::new(seed);
        let [x, y] = Self::draw_start(&params, &mut rng);
        let start = HumanPose {
            x,
            y,
            yaw: rng.uniform(-PI, PI),
            arm_reach: 0.0,
        };
        let mut legs = Vec::new();
        let (mut time, mut from, mut yaw) = (0.0, [x, y], start.yaw);
        while time < horizon {
            let leg = Self::draw_leg(&params, &mut rng, time, from, yaw);
            time = leg.end_time();
            yaw = leg.yaw_from + leg.yaw_change;
            from = Self::goal_of(&leg);
            legs.push(leg);
        }
        Ok(Self {
            params,
            seed,
            start,
            legs,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &RandomGoalsParams {
        &self.params
    }

    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The goals in order (m), each the end of one leg.
    pub fn goals(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        self.legs.iter().map(Self::goal_of)
    }

    /// Time the last leg ends (s); afterwards the human stands still.
    pub fn end_time(&self) -> f64 {
        self.legs.last().map_or(0.0, Leg::end_time)
    }

    fn goal_of(leg: &Leg) -> [f64; 2] {
        let (s, _) = leg.walk.eval(leg.walk.duration());
        [
            leg.from[0] + s * leg.direction[0],
            leg.from[1] + s * leg.direction[1],
        ]
    }

    /// Uniform over the annulus's outer circle.
    fn draw_start(p: &RandomGoalsParams, rng: &mut SplitMix64) -> [f64; 2] {
        let (s, c) = rng.uniform(-PI, PI).sin_cos();
        [
            p.center[0] + p.outer_radius * c,
            p.center[1] + p.outer_radius * s,
        ]
    }

    /// Uniform over the annulus area.
    fn draw_goal(p: &RandomGoalsParams, rng: &mut SplitMix64) -> [f64; 2] {
        let (r2_in, r2_out) = (
            p.inner_radius * p.inner_radius,
            p.outer_radius * p.outer_radius,
        );
        let radius = rng.uniform(r2_in, r2_out).sqrt();
        let (s, c) = rng.uniform(-PI, PI).sin_cos();
        [p.center[0] + radius * c, p.center[1] + radius * s]
    }

    fn draw_leg(
        p: &RandomGoalsParams,
        rng: &mut SplitMix64,
        start_time: f64,
        from: [f64; 2],
        yaw: f64,
    ) -> Leg {
        // Walks are straight: draw again while a leg would cut through the inner circle (where
        // the robot's base stands); after a few tries take the goal anyway.
        let mut goal = Self::draw_goal(p, rng);
        for _ in 0..GOAL_TRIES {
            if segment_clears_circle(from, goal, p.center, p.inner_radius) {
                break;
            }
            goal = Self::draw_goal(p, rng);
        }
        let pause_time = rng.uniform(p.min_pause, p.max_pause);
        let (dx, dy) = (goal[0] - from[0], goal[1] - from[1]);
        let distance = dx.hypot(dy);
        // A goal on the spot: no turn, no walk, only the pause.
        let (direction, yaw_change) = if distance > 1e-9 {
            (
                [dx / distance, dy / distance],
                wrap_angle(dy.atan2(dx) - yaw),
            )
        } else {
            ([1.0, 0.0], 0.0)
        };
        // The smoothstep's peak rate is pi/2 * change / duration; the floor bounds the angular
        // acceleration of small turns.
        let turn_time = (yaw_change.abs() * PI / 2.0 / p.max_yaw_rate).max(MIN_TURN_TIME);
        let goal_distance = (goal[0] - p.center[0]).hypot(goal[1] - p.center[1]);
        Leg {
            start_time,
            from,
            direction,
            yaw_from: yaw,
            yaw_change,
            turn_time,
            walk: SmoothMove::new(distance, p.max_speed, p.ramp_time),
            pause_time,
            reach: goal_distance < p.reach_radius,
        }
    }

    /// The same motion moved rigidly by `offset` (m).
    pub fn translated(mut self, offset: [f64; 2]) -> Self {
        self.params.center = [
            self.params.center[0] + offset[0],
            self.params.center[1] + offset[1],
        ];
        self.start.x += offset[0];
        self.start.y += offset[1];
        for leg in &mut self.legs {
            leg.from = [leg.from[0] + offset[0], leg.from[1] + offset[1]];
        }
        self
    }

    /// Pose and exact rate at `t` (s); before 0 the start pose, after the last leg its end pose.
    pub(super) fn sample(&self, t: f64) -> (HumanPose, HumanPoseRate) {
        let Some(last) = self.legs.last() else {
            return (self.start, HumanPoseRate::ZERO);
        };
        if t < 0.0 {
            return (self.start, HumanPoseRate::ZERO);
        }
        if t >= last.end_time() {
            let (pose, _) = last.sample(last.end_time());
            return (pose, HumanPoseRate::ZERO);
        }
        let index = self
            .legs
            .partition_point(|leg| leg.start_time <= t)
            .saturating_sub(1);
        self.legs[index].sample(t)
    }
}
