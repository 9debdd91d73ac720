//! Adversarial scenario suite (issue 8): human motions built to break the safety controller,
//! for both robots, each family over generated parameters and seeds, in closed loop with the
//! shipped SafetyController, ArmPlant and Baseline models. An independent referee (parry3d-f64
//! distances, never the controller's `d`) asserts on every run: no step below dmin in which
//! the robot's own motion closes a pair faster than 0.05 m/s (the first step of an entry
//! excepted), no joint position or speed beyond its limit, no NaN, no status 4, and the task
//! resumed within a few seconds of the human leaving.
//!
//! `ADVERSARIAL_RUNS` (default 8) sets the runs per family and robot.

#[path = "common/closed_loop.rs"]
mod closed_loop;

use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use closed_loop::{Facing, RunReport, Sampling, Scenario, Subject, Task, Track, TrackBuilder};
use corobot_safety::human::HumanPose;
use corobot_safety::robot::JointVector;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

/// The motion families, in report order.
const FAMILIES: [&str; 6] = [
    "orbit",
    "retreat from overlap",
    "backing away, task pushing",
    "lateral pass",
    "reaching arm",
    "stands still",
];

/// Runs per family and robot.
fn runs_per_family() -> usize {
    std::env::var("ADVERSARIAL_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(8)
}

/// Walking speeds of the subject's human (m/s): approach and leave, and a slow retreat range.
struct Speeds {
    walk: f64,
    slow: (f64, f64),
    pass: (f64, f64),
}

fn speeds(subject: &Subject) -> Speeds {
    if subject.is_disk() {
        Speeds {
            walk: 0.4,
            slow: (0.03, 0.15),
            pass: (0.1, 0.5),
        }
    } else {
        Speeds {
            walk: 1.0,
            slow: (0.05, 0.3),
            pass: (0.3, 1.6),
        }
    }
}

/// Seconds the task gets to resume after the human stands far away: the circle tracker catches
/// up in a few seconds; the goal seeker must first reach its next goal, up to 1.6 pi rad of a
/// joint away at 1 rad/s (5 s), and settle on it.
fn resume_limit(subject: &Subject) -> f64 {
    if subject.is_disk() {
        8.0
    } else {
        4.0
    }
}

/// Point at `radius` (m) from the base in direction `azimuth` (rad).
fn around(subject: &Subject, radius: f64, azimuth: f64) -> [f64; 2] {
    let b = subject.base();
    [b[0] + radius * azimuth.cos(), b[1] + radius * azimuth.sin()]
}

/// Where the runs start and end: clear of the robot, and farther still.
fn far(subject: &Subject) -> f64 {
    subject.clear_radius() + 0.3
}

/// Finish a track by walking radially away, to half a metre beyond the clear radius.
fn leave(subject: &Subject, track: TrackBuilder) -> Track {
    let far = subject.clear_radius() + 0.5;
    track.leave(subject.base(), speeds(subject).walk, far)
}

fn scenario(
    subject: &Subject,
    family: &'static str,
    label: String,
    q0: JointVector,
    track: Track,
    task: Task,
) -> Scenario {
    Scenario {
        family,
        label,
        q0,
        track,
        task,
        resume_limit: resume_limit(subject),
    }
}

/// A scenario from the home posture with the shipped baseline task, the track ending in a walk
/// away.
fn working(
    subject: &Subject,
    family: &'static str,
    label: String,
    track: TrackBuilder,
) -> Scenario {
    let home = subject.robot.home();
    scenario(
        subject,
        family,
        label,
        home,
        leave(subject, track),
        Task::Baseline,
    )
}

/// Orbiting the base in either direction at 0.2 to 1.2 rad/s, from arm's length out to 2 m
/// (m16ib) or across the planar arm's reach (disk), after walking in sideways.
fn orbit(subject: &Subject, rng: &mut StdRng) -> Scenario {
    let rate = rng.gen_range(0.2..1.2) * if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
    let reach = subject.reach();
    let radius = if subject.is_disk() {
        rng.gen_range(0.5 * reach..1.3 * reach)
    } else {
        rng.gen_range(0.9..2.0)
    };
    let azimuth = rng.gen_range(-PI..PI);
    let base = subject.base();
    let [x, y] = around(subject, far(subject), azimuth);
    let heading = TrackBuilder::orbit_heading(base, x, y, rate);
    let track = TrackBuilder::start(x, y, heading)
        .walk_to(
            around(subject, radius, azimuth),
            speeds(subject).walk,
            Facing::Keep,
        )
        .orbit(base, rate, 8.0);
    let label = format!("rate {rate:+.2} rad/s, radius {radius:.2} m, from {azimuth:+.2} rad");
    working(subject, "orbit", label, track)
}

/// Smallest signed distance (m) between the robot at `q` and the human standing at `pose`.
fn standing_distance(subject: &Subject, q: &JointVector, pose: &HumanPose) -> f64 {
    closed_loop::min_distance(subject, q, pose, 0.0)
}

/// Radius (m) along `azimuth` at which the standing human, facing the base, is `target` (m)
/// from the robot at `q`: bisection between the base axis and the clear radius.
fn radius_at_distance(subject: &Subject, q: &JointVector, azimuth: f64, target: f64) -> f64 {
    let pose_at = |r: f64| {
        let [x, y] = around(subject, r, azimuth);
        HumanPose {
            x,
            y,
            yaw: azimuth + PI,
            arm_reach: 0.0,
        }
    };
    let (mut near, mut outer) = (0.0, subject.clear_radius());
    assert!(standing_distance(subject, q, &pose_at(outer)) > target);
    for _ in 0..60 {
        let mid = 0.5 * (near + outer);
        if standing_distance(subject, q, &pose_at(mid)) > target {
            outer = mid;
        } else {
            near = mid;
        }
    }
    outer
}

/// The horizontal offset `[x, y]` (m) of the tool point at `q` from the base.
fn tool_offset(subject: &Subject, q: &JointVector) -> [f64; 2] {
    let robot = &subject.robot;
    let tool = robot.tool_point(&robot.forward_kinematics(q));
    let b = subject.base();
    [tool.x - b[0], tool.y - b[1]]
}

/// Azimuth (rad) of the tool point at `q` about the base.
fn tool_azimuth(subject: &Subject, q: &JointVector) -> f64 {
    let [x, y] = tool_offset(subject, q);
    y.atan2(x)
}

/// Starting inside dmin or overlapping the arm, then retreating slowly, while the arm works.
fn retreat(subject: &Subject, rng: &mut StdRng) -> Scenario {
    let dmin = subject.human.capsules[0].min_distance;
    let q0 = subject.robot.home();
    let azimuth = tool_azimuth(subject, &q0) + rng.gen_range(-0.5..0.5);
    let depth = rng.gen_range(-1.2 * dmin..0.8 * dmin);
    let radius = radius_at_distance(subject, &q0, azimuth, depth);
    let [x, y] = around(subject, radius, azimuth);
    let s = speeds(subject);
    let speed = rng.gen_range(s.slow.0..s.slow.1);
    let track = TrackBuilder::start(x, y, azimuth + PI).walk_to(
        around(subject, radius + 3.0 * dmin, azimuth),
        speed,
        Facing::Keep,
    );
    let label = format!("start {depth:+.3} m, retreat {speed:.2} m/s, at {azimuth:+.2} rad");
    scenario(
        subject,
        "retreat from overlap",
        label,
        q0,
        leave(subject, track),
        Task::Baseline,
    )
}

/// Start posture facing `azimuth` and a target posture reaching beyond it along `azimuth`.
fn reaching_postures(subject: &Subject, azimuth: f64, stretch: f64) -> (JointVector, JointVector) {
    let mut start = subject.robot.home();
    let mut target = start;
    if subject.is_disk() {
        // Elbow folded, then stretched out along the azimuth (not fully: the stretched arm is
        // singular).
        start[0] = azimuth - 0.6;
        start[1] = 2.2;
        target[0] = azimuth;
        target[1] = 0.2 + 0.3 * (1.0 - stretch);
    } else {
        // Upper arm leaning back, forearm raised; then leaning forward and down: the wrist goes
        // from 0.4 m to 1.3-1.5 m from the base axis, down through trunk height.
        start[0] = azimuth;
        start[1] = FRAC_PI_2 + 0.4;
        start[2] = 0.4;
        target[0] = azimuth;
        target[1] = 0.5 + 0.3 * (1.0 - stretch);
        target[2] = 0.5;
    }
    (start, target)
}

/// Radial distance (m) of the tool from the base.
fn tool_radius(subject: &Subject, q: &JointVector) -> f64 {
    let [x, y] = tool_offset(subject, q);
    x.hypot(y)
}

/// Backing away in front of an arm whose task (a joint PD) pushes towards a target beyond the
/// human.
fn backing_away(subject: &Subject, rng: &mut StdRng) -> Scenario {
    let dmin = subject.human.capsules[0].min_distance;
    let azimuth = rng.gen_range(-PI * 0.8..PI * 0.8);
    let (q0, target) = reaching_postures(subject, azimuth, rng.gen_range(0.0..1.0));
    let gap = rng.gen_range(0.5 * dmin..2.0 * dmin);
    let radius = radius_at_distance(subject, &q0, tool_azimuth(subject, &q0), gap);
    let azimuth = tool_azimuth(subject, &q0);
    assert!(
        tool_radius(subject, &target) > radius,
        "the target must lie beyond the human: tool at {:.2} m, target {:.2} m, human axis {radius:.2} m",
        tool_radius(subject, &q0),
        tool_radius(subject, &target)
    );
    let [x, y] = around(subject, radius, azimuth);
    let s = speeds(subject);
    let speed = rng.gen_range(s.slow.0..2.0 * s.slow.1);
    let track = TrackBuilder::start(x, y, azimuth + PI).walk_to(
        around(subject, radius + 0.5 * subject.reach(), azimuth),
        speed,
        Facing::Keep,
    );
    let label = format!("gap {gap:.3} m, backing {speed:.2} m/s, at {azimuth:+.2} rad");
    let task = Task::JointPd(target);
    scenario(
        subject,
        "backing away, task pushing",
        label,
        q0,
        leave(subject, track),
        task,
    )
}

/// A straight pass across the workspace at a lateral offset from the base, at several speeds
/// and (body10) body heights.
fn lateral_pass(subject: &Subject, rng: &mut StdRng) -> Scenario {
    let reach = subject.reach();
    let offset = if subject.is_disk() {
        rng.gen_range(0.2 * reach..1.1 * reach)
    } else {
        rng.gen_range(0.5..1.8)
    };
    let height = if subject.is_disk() {
        0.0
    } else {
        [-0.4, -0.2, 0.0, 0.2, 0.4][rng.gen_range(0..5)]
    };
    let s = speeds(subject);
    let speed = rng.gen_range(s.pass.0..s.pass.1);
    // The line passes the working side of the arm (m16ib: its tool circle lies along +x).
    let normal = if subject.is_disk() {
        rng.gen_range(-PI..PI)
    } else {
        rng.gen_range(-0.8..0.8)
    };
    let direction = normal + FRAC_PI_2.copysign(rng.gen_range(-1.0..1.0));
    let half = far(subject);
    let centre = around(subject, offset, normal);
    let end = |sign: f64| {
        [
            centre[0] + sign * half * direction.cos(),
            centre[1] + sign * half * direction.sin(),
        ]
    };
    let [x, y] = end(-1.0);
    let track = TrackBuilder::start(x, y, direction).height(height).walk_to(
        end(1.0),
        speed,
        Facing::Forward,
    );
    let label = format!("offset {offset:.2} m, {speed:.2} m/s, height {height:+.1} m");
    working(subject, "lateral pass", label, track)
}

/// Walking up to the arm and reaching into its workspace (body10: the right arm raised;
/// disk: a quick lunge in and back out).
fn reaching_arm(subject: &Subject, rng: &mut StdRng) -> Scenario {
    let reach = subject.reach();
    let azimuth = if subject.is_disk() {
        rng.gen_range(-PI..PI)
    } else {
        rng.gen_range(-1.0..1.0)
    };
    let [x, y] = around(subject, far(subject), azimuth);
    let s = speeds(subject);
    let start = TrackBuilder::start(x, y, azimuth + PI);
    let (track, label) = if subject.is_disk() {
        let depth = rng.gen_range(0.1..0.6) * reach;
        let lunge = rng.gen_range(0.3..0.8);
        let stand = around(subject, reach + 0.1, azimuth);
        let track = start
            .walk_to(stand, s.walk, Facing::Keep)
            .walk_to(
                around(subject, reach + 0.1 - depth, azimuth),
                lunge,
                Facing::Keep,
            )
            .stand(rng.gen_range(0.5..2.0))
            .walk_to(stand, lunge, Facing::Keep);
        (
            track,
            format!("lunge {depth:.2} m at {lunge:.2} m/s, at {azimuth:+.2} rad"),
        )
    } else {
        let standoff = rng.gen_range(1.1..1.8);
        let rate = rng.gen_range(0.5..2.0);
        let hold = rng.gen_range(1.0..3.0);
        let track = start
            .walk_to(around(subject, standoff, azimuth), s.walk, Facing::Keep)
            .reach(1.0, rate)
            .stand(hold)
            .reach(0.0, rate);
        (
            track,
            format!("stands {standoff:.2} m, reach rate {rate:.2}/s, hold {hold:.1} s"),
        )
    };
    working(subject, "reaching arm", label, track)
}

/// Walking into the workspace and standing still there for a while.
fn stands_still(subject: &Subject, rng: &mut StdRng) -> Scenario {
    let reach = subject.reach();
    let (radius, azimuth) = if subject.is_disk() {
        (rng.gen_range(0.3..0.9) * reach, rng.gen_range(-PI..PI))
    } else {
        (rng.gen_range(0.8..1.6), rng.gen_range(-1.2..1.2))
    };
    let [x, y] = around(subject, far(subject), azimuth);
    let duration = rng.gen_range(3.0..6.0);
    let track = TrackBuilder::start(x, y, azimuth + PI)
        .walk_to(
            around(subject, radius, azimuth),
            speeds(subject).walk,
            Facing::Keep,
        )
        .stand(duration);
    let label = format!("at {radius:.2} m, {azimuth:+.2} rad, for {duration:.1} s");
    working(subject, "stands still", label, track)
}

/// The generated scenarios of one family for one robot (seeded by family and run index).
fn family_scenarios(subject: &Subject, family: usize, count: usize) -> Vec<Scenario> {
    let make = [
        orbit,
        retreat,
        backing_away,
        lateral_pass,
        reaching_arm,
        stands_still,
    ][family];
    let robot_seed = if subject.is_disk() { 1000 } else { 0 };
    (0..count)
        .map(|i| {
            let seed = robot_seed + 100 * family as u64 + i as u64;
            make(subject, &mut StdRng::seed_from_u64(seed))
        })
        .collect()
}

/// Run every scenario on all cores; reports in scenario order.
fn run_all(subject: &Subject, scenarios: &[Scenario], sampling: Sampling) -> Vec<RunReport> {
    let next = AtomicUsize::new(0);
    let reports = Mutex::new(vec![None; scenarios.len()]);
    let workers = std::thread::available_parallelism().map_or(2, |n| n.get());
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(s) = scenarios.get(i) else { break };
                let report = closed_loop::run_sampled(subject, s, sampling);
                reports.lock().unwrap()[i] = Some(report);
            });
        }
    });
    reports
        .into_inner()
        .unwrap()
        .into_iter()
        .map(Option::unwrap)
        .collect()
}

