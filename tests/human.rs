//! Human model and scenarios against independent truths: the REFERENCE.md table written out by
//! hand, rigid-motion invariants, central finite differences, and the scenario specifications.

use std::f64::consts::PI;

use corobot_safety::geometry::Vec3;
use corobot_safety::human::{
    body10_capsules, body10_motion, disk_motion, ApproachParams, CapsuleMotion, EllipseParams,
    HumanDescription, HumanError, HumanPose, HumanPoseRate, RandomGoals, RandomGoalsParams,
    Scenario, ScenarioSpec, Trajectory,
};

/// `Rx(tilt) (0, 0, length)` written out as the rotation matrix times the vector.
fn rx_times_z(tilt: f64, length: f64) -> Vec3 {
    let (s, c) = tilt.sin_cos();
    // Rx = [[1, 0, 0], [0, c, -s], [0, s, c]]
    Vec3::new(0.0, -s * length, c * length)
}

fn assert_close(actual: &Vec3, expected: &Vec3, tol: f64, what: &str) {
    assert!(
        (actual - expected).norm() <= tol,
        "{what}: {actual:?} vs {expected:?}"
    );
}

fn endpoints(motions: &[CapsuleMotion; 10]) -> Vec<Vec3> {
    motions.iter().flat_map(|m| [m.a, m.b]).collect()
}

fn at_rest(x: f64, y: f64, yaw: f64, arm_reach: f64) -> HumanPose {
    HumanPose {
        x,
        y,
        yaw,
        arm_reach,
    }
}

#[test]
fn body10_description_follows_reference_table() {
    let h = HumanDescription::body10();
    assert_eq!(h.name, "body10");
    let radii = [0.30, 0.22, 0.07, 0.07, 0.07, 0.07, 0.10, 0.08, 0.10, 0.08];
    assert_eq!(h.capsules.len(), 10);
    for (spec, r) in h.capsules.iter().zip(radii) {
        assert_eq!(spec.radius, r, "{}", spec.part);
        assert_eq!(spec.min_distance, 0.2, "{}", spec.part);
    }
    assert_eq!(h.capsules[0].part, "head");
    assert_eq!(h.capsules[1].part, "trunk");
    assert!(h.capsules[2].part.contains("upper arm") && h.capsules[3].part.contains("forearm"));
    assert!(h.capsules[6].part.contains("thigh") && h.capsules[7].part.contains("calf"));
}

#[test]
fn body10_at_origin_matches_reference_table() {
    let m = body10_capsules(&HumanPose::default());
    assert_close(&m[0].a, &Vec3::new(0.0, 0.0, 1.5), 1e-15, "head a");
    assert_close(&m[0].b, &Vec3::new(0.0, 0.0, 1.5), 1e-15, "head b");
    assert_close(&m[1].a, &Vec3::new(0.0, 0.0, 0.80), 1e-15, "trunk a");
    assert_close(&m[1].b, &Vec3::new(0.0, 0.0, 1.15), 1e-15, "trunk b");
    let limbs = [
        ([0.0, -0.2, 1.2], PI - 0.3, 0.25),
        ([0.0, -0.3, 0.88], PI - 0.3, 0.23),
        ([0.0, 0.2, 1.2], PI + 0.3, 0.25),
        ([0.0, 0.3, 0.88], PI + 0.3, 0.23),
        ([0.0, -0.08, 0.65], PI - 0.2, 0.30),
        ([0.0, -0.16, 0.30], PI - 0.2, 0.27),
        ([0.0, 0.08, 0.65], PI + 0.2, 0.30),
        ([0.0, 0.16, 0.30], PI + 0.2, 0.27),
    ];
    for (i, (start, tilt, length)) in limbs.iter().enumerate() {
        let a = Vec3::new(start[0], start[1], start[2]);
        let b = a + rx_times_z(*tilt, *length);
        assert_close(&m[i + 2].a, &a, 1e-15, &format!("capsule {} a", i + 3));
        assert_close(&m[i + 2].b, &b, 1e-15, &format!("capsule {} b", i + 3));
    }
    // Limbs hang down and outwards.
    assert!(m[2].b.z < m[2].a.z && m[2].b.y < m[2].a.y);
    assert!(m[4].b.z < m[4].a.z && m[4].b.y > m[4].a.y);
    for cm in &m {
        assert_eq!(cm.va, Vec3::zeros());
        assert_eq!(cm.vb, Vec3::zeros());
    }
}

