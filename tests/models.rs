//! Behaviour of the plain-Rust FMU models: plant physics, baseline closed loops, human source
//! against the human library, variable access rules and state round trips.

mod common;

use common::vr;
use corobot_safety::human::{body10_motion, disk_motion, CapsuleMotion, Scenario};
use corobot_safety::models::{
    builtin_configs, FmuConfig, FmuModel, ModelError, ModelKind, Phase, ScalarType,
};
use corobot_safety::robot::{JointVector, Robot};

fn config(kind: ModelKind, name: &str) -> FmuConfig {
    builtin_configs()
        .into_iter()
        .find(|c| c.kind == kind && c.model_identifier() == format!("{}_{name}", kind.prefix()))
        .expect("built-in configuration")
}

fn build(kind: ModelKind, name: &str) -> Box<dyn FmuModel> {
    config(kind, name).build().expect("model builds")
}

/// A value for a Real or an Integer variable.
#[derive(Clone, Copy, Debug)]
enum Value {
    Real(f64),
    Integer(i32),
}

/// Set variable `name` of `model` to `value` with the setter of its type.
fn try_set(
    model: &mut dyn FmuModel,
    name: &str,
    value: Value,
    phase: Phase,
) -> Result<(), ModelError> {
    let r = vr(model, name);
    match value {
        Value::Real(x) => model.set_real(r, x, phase),
        Value::Integer(x) => model.set_integer(r, x, phase),
    }
}

fn set(model: &mut dyn FmuModel, name: &str, value: f64, phase: Phase) {
    let r = vr(model, name);
    model
        .set_real(r, value, phase)
        .unwrap_or_else(|e| panic!("set {name}: {e}"));
}

fn get(model: &mut dyn FmuModel, name: &str) -> f64 {
    let r = vr(model, name);
    model
        .get_real(r)
        .unwrap_or_else(|e| panic!("get {name}: {e}"))
}

fn get_vector(model: &mut dyn FmuModel, name: &str, n: usize) -> JointVector {
    let mut v = JointVector::zeros();
    for j in 0..n {
        v[j] = get(model, &format!("{name}[{}]", j + 1));
    }
    v
}

fn set_vector(model: &mut dyn FmuModel, name: &str, v: &JointVector, n: usize, phase: Phase) {
    for j in 0..n {
        set(model, &format!("{name}[{}]", j + 1), v[j], phase);
    }
}

/// Run plant and baseline in closed loop (Jacobi: both see the outputs of the last step) for
/// `steps` steps of `h` seconds; `observe` sees time, plant state, baseline output and model.
fn closed_loop(
    robot: &str,
    h: f64,
    steps: usize,
    mut observe: impl FnMut(f64, &JointVector, &JointVector, &JointVector, &mut dyn FmuModel),
) {
    let n = Robot::builtin(robot).unwrap().dof();
    let mut plant = build(ModelKind::ArmPlant, robot);
    let mut baseline = build(ModelKind::Baseline, robot);
    plant.exit_initialization(0.0).unwrap();
    baseline.exit_initialization(0.0).unwrap();
    for k in 0..steps {
        let t = k as f64 * h;
        let q = get_vector(plant.as_mut(), "q", n);
        let dq = get_vector(plant.as_mut(), "dq", n);
        set_vector(baseline.as_mut(), "q", &q, n, Phase::Running);
        set_vector(baseline.as_mut(), "dq", &dq, n, Phase::Running);
        let u = get_vector(baseline.as_mut(), "u_ref", n);
        observe(t, &q, &dq, &u, baseline.as_mut());
        set_vector(plant.as_mut(), "u", &u, n, Phase::Running);
        plant.do_step(t, h).unwrap();
        baseline.do_step(t, h).unwrap();
    }
}

/// Kinetic energy 0.5 dq^T M(q) dq (J).
fn kinetic_energy(robot: &Robot, q: &JointVector, dq: &JointVector) -> f64 {
    0.5 * dq.dot(&(robot.mass_matrix(q).unwrap() * dq))
}

