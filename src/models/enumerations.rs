//! The integer codes of the FMUs as FMI 2.0 `<Enumeration>` types, declared once.
//!
//! Each code is the discriminant of a Rust enum (`Status`, `Criterion`, ...); the tables below
//! name its items for the modelDescription's `<TypeDefinitions>`, and every Enumeration
//! variable refers to one of them (`declaredType`). The values are still read and written with
//! `fmi2GetInteger` / `fmi2SetInteger`.

use crate::safety::{Criterion, Method, SafetyIndex, Status, VelocitySource};

/// One item of an enumeration: its FMI name, integer value and meaning.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EnumerationItem {
    /// Item name in the modelDescription, e.g. `pass_through`.
    pub name: &'static str,
    /// Its integer value.
    pub value: i32,
    /// One-line meaning.
    pub description: &'static str,
}

/// An FMI 2.0 enumeration simple type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EnumerationType {
    /// Type name, the `declaredType` of its variables.
    pub name: &'static str,
    /// One-line meaning.
    pub description: &'static str,
    /// Items in increasing value.
    pub items: &'static [EnumerationItem],
}

impl EnumerationType {
    /// Smallest item value.
    pub fn min(&self) -> i32 {
        self.items.iter().map(|i| i.value).min().unwrap_or(0)
    }

    /// Largest item value.
    pub fn max(&self) -> i32 {
        self.items.iter().map(|i| i.value).max().unwrap_or(0)
    }

    /// The item of a value, if any.
    pub fn item(&self, value: i32) -> Option<&EnumerationItem> {
        self.items.iter().find(|i| i.value == value)
    }

    /// The values, for messages: `1 reactive, 2 forward_looking, 3 both`.
    pub fn listing(&self) -> String {
        let items: Vec<String> = self
            .items
            .iter()
            .map(|i| format!("{} {}", i.value, i.name))
            .collect();
        items.join(", ")
    }
}

const fn item(name: &'static str, value: i32, description: &'static str) -> EnumerationItem {
    EnumerationItem {
        name,
        value,
        description,
    }
}

impl IndexForm {
    /// The form of a safety index.
    pub fn of(index: &SafetyIndex) -> Self {
        match index {
            SafetyIndex::Quadratic { .. } => IndexForm::Quadratic,
            SafetyIndex::General { .. } => IndexForm::Normalized,
        }
    }
}

/// What the safety controller did: the `status` output.
pub static STATUS: EnumerationType = EnumerationType {
    name: "Status",
    description: "what the safety controller did this step",
    items: &[
        item(
            "pass_through",
            Status::PassThrough as i32,
            "u = u_ref: the baseline control is safe",
        ),
        item(
            "modified",
            Status::Modified as i32,
            "u is the minimally modified safe control",
        ),
        item(
            "relaxed",
            Status::Relaxed as i32,
            "modified with a relaxed safety margin",
        ),
        item(
            "no_feasible",
            Status::NoFeasible as i32,
            "no feasible safe control: safe stop (braking)",
        ),
        item(
            "invalid_input",
            Status::InvalidInput as i32,
            "invalid input: safe stop (braking), no critical pair",
        ),
    ],
};

/// When the control is modified: the `criterion` parameter.
pub static CRITERION: EnumerationType = EnumerationType {
    name: "Criterion",
    description: "when the safety controller modifies the control",
    items: &[
        item(
            "reactive",
            Criterion::Reactive as i32,
            "while phi >= 0, require phi' <= -eta",
        ),
        item(
            "forward_looking",
            Criterion::ForwardLooking as i32,
            "when the baseline would reach phi(t + dt) >= 0",
        ),
        item(
            "both",
            Criterion::Both as i32,
            "reactive and forward-looking together",
        ),
    ],
};

/// Where the human velocities come from: the `velocity_source` parameter.
pub static VELOCITY_SOURCE: EnumerationType = EnumerationType {
    name: "VelocitySource",
    description: "source of the human capsule endpoint velocities",
    items: &[
        item(
            "measured",
            VelocitySource::Measured as i32,
            "the va/vb inputs",
        ),
        item(
            "estimated",
            VelocitySource::Estimated as i32,
            "the online predictor, over its 1 - epsilon confidence set",
        ),
    ],
};

/// Which safety method the controller runs: the `method` parameter.
pub static METHOD: EnumerationType = EnumerationType {
    name: "Method",
    description: "the safety method of the controller (structural: set before initialization)",
    items: &[
        item(
            "ssa_paper",
            Method::SsaPaper as i32,
            "the safe set algorithm as published: the critical pair, phi' <= -eta, the input box",
        ),
        item(
            "ssa",
            Method::Ssa as i32,
            "this product's SSA: every pair, viability, no-approach rows, relaxation, brakes",
        ),
        item(
            "cbf",
            Method::Cbf as i32,
            "exponential control barrier function h'' + (a1 + a2) h' + a1 a2 h >= 0, h = d - dmin",
        ),
        item(
            "ssm",
            Method::Ssm as i32,
            "ISO/TS 15066 speed and separation monitoring: keep d >= S_p",
        ),
        item(
            "pfm",
            Method::Pfm as i32,
            "potential field: u_ref plus k_rep (1/d - 1/d0) / d^2 away from each near pair",
        ),
    ],
};

/// Every enumeration type the FMUs declare.
pub static ALL: [&EnumerationType; 6] = [
    &STATUS,
    &CRITERION,
    &VELOCITY_SOURCE,
    &INDEX_FORM,
    &SCENARIO,
    &METHOD,
];

