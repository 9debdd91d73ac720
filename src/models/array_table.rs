//! The FMI 3.0 view of a model's variables: its scalar variables grouped into arrays.
//!
//! A scalar `q[j]` of the FMI 2.0 table becomes element `j` of the array `q`; `human[i].a[k]`
//! becomes element `(i, k)` of `human_a`. The model itself is unchanged: an array variable only
//! lists, row-major, the value references of its scalars. Where a model's capsules come from
//! `humans` copies of one human (the safety controller), the capsule index splits into
//! `[humans, capsules per human]`: FMI 3.0 sizes a dimension by a structural parameter's value,
//! never by an expression of it, so the `10 x humans` capsules of the body10 human are the
//! array `[humans, 10, 3]`, the same memory as `[H, 3]`.

use super::enumerations::EnumerationType;
use super::variables::{Causality, Initial, ScalarType, Start, Variability, Variable};
use super::ModelError;

/// Value reference of the independent variable `time` in every FMI 3.0 FMU.
pub const TIME_VR: u32 = 0;
/// Value reference of the structural parameter `humans` (safety controllers only).
pub const HUMANS_VR: u32 = 1;
/// Value reference of the periodic input clock `sample` (safety controllers only).
pub const SAMPLE_VR: u32 = 2;
/// First value reference of the arrays made of model variables.
const FIRST_ARRAY_VR: u32 = 10;

/// The FMI 3.0 type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArrayType {
    /// fmi3Float64 (FMI 2.0 Real).
    Float64,
    /// fmi3Int32 (FMI 2.0 Integer without a declared type).
    Int32,
    /// An enumeration, read and written as fmi3Int64.
    Enumeration(&'static EnumerationType),
    /// fmi3Boolean.
    Boolean,
    /// fmi3String.
    String,
    /// fmi3UInt64 (the structural parameter `humans`).
    UInt64,
    /// fmi3Clock (the input clock `sample`).
    Clock,
}

/// FMI 3.0 causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArrayCausality {
    /// `time`.
    Independent,
    /// A parameter that sizes arrays (`humans`).
    StructuralParameter,
    /// A parameter.
    Parameter,
    /// An input.
    Input,
    /// An output.
    Output,
    /// A local variable.
    Local,
}

/// One extent of an array.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dimension {
    /// A fixed number of elements.
    Fixed(u64),
    /// As many elements as the structural parameter `humans` says.
    Humans,
}

/// One FMI 3.0 variable: a scalar or an array of the model's scalars.
#[derive(Clone, Debug, PartialEq)]
pub struct ArrayVariable {
    /// Name, e.g. `human_a`.
    pub name: String,
    /// Value reference, unique within the FMU and the same for every `humans`.
    pub value_reference: u32,
    /// Type.
    pub ty: ArrayType,
    /// Causality.
    pub causality: ArrayCausality,
    /// Variability (`Continuous` only for Float64 that are not clocked).
    pub variability: Variability,
    /// `initial` attribute, where the standard allows one.
    pub initial: Option<Initial>,
    /// Unit name, as in the FMI 2.0 table.
    pub unit: Option<&'static str>,
    /// One-line description (of the first scalar, without its index words).
    pub description: String,
    /// Lower bound, common to all elements.
    pub min: Option<f64>,
    /// Upper bound, common to all elements.
    pub max: Option<f64>,
    /// Extents; empty for a scalar.
    pub dimensions: Vec<Dimension>,
    /// The model's value references of the elements, row-major (empty for `time`, `humans`
    /// and `sample`, which the FMI 3.0 model answers itself).
    pub elements: Vec<u32>,
    /// Start values of the elements, as in the FMI 2.0 table (empty where none).
    pub start: Vec<Start>,
    /// Whether the variable is in the clock group of `sample`.
    pub clocked: bool,
    /// For an output: the value references of the arrays it depends on directly.
    pub depends_on: Option<Vec<u32>>,
}

impl ArrayVariable {
    /// How many values a get or set of this variable moves.
    pub fn value_count(&self) -> usize {
        self.elements.len().max(1)
    }
}

/// How a model's capsules split into humans: `capsules_per_human` capsules for each of
/// `humans`; `None` for models without a `humans` parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HumanSplit {
    /// Capsules of one human (10 for body10, 1 for the disk).
    pub capsules_per_human: usize,
    /// How many humans.
    pub humans: usize,
}

/// The FMI 3.0 variables of a model, in value-reference order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ArrayTable {
    variables: Vec<ArrayVariable>,
}

impl ArrayTable {
    /// Group the scalars of an FMI 2.0 table into arrays; with a split, the controller's
    /// `humans`, `sample` and capsule arrays of `[humans, capsules per human, ...]`.
    pub fn from_scalars(
        scalars: &[Variable],
        split: Option<HumanSplit>,
    ) -> Result<Self, ModelError> {
        let mut variables = vec![time_variable()];
        if split.is_some() {
            variables.push(humans_variable());
            variables.push(sample_clock());
        }
        let groups = group_by_array_name(scalars)?;
        let clocked = split.is_some();
        for (index, group) in groups.iter().enumerate() {
            let vr = FIRST_ARRAY_VR + index as u32;
            variables.push(group.to_array(vr, split, clocked)?);
        }
        let mut table = ArrayTable { variables };
        table.link_dependencies(scalars);
        Ok(table)
    }

