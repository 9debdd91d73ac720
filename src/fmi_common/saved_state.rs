//! FMU states of both layers: a pointer-free snapshot of an instance, its versioned byte format
//! and the per-instance registry that hands out FMU-state handles.
//!
//! Byte format (little endian): the layer's magic (8 bytes), format version (u32), token length
//! (u32) and token bytes (the GUID / instantiation token), call state (u8, the layer's code),
//! time (f64, s), start time (f64, s), model state length (u64) and bytes, then an FNV-1a 64
//! checksum (u64) of everything before it. Each layer has its own magic, so a state saved by
//! one layer is never read by the other, even where both carry the same token.

use std::ffi::c_void;

use thiserror::Error;

const FORMAT_VERSION: u32 = 1;

/// The call state of one layer as it is stored in a saved state.
pub trait LayerState: Copy + std::fmt::Debug + PartialEq + Sized {
    /// The first eight bytes of this layer's serialized states.
    const MAGIC: [u8; 8];
    /// One-byte code of the state.
    fn code(self) -> u8;
    /// Inverse of [`LayerState::code`]; `None` for codes that are never stored.
    fn from_code(code: u8) -> Option<Self>;
}

/// Why serialized bytes were not accepted as an FMU state of this instance.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StateBlobError {
    /// The bytes end before the field named.
    #[error("serialized state is truncated: it ends inside the {0}")]
    Truncated(&'static str),
    /// Not a state of this library.
    #[error("not a serialized state of this FMU (bad magic bytes)")]
    BadMagic,
    /// Written by an incompatible library version.
    #[error("serialized state format version {found} is not supported (this library reads version {expected})")]
    UnsupportedVersion {
        /// Version in the bytes.
        found: u32,
        /// Version this library reads.
        expected: u32,
    },
    /// Saved by an FMU built from a different configuration.
    #[error("serialized state belongs to GUID {found}, this instance has GUID {expected}")]
    GuidMismatch {
        /// GUID in the bytes.
        found: String,
        /// GUID of the instance.
        expected: String,
    },
    /// A field holds an impossible value.
    #[error("serialized state is corrupt: {0}")]
    Corrupt(&'static str),
    /// The checksum does not match: the bytes were altered.
    #[error("serialized state checksum mismatch: the bytes were altered")]
    Checksum,
}

/// A snapshot of one instance: the FMI-level state plus the model's own bytes.
#[derive(Clone, Debug, PartialEq)]
pub struct SavedState<C> {
    /// Call-sequence state when the snapshot was taken.
    pub call_state: C,
    /// Current communication point (s).
    pub time: f64,
    /// Start time of the experiment (s).
    pub start_time: f64,
    /// The model's `save_state()`.
    pub model: Vec<u8>,
}

impl<C: LayerState> SavedState<C> {
    /// Length of [`SavedState::encode`]'s output (bytes).
    pub fn encoded_len(&self, guid: &str) -> usize {
        C::MAGIC.len() + 4 + 4 + guid.len() + 1 + 8 + 8 + 8 + self.model.len() + 8
    }

    /// The serialized form, tagged with the instance's GUID.
    pub fn encode(&self, guid: &str) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.encoded_len(guid));
        out.extend_from_slice(&C::MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
        out.extend_from_slice(guid.as_bytes());
        out.push(self.call_state.code());
        out.extend_from_slice(&self.time.to_le_bytes());
        out.extend_from_slice(&self.start_time.to_le_bytes());
        out.extend_from_slice(&(self.model.len() as u64).to_le_bytes());
        out.extend_from_slice(&self.model);
        let checksum = fnv1a64(&out);
        out.extend_from_slice(&checksum.to_le_bytes());
        out
    }

    /// Parse bytes written by [`SavedState::encode`] for an instance with this GUID. Bytes after
    /// the checksum are ignored (an importer may pass a larger buffer).
    pub fn decode(bytes: &[u8], guid: &str) -> Result<SavedState<C>, StateBlobError> {
        let mut r = Reader { bytes, pos: 0 };
        if r.take(C::MAGIC.len(), "magic bytes")? != C::MAGIC {
            return Err(StateBlobError::BadMagic);
        }
        let version = r.u32("format version")?;
        if version != FORMAT_VERSION {
            return Err(StateBlobError::UnsupportedVersion {
                found: version,
                expected: FORMAT_VERSION,
            });
        }
        let guid_len = r.u32("GUID length")? as usize;
        let found = r.take(guid_len, "GUID")?;
        if found != guid.as_bytes() {
            return Err(StateBlobError::GuidMismatch {
                found: String::from_utf8_lossy(found).into_owned(),
                expected: guid.to_owned(),
            });
        }
        let call_state = C::from_code(r.take(1, "call state")?[0])
            .ok_or(StateBlobError::Corrupt("unknown call state"))?;
        let time = r.f64("time")?;
        let start_time = r.f64("start time")?;
        let model_len = usize::try_from(r.u64("model state length")?)
            .map_err(|_| StateBlobError::Corrupt("model state length"))?;
        let model = r.take(model_len, "model state")?.to_vec();
        let body_len = r.pos;
        if r.u64("checksum")? != fnv1a64(&bytes[..body_len]) {
            return Err(StateBlobError::Checksum);
        }
        if !time.is_finite() || !start_time.is_finite() {
            return Err(StateBlobError::Corrupt("time is not finite"));
        }
        Ok(SavedState {
            call_state,
            time,
            start_time,
            model,
        })
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &'static str) -> Result<&'a [u8], StateBlobError> {
        let end = self
            .pos
            .checked_add(n)
            .ok_or(StateBlobError::Truncated(what))?;
        let slice = self
            .bytes
            .get(self.pos..end)
            .ok_or(StateBlobError::Truncated(what))?;
        self.pos = end;
        Ok(slice)
    }

    fn u32(&mut self, what: &'static str) -> Result<u32, StateBlobError> {
        Ok(u32::from_le_bytes(
            self.take(4, what)?.try_into().expect("4 bytes"),
        ))
    }

    fn u64(&mut self, what: &'static str) -> Result<u64, StateBlobError> {
        Ok(u64::from_le_bytes(
            self.take(8, what)?.try_into().expect("8 bytes"),
        ))
    }

    fn f64(&mut self, what: &'static str) -> Result<f64, StateBlobError> {
        Ok(f64::from_le_bytes(
            self.take(8, what)?.try_into().expect("8 bytes"),
        ))
    }
}

fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The FMU states one instance handed out. A handle is the address of a boxed state owned
/// here; handles are only compared, never dereferenced, until found in the registry, so an
/// unknown or already freed handle is rejected instead of being touched.
pub struct StateRegistry<T> {
    // Boxed: handles are the boxes' addresses, which must not move when the Vec grows.
    #[allow(clippy::vec_box)]
    states: Vec<Box<T>>,
}

impl<T> Default for StateRegistry<T> {
    fn default() -> Self {
        StateRegistry { states: Vec::new() }
    }
}

impl<T> StateRegistry<T> {
    /// Keep `state` and return its handle.
    pub fn insert(&mut self, state: T) -> *mut c_void {
        let mut boxed = Box::new(state);
        let handle: *mut T = &mut *boxed;
        self.states.push(boxed);
        handle.cast()
    }

    fn position(&self, handle: *const c_void) -> Option<usize> {
        self.states
            .iter()
            .position(|s| std::ptr::eq::<T>(&**s, handle.cast()))
    }

    /// The state behind a handle this registry gave out and still holds.
    pub fn get(&self, handle: *const c_void) -> Option<&T> {
        self.position(handle).map(|i| &*self.states[i])
    }

    /// Mutable access, for overwriting a state in place.
    pub fn get_mut(&mut self, handle: *const c_void) -> Option<&mut T> {
        self.position(handle).map(|i| &mut *self.states[i])
    }

    /// Free a state; `false` if the handle is unknown (never given out, or already freed).
    pub fn remove(&mut self, handle: *const c_void) -> bool {
        match self.position(handle) {
            Some(i) => {
                self.states.swap_remove(i);
                true
            }
            None => false,
        }
    }

    /// Number of live states.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Whether no state is held.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }
}
