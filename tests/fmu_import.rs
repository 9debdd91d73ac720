//! The packaged FMUs loaded by an independent FMI 2.0 importer (the `fmi` crate): a closed loop
//! of SafetyController_m16ib and ArmPlant_m16ib matches the in-process library, and two
//! controller instances in one process keep their own parameters.

mod common;

use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use common::assert_same_discrete_outputs;
use common::cdylib::cdylib;
use corobot_safety::geometry::{capsule_distance, Capsule};
use corobot_safety::human::{body10_capsules, CapsuleMotion, HumanDescription, HumanPose};
use corobot_safety::models::{builtin_configs, FmuConfig, ModelKind};
use corobot_safety::packaging;
use corobot_safety::robot::{JointVector, Robot};
use corobot_safety::safety::{
    Controller, ControllerInputs, ControllerOutputs, Criterion, SafetySettings,
};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::schema::traits::FmiModelDescription;
use fmi::traits::FmiImport;

const STEP: f64 = 0.05;
const STEPS: usize = 100;

fn config(kind: ModelKind, robot: &str) -> FmuConfig {
    builtin_configs()
        .into_iter()
        .find(|c| c.kind == kind && c.robot.as_ref().is_some_and(|r| r.name == robot))
        .expect("built-in configuration")
}

/// The packaged `.fmu` archives (controller, plant), built once per test process.
fn packaged() -> &'static (Vec<u8>, Vec<u8>) {
    static FMUS: OnceLock<(Vec<u8>, Vec<u8>)> = OnceLock::new();
    FMUS.get_or_init(|| {
        let out = Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("fmu_import_{}", std::process::id()));
        let configs = vec![
            config(ModelKind::SafetyController, "m16ib"),
            config(ModelKind::ArmPlant, "m16ib"),
        ];
        let paths = packaging::package(configs, &cdylib(), &out).expect("packaging");
        let names: Vec<_> = paths.iter().map(|p| p.file_name().unwrap()).collect();
        assert_eq!(names, ["SafetyController_m16ib.fmu", "ArmPlant_m16ib.fmu"]);
        let read = |p: &PathBuf| std::fs::read(p).expect("the .fmu was written");
        let fmus = (read(&paths[0]), read(&paths[1]));
        std::fs::remove_dir_all(&out).expect("temp dir removed");
        fmus
    })
}

fn import(bytes: &[u8]) -> Fmi2Import {
    fmi::import::new(Cursor::new(bytes.to_vec())).expect("the fmi crate imports the FMU")
}

/// Value references of `names`, from the FMU's own modelDescription.xml.
fn vrs(import: &Fmi2Import, names: &[String]) -> Vec<u32> {
    let md = import.model_description();
    names
        .iter()
        .map(|name| {
            md.model_variables
                .variables
                .iter()
                .find(|v| &v.name == name)
                .unwrap_or_else(|| panic!("{}: no variable {name}", md.model_name()))
                .value_reference
        })
        .collect()
}

fn indexed(name: &str, n: usize) -> Vec<String> {
    (1..=n).map(|j| format!("{name}[{j}]")).collect()
}

/// Instantiate, set up, initialize with the given Real parameters.
fn start(import: &Fmi2Import, name: &str, params: &[(u32, f64)]) -> InstanceCS {
    let mut instance = import
        .instantiate_cs(name, false, false)
        .expect("fmi2Instantiate");
    Common::setup_experiment(&mut instance, None, 0.0, None).expect("setup experiment");
    Common::enter_initialization_mode(&mut instance).expect("enter initialization");
    for &(vr, value) in params {
        instance.set_real(&[vr], &[value]).expect("set parameter");
    }
    Common::exit_initialization_mode(&mut instance).expect("exit initialization");
    instance
}

/// The controller's variables, resolved once.
struct ControllerVrs {
    inputs: Vec<u32>,
    reals: Vec<u32>,
    ints: Vec<u32>,
    active: u32,
    dmin: u32,
    n: usize,
}

