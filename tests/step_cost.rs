//! What makes the step cheap must not change what it answers: pair culling against a
//! controller that evaluates every pair, and the lazily fed predictor against one fed all along.

mod common;

use corobot_safety::geometry::CapsuleMotion;
use corobot_safety::human::{body10_motion, HumanDescription, HumanPose, HumanPoseRate};
use corobot_safety::robot::{JointVector, Robot};
use corobot_safety::safety::{
    Controller, ControllerInputs, Criterion, SafetySettings, VelocitySource, PENDING_SAMPLES,
};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

fn settings(robot: &Robot) -> SafetySettings {
    let human = HumanDescription::body10();
    common::human_settings(&human, robot.sample_time())
}

/// A random arm state and baseline, and a walker somewhere within 3 m of the base.
fn random_inputs(robot: &Robot, rng: &mut StdRng) -> ControllerInputs {
    let mut inputs = ControllerInputs::new(10);
    for j in 0..robot.dof() {
        let (lo, hi) = (robot.q_min()[j], robot.q_max()[j]);
        inputs.q[j] = rng.gen_range(lo..hi);
        inputs.dq[j] = rng.gen_range(-1.0..1.0) * robot.dq_max()[j];
        inputs.u_ref[j] = rng.gen_range(-1.0..1.0) * robot.u_max()[j];
    }
    let pose = HumanPose {
        x: rng.gen_range(-3.0..3.0),
        y: rng.gen_range(-3.0..3.0),
        yaw: rng.gen_range(-3.0..3.0),
        arm_reach: rng.gen_range(0.0..1.0),
    };
    let rate = random_pose_rate(rng);
    for (slot, m) in inputs.human.iter_mut().zip(body10_motion(&pose, &rate)) {
        *slot = m;
    }
    inputs
}

/// The culled controller answers bit for bit as one that measures every pair and gives every
/// pair the chance of a row (no pair proven far by its bounding volumes, no row culled), for
/// every criterion and seed, on random arm states with a walker within 3 m of the base.
#[test]
fn culled_and_unculled_controllers_answer_the_same() {
    let robot = Robot::builtin("m16ib").unwrap();
    let mut active = 0;
    for (seed, criterion) in [
        (11, Criterion::Reactive),
        (12, Criterion::ForwardLooking),
        (13, Criterion::Both),
    ] {
        let culled = settings(&robot).criterion(criterion);
        let mut everything =
            Controller::exhaustive_reference(robot.clone(), culled.clone()).unwrap();
        let mut culled = Controller::new(robot.clone(), culled).unwrap();
        let mut rng = StdRng::seed_from_u64(seed);
        for _ in 0..500 {
            let inputs = random_inputs(&robot, &mut rng);
            let a = culled.step(&inputs);
            let b = everything.step(&inputs);
            assert_eq!(format!("{a:?}"), format!("{b:?}"), "{criterion:?}");
            active += a.active as usize;
        }
    }
    assert!(
        active > 100,
        "the states must exercise the constraints: {active}"
    );
}

/// Human capsules of a walker at step `k` (a smooth curve, so the predictor has a model).
fn walker(k: usize) -> Vec<CapsuleMotion> {
    let t = k as f64 * 0.05;
    let pose = HumanPose {
        x: 1.5 * (0.4 * t).cos(),
        y: 1.2 * (0.4 * t).sin(),
        yaw: 0.4 * t,
        arm_reach: 0.5 + 0.5 * (0.7 * t).sin(),
    };
    let rate = HumanPoseRate {
        x: -0.6 * (0.4 * t).sin(),
        y: 0.48 * (0.4 * t).cos(),
        yaw: 0.4,
        arm_reach: 0.35 * (0.7 * t).cos(),
    };
    body10_motion(&pose, &rate).to_vec()
}

fn inputs_at(robot: &Robot, k: usize) -> ControllerInputs {
    let mut inputs = ControllerInputs::new(10);
    inputs.q = robot.home();
    inputs.dq = JointVector::zeros();
    for (slot, m) in inputs.human.iter_mut().zip(walker(k)) {
        *slot = m;
    }
    inputs
}

