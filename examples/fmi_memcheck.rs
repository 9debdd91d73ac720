//! A C importer's session with both C ABIs, for valgrind (tests/python/test_valgrind.py).
//!
//! The exported functions are called as Rust functions with raw pointers, exactly as a C
//! importer calls them: instantiate from the built-in configuration by its token (no
//! resources), set parameters and array inputs, initialize, step with changing inputs, read
//! every output and string, get, serialize, deserialize, restore and free FMU states, make
//! calls the layers refuse (wrong state, NULL with a count, wrong nValues), reset, terminate
//! and free. Every leak, invalid read or uninitialised use on these paths is then valgrind's
//! to report. The run exits non-zero if a call answers other than expected, so a session that
//! silently stopped early cannot pass as clean.

#[path = "../tests/common/c_logger.rs"]
mod c_logger;

use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::atomic::{AtomicUsize, Ordering};

use corobot_safety::fmi2::*;
use corobot_safety::fmi3::*;
use corobot_safety::models::array_model::{ArrayModel, Mode};
use corobot_safety::models::array_table::{
    ArrayCausality, ArrayType, ArrayVariable, HUMANS_VR, SAMPLE_VR,
};
use corobot_safety::models::variables::{Causality, ScalarType};
use corobot_safety::models::{builtin_configs, FmuConfig};

/// Steps per session.
const STEPS: usize = 200;
/// Communication step (s).
const H: f64 = 0.01;
/// The FMUs driven: a controller (arrays sized by `humans`, the clock), a plant, a human.
const MODELS: [&str; 3] = ["SafetyController_planar2", "ArmPlant_planar2", "Human_disk"];

/// Counts the error lines logged, so refused calls are seen to say why.
#[derive(Default)]
struct Log {
    errors: usize,
}

/// Calls answered fmi2Error / fmi3Error so far (both standards give Error the code 3).
static REFUSED: AtomicUsize = AtomicUsize::new(0);
const ERROR: i64 = 3;

/// Exit 2 unless a call answered `want`.
fn check(what: &str, got: impl Into<i64>, want: impl Into<i64>) {
    let (got, want) = (got.into(), want.into());
    if got != want {
        eprintln!("{what}: status {got}, expected {want}");
        std::process::exit(2);
    }
    if got == ERROR {
        REFUSED.fetch_add(1, Ordering::Relaxed);
    }
}

/// Exit 2 unless every refusal since `before` logged at least one error line.
fn check_logged(what: &str, log: &Log, before: usize) {
    let refused = REFUSED.load(Ordering::Relaxed) - before;
    if log.errors < refused {
        eprintln!(
            "{what}: {refused} calls refused, {} error lines logged",
            log.errors
        );
        std::process::exit(2);
    }
}

fn config(identifier: &str) -> FmuConfig {
    builtin_configs()
        .into_iter()
        .find(|c| c.model_identifier() == identifier)
        .unwrap_or_else(|| panic!("no built-in configuration {identifier}"))
}

/// A smooth input value that changes every step.
fn wave(step: usize, k: usize) -> f64 {
    0.3 * (0.05 * step as f64 + 0.7 * k as f64).sin()
}

// ------------------------------------------------------------------------------------------
// FMI 2.0
// ------------------------------------------------------------------------------------------

extern "C" fn log2(
    env: *mut c_void,
    _instance: *const c_char,
    status: fmi2Status,
    _category: *const c_char,
    _format: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the environment is the session's `Log`; the message a NUL-terminated string.
    let log = unsafe { &mut *env.cast::<Log>() };
    let _ = unsafe { CStr::from_ptr(message) }.to_bytes().len();
    if status >= fmi2Status_fmi2Error {
        log.errors += 1;
    }
}

