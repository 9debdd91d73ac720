//! The variable table: one source of truth for the runtime and the modelDescription.xml.

use std::ops::Range;

use super::enumerations::{Coded, EnumerationType};
use super::{ModelError, Phase};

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
    /// For an Integer: the enumeration type it is declared as (written as `<Enumeration>`).
    pub declared_type: Option<&'static EnumerationType>,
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

impl ScalarType {
    /// The FMI type name, e.g. `Real`.
    pub fn name(self) -> &'static str {
        match self {
            ScalarType::Real => "Real",
            ScalarType::Integer => "Integer",
            ScalarType::Boolean => "Boolean",
            ScalarType::String => "String",
        }
    }

    fn slot(self) -> usize {
        match self {
            ScalarType::Real => 0,
            ScalarType::Integer => 1,
            ScalarType::Boolean => 2,
            ScalarType::String => 3,
        }
    }
}

/// A variable table under construction and, once built, its lookup by value reference.
///
/// Value references are consecutive from 0 per scalar type, in declaration order, so a vector
/// variable is a contiguous `Range<u32>` and values can be stored in plain arrays indexed by vr.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VariableTable {
    variables: Vec<Variable>,
    /// Per scalar type: index into `variables` of each value reference.
    by_vr: [Vec<usize>; 4],
}

impl VariableTable {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// All variables in declaration order.
    pub fn variables(&self) -> &[Variable] {
        &self.variables
    }

    /// Number of value references of a scalar type.
    pub fn count(&self, ty: ScalarType) -> usize {
        self.by_vr[ty.slot()].len()
    }

    /// The variable of a type and value reference.
    pub fn lookup(&self, ty: ScalarType, vr: u32) -> Result<&Variable, ModelError> {
        self.by_vr[ty.slot()]
            .get(vr as usize)
            .map(|&i| &self.variables[i])
            .ok_or_else(|| ModelError::UnknownValueReference { vr, ty: ty.name() })
    }

