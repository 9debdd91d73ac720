//! Capsules of a URDF robot: read from a capsule file, or fitted to each link's collision
//! geometry (primitives exactly, STL meshes by a bounding capsule holding every vertex).
//!
//! Capsule file: `{"capsules": [{"link": "<URDF link>", "p1": [x, y, z], "p2": [x, y, z],
//! "radius": r}]}`, endpoints in that link's frame (m).

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3};
use serde::{Deserialize, Serialize};

use super::capsule_fit::{fit_capsule, FittedCapsule};
use super::description::{CapsuleOn, LinkCapsule, RobotDescription};
use super::stl::read_stl_vertices;
use super::urdf::{pose, read_urdf_chain, UrdfChain, UrdfError, UrdfOptions};
use super::Robot;
use crate::geometry::Vec3;

/// One capsule of a capsule file, in the frame of the URDF link it names.
pub type NamedCapsule = CapsuleOn<String>;

/// The capsule file format.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CapsuleFile {
    /// The capsules.
    pub capsules: Vec<NamedCapsule>,
}

/// How well one fitted capsule bounds its collision element.
#[derive(Clone, Debug, PartialEq)]
pub struct FitReport {
    /// URDF link.
    pub link: String,
    /// The collision element: `mesh <file>`, `box`, `cylinder`, `sphere` or `capsule`.
    pub geometry: String,
    /// Capsule volume over the volume of the element's axis-aligned bounding box (meshes and
    /// boxes; `None` for round primitives, whose capsule is exact or tight).
    pub volume_ratio: Option<f64>,
    /// The element's points (mesh vertices, box corners) in the link frame (m).
    pub points: Vec<Vec3>,
    /// The fitted capsule, in the link frame.
    pub capsule: NamedCapsule,
}

/// A URDF robot ready to package: its description and the capsules in URDF link frames.
#[derive(Clone, Debug)]
pub struct ImportedUrdf {
    /// The robot, capsules included, validated.
    pub description: RobotDescription,
    /// The capsules as a capsule file holds them.
    pub capsules: CapsuleFile,
    /// One report per fitted capsule; empty when a capsule file was given.
    pub fits: Vec<FitReport>,
    /// The chain (link placements, locked joints).
    pub chain: UrdfChain,
}

/// Import the URDF at `path`: its chain, with the capsules of `capsule_file` or, without one,
/// capsules fitted to the collision geometry. The result is validated as a [`Robot`].
pub fn import_urdf(
    path: &Path,
    options: &UrdfOptions,
    capsule_file: Option<&Path>,
) -> Result<ImportedUrdf, UrdfError> {
    let chain = read_urdf_chain(path, options)?;
    let (capsules, fits) = match capsule_file {
        Some(file) => (read_capsule_file(file)?, Vec::new()),
        None => {
            let fits = fit_collision_capsules(&chain, &options.package_paths)?;
            let capsules = fits.iter().map(|f| f.capsule.clone()).collect();
            (CapsuleFile { capsules }, fits)
        }
    };
    let mut description = chain.description.clone();
    description.capsules = place_capsules(&chain, &capsules)?;
    Robot::new(description.clone())?;
    Ok(ImportedUrdf {
        description,
        capsules,
        fits,
        chain,
    })
}

/// Read and parse a capsule file.
pub fn read_capsule_file(path: &Path) -> Result<CapsuleFile, UrdfError> {
    let error = |reason: String| UrdfError::CapsuleFile {
        path: path.into(),
        reason,
    };
    let text = std::fs::read_to_string(path).map_err(|e| error(e.to_string()))?;
    serde_json::from_str(&text).map_err(|e| error(e.to_string()))
}

/// The capsules of a capsule file moved into the chain's link frames.
pub fn place_capsules(
    chain: &UrdfChain,
    capsules: &CapsuleFile,
) -> Result<Vec<LinkCapsule>, UrdfError> {
    capsules
        .capsules
        .iter()
        .map(|capsule| {
            let placement = chain.placement(&capsule.link, "capsule link")?;
            let moved = |p: &[f64; 3]| (placement.offset * Point3::from(*p)).coords.into();
            Ok(LinkCapsule {
                link: placement.body,
                p1: moved(&capsule.p1),
                p2: moved(&capsule.p2),
                radius: capsule.radius,
            })
        })
        .collect()
}

/// One capsule per collision element of every link that moves with the chain.
pub fn fit_collision_capsules(
    chain: &UrdfChain,
    package_paths: &[(String, PathBuf)],
) -> Result<Vec<FitReport>, UrdfError> {
    let mut reports = Vec::new();
    for placement in &chain.links {
        let Some(link) = chain.urdf.links.iter().find(|l| l.name == placement.name) else {
            continue;
        };
        for collision in &link.collision {
            let origin = pose(&collision.origin);
            let resolve = |filename: &str| {
                resolve_mesh(filename, &link.name, &chain.directory, package_paths)
            };
            reports.push(fit_element(
                &link.name,
                &origin,
                &collision.geometry,
                resolve,
            )?);
        }
    }
    Ok(reports)
}