impl ControllerVrs {
    fn new(import: &Fmi2Import, n: usize, humans: usize) -> ControllerVrs {
        let mut inputs = [indexed("q", n), indexed("dq", n), indexed("u_ref", n)].concat();
        for i in 1..=humans {
            for field in ["a", "b", "va", "vb"] {
                inputs.extend(indexed(&format!("human[{i}].{field}"), 3));
            }
        }
        let mut reals = indexed("u", n);
        reals.extend(["phi", "d", "d_dot"].map(String::from));
        let ints = ["critical_robot", "critical_human", "status"].map(String::from);
        ControllerVrs {
            inputs: vrs(import, &inputs),
            reals: vrs(import, &reals),
            ints: vrs(import, &ints),
            active: vrs(import, &["active".into()])[0],
            dmin: vrs(import, &["dmin".into()])[0],
            n,
        }
    }

    /// Set the inputs in the order `ControllerVrs::new` resolved them.
    fn set(&self, instance: &mut InstanceCS, inputs: &ControllerInputs) {
        let n = self.n;
        let mut values: Vec<f64> = [&inputs.q, &inputs.dq, &inputs.u_ref]
            .iter()
            .flat_map(|v| v.as_slice()[..n].to_vec())
            .collect();
        for h in &inputs.human {
            for v in [h.a, h.b, h.va, h.vb] {
                values.extend(v.iter());
            }
        }
        instance
            .set_real(&self.inputs, &values)
            .expect("set inputs");
    }

    /// Read every output.
    fn get(&self, instance: &mut InstanceCS) -> ControllerOutputs {
        let mut reals = vec![0.0; self.reals.len()];
        instance
            .get_real(&self.reals, &mut reals)
            .expect("get reals");
        let mut ints = [0; 3];
        instance
            .get_integer(&self.ints, &mut ints)
            .expect("get ints");
        let mut active = [0];
        instance
            .get_boolean(&[self.active], &mut active)
            .expect("get active");
        let mut out = ControllerOutputs::default();
        out.u.as_mut_slice()[..self.n].copy_from_slice(&reals[..self.n]);
        (out.phi, out.d, out.d_dot) = (reals[self.n], reals[self.n + 1], reals[self.n + 2]);
        out.active = active[0] != 0;
        out.critical_robot = ints[0] as u32;
        out.critical_human = ints[1] as u32;
        out.status = match ints[2] {
            0 => corobot_safety::safety::Status::PassThrough,
            1 => corobot_safety::safety::Status::Modified,
            2 => corobot_safety::safety::Status::Relaxed,
            3 => corobot_safety::safety::Status::NoFeasible,
            4 => corobot_safety::safety::Status::InvalidInput,
            other => panic!("status {other} is not in the contract"),
        };
        out
    }
}

/// `got` equals `want` to 1e-12 (relative above 1), discrete outputs exactly; returns whether
/// every real was bit-identical.
fn assert_close(got: &ControllerOutputs, want: &ControllerOutputs, n: usize, what: &str) -> bool {
    let reals = |o: &ControllerOutputs| {
        let mut v = o.u.as_slice()[..n].to_vec();
        v.extend([o.phi, o.d, o.d_dot]);
        v
    };
    let (g, w) = (reals(got), reals(want));
    for (a, b) in g.iter().zip(&w) {
        assert!(
            (a - b).abs() <= 1e-12 * b.abs().max(1.0),
            "{what}: {got:?} vs {want:?}"
        );
    }
    assert_same_discrete_outputs(got, want, what);
    g.iter().zip(&w).all(|(a, b)| a.to_bits() == b.to_bits())
}

/// The human standing in front of the robot (facing it, at rest).
fn standing_human() -> Vec<CapsuleMotion> {
    let pose = HumanPose {
        x: 1.65,
        y: 0.1,
        yaw: std::f64::consts::PI,
        arm_reach: 0.0,
    };
    body10_capsules(&pose).to_vec()
}

