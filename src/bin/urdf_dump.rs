//! Dumps what the library computes for a URDF robot at given states, as JSON, so tests can
//! compare it with an independent implementation (pinocchio):
//!
//! `urdf_dump --urdf FILE.urdf [URDF options of package_fmus] < states.json`, with
//! `states.json` = `{"states": [{"q": [...], "dq": [...]}], "points": [[x, y, z], ...]}`
//! (`points`: material points in every link frame whose world position and Jacobian are
//! wanted). Output: link names, joint names and per state every link's world pose
//! (4x4, row-major), the world position and Jacobian of every point on every link, and, for
//! torque input, M(q) and N(q, dq). With `"braking": true` in the request, also the speed
//! limit the safety controller enforces and the braking deceleration it counts on.

use std::io::Read;
use std::path::PathBuf;
use std::process::ExitCode;

use corobot_safety::robot::urdf::{read_urdf_chain, UrdfChain, UrdfOptions};
use corobot_safety::robot::{InputKind, JointVector, Robot};
use corobot_safety::safety::braking_limits;
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Request {
    states: Vec<State>,
    #[serde(default)]
    points: Vec<[f64; 3]>,
    /// Whether to add the controller's braking limits (see `BrakingAnswer`).
    #[serde(default)]
    braking: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct State {
    q: Vec<f64>,
    #[serde(default)]
    dq: Vec<f64>,
}

#[derive(Serialize)]
struct Answer {
    joints: Vec<String>,
    links: Vec<String>,
    states: Vec<StateAnswer>,
    /// The controller's braking limits, when asked for.
    braking: Option<BrakingAnswer>,
}

/// The speed limit the safety controller enforces and the deceleration it counts on.
#[derive(Serialize)]
struct BrakingAnswer {
    /// Enforced speed limit per joint (rad/s).
    dq_max: Vec<f64>,
    /// Deceleration every joint can always brake with, all at once (rad/s^2).
    decel: Vec<f64>,
    /// Enforced over the URDF speed limit.
    speed_fraction: f64,
}

#[derive(Serialize)]
struct StateAnswer {
    /// Per link: 4x4 world pose, row-major.
    frames: Vec<Vec<f64>>,
    /// Per link, per point: world position.
    points: Vec<Vec<[f64; 3]>>,
    /// Per link, per point: 3 x dof Jacobian, row-major.
    jacobians: Vec<Vec<Vec<f64>>>,
    /// dof x dof, row-major (torque input only).
    mass_matrix: Option<Vec<f64>>,
    /// N(q, dq) (torque input only).
    bias_forces: Option<Vec<f64>>,
    /// Tool point (m).
    tool: [f64; 3],
}

fn parse_args() -> Result<(PathBuf, UrdfOptions), String> {
    let mut options = UrdfOptions::default();
    let mut urdf = None;
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let value = args.next().ok_or_else(|| format!("{flag} needs a value"))?;
        if flag == "--urdf" {
            urdf = Some(PathBuf::from(value));
        } else if !options.apply_cli_option(&flag, &value)? {
            return Err(format!("unknown argument '{flag}'"));
        }
    }
    Ok((urdf.ok_or("--urdf FILE is required")?, options))
}

fn joint_vector(values: &[f64]) -> JointVector {
    let mut v = JointVector::zeros();
    v.rows_mut(0, values.len()).copy_from_slice(values);
    v
}

/// What the library computes for one state.
fn state_answer(
    robot: &Robot,
    chain: &UrdfChain,
    state: &State,
    local_points: &[[f64; 3]],
) -> Result<StateAnswer, String> {
    let n = robot.dof();
    let (q, dq) = (joint_vector(&state.q), joint_vector(&state.dq));
    let kin = robot.forward_kinematics(&q);
    let mut answer = StateAnswer {
        frames: Vec::new(),
        points: Vec::new(),
        jacobians: Vec::new(),
        mass_matrix: None,
        bias_forces: None,
        tool: robot.tool_point(&kin).into(),
    };
    for link in &chain.links {
        let pose = kin.frames[link.body] * link.offset;
        answer
            .frames
            .push(pose.to_homogeneous().transpose().as_slice().to_vec());
        let mut points = Vec::new();
        let mut jacobians = Vec::new();
        for p in local_points {
            let world = (pose * Point3::from(*p)).coords;
            let jacobian = robot.point_jacobian(&kin, link.body, &world);
            points.push(world.into());
            let rows = (0..3)
                .flat_map(|r| (0..n).map(move |c| (r, c)))
                .map(|(r, c)| jacobian[(r, c)]);
            jacobians.push(rows.collect());
        }
        answer.points.push(points);
        answer.jacobians.push(jacobians);
    }
    if robot.input_kind() == InputKind::Torque {
        let m = robot.mass_matrix(&q).map_err(|e| e.to_string())?;
        let bias = robot.bias_forces(&q, &dq).map_err(|e| e.to_string())?;
        let block = (0..n).flat_map(|r| (0..n).map(move |c| (r, c)));
        answer.mass_matrix = Some(block.map(|(r, c)| m[(r, c)]).collect());
        answer.bias_forces = Some(bias.as_slice()[..n].to_vec());
    }
    Ok(answer)
}

/// The braking limits the safety controller of `robot` works with.
fn braking_answer(robot: &Robot) -> Result<BrakingAnswer, String> {
    let n = robot.dof();
    let braking = braking_limits(robot).map_err(|e| e.to_string())?;
    Ok(BrakingAnswer {
        dq_max: braking.dq_max.as_slice()[..n].to_vec(),
        decel: braking.decel.as_slice()[..n].to_vec(),
        speed_fraction: braking.speed_fraction,
    })
}

fn run() -> Result<String, String> {
    let (path, options) = parse_args()?;
    let chain = read_urdf_chain(&path, &options).map_err(|e| e.to_string())?;
    let mut description = chain.description.clone();
    // Kinematics and dynamics do not depend on the capsules; one keeps the robot valid.
    description.capsules = vec![corobot_safety::robot::LinkCapsule {
        link: 0,
        p1: [0.0; 3],
        p2: [0.0; 3],
        radius: 0.0,
    }];
    let robot = Robot::new(description).map_err(|e| e.to_string())?;
    let mut text = String::new();
    std::io::stdin()
        .read_to_string(&mut text)
        .map_err(|e| e.to_string())?;
    let request: Request = serde_json::from_str(&text).map_err(|e| e.to_string())?;
    let n = robot.dof();
    let mut states = Vec::new();
    for state in &request.states {
        if state.q.len() != n || !(state.dq.is_empty() || state.dq.len() == n) {
            return Err(format!("every state needs {n} q (and 0 or {n} dq)"));
        }
        states.push(state_answer(&robot, &chain, state, &request.points)?);
    }
    let answer = Answer {
        joints: robot
            .description()
            .joints
            .iter()
            .map(|j| j.name.clone())
            .collect(),
        links: chain.links.iter().map(|l| l.name.clone()).collect(),
        states,
        braking: match request.braking {
            true => Some(braking_answer(&robot)?),
            false => None,
        },
    };
    serde_json::to_string(&answer).map_err(|e| e.to_string())
}

fn main() -> ExitCode {
    match run() {
        Ok(json) => {
            println!("{json}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("urdf_dump: error: {e}");
            ExitCode::FAILURE
        }
    }
}
