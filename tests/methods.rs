//! Issue 26: every safety method of the `method` parameter against a computation of its own
//! in the test, on generated states of both robots (random postures, speeds and human
//! capsules, fixed seeds) and along closed loops. The independent truth: distances, closest
//! points and normals from parry3d-f64, speeds and Jacobians of the robot's closest point by
//! central differences of the forward kinematics, the robot integrated forward with the input
//! held, the paper's single-constraint step in closed form and Clarabel (an interior-point
//! solver, not the controller's dual active set) where the box binds.

mod common;

#[path = "methods/truth.rs"]
mod truth;

use corobot_safety::human::{
    body10_motion, disk_motion, CapsuleMotion, EllipseParams, HumanPose, HumanPoseRate,
    RandomGoals, RandomGoalsParams, Scenario,
};
use corobot_safety::robot::{InputKind, JointVector};
use corobot_safety::safety::methods::{
    barrier_row, CbfGains, Method, MethodSettings, PairMotion, PotentialField, SsmParameters,
    FIELD_FLOOR,
};
use corobot_safety::safety::{
    Attempt, Controller, ControllerInputs, ControllerOutputs, Criterion, SafetyIndex,
    SafetySettings, Status,
};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

use truth::{
    closed_loop, contact, fd_rates, human_capsules, random_inputs, robot_capsules, Baseline,
    PointRates, Subject,
};

/// `method` with the documented defaults of every method's parameters.
fn with_method(method: Method) -> MethodSettings {
    MethodSettings {
        method,
        ..MethodSettings::default()
    }
}

/// The pair index `robot * n_human + human` of 0-based capsules.
fn pair_index(subject: &Subject, (i, j): (usize, usize)) -> usize {
    i * subject.human.capsules.len() + j
}

/// `d'` of the finite differences agrees with the rows to this (m/s). The central
/// differences at 0.1 and 0.05 ms, extrapolated (Richardson), differ from the rows by at most
/// 2e-11 m/s on the generated pairs.
const RATE_TOLERANCE: f64 = 1e-8;
/// `d''` agrees to this share of `1 + |d''|` (m/s^2); measured: at most 7e-7, the rounding
/// of the distances over the 0.05 ms step.
const ACCELERATION_TOLERANCE: f64 = 2e-5;

// ---------------------------------------------------------------------------------------
// cbf

/// For generated states, inputs and gains of both robots: every pair's motion as the rows
/// read it equals the finite differences of `h = d - dmin` with the input held (`d`, `d'`,
/// `d''(u)` affine in `u`, the robot point's speed towards the human and `J_c^T n`), and the
/// barrier row's slack at `u` is `h'' + (a1 + a2) h' + a1 a2 h` of those differences. The
/// controller's answer keeps every row, by the rows and by the finite differences of its `u`.
#[test]
fn cbf_rows_are_the_finite_differences_of_h_and_the_answer_keeps_them() {
    for subject in Subject::both() {
        let mut rng = StdRng::seed_from_u64(2601);
        let mut controller = subject.controller(with_method(Method::Cbf));
        let n_pairs = subject.robot.capsule_count() * subject.human.capsules.len();
        let (mut checked, mut not_smooth, mut acted) = (0, 0, 0);
        let (mut all_rows, mut closest_only) = (0, 0);
        // Largest |d' error| (m/s) and |d'' error| / (1 + |d''|).
        let mut worst = (0.0f64, 0.0f64);
        let mut statuses = [0usize; 5];
        let cases = if subject.is_disk() { 120 } else { 80 };
        for case in 0..cases {
            let gains = CbfGains {
                a1: rng.gen_range(0.5..6.0),
                a2: rng.gen_range(0.5..8.0),
            };
            let mut method = with_method(Method::Cbf);
            method.cbf = gains;
            controller.set_settings(subject.settings(method)).unwrap();
            let Some(inputs) = random_inputs(&subject, &mut rng, (0.0, 0.8)) else {
                continue;
            };
            let what = format!("{} case {case}", subject.name());
            // A fresh history: the human moves at constant velocity, as the differences have it.
            controller.reset();
            let motions = controller.pair_motions(&inputs);
            assert_eq!(motions.len(), n_pairs, "{what}: every pair measured");
            let u = subject.random_input(&mut rng, 1.0);
            let truth = fd_rates(&subject, &inputs, &u);
            for &(pair, ref m) in &motions {
                let k = pair_index(&subject, pair);
                let what = format!("{what} pair {pair:?}");
                assert!((m.d - truth.d[k]).abs() < 1e-9, "{what}: d {}", m.d);
                assert_eq!(m.dmin, subject.dmin(pair.1), "{what}");
                let points = &truth.points[k];
                assert!(
                    (m.robot_approach - points.approach).abs() < 1e-7,
                    "{what}: robot approach {} vs {}",
                    m.robot_approach,
                    points.approach
                );
                assert!(
                    (m.speed_gain - points.speed_gain).amax() < 1e-7,
                    "{what}: J^T n {:?} vs {:?}",
                    m.speed_gain.as_slice(),
                    points.speed_gain.as_slice()
                );
                let Some((d1, d2)) = truth.rates[k] else {
                    not_smooth += 1;
                    continue;
                };
                assert!(
                    (m.d_dot - d1).abs() < RATE_TOLERANCE,
                    "{what}: d' {} vs {d1}",
                    m.d_dot
                );
                let predicted = m.d_ddot_free - m.gain.dot(&u);
                worst.0 = worst.0.max((m.d_dot - d1).abs());
                worst.1 = worst.1.max((predicted - d2).abs() / (1.0 + d2.abs()));
                assert!(
                    (predicted - d2).abs() < ACCELERATION_TOLERANCE * (1.0 + d2.abs()),
                    "{what}: d''(u) {predicted} vs {d2}"
                );
                let row = barrier_row(m, &gains);
                let slack = row.b - row.a.dot(&u);
                let h = truth.d[k] - m.dmin;
                let psi2 = d2 + (gains.a1 + gains.a2) * d1 + gains.a1 * gains.a2 * h;
                let tolerance = ACCELERATION_TOLERANCE * (1.0 + d2.abs())
                    + (gains.a1 + gains.a2) * RATE_TOLERANCE;
                assert!(
                    (slack - psi2).abs() < tolerance,
                    "{what}: row slack {slack} vs h'' + (a1 + a2) h' + a1 a2 h = {psi2}"
                );
                checked += 1;
            }
            // The answer on a fresh history keeps every row (all of them, or the closest
            // pair's alone where they cannot all be kept: status 2, or 0 where u_ref keeps
            // that row, whatever the other rows), but those of a point the input cannot move
            // (a joint axis: its gain is zero), which no input could keep.
            controller.reset();
            let out = controller.step(&inputs);
            statuses[out.status as usize] += 1;
            let movable = |x: usize| motions[x].1.gain != JointVector::zeros();
            let kept: Vec<usize> = match controller.last_attempt() {
                Some((Attempt::AllRows, _)) => {
                    all_rows += 1;
                    acted += usize::from(out.status == Status::Modified);
                    (0..motions.len()).filter(|&x| movable(x)).collect()
                }
                Some((Attempt::ClosestPair, _)) => {
                    closest_only += 1;
                    let closest = (0..motions.len())
                        .filter(|&x| movable(x))
                        .min_by(|&x, &y| motions[x].1.d.total_cmp(&motions[y].1.d))
                        .unwrap();
                    vec![closest]
                }
                _ => continue,
            };
            let after = fd_rates(&subject, &inputs, &out.u);
            for &(pair, ref m) in kept.iter().map(|&x| &motions[x]) {
                let row = barrier_row(m, &gains);
                let slack = row.b - row.a.dot(&out.u);
                assert!(
                    slack >= -1e-7 * (1.0 + row.b.abs()),
                    "{what} pair {pair:?}: the answer breaks its row by {slack}: {out:?}"
                );
                let k = pair_index(&subject, pair);
                if let Some((d1, d2)) = after.rates[k] {
                    let h = after.d[k] - m.dmin;
                    let psi2 = d2 + (gains.a1 + gains.a2) * d1 + gains.a1 * gains.a2 * h;
                    let tolerance = ACCELERATION_TOLERANCE * (1.0 + d2.abs())
                        + (gains.a1 + gains.a2) * RATE_TOLERANCE;
                    assert!(
                        psi2 >= -tolerance,
                        "{what} pair {pair:?}: h'' + (a1 + a2) h' + a1 a2 h = {psi2} under u"
                    );
                }
            }
        }
        println!(
            "{}: {checked} pairs checked, {not_smooth} not smooth; {all_rows} answers kept \
             every row, {acted} of them modified; {closest_only} the closest pair's alone; \
             statuses {statuses:?}; largest errors: d' {:.1e} m/s, d'' {:.1e} of 1 + |d''|",
            subject.name(),
            worst.0,
            worst.1
        );
        assert!(
            not_smooth * 20 <= checked,
            "{}: too many pairs whose distance is not smooth: {not_smooth} of {checked}",
            subject.name()
        );
        assert!(checked >= 100, "{}: {checked} pairs", subject.name());
        assert!(
            acted >= 10,
            "{}: the cbf acted {acted} times",
            subject.name()
        );
    }
}