#[test]
fn yaw_quarter_turn_by_hand() {
    // Facing +y: body -y (right side) maps to world +x.
    let m = body10_capsules(&at_rest(1.0, 2.0, PI / 2.0, 0.0));
    assert_close(&m[2].a, &Vec3::new(1.2, 2.0, 1.2), 1e-12, "right shoulder");
    assert_close(&m[4].a, &Vec3::new(0.8, 2.0, 1.2), 1e-12, "left shoulder");
    assert_close(&m[0].a, &Vec3::new(1.0, 2.0, 1.5), 1e-12, "head");
}

#[test]
fn pose_is_rigid_motion() {
    for arm in [0.0, 0.37, 1.0] {
        let reference = endpoints(&body10_capsules(&at_rest(0.0, 0.0, 0.0, arm)));
        for (x, y, yaw) in [(1.3, -0.7, 0.4), (-2.0, 0.5, -2.9), (0.1, 3.0, 7.0)] {
            let moved = endpoints(&body10_capsules(&at_rest(x, y, yaw, arm)));
            for i in 0..reference.len() {
                assert!(
                    (moved[i].z - reference[i].z).abs() < 1e-12,
                    "height changes"
                );
                for j in 0..i {
                    let d0 = (reference[i] - reference[j]).norm();
                    let d1 = (moved[i] - moved[j]).norm();
                    assert!((d0 - d1).abs() < 1e-12, "distance {i}-{j}: {d0} vs {d1}");
                }
            }
        }
    }
}

#[test]
fn arm_reach_raises_a_continuous_arm_forward() {
    let shoulder = Vec3::new(0.0, -0.2, 1.2);
    let m = body10_capsules(&at_rest(0.0, 0.0, 0.0, 1.0));
    assert_close(&m[2].a, &shoulder, 1e-12, "shoulder");
    assert_close(
        &m[2].b,
        &(shoulder + Vec3::new(0.25, 0.0, 0.0)),
        1e-12,
        "elbow",
    );
    assert_close(
        &m[3].a,
        &(shoulder + Vec3::new(0.25, 0.0, 0.0)),
        1e-12,
        "forearm start",
    );
    assert_close(
        &m[3].b,
        &(shoulder + Vec3::new(0.48, 0.0, 0.0)),
        1e-12,
        "hand",
    );
    let rest = body10_capsules(&HumanPose::default());
    for r in [0.0, 0.2, 0.5, 0.8, 1.0] {
        let m = body10_capsules(&at_rest(0.0, 0.0, 0.0, r));
        assert!(
            ((m[2].b - m[2].a).norm() - 0.25).abs() < 1e-12,
            "upper arm length at {r}"
        );
        assert!(
            ((m[3].b - m[3].a).norm() - 0.23).abs() < 1e-12,
            "forearm length at {r}"
        );
        // Only the right arm moves.
        for i in (0..10).filter(|i| *i != 2 && *i != 3) {
            assert_eq!(m[i], rest[i]);
        }
        // The arm stays in the body's right shoulder plane y = -0.2 .. -0.3 and goes forward.
        assert!(m[3].b.x >= -1e-12);
    }
    // Monotone forward reach of the hand.
    let hand_x: Vec<f64> = (0..=10)
        .map(|k| {
            body10_capsules(&at_rest(0.0, 0.0, 0.0, k as f64 / 10.0))[3]
                .b
                .x
        })
        .collect();
    assert!(hand_x.windows(2).all(|w| w[1] > w[0]));
    // Clamping outside [0, 1].
    assert_eq!(
        body10_capsules(&at_rest(0.0, 0.0, 0.0, 1.5)),
        body10_capsules(&at_rest(0.0, 0.0, 0.0, 1.0))
    );
}

