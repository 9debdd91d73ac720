//! The FMI 2.0 C boundary driven through its exported functions, with a mock model injected by
//! `instantiate_with_model`: call sequence, guard, NULL checks, logging, FMU state, threads.
//!
//! The mock integrates its input: x' = u, output y = x + gain * u (direct feedthrough). Every
//! expected value is computed here from that law, independently of the FMI layer.

#[path = "common/c_logger.rs"]
mod c_logger;
mod common;

use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::{Arc, Mutex};

use common::variable;
use corobot_safety::fmi2::*;
use corobot_safety::fmi2::{
    fmi2Status_fmi2Discard as DISCARD, fmi2Status_fmi2Error as ERROR,
    fmi2Status_fmi2Fatal as FATAL, fmi2Status_fmi2OK as OK, fmi2Status_fmi2Warning as WARNING,
};
use corobot_safety::models::{
    Causality, FmuModel, LogCategory, ModelError, Phase, Start, Variability, Variable,
};

const GUID: &str = "{00000000-0000-0000-0000-00000000abcd}";
const U: u32 = 0;
const Y: u32 = 1;
const GAIN: u32 = 2;
const X: u32 = 3;
const PANIC_VR: u32 = 42;

// ------------------------------------------------------------------------------------------
// Mock model
// ------------------------------------------------------------------------------------------

struct Mock {
    variables: Vec<Variable>,
    x: f64,
    u: f64,
    gain: f64,
    steps: i32,
    label: String,
    log: Vec<(LogCategory, String)>,
    /// Every `set_log_categories` the instance made: per category (declaration order), wanted.
    told: Arc<Mutex<Vec<[bool; LogCategory::COUNT]>>>,
}

impl Mock {
    fn new() -> Mock {
        use Causality::*;
        use Variability::*;
        Mock {
            variables: vec![
                variable("u", U, Start::Real(Some(0.0)), Input, Continuous),
                variable("y", Y, Start::Real(None), Output, Continuous),
                variable("gain", GAIN, Start::Real(Some(1.0)), Parameter, Fixed),
                variable("x", X, Start::Real(None), Output, Continuous),
            ],
            x: 0.0,
            u: 0.0,
            gain: 1.0,
            steps: 0,
            label: "start".into(),
            log: Vec::new(),
            told: Arc::default(),
        }
    }
}

fn unknown(vr: u32, ty: &'static str) -> ModelError {
    ModelError::UnknownValueReference { vr, ty }
}

impl FmuModel for Mock {
    fn variables(&self) -> &[Variable] {
        &self.variables
    }
    fn get_real(&mut self, vr: u32) -> Result<f64, ModelError> {
        match vr {
            U => Ok(self.u),
            Y => Ok(self.x + self.gain * self.u),
            GAIN => Ok(self.gain),
            X => Ok(self.x),
            _ => Err(unknown(vr, "Real")),
        }
    }
    fn set_real(&mut self, vr: u32, value: f64, phase: Phase) -> Result<(), ModelError> {
        match vr {
            U if value.is_nan() => Err(ModelError::InvalidValue {
                name: "u".into(),
                value: value.to_string(),
                why: "NaN".into(),
            }),
            U => {
                self.u = value;
                self.log
                    .push((LogCategory::All, format!("u = {value} (100% %s %d %n)")));
                Ok(())
            }
            GAIN if phase == Phase::Running => Err(ModelError::NotSettable {
                name: "gain".into(),
                why: "fixed",
            }),
            GAIN => {
                self.gain = value;
                Ok(())
            }
            PANIC_VR => panic!("boom from the mock"),
            _ => Err(unknown(vr, "Real")),
        }
    }
    fn get_integer(&mut self, vr: u32) -> Result<i32, ModelError> {
        if vr == 0 {
            Ok(self.steps)
        } else {
            Err(unknown(vr, "Integer"))
        }
    }
    fn set_integer(&mut self, vr: u32, _: i32, _: Phase) -> Result<(), ModelError> {
        Err(unknown(vr, "Integer"))
    }
    fn get_boolean(&mut self, vr: u32) -> Result<bool, ModelError> {
        if vr == 0 {
            Ok(self.x > 0.0)
        } else {
            Err(unknown(vr, "Boolean"))
        }
    }
    fn set_boolean(&mut self, vr: u32, _: bool, _: Phase) -> Result<(), ModelError> {
        Err(unknown(vr, "Boolean"))
    }
    fn get_string(&mut self, vr: u32) -> Result<&str, ModelError> {
        if vr == 0 {
            Ok(&self.label)
        } else {
            Err(unknown(vr, "String"))
        }
    }
    fn set_string(&mut self, vr: u32, value: &str, _: Phase) -> Result<(), ModelError> {
        if vr != 0 {
            return Err(unknown(vr, "String"));
        }
        self.label = value.to_owned();
        Ok(())
    }
    fn exit_initialization(&mut self, _start_time: f64) -> Result<(), ModelError> {
        if self.gain < 0.0 {
            return Err(ModelError::Config("gain must be >= 0".into()));
        }
        Ok(())
    }
    fn do_step(&mut self, _time: f64, step: f64) -> Result<(), ModelError> {
        if self.u > 1e6 {
            return Err(ModelError::InvalidValue {
                name: "u".into(),
                value: self.u.to_string(),
                why: "too large".into(),
            });
        }
        if self.u < 0.0 {
            self.log
                .push((LogCategory::Warning, "negative input".into()));
        }
        self.x += step * self.u;
        self.steps += 1;
        Ok(())
    }
    fn reset(&mut self) {
        *self = Mock::new();
    }
    fn save_state(&self) -> Vec<u8> {
        [self.x, self.u, self.gain, f64::from(self.steps)]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect()
    }
    fn load_state(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        if bytes.len() != 32 {
            return Err(ModelError::State(format!(
                "expected 32 bytes, got {}",
                bytes.len()
            )));
        }
        let f = |i: usize| f64::from_le_bytes(bytes[8 * i..8 * i + 8].try_into().unwrap());
        (self.x, self.u, self.gain, self.steps) = (f(0), f(1), f(2), f(3) as i32);
        Ok(())
    }
    fn set_log_categories(&mut self, wanted: &dyn Fn(LogCategory) -> bool) {
        self.told.lock().unwrap().push(LogCategory::ALL.map(wanted));
    }
    fn drain_log(&mut self, sink: &mut dyn FnMut(LogCategory, &str)) {
        for (category, message) in self.log.drain(..) {
            sink(category, &message);
        }
    }
}