#[test]
fn torque_plant_conserves_kinetic_energy_in_free_motion() {
    let robot = Robot::builtin("planar2").unwrap();
    let mut plant = build(ModelKind::ArmPlant, "planar2");
    let p = plant.as_mut();
    set(p, "dq0[1]", 0.8, Phase::Initialization);
    set(p, "dq0[2]", -0.6, Phase::Initialization);
    p.exit_initialization(0.0).unwrap();
    let q0 = get_vector(p, "q", 2);
    let dq0 = get_vector(p, "dq", 2);
    assert_eq!(q0, robot.home());
    let e0 = kinetic_energy(&robot, &q0, &dq0);
    // Uneven communication steps, some not a multiple of the 1 ms internal step.
    let steps = [0.05, 0.0137, 0.1, 0.0005, 0.0363];
    let (mut t, mut worst, mut k) = (0.0, 0.0f64, 0);
    while t < 10.0 {
        let h = steps[k % steps.len()];
        p.do_step(t, h).unwrap();
        t += h;
        k += 1;
        let e = kinetic_energy(&robot, &get_vector(p, "q", 2), &get_vector(p, "dq", 2));
        worst = worst.max((e - e0).abs() / e0);
    }
    // The motion is not trivial: the elbow angle changed (the configuration really moved).
    assert!((get(p, "q[2]") - q0[1]).abs() > 0.5);
    println!("free motion, 10 s: relative kinetic energy drift {worst:.2e}");
    assert!(worst < 1e-6, "relative energy drift {worst:e}");
}

#[test]
fn acceleration_plant_is_the_exact_double_integrator() {
    let mut plant = build(ModelKind::ArmPlant, "m16ib");
    let p = plant.as_mut();
    let q0 = [0.1, 1.2, -0.3, 0.4, -0.5, 2.0];
    let dq0 = [0.2, -0.1, 0.05, 0.0, 0.3, -0.4];
    for j in 0..6 {
        set(p, &format!("q0[{}]", j + 1), q0[j], Phase::Instantiated);
        set(p, &format!("dq0[{}]", j + 1), dq0[j], Phase::Initialization);
    }
    p.exit_initialization(1.5).unwrap();
    // Piecewise-constant u with variable steps.
    let segments: [(f64, [f64; 6]); 4] = [
        (0.05, [1.0, -2.0, 0.5, 0.0, 3.0, -1.0]),
        (0.013, [-4.0, 0.0, 2.0, 1.0, -3.0, 0.5]),
        (0.2, [0.0, 0.7, -0.7, 2.5, 0.0, 0.0]),
        (0.001, [9.0, -9.0, 9.0, -9.0, 9.0, -9.0]),
    ];
    let mut t = 1.5;
    for (h, u) in &segments {
        for (j, uj) in u.iter().enumerate() {
            set(p, &format!("u[{}]", j + 1), *uj, Phase::Running);
        }
        p.do_step(t, *h).unwrap();
        t += h;
    }
    // Oracle: superposition of each held input, q(T) = q0 + dq0 T + sum u_i h_i (T - t_i - h_i/2).
    let total: f64 = segments.iter().map(|s| s.0).sum();
    for j in 0..6 {
        let (mut q, mut dq, mut start) = (q0[j] + dq0[j] * total, dq0[j], 0.0);
        for (h, u) in &segments {
            q += u[j] * h * (total - start - h / 2.0);
            dq += u[j] * h;
            start += h;
        }
        let got_q = get(p, &format!("q[{}]", j + 1));
        let got_dq = get(p, &format!("dq[{}]", j + 1));
        assert!((got_q - q).abs() < 1e-14, "q[{}] {got_q} vs {q}", j + 1);
        assert!(
            (got_dq - dq).abs() < 1e-14,
            "dq[{}] {got_dq} vs {dq}",
            j + 1
        );
    }
}

#[test]
fn plant_rejects_non_finite_inputs_and_keeps_its_state() {
    let mut plant = build(ModelKind::ArmPlant, "planar2");
    let p = plant.as_mut();
    p.exit_initialization(0.0).unwrap();
    set(p, "u[1]", 1.0, Phase::Running);
    let before = p.save_state();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let err = p.set_real(vr(p, "u[1]"), bad, Phase::Running).unwrap_err();
        assert!(
            matches!(err, ModelError::InvalidValue { ref name, .. } if name == "u[1]"),
            "{err}"
        );
    }
    assert_eq!(get(p, "u[1]"), 1.0);
    assert_eq!(p.save_state(), before);
}