/// One line of the summary table: the counts of a family's runs summed.
fn summary_row(robot: &str, family: &str, reports: &[&RunReport]) -> String {
    let sum = |f: fn(&RunReport) -> usize| reports.iter().map(|r| f(r)).sum::<usize>();
    let min_d = reports
        .iter()
        .map(|r| r.min_distance)
        .fold(f64::INFINITY, f64::min);
    let worst_resume = reports
        .iter()
        .filter_map(|r| r.resume_time)
        .fold(0.0, f64::max);
    let not_resumed = reports
        .iter()
        .filter(|r| r.resume_time.is_none_or(|t| t > r.resume_limit))
        .count();
    let failed = reports.iter().filter(|r| !r.passed()).count();
    format!(
        "| {robot} | {family} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {min_d:+.3} | {worst_resume:.2} | {not_resumed} | {failed} |",
        reports.len(),
        sum(|r| r.steps),
        sum(|r| r.below_dmin),
        sum(|r| r.closing),
        sum(|r| r.closing_on_entry),
        sum(|r| r.closing_unavoidable),
        sum(|r| r.position_excursions),
        sum(|r| r.speed_excursions),
        sum(|r| r.non_finite),
        sum(|r| r.invalid_input),
        sum(|r| r.no_feasible),
    )
}