// ---------------------------------------------------------------------------------------
// ssm

/// ISO/TS 15066's `S_p` evaluated here for the robot's speed `v_r` towards the human.
fn protective_separation_here(p: &SsmParameters, v_r: f64, t_s: f64) -> f64 {
    let v_r = v_r.max(0.0);
    p.v_h * (p.t_r + t_s) + v_r * p.t_r + v_r * t_s / 2.0 + p.c + p.z_d + p.z_r
}

/// SSM parameters with an explicit stopping time, as the formula of the tests needs it.
fn ssm_parameters(rng: &mut StdRng) -> SsmParameters {
    SsmParameters {
        v_h: rng.gen_range(0.5..2.0),
        t_r: rng.gen_range(0.0..0.3),
        t_s: Some(rng.gen_range(0.1..0.8)),
        c: rng.gen_range(0.0..0.1),
        z_d: rng.gen_range(0.0..0.1),
        z_r: rng.gen_range(0.0..0.05),
    }
}

/// `S_p` as reported (`phi + d`) is the formula evaluated in the test at the critical pair,
/// the robot point's speed towards the human measured by central differences of the forward
/// kinematics along `dq`, the normal from parry's closest points.
#[test]
fn ssm_reports_the_protective_separation_of_the_robot_points_measured_speed() {
    for subject in Subject::both() {
        let mut rng = StdRng::seed_from_u64(2602);
        let mut controller = subject.controller(with_method(Method::Ssm));
        let (mut cases, mut approaching) = (0, 0);
        for case in 0..80 {
            let mut method = with_method(Method::Ssm);
            method.ssm = ssm_parameters(&mut rng);
            controller.set_settings(subject.settings(method)).unwrap();
            let Some(inputs) = random_inputs(&subject, &mut rng, (0.0, 1.0)) else {
                continue;
            };
            controller.reset();
            let out = controller.step(&inputs);
            let what = format!("{} case {case}: {out:?}", subject.name());
            assert!(out.critical_robot > 0, "{what}");
            let pair = (
                out.critical_robot as usize - 1,
                out.critical_human as usize - 1,
            );
            let robot = robot_capsules(&subject.robot, &inputs.q);
            let human = human_capsules(&subject, &inputs.human, 0.0);
            let c = contact(&robot[pair.0], &human[pair.1]).expect("axes apart");
            let rates = PointRates::along(&subject.robot, &inputs.q, &inputs.dq);
            let v_r = c.n.dot(&rates.of(pair.0, c.s));
            let t_s = method.ssm.t_s.unwrap();
            let s_p = protective_separation_here(&method.ssm, v_r, t_s);
            assert!((out.d - c.d).abs() < 1e-9, "{what}: d vs {}", c.d);
            assert!(
                (out.phi + out.d - s_p).abs() < 1e-7,
                "{what}: S_p = phi + d = {} vs {s_p} (v_r {v_r})",
                out.phi + out.d
            );
            cases += 1;
            approaching += usize::from(v_r > 0.05);
        }
        assert!(cases >= 60 && approaching >= 15, "{cases} {approaching}");
    }
}

