//! The near human capsules: per walker (a slab group) cheap bounds first, per capsule only
//! for a walker those do not prove far.

use crate::geometry::TOLERANCE;

use super::super::human_history::{HumanHistory, HUMAN_ACCELERATION_LIMIT};
use super::super::settings::SafetySettings;
use super::super::tolerances::{FAR_WALKER_MARGIN, HUMAN_ACCEL_INFLATION, WALKER_TURN_INFLATION};
use super::near_pairs::{NearHuman, NearMost, NearPairs, WalkerBounds};
use super::reach::{reach_limit, Closing, PairReach, Turning, NEAR_PAIR_FLOOR};
use super::scene::Scene;
use super::slabs::larger;

impl NearPairs {
    /// Mark the near human capsules: those whose phi could reach zero within a sample
    /// against the whole robot (its ball and the scene's whole-robot bounds) or that could be
    /// within their `row_reach` of it. Only their pairs can need a row. The
    /// capsules of a walker that is not far get their accelerations computed in `history`.
    pub fn mark_near_humans(
        &mut self,
        scene: &Scene,
        settings: &SafetySettings,
        history: &mut HumanHistory,
    ) {
        self.near_humans.clear();
        for g in 0..self.walkers.len() {
            let members = self.members(g);
            let Some(limit) = self.walker_limit(g, scene, settings) else {
                self.group_reaches[members].fill(false);
                continue;
            };
            for j in members {
                // Beyond the walker's limit and its row reach, a capsule is not near: no history.
                let gap = self.human_gaps[j];
                if gap > limit && gap >= self.row_reach[j] {
                    self.group_reaches[j] = false;
                    continue;
                }
                history.refresh(j);
                self.mark_if_near(j, scene, settings, history);
            }
        }
        self.collect_near_bounds(scene, settings, history);
    }

    /// `None` if walker `g` is far, else the gap beyond which a member is not near (m). The
    /// walker's own bounds first: a far walker needs no per-capsule bound. A walker not far
    /// at its last test is likely not now: straight to its capsules.
    fn walker_limit(&mut self, g: usize, scene: &Scene, settings: &SafetySettings) -> Option<f64> {
        if !self.near_before[g]
            && self
                .walker_reach(self.cheap_walker(g, scene, settings), settings)
                .is_none()
        {
            return None;
        }
        self.detail(g, scene, settings);
        let walker = self.detailed_walker(g, scene, settings);
        let reach = self.walker_reach(walker, settings);
        self.near_before[g] = reach.is_some();
        reach
    }

    /// The bounds of each near human capsule, in the order of `near_humans`, and their
    /// largest, for the pair marking.
    fn collect_near_bounds(
        &mut self,
        scene: &Scene,
        settings: &SafetySettings,
        history: &HumanHistory,
    ) {
        self.near_most = NearMost::default();
        self.near_bounds.clear();
        for &j in &self.near_humans {
            let human = NearHuman {
                j,
                sphere: self.human_spheres[j],
                speed: scene.human_speed[j],
                accel: history.peak_acceleration(j),
                turn: self.human_turns[j],
                radius: settings.human_radius[j],
                dmin: self.dmins[j],
                reaches: self.group_reaches[j],
            };
            let most = &mut self.near_most;
            most.speed = most.speed.max(human.speed);
            most.accel = most.accel.max(human.accel);
            most.turn = most.turn.max(human.turn);
            most.radius = most.radius.max(human.radius);
            most.dmin = most.dmin.max(human.dmin);
            self.near_bounds.push(human);
        }
    }

    /// The [`WalkerBounds`] of walker `g` from one pass over its capsules without a root per
    /// capsule (for measured velocities): the gap of the slabs, the largest speed and radius,
    /// the turning from the largest `|vb - va|^2 / |b - a|^2` over the members whose axis is
    /// not a point (plus the largest spread over length), inflated by two parts in a billion,
    /// so at least every member's own turning bound (each rounded and inflated by one).
    pub(super) fn cheap_walker(
        &self,
        g: usize,
        scene: &Scene,
        settings: &SafetySettings,
    ) -> WalkerBounds {
        let members = self.members(g);
        let motions = &scene.human[members.clone()];
        let speeds = &scene.human_speed[members.clone()];
        let spreads = &scene.human_spread[members.clone()];
        let radii = &settings.human_radius[members];
        let (mut speed, mut radius, mut turn, mut spread) = (0.0, 0.0, 0.0, 0.0);
        for (((m, &s), &r), &w) in motions.iter().zip(speeds).zip(radii).zip(spreads) {
            speed = larger(speed, s);
            radius = larger(radius, r);
            let length = (m.b - m.a).norm_squared();
            // As axis_length: the axis of a point turns nothing.
            if length > TOLERANCE * TOLERANCE {
                turn = larger(turn, (m.vb - m.va).norm_squared() / length);
                if w > 0.0 {
                    spread = larger(spread, w / length.sqrt());
                }
            }
        }
        WalkerBounds {
            speed,
            turn: (turn.sqrt() + spread) * WALKER_TURN_INFLATION,
            radius,
            ..self.walkers[g]
        }
    }

