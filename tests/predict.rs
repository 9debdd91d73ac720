//! The online human motion predictor against synthetic systems with known truth.

use corobot_safety::geometry::Vec3;
use corobot_safety::predict::{
    chi_square_cdf, chi_square_quantile, HumanPredictor, PredictError, PredictorSettings,
};
use nalgebra::Vector2;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, StandardNormal};

const DT: f64 = 0.05;
const TRUE_THETA: [f64; 2] = [1.6, -0.64];

/// Points whose velocity follows `v_{k+1} = 1.6 v_k - 0.64 v_{k-1} + w`, `w ~ N(0, sigma_i^2 I)`
/// (a damped second-order reaction), observed by position only.
struct LinearWalkers {
    position: Vec<Vec3>,
    velocity: Vec<Vec3>,
    previous_velocity: Vec<Vec3>,
    sigma: Vec<f64>,
    rng: StdRng,
}

impl LinearWalkers {
    fn new(n: usize, seed: u64) -> Self {
        let mut rng = StdRng::seed_from_u64(seed);
        let sigma = (0..n).map(|_| rng.gen_range(0.05..0.3)).collect();
        let position = (0..n)
            .map(|_| Vec3::from_fn(|_, _| rng.gen_range(-2.0..2.0)))
            .collect();
        Self {
            position,
            velocity: vec![Vec3::zeros(); n],
            previous_velocity: vec![Vec3::zeros(); n],
            sigma,
            rng,
        }
    }

    /// Noise-free one-step prediction of point i's next velocity (the conditional mean).
    fn conditional_mean(&self, i: usize) -> Vec3 {
        self.velocity[i] * TRUE_THETA[0] + self.previous_velocity[i] * TRUE_THETA[1]
    }

    fn step(&mut self) -> &[Vec3] {
        for i in 0..self.position.len() {
            let noise = Vec3::from_fn(|_, _| StandardNormal.sample(&mut self.rng)) * self.sigma[i];
            let next = self.conditional_mean(i) + noise;
            self.previous_velocity[i] = self.velocity[i];
            self.velocity[i] = next;
            self.position[i] += next * DT;
        }
        &self.position
    }
}

fn settings() -> PredictorSettings {
    PredictorSettings::default().dt(DT)
}

#[test]
fn identifies_the_true_parameters_and_the_error_shrinks() {
    let n = 20;
    let mut walkers = LinearWalkers::new(n, 1);
    // Start the predictor on stationary motion, not on walkers at rest.
    for _ in 0..200 {
        walkers.step();
    }
    let mut predictor = HumanPredictor::new(n, settings()).unwrap();
    let (mut early, mut late, mut constant_velocity) = (0.0, 0.0, 0.0);
    for k in 0..600 {
        predictor.update(walkers.step()).unwrap();
        if !predictor.is_model_ready() {
            continue;
        }
        // Error against the conditional mean, the best any predictor can do.
        let err: f64 = (0..n)
            .map(|i| (predictor.velocity(i) - walkers.conditional_mean(i)).norm_squared())
            .sum();
        if predictor.rls_steps() <= 7 {
            early += err;
        } else if k >= 500 {
            late += err;
            constant_velocity += (0..n)
                .map(|i| (walkers.velocity[i] - walkers.conditional_mean(i)).norm_squared())
                .sum::<f64>();
        }
    }
    let theta = predictor.parameters();
    let truth = Vector2::from(TRUE_THETA);
    let (early, late, constant_velocity) = (early / 5.0, late / 100.0, constant_velocity / 100.0);
    eprintln!(
        "theta {:?}, mean squared error early {early}, late {late}, const. v {constant_velocity}",
        theta.as_slice()
    );
    assert!((theta - truth).norm() < 0.05, "theta {theta} vs {truth}");
    assert!(
        late < 0.5 * early,
        "mean squared error early {early}, late {late}"
    );
    assert!(
        late < 0.01 * constant_velocity,
        "no better than constant velocity: {late}"
    );
    // The noise estimate of each point approaches its true variance.
    for i in 0..n {
        let ratio = predictor.residual_variance(i) / walkers.sigma[i].powi(2);
        assert!(
            (0.5..2.0).contains(&ratio),
            "point {i}: variance ratio {ratio}"
        );
    }
}

#[test]
fn confidence_set_covers_the_true_velocity_at_the_stated_rate() {
    let n = 20;
    let epsilon = 0.05;
    let scale = HumanPredictor::confidence_scale(epsilon);
    let mut walkers = LinearWalkers::new(n, 2);
    let mut predictor = HumanPredictor::new(n, settings()).unwrap();
    let (mut inside, mut total) = (0usize, 0usize);
    let mut worst_case_holds = 0usize;
    let direction = Vec3::new(0.6, -0.8, 0.0);
    for k in 0..1300 {
        let predictions: Vec<_> = (0..n)
            .map(|i| {
                let worst = predictor.worst_case_linear(i, &direction, epsilon);
                (
                    predictor.velocity(i),
                    predictor.velocity_covariance(i),
                    worst,
                )
            })
            .collect();
        predictor.update(walkers.step()).unwrap();
        if k < 300 {
            continue;
        }
        for (i, (mean, cov, worst)) in predictions.iter().enumerate() {
            let d = walkers.velocity[i] - mean;
            let mahalanobis = d.dot(&(cov.try_inverse().unwrap() * d));
            inside += usize::from(mahalanobis <= scale * scale);
            worst_case_holds += usize::from(direction.dot(&walkers.velocity[i]) <= *worst);
            total += 1;
        }
    }
    let coverage = inside as f64 / total as f64;
    eprintln!("coverage {coverage} over {total} predictions (epsilon {epsilon})");
    assert!(
        (coverage - 0.95).abs() <= 0.02,
        "coverage {coverage} over {total}"
    );
    // The bound in one direction holds at least as often as the whole ellipsoid.
    assert!(worst_case_holds >= inside);
}