/// What an SSM closed loop measured.
#[derive(Debug, Default)]
struct SsmLoopReport {
    /// Samples with some pair below its `S_p`.
    below: usize,
    /// Pairs below `S_p` checked over a sample.
    checked: usize,
    /// Of them, pairs whose robot point was approaching the human (faster than 1 cm/s).
    approaching: usize,
    /// Largest growth (m/s) over a sample of a pair's robot speed towards the human while
    /// that pair was below its `S_p` (the speed away counting as 0).
    worst_growth: f64,
    /// Where it was.
    worst_at: String,
    /// Smallest distance (m).
    min_distance: f64,
}

/// A closed loop of `subject` under `method` (with `params` for the test's `S_p`) along
/// `track`: for every pair below its `S_p` at a sample (the formula of the test at the robot
/// point's speed towards the human by central differences of the forward kinematics along
/// `dq`, the normal and closest point from parry), the growth over the sample of that point's
/// speed along that normal, measured the same way at the sample's end.
fn ssm_loop(
    subject: &Subject,
    method: MethodSettings,
    params: &SsmParameters,
    track: &dyn Fn(f64) -> Vec<CapsuleMotion>,
    steps: usize,
) -> SsmLoopReport {
    let t_s = params.t_s.unwrap();
    let mut controller = subject.controller(method);
    let mut report = SsmLoopReport::default();
    let mut k = 0;
    report.min_distance = closed_loop(
        subject,
        Baseline::CaseStudies,
        &mut controller,
        track,
        steps,
        |controller, inputs| controller.step(inputs),
        |inputs, _out, (q1, dq1)| {
            let robot = robot_capsules(&subject.robot, &inputs.q);
            let human = human_capsules(subject, &inputs.human, 0.0);
            let now = PointRates::along(&subject.robot, &inputs.q, &inputs.dq);
            let next = PointRates::along(&subject.robot, q1, dq1);
            let mut below = false;
            for (i, r) in robot.iter().enumerate() {
                for (j, h) in human.iter().enumerate() {
                    let Some(c) = contact(r, h) else { continue };
                    let v_r = c.n.dot(&now.of(i, c.s));
                    let s_p = protective_separation_here(params, v_r, t_s);
                    if c.d >= s_p {
                        continue;
                    }
                    below = true;
                    let v_next = c.n.dot(&next.of(i, c.s));
                    let growth = v_next.max(0.0) - v_r.max(0.0);
                    report.checked += 1;
                    report.approaching += usize::from(v_r > 0.01);
                    if growth > report.worst_growth {
                        report.worst_growth = growth;
                        report.worst_at = format!(
                            "step {k} pair {i}x{j} d {:.3} S_p {s_p:.3} v_r {v_r:.4} -> {v_next:.4}",
                            c.d
                        );
                    }
                }
            }
            report.below += usize::from(below);
            k += 1;
        },
    );
    report
}

/// The SSM parameters of the closed loops: ISO/TS 15066's walking speed, and a slow human
/// with short times, whose `S_p` lets the robot work and approach close to the human.
fn ssm_loop_parameters() -> [SsmParameters; 2] {
    [
        SsmParameters {
            v_h: 1.6,
            t_r: 0.1,
            t_s: Some(0.3),
            c: 0.0,
            z_d: 0.05,
            z_r: 0.01,
        },
        SsmParameters {
            v_h: 0.2,
            t_r: 0.05,
            t_s: Some(0.2),
            c: 0.0,
            z_d: 0.02,
            z_r: 0.01,
        },
    ]
}

/// How much (m/s) a pair's robot speed towards the human may grow over a sample below its
/// `S_p`: the rows cap the speed after the sample to first order, with the Jacobian and the
/// normal of the sample's start.
const SSM_GROWTH_TOLERANCE: f64 = 0.02;

/// Closed loops of `ssm`, both robots, the case-study motion and random walks of three
/// seeds, two parameter sets: while a pair's separation is below its `S_p` (evaluated in the
/// test), that pair's robot point never speeds up towards the human over the sample beyond
/// [`SSM_GROWTH_TOLERANCE`].
#[test]
fn ssm_in_closed_loop_never_speeds_up_towards_the_human_below_the_protective_separation() {
    for subject in Subject::both() {
        let steps = if subject.is_disk() { 500 } else { 300 };
        let mut approaching = 0;
        for params in ssm_loop_parameters() {
            let mut method = with_method(Method::Ssm);
            method.ssm = params;
            let mut below = 0;
            for (name, track) in &subject.tracks() {
                let report = ssm_loop(&subject, method, &params, track.as_ref(), steps);
                println!("{} v_h {} {name}: {report:?}", subject.name(), params.v_h);
                below += report.below;
                assert!(
                    report.worst_growth <= SSM_GROWTH_TOLERANCE,
                    "{} {name}: sped up towards the human below S_p: {report:?}",
                    subject.name()
                );
                approaching += report.approaching;
            }
            assert!(
                below >= 50,
                "{} v_h {}: {below} samples below S_p",
                subject.name(),
                params.v_h
            );
        }
        // Not only a robot at rest or moving away: some pairs below S_p were approaching.
        assert!(
            approaching >= 20,
            "{}: {approaching} pairs approaching below S_p",
            subject.name()
        );
    }
}

