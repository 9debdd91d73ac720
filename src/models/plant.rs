//! ArmPlant: the robot itself, driven by its input u.
//!
//! Acceleration robots are a double integrator per joint, stepped exactly with u held over the
//! communication step. Torque robots integrate M(q) q'' + N(q, q') = tau with fixed-step RK4 and
//! internal steps of at most [`MAX_INTERNAL_STEP`], at most [`MAX_INTERNAL_STEPS`] of them per
//! communication step (so a step is at most 100 s long, and answers within about a second).

use std::ops::Range;

use serde::{Deserialize, Serialize};

use super::model_core::{core_and_state_values, Model, ModelCore};
use super::state::{self, f64_bits, Values};
use super::variables::{Causality, ScalarType, VariableTable};
use super::{FmuConfig, FmuModel, ModelError, Phase};
use crate::robot::{InputKind, JointVector, Robot};

/// Longest internal RK4 step of a torque-driven plant (s).
pub const MAX_INTERNAL_STEP: f64 = 1e-3;
/// Most internal RK4 steps in one communication step of a torque-driven plant: a longer step
/// is refused (it would take unbounded time), a shorter one is cut into this many or fewer.
pub const MAX_INTERNAL_STEPS: u32 = 100_000;

/// Value references of the plant's variables.
#[derive(Clone, Debug)]
struct PlantVrs {
    u: Range<u32>,
    q: Range<u32>,
    dq: Range<u32>,
    q0: Range<u32>,
    dq0: Range<u32>,
}

/// Everything that changes while the plant runs (the variable values hold q, dq and u).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct PlantState {
    values: Values,
    /// Current time (s).
    #[serde(with = "f64_bits")]
    time: f64,
}

/// The robot plant FMU model `ArmPlant_<robot>`.
pub struct ArmPlant {
    robot: Robot,
    core: ModelCore,
    vr: PlantVrs,
    initial: PlantState,
    state: PlantState,
}

impl ArmPlant {
    /// Plant of `robot`, initial state home posture at rest.
    pub fn new(robot: Robot) -> Self {
        let (table, vr) = plant_table(&robot);
        let initial = PlantState {
            values: Values::from_starts(&table),
            time: 0.0,
        };
        let mut plant = ArmPlant {
            robot,
            core: ModelCore::new(table),
            vr,
            state: initial.clone(),
            initial,
        };
        plant.copy_initial_state();
        plant.initial = plant.state.clone();
        plant
    }

    /// Current time (s).
    pub fn time(&self) -> f64 {
        self.state.time
    }

    /// The state outputs start from the parameters q0, dq0 (they are `calculated` from them).
    fn copy_initial_state(&mut self) {
        let values = &mut self.state.values;
        for (from, to) in [(&self.vr.q0, &self.vr.q), (&self.vr.dq0, &self.vr.dq)] {
            for (src, dst) in from.clone().zip(to.clone()) {
                values.reals[dst as usize] = values.reals[src as usize];
            }
        }
    }

    fn joint_vector(&self, vrs: &Range<u32>) -> JointVector {
        let mut v = JointVector::zeros();
        self.state.values.read_reals(vrs, v.as_mut_slice());
        v
    }

    /// Advance (q, dq) by `step` seconds with the current input held.
    fn integrate(&mut self, step: f64) -> Result<(), ModelError> {
        let mut q = self.joint_vector(&self.vr.q);
        let mut dq = self.joint_vector(&self.vr.dq);
        let u = self.joint_vector(&self.vr.u);
        match self.robot.input_kind() {
            InputKind::Acceleration => {
                // Exact for a double integrator with piecewise-constant input.
                q += dq * step + u * (0.5 * step * step);
                dq += u * step;
            }
            InputKind::Torque => {
                let n = internal_steps(step)?;
                (q, dq) = self
                    .robot
                    .held_input_motion((&q, &dq), &u, step, n)
                    .map_err(|e| ModelError::Config(e.to_string()))?;
            }
        }
        let n = self.robot.dof();
        if q.iter().chain(dq.iter()).any(|x| !x.is_finite()) {
            return Err(ModelError::InvalidValue {
                name: "q".into(),
                value: "non-finite".into(),
                why: "the plant state diverged".into(),
            });
        }
        self.state
            .values
            .write_reals(&self.vr.q, &q.as_slice()[..n]);
        self.state
            .values
            .write_reals(&self.vr.dq, &dq.as_slice()[..n]);
        Ok(())
    }
}

