//! Viable joint limits and the no-approach rule, against independent truths: exact
//! double-integrator simulation of the sampled motion (and of braking from the next state),
//! generated over families of limits, sample times, decelerations and seeds; and closed
//! loops that broke the controller before (issue 8).

use corobot_safety::geometry::{capsule_distance, Capsule, CapsuleMotion, Vec3};
use corobot_safety::math::SplitMix64;
use corobot_safety::robot::{JointVector, Robot};
use corobot_safety::safety::{Controller, ControllerInputs, JointRange, SafetySettings, Status};

/// Sample times of the generated cases (s).
const SAMPLE_TIMES: [f64; 5] = [0.001, 0.005, 0.02, 0.05, 0.2];

/// The generator of `seed`, the sample time it picks and a random range drawn from it.
fn seeded_case(seed: u64) -> (SplitMix64, f64, JointRange) {
    let mut rng = SplitMix64::new(seed);
    let dt = SAMPLE_TIMES[(seed % 5) as usize];
    let range = random_range(&mut rng);
    (rng, dt, range)
}

/// A random joint range, speed limit and deceleration.
fn random_range(rng: &mut SplitMix64) -> JointRange {
    let q_min = rng.uniform(-3.0, 0.0);
    JointRange {
        q_min,
        q_max: q_min + rng.uniform(0.05, 6.0),
        dq_max: rng.uniform(0.1, 3.0),
        decel: rng.uniform(0.5, 30.0),
    }
}

/// A viable state of `range` by rejection sampling, biased towards the limits.
fn random_viable_state(rng: &mut SplitMix64, range: &JointRange, dt: f64) -> (f64, f64) {
    loop {
        let edge = rng.next_f64() < 0.5;
        let q = if edge {
            range.q_max - rng.uniform(0.0, 0.1) * (range.q_max - range.q_min)
        } else {
            rng.uniform(range.q_min, range.q_max)
        };
        let v = rng.uniform(-range.dq_max, range.dq_max);
        if range.is_viable(q, v, dt, 0.0) {
            return (q, v);
        }
    }
}

/// The sampled motion over one sample with `u` held: the next state and the extreme positions
/// reached within the sample (the peak where the speed changes sign).
fn exact_step(q: f64, v: f64, u: f64, dt: f64) -> (f64, f64, f64, f64) {
    let q_next = q + v * dt + 0.5 * u * dt * dt;
    let v_next = v + u * dt;
    let (mut lo, mut hi) = (q.min(q_next), q.max(q_next));
    if u != 0.0 {
        let t_turn = -v / u;
        if t_turn > 0.0 && t_turn < dt {
            let peak = q + v * t_turn + 0.5 * u * t_turn * t_turn;
            (lo, hi) = (lo.min(peak), hi.max(peak));
        }
    }
    (q_next, v_next, lo, hi)
}

#[test]
fn viable_accelerations_exist_in_the_box_and_keep_every_next_state_viable() {
    let mut checked = 0;
    for seed in 0..40u64 {
        let mut rng = SplitMix64::new(seed);
        for &dt in &SAMPLE_TIMES {
            let range = random_range(&mut rng);
            // The drive may do more than the guaranteed deceleration.
            let u_max = range.decel * rng.uniform(1.0, 2.0);
            for _ in 0..50 {
                let (q, v) = random_viable_state(&mut rng, &range, dt);
                let (lo, hi) = range.acceleration_range(q, v, dt, -u_max, u_max);
                assert!(
                    lo <= hi,
                    "{range:?} dt {dt}: empty [{lo}, {hi}] at ({q}, {v})"
                );
                assert!(-u_max <= lo && hi <= u_max, "outside the box: [{lo}, {hi}]");
                for u in [lo, hi, rng.uniform(lo, hi)] {
                    let (qn, vn, q_low, q_high) = exact_step(q, v, u, dt);
                    let tol = 1e-9 * (1.0 + range.q_max.abs() + range.q_min.abs());
                    assert!(
                        range.is_viable(qn, vn, dt, tol),
                        "{range:?} dt {dt}: ({q}, {v}) with u = {u} -> ({qn}, {vn}) not viable"
                    );
                    assert!(q_low >= range.q_min - tol && q_high <= range.q_max + tol);
                    checked += 1;
                }
            }
        }
    }
    assert_eq!(checked, 40 * SAMPLE_TIMES.len() * 50 * 3);
}