/// The bounding capsule of one collision element at `origin` in link `link`'s frame.
fn fit_element(
    link: &str,
    origin: &Isometry3<f64>,
    geometry: &urdf_rs::Geometry,
    resolve: impl Fn(&str) -> Result<PathBuf, UrdfError>,
) -> Result<FitReport, UrdfError> {
    let bad = |reason: String| UrdfError::Geometry {
        link: link.into(),
        reason,
    };
    let positive = |name: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(bad(format!("{name} = {v} must be a positive length (m)")))
        }
    };
    let round = |kind: &str, half_length: f64, radius: f64| {
        round_capsule(link, kind, origin, half_length, radius)
    };
    match geometry {
        urdf_rs::Geometry::Sphere { radius } => {
            Ok(round("sphere", 0.0, positive("radius", *radius)?))
        }
        urdf_rs::Geometry::Cylinder { radius, length }
        | urdf_rs::Geometry::Capsule { radius, length } => {
            let kind = if matches!(geometry, urdf_rs::Geometry::Cylinder { .. }) {
                "cylinder"
            } else {
                "capsule"
            };
            let (radius, length) = (positive("radius", *radius)?, positive("length", *length)?);
            // A capsule holds the cylinder of its own radius and segment length.
            Ok(round(kind, 0.5 * length, radius))
        }
        urdf_rs::Geometry::Box { size } => {
            let [x, y, z] = size.0;
            let half = Vec3::new(
                positive("box x", x)?,
                positive("box y", y)?,
                positive("box z", z)?,
            ) * 0.5;
            fit_points(link, "box".into(), origin, &box_corners(half))
        }
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let vertices = mesh_vertices(link, filename, scale.as_ref(), resolve)?;
            fit_points(link, format!("mesh {filename}"), origin, &vertices)
        }
    }
}

/// The capsule of a round primitive: the segment of `half_length` either side of the origin
/// along the element's z axis, exact for a sphere, cylinder or capsule of that radius.
fn round_capsule(
    link: &str,
    kind: &str,
    origin: &Isometry3<f64>,
    half_length: f64,
    radius: f64,
) -> FitReport {
    let place = |p: Vec3| (origin * Point3::from(p)).coords;
    let capsule = FittedCapsule {
        p1: place(Vec3::new(0.0, 0.0, -half_length)),
        p2: place(Vec3::new(0.0, 0.0, half_length)),
        radius,
    };
    report(link, kind.into(), capsule, Vec::new(), None)
}

/// The eight corners of a box of half extents `half` centred at the origin.
fn box_corners(half: Vec3) -> Vec<Vec3> {
    (0..8)
        .map(|k| {
            let sign = |bit: u32| if k & (1 << bit) == 0 { -1.0 } else { 1.0 };
            Vec3::new(sign(0) * half.x, sign(1) * half.y, sign(2) * half.z)
        })
        .collect()
}

/// The scaled vertices of an STL mesh of link `link`, found by `resolve`.
fn mesh_vertices(
    link: &str,
    filename: &str,
    scale: Option<&urdf_rs::Vec3>,
    resolve: impl Fn(&str) -> Result<PathBuf, UrdfError>,
) -> Result<Vec<Vec3>, UrdfError> {
    if !filename.to_ascii_lowercase().ends_with(".stl") {
        return Err(UrdfError::MeshFormat {
            link: link.into(),
            filename: filename.into(),
        });
    }
    let path = resolve(filename)?;
    let scale = Vec3::from(scale.map(|s| s.0).unwrap_or([1.0; 3]));
    let vertices = read_stl_vertices(&path).map_err(|source| UrdfError::Mesh {
        link: link.into(),
        source,
    })?;
    Ok(vertices.iter().map(|v| v.component_mul(&scale)).collect())
}

/// Fit a capsule to `points` given in the element frame at `origin`; the volume ratio is to
/// the points' bounding box in that frame.
fn fit_points(
    link: &str,
    geometry: String,
    origin: &Isometry3<f64>,
    points: &[Vec3],
) -> Result<FitReport, UrdfError> {
    let placed: Vec<Vec3> = points
        .iter()
        .map(|p| (origin * Point3::from(*p)).coords)
        .collect();
    let capsule = fit_capsule(&placed).ok_or_else(|| UrdfError::Geometry {
        link: link.into(),
        reason: format!("{geometry} has no finite points to bound"),
    })?;
    let (lo, hi) = points.iter().fold(
        (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    );
    let extent = hi - lo;
    let box_volume = extent.x * extent.y * extent.z;
    let ratio = (box_volume > 0.0).then(|| capsule.volume() / box_volume);
    Ok(report(link, geometry, capsule, placed, ratio))
}

fn report(
    link: &str,
    geometry: String,
    capsule: FittedCapsule,
    points: Vec<Vec3>,
    volume_ratio: Option<f64>,
) -> FitReport {
    FitReport {
        link: link.into(),
        geometry,
        volume_ratio,
        points,
        capsule: NamedCapsule {
            link: link.into(),
            p1: capsule.p1.into(),
            p2: capsule.p2.into(),
            radius: capsule.radius,
        },
    }
}

/// The file a URDF mesh name refers to: `package://NAME/rest` through the package paths,
/// `file://PATH` as it is, anything else relative to the URDF's directory.
pub fn resolve_mesh(
    filename: &str,
    link: &str,
    urdf_directory: &Path,
    package_paths: &[(String, PathBuf)],
) -> Result<PathBuf, UrdfError> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let (package, inside) = rest.split_once('/').unwrap_or((rest, ""));
        let directory = package_paths
            .iter()
            .find(|(name, _)| name == package)
            .map(|(_, dir)| dir)
            .ok_or_else(|| UrdfError::UnknownPackage {
                link: link.into(),
                filename: filename.into(),
                package: package.into(),
            })?;
        return Ok(directory.join(inside));
    }
    if let Some(path) = filename.strip_prefix("file://") {
        return Ok(PathBuf::from(path));
    }
    Ok(urdf_directory.join(filename))
}