// ------------------------------------------------------------------------------------------
// Logger that collects messages
// ------------------------------------------------------------------------------------------

#[derive(Clone, Debug)]
struct Record {
    instance: String,
    status: fmi2Status,
    category: String,
    format: String,
    message: String,
}

#[derive(Default)]
struct Log {
    records: Mutex<Vec<Record>>,
}

impl Log {
    fn take(&self) -> Vec<Record> {
        std::mem::take(&mut *self.records.lock().unwrap())
    }
    fn messages(&self) -> String {
        self.take()
            .iter()
            .map(|r| format!("[{}] {}\n", r.category, r.message))
            .collect()
    }
}

fn text(p: *const c_char) -> String {
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// Receives the logger's first variadic argument as a plain parameter. The FMI logger type is
/// variadic; on x86_64 System V and AArch64 Linux a variadic call passes its first pointer
/// arguments in the same registers as a non-variadic one, so this definition is ABI-compatible
/// for calls with exactly one extra `char*` argument, which is what a "%s" format uses.
extern "C" fn collect(
    env: *mut c_void,
    instance: *const c_char,
    status: fmi2Status,
    category: *const c_char,
    format: *const c_char,
    arg: *const c_char,
) {
    let log = unsafe { &*(env as *const Log) };
    log.records.lock().unwrap().push(Record {
        instance: text(instance),
        status,
        category: text(category),
        format: text(format),
        message: text(arg),
    });
}

fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: c_logger::variadic_logger(collect),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}

// ------------------------------------------------------------------------------------------
// A thin test wrapper around one instance
// ------------------------------------------------------------------------------------------

struct Slave {
    c: fmi2Component,
    log: Box<Log>,
}

impl Slave {
    fn new(logging_on: bool) -> Slave {
        Slave::named("mock", logging_on)
    }
    fn named(name: &str, logging_on: bool) -> Slave {
        let log = Box::<Log>::default();
        let functions = callbacks(&log);
        let c = unsafe {
            instantiate_with_model(
                Box::new(Mock::new()),
                GUID,
                name,
                Some(&functions),
                logging_on,
            )
        };
        assert!(!c.is_null());
        Slave { c, log }
    }
    fn initialize(&self, start: f64) {
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, start, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(self.c), OK);
            assert_eq!(fmi2ExitInitializationMode(self.c), OK);
        }
    }
    fn set(&self, vr: u32, value: f64) -> fmi2Status {
        unsafe { fmi2SetReal(self.c, &vr, 1, &value) }
    }
    fn get(&self, vr: u32) -> f64 {
        let mut value = f64::NAN;
        assert_eq!(
            unsafe { fmi2GetReal(self.c, &vr, 1, &mut value) },
            OK,
            "{}",
            self.log.messages()
        );
        value
    }
    fn get_status(&self, vr: u32) -> fmi2Status {
        let mut value = 0.0;
        unsafe { fmi2GetReal(self.c, &vr, 1, &mut value) }
    }
    fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { fmi2DoStep(self.c, t, h, 1) }
    }
}

impl Drop for Slave {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
}

fn errors(records: &[Record]) -> Vec<&Record> {
    records.iter().filter(|r| r.status >= ERROR).collect()
}

// ------------------------------------------------------------------------------------------
// Tests
// ------------------------------------------------------------------------------------------

