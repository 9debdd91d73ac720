//! URDF import against independent truths: the DH description of the M16iB and a URDF written
//! for the same robot drive identical controllers; random URDF-style chains against finite
//! differences; STL reading (binary and ASCII) and capsule fitting against containment; every
//! bad input gives an error naming the element. (pinocchio checks of real URDFs are in
//! tests/python/test_urdf_pinocchio.py.)

mod common;

use std::path::{Path, PathBuf};

use corobot_safety::geometry::{CapsuleMotion, Vec3};
use corobot_safety::human::{body10_motion, HumanDescription, HumanPose, HumanPoseRate};
use corobot_safety::robot::capsule_fit::fit_capsule;
use corobot_safety::robot::stl::parse_stl;
use corobot_safety::robot::urdf::{UrdfError, UrdfOptions};
use corobot_safety::robot::urdf_capsules::import_urdf;
use corobot_safety::robot::{InputKind, JointVector, Robot};
use corobot_safety::safety::{
    braking_limits, Braking, Controller, ControllerInputs, SafetySettings, Status,
};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

fn m16ib_from_urdf() -> Robot {
    let options = UrdfOptions {
        tip_link: Some("frame_6".into()),
        name: Some("m16ib".into()),
        ..UrdfOptions::default()
    };
    let capsules = repo("robots/m16ib_capsules.json");
    let imported = import_urdf(&repo("robots/m16ib.urdf"), &options, Some(&capsules)).unwrap();
    Robot::new(imported.description).unwrap()
}

fn controller(robot: Robot) -> Controller {
    let human = HumanDescription::body10();
    Controller::new(robot, common::human_settings(&human, 0.05)).unwrap()
}

fn random_joints(rng: &mut StdRng, robot: &Robot, scale: f64) -> JointVector {
    let mut v = JointVector::zeros();
    for j in 0..robot.dof() {
        v[j] = rng.gen_range(-scale..scale);
    }
    v
}

#[test]
fn m16ib_dh_and_urdf_descriptions_give_identical_outputs() {
    let dh = Robot::builtin("m16ib").unwrap();
    let urdf = m16ib_from_urdf();
    assert_eq!(urdf.dof(), 6);
    for (a, b) in [
        (dh.q_min(), urdf.q_min()),
        (dh.q_max(), urdf.q_max()),
        (dh.dq_max(), urdf.dq_max()),
        (dh.u_max(), urdf.u_max()),
    ] {
        assert_eq!(a, b);
    }
    let (mut from_dh, mut from_urdf) = (controller(dh.clone()), controller(urdf.clone()));
    let mut rng = StdRng::seed_from_u64(16);
    let mut worst = 0.0_f64;
    let (mut active, mut braked_differently) = (0, 0);
    for step in 0..400 {
        let q = dh.home() + random_joints(&mut rng, &dh, 1.0);
        let mut inputs = ControllerInputs::new(10);
        inputs.q = q;
        inputs.dq = random_joints(&mut rng, &dh, 1.0);
        inputs.u_ref = random_joints(&mut rng, &dh, 10.0);
        let pose = HumanPose {
            x: rng.gen_range(0.3..2.0),
            y: rng.gen_range(-1.0..1.0),
            yaw: rng.gen_range(-3.0..3.0),
            arm_reach: rng.gen_range(0.0..1.0),
        };
        let rate = HumanPoseRate {
            x: rng.gen_range(-1.0..1.0),
            ..HumanPoseRate::default()
        };
        inputs.human = body10_motion(&pose, &rate).to_vec();
        let (a, b) = (from_dh.step(&inputs), from_urdf.step(&inputs));
        assert_eq!(a.status, b.status, "step {step}");
        assert_eq!(a.critical_robot, b.critical_robot, "step {step}");
        assert_eq!(a.critical_human, b.critical_human, "step {step}");
        assert_eq!(a.active, b.active, "step {step}");
        active += a.active as usize;
        for (x, y) in [(a.phi, b.phi), (a.d, b.d), (a.d_dot, b.d_dot)] {
            worst = worst.max((x - y).abs() / (1.0 + x.abs()));
        }
        // Where the rows can only be kept loosened to a braking input (relaxed or stopped,
        // humans deep inside the arm), that input is found by bisection on the loosening,
        // and a rounding difference can tip one of its feasibility tests: the two may then
        // brake differently. Everywhere else the outputs are the same to rounding.
        let du = (a.u - b.u).amax() / (1.0 + a.u.amax());
        if du > 1e-9 && matches!(a.status, Status::Relaxed | Status::NoFeasible) {
            braked_differently += 1;
        } else {
            worst = worst.max(du);
        }
        let (kin_dh, kin_urdf) = (dh.forward_kinematics(&q), urdf.forward_kinematics(&q));
        for i in 0..dh.capsule_count() {
            let (c, d) = (
                dh.capsule_world(&kin_dh, i),
                urdf.capsule_world(&kin_urdf, i),
            );
            assert!((c.segment.a - d.segment.a).norm() < 1e-12, "capsule {i}");
            assert!((c.segment.b - d.segment.b).norm() < 1e-12, "capsule {i}");
        }
        assert!((dh.tool_point(&kin_dh) - urdf.tool_point(&kin_urdf)).norm() < 1e-12);
    }
    println!("max relative output difference {worst:.1e}, {active} of 400 steps active");
    assert!(worst < 1e-9, "outputs differ by {worst}");
    assert!(
        braked_differently <= 4,
        "{braked_differently} of 400 steps braked differently"
    );
    assert!(
        active > 40,
        "the comparison must exercise the QP ({active} active steps)"
    );
}