/// A Rust enum whose discriminants are the items of an FMI enumeration type.
pub trait Coded: Copy + Sized + 'static {
    /// Its FMI enumeration type.
    const TYPE: &'static EnumerationType;
    /// Every variant, in increasing code.
    const VARIANTS: &'static [Self];
    /// The integer code.
    fn code(self) -> i32;

    /// The variant of a code, if any.
    fn from_code(code: i32) -> Option<Self> {
        Self::VARIANTS.iter().copied().find(|v| v.code() == code)
    }

    /// The FMI item name of this variant.
    fn item_name(self) -> &'static str {
        Self::TYPE
            .item(self.code())
            .map_or("unknown", |item| item.name)
    }

    /// The meaning of this variant, as the model description states it.
    fn item_description(self) -> &'static str {
        Self::TYPE
            .item(self.code())
            .map_or("unknown", |item| item.description)
    }
}

macro_rules! coded {
    ($ty:ty, $table:expr, [$($variant:expr),+ $(,)?]) => {
        impl Coded for $ty {
            const TYPE: &'static EnumerationType = &$table;
            const VARIANTS: &'static [Self] = &[$($variant),+];
            fn code(self) -> i32 {
                self as i32
            }
        }
    };
}

coded!(
    Status,
    STATUS,
    [
        Status::PassThrough,
        Status::Modified,
        Status::Relaxed,
        Status::NoFeasible,
        Status::InvalidInput,
    ]
);
coded!(
    Criterion,
    CRITERION,
    [
        Criterion::Reactive,
        Criterion::ForwardLooking,
        Criterion::Both
    ]
);
coded!(
    Method,
    METHOD,
    [
        Method::SsaPaper,
        Method::Ssa,
        Method::Cbf,
        Method::Ssm,
        Method::Pfm
    ]
);
coded!(
    VelocitySource,
    VELOCITY_SOURCE,
    [VelocitySource::Measured, VelocitySource::Estimated]
);
/// A Rust enum whose discriminants are the items of an FMI enumeration type, declared with
/// that type's table and [`Coded`] impl from one list: `Variant = code => "item", "meaning";`.
macro_rules! coded_enum {
    (
        $(#[$meta:meta])*
        pub enum $ty:ident;
        $(#[$table_meta:meta])*
        pub static $table:ident = ($name:literal, $description:literal) {
            $($(#[$variant_meta:meta])* $variant:ident = $code:literal => $item:literal, $meaning:literal;)+
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum $ty {
            $($(#[$variant_meta])* $variant = $code,)+
        }

        $(#[$table_meta])*
        pub static $table: EnumerationType = EnumerationType {
            name: $name,
            description: $description,
            items: &[$(item($item, $ty::$variant as i32, $meaning)),+],
        };

        coded!($ty, $table, [$($ty::$variant),+]);
    };
}

coded_enum! {
    /// The form of the safety index: the `index_form` parameter.
    pub enum IndexForm;
    /// The safety index form: the `index_form` parameter.
    pub static INDEX_FORM = ("IndexForm", "form of the safety index phi") {
        /// `phi = dmin^2 (1 + gamma) - d|d| - k_d d_dot`.
        Quadratic = 1 => "quadratic", "phi = dmin^2 (1 + gamma) - d|d| - k_d d_dot";
        /// Eq. (7): `1 + gamma - (d/dmin)^c - k1 d_dot/dmin`.
        Normalized = 2 => "normalized", "eq. (7): phi = 1 + gamma - (d/dmin)^c - k1 d_dot/dmin";
    }
}

coded_enum! {
    /// The scripted motion of a human source: the `scenario` parameter.
    pub enum ScenarioKind;
    /// The scripted human motion: the `scenario` parameter.
    pub static SCENARIO = ("Scenario", "scripted motion of the human source") {
        /// Walk an ellipse with semi-axes (2 radius, radius) at 0.4 rad/s (the authors' run).
        Ellipse = 1 => "ellipse", "walk an ellipse with semi-axes (2 radius, radius) at 0.4 rad/s";
        /// Walk up to the centre at 1.6 m/s, reach in with the arm, turn and leave.
        Approach = 2 => "approach", "walk up at 1.6 m/s, stop at arm's length, reach in, turn and leave";
        /// Walk to random goals around the centre (deterministic for `seed`).
        RandomGoals = 3 => "random_goals", "walk to random goals around the centre (seed)";
        /// Replay the CSV file `replay_file`.
        Replay = 4 => "replay", "replay the CSV file replay_file (time,x,y,yaw[,arm_reach])";
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every table item is a variant and every variant an item, with the same value.
    fn agrees<T: Coded + PartialEq + std::fmt::Debug>() {
        assert_eq!(T::TYPE.items.len(), T::VARIANTS.len(), "{}", T::TYPE.name);
        for (item, variant) in T::TYPE.items.iter().zip(T::VARIANTS) {
            assert_eq!(item.value, variant.code(), "{}.{}", T::TYPE.name, item.name);
            assert_eq!(T::from_code(item.value), Some(*variant));
        }
        assert_eq!(T::from_code(T::TYPE.min() - 1), None);
        assert_eq!(T::from_code(T::TYPE.max() + 1), None);
    }

    #[test]
    fn tables_agree_with_the_rust_enums() {
        agrees::<Status>();
        agrees::<Criterion>();
        agrees::<VelocitySource>();
        agrees::<IndexForm>();
        agrees::<ScenarioKind>();
    }

    #[test]
    fn item_names_and_values_are_unique_and_increasing() {
        for ty in ALL {
            for pair in ty.items.windows(2) {
                assert!(pair[0].value < pair[1].value, "{}", ty.name);
            }
            let mut names: Vec<_> = ty.items.iter().map(|i| i.name).collect();
            names.sort_unstable();
            names.dedup();
            assert_eq!(names.len(), ty.items.len(), "{}", ty.name);
        }
    }
}