/// Central difference of every capsule endpoint along a scenario vs the analytic velocities,
/// and of the pose vs its rate.
fn check_rates(scenario: &Scenario, times: impl Iterator<Item = f64>, label: &str) -> usize {
    let h = 1e-7;
    let tol = 1e-6;
    let mut checked = 0;
    for t in times {
        let (pose, rate) = scenario.sample(t);
        let (p_plus, _) = scenario.sample(t + h);
        let (p_minus, _) = scenario.sample(t - h);
        let fd = |a: f64, b: f64| (a - b) / (2.0 * h);
        let pose_fd = [
            fd(p_plus.x, p_minus.x),
            fd(p_plus.y, p_minus.y),
            fd(p_plus.yaw, p_minus.yaw),
            fd(p_plus.arm_reach, p_minus.arm_reach),
        ];
        let pose_rate = [rate.x, rate.y, rate.yaw, rate.arm_reach];
        for k in 0..4 {
            assert!(
                (pose_fd[k] - pose_rate[k]).abs() < tol,
                "{label} t={t} pose field {k}: fd {} vs {}",
                pose_fd[k],
                pose_rate[k]
            );
        }
        let motion = body10_motion(&pose, &rate);
        let plus = body10_capsules(&p_plus);
        let minus = body10_capsules(&p_minus);
        for i in 0..10 {
            let va = (plus[i].a - minus[i].a) / (2.0 * h);
            let vb = (plus[i].b - minus[i].b) / (2.0 * h);
            assert!(
                (va - motion[i].va).norm() < tol,
                "{label} t={t} capsule {i} va: {va:?} vs {:?}",
                motion[i].va
            );
            assert!(
                (vb - motion[i].vb).norm() < tol,
                "{label} t={t} capsule {i} vb: {vb:?} vs {:?}",
                motion[i].vb
            );
        }
        checked += 1;
    }
    checked
}

#[test]
fn velocities_match_finite_differences_on_every_scenario() {
    let grid = |t0: f64, t1: f64, n: usize| {
        (0..n).map(move |k| t0 + (t1 - t0) * k as f64 / n as f64 + 0.000_123)
    };
    let approach = Scenario::approach();
    let n = check_rates(&approach, grid(-1.0, 15.0, 1600), "approach");
    let n = n + check_rates(&Scenario::ellipse(), grid(0.0, 40.0, 400), "ellipse");
    let n = n + check_rates(
        &Scenario::planar_crossing(),
        grid(0.0, 20.0, 200),
        "planar crossing",
    );
    let n = n + check_rates(
        &Scenario::random_goals(42),
        grid(-1.0, 120.0, 2400),
        "random goals",
    );
    let trajectory = Trajectory::from_csv("time,x,y,yaw,arm_reach\n0,0,0,0,0\n1,1,0.5,0.5,0.5\n2,1.5,-0.5,-0.3,1\n3,1.5,-0.5,-0.3,0\n").unwrap();
    // Away from the knots, where the interpolant is smooth.
    let replay_times = grid(-0.5, 3.5, 400).filter(|t| (t - t.round()).abs() > 1e-3);
    let n = n + check_rates(&Scenario::Replay(trajectory), replay_times, "replay");
    // A rotating, translating, reaching body through the raw motion function too.
    let pose = at_rest(0.3, -0.2, 0.7, 0.4);
    let rate = HumanPoseRate {
        x: 0.5,
        y: -1.1,
        yaw: 1.3,
        arm_reach: 0.9,
    };
    let h = 1e-7;
    let shift = |s: f64| {
        at_rest(
            pose.x + s * rate.x,
            pose.y + s * rate.y,
            pose.yaw + s * rate.yaw,
            pose.arm_reach + s * rate.arm_reach,
        )
    };
    let (plus, minus, motion) = (
        body10_capsules(&shift(h)),
        body10_capsules(&shift(-h)),
        body10_motion(&pose, &rate),
    );
    for i in 0..10 {
        assert!(((plus[i].b - minus[i].b) / (2.0 * h) - motion[i].vb).norm() < 1e-6);
        assert!(((plus[i].a - minus[i].a) / (2.0 * h) - motion[i].va).norm() < 1e-6);
    }
    assert!(n > 4000);
}

