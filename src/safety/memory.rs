//! What the controller carries from one sample to the next: the predictor feed and the human
//! history. Nothing else in a step outlives it (the pair search's hints only save work), and
//! this is what the FMU state saves.

use serde::{Deserialize, Serialize};

use crate::geometry::{CapsuleMotion, Vec3};
use crate::predict::{HumanPredictor, PredictorSettings};

use super::human_history::HumanHistory;
use super::io::ControllerInputs;
use super::predictor_feed::PredictorFeed;
use super::ControllerError;

/// The state that evolves between samples.
#[derive(Clone, Serialize, Deserialize)]
pub(super) struct Memory {
    /// The online predictor, fed only while its estimate is used.
    pub predictor: PredictorFeed,
    /// Human endpoint velocities and accelerations between committed samples.
    pub human_history: HumanHistory,
    /// Human endpoints in predictor order (`a`, `b` of each capsule), m: a commit's scratch.
    #[serde(skip)]
    positions: Vec<Vec3>,
}

impl Memory {
    /// A fresh memory for `n_human` capsules, the predictor sampled every `dt` (s).
    pub fn new(n_human: usize, dt: f64) -> Result<Self, ControllerError> {
        Ok(Self {
            predictor: fresh_predictor(n_human, dt)?,
            human_history: HumanHistory::new(n_human),
            positions: vec![Vec3::zeros(); 2 * n_human],
        })
    }

    /// How many human capsules this memory tracks.
    pub fn capsule_count(&self) -> usize {
        self.human_history.capsule_count()
    }

    /// A new predictor for a sample of `dt` (s), the history kept.
    pub fn resample(&mut self, dt: f64) -> Result<(), ControllerError> {
        self.predictor = fresh_predictor(self.capsule_count(), dt)?;
        Ok(())
    }

    /// Forget the motion history (back to the state after construction).
    pub fn forget(&mut self) {
        self.predictor.reset();
        self.human_history = HumanHistory::new(self.capsule_count());
    }

    /// Commit a sample of valid `inputs`: the human positions to the predictor (into the
    /// ring unless the estimate is `used`), the velocities of the step's human capsules
    /// `human` to the history, the sample `dt` (s) after the last.
    #[inline]
    pub fn commit(
        &mut self,
        inputs: &ControllerInputs,
        human: &[CapsuleMotion],
        used: bool,
        dt: f64,
    ) {
        let fill = |positions: &mut [Vec3]| {
            for (ends, h) in positions.chunks_exact_mut(2).zip(&inputs.human) {
                (ends[0], ends[1]) = (h.a, h.b);
            }
        };
        self.predictor.commit_with(used, &mut self.positions, fill);
        self.human_history.record(human, dt);
    }

    /// As JSON bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        serde_json::to_vec(self).expect("controller state serializes")
    }

    /// Read what [`Memory::to_bytes`] wrote for `n_human` capsules.
    pub fn from_bytes(bytes: &[u8], n_human: usize) -> Result<Self, ControllerError> {
        let state: Memory =
            serde_json::from_slice(bytes).map_err(|e| ControllerError::State(e.to_string()))?;
        if state.human_history.capsule_count() != n_human || !state.predictor.fits(2 * n_human) {
            return Err(ControllerError::State(
                "saved human history has the wrong size".into(),
            ));
        }
        Ok(Self {
            human_history: state.human_history.restored(),
            positions: vec![Vec3::zeros(); 2 * n_human],
            ..state
        })
    }
}

/// A predictor of the `2 n_human` capsule endpoints sampled every `dt` (s).
fn fresh_predictor(n_human: usize, dt: f64) -> Result<PredictorFeed, ControllerError> {
    let settings = PredictorSettings::default().dt(dt);
    HumanPredictor::new(2 * n_human, settings)
        .map(PredictorFeed::new)
        .map_err(|e| ControllerError::Predictor(e.to_string()))
}
