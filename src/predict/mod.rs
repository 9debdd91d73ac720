//! Online identification of the human motion model (recursive least squares with forgetting).
//!
//! Each tracked point (capsule endpoints of the human) is observed by position only, every
//! `dt` seconds. Its finite-difference velocity `v_k = (p_k - p_{k-1}) / dt` follows a
//! second-order linear reaction model shared by all points and axes,
//!
//! ```text
//! v_{k+1} = theta_1 v_k + theta_2 v_{k-1} + w_k,   w_k ~ N(0, sigma_i^2 I)
//! ```
//!
//! (`theta = (1, 0)` is constant velocity, `(2, -1)` constant acceleration). `theta` is
//! identified by recursive least squares with forgetting factor `lambda` (the authors use 0.98):
//! every point and axis is one sample each step and forgetting is applied once per step, so the
//! estimate is the least-squares fit with weight `lambda^(age in steps)`. One shared parameter
//! set is far more data-efficient than one per point (3 x points samples per step) and the
//! reaction dynamics of a body do not differ much between its points. No bias term: a constant
//! offset shared by every point and axis has no physical meaning.
//!
//! The noise level is per point (a hand moves more erratically than the trunk):
//! `sigma_i^2` is the exponentially weighted mean (same `lambda`) of the normalised a-priori
//! errors `e^2 / (1 + phi^T P phi)` over the three axes. The prediction of the next-step
//! velocity of point i is `v_hat = Phi theta` (`Phi` = 3 x 2, row `a` = `(v_k^a, v_{k-1}^a)`),
//! with covariance `Sigma = sigma_i^2 (I + Phi P Phi^T)` (the shared parameter error couples the
//! axes). Here `P` is the RLS matrix, the parameter covariance divided by `sigma^2`; with
//! forgetting it over-estimates that covariance, which errs on the safe side.
//!
//! Until `warmup_steps` RLS steps have been made, the prediction falls back to the latest
//! finite-difference velocity (zero before two positions exist) with the isotropic covariance
//! `fallback_speed^2 I` (default 2 m/s, the ISO 13855 human approach speed near the machine).
//!
//! Units: positions m, velocities m/s, covariances (m/s)^2, `dt` s.

mod chi_square;

pub use chi_square::{chi_square_cdf, chi_square_quantile, ln_gamma, regularized_gamma_lower};

use nalgebra::{Matrix2, Matrix3, Matrix3x2, Vector2};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::builder::settings_with_setters;
use crate::geometry::Vec3;

/// Degrees of freedom of a velocity prediction (x, y, z).
const VELOCITY_DOF: u32 = 3;

settings_with_setters! {
    /// Settings of the predictor; build with `PredictorSettings::default().dt(0.001)...`.
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    pub struct PredictorSettings {
        /// RLS forgetting factor lambda in (0, 1] (default 0.98, as in the authors' code).
        forgetting: f64,
        /// Sample time of the position updates, s (default 0.05).
        dt: f64,
        /// Initial model parameters `theta` (default constant velocity, (1, 0)).
        initial_parameters: [f64; 2],
        /// Initial RLS matrix `P = value * I`; larger trusts `initial_parameters` less
        /// (default 100).
        initial_parameter_variance: f64,
        /// Standard deviation per axis of the fallback velocity prediction, m/s (default 2.0).
        fallback_speed: f64,
        /// RLS steps before the model replaces the fallback (default 3).
        warmup_steps: u32,
    }
}

impl Default for PredictorSettings {
    fn default() -> Self {
        Self {
            forgetting: 0.98,
            dt: 0.05,
            initial_parameters: [1.0, 0.0],
            initial_parameter_variance: 100.0,
            fallback_speed: 2.0,
            warmup_steps: 3,
        }
    }
}

impl PredictorSettings {
    /// Sample time, s.
    pub fn get_dt(&self) -> f64 {
        self.dt
    }

    /// Forgetting factor.
    pub fn get_forgetting(&self) -> f64 {
        self.forgetting
    }

    fn validate(&self) -> Result<(), PredictError> {
        let invalid = |what: &str| Err(PredictError::InvalidSettings(what.to_string()));
        if !(self.forgetting > 0.0 && self.forgetting <= 1.0) {
            return invalid("forgetting must be in (0, 1]");
        }
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return invalid("dt must be positive and finite");
        }
        if !self.initial_parameters.iter().all(|t| t.is_finite()) {
            return invalid("initial parameters must be finite");
        }
        if !(self.initial_parameter_variance.is_finite() && self.initial_parameter_variance > 0.0) {
            return invalid("initial parameter variance must be positive and finite");
        }
        if !(self.fallback_speed.is_finite() && self.fallback_speed > 0.0) {
            return invalid("fallback speed must be positive and finite");
        }
        Ok(())
    }
}

