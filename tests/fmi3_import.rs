//! The FMI 3.0 safety controller through an independent importer, the `fmi` crate: for the
//! seeded inputs that `tests/python/fmi3_drive.py` feeds it through fmpy, it gives fmpy's
//! outputs bit for bit, with `humans` = 1 and 2 set in configuration mode.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use common::cdylib::cdylib;
use corobot_safety::models::array_model::ArrayModel;
use corobot_safety::models::array_table::ArrayTable;
use corobot_safety::models::{builtin_configs, FmuConfig};
use corobot_safety::packaging::{
    platform, prepare3, read_lib, write_fmu3, GenerationTime, Shipment,
};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::instance::InstanceCS;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};
use serde_json::Value;

const INPUTS: [&str; 7] = [
    "q", "dq", "u_ref", "human_a", "human_b", "human_va", "human_vb",
];
const FLOAT_OUTPUTS: [&str; 4] = ["u", "phi", "d", "d_dot"];

fn controller_config() -> FmuConfig {
    builtin_configs()
        .into_iter()
        .find(|c| c.model_identifier() == "SafetyController_m16ib")
        .expect("built-in controller")
}

/// The FMI 3.0 controller packaged with this checkout's library, once per test process.
fn packaged() -> &'static PathBuf {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        let out = Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("fmi3_import_{}", std::process::id()));
        std::fs::create_dir_all(&out).expect("output directory");
        let fmu = prepare3(controller_config()).expect("prepares");
        let lib = read_lib(&cdylib()).expect("the cdylib is readable");
        let time = GenerationTime::from_environment().expect("generation time");
        let shipment = Shipment::new(vec![(platform(), lib)], time).expect("shipment");
        write_fmu3(&fmu, &shipment, &out).expect("the FMU is written")
    })
}

/// fmpy's record of a run: per step the inputs and outputs (tests/python/fmi3_drive.py).
fn fmpy_record(fmu: &Path, humans: u64, steps: usize, seed: u64) -> Value {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let python = root.join(".venv/bin/python");
    assert!(
        python.is_file(),
        "{} is missing: run scripts/setup.sh (the test command does)",
        python.display()
    );
    let output = Command::new(python)
        .arg(root.join("tests/python/fmi3_drive.py"))
        .arg(fmu)
        .args([humans.to_string(), steps.to_string(), seed.to_string()])
        .output()
        .expect("python runs");
    assert!(
        output.status.success(),
        "fmi3_drive.py failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).expect("fmi3_drive.py prints JSON")
}

fn numbers(value: &Value) -> Vec<f64> {
    let list = value.as_array().expect("a list of numbers");
    list.iter().map(|x| x.as_f64().expect("a number")).collect()
}

fn vr(table: &ArrayTable, name: &str) -> u32 {
    table.by_name(name).expect("variable").value_reference
}

/// Instantiate through the `fmi` crate, size for `humans` in configuration mode, initialize.
fn start(import: &Fmi3Import, humans: u64) -> InstanceCS {
    let mut instance = import
        .instantiate_cs("fmi-crate", false, true, false, false, &[])
        .expect("fmi3InstantiateCoSimulation");
    instance
        .enter_configuration_mode()
        .expect("configuration mode");
    let humans_vr = corobot_safety::models::array_table::HUMANS_VR;
    instance
        .set_uint64(&[humans_vr], &[humans])
        .expect("humans");
    instance
        .exit_configuration_mode()
        .expect("exit configuration");
    instance
        .enter_initialization_mode(None, 0.0, None)
        .expect("initialization");
    instance.exit_initialization_mode().expect("step mode");
    instance
}

#[test]
fn the_fmi_crate_gets_fmpys_outputs_bit_for_bit_for_one_and_two_humans() {
    let fmu = packaged();
    let table = ArrayModel::new(controller_config())
        .unwrap()
        .table()
        .clone();
    for (humans, seed) in [(1u64, 11u64), (2, 12)] {
        let record = fmpy_record(fmu, humans, 40, seed);
        let import: Fmi3Import = fmi::import::from_path(fmu).expect("the fmi crate imports it");
        let mut instance = start(&import, humans);
        let step = record["step"].as_f64().unwrap();
        let steps = record["steps"].as_array().unwrap();
        let mut modified = 0;
        for (k, entry) in steps.iter().enumerate() {
            for name in INPUTS {
                let values = numbers(&entry["inputs"][name]);
                instance
                    .set_float64(&[vr(&table, name)], &values)
                    .expect(name);
            }
            for name in FLOAT_OUTPUTS {
                let want = numbers(&entry["outputs"][name]);
                let mut got = vec![0.0; want.len()];
                instance
                    .get_float64(&[vr(&table, name)], &mut got)
                    .expect(name);
                let same = got
                    .iter()
                    .zip(&want)
                    .all(|(a, b)| a.to_bits() == b.to_bits());
                assert!(
                    same,
                    "humans {humans}, step {k}, {name}: {got:?} vs fmpy {want:?}"
                );
            }
            let mut status = [0i64];
            instance
                .get_int64(&[vr(&table, "status")], &mut status)
                .unwrap();
            assert_eq!(status[0], entry["outputs"]["status"][0].as_i64().unwrap());
            modified += usize::from(status[0] != 0);
            let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
            instance
                .do_step(
                    k as f64 * step,
                    step,
                    true,
                    &mut event,
                    &mut terminate,
                    &mut early,
                    &mut last,
                )
                .expect("fmi3DoStep");
        }
        assert!(
            modified > 0,
            "the seeded humans should make the controller act"
        );
    }
}
