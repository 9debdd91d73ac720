//! Human motion source `Human_<human>`: capsule endpoints and their exact velocities from a
//! scripted scenario, as functions of the communication time.
//!
//! Scenarios are defined around the origin and moved to (`center_x`, `center_y`); a replayed
//! CSV is in world coordinates and is not moved.

use std::ops::Range;

use serde::{Deserialize, Serialize};

use super::enumerations::{Coded, ScenarioKind, SCENARIO};
use super::model_core::{core_and_state_values, Model, ModelCore};
use super::state::{self, f64_bits, Values};
use super::variables::{Causality, ScalarType, VariableTable};
use super::{FmuConfig, FmuModel, ModelError, Phase};
use crate::human::{
    body10_motion, disk_motion, Approach, ApproachParams, CapsuleMotion, EllipseParams,
    HumanDescription, RandomGoals, RandomGoalsParams, Scenario, Trajectory, DEFAULT_HORIZON_S,
};

/// Communication step size the model description suggests (s): the authors' 20 Hz. The
/// outputs are exact functions of time, so any step is as accurate.
pub const DEFAULT_STEP_SIZE: f64 = 0.05;

/// Angular rate of the ellipse scenario (rad/s): the authors' 0.02 rad per 20 Hz step.
const ELLIPSE_RATE: f64 = 0.4;

/// Which capsule model the source drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Body {
    /// The 10-capsule standing human.
    Body10,
    /// One sphere at z = 0 (planar case).
    Disk,
}

/// Value references of the source's variables.
#[derive(Clone, Debug)]
struct HumanVrs {
    /// Per capsule, `a`, `b`, `va`, `vb`: twelve consecutive references.
    capsules: Vec<Range<u32>>,
    scenario: u32,
    seed: u32,
    replay_file: u32,
    center_x: u32,
    center_y: u32,
    radius: u32,
    speed: u32,
}

/// Largest |centre coordinate| and radius of a scripted motion (m).
pub const SCENE_EXTENT: f64 = 1.0e3;

/// Everything that changes while the source runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct HumanState {
    values: Values,
    /// Current time (s).
    #[serde(with = "f64_bits")]
    time: f64,
    /// The replay CSV as read at initialization, so a restored state needs no file.
    replay_text: Option<String>,
    /// Whether initialization has been left (the scenario of the parameters is active).
    initialized: bool,
}

/// The human motion source FMU model.
pub struct HumanSource {
    body: Body,
    core: ModelCore,
    vr: HumanVrs,
    scenario: Scenario,
    initial: HumanState,
    state: HumanState,
}

impl HumanSource {
    /// Source for `human` (`body10` or `disk`), showing the default ellipse at t = 0.
    pub fn new(human: &HumanDescription) -> Result<Self, ModelError> {
        let body = match human.name.as_str() {
            "body10" if human.capsules.len() == 10 => Body::Body10,
            "disk" if human.capsules.len() == 1 => Body::Disk,
            other => {
                return Err(ModelError::Config(format!(
                    "no motion model for human '{other}' with {} capsules (known: body10, disk)",
                    human.capsules.len()
                )))
            }
        };
        let (table, vr) = human_table(body, human);
        let values = Values::from_starts(&table);
        let initial = HumanState {
            values,
            time: 0.0,
            replay_text: None,
            initialized: false,
        };
        let mut source = HumanSource {
            body,
            core: ModelCore::new(table),
            vr,
            scenario: Scenario::ellipse(),
            state: initial.clone(),
            initial,
        };
        source.scenario = source.build_scenario()?;
        source.write_outputs();
        source.initial = source.state.clone();
        Ok(source)
    }

