//! The `.fmu` zip archive of one prepared FMU, and writing it and its modelDescription copy.

use std::fs;
use std::io::{Cursor, Write};
use std::path::{Path, PathBuf};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use super::{PackageError, PreparedFmu, Shipment};
use crate::documentation::index_html;
use crate::models::description::shipped_model_description_xml;
use crate::models::FmuConfig;

fn pretty<T: serde::Serialize>(value: &T) -> String {
    serde_json::to_string_pretty(value).expect("descriptions serialize")
}

/// The `.fmu` archive of one FMU, in memory: modelDescription.xml (with
/// `generationDateAndTime`), `binaries/<platform>/<id>.<ext>` for every library of the
/// shipment, documentation/index.html, resources/config.json (read by fmi2Instantiate) and,
/// for information, resources/robot.json and resources/human.json. Entries are in a fixed
/// order with a fixed time stamp, so the same inputs give the same bytes.
pub fn fmu_bytes(fmu: &PreparedFmu, shipment: &Shipment) -> Result<Vec<u8>, zip::result::ZipError> {
    let xml = shipped_model_description_xml(
        &fmu.config,
        &fmu.variables,
        &shipment.generated_at.xs_date_time(),
    );
    let dirs: Vec<&str> = shipment.libs.iter().map(|(p, _)| p.dir).collect();
    let mut entries: Vec<(String, &[u8])> = vec![("modelDescription.xml".into(), xml.as_bytes())];
    for (p, lib) in &shipment.libs {
        entries.push((format!("binaries/{}/{}.{}", p.dir, fmu.id, p.lib_ext), lib));
    }
    let documentation = index_html(&fmu.config, &fmu.variables, &dirs);
    entries.push(("documentation/index.html".into(), documentation.as_bytes()));
    let resources = resource_files(&fmu.config);
    for (name, text) in &resources {
        entries.push((name.clone(), text.as_bytes()));
    }
    zip_bytes(entries)
}

/// `resources/config.json` (read at instantiation) and, for information,
/// `resources/robot.json` and `resources/human.json`: name and text of each.
pub(crate) fn resource_files(config: &FmuConfig) -> Vec<(String, String)> {
    let mut files = vec![("resources/config.json".to_owned(), config.to_json())];
    if let Some(robot) = &config.robot {
        files.push(("resources/robot.json".into(), pretty(robot)));
    }
    if let Some(human) = &config.human {
        files.push(("resources/human.json".into(), pretty(human)));
    }
    files
}

/// The zip archive of `entries` (name, bytes), in the given order, with a fixed time stamp
/// and fixed permissions (binaries executable), so the same entries give the same bytes.
pub(crate) fn zip_bytes(entries: Vec<(String, &[u8])>) -> Result<Vec<u8>, zip::result::ZipError> {
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default());
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    for (name, bytes) in entries {
        let mode = if name.starts_with("binaries/") {
            0o755
        } else {
            0o644
        };
        zip.start_file(name, options.unix_permissions(mode))?;
        zip.write_all(bytes)?;
    }
    Ok(zip.finish()?.into_inner())
}

/// Write `bytes` to `path`, creating its directory first.
pub(crate) fn write_file(path: &Path, bytes: &[u8]) -> Result<(), PackageError> {
    if let Some(dir) = path.parent() {
        fs::create_dir_all(dir).map_err(|source| PackageError::Write {
            path: dir.into(),
            source,
        })?;
    }
    fs::write(path, bytes).map_err(|source| PackageError::Write {
        path: path.into(),
        source,
    })
}

/// Read the cdylib to embed; a missing file is [`PackageError::MissingLib`].
pub fn read_lib(lib_path: &Path) -> Result<Vec<u8>, PackageError> {
    if !lib_path.is_file() {
        return Err(PackageError::MissingLib(lib_path.into()));
    }
    fs::read(lib_path).map_err(|source| PackageError::Read {
        path: lib_path.into(),
        source,
    })
}

/// Write `<dir>/<modelIdentifier>.xml` of one FMU; returns the path.
pub fn write_model_description(fmu: &PreparedFmu, dir: &Path) -> Result<PathBuf, PackageError> {
    let path = dir.join(format!("{}.xml", fmu.id));
    write_file(&path, fmu.xml.as_bytes())?;
    Ok(path)
}

