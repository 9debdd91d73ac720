//! Robot module against independent truths: hand-built DH products, finite differences,
//! a second kinetic-energy implementation, Christoffel symbols and conservation laws.

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use corobot_safety::geometry::Vec3;
use corobot_safety::robot::{
    DhJoint, Dynamics, InputKind, JointGeometry, JointVector, Kinematics, Planar2Dynamics,
    PointJacobian, Robot, RobotDescription, RobotError, MAX_DOF,
};
use nalgebra::{Matrix2, Point3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

type Mat4 = [[f64; 4]; 4];

fn m16ib() -> Robot {
    Robot::builtin("m16ib").expect("m16ib is valid")
}

fn planar2() -> Robot {
    Robot::builtin("planar2").expect("planar2 is valid")
}

fn joint_vector(values: &[f64]) -> JointVector {
    let mut v = JointVector::zeros();
    v.rows_mut(0, values.len()).copy_from_slice(values);
    v
}

/// Uniform random posture inside the joint limits.
fn random_posture(robot: &Robot, rng: &mut StdRng) -> JointVector {
    let mut q = JointVector::zeros();
    for i in 0..robot.dof() {
        q[i] = rng.gen_range(robot.q_min()[i]..robot.q_max()[i]);
    }
    q
}

/// Random joint speeds in [-2, 2] rad/s (beyond the limits on purpose: the maths must not care).
fn random_speeds(robot: &Robot, rng: &mut StdRng) -> JointVector {
    let mut dq = JointVector::zeros();
    for i in 0..robot.dof() {
        dq[i] = rng.gen_range(-2.0..2.0);
    }
    dq
}

// ---------------------------------------------------------------------------------------------
// Independent forward kinematics: plain 4x4 arrays straight from the DH convention.

fn mat_mul(a: &Mat4, b: &Mat4) -> Mat4 {
    let mut c = [[0.0; 4]; 4];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            *entry = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// [Rz(q) Rx(alpha), (a cos q, a sin q, d); 0 0 0 1] written out entry by entry.
fn dh_matrix(q: f64, d: f64, a: f64, alpha: f64) -> Mat4 {
    let (cq, sq) = (q.cos(), q.sin());
    let (ca, sa) = (alpha.cos(), alpha.sin());
    [
        [cq, -sq * ca, sq * sa, a * cq],
        [sq, cq * ca, -cq * sa, a * sq],
        [0.0, sa, ca, d],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// Frames 0..=dof of `description` at `q`, computed without the library.
fn hand_frames(description: &RobotDescription, q: &JointVector) -> Vec<Mat4> {
    let [bx, by, bz] = description.base;
    let mut frames = vec![[
        [1.0, 0.0, 0.0, bx],
        [0.0, 1.0, 0.0, by],
        [0.0, 0.0, 1.0, bz],
        [0.0, 0.0, 0.0, 1.0],
    ]];
    for (i, joint) in description.joints.iter().enumerate() {
        let next = mat_mul(frames.last().unwrap(), &{
            let [d, a, alpha] = dh(joint);
            dh_matrix(q[i], d, a, alpha)
        });
        frames.push(next);
    }
    frames
}

/// `[d, a, alpha]` of a DH joint.
fn dh(joint: &DhJoint) -> [f64; 3] {
    match joint.geometry {
        JointGeometry::Dh { d, a, alpha } => [d, a, alpha],
        JointGeometry::Origin { .. } => panic!("not a DH joint"),
    }
}

/// Mutable `(d, a, alpha)` of a DH joint.
fn dh_mut(joint: &mut DhJoint) -> (&mut f64, &mut f64, &mut f64) {
    match &mut joint.geometry {
        JointGeometry::Dh { d, a, alpha } => (d, a, alpha),
        JointGeometry::Origin { .. } => panic!("not a DH joint"),
    }
}

/// The planar dynamics of a description.
fn planar2_mut(d: &mut RobotDescription) -> &mut Planar2Dynamics {
    match d.dynamics.as_mut() {
        Some(Dynamics::Planar2(p)) => p,
        other => panic!("not planar dynamics: {other:?}"),
    }
}

fn transform_point(m: &Mat4, p: &[f64; 3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (i, o) in out.iter_mut().enumerate() {
        *o = m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3];
    }
    out
}

fn assert_frames_match(robot: &Robot, q: &JointVector, tolerance: f64) {
    let kin = robot.forward_kinematics(q);
    assert_eq!(kin.dof, robot.dof());
    let expected = hand_frames(robot.description(), q);
    for (index, hand) in expected.iter().enumerate() {
        let library = kin.frames[index].to_homogeneous();
        for (r, hand_row) in hand.iter().enumerate() {
            for (c, hand_entry) in hand_row.iter().enumerate() {
                let diff = (library[(r, c)] - hand_entry).abs();
                assert!(
                    diff <= tolerance,
                    "frame {index} entry ({r},{c}) differs by {diff:e} at q = {:?}",
                    q.as_slice()
                );
            }
        }
    }
}

fn assert_vec_close(actual: &Vec3, expected: [f64; 3], tolerance: f64, what: &str) {
    let diff = (actual - Vec3::from(expected)).norm();
    assert!(
        diff <= tolerance,
        "{what}: got {actual:?}, expected {expected:?}"
    );
}

#[test]
fn m16ib_forward_kinematics_matches_hand_dh_products() {
    let robot = m16ib();
    assert_frames_match(&robot, &robot.home(), 1e-12);
    assert_random_frames_match(&robot, 1);
}

/// Twenty random postures of `seed`: the frames match the hand DH products.
fn assert_random_frames_match(robot: &Robot, seed: u64) {
    let mut rng = StdRng::seed_from_u64(seed);
    for _ in 0..20 {
        let q = random_posture(robot, &mut rng);
        assert_frames_match(robot, &q, 1e-12);
    }
}

#[test]
fn planar2_forward_kinematics_matches_hand_dh_products() {
    assert_random_frames_match(&planar2(), 2);
}

/// Forward kinematics written over the kinematics of another posture (as the controller's step
/// reuses one) is bit for bit the fresh one, for both built-in robots at random postures.
#[test]
fn forward_kinematics_into_a_used_value_is_the_fresh_one() {
    let bits = |kin: &Kinematics| {
        let frames = kin.frames.iter().flat_map(|f| {
            let (r, t) = (f.rotation.coords, f.translation.vector);
            [r.x, r.y, r.z, r.w, t.x, t.y, t.z]
        });
        let axes = kin.joint_axes.iter().chain(&kin.joint_origins);
        let points = axes.flat_map(|v| [v.x, v.y, v.z]);
        (
            frames.chain(points).map(f64::to_bits).collect::<Vec<_>>(),
            kin.dof,
        )
    };
    for (robot, seed) in [(m16ib(), 4), (planar2(), 5)] {
        let mut rng = StdRng::seed_from_u64(seed);
        let mut reused = robot.forward_kinematics(&random_posture(&robot, &mut rng));
        for _ in 0..50 {
            let q = random_posture(&robot, &mut rng);
            robot.forward_kinematics_into(&q, &mut reused);
            assert_eq!(bits(&reused), bits(&robot.forward_kinematics(&q)));
        }
    }
}

/// Home q = [0, pi/2, 0, 0, -pi/2, pi], worked on paper (axes as world vectors):
/// - frame 1: Rx(pi/2): x1 = (1,0,0), y1 = (0,0,1), z1 = (0,-1,0); o1 = (0.15, 0, 0.65).
/// - frame 2: Rz(pi/2), a = 0.77 along y1: o2 = (0.15, 0, 1.42); x2 = y1 = (0,0,1),
///   y2 = -x1 = (-1,0,0), z2 = z1 = (0,-1,0).
/// - frame 3: a = 0.10 along x2: o3 = (0.15, 0, 1.52); Rx(pi/2): z3 = -y2 = (1,0,0), y3 = z2.
/// - frame 4: d = 0.74 along z3: o4 = (0.89, 0, 1.52); Rx(-pi/2): z4 = y3 = (0,-1,0),
///   x4 = x3 = (0,0,1), y4 = -z3.
/// - frame 5: Rz(-pi/2) then Rx(pi/2), no offsets: o5 = o4; z5 = -(Rz(-pi/2) y4) = -x4 = (0,0,-1).
/// - frame 6: d = 0.10 along z5: o6 = (0.89, 0, 1.42); Rz(pi) keeps z6 = z5 = (0,0,-1).
///
/// So the tool point is at (0.15 + 0.74, 0, 0.65 + 0.77 + 0.10 - 0.10) = (0.89, 0, 1.42) with
/// the tool axis pointing straight down.
#[test]
fn m16ib_home_posture_by_hand() {
    let robot = m16ib();
    let kin = robot.forward_kinematics(&robot.home());
    let tol = 1e-12;
    assert_vec_close(
        &robot.tool_point(&kin),
        [0.89, 0.0, 1.42],
        tol,
        "tool point",
    );
    assert_vec_close(&kin.z_axis(6), [0.0, 0.0, -1.0], tol, "tool axis");
    assert_vec_close(&kin.origin(1), [0.15, 0.0, 0.65], tol, "o1");
    assert_vec_close(&kin.origin(2), [0.15, 0.0, 1.42], tol, "o2");
    assert_vec_close(&kin.origin(3), [0.15, 0.0, 1.52], tol, "o3");
    assert_vec_close(&kin.origin(4), [0.89, 0.0, 1.52], tol, "o4");
    assert_vec_close(&kin.z_axis(0), [0.0, 0.0, 1.0], tol, "joint 1 axis");
    assert_vec_close(&kin.z_axis(1), [0.0, -1.0, 0.0], tol, "joint 2 axis");
    assert_vec_close(&kin.z_axis(3), [1.0, 0.0, 0.0], tol, "joint 4 axis");
    assert_vec_close(&kin.z_axis(4), [0.0, -1.0, 0.0], tol, "joint 5 axis");
    // Capsule 2 (index 1) in frame 2: o2 + s x2 - 0.15 z2 = (0.15, 0.15, 1.42 + s), s = -0.75, 0.
    let upper_arm = robot.capsule_world(&kin, 1);
    assert_vec_close(&upper_arm.segment.a, [0.15, 0.15, 0.67], tol, "capsule 2 a");
    assert_vec_close(&upper_arm.segment.b, [0.15, 0.15, 1.42], tol, "capsule 2 b");
    assert_eq!(upper_arm.radius, 0.13);
}

#[test]
fn planar2_home_by_hand() {
    let robot = planar2();
    let (q1, q2) = (0.5_f64, 0.8_f64);
    assert_eq!(robot.home().as_slice()[..2], [q1, q2]);
    let kin = robot.forward_kinematics(&robot.home());
    let elbow = [-0.3 + 0.32 * q1.cos(), -0.3 + 0.32 * q1.sin(), 0.0];
    let tool = [
        elbow[0] + 0.215 * (q1 + q2).cos(),
        elbow[1] + 0.215 * (q1 + q2).sin(),
        0.0,
    ];
    assert_vec_close(&robot.tool_point(&kin), tool, 1e-12, "tool point");
    // The capsules run exactly along the links: base to elbow, elbow to tool.
    let link1 = robot.capsule_world(&kin, 0);
    let link2 = robot.capsule_world(&kin, 1);
    assert_vec_close(&link1.segment.a, [-0.3, -0.3, 0.0], 1e-12, "link 1 start");
    assert_vec_close(&link1.segment.b, elbow, 1e-12, "link 1 end");
    assert_vec_close(&link2.segment.a, elbow, 1e-12, "link 2 start");
    assert_vec_close(&link2.segment.b, tool, 1e-12, "link 2 end");
    assert_eq!(link1.radius, 0.04);
}

#[test]
fn capsule_world_matches_hand_frames_at_random_postures() {
    let mut rng = StdRng::seed_from_u64(3);
    for robot in [m16ib(), planar2()] {
        for _ in 0..10 {
            let q = random_posture(&robot, &mut rng);
            let kin = robot.forward_kinematics(&q);
            let frames = hand_frames(robot.description(), &q);
            for index in 0..robot.capsule_count() {
                let described = robot.capsule(index);
                let world = robot.capsule_world(&kin, index);
                let a = transform_point(&frames[described.link], &described.p1);
                let b = transform_point(&frames[described.link], &described.p2);
                assert_vec_close(&world.segment.a, a, 1e-12, "capsule a");
                assert_vec_close(&world.segment.b, b, 1e-12, "capsule b");
                assert_eq!(world.radius, described.radius);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Jacobians against finite differences.

/// World position of the point `local` fixed in frame `link` at posture `q`.
fn material_point(robot: &Robot, q: &JointVector, link: usize, local: &Point3<f64>) -> Vec3 {
    (robot.forward_kinematics(q).frames[link] * local).coords
}

/// Points to test in a link: the capsule endpoints and one random point near the link.
fn test_points(robot: &Robot, rng: &mut StdRng) -> Vec<(usize, Point3<f64>)> {
    let mut points = Vec::new();
    for index in 0..robot.capsule_count() {
        let capsule = robot.capsule(index);
        points.push((capsule.link, Point3::from(capsule.p1)));
        points.push((capsule.link, Point3::from(capsule.p2)));
        let random = Point3::new(
            rng.gen_range(-0.5..0.5),
            rng.gen_range(-0.5..0.5),
            rng.gen_range(-0.5..0.5),
        );
        points.push((capsule.link, random));
    }
    points
}

fn assert_relative(actual: &PointJacobian, expected: &PointJacobian, tolerance: f64, what: &str) {
    let error = (actual - expected).norm();
    let scale = expected.norm().max(1e-3);
    assert!(
        error <= tolerance * scale,
        "{what}: relative error {:e}\nactual {actual}\nexpected {expected}",
        error / scale
    );
}

/// Every robot at ten random postures and speeds (from `seed`), with the test points of every
/// link: `check(robot, q, dq, link, point in the link frame)`.
fn at_random_points(
    seed: u64,
    mut check: impl FnMut(&Robot, &JointVector, &JointVector, usize, &Point3<f64>),
) {
    let mut rng = StdRng::seed_from_u64(seed);
    for robot in [m16ib(), planar2()] {
        for _ in 0..10 {
            let q = random_posture(&robot, &mut rng);
            let dq = random_speeds(&robot, &mut rng);
            for (link, local) in test_points(&robot, &mut rng) {
                check(&robot, &q, &dq, link, &local);
            }
        }
    }
}

/// The derivative along `q` of a material point's world position, by central differences.
fn numeric_point_jacobian(
    robot: &Robot,
    q: &JointVector,
    link: usize,
    local: &Point3<f64>,
) -> PointJacobian {
    let h = 1e-6;
    let mut numeric = PointJacobian::zeros();
    for i in 0..robot.dof() {
        let mut plus = *q;
        let mut minus = *q;
        plus[i] += h;
        minus[i] -= h;
        let column = (material_point(robot, &plus, link, local)
            - material_point(robot, &minus, link, local))
            / (2.0 * h);
        numeric.set_column(i, &column);
    }
    numeric
}

#[test]
fn point_jacobian_matches_central_differences() {
    at_random_points(4, |robot, q, _, link, local| {
        let kin = robot.forward_kinematics(q);
        let p_world = (kin.frames[link] * local).coords;
        let jacobian = robot.point_jacobian(&kin, link, &p_world);
        let numeric = numeric_point_jacobian(robot, q, link, local);
        let what = format!("{} link {link}", robot.name());
        assert_relative(&jacobian, &numeric, 1e-6, &what);
        for i in link..MAX_DOF {
            assert_eq!(
                jacobian.column(i).norm(),
                0.0,
                "column {i} past link {link}"
            );
        }
    });
}

#[test]
fn point_jacobian_dot_matches_central_differences_along_a_trajectory() {
    let h = 1e-6;
    at_random_points(5, |robot, q0, dq, link, local| {
        let jacobian_at = |t: f64| {
            let kin: Kinematics = robot.forward_kinematics(&(q0 + dq * t));
            let p_world = (kin.frames[link] * local).coords;
            robot.point_jacobian(&kin, link, &p_world)
        };
        let kin = robot.forward_kinematics(q0);
        let p_world = (kin.frames[link] * local).coords;
        let rate = robot.point_jacobian_dot(&kin, dq, link, &p_world);
        let numeric = (jacobian_at(h) - jacobian_at(-h)) / (2.0 * h);
        let what = format!("{} link {link}", robot.name());
        assert_relative(&rate, &numeric, 1e-6, &what);
    });
}

/// The bias accelerations `J' dq` of both endpoints, summed without forming `J'`, are bit for
/// bit the product of each point's Jacobian rate with `dq` (the same arithmetic in the same
/// order), at random postures, speeds and points of every link.
#[test]
fn segment_bias_accelerations_equal_the_jacobian_rate_times_the_speeds() {
    let mut rng = StdRng::seed_from_u64(6);
    for robot in [m16ib(), planar2()] {
        for _ in 0..20 {
            let kin = robot.forward_kinematics(&random_posture(&robot, &mut rng));
            let dq = random_speeds(&robot, &mut rng);
            let points = test_points(&robot, &mut rng);
            for pair in points.windows(2) {
                let [(link, a), (_, b)] = [pair[0], pair[1]];
                let a = (kin.frames[link] * a).coords;
                let b = (kin.frames[link] * b).coords;
                // The whole chain's velocities serve every link.
                let chain = robot.chain_velocities(&kin, &dq);
                let [bias_a, bias_b] =
                    robot.segment_bias_accelerations(&kin, &chain, &dq, link, [&a, &b]);
                let bits = |v: &Vec3| v.map(f64::to_bits);
                let product = |p: &Vec3| bits(&(robot.point_jacobian_dot(&kin, &dq, link, p) * dq));
                assert_eq!(bits(&bias_a), product(&a), "{} link {link}", robot.name());
                assert_eq!(bits(&bias_b), product(&b), "{} link {link}", robot.name());
            }
        }
    }
}

#[test]
fn base_frame_points_do_not_move() {
    let robot = m16ib();
    let kin = robot.forward_kinematics(&robot.home());
    let p = Vec3::new(0.3, -0.2, 0.1);
    let dq = joint_vector(&[1.0; 6]);
    assert_eq!(robot.point_jacobian(&kin, 0, &p), PointJacobian::zeros());
    assert_eq!(
        robot.point_jacobian_dot(&kin, &dq, 0, &p),
        PointJacobian::zeros()
    );
}

// ---------------------------------------------------------------------------------------------
// Planar 2-link dynamics.

/// Reference case A parameters, typed in again here rather than read from the robot.
const L: [f64; 2] = [0.32, 0.215];
const LINK_MASS: [f64; 2] = [6.83, 3.29];
const LINK_INERTIA: [f64; 2] = [0.123, 0.028];
const MOTOR_MASS: [f64; 2] = [5.56, 1.05];

/// Kinetic energy from first principles: point masses and link centres of mass in the plane,
/// velocities by central differences of their positions along q + dq t, plus link spin.
fn kinetic_energy_from_bodies(q: &JointVector, dq: &JointVector) -> f64 {
    let positions = |t: f64| {
        let (a1, a2) = (q[0] + dq[0] * t, q[0] + q[1] + (dq[0] + dq[1]) * t);
        let elbow = [L[0] * a1.cos(), L[0] * a1.sin()];
        let com1 = [elbow[0] / 2.0, elbow[1] / 2.0];
        let com2 = [
            elbow[0] + L[1] / 2.0 * a2.cos(),
            elbow[1] + L[1] / 2.0 * a2.sin(),
        ];
        let tip = [elbow[0] + L[1] * a2.cos(), elbow[1] + L[1] * a2.sin()];
        [com1, com2, elbow, tip]
    };
    let h = 1e-6;
    let (plus, minus) = (positions(h), positions(-h));
    let masses = [LINK_MASS[0], LINK_MASS[1], MOTOR_MASS[0], MOTOR_MASS[1]];
    let translational: f64 = (0..4)
        .map(|k| {
            let vx = (plus[k][0] - minus[k][0]) / (2.0 * h);
            let vy = (plus[k][1] - minus[k][1]) / (2.0 * h);
            0.5 * masses[k] * (vx * vx + vy * vy)
        })
        .sum();
    let spin =
        0.5 * LINK_INERTIA[0] * dq[0].powi(2) + 0.5 * LINK_INERTIA[1] * (dq[0] + dq[1]).powi(2);
    translational + spin
}

fn kinetic_energy(robot: &Robot, q: &JointVector, dq: &JointVector) -> f64 {
    0.5 * dq.dot(&(robot.mass_matrix(q).unwrap() * dq))
}

#[test]
fn planar2_mass_matrix_is_symmetric_positive_definite() {
    let robot = planar2();
    let mut rng = StdRng::seed_from_u64(6);
    for _ in 0..50 {
        let q = random_posture(&robot, &mut rng);
        let m = robot.mass_matrix(&q).unwrap();
        assert_eq!(m, m.transpose());
        let block = Matrix2::new(m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]);
        let eigen = block.symmetric_eigenvalues();
        assert!(
            eigen.min() > 0.0,
            "eigenvalues {eigen:?} at q = {:?}",
            q.as_slice()
        );
        let outside: f64 = (0..MAX_DOF)
            .flat_map(|r| (0..MAX_DOF).map(move |c| (r, c)))
            .filter(|&(r, c)| r >= 2 || c >= 2)
            .map(|(r, c)| m[(r, c)].abs())
            .sum();
        assert_eq!(outside, 0.0);
    }
}

/// Fifty random postures and speeds of planar2 drawn from `seed`: `check(robot, rng, q, dq)`,
/// the generator left for further draws.
fn planar2_random_states(
    seed: u64,
    mut check: impl FnMut(&Robot, &mut StdRng, JointVector, JointVector),
) {
    let robot = planar2();
    let mut rng = StdRng::seed_from_u64(seed);
    for _ in 0..50 {
        let q = random_posture(&robot, &mut rng);
        let dq = random_speeds(&robot, &mut rng);
        check(&robot, &mut rng, q, dq);
    }
}

#[test]
fn planar2_kinetic_energy_matches_body_model() {
    planar2_random_states(7, |robot, _, q, dq| {
        let from_matrix = kinetic_energy(robot, &q, &dq);
        let from_bodies = kinetic_energy_from_bodies(&q, &dq);
        let relative = (from_matrix - from_bodies).abs() / from_bodies;
        assert!(
            relative < 1e-8,
            "kinetic energy {from_matrix} vs {from_bodies} (rel {relative:e})"
        );
    });
}

#[test]
fn planar2_bias_forces_are_christoffel_coriolis_of_mass_matrix() {
    let h = 1e-6;
    planar2_random_states(8, |robot, _, q, dq| {
        // dm[k][(i, j)] = dM_ij / dq_k by central differences.
        let dm: Vec<_> = (0..2)
            .map(|k| {
                let (mut plus, mut minus) = (q, q);
                plus[k] += h;
                minus[k] -= h;
                (robot.mass_matrix(&plus).unwrap() - robot.mass_matrix(&minus).unwrap()) / (2.0 * h)
            })
            .collect();
        let bias = robot.bias_forces(&q, &dq).unwrap();
        for k in 0..2 {
            let mut coriolis = 0.0;
            for i in 0..2 {
                for j in 0..2 {
                    let gamma = 0.5 * (dm[j][(k, i)] + dm[i][(k, j)] - dm[k][(i, j)]);
                    coriolis += gamma * dq[i] * dq[j];
                }
            }
            let scale = bias.norm().max(1e-3);
            assert!(
                (bias[k] - coriolis).abs() <= 1e-7 * scale,
                "N[{k}] = {} vs Christoffel {coriolis}",
                bias[k]
            );
        }
        assert_eq!(bias.rows(2, MAX_DOF - 2).norm(), 0.0);
    });
}

#[test]
fn planar2_free_motion_conserves_energy_and_shoulder_momentum() {
    let robot = planar2();
    let zero = JointVector::zeros();
    let accel = |q: &JointVector, dq: &JointVector| robot.forward_dynamics(q, dq, &zero).unwrap();
    let mut q = robot.home();
    let mut dq = joint_vector(&[1.0, -1.5]);
    let energy0 = kinetic_energy(&robot, &q, &dq);
    // q1 is cyclic (M does not depend on it), so its generalized momentum (M dq)_1 is conserved.
    let momentum0 = (robot.mass_matrix(&q).unwrap() * dq)[0];
    let q2_start = q[1];
    let mut q2_range: f64 = 0.0;
    let h = 1e-3;
    for _ in 0..2000 {
        common::rk4_step(&mut q, &mut dq, h, accel);
        q2_range = q2_range.max((q[1] - q2_start).abs());
    }
    // The elbow really moved, so the Coriolis terms were exercised.
    assert!(q2_range > 1.0, "elbow moved only {q2_range} rad");
    let energy = kinetic_energy(&robot, &q, &dq);
    let momentum = (robot.mass_matrix(&q).unwrap() * dq)[0];
    assert!(
        ((energy - energy0) / energy0).abs() < 1e-8,
        "energy {energy0} -> {energy}"
    );
    assert!(
        ((momentum - momentum0) / momentum0).abs() < 1e-8,
        "momentum {momentum0} -> {momentum}"
    );
}

#[test]
fn planar2_forward_dynamics_inverts_the_equation_of_motion() {
    planar2_random_states(9, |robot, rng, q, dq| {
        let u = joint_vector(&[rng.gen_range(-5.0..5.0), rng.gen_range(-2.0..2.0)]);
        let ddq = robot.forward_dynamics(&q, &dq, &u).unwrap();
        let residual =
            robot.mass_matrix(&q).unwrap() * ddq + robot.bias_forces(&q, &dq).unwrap() - u;
        assert!(residual.norm() < 1e-12, "residual {residual}");
    });
}

#[test]
fn m16ib_is_a_double_integrator_without_dynamics() {
    let robot = m16ib();
    assert_eq!(robot.input_kind(), InputKind::Acceleration);
    let q = robot.home();
    let dq = JointVector::zeros();
    let u = JointVector::from_fn(|i, _| i as f64 + 1.0);
    let ddq = robot.forward_dynamics(&q, &dq, &u).unwrap();
    assert_eq!(ddq, joint_vector(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]));
    assert_eq!(
        robot.mass_matrix(&q),
        Err(RobotError::NoDynamics("m16ib".into()))
    );
    assert_eq!(
        robot.bias_forces(&q, &dq),
        Err(RobotError::NoDynamics("m16ib".into()))
    );
}

// ---------------------------------------------------------------------------------------------
// Built-in descriptions.

#[test]
fn m16ib_description_is_the_reference_table() {
    let robot = m16ib();
    let d = robot.description();
    let table: Vec<[f64; 3]> = d.joints.iter().map(dh).collect();
    assert_eq!(
        table,
        vec![
            [0.65, 0.15, FRAC_PI_2],
            [0.0, 0.77, 0.0],
            [0.0, 0.10, FRAC_PI_2],
            [0.74, 0.0, -FRAC_PI_2],
            [0.0, 0.0, FRAC_PI_2],
            [0.10, 0.0, 0.0],
        ]
    );
    assert_eq!(
        robot.home(),
        joint_vector(&[0.0, FRAC_PI_2, 0.0, 0.0, -FRAC_PI_2, PI])
    );
    assert_eq!(
        robot.q_min(),
        joint_vector(&[-PI, 0.0, -PI, -PI, -FRAC_PI_2, -PI])
    );
    assert_eq!(
        robot.q_max(),
        joint_vector(&[PI, PI, PI, PI, FRAC_PI_2, PI])
    );
    assert_eq!(
        robot.dq_max(),
        joint_vector(&[1.0, 1.0, 1.0, 1.0, 0.5, 0.5])
    );
    assert_eq!(robot.u_max(), joint_vector(&[10.0; 6]));
    assert_eq!(d.base, [0.0; 3]);
    assert_eq!(robot.sample_time(), 0.05);
    let capsules: Vec<_> = d
        .capsules
        .iter()
        .map(|c| (c.link, c.p1, c.p2, c.radius))
        .collect();
    assert_eq!(
        capsules,
        vec![
            (1, [0.0, 0.0, -0.10], [0.0, 0.0, 0.10], 0.15),
            (2, [-0.75, 0.0, -0.15], [0.0, 0.0, -0.15], 0.13),
            (3, [-0.03, 0.0, 0.05], [-0.03, 0.0, 0.05], 0.22),
            (4, [0.0, 0.0, 0.0], [0.0, 0.55, 0.0], 0.11),
            (5, [0.0, 0.0, -0.05], [0.0, 0.0, 0.11], 0.07),
            (6, [-0.11, 0.0, 0.09], [-0.11, 0.0, 0.09], 0.11),
        ]
    );
}

#[test]
fn planar2_description_is_the_reference_case() {
    let robot = planar2();
    let d = robot.description();
    assert_eq!(robot.input_kind(), InputKind::Torque);
    assert_eq!(d.base, [-0.3, -0.3, 0.0]);
    assert_eq!(robot.u_max(), joint_vector(&[5.0, 2.0]));
    assert_eq!(robot.dq_max(), joint_vector(&[1.0, 1.0]));
    assert_eq!(robot.q_min(), joint_vector(&[-PI, -PI]));
    assert_eq!(robot.q_max(), joint_vector(&[PI, PI]));
    let Some(Dynamics::Planar2(dynamics)) = d.dynamics.as_ref() else {
        panic!("planar2 has planar dynamics")
    };
    assert_eq!(dynamics.link_lengths, L);
    assert_eq!(dynamics.link_masses, LINK_MASS);
    assert_eq!(dynamics.link_inertias, LINK_INERTIA);
    assert_eq!(dynamics.motor_masses, MOTOR_MASS);
    // Stretched out, the tool is l1 + l2 = 0.535 m from the base (REFERENCE.md quotes 0.55 m for the paper's arm).
    let kin = robot.forward_kinematics(&JointVector::zeros());
    let reach = robot.tool_point(&kin) - Vec3::new(-0.3, -0.3, 0.0);
    assert!((reach.norm() - 0.535).abs() < 1e-15);
}

#[test]
fn builtins_round_trip_through_json() {
    for name in ["m16ib", "planar2"] {
        let robot = Robot::builtin(name).unwrap();
        let text = serde_json::to_string_pretty(robot.description()).unwrap();
        let again = Robot::from_json(&text).unwrap();
        assert_eq!(again.description(), robot.description());
        assert_eq!(again.name(), name);
    }
}

#[test]
fn unknown_builtin_is_rejected() {
    assert_eq!(
        Robot::builtin("kuka").unwrap_err(),
        RobotError::UnknownBuiltin("kuka".into())
    );
}

// ---------------------------------------------------------------------------------------------
// Validation: one test per class of invalid description.

/// Apply `edit` to the description of a built-in and expect `Invalid` naming `field`.
fn assert_invalid(builtin: &str, field: &str, edit: impl FnOnce(&mut RobotDescription)) {
    let mut description = Robot::builtin(builtin).unwrap().description().clone();
    edit(&mut description);
    match Robot::new(description) {
        Err(RobotError::Invalid(text)) => {
            assert!(text.contains(field), "'{text}' does not name '{field}'")
        }
        other => panic!("expected Invalid naming {field}, got {other:?}"),
    }
}

#[test]
fn rejects_joint_count_outside_range() {
    assert_invalid("m16ib", "joints", |d| d.joints.clear());
    assert_invalid("m16ib", "joints", |d| {
        let extra = d.joints[0].clone();
        d.joints.extend(std::iter::repeat_n(extra, 3));
        d.home.extend([0.0; 3]);
    });
}

#[test]
fn rejects_non_finite_numbers() {
    assert_invalid("m16ib", "joints[2].d", |d| {
        *dh_mut(&mut d.joints[2]).0 = f64::NAN
    });
    assert_invalid("m16ib", "joints[0].alpha", |d| {
        *dh_mut(&mut d.joints[0]).2 = f64::INFINITY
    });
    assert_invalid("m16ib", "joints[1].q_max", |d| {
        d.joints[1].q_max = f64::INFINITY
    });
    assert_invalid("m16ib", "capsules[3].p2[1]", |d| {
        d.capsules[3].p2[1] = f64::NAN
    });
    assert_invalid("m16ib", "capsules[0].radius", |d| {
        d.capsules[0].radius = f64::NAN
    });
    assert_invalid("m16ib", "base[2]", |d| d.base[2] = f64::NEG_INFINITY);
    assert_invalid("m16ib", "home[4]", |d| d.home[4] = f64::NAN);
    assert_invalid("m16ib", "sample_time", |d| d.sample_time = f64::NAN);
    assert_invalid("planar2", "dynamics.link_masses[1]", |d| {
        planar2_mut(d).link_masses[1] = f64::NAN
    });
}

#[test]
fn rejects_capsule_on_missing_frame() {
    assert_invalid("m16ib", "capsules[5].link", |d| d.capsules[5].link = 7);
}

#[test]
fn rejects_negative_radius() {
    assert_invalid("m16ib", "capsules[2].radius", |d| {
        d.capsules[2].radius = -0.01
    });
}

#[test]
fn rejects_missing_capsules() {
    assert_invalid("planar2", "capsules", |d| d.capsules.clear());
}

#[test]
fn rejects_empty_joint_range() {
    assert_invalid("m16ib", "joints[3]: q_min", |d| {
        d.joints[3].q_min = d.joints[3].q_max
    });
}

#[test]
fn rejects_non_positive_speed_limit() {
    assert_invalid("m16ib", "joints[4].dq_max", |d| d.joints[4].dq_max = 0.0);
}

#[test]
fn rejects_non_positive_input_bound() {
    assert_invalid("planar2", "joints[1].u_max", |d| d.joints[1].u_max = -2.0);
}

#[test]
fn rejects_home_of_wrong_length() {
    assert_invalid("m16ib", "home", |d| {
        d.home.pop();
    });
}

#[test]
fn rejects_home_outside_limits() {
    assert_invalid("m16ib", "home[1]", |d| d.home[1] = -0.1);
}

#[test]
fn rejects_non_positive_sample_time() {
    assert_invalid("m16ib", "sample_time", |d| d.sample_time = 0.0);
}

#[test]
fn rejects_torque_input_without_dynamics() {
    assert_invalid("planar2", "dynamics", |d| d.dynamics = None);
    assert_invalid("m16ib", "dynamics", |d| d.input = InputKind::Torque);
}

#[test]
fn rejects_planar_dynamics_on_wrong_chain() {
    assert_invalid("planar2", "exactly 2 joints", |d| {
        d.joints.push(d.joints[1].clone());
        d.home.push(0.0);
    });
    assert_invalid("planar2", "joints[1].alpha", |d| {
        *dh_mut(&mut d.joints[1]).2 = 0.1
    });
    assert_invalid("planar2", "dynamics.link_lengths[0]", |d| {
        *dh_mut(&mut d.joints[0]).1 = 0.3
    });
}

#[test]
fn rejects_singular_or_negative_dynamics() {
    assert_invalid("planar2", "dynamics.motor_masses[0]", |d| {
        planar2_mut(d).motor_masses[0] = -1.0
    });
    assert_invalid("planar2", "singular", |d| {
        let dynamics = planar2_mut(d);
        dynamics.link_masses = [0.0; 2];
        dynamics.link_inertias = [0.0; 2];
        dynamics.motor_masses = [0.0; 2];
    });
}

#[test]
fn rejects_dynamics_on_acceleration_robot() {
    let dynamics = planar2().description().dynamics.clone();
    assert_invalid("m16ib", "dynamics", |d| d.dynamics = dynamics);
}

#[test]
fn rejects_name_unfit_for_model_identifier() {
    assert_invalid("m16ib", "name", |d| d.name = "m16 ib".into());
    assert_invalid("m16ib", "name", |d| d.name.clear());
}

#[test]
fn rejects_bad_json() {
    assert!(matches!(Robot::from_json("{"), Err(RobotError::Json(_))));
    let text = serde_json::to_string(m16ib().description()).unwrap();
    let misspelt = text.replace("\"sample_time\"", "\"sampletime\"");
    assert!(matches!(
        Robot::from_json(&misspelt),
        Err(RobotError::Json(_))
    ));
    let extra = text.replacen('{', "{\"bse\": [1, 2, 3], ", 1);
    match Robot::from_json(&extra) {
        Err(RobotError::Json(text)) => assert!(text.contains("bse"), "{text}"),
        other => panic!("unknown field accepted: {other:?}"),
    }
}