#[test]
fn urdf_style_jacobians_and_their_rates_match_finite_differences() {
    let h = 1e-6;
    for seed in 0..24u64 {
        let mut rng = StdRng::seed_from_u64(seed);
        let dof = 1 + (seed as usize % 8);
        let robot = common::random_origin_robot(&mut rng, dof);
        let q = random_joints(&mut rng, &robot, 2.0);
        let dq = random_joints(&mut rng, &robot, 1.0);
        let kin = robot.forward_kinematics(&q);
        for link in 0..=dof {
            let local = nalgebra::Point3::new(0.2, -0.1, 0.15);
            let at = |q: &JointVector| (robot.forward_kinematics(q).frames[link] * local).coords;
            let p = at(&q);
            let jacobian = robot.point_jacobian(&kin, link, &p);
            // Velocity of the point along dq, by central differences of its position.
            let velocity = (at(&(q + dq * h)) - at(&(q - dq * h))) / (2.0 * h);
            assert!(
                (jacobian * dq - velocity).norm() < 1e-8,
                "seed {seed} link {link}"
            );
            // Rate of J along the motion, by central differences of J.
            let jac_at = |q: &JointVector| {
                let kin = robot.forward_kinematics(q);
                robot.point_jacobian(&kin, link, &(kin.frames[link] * local).coords)
            };
            let rate = (jac_at(&(q + dq * h)) - jac_at(&(q - dq * h))) / (2.0 * h);
            let analytic = robot.point_jacobian_dot(&kin, &dq, link, &p);
            assert!((analytic - rate).amax() < 1e-7, "seed {seed} link {link}");
        }
        // The tool point is the description's point in the last frame.
        let tool = (kin.frames[dof] * nalgebra::Point3::new(0.05, 0.0, 0.1)).coords;
        assert!((robot.tool_point(&kin) - tool).norm() < 1e-15);
    }
}

// ---------------------------------------------------------------------------------------------
// STL and capsule fitting.

