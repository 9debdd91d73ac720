//! The step's ordered attempts (`ATTEMPTS`) and brakes (`SAFE_STOP_BRAKES`) as the outputs
//! see them: the status is a function of the attempt that answered, over random states of
//! both robots with humans near, far and overlapping.

use corobot_safety::geometry::Vec3;
use corobot_safety::robot::Robot;
use corobot_safety::safety::{
    Attempt, Controller, ControllerInputs, SafetySettings, Status, ATTEMPTS, SAFE_STOP_BRAKES,
};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

/// A random state of `robot` inside its limits, at up to `reach` times its speed limits, a baseline control within
/// `reach` times its input bounds, and one human capsule per entry of `inputs.human` placed around a
/// random robot capsule at up to `spread` m (overlapping at small spreads), moving at up to
/// 1.5 m/s.
fn random_inputs(
    rng: &mut StdRng,
    robot: &Robot,
    inputs: &mut ControllerInputs,
    (spread, reach): (f64, f64),
) {
    let (q_min, q_max, dq_max, u_max) =
        (robot.q_min(), robot.q_max(), robot.dq_max(), robot.u_max());
    for j in 0..robot.dof() {
        let (inner, slow) = (0.1 * (q_max[j] - q_min[j]), reach.min(1.0) * dq_max[j]);
        inputs.q[j] = rng.gen_range(q_min[j] + inner..q_max[j] - inner);
        inputs.dq[j] = rng.gen_range(-slow..slow);
        inputs.u_ref[j] = rng.gen_range(-reach * u_max[j]..reach * u_max[j]);
    }
    let kin = robot.forward_kinematics(&inputs.q);
    let around = |rng: &mut StdRng, scale: f64| {
        Vec3::new(
            rng.gen_range(-scale..scale),
            rng.gen_range(-scale..scale),
            rng.gen_range(-scale..scale),
        )
    };
    for h in inputs.human.iter_mut() {
        let capsule = rng.gen_range(0..robot.capsule_count());
        let centre = robot
            .capsule_world(&kin, capsule)
            .segment
            .point_at(rng.gen_range(0.0..1.0));
        h.a = centre + around(rng, spread);
        h.b = h.a + around(rng, 0.2);
        h.va = around(rng, 1.5);
        h.vb = h.va + around(rng, 0.3);
    }
}

/// The status each attempt may give: a pass-through answers `u_ref` (0); the ladder over all
/// rows modifies (1) or relaxes (2), or leaves `u_ref` (0); the closest pair alone relaxes
/// (2) or leaves `u_ref` (0); a safe stop is status 3 with the brake that answered.
#[test]
fn the_status_follows_from_the_attempt_that_answered() {
    let mut rng = StdRng::seed_from_u64(11);
    let mut seen = vec![0usize; ATTEMPTS.len()];
    let mut brakes = vec![0usize; SAFE_STOP_BRAKES.len()];
    for (name, capsules) in [("m16ib", 10), ("planar2", 1)] {
        let robot = Robot::builtin(name).unwrap();
        let settings = SafetySettings::new(vec![0.1; capsules], vec![0.2; capsules], 0.05);
        let mut controller = Controller::new(robot.clone(), settings).unwrap();
        let mut inputs = ControllerInputs::new(capsules);
        for k in 0..3000 {
            let spread = [0.05, 0.3, 1.0, 40.0][k % 4];
            let reach = [0.1, 2.0][(k / 4) % 2];
            random_inputs(&mut rng, &robot, &mut inputs, (spread, reach));
            let out = controller.step(&inputs);
            controller.commit(&inputs);
            let (attempt, brake) = controller.last_attempt().expect("valid inputs");
            seen[ATTEMPTS.iter().position(|a| *a == attempt).unwrap()] += 1;
            let unchanged = (0..robot.dof()).all(|j| out.u[j] == inputs.u_ref[j]);
            match attempt {
                Attempt::PassThrough => {
                    assert_eq!(out.status, Status::PassThrough);
                    assert!(unchanged && !out.active && brake.is_none());
                }
                Attempt::AllRows => {
                    assert!(brake.is_none());
                    assert_eq!(out.active, !unchanged);
                    assert!(out.status != Status::NoFeasible && out.status != Status::InvalidInput);
                }
                Attempt::ClosestPair => {
                    assert!(brake.is_none());
                    assert_eq!(out.active, !unchanged);
                    let expected = if unchanged {
                        Status::PassThrough
                    } else {
                        Status::Relaxed
                    };
                    assert_eq!(out.status, expected);
                }
                Attempt::SafeStop => {
                    assert_eq!(out.status, Status::NoFeasible);
                    assert!(out.active);
                    let by = brake.expect("a safe stop names its brake");
                    brakes[SAFE_STOP_BRAKES.iter().position(|b| *b == by).unwrap()] += 1;
                }
            }
            assert!(out.u.iter().all(|x| x.is_finite()));
        }
        // Invalid input stops before the pair search: no attempt.
        inputs.q[0] = f64::NAN;
        assert_eq!(controller.step(&inputs).status, Status::InvalidInput);
        assert_eq!(controller.last_attempt(), None);
    }
    // Not vacuous: pass-through, the ladder and a stop all happen.
    let count = |a: Attempt| seen[ATTEMPTS.iter().position(|x| *x == a).unwrap()];
    assert!(count(Attempt::PassThrough) > 100, "{seen:?}");
    assert!(count(Attempt::AllRows) > 100, "{seen:?}");
    assert!(
        count(Attempt::SafeStop) + count(Attempt::ClosestPair) > 0,
        "{seen:?} {brakes:?}"
    );
    println!("attempts {seen:?}, brakes {brakes:?}");
}
