//! A method's constraint rows of one step, sized once: the viability rows, then the method's
//! own, the closest pairs' kept where more qualify than the QP holds.

use super::super::qp::LinearConstraint;

/// A method's constraint rows of one step: the viability rows (torque input) first, then the
/// method's own, the closest pairs' where more would qualify than the QP holds. Sized once.
pub struct MethodRows {
    rows: Vec<LinearConstraint>,
    /// The method's candidate rows with their pair's distance, before the closest are kept.
    candidates: Vec<(f64, LinearConstraint)>,
    /// Most rows the QP holds.
    capacity: usize,
}

impl MethodRows {
    /// Room for `pairs` candidate rows and `capacity` rows in all.
    pub fn with_capacity(pairs: usize, capacity: usize) -> Self {
        Self {
            rows: Vec::with_capacity(capacity),
            candidates: Vec::with_capacity(pairs),
            capacity,
        }
    }

    /// The rows, viability rows first.
    pub fn rows(&self) -> &[LinearConstraint] {
        &self.rows
    }

    /// Start a step with `viability` rows and no candidate.
    pub(super) fn start(&mut self, viability: &[LinearConstraint]) {
        self.rows.clear();
        self.candidates.clear();
        let kept = viability.len().min(self.capacity);
        self.rows.extend_from_slice(&viability[..kept]);
    }

    /// A candidate row of a pair at distance `d` (m).
    pub(super) fn propose(&mut self, d: f64, row: LinearConstraint) {
        if self.candidates.len() < self.candidates.capacity() {
            self.candidates.push((d, row));
        }
    }

    /// Append the candidates, the closest pairs' first where the QP cannot hold them all.
    pub(super) fn commit(&mut self) {
        let room = self.capacity - self.rows.len();
        if self.candidates.len() > room {
            self.candidates
                .select_nth_unstable_by(room, |x, y| x.0.total_cmp(&y.0));
            self.candidates.truncate(room);
        }
        self.rows
            .extend(self.candidates.iter().map(|(_, row)| *row));
    }

    /// The index among the method's own rows of the closest pair's row, if any.
    pub(super) fn closest_own(&self) -> Option<usize> {
        (0..self.candidates.len())
            .min_by(|&x, &y| self.candidates[x].0.total_cmp(&self.candidates[y].0))
    }

    /// Keep the viability rows and the method's own row at `index` among them alone.
    pub(super) fn keep_only_own(&mut self, viability: usize, index: usize) {
        let row = self.rows[viability + index];
        self.rows.truncate(viability);
        self.rows.push(row);
    }
}
