//! The SafetyController FMU models (m16ib and planar2) through the `FmuModel` trait: the
//! outputs equal the library `Controller` on the same inputs, faults give a logged safe stop,
//! parameters follow their variability, and state save/load and reset are exact.

mod common;

use std::collections::HashMap;

use common::{assert_same_discrete_outputs, vr};

use corobot_safety::geometry::{capsule_distance, Capsule};
use corobot_safety::human::{
    body10_motion, disk_motion, HumanDescription, HumanPose, HumanPoseRate,
};
use corobot_safety::models::{
    builtin_configs, FmuConfig, FmuModel, LogCategory, ModelError, ModelKind, Phase, ScalarType,
    Start,
};
use corobot_safety::robot::{InputKind, JointVector, Robot};
use corobot_safety::safety::{
    Controller, ControllerInputs, ControllerOutputs, Criterion, SafetySettings, Status,
    VelocitySource,
};

/// One SafetyController FMU and the descriptions it was built from.
struct Fixture {
    config: FmuConfig,
    robot: Robot,
    human: HumanDescription,
}

impl Fixture {
    fn new(robot_name: &str) -> Fixture {
        let config = builtin_configs()
            .into_iter()
            .find(|c| {
                c.kind == ModelKind::SafetyController
                    && c.robot.as_ref().is_some_and(|r| r.name == robot_name)
            })
            .expect("a built-in SafetyController for this robot");
        let robot = Robot::new(config.robot.clone().unwrap()).unwrap();
        let human = config.human.clone().unwrap();
        Fixture {
            config,
            robot,
            human,
        }
    }

    fn n(&self) -> usize {
        self.robot.dof()
    }

    fn model(&self) -> Box<dyn FmuModel> {
        self.config.build().expect("the model builds")
    }

    /// The library controller with the settings DESIGN.md and the descriptions give: per-capsule
    /// radii and minimum distances, the robot's sample time, the library defaults otherwise,
    /// forward-looking for acceleration input and both criteria for torque input.
    fn reference(&self, source: VelocitySource) -> Controller {
        let radius = self.human.capsules.iter().map(|c| c.radius).collect();
        let dmin: Vec<f64> = self.human.capsules.iter().map(|c| c.min_distance).collect();
        let uniform = dmin.iter().copied().fold(f64::INFINITY, f64::min);
        let criterion = match self.robot.input_kind() {
            InputKind::Acceleration => Criterion::ForwardLooking,
            InputKind::Torque => Criterion::Both,
        };
        let settings = SafetySettings::new(radius, dmin, self.robot.sample_time())
            .dmin(uniform)
            .criterion(criterion)
            .velocity_source(source);
        Controller::new(self.robot.clone(), settings).unwrap()
    }
}

fn set(model: &mut dyn FmuModel, name: &str, value: f64, phase: Phase) -> Result<(), ModelError> {
    let r = vr(model, name);
    model.set_real(r, value, phase)
}

fn get(model: &mut dyn FmuModel, name: &str) -> f64 {
    let r = vr(model, name);
    model
        .get_real(r)
        .unwrap_or_else(|e| panic!("get {name}: {e}"))
}

fn get_int(model: &mut dyn FmuModel, name: &str) -> i32 {
    let r = vr(model, name);
    model
        .get_integer(r)
        .unwrap_or_else(|e| panic!("get {name}: {e}"))
}

fn set_int(model: &mut dyn FmuModel, name: &str, value: i32, phase: Phase) {
    let r = vr(model, name);
    model
        .set_integer(r, value, phase)
        .unwrap_or_else(|e| panic!("set {name}: {e}"));
}

/// Every input of `inputs` with its variable name.
fn named_inputs(n: usize, inputs: &ControllerInputs) -> Vec<(String, f64)> {
    let mut named = Vec::new();
    for j in 0..n {
        named.push((format!("q[{}]", j + 1), inputs.q[j]));
        named.push((format!("dq[{}]", j + 1), inputs.dq[j]));
        named.push((format!("u_ref[{}]", j + 1), inputs.u_ref[j]));
    }
    for (i, h) in inputs.human.iter().enumerate() {
        for (field, v) in [("a", h.a), ("b", h.b), ("va", h.va), ("vb", h.vb)] {
            for k in 0..3 {
                named.push((format!("human[{}].{field}[{}]", i + 1, k + 1), v[k]));
            }
        }
    }
    named
}