/// Why the predictor rejected a call.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum PredictError {
    /// A setting is out of range; the text says which.
    #[error("invalid predictor settings: {0}")]
    InvalidSettings(String),
    /// `n_points` must be at least 1.
    #[error("the predictor needs at least one tracked point")]
    NoPoints,
    /// `update` got a different number of positions than points tracked.
    #[error("expected {expected} positions, got {got}")]
    WrongPointCount {
        /// Points tracked.
        expected: usize,
        /// Positions given.
        got: usize,
    },
    /// A position is NaN or infinite (0-based point index).
    #[error("position of point {0} is not finite")]
    NonFinite(usize),
}

/// Motion history and noise estimate of one tracked point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct PointState {
    /// Latest position, m.
    position: Vec3,
    /// Latest finite-difference velocity `v_k`, m/s.
    velocity: Vec3,
    /// The one before, `v_{k-1}`, m/s.
    previous_velocity: Vec3,
    /// Weighted sum of normalised squared a-priori errors, (m/s)^2.
    error_sum: f64,
    /// Weighted sample count of `error_sum`.
    error_weight: f64,
}

impl PointState {
    fn new() -> Self {
        Self {
            position: Vec3::zeros(),
            velocity: Vec3::zeros(),
            previous_velocity: Vec3::zeros(),
            error_sum: 0.0,
            error_weight: 0.0,
        }
    }

    /// Regressors of the three axes: row a = (v_k^a, v_{k-1}^a).
    fn regressors(&self) -> Matrix3x2<f64> {
        Matrix3x2::from_columns(&[self.velocity, self.previous_velocity])
    }

    fn residual_variance(&self) -> f64 {
        if self.error_weight > 0.0 {
            self.error_sum / self.error_weight
        } else {
            0.0
        }
    }
}

/// Online human motion predictor: shared linear velocity model identified by RLS.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HumanPredictor {
    settings: PredictorSettings,
    points: Vec<PointState>,
    theta: Vector2<f64>,
    rls_matrix: Matrix2<f64>,
    positions_seen: u64,
    rls_steps: u64,
}

impl HumanPredictor {
    /// Predictor for `n_points` tracked points.
    pub fn new(n_points: usize, settings: PredictorSettings) -> Result<Self, PredictError> {
        settings.validate()?;
        if n_points == 0 {
            return Err(PredictError::NoPoints);
        }
        let theta = Vector2::from(settings.initial_parameters);
        let rls_matrix = Matrix2::identity() * settings.initial_parameter_variance;
        Ok(Self {
            settings,
            points: vec![PointState::new(); n_points],
            theta,
            rls_matrix,
            positions_seen: 0,
            rls_steps: 0,
        })
    }

    /// Number of tracked points.
    pub fn n_points(&self) -> usize {
        self.points.len()
    }

    /// Settings in use.
    pub fn settings(&self) -> &PredictorSettings {
        &self.settings
    }

    /// Forgets everything observed; parameters return to their initial values.
    pub fn reset(&mut self) {
        self.points.iter_mut().for_each(|p| *p = PointState::new());
        self.theta = Vector2::from(self.settings.initial_parameters);
        self.rls_matrix = Matrix2::identity() * self.settings.initial_parameter_variance;
        self.positions_seen = 0;
        self.rls_steps = 0;
    }

    /// Commits one sample of every point's position (m); allocation-free.
    ///
    /// On error nothing changes.
    pub fn update(&mut self, positions: &[Vec3]) -> Result<(), PredictError> {
        if positions.len() != self.points.len() {
            return Err(PredictError::WrongPointCount {
                expected: self.points.len(),
                got: positions.len(),
            });
        }
        if let Some(i) = positions
            .iter()
            .position(|p| !p.iter().all(|x| x.is_finite()))
        {
            return Err(PredictError::NonFinite(i));
        }
        if self.positions_seen >= 3 {
            self.rls_step(positions);
        }
        self.shift_history(positions);
        Ok(())
    }

    /// One RLS step: every point and axis is a sample `(phi, y) = ((v_k, v_{k-1}), v_{k+1})`.
    fn rls_step(&mut self, positions: &[Vec3]) {
        let lambda = self.settings.forgetting;
        self.rls_matrix /= lambda;
        for (point, position) in self.points.iter_mut().zip(positions) {
            let new_velocity = (position - point.position) / self.settings.dt;
            let regressors = point.regressors();
            let mut normalised_error_sum = 0.0;
            for axis in 0..3 {
                let phi = regressors.row(axis).transpose();
                let p_phi = self.rls_matrix * phi;
                let denominator = 1.0 + phi.dot(&p_phi);
                let error = new_velocity[axis] - self.theta.dot(&phi);
                let gain = p_phi / denominator;
                self.theta += gain * error;
                self.rls_matrix -= gain * p_phi.transpose();
                normalised_error_sum += error * error / denominator;
            }
            point.error_sum = lambda * point.error_sum + normalised_error_sum;
            point.error_weight = lambda * point.error_weight + 3.0;
        }
        self.condition_rls_matrix();
        self.rls_steps += 1;
    }

