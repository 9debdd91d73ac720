//! Smooth 1-D motion profiles with exact derivatives, shared by the scenarios.
//!
//! Every profile starts and ends at rest, so chaining them gives a continuous rate (position
//! C1); the walking profile also has a continuous acceleration (position C2).

use std::f64::consts::PI;

/// ISO 13855 walking speed (m/s).
pub(super) const WALK_SPEED: f64 = 1.6;

/// Cosine smoothstep on [0, 1]: `(1 - cos(pi u)) / 2` and its derivative in `u`; clamped outside.
pub(super) fn smoothstep(u: f64) -> (f64, f64) {
    if u <= 0.0 {
        (0.0, 0.0)
    } else if u >= 1.0 {
        (1.0, 0.0)
    } else {
        ((1.0 - (PI * u).cos()) / 2.0, PI / 2.0 * (PI * u).sin())
    }
}

/// Cosine bump on [0, 1]: 0 -> 1 -> 0, `(1 - cos(2 pi u)) / 2` and its derivative; 0 outside.
pub(super) fn bump(u: f64) -> (f64, f64) {
    if u <= 0.0 || u >= 1.0 {
        (0.0, 0.0)
    } else {
        (
            (1.0 - (2.0 * PI * u).cos()) / 2.0,
            PI * (2.0 * PI * u).sin(),
        )
    }
}

/// Rest-to-rest move over `distance` (m): cosine speed ramp up over `ramp_time`, cruise at the
/// peak speed, cosine ramp down. The peak speed is the maximum speed, or lower when the distance
/// is too short to reach it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct SmoothMove {
    distance: f64,
    peak_speed: f64,
    ramp_time: f64,
    cruise_time: f64,
}

impl SmoothMove {
    /// Profile for `distance` >= 0 (m), `max_speed` > 0 (m/s), `ramp_time` > 0 (s); callers
    /// validate. A zero distance is a zero-duration move.
    pub(super) fn new(distance: f64, max_speed: f64, ramp_time: f64) -> Self {
        if distance <= 0.0 {
            return Self {
                distance: 0.0,
                peak_speed: 0.0,
                ramp_time: 0.0,
                cruise_time: 0.0,
            };
        }
        // Each ramp covers peak * ramp_time / 2.
        if distance >= max_speed * ramp_time {
            let cruise_time = (distance - max_speed * ramp_time) / max_speed;
            Self {
                distance,
                peak_speed: max_speed,
                ramp_time,
                cruise_time,
            }
        } else {
            Self {
                distance,
                peak_speed: distance / ramp_time,
                ramp_time,
                cruise_time: 0.0,
            }
        }
    }

    /// Total duration (s).
    pub(super) fn duration(&self) -> f64 {
        2.0 * self.ramp_time + self.cruise_time
    }

    /// Distance covered (m) and speed (m/s) at `tau` seconds after the start.
    pub(super) fn eval(&self, tau: f64) -> (f64, f64) {
        let (v, t) = (self.peak_speed, self.ramp_time);
        if tau <= 0.0 || self.distance == 0.0 {
            return (0.0, 0.0);
        }
        if tau >= self.duration() {
            return (self.distance, 0.0);
        }
        if tau < t {
            return ramp(v, t, tau);
        }
        if tau < t + self.cruise_time {
            return (v * t / 2.0 + v * (tau - t), v);
        }
        let (s, speed) = ramp(v, t, self.duration() - tau);
        (self.distance - s, speed)
    }
}

/// Distance and speed `tau` into a cosine ramp from 0 to `peak` over `ramp_time`.
fn ramp(peak: f64, ramp_time: f64, tau: f64) -> (f64, f64) {
    let w = PI / ramp_time;
    let speed = peak * (1.0 - (w * tau).cos()) / 2.0;
    let distance = peak / 2.0 * (tau - (w * tau).sin() / w);
    (distance, speed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn move_covers_distance_and_respects_peak() {
        for (d, v, t) in [(2.1, 1.6, 1.0), (0.3, 1.6, 1.0), (5.0, 1.0, 0.2)] {
            let m = SmoothMove::new(d, v, t);
            assert!((m.eval(m.duration()).0 - d).abs() < 1e-12);
            let n = 1000;
            for k in 0..=n {
                let tau = m.duration() * k as f64 / n as f64;
                let (_, speed) = m.eval(tau);
                assert!(speed <= v + 1e-12 && speed >= 0.0);
            }
        }
    }
}