/// One FMI 2.0 session with the model `identifier`.
unsafe fn session2(identifier: &str) {
    let config = config(identifier);
    let model = config.build().expect("built-in model builds");
    let vars = model.variables();
    let of = |causality: Causality, ty: ScalarType| -> Vec<u32> {
        vars.iter()
            .filter(|v| v.causality == causality && v.scalar_type() == ty)
            .map(|v| v.value_reference)
            .collect()
    };
    let inputs = of(Causality::Input, ScalarType::Real);
    let real_out = of(Causality::Output, ScalarType::Real);
    let int_out = of(Causality::Output, ScalarType::Integer);
    let bool_out = of(Causality::Output, ScalarType::Boolean);
    let strings: Vec<u32> = vars
        .iter()
        .filter(|v| v.scalar_type() == ScalarType::String)
        .map(|v| v.value_reference)
        .collect();

    let mut log = Box::new(Log::default());
    let before = REFUSED.load(Ordering::Relaxed);
    let functions = fmi2CallbackFunctions {
        logger: c_logger::variadic_logger(log2),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: (&mut *log as *mut Log).cast(),
    };
    let guid = CString::new(config.guid()).unwrap();
    let name = CString::new(identifier).unwrap();
    unsafe {
        let c = fmi2Instantiate(
            name.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            null(),
            &functions,
            0,
            1,
        );
        assert!(!c.is_null(), "{identifier}: fmi2Instantiate refused");
        // Refused before initialization: stepping, NULL values with a count.
        check(
            "fmi2DoStep early",
            fmi2DoStep(c, 0.0, H, 1),
            fmi2Status_fmi2Error,
        );
        check(
            "fmi2SetReal NULL",
            fmi2SetReal(c, inputs.as_ptr(), inputs.len().max(1), null()),
            fmi2Status_fmi2Error,
        );
        check(
            "fmi2SetupExperiment",
            fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
            fmi2Status_fmi2OK,
        );
        check(
            "fmi2EnterInitializationMode",
            fmi2EnterInitializationMode(c),
            fmi2Status_fmi2OK,
        );
        check(
            "fmi2ExitInitializationMode",
            fmi2ExitInitializationMode(c),
            fmi2Status_fmi2OK,
        );
        let mut reals = vec![0.0; real_out.len()];
        let mut ints = vec![0; int_out.len()];
        let mut bools = vec![0; bool_out.len()];
        let mut texts: Vec<fmi2String> = vec![null(); strings.len()];
        let mut saved: fmi2FMUstate = null_mut();
        let mut t = 0.0;
        for step in 0..STEPS {
            let values: Vec<f64> = (0..inputs.len()).map(|k| wave(step, k)).collect();
            check(
                "fmi2SetReal",
                fmi2SetReal(c, inputs.as_ptr(), inputs.len(), values.as_ptr()),
                fmi2Status_fmi2OK,
            );
            let status = fmi2DoStep(c, t, H, 1);
            if status > fmi2Status_fmi2Warning {
                check("fmi2DoStep", status, fmi2Status_fmi2OK);
            }
            t += H;
            check(
                "fmi2GetReal",
                fmi2GetReal(c, real_out.as_ptr(), real_out.len(), reals.as_mut_ptr()),
                fmi2Status_fmi2OK,
            );
            check(
                "fmi2GetInteger",
                fmi2GetInteger(c, int_out.as_ptr(), int_out.len(), ints.as_mut_ptr()),
                fmi2Status_fmi2OK,
            );
            check(
                "fmi2GetBoolean",
                fmi2GetBoolean(c, bool_out.as_ptr(), bool_out.len(), bools.as_mut_ptr()),
                fmi2Status_fmi2OK,
            );
            check(
                "fmi2GetString",
                fmi2GetString(c, strings.as_ptr(), strings.len(), texts.as_mut_ptr()),
                fmi2Status_fmi2OK,
            );
            for &p in &texts {
                let _ = CStr::from_ptr(p).to_bytes().len();
            }
            if step == STEPS / 2 {
                check(
                    "fmi2GetFMUstate",
                    fmi2GetFMUstate(c, &mut saved),
                    fmi2Status_fmi2OK,
                );
            }
        }
        // Serialize, deserialize, restore, free.
        let mut size = 0;
        check(
            "fmi2SerializedFMUstateSize",
            fmi2SerializedFMUstateSize(c, saved, &mut size),
            fmi2Status_fmi2OK,
        );
        let mut bytes = vec![0 as fmi2Byte; size];
        check(
            "fmi2SerializeFMUstate short",
            fmi2SerializeFMUstate(c, saved, bytes.as_mut_ptr(), size - 1),
            fmi2Status_fmi2Error,
        );
        check(
            "fmi2SerializeFMUstate",
            fmi2SerializeFMUstate(c, saved, bytes.as_mut_ptr(), size),
            fmi2Status_fmi2OK,
        );
        let mut copy: fmi2FMUstate = null_mut();
        check(
            "fmi2DeSerializeFMUstate",
            fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size, &mut copy),
            fmi2Status_fmi2OK,
        );
        check(
            "fmi2DeSerializeFMUstate truncated",
            fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size / 2, &mut copy),
            fmi2Status_fmi2Error,
        );
        check(
            "fmi2SetFMUstate",
            fmi2SetFMUstate(c, copy),
            fmi2Status_fmi2OK,
        );
        check(
            "fmi2FreeFMUstate",
            fmi2FreeFMUstate(c, &mut copy),
            fmi2Status_fmi2OK,
        );
        // The state was saved after step STEPS / 2, at its end.
        let status = fmi2DoStep(c, (STEPS / 2 + 1) as f64 * H, H, 1);
        if status > fmi2Status_fmi2Warning {
            check("fmi2DoStep after restore", status, fmi2Status_fmi2OK);
        }
        check("fmi2Terminate", fmi2Terminate(c), fmi2Status_fmi2OK);
        check(
            "fmi2DoStep terminated",
            fmi2DoStep(c, t, H, 1),
            fmi2Status_fmi2Error,
        );
        check("fmi2Reset", fmi2Reset(c), fmi2Status_fmi2OK);
        // `saved` stays allocated across the reset: fmi2FreeInstance must release it.
        fmi2FreeInstance(c);
    }
    check_logged(identifier, &log, before);
}

