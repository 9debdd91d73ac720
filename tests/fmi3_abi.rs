//! The FMI 3.0 C boundary driven through its exported functions, with a mock model injected by
//! `instantiate_with_model`: call-state machine, guard, NULL checks, logging, panics, FMU state.
//!
//! The mock integrates its input: x' = u, outputs y = [x, x + u] (an array of two). Every
//! expected value is computed here from that law, independently of the FMI layer.

use std::ffi::{c_char, c_void, CStr};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use corobot_safety::fmi3::*;
use corobot_safety::fmi3::{
    fmi3Status_fmi3Error as ERROR, fmi3Status_fmi3Fatal as FATAL, fmi3Status_fmi3OK as OK,
};
use corobot_safety::models::array_model::{DiscreteStates, Mode};
use corobot_safety::models::{LogCategory, ModelError};

const TOKEN: &str = "{00000000-0000-0000-0000-0000000fmi3}";
const U: u32 = 0;
const Y: u32 = 1;
const PANIC_VR: u32 = 42;

#[derive(Default)]
struct Mock {
    x: f64,
    u: f64,
    ticks: u32,
}

fn count(vrs: &[u32]) -> Result<usize, ModelError> {
    vrs.iter()
        .map(|&vr| match vr {
            U => Ok(1),
            Y => Ok(2),
            _ => Err(ModelError::UnknownValueReference { vr, ty: "Float64" }),
        })
        .sum()
}

fn check_count(vrs: &[u32], n: usize) -> Result<(), ModelError> {
    let total = count(vrs)?;
    if total == n {
        Ok(())
    } else {
        Err(ModelError::Config(format!(
            "nValues is {n} but the variables have {total} elements"
        )))
    }
}

fn none<T>(vrs: &[u32], ty: &'static str) -> Result<T, ModelError> {
    Err(ModelError::UnknownValueReference {
        vr: vrs.first().copied().unwrap_or(0),
        ty,
    })
}

impl Fmi3Model for Mock {
    fn get_float64(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), ModelError> {
        check_count(vrs, values.len())?;
        let mut out = values.iter_mut();
        for &vr in vrs {
            let elements: &[f64] = if vr == U {
                &[self.u]
            } else {
                &[self.x, self.x + self.u]
            };
            for &e in elements {
                *out.next().unwrap() = e;
            }
        }
        Ok(())
    }
    fn set_float64(&mut self, vrs: &[u32], values: &[f64], _: Mode) -> Result<(), ModelError> {
        if vrs.contains(&PANIC_VR) {
            panic!("boom from the mock");
        }
        if vrs != [U] || values.len() != 1 {
            return none(vrs, "settable Float64");
        }
        self.u = values[0];
        Ok(())
    }
    fn get_int32(&mut self, vrs: &[u32], _: &mut [i32]) -> Result<(), ModelError> {
        none(vrs, "Int32")
    }
    fn set_int32(&mut self, vrs: &[u32], _: &[i32], _: Mode) -> Result<(), ModelError> {
        none(vrs, "Int32")
    }
    fn get_int64(&mut self, vrs: &[u32], _: &mut [i64]) -> Result<(), ModelError> {
        none(vrs, "Int64")
    }
    fn set_int64(&mut self, vrs: &[u32], _: &[i64], _: Mode) -> Result<(), ModelError> {
        none(vrs, "Int64")
    }
    fn get_uint64(&mut self, vrs: &[u32], _: &mut [u64]) -> Result<(), ModelError> {
        none(vrs, "UInt64")
    }
    fn set_uint64(&mut self, vrs: &[u32], _: &[u64], _: Mode) -> Result<(), ModelError> {
        none(vrs, "UInt64")
    }
    fn get_boolean(&mut self, vrs: &[u32], _: &mut [bool]) -> Result<(), ModelError> {
        none(vrs, "Boolean")
    }
    fn set_boolean(&mut self, vrs: &[u32], _: &[bool], _: Mode) -> Result<(), ModelError> {
        none(vrs, "Boolean")
    }
    fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, ModelError> {
        Ok(vrs.iter().map(|vr| format!("s{vr}")).collect())
    }
    fn set_string(&mut self, vrs: &[u32], _: &[&str], _: Mode) -> Result<(), ModelError> {
        none(vrs, "String")
    }
    fn get_clock(&mut self, vrs: &[u32], _: &mut [bool]) -> Result<(), ModelError> {
        none(vrs, "Clock")
    }
    fn set_clock(&mut self, vrs: &[u32], _: &[bool], _: Mode) -> Result<(), ModelError> {
        none(vrs, "Clock")
    }
    fn get_interval_decimal(
        &mut self,
        vrs: &[u32],
        _: &mut [f64],
        _: &mut [i32],
    ) -> Result<(), ModelError> {
        none(vrs, "Clock")
    }
    fn exit_initialization(&mut self, _: f64, _: bool) -> Result<(), ModelError> {
        Ok(())
    }
    fn update_discrete_states(&mut self) -> Result<DiscreteStates, ModelError> {
        self.ticks += 1;
        Ok(DiscreteStates {
            next_event_time: Some(f64::from(self.ticks)),
            ..DiscreteStates::default()
        })
    }
    fn enter_event_mode(&mut self) {}
    fn enter_step_mode(&mut self) {}
    fn do_step(&mut self, _: f64, step: f64) -> Result<(), ModelError> {
        if self.u > 1e6 {
            return Err(ModelError::Config("u too large".into()));
        }
        self.x += step * self.u;
        Ok(())
    }
    fn reset(&mut self) {
        *self = Mock::default();
    }
    fn save_state(&self) -> Vec<u8> {
        [self.x, self.u]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect()
    }
    fn load_state(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let f = |i: usize| f64::from_le_bytes(bytes[8 * i..8 * i + 8].try_into().unwrap());
        if bytes.len() != 16 {
            return Err(ModelError::State("expected 16 bytes".into()));
        }
        (self.x, self.u) = (f(0), f(1));
        Ok(())
    }
    fn set_log_categories(&mut self, _: &dyn Fn(LogCategory) -> bool) {}
    fn drain_log(&mut self, _: &mut dyn FnMut(LogCategory, &str)) {}
}

