//! Tests of `rows`.

use super::*;
use crate::math::SplitMix64;

fn bits(v: &JointVector) -> [u64; MAX_DOF] {
    std::array::from_fn(|j| v[j].to_bits())
}

/// A random symmetric positive definite matrix in the leading `count x count` block
/// (`G G^T + eps I`, sometimes nearly singular), zero elsewhere.
fn spd(rng: &mut SplitMix64, count: usize) -> JointMatrix {
    let mut g = JointMatrix::zeros();
    for i in 0..count {
        for j in 0..count {
            g[(i, j)] = rng.uniform(-2.0, 2.0);
        }
    }
    let eps = if rng.next_u64().is_multiple_of(4) {
        1e-9
    } else {
        0.1
    };
    let mut m = g * g.transpose();
    for i in 0..count {
        m[(i, i)] += eps;
    }
    m
}

/// The leading-block factor answers, in the first `count` entries, exactly what nalgebra's
/// Cholesky of the identity-padded matrix answers (the order of operations is the same),
/// and refuses the same matrices (indefinite ones included).
#[test]
fn leading_cholesky_solves_bit_for_bit_like_the_padded_one() {
    let mut rng = SplitMix64::new(17);
    let (mut solved, mut refused) = (0, 0);
    for trial in 0..4000 {
        let count = 1 + trial % 6;
        let mut m = spd(&mut rng, count);
        if trial.is_multiple_of(7) {
            // Indefinite: a negative pivot somewhere.
            let k = (rng.next_u64() as usize) % count;
            m[(k, k)] = -m[(k, k)] - 0.5;
        }
        let mut padded = JointMatrix::identity();
        padded
            .view_mut((0, 0), (count, count))
            .copy_from(&m.view((0, 0), (count, count)));
        let reference = PaddedCholesky::new(padded);
        let leading = LeadingCholesky::new(m, count);
        assert_eq!(reference.is_some(), leading.is_some(), "trial {trial}");
        let (Some(reference), Some(leading)) = (reference, leading) else {
            refused += 1;
            continue;
        };
        let mut b = JointVector::zeros();
        for j in 0..count {
            b[j] = rng.uniform(-5.0, 5.0);
        }
        let (x, y) = (reference.solve(&b), leading.solve(&b));
        assert_eq!(bits(&x)[..count], bits(&y)[..count], "trial {trial}");
        solved += 1;
    }
    assert!(
        solved > 2000 && refused > 200,
        "{solved} solved, {refused} refused"
    );
}

/// The identity metric's solve is the Cholesky solve of the identity, bit for bit, and a
/// metric that is not the identity is still factored.
#[test]
fn identity_metric_solves_like_its_factor() {
    let mut rng = SplitMix64::new(3);
    let chol = PaddedCholesky::new(JointMatrix::identity()).unwrap();
    for n in 1..=MAX_DOF {
        let metric = Metric::factor(&JointMatrix::identity(), n).unwrap();
        assert!(metric.chol.is_none());
        for _ in 0..200 {
            let v = JointVector::from_fn(|j, _| if j < n { rng.uniform(-3.0, 3.0) } else { 0.0 });
            assert_eq!(bits(&metric.solve(&v)), bits(&chol.solve(&v)));
        }
    }
    let mut q = JointMatrix::identity();
    q[(0, 1)] = 0.25;
    q[(1, 0)] = 0.25;
    assert!(Metric::factor(&q, 2).unwrap().chol.is_some());
}

