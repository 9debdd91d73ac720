//! The safety controller's variable table (the DESIGN.md contract) and the value references
//! it hands out, declared once.

use std::ops::Range;

use crate::human::HumanDescription;
use crate::models::enumerations::{Coded, IndexForm};
use crate::models::variables::{Causality, ScalarType, Variability, VariableTable};
use crate::robot::{InputKind, Robot};
use crate::safety::{Criterion, SafetyIndex, SafetySettings, Status};

/// Inputs per human capsule: `a`, `b`, `va`, `vb`, consecutive value references.
pub(super) const HUMAN_INPUTS: usize = 12;

/// Value references of one human capsule's inputs and parameters.
#[derive(Clone, Debug)]
pub(super) struct HumanVrs {
    /// `a`, `b`, `va`, `vb`: [`HUMAN_INPUTS`] consecutive references.
    pub(super) motion: Range<u32>,
    pub(super) radius: u32,
    pub(super) dmin: u32,
}

/// Value references of the controller's outputs.
#[derive(Clone, Debug)]
pub(super) struct OutputVrs {
    pub(super) u: Range<u32>,
    /// `phi`, `d`, `d_dot`: Reals of the critical pair.
    pub(super) phi: u32,
    pub(super) d: u32,
    pub(super) d_dot: u32,
    pub(super) active: u32,
    pub(super) critical_robot: u32,
    pub(super) critical_human: u32,
    pub(super) status: u32,
}

/// The scalar Real parameters of the table, in declaration order: their value references are
/// consecutive from [`ControllerVrs::reals`], this enum's discriminant the offset.
#[derive(Clone, Copy, Debug)]
pub(super) enum RealParameter {
    Dmin,
    Gamma,
    KD,
    C,
    K1,
    Eta,
    Dt,
    Epsilon,
    Horizon,
}

/// Name, unit, description and tunability of each [`RealParameter`], in its order.
const REAL_PARAMETERS: [(&str, &str, &str, bool); 9] = [
    (
        "dmin",
        "m",
        "uniform minimum distance: floor of every human[i].dmin",
        true,
    ),
    (
        "gamma",
        "1",
        "margin of the safe set, D = dmin^2 (1 + gamma)",
        true,
    ),
    (
        "k_d",
        "s",
        "weight of d_dot in phi = D - d^2 - k_d d_dot",
        true,
    ),
    (
        "c",
        "1",
        "exponent c of the general safety index (index_form 2)",
        true,
    ),
    (
        "k1",
        "s",
        "gain k1 of the general safety index (index_form 2)",
        true,
    ),
    (
        "eta",
        "1/s",
        "margin of the set of safe control, phi' <= -eta",
        true,
    ),
    ("dt", "s", "controller sample time", false),
    (
        "epsilon",
        "1",
        "probability left outside the predictor's confidence set",
        true,
    ),
    (
        "horizon",
        "s",
        "look-ahead of the forward-looking criterion, at least dt; 0: the time the slowest joint needs to stop from its enforced speed limit at its input bound alone",
        true,
    ),
];

/// What `communication_step` means, for the model description.
const COMMUNICATION_STEP_WHAT: &str = "communication step the importer will use (fmi2DoStep's step); the controller predicts over it from the first output on. 0: not known, dt until an fmi2DoStep reports another step";

/// Value references of the controller's variables, declared once.
#[derive(Clone, Debug)]
pub(super) struct ControllerVrs {
    /// `q`, `dq`, `u_ref`.
    pub(super) joint_inputs: [Range<u32>; 3],
    pub(super) human: Vec<HumanVrs>,
    pub(super) outputs: OutputVrs,
    /// The first [`RealParameter`].
    pub(super) reals: u32,
    pub(super) no_approach: u32,
    /// `criterion`, `velocity_source`, `index_form`.
    pub(super) modes: [u32; 3],
    /// `u_max`, `q_min`, `q_max`, `dq_max`.
    pub(super) limits: [Range<u32>; 4],
    /// `communication_step`: the step the importer will call `fmi2DoStep` with (s, 0 unknown).
    pub(super) communication_step: u32,
    /// `method` (structural).
    pub(super) method: u32,
    /// The first [`MethodParameter`].
    pub(super) method_reals: u32,
}

impl ControllerVrs {
    /// The value reference of a scalar Real parameter.
    pub(super) fn real(&self, parameter: RealParameter) -> u32 {
        self.reals + parameter as u32
    }

    /// The value reference of a method's Real parameter.
    pub(super) fn method_real(&self, parameter: super::method_table::MethodParameter) -> u32 {
        self.method_reals + parameter as u32
    }
}

