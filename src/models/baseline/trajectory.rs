//! The tracking baseline's reference: a Cartesian tool path (a blend onto a horizontal circle)
//! and the joint trajectory that realizes it, solved once by inverse kinematics and
//! interpolated by quintic Hermite splines.

use crate::geometry::Vec3;
use crate::math::hermite5;
use crate::models::ModelError;
use crate::robot::{JointVector, Robot};

/// The tool circle the path settles on, and how long the blend onto it takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CircleSpec {
    /// Circle centre (m).
    pub center: Vec3,
    /// Circle radius (m), positive.
    pub radius: f64,
    /// Time of one loop (s), positive.
    pub period: f64,
    /// Blend time from the home tool point onto the circle (s), not negative.
    pub lead_in: f64,
}

/// The tool path: a smooth blend from the home tool point onto a horizontal circle.
#[derive(Clone, Debug)]
pub struct CirclePath {
    /// Tool point at the home posture (m).
    home_point: Vec3,
    /// Circle centre (m).
    center: Vec3,
    /// Circle radius (m).
    radius: f64,
    /// Angular rate on the circle (rad/s).
    omega: f64,
    /// Circle angle at t = 0 (rad), chosen so the blend ends nearest the home tool point.
    phase: f64,
    /// Blend time (s).
    lead_in: f64,
}

impl CirclePath {
    /// Path of `robot`'s tool point onto the circle `spec`.
    pub fn new(robot: &Robot, spec: CircleSpec) -> Result<Self, ModelError> {
        let CircleSpec {
            center,
            radius,
            period,
            lead_in,
        } = spec;
        let invalid = |name: &str, value: f64| ModelError::InvalidValue {
            name: name.into(),
            value: value.to_string(),
            why: "must be positive and finite".into(),
        };
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(invalid("path_radius", radius));
        }
        if !(period > 0.0 && period.is_finite()) {
            return Err(invalid("path_period", period));
        }
        if !(lead_in >= 0.0 && lead_in.is_finite()) {
            return Err(invalid("lead_in_time", lead_in));
        }
        let home_point = robot.tool_point(&robot.forward_kinematics(&robot.home()));
        let omega = 2.0 * std::f64::consts::PI / period;
        let toward_home = home_point - center;
        let phase = toward_home.y.atan2(toward_home.x) - omega * lead_in;
        Ok(CirclePath {
            home_point,
            center,
            radius,
            omega,
            phase,
            lead_in,
        })
    }

    /// Point on the circle at time `t` (s).
    fn circle(&self, t: f64) -> Vec3 {
        let (s, c) = (self.omega * t + self.phase).sin_cos();
        self.center + Vec3::new(self.radius * c, self.radius * s, 0.0)
    }

    /// Desired tool point at time `t` (s): C2 everywhere, at rest at home for t <= 0.
    pub fn point(&self, t: f64) -> Vec3 {
        if t >= self.lead_in {
            return self.circle(t);
        }
        if t <= 0.0 {
            return self.home_point;
        }
        let x = t / self.lead_in;
        // Quintic smoothstep: s, s' and s'' vanish at both ends, so the blend starts at rest and
        // joins the circle with its velocity and acceleration.
        let s = x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
        self.home_point * (1.0 - s) + self.circle(t) * s
    }
}

/// The joint trajectory of the path: samples at a fixed spacing (lead-in, then one periodic
/// loop), interpolated by quintic Hermite splines (C2).
#[derive(Clone, Debug)]
pub struct JointTrajectory {
    /// The Cartesian path it realizes.
    pub path: CirclePath,
    /// Sample spacing (s).
    spacing: f64,
    /// Samples of the lead-in (the loop starts at sample `lead_samples`).
    lead_samples: usize,
    /// Samples of one loop.
    loop_samples: usize,
    q: Vec<JointVector>,
    dq: Vec<JointVector>,
    ddq: Vec<JointVector>,
}