#[test]
fn ellipse_is_the_authors_recorded_run() {
    let s = Scenario::ellipse();
    for k in [0_u32, 1, 17, 250, 543] {
        let (pose, _) = s.sample(k as f64 / 20.0);
        let kf = k as f64;
        assert!((pose.x - 2.0 * (0.02 * kf).cos()).abs() < 1e-12);
        assert!((pose.y - (0.02 * kf).sin()).abs() < 1e-12);
        assert_eq!((pose.yaw, pose.arm_reach), (0.0, 0.0));
    }
}

#[test]
fn planar_crossing_enters_and_leaves_the_planar_workspace() {
    let s = Scenario::planar_crossing();
    let reach = 0.32 + 0.215;
    let distances: Vec<f64> = (0..2000)
        .map(|k| {
            let (p, _) = s.sample(k as f64 * 0.01);
            (p.x + 0.3).hypot(p.y + 0.3)
        })
        .collect();
    assert!(distances.iter().any(|d| *d < reach - 0.1), "never enters");
    assert!(distances.iter().any(|d| *d > reach + 0.1), "never leaves");
}

fn planar_distance(pose: &HumanPose, target: [f64; 2]) -> f64 {
    (pose.x - target[0]).hypot(pose.y - target[1])
}

#[test]
fn approach_walks_at_iso_speed_stops_at_arms_length_reaches_and_leaves() {
    let params = ApproachParams::default();
    let s = Scenario::approach();
    let Scenario::Approach(approach) = &s else {
        panic!("approach")
    };
    let ends = approach.phase_ends();
    let dt = 1e-3;
    let mut peak_in = 0.0_f64;
    let mut peak_out = 0.0_f64;
    let mut k = 0;
    while (k as f64) * dt < ends[5] + 2.0 {
        let t = k as f64 * dt;
        let (pose, rate) = s.sample(t);
        let speed = rate.planar_speed();
        assert!(speed <= 1.6 + 1e-12, "t={t} speed {speed}");
        if t < ends[0] {
            peak_in = peak_in.max(speed);
            // Facing the target, moving towards it.
            let to_target = [params.target[0] - pose.x, params.target[1] - pose.y];
            let facing = (pose.yaw.cos() * to_target[0] + pose.yaw.sin() * to_target[1])
                / planar_distance(&pose, params.target);
            assert!((facing - 1.0).abs() < 1e-12);
            assert!(rate.x * to_target[0] + rate.y * to_target[1] >= 0.0);
        } else if t < ends[3] {
            assert!(
                (planar_distance(&pose, params.target) - 0.9).abs() < 1e-12,
                "t={t} not at arm's length"
            );
            assert_eq!(speed, 0.0);
        } else if t >= ends[4] {
            peak_out = peak_out.max(speed);
        }
        k += 1;
    }
    assert!((peak_in - 1.6).abs() < 1e-9, "peak in {peak_in}");
    assert!((peak_out - 1.6).abs() < 1e-9, "peak out {peak_out}");
    // Starts 3 m out on +x, ends 3 m out, facing away.
    let (start, _) = s.sample(-1.0);
    assert!((start.x - 3.0).abs() < 1e-12 && start.y.abs() < 1e-12);
    let (end, end_rate) = s.sample(ends[5] + 10.0);
    assert!((planar_distance(&end, params.target) - 3.0).abs() < 1e-12);
    assert!((end.yaw.cos() - 1.0).abs() < 1e-12 && end_rate == HumanPoseRate::ZERO);

    // The hand enters: fully raised during the hold, 0.48 m forward of a shoulder 0.2 m to the
    // right of a body 0.9 m from the target.
    let hand = |t: f64| {
        let (pose, _) = s.sample(t);
        let m = body10_capsules(&pose);
        (m[3].b, pose.arm_reach)
    };
    let (hold_hand, reach) = hand(0.5 * (ends[1] + ends[2]));
    assert_eq!(reach, 1.0);
    let expected = (0.9_f64 - 0.48).hypot(0.2);
    assert!((hold_hand.x.hypot(hold_hand.y) - expected).abs() < 1e-12);
    assert!((hold_hand.z - 1.2).abs() < 1e-12);
    // ... and leaves: hanging again before the turn, far after leaving.
    let (lowered_hand, reach) = hand(ends[3] + 1e-9);
    assert!(reach < 1e-9);
    assert!(lowered_hand.x.hypot(lowered_hand.y) > 0.8);
    let (gone_hand, _) = hand(ends[5] + 1.0);
    assert!(gone_hand.x.hypot(gone_hand.y) > 2.5);
}

