//! The culling never drops a pair whose row the controller would write.

use super::super::near_pairs::PairIndex;
use super::super::PairSearch;
use super::*;
use crate::safety::control_map::ControlMap;
use crate::safety::gradient::{pair_phi, phi_gradient, PairState};
use crate::safety::human_history::HumanHistory;

/// The culling marks every pair whose row the controller would write: for a pair it says
/// cannot reach zero, phi < 0 (no reactive row) and `phi + h phi'` < 0 under the
/// baseline control (no forward-looking row), over generated robot states, human capsules
/// and velocities, both index forms, every criterion, several horizons and samples.
#[test]
fn culled_pair_never_needs_a_row_linear_prediction_beyond_bound() {
    assert_culled_pairs_need_no_row(2.0);
}

/// Joints up to 6 rad/s: a short robot capsule turning at `w` with the human far to its
/// side has `d'' = -w^2 d` from the sliding of the closest point, far below
/// `-(accel + v^2 / L)` (failed before the turning terms: planar2 link 2, 0.215 m,
/// 3.1 rad/s, human at 1.94 m, `phi + h phi'` = 0.078 culled).
#[test]
fn culled_pair_never_needs_a_row_fast_turning_short_capsule() {
    assert_culled_pairs_need_no_row(6.0);
}

/// The check of the two tests above with joints up to `joint_speed` (rad/s).
fn assert_culled_pairs_need_no_row(joint_speed: f64) {
    let mut missed = Vec::new();
    let mut rows = 0;
    for (name, seed) in [("m16ib", 11), ("planar2", 12)] {
        let robot = Robot::builtin(name).unwrap();
        let mut rng = SplitMix64::new(seed);
        for _ in 0..4000 {
            let (inputs, radius) = case(&robot, &mut rng, joint_speed);
            let settings = settings(&mut rng, radius);
            let search = culled_search(&robot, &inputs, &settings);
            for i in 0..robot.capsule_count() {
                let (phi, next) = row_quantities(&robot, &inputs, &settings, i);
                let needs = (settings.criterion.reactive() && phi >= 0.0)
                    || (settings.criterion.forward() && next >= 0.0);
                rows += needs as usize;
                let pairs = search.pairs();
                let near = pairs.near_humans().contains(&0);
                let marked = near && pairs.may_need_row(PairIndex { robot: i, human: 0 });
                if needs && !marked {
                    let scene = search.scene();
                    let closing = scene.robot_speed[i] + scene.human_speed[0];
                    missed.push(format!(
                        "{name} capsule {i}: phi {phi:.4}, phi + h phi' {next:.4}, {:?}, \
                         {:?}, h {} s, dt {} s, closing <= {closing:.3} m/s",
                        settings.index,
                        settings.criterion,
                        settings.look_ahead(),
                        settings.dt,
                    ));
                }
            }
        }
    }
    assert!(
        rows > 500,
        "only {rows} pairs needed a row: the family is too far"
    );
    let examples = missed.iter().take(8).cloned().collect::<Vec<_>>();
    let count = missed.len();
    assert!(
        missed.is_empty(),
        "{count} pairs culled that need a row, e.g.\n{}",
        examples.join("\n")
    );
}

/// The culled search of one step of `robot` at `inputs` (one human capsule, no history).
fn culled_search(
    robot: &Robot,
    inputs: &ControllerInputs,
    settings: &SafetySettings,
) -> PairSearch {
    let predictor = HumanPredictor::new(2, PredictorSettings::default().dt(settings.dt)).unwrap();
    let kin = robot.forward_kinematics(&inputs.q);
    let map = ControlMap::new(robot, &inputs.q, &inputs.dq).unwrap();
    let ddq_ref = map.a * inputs.u_ref + map.b;
    let mut search = PairSearch::new(robot.capsule_count(), 1, PairCulling::Culled);
    search.update_scene((robot, &kin), inputs, &ddq_ref, (settings, &predictor));
    let mut history = HumanHistory::new(1);
    search.run(robot, &kin, settings, &mut history, (&inputs.dq, &ddq_ref));
    search
}

/// phi of the pair and the controller's prediction `phi + h phi'` under `u_ref` (the
/// human holds its velocity), from the exact gradient of phi over the whole state.
fn row_quantities(
    robot: &Robot,
    inputs: &ControllerInputs,
    settings: &SafetySettings,
    capsule: usize,
) -> (f64, f64) {
    let map = ControlMap::new(robot, &inputs.q, &inputs.dq).expect("regular mass matrix");
    let ddq: JointVector = map.a * inputs.u_ref + map.b;
    let state = PairState {
        robot,
        capsule,
        q: inputs.q,
        dq: inputs.dq,
        human: inputs.human[0],
        human_radius: settings.human_radius[0],
        index: settings.index,
        dmin: settings.capsule_dmin(0),
        gamma: settings.gamma,
    };
    let phi = pair_phi(&state);
    let g = phi_gradient(&state);
    let h = &inputs.human[0];
    let rate = g.q.dot(&inputs.dq) + g.dq.dot(&ddq) + g.human_a.dot(&h.va) + g.human_b.dot(&h.vb);
    (phi, phi + settings.look_ahead() * rate)
}
