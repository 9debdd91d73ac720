//! What the C-ABI step benchmarks (`fmi2_step`, `fmi3_step`) share: the closed-loop sequences,
//! the loading of the shipped library, the statistics and the table, so that both time the
//! same steps and print rows that compare line by line.
//!
//! A benchmark drives its FMI version through a [`Stepper`]; [`closed_loop`] feeds it the
//! sequence's inputs (the m16ib following its packaged baseline, the walkers' capsules) and
//! integrates the control it returns.

pub mod fmi2;

use std::ffi::OsString;
use std::path::PathBuf;

use corobot_safety::geometry::CapsuleMotion;
use corobot_safety::human::{body10_motion, EllipseParams, HumanDescription, Scenario};
use corobot_safety::models::{FmuConfig, FmuModel, ModelKind, Phase};
use corobot_safety::robot::{JointVector, Robot};

/// Samples per sequence unless `<PREFIX>_STEPS` says otherwise.
const STEPS: usize = 800;

/// The run's settings, from the environment variables of a benchmark's prefix and its
/// arguments.
pub struct Options {
    /// `<PREFIX>_REPEATS`: runs of each sequence (default 3), pooled in the table.
    pub repeats: usize,
    /// `<PREFIX>_STEPS`: samples per sequence (default 800).
    pub steps: usize,
    /// The first argument that is not an option: rows are selected by substring.
    pub filter: Option<String>,
    /// `<PREFIX>_TRACE`: the file that gets every output of every step (exact bits).
    pub trace: Option<OsString>,
}

impl Options {
    pub fn from_env(prefix: &str) -> Self {
        let number = |name: &str| {
            std::env::var(format!("{prefix}_{name}"))
                .ok()
                .and_then(|s| s.parse().ok())
        };
        Self {
            repeats: number("REPEATS").unwrap_or(3),
            steps: number("STEPS").unwrap_or(STEPS),
            // `cargo bench` passes `--bench`.
            filter: std::env::args().skip(1).find(|a| !a.starts_with("--")),
            trace: std::env::var_os(format!("{prefix}_TRACE")),
        }
    }

    /// Whether the row `name` is wanted.
    pub fn selects(&self, name: &str) -> bool {
        self.filter.as_ref().is_none_or(|f| name.contains(f))
    }
}

/// The shared library named by the environment variable `variable`, or else the cdylib cargo
/// built beside this executable (`target/release/deps`); `bench` names the benchmark that
/// builds it, for the message if it is missing.
pub fn load_library(variable: &str, bench: &str) -> libloading::Library {
    let path = std::env::var_os(variable)
        .map(PathBuf::from)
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
    unsafe { libloading::Library::new(&path) }.unwrap_or_else(|e| {
        panic!(
            "cannot load {}: {e} (`cargo bench --bench {bench}` builds it)",
            path.display()
        )
    })
}