    /// The variable of a name, if any (for tests and tools wiring by name).
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// Check that a variable may be written in `phase` (FMI 2.0 co-simulation rules) and, for
    /// numbers, that `value` is inside its declared `[min, max]`.
    pub fn check_set(
        &self,
        ty: ScalarType,
        vr: u32,
        phase: Phase,
        value: Option<f64>,
    ) -> Result<&Variable, ModelError> {
        let var = self.lookup(ty, vr)?;
        let refused = |why: &'static str| ModelError::NotSettable {
            name: var.name.clone(),
            why,
        };
        match (var.causality, var.variability, phase) {
            (Causality::Input, _, _) => {}
            (Causality::Parameter, Variability::Tunable, _) => {}
            (Causality::Parameter, _, Phase::Instantiated | Phase::Initialization) => {}
            (Causality::Parameter, _, Phase::Running) => {
                return Err(refused(
                    "a fixed parameter cannot change after initialization",
                ))
            }
            (Causality::Output, _, _) => return Err(refused("it is an output")),
            (Causality::Local, _, _) => return Err(refused("it is a local variable")),
        }
        if let Some(x) = value {
            let below = var.min.is_some_and(|m| x < m);
            let above = var.max.is_some_and(|m| x > m);
            if below || above {
                let range = format!(
                    "outside [{}, {}]",
                    var.min.unwrap_or(f64::NEG_INFINITY),
                    var.max.unwrap_or(f64::INFINITY)
                );
                // An enumeration's refusal names its items, so the user sees what is meant.
                let why = match var.declared_type {
                    Some(ty) => format!("{range}: not an item of {} ({})", ty.name, ty.listing()),
                    None => range,
                };
                return Err(ModelError::InvalidValue {
                    name: var.name.clone(),
                    value: x.to_string(),
                    why,
                });
            }
        }
        Ok(var)
    }

    /// Add one variable; its value reference is the next free one of its type.
    pub fn push(&mut self, mut var: Variable) -> u32 {
        let slot = var.scalar_type().slot();
        let vr = self.by_vr[slot].len() as u32;
        var.value_reference = vr;
        self.by_vr[slot].push(self.variables.len());
        self.variables.push(var);
        vr
    }

    /// A scalar Real with the defaults of its causality (see [`VariableTable::real_vector`]).
    pub fn real(
        &mut self,
        name: &str,
        causality: Causality,
        unit: &'static str,
        description: &str,
    ) -> u32 {
        self.push(default_variable(
            name,
            Start::Real(None),
            causality,
            Some(unit),
            description,
        ))
    }

    /// Scalar Reals of one causality, one per `(name, unit, description)` row, in row order.
    pub fn reals<const K: usize>(
        &mut self,
        causality: Causality,
        rows: [(&str, &'static str, &str); K],
    ) -> [u32; K] {
        rows.map(|(name, unit, description)| self.real(name, causality, unit, description))
    }

    /// Real `n`-vectors of one causality, one per `(name, unit, description)` row, in row order
    /// (see [`VariableTable::real_vector`]).
    pub fn real_vectors<const K: usize>(
        &mut self,
        n: usize,
        causality: Causality,
        rows: [(&str, &'static str, &str); K],
    ) -> [Range<u32>; K] {
        rows.map(|(name, unit, description)| {
            self.real_vector(name, n, causality, unit, description)
        })
    }

    /// Reals `name[1]`..`name[n]`, described as `description j`; returns their value references.
    ///
    /// Defaults by causality: input continuous with start 0; output and local continuous and
    /// calculated (no start); parameter fixed and exact with start 0.
    pub fn real_vector(
        &mut self,
        name: &str,
        n: usize,
        causality: Causality,
        unit: &'static str,
        description: &str,
    ) -> Range<u32> {
        self.real_vector_with(name, n, causality, unit, |j| format!("{description} {j}"))
    }

    /// Like [`VariableTable::real_vector`], with a description per 1-based index.
    pub fn real_vector_with(
        &mut self,
        name: &str,
        n: usize,
        causality: Causality,
        unit: &'static str,
        description: impl Fn(usize) -> String,
    ) -> Range<u32> {
        let first = self.count(ScalarType::Real) as u32;
        for j in 1..=n {
            let var = default_variable(
                &format!("{name}[{j}]"),
                Start::Real(None),
                causality,
                Some(unit),
                &description(j),
            );
            self.push(var);
        }
        first..first + n as u32
    }

    /// The motion of human capsule `i1` (1-based): `human[i1].a`, `.b` (m) and `.va`, `.vb`
    /// (m/s), three world coordinates each, twelve consecutive references; `describe(what,
    /// axis)` words one coordinate, `whats` naming the four vectors.
    pub fn capsule_motion(
        &mut self,
        i1: usize,
        causality: Causality,
        whats: [&str; 4],
        describe: impl Fn(&str, &str) -> String,
    ) -> Range<u32> {
        let first = self.count(ScalarType::Real) as u32;
        let fields = [("a", "m"), ("b", "m"), ("va", "m/s"), ("vb", "m/s")];
        for ((field, unit), what) in fields.into_iter().zip(whats) {
            let name = format!("human[{i1}].{field}");
            self.real_vector_with(&name, 3, causality, unit, |k| {
                describe(what, ["x", "y", "z"][k - 1])
            });
        }
        first..self.count(ScalarType::Real) as u32
    }

    /// The measured joint state inputs `q[j]` (rad) and `dq[j]` (rad/s) of an `n`-joint robot.
    pub fn joint_state_inputs(&mut self, n: usize) -> (Range<u32>, Range<u32>) {
        let [q, dq] = self.real_vectors(
            n,
            Causality::Input,
            [
                ("q", "rad", "measured position of joint"),
                ("dq", "rad/s", "measured speed of joint"),
            ],
        );
        (q, dq)
    }

    /// A scalar Integer in `[min, max]` with the defaults of its causality (outputs discrete
    /// and calculated).
    pub fn integer(
        &mut self,
        name: &str,
        causality: Causality,
        (min, max): (i32, i32),
        description: &str,
    ) -> u32 {
        let mut var = default_variable(name, Start::Integer(None), causality, None, description);
        var.min = Some(f64::from(min));
        var.max = Some(f64::from(max));
        self.push(var)
    }

    /// An Integer of the enumeration type of `T`, bounded by its items and described with
    /// them; a parameter or input starts at `start`, which an output ignores.
    pub fn enumeration<T: Coded>(
        &mut self,
        name: &str,
        causality: Causality,
        start: T,
        description: &str,
    ) -> u32 {
        let ty = T::TYPE;
        let description = format!("{description}: {}", ty.listing());
        let vr = self.integer(name, causality, (ty.min(), ty.max()), &description);
        let var = self.var_mut(ScalarType::Integer, vr);
        var.declared_type = Some(ty);
        if var.initial != Some(Initial::Calculated) {
            var.start = Start::Integer(Some(start.code()));
        }
        vr
    }

    /// A scalar Boolean with the defaults of its causality (no unit).
    pub fn boolean(&mut self, name: &str, causality: Causality, description: &str) -> u32 {
        self.push(default_variable(
            name,
            Start::Boolean(None),
            causality,
            None,
            description,
        ))
    }

    /// A String parameter (fixed, exact) with its start value (no unit).
    pub fn string_parameter(&mut self, name: &str, start: &str, description: &str) -> u32 {
        let mut var = default_variable(
            name,
            Start::String(None),
            Causality::Parameter,
            None,
            description,
        );
        var.start = Start::String(Some(start.to_owned()));
        self.push(var)
    }

    /// Set the start values of consecutive Reals (e.g. a parameter vector's defaults).
    pub fn set_real_starts(&mut self, vrs: Range<u32>, starts: &[f64]) {
        for (vr, &x) in vrs.zip(starts) {
            self.var_mut(ScalarType::Real, vr).start = Start::Real(Some(x));
        }
    }

    /// Set the start value of one Integer.
    pub fn set_integer_start(&mut self, vr: u32, start: i32) {
        self.var_mut(ScalarType::Integer, vr).start = Start::Integer(Some(start));
    }

    /// Set the start value of one Boolean.
    pub fn set_boolean_start(&mut self, vr: u32, start: bool) {
        self.var_mut(ScalarType::Boolean, vr).start = Start::Boolean(Some(start));
    }

    /// Set `[min, max]` bounds of consecutive variables of one type (one pair per variable).
    pub fn set_bounds(&mut self, ty: ScalarType, vrs: Range<u32>, bounds: &[(f64, f64)]) {
        for (vr, &(lo, hi)) in vrs.zip(bounds) {
            let var = self.var_mut(ty, vr);
            var.min = Some(lo);
            var.max = Some(hi);
        }
    }

    /// Set the variability of consecutive variables of one type (e.g. make parameters tunable).
    pub fn set_variability(&mut self, ty: ScalarType, vrs: Range<u32>, variability: Variability) {
        for vr in vrs {
            self.var_mut(ty, vr).variability = variability;
        }
    }

    /// Declare that outputs (of one type) depend directly on the given Real inputs.
    pub fn set_depends_on(&mut self, ty: ScalarType, outputs: Range<u32>, inputs: &[Range<u32>]) {
        let deps: Vec<u32> = inputs.iter().flat_map(|r| r.clone()).collect();
        for vr in outputs {
            self.var_mut(ty, vr).depends_on = Some(deps.clone());
        }
    }

    fn var_mut(&mut self, ty: ScalarType, vr: u32) -> &mut Variable {
        let i = self.by_vr[ty.slot()][vr as usize];
        &mut self.variables[i]
    }
}

/// A variable with the FMI-conformant defaults of its causality and type.
fn default_variable(
    name: &str,
    start: Start,
    causality: Causality,
    unit: Option<&'static str>,
    description: &str,
) -> Variable {
    let is_real = matches!(start, Start::Real(_));
    let (variability, initial) = match causality {
        Causality::Parameter => (Variability::Fixed, Some(Initial::Exact)),
        Causality::Input if is_real => (Variability::Continuous, None),
        Causality::Input => (Variability::Discrete, None),
        Causality::Output | Causality::Local if is_real => {
            (Variability::Continuous, Some(Initial::Calculated))
        }
        Causality::Output | Causality::Local => (Variability::Discrete, Some(Initial::Calculated)),
    };
    // Inputs and exact parameters need a start value; calculated variables must not have one.
    let start = match (initial, start) {
        (Some(Initial::Calculated), s) => s,
        (_, Start::Real(None)) => Start::Real(Some(0.0)),
        (_, Start::Integer(None)) => Start::Integer(Some(0)),
        (_, Start::Boolean(None)) => Start::Boolean(Some(false)),
        (_, Start::String(None)) => Start::String(Some(String::new())),
        (_, s) => s,
    };
    Variable {
        name: name.to_owned(),
        value_reference: 0,
        start,
        causality,
        variability,
        initial,
        unit,
        description: description.to_owned(),
        min: None,
        max: None,
        declared_type: None,
        depends_on: None,
    }
}
