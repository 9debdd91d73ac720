//! The variable table: one source of truth for the runtime and the modelDescription.xml.

/// FMI 2.0 causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// Set by the user before (fixed) or during (tunable) the run.
    Parameter,
    /// Set by the master every communication step.
    Input,
    /// Computed by the model.
    Output,
    /// Internal, visible for plotting only.
    Local,
}

/// FMI 2.0 variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Constant after initialization.
    Fixed,
    /// May change at communication points.
    Tunable,
    /// Changes only at communication points (Integer, Boolean, sampled outputs).
    Discrete,
    /// A Real that may change at any time.
    Continuous,
}

/// FMI 2.0 `initial` attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    /// The start value is the value.
    Exact,
    /// The start value is a guess the model may change in initialization.
    Approx,
    /// Computed from other variables; no start value.
    Calculated,
}

/// Scalar type and start value of a variable.
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    /// Real with optional start value.
    Real(Option<f64>),
    /// Integer with optional start value.
    Integer(Option<i32>),
    /// Boolean with optional start value.
    Boolean(Option<bool>),
    /// String with optional start value.
    String(Option<String>),
}

/// Scalar type, without the start value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScalarType {
    /// fmi2Real.
    Real,
    /// fmi2Integer.
    Integer,
    /// fmi2Boolean.
    Boolean,
    /// fmi2String.
    String,
}

/// One scalar variable of an FMU.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// Structured name, e.g. `human[3].a[2]` (indices 1-based).
    pub name: String,
    /// Value reference, unique per scalar type within the FMU.
    pub value_reference: u32,
    /// Type and start value.
    pub start: Start,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// `initial` attribute, where the standard allows one.
    pub initial: Option<Initial>,
    /// Unit name, declared in the UnitDefinitions (e.g. "rad", "m/s").
    pub unit: Option<&'static str>,
    /// One-line description.
    pub description: String,
    /// Lower bound (Real and Integer only).
    pub min: Option<f64>,
    /// Upper bound (Real and Integer only).
    pub max: Option<f64>,
    /// For an output: value references (of inputs) it depends on directly; `None` means none.
    pub depends_on: Option<Vec<u32>>,
}

impl Variable {
    /// The scalar type of this variable.
    pub fn scalar_type(&self) -> ScalarType {
        match self.start {
            Start::Real(_) => ScalarType::Real,
            Start::Integer(_) => ScalarType::Integer,
            Start::Boolean(_) => ScalarType::Boolean,
            Start::String(_) => ScalarType::String,
        }
    }
}