#[test]
fn constant_velocity_walker_is_predicted_exactly() {
    let v = Vec3::new(0.8, -0.3, 0.05);
    let start = Vec3::new(-1.0, 2.0, 1.2);
    let mut predictor = HumanPredictor::new(2, settings()).unwrap();
    for k in 0..40 {
        let p = start + v * (k as f64 * DT);
        predictor.update(&[p, p * 0.5]).unwrap();
        if predictor.is_model_ready() {
            assert!((predictor.velocity(0) - v).norm() < 1e-12);
            assert!((predictor.velocity(1) - v * 0.5).norm() < 1e-12);
            assert!(predictor.velocity_covariance(0).norm() < 1e-20);
        }
    }
    assert!(predictor.is_model_ready());
}

#[test]
fn constant_velocity_is_learned_from_a_wrong_initial_model() {
    let v = Vec3::new(1.1, 0.4, -0.2);
    let s = settings().initial_parameters([0.0, 0.0]);
    let mut predictor = HumanPredictor::new(1, s).unwrap();
    let mut errors = Vec::new();
    for k in 0..400 {
        predictor.update(&[v * (k as f64 * DT)]).unwrap();
        errors.push((predictor.velocity(0) - v).norm());
    }
    let theta = predictor.parameters();
    // Constant velocity only identifies theta_1 + theta_2 = 1. The prior's weight decays like
    // lambda^k, so the error does too: 0.98^400 ~ 3e-4 on top of the prior/data ratio ~ 1e-4.
    assert!((theta[0] + theta[1] - 1.0).abs() < 1e-6, "theta {theta}");
    assert!(errors[10] > errors[100] && errors[100] > errors[399]);
    assert!(errors[399] < 1e-6 * v.norm(), "final error {}", errors[399]);
}

#[test]
fn falls_back_to_finite_differences_with_large_covariance() {
    let s = settings().fallback_speed(2.0).warmup_steps(3);
    let mut predictor = HumanPredictor::new(1, s).unwrap();
    let fallback = nalgebra::Matrix3::identity() * 4.0;
    assert_eq!(predictor.velocity(0), Vec3::zeros());
    assert_eq!(predictor.velocity_covariance(0), fallback);
    let accel = Vec3::new(0.0, 0.0, 2.0);
    let position = |k: usize| accel * (0.5 * (k as f64 * DT).powi(2));
    for k in 0..5 {
        predictor.update(&[position(k)]).unwrap();
        assert!(!predictor.is_model_ready());
        let expected = if k == 0 {
            Vec3::zeros()
        } else {
            (position(k) - position(k - 1)) / DT
        };
        assert!((predictor.velocity(0) - expected).norm() < 1e-12);
        assert_eq!(predictor.velocity_covariance(0), fallback);
    }
    // The 4th, 5th and 6th positions give the three RLS steps of the warm-up (a sample needs
    // three velocities, i.e. four positions).
    predictor.update(&[position(5)]).unwrap();
    assert!(predictor.is_model_ready());
    assert_eq!(predictor.rls_steps(), 3);
}

#[test]
fn chi_square_quantiles_match_tables() {
    // Standard table values (3 dof: 7.8147, 11.3449; 1 dof: 3.8415; 6 dof: 12.5916).
    for (p, dof, table) in [
        (0.95, 3, 7.8147),
        (0.99, 3, 11.3449),
        (0.95, 1, 3.8415),
        (0.95, 6, 12.5916),
    ] {
        let x = chi_square_quantile(p, dof);
        assert!(
            (x - table).abs() < 6e-5,
            "quantile({p}, {dof}) = {x}, table {table}"
        );
    }
    assert!((HumanPredictor::confidence_scale(0.05) - 7.8147f64.sqrt()).abs() < 1e-5);
    // 2 dof has the closed form F(x) = 1 - exp(-x / 2).
    for x in [0.01, 0.5, 2.0, 5.99, 20.0, 60.0] {
        assert!((chi_square_cdf(x, 2) - (1.0 - (-x / 2.0f64).exp())).abs() < 1e-13);
    }
    for p in [0.5, 0.9, 0.999] {
        assert!((chi_square_quantile(p, 2) + 2.0 * (1.0 - p).ln()).abs() < 1e-9);
    }
    assert_eq!(chi_square_quantile(0.0, 3), 0.0);
    assert_eq!(chi_square_quantile(1.0, 3), f64::INFINITY);
}