/// Loading rows again with other right-hand sides (what the relaxation ladder does) gives
/// the rows a fresh row set gives, bit for bit, and so does a changed `a` or `u_ref`.
#[test]
fn reloaded_rows_equal_freshly_loaded_ones() {
    let (n, max_rows) = (6, 12);
    let mut rng = SplitMix64::new(11);
    let mut reused = LoadedRows::new(n, max_rows);
    let random = |rng: &mut SplitMix64| {
        JointVector::from_fn(|j, _| if j < n { rng.uniform(-2.0, 2.0) } else { 0.0 })
    };
    let lo = JointVector::repeat(-1.0);
    let hi = JointVector::repeat(1.0);
    let mut u_ref = random(&mut rng);
    let mut rows: Vec<LinearConstraint> = (0..8)
        .map(|_| LinearConstraint::new(random(&mut rng), rng.uniform(-1.0, 1.0)))
        .collect();
    for round in 0..300 {
        match round % 5 {
            0 => u_ref = random(&mut rng),
            1 => {
                let k = (rng.next_u64() as usize) % rows.len();
                rows[k].a = random(&mut rng);
            }
            2 => rows.truncate(3 + (rng.next_u64() as usize) % 5),
            3 => {
                while rows.len() < 8 {
                    rows.push(LinearConstraint::new(random(&mut rng), 0.3));
                }
            }
            _ => {}
        }
        for row in rows.iter_mut() {
            row.b = rng.uniform(-1.0, 1.0);
        }
        let mut fresh = LoadedRows::new(n, max_rows);
        fresh.load(&u_ref, &rows, &lo, &hi, 1e-9).unwrap();
        reused.load(&u_ref, &rows, &lo, &hi, 1e-9).unwrap();
        for i in fresh.live_rows() {
            assert_eq!(bits(&fresh.dir[i]), bits(&reused.dir[i]), "round {round}");
            assert_eq!(fresh.rhs[i].to_bits(), reused.rhs[i].to_bits());
            assert_eq!(fresh.norm[i].to_bits(), reused.norm[i].to_bits());
        }
    }
}

/// A row that [`LoadedRows::clearly_holds`] skips has a computed violation at most `tol`,
/// over random loaded rows (entries over twelve decades, so rounding shows), `du` of
/// random lengths and tolerances; the test skips a good share of the rows (not vacuous)
/// and the bound is tight: rows just beyond `|du| + tol` along `du` are violated.
#[test]
fn a_row_that_clearly_holds_is_not_violated() {
    let mut rng = SplitMix64::new(41);
    let (n, max_rows) = (6, 16);
    let (mut skipped, mut checked) = (0, 0);
    for case in 0..4000 {
        let scale = 10f64.powf(rng.uniform(-6.0, 6.0));
        let random = |rng: &mut SplitMix64, m: f64| {
            JointVector::from_fn(|j, _| if j < n { rng.uniform(-m, m) } else { 0.0 })
        };
        let du = random(&mut rng, scale);
        let tol = if case % 3 == 0 { 0.0 } else { 1e-9 * scale };
        let rows: Vec<LinearConstraint> = (0..max_rows)
            .map(|_| {
                let magnitude = 10f64.powf(rng.uniform(-6.0, 6.0));
                let a = random(&mut rng, magnitude);
                LinearConstraint::new(a, rng.uniform(-3.0, 3.0) * scale * a.norm())
            })
            .collect();
        let (lo, hi) = (random(&mut rng, 2.0 * scale), random(&mut rng, 2.0 * scale));
        let (lo, hi) = (lo.inf(&hi), lo.sup(&hi));
        let mut set = LoadedRows::new(n, max_rows);
        set.load(&JointVector::zeros(), &rows, &lo, &hi, tol)
            .unwrap();
        let reach = LoadedRows::reach_of(&du, tol);
        for i in set.live_rows().filter(|&i| set.is_used(i)) {
            checked += 1;
            if set.clearly_holds(i, reach) {
                skipped += 1;
                assert!(set.violation(i, &du) <= tol, "case {case}, row {i}");
            }
        }
        // Along du itself a row with slack just below |du| + tol is violated beyond tol.
        let unit = du / du.norm();
        let mut along = LoadedRows::new(n, 1);
        let slack = du.norm() * (1.0 - 1e-6);
        let row = LinearConstraint::new(unit, slack);
        along
            .load(&JointVector::zeros(), &[row], &lo, &hi, tol)
            .unwrap();
        assert!(!along.clearly_holds(0, reach) && along.violation(0, &du) > 0.0);
    }
    assert!(
        skipped * 5 > checked,
        "only {skipped} of {checked} rows skipped"
    );
}
