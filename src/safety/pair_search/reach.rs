//! The reach bound: whether a pair's phi or `phi + h phi'` could be `>= 0` this sample, from
//! lower bounds of its distance and upper bounds of how fast it closes, accelerates and turns.

use crate::geometry::{Capsule, TOLERANCE};

use super::super::index::{IndexValue, SafetyIndex};
use super::super::settings::SafetySettings;
use super::super::tolerances::{
    PEAK_BRACKET_INFLATION, REACH_LIMIT_INFLATION, REACH_LIMIT_SLACK, TURN_INFLATION,
};

/// Pairs whose distance lower bound is below this (m) always get a row if they meet the criterion.
pub(super) const NEAR_PAIR_FLOOR: f64 = 0.01;

/// The axis length of `capsule` (m), or 0 when it is a point for the closest-point rates
/// (no longer than [`TOLERANCE`]: nothing slides along it).
pub(super) fn axis_length(capsule: &Capsule) -> f64 {
    let e = capsule.segment.b - capsule.segment.a;
    if e.norm_squared() > TOLERANCE * TOLERANCE {
        e.norm()
    } else {
        0.0
    }
}

/// A bound on the turning rate `|vb - va| / |b - a|` (rad/s) of an axis of `length` (m;
/// 0 for a point, then 0) whose endpoint velocities differ by at most `spread` (m/s),
/// inflated against rounding.
pub(super) fn turning_bound(spread: f64, length: f64) -> f64 {
    if length > 0.0 {
        spread / length * TURN_INFLATION
    } else {
        0.0
    }
}

/// A distance (m) beyond which [`reach_bound`] is below zero for a closing speed (m/s), an
/// acceleration (m/s^2), the axes' turning and `dmin` (m), and for any smaller of those
/// (the bound is monotone in them). For the quadratic index it is
/// `F(d) = C + p^2 - (d - p)^2` beyond its peak `p = h v + k h W^2 / 2`
/// (`C = D + k v + k h fall`), below zero beyond `p + sqrt(p^2 + C)`; inflated against
/// rounding and at least [`NEAR_PAIR_FLOOR`]; infinite for the general form or a NaN.
pub(super) fn reach_limit(
    settings: &SafetySettings,
    h: f64,
    closing_speed: f64,
    accel: f64,
    turn: Turning,
    dmin: f64,
) -> f64 {
    let SafetyIndex::Quadratic { k_d } = settings.index else {
        return f64::INFINITY;
    };
    let (v, w) = (closing_speed, turn.rate);
    let fall = accel + 2.0 * v * w + turn.radii * w * w;
    let p = h * v + 0.5 * k_d * h * w * w;
    let c = dmin * dmin * (1.0 + settings.gamma) + k_d * v + k_d * h * fall;
    let root = p + (p * p + c).sqrt();
    if root.is_nan() {
        f64::INFINITY
    } else {
        (root * REACH_LIMIT_INFLATION + REACH_LIMIT_SLACK).max(NEAR_PAIR_FLOOR)
    }
}

/// What the sliding of the closest points adds to the rate of `d'`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Turning {
    /// Bound on the sum of both axes' turning rates `|vb - va| / |b - a|` (rad/s).
    pub(super) rate: f64,
    /// At least the sum of both radii (m): the axis distance is `d` plus it.
    pub(super) radii: f64,
}

/// What the reach bound of a pair reads: the look-ahead, how fast the distance can fall,
/// the acceleration, the axes' turning and `dmin`.
#[derive(Clone, Copy, Debug)]
pub(super) struct PairReach {
    /// The look-ahead of the forward-looking criterion (s).
    pub(super) h: f64,
    /// How fast the distance can fall.
    pub(super) closing: Closing,
    /// Bound on both sides' acceleration (m/s^2).
    pub(super) accel: f64,
    /// The axes' turning.
    pub(super) turn: Turning,
    /// The pair's `dmin` (m).
    pub(super) dmin: f64,
}

