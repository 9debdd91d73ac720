//! `fmi2Instantiate`: checks, configuration lookup (resources/config.json or a built-in
//! configuration with the same GUID) and construction of the instance.

use std::ffi::CString;
use std::path::Path;

use super::c_types::{fmi2CallbackFunctions, fmi2Component, fmi2Type, fmi2Type_fmi2CoSimulation};

use crate::models::{builtin_configs, FmuConfig, FmuModel};

use super::guard::{catch_panic, install_panic_hook, log_failure};
use super::instance::{Failure, Instance};
use super::logging::{Category, Logger, Status};
use super::resource::resource_dir_from_uri;

/// What `fmi2Instantiate` received, already copied out of C memory.
pub struct InstantiateRequest<'a> {
    /// `fmuType` as passed.
    pub fmu_type: fmi2Type,
    /// `fmuGUID`, `None` if NULL.
    pub guid: Option<&'a str>,
    /// `fmuResourceLocation`, `None` if NULL or empty.
    pub resource_location: Option<&'a str>,
}

/// Build an instance for `request`, logging the reason and answering NULL on refusal.
pub fn instantiate(request: &InstantiateRequest<'_>, logger: Logger) -> fmi2Component {
    install_panic_hook();
    let built = catch_panic(|| build_model(request, &logger)).unwrap_or_else(|panic| {
        Err(Failure {
            status: Status::Fatal,
            message: format!("internal error while building the model: {panic}"),
        })
    });
    match built {
        Ok((model, guid)) => into_component(Instance::new(model, guid, logger)),
        Err(failure) => {
            log_failure(&logger, "fmi2Instantiate", &failure);
            std::ptr::null_mut()
        }
    }
}

/// Wrap any model as an FMI instance, bypassing the configuration lookup: what
/// `fmi2Instantiate` does once it has built the model, usable from Rust for custom models and
/// tests. The result is never NULL; release it with `fmi2FreeInstance`.
///
/// # Safety
/// The callbacks in `functions` (if any) must stay callable for the instance's lifetime, with
/// their `componentEnvironment`, as fmi2Instantiate's contract requires of an importer.
pub unsafe fn instantiate_with_model(
    model: Box<dyn FmuModel>,
    guid: &str,
    instance_name: &str,
    functions: Option<&fmi2CallbackFunctions>,
    logging_on: bool,
) -> fmi2Component {
    install_panic_hook();
    let name = CString::new(instance_name.replace('\0', "?")).expect("NUL bytes were replaced");
    // SAFETY: forwarded from this function's contract.
    let logger = unsafe { logger_for(functions, name, logging_on) };
    into_component(Instance::new(model, guid.to_owned(), logger))
}

/// The logger an importer's callbacks describe.
///
/// # Safety
/// As [`instantiate_with_model`].
pub unsafe fn logger_for(
    functions: Option<&fmi2CallbackFunctions>,
    instance_name: CString,
    logging_on: bool,
) -> Logger {
    match functions {
        // SAFETY: forwarded from the caller's contract.
        Some(f) => unsafe {
            Logger::new(f.logger, f.componentEnvironment, instance_name, logging_on)
        },
        None => Logger::silent(instance_name),
    }
}

fn into_component(instance: Instance) -> fmi2Component {
    Box::into_raw(Box::new(instance)).cast()
}

fn build_model(
    request: &InstantiateRequest<'_>,
    logger: &Logger,
) -> Result<(Box<dyn FmuModel>, String), Failure> {
    if request.fmu_type != fmi2Type_fmi2CoSimulation {
        return Err(Failure::error(format!(
            "fmuType {} is not supported: this FMU implements co-simulation only (fmi2CoSimulation = {})",
            request.fmu_type, fmi2Type_fmi2CoSimulation
        )));
    }
    let guid = request
        .guid
        .ok_or_else(|| Failure::error("fmuGUID is NULL"))?;
    let config = find_config(request.resource_location, guid, logger)?;
    let model = config
        .build()
        .map_err(|e| Failure::error(format!("the model could not be built: {e}")))?;
    Ok((model, guid.to_owned()))
}

/// The configuration from `<resources>/config.json`; when there is no usable resource location,
/// the built-in configuration with the same GUID (the GUID is a hash of the configuration, so
/// both are the same).
fn find_config(
    resource_location: Option<&str>,
    guid: &str,
    logger: &Logger,
) -> Result<FmuConfig, Failure> {
    let from_resources = match resource_location {
        Some(uri) => read_resource_config(uri),
        None => Err("no fmuResourceLocation given".to_owned()),
    };
    let config = match from_resources {
        Ok(config) => config,
        Err(why) => {
            let builtin = builtin_configs().into_iter().find(|c| c.guid() == guid);
            let Some(config) = builtin else {
                return Err(Failure::error(format!(
                    "{why}, and no built-in configuration has GUID {guid}"
                )));
            };
            logger.log(
                Status::Warning,
                Category::StatusWarning,
                &format!(
                    "fmi2Instantiate: {why}; using the built-in configuration with GUID {guid}"
                ),
            );
            config
        }
    };
    let expected = config.guid();
    if expected != guid {
        return Err(Failure::error(format!(
            "fmuGUID {guid} does not match this FMU's GUID {expected} (from resources/config.json): \
             the modelDescription.xml and the FMU resources come from different builds"
        )));
    }
    Ok(config)
}

fn read_resource_config(uri: &str) -> Result<FmuConfig, String> {
    let dir = resource_dir_from_uri(uri).map_err(|e| e.to_string())?;
    let path = dir.join("config.json");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("cannot read {}: {e}", display(&path)))?;
    FmuConfig::from_json(&text).map_err(|e| format!("{}: {e}", display(&path)))
}

fn display(path: &Path) -> String {
    path.display().to_string()
}