/// Write every input of `inputs` into the model by name (value references looked up once per
/// model table, as an importer would).
fn set_inputs(model: &mut dyn FmuModel, n: usize, inputs: &ControllerInputs) {
    let names: HashMap<String, u32> = model
        .variables()
        .iter()
        .map(|v| (v.name.clone(), v.value_reference))
        .collect();
    for (name, value) in named_inputs(n, inputs) {
        let r = *names
            .get(&name)
            .unwrap_or_else(|| panic!("no input {name}"));
        model
            .set_real(r, value, Phase::Running)
            .unwrap_or_else(|e| panic!("set {name}: {e}"));
    }
}

/// The outputs of the model, as the library type.
fn get_outputs(model: &mut dyn FmuModel, n: usize) -> ControllerOutputs {
    let mut out = ControllerOutputs::default();
    for j in 0..n {
        out.u[j] = get(model, &format!("u[{}]", j + 1));
    }
    out.phi = get(model, "phi");
    out.d = get(model, "d");
    out.d_dot = get(model, "d_dot");
    out.active = model.get_boolean(vr(model, "active")).unwrap();
    out.critical_robot = get_int(model, "critical_robot") as u32;
    out.critical_human = get_int(model, "critical_human") as u32;
    out.status = match get_int(model, "status") {
        0 => Status::PassThrough,
        1 => Status::Modified,
        2 => Status::Relaxed,
        3 => Status::NoFeasible,
        4 => Status::InvalidInput,
        other => panic!("status {other} is not in the contract"),
    };
    out
}

/// Bit-exact comparison of outputs (JointVector entries past dof included).
fn assert_same_outputs(got: &ControllerOutputs, want: &ControllerOutputs, what: &str) {
    let bits = |o: &ControllerOutputs| {
        let mut v: Vec<u64> = o.u.iter().map(|x| x.to_bits()).collect();
        v.extend([o.phi.to_bits(), o.d.to_bits(), o.d_dot.to_bits()]);
        v
    };
    assert_eq!(bits(got), bits(want), "{what}: {got:?} != {want:?}");
    assert_same_discrete_outputs(got, want, what);
}

/// A closed loop where the human comes close: the robot (simulated here, exactly) is driven
/// by a joint PD baseline towards a posture reaching at the human.
struct Scenario {
    robot: Robot,
    q: JointVector,
    dq: JointVector,
    goal: JointVector,
    gains: (f64, f64),
    step: usize,
    inputs: ControllerInputs,
}

impl Scenario {
    fn new(fixture: &Fixture) -> Scenario {
        let robot = fixture.robot.clone();
        let mut goal = robot.home();
        let gains = match robot.input_kind() {
            // Tilt the upper arm forward, down to the human's torso.
            InputKind::Acceleration => {
                goal[1] -= 0.6;
                (4.0, 4.0)
            }
            InputKind::Torque => {
                goal[0] -= 0.3;
                goal[1] -= 0.5;
                (3.0, 1.0)
            }
        };
        Scenario {
            q: robot.home(),
            dq: JointVector::zeros(),
            goal,
            gains,
            step: 0,
            inputs: ControllerInputs::new(fixture.human.capsules.len()),
            robot,
        }
    }

    /// Time of the current step (s).
    fn time(&self) -> f64 {
        self.step as f64 * self.robot.sample_time()
    }

    /// The inputs of the current step.
    fn inputs(&mut self) -> &ControllerInputs {
        let t = self.time();
        let (kp, kd) = self.gains;
        self.inputs.q = self.q;
        self.inputs.dq = self.dq;
        self.inputs.u_ref = (self.goal - self.q) * kp - self.dq * kd;
        match self.robot.input_kind() {
            InputKind::Acceleration => {
                // Walking towards the robot along -x, facing it, then standing.
                let speed = if t < 2.0 { -0.3 } else { 0.0 };
                let pose = HumanPose {
                    x: 2.4 + (-0.3) * t.min(2.0),
                    y: 0.1,
                    yaw: std::f64::consts::PI,
                    arm_reach: 0.0,
                };
                let rate = HumanPoseRate {
                    x: speed,
                    ..HumanPoseRate::ZERO
                };
                for (slot, m) in self
                    .inputs
                    .human
                    .iter_mut()
                    .zip(body10_motion(&pose, &rate))
                {
                    *slot = m;
                }
            }
            InputKind::Torque => {
                // Standing for a second, then walking towards the arm.
                let (vx, vy) = (-0.12, -0.1);
                let walked = (t - 1.0).max(0.0);
                let v = if t < 1.0 { 0.0 } else { 1.0 };
                let m = disk_motion(0.55 + vx * walked, 0.45 + vy * walked, v * vx, v * vy);
                self.inputs.human[0] = m;
            }
        }
        &self.inputs
    }