    /// The [`WalkerBounds`] of the members' own (detailed) gaps, speeds, turning rates and
    /// radii: their smallest gap and largest others.
    pub(super) fn detailed_walker(
        &self,
        g: usize,
        scene: &Scene,
        settings: &SafetySettings,
    ) -> WalkerBounds {
        let mut walker = WalkerBounds {
            gap: f64::INFINITY,
            speed: 0.0,
            turn: 0.0,
            radius: 0.0,
            ..self.walkers[g]
        };
        for j in self.members(g) {
            walker.gap = walker.gap.min(self.human_gaps[j]);
            walker.speed = f64::max(walker.speed, scene.human_speed[j]);
            walker.turn = f64::max(walker.turn, self.human_turns[j]);
            walker.radius = f64::max(walker.radius, settings.human_radius[j]);
        }
        walker
    }

    /// `None` if no capsule of the walker `members` (a slab group of equal `dmin`) can be
    /// near: beyond its row reach (its `dmin` and the braking reach of its speed bound) and,
    /// with the bounds of `walker` (a lower bound of every
    /// member's distance, upper bounds of their speeds, turning and radii) and the human
    /// acceleration limit (every capsule's bounded acceleration is at most that, up to
    /// rounding), phi below zero by more than the rounding of the bound (a millionth of a
    /// millionth of its terms' size). The bound is monotone in those, so then every capsule's
    /// is below zero. Else the [`reach_limit`] of those bounds (m): a member whose gap is
    /// beyond it cannot reach zero (infinite when the members' `dmin` differ).
    pub(super) fn walker_reach(
        &self,
        walker: WalkerBounds,
        settings: &SafetySettings,
    ) -> Option<f64> {
        let WalkerBounds {
            gap,
            speed,
            turn,
            radius,
            dmin_low: dmin,
            dmin_high,
        } = walker;
        if dmin != dmin_high {
            return Some(f64::INFINITY);
        }
        let row_reach = dmin + settings.braking_reach(self.robot_speed_limit, speed);
        if gap <= NEAR_PAIR_FLOOR || gap < row_reach {
            return Some(f64::INFINITY);
        }
        let human_accel = HUMAN_ACCELERATION_LIMIT * HUMAN_ACCEL_INFLATION;
        let (closing, accel, turn) = self.against_robot(speed, human_accel, turn, radius);
        let h = self.look_ahead;
        let pair = PairReach {
            h,
            closing: Closing::at_most(closing),
            accel,
            turn,
            dmin,
        };
        let reach = pair.bound(settings, gap);
        if reach.bound < -FAR_WALKER_MARGIN * reach.scale {
            None
        } else {
            Some(reach_limit(settings, h, closing, accel, turn, dmin))
        }
    }

    /// The closing speed (m/s), acceleration (m/s^2) and turning of a human capsule or walker
    /// of these bounds (speed m/s, acceleration m/s^2, turning rad/s, radius m) against the
    /// whole robot's bounds of the last [`Self::bound`].
    fn against_robot(&self, speed: f64, accel: f64, turn: f64, radius: f64) -> (f64, f64, Turning) {
        let turn = Turning {
            rate: self.robot_turn + turn,
            radii: self.robot_radius + radius,
        };
        (self.robot_speed + speed, self.robot_accel + accel, turn)
    }

    /// Mark human capsule `j` near if its phi could reach zero against the whole robot or it
    /// could be within its `row_reach` of it.
    pub(super) fn mark_if_near(
        &mut self,
        j: usize,
        scene: &Scene,
        settings: &SafetySettings,
        history: &HumanHistory,
    ) {
        let gap = self.human_gaps[j];
        // phi is monotone in the bounds, so a group that cannot reach zero has no pair that
        // can.
        let (closing, accel, turn) = self.against_robot(
            scene.human_speed[j],
            history.peak_acceleration(j),
            self.human_turns[j],
            settings.human_radius[j],
        );
        let dmin = self.dmins[j];
        let pair = PairReach {
            h: self.look_ahead,
            closing: Closing::at_most(closing),
            accel,
            turn,
            dmin,
        };
        let reaches = pair.could_reach_zero(settings, gap);
        self.group_reaches[j] = reaches;
        if reaches || gap < self.row_reach[j] {
            self.near_humans.push(j);
        }
    }
}
