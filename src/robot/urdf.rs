//! URDF import: the serial chain from a base link to a tip link as a [`RobotDescription`].
//!
//! Revolute and continuous joints become chain joints with their origin (`xyz`, `rpy`) and
//! axis as written; fixed joints are folded into the link before them; links hanging off the
//! chain move with the chain link they hang from (a movable joint there is locked at 0, e.g.
//! the Panda's fingers). Inertials of every link folded into a moving link are merged into it.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use thiserror::Error;

use super::description::{
    DhJoint, Dynamics, InputKind, JointGeometry, LinkInertial, RigidBodyDynamics, RobotDescription,
};
use super::rigid_body::MassProperties;
use super::stl::StlError;
use super::{RobotError, MAX_DOF};
use crate::geometry::Vec3;

/// Position range given to a continuous joint (rad): far beyond any motion, so no limit.
pub const CONTINUOUS_RANGE: f64 = 1.0e4;

/// Controller sample time of an imported robot (s).
pub const URDF_SAMPLE_TIME: f64 = 0.01;

/// Standard gravity (m/s^2), along -z of the world.
pub const GRAVITY: f64 = 9.81;

/// Why a URDF could not be imported; each names the element concerned.
#[derive(Debug, Error)]
pub enum UrdfError {
    /// The file could not be read or is not a URDF.
    #[error("URDF {path}: {reason}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// A link named on the command line or in a capsule file is not in the URDF.
    #[error("{role} '{name}' is not a link of the URDF (links: {known})")]
    MissingLink {
        /// What the link was asked for as.
        role: &'static str,
        /// The name given.
        name: String,
        /// The links there are.
        known: String,
    },
    /// The URDF has not exactly one root link.
    #[error("the URDF must have exactly one root link, found: {0}")]
    Roots(String),
    /// No tip was given and the chain branches.
    #[error("the tree below '{base}' has several leaves ({leaves}); choose one with --tip-link")]
    SeveralLeaves {
        /// The base link.
        base: String,
        /// The leaf links.
        leaves: String,
    },
    /// The tip is not below the base.
    #[error("tip link '{tip}' is not below base link '{base}'")]
    NotBelow {
        /// The base link.
        base: String,
        /// The tip link.
        tip: String,
    },
    /// A joint on the chain cannot be used as it is.
    #[error("joint '{joint}': {reason}")]
    Joint {
        /// The joint.
        joint: String,
        /// Why.
        reason: String,
    },
    /// Too many or no movable joints between base and tip.
    #[error("the chain from '{base}' to '{tip}' has {count} movable joints; 1..={MAX_DOF} are supported")]
    JointCount {
        /// The base link.
        base: String,
        /// The tip link.
        tip: String,
        /// Movable joints found.
        count: usize,
    },
    /// A mesh path uses a package with no `--package-path`.
    #[error("link '{link}': mesh '{filename}': unknown package '{package}' (give --package-path {package}=DIR)")]
    UnknownPackage {
        /// The link.
        link: String,
        /// The mesh file name as written in the URDF.
        filename: String,
        /// The package name.
        package: String,
    },
    /// A mesh could not be read.
    #[error("link '{link}': {source}")]
    Mesh {
        /// The link.
        link: String,
        /// Why.
        source: StlError,
    },
    /// A mesh in a format other than STL.
    #[error("link '{link}': mesh '{filename}' is not an STL file; only .stl meshes can be fitted (give --capsules FILE.json instead)")]
    MeshFormat {
        /// The link.
        link: String,
        /// The mesh file name.
        filename: String,
    },
    /// A collision primitive with impossible dimensions.
    #[error("link '{link}': collision geometry {reason}")]
    Geometry {
        /// The link.
        link: String,
        /// Why.
        reason: String,
    },
    /// A capsule file that cannot be used.
    #[error("capsule file {path}: {reason}")]
    CapsuleFile {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// The imported robot breaks a rule of robot descriptions.
    #[error(transparent)]
    Robot(#[from] RobotError),
}

/// How to turn a URDF into a robot.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfOptions {
    /// First link of the chain (the world frame); the URDF root when `None`.
    pub base_link: Option<String>,
    /// Last link of the chain; the only leaf below the base when `None`.
    pub tip_link: Option<String>,
    /// What the control input is.
    pub input: InputKind,
    /// Acceleration bound of every joint for acceleration input (rad/s^2).
    pub accel_limit: f64,
    /// Robot name; the URDF robot name when `None`.
    pub name: Option<String>,
    /// Directories of the packages `package://NAME/...` mesh paths refer to.
    pub package_paths: Vec<(String, PathBuf)>,
}

impl Default for UrdfOptions {
    fn default() -> Self {
        UrdfOptions {
            base_link: None,
            tip_link: None,
            input: InputKind::Acceleration,
            accel_limit: 10.0,
            name: None,
            package_paths: Vec::new(),
        }
    }
}

/// The command-line options of [`UrdfOptions::apply_cli_option`].
const URDF_CLI_OPTIONS: [&str; 6] = [
    "--base-link",
    "--tip-link",
    "--name",
    "--input",
    "--accel-limit",
    "--package-path",
];

impl UrdfOptions {
    /// Take one command-line option (`--base-link`, `--tip-link`, `--input`, `--accel-limit`,
    /// `--name`, `--package-path NAME=DIR`) with its value: `Ok(true)` when it was one of
    /// these, `Ok(false)` when `flag` is something else, `Err` for a bad value.
    pub fn apply_cli_option(&mut self, flag: &str, value: &str) -> Result<bool, String> {
        match flag {
            "--base-link" => self.base_link = Some(value.into()),
            "--tip-link" => self.tip_link = Some(value.into()),
            "--name" => self.name = Some(value.into()),
            "--input" => {
                self.input = match value {
                    "acceleration" => InputKind::Acceleration,
                    "torque" => InputKind::Torque,
                    other => {
                        return Err(format!(
                            "--input '{other}': must be 'acceleration' or 'torque'"
                        ))
                    }
                }
            }
            "--accel-limit" => {
                self.accel_limit = value
                    .parse::<f64>()
                    .ok()
                    .filter(|a| a.is_finite() && *a > 0.0)
                    .ok_or_else(|| {
                        format!("--accel-limit '{value}': must be a positive number (rad/s^2)")
                    })?
            }
            "--package-path" => {
                let (name, dir) = value
                    .split_once('=')
                    .ok_or_else(|| format!("--package-path '{value}': must be NAME=DIR"))?;
                self.package_paths.push((name.into(), PathBuf::from(dir)));
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    /// Whether `flag` is one of the options [`UrdfOptions::apply_cli_option`] takes.
    pub fn is_cli_option(flag: &str) -> bool {
        URDF_CLI_OPTIONS.contains(&flag)
    }
}

/// Where a URDF link ends up: the moving link (0 = base) it is rigidly part of, and its pose
/// in that link's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkPlacement {
    /// URDF link name.
    pub name: String,
    /// Chain link index, 0..=dof.
    pub body: usize,
    /// Pose of the URDF link frame in the chain link frame.
    pub offset: Isometry3<f64>,
}

/// A parsed URDF chain: the description (without capsules) and where each link went.
#[derive(Clone, Debug)]
pub struct UrdfChain {
    /// The robot, with an empty capsule list.
    pub description: RobotDescription,
    /// Every URDF link that moves with the chain, base first.
    pub links: Vec<LinkPlacement>,
    /// Joints off the chain that were locked at 0.
    pub locked_joints: Vec<String>,
    /// The parsed URDF.
    pub urdf: urdf_rs::Robot,
    /// Directory of the URDF file (relative mesh paths start there).
    pub directory: PathBuf,
}

impl UrdfChain {
    /// Where the URDF link `name` went, or a `MissingLink` error naming it as `role`.
    pub fn placement(&self, name: &str, role: &'static str) -> Result<&LinkPlacement, UrdfError> {
        self.links
            .iter()
            .find(|l| l.name == name)
            .ok_or_else(|| UrdfError::MissingLink {
                role,
                name: name.into(),
                known: self
                    .links
                    .iter()
                    .map(|l| l.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }
}

/// Parse the URDF at `path` and extract its chain (see the module doc).
pub fn read_urdf_chain(path: &Path, options: &UrdfOptions) -> Result<UrdfChain, UrdfError> {
    let text = std::fs::read_to_string(path).map_err(|e| UrdfError::Parse {
        path: path.into(),
        reason: e.to_string(),
    })?;
    let urdf = urdf_rs::read_from_string(&text).map_err(|e| UrdfError::Parse {
        path: path.into(),
        reason: e.to_string(),
    })?;
    let directory = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let file_name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    chain_from_urdf(urdf, directory, &file_name, options)
}

/// The parent-child structure of a URDF.
struct Tree<'a> {
    urdf: &'a urdf_rs::Robot,
    /// Joint whose child is the link.
    parent_joint: BTreeMap<&'a str, &'a urdf_rs::Joint>,
    /// Joints whose parent is the link.
    child_joints: BTreeMap<&'a str, Vec<&'a urdf_rs::Joint>>,
}

impl<'a> Tree<'a> {
    fn new(urdf: &'a urdf_rs::Robot) -> Self {
        let mut parent_joint = BTreeMap::new();
        let mut child_joints: BTreeMap<&str, Vec<&urdf_rs::Joint>> = BTreeMap::new();
        for joint in &urdf.joints {
            parent_joint.insert(joint.child.link.as_str(), joint);
            child_joints
                .entry(joint.parent.link.as_str())
                .or_default()
                .push(joint);
        }
        Tree {
            urdf,
            parent_joint,
            child_joints,
        }
    }

    fn link_names(&self) -> String {
        let names: Vec<&str> = self.urdf.links.iter().map(|l| l.name.as_str()).collect();
        names.join(", ")
    }

    /// `name` if it is a link, else `MissingLink` as `role`.
    fn link(&self, name: &str, role: &'static str) -> Result<&'a urdf_rs::Link, UrdfError> {
        self.urdf
            .links
            .iter()
            .find(|l| l.name == name)
            .ok_or_else(|| UrdfError::MissingLink {
                role,
                name: name.into(),
                known: self.link_names(),
            })
    }

    fn root(&self) -> Result<String, UrdfError> {
        let roots: Vec<&str> = self
            .urdf
            .links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|n| !self.parent_joint.contains_key(n))
            .collect();
        match roots.as_slice() {
            [root] => Ok((*root).to_string()),
            _ => Err(UrdfError::Roots(roots.join(", "))),
        }
    }

    fn children(&self, link: &str) -> &[&'a urdf_rs::Joint] {
        self.child_joints
            .get(link)
            .map(Vec::as_slice)
            .unwrap_or(&[])
    }

    /// Leaves of the subtree below `base`.
    fn leaves_below(&self, base: &str) -> Vec<String> {
        let mut leaves = Vec::new();
        let mut stack = vec![base.to_string()];
        while let Some(link) = stack.pop() {
            let children = self.children(&link);
            if children.is_empty() {
                leaves.push(link);
            }
            stack.extend(children.iter().map(|j| j.child.link.clone()));
        }
        leaves.sort();
        leaves
    }

    /// Joints from `base` down to `tip`, base first.
    fn path(&self, base: &str, tip: &str) -> Result<Vec<&'a urdf_rs::Joint>, UrdfError> {
        let mut path = Vec::new();
        let mut link = tip;
        while link != base {
            let Some(joint) = self.parent_joint.get(link) else {
                return Err(UrdfError::NotBelow {
                    base: base.into(),
                    tip: tip.into(),
                });
            };
            path.push(*joint);
            link = joint.parent.link.as_str();
        }
        path.reverse();
        Ok(path)
    }
}

/// The chain of an already parsed URDF; `file_name` only goes into the description text.
pub fn chain_from_urdf(
    urdf: urdf_rs::Robot,
    directory: PathBuf,
    file_name: &str,
    options: &UrdfOptions,
) -> Result<UrdfChain, UrdfError> {
    let tree = Tree::new(&urdf);
    let base = match &options.base_link {
        Some(name) => tree.link(name, "base link")?.name.clone(),
        None => tree.root()?,
    };
    let tip = match &options.tip_link {
        Some(name) => tree.link(name, "tip link")?.name.clone(),
        None => only_leaf(&tree, &base)?,
    };
    let path = tree.path(&base, &tip)?;
    let movable = path.iter().filter(|j| is_movable(j)).count();
    if movable == 0 || movable > MAX_DOF {
        return Err(UrdfError::JointCount {
            base,
            tip,
            count: movable,
        });
    }
    let mut walk = ChainWalk::new(&tree, &base, options);
    for joint in &path {
        walk.step(joint)?;
    }
    walk.hang_off_chain(&path);
    let ChainWalk {
        joints,
        links,
        locked_joints,
        ..
    } = walk;
    let tool = links
        .iter()
        .find(|l| l.name == tip)
        .map(|l| l.offset.translation.vector.into())
        .unwrap_or([0.0; 3]);
    let dof = joints.len();
    let home = joints.iter().map(home_angle).collect();
    let dynamics = match options.input {
        InputKind::Torque => Some(Dynamics::RigidBody(RigidBodyDynamics {
            gravity: [0.0, 0.0, -GRAVITY],
            links: (1..=dof)
                .map(|b| merged_inertial(&tree, &links, b))
                .collect(),
        })),
        InputKind::Acceleration => None,
    };
    let names: Vec<&str> = joints.iter().map(|j| j.name.as_str()).collect();
    let description = RobotDescription {
        name: options.name.clone().unwrap_or_else(|| urdf.name.clone()),
        description: format!(
            "imported from URDF '{file_name}': chain {base} -> {tip}, joints {}{}",
            names.join(", "),
            if locked_joints.is_empty() {
                String::new()
            } else {
                format!(
                    "; off-chain joints locked at 0: {}",
                    locked_joints.join(", ")
                )
            }
        ),
        base: [0.0; 3],
        joints,
        capsules: Vec::new(),
        input: options.input,
        dynamics,
        home,
        sample_time: URDF_SAMPLE_TIME,
        tool,
    };
    Ok(UrdfChain {
        description,
        links,
        locked_joints,
        urdf,
        directory,
    })
}

/// The only leaf below `base`, or `SeveralLeaves` naming them.
fn only_leaf(tree: &Tree, base: &str) -> Result<String, UrdfError> {
    let mut leaves = tree.leaves_below(base);
    if leaves.len() == 1 {
        return Ok(leaves.remove(0));
    }
    Err(UrdfError::SeveralLeaves {
        base: base.into(),
        leaves: leaves.join(", "),
    })
}

fn is_movable(joint: &urdf_rs::Joint) -> bool {
    !matches!(joint.joint_type, urdf_rs::JointType::Fixed)
}

/// Home angle: 0 when the range holds it, else the middle of the range (rad).
fn home_angle(joint: &DhJoint) -> f64 {
    if joint.q_min <= 0.0 && 0.0 <= joint.q_max {
        0.0
    } else {
        0.5 * (joint.q_min + joint.q_max)
    }
}

/// A URDF pose as an isometry (R = Rz(yaw) Ry(pitch) Rx(roll)).
pub(crate) fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [roll, pitch, yaw] = p.rpy.0;
    Isometry3::from_parts(
        Translation3::from(Vector3::from(p.xyz.0)),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

/// Roll, pitch, yaw of a rotation, with pitch by atan2 so it stays accurate near +-pi/2.
fn rpy_of(rotation: &UnitQuaternion<f64>) -> [f64; 3] {
    let r: Rotation3<f64> = rotation.to_rotation_matrix();
    let m = r.matrix();
    let cos_pitch = m[(0, 0)].hypot(m[(1, 0)]);
    let pitch = (-m[(2, 0)]).atan2(cos_pitch);
    if cos_pitch > 1e-12 {
        [
            m[(2, 1)].atan2(m[(2, 2)]),
            pitch,
            m[(1, 0)].atan2(m[(0, 0)]),
        ]
    } else {
        // Gimbal lock: only roll - yaw (or roll + yaw) is defined; put it all in roll.
        [(-m[(1, 2)]).atan2(m[(1, 1)]), pitch, 0.0]
    }
}

/// The state of walking down the chain from the base.
struct ChainWalk<'t, 'a> {
    tree: &'t Tree<'a>,
    options: &'t UrdfOptions,
    joints: Vec<DhJoint>,
    links: Vec<LinkPlacement>,
    locked_joints: Vec<String>,
    /// Pose of the current link in the current chain link frame.
    offset: Isometry3<f64>,
    /// Whether `offset` is the identity as written (no fixed joint folded in yet).
    offset_is_identity: bool,
}

impl<'t, 'a> ChainWalk<'t, 'a> {
    fn new(tree: &'t Tree<'a>, base: &str, options: &'t UrdfOptions) -> Self {
        ChainWalk {
            tree,
            options,
            joints: Vec::new(),
            links: vec![LinkPlacement {
                name: base.into(),
                body: 0,
                offset: Isometry3::identity(),
            }],
            locked_joints: Vec::new(),
            offset: Isometry3::identity(),
            offset_is_identity: true,
        }
    }

    /// Go down one joint of the chain.
    fn step(&mut self, joint: &urdf_rs::Joint) -> Result<(), UrdfError> {
        let origin = pose(&joint.origin);
        if is_movable(joint) {
            let geometry = if self.offset_is_identity {
                // Keep the origin exactly as written.
                JointGeometry::Origin {
                    xyz: joint.origin.xyz.0,
                    rpy: joint.origin.rpy.0,
                    axis: joint.axis.xyz.0,
                }
            } else {
                let placement = self.offset * origin;
                JointGeometry::Origin {
                    xyz: placement.translation.vector.into(),
                    rpy: rpy_of(&placement.rotation),
                    axis: joint.axis.xyz.0,
                }
            };
            let (q_min, q_max, dq_max, u_max) = joint_limits(joint, self.options)?;
            self.joints.push(DhJoint {
                name: joint.name.clone(),
                geometry,
                q_min,
                q_max,
                dq_max,
                u_max,
            });
            self.offset = Isometry3::identity();
            self.offset_is_identity = true;
        } else {
            self.offset *= origin;
            self.offset_is_identity = false;
        }
        self.links.push(LinkPlacement {
            name: joint.child.link.clone(),
            body: self.joints.len(),
            offset: self.offset,
        });
        Ok(())
    }

    /// Attach every link off the chain to the chain link it hangs from.
    fn hang_off_chain(&mut self, path: &[&urdf_rs::Joint]) {
        let on_chain: BTreeSet<&str> = path.iter().map(|j| j.name.as_str()).collect();
        let mut stack: Vec<LinkPlacement> = self.links.clone();
        while let Some(link) = stack.pop() {
            for joint in self.tree.children(&link.name) {
                if on_chain.contains(joint.name.as_str()) {
                    continue;
                }
                if is_movable(joint) {
                    self.locked_joints.push(joint.name.clone());
                }
                // A locked joint at 0 leaves its child at the joint origin.
                let placement = LinkPlacement {
                    name: joint.child.link.clone(),
                    body: link.body,
                    offset: link.offset * pose(&joint.origin),
                };
                self.links.push(placement.clone());
                stack.push(placement);
            }
        }
        self.locked_joints.sort();
    }
}

/// `(q_min, q_max, dq_max, u_max)` of a movable chain joint, or why it cannot be used.
fn joint_limits(
    joint: &urdf_rs::Joint,
    options: &UrdfOptions,
) -> Result<(f64, f64, f64, f64), UrdfError> {
    let error = |reason: String| UrdfError::Joint {
        joint: joint.name.clone(),
        reason,
    };
    let limit = &joint.limit;
    let (q_min, q_max) = match joint.joint_type {
        urdf_rs::JointType::Continuous => (-CONTINUOUS_RANGE, CONTINUOUS_RANGE),
        urdf_rs::JointType::Revolute => {
            let lower = if limit.lower.is_finite() {
                limit.lower
            } else {
                -CONTINUOUS_RANGE
            };
            let upper = if limit.upper.is_finite() {
                limit.upper
            } else {
                CONTINUOUS_RANGE
            };
            if lower >= upper {
                return Err(error(format!(
                    "<limit lower=\"{}\" upper=\"{}\"> is an empty range",
                    limit.lower, limit.upper
                )));
            }
            (lower, upper)
        }
        ref other => {
            return Err(error(format!(
                "type {other:?} on the chain is not supported (revolute, continuous, fixed are)"
            )))
        }
    };
    if !(limit.velocity.is_finite() && limit.velocity > 0.0) {
        return Err(error(format!(
            "<limit velocity=\"{}\"> must be a positive speed limit (rad/s)",
            limit.velocity
        )));
    }
    let u_max = match options.input {
        InputKind::Acceleration => options.accel_limit,
        InputKind::Torque => {
            if !(limit.effort.is_finite() && limit.effort > 0.0) {
                return Err(error(format!(
                    "<limit effort=\"{}\"> must be a positive torque bound (N.m) for torque input",
                    limit.effort
                )));
            }
            limit.effort
        }
    };
    Ok((q_min, q_max, limit.velocity, u_max))
}

/// The inertials of every URDF link rigidly part of chain link `body`, merged, in its frame.
fn merged_inertial(tree: &Tree, links: &[LinkPlacement], body: usize) -> LinkInertial {
    let merged = links
        .iter()
        .filter(|l| l.body == body)
        .filter_map(|l| {
            tree.urdf
                .links
                .iter()
                .find(|u| u.name == l.name)
                .map(|u| (l, u))
        })
        .map(|(placement, link)| link_mass(&placement.offset, &link.inertial))
        .fold(MassProperties::NONE, |sum, part| sum.absorb(&part));
    let i = merged.inertia;
    LinkInertial {
        mass: merged.mass,
        com: merged.com.into(),
        inertia: [
            i[(0, 0)],
            i[(0, 1)],
            i[(0, 2)],
            i[(1, 1)],
            i[(1, 2)],
            i[(2, 2)],
        ],
    }
}

/// One URDF inertial expressed in a frame where its link sits at `offset`.
fn link_mass(offset: &Isometry3<f64>, inertial: &urdf_rs::Inertial) -> MassProperties {
    let frame = offset * pose(&inertial.origin);
    let c = &inertial.inertia;
    let local = Matrix3::new(
        c.ixx, c.ixy, c.ixz, c.ixy, c.iyy, c.iyz, c.ixz, c.iyz, c.izz,
    );
    let rotation = frame.rotation.to_rotation_matrix();
    MassProperties {
        mass: inertial.mass.value,
        com: Vec3::from(frame.translation.vector),
        inertia: rotation.matrix() * local * rotation.matrix().transpose(),
    }
}
