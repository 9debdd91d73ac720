//! Slab bounds: lower bounds of pair distances along one direction per walker, without a
//! square root per pair.

use crate::geometry::Vec3;

use super::super::tolerances::BOUND_SLACK;
use super::scene::Scene;

/// The larger of `a` and `b` (one instruction; the bounds' inputs are finite, validated).
pub(super) fn larger(a: f64, b: f64) -> f64 {
    if b > a {
        b
    } else {
        a
    }
}

/// The smaller of `a` and `b`, as [`larger`].
pub(super) fn smaller(a: f64, b: f64) -> f64 {
    if b < a {
        b
    } else {
        a
    }
}

/// Human capsules are grouped in runs of this many (one body10 walker) for the slab bounds
/// of the critical-pair search: one direction per group.
pub(super) const SLAB_GROUP: usize = 10;

/// Lower bounds of pair distances along one direction `u` (a slab test): any point `p` of a
/// robot capsule and `h` of a human capsule have
/// `|h - p| >= u.(h - p) >= min_h u.h - max_p u.p`. For a far walker, with `u` from the
/// robot towards it, this is nearly its distance and it needs no square root per pair.
#[derive(Clone, Debug, Default)]
pub(super) struct Slabs {
    /// Per human capsule group and robot capsule (group-major), `max_p u.p` over the robot
    /// capsule (m).
    pub(super) robot_reach: Vec<f64>,
    /// Per human capsule group, the largest `robot_reach` (m).
    pub(super) robot_front: Vec<f64>,
    /// Per human capsule, `min_h u.h` over the capsule, along its group's direction (m).
    pub(super) human_back: Vec<f64>,
    /// Per human capsule group, the smallest `human_back` (m).
    pub(super) group_back: Vec<f64>,
}

impl Slabs {
    /// Storage for `n_robot` robot and `n_human` human capsules.
    pub(super) fn new(n_robot: usize, n_human: usize) -> Self {
        let groups = n_human.div_ceil(SLAB_GROUP);
        Self {
            robot_reach: vec![0.0; groups * n_robot],
            robot_front: vec![0.0; groups],
            human_back: vec![0.0; n_human],
            group_back: vec![0.0; groups],
        }
    }

    /// The projections of this step, each group along the direction from `robot_centre` to
    /// the mean of its capsules' ball centres (`centre_sums`: their sum per group; any unit
    /// vector if they coincide).
    pub(super) fn project(
        &mut self,
        scene: &Scene,
        radii: &[f64],
        centre_sums: &[Vec3],
        robot_centre: &Vec3,
    ) {
        let n_robot = scene.robot.len();
        let n_human = scene.human.len();
        for (g, sum) in centre_sums.iter().enumerate() {
            let first = g * SLAB_GROUP;
            let members = first..(first + SLAB_GROUP).min(n_human);
            let toward = sum / members.len() as f64 - robot_centre;
            let length = toward.norm();
            let u = if length > 0.0 {
                toward / length
            } else {
                Vec3::x()
            };
            let along = |a: &Vec3, b: &Vec3| {
                let (x, y) = (u.dot(a), u.dot(b));
                (smaller(x, y), larger(x, y))
            };
            let mut front = f64::NEG_INFINITY;
            for (i, r) in scene.robot.iter().enumerate() {
                let reach = along(&r.capsule.segment.a, &r.capsule.segment.b).1 + r.capsule.radius;
                self.robot_reach[g * n_robot + i] = reach;
                front = larger(front, reach);
            }
            self.robot_front[g] = front;
            let backs = self.human_back[members.clone()].iter_mut();
            let mut nearest = f64::INFINITY;
            for ((back, h), radius) in backs
                .zip(&scene.human[members.clone()])
                .zip(&radii[members])
            {
                *back = along(&h.a, &h.b).0 - radius;
                nearest = smaller(nearest, *back);
            }
            self.group_back[g] = nearest;
        }
    }

    /// Lower bound of the distance of every human capsule of group `g` to every robot
    /// capsule (m): the smallest of their [`Self::human_gap`].
    pub(super) fn group_gap(&self, g: usize) -> f64 {
        self.group_back[g] - self.robot_front[g] - BOUND_SLACK
    }

    /// Lower bound of the distance of human capsule `j` to every robot capsule (m); the
    /// critical-pair search computes it inline, its group's front read once.
    #[cfg(test)]
    pub(super) fn human_gap(&self, j: usize) -> f64 {
        self.human_back[j] - self.robot_front[j / SLAB_GROUP] - BOUND_SLACK
    }

    /// Lower bound of the distance of robot capsule `i` (of `n_robot`) and human capsule `j`.
    pub(super) fn pair_gap(&self, i: usize, j: usize, n_robot: usize) -> f64 {
        let reach = self.robot_reach[(j / SLAB_GROUP) * n_robot + i];
        self.human_back[j] - reach - BOUND_SLACK
    }
}