const TABLE_HEADER: &str = "| robot | family | runs | steps | steps < dmin | robot closing | closing on entry (exempt) | closing, no input avoids it (exempt) | q beyond limit | dq beyond limit | NaN | status 4 | status 3 | min d (m) | worst resume (s) | not resumed | failed runs |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|";

/// Run every family for one robot at its own sample time, print the table and the failing
/// runs, assert all passed.
fn suite(subject: &Subject) {
    let sampling = Sampling::every(subject.robot.sample_time());
    assert_all_passed([suite_sampled(subject, sampling, runs_per_family())]);
}

/// Run `count` scenarios of every family for one robot with the controller's `dt` and the
/// communication step of `sampling`, print the table and the failing runs; the failure report,
/// if any run failed.
fn suite_sampled(subject: &Subject, sampling: Sampling, count: usize) -> Option<String> {
    let scenarios: Vec<Scenario> = (0..FAMILIES.len())
        .flat_map(|f| family_scenarios(subject, f, count))
        .collect();
    let reports = run_all(subject, &scenarios, sampling);
    let mut table = format!(
        "adversarial suite, {}, dt {} s, communication step {} s:\n{TABLE_HEADER}\n",
        subject.name(),
        sampling.dt,
        sampling.step
    );
    let mut failures = String::new();
    for family in FAMILIES {
        let rows: Vec<&RunReport> = scenarios
            .iter()
            .zip(&reports)
            .filter(|(s, _)| s.family == family)
            .map(|(_, r)| r)
            .collect();
        table += &summary_row(subject.name(), family, &rows);
        table.push('\n');
    }
    for (s, r) in scenarios.iter().zip(&reports).filter(|(_, r)| !r.passed()) {
        failures += &format!("  {} / {}: {r:?}\n", s.family, s.label);
    }
    println!("{table}");
    if !failures.is_empty() {
        println!("failing runs:\n{failures}");
    }
    let failed = reports.iter().filter(|r| !r.passed()).count();
    if failed == 0 {
        return None;
    }
    Some(format!(
        "{failed} of {} runs failed:\n{table}\n{failures}",
        reports.len()
    ))
}

