//! Quintic Hermite splines: C2 interpolation from values, first and second derivatives.

/// Quintic Hermite basis at `tau` in [0, 1] and its first two derivatives in `tau`, for the
/// data (p0, h v0, h^2 a0, h^2 a1, h v1, p1).
pub fn hermite5(tau: f64) -> [[f64; 6]; 3] {
    let (t, t2, t3, t4, t5) = (tau, tau * tau, tau.powi(3), tau.powi(4), tau.powi(5));
    let value = [
        1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5,
        t - 6.0 * t3 + 8.0 * t4 - 3.0 * t5,
        0.5 * t2 - 1.5 * t3 + 1.5 * t4 - 0.5 * t5,
        0.5 * t3 - t4 + 0.5 * t5,
        -4.0 * t3 + 7.0 * t4 - 3.0 * t5,
        10.0 * t3 - 15.0 * t4 + 6.0 * t5,
    ];
    let first = [
        -30.0 * t2 + 60.0 * t3 - 30.0 * t4,
        1.0 - 18.0 * t2 + 32.0 * t3 - 15.0 * t4,
        t - 4.5 * t2 + 6.0 * t3 - 2.5 * t4,
        1.5 * t2 - 4.0 * t3 + 2.5 * t4,
        -12.0 * t2 + 28.0 * t3 - 15.0 * t4,
        30.0 * t2 - 60.0 * t3 + 30.0 * t4,
    ];
    let second = [
        -60.0 * t + 180.0 * t2 - 120.0 * t3,
        -36.0 * t + 96.0 * t2 - 60.0 * t3,
        1.0 - 9.0 * t + 18.0 * t2 - 10.0 * t3,
        3.0 * t - 12.0 * t2 + 10.0 * t3,
        -24.0 * t + 84.0 * t2 - 60.0 * t3,
        60.0 * t - 180.0 * t2 + 120.0 * t3,
    ];
    [value, first, second]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The basis reproduces every quintic exactly; checked against the polynomial itself.
    #[test]
    fn basis_interpolates_quintics_and_their_derivatives() {
        let coefficients = [0.3, -1.2, 0.7, 2.0, -0.5, 0.9];
        let p = |t: f64, order: usize| -> f64 {
            (order..6)
                .map(|k| {
                    let falling: f64 = (0..order).map(|m| (k - m) as f64).product();
                    coefficients[k] * falling * t.powi((k - order) as i32)
                })
                .sum()
        };
        let data = [
            p(0.0, 0),
            p(0.0, 1),
            p(0.0, 2),
            p(1.0, 2),
            p(1.0, 1),
            p(1.0, 0),
        ];
        for step in 0..=20 {
            let tau = f64::from(step) / 20.0;
            let weights = hermite5(tau);
            for (order, w) in weights.iter().enumerate() {
                let value: f64 = w.iter().zip(data).map(|(w, d)| w * d).sum();
                assert!(
                    (value - p(tau, order)).abs() < 1e-12,
                    "tau {tau} order {order}"
                );
            }
        }
    }
}
