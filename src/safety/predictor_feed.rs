//! The online predictor, fed only while its estimate is used (`velocity_source` 2).
//!
//! While the measured velocities are used, a committed sample costs a copy into a ring of the
//! last [`PENDING_SAMPLES`] samples instead of an RLS update. When the estimate is needed again
//! the predictor catches up by replaying the ring: if nothing was dropped, it ends exactly where
//! a predictor that ran all along would be; otherwise it restarts from the held samples, i.e. it
//! is the predictor started [`PENDING_SAMPLES`] samples before the switch (with forgetting 0.98
//! the older samples would have weighed at most `0.98^100`, 13%, of the fit).

use serde::{Deserialize, Serialize};

use crate::geometry::Vec3;
use crate::predict::HumanPredictor;

/// Samples held while the estimate is unused (5 s at the m16ib's 20 Hz).
pub const PENDING_SAMPLES: usize = 100;

/// The predictor and the samples it has not seen yet.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct PredictorFeed {
    predictor: HumanPredictor,
    /// Ring of held samples, `PENDING_SAMPLES` slots of one position per tracked point.
    pending: Vec<Vec3>,
    /// Slot of the oldest held sample.
    oldest: usize,
    /// How many samples are held.
    held: usize,
    /// Samples were dropped since the predictor last caught up.
    dropped: bool,
}

impl PredictorFeed {
    /// Feeds `predictor`, with room for [`PENDING_SAMPLES`] held samples.
    pub fn new(predictor: HumanPredictor) -> Self {
        let points = predictor.n_points();
        Self {
            predictor,
            pending: vec![Vec3::zeros(); PENDING_SAMPLES * points],
            oldest: 0,
            held: 0,
            dropped: false,
        }
    }

    /// The predictor as of the last catch-up (call [`Self::catch_up`] before reading it).
    pub fn predictor(&self) -> &HumanPredictor {
        &self.predictor
    }

    /// Commit one sample of every point (m), the positions `fill` writes: into the predictor
    /// when its estimate is `used` (through `scratch`, one slot per point), else straight into
    /// the ring, dropping the oldest held sample when full.
    pub fn commit_with(
        &mut self,
        used: bool,
        scratch: &mut [Vec3],
        fill: impl FnOnce(&mut [Vec3]),
    ) {
        if used {
            fill(scratch);
            self.catch_up();
            // A rejected sample only means a gap in the history; the step itself stays valid.
            let _ = self.predictor.update(scratch);
        } else {
            self.hold_with(fill);
        }
    }

    /// Hold the sample `fill` writes into the next ring slot, dropping the oldest when full.
    fn hold_with(&mut self, fill: impl FnOnce(&mut [Vec3])) {
        let points = self.predictor.n_points();
        if self.held == PENDING_SAMPLES {
            self.oldest = (self.oldest + 1) % PENDING_SAMPLES;
            self.held -= 1;
            self.dropped = true;
        }
        let slot = (self.oldest + self.held) % PENDING_SAMPLES;
        fill(&mut self.pending[slot * points..(slot + 1) * points]);
        self.held += 1;
    }

    /// Replay the held samples into the predictor (restarting it first if some were dropped).
    pub fn catch_up(&mut self) {
        if self.dropped {
            self.predictor.reset();
            self.dropped = false;
        }
        let points = self.predictor.n_points();
        for k in 0..self.held {
            let slot = (self.oldest + k) % PENDING_SAMPLES;
            let _ = self
                .predictor
                .update(&self.pending[slot * points..(slot + 1) * points]);
        }
        self.oldest = 0;
        self.held = 0;
    }

    /// Forget everything: the predictor back to its initial state, nothing held.
    pub fn reset(&mut self) {
        self.predictor.reset();
        self.oldest = 0;
        self.held = 0;
        self.dropped = false;
    }

    /// Whether this feed fits `points` tracked points (for restoring a saved state).
    pub fn fits(&self, points: usize) -> bool {
        self.predictor.n_points() == points && self.pending.len() == PENDING_SAMPLES * points
    }
}
