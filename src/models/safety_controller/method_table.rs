//! The method parameters of the controller's variable table: `method` and the Real
//! parameters of the methods other than `ssa`, declared once.

use crate::models::variables::{Causality, ScalarType, Variability, VariableTable};
use crate::safety::SafetySettings;

/// The Real parameters of the methods other than `ssa`, in declaration order (after
/// `method`): their value references are consecutive, this enum's discriminant the offset.
#[derive(Clone, Copy, Debug)]
pub(in crate::models::safety_controller) enum MethodParameter {
    CbfA1,
    CbfA2,
    VH,
    TR,
    TS,
    C,
    ZD,
    ZR,
    KRep,
    D0,
}

/// Name, unit and description of each [`MethodParameter`], in its order (all tunable).
const METHOD_PARAMETERS: [(&str, &str, &str); 10] = [
    ("cbf_a1", "1/s", "cbf: pole a1 of h'' + (a1 + a2) h' + a1 a2 h >= 0"),
    ("cbf_a2", "1/s", "cbf: pole a2 of h'' + (a1 + a2) h' + a1 a2 h >= 0"),
    ("v_h", "m/s", "ssm: human speed v_h in S_p (ISO 13855: 1.6 m/s walking)"),
    ("T_r", "s", "ssm: reaction time T_r of the system in S_p"),
    ("T_s", "s", "ssm: stopping time T_s of the robot in S_p; 0: its braking time from its enforced speed limits at the deceleration it can guarantee"),
    ("C", "m", "ssm: intrusion distance C in S_p (0: the arms are tracked as capsules)"),
    ("Z_d", "m", "ssm: position uncertainty Z_d of the human (sensing) in S_p"),
    ("Z_r", "m", "ssm: position uncertainty Z_r of the robot in S_p"),
    ("k_rep", "m4/s2", "pfm: gain k_rep of the repulsion k_rep (1/d - 1/d0) / d^2"),
    ("d0", "m", "pfm: reach d0 of the repulsion"),
];

/// `method` (structural, fixed after instantiation) and the methods' Real parameters, last
/// in the table so that the references declared before stay as they were.
pub(super) fn method_parameters(t: &mut VariableTable, defaults: &SafetySettings) -> (u32, u32) {
    let m = &defaults.method;
    let method = t.enumeration(
        "method",
        Causality::Parameter,
        m.method,
        "safety method (structural, set before initialization)",
    );
    let starts = [
        m.cbf.a1,
        m.cbf.a2,
        m.ssm.v_h,
        m.ssm.t_r,
        m.ssm.t_s.unwrap_or(0.0),
        m.ssm.c,
        m.ssm.z_d,
        m.ssm.z_r,
        m.pfm.k_rep,
        m.pfm.d0,
    ];
    let vrs: Vec<u32> = METHOD_PARAMETERS
        .iter()
        .zip(starts)
        .map(|(&(name, unit, what), start)| {
            let vr = t.real(name, Causality::Parameter, unit, what);
            t.set_real_starts(vr..vr + 1, &[start]);
            t.set_variability(ScalarType::Real, vr..vr + 1, Variability::Tunable);
            vr
        })
        .collect();
    debug_assert!(
        vrs.windows(2).all(|w| w[1] == w[0] + 1),
        "method reals not consecutive"
    );
    (method, vrs[0])
}