/// The library controller with the defaults of the m16ib SafetyController FMU (and `dmin`).
fn reference(robot: &Robot, human: &HumanDescription, dmin: f64) -> Controller {
    let radius = human.capsules.iter().map(|c| c.radius).collect();
    let mins = human.capsules.iter().map(|c| c.min_distance).collect();
    let settings = SafetySettings::new(radius, mins, robot.sample_time())
        .dmin(dmin)
        .criterion(Criterion::ForwardLooking);
    Controller::new(robot.clone(), settings).unwrap()
}

/// Joint PD baseline reaching the upper arm forward, into the human (rad/s^2).
fn baseline(robot: &Robot, q: &JointVector, dq: &JointVector) -> JointVector {
    let mut goal = robot.home();
    goal[1] -= 0.6;
    (goal - q) * 4.0 - dq * 4.0
}

/// Minimum surface distance between the robot at `q` and the human (m).
fn min_distance(robot: &Robot, human: &HumanDescription, q: &JointVector) -> f64 {
    let kin = robot.forward_kinematics(q);
    let h = standing_human();
    (0..robot.capsule_count())
        .flat_map(|i| {
            let r = robot.capsule_world(&kin, i);
            h.iter()
                .zip(&human.capsules)
                .map(move |(c, s)| capsule_distance(&r, &Capsule::new(c.a, c.b, s.radius)).distance)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The m16ib robot, the body10 human and the robot's joint count.
fn m16ib_and_body10() -> (Robot, HumanDescription, usize) {
    let robot = Robot::builtin("m16ib").unwrap();
    let n = robot.dof();
    (robot, HumanDescription::body10(), n)
}

#[test]
fn closed_loop_of_imported_controller_and_plant_matches_the_library() {
    let (controller_fmu, plant_fmu) = packaged();
    let (robot, human, n) = m16ib_and_body10();
    let dmin = human
        .capsules
        .iter()
        .map(|c| c.min_distance)
        .fold(f64::INFINITY, f64::min);

    let controller_import = import(controller_fmu);
    let plant_import = import(plant_fmu);
    let cvrs = ControllerVrs::new(&controller_import, n, human.capsules.len());
    let plant_u = vrs(&plant_import, &indexed("u", n));
    let plant_q = vrs(&plant_import, &indexed("q", n));
    let plant_dq = vrs(&plant_import, &indexed("dq", n));
    let mut controller = start(&controller_import, "controller", &[]);
    let mut plant = start(&plant_import, "plant", &[]);
    let mut library = reference(&robot, &human, dmin);

    let mut inputs = ControllerInputs::new(human.capsules.len());
    inputs.human = standing_human();
    let (mut identical, mut modified, mut closest) = (0, 0, f64::INFINITY);
    let mut expected_state: Option<(JointVector, JointVector)> = None;
    for k in 0..STEPS {
        let t = k as f64 * STEP;
        let (mut q, mut dq) = (JointVector::zeros(), JointVector::zeros());
        plant
            .get_real(&plant_q, &mut q.as_mut_slice()[..n])
            .unwrap();
        plant
            .get_real(&plant_dq, &mut dq.as_mut_slice()[..n])
            .unwrap();
        if let Some((q_want, dq_want)) = expected_state {
            // The plant FMU is the exact double integrator.
            for j in 0..n {
                assert!((q[j] - q_want[j]).abs() <= 1e-12, "step {k} q[{j}]");
                assert!((dq[j] - dq_want[j]).abs() <= 1e-12, "step {k} dq[{j}]");
            }
        } else {
            assert_eq!(q, robot.home(), "the plant starts at home");
        }
        closest = closest.min(min_distance(&robot, &human, &q));

        inputs.q = q;
        inputs.dq = dq;
        inputs.u_ref = baseline(&robot, &q, &dq);
        cvrs.set(&mut controller, &inputs);
        let got = cvrs.get(&mut controller);
        let want = library.step(&inputs);
        identical += assert_close(&got, &want, n, &format!("step {k}")) as usize;
        modified += got.active as usize;

        plant.set_real(&plant_u, &got.u.as_slice()[..n]).unwrap();
        controller.do_step(t, STEP, true).expect("controller step");
        plant.do_step(t, STEP, true).expect("plant step");
        library.commit(&inputs);
        expected_state = Some((
            q + dq * STEP + got.u * (0.5 * STEP * STEP),
            dq + got.u * STEP,
        ));
    }
    assert!(modified > 0, "the baseline reaches into the human");
    assert!(closest >= dmin, "the loop keeps dmin: {closest} m");
    // Same code, same compiler flags for the cdylib and this test: expect identical bits.
    assert_eq!(identical, STEPS, "every step bit-identical");

    // The same baseline without the controller goes inside dmin: the test has teeth.
    let (mut q, mut dq) = (robot.home(), JointVector::zeros());
    let mut unprotected = f64::INFINITY;
    for _ in 0..STEPS {
        let u = baseline(&robot, &q, &dq);
        q += dq * STEP + u * (0.5 * STEP * STEP);
        dq += u * STEP;
        unprotected = unprotected.min(min_distance(&robot, &human, &q));
    }
    assert!(unprotected < dmin, "unprotected: {unprotected} m");
}

#[test]
fn two_controller_instances_keep_their_own_parameters() {
    let (controller_fmu, _) = packaged();
    let (robot, human, n) = m16ib_and_body10();
    let controller_import = import(controller_fmu);
    let cvrs = ControllerVrs::new(&controller_import, n, human.capsules.len());
    let (dmin_a, dmin_b) = (0.25, 0.45);
    let mut a = start(&controller_import, "a", &[(cvrs.dmin, dmin_a)]);
    let mut b = start(&controller_import, "b", &[(cvrs.dmin, dmin_b)]);
    let mut library_a = reference(&robot, &human, dmin_a);
    let mut library_b = reference(&robot, &human, dmin_b);

    let mut inputs = ControllerInputs::new(human.capsules.len());
    inputs.human = standing_human();
    let (mut q, mut dq) = (robot.home(), JointVector::zeros());
    for k in 0..20 {
        let t = k as f64 * STEP;
        inputs.q = q;
        inputs.dq = dq;
        inputs.u_ref = baseline(&robot, &q, &dq);
        // Interleaved: b gets other inputs between a's set and get.
        cvrs.set(&mut a, &inputs);
        let mut other = inputs.clone();
        other.u_ref *= -1.0;
        cvrs.set(&mut b, &other);
        let out_a = cvrs.get(&mut a);
        let out_b = cvrs.get(&mut b);
        assert_close(&out_a, &library_a.step(&inputs), n, &format!("a, step {k}"));
        assert_close(&out_b, &library_b.step(&other), n, &format!("b, step {k}"));
        assert_eq!(out_a.d, out_b.d, "same robot and human positions");
        let gamma = library_a.settings().gamma;
        let d_term = out_a.d * out_a.d + out_a.d_dot;
        assert!((out_a.phi - (dmin_a * dmin_a * (1.0 + gamma) - d_term)).abs() < 1e-12);
        assert!((out_b.phi - (dmin_b * dmin_b * (1.0 + gamma) - d_term)).abs() < 1e-12);
        assert!(out_b.phi > out_a.phi, "a larger dmin, a larger phi");

        a.do_step(t, STEP, true).unwrap();
        b.do_step(t, STEP, true).unwrap();
        library_a.commit(&inputs);
        library_b.commit(&other);
        q += dq * STEP + out_a.u * (0.5 * STEP * STEP);
        dq += out_a.u * STEP;
    }
    // Freeing one instance leaves the other working.
    drop(b);
    cvrs.set(&mut a, &inputs);
    assert_close(
        &cvrs.get(&mut a),
        &library_a.step(&inputs),
        n,
        "a after b was freed",
    );
}