#[test]
fn platform_and_version() {
    assert_eq!(text(unsafe { fmi2GetTypesPlatform() }), "default");
    assert_eq!(text(unsafe { fmi2GetVersion() }), "2.0");
}

#[test]
fn variable_steps_integrate_the_input_exactly() {
    let s = Slave::new(false);
    unsafe { assert_eq!(fmi2SetupExperiment(s.c, 1, 1e-6, 0.5, 1, 10.0), OK) };
    unsafe { assert_eq!(fmi2EnterInitializationMode(s.c), OK) };
    assert_eq!(
        s.set(GAIN, 2.0),
        OK,
        "parameters are settable in initialization mode"
    );
    assert_eq!(s.set(U, 3.0), OK);
    assert_eq!(
        s.get(Y),
        6.0,
        "direct feedthrough: y = x + gain u with x = 0"
    );
    unsafe { assert_eq!(fmi2ExitInitializationMode(s.c), OK) };

    let steps = [0.001, 0.01, 0.0003, 0.1, 0.002];
    let (mut t, mut x) = (0.5, 0.0);
    for (i, &h) in steps.iter().enumerate() {
        let u = i as f64 - 1.0 + 0.5;
        assert_eq!(s.set(U, u), OK);
        let status = s.step(t, h);
        // A negative input makes the mock warn: the warning reaches the return value.
        assert_eq!(status, if u < 0.0 { WARNING } else { OK });
        x += h * u;
        t += h;
        assert!((s.get(X) - x).abs() < 1e-15);
    }
    let mut last = 0.0;
    unsafe {
        assert_eq!(
            fmi2GetRealStatus(s.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut last),
            OK
        )
    };
    assert_eq!(last, t);
    assert_eq!(
        s.set(GAIN, 5.0),
        ERROR,
        "a fixed parameter is refused while running"
    );
    assert!(s
        .log
        .messages()
        .contains("fmi2SetReal: variable 'gain' cannot be set"));
    unsafe { assert_eq!(fmi2Terminate(s.c), OK) };
    assert_eq!(s.get(X), x, "outputs stay readable after terminate");
    assert_eq!(s.set(U, 1.0), ERROR, "no setting after terminate");
}

#[test]
fn calls_out_of_sequence_are_refused_logged_and_harmless() {
    let s = Slave::new(false);
    assert_eq!(s.step(0.0, 0.1), ERROR);
    assert_eq!(
        s.get_status(Y),
        ERROR,
        "no reading before initialization mode"
    );
    unsafe { assert_eq!(fmi2ExitInitializationMode(s.c), ERROR) };
    unsafe { assert_eq!(fmi2Terminate(s.c), ERROR) };
    let records = s.log.take();
    let refused: Vec<&str> = records.iter().map(|r| r.message.as_str()).collect();
    assert_eq!(refused.len(), 4, "{refused:?}");
    assert!(
        refused[0].starts_with("fmi2DoStep: not allowed in state instantiated"),
        "{}",
        refused[0]
    );
    assert!(refused[1].starts_with("fmi2GetReal: not allowed in state instantiated"));
    assert!(refused[2].starts_with("fmi2ExitInitializationMode:"));
    assert!(records
        .iter()
        .all(|r| r.status == ERROR && r.category == "logStatusError" && r.instance == "mock"));
    // Nothing changed: the normal sequence still works.
    s.initialize(0.0);
    unsafe {
        assert_eq!(
            fmi2EnterInitializationMode(s.c),
            ERROR,
            "no second initialization"
        )
    };
    unsafe { assert_eq!(fmi2SetupExperiment(s.c, 0, 0.0, 0.0, 0, 0.0), ERROR) };
    assert_eq!(s.step(0.0, 0.1), OK);
}

#[test]
fn null_arrays_are_errors_unless_empty() {
    let s = Slave::new(false);
    s.initialize(0.0);
    let vr = [U];
    let mut value = [0.0];
    unsafe {
        assert_eq!(fmi2GetReal(s.c, null(), 1, value.as_mut_ptr()), ERROR);
        assert_eq!(fmi2GetReal(s.c, vr.as_ptr(), 1, null_mut()), ERROR);
        assert_eq!(fmi2SetReal(s.c, vr.as_ptr(), 1, null()), ERROR);
        assert_eq!(fmi2GetInteger(s.c, null(), 2, null_mut()), ERROR);
        assert_eq!(fmi2SetBoolean(s.c, null(), 1, null()), ERROR);
        assert_eq!(fmi2GetString(s.c, vr.as_ptr(), 1, null_mut()), ERROR);
        assert_eq!(fmi2SetDebugLogging(s.c, 1, 2, null()), ERROR);
    }
    let messages = s.log.messages();
    assert!(
        messages.contains("fmi2GetReal: vr[] is NULL but its length is 1"),
        "{messages}"
    );
    assert!(
        messages.contains("fmi2GetReal: value[] is NULL"),
        "{messages}"
    );
    assert!(
        messages.contains("fmi2SetDebugLogging: categories[] is NULL"),
        "{messages}"
    );
    unsafe {
        assert_eq!(fmi2GetReal(s.c, null(), 0, null_mut()), OK);
        assert_eq!(fmi2SetReal(s.c, null(), 0, null()), OK);
        assert_eq!(fmi2GetString(s.c, null(), 0, null_mut()), OK);
        assert_eq!(fmi2SetString(s.c, null(), 0, null()), OK);
    }
}