#[test]
fn random_goals_are_deterministic_bounded_and_seed_dependent() {
    let a = RandomGoals::new(7, 300.0);
    let b = RandomGoals::new(7, 300.0);
    let c = RandomGoals::new(8, 300.0);
    assert_eq!(a, b);
    let params = RandomGoalsParams::default();
    let goals: Vec<[f64; 2]> = a.goals().collect();
    assert!(goals.len() > 20, "only {} goals in 300 s", goals.len());
    for g in &goals {
        let r = g[0].hypot(g[1]);
        assert!(
            r >= params.inner_radius - 1e-9 && r <= params.outer_radius + 1e-9,
            "goal radius {r}"
        );
    }
    assert!(a.end_time() >= 300.0);
    // The walk starts on the outer circle: it enters the goal region, never appears in it.
    let start = Scenario::RandomGoals(a.clone()).sample(0.0).0;
    assert!((start.x.hypot(start.y) - params.outer_radius).abs() < 1e-9);
    let (sa, sb, sc) = (
        Scenario::RandomGoals(a),
        Scenario::RandomGoals(b),
        Scenario::RandomGoals(c),
    );
    let mut differs = false;
    let mut max_speed = 0.0_f64;
    let mut reached = false;
    for k in 0..30_000 {
        let t = k as f64 * 0.01;
        let (pa, ra) = sa.sample(t);
        assert_eq!((pa, ra), sb.sample(t));
        differs |= sc.sample(t).0 != pa;
        max_speed = max_speed.max(ra.planar_speed());
        reached |= pa.arm_reach > 0.99;
        assert!((0.0..=1.0).contains(&pa.arm_reach));
    }
    assert!(differs, "seeds 7 and 8 move the same");
    assert!(max_speed <= 1.6 + 1e-12, "max speed {max_speed}");
    assert!(max_speed > 1.5, "never walks briskly: {max_speed}");
    assert!(reached, "never reaches near the centre");
    // Each goal is visited: the pose passes through it at rest.
    let (end, rate) = sa.sample(1e6);
    assert_eq!(rate, HumanPoseRate::ZERO);
    let last = goals.last().unwrap();
    assert!((end.x - last[0]).abs() < 1e-9 && (end.y - last[1]).abs() < 1e-9);
}

#[test]
fn replay_interpolates_and_round_trips() {
    let text = "# recorded run\ntime, x, y, yaw\n0.0, 1.0, 2.0, 0.0\n\n0.5, 2.0, 1.0, 1.0\n1.5, 2.0, 1.0, 3.1\n2.0, 2.0, 1.0, -3.1\n";
    let trajectory = Trajectory::from_csv(text).unwrap();
    assert_eq!(trajectory.samples().len(), 4);
    // Yaw crossing +-pi is unwrapped the short way.
    assert!((trajectory.samples()[3].pose.yaw - (-3.1 + 2.0 * PI)).abs() < 1e-12);
    let s = Scenario::Replay(trajectory.clone());
    let (p, r) = s.sample(0.25);
    assert_eq!((p.x, p.y, p.yaw, p.arm_reach), (1.5, 1.5, 0.5, 0.0));
    assert_eq!((r.x, r.y, r.yaw, r.arm_reach), (2.0, -2.0, 2.0, 0.0));
    let (p, r) = s.sample(-3.0);
    assert_eq!(((p.x, p.y), r), ((1.0, 2.0), HumanPoseRate::ZERO));
    let (p, r) = s.sample(9.0);
    assert_eq!(((p.x, p.y), r), ((2.0, 1.0), HumanPoseRate::ZERO));
    // Round trip through to_csv, including a reordered header with arm_reach.
    let back = Trajectory::from_csv(&trajectory.to_csv()).unwrap();
    assert_eq!(back, trajectory);
    let odd =
        Trajectory::from_csv("arm_reach,yaw,time,y,x\n0.25,0.1,0,5,4\n0.75,0.2,1,6,3\n").unwrap();
    assert_eq!(
        odd.samples()[1].pose,
        HumanPose {
            x: 3.0,
            y: 6.0,
            yaw: 0.2,
            arm_reach: 0.75
        }
    );
    assert_eq!(Trajectory::from_csv(&odd.to_csv()).unwrap(), odd);
}