/// Where the walkers go.
#[derive(Clone, Copy)]
pub enum Walk {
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
pub struct Sequence {
    pub name: String,
    pub walks: Vec<Walk>,
}

pub fn sequences() -> Vec<Sequence> {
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

/// The benchmarked robot.
pub fn robot() -> Robot {
    Robot::builtin("m16ib").unwrap()
}

/// The controller configuration for `humans` body10 walkers, written as `config.json` into a
/// temporary resources directory that lives as long as this.
pub struct Resources {
    pub config: FmuConfig,
    pub dir: PathBuf,
}

impl Resources {
    /// `tag` keeps the directories of concurrent benchmarks apart.
    pub fn new(humans: usize, tag: &str) -> Self {
        let one = HumanDescription::body10();
        let human = if humans == 1 {
            one
        } else {
            HumanDescription::repeated(&one, humans)
        };
        let config = FmuConfig {
            kind: ModelKind::SafetyController,
            robot: Some(robot().description().clone()),
            human: Some(human),
        };
        let dir = std::env::temp_dir().join(format!(
            "corobot-{tag}-bench-{}-h{humans}",
            std::process::id()
        ));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("config.json"), config.to_json()).unwrap();
        Self { config, dir }
    }
}

impl Drop for Resources {
    fn drop(&mut self) {
        let removed = std::fs::remove_dir_all(&self.dir);
        // A second panic while unwinding would abort and hide the first one.
        if !std::thread::panicking() {
            removed.expect("temporary resources removed");
        }
    }
}

/// The controller's inputs of one sample.
pub struct Inputs {
    pub q: JointVector,
    pub dq: JointVector,
    pub u_ref: JointVector,
    /// Every walker's capsules, walker by walker.
    pub capsules: Vec<CapsuleMotion>,
}

/// One FMI version's way through a sample of the controller.
pub trait Stepper {
    /// Hand over `inputs`, read the control into `u` (one value per joint) and step from `t`
    /// by `dt`; the time (s) of exactly the calls an importer makes.
    fn step(&mut self, t: f64, dt: f64, inputs: &Inputs, u: &mut [f64]) -> f64;
    /// `phi`, `d`, `d_dot` after the step, read untimed for the trace.
    fn critical(&mut self) -> [f64; 3];
}

/// Per-step times of a sequence (s) and how often the controller modified `u`.
pub struct Timing {
    pub steps: Vec<f64>,
    pub active: usize,
}

/// Run `sequence` once through `stepper` and time each step; with `trace`, append every
/// step's Real outputs (`u`, `phi`, `d`, `d_dot`) as the bits of the f64 in hex, one line a step.
pub fn closed_loop(
    stepper: &mut dyn Stepper,
    sequence: &Sequence,
    steps: usize,
    mut trace: Option<&mut String>,
) -> Timing {
    let robot = robot();
    let dof = robot.dof();
    let dt = robot.sample_time();
    let mut timing = Timing {
        steps: Vec::with_capacity(steps),
        active: 0,
    };
    let mut baseline = Baseline::new(&robot);
    let mut inputs = Inputs {
        q: robot.home(),
        dq: JointVector::zeros(),
        u_ref: JointVector::zeros(),
        capsules: Vec::with_capacity(10 * sequence.walks.len()),
    };
    let mut u = vec![0.0; dof];
    for k in 0..steps {
        let t = k as f64 * dt;
        inputs.u_ref = baseline.control(&inputs.q, &inputs.dq);
        inputs.capsules.clear();
        for (w, walk) in sequence.walks.iter().enumerate() {
            // Walkers of one sequence start 4 s apart on their paths.
            let (pose, rate) = walk.scenario().sample(t + 4.0 * w as f64);
            inputs.capsules.extend(body10_motion(&pose, &rate));
        }
        timing.steps.push(stepper.step(t, dt, &inputs, &mut u));
        if let Some(text) = trace.as_deref_mut() {
            for x in u.iter().chain(&stepper.critical()) {
                text.push_str(&format!("{:016x} ", x.to_bits()));
            }
            text.push('\n');
        }
        let u = JointVector::from_fn(|j, _| if j < dof { u[j] } else { 0.0 });
        timing.active += (0..dof).any(|j| u[j] != inputs.u_ref[j]) as usize;
        baseline.step(t, dt);
        inputs.q += inputs.dq * dt + u * (0.5 * dt * dt);
        inputs.dq += u * dt;
    }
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

/// Mean, median, p99 and max of `times` (s), in µs.
fn summary(times: &mut [f64]) -> [f64; 4] {
    times.sort_by(f64::total_cmp);
    let n = times.len();
    let at = |p: f64| times[((n - 1) as f64 * p).round() as usize] * 1e6;
    let mean = times.iter().sum::<f64>() / n as f64 * 1e6;
    [mean, at(0.5), at(0.99), times[n - 1] * 1e6]
}

pub fn print_header() {
    println!("| sequence | active | mean | median | p99 | max | worst, least of the runs |");
    println!("|---|---|---|---|---|---|---|");
}

/// Run a sequence `options.repeats` times with `run` (which appends to the trace it is given)
/// and print its row `name`.
pub fn report(
    name: &str,
    options: &Options,
    mut trace: Option<&mut String>,
    mut run: impl FnMut(Option<&mut String>) -> Timing,
) {
    let mut times = Vec::new();
    let mut active = 0;
    // Per step, its least time over the runs: every run computes the same steps, so this is
    // the step's own work with preemption and cold caches of one run filtered out.
    let mut least = vec![f64::INFINITY; options.steps];
    for _ in 0..options.repeats {
        let timing = run(trace.as_deref_mut());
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
        "| {name} | {share:.0}% | {mean:.2} µs | {median:.2} µs | {p99:.1} µs | {max:.0} µs | {worst:.0} µs (step {worst_step}) |"
    );
}
