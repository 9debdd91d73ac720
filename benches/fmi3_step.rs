//! The safety controller's step through the FMI 3.0 C ABI, as an importer sees it: one
//! `fmi3SetFloat64` of every input array (`q`, `dq`, `u_ref`, `human_a`, `human_b`,
//! `human_va`, `human_vb` in one call), one `fmi3GetFloat64` of `u`, one `fmi3DoStep`, per
//! sample, over the closed loops of `fmi2_step` (the sequences, statistics and table are
//! shared, in `benches/common`). Each sequence runs on one controller whose structural
//! parameter `humans` (set in configuration mode) is its number of walkers, where `fmi2_step`
//! instantiates the `_h<N>` configuration.
//!
//! Every sequence is timed twice: without event mode (the rows named as in `fmi2_step`), and
//! with event mode (rows ending in ", event mode"): per sample `fmi3EnterEventMode`,
//! `fmi3SetClock` of `sample`, the set and get, `fmi3EnterStepMode`, `fmi3DoStep`, all timed.
//!
//! Before timing, every selected sequence runs once through the FMI 2.0 functions and once
//! through each FMI 3.0 variant, and the benchmark stops unless `u`, `phi`, `d` and `d_dot` of
//! every step are the same bits: the array layer must give exactly the FMI 2.0 outputs.
//!
//! The library is the cdylib that `cargo bench` builds beside this benchmark (it exports both
//! layers), or the file that `FMI3_STEP_LIBRARY` names (an FMI 3.0 FMU binary; the FMI 2.0
//! reference is then `FMI2_STEP_LIBRARY` or the cdylib). `FMI3_STEP_REPEATS`,
//! `FMI3_STEP_STEPS`, `FMI3_STEP_TRACE` and the name filter argument work as the `FMI2_STEP_`
//! ones of `fmi2_step`; the trace holds the runs without event mode, so it is byte for byte
//! the `FMI2_STEP_TRACE` of the same sequences and repeats.

#[path = "common/mod.rs"]
mod common;

use std::ffi::{CStr, CString};
use std::ptr::null;
use std::time::Instant;

use corobot_safety::fmi3::{
    fmi3Boolean, fmi3Clock, fmi3Float64, fmi3Instance, fmi3InstanceEnvironment,
    fmi3IntermediateUpdateCallback, fmi3LogMessageCallback, fmi3Status, fmi3Status_fmi3OK as OK,
    fmi3String, fmi3UInt64, fmi3ValueReference,
};
use corobot_safety::models::array_model::ArrayModel;
use corobot_safety::models::FmuConfig;

use common::fmi2::Fmi2;
use common::{
    closed_loop, print_header, report, robot, sequences, Inputs, Options, Resources, Sequence,
    Stepper, Timing,
};

type Setter<T> = unsafe extern "C" fn(
    fmi3Instance,
    *const fmi3ValueReference,
    usize,
    *const T,
    usize,
) -> fmi3Status;
type Mode = unsafe extern "C" fn(fmi3Instance) -> fmi3Status;

/// The FMI 3.0 functions the benchmark calls, resolved in the loaded shared library (which
/// stays loaded as long as this lives).
struct Fmi3 {
    _library: libloading::Library,
    instantiate: unsafe extern "C" fn(
        fmi3String,
        fmi3String,
        fmi3String,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *const fmi3ValueReference,
        usize,
        fmi3InstanceEnvironment,
        fmi3LogMessageCallback,
        fmi3IntermediateUpdateCallback,
    ) -> fmi3Instance,
    enter_configuration: Mode,
    exit_configuration: Mode,
    enter_initialization: unsafe extern "C" fn(
        fmi3Instance,
        fmi3Boolean,
        fmi3Float64,
        fmi3Float64,
        fmi3Boolean,
        fmi3Float64,
    ) -> fmi3Status,
    exit_initialization: Mode,
    enter_event_mode: Mode,
    enter_step_mode: Mode,
    free_instance: unsafe extern "C" fn(fmi3Instance),
    set_uint64: Setter<fmi3UInt64>,
    set_float64: Setter<fmi3Float64>,
    get_float64: unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *mut fmi3Float64,
        usize,
    ) -> fmi3Status,
    set_clock: unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *const fmi3Clock,
    ) -> fmi3Status,
    do_step: unsafe extern "C" fn(
        fmi3Instance,
        fmi3Float64,
        fmi3Float64,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ) -> fmi3Status,
}