#[test]
fn a_null_instance_is_an_error_everywhere() {
    let c = null_mut();
    let mut real = 0.0;
    let mut state: fmi2FMUstate = null_mut();
    let mut size = 0usize;
    unsafe {
        let statuses = [
            fmi2SetDebugLogging(c, 1, 0, null()),
            fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
            fmi2EnterInitializationMode(c),
            fmi2ExitInitializationMode(c),
            fmi2Terminate(c),
            fmi2Reset(c),
            fmi2GetReal(c, null(), 0, null_mut()),
            fmi2SetReal(c, null(), 0, null()),
            fmi2GetFMUstate(c, &mut state),
            fmi2SetFMUstate(c, state),
            fmi2FreeFMUstate(c, &mut state),
            fmi2SerializedFMUstateSize(c, state, &mut size),
            fmi2DoStep(c, 0.0, 0.1, 0),
            fmi2CancelStep(c),
            fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut real),
        ];
        assert!(statuses.iter().all(|&s| s == ERROR), "{statuses:?}");
        fmi2FreeInstance(c); // ignored
    }
}

#[test]
fn communication_points_must_match_within_tolerance() {
    let s = Slave::new(false);
    s.initialize(100.0);
    assert_eq!(s.step(100.0 + 1e-6, 0.1), ERROR);
    assert!(s.log.messages().contains("currentCommunicationPoint"));
    assert_eq!(s.step(100.0, 0.0), ERROR);
    assert_eq!(s.step(100.0, -0.1), ERROR);
    assert_eq!(s.step(100.0, f64::NAN), ERROR);
    assert_eq!(s.step(f64::NAN, 0.1), ERROR);
    // Round-off of a master accumulating its clock is accepted (1e-9 relative).
    assert_eq!(s.step(100.0 + 9e-8, 0.1), OK);
    // Time continues from the master's point, so its drift does not add up to a refusal.
    assert_eq!(s.step(100.1 + 18e-8, 0.1), OK);
    assert_eq!(s.step(100.2 + 27e-8, 0.1), OK);
}

#[test]
fn a_model_failure_enters_error_state_until_reset() {
    let s = Slave::new(false);
    s.initialize(0.0);
    assert_eq!(s.set(U, f64::NAN), ERROR, "value rejected by the model");
    assert_eq!(s.set(U, 2e6), OK);
    assert_eq!(s.step(0.0, 0.1), ERROR);
    assert!(s
        .log
        .messages()
        .contains("fmi2DoStep: step from t = 0 s by 0.1 s failed: invalid value"));
    assert_eq!(s.step(0.0, 0.1), ERROR);
    assert!(s.log.messages().contains("not allowed in state error"));
    assert_eq!(s.get(U), 2e6, "outputs remain readable in state error");
    unsafe { assert_eq!(fmi2Reset(s.c), OK) };
    assert_eq!(
        s.get_status(U),
        ERROR,
        "reset returns to instantiated: no reading yet"
    );
    s.initialize(0.0);
    assert_eq!(s.get(U), 0.0, "reset restored the start values");
    assert_eq!(s.step(0.0, 0.1), OK);

    let bad = Slave::new(false);
    unsafe { assert_eq!(fmi2EnterInitializationMode(bad.c), OK) };
    assert_eq!(bad.set(GAIN, -1.0), OK);
    unsafe { assert_eq!(fmi2ExitInitializationMode(bad.c), ERROR) };
    assert!(bad
        .log
        .messages()
        .contains("initialization failed: configuration: gain must be >= 0"));
    assert_eq!(bad.step(0.0, 0.1), ERROR);
}

#[test]
fn a_panic_becomes_fatal_and_never_unwinds() {
    let s = Slave::new(false);
    s.initialize(0.0);
    assert_eq!(s.set(PANIC_VR, 1.0), FATAL);
    let records = s.log.take();
    assert_eq!(records.len(), 1);
    assert_eq!(records[0].status, FATAL);
    assert!(
        records[0].message.contains("boom from the mock"),
        "{}",
        records[0].message
    );
    assert!(records[0]
        .message
        .starts_with("fmi2SetReal: internal error"));
    // Fatal: everything refused, but freeing works (in Drop).
    assert_eq!(s.step(0.0, 0.1), ERROR);
    assert_eq!(s.get_status(U), ERROR);
    unsafe { assert_eq!(fmi2Reset(s.c), ERROR) };
    assert!(s.log.messages().contains("not allowed in state fatal"));
}

