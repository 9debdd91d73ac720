//! Stage 5 of a step: the outputs. The critical pair's index, distance and rate; for a stop
//! before any pair is evaluated, the index of a pair at contact for the configured index.

use crate::robot::JointVector;

use super::decide::{Attempt, Decision};
use super::distance_rate::distance_dot;
use super::io::{ControllerOutputs, Status};
use super::pair_search::near_pairs::PairIndex;
use super::safety_rows::RowSources;
use super::settings::SafetySettings;

/// The outputs of `decision` for baseline `u_ref` on a `dof`-joint robot, with the critical
/// pair's outputs where there is one.
#[inline]
pub(super) fn report(
    decision: &Decision,
    u_ref: &JointVector,
    dof: usize,
    critical: Option<(PairIndex, &RowSources)>,
) -> ControllerOutputs {
    let mut out = ControllerOutputs {
        u: decision.u,
        ..ControllerOutputs::default()
    };
    if let Some((pair, sources)) = critical {
        write_critical_pair(sources, pair, &mut out);
    }
    // A pass-through answers `u_ref` itself; a stop is always active.
    out.active = match decision.attempt {
        Attempt::PassThrough => false,
        Attempt::SafeStop => true,
        Attempt::AllRows | Attempt::ClosestPair => (0..dof).any(|j| decision.u[j] != u_ref[j]),
    };
    out.status = decision.status(out.active);
    out
}

/// The outputs of a safe stop with `u` and `status` before any pair is evaluated: `d` and
/// `d'` zero, no critical pair, and `phi` of a pair at contact at rest for the configured
/// index and the largest capsule `dmin` (no NaN reaches an output).
pub(super) fn stop_outputs(
    u: JointVector,
    status: Status,
    settings: &SafetySettings,
) -> ControllerOutputs {
    let dmin = (0..settings.human_radius.len())
        .map(|j| settings.capsule_dmin(j))
        .fold(0.0, f64::max);
    let at_contact = settings.index.evaluate(0.0, 0.0, dmin, settings.gamma);
    ControllerOutputs {
        u,
        phi: at_contact.phi,
        d: 0.0,
        d_dot: 0.0,
        active: true,
        critical_robot: 0,
        critical_human: 0,
        status,
    }
}

/// The critical pair's outputs: phi, distance, its rate and the 1-based capsules.
fn write_critical_pair(sources: &RowSources, pair: PairIndex, out: &mut ControllerOutputs) {
    let contact = sources.pairs.contact(pair);
    let scene = sources.scene;
    debug_assert!(scene.robot[pair.robot].moving, "critical capsule not moved");
    let d_dot = distance_dot(
        contact,
        &scene.robot[pair.robot].motion,
        &scene.human[pair.human],
    );
    let dmin = sources.pairs.dmin(pair.human);
    let settings = sources.settings;
    let value = settings
        .index
        .evaluate(contact.distance, d_dot, dmin, settings.gamma);
    out.phi = value.phi;
    out.d = contact.distance;
    out.d_dot = d_dot;
    out.critical_robot = pair.robot as u32 + 1;
    out.critical_human = pair.human as u32 + 1;
}