impl PairReach {
    /// Whether a pair at least `lower_bound` apart (m), closing at most at `closing.approach`
    /// (m/s), could get a row: phi `>= 0` (criterion I) or the controller's linear prediction
    /// `phi + h phi' >= 0` over the look-ahead `h` (criterion II, the human holding its velocity
    /// as in eq. 9). The rate of `d'` the controller computes (`motion_rate`) is at least
    /// `-A(d)`, `A(d) = accel + 2 v W + (d + R) W^2` with `accel` both sides'
    /// acceleration, `W` and `R` of `turn`: with no closest point sliding (or the code's
    /// parallel branch) it is `n.alpha + |w_perp|^2 / ad >= -accel`; with one sliding (or both,
    /// on perpendicular axes) `n.alpha + (|w_perp|^2 - r^T G^-1 r) / ad` (`G` the Gram matrix of
    /// the sliding axes, `r = E^T w + ad (n.dv_p, n.dv_q)`, `ad = d + R` the axis distance), at
    /// least `n.alpha - 2 |w| W - ad W^2` (`d_dot_rate_is_above_the_turning_floor` checks it).
    /// The turning of the witness direction adds `|w_perp|^2 / ad >= 0`: the older `v^2 / L`
    /// for it is not needed. When both slide on axes at an angle of sine `sin`, `W / sin`
    /// replaces `W` (twice the `W^2` term at 45 degrees, unbounded near parallel): not covered
    /// here, at any angle (`reach_bound_holds_when_both_closest_points_slide`, ignored).
    ///
    /// Both index forms are `phi = g(d) - k d'` with `g` decreasing and concave for `d > 0`, so
    /// with `|d'| <= v`, `phi + h phi' = g(d) + h g'(d) d' - k d' - k h d''
    /// <= F(d) = g(d) + h v |g'(d)| + k v + k h A(d)`, and `phi <= g(d) + k v` is below it. `F`
    /// is unimodal over `d > 0` (concave for the quadratic form and `c <= 2`; for `c > 2` its
    /// slope rises then falls, from `k h W^2 >= 0` at 0), so over `d >= L` it is `F(L)` if it
    /// falls at `L`, else at most its value at its peak: exact for the quadratic form
    /// (`d = h v + k h W^2 / 2`), bracketed by bisection otherwise and bounded over the bracket
    /// term by term (each term is monotone). Evaluating phi at a point one horizon ahead
    /// instead is not an upper bound: `g` is concave, so its tangent, which the row uses, lies
    /// above it. The bound is monotone: larger speeds, accelerations, turning rates and radii,
    /// smaller `L`, mark more.
    #[inline(always)]
    pub(super) fn could_reach_zero(&self, settings: &SafetySettings, lower_bound: f64) -> bool {
        if lower_bound <= NEAR_PAIR_FLOOR {
            return true;
        }
        self.bound(settings, lower_bound).bound >= 0.0
    }

    /// [`reach_bound`] of a pair at least `lower_bound` apart (m).
    #[inline(always)]
    pub(super) fn bound(&self, settings: &SafetySettings, lower_bound: f64) -> ReachBound {
        reach_bound(settings, lower_bound, self)
    }
}

/// How fast a pair's distance can fall: `-d' <= approach` (m/s; negative when it must grow)
/// and the closest points' relative speed `|w| <= speed` (m/s), `approach <= speed`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Closing {
    /// Bound on `-d'` (m/s).
    pub(super) approach: f64,
    /// Bound on the closest points' relative speed (m/s).
    pub(super) speed: f64,
}

impl Closing {
    /// Only the speed bound is known: `-d' <= |w| <= speed`.
    pub(super) fn at_most(speed: f64) -> Self {
        Self {
            approach: speed,
            speed,
        }
    }
}

/// The bound of [`PairReach::could_reach_zero`] and the size of its terms.
pub(super) struct ReachBound {
    /// Upper bound of phi and of `phi + h phi'`.
    pub(super) bound: f64,
    /// At least the magnitude of every term the bound sums (the index's constant, its
    /// distance and rate terms, the look-ahead terms): its rounding error is a few ulps of it.
    pub(super) scale: f64,
}

/// Bisection steps that bracket the peak of the general index form's bound when the axes
/// turn: each halves the bracket, so the bound over it is close to the peak value.
const PEAK_BISECTIONS: usize = 12;