/// How many internal RK4 steps of at most [`MAX_INTERNAL_STEP`] cover `step` seconds; a step
/// that would need more than [`MAX_INTERNAL_STEPS`] is refused.
fn internal_steps(step: f64) -> Result<u32, ModelError> {
    let needed = (step / MAX_INTERNAL_STEP).ceil().max(1.0);
    if needed > f64::from(MAX_INTERNAL_STEPS) || needed.is_nan() {
        return Err(ModelError::InvalidValue {
            name: "communication step".into(),
            value: format!("{step} s"),
            why: format!(
                "needs {needed:e} internal RK4 steps of at most {MAX_INTERNAL_STEP} s, more than the cap of {MAX_INTERNAL_STEPS} (a step of at most {} s)",
                f64::from(MAX_INTERNAL_STEPS) * MAX_INTERNAL_STEP
            ),
        });
    }
    Ok(needed as u32)
}

/// Variables of the plant: inputs u, state outputs q, dq, initial-state parameters q0, dq0.
fn plant_table(robot: &Robot) -> (VariableTable, PlantVrs) {
    let n = robot.dof();
    let (u_unit, u_what) = match robot.input_kind() {
        InputKind::Acceleration => ("rad/s2", "commanded acceleration of joint"),
        InputKind::Torque => ("N.m", "applied torque of joint"),
    };
    let mut t = VariableTable::new();
    let u = t.real_vector("u", n, Causality::Input, u_unit, u_what);
    let q = t.real_vector("q", n, Causality::Output, "rad", "position of joint");
    let dq = t.real_vector("dq", n, Causality::Output, "rad/s", "speed of joint");
    let [q0, dq0] = t.real_vectors(
        n,
        Causality::Parameter,
        [
            ("q0", "rad", "initial position of joint"),
            ("dq0", "rad/s", "initial speed of joint"),
        ],
    );
    t.set_real_starts(q0.clone(), &robot.home().as_slice()[..n]);
    let limits: Vec<(f64, f64)> = (0..n)
        .map(|j| (robot.q_min()[j], robot.q_max()[j]))
        .collect();
    t.set_bounds(ScalarType::Real, q0.clone(), &limits);
    // q and dq are states: they depend on no input directly (u acts through the integration).
    (t, PlantVrs { u, q, dq, q0, dq0 })
}

impl Model for ArmPlant {
    core_and_state_values!();

    fn after_set(&mut self, ty: ScalarType, vr: u32, phase: Phase) -> Result<(), ModelError> {
        let is_initial = self.vr.q0.contains(&vr) || self.vr.dq0.contains(&vr);
        if ty == ScalarType::Real && is_initial && phase != Phase::Running {
            self.copy_initial_state();
        }
        Ok(())
    }

    fn initialize(&mut self, start_time: f64) -> Result<(), ModelError> {
        self.copy_initial_state();
        self.state.time = start_time;
        Ok(())
    }

    fn step(&mut self, time: f64, step: f64) -> Result<(), ModelError> {
        self.integrate(step)?;
        self.state.time = time + step;
        Ok(())
    }

    fn reset_state(&mut self) {
        self.state = self.initial.clone();
    }

    fn save(&self) -> Vec<u8> {
        state::to_bytes(&self.state)
    }

    fn load(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let restored = state::restore(bytes, &self.core.table, |s: &PlantState| &s.values)?;
        self.state = restored;
        Ok(())
    }
}

/// Build the plant of a configuration (which must name a robot).
pub(super) fn build(config: &FmuConfig) -> Result<Box<dyn FmuModel>, ModelError> {
    Ok(Box::new(ArmPlant::new(config.required_robot()?)))
}
