//! The set of call states in which one FMI function may be called, written once for both
//! layers: a macro, because the sets are `const` items built from each layer's own state enum
//! (a `const fn` cannot call a trait method).

/// Define `Allowed`, a bit set over the C-like enum `$state`, which must have an associated
/// `ALL` (every state in declaration order) and a `name(self) -> &'static str`.
macro_rules! call_state_set {
    ($state:ident) => {
        /// A set of call states, the states in which one FMI function may be called.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub struct Allowed(u32);

        impl Allowed {
            /// The set of the given states.
            pub const fn of(states: &[$state]) -> Allowed {
                let mut bits = 0;
                let mut i = 0;
                while i < states.len() {
                    bits |= 1 << (states[i] as u32);
                    i += 1;
                }
                Allowed(bits)
            }

            /// Whether `state` is in the set.
            pub fn contains(self, state: $state) -> bool {
                self.0 & (1 << (state as u32)) != 0
            }

            /// The names of the states in the set, comma-separated (`none` if empty).
            pub fn names(self) -> String {
                let names: Vec<&str> = $state::ALL
                    .into_iter()
                    .filter(|s| self.contains(*s))
                    .map($state::name)
                    .collect();
                if names.is_empty() {
                    "none".to_owned()
                } else {
                    names.join(", ")
                }
            }
        }
    };
}
pub(crate) use call_state_set;
