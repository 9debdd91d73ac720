//! `fmi2Instantiate`: checks, configuration lookup (resources/config.json or a built-in
//! configuration with the same GUID) and construction of the instance.

use std::ffi::CString;

use super::c_types::{fmi2CallbackFunctions, fmi2Component, fmi2Type, fmi2Type_fmi2CoSimulation};

use crate::models::{FmuConfig, FmuModel};

use super::instance::Instance;
use super::logging::{new_logger, Logger};
use crate::fmi_common::config_lookup::{self, TokenNames};
use crate::fmi_common::logging::Category;
use crate::fmi_common::panic::{catch_panic, install_panic_hook};
use crate::fmi_common::resource::resource_dir_from_uri;
use crate::fmi_common::status::{Failure, Status};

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
            logger.log_failure("fmi2Instantiate", &failure);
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
            new_logger(f.logger, f.componentEnvironment, instance_name, logging_on)
        },
        None => Logger::silent(),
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
    let dir = match resource_location {
        Some(uri) => resource_dir_from_uri(uri).map_err(|e| e.to_string()),
        None => Err("no fmuResourceLocation given".to_owned()),
    };
    let names = TokenNames {
        argument: "fmuGUID",
        noun: "GUID",
    };
    let found = config_lookup::find_config(dir, guid, &names)?;
    if let Some(why) = found.fallback_reason {
        logger.log(
            Status::Warning,
            Category::StatusWarning,
            &format!("fmi2Instantiate: {why}; using the built-in configuration with GUID {guid}"),
        );
    }
    Ok(found.config)
}