/// [`PairReach::could_reach_zero`]'s bound for a lower bound above [`NEAR_PAIR_FLOOR`] (m), how
/// fast the distance can fall, an acceleration (m/s^2), the axes' turning and `dmin` (m).
/// With `-d' <= approach`, `h g'(d) d' <= h |g'| max(approach, 0)` and `-k d' <= k approach`;
/// the turning's `2 |w| W` takes the speed. Inlined into each caller: the per-pair test only
/// reads `bound`, so the `scale` is not computed.
#[inline(always)]
fn reach_bound(settings: &SafetySettings, lower_bound: f64, pair: &PairReach) -> ReachBound {
    let PairReach {
        h,
        closing: Closing { approach, speed },
        accel,
        turn,
        dmin,
    } = *pair;
    // Not `approach.max(0.0)`: a NaN stays a NaN.
    let v = if approach < 0.0 { 0.0 } else { approach };
    let w = turn.rate;
    // The part of -d'' that does not grow with d; the turning's d W^2 is `spin d` below.
    let fall = accel + 2.0 * speed * w + turn.radii * w * w;
    let spin = settings.index.kappa(dmin) * h * w * w;
    let terms = PeakTerms {
        h,
        v,
        approach,
        fall,
        spin,
    };
    match settings.index {
        SafetyIndex::Quadratic { .. } => {
            // The peak is closed form and one evaluation serves every term.
            let d = lower_bound.max(h * v + 0.5 * spin);
            let at = settings.index.evaluate(d, -approach, dmin, settings.gamma);
            terms.bound((d, at), (d, at))
        }
        SafetyIndex::General { c, .. } => {
            general_reach_bound(settings, terms, c, lower_bound, dmin)
        }
    }
}

/// The look-ahead `h` (s), closing speeds `v = max(approach, 0)` and `approach` (m/s),
/// `fall` (m/s^2) and `spin` (1/m) of [`reach_bound`].
#[derive(Clone, Copy)]
struct PeakTerms {
    h: f64,
    v: f64,
    approach: f64,
    fall: f64,
    spin: f64,
}

impl PeakTerms {
    /// The bound from the index at `near` (its phi and `d'` weight: g falls with d) and at
    /// `far` (its slope and the turning: `h v |g'|` and `spin d` rise with d).
    #[inline(always)]
    fn bound(
        &self,
        (_, at_near): (f64, IndexValue),
        (far, at_far): (f64, IndexValue),
    ) -> ReachBound {
        let PeakTerms {
            h, v, fall, spin, ..
        } = *self;
        let slope = h * v * at_far.dphi_dd;
        let (rate, turning) = (h * fall * at_near.dphi_ddot, spin * far);
        // d |g'| is at least g's distance term (d^2, or c (d / dmin)^c), v k the rate term,
        // and the constant is at most |phi| plus both.
        let terms = far * at_far.dphi_dd.abs() + v * at_near.dphi_ddot.abs();
        ReachBound {
            bound: at_near.phi - slope - rate + turning,
            scale: at_near.phi.abs() + 2.0 * terms + slope.abs() + rate.abs() + turning,
        }
    }
}

/// [`reach_bound`] for the general index form (exponent `c`), its peak bracketed by
/// [`general_peak`]; out of line, as the benchmark's default is the quadratic form.
#[inline(never)]
fn general_reach_bound(
    settings: &SafetySettings,
    terms: PeakTerms,
    c: f64,
    lower_bound: f64,
    dmin: f64,
) -> ReachBound {
    let (near, far) = general_peak(c, terms.h * terms.v, terms.spin, lower_bound, dmin);
    let at = |d: f64| {
        (
            d,
            settings
                .index
                .evaluate(d, -terms.approach, dmin, settings.gamma),
        )
    };
    terms.bound(at(near), at(far))
}

/// For the general form `g = 1 + gamma - (d / dmin)^c`, a bracket `(near, far)`, `near >= L`,
/// of the peak over `d >= L` of `F = g(d) + reach |g'(d)| + spin d` (`reach = h v`, m;
/// `spin = k h W^2`, 1/m): `(d, d)` at the exact peak without turning, `(L, L)` if `F`
/// falls at `L`, else bisected from `[L, hi]`. `F' dmin^c / c = B + (c-1) reach d^(c-2) -
/// d^(c-1)` with `B = spin dmin^c / c`; beyond `2 (c-1) reach` the middle term is at most
/// half the last, so `F` falls beyond `hi = max(2 (c-1) reach, (2 B)^(1 / (c-1)))`.
fn general_peak(c: f64, reach: f64, spin: f64, lower_bound: f64, dmin: f64) -> (f64, f64) {
    if spin <= 0.0 {
        let d = lower_bound.max((c - 1.0) * reach);
        return (d, d);
    }
    let b = spin * dmin.powf(c) / c;
    let rising = |d: f64| {
        let power = d.powf(c - 1.0);
        b + (c - 1.0) * reach * power / d > power
    };
    if !rising(lower_bound) {
        return (lower_bound, lower_bound);
    }
    let falls_beyond = (2.0 * (c - 1.0) * reach).max((2.0 * b).powf(1.0 / (c - 1.0)));
    let (mut lo, mut hi) = (
        lower_bound,
        lower_bound.max(falls_beyond * PEAK_BRACKET_INFLATION),
    );
    for _ in 0..PEAK_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if rising(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo, hi)
}
