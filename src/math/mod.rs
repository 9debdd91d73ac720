//! Small numeric helpers shared by the models and the human motions: angle wrapping, the
//! SplitMix64 random numbers and quintic Hermite splines.

mod random;
mod spline;

pub use random::{splitmix64_mix, unit_interval, SplitMix64};
pub use spline::hermite5;

use std::f64::consts::{PI, TAU};

/// Wrap an angle to (-pi, pi] (rad).
pub fn wrap_angle(angle: f64) -> f64 {
    let wrapped = angle.rem_euclid(TAU);
    if wrapped > PI {
        wrapped - TAU
    } else {
        wrapped
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrapped_angles_are_in_range_and_equal_modulo_a_turn() {
        for k in -2000..=2000 {
            let angle = f64::from(k) * 0.0137;
            let w = wrap_angle(angle);
            assert!(w > -PI && w <= PI, "{angle} -> {w}");
            let turns = (angle - w) / TAU;
            assert!((turns - turns.round()).abs() < 1e-9, "{angle} -> {w}");
        }
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
    }
}