    /// The scenario the current parameters select (reads the replay file if not yet read).
    fn build_scenario(&mut self) -> Result<Scenario, ModelError> {
        let values = &self.state.values;
        let id = values.integers[self.vr.scenario as usize];
        let seed = values.integers[self.vr.seed as usize];
        let center = [
            values.reals[self.vr.center_x as usize],
            values.reals[self.vr.center_y as usize],
        ];
        let radius = values.reals[self.vr.radius as usize];
        let invalid = |name: &str, value: String, why: String| ModelError::InvalidValue {
            name: name.into(),
            value,
            why,
        };
        let Some(kind) = ScenarioKind::from_code(id) else {
            return Err(invalid(
                "scenario",
                id.to_string(),
                format!("must be one of {}: {}", SCENARIO.name, SCENARIO.listing()),
            ));
        };
        let scenario = match kind {
            ScenarioKind::Ellipse => Scenario::Ellipse(EllipseParams {
                center: [0.0, 0.0],
                semi_axes: [2.0 * radius, radius],
                angular_rate: ELLIPSE_RATE,
            }),
            ScenarioKind::Approach => {
                let approach = Approach::new(approach_params(self.body))
                    .map_err(|e| invalid("scenario", id.to_string(), e.to_string()))?;
                Scenario::Approach(approach)
            }
            ScenarioKind::RandomGoals => {
                let speed = values.reals[self.vr.speed as usize];
                if !(speed > 0.0 && speed <= MAX_SPEED) {
                    let why = format!("must be in (0, {MAX_SPEED}] m/s");
                    return Err(invalid("speed", speed.to_string(), why));
                }
                let params = RandomGoalsParams {
                    max_speed: speed,
                    ..random_goal_params(self.body)
                };
                let goals = RandomGoals::with_params(params, seed as u32 as u64, DEFAULT_HORIZON_S)
                    .map_err(|e| invalid("seed", seed.to_string(), e.to_string()))?;
                Scenario::RandomGoals(goals)
            }
            ScenarioKind::Replay => {
                let text = self.replay_text()?;
                let trajectory = Trajectory::from_csv(&text).map_err(|e| {
                    let file = &self.state.values.strings[self.vr.replay_file as usize];
                    invalid("replay_file", file.clone(), e.to_string())
                })?;
                self.state.replay_text = Some(text);
                return Ok(Scenario::Replay(trajectory));
            }
        };
        Ok(scenario.translated(center))
    }

    /// The replay CSV: the text read before (restored state) or the file named by `replay_file`.
    fn replay_text(&self) -> Result<String, ModelError> {
        if let Some(text) = &self.state.replay_text {
            return Ok(text.clone());
        }
        let file = &self.state.values.strings[self.vr.replay_file as usize];
        if file.is_empty() {
            return Err(ModelError::InvalidValue {
                name: "replay_file".into(),
                value: String::new(),
                why: format!(
                    "scenario {} ({}) needs a CSV file path",
                    ScenarioKind::Replay.code(),
                    ScenarioKind::Replay.item_name()
                ),
            });
        }
        std::fs::read_to_string(file).map_err(|e| ModelError::InvalidValue {
            name: "replay_file".into(),
            value: file.clone(),
            why: format!("cannot read: {e}"),
        })
    }

    /// The capsule motions at the current time.
    fn motions(&self, out: &mut [CapsuleMotion; 10]) -> usize {
        let (pose, rate) = self.scenario.sample(self.state.time);
        match self.body {
            Body::Body10 => {
                *out = body10_motion(&pose, &rate);
                10
            }
            Body::Disk => {
                out[0] = disk_motion(pose.x, pose.y, rate.x, rate.y);
                1
            }
        }
    }

    /// Write the outputs for the current time.
    fn write_outputs(&mut self) {
        let mut motions = [CapsuleMotion::default(); 10];
        let count = self.motions(&mut motions);
        let values = &mut self.state.values;
        for (vrs, m) in self.vr.capsules.iter().zip(&motions[..count]) {
            for (k, v) in [m.a, m.b, m.va, m.vb].iter().enumerate() {
                let first = vrs.start + 3 * k as u32;
                values.write_reals(&(first..first + 3), v.as_slice());
            }
        }
    }
}