    /// Apply control `u` for one sample (double integrator exactly; torque by semi-implicit
    /// Euler: the plant only needs to be plausible, both sides see the same states).
    fn advance(&mut self, u: &JointVector) {
        let dt = self.robot.sample_time();
        let ddq = self.robot.forward_dynamics(&self.q, &self.dq, u).unwrap();
        match self.robot.input_kind() {
            InputKind::Acceleration => {
                self.q += self.dq * dt + ddq * (0.5 * dt * dt);
                self.dq += ddq * dt;
            }
            InputKind::Torque => {
                self.dq += ddq * dt;
                self.q += self.dq * dt;
            }
        }
        self.step += 1;
    }
}

/// Run the model and the library controller side by side for `steps` steps; check equality
/// and the log at every step; returns how many steps had each status.
fn run_side_by_side(fixture: &Fixture, source: VelocitySource, steps: usize) -> [usize; 5] {
    let n = fixture.n();
    let mut model = fixture.model();
    start_with(model.as_mut(), source);
    let mut reference = fixture.reference(source);
    let mut scenario = Scenario::new(fixture);
    let mut statuses = [0; 5];
    let mut previous = Status::PassThrough;
    for k in 0..steps {
        let inputs = scenario.inputs().clone();
        set_inputs(model.as_mut(), n, &inputs);
        let got = get_outputs(model.as_mut(), n);
        let want = reference.step(&inputs);
        assert_same_outputs(&got, &want, &format!("{} step {k}", fixture.robot.name()));
        statuses[got.status as usize] += 1;

        let lines = log_lines(model.as_mut());
        let interventions: Vec<_> = lines
            .iter()
            .filter(|(c, _)| *c == LogCategory::SafetyIntervention)
            .collect();
        if got.status != previous {
            let change = format!("status {} -> {}", previous as i32, got.status as i32);
            assert!(
                interventions.len() == 1 && interventions[0].1.contains(&change),
                "step {k}: the change '{change}' is logged once: {lines:?}"
            );
        } else {
            assert!(
                interventions.is_empty(),
                "step {k}: no status change, no line: {lines:?}"
            );
        }
        assert!(
            lines.iter().all(|(c, _)| *c != LogCategory::Error),
            "valid inputs log no error: {lines:?}"
        );
        previous = got.status;

        model
            .do_step(scenario.time(), fixture.robot.sample_time())
            .unwrap();
        reference.commit(&inputs);
        scenario.advance(&got.u);
    }
    statuses
}

#[test]
fn outputs_equal_the_library_controller_and_status_changes_are_logged() {
    for robot in ["m16ib", "planar2"] {
        let fixture = Fixture::new(robot);
        for source in [VelocitySource::Measured, VelocitySource::Estimated] {
            let statuses = run_side_by_side(&fixture, source, 60);
            // The comparison means something only if the controller both passed and modified.
            assert!(
                statuses[0] > 0 && statuses[1] + statuses[2] > 0,
                "{robot} {source:?}: the scenario exercises pass-through and modification: {statuses:?}"
            );
        }
    }
}

/// The inputs of a scenario step where the human is close and both move (`d_dot != 0`).
fn close_inputs(fixture: &Fixture) -> ControllerInputs {
    let mut scenario = Scenario::new(fixture);
    let mut reference = fixture.reference(VelocitySource::Measured);
    loop {
        let inputs = scenario.inputs().clone();
        let out = reference.step(&inputs);
        // Modified with the pair moving (the joint limits or the look-ahead may modify first).
        if (out.status != Status::PassThrough && out.d_dot.abs() > 1e-3) || scenario.step > 200 {
            assert!(out.d_dot.abs() > 1e-3, "{out:?}");
            return inputs;
        }
        scenario.advance(&out.u);
    }
}

/// A running model of `fixture` fed `close_inputs`, with those inputs and its outputs.
fn running_close_model(
    fixture: &Fixture,
) -> (Box<dyn FmuModel>, ControllerInputs, ControllerOutputs) {
    let inputs = close_inputs(fixture);
    let mut model = fixture.model();
    model.exit_initialization(0.0).unwrap();
    set_inputs(model.as_mut(), fixture.n(), &inputs);
    let outputs = get_outputs(model.as_mut(), fixture.n());
    (model, inputs, outputs)
}

/// A builtin robot's name, fixture, and [`running_close_model`] of it.
type CloseRun = (
    &'static str,
    Fixture,
    Box<dyn FmuModel>,
    ControllerInputs,
    ControllerOutputs,
);