#[test]
fn setting_outputs_unknown_references_and_fixed_parameters_is_refused() {
    let mut plant = build(ModelKind::ArmPlant, "m16ib");
    let p = plant.as_mut();
    let q1 = vr(p, "q[1]");
    assert!(matches!(
        p.set_real(q1, 0.0, Phase::Initialization),
        Err(ModelError::NotSettable { .. })
    ));
    let unknown = p
        .variables()
        .iter()
        .filter(|v| v.scalar_type() == ScalarType::Real)
        .count() as u32;
    assert!(
        matches!(p.get_real(unknown), Err(ModelError::UnknownValueReference { vr, .. }) if vr == unknown)
    );
    assert!(matches!(
        p.set_real(unknown, 0.0, Phase::Running),
        Err(ModelError::UnknownValueReference { .. })
    ));
    assert!(matches!(
        p.get_integer(0),
        Err(ModelError::UnknownValueReference { .. })
    ));
    // q0 is fixed: settable until initialization ends, then refused.
    set(p, "q0[1]", 0.3, Phase::Initialization);
    assert_eq!(
        get(p, "q[1]"),
        0.3,
        "q is calculated from q0 during initialization"
    );
    p.exit_initialization(0.0).unwrap();
    assert!(matches!(
        p.set_real(vr(p, "q0[1]"), 0.1, Phase::Running),
        Err(ModelError::NotSettable { .. })
    ));
    // Outside the declared joint range.
    let mut fresh = build(ModelKind::ArmPlant, "m16ib");
    let r = vr(fresh.as_ref(), "q0[2]");
    assert!(matches!(
        fresh.set_real(r, -0.5, Phase::Instantiated),
        Err(ModelError::InvalidValue { .. })
    ));

    // Tunable gains of the baseline may change while running; its outputs may not be set.
    let mut baseline = build(ModelKind::Baseline, "planar2");
    let b = baseline.as_mut();
    b.exit_initialization(0.0).unwrap();
    set(b, "Kp", 4.0, Phase::Running);
    use Value::{Integer, Real};
    for (name, value) in [
        ("u_ref[1]", Real(0.0)),
        ("goal_index", Integer(3)),
        ("goal_seed", Integer(3)),
    ] {
        let result = try_set(b, name, value, Phase::Running);
        assert!(
            matches!(result, Err(ModelError::NotSettable { .. })),
            "{name}"
        );
    }
    let result = try_set(b, "Kd", Real(-1.0), Phase::Running);
    assert!(matches!(result, Err(ModelError::InvalidValue { .. })));

    let mut human = build(ModelKind::Human, "disk");
    let h = human.as_mut();
    let result = try_set(h, "human[1].a[1]", Real(0.0), Phase::Instantiated);
    assert!(matches!(result, Err(ModelError::NotSettable { .. })));
    let result = try_set(h, "scenario", Integer(5), Phase::Instantiated);
    assert!(matches!(result, Err(ModelError::InvalidValue { .. })));
}

/// `|values[j]| <= limits[j]` for the first `n` joints at time `t` (s).
fn assert_within(name: &str, values: &JointVector, limits: &JointVector, n: usize, t: f64) {
    for j in 0..n {
        assert!(
            values[j].abs() <= limits[j],
            "{name}[{}] = {} at t = {t}",
            j + 1,
            values[j]
        );
    }
}

#[test]
fn planar_baseline_reaches_successive_goals_with_the_plant() {
    let robot = Robot::builtin("planar2").unwrap();
    let u_max = robot.u_max();
    let (mut index, mut switches) = (0, Vec::new());
    let mut previous: Option<(JointVector, JointVector, JointVector)> = None;
    closed_loop("planar2", 0.05, 800, |t, q, dq, u, baseline| {
        assert_within("u_ref", u, &u_max, 2, t);
        let g = baseline.get_integer(vr(baseline, "goal_index")).unwrap();
        let goal = get_vector(baseline, "goal", 2);
        if g != index {
            // The old goal was reached: close and nearly at rest.
            let (old_goal, _, _) = previous.expect("a goal before");
            assert_eq!(g, index + 1);
            assert!(
                (q - old_goal).amax() < 0.02 && dq.amax() < 0.05,
                "switched at t = {t} away from the goal"
            );
            assert!(
                (goal - old_goal).amax() > 0.1,
                "a new goal means a new motion"
            );
            switches.push(t);
            index = g;
        }
        previous = Some((goal, *q, *dq));
    });
    // 40 s at 20 Hz: several settle points reached (each takes a few seconds).
    println!("goals reached at {switches:?}");
    assert!(switches.len() >= 5, "goals reached at {switches:?}");
}

#[test]
fn planar_baseline_goals_are_deterministic_reachable_and_within_limits() {
    let robot = Robot::builtin("planar2").unwrap();
    let reach = 0.32 + 0.215;
    let goals = |seed: i32| {
        let mut b = build(ModelKind::Baseline, "planar2");
        b.set_integer(vr(b.as_ref(), "goal_seed"), seed, Phase::Instantiated)
            .unwrap();
        b.exit_initialization(0.0).unwrap();
        let goal = get_vector(b.as_mut(), "goal", 2);
        goal
    };
    assert_eq!(goals(7), goals(7));
    assert_ne!(goals(7), goals(8));
    for seed in 0..20 {
        let g = goals(seed);
        for j in 0..2 {
            assert!(g[j] > robot.q_min()[j] && g[j] < robot.q_max()[j]);
        }
        let tool = robot.tool_point(&robot.forward_kinematics(&g));
        let from_base = (tool - nalgebra::Vector3::new(-0.3, -0.3, 0.0)).norm();
        assert!(from_base <= reach && from_base > 0.0);
    }
}