/// A binary STL of `facets` (three vertices each).
fn binary_stl(facets: &[[Vec3; 3]]) -> Vec<u8> {
    let mut bytes = vec![0u8; 80];
    bytes.extend((facets.len() as u32).to_le_bytes());
    for facet in facets {
        bytes.extend([0u8; 12]);
        for v in facet {
            for c in v.iter() {
                bytes.extend((*c as f32).to_le_bytes());
            }
        }
        bytes.extend([0u8; 2]);
    }
    bytes
}

/// The same facets as an ASCII STL.
fn ascii_stl(facets: &[[Vec3; 3]]) -> String {
    let mut text = String::from("solid test\n");
    for facet in facets {
        text += "  facet normal 0 0 0\n    outer loop\n";
        for v in facet {
            let f = |c: f64| c as f32 as f64;
            text += &format!("      vertex {:e} {:e} {:e}\n", f(v.x), f(v.y), f(v.z));
        }
        text += "    endloop\n  endfacet\n";
    }
    text + "endsolid test\n"
}

fn random_facets(rng: &mut StdRng, count: usize, extent: Vec3) -> Vec<[Vec3; 3]> {
    let mut point = || {
        Vec3::new(
            rng.gen_range(-1.0..1.0) * extent.x,
            rng.gen_range(-1.0..1.0) * extent.y,
            rng.gen_range(-1.0..1.0) * extent.z,
        )
    };
    (0..count).map(|_| [point(), point(), point()]).collect()
}

#[test]
fn binary_and_ascii_stl_give_the_same_vertices() {
    let mut rng = StdRng::seed_from_u64(3);
    let facets = random_facets(&mut rng, 40, Vec3::new(0.3, 0.1, 0.05));
    let binary = parse_stl(&binary_stl(&facets)).unwrap();
    let ascii = parse_stl(ascii_stl(&facets).as_bytes()).unwrap();
    assert_eq!(binary.len(), 120);
    assert_eq!(binary, ascii);
    let expected: Vec<Vec3> = facets
        .iter()
        .flatten()
        .map(|v| v.map(|c| c as f32 as f64))
        .collect();
    assert_eq!(binary, expected);
    // A binary file whose header starts with "solid" is still binary.
    let mut tricky = binary_stl(&facets);
    tricky[..5].copy_from_slice(b"solid");
    assert_eq!(parse_stl(&tricky).unwrap(), binary);
    assert!(parse_stl(b"not a mesh").unwrap_err().contains("neither"));
    assert!(parse_stl(b"solid x\n vertex 1 2\n")
        .unwrap_err()
        .contains("line 2"));
    assert!(parse_stl(&binary_stl(&[]))
        .unwrap_err()
        .contains("no facets"));
}

#[test]
fn fitted_capsules_contain_every_point_of_every_family() {
    let families = [
        Vec3::new(0.5, 0.05, 0.05), // rod
        Vec3::new(0.3, 0.3, 0.01),  // plate
        Vec3::new(0.1, 0.1, 0.1),   // blob
        Vec3::new(0.2, 0.0, 0.0),   // collinear
        Vec3::new(0.02, 0.2, 0.08), // slab along y
    ];
    for (family, extent) in families.iter().enumerate() {
        for seed in 0..8u64 {
            let mut rng = StdRng::seed_from_u64(seed * 10 + family as u64);
            let rotation = nalgebra::Rotation3::from_euler_angles(
                rng.gen_range(-3.0..3.0),
                rng.gen_range(-1.5..1.5),
                rng.gen_range(-3.0..3.0),
            );
            let points: Vec<Vec3> = random_facets(&mut rng, 60, *extent)
                .iter()
                .flatten()
                .map(|p| rotation * p + Vec3::new(0.3, -0.2, 0.1))
                .collect();
            let capsule = fit_capsule(&points).unwrap();
            let worst = points
                .iter()
                .map(|p| capsule.axis_distance(p))
                .fold(0.0, f64::max);
            assert!(worst <= capsule.radius, "family {family} seed {seed}");
            // Tight: the farthest point touches the surface.
            assert!(
                worst >= capsule.radius - 1e-8,
                "family {family} seed {seed}"
            );
            // No larger than the sphere around the points' centroid.
            let centre = points.iter().sum::<Vec3>() / points.len() as f64;
            let sphere = points
                .iter()
                .map(|p| (p - centre).norm())
                .fold(0.0, f64::max);
            assert!(capsule.volume() <= 4.0 / 3.0 * std::f64::consts::PI * sphere.powi(3) * 1.0001);
        }
    }
    let single = fit_capsule(&[Vec3::new(1.0, 2.0, 3.0)]).unwrap();
    assert!(single.radius < 1e-8 && (single.p1 - Vec3::new(1.0, 2.0, 3.0)).norm() < 1e-12);
    assert!(fit_capsule(&[]).is_none());
    assert!(fit_capsule(&[Vec3::new(f64::NAN, 0.0, 0.0)]).is_none());
}