/// The approach scenario of each body, towards the origin from +x at 1.6 m/s.
fn approach_params(body: Body) -> ApproachParams {
    match body {
        Body::Body10 => ApproachParams::default(),
        // The disk has no arm: it walks into the planar arm's workspace (reach 0.535 m) and
        // stops 0.25 m from the base, then leaves.
        Body::Disk => ApproachParams {
            start_distance: 1.5,
            stop_distance: 0.25,
            leave_distance: 1.5,
            ..ApproachParams::default()
        },
    }
}

/// Fastest walking speed the `speed` parameter accepts (m/s): the controller's plausibility
/// limit for a human point.
const MAX_SPEED: f64 = 15.0;

/// The random-goal scenario of each body, around the origin (its `max_speed` is the default
/// of the `speed` parameter).
fn random_goal_params(body: Body) -> RandomGoalsParams {
    match body {
        // The robot's base column cannot move out of the way: the human keeps 0.9 m from its
        // axis (base capsule 0.15 m + arm span 0.37 m + dmin 0.2 m, and some room).
        Body::Body10 => RandomGoalsParams {
            inner_radius: 0.9,
            ..RandomGoalsParams::default()
        },
        // Goals over the planar arm's workspace, at a hand's pace; no arm to reach with. The
        // disk keeps 0.3 m from the base joint: link 1 (0.32 m) turns about it and cannot get
        // out of the way of a disk that passes over the pivot.
        Body::Disk => RandomGoalsParams {
            inner_radius: 0.3,
            outer_radius: 0.8,
            max_speed: 0.5,
            reach_radius: 0.0,
            ..RandomGoalsParams::default()
        },
    }
}

/// Variables of the source: capsule outputs and the scenario parameters.
fn human_table(body: Body, human: &HumanDescription) -> (VariableTable, HumanVrs) {
    let mut t = VariableTable::new();
    let whats = [
        "endpoint a",
        "endpoint b",
        "the velocity of endpoint a",
        "the velocity of endpoint b",
    ];
    let capsules = (human.capsules.iter().enumerate())
        .map(|(i, spec)| {
            let part = &spec.part;
            t.capsule_motion(i + 1, Causality::Output, whats, |what, axis| {
                format!("{axis} of {what} of the {part} capsule axis (world frame)")
            })
        })
        .collect();
    let [scenario, seed, replay_file] = scenario_parameters(&mut t);
    let [center_x, center_y, radius, speed] = scene_parameters(&mut t, body);
    let vr = HumanVrs {
        capsules,
        scenario,
        seed,
        replay_file,
        center_x,
        center_y,
        radius,
        speed,
    };
    (t, vr)
}

/// The choice of motion: `scenario`, `seed` and `replay_file`.
fn scenario_parameters(t: &mut VariableTable) -> [u32; 3] {
    let scenario = t.enumeration(
        "scenario",
        Causality::Parameter,
        ScenarioKind::Ellipse,
        "scripted motion",
    );
    let seed = t.integer(
        "seed",
        Causality::Parameter,
        (0, i32::MAX),
        &format!(
            "seed of scenario {} ({})",
            ScenarioKind::RandomGoals.code(),
            ScenarioKind::RandomGoals.item_name()
        ),
    );
    t.set_integer_start(seed, 1);
    let replay_file = t.string_parameter(
        "replay_file",
        "",
        &format!(
            "CSV file replayed by scenario {} ({}): header time,x,y,yaw[,arm_reach]; world coordinates",
            ScenarioKind::Replay.code(),
            ScenarioKind::Replay.item_name()
        ),
    );
    [scenario, seed, replay_file]
}

