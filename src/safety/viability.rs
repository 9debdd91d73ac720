//! Viable joint position and velocity bounds in discrete time (after Del Prete, "Joint
//! Position and Velocity Bounds in Discrete-Time Acceleration/Torque Control of Robot
//! Manipulators", IEEE RA-L 2018), one joint at a time.
//!
//! The joint moves with an acceleration `u` held over the sample `dt`:
//! `v' = v + dt u`, `q' = q + dt v + dt^2/2 u = q + dt (v + v')/2`. It can always decelerate by
//! `D` (rad/s^2). A state is *viable* when `|v| <= v_max` and
//!
//! `q + S(v+) <= q_max`, `q - S(v-) >= q_min`, with `S(v) = v^2/(2D) + v dt/2`,
//!
//! `v+ = max(v, 0)`, `v- = max(-v, 0)`. `S` bounds the distance of the discrete braking
//! policy "`-D` while `v >= D dt`, then `-v/dt`": the full samples travel `(v^2 - w^2)/(2D)`,
//! the last one, from `w < D dt`, `w dt/2`, and `w dt/2 - w^2/(2D) <= v dt/2`.
//!
//! Invariance (so by induction the limit is never crossed): from a viable state with
//! `v >= 0` that braking step gives either `v' = v - D dt >= 0` with
//! `q' + S(v') = q + S(v) - D dt^2/2`, or `v' = 0` with `q' = q + v dt/2 <= q + S(v)`; both are
//! viable, `|v'| <= |v|`, and the position moves monotonically, so it stays in the limits
//! between the samples too. A sample in which the velocity changes sign peaks at
//! `q + v^2/(2|u|) < q + v dt/2 <= q + S(v)`, also inside.
//!
//! The bound on `u`: with `x = v'`, `q' + S(x) <= q_max` reads, for `x >= 0`,
//! `x^2 + 2 D dt x - 2 D c <= 0` with `c = q_max - q - v dt/2`, so
//! `x <= 2 D c / (D dt + sqrt(D^2 dt^2 + 2 D c))` (`c >= 0`); for `x < 0` it is `q' <= q_max`,
//! `x <= 2c/dt`, the binding one when `c < 0`. The lower limit is the mirror image.

/// Limits of one joint: position range (rad), speed limit (rad/s) and the deceleration it can
/// always produce (rad/s^2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointRange {
    /// Lower position limit (rad).
    pub q_min: f64,
    /// Upper position limit (rad).
    pub q_max: f64,
    /// Speed limit (rad/s).
    pub dq_max: f64,
    /// Deceleration the joint can always produce (rad/s^2), > 0.
    pub decel: f64,
}

impl JointRange {
    /// Braking distance bound `S(v) = v^2/(2D) + v dt/2` from speed `v >= 0` (rad).
    pub fn braking_distance(&self, v: f64, dt: f64) -> f64 {
        v * v / (2.0 * self.decel) + 0.5 * v * dt
    }

    /// Whether `(q, v)` is viable for samples of `dt`, up to `tol` (rad, rad/s).
    pub fn is_viable(&self, q: f64, v: f64, dt: f64, tol: f64) -> bool {
        let up = q + self.braking_distance(v.max(0.0), dt) <= self.q_max + tol;
        let down = q - self.braking_distance((-v).max(0.0), dt) >= self.q_min - tol;
        up && down && v.abs() <= self.dq_max + tol
    }

    /// The largest next speed `v'` that keeps `q' + S(v'+) <= q_max` (rad/s).
    fn highest_next_speed(&self, q: f64, v: f64, dt: f64) -> f64 {
        let c = self.q_max - q - 0.5 * v * dt;
        if c < 0.0 {
            return 2.0 * c / dt;
        }
        let d_dt = self.decel * dt;
        // The stable form of -D dt + sqrt(D^2 dt^2 + 2 D c).
        2.0 * self.decel * c / (d_dt + (d_dt * d_dt + 2.0 * self.decel * c).sqrt())
    }

    /// Interval of the acceleration `u` over the next sample `dt` (rad/s^2): within `[lo, hi]`
    /// (what the drive can do), then the speed limit, then viability. Each is intersected in
    /// this order of priority; where a later one cannot be met, the nearest point of the
    /// earlier interval is kept, so a joint past its limit (a plant that overshot) gets the
    /// one acceleration that brings it back fastest, and only that.
    pub fn acceleration_range(&self, q: f64, v: f64, dt: f64, lo: f64, hi: f64) -> (f64, f64) {
        let speed = ((-self.dq_max - v) / dt, (self.dq_max - v) / dt);
        let mirrored = JointRange {
            q_min: -self.q_max,
            q_max: -self.q_min,
            ..*self
        };
        let x_hi = self.highest_next_speed(q, v, dt);
        let x_lo = -mirrored.highest_next_speed(-q, -v, dt);
        let viable = ((x_lo - v) / dt, (x_hi - v) / dt);
        let range = narrow((lo, hi), speed);
        narrow(range, viable)
    }
}

/// `range` intersected with `wanted`; where they are disjoint (or `wanted` is empty), the
/// point of `range` nearest to `wanted`.
fn narrow(range: (f64, f64), wanted: (f64, f64)) -> (f64, f64) {
    let (lo, hi) = range;
    let (w_lo, w_hi) = if wanted.0 <= wanted.1 {
        wanted
    } else {
        let mid = 0.5 * (wanted.0 + wanted.1);
        (mid, mid)
    };
    if w_lo > hi {
        (hi, hi)
    } else if w_hi < lo {
        (lo, lo)
    } else {
        (lo.max(w_lo), hi.min(w_hi))
    }
}