/// Per builtin robot, its [`CloseRun`].
fn running_close_models() -> Vec<CloseRun> {
    (["m16ib", "planar2"].into_iter())
        .map(|robot| {
            let fixture = Fixture::new(robot);
            let (model, inputs, outputs) = running_close_model(&fixture);
            (robot, fixture, model, inputs, outputs)
        })
        .collect()
}

#[test]
fn an_invalid_input_gives_a_logged_safe_stop_and_a_valid_one_recovers() {
    for (robot, fixture, mut model, _inputs, before) in running_close_models() {
        let n = fixture.n();
        assert_ne!(before.status, Status::InvalidInput);
        model.drain_log(&mut |_, _| {});

        let human_vb = format!("human[{}].vb[3]", fixture.human.capsules.len());
        for (name, bad, named) in [
            ("q[2]", f64::NAN, "q[2]".to_string()),
            ("u_ref[1]", f64::INFINITY, "u_ref[1]".to_string()),
            (
                human_vb.as_str(),
                f64::NAN,
                format!("human[{}].vb", fixture.human.capsules.len()),
            ),
        ] {
            let good = get(model.as_mut(), name);
            set(model.as_mut(), name, bad, Phase::Running).expect("inputs take any value");
            let out = get_outputs(model.as_mut(), n);
            assert_eq!(out.status, Status::InvalidInput, "{robot} {name}");
            let finite = out
                .u
                .iter()
                .chain(&[out.phi, out.d, out.d_dot])
                .all(|x| x.is_finite());
            assert!(finite, "{robot} {name}: no NaN reaches an output: {out:?}");
            for j in 0..n {
                assert!(out.u[j].abs() <= fixture.robot.u_max()[j], "{out:?}");
            }
            let lines = log_lines(model.as_mut());
            let errors: Vec<_> = lines
                .iter()
                .filter(|(c, _)| *c == LogCategory::Error)
                .collect();
            assert!(
                errors.len() == 1 && errors[0].1.contains(&named),
                "{robot}: one Error line naming {named}: {lines:?}"
            );
            // A step with the bad input is refused by nobody: the sample is just not learned.
            model.do_step(0.0, fixture.robot.sample_time()).unwrap();
            // The same bad input at the next step is not reported again.
            set(model.as_mut(), name, bad, Phase::Running).unwrap();
            assert_eq!(
                get_int(model.as_mut(), "status"),
                Status::InvalidInput as i32
            );
            let repeated = log_lines(model.as_mut());
            assert!(
                repeated.is_empty(),
                "{robot}: {name} is reported once, not every step: {repeated:?}"
            );

            set(model.as_mut(), name, good, Phase::Running).unwrap();
            let recovered = get_outputs(model.as_mut(), n);
            assert_same_outputs(&recovered, &before, &format!("{robot} after {name}"));
            model.drain_log(&mut |_, _| {});
        }
    }
}

/// Warnings and errors reach the FMI layer whatever its log categories say (it answers
/// fmi2Warning for them, so a call's status does not depend on the logging settings), while a
/// category switched off gets no line: a communication step other than `dt` warns, a NaN input
/// is an error, and the status change back from the safe stop is not logged.
#[test]
fn warnings_and_errors_are_kept_with_every_log_category_off() {
    for (robot, fixture, mut model, _inputs, before) in running_close_models() {
        let n = fixture.n();
        model.set_log_categories(&|_| false);
        model.drain_log(&mut |_, _| {});
        let dt = fixture.robot.sample_time();
        model.do_step(0.0, 2.0 * dt).unwrap();
        let good = get(model.as_mut(), "q[2]");
        set(model.as_mut(), "q[2]", f64::NAN, Phase::Running).unwrap();
        assert_eq!(get_outputs(model.as_mut(), n).status, Status::InvalidInput);
        set(model.as_mut(), "q[2]", good, Phase::Running).unwrap();
        let recovered = get_outputs(model.as_mut(), n);
        assert_ne!(
            recovered.status,
            Status::InvalidInput,
            "{robot}: {before:?}"
        );
        let lines = log_lines(model.as_mut());
        let count = |category| lines.iter().filter(|(c, _)| *c == category).count();
        assert_eq!(count(LogCategory::Warning), 1, "{robot}: {lines:?}");
        assert_eq!(count(LogCategory::Error), 1, "{robot}: {lines:?}");
        assert_eq!(
            count(LogCategory::SafetyIntervention),
            0,
            "{robot}: {lines:?}"
        );
    }
}