/// The variable table of the DESIGN.md contract.
pub(super) fn controller_table(
    robot: &Robot,
    human: &HumanDescription,
) -> (VariableTable, ControllerVrs) {
    let u_unit = match robot.input_kind() {
        InputKind::Acceleration => "rad/s2",
        InputKind::Torque => "N.m",
    };
    let mut t = VariableTable::new();
    let joint_inputs = joint_inputs(&mut t, robot, u_unit);
    let motions = human_inputs(&mut t, human);
    // Every input (q, dq, u_ref, human capsules) is one consecutive block of value references.
    let all_inputs = joint_inputs[0].start..motions.last().map_or(joint_inputs[2].end, |m| m.end);
    let outputs = outputs(&mut t, robot, human, u_unit, all_inputs);
    let defaults = SafetySettings::new(Vec::new(), Vec::new(), robot.sample_time());
    let reals = real_parameters(&mut t, robot, human, &defaults);
    let human = human_parameters(&mut t, human, motions);
    let no_approach = t.boolean(
        "no_approach",
        Causality::Parameter,
        "below its minimum distance, a pair may not get closer by the robot's own motion",
    );
    t.set_boolean_start(no_approach, defaults.no_approach);
    t.set_variability(
        ScalarType::Boolean,
        no_approach..no_approach + 1,
        Variability::Tunable,
    );
    let limits = joint_limits(&mut t, robot, u_unit);
    let modes = mode_parameters(&mut t, robot, &defaults);
    // Last in the table, so the value references declared before it stay as they were.
    let communication_step = parameter(
        &mut t,
        "communication_step",
        "s",
        COMMUNICATION_STEP_WHAT,
        0.0,
        false,
    );
    let (method, method_reals) = super::method_table::method_parameters(&mut t, &defaults);
    let vr = ControllerVrs {
        method,
        method_reals,
        joint_inputs,
        human,
        outputs,
        reals,
        no_approach,
        modes,
        limits,
        communication_step,
    };
    (t, vr)
}

/// The joint state `q`, `dq` (started at the robot's home) and the baseline control `u_ref`.
fn joint_inputs(t: &mut VariableTable, robot: &Robot, u_unit: &'static str) -> [Range<u32>; 3] {
    let n = robot.dof();
    let (q, dq) = t.joint_state_inputs(n);
    t.set_real_starts(q.clone(), &robot.home().as_slice()[..n]);
    let u_ref = t.real_vector(
        "u_ref",
        n,
        Causality::Input,
        u_unit,
        "baseline control of joint",
    );
    [q, dq, u_ref]
}

/// The motion inputs of every human capsule, one block of [`HUMAN_INPUTS`] after the other.
fn human_inputs(t: &mut VariableTable, human: &HumanDescription) -> Vec<Range<u32>> {
    let whats = [
        "segment endpoint a",
        "segment endpoint b",
        "velocity of endpoint a",
        "velocity of endpoint b",
    ];
    let motions: Vec<Range<u32>> = (human.capsules.iter().enumerate())
        .map(|(i, spec)| {
            let (i1, part) = (i + 1, &spec.part);
            t.capsule_motion(i1, Causality::Input, whats, |what, axis| {
                format!("{what} of human capsule {i1} ({part}), world {axis}")
            })
        })
        .collect();
    // The controller reads the human inputs as one block of HUMAN_INPUTS per capsule.
    let first = motions.first().map_or(0, |m| m.start);
    for (i, m) in motions.iter().enumerate() {
        let at = first + (HUMAN_INPUTS * i) as u32;
        assert!(
            *m == (at..at + HUMAN_INPUTS as u32),
            "human capsule {i}'s inputs are not one block"
        );
    }
    motions
}

/// The outputs, each depending directly on every input.
fn outputs(
    t: &mut VariableTable,
    robot: &Robot,
    human: &HumanDescription,
    u_unit: &'static str,
    all_inputs: Range<u32>,
) -> OutputVrs {
    let inputs = std::slice::from_ref(&all_inputs);
    let u = t.real_vector(
        "u",
        robot.dof(),
        Causality::Output,
        u_unit,
        "safe control of joint",
    );
    let [phi, d, d_dot] = t.reals(
        Causality::Output,
        [
            ("phi", "1", "safety index of the critical pair"),
            (
                "d",
                "m",
                "surface distance of the critical pair (negative: overlap)",
            ),
            ("d_dot", "m/s", "rate of the critical distance"),
        ],
    );
    let active = t.boolean(
        "active",
        Causality::Output,
        "true when u differs from u_ref",
    );
    let [critical_robot, critical_human, status] = integer_outputs(t, robot, human);
    for out in [u.clone(), phi..phi + 1, d..d + 1, d_dot..d_dot + 1] {
        t.set_depends_on(ScalarType::Real, out, inputs);
    }
    for (ty, vrs) in [
        (ScalarType::Boolean, active..active + 1),
        (ScalarType::Integer, critical_robot..status + 1),
    ] {
        t.set_depends_on(ty, vrs.clone(), inputs);
        t.set_variability(ty, vrs, Variability::Discrete);
    }
    OutputVrs {
        u,
        phi,
        d,
        d_dot,
        active,
        critical_robot,
        critical_human,
        status,
    }
}

