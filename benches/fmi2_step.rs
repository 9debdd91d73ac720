//! The safety controller's step through the FMI 2.0 C ABI, as an importer sees it: one
//! `fmi2SetReal` of every input, one `fmi2GetReal` of the outputs, one `fmi2DoStep`, per
//! sample, over 800-step closed loops of the 6-DoF M16iB (following the tool circle of its
//! packaged baseline, as in case B) with one or more body10 walkers (10 capsules each).
//!
//! The FMU functions are those of the shipped shared library, loaded with `dlopen` as an
//! importer loads them: by default the `libcorobot_safety.so` that `cargo bench` builds beside
//! this benchmark (`target/release/deps`, the cdylib of the same sources), or the file that
//! `FMI2_STEP_LIBRARY` names (e.g. `binaries/linux64/SafetyController_m16ib.so` unpacked from
//! a packaged FMU; every controller binary is the same library).
//!
//! `cargo bench --bench fmi2_step` prints mean, median, p99 and max per step (µs) of each
//! sequence, pooled over the runs, and the worst step by its least time over the runs (each
//! run computes the same steps, so preemption of one run does not count, but the cost of
//! that step's work does): far (every walker 4 m beyond the arm), near (the paper's ellipse), through the
//! arm (a faster, tighter ellipse), and the many-human sequences (two walkers near, the rest
//! far). `FMI2_STEP_REPEATS` sets how many times each sequence runs (default 3); the table
//! pools every run. `FMI2_STEP_STEPS` sets the samples per sequence (default 800). A name
//! filter argument selects sequences by substring; `scripts/callgrind_fmi2_step.sh` counts
//! the instructions per step of one sequence under callgrind. `FMI2_STEP_TRACE=<file>` writes
//! every output of every step (exact bits) to compare two builds of the library.

#[path = "../tests/common/c_logger.rs"]
mod c_logger;
#[path = "../tests/common/mod.rs"]
mod common;

use std::ffi::{c_char, c_void, CString};
use std::ptr::null_mut;
use std::time::Instant;

use corobot_safety::fmi2::{
    fmi2Boolean, fmi2CallbackFunctions, fmi2Component, fmi2Real, fmi2Status,
    fmi2Status_fmi2OK as OK, fmi2String, fmi2Type, fmi2Type_fmi2CoSimulation, fmi2ValueReference,
};
use corobot_safety::human::{body10_motion, EllipseParams, HumanDescription, Scenario};
use corobot_safety::models::{Causality, FmuConfig, FmuModel, ModelKind, Phase};
use corobot_safety::robot::{JointVector, Robot};

/// Samples per sequence unless `FMI2_STEP_STEPS` says otherwise.
const STEPS: usize = 800;

/// The FMI 2.0 functions the benchmark calls, resolved in the loaded shared library (which
/// stays loaded as long as this lives).
struct Fmi2 {
    _library: libloading::Library,
    instantiate: unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component,
    setup_experiment: unsafe extern "C" fn(
        fmi2Component,
        fmi2Boolean,
        fmi2Real,
        fmi2Real,
        fmi2Boolean,
        fmi2Real,
    ) -> fmi2Status,
    enter_initialization: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    exit_initialization: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    free_instance: unsafe extern "C" fn(fmi2Component),
    set_real: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Real,
    ) -> fmi2Status,
    get_real: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2Real,
    ) -> fmi2Status,
    do_step: unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status,
}

impl Fmi2 {
    /// Load `FMI2_STEP_LIBRARY`, or the cdylib cargo built beside this executable
    /// (`target/release/deps`).
    fn load() -> Self {
        let path = std::env::var_os("FMI2_STEP_LIBRARY")
            .map(std::path::PathBuf::from)
            .unwrap_or_else(|| {
                let exe = std::env::current_exe().expect("benchmark path");
                exe.with_file_name(format!(
                    "{}corobot_safety{}",
                    std::env::consts::DLL_PREFIX,
                    std::env::consts::DLL_SUFFIX
                ))
            });
        // SAFETY: the library is this crate's cdylib (or an FMU binary of it); loading runs no
        // initialisation code beyond the Rust runtime's.
        let library = unsafe { libloading::Library::new(&path) }.unwrap_or_else(|e| {
            panic!(
                "cannot load {}: {e} (`cargo bench --bench fmi2_step` builds it)",
                path.display()
            )
        });
        // SAFETY: each symbol is the FMI 2.0 function of that name, of the declared type.
        unsafe {
            Self {
                instantiate: *library.get(b"fmi2Instantiate").unwrap(),
                setup_experiment: *library.get(b"fmi2SetupExperiment").unwrap(),
                enter_initialization: *library.get(b"fmi2EnterInitializationMode").unwrap(),
                exit_initialization: *library.get(b"fmi2ExitInitializationMode").unwrap(),
                free_instance: *library.get(b"fmi2FreeInstance").unwrap(),
                set_real: *library.get(b"fmi2SetReal").unwrap(),
                get_real: *library.get(b"fmi2GetReal").unwrap(),
                do_step: *library.get(b"fmi2DoStep").unwrap(),
                _library: library,
            }
        }
    }
}

