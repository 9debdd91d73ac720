//! The FMU-state functions of both layers over one instance's saved states: handles given
//! out and overwritten, freed, serialized into the importer's buffer and read back.

use std::ffi::c_void;

use super::saved_state::{LayerState, SavedState, StateRegistry};
use super::status::{CallResult, Failure, Status};

/// The FMU states one instance handed out, and the token its serialized states carry.
pub struct FmuStates<C> {
    registry: StateRegistry<SavedState<C>>,
    /// The GUID or instantiation token, checked when bytes are read back.
    token: String,
    /// The layer's size query, named when a buffer is too small.
    size_function: &'static str,
}

impl<C: LayerState> FmuStates<C> {
    /// No states yet; serialized ones carry `token`, and a short buffer names `size_function`.
    pub fn new(token: String, size_function: &'static str) -> FmuStates<C> {
        FmuStates {
            registry: StateRegistry::default(),
            token,
            size_function,
        }
    }

    /// `state` under a new handle when `existing` is NULL, else in place of that handle's.
    pub fn keep(
        &mut self,
        existing: *mut c_void,
        state: SavedState<C>,
    ) -> Result<*mut c_void, Failure> {
        if existing.is_null() {
            return Ok(self.registry.insert(state));
        }
        let slot = self
            .registry
            .get_mut(existing)
            .ok_or_else(|| unknown_state(existing))?;
        *slot = state;
        Ok(existing)
    }

    /// The state saved under a handle of this instance.
    pub fn saved(&self, handle: *const c_void) -> Result<&SavedState<C>, Failure> {
        self.registry
            .get(handle)
            .ok_or_else(|| unknown_state(handle))
    }

    /// Free the state of a non-NULL handle.
    pub fn free(&mut self, handle: *const c_void) -> CallResult {
        if self.registry.remove(handle) {
            Ok(Status::Ok)
        } else {
            Err(unknown_state(handle))
        }
    }

    /// Size of a state's serialized form (bytes).
    pub fn serialized_size(&self, handle: *const c_void) -> Result<usize, Failure> {
        Ok(self.saved(handle)?.encoded_len(&self.token))
    }

    /// A state's serialized form into a buffer of at least its serialized size.
    pub fn serialize(&self, handle: *const c_void, out: &mut [u8]) -> CallResult {
        let bytes = self.saved(handle)?.encode(&self.token);
        let Some(target) = out.get_mut(..bytes.len()) else {
            return Err(Failure::error(format!(
                "buffer of {} bytes is smaller than the serialized state ({} bytes, see {})",
                out.len(),
                bytes.len(),
                self.size_function
            )));
        };
        target.copy_from_slice(&bytes);
        Ok(Status::Ok)
    }

    /// A state read back from bytes: under a new handle, or in place of `existing`'s.
    pub fn deserialize(
        &mut self,
        bytes: &[u8],
        existing: *mut c_void,
    ) -> Result<*mut c_void, Failure> {
        let state =
            SavedState::decode(bytes, &self.token).map_err(|e| Failure::error(e.to_string()))?;
        self.keep(existing, state)
    }
}

fn unknown_state(handle: *const c_void) -> Failure {
    Failure::error(format!(
        "unknown FMU state {handle:p}: not created by this instance or already freed"
    ))
}
