//! Range checks of scenario parameters, shared by the scripted motions.

use super::HumanError;

/// Check that `value` is finite and above (or at, with `allow_zero`) zero.
pub(super) fn check_positive(
    name: &'static str,
    value: f64,
    allow_zero: bool,
) -> Result<(), HumanError> {
    let ok = value.is_finite() && (value > 0.0 || (allow_zero && value == 0.0));
    if ok {
        Ok(())
    } else {
        let reason = if allow_zero {
            "must be finite and >= 0"
        } else {
            "must be finite and > 0"
        };
        Err(HumanError::InvalidParameter {
            name,
            value,
            reason,
        })
    }
}

/// Check that `value` is finite.
pub(super) fn check_finite(name: &'static str, value: f64) -> Result<(), HumanError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(HumanError::InvalidParameter {
            name,
            value,
            reason: "must be finite",
        })
    }
}

/// `value` of `name` is not below `bound`; otherwise the error says `reason`.
pub(super) fn check_not_below(
    name: &'static str,
    value: f64,
    bound: f64,
    reason: &'static str,
) -> Result<(), HumanError> {
    if value < bound {
        Err(HumanError::InvalidParameter {
            name,
            value,
            reason,
        })
    } else {
        Ok(())
    }
}

/// Check that both coordinates of a planar point are finite.
pub(super) fn check_finite_point(
    names: [&'static str; 2],
    point: [f64; 2],
) -> Result<(), HumanError> {
    check_finite(names[0], point[0])?;
    check_finite(names[1], point[1])
}

/// Check a walk: its peak speed (`speed_name`) and its speed ramps' time, both positive.
pub(super) fn check_walk(
    speed_name: &'static str,
    speed: f64,
    ramp_time: f64,
) -> Result<(), HumanError> {
    check_positive(speed_name, speed, false)?;
    check_positive("ramp_time", ramp_time, false)
}