/// Run `steps` samples with the measured velocities, from step `first`.
fn run_measured(controller: &mut Controller, robot: &Robot, steps: std::ops::Range<usize>) {
    for k in steps {
        let inputs = inputs_at(robot, k);
        controller.step(&inputs);
        controller.commit(&inputs);
    }
}

fn estimates(controller: &Controller) -> String {
    let p = controller.predictor();
    let per_point: Vec<_> = (0..p.n_points())
        .map(|i| (p.velocity(i), p.velocity_covariance(i)))
        .collect();
    format!("{per_point:?} {:?} {}", p.parameters(), p.rls_steps())
}

/// Switching `velocity_source` to 2 at step `k`: within the held samples the predictor is
/// exactly the one that ran all along (its estimates, and the outputs once the human history
/// holds only estimated velocities); beyond, it is the predictor started `PENDING_SAMPLES`
/// samples before the switch.
#[test]
fn predictor_switched_on_catches_up() {
    let robot = Robot::builtin("m16ib").unwrap();
    let estimated = settings(&robot).velocity_source(VelocitySource::Estimated);
    for switch_at in [
        0,
        1,
        5,
        PENDING_SAMPLES - 1,
        PENDING_SAMPLES,
        3 * PENDING_SAMPLES + 7,
    ] {
        let mut switched = Controller::new(robot.clone(), settings(&robot)).unwrap();
        run_measured(&mut switched, &robot, 0..switch_at);
        switched.set_settings(estimated.clone()).unwrap();
        let first = switch_at.saturating_sub(PENDING_SAMPLES);
        let mut reference = Controller::new(robot.clone(), estimated.clone()).unwrap();
        run_measured(&mut reference, &robot, first..switch_at);
        assert_eq!(
            estimates(&switched),
            estimates(&reference),
            "switch at {switch_at}"
        );
        if switch_at <= PENDING_SAMPLES {
            let mut all_along = Controller::new(robot.clone(), estimated.clone()).unwrap();
            run_measured(&mut all_along, &robot, 0..switch_at);
            assert_eq!(estimates(&switched), estimates(&all_along));
            for k in switch_at..switch_at + 20 {
                let inputs = inputs_at(&robot, k);
                let a = switched.step(&inputs);
                let b = all_along.step(&inputs);
                // The human accelerations come from the velocities the last two steps used
                // (measured before the switch), so the outputs agree from the second step on.
                if k >= switch_at + 2 {
                    assert_eq!(format!("{a:?}"), format!("{b:?}"), "step {k}");
                }
                switched.commit(&inputs);
                all_along.commit(&inputs);
            }
        }
        assert!(switched.predictor().rls_steps() > 0 || switch_at < 4);
    }
}

/// While the measured velocities are used the predictor does no work; a controller that uses
/// its estimate feeds it every sample.
#[test]
fn predictor_is_fed_only_while_its_estimate_is_used() {
    let robot = Robot::builtin("m16ib").unwrap();
    let mut measured = Controller::new(robot.clone(), settings(&robot)).unwrap();
    run_measured(&mut measured, &robot, 0..50);
    assert_eq!(measured.predictor().rls_steps(), 0);
    let estimated = settings(&robot).velocity_source(VelocitySource::Estimated);
    let mut estimating = Controller::new(robot.clone(), estimated).unwrap();
    run_measured(&mut estimating, &robot, 0..50);
    assert_eq!(
        estimating.predictor().rls_steps(),
        47,
        "RLS from the fourth sample on"
    );
}

/// Where the generated walkers stand, by distance of their centre from the robot base (m).
#[derive(Clone, Copy, Debug)]
enum Family {
    /// 3 to 6 m: every pair is proven far by its bounding volumes.
    Far,
    /// 0.8 to 2.5 m: some pairs near, the constraint active on some states.
    Near,
    /// Within 0.8 m: capsules overlap the arm.
    Overlapping,
}

impl Family {
    fn radius(self) -> (f64, f64) {
        match self {
            Family::Far => (3.0, 6.0),
            Family::Near => (0.8, 2.5),
            Family::Overlapping => (0.0, 0.8),
        }
    }
}