impl JointTrajectory {
    /// Solve the IK of the circle path at (about) the controller sample time. The lead-in is
    /// rounded up to whole samples. Also returns the joint jump (rad) between the end and the
    /// start of a loop, which is zero for a periodic solution.
    pub fn new(robot: &Robot, spec: CircleSpec) -> Result<(Self, f64), ModelError> {
        CirclePath::new(robot, spec)?; // validate before sizing the grid
        let loop_samples = (spec.period / robot.sample_time()).ceil().max(3.0) as usize;
        let spacing = spec.period / loop_samples as f64;
        let lead_samples = (spec.lead_in / spacing - 1e-9).ceil().max(0.0) as usize;
        let lead_in = lead_samples as f64 * spacing;
        let path = CirclePath::new(robot, CircleSpec { lead_in, ..spec })?;
        let total = lead_samples + loop_samples;
        let mut q = Vec::with_capacity(total + 1);
        let mut posture = robot.home();
        for k in 0..=total {
            posture = robot
                .solve_tool_point(&posture, &path.point(k as f64 * spacing))
                .map_err(|e| ModelError::Config(e.to_string()))?;
            q.push(posture);
        }
        let after_loop = q.pop().expect("one sample past the loop");
        let mismatch = (after_loop - q[lead_samples]).amax();
        let mut trajectory = JointTrajectory {
            path,
            spacing,
            lead_samples,
            loop_samples,
            dq: vec![JointVector::zeros(); total],
            ddq: vec![JointVector::zeros(); total],
            q,
        };
        trajectory.differentiate();
        Ok((trajectory, mismatch))
    }

    /// Stored index of sample `k` of the unrolled time grid (the loop repeats forever).
    fn wrap(&self, k: usize) -> usize {
        if k < self.lead_samples {
            k
        } else {
            self.lead_samples + (k - self.lead_samples) % self.loop_samples
        }
    }

    /// Central differences; the loop is treated as periodic and the home sample is at rest.
    fn differentiate(&mut self) {
        let total = self.q.len();
        let h = self.spacing;
        for i in 0..total {
            if i == 0 && self.lead_samples > 0 {
                continue;
            }
            let prev = if i == self.lead_samples {
                total - 1
            } else {
                i - 1
            };
            let next = self.wrap(i + 1);
            let (qp, q, qn) = (self.q[prev], self.q[i], self.q[next]);
            self.dq[i] = (qn - qp) / (2.0 * h);
            self.ddq[i] = (qn - q * 2.0 + qp) / (h * h);
        }
    }

    /// Desired joint position (rad), speed (rad/s) and acceleration (rad/s^2) at time `t` (s).
    pub fn sample(&self, t: f64) -> (JointVector, JointVector, JointVector) {
        if t <= 0.0 {
            return (self.q[0], self.dq[0], self.ddq[0]);
        }
        let loop_start = self.lead_samples as f64 * self.spacing;
        let period = self.loop_samples as f64 * self.spacing;
        let t = if t < loop_start {
            t
        } else {
            loop_start + (t - loop_start) % period
        };
        let position = t / self.spacing;
        let k = (position.floor() as usize).min(self.q.len() - 1);
        let tau = (position - k as f64).clamp(0.0, 1.0);
        let (a, b) = (k, self.wrap(k + 1));
        let h = self.spacing;
        let weights = hermite5(tau);
        let mut out = [JointVector::zeros(); 3];
        for (order, (o, w)) in out.iter_mut().zip(weights).enumerate() {
            let value = self.q[a] * w[0]
                + self.dq[a] * (h * w[1])
                + self.ddq[a] * (h * h * w[2])
                + self.ddq[b] * (h * h * w[3])
                + self.dq[b] * (h * w[4])
                + self.q[b] * w[5];
            *o = value / h.powi(order as i32);
        }
        (out[0], out[1], out[2])
    }
}