// ---------------------------------------------------------------------------------------
// pfm

/// The potential field's output is `clip(u_ref + inertia * sum(-J_c^T n k_rep (1/d - 1/d0)
/// / d^2), box)` computed here: parry's distances and normals for every pair, `J_c^T n` by
/// central differences of the forward kinematics, `M(q)` for the torque robot, the box of
/// the input bounds and (acceleration input) the speed limits over the sample, at postures
/// far from the position limits. The margin is `d0 - d` of the critical pair.
#[test]
fn pfm_output_is_the_clipped_repulsion_of_every_pair() {
    for subject in Subject::both() {
        let mut rng = StdRng::seed_from_u64(2603);
        let mut controller = subject.controller(with_method(Method::Pfm));
        let n = subject.robot.dof();
        let (mut cases, mut pushed, mut clipped, mut exact) = (0, 0, 0, 0);
        let mut worst = 0.0f64;
        for case in 0..80 {
            let field = PotentialField {
                k_rep: rng.gen_range(0.005..0.1),
                d0: rng.gen_range(0.2..0.9),
            };
            let mut method = with_method(Method::Pfm);
            method.pfm = field;
            controller.set_settings(subject.settings(method)).unwrap();
            let Some(mut inputs) = random_inputs(&subject, &mut rng, (0.0, 0.6)) else {
                continue;
            };
            let factor = rng.gen_range(0.0..1.2);
            inputs.u_ref = subject.random_input(&mut rng, factor);
            // Away from the position limits: the box is the bounds and the speed limits.
            for j in 0..n {
                let (lo, hi) = (subject.robot.q_min()[j], subject.robot.q_max()[j]);
                inputs.q[j] = inputs.q[j].clamp(lo + 0.6, hi - 0.6);
            }
            let robot = robot_capsules(&subject.robot, &inputs.q);
            let human = human_capsules(&subject, &inputs.human, 0.0);
            let jacobian = PointRates::jacobian(&subject.robot, &inputs.q);
            let mut accel = JointVector::zeros();
            let mut degenerate = false;
            for (i, r) in robot.iter().enumerate() {
                for h in &human {
                    let Some(c) = contact(r, h) else {
                        degenerate = true;
                        continue;
                    };
                    if c.d >= field.d0 {
                        continue;
                    }
                    let d = c.d.max(FIELD_FLOOR);
                    let magnitude = field.k_rep * (1.0 / d - 1.0 / field.d0) / (d * d);
                    for j in 0..n {
                        accel[j] -= magnitude * c.n.dot(&jacobian[j].of(i, c.s));
                    }
                }
            }
            if degenerate {
                continue;
            }
            let push = match subject.robot.input_kind() {
                InputKind::Acceleration => accel,
                InputKind::Torque => subject.robot.mass_matrix(&inputs.q).unwrap() * accel,
            };
            let (lo, hi) = subject.input_box(&inputs.dq);
            let mut expected = inputs.u_ref + push;
            let mut any_clipped = false;
            for j in 0..n {
                let x = expected[j].clamp(lo[j], hi[j]);
                any_clipped |= x != expected[j];
                exact += usize::from(x == expected[j] && push[j].abs() > 1e-3);
                expected[j] = x;
            }
            controller.reset();
            let out = controller.step(&inputs);
            let what = format!("{} case {case}: {out:?}", subject.name());
            assert!(out.status != Status::InvalidInput, "{what}");
            let scale = 1.0 + push.amax();
            for j in 0..n {
                worst = worst.max((out.u[j] - expected[j]).abs() / scale);
                assert!(
                    (out.u[j] - expected[j]).abs() < 1e-6 * scale,
                    "{what}: u[{j}] {} vs {} (u_ref {}, push {}, box [{}, {}])",
                    out.u[j],
                    expected[j],
                    inputs.u_ref[j],
                    push[j],
                    lo[j],
                    hi[j]
                );
            }
            let critical = (
                out.critical_robot as usize - 1,
                out.critical_human as usize - 1,
            );
            let c = contact(&robot[critical.0], &human[critical.1]).unwrap();
            assert!((out.phi - (field.d0 - c.d)).abs() < 1e-9, "{what}: margin");
            cases += 1;
            pushed += usize::from(push.amax() > 1e-3);
            clipped += usize::from(any_clipped);
        }
        println!(
            "{}: {cases} cases, {pushed} pushed, {clipped} clipped, {exact} pushed joints \
             within the box; largest error {worst:.1e} of 1 + |push|",
            subject.name()
        );
        assert!(
            cases >= 50 && pushed >= 20 && clipped >= 5 && exact >= 20,
            "{cases} {pushed} {clipped} {exact}"
        );
    }
}

// ---------------------------------------------------------------------------------------
// ssa_paper

/// What the paper's step of the test expects.
#[derive(Clone, Debug, PartialEq)]
enum PaperStep {
    /// No row, or `u_ref` keeps it.
    PassThrough,
    /// The projection on the row inside the box.
    Projection(JointVector),
    /// The projection clipped to the box; whether the clipped input still keeps the row.
    Clipped(JointVector, bool),
}

/// Counts of each kind of [`PaperStep`] compared.
#[derive(Debug, Default)]
struct PaperTally {
    pass: usize,
    projection: usize,
    clipped: usize,
    given_up: usize,
}