/// The Integer outputs `critical_robot`, `critical_human` (the critical pair's capsules) and
/// `status`.
fn integer_outputs(t: &mut VariableTable, robot: &Robot, human: &HumanDescription) -> [u32; 3] {
    let no_pair = Status::InvalidInput;
    let mut critical = |side: &str, count: usize| {
        t.integer(
            &format!("critical_{side}"),
            Causality::Output,
            (0, i32::try_from(count).unwrap_or(i32::MAX)),
            &format!(
                "{side} capsule of the critical pair (1-based); 0: no pair (status {} {})",
                no_pair.code(),
                no_pair.item_name()
            ),
        )
    };
    let critical_robot = critical("robot", robot.capsule_count());
    let critical_human = critical("human", human.capsules.len());
    let status = t.enumeration(
        "status",
        Causality::Output,
        Status::PassThrough,
        "what the controller did",
    );
    [critical_robot, critical_human, status]
}

/// The scalar Real parameters of [`REAL_PARAMETERS`], started at the default settings;
/// returns the first one's value reference.
fn real_parameters(
    t: &mut VariableTable,
    robot: &Robot,
    human: &HumanDescription,
    defaults: &SafetySettings,
) -> u32 {
    let uniform = human
        .capsules
        .iter()
        .map(|c| c.min_distance)
        .fold(f64::INFINITY, f64::min);
    let SafetyIndex::Quadratic { k_d } = defaults.index else {
        unreachable!("the default safety index is the quadratic one")
    };
    let SafetyIndex::General { c, k1 } = SafetyIndex::GENERAL_DEFAULT else {
        unreachable!("GENERAL_DEFAULT is the general form")
    };
    let starts = [
        uniform,
        defaults.gamma,
        k_d,
        c,
        k1,
        defaults.eta,
        robot.sample_time(),
        defaults.epsilon,
        0.0,
    ];
    let first = t.count(ScalarType::Real) as u32;
    for ((name, unit, what, tunable), start) in REAL_PARAMETERS.into_iter().zip(starts) {
        parameter(t, name, unit, what, start, tunable);
    }
    first
}

/// One Real parameter started at `start`, tunable or fixed.
fn parameter(
    t: &mut VariableTable,
    name: &str,
    unit: &'static str,
    what: &str,
    start: f64,
    tunable: bool,
) -> u32 {
    let vr = t.real(name, Causality::Parameter, unit, what);
    t.set_real_starts(vr..vr + 1, &[start]);
    if tunable {
        t.set_variability(ScalarType::Real, vr..vr + 1, Variability::Tunable);
    }
    vr
}

/// Each human capsule's `radius` and `dmin`, started at its description.
fn human_parameters(
    t: &mut VariableTable,
    human: &HumanDescription,
    motions: Vec<Range<u32>>,
) -> Vec<HumanVrs> {
    (motions.into_iter().zip(&human.capsules).enumerate())
        .map(|(i, (motion, spec))| {
            let (i1, part) = (i + 1, &spec.part);
            let radius_what = format!("radius of human capsule {i1} ({part})");
            let dmin_what = format!("minimum distance to human capsule {i1} ({part}), eq. (6)");
            let radius = format!("human[{i1}].radius");
            let dmin = format!("human[{i1}].dmin");
            HumanVrs {
                motion,
                radius: parameter(t, &radius, "m", &radius_what, spec.radius, true),
                dmin: parameter(t, &dmin, "m", &dmin_what, spec.min_distance, true),
            }
        })
        .collect()
}

/// The joint limits: parameters started at the robot's own limits.
fn joint_limits(t: &mut VariableTable, robot: &Robot, u_unit: &'static str) -> [Range<u32>; 4] {
    [
        ("u_max", u_unit, "input bound of joint", robot.u_max()),
        (
            "q_min",
            "rad",
            "lower position limit of joint",
            robot.q_min(),
        ),
        (
            "q_max",
            "rad",
            "upper position limit of joint",
            robot.q_max(),
        ),
        ("dq_max", "rad/s", "speed limit of joint", robot.dq_max()),
    ]
    .map(|(name, unit, what, limits)| {
        let vrs = t.real_vector(name, robot.dof(), Causality::Parameter, unit, what);
        t.set_real_starts(vrs.clone(), &limits.as_slice()[..robot.dof()]);
        vrs
    })
}

/// The tunable enumeration parameters `criterion`, `velocity_source` and `index_form`.
fn mode_parameters(t: &mut VariableTable, robot: &Robot, defaults: &SafetySettings) -> [u32; 3] {
    let default_criterion = match robot.input_kind() {
        InputKind::Acceleration => Criterion::ForwardLooking,
        InputKind::Torque => Criterion::Both,
    };
    let modes = [
        t.enumeration(
            "criterion",
            Causality::Parameter,
            default_criterion,
            "when to modify the control",
        ),
        t.enumeration(
            "velocity_source",
            Causality::Parameter,
            defaults.velocity_source,
            "where the human velocities come from",
        ),
        t.enumeration(
            "index_form",
            Causality::Parameter,
            IndexForm::of(&defaults.index),
            "form of the safety index",
        ),
    ];
    for vr in modes {
        t.set_variability(ScalarType::Integer, vr..vr + 1, Variability::Tunable);
    }
    modes
}