#[test]
fn logging_follows_categories_and_never_uses_the_message_as_format() {
    let s = Slave::named("inst%s", false);
    s.initialize(0.0);
    assert_eq!(s.set(U, 1.0), OK);
    assert!(
        s.log.take().is_empty(),
        "debug messages are off with loggingOn = false"
    );
    assert_eq!(s.get_status(77), ERROR);
    let records = s.log.take();
    assert_eq!(
        errors(&records).len(),
        1,
        "errors are logged even with loggingOn = false"
    );

    unsafe { assert_eq!(fmi2SetDebugLogging(s.c, 1, 0, null()), OK) };
    assert_eq!(s.set(U, 1.5), OK);
    let records = s.log.take();
    assert_eq!(records.len(), 1);
    let r = &records[0];
    assert_eq!(r.format, "%s");
    assert_eq!(
        r.message, "u = 1.5 (100% %s %d %n)",
        "the text arrives verbatim as the argument"
    );
    assert_eq!(
        (r.instance.as_str(), r.category.as_str(), r.status),
        ("inst%s", "logAll", OK)
    );

    let off = [c"logAll".as_ptr()];
    unsafe { assert_eq!(fmi2SetDebugLogging(s.c, 0, 1, off.as_ptr()), OK) };
    assert_eq!(s.set(U, -1.0), OK);
    assert!(s.log.take().is_empty(), "logAll switched off alone");
    assert_eq!(s.step(0.0, 0.1), WARNING);
    let records = s.log.take();
    assert_eq!(records.len(), 1, "warnings still on");
    assert_eq!(
        (records[0].category.as_str(), records[0].status),
        ("logStatusWarning", WARNING)
    );

    let bogus = [c"logStatusError".as_ptr(), c"logBogus".as_ptr()];
    unsafe { assert_eq!(fmi2SetDebugLogging(s.c, 0, 2, bogus.as_ptr()), ERROR) };
    assert!(s.log.messages().contains("unknown log category 'logBogus'"));
    let errors_off = [c"logStatusError".as_ptr()];
    unsafe { assert_eq!(fmi2SetDebugLogging(s.c, 0, 1, errors_off.as_ptr()), OK) };
    assert_eq!(s.get_status(77), ERROR);
    assert!(s.log.take().is_empty(), "errors can be silenced explicitly");

    let silent = Slave::new(false);
    let no_logger = unsafe { instantiate_with_model(Box::new(Mock::new()), GUID, "x", None, true) };
    unsafe {
        assert_eq!(
            fmi2DoStep(no_logger, 0.0, 1.0, 0),
            ERROR,
            "no logger: still a clean error"
        );
        fmi2FreeInstance(no_logger);
    }
    drop(silent);
}

/// The instance tells its model which log categories reach the importer, at instantiation
/// and after every fmi2SetDebugLogging (so a model formats no line the logger would drop):
/// the FMI rules of the logger, with errors on even when `loggingOn` is false.
#[test]
fn the_model_is_told_which_log_categories_reach_the_importer() {
    let mock = Mock::new();
    let told = Arc::clone(&mock.told);
    let log = Box::<Log>::default();
    let functions = callbacks(&log);
    let c =
        unsafe { instantiate_with_model(Box::new(mock), GUID, "told", Some(&functions), false) };
    assert!(!c.is_null());
    let last = || *told.lock().unwrap().last().expect("the model was told");
    // [Warning, Error, SafetyIntervention, All]
    assert_eq!(
        last(),
        [false, true, false, false],
        "loggingOn = false: errors only"
    );
    // fmi2SetDebugLogging(loggingOn, categories) and what the model is told then.
    let cases: [(i32, &[&CStr], [bool; 4], &str); 3] = [
        (
            1,
            &[c"logSafetyIntervention"],
            [false, true, true, false],
            "one category switched on",
        ),
        (1, &[], [true; 4], "no categories: all of them"),
        (
            0,
            &[c"logStatusError"],
            [true, false, true, true],
            "errors switched off explicitly",
        ),
    ];
    for (logging_on, categories, told_then, why) in cases {
        let pointers: Vec<_> = categories.iter().map(|n| n.as_ptr()).collect();
        let categories = if pointers.is_empty() {
            null()
        } else {
            pointers.as_ptr()
        };
        let n = pointers.len();
        unsafe { assert_eq!(fmi2SetDebugLogging(c, logging_on, n, categories), OK) };
        assert_eq!(last(), told_then, "{why}");
    }
    let calls = told.lock().unwrap().len();
    let bogus = [c"logBogus".as_ptr()];
    unsafe { assert_eq!(fmi2SetDebugLogging(c, 1, 1, bogus.as_ptr()), ERROR) };
    assert_eq!(
        told.lock().unwrap().len(),
        calls,
        "a refused call changes nothing"
    );
    unsafe { fmi2FreeInstance(c) };
}

/// Run `n` unit steps of input `u` from `t`.
fn run(s: &Slave, t: f64, inputs: &[f64]) -> f64 {
    let mut t = t;
    for &u in inputs {
        assert_eq!(s.set(U, u), OK);
        assert!(s.step(t, 0.25) <= WARNING);
        t += 0.25;
    }
    t
}

