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
//!
//! The sequences, the closed loop, the statistics and the table are in `benches/common`,
//! shared with `fmi3_step`, which times the same steps through the FMI 3.0 C ABI.

#[path = "common/mod.rs"]
mod common;

use common::fmi2::Fmi2;
use common::{print_header, report, sequences, Options};

fn main() {
    let options = Options::from_env("FMI2_STEP");
    let fmi2 = Fmi2::load();
    let mut trace = String::new();
    print_header();
    for sequence in sequences() {
        if !options.selects(&sequence.name) {
            continue;
        }
        let trace = options.trace.is_some().then_some(&mut trace);
        report(&sequence.name, &options, trace, |trace| {
            fmi2.run(&sequence, options.steps, trace)
        });
    }
    if let Some(path) = &options.trace {
        std::fs::write(path, trace).expect("trace written");
    }
}
