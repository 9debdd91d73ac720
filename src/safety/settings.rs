//! Parameters of the safety controller, set through a builder and validated once.

use serde::{Deserialize, Serialize};

use super::index::SafetyIndex;
use super::methods::parameters::MethodSettings;
use super::ControllerError;

/// When the control is modified (paper, section "criteria").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Criterion {
    /// (I) reactive: constrain `phi' <= -eta` while `phi(t) >= 0`.
    Reactive = 1,
    /// (II) forward-looking: constrain `phi(t + dt) < 0` when the baseline would reach
    /// `phi(t + dt) >= 0`.
    ForwardLooking = 2,
    /// Both (the planar case study: `U1 ∩ U2`).
    Both = 3,
}

impl Criterion {
    /// Whether the reactive rows are used.
    pub fn reactive(self) -> bool {
        matches!(self, Self::Reactive | Self::Both)
    }

    /// Whether the forward-looking rows are used.
    pub fn forward(self) -> bool {
        matches!(self, Self::ForwardLooking | Self::Both)
    }
}

/// Where the human capsule endpoint velocities in eq. (9) come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum VelocitySource {
    /// The `va`/`vb` inputs (measured or exact).
    Measured = 1,
    /// The online predictor's estimate; eq. (9) must hold over its confidence set.
    Estimated = 2,
}

/// Parameters of the safety controller. Build with [`SafetySettings::new`] and the setters,
/// then [`SafetySettings::validate`] (the controller does it for you).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SafetySettings {
    /// Uniform minimum distance (m): the floor of every capsule's `d_min`.
    pub dmin: f64,
    /// Per-human-capsule minimum distances `d_ij,min` of eq. (6) (m); the effective one is
    /// `max(dmin, min_distance[i])`.
    pub min_distance: Vec<f64>,
    /// Human capsule radii (m).
    pub human_radius: Vec<f64>,
    /// The safety index form and its gains.
    pub index: SafetyIndex,
    /// Margin `gamma > 0` of the safe set: `D = dmin^2 (1 + gamma)`.
    pub gamma: f64,
    /// Margin `eta > 0` of the set of safe control (eq. 9), in units of phi per second.
    pub eta: f64,
    /// Which criterion decides when to modify.
    pub criterion: Criterion,
    /// Controller sample time (s).
    pub dt: f64,
    /// Source of the human velocities.
    pub velocity_source: VelocitySource,
    /// Probability `epsilon` left outside the predictor's confidence set.
    pub epsilon: f64,
    /// How many times `eta` is halved before the controller gives up and brakes.
    pub eta_relaxations: u32,
    /// While a pair is below its minimum distance, the robot's own motion may not bring it
    /// closer after this sample (beyond what braking within the sample allows).
    pub no_approach: bool,
    /// Look-ahead of the forward-looking criterion (s); `None`: the time the slowest joint
    /// needs to stop from its speed limit. Never shorter than the sample.
    pub horizon: Option<f64>,
    /// Time (s) the robot needs to stop from its enforced speed limit at the deceleration it
    /// can guarantee, slowest joint: resolved by the controller from the robot's braking
    /// characterisation (`None`: the look-ahead). Within a pair's braking reach
    /// ([`Self::braking_reach`]) above `dmin`, the pair gets a no-approach row.
    #[serde(default)]
    pub braking_time: Option<f64>,
    /// The safety method and its parameters (structural: fixed for a controller's life).
    pub method: MethodSettings,
}