#[test]
fn fmu_state_get_set_restores_time_state_and_trajectory() {
    let s = Slave::new(false);
    s.initialize(0.0);
    let t1 = run(&s, 0.0, &[1.0, 2.0]);
    let x1 = s.get(X);
    let mut state: fmi2FMUstate = null_mut();
    unsafe { assert_eq!(fmi2GetFMUstate(s.c, &mut state), OK) };
    assert!(!state.is_null());
    let t2 = run(&s, t1, &[3.0, 4.0]);
    let x2 = s.get(X);
    unsafe { assert_eq!(fmi2SetFMUstate(s.c, state), OK) };
    assert_eq!(s.get(X), x1);
    assert_eq!(
        s.step(t2, 0.25),
        ERROR,
        "time went back to t1 with the state"
    );
    assert_eq!(run(&s, t1, &[3.0, 4.0]), t2);
    assert_eq!(s.get(X), x2, "same inputs from the same state: same result");
    // Overwrite in place: the handle stays the same.
    let before = state;
    unsafe { assert_eq!(fmi2GetFMUstate(s.c, &mut state), OK) };
    assert_eq!(state, before);
    unsafe {
        assert_eq!(fmi2FreeFMUstate(s.c, &mut state), OK);
        assert!(state.is_null());
        assert_eq!(fmi2FreeFMUstate(s.c, &mut state), OK, "NULL state: ignored");
        assert_eq!(fmi2FreeFMUstate(s.c, null_mut()), OK);
        let mut stale = before;
        assert_eq!(
            fmi2FreeFMUstate(s.c, &mut stale),
            ERROR,
            "double free refused"
        );
        assert_eq!(fmi2SetFMUstate(s.c, before), ERROR, "freed handle refused");
        let mut forged = 0x1000 as fmi2FMUstate;
        assert_eq!(fmi2FreeFMUstate(s.c, &mut forged), ERROR);
    }
    assert!(s.log.messages().contains("unknown FMU state"));
}

#[test]
fn set_fmu_state_recovers_from_error_state() {
    let s = Slave::new(false);
    s.initialize(0.0);
    run(&s, 0.0, &[1.0]);
    let mut state: fmi2FMUstate = null_mut();
    unsafe { assert_eq!(fmi2GetFMUstate(s.c, &mut state), OK) };
    assert_eq!(s.set(U, 1e7), OK);
    assert_eq!(s.step(0.25, 0.25), ERROR);
    unsafe { assert_eq!(fmi2SetFMUstate(s.c, state), OK) };
    assert_eq!(s.step(0.25, 0.25), OK, "back in stepComplete at t = 0.25");
    assert_eq!(s.get(X), 0.25 + 0.25 * 1.0);
}

fn serialize(s: &Slave) -> Vec<u8> {
    let mut state: fmi2FMUstate = null_mut();
    let mut size = 0;
    unsafe {
        assert_eq!(fmi2GetFMUstate(s.c, &mut state), OK);
        assert_eq!(fmi2SerializedFMUstateSize(s.c, state, &mut size), OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            fmi2SerializeFMUstate(s.c, state, bytes.as_mut_ptr().cast(), size - 1),
            ERROR,
            "buffer too small"
        );
        assert_eq!(
            fmi2SerializeFMUstate(s.c, state, bytes.as_mut_ptr().cast(), size),
            OK
        );
        assert_eq!(fmi2FreeFMUstate(s.c, &mut state), OK);
        bytes
    }
}

fn deserialize(s: &Slave, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
    let mut state: fmi2FMUstate = null_mut();
    let status =
        unsafe { fmi2DeSerializeFMUstate(s.c, bytes.as_ptr().cast(), bytes.len(), &mut state) };
    (status, state)
}

#[test]
fn serialized_state_moves_between_instances() {
    let a = Slave::new(false);
    a.initialize(0.0);
    let t = run(&a, 0.0, &[1.0, -2.0, 0.5]);
    let bytes = serialize(&a);
    let x = a.get(X);

    let b = Slave::new(false);
    let (status, state) = deserialize(&b, &bytes);
    assert_eq!(status, OK);
    unsafe { assert_eq!(fmi2SetFMUstate(b.c, state), OK) };
    assert_eq!(
        b.get(X),
        x,
        "instantiated -> stepComplete with the restored state"
    );
    run(&a, t, &[3.0]);
    run(&b, t, &[3.0]);
    assert_eq!(a.get(X), b.get(X));
    assert_eq!(
        serialize(&a),
        serialize(&b),
        "identical state, identical bytes"
    );

    let mut damaged = bytes.clone();
    damaged[bytes.len() / 2] ^= 0xff;
    assert_eq!(deserialize(&b, &damaged).0, ERROR);
    assert_eq!(deserialize(&b, &bytes[..10]).0, ERROR);
    assert_eq!(deserialize(&b, b"definitely not a state").0, ERROR);
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(b.c, null(), 5, &mut null_mut()),
            ERROR
        )
    };
    let messages = b.log.messages();
    assert!(messages.contains("checksum"), "{messages}");
    assert!(messages.contains("truncated"), "{messages}");
    assert!(messages.contains("bad magic"), "{messages}");

    let log = Log::default();
    let functions = callbacks(&log);
    let other_guid = "{00000000-0000-0000-0000-00000000ffff}";
    let other = unsafe {
        instantiate_with_model(
            Box::new(Mock::new()),
            other_guid,
            "other",
            Some(&functions),
            false,
        )
    };
    let mut state: fmi2FMUstate = null_mut();
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(other, bytes.as_ptr().cast(), bytes.len(), &mut state),
            ERROR
        );
        fmi2FreeInstance(other);
    }
    assert!(log.messages().contains(&format!(
        "belongs to GUID {GUID}, this instance has GUID {other_guid}"
    )));
}