/// Braking from `(q, v)` at the deceleration `decel` in samples of `dt` (the policy of the
/// viability bound's derivation, and an independent fine-step simulation of it): the
/// highest position reached.
fn highest_position_while_braking(q: f64, v: f64, decel: f64, dt: f64) -> f64 {
    let (mut q, mut v, mut highest) = (q, v, q);
    while v > 0.0 {
        let stops = v < decel * dt;
        let u = -(v / dt).min(decel);
        // Independent of exact_step: 100 explicit sub-steps of the held acceleration.
        let h = dt / 100.0;
        for _ in 0..100 {
            q += v * h + 0.5 * u * h * h;
            v += u * h;
            highest = highest.max(q);
        }
        // The last sample ends at rest by construction; sub-step rounding must not restart it.
        if stops || v < 0.0 {
            v = 0.0;
        }
    }
    highest
}

#[test]
fn from_the_highest_viable_acceleration_braking_still_stops_before_the_limit() {
    for seed in 100..140u64 {
        let mut rng = SplitMix64::new(seed);
        for &dt in &SAMPLE_TIMES {
            let range = random_range(&mut rng);
            for _ in 0..20 {
                let (q, v) = random_viable_state(&mut rng, &range, dt);
                let (_, hi) = range.acceleration_range(q, v, dt, -range.decel, range.decel);
                let (qn, vn, _, high) = exact_step(q, v, hi, dt);
                let stop = highest_position_while_braking(qn, vn, range.decel, dt);
                let tol = 1e-8 * (1.0 + range.q_max.abs());
                assert!(
                    high.max(stop) <= range.q_max + tol,
                    "{range:?} dt {dt}: from ({q}, {v}) u = {hi} then braking reaches {stop}"
                );
            }
        }
    }
}

#[test]
fn random_viable_inputs_never_cross_a_limit_over_long_runs() {
    for seed in 200..230u64 {
        let (mut rng, dt, range) = seeded_case(seed);
        let (mut q, mut v) = random_viable_state(&mut rng, &range, dt);
        for _ in 0..2000 {
            let (lo, hi) = range.acceleration_range(q, v, dt, -range.decel, range.decel);
            // Mostly the extremes: a baseline that pushes as hard as it may.
            let u = match rng.next_u64() % 3 {
                0 => lo,
                1 => hi,
                _ => rng.uniform(lo, hi),
            };
            let (qn, vn, low, high) = exact_step(q, v, u, dt);
            let tol = 1e-9;
            assert!(low >= range.q_min - tol && high <= range.q_max + tol);
            assert!(vn.abs() <= range.dq_max + tol);
            (q, v) = (qn, vn);
        }
    }
}

#[test]
fn a_joint_past_its_limit_is_only_brought_back() {
    for seed in 300..330u64 {
        let (mut rng, dt, range) = seeded_case(seed);
        let mut q = range.q_max + rng.uniform(0.001, 0.5);
        let mut v = rng.uniform(-range.dq_max, 1.5 * range.dq_max);
        let mut inside_after = None;
        for k in 0..20_000 {
            let (lo, hi) = range.acceleration_range(q, v, dt, -range.decel, range.decel);
            assert!(lo <= hi);
            let beyond = q - range.q_max;
            let (qn, vn, _, _) = exact_step(q, v, hi, dt);
            if beyond > 0.0 && v <= 0.0 {
                // Outside and already returning: never pushed farther out.
                assert!(qn <= q + 1e-12, "{range:?}: pushed out from {q} to {qn}");
            }
            (q, v) = (qn, vn);
            if inside_after.is_none() && range.is_viable(q, v, dt, 1e-9) {
                inside_after = Some(k);
            }
            if inside_after.is_some() {
                assert!(
                    q <= range.q_max + 1e-9,
                    "{range:?}: left the range again at {q}"
                );
            }
        }
        assert!(inside_after.is_some(), "{range:?} dt {dt}: never came back");
    }
}

