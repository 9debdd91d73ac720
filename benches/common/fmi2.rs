//! The safety controller through the FMI 2.0 C ABI: timed by `fmi2_step`, and the reference
//! that `fmi3_step` checks its outputs against.

#[path = "../../tests/common/c_logger.rs"]
mod c_logger;
#[path = "../../tests/common/mod.rs"]
mod test_common;

use std::ffi::{c_char, c_void, CString};
use std::ptr::null_mut;
use std::time::Instant;

use corobot_safety::fmi2::{
    fmi2Boolean, fmi2CallbackFunctions, fmi2Component, fmi2Real, fmi2Status,
    fmi2Status_fmi2OK as OK, fmi2String, fmi2Type, fmi2Type_fmi2CoSimulation, fmi2ValueReference,
};
use corobot_safety::models::{Causality, FmuConfig};

use super::{closed_loop, robot, Inputs, Resources, Sequence, Stepper, Timing};

/// The FMI 2.0 functions the benchmark calls, resolved in the loaded shared library (which
/// stays loaded as long as this lives).
pub struct Fmi2 {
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
    /// Load `FMI2_STEP_LIBRARY`, or the cdylib cargo built beside this executable.
    pub fn load() -> Self {
        let library = super::load_library("FMI2_STEP_LIBRARY", "fmi2_step");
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

    /// Run `sequence` once through the C ABI with the `_h<N>` controller of its walkers (see
    /// [`closed_loop`]).
    pub fn run(&self, sequence: &Sequence, steps: usize, trace: Option<&mut String>) -> Timing {
        let resources = Resources::new(sequence.walks.len(), "fmi2");
        let uri = format!("file://{}", resources.dir.display()).replace(' ', "%20");
        let uri = CString::new(uri).unwrap();
        let dof = robot().dof();
        let vrs = Vrs::of(&resources.config, dof, 10 * sequence.walks.len());
        let guid = CString::new(resources.config.guid()).unwrap();
        let functions = fmi2CallbackFunctions {
            logger: c_logger::variadic_logger(print_log),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: null_mut(),
        };
        // SAFETY: every pointer handed over points to live memory of the stated length; the
        // component is used only between its instantiation and its release.
        let component = unsafe {
            let c: fmi2Component = (self.instantiate)(
                c"bench".as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                uri.as_ptr(),
                &functions,
                0,
                1,
            );
            assert!(!c.is_null(), "instantiation failed");
            ok((self.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), "setup");
            ok((self.enter_initialization)(c), "enter initialization");
            ok((self.exit_initialization)(c), "exit initialization");
            c
        };
        let mut stepper = Fmi2Stepper {
            fmi2: self,
            component,
            values: vec![0.0; vrs.inputs.len()],
            vrs,
        };
        let timing = closed_loop(&mut stepper, sequence, steps, trace);
        // SAFETY: the component is live and not used after this.
        unsafe { (self.free_instance)(component) };
        timing
    }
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
}

impl Vrs {
    fn of(config: &FmuConfig, dof: usize, n_human: usize) -> Self {
        let model = config.build().expect("controller builds");
        let by_name = |name: &str| test_common::vr(model.as_ref(), name);
        let mut inputs = Vec::new();
        for signal in ["q", "dq", "u_ref"] {
            inputs.extend((1..=dof).map(|j| by_name(&format!("{signal}[{j}]"))));
        }
        for i in 1..=n_human {
            for signal in ["a", "b", "va", "vb"] {
                inputs.extend((1..=3).map(|k| by_name(&format!("human[{i}].{signal}[{k}]"))));
            }
        }
        let outputs: Vec<u32> = model
            .variables()
            .iter()
            .filter(|v| v.causality == Causality::Output && v.name.starts_with("u["))
            .map(|v| v.value_reference)
            .collect();
        assert_eq!(outputs.len(), dof);
        let critical = ["phi", "d", "d_dot"].map(by_name).to_vec();
        Self {
            inputs,
            outputs,
            critical,
        }
    }
}

/// One component in the closed loop: one `fmi2SetReal` of every input, one `fmi2GetReal` of
/// `u`, one `fmi2DoStep` per sample.
struct Fmi2Stepper<'a> {
    fmi2: &'a Fmi2,
    component: fmi2Component,
    vrs: Vrs,
    /// The inputs in the order of `vrs.inputs`.
    values: Vec<f64>,
}

impl Stepper for Fmi2Stepper<'_> {
    fn step(&mut self, t: f64, dt: f64, inputs: &Inputs, u: &mut [f64]) -> f64 {
        let mut at = 0;
        let mut push = |x: f64| {
            self.values[at] = x;
            at += 1;
        };
        for signal in [&inputs.q, &inputs.dq, &inputs.u_ref] {
            signal.iter().take(u.len()).for_each(|&x| push(x));
        }
        for m in &inputs.capsules {
            for v in [m.a, m.b, m.va, m.vb] {
                v.iter().for_each(|&x| push(x));
            }
        }
        assert_eq!(at, self.values.len(), "one value per input");
        let (fmi2, c, vrs) = (self.fmi2, self.component, &self.vrs);
        let start = Instant::now();
        // SAFETY: the component is live; the arrays hold the stated number of values.
        unsafe {
            let values = self.values.as_ptr();
            ok(
                (fmi2.set_real)(c, vrs.inputs.as_ptr(), vrs.inputs.len(), values),
                "fmi2SetReal",
            );
            ok(
                (fmi2.get_real)(c, vrs.outputs.as_ptr(), u.len(), u.as_mut_ptr()),
                "fmi2GetReal",
            );
            ok((fmi2.do_step)(c, t, dt, 1), "fmi2DoStep");
        }
        start.elapsed().as_secs_f64()
    }

    fn critical(&mut self) -> [f64; 3] {
        let mut extra = [0.0; 3];
        let vrs = &self.vrs.critical;
        // SAFETY: the component is live; `extra` holds one value per value reference.
        let status = unsafe {
            (self.fmi2.get_real)(self.component, vrs.as_ptr(), vrs.len(), extra.as_mut_ptr())
        };
        ok(status, "fmi2GetReal");
        extra
    }
}