#[test]
fn status_queries_and_unsupported_functions() {
    let s = Slave::new(false);
    let (mut status, mut flag) = (0 as fmi2Status, 7);
    unsafe {
        assert_eq!(
            fmi2GetStatus(s.c, fmi2StatusKind_fmi2DoStepStatus, &mut status),
            ERROR,
            "not in instantiated"
        );
    }
    s.initialize(0.0);
    unsafe {
        assert_eq!(
            fmi2GetStatus(s.c, fmi2StatusKind_fmi2DoStepStatus, &mut status),
            DISCARD
        );
        assert_eq!(
            fmi2GetBooleanStatus(s.c, fmi2StatusKind_fmi2Terminated, &mut flag),
            OK
        );
        assert_eq!(flag, 0);
        assert_eq!(
            fmi2GetIntegerStatus(s.c, fmi2StatusKind_fmi2DoStepStatus, &mut 0),
            DISCARD
        );
        assert_eq!(
            fmi2GetStringStatus(s.c, fmi2StatusKind_fmi2DoStepStatus, &mut null()),
            DISCARD
        );
        assert_eq!(fmi2GetRealStatus(s.c, 99, &mut 0.0), ERROR, "unknown kind");
        assert_eq!(
            fmi2GetRealStatus(s.c, fmi2StatusKind_fmi2LastSuccessfulTime, null_mut()),
            ERROR
        );
        let (vr, order, value) = ([U], [1], [0.0]);
        assert_eq!(
            fmi2SetRealInputDerivatives(s.c, vr.as_ptr(), 1, order.as_ptr(), value.as_ptr()),
            ERROR
        );
        assert_eq!(
            fmi2GetRealOutputDerivatives(s.c, vr.as_ptr(), 1, order.as_ptr(), [0.0].as_mut_ptr()),
            ERROR
        );
        assert_eq!(
            fmi2GetDirectionalDerivative(
                s.c,
                vr.as_ptr(),
                1,
                vr.as_ptr(),
                1,
                value.as_ptr(),
                [0.0].as_mut_ptr()
            ),
            ERROR
        );
        assert_eq!(fmi2CancelStep(s.c), ERROR);
    }
    let messages = s.log.messages();
    for needle in [
        "canInterpolateInputs",
        "maxOutputDerivativeOrder",
        "providesDirectionalDerivative",
        "fmi2CancelStep: nothing to cancel",
    ] {
        assert!(messages.contains(needle), "{needle} in {messages}");
    }
    assert_eq!(
        s.step(0.0, 0.5),
        OK,
        "unsupported calls did not break the instance"
    );
}

#[test]
fn strings_booleans_and_integers_cross_the_boundary() {
    let s = Slave::new(false);
    let label = CString::new("replay.csv").unwrap();
    unsafe {
        assert_eq!(fmi2SetString(s.c, &0, 1, &label.as_ptr()), OK);
        assert_eq!(
            fmi2SetString(s.c, &0, 1, &null()),
            ERROR,
            "NULL string element"
        );
    }
    s.initialize(0.0);
    let mut out: *const c_char = null();
    unsafe { assert_eq!(fmi2GetString(s.c, &0, 1, &mut out), OK) };
    assert_eq!(text(out), "replay.csv");
    let (mut steps, mut positive) = (-1, -1);
    unsafe { assert_eq!(fmi2GetBoolean(s.c, &0, 1, &mut positive), OK) };
    assert_eq!(positive, 0);
    run(&s, 0.0, &[1.0, 1.0, 1.0]);
    unsafe {
        assert_eq!(fmi2GetInteger(s.c, &0, 1, &mut steps), OK);
        assert_eq!(fmi2GetBoolean(s.c, &0, 1, &mut positive), OK);
        assert_eq!(fmi2GetInteger(s.c, &5, 1, &mut steps), ERROR);
    }
    assert_eq!((steps, positive), (3, 1));
    assert!(s
        .log
        .messages()
        .contains("unknown value reference 5 for type Integer"));
}

