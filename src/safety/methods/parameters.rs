//! The safety methods and their parameters (the `method` parameter and its companions).

use serde::{Deserialize, Serialize};

use super::super::ControllerError;

/// Which safety method the controller runs (the `method` parameter).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Method {
    /// The paper as published and as its authors' code steps it: the critical pair's safety
    /// index only, its criterion's rows, `u_ref` projected on them and clipped to the input
    /// box; no viability, no-approach or braking rows.
    SsaPaper = 1,
    /// The product: every pair, viability, no-approach rows, relaxation and brakes.
    Ssa = 2,
    /// An exponential control barrier function per pair, `h = d - dmin`, with the box,
    /// viability rows and brakes of `Ssa`.
    Cbf = 3,
    /// ISO/TS 15066 speed and separation monitoring.
    Ssm = 4,
    /// Khatib's potential field added to the baseline, clipped to the box.
    Pfm = 5,
}

/// The gains of the exponential control barrier function
/// `h'' + (a1 + a2) h' + a1 a2 h >= 0` (poles `-a1`, `-a2`, 1/s).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CbfGains {
    /// `a1` (1/s).
    pub a1: f64,
    /// `a2` (1/s).
    pub a2: f64,
}

/// The parameters of ISO/TS 15066 speed and separation monitoring.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SsmParameters {
    /// Human speed `v_h` (m/s).
    pub v_h: f64,
    /// Reaction time of the system `T_r` (s).
    pub t_r: f64,
    /// Stopping time of the robot `T_s` (s); `None`: its braking time from its enforced speed
    /// limits at the deceleration it can guarantee.
    pub t_s: Option<f64>,
    /// Intrusion distance `C` (m).
    pub c: f64,
    /// Position uncertainty of the human from sensing, `Z_d` (m).
    pub z_d: f64,
    /// Position uncertainty of the robot, `Z_r` (m).
    pub z_r: f64,
}

/// The parameters of the repulsive potential field.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PotentialField {
    /// Gain `k_rep` (m^4/s^2: the repulsion is an acceleration, m/s^2).
    pub k_rep: f64,
    /// Reach `d0` of the field (m).
    pub d0: f64,
}

/// The method and the parameters of every method (only the chosen one's are used).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MethodSettings {
    /// The method.
    pub method: Method,
    /// `cbf`'s gains.
    pub cbf: CbfGains,
    /// `ssm`'s parameters.
    pub ssm: SsmParameters,
    /// `pfm`'s parameters.
    pub pfm: PotentialField,
}

impl Default for MethodSettings {
    /// `ssa`, with the documented defaults of the others (the FMU page and docs/methods-compared.md give the sources).
    fn default() -> Self {
        Self {
            method: Method::Ssa,
            cbf: CbfGains { a1: 2.0, a2: 4.0 },
            ssm: SsmParameters {
                v_h: 1.6,
                t_r: 0.1,
                t_s: None,
                c: 0.0,
                z_d: 0.05,
                z_r: 0.01,
            },
            pfm: PotentialField {
                k_rep: 0.05,
                d0: 0.6,
            },
        }
    }
}

impl MethodSettings {
    /// Check every method's parameters (all are FMU parameters, whichever method runs); the
    /// error names the first bad one.
    pub fn validate(&self) -> Result<(), ControllerError> {
        let positive = |name: &str, x: f64| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(ControllerError::Settings(format!(
                    "{name} = {x}: must be finite and > 0"
                )))
            }
        };
        let non_negative = |name: &str, x: f64| {
            if x.is_finite() && x >= 0.0 {
                Ok(())
            } else {
                Err(ControllerError::Settings(format!(
                    "{name} = {x}: must be finite and >= 0"
                )))
            }
        };
        self.check_magnitudes()?;
        positive("cbf_a1", self.cbf.a1)?;
        positive("cbf_a2", self.cbf.a2)?;
        positive("v_h", self.ssm.v_h)?;
        non_negative("T_r", self.ssm.t_r)?;
        if let Some(t_s) = self.ssm.t_s {
            positive("T_s", t_s)?;
        }
        non_negative("C", self.ssm.c)?;
        non_negative("Z_d", self.ssm.z_d)?;
        non_negative("Z_r", self.ssm.z_r)?;
        non_negative("k_rep", self.pfm.k_rep)?;
        positive("d0", self.pfm.d0)
    }
}

/// Largest method gain (`cbf_a1`, `cbf_a2` in 1/s, `k_rep` in m4/s2): beyond it the margins
/// could overflow.
pub const MAX_METHOD_GAIN: f64 = 1.0e6;
/// Largest human speed `v_h` (m/s).
pub const MAX_HUMAN_SPEED: f64 = 100.0;
/// Largest distance `C`, `Z_d`, `Z_r`, `d0` (m): as far as a human point may be from the
/// origin.
pub const MAX_METHOD_DISTANCE: f64 = 1.0e3;
/// Largest time `T_r`, `T_s` (s).
pub const MAX_METHOD_TIME: f64 = 1.0e3;

impl MethodSettings {
    /// Every parameter within its physical range (NaN is left to the sign checks): no margin
    /// of any method can overflow to an infinite output.
    fn check_magnitudes(&self) -> Result<(), ControllerError> {
        let distance = MAX_METHOD_DISTANCE;
        let limits = [
            ("cbf_a1", self.cbf.a1, MAX_METHOD_GAIN, "1/s"),
            ("cbf_a2", self.cbf.a2, MAX_METHOD_GAIN, "1/s"),
            ("k_rep", self.pfm.k_rep, MAX_METHOD_GAIN, "m4/s2"),
            ("v_h", self.ssm.v_h, MAX_HUMAN_SPEED, "m/s"),
            ("T_r", self.ssm.t_r, MAX_METHOD_TIME, "s"),
            ("T_s", self.ssm.t_s.unwrap_or(0.0), MAX_METHOD_TIME, "s"),
            ("C", self.ssm.c, distance, "m"),
            ("Z_d", self.ssm.z_d, distance, "m"),
            ("Z_r", self.ssm.z_r, distance, "m"),
            ("d0", self.pfm.d0, distance, "m"),
        ];
        for (name, x, max, unit) in limits {
            if x > max {
                return Err(ControllerError::Settings(format!(
                    "{name} = {x}: more than {max} {unit}"
                )));
            }
        }
        Ok(())
    }
}