    /// Every variable, in value-reference order.
    pub fn variables(&self) -> &[ArrayVariable] {
        &self.variables
    }

    /// The variable of a value reference.
    pub fn lookup(&self, vr: u32) -> Result<&ArrayVariable, ModelError> {
        self.variables
            .iter()
            .find(|v| v.value_reference == vr)
            .ok_or(ModelError::UnknownValueReference { vr, ty: "any" })
    }

    /// The variable of a name, if any.
    pub fn by_name(&self, name: &str) -> Option<&ArrayVariable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// Outputs depend on the arrays that hold the scalars their FMI 2.0 counterparts depend on.
    fn link_dependencies(&mut self, scalars: &[Variable]) {
        let owner_of = |ty: ScalarType, vr: u32| {
            self.variables
                .iter()
                .find(|a| scalar_type_of(a.ty) == Some(ty) && a.elements.contains(&vr))
                .map(|a| a.value_reference)
        };
        let mut links = Vec::new();
        for (index, array) in self.variables.iter().enumerate() {
            let Some(first) = array.elements.first() else {
                continue;
            };
            let Some(ty) = scalar_type_of(array.ty) else {
                continue;
            };
            let Some(scalar) = scalars
                .iter()
                .find(|s| s.scalar_type() == ty && s.value_reference == *first)
            else {
                continue;
            };
            let Some(inputs) = &scalar.depends_on else {
                continue;
            };
            let mut owners: Vec<u32> = inputs
                .iter()
                .filter_map(|&vr| owner_of(ScalarType::Real, vr))
                .collect();
            owners.dedup();
            links.push((index, owners));
        }
        for (index, owners) in links {
            self.variables[index].depends_on = Some(owners);
        }
    }
}

/// The FMI 2.0 scalar type behind an FMI 3.0 type, if it is made of model scalars.
pub fn scalar_type_of(ty: ArrayType) -> Option<ScalarType> {
    match ty {
        ArrayType::Float64 => Some(ScalarType::Real),
        ArrayType::Int32 | ArrayType::Enumeration(_) => Some(ScalarType::Integer),
        ArrayType::Boolean => Some(ScalarType::Boolean),
        ArrayType::String => Some(ScalarType::String),
        ArrayType::UInt64 | ArrayType::Clock => None,
    }
}

/// The array name of a structured scalar name: indices dropped, dots as underscores
/// (`human[3].a[2]` is `human_a`), and its 1-based indices (`[3, 2]`).
pub fn split_structured_name(name: &str) -> Result<(String, Vec<usize>), ModelError> {
    let mut base = String::new();
    let mut indices = Vec::new();
    let mut rest = name;
    while let Some(open) = rest.find('[') {
        base.push_str(&rest[..open]);
        let close = rest[open..]
            .find(']')
            .map(|c| open + c)
            .ok_or_else(|| bad_name(name))?;
        let index = rest[open + 1..close]
            .parse::<usize>()
            .map_err(|_| bad_name(name))?;
        indices.push(index);
        rest = &rest[close + 1..];
    }
    base.push_str(rest);
    Ok((base.replace('.', "_"), indices))
}

fn bad_name(name: &str) -> ModelError {
    ModelError::Config(format!("variable name '{name}' has a malformed index"))
}

/// The scalars of one array: their indices and the scalars, in table order.
struct Group<'a> {
    name: String,
    members: Vec<(Vec<usize>, &'a Variable)>,
}

fn group_by_array_name(scalars: &[Variable]) -> Result<Vec<Group<'_>>, ModelError> {
    let mut groups: Vec<Group<'_>> = Vec::new();
    for scalar in scalars {
        let (name, indices) = split_structured_name(&scalar.name)?;
        match groups.iter_mut().find(|g| g.name == name) {
            Some(group) => group.members.push((indices, scalar)),
            None => groups.push(Group {
                name,
                members: vec![(indices, scalar)],
            }),
        }
    }
    Ok(groups)
}

