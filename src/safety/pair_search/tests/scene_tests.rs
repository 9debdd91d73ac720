//! The cheap motion bounds of the scene hold against the exact Jacobian terms.

use super::super::scene::endpoint_bounds;
use super::*;

/// The cheap bound holds against the exact `J' dq` at random states and points of every
/// link of both built-in robots, and is not vacuous (within a factor 50 on average).
#[test]
fn bias_acceleration_bound_holds_at_random_states() {
    for (name, seed) in [("m16ib", 1), ("planar2", 2)] {
        let robot = Robot::builtin(name).unwrap();
        let mut rng = SplitMix64::new(seed);
        let mut ratio_sum = 0.0;
        let mut count = 0.0;
        for _ in 0..2000 {
            let mut q = JointVector::zeros();
            let mut dq = JointVector::zeros();
            for j in 0..robot.dof() {
                q[j] = rng.uniform(-3.0, 3.0);
                dq[j] = rng.uniform(-2.0, 2.0);
            }
            let kin = robot.forward_kinematics(&q);
            let link = 1 + (rng.next_u64() % robot.dof() as u64) as usize;
            let offset = Vec3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), 0.3);
            let p = kin.frames[link] * nalgebra::Point3::from(offset);
            let p = p.coords;
            let exact = (robot.point_jacobian_dot(&kin, &dq, link, &p) * dq).norm();
            let bound = endpoint_bounds(&kin, link, (&dq, &dq), &p).2;
            assert!(exact <= bound, "{name}: |J' dq| = {exact} > bound {bound}");
            if exact > 1e-9 {
                ratio_sum += bound / exact;
                count += 1.0;
            }
        }
        assert!(ratio_sum / count < 50.0, "{name}: bound too loose");
    }
}

/// The whole-robot bounds hold against the exact endpoint speeds `|J dq|` and
/// accelerations `|J ddq + J' dq|` of every capsule of both built-in robots at random
/// states, and are at least every capsule's cheap bounds (so the near set they give holds
/// the one those would give).
#[test]
fn whole_robot_bounds_hold_at_random_states() {
    for (name, seed) in [("m16ib", 5), ("planar2", 6)] {
        let robot = Robot::builtin(name).unwrap();
        let mut rng = SplitMix64::new(seed);
        let mut scene = Scene::new(robot.capsule_count(), 0);
        for _ in 0..2000 {
            let mut q = JointVector::zeros();
            let (mut dq, mut ddq) = (JointVector::zeros(), JointVector::zeros());
            for j in 0..robot.dof() {
                q[j] = rng.uniform(-3.0, 3.0);
                // A quarter of the joints at rest.
                let moving = rng.uniform(0.0, 1.0) < 0.75;
                dq[j] = if moving { rng.uniform(-2.0, 2.0) } else { 0.0 };
                ddq[j] = rng.uniform(-20.0, 20.0);
            }
            let kin = robot.forward_kinematics(&q);
            scene.update_robot(&robot, &kin, &dq, &ddq);
            scene.bound_capsules(&robot, &kin, (&dq, &ddq));
            let (speed, accel) = (scene.robot_speed_bound, scene.robot_accel_bound);
            for i in 0..robot.capsule_count() {
                assert!(scene.robot_speed[i] <= speed, "{name}: capsule {i} speed");
                assert!(scene.robot_accel[i] <= accel, "{name}: capsule {i} accel");
                let link = robot.capsule(i).link;
                let segment = scene.robot[i].capsule.segment;
                for p in [segment.a, segment.b] {
                    let jac = robot.point_jacobian(&kin, link, &p);
                    let bias = robot.point_jacobian_dot(&kin, &dq, link, &p) * dq;
                    assert!((jac * dq).norm() <= speed, "{name}: exact speed");
                    assert!((jac * ddq + bias).norm() <= accel, "{name}: exact accel");
                }
                // The axis's turning rate |vb - va| / |b - a| is at most its joints'.
                let e = segment.b - segment.a;
                if e.norm() > 1e-9 {
                    let jac_a = robot.point_jacobian(&kin, link, &segment.a);
                    let jac_b = robot.point_jacobian(&kin, link, &segment.b);
                    let turn = ((jac_b - jac_a) * dq).norm() / e.norm();
                    assert!(turn <= scene.robot_turns[i], "{name}: capsule {i} turn");
                    assert!(
                        scene.robot_turns[i] <= scene.robot_turn_bound,
                        "{name}: turn"
                    );
                }
            }
        }
    }
}

/// The cheap speed and driven-acceleration bounds hold against the exact `|J dq|`,
/// `|J ddq|` at random states and points of every link of both built-in robots.
#[test]
fn motion_bounds_hold_at_random_states() {
    for (name, seed) in [("m16ib", 3), ("planar2", 4)] {
        let robot = Robot::builtin(name).unwrap();
        let mut rng = SplitMix64::new(seed);
        for _ in 0..2000 {
            let mut q = JointVector::zeros();
            let (mut dq, mut ddq) = (JointVector::zeros(), JointVector::zeros());
            for j in 0..robot.dof() {
                q[j] = rng.uniform(-3.0, 3.0);
                dq[j] = rng.uniform(-2.0, 2.0);
                ddq[j] = rng.uniform(-20.0, 20.0);
            }
            let kin = robot.forward_kinematics(&q);
            let link = 1 + (rng.next_u64() % robot.dof() as u64) as usize;
            let offset = Vec3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), 0.3);
            let p = (kin.frames[link] * nalgebra::Point3::from(offset)).coords;
            let jac = robot.point_jacobian(&kin, link, &p);
            let (speed, driven, _) = endpoint_bounds(&kin, link, (&dq, &ddq), &p);
            assert!((jac * dq).norm() <= speed, "{name}: speed bound");
            assert!((jac * ddq).norm() <= driven, "{name}: acceleration bound");
        }
    }
}
