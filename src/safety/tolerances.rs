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

/// Relative slack of the velocity floor of the rate of `d'` against the rounding of the exact rate (a few
/// ulps of its largest intermediate term).
pub(super) const FLOOR_ROUNDING: f64 = 1e-9;

/// How far above the least achievable value a best-effort row is put (phi per second), so
/// that several such rows leave the QP a feasible interior.
pub(super) const BEST_EFFORT_SLACK: f64 = 1e-6;

/// Relative slack (of `1 + |bound|`, in units of `u`) within which a QP answer counts as
/// keeping a bound or row: rounding, far below what the joint limits notice.
pub(super) const ANSWER_SLACK: f64 = 1e-8;

/// Relative rounding allowed between two summation orders of the forward prediction; each
/// is within a few dozen ulps (1e-14) of the exact value, far inside this.
pub(super) const PREDICTION_ROUNDING: f64 = 1e-12;

/// Relative room (of `1 + |bound|`, in units of `u`) by which the proportional brake may
/// miss a bound: rounding, well inside what the QP accepts as keeping it.
pub(super) const BRAKE_ROOM: f64 = 1e-10;

/// Relative size below which an entry of a hard row, written in joint accelerations, counts
/// as zero: the row then bounds one joint's acceleration.
pub(super) const SINGLE_JOINT_TOLERANCE: f64 = 1e-9;

/// How far below the robot contribution to the distance rate of the braking input a
/// no-approach row is put (m/s): the braking input, often a corner of the box, then lies
/// inside every row, and the QP has an interior. Far below the referee's 0.05 m/s.
pub(super) const NO_APPROACH_SLACK: f64 = 1e-6;

/// Relative slack of the pre-test of a pair's forward criterion against the rounding of its
/// exact rate, and the absolute floor of that slack (phi): the exact rate cancels terms of
/// `|w|^2 / ad`, whose rounding is far inside.
pub(super) const CRITERION_ROUNDING: (f64, f64) = (1e-9, 1e-12);

/// Relative size of the determinant of the sliding-rate system below which two capsule axes
/// count as parallel (their closest points are then not unique and do not slide).
pub(super) const PARALLEL_AXES: f64 = 1e-12;

/// Rounding allowed (rad, rad/s) when the start of a sample under a held torque is checked for
/// viability (a start past it is not held to a viable end).
pub(super) const HELD_TORQUE_SLACK: f64 = 1e-9;

/// How far inside its limits (rad, rad/s) the end of a sample under a held torque, integrated
/// on the robot's dynamics, must be for the answer to stand: a plant integrating otherwise
/// differs by rounding.
pub(super) const HELD_TORQUE_MARGIN: f64 = 1e-9;
