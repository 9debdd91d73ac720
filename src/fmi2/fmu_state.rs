//! FMU states: a pointer-free snapshot of an instance, its versioned byte format and the
//! per-instance registry that hands out `fmi2FMUstate` handles.
//!
//! Byte format (little endian): magic `CRBTSAFE`, format version (u32), GUID length (u32) and
//! GUID bytes, call state (u8), time (f64, s), start time (f64, s), model state length (u64) and
//! bytes (`FmuModel::save_state`), then an FNV-1a 64 checksum (u64) of everything before it.

use std::ffi::c_void;

use thiserror::Error;

use super::call_state::CallState;

const MAGIC: [u8; 8] = *b"CRBTSAFE";
const FORMAT_VERSION: u32 = 1;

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
pub struct SavedState {
    /// Call-sequence state when the snapshot was taken.
    pub call_state: CallState,
    /// Current communication point (s).
    pub time: f64,
    /// Start time from `fmi2SetupExperiment` (s).
    pub start_time: f64,
    /// `FmuModel::save_state()`.
    pub model: Vec<u8>,
}

impl SavedState {
    /// Length of [`SavedState::encode`]'s output (bytes).
    pub fn encoded_len(&self, guid: &str) -> usize {
        MAGIC.len() + 4 + 4 + guid.len() + 1 + 8 + 8 + 8 + self.model.len() + 8
    }

    /// The serialized form, tagged with the instance's GUID.
    pub fn encode(&self, guid: &str) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.encoded_len(guid));
        out.extend_from_slice(&MAGIC);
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
    pub fn decode(bytes: &[u8], guid: &str) -> Result<SavedState, StateBlobError> {
        let mut r = Reader { bytes, pos: 0 };
        if r.take(MAGIC.len(), "magic bytes")? != MAGIC {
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
        let call_state = CallState::from_code(r.take(1, "call state")?[0])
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

/// The FMU states one instance handed out. A handle is the address of a boxed [`SavedState`]
/// owned here; handles are only compared, never dereferenced, until found in the registry, so
/// an unknown or already freed handle is rejected instead of being touched.
#[derive(Default)]
pub struct StateRegistry {
    // Boxed: handles are the boxes' addresses, which must not move when the Vec grows.
    #[allow(clippy::vec_box)]
    states: Vec<Box<SavedState>>,
}

impl StateRegistry {
    /// Keep `state` and return its handle.
    pub fn insert(&mut self, state: SavedState) -> *mut c_void {
        let mut boxed = Box::new(state);
        let handle: *mut SavedState = &mut *boxed;
        self.states.push(boxed);
        handle.cast()
    }

    fn position(&self, handle: *const c_void) -> Option<usize> {
        self.states
            .iter()
            .position(|s| std::ptr::eq::<SavedState>(&**s, handle.cast()))
    }

    /// The state behind a handle this registry gave out and still holds.
    pub fn get(&self, handle: *const c_void) -> Option<&SavedState> {
        self.position(handle).map(|i| &*self.states[i])
    }

    /// Mutable access, for overwriting a state in place.
    pub fn get_mut(&mut self, handle: *const c_void) -> Option<&mut SavedState> {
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
    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.states.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GUID: &str = "{0123abcd-0000-0000-0000-000000000001}";

    fn sample() -> SavedState {
        SavedState {
            call_state: CallState::StepComplete,
            time: 0.125,
            start_time: -1.5,
            model: (0..=255u8).collect(),
        }
    }

    #[test]
    fn round_trip_preserves_every_field() {
        let state = sample();
        let bytes = state.encode(GUID);
        assert_eq!(bytes.len(), state.encoded_len(GUID));
        assert_eq!(SavedState::decode(&bytes, GUID).unwrap(), state);
        // A larger buffer (trailing bytes) is accepted.
        let mut padded = bytes.clone();
        padded.extend_from_slice(&[0xAA; 7]);
        assert_eq!(SavedState::decode(&padded, GUID).unwrap(), state);
    }

    #[test]
    fn rejects_foreign_or_damaged_bytes() {
        let bytes = sample().encode(GUID);
        let other = "{0123abcd-0000-0000-0000-000000000002}";
        assert!(matches!(
            SavedState::decode(&bytes, other),
            Err(StateBlobError::GuidMismatch { .. })
        ));
        let mut bad_magic = bytes.clone();
        bad_magic[0] ^= 1;
        assert_eq!(
            SavedState::decode(&bad_magic, GUID),
            Err(StateBlobError::BadMagic)
        );
        let mut bad_version = bytes.clone();
        bad_version[8] = 2;
        assert_eq!(
            SavedState::decode(&bad_version, GUID),
            Err(StateBlobError::UnsupportedVersion {
                found: 2,
                expected: 1
            })
        );
        for cut in [0, 5, 12, 20, bytes.len() - 1] {
            assert!(
                matches!(
                    SavedState::decode(&bytes[..cut], GUID),
                    Err(StateBlobError::Truncated(_))
                ),
                "cut at {cut}"
            );
        }
        // Flip one bit in the model bytes: only the checksum can notice.
        let mut flipped = bytes.clone();
        let model_byte = bytes.len() - 8 - 100;
        flipped[model_byte] ^= 0x10;
        assert_eq!(
            SavedState::decode(&flipped, GUID),
            Err(StateBlobError::Checksum)
        );
    }

    #[test]
    fn registry_rejects_unknown_and_freed_handles() {
        let mut registry = StateRegistry::default();
        let a = registry.insert(sample());
        let b = registry.insert(SavedState {
            time: 2.0,
            ..sample()
        });
        assert_ne!(a, b);
        assert_eq!(registry.get(b).unwrap().time, 2.0);
        assert!(registry.remove(a));
        assert!(!registry.remove(a), "double free is refused");
        assert!(registry.get(a).is_none());
        let stranger = 0x1234usize as *const c_void;
        assert!(registry.get(stranger).is_none());
        assert!(!registry.remove(stranger));
        // b survived the removal of a (boxes do not move).
        assert_eq!(registry.get(b).unwrap().time, 2.0);
        assert_eq!(registry.len(), 1);
    }
}