/// A random arm state and `humans` walkers, the first of family `near_family` and the others
/// of `other_family`.
fn family_inputs(
    robot: &Robot,
    rng: &mut StdRng,
    humans: usize,
    (near_family, other_family): (Family, Family),
) -> ControllerInputs {
    let mut inputs = random_inputs(robot, rng);
    inputs.human = vec![CapsuleMotion::default(); 10 * humans];
    for h in 0..humans {
        let family = if h == 0 { near_family } else { other_family };
        let (lo, hi) = family.radius();
        let (r, angle) = (rng.gen_range(lo..hi), rng.gen_range(-3.2..3.2));
        let pose = HumanPose {
            x: r * f64::cos(angle),
            y: r * f64::sin(angle),
            yaw: rng.gen_range(-3.0..3.0),
            arm_reach: rng.gen_range(0.0..1.0),
        };
        let rate = random_pose_rate(rng);
        let capsules = body10_motion(&pose, &rate);
        inputs.human[10 * h..10 * (h + 1)].copy_from_slice(&capsules);
    }
    inputs
}

/// The hierarchical, branch-and-bound pair search answers bit for bit as the controller that
/// measures every pair and gives every pair the chance of a row, on generated families of
/// states (far, near, overlapping; one to five walkers, the others far or near), for every
/// criterion and both velocity sources, over closed sequences (the human history and the
/// predictor carry over between steps, so one wrong step would spoil the rest), at the
/// robot's own 50 ms sample.
#[test]
fn culled_pairs_answer_as_every_pair_measured() {
    let robot = Robot::builtin("m16ib").unwrap();
    culled_pairs_answer_as_every_pair_measured_at(robot.sample_time());
}

/// [`culled_pairs_answer_as_every_pair_measured`] at a 1 ms sample: the cull's bounds hold
/// over one sample and its look-ahead, both of which shrink.
#[test]
fn culled_pairs_answer_as_every_pair_measured_at_1_ms() {
    culled_pairs_answer_as_every_pair_measured_at(0.001);
}

fn culled_pairs_answer_as_every_pair_measured_at(dt: f64) {
    let robot = Robot::builtin("m16ib").unwrap();
    let one = HumanDescription::body10();
    let families = [
        (Family::Far, Family::Far),
        (Family::Near, Family::Far),
        (Family::Overlapping, Family::Far),
        (Family::Near, Family::Near),
        (Family::Overlapping, Family::Near),
    ];
    let mut active = 0;
    let mut cases = 0;
    for (seed, humans) in [(21, 1), (22, 2), (23, 5)] {
        let human = HumanDescription::repeated(&one, humans);
        for criterion in [
            Criterion::Reactive,
            Criterion::ForwardLooking,
            Criterion::Both,
        ] {
            // The exhaustive reference is slow (every pair's rate, with the estimate's central
            // differences): both sources with one and two walkers, measured with five.
            let sources = if humans < 5 {
                &[VelocitySource::Measured, VelocitySource::Estimated][..]
            } else {
                &[VelocitySource::Measured][..]
            };
            for &source in sources {
                let settings = common::human_settings(&human, dt)
                    .criterion(criterion)
                    .velocity_source(source);
                let mut culled = Controller::new(robot.clone(), settings.clone()).unwrap();
                let mut everything =
                    Controller::exhaustive_reference(robot.clone(), settings).unwrap();
                let mut rng = StdRng::seed_from_u64(seed);
                for family in families {
                    for _ in 0..12 {
                        let inputs = family_inputs(&robot, &mut rng, humans, family);
                        let a = culled.step(&inputs);
                        let b = everything.step(&inputs);
                        let what = format!(
                            "dt {dt}: {humans} humans, {family:?}, {criterion:?}, {source:?}"
                        );
                        assert_eq!(format!("{a:?}"), format!("{b:?}"), "{what}");
                        culled.commit(&inputs);
                        everything.commit(&inputs);
                        active += a.active as usize;
                        cases += 1;
                    }
                }
            }
        }
    }
    assert!(
        active > cases / 10,
        "the states must exercise the constraints: {active} of {cases}"
    );
}

/// A walker's pose rate drawn from the ranges every generated state here uses.
fn random_pose_rate(rng: &mut StdRng) -> HumanPoseRate {
    HumanPoseRate {
        x: rng.gen_range(-1.6..1.6),
        y: rng.gen_range(-1.6..1.6),
        yaw: rng.gen_range(-1.0..1.0),
        arm_reach: rng.gen_range(-1.0..1.0),
    }
}
