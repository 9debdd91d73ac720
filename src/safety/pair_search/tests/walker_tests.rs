//! The slab and walker bounds are lower bounds of the exact distances, and a walker called
//! far has no capsule that could be near.

use super::super::reach::{Closing, PairReach, Turning};
use super::super::slabs::{Slabs, SLAB_GROUP};
use super::*;
use crate::geometry::capsule_distance;
use crate::safety::control_map::ControlMap;
use crate::safety::human_history::HumanHistory;

/// Human capsules in one to three walkers of [`SLAB_GROUP`] capsules scattered from touching
/// the arm to metres away, at rest, the robot at a random posture; and their radii.
fn scattered_walkers(robot: &Robot, rng: &mut SplitMix64) -> (ControllerInputs, Vec<f64>) {
    let n_human = SLAB_GROUP * (1 + (rng.next_u64() % 3) as usize);
    let mut inputs = ControllerInputs::new(n_human);
    for j in 0..robot.dof() {
        inputs.q[j] = rng.uniform(-2.5, 2.5);
    }
    let radii: Vec<f64> = (0..n_human).map(|_| rng.uniform(0.0, 0.2)).collect();
    for g in 0..n_human / SLAB_GROUP {
        let spread = rng.uniform(0.0, 6.0);
        let centre = direction(rng) * spread;
        for j in g * SLAB_GROUP..(g + 1) * SLAB_GROUP {
            let a = centre + direction(rng) * rng.uniform(0.0, 1.0);
            let b = a + direction(rng) * rng.uniform(0.0, 0.5);
            inputs.human[j] = CapsuleMotion {
                a,
                b,
                ..CapsuleMotion::default()
            };
        }
    }
    (inputs, radii)
}

/// The slab bounds are lower bounds of the exact capsule distances: per pair and per
/// human capsule against the whole robot, for walkers of 10 capsules scattered from
/// touching the arm to metres away, one to three walkers (several slab groups).
#[test]
fn slab_bounds_are_below_the_exact_distances() {
    let robot = Robot::builtin("m16ib").unwrap();
    let n_robot = robot.capsule_count();
    let mut rng = SplitMix64::new(21);
    let mut tight = 0;
    for _ in 0..500 {
        let (inputs, radii) = scattered_walkers(&robot, &mut rng);
        let n_human = radii.len();
        let settings = SafetySettings::new(radii.clone(), vec![0.2; n_human], 0.05);
        let (scene, pairs) = bounded_search(&robot, &inputs, &settings, &JointVector::zeros());
        let mut slabs = Slabs::new(n_robot, n_human);
        let centre = pairs.robot_sphere.centre;
        slabs.project(&scene, &radii, &pairs.walker_centres, &centre);
        for (j, &radius) in radii.iter().enumerate() {
            let human = scene.human_capsule(j, radius);
            let mut nearest = f64::INFINITY;
            for i in 0..n_robot {
                let d = capsule_distance(&scene.robot[i].capsule, &human).distance;
                let lb = slabs.pair_gap(i, j, n_robot);
                assert!(lb <= d, "pair ({i}, {j}): slab {lb} > distance {d}");
                tight += (d - lb < 0.05) as usize;
                nearest = nearest.min(d);
            }
            let lb = slabs.human_gap(j);
            assert!(lb <= nearest, "human {j}: slab {lb} > distance {nearest}");
            let lb = slabs.group_gap(j / SLAB_GROUP);
            assert!(
                lb <= nearest,
                "group of {j}: slab {lb} > distance {nearest}"
            );
        }
    }
    assert!(tight > 1000, "only {tight} slab bounds within 5 cm: loose");
}

/// One to three walkers from touching the arm to metres away, each moving as a whole with
/// its capsules' ends at up to 0.5 m/s apart, and the sample before (velocities a little
/// off); the robot moving and accelerating; random settings of per-capsule radii.
fn moving_walkers(
    robot: &Robot,
    rng: &mut SplitMix64,
) -> (ControllerInputs, Vec<CapsuleMotion>, SafetySettings) {
    let n_human = SLAB_GROUP * (1 + (rng.next_u64() % 3) as usize);
    let mut inputs = ControllerInputs::new(n_human);
    let mut before = vec![CapsuleMotion::default(); n_human];
    for j in 0..robot.dof() {
        inputs.q[j] = rng.uniform(-2.5, 2.5);
        inputs.dq[j] = rng.uniform(-1.5, 1.5);
        inputs.u_ref[j] = rng.uniform(-5.0, 5.0);
    }
    for g in 0..n_human / SLAB_GROUP {
        let centre = direction(rng) * rng.uniform(0.0, 7.0);
        let speed = rng.uniform(0.0, 2.5);
        let velocity = direction(rng) * speed;
        let members = g * SLAB_GROUP..(g + 1) * SLAB_GROUP;
        let now = inputs.human[members.clone()].iter_mut();
        for (human, earlier) in now.zip(&mut before[members]) {
            let a = centre + direction(rng) * rng.uniform(0.0, 0.9);
            let b = a + direction(rng) * rng.uniform(0.0, 0.4);
            let va = velocity + direction(rng) * rng.uniform(0.0, 0.5);
            let vb = velocity + direction(rng) * rng.uniform(0.0, 0.5);
            *human = CapsuleMotion { a, b, va, vb };
            let va = va + direction(rng) * rng.uniform(0.0, 0.05);
            *earlier = CapsuleMotion { va, ..*human };
        }
    }
    let mut settings = settings(rng, 0.1);
    settings.human_radius = (0..n_human).map(|_| rng.uniform(0.0, 0.2)).collect();
    settings.min_distance = vec![settings.min_distance[0]; n_human];
    (inputs, before, settings)
}