// ---------------------------------------------------------------------------------------------
// Bad input: every error names the element.

/// A two-joint arm with a branch (two leaves) and the given extra XML inside <robot>.
fn arm_urdf(extra: &str, second_joint_type: &str, limit: &str) -> String {
    format!(
        r#"<robot name="arm">
  <link name="base"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="5"/></joint>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <collision><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision></link>
  <joint name="j2" type="{second_joint_type}"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 1 0"/>{limit}</joint>
  <link name="l2"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.3"/></geometry></collision></link>
  <joint name="tool_joint" type="fixed"><parent link="l2"/><child link="tool"/><origin xyz="0 0 0.3" rpy="0 0 0"/></joint>
  <link name="tool"/>
  <joint name="camera_joint" type="fixed"><parent link="l1"/><child link="camera"/><origin xyz="0.1 0 0" rpy="0 0 0"/></joint>
  <link name="camera"/>
  {extra}
</robot>"#
    )
}

/// The good arm with one more link, `name`, fixed to l2 and carrying `geometry`.
fn with_collision_link(name: &str, geometry: &str) -> String {
    arm_urdf(
        &format!(
            r#"<link name="{name}"><collision><geometry>{geometry}</geometry></collision></link>
               <joint name="{name}_joint" type="fixed"><parent link="l2"/><child link="{name}"/></joint>"#
        ),
        "revolute",
        GOOD_LIMIT,
    )
}

const GOOD_LIMIT: &str = r#"<limit lower="-2" upper="2" velocity="1.5" effort="3"/>"#;

fn write(dir: &Path, name: &str, text: &[u8]) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("corobot_urdf_{test}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn import_error(urdf: &str, options: UrdfOptions, capsules: Option<&str>, test: &str) -> String {
    let dir = scratch(test);
    let path = write(&dir, "arm.urdf", urdf.as_bytes());
    let capsule_path = capsules.map(|c| write(&dir, "capsules.json", c.as_bytes()));
    let error = import_urdf(&path, &options, capsule_path.as_deref()).unwrap_err();
    std::fs::remove_dir_all(&dir).ok();
    error.to_string()
}

fn tip(link: &str) -> UrdfOptions {
    UrdfOptions {
        tip_link: Some(link.into()),
        ..UrdfOptions::default()
    }
}

#[test]
fn a_good_arm_imports_with_fitted_capsules_folded_links_and_its_limits() {
    let dir = scratch("good");
    let path = write(
        &dir,
        "arm.urdf",
        arm_urdf("", "continuous", GOOD_LIMIT).as_bytes(),
    );
    let options = UrdfOptions {
        input: InputKind::Torque,
        ..tip("tool")
    };
    let robot = import_urdf(&path, &options, None).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let d = &robot.description;
    assert_eq!(d.name, "arm");
    assert_eq!(d.joints.len(), 2);
    assert_eq!((d.joints[0].q_min, d.joints[0].q_max), (-1.0, 1.0));
    // Continuous: no position limit in practice.
    assert!(d.joints[1].q_max >= 1e3 && d.joints[1].q_min <= -1e3);
    assert_eq!((d.joints[1].dq_max, d.joints[1].u_max), (1.5, 3.0));
    assert_eq!(d.tool, [0.0, 0.0, 0.3]);
    assert_eq!(robot.fits.len(), 2);
    let camera = robot.chain.placement("camera", "test").unwrap();
    assert_eq!(camera.body, 1);
    // The cylinder's capsule is exact: its axis and radius.
    assert_eq!(d.capsules[0].p1, [0.0, 0.0, -0.15]);
    assert_eq!(d.capsules[0].radius, 0.05);
    let robot = Robot::new(d.clone()).unwrap();
    let m = robot.mass_matrix(&JointVector::zeros()).unwrap();
    assert!(m[(0, 0)] > 0.0 && m[(1, 1)] > 0.0);
}

