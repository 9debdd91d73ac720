//! URDF import: the serial chain from a base link to a tip link as a [`RobotDescription`].
//!
//! Revolute and continuous joints become chain joints with their origin (`xyz`, `rpy`) and
//! axis as written; fixed joints are folded into the link before them; links hanging off the
//! chain move with the chain link they hang from (a movable joint there is locked at 0, e.g.
//! the Panda's fingers). Inertials of every link folded into a moving link are merged into it.
//!
//! Its parts: `tree` (links and joints of the file), `chain_walk` (joints, folded fixed
//! joints and side branches along the chain), `inertial` (the merged link inertials).

use std::path::{Path, PathBuf};

use nalgebra::Isometry3;
use thiserror::Error;

use super::description::{DhJoint, Dynamics, InputKind, RigidBodyDynamics, RobotDescription};
use super::stl::StlError;
use super::{RobotError, MAX_DOF};

mod chain_walk;
mod inertial;
mod tree;

pub(crate) use chain_walk::pose;
use chain_walk::{home_angle, is_movable, ChainWalk};
use inertial::merged_inertial;
use tree::{only_leaf, Tree};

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

/// The base and tip links the options name (or the tree implies) and the joints between
/// them, which must hold 1 to `MAX_DOF` movable joints.
fn chain_path<'a>(
    tree: &Tree<'a>,
    options: &UrdfOptions,
) -> Result<(String, String, Vec<&'a urdf_rs::Joint>), UrdfError> {
    let base = match &options.base_link {
        Some(name) => tree.link(name, "base link")?.name.clone(),
        None => tree.root()?,
    };
    let tip = match &options.tip_link {
        Some(name) => tree.link(name, "tip link")?.name.clone(),
        None => only_leaf(tree, &base)?,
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
    Ok((base, tip, path))
}

/// The description text of an imported chain: file, links, joints and locked joints.
fn chain_text(
    file_name: &str,
    (base, tip): (&str, &str),
    joints: &[DhJoint],
    locked_joints: &[String],
) -> String {
    let names: Vec<&str> = joints.iter().map(|j| j.name.as_str()).collect();
    format!(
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
    )
}

/// The chain of an already parsed URDF; `file_name` only goes into the description text.
pub fn chain_from_urdf(
    urdf: urdf_rs::Robot,
    directory: PathBuf,
    file_name: &str,
    options: &UrdfOptions,
) -> Result<UrdfChain, UrdfError> {
    let tree = Tree::new(&urdf);
    let (base, tip, path) = chain_path(&tree, options)?;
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
    let description = RobotDescription {
        name: options.name.clone().unwrap_or_else(|| urdf.name.clone()),
        description: chain_text(file_name, (&base, &tip), &joints, &locked_joints),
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