/// The paper's step of the critical pair, written from the paper and its authors' code
/// (`robotmove.m`): `phi = D - d^2 - k_d d'`, `phi' = -2 d d' - k_d d''(u)`, criterion I
/// `phi' <= -eta` where `phi >= 0`, criterion II `phi + dt phi' <= -eta dt` where `u_ref`
/// gives `phi + dt phi' >= 0`; both rows have the same gain, so projecting on each in turn is
/// projecting on `a . u <= min b`: `u = u_ref - W a (a . u_ref - b) / (a . W a)` with the
/// code's `W = M(q)` (`Q = I`, so `W = I`, for acceleration input), then each entry clipped to
/// `[-u_max, u_max]`.
fn paper_step(
    subject: &Subject,
    settings: &SafetySettings,
    motion: &PairMotion,
    inputs: &ControllerInputs,
) -> PaperStep {
    let n = subject.robot.dof();
    let SafetyIndex::Quadratic { k_d } = settings.index else {
        panic!("the quadratic index of the case studies")
    };
    let (d, dd) = (motion.d, motion.d_dot);
    let phi = motion.dmin * motion.dmin * (1.0 + settings.gamma) - d * d.abs() - k_d * dd;
    // phi'(u) = c + a . u
    let c = -2.0 * d.abs() * dd - k_d * motion.d_ddot_free;
    let a = motion.gain * k_d;
    let (eta, dt) = (settings.eta, settings.dt);
    let u_ref = inputs.u_ref;
    let mut b = f64::INFINITY;
    if settings.criterion != Criterion::ForwardLooking && phi >= 0.0 {
        b = b.min(-eta - c);
    }
    if settings.criterion != Criterion::Reactive && phi + dt * (c + a.dot(&u_ref)) >= 0.0 {
        b = b.min(-eta - c - phi / dt);
    }
    if a.dot(&u_ref) <= b {
        return PaperStep::PassThrough;
    }
    let w = subject.qp_metric(&inputs.q);
    let a_n = a.rows(0, n).into_owned();
    let w_a = &w * &a_n;
    if a_n.dot(&w_a) <= 0.0 {
        // No input moves the row (the pair's gain is zero): u_ref stays, within the box.
        return PaperStep::PassThrough;
    }
    let scale = (a_n.dot(&u_ref.rows(0, n)) - b) / a_n.dot(&w_a);
    let mut projection = u_ref;
    for j in 0..n {
        projection[j] -= w_a[j] * scale;
    }
    let u_max = subject.robot.u_max();
    if (0..n).all(|j| projection[j].abs() <= u_max[j]) {
        return PaperStep::Projection(projection);
    }
    let mut clipped = projection;
    for j in 0..n {
        clipped[j] = clipped[j].clamp(-u_max[j], u_max[j]);
    }
    let keeps = a.dot(&clipped) <= b + 1e-8 * (1.0 + b.abs()) * (1.0 + a.norm());
    PaperStep::Clipped(clipped, keeps)
}

/// The controller's `ssa_paper` answer `out` equals the paper's step of the test.
fn check_paper_step(
    subject: &Subject,
    settings: &SafetySettings,
    motions: &[((usize, usize), PairMotion)],
    inputs: &ControllerInputs,
    out: &ControllerOutputs,
    tally: &mut PaperTally,
    what: &str,
) {
    let n = subject.robot.dof();
    let u_max = subject.robot.u_max();
    let mut boxed_u_ref = inputs.u_ref;
    for j in 0..n {
        boxed_u_ref[j] = boxed_u_ref[j].clamp(-u_max[j], u_max[j]);
    }
    if out.critical_robot == 0 {
        assert_eq!(out.u, boxed_u_ref, "{what}: no pair");
        tally.pass += 1;
        return;
    }
    let pair = (
        out.critical_robot as usize - 1,
        out.critical_human as usize - 1,
    );
    // The critical pair: the smallest d / dmin, by parry.
    let robot = robot_capsules(&subject.robot, &inputs.q);
    let human = human_capsules(subject, &inputs.human, 0.0);
    let ratio = |(i, j): (usize, usize)| {
        contact(&robot[i], &human[j]).map_or(f64::NEG_INFINITY, |c| c.d) / subject.dmin(j)
    };
    let least = (0..robot.len())
        .flat_map(|i| (0..human.len()).map(move |j| (i, j)))
        .map(ratio)
        .fold(f64::INFINITY, f64::min);
    assert!(
        ratio(pair) <= least + 1e-9,
        "{what}: critical pair {pair:?} at d / dmin {} while the least is {least}",
        ratio(pair)
    );
    let motion = motions
        .iter()
        .find(|(p, _)| *p == pair)
        .map(|(_, m)| m)
        .expect("the critical pair is measured");
    let expected = paper_step(subject, settings, motion, inputs);
    let differs = |want: &JointVector, tolerance: f64| {
        let scale = 1.0 + want.amax();
        (0..n).any(|j| (out.u[j] - want[j]).abs() > tolerance * scale)
    };
    assert_ne!(
        out.status,
        Status::NoFeasible,
        "{what}: the paper's step never stops"
    );
    match &expected {
        PaperStep::PassThrough => {
            assert!(!differs(&boxed_u_ref, 1e-9), "{what}: {expected:?} {out:?}");
            tally.pass += 1;
        }
        PaperStep::Projection(u) => {
            assert!(!differs(u, 1e-9), "{what}: {expected:?} {out:?}");
            assert_eq!(out.status, Status::Modified, "{what}");
            tally.projection += 1;
        }
        PaperStep::Clipped(u, keeps) => {
            assert!(!differs(u, 1e-9), "{what}: {expected:?} {out:?}");
            // A row given up is status 2, even where the box cut the projection back to
            // u_ref; a row kept is 1, or 0 where the clip is u_ref itself.
            let status = if !*keeps {
                Status::Relaxed
            } else if !differs(&inputs.u_ref, 0.0) {
                Status::PassThrough
            } else {
                Status::Modified
            };
            assert_eq!(out.status, status, "{what}: {expected:?} {out:?}");
            tally.clipped += 1;
            tally.given_up += usize::from(!keeps);
        }
    }
}