impl Group<'_> {
    /// The array: its extents from the largest index of each position, checked to be every
    /// combination exactly once, so the elements are row-major.
    fn to_array(
        &self,
        vr: u32,
        split: Option<HumanSplit>,
        clocked: bool,
    ) -> Result<ArrayVariable, ModelError> {
        let mut members: Vec<&(Vec<usize>, &Variable)> = self.members.iter().collect();
        members.sort_by(|a, b| a.0.cmp(&b.0));
        let extents = self.extents()?;
        let first = members[0].1;
        let capsule_array = split.is_some() && self.name.starts_with("human_");
        let dimensions = dimensions_of(&extents, split.filter(|_| capsule_array))?;
        let clocked = clocked && first.causality == Causality::Output;
        Ok(ArrayVariable {
            name: self.name.clone(),
            value_reference: vr,
            ty: array_type_of(first),
            causality: causality_of(first.causality),
            variability: if clocked {
                Variability::Discrete
            } else {
                first.variability
            },
            initial: first.initial,
            unit: first.unit,
            description: first.description.clone(),
            min: common(&members, |v| v.min),
            max: common(&members, |v| v.max),
            dimensions,
            elements: members.iter().map(|m| m.1.value_reference).collect(),
            start: members.iter().map(|m| m.1.start.clone()).collect(),
            clocked,
            depends_on: None,
        })
    }

    fn extents(&self) -> Result<Vec<usize>, ModelError> {
        let rank = self.members[0].0.len();
        let mut extents = vec![0; rank];
        for (indices, scalar) in &self.members {
            if indices.len() != rank || indices.contains(&0) {
                return Err(not_rectangular(&self.name, &scalar.name));
            }
            for (extent, &i) in extents.iter_mut().zip(indices) {
                *extent = (*extent).max(i);
            }
        }
        let cells: usize = extents.iter().product();
        let mut seen: Vec<&Vec<usize>> = self.members.iter().map(|m| &m.0).collect();
        seen.sort();
        seen.dedup();
        if cells != self.members.len() || seen.len() != cells {
            return Err(not_rectangular(&self.name, &self.members[0].1.name));
        }
        Ok(extents)
    }
}

fn not_rectangular(array: &str, scalar: &str) -> ModelError {
    ModelError::Config(format!(
        "the scalars of array '{array}' (e.g. '{scalar}') do not fill a rectangular array"
    ))
}

/// Extents as dimensions; a capsule array's first extent becomes `[humans, per human]`.
fn dimensions_of(
    extents: &[usize],
    split: Option<HumanSplit>,
) -> Result<Vec<Dimension>, ModelError> {
    let fixed = |e: &usize| Dimension::Fixed(*e as u64);
    let Some(split) = split else {
        return Ok(extents.iter().map(fixed).collect());
    };
    let capsules = split.capsules_per_human * split.humans;
    if extents.first() != Some(&capsules) {
        return Err(ModelError::Config(format!(
            "a capsule array has {:?} elements first, not the {capsules} capsules of {} humans",
            extents.first(),
            split.humans
        )));
    }
    let mut dimensions = vec![Dimension::Humans];
    dimensions.push(Dimension::Fixed(split.capsules_per_human as u64));
    dimensions.extend(extents[1..].iter().map(fixed));
    Ok(dimensions)
}

/// A bound shared by every element, else none.
fn common(
    members: &[&(Vec<usize>, &Variable)],
    bound: impl Fn(&Variable) -> Option<f64>,
) -> Option<f64> {
    let first = bound(members[0].1);
    members
        .iter()
        .all(|m| bound(m.1) == first)
        .then_some(first)
        .flatten()
}

fn array_type_of(scalar: &Variable) -> ArrayType {
    match (&scalar.start, scalar.declared_type) {
        (Start::Real(_), _) => ArrayType::Float64,
        (Start::Integer(_), Some(ty)) => ArrayType::Enumeration(ty),
        (Start::Integer(_), None) => ArrayType::Int32,
        (Start::Boolean(_), _) => ArrayType::Boolean,
        (Start::String(_), _) => ArrayType::String,
    }
}

fn causality_of(causality: Causality) -> ArrayCausality {
    match causality {
        Causality::Parameter => ArrayCausality::Parameter,
        Causality::Input => ArrayCausality::Input,
        Causality::Output => ArrayCausality::Output,
        Causality::Local => ArrayCausality::Local,
    }
}

fn special(name: &str, vr: u32, ty: ArrayType, causality: ArrayCausality) -> ArrayVariable {
    ArrayVariable {
        name: name.into(),
        value_reference: vr,
        ty,
        causality,
        variability: Variability::Fixed,
        initial: None,
        unit: None,
        description: String::new(),
        min: None,
        max: None,
        dimensions: Vec::new(),
        elements: Vec::new(),
        start: Vec::new(),
        clocked: false,
        depends_on: None,
    }
}

fn time_variable() -> ArrayVariable {
    ArrayVariable {
        variability: Variability::Continuous,
        unit: Some("s"),
        description: "simulation time".into(),
        ..special(
            "time",
            TIME_VR,
            ArrayType::Float64,
            ArrayCausality::Independent,
        )
    }
}

fn humans_variable() -> ArrayVariable {
    ArrayVariable {
        initial: Some(Initial::Exact),
        description: "number of humans: sizes the capsule arrays [humans, capsules per human, ...]"
            .into(),
        min: Some(1.0),
        max: Some(super::MAX_HUMANS as f64),
        start: vec![Start::Integer(Some(1))],
        ..special(
            "humans",
            HUMANS_VR,
            ArrayType::UInt64,
            ArrayCausality::StructuralParameter,
        )
    }
}

fn sample_clock() -> ArrayVariable {
    ArrayVariable {
        variability: Variability::Discrete,
        description: "the controller's sample: periodic, interval dt".into(),
        ..special("sample", SAMPLE_VR, ArrayType::Clock, ArrayCausality::Input)
    }
}
