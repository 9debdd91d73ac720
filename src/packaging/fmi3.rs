//! FMI 3.0 packaging: the same FMUs as FMI 3.0 archives, from the models' [`ArrayTable`]s.
//!
//! An archive holds `modelDescription.xml`, `terminalsAndIcons/terminalsAndIcons.xml`,
//! `binaries/<tuple>/<id>.<ext>` for the FMI 3.0 platform tuples (`x86_64-linux`,
//! `x86_64-windows`, and the universal darwin dylib in both `x86_64-darwin` and
//! `aarch64-darwin`), `documentation/index.html` and the same `resources/` as the FMI 2.0
//! archive. There are no `_h<N>` variants: the structural parameter `humans` sizes one
//! controller for any number of humans.

use std::path::{Path, PathBuf};

use super::archive::{resource_files, write_file, zip_bytes};
use super::{PackageError, Shipment};
use crate::documentation::index_html3;
use crate::models::array_model::ArrayModel;
use crate::models::array_table::ArrayTable;
use crate::models::description3::{model_description3_xml, shipped_model_description3_xml};
use crate::models::terminals::terminals_xml;
use crate::models::FmuConfig;

/// One FMI 3.0 FMU ready to be written.
#[derive(Clone, Debug)]
pub struct PreparedFmu3 {
    /// What the FMU is.
    pub config: FmuConfig,
    /// Its modelIdentifier.
    pub id: String,
    /// Its modelDescription.xml as committed (without `generationDateAndTime`).
    pub xml: String,
    /// Its terminalsAndIcons.xml.
    pub terminals: String,
    /// Its FMI 3.0 variables (for the shipped description and the documentation).
    pub table: ArrayTable,
}

/// Build the FMI 3.0 model of `config` and generate its descriptions.
pub fn prepare3(config: FmuConfig) -> Result<PreparedFmu3, PackageError> {
    // The FMI 2.0 preparation checks the identifier and the scalar table the arrays are
    // made of, with the same errors.
    let prepared = super::prepare(config)?;
    let model = ArrayModel::new(prepared.config.clone()).map_err(|source| PackageError::Build {
        id: prepared.id.clone(),
        source,
    })?;
    let table = model.table().clone();
    Ok(PreparedFmu3 {
        xml: model_description3_xml(&prepared.config, &table),
        terminals: terminals_xml(&table),
        config: prepared.config,
        id: prepared.id,
        table,
    })
}

/// [`prepare3`] every configuration; two with the same model identifier are an error.
pub fn prepare_all3(configs: Vec<FmuConfig>) -> Result<Vec<PreparedFmu3>, PackageError> {
    let mut prepared: Vec<PreparedFmu3> = Vec::with_capacity(configs.len());
    for config in configs {
        let fmu = prepare3(config)?;
        if prepared.iter().any(|p| p.id == fmu.id) {
            return Err(PackageError::Duplicate(fmu.id));
        }
        prepared.push(fmu);
    }
    Ok(prepared)
}

/// The FMI 3.0 `.fmu` archive of one FMU, in memory, entries in a fixed order with a fixed
/// time stamp, so the same inputs give the same bytes.
pub fn fmu3_bytes(
    fmu: &PreparedFmu3,
    shipment: &Shipment,
) -> Result<Vec<u8>, zip::result::ZipError> {
    let xml = shipped_model_description3_xml(
        &fmu.config,
        &fmu.table,
        &shipment.generated_at.xs_date_time(),
    );
    let mut entries: Vec<(String, &[u8])> = vec![
        ("modelDescription.xml".into(), xml.as_bytes()),
        (
            "terminalsAndIcons/terminalsAndIcons.xml".into(),
            fmu.terminals.as_bytes(),
        ),
    ];
    let mut dirs = Vec::new();
    for (platform, lib) in &shipment.libs {
        for dir in platform.fmi3_dirs() {
            let name = format!("binaries/{dir}/{}.{}", fmu.id, platform.lib_ext);
            entries.push((name, lib.as_slice()));
            dirs.push(*dir);
        }
    }
    let documentation = index_html3(&fmu.config, &fmu.table, &dirs);
    entries.push(("documentation/index.html".into(), documentation.as_bytes()));
    let resources = resource_files(&fmu.config);
    for (name, text) in &resources {
        entries.push((name.clone(), text.as_bytes()));
    }
    zip_bytes(entries)
}

