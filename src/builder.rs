//! Settings builders (`Settings::default().dt(0.01)...`) declared once: each field with its
//! documentation and type, from which the struct and its setters are generated.

/// A settings struct with private fields and, per field, a builder setter
/// `pub fn field(mut self, value: Type) -> Self` carrying the field's doc comment.
macro_rules! settings_with_setters {
    (
        $(#[$attr:meta])*
        $vis:vis struct $name:ident {
            $($(#[$doc:meta])* $fvis:vis $field:ident: $ty:ty),* $(,)?
        }
    ) => {
        $(#[$attr])*
        $vis struct $name {
            $($(#[$doc])* $fvis $field: $ty,)*
        }

        impl $name {
            $(
                $(#[$doc])*
                pub fn $field(mut self, value: $ty) -> Self {
                    self.$field = value;
                    self
                }
            )*
        }
    };
}
pub(crate) use settings_with_setters;
