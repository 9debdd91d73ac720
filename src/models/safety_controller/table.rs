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
    pub(super) a: Range<u32>,
    pub(super) b: Range<u32>,
    pub(super) va: Range<u32>,
    pub(super) vb: Range<u32>,
    pub(super) radius: u32,
    pub(super) dmin: u32,
}

/// Value references of the controller's variables, declared once.
#[derive(Clone, Debug)]
pub(super) struct ControllerVrs {
    pub(super) q: Range<u32>,
    pub(super) dq: Range<u32>,
    pub(super) u_ref: Range<u32>,
    pub(super) human: Vec<HumanVrs>,
    pub(super) u: Range<u32>,
    pub(super) phi: u32,
    pub(super) d: u32,
    pub(super) d_dot: u32,
    pub(super) active: u32,
    pub(super) critical_robot: u32,
    pub(super) critical_human: u32,
    pub(super) status: u32,
    pub(super) dmin: u32,
    pub(super) gamma: u32,
    pub(super) k_d: u32,
    pub(super) c: u32,
    pub(super) k1: u32,
    pub(super) eta: u32,
    pub(super) dt: u32,
    pub(super) epsilon: u32,
    pub(super) horizon: u32,
    pub(super) no_approach: u32,
    pub(super) criterion: u32,
    pub(super) velocity_source: u32,
    pub(super) index_form: u32,
    pub(super) u_max: Range<u32>,
    pub(super) q_min: Range<u32>,
    pub(super) q_max: Range<u32>,
    pub(super) dq_max: Range<u32>,
}