impl Fmi3 {
    fn load() -> Self {
        let library = common::load_library("FMI3_STEP_LIBRARY", "fmi3_step");
        // SAFETY: each symbol is the FMI 3.0 function of that name, of the declared type.
        unsafe {
            Self {
                instantiate: *library.get(b"fmi3InstantiateCoSimulation").unwrap(),
                enter_configuration: *library.get(b"fmi3EnterConfigurationMode").unwrap(),
                exit_configuration: *library.get(b"fmi3ExitConfigurationMode").unwrap(),
                enter_initialization: *library.get(b"fmi3EnterInitializationMode").unwrap(),
                exit_initialization: *library.get(b"fmi3ExitInitializationMode").unwrap(),
                enter_event_mode: *library.get(b"fmi3EnterEventMode").unwrap(),
                enter_step_mode: *library.get(b"fmi3EnterStepMode").unwrap(),
                free_instance: *library.get(b"fmi3FreeInstance").unwrap(),
                set_uint64: *library.get(b"fmi3SetUInt64").unwrap(),
                set_float64: *library.get(b"fmi3SetFloat64").unwrap(),
                get_float64: *library.get(b"fmi3GetFloat64").unwrap(),
                set_clock: *library.get(b"fmi3SetClock").unwrap(),
                do_step: *library.get(b"fmi3DoStep").unwrap(),
                _library: library,
            }
        }
    }

    /// Run `sequence` once on one controller with `humans` = its walkers, with or without
    /// event mode (see [`closed_loop`]).
    fn run(
        &self,
        sequence: &Sequence,
        steps: usize,
        event_mode: bool,
        trace: Option<&mut String>,
    ) -> Timing {
        // The one-human configuration: `humans` makes the copies.
        let resources = Resources::new(1, "fmi3");
        let path = CString::new(format!("{}/", resources.dir.display())).unwrap();
        let token = CString::new(resources.config.guid()).unwrap();
        let vrs = Vrs::of(&resources.config);
        let humans = sequence.walks.len() as u64;
        // SAFETY: every pointer handed over points to live memory of the stated length; the
        // instance is used only between its instantiation and its release.
        let instance = unsafe {
            let c = (self.instantiate)(
                c"bench".as_ptr(),
                token.as_ptr(),
                path.as_ptr(),
                false,
                false,
                event_mode,
                false,
                null(),
                0,
                std::ptr::null_mut(),
                Some(print_log),
                None,
            );
            assert!(!c.is_null(), "instantiation failed");
            ok((self.enter_configuration)(c), "fmi3EnterConfigurationMode");
            let humans_vr = [vrs.humans];
            ok(
                (self.set_uint64)(c, humans_vr.as_ptr(), 1, &humans, 1),
                "fmi3SetUInt64(humans)",
            );
            ok((self.exit_configuration)(c), "fmi3ExitConfigurationMode");
            ok(
                (self.enter_initialization)(c, false, 0.0, 0.0, false, 0.0),
                "fmi3EnterInitializationMode",
            );
            // With event mode, this leaves the instance in event mode for the first tick.
            ok((self.exit_initialization)(c), "fmi3ExitInitializationMode");
            c
        };
        let dof = robot().dof();
        let capsules = 10 * sequence.walks.len();
        let mut stepper = Fmi3Stepper {
            fmi3: self,
            instance,
            values: vec![0.0; 3 * dof + 4 * 3 * capsules],
            vrs,
            event_mode,
            in_event_mode: event_mode,
        };
        let timing = closed_loop(&mut stepper, sequence, steps, trace);
        // SAFETY: the instance is live and not used after this.
        unsafe { (self.free_instance)(instance) };
        timing
    }
}

/// Prints the warnings and errors (the benchmark expects none).
unsafe extern "C" fn print_log(
    _env: fmi3InstanceEnvironment,
    status: fmi3Status,
    _category: fmi3String,
    message: fmi3String,
) {
    if status != OK && !message.is_null() {
        // SAFETY: the FMU passes a NUL-terminated text.
        let text = unsafe { CStr::from_ptr(message) };
        eprintln!("FMU log (status {status}): {}", text.to_string_lossy());
    }
}

fn ok(status: fmi3Status, what: &str) {
    assert_eq!(status, OK, "{what} failed");
}

/// Value references of the controller's arrays.
struct Vrs {
    /// `q`, `dq`, `u_ref`, `human_a`, `human_b`, `human_va`, `human_vb`: the order of the
    /// values [`Fmi3Stepper`] fills.
    inputs: [u32; 7],
    u: u32,
    /// `phi`, `d`, `d_dot`: read (untimed) only for the trace.
    critical: [u32; 3],
    humans: u32,
    sample: u32,
}

impl Vrs {
    fn of(config: &FmuConfig) -> Self {
        let model = ArrayModel::new(config.clone()).expect("controller builds");
        let vr = |name: &str| {
            let variable = model.table().by_name(name);
            variable
                .unwrap_or_else(|| panic!("no array {name}"))
                .value_reference
        };
        Self {
            inputs: [
                "q", "dq", "u_ref", "human_a", "human_b", "human_va", "human_vb",
            ]
            .map(vr),
            u: vr("u"),
            critical: ["phi", "d", "d_dot"].map(vr),
            humans: vr("humans"),
            sample: vr("sample"),
        }
    }
}

/// One instance in the closed loop.
struct Fmi3Stepper<'a> {
    fmi3: &'a Fmi3,
    instance: fmi3Instance,
    vrs: Vrs,
    /// The elements of the input arrays, array after array.
    values: Vec<f64>,
    /// Whether `sample` ticks in event mode every sample.
    event_mode: bool,
    /// Whether the instance is in event mode now (after initialization it is).
    in_event_mode: bool,
}