#[test]
fn path_baseline_tracks_its_circle_with_the_double_integrator() {
    let robot = Robot::builtin("m16ib").unwrap();
    let (center, radius, period) = (nalgebra::Vector3::new(0.9, 0.0, 1.0), 0.4, 8.0);
    let (u_max, dq_max) = (robot.u_max(), robot.dq_max());
    let (mut worst_reported, mut worst_on_circle) = (0.0f64, 0.0f64);
    let mut angles = Vec::new();
    closed_loop("m16ib", 0.05, 400, |t, q, dq, u, baseline| {
        assert_within("u_ref", u, &u_max, 6, t);
        assert_within("dq", dq, &dq_max, 6, t);
        worst_reported = worst_reported.max(get(baseline, "tracking_error"));
        // After the 3 s lead-in the tool is on the circle: an independent check by geometry.
        let tool = robot.tool_point(&robot.forward_kinematics(q));
        if t >= 3.0 {
            let offset = tool - center;
            let off_circle = (offset.xy().norm() - radius).hypot(offset.z);
            worst_on_circle = worst_on_circle.max(off_circle);
            angles.push((t, offset.y.atan2(offset.x)));
        }
    });
    println!(
        "path tracking at 20 Hz: error {worst_reported:.2e} m, off circle {worst_on_circle:.2e} m"
    );
    assert!(worst_reported < 2e-3, "tracking error {worst_reported} m");
    assert!(
        worst_on_circle < 2e-3,
        "distance from the circle {worst_on_circle} m"
    );
    // It goes round at 2 pi / period.
    let turned: f64 = angles
        .windows(2)
        .map(|w| {
            let d = w[1].1 - w[0].1;
            (d + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
        })
        .sum();
    let elapsed = angles.last().unwrap().0 - angles[0].0;
    let rate = turned / elapsed;
    assert!(
        (rate.abs() - 2.0 * std::f64::consts::PI / period).abs() < 0.01,
        "angular rate {rate}"
    );
}

#[test]
fn path_baseline_brings_the_arm_near_the_ellipse_walker() {
    // Without a safety controller the tool passes within half a metre of the walking human's
    // body axis, so the 0.2 m clearance of case B is at stake.
    let robot = Robot::builtin("m16ib").unwrap();
    let walker = Scenario::ellipse();
    let mut closest = f64::INFINITY;
    closed_loop("m16ib", 0.05, 800, |t, q, _, _, _| {
        let tool = robot.tool_point(&robot.forward_kinematics(q));
        let (pose, _) = walker.sample(t);
        closest = closest.min((tool.x - pose.x).hypot(tool.y - pose.y));
    });
    println!("closest horizontal tool-to-walker approach {closest:.3} m");
    assert!(closest < 0.5, "closest horizontal approach {closest} m");
}

fn human_outputs(model: &mut dyn FmuModel, count: usize) -> Vec<CapsuleMotion> {
    let v3 = |m: &mut dyn FmuModel, name: String| {
        nalgebra::Vector3::new(
            get(m, &format!("{name}[1]")),
            get(m, &format!("{name}[2]")),
            get(m, &format!("{name}[3]")),
        )
    };
    (1..=count)
        .map(|i| CapsuleMotion {
            a: v3(model, format!("human[{i}].a")),
            b: v3(model, format!("human[{i}].b")),
            va: v3(model, format!("human[{i}].va")),
            vb: v3(model, format!("human[{i}].vb")),
        })
        .collect()
}

fn assert_motions_close(got: &[CapsuleMotion], want: &[CapsuleMotion], tol: f64) {
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(want) {
        for (x, y) in [(g.a, w.a), (g.b, w.b), (g.va, w.va), (g.vb, w.vb)] {
            assert!((x - y).amax() <= tol, "{x:?} vs {y:?}");
        }
    }
}

#[test]
fn human_outputs_follow_the_library_scenarios() {
    let cases: [(&str, i32, Scenario, usize); 5] = [
        ("body10", 1, Scenario::ellipse(), 10),
        ("body10", 2, Scenario::approach(), 10),
        // The body10 source keeps its walker 0.9 m from the base axis.
        (
            "body10",
            3,
            Scenario::RandomGoals(
                corobot_safety::human::RandomGoals::with_params(
                    corobot_safety::human::RandomGoalsParams {
                        inner_radius: 0.9,
                        ..Default::default()
                    },
                    5,
                    corobot_safety::human::DEFAULT_HORIZON_S,
                )
                .unwrap(),
            ),
            10,
        ),
        ("disk", 1, Scenario::planar_crossing(), 1),
        ("disk", 3, Scenario::random_goals(5), 1),
    ];
    for (human, id, scenario, count) in cases {
        let mut model = build(ModelKind::Human, human);
        let m = model.as_mut();
        m.set_integer(vr(m, "scenario"), id, Phase::Instantiated)
            .unwrap();
        m.set_integer(vr(m, "seed"), 5, Phase::Instantiated)
            .unwrap();
        m.exit_initialization(0.0).unwrap();
        let mut t = 0.0;
        for step in [0.05, 0.3, 1.7, 0.05, 2.0, 0.01] {
            m.do_step(t, step).unwrap();
            t += step;
            let got = human_outputs(m, count);
            let (pose, rate) = scenario.sample(t);
            if human == "body10" {
                assert_motions_close(&got, &body10_motion(&pose, &rate), 1e-12);
            } else if id == 1 {
                assert_motions_close(&got, &[disk_motion(pose.x, pose.y, rate.x, rate.y)], 1e-12);
            } else {
                // The disk's random goals are its own (smaller annulus): check only it moves.
                assert!(got[0].a.iter().all(|x| x.is_finite()));
            }
        }
    }
}

#[test]
fn human_velocities_are_the_derivatives_of_the_positions() {
    for (human, count) in [("body10", 10), ("disk", 1)] {
        for id in 1..=3 {
            for t in [0.7, 3.1, 6.4] {
                let dt = 1e-6;
                let sample = |time: f64| {
                    let mut model = build(ModelKind::Human, human);
                    let m = model.as_mut();
                    m.set_integer(vr(m, "scenario"), id, Phase::Instantiated)
                        .unwrap();
                    m.exit_initialization(time).unwrap();
                    human_outputs(m, count)
                };
                let (before, here, after) = (sample(t - dt), sample(t), sample(t + dt));
                for i in 0..count {
                    let va = (after[i].a - before[i].a) / (2.0 * dt);
                    let vb = (after[i].b - before[i].b) / (2.0 * dt);
                    assert!(
                        (va - here[i].va).amax() < 1e-6,
                        "{human} scenario {id} t {t} capsule {}",
                        i + 1
                    );
                    assert!(
                        (vb - here[i].vb).amax() < 1e-6,
                        "{human} scenario {id} t {t} capsule {}",
                        i + 1
                    );
                }
            }
        }
    }
}

#[test]
fn human_disk_defaults_cross_the_planar_workspace() {
    let base = nalgebra::Vector3::new(-0.3, -0.3, 0.0);
    let mut model = build(ModelKind::Human, "disk");
    let m = model.as_mut();
    m.exit_initialization(0.0).unwrap();
    let (mut inside, mut outside) = (false, false);
    for k in 0..320 {
        let p = human_outputs(m, 1)[0].a;
        let r = (p - base).norm();
        inside |= r < 0.4;
        outside |= r > 0.6;
        m.do_step(k as f64 * 0.05, 0.05).unwrap();
    }
    assert!(
        inside && outside,
        "the disk should enter and leave the 0.535 m workspace"
    );
}

#[test]
fn human_replay_reads_a_csv_and_reports_bad_files() {
    let dir = std::env::temp_dir().join(format!("corobot_models_test_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("walk.csv");
    std::fs::write(&good, "time,x,y,yaw\n0,1.0,0.0,0\n2,0.0,1.0,0.5\n").unwrap();
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "time,x,y\n0,1,2\n").unwrap();
    let with_file = |path: &str| {
        let mut model = build(ModelKind::Human, "body10");
        let m = model.as_mut();
        m.set_integer(vr(m, "scenario"), 4, Phase::Instantiated)
            .unwrap();
        let r = m
            .variables()
            .iter()
            .find(|v| v.name == "replay_file")
            .unwrap()
            .value_reference;
        m.set_string(r, path, Phase::Initialization).unwrap();
        let result = m.exit_initialization(0.0);
        (model, result)
    };
    let (mut model, result) = with_file(good.to_str().unwrap());
    result.unwrap();
    model.do_step(0.0, 1.0).unwrap();
    let trajectory =
        corobot_safety::human::Trajectory::from_csv(&std::fs::read_to_string(&good).unwrap())
            .unwrap();
    let (pose, rate) = Scenario::Replay(trajectory).sample(1.0);
    assert_motions_close(
        &human_outputs(model.as_mut(), 10),
        &body10_motion(&pose, &rate),
        1e-12,
    );
    // The state carries the recording: restoring needs no file.
    let saved = model.save_state();
    std::fs::remove_file(&good).unwrap();
    let mut other = build(ModelKind::Human, "body10");
    other.load_state(&saved).unwrap();
    other.do_step(1.0, 0.5).unwrap();
    model.do_step(1.0, 0.5).unwrap();
    assert_eq!(
        human_outputs(other.as_mut(), 10),
        human_outputs(model.as_mut(), 10)
    );

    for path in [good.to_str().unwrap(), bad.to_str().unwrap(), ""] {
        let (_, result) = with_file(path);
        let err = result.unwrap_err();
        assert!(
            matches!(err, ModelError::InvalidValue { ref name, .. } if name == "replay_file"),
            "{err}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Drive a model for `steps` steps with inputs from `input(k)`, collecting every Real output.
fn run(
    model: &mut dyn FmuModel,
    start: f64,
    steps: usize,
    input: &dyn Fn(usize, &str) -> f64,
) -> Vec<u64> {
    let inputs: Vec<(u32, String)> = model
        .variables()
        .iter()
        .filter(|v| v.causality == corobot_safety::models::Causality::Input)
        .map(|v| (v.value_reference, v.name.clone()))
        .collect();
    let outputs: Vec<u32> = model
        .variables()
        .iter()
        .filter(|v| {
            v.causality == corobot_safety::models::Causality::Output
                && v.scalar_type() == ScalarType::Real
        })
        .map(|v| v.value_reference)
        .collect();
    let mut seen = Vec::new();
    let h = 0.05;
    for k in 0..steps {
        for (r, name) in &inputs {
            model.set_real(*r, input(k, name), Phase::Running).unwrap();
        }
        seen.extend(
            outputs
                .iter()
                .map(|&r| model.get_real(r).unwrap().to_bits()),
        );
        model.do_step(start + k as f64 * h, h).unwrap();
    }
    seen
}

#[test]
fn save_load_and_reset_give_identical_continuations() {
    // Inputs: a smooth but non-trivial excitation per variable name.
    let input = |k: usize, name: &str| {
        let salt = name.bytes().map(f64::from).sum::<f64>();
        let base = if name.starts_with("q[") { 1.0 } else { 0.0 };
        base + 0.3 * (0.07 * k as f64 + salt).sin()
    };
    for config in builtin_configs()
        .into_iter()
        .filter(|c| c.kind != ModelKind::SafetyController)
    {
        let id = config.model_identifier();
        let mut model = config.build().unwrap();
        model.exit_initialization(0.0).unwrap();
        let first = run(model.as_mut(), 0.0, 30, &input);
        let saved = model.save_state();
        let continued = run(model.as_mut(), 1.5, 30, &|k, n| input(k + 30, n));
        // Restore in the same instance and in a fresh one ("another process").
        model.load_state(&saved).unwrap();
        assert_eq!(
            run(model.as_mut(), 1.5, 30, &|k, n| input(k + 30, n)),
            continued,
            "{id}: reload"
        );
        let mut fresh = config.build().unwrap();
        fresh.load_state(&saved).unwrap();
        assert_eq!(
            run(fresh.as_mut(), 1.5, 30, &|k, n| input(k + 30, n)),
            continued,
            "{id}: other instance"
        );
        // Reset goes back to construction: the same run again.
        model.reset();
        model.exit_initialization(0.0).unwrap();
        assert_eq!(run(model.as_mut(), 0.0, 30, &input), first, "{id}: reset");
        // Garbage is refused and changes nothing.
        let before = model.save_state();
        assert!(matches!(
            model.load_state(b"{not json"),
            Err(ModelError::State(_))
        ));
        assert_eq!(model.save_state(), before, "{id}");
    }
}

#[test]
fn builtin_configs_cover_the_shipped_fmus_with_complete_variable_tables() {
    let ids: Vec<String> = builtin_configs()
        .iter()
        .map(FmuConfig::model_identifier)
        .collect();
    let mut expected = vec![
        "SafetyController_m16ib",
        "ArmPlant_m16ib",
        "Baseline_m16ib",
        "SafetyController_planar2",
        "ArmPlant_planar2",
        "Baseline_planar2",
        "Human_body10",
        "Human_disk",
    ];
    let mut sorted = ids.clone();
    sorted.sort();
    expected.sort();
    assert_eq!(sorted, expected);
    for config in builtin_configs()
        .into_iter()
        .filter(|c| c.kind != ModelKind::SafetyController)
    {
        let model = config.build().unwrap();
        let vars = model.variables();
        let mut names: Vec<&str> = vars.iter().map(|v| v.name.as_str()).collect();
        names.sort();
        names.dedup();
        assert_eq!(
            names.len(),
            vars.len(),
            "{}: duplicate names",
            config.model_identifier()
        );
        for ty in [
            ScalarType::Real,
            ScalarType::Integer,
            ScalarType::Boolean,
            ScalarType::String,
        ] {
            let mut refs: Vec<u32> = vars
                .iter()
                .filter(|v| v.scalar_type() == ty)
                .map(|v| v.value_reference)
                .collect();
            refs.sort();
            assert!(
                refs.iter().enumerate().all(|(i, &r)| r == i as u32),
                "value references are 0..n per type"
            );
        }
        for v in vars {
            assert!(!v.description.is_empty(), "{}", v.name);
            if v.scalar_type() == ScalarType::Real {
                assert!(v.unit.is_some(), "{} has no unit", v.name);
            }
        }
    }
}

#[test]
fn path_joint_trajectory_is_smooth_periodic_and_starts_at_home() {
    use corobot_safety::models::baseline::{CircleSpec, JointTrajectory};
    let robot = Robot::builtin("m16ib").unwrap();
    let spec = CircleSpec {
        center: nalgebra::Vector3::new(0.9, 0.0, 1.0),
        radius: 0.4,
        period: 8.0,
        lead_in: 3.0,
    };
    let (trajectory, jump) = JointTrajectory::new(&robot, spec).unwrap();
    assert!(
        jump < 1e-9,
        "loop end differs from loop start by {jump} rad"
    );
    let (q0, dq0, ddq0) = trajectory.sample(0.0);
    assert!((q0 - robot.home()).amax() < 1e-12 && dq0.amax() == 0.0 && ddq0.amax() == 0.0);
    let d = 1e-6;
    // Inside samples, at a sample, at the lead-in/loop junction and at the loop wrap.
    for t in [0.512, 1.0, 2.975, 3.0, 7.3, 11.0, 19.0, 27.0 + 1e-4] {
        let (q_minus, dq_minus, _) = trajectory.sample(t - d);
        let (q_plus, dq_plus, _) = trajectory.sample(t + d);
        let (q, dq, ddq) = trajectory.sample(t);
        assert!(
            ((q_plus - q_minus) / (2.0 * d) - dq).amax() < 1e-7,
            "dq_d at t = {t}"
        );
        // A jump of ddq_d would show as half its size; a jump of the jerk (the path is C2, not
        // C3, where the lead-in joins the circle) only as d times it.
        assert!(
            ((dq_plus - dq_minus) / (2.0 * d) - ddq).amax() < 1e-5,
            "ddq_d at t = {t}"
        );
        // Joint path realizes the tool path.
        let tool = robot.tool_point(&robot.forward_kinematics(&q));
        assert!(
            (tool - trajectory.path.point(t)).norm() < 1e-5,
            "tool off the path at t = {t}"
        );
    }
    // Periodic after the lead-in.
    let (a, _, _) = trajectory.sample(4.2);
    let (b, _, _) = trajectory.sample(4.2 + 3.0 * 8.0);
    assert!((a - b).amax() < 1e-9);
}

#[test]
fn declared_dependencies_match_the_feedthrough() {
    // Plant: q, dq are states; a new u changes nothing until the step.
    let mut plant = build(ModelKind::ArmPlant, "planar2");
    let p = plant.as_mut();
    p.exit_initialization(0.0).unwrap();
    let before = get_vector(p, "q", 2);
    set(p, "u[1]", 3.0, Phase::Running);
    assert_eq!(get_vector(p, "q", 2), before);
    assert!(p
        .variables()
        .iter()
        .filter(|v| v.name.starts_with('q'))
        .all(|v| v.depends_on.is_none()));
    p.do_step(0.0, 0.05).unwrap();
    assert_ne!(get_vector(p, "q", 2), before);

    // Baseline: u_ref responds to q and dq at once, as declared.
    for robot in ["planar2", "m16ib"] {
        let mut baseline = build(ModelKind::Baseline, robot);
        let b = baseline.as_mut();
        b.exit_initialization(0.0).unwrap();
        let declared = b
            .variables()
            .iter()
            .find(|v| v.name == "u_ref[1]")
            .unwrap()
            .depends_on
            .clone()
            .unwrap();
        let coupled = robot == "planar2";
        let mut expected: Vec<u32> = vec![vr(b, "q[1]"), vr(b, "dq[1]")];
        if coupled {
            expected.extend([vr(b, "q[2]"), vr(b, "dq[2]")]);
        }
        expected.sort();
        let mut declared_sorted = declared.clone();
        declared_sorted.sort();
        assert_eq!(declared_sorted, expected, "{robot}");
        // Start unsaturated: at the current goal (planar2) or at home on the path (m16ib).
        let target = match robot {
            "planar2" => get_vector(b, "goal", 2),
            _ => Robot::builtin(robot).unwrap().home(),
        };
        let n = Robot::builtin(robot).unwrap().dof();
        set_vector(
            b,
            "q",
            &(target + JointVector::repeat(0.01)),
            n,
            Phase::Running,
        );
        for name in ["q[1]", "dq[1]", "q[2]", "dq[2]"] {
            let u0 = get(b, "u_ref[1]");
            let x = get(b, name);
            set(b, name, x + 0.01, Phase::Running);
            let responds = get(b, "u_ref[1]") != u0;
            let declared_here = declared.contains(&vr(b, name));
            assert_eq!(responds, declared_here, "{robot}: u_ref[1] and {name}");
        }
    }
}

/// Regression (found by the FMI 3.0 fuzzer): the sample time a step predicted over was not in
/// the saved state, so a restore after steps of another length made outputs for `dt` instead.
/// A state saved after a step of 0.2 s, restored after one of 0.05 s, gives the outputs read
/// when it was saved, and steps on as the original does.
#[test]
fn a_restored_controller_predicts_over_the_step_it_was_saved_after() {
    for name in ["m16ib", "planar2"] {
        let mut model = build(ModelKind::SafetyController, name);
        model.exit_initialization(0.0).unwrap();
        let n = if name == "m16ib" { 6 } else { 2 };
        // A joint running at its upper limit: the braking that keeps it viable depends on the
        // step it predicts over.
        let q_max = get(model.as_mut(), "q_max[1]");
        let dq_max = get(model.as_mut(), "dq_max[1]");
        let u_max = get(model.as_mut(), "u_max[1]");
        set(model.as_mut(), "q[1]", q_max - 0.05, Phase::Running);
        set(model.as_mut(), "dq[1]", 0.5 * dq_max, Phase::Running);
        set(model.as_mut(), "u_ref[1]", u_max, Phase::Running);
        model.do_step(0.0, 0.2).unwrap();
        let saved_outputs = get_vector(model.as_mut(), "u", n);
        let saved = model.save_state();
        model.do_step(0.2, 0.05).unwrap();
        let other_step = get_vector(model.as_mut(), "u", n);
        assert_ne!(
            other_step, saved_outputs,
            "{name}: the step length should matter"
        );
        model.load_state(&saved).unwrap();
        assert_eq!(get_vector(model.as_mut(), "u", n), saved_outputs, "{name}");
        let mut fresh = build(ModelKind::SafetyController, name);
        fresh.load_state(&saved).unwrap();
        assert_eq!(get_vector(fresh.as_mut(), "u", n), saved_outputs, "{name}");
    }
}

/// Regression (found by the FMI 3.0 fuzzer): a tunable Integer or Boolean parameter set while
/// running was stored but not applied until the next rebuild, because the hook asked the mask of
/// Real inputs with its Integer or Boolean value reference. Set while running, `index_form`
/// now gives the outputs of a controller initialized with it.
#[test]
fn a_tunable_enumeration_set_while_running_takes_effect_at_once() {
    let outputs = |model: &mut dyn FmuModel| (get(model, "phi"), get(model, "u[1]"));
    let prepared = |index_form: Option<i32>| {
        let mut model = build(ModelKind::SafetyController, "planar2");
        if let Some(form) = index_form {
            let index_vr = vr(model.as_ref(), "index_form");
            model
                .set_integer(index_vr, form, Phase::Instantiated)
                .unwrap();
        }
        model.exit_initialization(0.0).unwrap();
        set(model.as_mut(), "u_ref[1]", 40.0, Phase::Running);
        model
    };
    let mut initialized_with = prepared(Some(2));
    let mut running = prepared(None);
    let before = outputs(running.as_mut());
    let index_vr = vr(running.as_ref(), "index_form");
    running.set_integer(index_vr, 2, Phase::Running).unwrap();
    let expected = outputs(initialized_with.as_mut());
    assert_ne!(before, expected, "the index form should matter here");
    assert_eq!(outputs(running.as_mut()), expected);
}

/// Regression (found by the FMI 3.0 fuzzer): outputs read in initialization mode were made
/// with the parameters of instantiation, not those set since, so a state saved there restored
/// other outputs. Now initialization mode reads outputs made with the parameters set.
#[test]
fn outputs_read_before_initialization_ends_use_the_parameters_set() {
    let mut set_before = build(ModelKind::SafetyController, "planar2");
    set(set_before.as_mut(), "u_ref[1]", 40.0, Phase::Instantiated);
    set(set_before.as_mut(), "dq_max[1]", 0.3, Phase::Initialization);
    set(set_before.as_mut(), "dq[1]", 0.29, Phase::Initialization);
    let in_initialization = (
        get(set_before.as_mut(), "u[1]"),
        get(set_before.as_mut(), "phi"),
    );
    set_before.exit_initialization(0.0).unwrap();
    let after = (
        get(set_before.as_mut(), "u[1]"),
        get(set_before.as_mut(), "phi"),
    );
    assert_eq!(in_initialization, after);
    assert!(
        after.0 < 40.0,
        "the speed limit should hold the joint back: {after:?}"
    );
}
