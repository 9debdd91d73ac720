//! The safety index phi of one robot/human capsule pair (paper eq. 7, relative degree 2).
//!
//! Both forms are `phi = g(d) - kappa * d_dot`, so the rest of the controller only needs
//! `g`, `g'` and `kappa`.

use serde::{Deserialize, Serialize};

use super::ControllerError;

/// Form and gains of the safety index.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum SafetyIndex {
    /// `phi = D - d |d| - k_d d'`, `D = dmin^2 (1 + gamma)` (both case studies of the paper,
    /// which write `d^2` for `d >= 0`; the signed square keeps phi growing as overlapping
    /// capsules go deeper).
    Quadratic {
        /// Weight of `d'` (s).
        k_d: f64,
    },
    /// `phi = 1 + gamma - (d*)^c - k1 d*'`, `d* = d / dmin` (eq. 7 with `l = 2`).
    General {
        /// Exponent `c > 1`.
        c: f64,
        /// Gain `k1 > 0` (s): the root of `1 + k1 s` is negative real.
        k1: f64,
    },
}

/// `phi` and its partial derivatives with respect to `d` and `d'` for one pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IndexValue {
    /// Safety index.
    pub phi: f64,
    /// `dphi/dd` (1/m for the general form, m for the quadratic one).
    pub dphi_dd: f64,
    /// `dphi/dd'`: minus the weight `kappa` of `d'`.
    pub dphi_ddot: f64,
}

impl SafetyIndex {
    /// Default gains of the general form: `c = 2`, `k1 = 1 s`.
    pub const GENERAL_DEFAULT: SafetyIndex = SafetyIndex::General { c: 2.0, k1: 1.0 };

    /// `phi` of a pair at distance `d` (m) moving apart at `d_dot` (m/s).
    pub fn evaluate(&self, d: f64, d_dot: f64, dmin: f64, gamma: f64) -> IndexValue {
        match *self {
            SafetyIndex::Quadratic { k_d } => IndexValue {
                phi: dmin * dmin * (1.0 + gamma) - d * d.abs() - k_d * d_dot,
                dphi_dd: -2.0 * d.abs(),
                dphi_ddot: -k_d,
            },
            SafetyIndex::General { c, k1 } => {
                // Sign-preserving power keeps g monotone for overlapping capsules (d < 0).
                let ds = d / dmin;
                let mag = ds.abs();
                IndexValue {
                    phi: 1.0 + gamma - ds.signum() * mag.powf(c) - k1 * d_dot / dmin,
                    dphi_dd: -c * mag.powf(c - 1.0) / dmin,
                    dphi_ddot: -k1 / dmin,
                }
            }
        }
    }

    /// The weight of `d'` in phi.
    pub fn kappa(&self, dmin: f64) -> f64 {
        match *self {
            SafetyIndex::Quadratic { k_d } => k_d,
            SafetyIndex::General { k1, .. } => k1 / dmin,
        }
    }

    /// Check the gains.
    pub fn validate(&self) -> Result<(), ControllerError> {
        // The bounds also exclude NaN and infinity; beyond them phi could overflow.
        let ok = match *self {
            SafetyIndex::Quadratic { k_d } => k_d > 0.0 && k_d <= MAX_INDEX_GAIN,
            SafetyIndex::General { c, k1 } => {
                c > 1.0 && c <= MAX_INDEX_EXPONENT && k1 > 0.0 && k1 <= MAX_INDEX_GAIN
            }
        };
        if ok {
            Ok(())
        } else {
            Err(ControllerError::Settings(format!(
                "safety index {self:?}: need 0 < k_d <= {MAX_INDEX_GAIN}, or 1 < c <= {MAX_INDEX_EXPONENT} and 0 < k1 <= {MAX_INDEX_GAIN}"
            )))
        }
    }
}

/// Largest weight `k_d` or `k1` of the rate in the index (s).
pub const MAX_INDEX_GAIN: f64 = 1.0e6;
/// Largest exponent `c` of the general index (1).
pub const MAX_INDEX_EXPONENT: f64 = 100.0;