/// Minimum surface distance over all robot/human capsule pairs, and the 1-based pair.
fn brute_force_distance(fixture: &Fixture, inputs: &ControllerInputs) -> (f64, u32, u32) {
    let kin = fixture.robot.forward_kinematics(&inputs.q);
    let mut best = (f64::INFINITY, 0, 0);
    for i in 0..fixture.robot.capsule_count() {
        let robot_capsule = fixture.robot.capsule_world(&kin, i);
        for (j, (h, spec)) in inputs.human.iter().zip(&fixture.human.capsules).enumerate() {
            let human_capsule = Capsule::new(h.a, h.b, spec.radius);
            let d = capsule_distance(&robot_capsule, &human_capsule).distance;
            if d < best.0 {
                best = (d, i as u32 + 1, j as u32 + 1);
            }
        }
    }
    best
}

/// The inputs moved on by `h` seconds along their own velocities (robot and human).
fn moved(inputs: &ControllerInputs, h: f64) -> ControllerInputs {
    let mut out = inputs.clone();
    out.q += inputs.dq * h;
    for c in &mut out.human {
        c.a += c.va * h;
        c.b += c.vb * h;
    }
    out
}

#[test]
fn tunable_parameters_change_phi_by_the_formula_and_fixed_ones_are_refused() {
    for (robot, fixture, mut model, inputs, start) in running_close_models() {
        let n = fixture.n();

        for fixed in ["dt", "u_max[1]", "q_min[2]"] {
            let old = get(model.as_mut(), fixed);
            let refused = set(model.as_mut(), fixed, old * 0.5, Phase::Running);
            assert!(
                matches!(refused, Err(ModelError::NotSettable { .. })),
                "{robot}: {fixed} is fixed while running: {refused:?}"
            );
            assert_eq!(get(model.as_mut(), fixed).to_bits(), old.to_bits());
        }
        assert_same_outputs(
            &get_outputs(model.as_mut(), n),
            &start,
            "refused sets change nothing",
        );

        // A uniform dmin above every capsule's own makes d the plain minimum distance.
        let max_capsule_dmin = fixture
            .human
            .capsules
            .iter()
            .map(|c| c.min_distance)
            .fold(0.0, f64::max);
        let dmin = max_capsule_dmin + 0.07;
        let gamma = get(model.as_mut(), "gamma");
        set(model.as_mut(), "dmin", dmin, Phase::Running).unwrap();
        let out = get_outputs(model.as_mut(), n);
        let (d, ci, cj) = brute_force_distance(&fixture, &inputs);
        assert!((out.d - d).abs() <= 1e-12, "{robot}: d {} vs {d}", out.d);
        assert_eq!((out.critical_robot, out.critical_human), (ci, cj));
        let h = 1e-6;
        let fd = (brute_force_distance(&fixture, &moved(&inputs, h)).0
            - brute_force_distance(&fixture, &moved(&inputs, -h)).0)
            / (2.0 * h);
        assert!(
            (out.d_dot - fd).abs() <= 1e-6,
            "{robot}: d_dot {} vs finite difference {fd}",
            out.d_dot
        );
        let phi = |dmin: f64, gamma: f64, k_d: f64, o: &ControllerOutputs| {
            dmin * dmin * (1.0 + gamma) - o.d * o.d - k_d * o.d_dot
        };
        let k_d = get(model.as_mut(), "k_d");
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
        assert!(close(out.phi, phi(dmin, gamma, k_d, &out)), "{robot}");
        assert!(
            !close(out.phi, start.phi),
            "{robot}: dmin changes phi ({} vs {})",
            out.phi,
            start.phi
        );

        set(model.as_mut(), "k_d", 2.5, Phase::Running).unwrap();
        let with_k_d = get_outputs(model.as_mut(), n);
        assert_eq!((with_k_d.d, with_k_d.d_dot), (out.d, out.d_dot));
        assert!(close(with_k_d.phi, phi(dmin, gamma, 2.5, &out)), "{robot}");

        set(model.as_mut(), "eta", 0.5, Phase::Running).unwrap();
        assert_eq!(get(model.as_mut(), "eta"), 0.5);
        let with_eta = get_outputs(model.as_mut(), n);
        assert_eq!(
            with_eta.phi.to_bits(),
            with_k_d.phi.to_bits(),
            "eta is not in phi"
        );

        let refused = set(model.as_mut(), "gamma", -1.0, Phase::Running);
        assert!(refused.is_err(), "{robot}: gamma = -1 is refused");
        assert_eq!(get(model.as_mut(), "gamma").to_bits(), gamma.to_bits());
        let after = get_outputs(model.as_mut(), n);
        assert_same_outputs(&after, &with_eta, "a refused gamma changes nothing");

        set(model.as_mut(), "gamma", 0.3, Phase::Running).unwrap();
        let with_gamma = get_outputs(model.as_mut(), n);
        assert!(close(with_gamma.phi, phi(dmin, 0.3, 2.5, &out)), "{robot}");

        // The running model matches a library controller built with the same settings.
        let mut settings = fixture
            .reference(VelocitySource::Measured)
            .settings()
            .clone();
        settings = settings
            .dmin(dmin)
            .gamma(0.3)
            .eta(0.5)
            .index(corobot_safety::safety::SafetyIndex::Quadratic { k_d: 2.5 });
        let mut tuned = Controller::new(fixture.robot.clone(), settings).unwrap();
        assert_same_outputs(&with_gamma, &tuned.step(&inputs), "tuned like the library");
    }
}