/// The settings of case A (planar2, both criteria, `Q = M`) or B (m16ib, criterion II), with
/// the method `ssa_paper`, at the robots' 50 ms.
fn case_study_settings(subject: &Subject) -> SafetySettings {
    let criterion = if subject.is_disk() {
        Criterion::Both
    } else {
        Criterion::ForwardLooking
    };
    subject
        .settings(with_method(Method::SsaPaper))
        .criterion(criterion)
}

/// Along the closed loops of both case studies at 50 ms, with tests/case_studies.rs's
/// baselines and with the shipped baseline models (scripts/run.sh's case studies), every
/// answer of `ssa_paper` is the paper's step of the test on the inputs of that sample (and
/// the probe that reads the pair motions changes nothing of the step); then on generated
/// inputs of both robots, where the box binds more often.
#[test]
fn ssa_paper_is_the_papers_single_constraint_step() {
    for subject in Subject::both() {
        let settings = case_study_settings(&subject);
        assert_eq!(subject.robot.sample_time(), 0.05);
        let mut recorded = PaperTally::default();
        for baseline in [Baseline::CaseStudies, Baseline::Model] {
            let mut controller =
                Controller::rebuilt(subject.model.clone(), settings.clone()).unwrap();
            let mut twin = Controller::rebuilt(subject.model.clone(), settings.clone()).unwrap();
            let (name, track) = subject.case_study_track(baseline);
            let mut k = 0;
            closed_loop(
                &subject,
                baseline,
                &mut controller,
                track.as_ref(),
                subject.case_study_steps(baseline),
                |controller, inputs| {
                    let motions = controller.pair_motions(inputs);
                    let out = controller.step(inputs);
                    let plain = twin.step(inputs);
                    twin.commit(inputs);
                    assert_eq!(out, plain, "the probe of the pair motions changed the step");
                    let what = format!("{} {name} step {k}", subject.name());
                    check_paper_step(
                        &subject,
                        &settings,
                        &motions,
                        inputs,
                        &out,
                        &mut recorded,
                        &what,
                    );
                    k += 1;
                    out
                },
                |_, _, _| {},
            );
        }
        println!("{} case studies: {recorded:?}", subject.name());
        assert!(recorded.projection >= 20, "{recorded:?}");
        // Generated inputs, the human close and approaching, slower than at random.
        let mut controller = Controller::rebuilt(subject.model.clone(), settings.clone()).unwrap();
        let mut rng = StdRng::seed_from_u64(2604);
        let mut generated = PaperTally::default();
        for case in 0..200 {
            let Some(mut inputs) = random_inputs(&subject, &mut rng, (0.0, 0.6)) else {
                continue;
            };
            let slower = rng.gen_range(0.0..1.0);
            inputs.dq *= slower;
            for h in inputs.human.iter_mut() {
                (h.va, h.vb) = (h.va * slower, h.vb * slower);
            }
            inputs.u_ref = subject.random_input(&mut rng, 1.0);
            controller.reset();
            let motions = controller.pair_motions(&inputs);
            let out = controller.step(&inputs);
            let what = format!("{} generated case {case}", subject.name());
            check_paper_step(
                &subject,
                &settings,
                &motions,
                &inputs,
                &out,
                &mut generated,
                &what,
            );
        }
        println!("{} generated: {generated:?}", subject.name());
        assert!(
            generated.projection >= 10 && generated.clipped + recorded.clipped >= 10,
            "{recorded:?} {generated:?}"
        );
    }
}

/// What a case study with `ssa_paper` at 50 ms measured.
#[derive(Debug)]
struct CaseStudyRun {
    name: &'static str,
    min_distance: f64,
    dmin: f64,
    statuses: [usize; 5],
    /// Fastest joint speed (rad/s).
    fastest: f64,
}

/// A case study (A for planar2, B for m16ib) with `ssa_paper` at 50 ms and `baseline`: the
/// minimum distance measured by parry from the plant state.
fn ssa_paper_case_study(subject: &Subject, baseline: Baseline) -> CaseStudyRun {
    let settings = case_study_settings(subject);
    let mut controller = Controller::rebuilt(subject.model.clone(), settings).unwrap();
    let (name, track) = subject.case_study_track(baseline);
    let mut statuses = [0usize; 5];
    let mut fastest = 0.0f64;
    let min_distance = closed_loop(
        subject,
        baseline,
        &mut controller,
        track.as_ref(),
        subject.case_study_steps(baseline),
        |controller, inputs| controller.step(inputs),
        |inputs, out, _| {
            statuses[out.status as usize] += 1;
            fastest = fastest.max(inputs.dq.amax());
        },
    );
    let run = CaseStudyRun {
        name,
        min_distance,
        dmin: subject.dmin(0),
        statuses,
        fastest,
    };
    println!("{} {run:?}", subject.name());
    run
}

impl CaseStudyRun {
    /// The run kept `dmin`.
    fn assert_keeps_dmin(&self, subject: &Subject) {
        assert!(
            self.min_distance >= self.dmin,
            "{} {}: min d {} below dmin {}, statuses {:?}, fastest joint {:.2} rad/s",
            subject.name(),
            self.name,
            self.min_distance,
            self.dmin,
            self.statuses,
            self.fastest
        );
    }
}

/// Case B as scripts/run.sh runs it (the m16ib's shipped baseline tracking its tool circle,
/// the body10 on the authors' ellipse, 30 s, criterion II, `Q = I`) with `ssa_paper` at
/// 50 ms keeps the minimum distance above `dmin` (measured: 0.270 m, dmin 0.2 m).
#[test]
fn ssa_paper_case_b_keeps_dmin_at_50_ms() {
    let [_, m16ib] = Subject::both();
    ssa_paper_case_study(&m16ib, Baseline::Model).assert_keeps_dmin(&m16ib);
}