// ------------------------------------------------------------------------------------------
// FMI 3.0
// ------------------------------------------------------------------------------------------

unsafe extern "C" fn log3(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    _category: fmi3String,
    message: fmi3String,
) {
    // SAFETY: the environment is the session's `Log`; the message a NUL-terminated string.
    let log = unsafe { &mut *env.cast::<Log>() };
    let _ = unsafe { CStr::from_ptr(message) }.to_bytes().len();
    if status >= fmi3Status_fmi3Error {
        log.errors += 1;
    }
}

/// The FMI 3.0 variables of `config` with `humans` humans (1 where there is no `humans`).
fn variables3(config: &FmuConfig, humans: u64) -> Vec<ArrayVariable> {
    let mut model = ArrayModel::new(config.clone()).expect("built-in model builds");
    if model.table().by_name("humans").is_some() {
        model
            .set_uint64(&[HUMANS_VR], &[humans], Mode::Configuration)
            .expect("humans is settable");
    }
    model.variables().to_vec()
}

/// Value references and total value count of the variables matching `keep`.
fn select(vars: &[ArrayVariable], keep: impl Fn(&ArrayVariable) -> bool) -> (Vec<u32>, usize) {
    let chosen: Vec<&ArrayVariable> = vars.iter().filter(|v| keep(v)).collect();
    (
        chosen.iter().map(|v| v.value_reference).collect(),
        chosen.iter().map(|v| v.value_count()).sum(),
    )
}