#[test]
fn bad_inputs_give_errors_naming_the_element() {
    let good = arm_urdf("", "revolute", GOOD_LIMIT);
    let cases: Vec<(String, UrdfOptions, Option<&str>, &str)> = vec![
        (
            good.clone(),
            UrdfOptions::default(),
            None,
            "several leaves (camera, tool)",
        ),
        (
            good.clone(),
            tip("nope"),
            None,
            "tip link 'nope' is not a link",
        ),
        (
            good.clone(),
            UrdfOptions {
                base_link: Some("nowhere".into()),
                ..tip("tool")
            },
            None,
            "base link 'nowhere'",
        ),
        (
            good.clone(),
            UrdfOptions {
                base_link: Some("l2".into()),
                ..tip("camera")
            },
            None,
            "'camera' is not below base link 'l2'",
        ),
        (
            arm_urdf("", "prismatic", GOOD_LIMIT),
            tip("tool"),
            None,
            "joint 'j2': type Prismatic",
        ),
        (
            arm_urdf(
                "",
                "revolute",
                r#"<limit lower="1" upper="1" velocity="1" effort="1"/>"#,
            ),
            tip("tool"),
            None,
            "joint 'j2': <limit lower=\"1\" upper=\"1\"> is an empty range",
        ),
        (
            arm_urdf(
                "",
                "revolute",
                r#"<limit lower="-1" upper="1" velocity="0" effort="1"/>"#,
            ),
            tip("tool"),
            None,
            "joint 'j2': <limit velocity=\"0\">",
        ),
        (
            arm_urdf(
                "",
                "revolute",
                r#"<limit lower="-1" upper="1" velocity="1" effort="0"/>"#,
            ),
            UrdfOptions {
                input: InputKind::Torque,
                ..tip("tool")
            },
            None,
            "joint 'j2': <limit effort=\"0\">",
        ),
        (good.clone(), tip("base"), None, "has 0 movable joints"),
        (
            good.clone(),
            tip("tool"),
            Some(
                r#"{"capsules": [{"link": "elbow", "p1": [0,0,0], "p2": [0,0,0], "radius": 0.1}]}"#,
            ),
            "capsule link 'elbow' is not a link",
        ),
        (
            good.clone(),
            tip("tool"),
            Some(r#"{"capsules": [{"lnk": "l1"}]}"#),
            "capsules.json",
        ),
        (
            with_collision_link(
                "shell",
                r#"<mesh filename="package://arm_meshes/shell.stl"/>"#,
            ),
            tip("tool"),
            None,
            "link 'shell': mesh 'package://arm_meshes/shell.stl': unknown package 'arm_meshes'",
        ),
        (
            with_collision_link("shell", r#"<mesh filename="missing.stl"/>"#),
            tip("tool"),
            None,
            "link 'shell': mesh",
        ),
        (
            with_collision_link("shell", r#"<mesh filename="shell.dae"/>"#),
            tip("tool"),
            None,
            "link 'shell': mesh 'shell.dae' is not an STL file",
        ),
        (
            with_collision_link("ball", r#"<sphere radius="-0.1"/>"#),
            tip("tool"),
            None,
            "link 'ball': collision geometry radius = -0.1",
        ),
        (
            "<robot name=\"x\"><link></robot>".into(),
            tip("tool"),
            None,
            "URDF",
        ),
    ];
    for (k, (urdf, options, capsules, expected)) in cases.into_iter().enumerate() {
        let message = import_error(&urdf, options, capsules, &format!("bad{k}"));
        assert!(
            message.contains(expected),
            "case {k}: '{message}' does not contain '{expected}'"
        );
    }
}

#[test]
fn an_unreadable_mesh_file_is_named() {
    let dir = scratch("garbage_mesh");
    write(&dir, "shell.stl", b"garbage");
    let urdf = with_collision_link("shell", r#"<mesh filename="shell.stl"/>"#);
    let path = write(&dir, "arm.urdf", urdf.as_bytes());
    let error = import_urdf(&path, &tip("tool"), None).unwrap_err();
    std::fs::remove_dir_all(&dir).ok();
    assert!(matches!(error, UrdfError::Mesh { ref link, .. } if link == "shell"));
    assert!(error
        .to_string()
        .contains("shell.stl: not a binary or ASCII STL file"));
}

#[test]
fn more_than_eight_movable_joints_are_refused() {
    let mut urdf = String::from("<robot name=\"long\"><link name=\"l0\"/>");
    for k in 1..=9 {
        urdf += &format!(
            r#"<joint name="j{k}" type="revolute"><parent link="l{}"/><child link="l{k}"/>
               <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint><link name="l{k}"/>"#,
            k - 1
        );
    }
    urdf += "</robot>";
    let message = import_error(&urdf, UrdfOptions::default(), None, "long");
    assert!(
        message.contains("from 'l0' to 'l9' has 9 movable joints; 1..=8"),
        "{message}"
    );
}

/// A three-joint arm under gravity (a turntable, a shoulder and an elbow) whose speed limits
/// are `speed` times 1 rad/s (the elbow's 1.25 times that): fast joints for their effort
/// limits, so that at high `speed` gravity and the velocity-dependent forces leave no torque
/// to brake with at the URDF speed limit.
fn fast_arm(speed: f64) -> Robot {
    let link = |name: &str, com: f64, mass: f64, inertia: f64| {
        format!(
            r#"<link name="{name}"><inertial><origin xyz="0 0 {com}"/><mass value="{mass}"/>
               <inertia ixx="{inertia}" ixy="0" ixz="0" iyy="{inertia}" iyz="0" izz="0.01"/>
               </inertial><collision><geometry><cylinder radius="0.05" length="{len}"/>
               </geometry></collision></link>"#,
            len = 2.0 * com
        )
    };
    let joint = |name: &str,
                 parent: &str,
                 child: &str,
                 z: f64,
                 axis: &str,
                 lim: f64,
                 v: f64,
                 e: f64| {
        format!(
            r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>
               <origin xyz="0 0 {z}" rpy="0 0 0"/><axis xyz="{axis}"/>
               <limit lower="-{lim}" upper="{lim}" velocity="{v}" effort="{e}"/></joint>"#
        )
    };
    let urdf = format!(
        r#"<robot name="fast3"><link name="base"/>{}{}{}{}{}{}</robot>"#,
        joint("j1", "base", "l1", 0.1, "0 0 1", 2.5, speed, 40.0),
        link("l1", 0.1, 2.0, 0.02),
        joint("j2", "l1", "l2", 0.2, "0 1 0", 2.0, speed, 30.0),
        link("l2", 0.2, 3.0, 0.04),
        joint("j3", "l2", "l3", 0.4, "0 1 0", 2.5, 1.25 * speed, 12.0),
        link("l3", 0.15, 2.0, 0.02),
    );
    let dir = scratch(&format!("fast_{speed}"));
    let path = write(&dir, "arm.urdf", urdf.as_bytes());
    let options = UrdfOptions {
        input: InputKind::Torque,
        ..UrdfOptions::default()
    };
    let imported = import_urdf(&path, &options, None).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    Robot::new(imported.description).unwrap()
}

/// The speed limits of [`fast_arm`]: slow enough to brake from, and too fast.
const FAST_ARM_SPEEDS: [f64; 4] = [1.0, 3.0, 6.0, 12.0];

/// Per speed of [`FAST_ARM_SPEEDS`], the [`fast_arm`] and its braking limits.
fn fast_arms() -> impl Iterator<Item = (f64, Robot, Braking)> {
    FAST_ARM_SPEEDS.into_iter().map(|speed| {
        let robot = fast_arm(speed);
        let braking = braking_limits(&robot).unwrap();
        (speed, robot, braking)
    })
}

/// The largest torque, relative to the effort limit, that braking every joint at once at
/// `decel` (every sign pattern: the worst is at a corner, `|M a + N|` being convex in `a`)
/// needs at state (`q`, `dq`): `M(q) a + N(q, dq)` by the robot's dynamics.
fn braking_torque_share(
    robot: &Robot,
    q: &JointVector,
    dq: &JointVector,
    decel: &JointVector,
) -> f64 {
    let n = robot.dof();
    let (m, bias) = (
        robot.mass_matrix(q).unwrap(),
        robot.bias_forces(q, dq).unwrap(),
    );
    let u_max = robot.u_max();
    let mut worst = 0.0f64;
    for signs in 0..1usize << n {
        let a = JointVector::from_fn(|k, _| match k < n {
            true if signs >> k & 1 == 1 => decel[k],
            true => -decel[k],
            false => 0.0,
        });
        let u = m * a + bias;
        for j in 0..n {
            worst = worst.max(u[j].abs() / u_max[j]);
        }
    }
    worst
}

/// The largest [`braking_torque_share`] at `decel` over 4000 [`random_state`]s with speeds
/// within `dq_max`.
fn worst_braking_share(
    rng: &mut StdRng,
    robot: &Robot,
    dq_max: &JointVector,
    decel: &JointVector,
) -> f64 {
    (0..4000)
        .map(|_| {
            let (q, dq) = random_state(rng, robot, dq_max);
            braking_torque_share(robot, &q, &dq, decel)
        })
        .fold(0.0, f64::max)
}

/// A random state: positions within the limits, speeds within `dq_max`, a tenth of them at
/// a corner of the speed box.
fn random_state(
    rng: &mut StdRng,
    robot: &Robot,
    dq_max: &JointVector,
) -> (JointVector, JointVector) {
    let (lo, hi) = (robot.q_min(), robot.q_max());
    let corner = rng.gen_bool(0.1);
    let mut q = JointVector::zeros();
    let mut dq = JointVector::zeros();
    for j in 0..robot.dof() {
        q[j] = rng.gen_range(lo[j]..=hi[j]);
        dq[j] = match corner {
            true if rng.gen_bool(0.5) => dq_max[j],
            true => -dq_max[j],
            false => rng.gen_range(-dq_max[j]..=dq_max[j]),
        };
    }
    (q, dq)
}

/// Regression (issue 10): a torque robot that cannot brake from its URDF speed limit (the
/// Franka Panda) had its controller refused. Now the controller enforces a derated speed
/// limit, the fastest the bound can always brake from, and says so; a slow arm keeps its own.
#[test]
fn a_torque_arm_too_fast_to_brake_from_its_urdf_speed_limit_gets_a_derated_one() {
    for (speed, robot, braking) in fast_arms() {
        let settings = SafetySettings::new(vec![0.1], vec![0.05], robot.sample_time());
        Controller::new(robot.clone(), settings).unwrap();
        let f = braking.speed_fraction;
        assert!(f > 0.0 && f <= 1.0, "speed {speed}: fraction {f}");
        for j in 0..robot.dof() {
            assert!((braking.dq_max[j] - f * robot.dq_max()[j]).abs() <= 1e-12);
            assert!(braking.decel[j] > 0.0);
        }
        // Derated exactly where braking from the URDF limit is not available: some state at
        // the URDF speed limit needs more than the effort limits to brake at the same D.
        let mut rng = StdRng::seed_from_u64(speed.to_bits());
        let worst_at_urdf_speed =
            worst_braking_share(&mut rng, &robot, &robot.dq_max(), &braking.decel);
        println!(
            "speed {speed}: fraction {f:.3}, worst braking torque share at the URDF speed limit {worst_at_urdf_speed:.3}; {}",
            braking.summary(robot.dof())
        );
        assert_eq!(f < 1.0, speed >= 6.0, "speed {speed}: fraction {f}");
        let derated = f < 1.0;
        assert!(
            !derated || worst_at_urdf_speed > 1.0,
            "derated although braking was available"
        );
    }
}

#[test]
fn braking_at_the_derived_deceleration_needs_torques_within_the_effort_limits() {
    let mut rng = StdRng::seed_from_u64(10);
    for (speed, robot, braking) in fast_arms() {
        let worst = worst_braking_share(&mut rng, &robot, &braking.dq_max, &braking.decel);
        println!("speed {speed}: worst braking torque share {worst:.3}");
        assert!(
            worst <= 1.0,
            "speed {speed}: braking needs {worst} of the effort limit"
        );
    }
}

/// The arm's joints pushed at their effort limits into their position limits (the sign
/// alternating every 2 s) under its controller, the plant its rigid-body dynamics in 1 ms RK4
/// steps: every joint stays within its limits, and within the enforced speed limit.
#[test]
fn a_derated_torque_arm_pushed_into_its_limits_stays_within_them() {
    let robot = fast_arm(12.0);
    let braking = braking_limits(&robot).unwrap();
    let dt = robot.sample_time();
    let settings = SafetySettings::new(vec![0.1], vec![0.05], dt);
    let mut controller = Controller::new(robot.clone(), settings).unwrap();
    let mut inputs = ControllerInputs::new(1);
    inputs.human[0] = CapsuleMotion {
        a: Vec3::new(20.0, 20.0, 0.0),
        b: Vec3::new(20.0, 20.0, 1.8),
        va: Vec3::zeros(),
        vb: Vec3::zeros(),
    };
    let (mut q, mut dq) = (robot.home(), JointVector::zeros());
    let (mut beyond, mut fastest) = (f64::NEG_INFINITY, 0.0f64);
    let steps_per_sample = (dt / 1e-3).round() as usize;
    for k in 0..(8.0 / dt) as usize {
        inputs.q = q;
        inputs.dq = dq;
        let period = (k as f64 * dt / 2.0) as usize;
        let sign = if period.is_multiple_of(2) { 1.0 } else { -1.0 };
        inputs.u_ref = robot.u_max() * sign;
        let out = controller.step(&inputs);
        controller.commit(&inputs);
        assert_ne!(out.status, Status::InvalidInput);
        let f = |q: &JointVector, dq: &JointVector| robot.forward_dynamics(q, dq, &out.u).unwrap();
        let h = dt / steps_per_sample as f64;
        for _ in 0..steps_per_sample {
            common::rk4_step(&mut q, &mut dq, h, f);
            for j in 0..robot.dof() {
                beyond = beyond
                    .max(q[j] - robot.q_max()[j])
                    .max(robot.q_min()[j] - q[j]);
                fastest = fastest.max(dq[j].abs() / braking.dq_max[j]);
            }
        }
    }
    println!(
        "closest to a limit {:.4} rad inside; fastest {fastest:.3} of the enforced speed limit",
        -beyond
    );
    assert!(beyond <= 0.0, "a joint went {beyond} rad past its limit");
    assert!(
        fastest <= 1.01,
        "a joint reached {fastest} of the enforced speed limit"
    );
    // The pushes were real: the arm went at least half the enforced speed.
    assert!(fastest > 0.5);
}