/// Every output of the model as bits, for exact comparisons.
fn output_bits(model: &mut dyn FmuModel, n: usize) -> Vec<u64> {
    let o = get_outputs(model, n);
    let mut bits: Vec<u64> = o.u.iter().map(|x| x.to_bits()).collect();
    bits.extend([o.phi.to_bits(), o.d.to_bits(), o.d_dot.to_bits()]);
    bits.extend([
        o.active as u64,
        o.critical_robot as u64,
        o.critical_human as u64,
        o.status as u64,
    ]);
    bits
}

/// Feed `inputs` one per step, committing each; the outputs of every step.
fn continue_run(
    model: &mut dyn FmuModel,
    fixture: &Fixture,
    inputs: &[ControllerInputs],
    t0: f64,
) -> Vec<Vec<u64>> {
    let dt = fixture.robot.sample_time();
    inputs
        .iter()
        .enumerate()
        .map(|(k, step_inputs)| {
            set_inputs(model, fixture.n(), step_inputs);
            let bits = output_bits(model, fixture.n());
            model.do_step(t0 + k as f64 * dt, dt).unwrap();
            bits
        })
        .collect()
}

/// Leave initialization with the human velocities from `source`.
fn start_with(model: &mut dyn FmuModel, source: VelocitySource) {
    set_int(model, "velocity_source", source as i32, Phase::Instantiated);
    model.exit_initialization(0.0).unwrap();
}

/// The log lines the model holds, drained.
fn log_lines(model: &mut dyn FmuModel) -> Vec<(LogCategory, String)> {
    let mut lines = Vec::new();
    model.drain_log(&mut |category, text| lines.push((category, text.to_owned())));
    lines
}

/// The scenario's inputs for `steps` steps, the robot following the library controller.
fn recorded_inputs(fixture: &Fixture, steps: usize) -> Vec<ControllerInputs> {
    let mut scenario = Scenario::new(fixture);
    let mut reference = fixture.reference(VelocitySource::Estimated);
    (0..steps)
        .map(|_| {
            let inputs = scenario.inputs().clone();
            let out = reference.step(&inputs);
            reference.commit(&inputs);
            scenario.advance(&out.u);
            inputs
        })
        .collect()
}

/// Per builtin robot, its fixture and the scenario's inputs for `steps` steps.
fn recorded_runs(steps: usize) -> Vec<(&'static str, Fixture, Vec<ControllerInputs>)> {
    (["m16ib", "planar2"].into_iter())
        .map(|robot| {
            let fixture = Fixture::new(robot);
            let inputs = recorded_inputs(&fixture, steps);
            (robot, fixture, inputs)
        })
        .collect()
}

#[test]
fn saved_state_loaded_into_a_fresh_model_continues_bit_identically() {
    for (robot, fixture, inputs) in recorded_runs(50) {
        let (head, tail) = inputs.split_at(25);
        let dt = fixture.robot.sample_time();
        // The predictor's history is the state that matters: use its velocities.
        let start = |model: &mut dyn FmuModel| start_with(model, VelocitySource::Estimated);
        let mut model = fixture.model();
        start(model.as_mut());
        continue_run(model.as_mut(), &fixture, head, 0.0);
        let saved = model.save_state();
        let t0 = head.len() as f64 * dt;
        let uninterrupted = continue_run(model.as_mut(), &fixture, tail, t0);

        let mut restored = fixture.model();
        restored.load_state(&saved).unwrap();
        let continued = continue_run(restored.as_mut(), &fixture, tail, t0);
        assert_eq!(continued, uninterrupted, "{robot}");
        assert_eq!(restored.save_state(), model.save_state(), "{robot}");

        let mut without_history = fixture.model();
        start(without_history.as_mut());
        let fresh = continue_run(without_history.as_mut(), &fixture, tail, t0);
        assert_ne!(
            fresh, uninterrupted,
            "{robot}: the saved state carries the predictor history"
        );

        assert!(restored.load_state(b"{not a state").is_err());
        let after_bad = restored.save_state();
        assert_eq!(
            after_bad,
            model.save_state(),
            "a refused load changes nothing"
        );
    }
}