#[test]
fn replay_errors_name_the_line_and_the_problem() {
    let cases: [(&str, &str); 9] = [
        ("time,x,y,yaw\n0,0,0,0\n1,0,0,0\n1,1,1,1\n", "line 4"),
        ("time,x,y,yaw\n0,0,0,0\n1,NaN,0,0\n", "line 3"),
        ("time,x,y\n0,0,0\n", "line 1"),
        ("time,x,y,yaw\n0,0,0\n", "line 2"),
        ("time,x,y,yaw\n\n0,0,zero,0\n", "line 3"),
        ("time,x,y,yaw,arm_rech\n0,0,0,0,1\n", "line 1"),
        ("time,x,y,yaw,arm_reach\n0,0,0,0,1.5\n", "line 2"),
        ("time,x,x,yaw\n0,0,0,0\n", "line 1"),
        ("time,x,y,yaw\n0,0,0,0\n0.5,0,inf,0\n", "line 3"),
    ];
    for (text, line) in cases {
        let err = Trajectory::from_csv(text).unwrap_err();
        let message = err.to_string();
        assert!(message.contains(line), "`{message}` lacks `{line}`");
    }
    assert!(matches!(
        Trajectory::from_csv("time,x,y,yaw\n0,0,0,0\n1,0,0,0\n1,1,1,1\n"),
        Err(HumanError::NonMonotonicTime { line: 4, .. })
    ));
    assert!(matches!(
        Trajectory::from_csv("time,x,y,yaw\n0,0,0,0\n1,NaN,0,0\n"),
        Err(HumanError::NonFinite {
            line: 3,
            column: "x",
            ..
        })
    ));
    assert!(matches!(
        Trajectory::from_csv("time,x,y\n0,0,0\n"),
        Err(HumanError::MissingColumn { column: "yaw", .. })
    ));
    assert!(matches!(
        Trajectory::from_csv("time,x,y,yaw\n0,0,0\n"),
        Err(HumanError::FieldCount {
            line: 2,
            expected: 4,
            found: 3
        })
    ));
    assert!(matches!(
        Trajectory::from_csv("time,x,y,yaw,arm_rech\n"),
        Err(HumanError::UnknownColumn { .. })
    ));
    assert!(matches!(
        Trajectory::from_csv("\n# nothing\n"),
        Err(HumanError::EmptyCsv)
    ));
    assert!(matches!(
        Trajectory::from_csv("time,x,y,yaw\n"),
        Err(HumanError::NoSamples)
    ));
    assert!(
        Trajectory::from_csv("time,x,y,yaw\n0,0,0,0\n1,0,0,0\n1,1,1,1\n")
            .unwrap_err()
            .to_string()
            .contains("does not increase")
    );
}

#[test]
fn disk_model_and_motion() {
    let d = HumanDescription::disk(0.1, 0.07);
    assert_eq!(d.name, "disk");
    assert_eq!(d.capsules.len(), 1);
    assert_eq!(
        (d.capsules[0].radius, d.capsules[0].min_distance),
        (0.1, 0.07)
    );
    let default = HumanDescription::disk_default();
    assert!(default.capsules[0].radius > 0.0 && default.capsules[0].min_distance > 0.0);
    let m = disk_motion(0.4, -0.2, 1.0, 2.0);
    assert_eq!(
        (m.a, m.b),
        (Vec3::new(0.4, -0.2, 0.0), Vec3::new(0.4, -0.2, 0.0))
    );
    assert_eq!(
        (m.va, m.vb),
        (Vec3::new(1.0, 2.0, 0.0), Vec3::new(1.0, 2.0, 0.0))
    );
    assert_eq!(m.capsule(0.1).radius, 0.1);
}

