//! What goes into and comes out of one safety step (the DESIGN.md contract).

use std::fmt;

use crate::geometry::CapsuleMotion;
use crate::robot::JointVector;

/// Inputs of one safety step.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerInputs {
    /// Joint positions (rad).
    pub q: JointVector,
    /// Joint velocities (rad/s).
    pub dq: JointVector,
    /// Baseline control (rad/s^2 or N.m).
    pub u_ref: JointVector,
    /// Human capsules (endpoints and their velocities), in the order of the human description.
    pub human: Vec<CapsuleMotion>,
}

impl ControllerInputs {
    /// All-zero inputs for `human_capsules` capsules.
    pub fn new(human_capsules: usize) -> Self {
        Self {
            q: JointVector::zeros(),
            dq: JointVector::zeros(),
            u_ref: JointVector::zeros(),
            human: vec![CapsuleMotion::default(); human_capsules],
        }
    }
}

/// What the controller did (the `status` output).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// `u = u_ref`.
    PassThrough = 0,
    /// `u` is the minimally modified safe control.
    Modified = 1,
    /// Modified with a relaxed margin `eta` (or without joint-limit rows).
    Relaxed = 2,
    /// No feasible safe control: braking within the input bounds.
    NoFeasible = 3,
    /// Invalid input: braking (or zero control when the state itself is invalid).
    InvalidInput = 4,
}

/// Outputs of one safety step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerOutputs {
    /// Control to apply (same unit as `u_ref`).
    pub u: JointVector,
    /// Safety index of the critical pair.
    pub phi: f64,
    /// Surface distance of the critical pair (m); with a uniform `dmin` the minimum distance.
    pub d: f64,
    /// Its rate (m/s).
    pub d_dot: f64,
    /// Whether `u` differs from `u_ref`.
    pub active: bool,
    /// 1-based robot capsule of the critical pair (0: none).
    pub critical_robot: u32,
    /// 1-based human capsule of the critical pair (0: none).
    pub critical_human: u32,
    /// What the controller did.
    pub status: Status,
}

impl Default for ControllerOutputs {
    fn default() -> Self {
        Self {
            u: JointVector::zeros(),
            phi: 0.0,
            d: 0.0,
            d_dot: 0.0,
            active: false,
            critical_robot: 0,
            critical_human: 0,
            status: Status::PassThrough,
        }
    }
}

/// An input signal, for naming the bad one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Signal {
    /// `q[j]`.
    Q,
    /// `dq[j]`.
    Dq,
    /// `u_ref[j]`.
    URef,
    /// `human[i].a`.
    HumanA,
    /// `human[i].b`.
    HumanB,
    /// `human[i].va`.
    HumanVa,
    /// `human[i].vb`.
    HumanVb,
    /// `human[i].radius`.
    HumanRadius,
}

/// Why an input was rejected (status 4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InvalidInput {
    /// Which signal.
    pub signal: Signal,
    /// 0-based index (joint or human capsule).
    pub index: usize,
    /// The offending value (first bad component).
    pub value: f64,
    /// What is wrong with it.
    pub why: &'static str,
}

impl fmt::Display for InvalidInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let i = self.index + 1;
        let name = match self.signal {
            Signal::Q => format!("q[{i}]"),
            Signal::Dq => format!("dq[{i}]"),
            Signal::URef => format!("u_ref[{i}]"),
            Signal::HumanA => format!("human[{i}].a"),
            Signal::HumanB => format!("human[{i}].b"),
            Signal::HumanVa => format!("human[{i}].va"),
            Signal::HumanVb => format!("human[{i}].vb"),
            Signal::HumanRadius => format!("human[{i}].radius"),
        };
        write!(f, "invalid input {name} = {}: {}", self.value, self.why)
    }
}