/// The variable table of the DESIGN.md contract.
pub(super) fn controller_table(
    robot: &Robot,
    human: &HumanDescription,
) -> (VariableTable, ControllerVrs) {
    let n = robot.dof();
    let u_unit = match robot.input_kind() {
        InputKind::Acceleration => "rad/s2",
        InputKind::Torque => "N.m",
    };
    let mut t = VariableTable::new();
    let (q, dq) = t.joint_state_inputs(n);
    t.set_real_starts(q.clone(), &robot.home().as_slice()[..n]);
    let u_ref = t.real_vector(
        "u_ref",
        n,
        Causality::Input,
        u_unit,
        "baseline control of joint",
    );
    let mut humans = Vec::new();
    for (i, spec) in human.capsules.iter().enumerate() {
        let i1 = i + 1;
        let part = &spec.part;
        let mut coord = |name: &str, unit: &'static str, what: &str| {
            t.real_vector_with(
                &format!("human[{i1}].{name}"),
                3,
                Causality::Input,
                unit,
                |k| {
                    format!(
                        "{what} of human capsule {i1} ({part}), world {}",
                        ["x", "y", "z"][k - 1]
                    )
                },
            )
        };
        let a = coord("a", "m", "segment endpoint a");
        let b = coord("b", "m", "segment endpoint b");
        let va = coord("va", "m/s", "velocity of endpoint a");
        let vb = coord("vb", "m/s", "velocity of endpoint b");
        humans.push(HumanVrs {
            a,
            b,
            va,
            vb,
            radius: 0,
            dmin: 0,
        });
    }
    // The controller reads the human inputs as one block of HUMAN_INPUTS per capsule.
    let first = humans.first().map_or(0, |h| h.a.start);
    for (i, h) in humans.iter().enumerate() {
        let at = first + (HUMAN_INPUTS * i) as u32;
        let ranges = [&h.a, &h.b, &h.va, &h.vb];
        let consecutive = (0..4).all(|k| *ranges[k] == (at + 3 * k as u32..at + 3 * k as u32 + 3));
        assert!(consecutive, "human capsule {i}'s inputs are not one block");
    }
    // Every input (q, dq, u_ref, human capsules) is one consecutive block of value references.
    let all_inputs = q.start..humans.last().map_or(u_ref.end, |h| h.vb.end);
    let inputs = std::slice::from_ref(&all_inputs);
    let u = t.real_vector("u", n, Causality::Output, u_unit, "safe control of joint");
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
    let robot_capsules = i32::try_from(robot.capsule_count()).unwrap_or(i32::MAX);
    let human_capsules = i32::try_from(human.capsules.len()).unwrap_or(i32::MAX);
    let no_pair = Status::InvalidInput;
    let critical_robot = t.integer(
        "critical_robot",
        Causality::Output,
        (0, robot_capsules),
        &format!(
            "robot capsule of the critical pair (1-based); 0: no pair (status {} {})",
            no_pair.code(),
            no_pair.item_name()
        ),
    );
    let critical_human = t.integer(
        "critical_human",
        Causality::Output,
        (0, human_capsules),
        &format!(
            "human capsule of the critical pair (1-based); 0: no pair (status {} {})",
            no_pair.code(),
            no_pair.item_name()
        ),
    );
    let status = t.enumeration(
        "status",
        Causality::Output,
        Status::PassThrough,
        "what the controller did",
    );
    for out in [u.clone(), phi..phi + 1, d..d + 1, d_dot..d_dot + 1] {
        t.set_depends_on(ScalarType::Real, out, inputs);
    }
    t.set_depends_on(ScalarType::Boolean, active..active + 1, inputs);
    t.set_depends_on(ScalarType::Integer, critical_robot..status + 1, inputs);
    t.set_variability(
        ScalarType::Integer,
        critical_robot..status + 1,
        Variability::Discrete,
    );
    t.set_variability(
        ScalarType::Boolean,
        active..active + 1,
        Variability::Discrete,
    );

    let defaults = SafetySettings::new(Vec::new(), Vec::new(), robot.sample_time());
    let uniform = human
        .capsules
        .iter()
        .map(|c| c.min_distance)
        .fold(f64::INFINITY, f64::min);
    let mut param = |name: &str, unit: &'static str, what: &str, start: f64, tunable: bool| {
        let vr = t.real(name, Causality::Parameter, unit, what);
        t.set_real_starts(vr..vr + 1, &[start]);
        if tunable {
            t.set_variability(ScalarType::Real, vr..vr + 1, Variability::Tunable);
        }
        vr
    };
    let SafetyIndex::Quadratic { k_d: k_d_start } = defaults.index else {
        unreachable!("the default safety index is the quadratic one")
    };
    let SafetyIndex::General {
        c: c_start,
        k1: k1_start,
    } = SafetyIndex::GENERAL_DEFAULT
    else {
        unreachable!("GENERAL_DEFAULT is the general form")
    };
    let dmin = param(
        "dmin",
        "m",
        "uniform minimum distance: floor of every human[i].dmin",
        uniform,
        true,
    );
    let gamma = param(
        "gamma",
        "1",
        "margin of the safe set, D = dmin^2 (1 + gamma)",
        defaults.gamma,
        true,
    );
    let k_d = param(
        "k_d",
        "s",
        "weight of d_dot in phi = D - d^2 - k_d d_dot",
        k_d_start,
        true,
    );
    let c = param(
        "c",
        "1",
        "exponent c of the general safety index (index_form 2)",
        c_start,
        true,
    );
    let k1 = param(
        "k1",
        "s",
        "gain k1 of the general safety index (index_form 2)",
        k1_start,
        true,
    );
    let eta = param(
        "eta",
        "1/s",
        "margin of the set of safe control, phi' <= -eta",
        defaults.eta,
        true,
    );
    let dt = param(
        "dt",
        "s",
        "controller sample time",
        robot.sample_time(),
        false,
    );
    let epsilon = param(
        "epsilon",
        "1",
        "probability left outside the predictor's confidence set",
        defaults.epsilon,
        true,
    );
    let horizon = param(
        "horizon",
        "s",
        "look-ahead of the forward-looking criterion, at least dt; 0: the time the slowest joint needs to stop from its enforced speed limit at its input bound alone",
        0.0,
        true,
    );
    for (i, (h, spec)) in humans.iter_mut().zip(&human.capsules).enumerate() {
        let i1 = i + 1;
        h.radius = param(
            &format!("human[{i1}].radius"),
            "m",
            &format!("radius of human capsule {i1} ({})", spec.part),
            spec.radius,
            true,
        );
        h.dmin = param(
            &format!("human[{i1}].dmin"),
            "m",
            &format!(
                "minimum distance to human capsule {i1} ({}), eq. (6)",
                spec.part
            ),
            spec.min_distance,
            true,
        );
    }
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
    // The joint limits: parameters started at the robot's own limits.
    let [u_max, q_min, q_max, dq_max] = [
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
        let vrs = t.real_vector(name, n, Causality::Parameter, unit, what);
        t.set_real_starts(vrs.clone(), &limits.as_slice()[..n]);
        vrs
    });
    let default_criterion = match robot.input_kind() {
        InputKind::Acceleration => Criterion::ForwardLooking,
        InputKind::Torque => Criterion::Both,
    };
    let criterion = t.enumeration(
        "criterion",
        Causality::Parameter,
        default_criterion,
        "when to modify the control",
    );
    let velocity_source = t.enumeration(
        "velocity_source",
        Causality::Parameter,
        defaults.velocity_source,
        "where the human velocities come from",
    );
    let index_form = t.enumeration(
        "index_form",
        Causality::Parameter,
        IndexForm::of(&defaults.index),
        "form of the safety index",
    );
    for vr in [criterion, velocity_source, index_form] {
        t.set_variability(ScalarType::Integer, vr..vr + 1, Variability::Tunable);
    }
    let vr = ControllerVrs {
        q,
        dq,
        u_ref,
        human: humans,
        u,
        phi,
        d,
        d_dot,
        active,
        critical_robot,
        critical_human,
        status,
        dmin,
        gamma,
        k_d,
        c,
        k1,
        eta,
        dt,
        epsilon,
        horizon,
        no_approach,
        criterion,
        velocity_source,
        index_form,
        u_max,
        q_min,
        q_max,
        dq_max,
    };
    (t, vr)
}