/// Write `<out>/<modelIdentifier>.fmu` of one FMI 3.0 FMU; returns the path.
pub fn write_fmu3(
    fmu: &PreparedFmu3,
    shipment: &Shipment,
    out: &Path,
) -> Result<PathBuf, PackageError> {
    let path = out.join(format!("{}.fmu", fmu.id));
    let bytes = fmu3_bytes(fmu, shipment).map_err(|source| PackageError::Zip {
        path: path.clone(),
        source,
    })?;
    write_file(&path, &bytes)?;
    Ok(path)
}

/// Write `<dir>/<modelIdentifier>.xml`, the FMI 3.0 description of one FMU; returns the path.
pub fn write_model_description3(fmu: &PreparedFmu3, dir: &Path) -> Result<PathBuf, PackageError> {
    let path = dir.join(format!("{}.xml", fmu.id));
    write_file(&path, fmu.xml.as_bytes())?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use std::io::{Cursor, Read};

    use super::super::{GenerationTime, DARWIN64, LINUX64, WIN64};
    use super::*;
    use crate::models::ModelKind;

    fn controller() -> PreparedFmu3 {
        let config = crate::models::builtin_configs()
            .into_iter()
            .find(|c| c.kind == ModelKind::SafetyController)
            .unwrap();
        prepare3(config).unwrap()
    }

    fn shipment() -> Shipment {
        let libs = vec![
            (DARWIN64, b"\xca\xfe\xba\xbe universal".to_vec()),
            (WIN64, b"MZ not really a library".to_vec()),
            (LINUX64, b"\x7fELF not really a library".to_vec()),
        ];
        Shipment::new(libs, GenerationTime { epoch_seconds: 0 }).unwrap()
    }

    #[test]
    fn the_archive_has_the_fmi3_layout_and_is_reproducible() {
        let fmu = controller();
        let bytes = fmu3_bytes(&fmu, &shipment()).unwrap();
        assert_eq!(bytes, fmu3_bytes(&fmu, &shipment()).unwrap());
        let mut archive = zip::ZipArchive::new(Cursor::new(bytes)).unwrap();
        let names: Vec<String> = archive.file_names().map(str::to_owned).collect();
        let id = &fmu.id;
        assert_eq!(
            names,
            [
                "modelDescription.xml".to_owned(),
                "terminalsAndIcons/terminalsAndIcons.xml".into(),
                format!("binaries/x86_64-linux/{id}.so"),
                format!("binaries/x86_64-windows/{id}.dll"),
                format!("binaries/x86_64-darwin/{id}.dylib"),
                format!("binaries/aarch64-darwin/{id}.dylib"),
                "documentation/index.html".into(),
                "resources/config.json".into(),
                "resources/robot.json".into(),
                "resources/human.json".into(),
            ]
        );
        let mut xml = String::new();
        archive
            .by_name("modelDescription.xml")
            .unwrap()
            .read_to_string(&mut xml)
            .unwrap();
        assert_eq!(
            xml.replacen("\n  generationDateAndTime=\"1970-01-01T00:00:00Z\"", "", 1),
            fmu.xml,
            "the shipped description is the committed one plus the generation time"
        );
    }

    #[test]
    fn the_controller_has_a_terminal_per_human_and_one_for_the_robot_state() {
        let fmu = controller();
        assert!(fmu.terminals.contains("<Terminal name=\"human1\""));
        assert!(fmu.terminals.contains("<Terminal name=\"robot_state\""));
        assert!(fmu.xml.contains("instantiationToken=\"{"));
        assert!(fmu.xml.contains(&fmu.config.guid()));
    }
}