/// `n` walkers of `seed` and a predictor that has seen their first `steps` samples.
fn walked_predictor(n: usize, seed: u64, steps: usize) -> (LinearWalkers, HumanPredictor) {
    let mut walkers = LinearWalkers::new(n, seed);
    let mut predictor = HumanPredictor::new(n, settings()).unwrap();
    for _ in 0..steps {
        predictor.update(walkers.step()).unwrap();
    }
    (walkers, predictor)
}

#[test]
fn worst_case_linear_is_the_maximum_over_the_ellipsoid_surface() {
    let n = 3;
    let (_, predictor) = walked_predictor(n, 4, 50);
    let mut rng = StdRng::seed_from_u64(9);
    let sphere = fibonacci_sphere(20_000);
    for epsilon in [0.05, 0.01] {
        let scale = HumanPredictor::confidence_scale(epsilon);
        for i in 0..n {
            let mean = predictor.velocity(i);
            let chol = predictor.velocity_covariance(i).cholesky().unwrap();
            let a = Vec3::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0), 0.3);
            let brute = sphere
                .iter()
                .map(|u| a.dot(&(mean + chol.l() * u * scale)))
                .fold(f64::NEG_INFINITY, f64::max);
            let closed = predictor.worst_case_linear(i, &a, epsilon);
            let magnitude = a.dot(&mean).abs() + (closed - a.dot(&mean)).abs();
            assert!(
                brute <= closed + 1e-12 * magnitude,
                "sampled {brute} above {closed}"
            );
            assert!(
                closed - brute <= 1e-3 * magnitude,
                "sampled {brute} vs {closed}"
            );
        }
    }
}

fn fibonacci_sphere(count: usize) -> Vec<Vec3> {
    let golden = std::f64::consts::PI * (3.0 - 5.0f64.sqrt());
    (0..count)
        .map(|k| {
            let z = 1.0 - 2.0 * (k as f64 + 0.5) / count as f64;
            let r = (1.0 - z * z).sqrt();
            let angle = golden * k as f64;
            Vec3::new(r * angle.cos(), r * angle.sin(), z)
        })
        .collect()
}

#[test]
fn serialized_state_continues_identically() {
    let n = 4;
    let (mut walkers, mut original) = walked_predictor(n, 5, 30);
    let json = serde_json::to_string(&original).unwrap();
    let mut restored: HumanPredictor = serde_json::from_str(&json).unwrap();
    assert_eq!(restored, original);
    for _ in 0..30 {
        let positions = walkers.step().to_vec();
        original.update(&positions).unwrap();
        restored.update(&positions).unwrap();
        for i in 0..n {
            assert_eq!(restored.velocity(i), original.velocity(i));
            assert_eq!(
                restored.velocity_covariance(i),
                original.velocity_covariance(i)
            );
        }
    }
}

#[test]
fn reset_behaves_like_a_fresh_predictor() {
    let n = 3;
    let (mut walkers, mut used) = walked_predictor(n, 6, 40);
    used.reset();
    let mut fresh = HumanPredictor::new(n, settings()).unwrap();
    assert_eq!(used, fresh);
    for _ in 0..10 {
        let positions = walkers.step().to_vec();
        used.update(&positions).unwrap();
        fresh.update(&positions).unwrap();
    }
    assert_eq!(used, fresh);
}

#[test]
fn bad_input_is_rejected_and_changes_nothing() {
    let mut predictor = HumanPredictor::new(2, settings()).unwrap();
    predictor.update(&[Vec3::zeros(), Vec3::x()]).unwrap();
    let before = predictor.clone();
    assert_eq!(
        predictor.update(&[Vec3::zeros()]),
        Err(PredictError::WrongPointCount {
            expected: 2,
            got: 1
        })
    );
    let nan = Vec3::new(0.0, f64::NAN, 0.0);
    assert_eq!(
        predictor.update(&[Vec3::zeros(), nan]),
        Err(PredictError::NonFinite(1))
    );
    assert_eq!(predictor, before);
    assert_eq!(
        HumanPredictor::new(0, settings()).unwrap_err(),
        PredictError::NoPoints
    );
    for bad in [
        settings().forgetting(0.0),
        settings().forgetting(1.5),
        settings().dt(-1.0),
    ] {
        assert!(matches!(
            HumanPredictor::new(1, bad),
            Err(PredictError::InvalidSettings(_))
        ));
    }
}

#[test]
fn standing_human_does_not_wind_up_the_rls_matrix() {
    let mut predictor = HumanPredictor::new(1, settings()).unwrap();
    for _ in 0..2000 {
        predictor.update(&[Vec3::new(1.0, 1.0, 0.0)]).unwrap();
    }
    let p = predictor.parameter_matrix();
    assert!(p.iter().all(|x| x.is_finite()));
    assert!(
        p.symmetric_eigen().eigenvalues.max() <= 200.0 + 1e-9,
        "P = {p}"
    );
    assert_eq!(predictor.velocity(0), Vec3::zeros());
}
