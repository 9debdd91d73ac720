//! `fmi3InstantiateCoSimulation` with the shipped models: the instantiation token and resource
//! checks, the built-in fallback, and the real `ArrayModel` behind the fmi3 layer (array
//! counts, FMU state restored with identical outputs).

use std::ffi::{c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use corobot_safety::fmi3::*;
use corobot_safety::fmi3::{
    fmi3Status_fmi3Error as ERROR, fmi3Status_fmi3OK as OK, fmi3Status_fmi3Warning as WARNING,
};
use corobot_safety::models::array_model::ArrayModel;
use corobot_safety::models::{builtin_configs, FmuConfig, ModelKind};

#[derive(Default)]
struct Log(Mutex<Vec<(fmi3Status, String)>>);

unsafe extern "C" fn collect(env: *mut c_void, status: fmi3Status, _: fmi3String, msg: fmi3String) {
    let log = unsafe { &*(env as *const Log) };
    let msg = unsafe { CStr::from_ptr(msg) }
        .to_string_lossy()
        .into_owned();
    log.0.lock().unwrap().push((status, msg));
}

fn controller() -> FmuConfig {
    builtin_configs()
        .into_iter()
        .find(|c| c.kind == ModelKind::SafetyController && c.model_identifier().contains("planar2"))
        .unwrap()
}

fn instantiate(token: &str, resources: Option<&str>, log: &Log) -> fmi3Instance {
    let token = CString::new(token).unwrap();
    let path = resources.map(|p| CString::new(p).unwrap());
    unsafe {
        fmi3InstantiateCoSimulation(
            c"ctrl".as_ptr(),
            token.as_ptr(),
            path.as_ref().map_or(null(), |p| p.as_ptr()),
            false,
            true,
            false,
            false,
            null(),
            0,
            log as *const Log as *mut c_void,
            Some(collect),
            None,
        )
    }
}

#[test]
fn the_token_is_checked_and_resources_are_read_from_a_directory_path() {
    let config = controller();
    let log = Log::default();
    assert!(instantiate("{not-a-token}", None, &log).is_null());
    let records = std::mem::take(&mut *log.0.lock().unwrap());
    assert!(records.iter().any(|(s, m)| *s == ERROR
        && m.contains("no built-in configuration has instantiation token {not-a-token}")));

    let dir = std::env::temp_dir().join(format!("fmi3_resources_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("config.json"), config.to_json()).unwrap();
    let path = format!("{}/", dir.display());
    let c = instantiate(&config.guid(), Some(&path), &log);
    assert!(!c.is_null());
    assert!(
        log.0.lock().unwrap().is_empty(),
        "read from resources: no fallback warning"
    );
    unsafe { fmi3FreeInstance(c) };
    // Another configuration's resources: the token does not match them.
    let other = builtin_configs()
        .into_iter()
        .find(|c| c.kind == ModelKind::Human)
        .unwrap();
    std::fs::write(dir.join("config.json"), other.to_json()).unwrap();
    assert!(instantiate(&config.guid(), Some(&path), &log).is_null());
    let records = std::mem::take(&mut *log.0.lock().unwrap());
    assert!(
        records
            .iter()
            .any(|(_, m)| m.contains("does not match this FMU's instantiation token")),
        "{records:?}"
    );
    // A URI is not a resource path: the built-in configuration stands in, with a warning.
    let c = instantiate(&config.guid(), Some(&format!("file://{path}")), &log);
    assert!(!c.is_null());
    let records = std::mem::take(&mut *log.0.lock().unwrap());
    assert!(
        records
            .iter()
            .any(|(s, m)| *s == WARNING && m.contains("is a URI")),
        "{records:?}"
    );
    unsafe { fmi3FreeInstance(c) };
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_array_model_steps_and_its_state_restores_identically() {
    let config = controller();
    let reference = ArrayModel::new(config.clone()).unwrap();
    let u = reference
        .variables()
        .iter()
        .find(|v| v.name == "u")
        .unwrap();
    let (u_vr, n) = (u.value_reference, u.value_count());
    let log = Log::default();
    let c = instantiate(&config.guid(), None, &log);
    assert!(!c.is_null());
    let read = || {
        let mut values = vec![f64::NAN; n];
        assert_eq!(
            unsafe { fmi3GetFloat64(c, &u_vr, 1, values.as_mut_ptr(), n) },
            OK
        );
        values
    };
    let step = |t: f64| {
        let (mut a, mut b, mut e, mut last) = (true, true, true, 0.0);
        assert_eq!(
            unsafe { fmi3DoStep(c, t, 0.05, false, &mut a, &mut b, &mut e, &mut last) },
            OK
        );
        assert_eq!(last, t + 0.05);
    };
    unsafe {
        assert_eq!(
            fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            OK
        );
        assert_eq!(fmi3ExitInitializationMode(c), OK);
        let mut wrong = vec![0.0; n + 1];
        assert_eq!(
            fmi3GetFloat64(c, &u_vr, 1, wrong.as_mut_ptr(), n + 1),
            ERROR
        );
    }
    let refused = log.0.lock().unwrap().pop().unwrap().1;
    assert!(
        refused.starts_with("fmi3GetFloat64:") && refused.contains(&n.to_string()),
        "{refused}"
    );
    step(0.0);
    let mut state: fmi3FMUState = null_mut();
    unsafe { assert_eq!(fmi3GetFMUState(c, &mut state), OK) };
    let first: Vec<Vec<f64>> = (1..4)
        .map(|k| {
            step(0.05 * f64::from(k));
            read()
        })
        .collect();
    unsafe { assert_eq!(fmi3SetFMUState(c, state), OK) };
    let again: Vec<Vec<f64>> = (1..4)
        .map(|k| {
            step(0.05 * f64::from(k));
            read()
        })
        .collect();
    assert_eq!(first, again);
    unsafe {
        assert_eq!(fmi3FreeFMUState(c, &mut state), OK);
        fmi3FreeInstance(c);
    }
}