/// Every variable's current value as bits, in table order.
fn all_values(model: &mut dyn FmuModel) -> Vec<(String, u64)> {
    let vars: Vec<_> = model
        .variables()
        .iter()
        .map(|v| (v.name.clone(), v.scalar_type(), v.value_reference))
        .collect();
    vars.into_iter()
        .map(|(name, ty, r)| {
            let bits = match ty {
                ScalarType::Real => model.get_real(r).unwrap().to_bits(),
                ScalarType::Integer => model.get_integer(r).unwrap() as u64,
                ScalarType::Boolean => model.get_boolean(r).unwrap() as u64,
                ScalarType::String => model.get_string(r).unwrap().len() as u64,
            };
            (name, bits)
        })
        .collect()
}

#[test]
fn reset_returns_to_the_construction_values_and_behaviour() {
    for (robot, fixture, inputs) in recorded_runs(20) {
        let mut fresh = fixture.model();
        let construction = all_values(fresh.as_mut());
        // Reading the outputs evaluated the default inputs, which may have been logged; the
        // comparison below is of the runs that follow.
        fresh.drain_log(&mut |_, _| {});
        // Start values are the table's: the model begins where its description says.
        for (var, (name, bits)) in fresh.variables().iter().zip(&construction) {
            if let Start::Real(Some(x)) = var.start {
                assert_eq!(x.to_bits(), *bits, "{robot} {name}");
            }
        }

        let mut model = fixture.model();
        set(model.as_mut(), "dmin", 0.4, Phase::Instantiated).unwrap();
        start_with(model.as_mut(), VelocitySource::Estimated);
        continue_run(model.as_mut(), &fixture, &inputs, 0.0);
        set(model.as_mut(), "q[1]", f64::INFINITY, Phase::Running).unwrap();
        assert_eq!(
            get_int(model.as_mut(), "status"),
            Status::InvalidInput as i32
        );
        model.reset();
        // The bad input the model saw last is news again after reset, as to a new model.
        set(model.as_mut(), "q[1]", f64::INFINITY, Phase::Instantiated).unwrap();
        get_int(model.as_mut(), "status");
        let lines = log_lines(model.as_mut());
        assert!(
            lines.len() == 1 && lines[0].0 == LogCategory::Error && lines[0].1.contains("q[1]"),
            "{robot}: {lines:?}"
        );
        let q1 = fixture.robot.home()[0];
        set(model.as_mut(), "q[1]", q1, Phase::Instantiated).unwrap();
        assert_eq!(all_values(model.as_mut()), construction, "{robot}");
        model.drain_log(&mut |_, _| {});

        let run_after_start = |m: &mut dyn FmuModel| {
            start_with(m, VelocitySource::Estimated);
            let outputs = continue_run(m, &fixture, &inputs, 0.0);
            set(m, "q[1]", f64::NAN, Phase::Running).unwrap();
            get_int(m, "status");
            let log = log_lines(m);
            (outputs, log)
        };
        let (after_reset, reset_log) = run_after_start(model.as_mut());
        let (from_new, log) = run_after_start(fresh.as_mut());
        assert_eq!(after_reset, from_new, "{robot}: no history survives reset");
        assert_eq!(
            reset_log, log,
            "{robot}: the log after reset is that of a new model"
        );
    }
}