/// Samples per sequence: `FMI2_STEP_STEPS` or [`STEPS`].
fn steps() -> usize {
    std::env::var("FMI2_STEP_STEPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(STEPS)
}

/// Where the walkers go.
#[derive(Clone, Copy)]
enum Walk {
    /// A slow circle of radius 5.5 m around the base: about 4 m beyond the arm's reach.
    Far,
    /// The authors' ellipse, semi-axes (2, 1) m at 0.4 rad/s.
    Near,
    /// An ellipse of semi-axes (1.5, 1.0) m at 0.8 rad/s, through the arm's workspace.
    Through,
}

impl Walk {
    fn scenario(self) -> Scenario {
        let (semi_axes, angular_rate) = match self {
            Walk::Far => ([5.5, 5.5], 0.2),
            Walk::Near => ([2.0, 1.0], 0.4),
            Walk::Through => ([1.5, 1.0], 0.8),
        };
        Scenario::Ellipse(EllipseParams {
            center: [0.0, 0.0],
            semi_axes,
            angular_rate,
        })
    }
}

/// One benchmark sequence: the walk of each human.
struct Sequence {
    name: String,
    walks: Vec<Walk>,
}

/// Per-step times of a sequence (s) and how often the controller modified `u`.
struct Timing {
    steps: Vec<f64>,
    active: usize,
}

/// Prints the warnings and errors (the benchmark expects none). The FMU logs every message as
/// the format "%s" with the text as its one variadic argument.
extern "C" fn print_log(
    _env: *mut c_void,
    _name: *const c_char,
    status: fmi2Status,
    _category: *const c_char,
    _format: *const c_char,
    message: *const c_char,
) {
    if status != OK && !message.is_null() {
        // SAFETY: the FMU passes a NUL-terminated text for its "%s".
        let text = unsafe { std::ffi::CStr::from_ptr(message) };
        eprintln!("FMU log (status {status}): {}", text.to_string_lossy());
    }
}

fn ok(status: fmi2Status, what: &str) {
    assert_eq!(status, OK, "{what} failed");
}

/// Value references of the controller's variables by name.
struct Vrs {
    inputs: Vec<u32>,
    outputs: Vec<u32>,
    /// `phi`, `d`, `d_dot`: read (untimed) only for the trace.
    critical: Vec<u32>,
    n_human: usize,
}

impl Vrs {
    fn of(config: &FmuConfig, dof: usize, n_human: usize) -> Self {
        let model = config.build().expect("controller builds");
        let by_name = |name: &str| common::vr(model.as_ref(), name);
        let mut inputs = Vec::new();
        for signal in ["q", "dq", "u_ref"] {
            inputs.extend((1..=dof).map(|j| by_name(&format!("{signal}[{j}]"))));
        }
        for i in 1..=n_human {
            for signal in ["a", "b", "va", "vb"] {
                inputs.extend((1..=3).map(|k| by_name(&format!("human[{i}].{signal}[{k}]"))));
            }
        }
        let outputs = model
            .variables()
            .iter()
            .filter(|v| v.causality == Causality::Output && v.name.starts_with("u["))
            .map(|v| v.value_reference)
            .collect();
        let critical = ["phi", "d", "d_dot"].map(by_name).to_vec();
        Self {
            inputs,
            outputs,
            critical,
            n_human,
        }
    }
}

/// The controller configuration for `humans` walkers, the URI of its resources directory and
/// that directory (a temporary one, removed after the run).
fn controller_config(humans: usize) -> (FmuConfig, CString, std::path::PathBuf) {
    let robot = Robot::builtin("m16ib").unwrap();
    let one = HumanDescription::body10();
    let human = if humans == 1 {
        one
    } else {
        HumanDescription::repeated(&one, humans)
    };
    let config = FmuConfig {
        kind: ModelKind::SafetyController,
        robot: Some(robot.description().clone()),
        human: Some(human),
    };
    let dir = std::env::temp_dir().join(format!(
        "corobot-fmi2-bench-{}-h{humans}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("config.json"), config.to_json()).unwrap();
    let uri = format!("file://{}", dir.display()).replace(' ', "%20");
    (config, CString::new(uri).unwrap(), dir)
}

/// Run `sequence` once through the C ABI and time each step; with `trace`, append every
/// step's Real outputs (`u`, `phi`, `d`, `d_dot`) as the bits of the f64 in hex, one line a step.
fn run(fmi2: &Fmi2, sequence: &Sequence, steps: usize, trace: Option<&mut String>) -> Timing {
    let mut trace = trace;
    let robot = Robot::builtin("m16ib").unwrap();
    let dof = robot.dof();
    let (config, uri, resources) = controller_config(sequence.walks.len());
    let vrs = Vrs::of(&config, dof, 10 * sequence.walks.len());
    let guid = CString::new(config.guid()).unwrap();
    let functions = fmi2CallbackFunctions {
        logger: c_logger::variadic_logger(print_log),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    };
    let dt = robot.sample_time();
    let mut timing = Timing {
        steps: Vec::with_capacity(steps),
        active: 0,
    };
    // SAFETY: every pointer handed over points to live memory of the stated length; the
    // component is used only between its instantiation and its release.
    unsafe {
        let c: fmi2Component = (fmi2.instantiate)(
            c"bench".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            uri.as_ptr(),
            &functions,
            0,
            1,
        );
        assert!(!c.is_null(), "instantiation failed");
        ok((fmi2.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), "setup");
        ok((fmi2.enter_initialization)(c), "enter initialization");
        ok((fmi2.exit_initialization)(c), "exit initialization");
        let mut baseline = Baseline::new(&robot);
        let (mut q, mut dq) = (robot.home(), JointVector::zeros());
        let mut values = vec![0.0; vrs.inputs.len()];
        let mut u = vec![0.0; vrs.outputs.len()];
        for k in 0..steps {
            let t = k as f64 * dt;
            let u_ref = baseline.control(&q, &dq);
            fill_inputs(&mut values, sequence, t, (&q, &dq, &u_ref), dof);
            let start = Instant::now();
            ok(
                (fmi2.set_real)(c, vrs.inputs.as_ptr(), vrs.inputs.len(), values.as_ptr()),
                "fmi2SetReal",
            );
            ok(
                (fmi2.get_real)(c, vrs.outputs.as_ptr(), vrs.outputs.len(), u.as_mut_ptr()),
                "fmi2GetReal",
            );
            ok((fmi2.do_step)(c, t, dt, 1), "fmi2DoStep");
            timing.steps.push(start.elapsed().as_secs_f64());
            if let Some(text) = trace.as_deref_mut() {
                let mut extra = [0.0; 3];
                let n = vrs.critical.len();
                ok(
                    (fmi2.get_real)(c, vrs.critical.as_ptr(), n, extra.as_mut_ptr()),
                    "fmi2GetReal",
                );
                for x in u.iter().chain(&extra) {
                    text.push_str(&format!("{:016x} ", x.to_bits()));
                }
                text.push('\n');
            }
            let u = JointVector::from_fn(|j, _| if j < dof { u[j] } else { 0.0 });
            timing.active += (0..dof).any(|j| u[j] != u_ref[j]) as usize;
            baseline.step(t, dt);
            q += dq * dt + u * (0.5 * dt * dt);
            dq += u * dt;
        }
        (fmi2.free_instance)(c);
    }
    std::fs::remove_dir_all(&resources).expect("temporary resources removed");
    assert_eq!(vrs.n_human, 10 * sequence.walks.len());
    timing
}

/// The packaged baseline of the m16ib (tool circle by damped least squares), driven from Rust.
struct Baseline {
    model: Box<dyn FmuModel>,
    q: Vec<u32>,
    dq: Vec<u32>,
    u_ref: Vec<u32>,
}

impl Baseline {
    fn new(robot: &Robot) -> Self {
        let config = FmuConfig {
            kind: ModelKind::Baseline,
            robot: Some(robot.description().clone()),
            human: None,
        };
        let mut model = config.build().expect("baseline builds");
        model
            .exit_initialization(0.0)
            .expect("baseline initializes");
        let vrs = |signal: &str| -> Vec<u32> {
            (1..=robot.dof())
                .map(|j| {
                    let name = format!("{signal}[{j}]");
                    let v = model.variables().iter().find(|v| v.name == name);
                    v.unwrap_or_else(|| panic!("no baseline variable {name}"))
                        .value_reference
                })
                .collect()
        };
        Self {
            q: vrs("q"),
            dq: vrs("dq"),
            u_ref: vrs("u_ref"),
            model,
        }
    }

    /// The baseline control for the joint state.
    fn control(&mut self, q: &JointVector, dq: &JointVector) -> JointVector {
        for (j, (&vq, &vdq)) in self.q.iter().zip(&self.dq).enumerate() {
            self.model.set_real(vq, q[j], Phase::Running).unwrap();
            self.model.set_real(vdq, dq[j], Phase::Running).unwrap();
        }
        let mut u = JointVector::zeros();
        for (j, &v) in self.u_ref.iter().enumerate() {
            u[j] = self.model.get_real(v).unwrap();
        }
        u
    }

    fn step(&mut self, t: f64, dt: f64) {
        self.model.do_step(t, dt).unwrap();
    }
}

/// Robot state, baseline and every walker's capsules at time `t`, in the order of the vrs.
fn fill_inputs(
    values: &mut [f64],
    sequence: &Sequence,
    t: f64,
    (q, dq, u_ref): (&JointVector, &JointVector, &JointVector),
    dof: usize,
) {
    let mut at = 0;
    let mut push = |x: f64| {
        values[at] = x;
        at += 1;
    };
    for signal in [q, dq, u_ref] {
        signal.iter().take(dof).for_each(|&x| push(x));
    }
    for (w, walk) in sequence.walks.iter().enumerate() {
        // Walkers of one sequence start 4 s apart on their paths.
        let (pose, rate) = walk.scenario().sample(t + 4.0 * w as f64);
        for m in body10_motion(&pose, &rate) {
            for v in [m.a, m.b, m.va, m.vb] {
                v.iter().for_each(|&x| push(x));
            }
        }
    }
}

/// Mean, median, p99 and max of `times` (s), in µs.
fn summary(times: &mut [f64]) -> [f64; 4] {
    times.sort_by(f64::total_cmp);
    let n = times.len();
    let at = |p: f64| times[((n - 1) as f64 * p).round() as usize] * 1e6;
    let mean = times.iter().sum::<f64>() / n as f64 * 1e6;
    [mean, at(0.5), at(0.99), times[n - 1] * 1e6]
}

fn sequences() -> Vec<Sequence> {
    let one = |name: &str, walk| Sequence {
        name: name.into(),
        walks: vec![walk],
    };
    let mut list = vec![
        one("far (4 m beyond the arm)", Walk::Far),
        one("near (the paper's ellipse)", Walk::Near),
        one("through the arm (faster ellipse)", Walk::Through),
    ];
    for humans in [2, 5, 10] {
        let mut walks = vec![Walk::Near, Walk::Near];
        walks.resize(humans, Walk::Far);
        list.push(Sequence {
            name: format!("{humans} humans, two near ({} capsules)", 10 * humans),
            walks,
        });
        let walks = vec![Walk::Far; humans];
        list.push(Sequence {
            name: format!("{humans} humans, all far ({} capsules)", 10 * humans),
            walks,
        });
    }
    list
}

fn main() {
    let repeats: usize = std::env::var("FMI2_STEP_REPEATS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    // `cargo bench` passes `--bench`; a name filter selects sequences by substring.
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with("--"));
    let fmi2 = Fmi2::load();
    let steps = steps();
    // FMI2_STEP_TRACE=<file>: every output of every step, to compare two libraries.
    let trace_path = std::env::var_os("FMI2_STEP_TRACE");
    let mut trace = String::new();
    println!("| sequence | active | mean | median | p99 | max | worst, least of the runs |");
    println!("|---|---|---|---|---|---|---|");
    for sequence in sequences() {
        if filter.as_ref().is_some_and(|f| !sequence.name.contains(f)) {
            continue;
        }
        let mut times = Vec::new();
        let mut active = 0;
        // Per step, its least time over the runs: every run computes the same steps, so this
        // is the step's own work with preemption and cold caches of one run filtered out.
        let mut least = vec![f64::INFINITY; steps];
        for _ in 0..repeats {
            let timing = run(
                &fmi2,
                &sequence,
                steps,
                trace_path.is_some().then_some(&mut trace),
            );
            for (l, &t) in least.iter_mut().zip(&timing.steps) {
                *l = l.min(t);
            }
            times.extend(timing.steps);
            active += timing.active;
        }
        let share = active as f64 / times.len() as f64 * 100.0;
        let [mean, median, p99, max] = summary(&mut times);
        let (worst_step, worst) = (least.iter().enumerate())
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map_or((0, 0.0), |(k, &t)| (k, t * 1e6));
        println!(
            "| {} | {share:.0}% | {mean:.2} µs | {median:.2} µs | {p99:.1} µs | {max:.0} µs | {worst:.0} µs (step {worst_step}) |",
            sequence.name
        );
    }
    if let Some(path) = trace_path {
        std::fs::write(&path, trace).expect("trace written");
    }
}
