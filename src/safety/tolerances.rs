//! The rounding tolerances of the safety code, in one table: each loosens a bound just
//! enough that it still holds whatever the rounding of the few operations behind it.
//! The balls' own slack is [`crate::geometry::BALL_SLACK`].

/// Subtracted from the slab and axis lower bounds of pair distances (m): they then stay below
/// the exact distance whatever the rounding of their few operations.
pub(super) const BOUND_SLACK: f64 = 1e-9;

/// Factor on a turning-rate bound (rad/s), a sum of joint speeds or a speed spread over an
/// axis length: it then holds the rate whatever the rounding of the sum or the quotient.
pub(super) const TURN_INFLATION: f64 = 1.0 + 1e-9;

/// Factor on a walker's turning bound (rad/s), the root of the largest squared ratio plus the
/// largest spread ratio: at least every member's own bound, itself once [`TURN_INFLATION`].
pub(super) const WALKER_TURN_INFLATION: f64 = 1.0 + 2e-9;

/// Factor on the human acceleration limit (m/s^2) where it stands for every capsule's bounded
/// acceleration: those are at most the limit up to their rounding.
pub(super) const HUMAN_ACCEL_INFLATION: f64 = 1.0 + 1e-9;

/// Factor on the speed and acceleration bounds of robot capsule endpoints from joint reaches
/// (m/s, m/s^2): their sums of products hold the exact `|J x|` and `|J' dq|` whatever rounding.
pub(super) const MOTION_BOUND_INFLATION: f64 = 1.0 + 1e-6;

/// Factor on the root of the reach limit (m), with [`REACH_LIMIT_SLACK`] added: beyond it the
/// reach bound is below zero whatever the rounding of the root and of the bound.
pub(super) const REACH_LIMIT_INFLATION: f64 = 1.0 + 1e-6;

/// Added to the inflated root of the reach limit (m), for a root near zero.
pub(super) const REACH_LIMIT_SLACK: f64 = 1e-9;

/// How far below zero, relative to the size of its terms, a walker's reach bound must be to
/// call the walker far: more than the bound's rounding (a few ulps of its terms).
pub(super) const FAR_WALKER_MARGIN: f64 = 1e-12;

/// Factor on the distance beyond which the general index form's bound falls (m): the
/// bisection bracket then holds the peak whatever the rounding of the powers.
pub(super) const PEAK_BRACKET_INFLATION: f64 = 1.0 + 1e-9;