/// A far human (one capsule), so only the joint limits shape the control.
fn far_human() -> CapsuleMotion {
    CapsuleMotion {
        a: Vec3::new(20.0, 20.0, 0.0),
        b: Vec3::new(20.0, 20.0, 1.8),
        va: Vec3::zeros(),
        vb: Vec3::zeros(),
    }
}

/// The builtin robot `name`, its controller protecting one far human capsule of `radius` and
/// minimum distance `dmin`, and the controller's inputs with that human.
fn beside_a_far_human(name: &str, radius: f64, dmin: f64) -> (Robot, Controller, ControllerInputs) {
    let robot = Robot::builtin(name).unwrap();
    let settings = SafetySettings::new(vec![radius], vec![dmin], robot.sample_time());
    let controller = Controller::new(robot.clone(), settings).unwrap();
    let mut inputs = ControllerInputs::new(1);
    inputs.human[0] = far_human();
    (robot, controller, inputs)
}

/// One step of a baseline that pushes joint 1 out at its full input bound, the double
/// integrator moving `(q, dq)` over `dt`; the step's status.
fn push_joint_1_out(
    robot: &Robot,
    controller: &mut Controller,
    inputs: &mut ControllerInputs,
    (q, dq): (&mut JointVector, &mut JointVector),
    dt: f64,
) -> Status {
    inputs.q = *q;
    inputs.dq = *dq;
    inputs.u_ref = JointVector::zeros();
    inputs.u_ref[0] = robot.u_max()[0];
    let out = controller.step(inputs);
    controller.commit(inputs);
    *q += *dq * dt + out.u * (0.5 * dt * dt);
    *dq += out.u * dt;
    out.status
}

/// Regression (issue 8): a baseline that drives joint 1 of the m16ib into its +pi limit at
/// full acceleration (as the safety rows did while a human circled the arm). The old
/// one-sample limits dropped the position limit at speed and the joint went through it;
/// `plant_dt` other than `dt` is a communication step the controller is told about.
fn run_push_into_limit(plant_dt: f64, tell_sample: bool) -> (f64, usize) {
    let (robot, mut controller, mut inputs) = beside_a_far_human("m16ib", 0.2, 0.2);
    if tell_sample {
        controller.set_sample_time(plant_dt).unwrap();
    }
    let (mut q, mut dq) = (robot.home(), JointVector::zeros());
    let (mut worst, mut invalid) = (f64::NEG_INFINITY, 0);
    for _ in 0..(20.0 / plant_dt) as usize {
        let state = (&mut q, &mut dq);
        let status = push_joint_1_out(&robot, &mut controller, &mut inputs, state, plant_dt);
        invalid += (status == Status::InvalidInput) as usize;
        worst = worst.max(q[0] - robot.q_max()[0]);
    }
    (worst, invalid)
}

#[test]
fn a_baseline_pushing_into_a_joint_limit_never_crosses_it() {
    let (beyond, invalid) = run_push_into_limit(0.05, false);
    assert!(beyond <= 1e-9, "joint 1 went {beyond} rad past its limit");
    assert_eq!(invalid, 0);
}

#[test]
fn a_communication_step_other_than_dt_is_the_sample_of_the_joint_limits() {
    let (beyond, invalid) = run_push_into_limit(0.2, true);
    assert!(beyond <= 1e-9, "joint 1 went {beyond} rad past its limit");
    assert_eq!(invalid, 0);
    // The fixture matters: told nothing, the controller brakes for 50 ms samples too late.
    let (untold, _) = run_push_into_limit(0.2, false);
    assert!(untold > 1e-3, "{untold}");
}