#[test]
fn fmi2_instantiate_checks_type_guid_and_resources() {
    let log = Log::default();
    let functions = callbacks(&log);
    let dir = std::env::temp_dir().join(format!("corobot fmi2 test {}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let config = corobot_safety::models::FmuConfig {
        kind: corobot_safety::models::ModelKind::Human,
        robot: None,
        human: Some(corobot_safety::human::HumanDescription {
            name: "disk".into(),
            capsules: vec![],
        }),
    };
    std::fs::write(dir.join("config.json"), config.to_json()).unwrap();
    let uri = format!("file://{}", dir.display().to_string().replace(' ', "%20"));
    let uri = CString::new(uri).unwrap();
    let wrong = c"{11111111-2222-3333-4444-555555555555}";
    let guid = CString::new(config.guid()).unwrap();
    // Every refused call but the last shares the resource location and callbacks.
    let instantiate = |name: *const c_char, kind, guid: *const c_char| unsafe {
        fmi2Instantiate(name, kind, guid, uri.as_ptr(), &functions, 0, 0)
    };
    unsafe {
        let c = instantiate(c"i".as_ptr(), fmi2Type_fmi2CoSimulation, wrong.as_ptr());
        assert!(c.is_null());
        let messages = log.messages();
        assert!(
            messages.contains(&format!(
                "fmuGUID {} does not match this FMU's GUID {}",
                wrong.to_str().unwrap(),
                config.guid()
            )),
            "{messages}"
        );

        let c = instantiate(c"i".as_ptr(), fmi2Type_fmi2ModelExchange, guid.as_ptr());
        assert!(c.is_null());
        assert!(log.messages().contains("co-simulation only"));

        let c = instantiate(c"i".as_ptr(), fmi2Type_fmi2CoSimulation, null());
        assert!(c.is_null());
        assert!(log.messages().contains("fmuGUID is NULL"));

        let c = instantiate(null(), fmi2Type_fmi2CoSimulation, guid.as_ptr());
        assert!(c.is_null());
        let records = log.take();
        assert_eq!(records[0].message, "fmi2Instantiate: instanceName is NULL");
        assert_eq!(records[0].instance, "(null)");

        // No callbacks at all: refused quietly, no crash.
        let c = fmi2Instantiate(
            c"i".as_ptr(),
            fmi2Type_fmi2ModelExchange,
            guid.as_ptr(),
            null(),
            null(),
            0,
            1,
        );
        assert!(c.is_null());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn instances_are_independent_across_threads() {
    let workers: Vec<_> = (0..2)
        .map(|k| {
            std::thread::spawn(move || {
                let s = Slave::named(&format!("worker{k}"), true);
                s.initialize(0.0);
                let u = (k + 1) as f64;
                let mut t = 0.0;
                for _ in 0..500 {
                    assert_eq!(s.set(U, u), OK);
                    assert_eq!(s.step(t, 0.001), OK);
                    t += 0.001;
                }
                let records = s.log.take();
                assert_eq!(records.len(), 500, "one debug message per set");
                assert!(records.iter().all(|r| r.instance == format!("worker{k}")));
                (s.get(X), t)
            })
        })
        .collect();
    for (k, worker) in workers.into_iter().enumerate() {
        let (x, t) = worker.join().unwrap();
        let expected = (k + 1) as f64 * t;
        assert!((x - expected).abs() < 1e-9, "worker {k}: {x} vs {expected}");
    }
}

/// A step whose end time `t + h` overflows is refused with a logged reason by every shipped
/// model (the check is in the FMI layer) and leaves the time where it was. Generated: start
/// times near the top of the range and step sizes that overflow it by various margins.
#[test]
fn a_step_whose_end_time_overflows_is_refused_for_every_model() {
    let mut cases = Vec::new();
    for start in [f64::MAX, 1.7e308, 1.0e308] {
        for h in [f64::MAX, 1.0e308, 0.9e308, 2.0e292] {
            if !(start + h).is_finite() {
                cases.push((start, h));
            }
        }
    }
    assert!(cases.len() >= 8);
    for config in corobot_safety::models::builtin_configs() {
        for &(start, h) in &cases {
            let log = Box::<Log>::default();
            let functions = callbacks(&log);
            let model = config.build().expect("built-in model builds");
            let c =
                unsafe { instantiate_with_model(model, GUID, "overflow", Some(&functions), false) };
            let s = Slave { c, log };
            s.initialize(start);
            let status = s.step(start, h);
            let what = format!("{} from t = {start:e} by {h:e}", config.model_identifier());
            assert_eq!(status, ERROR, "{what}");
            let records = s.log.take();
            assert!(
                errors(&records)
                    .iter()
                    .any(|r| r.message.contains("not finite")),
                "{what}: no logged reason in {records:?}"
            );
            let mut time = f64::NAN;
            unsafe { fmi2GetRealStatus(s.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut time) };
            assert_eq!(
                time, start,
                "{what}: the refused step must not move the time"
            );
        }
    }
}
