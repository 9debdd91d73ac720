//! Chi-square distribution function and quantile (for confidence ellipsoids of Gaussian
//! predictions), through the regularized lower incomplete gamma function.

/// Relative accuracy of the series and continued fraction.
const SERIES_EPS: f64 = 1e-16;

/// Iteration cap of the series and continued fraction (converge in far fewer for dof <= 100).
const SERIES_MAX_TERMS: usize = 1000;

/// Natural log of the gamma function for `x > 0` (Lanczos, g = 7, 9 terms; ~1e-15 relative).
pub fn ln_gamma(x: f64) -> f64 {
    const COEFFICIENTS: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection keeps the Lanczos sum in its accurate range.
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let t = x + 7.5;
    let sum = COEFFICIENTS
        .iter()
        .enumerate()
        .skip(1)
        .fold(COEFFICIENTS[0], |acc, (i, c)| acc + c / (x + i as f64));
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + sum.ln()
}

/// Regularized lower incomplete gamma function `P(a, x)` for `a > 0`, `x >= 0`.
pub fn regularized_gamma_lower(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x == f64::INFINITY {
        return 1.0;
    }
    let log_prefactor = -x + a * x.ln() - ln_gamma(a);
    if x < a + 1.0 {
        gamma_series(a, x) * log_prefactor.exp()
    } else {
        1.0 - gamma_continued_fraction(a, x) * log_prefactor.exp()
    }
}

/// `sum_n x^n / (a (a+1) ... (a+n))`, converging fast for `x < a + 1`.
fn gamma_series(a: f64, x: f64) -> f64 {
    let mut term = 1.0 / a;
    let mut sum = term;
    for n in 1..SERIES_MAX_TERMS {
        term *= x / (a + n as f64);
        sum += term;
        if term.abs() < sum.abs() * SERIES_EPS {
            break;
        }
    }
    sum
}

/// Continued fraction of the upper function (modified Lentz), for `x >= a + 1`.
fn gamma_continued_fraction(a: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let mut b = x + 1.0 - a;
    let mut c = 1.0 / TINY;
    let mut d = 1.0 / b;
    let mut h = d;
    for i in 1..SERIES_MAX_TERMS {
        let an = -(i as f64) * (i as f64 - a);
        b += 2.0;
        d = an * d + b;
        if d.abs() < TINY {
            d = TINY;
        }
        c = b + an / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let delta = d * c;
        h *= delta;
        if (delta - 1.0).abs() < SERIES_EPS {
            break;
        }
    }
    h
}

/// Chi-square distribution function with `dof` degrees of freedom at `x`.
pub fn chi_square_cdf(x: f64, dof: u32) -> f64 {
    regularized_gamma_lower(0.5 * dof as f64, 0.5 * x)
}

/// The `x` with `chi_square_cdf(x, dof) = p`, by bisection (absolute accuracy ~1e-12 x).
///
/// `p <= 0` gives 0, `p >= 1` gives infinity, NaN gives NaN.
pub fn chi_square_quantile(p: f64, dof: u32) -> f64 {
    if p.is_nan() {
        return f64::NAN;
    }
    if p <= 0.0 {
        return 0.0;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    let mut high = dof.max(1) as f64;
    while chi_square_cdf(high, dof) < p {
        high *= 2.0;
    }
    let mut low = 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (low + high);
        if chi_square_cdf(mid, dof) < p {
            low = mid;
        } else {
            high = mid;
        }
        if high - low <= 1e-13 * high {
            break;
        }
    }
    0.5 * (low + high)
}