impl Stepper for Fmi3Stepper<'_> {
    fn step(&mut self, t: f64, dt: f64, inputs: &Inputs, u: &mut [f64]) -> f64 {
        let dof = u.len();
        let mut at = 0;
        let mut push = |x: f64| {
            self.values[at] = x;
            at += 1;
        };
        for signal in [&inputs.q, &inputs.dq, &inputs.u_ref] {
            signal.iter().take(dof).for_each(|&x| push(x));
        }
        // `[humans, c, 3]` row-major: capsule after capsule, one array per endpoint signal.
        for endpoint in 0..4 {
            for m in &inputs.capsules {
                let v = [m.a, m.b, m.va, m.vb][endpoint];
                v.iter().for_each(|&x| push(x));
            }
        }
        assert_eq!(at, self.values.len(), "one value per array element");
        let (fmi3, c, vrs) = (self.fmi3, self.instance, &self.vrs);
        let (mut event, mut terminate, mut early, mut reached) = (false, false, false, 0.0);
        let start = Instant::now();
        // SAFETY: the instance is live; the arrays hold the stated number of values.
        unsafe {
            if self.event_mode {
                if !self.in_event_mode {
                    ok((fmi3.enter_event_mode)(c), "fmi3EnterEventMode");
                }
                ok(
                    (fmi3.set_clock)(c, &vrs.sample, 1, &true),
                    "fmi3SetClock(sample)",
                );
            }
            let (n, values) = (self.values.len(), self.values.as_ptr());
            ok(
                (fmi3.set_float64)(c, vrs.inputs.as_ptr(), vrs.inputs.len(), values, n),
                "fmi3SetFloat64",
            );
            ok(
                (fmi3.get_float64)(c, &vrs.u, 1, u.as_mut_ptr(), dof),
                "fmi3GetFloat64",
            );
            if self.event_mode {
                ok((fmi3.enter_step_mode)(c), "fmi3EnterStepMode");
            }
            ok(
                (fmi3.do_step)(
                    c,
                    t,
                    dt,
                    true,
                    &mut event,
                    &mut terminate,
                    &mut early,
                    &mut reached,
                ),
                "fmi3DoStep",
            );
        }
        let elapsed = start.elapsed().as_secs_f64();
        self.in_event_mode = false;
        assert!(
            !(event || terminate || early),
            "fmi3DoStep asks for no event"
        );
        elapsed
    }

    fn critical(&mut self) -> [f64; 3] {
        let mut extra = [0.0; 3];
        let vrs = &self.vrs.critical;
        // SAFETY: the instance is live; `extra` holds one value per scalar.
        let status = unsafe {
            (self.fmi3.get_float64)(self.instance, vrs.as_ptr(), 3, extra.as_mut_ptr(), 3)
        };
        ok(status, "fmi3GetFloat64");
        extra
    }
}

/// Stop unless `sequence` gives, step by step, the same bits through the FMI 2.0 functions
/// as through the FMI 3.0 ones with and without event mode.
fn check_bit_for_bit(fmi2: &Fmi2, fmi3: &Fmi3, sequence: &Sequence, steps: usize) {
    let mut reference = String::new();
    fmi2.run(sequence, steps, Some(&mut reference));
    for event_mode in [false, true] {
        let mut trace = String::new();
        fmi3.run(sequence, steps, event_mode, Some(&mut trace));
        let differs = reference
            .lines()
            .zip(trace.lines())
            .position(|(a, b)| a != b);
        assert!(
            differs.is_none() && reference.len() == trace.len(),
            "{} (event mode: {event_mode}): the FMI 3.0 outputs differ from the FMI 2.0 ones \
             from step {}",
            sequence.name,
            differs.unwrap_or(steps)
        );
    }
}

fn main() {
    let options = Options::from_env("FMI3_STEP");
    let fmi3 = Fmi3::load();
    let fmi2 = Fmi2::load();
    let variants = [(false, ""), (true, ", event mode")];
    let row = |sequence: &Sequence, suffix: &str| format!("{}{suffix}", sequence.name);
    let selected: Vec<_> = sequences()
        .into_iter()
        .filter(|s| variants.iter().any(|(_, x)| options.selects(&row(s, x))))
        .collect();
    for sequence in &selected {
        check_bit_for_bit(&fmi2, &fmi3, sequence, options.steps);
    }
    eprintln!(
        "FMI 3.0 outputs bit for bit the FMI 2.0 ones: {} sequences of {} steps, with and without event mode",
        selected.len(),
        options.steps
    );
    let mut trace = String::new();
    print_header();
    for (event_mode, suffix) in variants {
        for sequence in &selected {
            let name = row(sequence, suffix);
            if !options.selects(&name) {
                continue;
            }
            // The trace is that of fmi2_step: the runs without event mode.
            let trace = (options.trace.is_some() && !event_mode).then_some(&mut trace);
            report(&name, &options, trace, |trace| {
                fmi3.run(sequence, options.steps, event_mode, trace)
            });
        }
    }
    if let Some(path) = &options.trace {
        std::fs::write(path, trace).expect("trace written");
    }
}