#[test]
fn translation_moves_every_scenario_rigidly() {
    let offset = [-0.3, -0.3];
    let trajectory = Trajectory::from_csv("time,x,y,yaw\n0,0,0,0\n1,1,1,1\n").unwrap();
    let scenarios = [
        Scenario::ellipse(),
        Scenario::approach(),
        Scenario::random_goals(3),
        Scenario::Replay(trajectory),
    ];
    for s in scenarios {
        let moved = s.clone().translated(offset);
        for k in 0..200 {
            let t = k as f64 * 0.1 - 1.0;
            let ((p, r), (q, rq)) = (s.sample(t), moved.sample(t));
            assert!((q.x - p.x - offset[0]).abs() < 1e-12 && (q.y - p.y - offset[1]).abs() < 1e-12);
            assert_eq!((q.yaw, q.arm_reach), (p.yaw, p.arm_reach));
            assert_eq!(r, rq);
        }
    }
}

#[test]
fn scenario_spec_serializes_and_validates() {
    let specs = [
        ScenarioSpec::Ellipse(EllipseParams::default()),
        ScenarioSpec::Approach(ApproachParams::default()),
        ScenarioSpec::RandomGoals {
            params: RandomGoalsParams::default(),
            seed: 11,
            horizon_s: 60.0,
        },
        ScenarioSpec::ReplayCsv("time,x,y,yaw\n0,0,0,0\n1,1,1,1\n".to_string()),
    ];
    for spec in specs {
        let json = serde_json::to_string(&spec).unwrap();
        let back: ScenarioSpec = serde_json::from_str(&json).unwrap();
        assert_eq!(back, spec);
        let (a, b) = (spec.build().unwrap(), back.build().unwrap());
        assert_eq!(a.sample(0.7), b.sample(0.7));
    }
    assert_eq!(
        ScenarioSpec::Approach(ApproachParams::default())
            .build()
            .unwrap(),
        Scenario::approach()
    );
    for (bad, named) in [
        (
            ApproachParams {
                walk_speed: 0.0,
                ..ApproachParams::default()
            },
            "walk_speed",
        ),
        (
            ApproachParams {
                stop_distance: 4.0,
                ..ApproachParams::default()
            },
            "start_distance",
        ),
    ] {
        assert!(matches!(
            ScenarioSpec::Approach(bad).build(),
            Err(HumanError::InvalidParameter { name, .. }) if name == named
        ));
    }
    let bad = RandomGoalsParams {
        inner_radius: 3.0,
        ..RandomGoalsParams::default()
    };
    assert!(RandomGoals::with_params(bad, 1, 10.0).is_err());
    let (p, r) = Scenario::ellipse().sample(f64::NAN);
    assert!(p.x.is_nan() && r.x.is_nan());
}

/// Regression: straight legs between random goals used to cut through the inner circle, where
/// the robot's base stands, so no controller could keep its distance.
#[test]
fn random_goal_walks_stay_out_of_the_inner_circle() {
    use corobot_safety::human::{RandomGoals, RandomGoalsParams};
    let params = RandomGoalsParams {
        inner_radius: 0.9,
        ..RandomGoalsParams::default()
    };
    for seed in 0..20 {
        let walk = RandomGoals::with_params(params, seed, 300.0).unwrap();
        let scenario = corobot_safety::human::Scenario::RandomGoals(walk);
        for k in 0..6000 {
            let (pose, _) = scenario.sample(k as f64 * 0.05);
            let r = (pose.x - params.center[0]).hypot(pose.y - params.center[1]);
            assert!(
                r >= params.inner_radius - 1e-9,
                "seed {seed}: at {r} m from the centre at step {k}"
            );
        }
    }
}