/// One FMI 3.0 session with the model `identifier`, in event mode or not.
unsafe fn session3(identifier: &str, event_mode: bool) {
    let config = config(identifier);
    let has_humans = ArrayModel::new(config.clone())
        .unwrap()
        .table()
        .by_name("humans")
        .is_some();
    let humans = if has_humans { 2 } else { 1 };
    let vars = variables3(&config, humans);
    let is = |v: &ArrayVariable, c: ArrayCausality, t: ArrayType| v.causality == c && v.ty == t;
    let (inputs, n_in) = select(&vars, |v| is(v, ArrayCausality::Input, ArrayType::Float64));
    let (real_out, n_real) = select(&vars, |v| is(v, ArrayCausality::Output, ArrayType::Float64));
    let (int_out, n_int) = select(&vars, |v| is(v, ArrayCausality::Output, ArrayType::Int32));
    let (enum_out, n_enum) = select(&vars, |v| {
        v.causality == ArrayCausality::Output && matches!(v.ty, ArrayType::Enumeration(_))
    });
    let (bool_out, n_bool) = select(&vars, |v| is(v, ArrayCausality::Output, ArrayType::Boolean));
    let (strings, n_strings) = select(&vars, |v| v.ty == ArrayType::String);
    let (float_params, n_params) = select(&vars, |v| {
        is(v, ArrayCausality::Parameter, ArrayType::Float64)
    });
    let has_clock = vars.iter().any(|v| v.value_reference == SAMPLE_VR);

    let mut log = Box::new(Log::default());
    let before = REFUSED.load(Ordering::Relaxed);
    let token = CString::new(config.guid()).unwrap();
    let name = CString::new(identifier).unwrap();
    let env: fmi3InstanceEnvironment = (&mut *log as *mut Log).cast();
    unsafe {
        let refused = fmi3InstantiateModelExchange(
            name.as_ptr(),
            token.as_ptr(),
            null(),
            false,
            true,
            env,
            Some(log3),
        );
        assert!(refused.is_null());
        REFUSED.fetch_add(1, Ordering::Relaxed);
        let wrong = fmi3InstantiateCoSimulation(
            name.as_ptr(),
            c"{00000000-0000-0000-0000-000000000000}".as_ptr(),
            null(),
            false,
            true,
            false,
            false,
            null(),
            0,
            env,
            Some(log3),
            None,
        );
        assert!(wrong.is_null());
        REFUSED.fetch_add(1, Ordering::Relaxed);
        let c = fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            null(),
            false,
            true,
            event_mode,
            false,
            null(),
            0,
            env,
            Some(log3),
            None,
        );
        assert!(
            !c.is_null(),
            "{identifier}: fmi3InstantiateCoSimulation refused"
        );
        let ok = fmi3Status_fmi3OK;
        let error = fmi3Status_fmi3Error;
        let mut reals = vec![0.0; n_real];
        // Refused in Instantiated: getters, stepping.
        check(
            "fmi3GetFloat64 instantiated",
            fmi3GetFloat64(
                c,
                real_out.as_ptr(),
                real_out.len(),
                reals.as_mut_ptr(),
                n_real,
            ),
            error,
        );
        if has_humans {
            check(
                "fmi3EnterConfigurationMode",
                fmi3EnterConfigurationMode(c),
                ok,
            );
            check(
                "fmi3SetUInt64 humans",
                fmi3SetUInt64(c, &HUMANS_VR, 1, &humans, 1),
                ok,
            );
            check(
                "fmi3ExitConfigurationMode",
                fmi3ExitConfigurationMode(c),
                ok,
            );
        }
        // Parameters: the start values written back, once with a wrong count.
        let mut params = vec![0.0; n_params];
        if n_params > 0 {
            check(
                "fmi3SetFloat64 wrong nValues",
                fmi3SetFloat64(
                    c,
                    float_params.as_ptr(),
                    float_params.len(),
                    params.as_ptr(),
                    n_params - 1,
                ),
                error,
            );
        }
        check(
            "fmi3EnterInitializationMode",
            fmi3EnterInitializationMode(c, false, 0.0, 0.0, true, STEPS as f64 * H),
            ok,
        );
        check(
            "fmi3GetFloat64 parameters",
            fmi3GetFloat64(
                c,
                float_params.as_ptr(),
                float_params.len(),
                params.as_mut_ptr(),
                n_params,
            ),
            ok,
        );
        check(
            "fmi3SetFloat64 parameters",
            fmi3SetFloat64(
                c,
                float_params.as_ptr(),
                float_params.len(),
                params.as_ptr(),
                n_params,
            ),
            ok,
        );
        check(
            "fmi3ExitInitializationMode",
            fmi3ExitInitializationMode(c),
            ok,
        );
        if event_mode {
            check("fmi3EnterStepMode", fmi3EnterStepMode(c), ok);
        }
        let mut ints = vec![0; n_int];
        let mut enums = vec![0; n_enum];
        let mut bools = vec![false; n_bool];
        let mut texts: Vec<fmi3String> = vec![null(); n_strings];
        let mut saved: fmi3FMUState = null_mut();
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        let mut t = 0.0;
        for step in 0..STEPS {
            if event_mode && has_clock && step % 2 == 0 {
                check("fmi3EnterEventMode", fmi3EnterEventMode(c), ok);
                let tick = true;
                check("fmi3SetClock", fmi3SetClock(c, &SAMPLE_VR, 1, &tick), ok);
                let (mut need, mut stop, mut nominals, mut values, mut defined, mut next) =
                    (false, false, false, false, false, 0.0);
                check(
                    "fmi3UpdateDiscreteStates",
                    fmi3UpdateDiscreteStates(
                        c,
                        &mut need,
                        &mut stop,
                        &mut nominals,
                        &mut values,
                        &mut defined,
                        &mut next,
                    ),
                    ok,
                );
                check("fmi3EnterStepMode", fmi3EnterStepMode(c), ok);
            }
            let values: Vec<f64> = (0..n_in).map(|k| wave(step, k)).collect();
            check(
                "fmi3SetFloat64",
                fmi3SetFloat64(c, inputs.as_ptr(), inputs.len(), values.as_ptr(), n_in),
                ok,
            );
            if n_in > 0 && step == 3 {
                check(
                    "fmi3SetFloat64 too many",
                    fmi3SetFloat64(c, inputs.as_ptr(), inputs.len(), values.as_ptr(), n_in - 1),
                    error,
                );
                check(
                    "fmi3SetFloat64 NULL",
                    fmi3SetFloat64(c, inputs.as_ptr(), inputs.len(), null(), n_in),
                    error,
                );
                let tick = true;
                check(
                    "fmi3SetClock step mode",
                    fmi3SetClock(c, &SAMPLE_VR, 1, &tick),
                    error,
                );
            }
            let status = fmi3DoStep(
                c,
                t,
                H,
                false,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            );
            if status > fmi3Status_fmi3Warning {
                check("fmi3DoStep", status, ok);
            }
            t += H;
            check(
                "fmi3GetFloat64",
                fmi3GetFloat64(
                    c,
                    real_out.as_ptr(),
                    real_out.len(),
                    reals.as_mut_ptr(),
                    n_real,
                ),
                ok,
            );
            check(
                "fmi3GetInt32",
                fmi3GetInt32(c, int_out.as_ptr(), int_out.len(), ints.as_mut_ptr(), n_int),
                ok,
            );
            check(
                "fmi3GetInt64",
                fmi3GetInt64(
                    c,
                    enum_out.as_ptr(),
                    enum_out.len(),
                    enums.as_mut_ptr(),
                    n_enum,
                ),
                ok,
            );
            check(
                "fmi3GetBoolean",
                fmi3GetBoolean(
                    c,
                    bool_out.as_ptr(),
                    bool_out.len(),
                    bools.as_mut_ptr(),
                    n_bool,
                ),
                ok,
            );
            check(
                "fmi3GetString",
                fmi3GetString(
                    c,
                    strings.as_ptr(),
                    strings.len(),
                    texts.as_mut_ptr(),
                    n_strings,
                ),
                ok,
            );
            for &p in &texts {
                let _ = CStr::from_ptr(p).to_bytes().len();
            }
            if step == STEPS / 2 {
                check("fmi3GetFMUState", fmi3GetFMUState(c, &mut saved), ok);
            } else if step == STEPS / 2 + 10 {
                // Overwriting a handle in place.
                check("fmi3GetFMUState again", fmi3GetFMUState(c, &mut saved), ok);
            }
        }
        let mut size = 0;
        check(
            "fmi3SerializedFMUStateSize",
            fmi3SerializedFMUStateSize(c, saved, &mut size),
            ok,
        );
        let mut bytes = vec![0_u8; size];
        check(
            "fmi3SerializeFMUState short",
            fmi3SerializeFMUState(c, saved, bytes.as_mut_ptr(), size - 1),
            error,
        );
        check(
            "fmi3SerializeFMUState",
            fmi3SerializeFMUState(c, saved, bytes.as_mut_ptr(), size),
            ok,
        );
        let mut copy: fmi3FMUState = null_mut();
        check(
            "fmi3DeserializeFMUState",
            fmi3DeserializeFMUState(c, bytes.as_ptr(), size, &mut copy),
            ok,
        );
        check(
            "fmi3DeserializeFMUState truncated",
            fmi3DeserializeFMUState(c, bytes.as_ptr(), size / 2, &mut copy),
            error,
        );
        check("fmi3SetFMUState", fmi3SetFMUState(c, copy), ok);
        // The handle was last overwritten after step STEPS / 2 + 10, at its end.
        t = (STEPS / 2 + 11) as f64 * H;
        let status = fmi3DoStep(
            c,
            t,
            H,
            false,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        );
        if status > fmi3Status_fmi3Warning {
            check("fmi3DoStep after restore", status, ok);
        }
        t += H;
        check("fmi3FreeFMUState", fmi3FreeFMUState(c, &mut copy), ok);
        check("fmi3FreeFMUState again", fmi3FreeFMUState(c, &mut copy), ok);
        check(
            "fmi3EnterConfigurationMode in step mode",
            fmi3EnterConfigurationMode(c),
            error,
        );
        check("fmi3Terminate", fmi3Terminate(c), ok);
        check(
            "fmi3DoStep terminated",
            fmi3DoStep(
                c,
                t,
                H,
                false,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            ),
            error,
        );
        check("fmi3Reset", fmi3Reset(c), ok);
        // `saved` stays allocated across the reset: fmi3FreeInstance must release it.
        fmi3FreeInstance(c);
    }
    check_logged(identifier, &log, before);
}

fn main() {
    for identifier in MODELS {
        // SAFETY: the sessions pass valid pointers and counts except where a refusal is the
        // point, and there only NULL pointers and counts smaller than the buffers.
        unsafe {
            session2(identifier);
            session3(identifier, false);
            session3(identifier, true);
        }
    }
    println!("fmi_memcheck: {} models, both layers, done", MODELS.len());
}