#[test]
fn a_torque_robot_pushed_into_its_limit_stays_within_it() {
    let (robot, mut controller, mut inputs) = beside_a_far_human("planar2", 0.1, 0.05);
    let (mut q, mut dq) = (robot.home(), JointVector::zeros());
    let mut worst = f64::NEG_INFINITY;
    for k in 0..600 {
        inputs.q = q;
        inputs.dq = dq;
        // Both joints pushed at their torque bounds, the sign alternating every 5 s.
        let sign = if (k / 100) % 2 == 0 { 1.0 } else { -1.0 };
        inputs.u_ref = robot.u_max() * sign;
        let out = controller.step(&inputs);
        controller.commit(&inputs);
        assert_ne!(out.status, Status::InvalidInput);
        // The plant: the rigid-body dynamics in 1 ms RK4 steps, as ArmPlant_planar2.
        for _ in 0..50 {
            let h = 1e-3;
            let f = |q: &JointVector, dq: &JointVector| robot.forward_dynamics(q, dq, &out.u);
            let k1 = f(&q, &dq).unwrap();
            let k2 = f(&(q + dq * (h / 2.0)), &(dq + k1 * (h / 2.0))).unwrap();
            let (q2, dq2) = (q + (dq + k1 * (h / 2.0)) * (h / 2.0), dq + k2 * (h / 2.0));
            let k3 = f(&q2, &dq2).unwrap();
            let (q3, dq3) = (q + dq2 * h, dq + k3 * h);
            let k4 = f(&q3, &dq3).unwrap();
            let dq1 = dq + k1 * (h / 2.0);
            q += (dq + dq1 * 2.0 + dq2 * 2.0 + dq3) * (h / 6.0);
            dq += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
        for j in 0..robot.dof() {
            worst = worst.max(q[j] - robot.q_max()[j]);
            worst = worst.max(robot.q_min()[j] - q[j]);
        }
    }
    assert!(worst <= 1e-3, "a joint went {worst} rad past its limit");
}

/// Surface distance of the m16ib at `q` to a capsule human of radius `radius` (m).
fn arm_distance(robot: &Robot, q: &JointVector, human: &Capsule) -> f64 {
    let kin = robot.forward_kinematics(q);
    (0..robot.capsule_count())
        .map(|i| capsule_distance(&robot.capsule_world(&kin, i), human).distance)
        .fold(f64::INFINITY, f64::min)
}

/// Regression (issue 8): a human who starts inside dmin of the arm and walks away at
/// `speed` while the baseline drives the arm after them. Returns the steps below dmin in
/// which the robot's own motion over the sample, the human held, shrank the distance by more
/// than 1 mm (the first sample, the braking transient, excepted).
fn robot_caused_steps_following_a_retreating_human(no_approach: bool, speed: f64) -> usize {
    let robot = Robot::builtin("m16ib").unwrap();
    let (radius, dmin, dt) = (0.2, 0.2, robot.sample_time());
    let settings = SafetySettings::new(vec![radius], vec![dmin], dt).no_approach(no_approach);
    let mut controller = Controller::new(robot.clone(), settings).unwrap();
    let (mut q, mut dq) = (robot.home(), JointVector::zeros());
    let kin = robot.forward_kinematics(&q);
    let tool = robot.tool_point(&kin);
    // Start overlapping the tool, walk away horizontally from the base.
    let away = Vec3::new(tool.x, tool.y, 0.0).normalize();
    let mut centre = tool + away * (radius + 0.05);
    let mut inputs = ControllerInputs::new(1);
    let mut caused = 0;
    for k in 0..120 {
        let human = CapsuleMotion {
            a: centre - Vec3::new(0.0, 0.0, 0.3),
            b: centre + Vec3::new(0.0, 0.0, 0.3),
            va: away * speed,
            vb: away * speed,
        };
        // Baseline: joint PD towards the posture whose tool point is the human's centre.
        let target = robot.tool_point(&robot.forward_kinematics(&q));
        let gradient = numeric_gradient(&robot, &q, &centre);
        let u_ref = -gradient * (40.0 * (target - centre).norm()) - dq * 2.0;
        inputs.q = q;
        inputs.dq = dq;
        inputs.u_ref = u_ref;
        inputs.human[0] = human;
        let out = controller.step(&inputs);
        controller.commit(&inputs);
        let capsule = human.capsule(radius);
        let before = arm_distance(&robot, &q, &capsule);
        q += dq * dt + out.u * (0.5 * dt * dt);
        dq += out.u * dt;
        let after = arm_distance(&robot, &q, &capsule);
        if k > 0 && before < dmin && after < before - 1e-3 {
            caused += 1;
        }
        centre += away * (speed * dt);
    }
    caused
}

/// Gradient of the tool point's squared distance to `point` over the joints (central
/// differences).
fn numeric_gradient(robot: &Robot, q: &JointVector, point: &Vec3) -> JointVector {
    let cost = |q: &JointVector| (robot.tool_point(&robot.forward_kinematics(q)) - point).norm();
    let mut g = JointVector::zeros();
    for j in 0..robot.dof() {
        let h = 1e-6;
        let (mut up, mut down) = (*q, *q);
        up[j] += h;
        down[j] -= h;
        g[j] = (cost(&up) - cost(&down)) / (2.0 * h);
    }
    g
}

#[test]
fn the_arm_does_not_follow_a_retreating_human_inside_dmin() {
    for speed in [0.1, 0.3, 0.6] {
        let caused = robot_caused_steps_following_a_retreating_human(true, speed);
        assert_eq!(caused, 0, "human retreating at {speed} m/s");
    }
    // The fixture matters: with the paper's behaviour the arm follows.
    let followed: usize = [0.1, 0.3, 0.6]
        .iter()
        .map(|&s| robot_caused_steps_following_a_retreating_human(false, s))
        .sum();
    assert!(followed > 0, "the paper's controller did not follow");
}

/// With `no_approach` false and `horizon` = `dt`, the controller is the paper's: on the steps of
/// `tests/data/paper_steps.json`, recorded from the controller before issue 8 (a human inside
/// dmin retreating from the arm driven after them, and a human walking at the arm; m16ib), it
/// answers the recorded control (to the QP tolerance) and status, on every step until a joint
/// comes near a limit, where the viable limits may act earlier than the old ones did.
#[test]
fn without_no_approach_the_controller_answers_as_before_issue_8() {
    let doc: serde_json::Value =
        serde_json::from_str(include_str!("data/paper_steps.json")).unwrap();
    let robot = Robot::builtin(doc["robot"].as_str().unwrap()).unwrap();
    let n = robot.dof();
    let number = |key: &str| doc[key].as_f64().unwrap();
    let dt = number("dt");
    let settings = SafetySettings::new(vec![number("radius")], vec![number("dmin")], dt)
        .no_approach(false)
        .horizon(Some(dt));
    let read = |v: &serde_json::Value, len: usize| -> Vec<f64> {
        (0..len).map(|k| v[k].as_f64().unwrap()).collect()
    };
    let (mut modified, mut ends) = (0, Vec::new());
    for run in doc["runs"].as_array().unwrap() {
        let mut controller = Controller::new(robot.clone(), settings.clone()).unwrap();
        let mut inputs = ControllerInputs::new(1);
        for (k, step) in run["steps"].as_array().unwrap().iter().enumerate() {
            let joints = |key: &str| {
                let mut v = JointVector::zeros();
                v.as_mut_slice()[..n].copy_from_slice(&read(&step[key], n));
                v
            };
            let point = |key: &str| Vec3::from_iterator(read(&step[key], 3));
            inputs.q = joints("q");
            inputs.dq = joints("dq");
            inputs.u_ref = joints("u_ref");
            inputs.human[0] = CapsuleMotion {
                a: point("a"),
                b: point("b"),
                va: point("va"),
                vb: point("vb"),
            };
            let out = controller.step(&inputs);
            controller.commit(&inputs);
            if near_a_joint_limit(&robot, &inputs.q, &inputs.dq, dt) {
                // The viable limits may act from here on, before the old one-sample ones did.
                ends.push(k);
                break;
            }
            let recorded = joints("u");
            let what = format!("{} step {k}", run["name"]);
            assert_eq!(
                out.status as i64,
                step["status"].as_i64().unwrap(),
                "{what}"
            );
            // The QP solvers' tolerance: an active set met to 1e-8 may round differently.
            let error = (out.u - recorded).amax();
            assert!(error <= 1e-6 * (1.0 + recorded.amax()), "{what}: {error}");
            modified += usize::from(out.status != Status::PassThrough);
        }
    }
    // The fixture matters: the recorded controller modified the control on many steps.
    assert!(modified > 20, "{modified}");
    // Both runs end near a limit, but late: most steps are compared.
    assert!(
        ends.iter().all(|&k| k > 40),
        "compared up to steps {ends:?}"
    );
}

/// Whether some joint at `(q, dq)` could come within reach of the position limit it moves
/// towards in the next samples: nearer to it than twice the travel of one sample plus the
/// stopping distance, both at the speed one sample of full acceleration can reach (generous on
/// purpose). A joint on its limit and moving off it, or still up to rounding (the m16ib's home
/// has two), does not count. A joint at rest on its limit (the m16ib's home has two) is held there by the old
/// one-sample limits and the viable ones alike.
fn near_a_joint_limit(robot: &Robot, q: &JointVector, dq: &JointVector, dt: f64) -> bool {
    let (q_min, q_max, u_max) = (robot.q_min(), robot.q_max(), robot.u_max());
    (0..robot.dof()).any(|j| {
        let v = dq[j].abs() + u_max[j] * dt;
        let reach = v * v / (2.0 * u_max[j]) + 2.0 * v * dt;
        (dq[j] > 1e-9 && q_max[j] - q[j] < reach) || (dq[j] < -1e-9 && q[j] - q_min[j] < reach)
    })
}

/// Regression (issue 8): a joint that a plant ran far past its limit, as the m16ib's joint 1
/// went to 6.3 rad (+pi limit) while a human circled the arm, is a plant that overshot, not an
/// impossible state: a status 4 brake on every step would freeze the arm. The joint is brought
/// back into its range, with no status 4, and the baseline (which keeps pushing out) is not
/// obeyed beyond that.
#[test]
fn a_joint_run_far_past_its_limit_is_brought_back_not_frozen() {
    let (robot, mut controller, mut inputs) = beside_a_far_human("m16ib", 0.2, 0.2);
    let dt = robot.sample_time();
    let (mut q, mut dq) = (robot.home(), JointVector::zeros());
    q[0] = 6.3;
    dq[0] = 0.5;
    let mut back_at = None;
    for k in 0..(20.0 / dt) as usize {
        let q1 = q[0];
        let status = push_joint_1_out(&robot, &mut controller, &mut inputs, (&mut q, &mut dq), dt);
        assert_ne!(status, Status::InvalidInput, "step {k} at q1 = {q1}");
        if back_at.is_none() && q[0] <= robot.q_max()[0] + 1e-9 {
            back_at = Some(k);
        }
        if back_at.is_some() {
            assert!(
                q[0] <= robot.q_max()[0] + 1e-9,
                "left again at step {k}: {}",
                q[0]
            );
        }
    }
    // 3.16 rad back at 1 rad/s: a few seconds.
    assert!(back_at.is_some_and(|k| k as f64 * dt < 5.0), "{back_at:?}");
}