/// Whether walker `g` is far by its cheap and by its detailed bounds; when either says so,
/// checks that its cheap bounds hold each capsule's and that no capsule could reach zero
/// or be within `dmin` at its exact distance, nor is marked near.
fn check_walker(
    (scene, pairs): (&Scene, &mut NearPairs),
    settings: &SafetySettings,
    history: &HumanHistory,
    g: usize,
) -> (bool, bool) {
    let cheap = pairs.cheap_walker(g, scene, settings);
    let cheap_far = pairs.walker_reach(cheap, settings).is_none();
    pairs.detail(g, scene, settings);
    let detailed = pairs.detailed_walker(g, scene, settings);
    let detailed_far = pairs.walker_reach(detailed, settings).is_none();
    if !(cheap_far || detailed_far) {
        return (false, false);
    }
    for j in g * SLAB_GROUP..(g + 1) * SLAB_GROUP {
        let human = scene.human_capsule(j, settings.human_radius[j]);
        let nearest = (0..scene.robot.len())
            .map(|i| capsule_distance(&scene.robot[i].capsule, &human).distance)
            .fold(f64::INFINITY, f64::min);
        assert!(
            cheap.gap <= nearest,
            "walker {g}: gap {} > {nearest}",
            cheap.gap
        );
        assert!(cheap.speed >= scene.human_speed[j] && cheap.turn >= pairs.human_turns[j]);
        let turn = Turning {
            rate: pairs.robot_turn + pairs.human_turns[j],
            radii: pairs.robot_radius + settings.human_radius[j],
        };
        let dmin = settings.capsule_dmin(j);
        let pair = PairReach {
            h: settings.look_ahead(),
            closing: Closing::at_most(pairs.robot_speed + scene.human_speed[j]),
            accel: pairs.robot_accel + history.peak_acceleration(j),
            turn,
            dmin,
        };
        let reaches = pair.could_reach_zero(settings, nearest);
        let what = "called far, capsule";
        assert!(
            !reaches && nearest >= dmin,
            "walker {g} {what} {j} at {nearest}"
        );
        pairs.mark_if_near(j, scene, settings, history);
        let gap = pairs.human_gaps[j];
        let near = !pairs.near_humans.is_empty();
        assert!(
            !(detailed_far && near),
            "walker {g} {what} {j} near: gap {gap}"
        );
        pairs.near_humans.clear();
    }
    (cheap_far, detailed_far)
}

/// A walker the group test calls far, with its own cheap bounds or with its capsules'
/// detailed ones, has no capsule the per-capsule test calls near and no pair that could
/// reach zero or be within `dmin` at its exact distance; over walkers from touching the
/// arm to metres away, moving and accelerating, both index forms, one to three walkers;
/// and it calls a share far (not vacuous: a few percent, as the capsules' ends move apart
/// at up to 1 m/s on axes down to zero length, so the sliding of the closest points keeps
/// most walkers near), the cheap bounds too.
#[test]
fn a_far_walker_has_no_near_capsule() {
    let robot = Robot::builtin("m16ib").unwrap();
    let mut rng = SplitMix64::new(23);
    let (mut far, mut cheap_fars, mut groups) = (0, 0, 0);
    for _ in 0..2000 {
        let (inputs, before, settings) = moving_walkers(&robot, &mut rng);
        let n_human = inputs.human.len();
        let mut history = HumanHistory::new(n_human);
        history.record(&before, settings.dt);
        history.record(&inputs.human, settings.dt);
        let map = ControlMap::new(&robot, &inputs.q, &inputs.dq).unwrap();
        let ddq_ref = map.a * inputs.u_ref + map.b;
        let (scene, mut pairs) = bounded_search(&robot, &inputs, &settings, &ddq_ref);
        for g in 0..n_human / SLAB_GROUP {
            groups += 1;
            let (cheap_far, detailed_far) =
                check_walker((&scene, &mut pairs), &settings, &history, g);
            far += detailed_far as usize;
            cheap_fars += cheap_far as usize;
        }
    }
    let share = format!("{far} of {groups} walkers far, {cheap_fars} cheaply");
    assert!(far > groups / 40 && far < groups, "{share}");
    assert!(cheap_fars > groups / 80, "{share}");
}
