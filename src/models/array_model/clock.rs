//! The input clock `sample` of a safety controller whose importer uses event mode: when its
//! outputs are computed, when they are held and when the sample is committed.

use serde::{Deserialize, Serialize};

use crate::models::array_table::{scalar_type_of, ArrayTable};
use crate::models::state::{f64_bits, from_bytes, to_bytes, vec_f64_bits};
use crate::models::variables::ScalarType;
use crate::models::{FmuModel, ModelError};

/// What `fmi3DoStep` does with the model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Commit {
    /// No clock in use: commit the sample and advance by the communication step.
    Step,
    /// A tick since the last step: commit it, advancing by the clock's interval from its time.
    Tick {
        /// Time of the tick (s).
        time: f64,
        /// The clock's interval (s).
        interval: f64,
    },
    /// A clocked model between ticks: only time passes.
    None,
}

/// The clock's state and the outputs it holds between ticks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct SampleClock {
    /// The instance's time (s), as the steps advanced it.
    #[serde(with = "f64_bits")]
    time: f64,
    /// Whether the importer uses event mode and the model has the clock.
    clocked: bool,
    /// In event mode, and `sample` ticked in it.
    active: bool,
    /// The last tick not yet committed: its time and interval (s).
    pending: Option<(u64, u64)>,
    /// Whether the interval was reported since initialization.
    interval_reported: bool,
    /// Whether initialization is over (the interval is known).
    started: bool,
    /// The model's `dt` (Real value reference), the clock's interval.
    dt_vr: Option<u32>,
    /// Outputs as the last tick left them, by the model's value reference.
    #[serde(with = "vec_f64_bits")]
    reals: Vec<f64>,
    integers: Vec<i32>,
    booleans: Vec<bool>,
}

impl SampleClock {
    /// A stopped clock sized for `model`'s outputs.
    pub fn new(model: &dyn FmuModel) -> SampleClock {
        let count = |ty: ScalarType| {
            model
                .variables()
                .iter()
                .filter(|v| v.scalar_type() == ty)
                .count()
        };
        let dt_vr = model
            .variables()
            .iter()
            .find(|v| v.name == "dt" && v.scalar_type() == ScalarType::Real)
            .map(|v| v.value_reference);
        SampleClock {
            time: 0.0,
            clocked: false,
            active: false,
            pending: None,
            interval_reported: false,
            started: false,
            dt_vr,
            reals: vec![0.0; count(ScalarType::Real)],
            integers: vec![0; count(ScalarType::Integer)],
            booleans: vec![false; count(ScalarType::Boolean)],
        }
    }

    /// Initialization is over at `start_time`; `clocked` when ticks decide the samples.
    pub fn start(&mut self, start_time: f64, clocked: bool) {
        self.time = start_time;
        self.clocked = clocked && self.dt_vr.is_some();
        self.started = true;
        self.active = false;
    }

    /// The instance time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Whether clocked outputs are read from the hold rather than computed.
    pub fn holds(&self) -> bool {
        self.clocked && !self.active
    }

    /// Whether `sample` ticked in the current event.
    pub fn active(&self) -> bool {
        self.active
    }

    /// A new event mode: no tick yet.
    pub fn enter_event_mode(&mut self) {
        self.active = false;
    }

    /// Back to step mode: the tick is over.
    pub fn leave_event_mode(&mut self) {
        self.active = false;
    }

    /// `sample` ticks now; the outputs follow the inputs until step mode.
    pub fn tick(&mut self, interval: f64) {
        self.active = true;
        self.pending = Some((self.time.to_bits(), interval.to_bits()));
    }

    /// The interval (s): the model's `dt`.
    pub fn interval(&self, model: &mut dyn FmuModel) -> Result<f64, ModelError> {
        let vr = self
            .dt_vr
            .ok_or_else(|| ModelError::Config("this model has no clock".into()))?;
        model.get_real(vr)
    }

    /// The interval qualifier of `fmi3GetIntervalDecimal`: changed once after initialization.
    pub fn report_interval(&mut self) -> i32 {
        match (self.started, self.interval_reported) {
            (false, _) => 0,
            (true, false) => {
                self.interval_reported = true;
                2
            }
            (true, true) => 1,
        }
    }

    /// What the next step does with the model; a tick is committed once.
    pub fn commit_due(&mut self) -> Commit {
        if !self.clocked {
            return Commit::Step;
        }
        match self.pending.take() {
            Some((time, interval)) => Commit::Tick {
                time: f64::from_bits(time),
                interval: f64::from_bits(interval),
            },
            None => Commit::None,
        }
    }

    /// The step ended at `time` (s).
    pub fn advance(&mut self, time: f64) {
        self.time = time;
    }

    /// Keep the clocked outputs as they are now.
    pub fn hold(&mut self, model: &mut dyn FmuModel, table: &ArrayTable) -> Result<(), ModelError> {
        for variable in table.variables().iter().filter(|v| v.clocked) {
            for &e in &variable.elements {
                match scalar_type_of(variable.ty) {
                    Some(ScalarType::Real) => self.reals[e as usize] = model.get_real(e)?,
                    Some(ScalarType::Integer) => {
                        self.integers[e as usize] = model.get_integer(e)?
                    }
                    Some(ScalarType::Boolean) => {
                        self.booleans[e as usize] = model.get_boolean(e)?
                    }
                    Some(ScalarType::String) | None => {}
                }
            }
        }
        Ok(())
    }

    /// A held Real output.
    pub fn held_real(&self, vr: u32) -> f64 {
        self.reals[vr as usize]
    }

    /// A held Integer output.
    pub fn held_integer(&self, vr: u32) -> i32 {
        self.integers[vr as usize]
    }

    /// A held Boolean output.
    pub fn held_boolean(&self, vr: u32) -> bool {
        self.booleans[vr as usize]
    }
}

impl SampleClock {
    /// The clock as bytes: their length (u64, little endian), then the bytes.
    pub fn save(&self) -> Vec<u8> {
        let bytes = to_bytes(self);
        let mut out = (bytes.len() as u64).to_le_bytes().to_vec();
        out.extend(bytes);
        out
    }

    /// The clock that [`SampleClock::save`] wrote at the start of `bytes`, and what follows it.
    pub fn load(bytes: &[u8]) -> Result<(SampleClock, &[u8]), ModelError> {
        let truncated = || ModelError::State("truncated: no clock state".into());
        let (len, rest) = bytes.split_first_chunk::<8>().ok_or_else(truncated)?;
        let len = usize::try_from(u64::from_le_bytes(*len)).map_err(|_| truncated())?;
        if rest.len() < len {
            return Err(truncated());
        }
        let (clock, rest) = rest.split_at(len);
        Ok((from_bytes(clock)?, rest))
    }

    /// This clock for `model`, checked to hold as many outputs as it has.
    pub fn rebuilt_for(self, model: &dyn FmuModel) -> Result<SampleClock, ModelError> {
        let fresh = SampleClock::new(model);
        let sized = fresh.reals.len() == self.reals.len()
            && fresh.integers.len() == self.integers.len()
            && fresh.booleans.len() == self.booleans.len()
            && fresh.dt_vr == self.dt_vr;
        if sized {
            Ok(self)
        } else {
            Err(ModelError::State(
                "the clock state is for a model with other variables".into(),
            ))
        }
    }
}