    /// Keeps `P` symmetric and its eigenvalues at most `2 * initial_parameter_variance`: in a
    /// direction without excitation (a standing human, a constant velocity) forgetting alone
    /// would blow `P` up by `1 / lambda` per step (covariance wind-up). Only the offending
    /// eigenvalue is clamped, so the excited directions keep their information.
    fn condition_rls_matrix(&mut self) {
        let p = &mut self.rls_matrix;
        let off_diagonal = 0.5 * (p[(0, 1)] + p[(1, 0)]);
        p[(0, 1)] = off_diagonal;
        p[(1, 0)] = off_diagonal;
        let limit = 2.0 * self.settings.initial_parameter_variance;
        let eigen = p.symmetric_eigen();
        if eigen.eigenvalues.max() > limit {
            let clamped = eigen.eigenvalues.map(|e| e.clamp(0.0, limit));
            *p = eigen.eigenvectors
                * Matrix2::from_diagonal(&clamped)
                * eigen.eigenvectors.transpose();
        }
    }

    fn shift_history(&mut self, positions: &[Vec3]) {
        let dt = self.settings.dt;
        let have_previous = self.positions_seen >= 1;
        for (point, position) in self.points.iter_mut().zip(positions) {
            if have_previous {
                point.previous_velocity = point.velocity;
                point.velocity = (position - point.position) / dt;
            }
            point.position = *position;
        }
        self.positions_seen = self.positions_seen.saturating_add(1);
    }

    /// Whether the identified model (not the fallback) produces the predictions.
    pub fn is_model_ready(&self) -> bool {
        self.rls_steps >= u64::from(self.settings.warmup_steps.max(1))
    }

    /// Predicted velocity of point `i` over the coming sample interval, m/s (panics if `i` is
    /// out of range).
    pub fn velocity(&self, i: usize) -> Vec3 {
        let point = &self.points[i];
        if self.is_model_ready() {
            point.regressors() * self.theta
        } else if self.positions_seen >= 2 {
            point.velocity
        } else {
            Vec3::zeros()
        }
    }

    /// Covariance of [`Self::velocity`], (m/s)^2.
    pub fn velocity_covariance(&self, i: usize) -> Matrix3<f64> {
        let point = &self.points[i];
        if !self.is_model_ready() {
            return Matrix3::identity() * self.settings.fallback_speed.powi(2);
        }
        let phi = point.regressors();
        let shared = phi * self.rls_matrix * phi.transpose();
        (Matrix3::identity() + shared) * point.residual_variance()
    }

    /// Scale `s` of the ellipsoid `(v - v_hat)^T Sigma^-1 (v - v_hat) <= s^2` that holds
    /// `1 - epsilon` of a 3-D Gaussian's mass (`sqrt` of the chi-square quantile, 3 dof).
    pub fn confidence_scale(epsilon: f64) -> f64 {
        chi_square_quantile(1.0 - epsilon, VELOCITY_DOF).sqrt()
    }

    /// Largest `a^T v` over the `1 - epsilon` confidence ellipsoid of point `i`'s velocity:
    /// `a^T v_hat + s sqrt(a^T Sigma a)` (units of `a` times m/s).
    pub fn worst_case_linear(&self, i: usize, a: &Vec3, epsilon: f64) -> f64 {
        self.worst_case_linear_scaled(i, a, Self::confidence_scale(epsilon))
    }

    /// [`Self::worst_case_linear`] with a precomputed [`Self::confidence_scale`] (saves the
    /// quantile bisection in a per-point loop).
    pub fn worst_case_linear_scaled(&self, i: usize, a: &Vec3, scale: f64) -> f64 {
        let spread = a.dot(&(self.velocity_covariance(i) * a)).max(0.0).sqrt();
        a.dot(&self.velocity(i)) + scale * spread
    }

    /// Identified parameters `theta = (theta_1, theta_2)`.
    pub fn parameters(&self) -> Vector2<f64> {
        self.theta
    }

    /// RLS matrix `P` (parameter covariance divided by the noise variance).
    pub fn parameter_matrix(&self) -> Matrix2<f64> {
        self.rls_matrix
    }

    /// Estimated per-axis noise variance of point `i`'s velocity model, (m/s)^2.
    pub fn residual_variance(&self, i: usize) -> f64 {
        self.points[i].residual_variance()
    }

    /// RLS steps made since construction or reset.
    pub fn rls_steps(&self) -> u64 {
        self.rls_steps
    }
}