// ------------------------------------------------------------------------------------------

#[derive(Default)]
struct Log(Mutex<Vec<(fmi3Status, String, String)>>);

impl Log {
    fn take(&self) -> Vec<(fmi3Status, String, String)> {
        std::mem::take(&mut *self.0.lock().unwrap())
    }
    fn messages(&self) -> String {
        self.take().iter().map(|r| format!("{}\n", r.2)).collect()
    }
}

fn text(p: *const c_char) -> String {
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

unsafe extern "C" fn collect(
    env: *mut c_void,
    status: fmi3Status,
    cat: fmi3String,
    msg: fmi3String,
) {
    let log = unsafe { &*(env as *const Log) };
    log.0.lock().unwrap().push((status, text(cat), text(msg)));
}

struct Fmu {
    c: fmi3Instance,
    log: Box<Log>,
}

impl Fmu {
    fn new(event_mode_used: bool) -> Fmu {
        let log = Box::<Log>::default();
        let env = &*log as *const Log as *mut c_void;
        let c = unsafe {
            instantiate_with_model(
                Box::new(Mock::default()),
                TOKEN,
                env,
                Some(collect),
                false,
                event_mode_used,
            )
        };
        assert!(!c.is_null());
        Fmu { c, log }
    }
    fn initialize(&self, start: f64) -> fmi3Status {
        unsafe {
            assert_eq!(
                fmi3EnterInitializationMode(self.c, false, 0.0, start, false, 0.0),
                OK
            );
            fmi3ExitInitializationMode(self.c)
        }
    }
    fn set_u(&self, u: f64) -> fmi3Status {
        unsafe { fmi3SetFloat64(self.c, &U, 1, &u, 1) }
    }
    fn y(&self) -> [f64; 2] {
        let mut y = [f64::NAN; 2];
        let status = unsafe { fmi3GetFloat64(self.c, &Y, 1, y.as_mut_ptr(), 2) };
        assert_eq!(status, OK, "{}", self.log.messages());
        y
    }
    fn step(&self, t: f64, h: f64) -> (fmi3Status, f64) {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        let status = unsafe {
            fmi3DoStep(
                self.c,
                t,
                h,
                false,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        if status == OK {
            assert!(!event && !terminate && !early);
        }
        (status, last)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi3FreeInstance(self.c) };
    }
}

/// The one log line of a refused call: an error in logStatusError starting with `prefix`.
fn assert_refused(fmu: &Fmu, prefix: &str) {
    let records = fmu.log.take();
    assert_eq!(records.len(), 1, "{records:?}");
    let (status, category, message) = &records[0];
    assert_eq!((*status, category.as_str()), (ERROR, "logStatusError"));
    assert!(message.starts_with(prefix), "{message}");
}

// ------------------------------------------------------------------------------------------

#[test]
fn without_event_mode_initialization_leads_to_step_mode_and_steps_integrate() {
    assert_eq!(text(unsafe { fmi3GetVersion() }), "3.0");
    let fmu = Fmu::new(false);
    assert_eq!(fmu.set_u(2.0), OK, "inputs are settable when instantiated");
    assert_eq!(fmu.initialize(0.5), OK);
    let (mut t, mut x) = (0.5, 0.0);
    for (i, h) in [0.01, 0.1, 0.003].into_iter().enumerate() {
        let u = i as f64 - 0.5;
        assert_eq!(fmu.set_u(u), OK);
        let (status, last) = fmu.step(t, h);
        assert_eq!(status, OK);
        x += h * u;
        t += h;
        assert_eq!(last, t);
        assert_eq!(fmu.y(), [x, x + u]);
    }
    unsafe { assert_eq!(fmi3EnterEventMode(fmu.c), ERROR) };
    assert_refused(&fmu, "fmi3EnterEventMode: Event Mode is not available");
    unsafe { assert_eq!(fmi3EnterStepMode(fmu.c), ERROR) };
    assert_refused(&fmu, "fmi3EnterStepMode: not allowed in state Step Mode");
    // Nothing changed: the next step continues from t.
    assert_eq!(fmu.step(t, 0.1).0, OK);
    unsafe { assert_eq!(fmi3Terminate(fmu.c), OK) };
    assert_eq!(
        fmu.y()[0],
        x + 0.1 * 1.5,
        "outputs stay readable after terminate"
    );
    assert_eq!(fmu.set_u(1.0), ERROR, "no setting after terminate");
    assert_refused(&fmu, "fmi3SetFloat64: not allowed in state Terminated");
}

#[test]
fn with_event_mode_initialization_leads_to_event_mode() {
    let fmu = Fmu::new(true);
    assert_eq!(fmu.initialize(0.0), OK);
    assert_eq!(fmu.step(0.0, 0.1).0, ERROR);
    assert_refused(&fmu, "fmi3DoStep: not allowed in state Event Mode");
    let mut flags = [true; 5];
    let mut next = f64::NAN;
    let [a, b, c, d, e] = &mut flags;
    unsafe {
        assert_eq!(
            fmi3UpdateDiscreteStates(fmu.c, a, b, c, d, e, &mut next),
            OK
        )
    };
    assert_eq!(flags, [false, false, false, false, true]);
    assert_eq!(next, 1.0, "the mock's first next event time");
    unsafe { assert_eq!(fmi3EnterStepMode(fmu.c), OK) };
    assert_eq!(fmu.step(0.0, 0.1).0, OK);
    unsafe { assert_eq!(fmi3EnterEventMode(fmu.c), OK) };
    unsafe { assert_eq!(fmi3EnterEventMode(fmu.c), ERROR) };
    assert_refused(&fmu, "fmi3EnterEventMode: not allowed in state Event Mode");
}

#[test]
fn calls_out_of_sequence_are_refused_logged_and_harmless() {
    let fmu = Fmu::new(false);
    let mut y = [0.0; 2];
    let refusals: [(&str, fmi3Status); 5] = unsafe {
        [
            (
                "fmi3DoStep: not allowed in state Instantiated",
                fmu.step(0.0, 0.1).0,
            ),
            (
                "fmi3GetFloat64: not allowed in state Instantiated",
                fmi3GetFloat64(fmu.c, &Y, 1, y.as_mut_ptr(), 2),
            ),
            (
                "fmi3ExitInitializationMode: not allowed",
                fmi3ExitInitializationMode(fmu.c),
            ),
            ("fmi3Terminate: not allowed", fmi3Terminate(fmu.c)),
            (
                "fmi3ExitConfigurationMode: not allowed",
                fmi3ExitConfigurationMode(fmu.c),
            ),
        ]
    };
    let records = fmu.log.take();
    assert_eq!(records.len(), refusals.len(), "{records:?}");
    for ((prefix, status), record) in refusals.iter().zip(&records) {
        assert_eq!(*status, ERROR);
        assert!(record.2.starts_with(prefix), "{}", record.2);
    }
    // Configuration Mode from Instantiated and back; no reconfiguration later.
    unsafe { assert_eq!(fmi3EnterConfigurationMode(fmu.c), OK) };
    unsafe {
        assert_eq!(
            fmi3EnterInitializationMode(fmu.c, false, 0.0, 0.0, false, 0.0),
            ERROR
        )
    };
    assert_refused(
        &fmu,
        "fmi3EnterInitializationMode: not allowed in state Configuration Mode",
    );
    unsafe { assert_eq!(fmi3ExitConfigurationMode(fmu.c), OK) };
    assert_eq!(fmu.initialize(0.0), OK);
    unsafe { assert_eq!(fmi3EnterConfigurationMode(fmu.c), ERROR) };
    assert_refused(
        &fmu,
        "fmi3EnterConfigurationMode: Reconfiguration Mode is not available",
    );
    assert_eq!(fmu.step(0.0, 0.1).0, OK, "still in Step Mode");
}

#[test]
fn null_pointers_and_wrong_counts_are_errors() {
    let fmu = Fmu::new(false);
    assert_eq!(fmu.initialize(0.0), OK);
    let mut y = [0.0; 3];
    unsafe {
        assert_eq!(fmi3GetFloat64(fmu.c, null(), 1, y.as_mut_ptr(), 2), ERROR);
        assert_refused(
            &fmu,
            "fmi3GetFloat64: valueReferences[] is NULL but its length is 1",
        );
        assert_eq!(fmi3GetFloat64(fmu.c, &Y, 1, null_mut(), 2), ERROR);
        assert_refused(&fmu, "fmi3GetFloat64: values[] is NULL but its length is 2");
        assert_eq!(fmi3GetFloat64(fmu.c, &Y, 1, y.as_mut_ptr(), 3), ERROR);
        assert_refused(
            &fmu,
            "fmi3GetFloat64: configuration: nValues is 3 but the variables have 2 elements",
        );
        assert_eq!(fmi3GetFloat64(fmu.c, null(), 0, null_mut(), 0), OK);
        assert_eq!(fmi3SetDebugLogging(fmu.c, true, 2, null()), ERROR);
        assert_refused(&fmu, "fmi3SetDebugLogging: categories[] is NULL");
        let (mut a, mut b, mut last) = (false, false, 0.0);
        assert_eq!(
            fmi3DoStep(
                fmu.c,
                0.0,
                0.1,
                false,
                &mut a,
                &mut b,
                null_mut(),
                &mut last
            ),
            ERROR
        );
        assert_refused(&fmu, "fmi3DoStep: earlyReturn is NULL");
    }
    assert_eq!(
        fmu.step(0.0, 0.1),
        (OK, 0.1),
        "the refused step did not advance time"
    );
    let c = null_mut();
    unsafe {
        assert_eq!(
            fmi3DoStep(
                c,
                0.0,
                0.1,
                false,
                null_mut(),
                null_mut(),
                null_mut(),
                null_mut()
            ),
            ERROR
        );
        assert_eq!(fmi3Reset(c), ERROR);
        fmi3FreeInstance(c);
    }
}

#[test]
fn absent_types_and_other_interfaces_are_refused() {
    let fmu = Fmu::new(false);
    assert_eq!(fmu.initialize(0.0), OK);
    let mut v = [0.0_f32; 1];
    unsafe {
        assert_eq!(fmi3GetFloat32(fmu.c, &U, 1, v.as_mut_ptr(), 1), ERROR);
        assert_refused(&fmu, "fmi3GetFloat32: this FMU has no Float32 variables");
        assert_eq!(fmi3GetFloat32(fmu.c, null(), 0, null_mut(), 0), OK);
        assert_eq!(fmi3SetUInt32(fmu.c, &U, 1, &7, 1), ERROR);
        assert_refused(&fmu, "fmi3SetUInt32: this FMU has no UInt32 variables");
        assert_eq!(fmi3SetTime(fmu.c, 1.0), ERROR);
        assert_refused(&fmu, "fmi3SetTime: not supported");
    }
    let log = Log::default();
    let env = &log as *const Log as *mut c_void;
    let me = unsafe {
        fmi3InstantiateModelExchange(
            c"x".as_ptr(),
            c"t".as_ptr(),
            null(),
            false,
            false,
            env,
            Some(collect),
        )
    };
    assert!(me.is_null());
    assert!(log
        .messages()
        .starts_with("fmi3InstantiateModelExchange: not supported"));
}

#[test]
fn a_panic_becomes_fatal_and_never_unwinds() {
    let fmu = Fmu::new(false);
    assert_eq!(fmu.initialize(0.0), OK);
    assert_eq!(
        unsafe { fmi3SetFloat64(fmu.c, &PANIC_VR, 1, &1.0, 1) },
        FATAL
    );
    let records = fmu.log.take();
    assert_eq!(records[0].0, FATAL);
    assert!(records[0].2.contains("boom from the mock"), "{records:?}");
    unsafe { assert_eq!(fmi3Reset(fmu.c), ERROR) };
    assert_refused(&fmu, "fmi3Reset: not allowed in state Fatal");
}

fn run(fmu: &Fmu, t: f64, inputs: &[f64]) -> Vec<[f64; 2]> {
    let mut t = t;
    inputs
        .iter()
        .map(|&u| {
            assert_eq!(fmu.set_u(u), OK);
            assert_eq!(fmu.step(t, 0.25).0, OK);
            t += 0.25;
            fmu.y()
        })
        .collect()
}

#[test]
fn fmu_state_round_trips_in_and_across_instances() {
    let fmu = Fmu::new(false);
    assert_eq!(fmu.initialize(0.0), OK);
    run(&fmu, 0.0, &[1.0, -2.0]);
    let mut state: fmi3FMUState = null_mut();
    unsafe { assert_eq!(fmi3GetFMUState(fmu.c, &mut state), OK) };
    let inputs = [0.5, 3.0, -1.0];
    let first = run(&fmu, 0.5, &inputs);
    unsafe { assert_eq!(fmi3SetFMUState(fmu.c, state), OK) };
    assert_eq!(
        run(&fmu, 0.5, &inputs),
        first,
        "the same trajectory after restoring"
    );
    let mut size = 0;
    unsafe { assert_eq!(fmi3SerializedFMUStateSize(fmu.c, state, &mut size), OK) };
    let mut bytes = vec![0_u8; size];
    unsafe {
        assert_eq!(
            fmi3SerializeFMUState(fmu.c, state, bytes.as_mut_ptr(), size),
            OK
        )
    };
    assert_eq!(&bytes[..8], b"CRBTSAF3");
    let other = Fmu::new(false);
    let mut copy: fmi3FMUState = null_mut();
    unsafe {
        assert_eq!(
            fmi3DeserializeFMUState(other.c, bytes.as_ptr(), size, &mut copy),
            OK
        );
        assert_eq!(fmi3SetFMUState(other.c, copy), OK);
    }
    assert_eq!(
        run(&other, 0.5, &inputs),
        first,
        "restored in another instance"
    );
    bytes[size - 20] ^= 1;
    let mut bad: fmi3FMUState = null_mut();
    unsafe {
        assert_eq!(
            fmi3DeserializeFMUState(other.c, bytes.as_ptr(), size, &mut bad),
            ERROR
        )
    };
    assert_refused(
        &other,
        "fmi3DeserializeFMUState: serialized state checksum mismatch",
    );
    unsafe {
        assert_eq!(fmi3FreeFMUState(fmu.c, &mut state), OK);
        assert!(state.is_null());
        assert_eq!(fmi3FreeFMUState(other.c, &mut copy), OK);
    }
}