/// Case A with `ssa_paper` at 50 ms (both criteria, the authors' projection in the metric
/// `Q = M(q)^-1`, then clipped), in both loops: the shipped baseline and the disk's ellipse of
/// scripts/run.sh (60 s), and tests/case_studies.rs's (40 s). The paper's figure keeps the
/// disk above `dmin`; measured: 0.088 m and 0.132 m (dmin 0.05 m). The same loops with the
/// paper text's `Q = M(q)` and a brake where the rows meet nowhere reached -0.086 m and
/// -0.085 m: the brake held the arm still while the disk walked through link 2.
#[test]
fn ssa_paper_case_a_keeps_dmin_at_50_ms() {
    let [planar2, _] = Subject::both();
    for baseline in [Baseline::Model, Baseline::CaseStudies] {
        ssa_paper_case_study(&planar2, baseline).assert_keeps_dmin(&planar2);
    }
}

/// Case B with tests/case_studies.rs's baseline (the joint PD swinging joint 1 on the +y
/// side, 20 s) and `ssa_paper` keeps `dmin` (dmin 0.2 m). At t = 2.95 s a new critical pair
/// (the base and the human's arm) has phi +0.24: criterion II cannot be met within a sample,
/// and a brake there held the arm while the walker, at 0.72 m/s, went through the forearm
/// (phi up to +0.75). With the authors' step (project,
/// then clip the accelerations to the bound) the loop keeps 0.264 m; with a brake where
/// criterion II cannot be met it reached -0.236 m, and with criterion I alone -0.170 m.
#[test]
fn ssa_paper_case_b_with_the_swinging_baseline_keeps_dmin_at_50_ms() {
    let [_, m16ib] = Subject::both();
    ssa_paper_case_study(&m16ib, Baseline::CaseStudies).assert_keeps_dmin(&m16ib);
}

// ---------------------------------------------------------------------------------------
// All methods

/// On generated inputs where `ssa` modifies the baseline (the human close, outside `dmin`,
/// and approaching; the baseline within the bounds, so a safety row acts and not the box),
/// the five methods answer differently: every two of them differ, in `u` or in status, on
/// at least half of those inputs, and no input gets fewer than three different answers.
/// (Two methods may rightly agree where both answer the same full brake or the same clip of
/// the baseline to the box.)
#[test]
fn the_five_methods_answer_differently_where_ssa_acts() {
    let methods = [
        Method::SsaPaper,
        Method::Ssa,
        Method::Cbf,
        Method::Ssm,
        Method::Pfm,
    ];
    let wanted = 16;
    for subject in Subject::both() {
        let mut controllers: Vec<Controller> = methods
            .iter()
            .map(|&m| subject.controller(with_method(m)))
            .collect();
        let mut rng = StdRng::seed_from_u64(2605);
        let mut compared = 0;
        let mut differ = [[0usize; 5]; 5];
        let mut tried = 0;
        for case in 0..2000 {
            if compared == wanted {
                break;
            }
            tried += 1;
            let dmin = subject.dmin(0);
            let Some(mut inputs) = random_inputs(&subject, &mut rng, (dmin, dmin + 0.3)) else {
                continue;
            };
            inputs.u_ref = subject.random_input(&mut rng, 1.0);
            let slower = rng.gen_range(0.2..1.0);
            inputs.dq *= slower;
            for h in inputs.human.iter_mut() {
                (h.va, h.vb) = (h.va * slower, h.vb * slower);
            }
            let step = |c: &mut Controller| {
                c.reset();
                c.step(&inputs)
            };
            let ssa = step(&mut controllers[1]);
            if ssa.status != Status::Modified || ssa.d < dmin {
                continue;
            }
            let outputs: Vec<ControllerOutputs> = controllers.iter_mut().map(step).collect();
            compared += 1;
            let mut distinct: Vec<&ControllerOutputs> = Vec::new();
            for x in 0..methods.len() {
                for y in x + 1..methods.len() {
                    let (p, q) = (&outputs[x], &outputs[y]);
                    if (p.u - q.u).amax() > 1e-6 || p.status != q.status {
                        differ[x][y] += 1;
                    }
                }
                let new = distinct
                    .iter()
                    .all(|p| (p.u - outputs[x].u).amax() > 1e-6 || p.status != outputs[x].status);
                if new {
                    distinct.push(&outputs[x]);
                }
            }
            assert!(
                distinct.len() >= 3,
                "{} case {case}: {} different answers of five: {outputs:?}",
                subject.name(),
                distinct.len()
            );
        }
        println!(
            "{}: {compared} inputs of {tried} tried; pairs that differ: {differ:?}",
            subject.name()
        );
        assert_eq!(
            compared,
            wanted,
            "{}: inputs where ssa acts",
            subject.name()
        );
        for x in 0..methods.len() {
            for y in x + 1..methods.len() {
                assert!(
                    differ[x][y] * 2 >= wanted,
                    "{}: {:?} and {:?} differ on {} of {wanted} inputs",
                    subject.name(),
                    methods[x],
                    methods[y],
                    differ[x][y]
                );
            }
        }
    }
}

/// A way to spoil valid inputs.
type Spoiler = Box<dyn Fn(&mut ControllerInputs)>;

