//! FMU states of the fmi2 layer: the shared saved-state format
//! ([`crate::fmi_common::saved_state`]) with this layer's call states and magic `CRBTSAFE`.

use super::call_state::CallState;
use crate::fmi_common::saved_state::LayerState;

impl LayerState for CallState {
    const MAGIC: [u8; 8] = *b"CRBTSAFE";

    fn code(self) -> u8 {
        CallState::code(self)
    }

    fn from_code(code: u8) -> Option<CallState> {
        CallState::from_code(code)
    }
}

/// A snapshot of one fmi2 instance.
pub type SavedState = crate::fmi_common::saved_state::SavedState<CallState>;
/// The FMU states one fmi2 instance handed out.
pub type FmuStates = crate::fmi_common::fmu_states::FmuStates<CallState>;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi_common::saved_state::StateBlobError;
    use std::ffi::c_void;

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
        let mut registry = crate::fmi_common::saved_state::StateRegistry::default();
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
