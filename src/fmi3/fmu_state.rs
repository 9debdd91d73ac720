//! FMU states of the fmi3 layer: the shared saved-state format
//! ([`crate::fmi_common::saved_state`], magic `CRBTSAF3`, the instantiation token in its
//! header) and the instance's FMU-state functions.

use std::ffi::c_void;

use super::call_state::{CallState, SavedState};
use super::instance::Instance;
use crate::fmi_common::status::{CallResult, Failure, Status};

impl Instance {
    fn snapshot(&self) -> SavedState {
        SavedState {
            call_state: self.state,
            time: self.time,
            start_time: self.start_time,
            model: self.model.save_state(),
        }
    }

    /// `fmi3GetFMUState`: a new handle, or the given one overwritten.
    pub fn get_fmu_state(&mut self, existing: *mut c_void) -> Result<*mut c_void, Failure> {
        let snapshot = self.snapshot();
        self.saved.keep(existing, snapshot)
    }

    /// `fmi3SetFMUState`: the model first, so a refused model state changes nothing.
    pub fn set_fmu_state(&mut self, handle: *const c_void) -> CallResult {
        let saved = self.saved.saved(handle)?;
        if saved.call_state == CallState::EventMode && !self.event_mode_used {
            return Err(Failure::error(
                "the state was saved in Event Mode, which this instance (eventModeUsed = false) does not have",
            ));
        }
        let (call_state, time, start_time) = (saved.call_state, saved.time, saved.start_time);
        self.model.load_state(&saved.model)?;
        self.state = call_state;
        self.time = time;
        self.start_time = start_time;
        Ok(Status::Ok)
    }

    /// `fmi3FreeFMUState` of a non-NULL handle.
    pub fn free_fmu_state(&mut self, handle: *const c_void) -> CallResult {
        self.saved.free(handle)
    }

    /// `fmi3SerializedFMUStateSize` (bytes).
    pub fn serialized_size(&self, handle: *const c_void) -> Result<usize, Failure> {
        self.saved.serialized_size(handle)
    }

    /// `fmi3SerializeFMUState` into a buffer of at least `fmi3SerializedFMUStateSize` bytes.
    pub fn serialize(&self, handle: *const c_void, out: &mut [u8]) -> CallResult {
        self.saved.serialize(handle, out)
    }

    /// `fmi3DeserializeFMUState`: a new handle, or the given one overwritten.
    pub fn deserialize(
        &mut self,
        bytes: &[u8],
        existing: *mut c_void,
    ) -> Result<*mut c_void, Failure> {
        self.saved.deserialize(bytes, existing)
    }
}