/// Every method, both robots: NaN, infinite or huge inputs in every signal give status 4 and
/// finite outputs with `u` within the bounds; extreme but valid inputs (a human point on a
/// robot axis, overlapping capsules, the fastest and farthest human, the largest baseline and
/// joint speed) give finite outputs within the bounds.
#[test]
fn no_method_lets_a_nan_reach_an_output() {
    let methods = [
        Method::SsaPaper,
        Method::Ssa,
        Method::Cbf,
        Method::Ssm,
        Method::Pfm,
    ];
    let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300];
    for subject in Subject::both() {
        let n = subject.robot.dof();
        let n_h = subject.human.capsules.len();
        let mut rng = StdRng::seed_from_u64(2606);
        let base = loop {
            if let Some(inputs) = random_inputs(&subject, &mut rng, (0.0, 0.1)) {
                break inputs;
            }
        };
        let mut spoilers: Vec<(String, Spoiler)> = Vec::new();
        for &x in &bad {
            for j in 0..n {
                spoilers.push((format!("q[{j}] = {x}"), Box::new(move |i| i.q[j] = x)));
                spoilers.push((format!("dq[{j}] = {x}"), Box::new(move |i| i.dq[j] = x)));
                spoilers.push((
                    format!("u_ref[{j}] = {x}"),
                    Box::new(move |i| i.u_ref[j] = x),
                ));
            }
            for h in [0, n_h - 1] {
                for k in 0..3 {
                    spoilers.push((
                        format!("human[{h}].a[{k}] = {x}"),
                        Box::new(move |i| i.human[h].a[k] = x),
                    ));
                    spoilers.push((
                        format!("human[{h}].b[{k}] = {x}"),
                        Box::new(move |i| i.human[h].b[k] = x),
                    ));
                    spoilers.push((
                        format!("human[{h}].va[{k}] = {x}"),
                        Box::new(move |i| i.human[h].va[k] = x),
                    ));
                    spoilers.push((
                        format!("human[{h}].vb[{k}] = {x}"),
                        Box::new(move |i| i.human[h].vb[k] = x),
                    ));
                }
            }
        }
        let extremes = subject.extreme_inputs(&base);
        for &method in &methods {
            let mut controller = subject.controller(with_method(method));
            for (what, spoil) in &spoilers {
                let mut inputs = base.clone();
                spoil(&mut inputs);
                let out = controller.step(&inputs);
                let what = format!("{} {method:?} {what}", subject.name());
                assert_eq!(out.status, Status::InvalidInput, "{what}: {out:?}");
                subject.assert_finite_and_bounded(&out, &what);
            }
            for (what, inputs) in &extremes {
                controller.reset();
                for _ in 0..2 {
                    let out = controller.step(inputs);
                    controller.commit(inputs);
                    let what = format!("{} {method:?} {what}", subject.name());
                    assert_ne!(out.status, Status::InvalidInput, "{what}: valid");
                    subject.assert_finite_and_bounded(&out, &what);
                }
            }
        }
    }
}

// Human tracks of the closed loops.

/// The human capsules at time `t` (s) of a scripted motion.
type HumanTrack = Box<dyn Fn(f64) -> Vec<CapsuleMotion>>;

impl Subject {
    /// The human motion of this robot's case study with `baseline`: B, the authors' ellipse of
    /// the body10 around the m16ib; A, with tests/case_studies.rs's baseline the disk walking
    /// back and forth across the planar arm's sweep, with the shipped baseline the disk's
    /// ellipse of scripts/run.sh around the arm's base.
    fn case_study_track(&self, baseline: Baseline) -> (&'static str, HumanTrack) {
        match (self.is_disk(), baseline) {
            (true, Baseline::CaseStudies) => {
                let scenario = Scenario::Ellipse(EllipseParams {
                    center: [0.2, -0.6],
                    semi_axes: [0.05, 0.6],
                    angular_rate: 0.5,
                });
                ("case A (tests/case_studies.rs)", disk_track(scenario))
            }
            (true, Baseline::Model) => ("case A", disk_track(Scenario::planar_crossing())),
            (false, Baseline::CaseStudies) => (
                "case B (tests/case_studies.rs)",
                body_track(Scenario::ellipse()),
            ),
            (false, Baseline::Model) => ("case B", body_track(Scenario::ellipse())),
        }
    }

    /// The samples of this robot's case study: 40 s and 20 s in tests/case_studies.rs, 60 s
    /// and 30 s in scripts/run.sh.
    fn case_study_steps(&self, baseline: Baseline) -> usize {
        match (self.is_disk(), baseline) {
            (true, Baseline::CaseStudies) => 800,
            (true, Baseline::Model) => 1200,
            (false, Baseline::CaseStudies) => 400,
            (false, Baseline::Model) => 600,
        }
    }

    /// The case study's motion and random walks of three seeds near the robot.
    fn tracks(&self) -> Vec<(String, HumanTrack)> {
        let mut tracks = vec![{
            let (name, track) = self.case_study_track(Baseline::CaseStudies);
            (name.to_string(), track)
        }];
        for seed in [11, 12, 13] {
            let params = if self.is_disk() {
                RandomGoalsParams {
                    center: [-0.3, -0.3],
                    inner_radius: 0.2,
                    outer_radius: 0.9,
                    max_speed: 0.6,
                    ..RandomGoalsParams::default()
                }
            } else {
                RandomGoalsParams {
                    center: [0.0, 0.6],
                    inner_radius: 0.3,
                    outer_radius: 1.8,
                    ..RandomGoalsParams::default()
                }
            };
            let goals = RandomGoals::with_params(params, seed, 120.0).unwrap();
            let scenario = Scenario::RandomGoals(goals);
            let track = if self.is_disk() {
                disk_track(scenario)
            } else {
                body_track(scenario)
            };
            tracks.push((format!("random walk {seed}"), track));
        }
        tracks
    }
}

/// The disk of `scenario`'s pose.
fn disk_track(scenario: Scenario) -> HumanTrack {
    Box::new(move |t| {
        let (pose, rate) = scenario.sample(t);
        vec![disk_motion(pose.x, pose.y, rate.x, rate.y)]
    })
}

/// The body10 of `scenario`'s pose.
fn body_track(scenario: Scenario) -> HumanTrack {
    Box::new(move |t| {
        let (pose, rate): (HumanPose, HumanPoseRate) = scenario.sample(t);
        body10_motion(&pose, &rate).to_vec()
    })
}