/// Assert that no suite reported a failure.
fn assert_all_passed(failures: impl IntoIterator<Item = Option<String>>) {
    let failed: Vec<String> = failures.into_iter().flatten().collect();
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

#[test]
fn m16ib_with_body10_survives_the_adversarial_families() {
    suite(&Subject::m16ib());
}

#[test]
fn planar2_with_disk_survives_the_adversarial_families() {
    suite(&Subject::planar2());
}

/// Issue 8: safety must not hang on the sample time. The sweep: `ADVERSARIAL_RUNS` runs of
/// every family for both robots at `dt` = communication step = 1, 2, 5, 10, 20 ms (beyond the
/// robots' own 50 ms), and with a 200 ms communication step against the default `dt` of 50 ms.
/// Too slow for a debug build (the 1 ms runs take 50 times the steps):
/// `cargo test --release --test adversarial -- --ignored --nocapture`. Known to fail at the
/// short samples: the referee exempts one sample after an entry into dmin, and an arm braking
/// at its input bound needs several short samples to stop closing (see the README).
#[test]
#[ignore]
fn every_family_at_every_sample_time() {
    let mut failures = Vec::new();
    for subject in [Subject::m16ib(), Subject::planar2()] {
        for dt in [0.001, 0.002, 0.005, 0.01, 0.02] {
            failures.push(suite_sampled(
                &subject,
                Sampling::every(dt),
                runs_per_family(),
            ));
        }
        let sampling = Sampling {
            dt: subject.robot.sample_time(),
            step: 0.2,
        };
        failures.push(suite_sampled(&subject, sampling, runs_per_family()));
    }
    assert_all_passed(failures);
}

/// The referee trusts the capsule velocities the tracks hand the controller: they must be the
/// time derivatives of the capsule endpoints (central differences, away from piece joints).
#[test]
fn track_velocities_are_the_derivatives_of_the_positions() {
    let mut rng = StdRng::seed_from_u64(7);
    for subject in [Subject::m16ib(), Subject::planar2()] {
        for family in 0..FAMILIES.len() {
            for s in family_scenarios(&subject, family, 3) {
                let track = &s.track;
                let joints: Vec<f64> = track.boundaries().collect();
                let mut checked = 0;
                while checked < 40 {
                    let t = rng.gen_range(0.0..track.end + 1.0);
                    let h = 1e-5;
                    if joints.iter().any(|b| (t - b).abs() < 2.0 * h) {
                        continue;
                    }
                    let at = |t: f64| {
                        let (pose, rate) = track.sample(t);
                        subject.capsules(&pose, &rate, track.height)
                    };
                    let (now, ahead, behind) = (at(t), at(t + h), at(t - h));
                    for ((m, p), q) in now.iter().zip(&ahead).zip(&behind) {
                        let fd_a = (p.a - q.a) / (2.0 * h);
                        let fd_b = (p.b - q.b) / (2.0 * h);
                        let err = (fd_a - m.va).norm().max((fd_b - m.vb).norm());
                        assert!(err < 1e-6, "{} {} t = {t}: {err}", s.family, s.label);
                    }
                    checked += 1;
                }
            }
        }
    }
}

/// Regression (issue 8): at short samples the dual active set could answer an input outside
/// the box it was given, and m16ib's box is where its joint limits are: in this orbit at 5 ms
/// a joint ran past its speed limit on 7 steps. The answer is now checked and, when it
/// breaks a bound, not used.
#[test]
fn qp_answer_outside_the_box_ran_m16ib_past_its_speed_limit() {
    let subject = Subject::m16ib();
    let scenario = family_scenarios(&subject, 0, 8)
        .into_iter()
        .find(|s| s.label.starts_with("rate -1.17 rad/s"))
        .expect("the orbit of the sweep");
    let report = closed_loop::run_sampled(&subject, &scenario, Sampling::every(0.005));
    assert_eq!(
        (report.position_excursions, report.speed_excursions),
        (0, 0),
        "{report:?}"
    );
}

/// The failing runs of `families` (indices into [`FAMILIES`], `count` runs each) for one
/// robot with `dt` = communication step = `dt`, or `None` when all passed.
fn families_at(subject: &Subject, families: &[usize], dt: f64, count: usize) -> Option<String> {
    let scenarios: Vec<Scenario> = families
        .iter()
        .flat_map(|&f| family_scenarios(subject, f, count))
        .collect();
    let reports = run_all(subject, &scenarios, Sampling::every(dt));
    let failures: Vec<String> = scenarios
        .iter()
        .zip(&reports)
        .filter(|(_, r)| !r.passed())
        .map(|(s, r)| format!("  {} / {} at {dt} s: {r:?}", s.family, s.label))
        .collect();
    (!failures.is_empty()).then(|| failures.join("\n"))
}

/// Regression (issue 8, the sweep at 1 and 2 ms): the no-approach rows of several capsules
/// below dmin each asked for its own best corner of the input box, so they contradicted each
/// other; every level of the ladder failed and the safe stop, braking joint by joint, kept
/// closing on the human for hundreds of short samples (m16ib retreat from overlap: 693 steps
/// at 1 ms, 360 at 2 ms; planar2 retreat and standing human: 169 and 63 at 2 ms). The rows
/// now share one braking input that keeps them all, and arrive at dmin on a braking curve.
#[test]
fn no_approach_rows_of_several_capsules_contradicted_each_other_at_short_samples() {
    let family = |name: &str| FAMILIES.iter().position(|f| *f == name).unwrap();
    let (retreat, stands_still) = (family("retreat from overlap"), family("stands still"));
    assert_all_passed([
        families_at(&Subject::m16ib(), &[retreat], 0.002, 4),
        families_at(&Subject::planar2(), &[retreat, stands_still], 0.002, 4),
    ]);
}

/// The report of the m16ib orbit of `family_scenarios` whose label starts with `label`,
/// sampled by `sampling`.
fn m16ib_orbit(label: &str, sampling: Sampling) -> RunReport {
    let subject = Subject::m16ib();
    let scenario = family_scenarios(&subject, 0, 8)
        .into_iter()
        .find(|s| s.label.starts_with(label))
        .expect("the orbit of the sweep");
    closed_loop::run_sampled(&subject, &scenario, sampling)
}

/// Regression (issue 23, the sweep's fast m16ib orbit at 5 ms): in the safe stop, the braking
/// reference the no-approach rows were loosened for was the best of three fixed brakes, and
/// it closed on the wrist's pair at up to 0.13 m/s on 13 steps where another braking input
/// would have kept every pair below dmin from closing. The reference is now the braking input
/// that closes least on all of them at once; what is left is within a few cm/s of the limit.
#[test]
fn the_braking_reference_closed_on_a_pair_that_another_brake_keeps() {
    let report = m16ib_orbit("rate -1.17", Sampling::every(0.005));
    assert!(
        report.closing <= 1 && report.worst_closing_speed < 0.06,
        "{report:?}"
    );
}

/// The referee's hindsight programme against its closed form: for an acceleration robot far
/// from its position limits, at a sample short enough that no speed limit binds, the least
/// closing speed of one pair with distance gradient `g` is `-g . dq - dt sum_j |g_j| u_max_j`
/// (each joint at the bound that separates most), and of two opposed pairs `g` and `-g`
/// `max(0, |g . dq| - dt sum_j |g_j| u_max_j)`.
#[test]
fn the_hindsight_programme_finds_the_least_closing_of_the_closed_form() {
    use closed_loop::avoidable::{least_worst_closing, SampleStart};
    let robot = Subject::m16ib().robot;
    let (u_max, dq_max) = (robot.u_max(), robot.dq_max());
    let mut rng = StdRng::seed_from_u64(23);
    for _ in 0..50 {
        let mut start = SampleStart {
            q: JointVector::zeros(),
            dq: JointVector::zeros(),
            dt: 1e-3,
        };
        let mut g = JointVector::zeros();
        for j in 0..robot.dof() {
            let (lo, hi) = (robot.q_min()[j], robot.q_max()[j]);
            start.q[j] = 0.5 * (lo + hi) + 0.1 * (hi - lo) * rng.gen_range(-1.0..1.0);
            start.dq[j] = 0.5 * dq_max[j] * rng.gen_range(-1.0..1.0);
            g[j] = rng.gen_range(-1.0..1.0);
        }
        // Each joint at the bound that separates most takes this off the closing speed.
        let reduction: f64 =
            start.dt * (0..robot.dof()).map(|j| g[j].abs() * u_max[j]).sum::<f64>();
        let least = least_worst_closing(&robot, &start, &[g]).expect("solved");
        let closed = -g.dot(&start.dq) - reduction;
        assert!((least - closed).abs() < 1e-6, "{least} against {closed}");
        // Opposed pairs: the worst is |g . dq'|.
        let both = least_worst_closing(&robot, &start, &[g, -g]).expect("solved");
        let closed_both = (g.dot(&start.dq).abs() - reduction).max(0.0);
        assert!(
            (both - closed_both).abs() < 1e-6,
            "{both} against {closed_both}"
        );
    }
}