/// A batch `set_reals` stores what `set_real` value by value stores and fails where that
/// fails: every input in declared order (one copy), runs of inputs, shuffled inputs, with a
/// tunable parameter, an out-of-range parameter value or an output among them, non-finite
/// input values, in both phases the inputs are set in; every Real read back bit for bit.
#[test]
fn batch_set_of_reals_stores_what_value_by_value_stores() {
    use rand::seq::SliceRandom;
    use rand::{Rng, SeedableRng};
    let fixture = Fixture::new("m16ib");
    let probe = fixture.model();
    let real = |v: &&corobot_safety::models::Variable| v.scalar_type() == ScalarType::Real;
    let inputs: Vec<u32> = probe
        .variables()
        .iter()
        .filter(real)
        .filter(|v| v.causality == corobot_safety::models::Causality::Input)
        .map(|v| v.value_reference)
        .collect();
    let stored: Vec<u32> = probe
        .variables()
        .iter()
        .filter(real)
        .filter(|v| v.causality != corobot_safety::models::Causality::Output)
        .map(|v| v.value_reference)
        .collect();
    let (gamma, phi) = (vr(probe.as_ref(), "gamma"), vr(probe.as_ref(), "phi"));
    let mut rng = rand::rngs::StdRng::seed_from_u64(17);
    let (mut refused, mut accepted) = (0, 0);
    for case in 0..300 {
        let mut batch = match case % 5 {
            0 => inputs.clone(),
            1 => {
                let start = rng.gen_range(0..inputs.len());
                let end = rng.gen_range(start..=inputs.len());
                inputs[start..end].to_vec()
            }
            _ => {
                let mut some = inputs.clone();
                some.shuffle(&mut rng);
                some.truncate(rng.gen_range(1..=inputs.len()));
                some
            }
        };
        let mut values: Vec<f64> = batch.iter().map(|_| rng.gen_range(-2.0..2.0)).collect();
        match case % 5 {
            3 => {
                let at = rng.gen_range(0..=batch.len());
                batch.insert(at, gamma);
                // gamma must be > 0: a negative one is refused by the parameter check.
                values.insert(at, [0.05, -1.0][rng.gen_range(0..2)]);
            }
            4 => {
                let at = rng.gen_range(0..=batch.len());
                batch.insert(at, phi);
                values.insert(at, 0.0);
            }
            _ => {}
        }
        if rng.gen_bool(0.2) {
            let at = rng.gen_range(0..values.len());
            values[at] = [f64::NAN, f64::INFINITY][rng.gen_range(0..2)];
        }
        let phase = [Phase::Initialization, Phase::Running][case % 2];
        let (mut batched, mut single) = (fixture.model(), fixture.model());
        let got = batched.set_reals(&batch, &values, phase);
        let want = batch
            .iter()
            .zip(&values)
            .try_for_each(|(&r, &x)| single.set_real(r, x, phase));
        assert_eq!(
            got.is_ok(),
            want.is_ok(),
            "case {case}: {got:?} vs {want:?}"
        );
        if got.is_ok() {
            accepted += 1;
        } else {
            refused += 1;
        }
        for &r in &stored {
            let (a, b) = (batched.get_real(r).unwrap(), single.get_real(r).unwrap());
            assert_eq!(a.to_bits(), b.to_bits(), "case {case}: value reference {r}");
        }
    }
    assert!(
        refused > 20 && accepted > 100,
        "{refused} refused, {accepted} accepted"
    );
}

/// Issue 23: an importer that announces a communication step longer than `dt` gets, from the
/// first output on, the control the library controller computes for samples of that step (a
/// model of `dt` = 50 ms computed its first output for 50 ms, then held it for 200); a step of
/// 0 (the default) leaves `dt`, and an announced step that is not a finite step >= 0 fails
/// the initialization with the parameter's name.
#[test]
fn the_first_output_is_made_for_the_announced_communication_step() {
    for robot in ["m16ib", "planar2"] {
        let fixture = Fixture::new(robot);
        let inputs = close_inputs(&fixture);
        let first_output = |step: Option<f64>| {
            let mut model = fixture.model();
            if let Some(step) = step {
                set(
                    model.as_mut(),
                    "communication_step",
                    step,
                    Phase::Instantiated,
                )
                .unwrap();
            }
            model.exit_initialization(0.0).unwrap();
            set_inputs(model.as_mut(), fixture.n(), &inputs);
            get_outputs(model.as_mut(), fixture.n())
        };
        let dt = fixture.robot.sample_time();
        for step in [4.0 * dt, 0.5 * dt] {
            let mut reference = fixture.reference(VelocitySource::Measured);
            reference.set_sample_time(step).unwrap();
            let want = reference.step(&inputs);
            assert_same_outputs(
                &first_output(Some(step)),
                &want,
                &format!("{robot} {step} s"),
            );
        }
        let mut reference = fixture.reference(VelocitySource::Measured);
        let at_dt = reference.step(&inputs);
        assert_same_outputs(
            &first_output(Some(0.0)),
            &at_dt,
            &format!("{robot}, step 0"),
        );
        assert_same_outputs(&first_output(None), &at_dt, &format!("{robot}, default"));
        let longer = first_output(Some(4.0 * dt));
        assert!(
            longer.u != at_dt.u,
            "{robot}: a 4 dt sample changes nothing near the human"
        );
        for bad in [-0.01, f64::NAN, f64::INFINITY] {
            let mut model = fixture.model();
            // Refused when set (not finite) or when initialised (negative).
            let err = set(
                model.as_mut(),
                "communication_step",
                bad,
                Phase::Instantiated,
            )
            .and_then(|()| model.exit_initialization(0.0))
            .unwrap_err();
            assert!(
                format!("{err:?}").contains("communication_step"),
                "{robot} {bad}: {err}"
            );
        }
    }
}