/// Builder setters `fn field(mut self, field: T) -> Self`, one per listed field.
macro_rules! builder_setters {
    ($($(#[$doc:meta])* $field:ident: $ty:ty;)+) => {$(
        $(#[$doc])*
        pub fn $field(mut self, $field: $ty) -> Self {
            self.$field = $field;
            self
        }
    )+};
}

impl SafetySettings {
    /// Defaults for `h` human capsules with the given radii and minimum distances.
    pub fn new(human_radius: Vec<f64>, min_distance: Vec<f64>, dt: f64) -> Self {
        Self {
            dmin: 0.0,
            min_distance,
            human_radius,
            index: SafetyIndex::Quadratic { k_d: 1.0 },
            gamma: 0.1,
            eta: 0.01,
            criterion: Criterion::ForwardLooking,
            dt,
            velocity_source: VelocitySource::Measured,
            epsilon: 0.05,
            eta_relaxations: 4,
            no_approach: true,
            horizon: None,
            braking_time: None,
            method: MethodSettings::default(),
        }
    }

    builder_setters! {
        /// Set the uniform minimum distance (m).
        dmin: f64;
        /// Set the safety index form.
        index: SafetyIndex;
        /// Set `gamma`.
        gamma: f64;
        /// Set `eta` (phi per second).
        eta: f64;
        /// Set the criterion.
        criterion: Criterion;
        /// Set the velocity source.
        velocity_source: VelocitySource;
        /// Set whether the robot may approach a pair below its minimum distance (false: the
        /// paper's behaviour).
        no_approach: bool;
        /// Set the forward-looking horizon (s); `None`: from the robot's braking ability.
        horizon: Option<f64>;
        /// Set the safety method and its parameters.
        method: MethodSettings;
    }

    /// Look-ahead of the forward-looking criterion (s): `horizon`, at least `dt`; `dt` when
    /// unset (the controller sets it from the robot before a step).
    pub fn look_ahead(&self) -> f64 {
        self.horizon.unwrap_or(self.dt).max(self.dt)
    }

    /// The gap over `dmin` (m) within which a robot point closing at up to `robot_speed`
    /// (m/s) on a human capsule approaching at up to `human_speed` (m/s) may have to brake
    /// now to stop closing before `dmin`: braking takes the robot's braking time (half of it
    /// at full closing speed, the speed falling linearly) after one sample of reaction, and
    /// the human keeps coming all that time. Beyond it no no-approach row is needed.
    pub fn braking_reach(&self, robot_speed: f64, human_speed: f64) -> f64 {
        let stop = self.braking_time.unwrap_or_else(|| self.look_ahead());
        robot_speed * (0.5 * stop + self.dt) + human_speed * (stop + self.dt)
    }

    /// Effective minimum distance of human capsule `i` (m).
    pub fn capsule_dmin(&self, i: usize) -> f64 {
        self.dmin.max(self.min_distance[i])
    }

    /// Check every value; the error names the first bad one.
    pub fn validate(&self) -> Result<(), ControllerError> {
        let bad = |name: &str, value: f64, why: &str| {
            Err(ControllerError::Settings(format!(
                "{name} = {value}: {why}"
            )))
        };
        if !(self.dmin.is_finite() && self.dmin >= 0.0) {
            return bad("dmin", self.dmin, "must be finite and >= 0");
        }
        if self.min_distance.len() != self.human_radius.len() {
            return Err(ControllerError::Settings(format!(
                "{} minimum distances for {} human capsules",
                self.min_distance.len(),
                self.human_radius.len()
            )));
        }
        for (i, (&m, &r)) in self.min_distance.iter().zip(&self.human_radius).enumerate() {
            if !(m.is_finite() && m >= 0.0) {
                return bad(
                    &format!("human[{}].dmin", i + 1),
                    m,
                    "must be finite and >= 0",
                );
            }
            if !(r.is_finite() && r >= 0.0) {
                return bad(
                    &format!("human[{}].radius", i + 1),
                    r,
                    "must be finite and >= 0",
                );
            }
            if self.capsule_dmin(i) <= 0.0 {
                return bad(
                    &format!("human[{}].dmin", i + 1),
                    m,
                    "some minimum distance must be > 0",
                );
            }
        }
        if !(self.gamma.is_finite() && self.gamma > 0.0) {
            return bad("gamma", self.gamma, "must be > 0");
        }
        if !(self.eta.is_finite() && self.eta > 0.0) {
            return bad("eta", self.eta, "must be > 0");
        }
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return bad("dt", self.dt, "must be > 0");
        }
        if let Some(h) = self.horizon {
            if !(h.is_finite() && h > 0.0) {
                return bad("horizon", h, "must be finite and > 0");
            }
        }
        if !(self.epsilon > 0.0 && self.epsilon < 1.0) {
            return bad("epsilon", self.epsilon, "must be in (0, 1)");
        }
        self.check_magnitudes()?;
        self.method.validate()?;
        self.index.validate()
    }

    /// Physical ranges where the index arithmetic could overflow: no distance or radius beyond
    /// [`MAX_SETTING_DISTANCE`], no `gamma` beyond [`MAX_SETTING_GAIN`].
    fn check_magnitudes(&self) -> Result<(), ControllerError> {
        let distances = [("dmin", self.dmin)]
            .into_iter()
            .chain(self.min_distance.iter().map(|&m| ("human[i].dmin", m)))
            .chain(self.human_radius.iter().map(|&r| ("human[i].radius", r)));
        for (name, x) in distances {
            if x > MAX_SETTING_DISTANCE {
                return Err(ControllerError::Settings(format!(
                    "{name} = {x}: more than {MAX_SETTING_DISTANCE} m"
                )));
            }
        }
        if self.gamma > MAX_SETTING_GAIN {
            return Err(ControllerError::Settings(format!(
                "gamma = {}: more than {MAX_SETTING_GAIN}",
                self.gamma
            )));
        }
        Ok(())
    }
}

/// Largest distance setting (m): as far as a human point may be from the origin.
pub const MAX_SETTING_DISTANCE: f64 = 1.0e3;
/// Largest margin `gamma` (1).
pub const MAX_SETTING_GAIN: f64 = 1.0e6;
