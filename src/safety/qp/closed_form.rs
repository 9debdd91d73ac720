//! One active constraint: the exact Q-metric projection onto its half-space.

use super::rows::{LoadedRows, Metric};
use crate::robot::JointVector;

/// Violated row with the largest Q-metric distance from `u_ref` (`du = 0`), or `None` when
/// `u_ref` is feasible to `tol`.
///
/// If a single constraint is active at the optimum it must be this one: the projection onto
/// the feasible set is at least as far as the projection onto every violated half-space.
pub(super) fn farthest_violated_row(rows: &LoadedRows, metric: &Metric, tol: f64) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for i in rows.live_rows() {
        let violation = -rows.rhs[i];
        if !rows.is_used(i) || violation <= tol {
            continue;
        }
        let gain = rows.dir[i].dot(&metric.solve(&rows.dir[i]));
        let distance = violation / gain.sqrt();
        if best.is_none_or(|(_, d)| distance > d) {
            best = Some((i, distance));
        }
    }
    best.map(|(i, _)| i)
}

/// Projection onto row `i` alone; accepted only if every other row holds (then it is the KKT
/// point: stationarity by construction, positive multiplier, others inactive). Writes the
/// multipliers on success.
pub(super) fn project_onto_row(
    rows: &mut LoadedRows,
    metric: &Metric,
    i: usize,
    tol: f64,
) -> Option<JointVector> {
    let w = metric.solve(&rows.dir[i]);
    let gain = rows.dir[i].dot(&w);
    let rhs = rows.rhs[i];
    let du = w * (rhs / gain);
    let reach = LoadedRows::reach_of(&du, tol);
    let feasible = rows
        .live_rows()
        .all(|k| k == i || rows.clearly_holds(k, reach) || rows.violation(k, &du) <= tol);
    if !feasible {
        return None;
    }
    rows.clear_multipliers();
    rows.multiplier[i] = -rhs / gain;
    Some(du)
}