/// Where and how big the scripted motion is: `center_x`, `center_y`, `radius` and `speed`.
fn scene_parameters(t: &mut VariableTable, body: Body) -> [u32; 4] {
    // Defaults: the authors' ellipse around the m16ib base; for the disk, an ellipse around the
    // planar arm's base (-0.3, -0.3) that crosses its 0.535 m workspace twice a lap.
    let (center, radius) = match body {
        Body::Body10 => ([0.0, 0.0], 1.0),
        Body::Disk => ([-0.3, -0.3], 0.35),
    };
    let [center_x, center_y] = t.reals(
        Causality::Parameter,
        [
            ("center_x", "m", "x of the centre of the scripted motion"),
            ("center_y", "m", "y of the centre of the scripted motion"),
        ],
    );
    t.set_real_starts(center_x..center_y + 1, &center);
    // Within the 1 km a human point may be from the origin (the controller's input range), so
    // no position the scenarios compute overflows.
    t.set_bounds(
        ScalarType::Real,
        center_x..center_y + 1,
        &[(-SCENE_EXTENT, SCENE_EXTENT); 2],
    );
    let radius_vr = t.real(
        "radius",
        Causality::Parameter,
        "m",
        "size of the ellipse scenario: semi-axes (2 radius, radius)",
    );
    t.set_real_starts(radius_vr..radius_vr + 1, &[radius]);
    t.set_bounds(
        ScalarType::Real,
        radius_vr..radius_vr + 1,
        &[(0.0, SCENE_EXTENT)],
    );
    let speed = t.real(
        "speed",
        Causality::Parameter,
        "m/s",
        &format!(
            "peak walking speed of scenario {} ({})",
            ScenarioKind::RandomGoals.code(),
            ScenarioKind::RandomGoals.item_name()
        ),
    );
    t.set_real_starts(speed..speed + 1, &[random_goal_params(body).max_speed]);
    t.set_bounds(ScalarType::Real, speed..speed + 1, &[(0.0, MAX_SPEED)]);
    [center_x, center_y, radius_vr, speed]
}

impl Model for HumanSource {
    core_and_state_values!();

    fn after_set(&mut self, ty: ScalarType, _vr: u32, _phase: Phase) -> Result<(), ModelError> {
        if ty == ScalarType::String {
            // A new path must be read again.
            self.state.replay_text = None;
        }
        Ok(())
    }

    fn initialize(&mut self, start_time: f64) -> Result<(), ModelError> {
        self.state.replay_text = None;
        self.scenario = self.build_scenario()?;
        self.state.time = start_time;
        self.state.initialized = true;
        self.write_outputs();
        Ok(())
    }

    fn step(&mut self, time: f64, step: f64) -> Result<(), ModelError> {
        self.state.time = time + step;
        self.write_outputs();
        Ok(())
    }

    fn reset_state(&mut self) {
        self.state = self.initial.clone();
        self.scenario = Scenario::ellipse();
        if let Ok(scenario) = self.build_scenario() {
            self.scenario = scenario;
        }
    }

    fn save(&self) -> Vec<u8> {
        state::to_bytes(&self.state)
    }

    fn load(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let restored = state::restore(bytes, &self.core.table, |s: &HumanState| &s.values)?;
        let previous = std::mem::replace(&mut self.state, restored);
        if !self.state.initialized {
            // Before initialization the outputs show the start-value scenario, or the default
            // ellipse when that cannot be built yet (e.g. a replay file not set).
            self.scenario = self
                .build_scenario()
                .unwrap_or_else(|_| Scenario::ellipse());
            return Ok(());
        }
        match self.build_scenario() {
            Ok(scenario) => {
                self.scenario = scenario;
                Ok(())
            }
            Err(e) => {
                self.state = previous;
                Err(e)
            }
        }
    }
}

/// Build the human source of a configuration (which must name a human).
pub(super) fn build(config: &FmuConfig) -> Result<Box<dyn FmuModel>, ModelError> {
    let human = config
        .human
        .as_ref()
        .ok_or_else(|| ModelError::Config("Human needs a human description".into()))?;
    Ok(Box::new(HumanSource::new(human)?))
}
