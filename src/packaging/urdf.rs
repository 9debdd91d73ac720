//! Packaging a robot from a URDF: import it, and write the fitted capsules next to the FMUs as
//! a capsule file the user can edit and pass back with `--capsules`.

use std::path::{Path, PathBuf};

use crate::robot::urdf::UrdfOptions;
use crate::robot::urdf_capsules::{import_urdf, ImportedUrdf};
use crate::robot::{InputKind, Robot};
use crate::safety::braking_limits;

use super::archive::write_file;
use super::PackageError;

/// One `--urdf FILE` of the command line with the options that followed it.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct UrdfRequest {
    /// The URDF file.
    pub urdf: PathBuf,
    /// Chain, input and package options.
    pub options: UrdfOptions,
    /// `--capsules FILE.json`: capsules instead of fitted ones.
    pub capsules: Option<PathBuf>,
}

/// The robot of one request, validated.
pub fn import_request(request: &UrdfRequest) -> Result<ImportedUrdf, PackageError> {
    import_urdf(&request.urdf, &request.options, request.capsules.as_deref()).map_err(|source| {
        PackageError::Urdf {
            path: request.urdf.clone(),
            source,
        }
    })
}

/// Path of the capsule file written for robot `name` in `out`.
pub fn capsule_file_path(out: &Path, name: &str) -> PathBuf {
    out.join(format!("{name}_capsules.json"))
}

/// Write the fitted capsules of `robot` to `<out>/<name>_capsules.json` (nothing when the
/// capsules came from a file); returns the path written.
pub fn write_fitted_capsules(
    robot: &ImportedUrdf,
    out: &Path,
) -> Result<Option<PathBuf>, PackageError> {
    if robot.fits.is_empty() {
        return Ok(None);
    }
    let path = capsule_file_path(out, &robot.description.name);
    let json = serde_json::to_string_pretty(&robot.capsules).expect("capsules serialize");
    write_file(&path, json.as_bytes())?;
    Ok(Some(path))
}

/// One line per fitted capsule: link, geometry, radius, length and volume ratio to the
/// geometry's bounding box.
pub fn fit_summary(robot: &ImportedUrdf) -> Vec<String> {
    robot
        .fits
        .iter()
        .map(|fit| {
            let c = &fit.capsule;
            let length = (0..3)
                .map(|k| (c.p2[k] - c.p1[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            let ratio = fit
                .volume_ratio
                .map_or("-".to_string(), |r| format!("{r:.2}"));
            format!(
                "{}: {} -> radius {:.4} m, length {:.4} m, volume / bounding box {ratio}",
                fit.link, fit.geometry, c.radius, length
            )
        })
        .collect()
}

/// For a torque robot, the line saying which speed limits its safety controller enforces and
/// the decelerations it brakes with (`None` for acceleration input, or where the controller
/// cannot be built, which packaging reports itself).
pub fn braking_summary(robot: &ImportedUrdf) -> Option<String> {
    if robot.description.input != InputKind::Torque {
        return None;
    }
    let arm = Robot::new(robot.description.clone()).ok()?;
    let braking = braking_limits(&arm).ok()?;
    Some(format!(
        "SafetyController_{}: torque input, {}",
        robot.description.name,
        braking.summary(arm.dof())
    ))
}