/// Write `<out>/<modelIdentifier>.fmu` of one FMU with the libraries of `shipment`; returns
/// the path.
pub fn write_fmu(
    fmu: &PreparedFmu,
    shipment: &Shipment,
    out: &Path,
) -> Result<PathBuf, PackageError> {
    let path = out.join(format!("{}.fmu", fmu.id));
    let bytes = fmu_bytes(fmu, shipment).map_err(|source| PackageError::Zip {
        path: path.clone(),
        source,
    })?;
    write_file(&path, &bytes)?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use std::io::Read;

    use super::super::{prepare, GenerationTime, LINUX64, WIN64};
    use super::*;
    use crate::models::ModelKind;
    use crate::robot::RobotDescription;

    fn shipment() -> Shipment {
        let libs = vec![
            (WIN64, b"MZ not really a library".to_vec()),
            (LINUX64, b"\x7fELF not really a library".to_vec()),
        ];
        Shipment::new(libs, GenerationTime { epoch_seconds: 0 }).unwrap()
    }

    /// The packaged safety controller of the first builtin configuration, and its archive.
    fn packaged_controller() -> (PreparedFmu, Shipment, zip::ZipArchive<Cursor<Vec<u8>>>) {
        let config = crate::models::builtin_configs()
            .into_iter()
            .find(|c| c.kind == ModelKind::SafetyController)
            .unwrap();
        let fmu = prepare(config).unwrap();
        let shipment = shipment();
        let bytes = fmu_bytes(&fmu, &shipment).unwrap();
        let archive = zip::ZipArchive::new(Cursor::new(bytes)).unwrap();
        (fmu, shipment, archive)
    }

    /// The bytes of one archive entry.
    fn read(archive: &mut zip::ZipArchive<Cursor<Vec<u8>>>, name: &str) -> Vec<u8> {
        let mut text = Vec::new();
        archive
            .by_name(name)
            .unwrap_or_else(|e| panic!("{name}: {e}"))
            .read_to_end(&mut text)
            .unwrap();
        text
    }

    #[test]
    fn the_archive_has_the_fmi_layout() {
        let (fmu, shipment, mut archive) = packaged_controller();
        let names: Vec<String> = archive.file_names().map(str::to_owned).collect();
        let id = &fmu.id;
        assert_eq!(
            names,
            [
                "modelDescription.xml".to_owned(),
                format!("binaries/linux64/{id}.so"),
                format!("binaries/win64/{id}.dll"),
                "documentation/index.html".into(),
                "resources/config.json".into(),
                "resources/robot.json".into(),
                "resources/human.json".into(),
            ],
            "platforms in PLATFORMS order, whatever order they were given in"
        );
        for (p, lib) in &shipment.libs {
            let name = format!("binaries/{}/{id}.{}", p.dir, p.lib_ext);
            assert_eq!(&read(&mut archive, &name), lib);
        }
        let xml = String::from_utf8(read(&mut archive, "modelDescription.xml")).unwrap();
        assert_eq!(
            xml.replacen("\n  generationDateAndTime=\"1970-01-01T00:00:00Z\"", "", 1),
            fmu.xml,
            "the shipped description is the committed one plus the generation time"
        );
    }

    #[test]
    fn the_archive_documents_every_variable_and_ships_its_config() {
        let (fmu, _, mut archive) = packaged_controller();
        let html = String::from_utf8(read(&mut archive, "documentation/index.html")).unwrap();
        for var in &fmu.variables {
            assert!(
                html.contains(&format!("<code>{}</code>", var.name)),
                "{}",
                var.name
            );
        }
        let config = read(&mut archive, "resources/config.json");
        let config = FmuConfig::from_json(std::str::from_utf8(&config).unwrap()).unwrap();
        assert_eq!(
            config, fmu.config,
            "fmi2Instantiate reads back exactly the packaged config"
        );
        let robot: RobotDescription =
            serde_json::from_slice(&read(&mut archive, "resources/robot.json")).unwrap();
        assert_eq!(Some(robot), fmu.config.robot);
    }
}
