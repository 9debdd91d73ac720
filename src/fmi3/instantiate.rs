//! `fmi3InstantiateCoSimulation`: checks, configuration lookup (`config.json` in the resource
//! directory, or a built-in configuration with the same token) and construction of the
//! instance.

use std::path::PathBuf;

use super::c_types::fmi3Instance;

use crate::models::array_model::ArrayModel;

use super::instance::Instance;
use super::logging::Logger;
use super::model::Fmi3Model;
use crate::fmi_common::config_lookup::{self, TokenNames};
use crate::fmi_common::logging::Category;
use crate::fmi_common::panic::{catch_panic, install_panic_hook};
use crate::fmi_common::status::{Failure, Status};

/// What `fmi3InstantiateCoSimulation` received, already copied out of C memory.
pub struct InstantiateRequest<'a> {
    /// `instantiationToken`, `None` if NULL.
    pub token: Option<&'a str>,
    /// `resourcePath`, `None` if NULL or empty.
    pub resource_path: Option<&'a str>,
    /// `eventModeUsed`.
    pub event_mode_used: bool,
}

/// Build an instance for `request`, logging the reason and answering NULL on refusal.
pub fn instantiate(request: &InstantiateRequest<'_>, logger: Logger) -> fmi3Instance {
    install_panic_hook();
    let built = catch_panic(|| build_model(request, &logger)).unwrap_or_else(|panic| {
        Err(Failure {
            status: Status::Fatal,
            message: format!("internal error while building the model: {panic}"),
        })
    });
    match built {
        Ok((model, token)) => {
            into_instance(Instance::new(model, token, logger, request.event_mode_used))
        }
        Err(failure) => {
            logger.log_failure("fmi3InstantiateCoSimulation", &failure);
            std::ptr::null_mut()
        }
    }
}

/// Box an instance as the handle the importer holds.
pub fn into_instance(instance: Instance) -> fmi3Instance {
    Box::into_raw(Box::new(instance)).cast()
}

fn build_model(
    request: &InstantiateRequest<'_>,
    logger: &Logger,
) -> Result<(Box<dyn Fmi3Model>, String), Failure> {
    let token = request
        .token
        .ok_or_else(|| Failure::error("instantiationToken is NULL"))?;
    let dir = match request.resource_path {
        Some(path) => resource_dir(path),
        None => Err("no resourcePath given".to_owned()),
    };
    let names = TokenNames {
        argument: "instantiationToken",
        noun: "instantiation token",
    };
    let found = config_lookup::find_config(dir, token, &names)?;
    if let Some(why) = found.fallback_reason {
        logger.log(
            Status::Warning,
            Category::StatusWarning,
            &format!(
                "fmi3InstantiateCoSimulation: {why}; using the built-in configuration with instantiation token {token}"
            ),
        );
    }
    let model = ArrayModel::new(found.config)
        .map_err(|e| Failure::error(format!("the model could not be built: {e}")))?;
    Ok((Box::new(model), token.to_owned()))
}

/// FMI 3.0 passes the resource directory as a path (with a trailing separator), not as the
/// `file:` URI of FMI 2.0; a URI is refused rather than guessed at.
fn resource_dir(path: &str) -> Result<PathBuf, String> {
    if path
        .get(..5)
        .is_some_and(|s| s.eq_ignore_ascii_case("file:"))
    {
        return Err(format!(
            "resourcePath '{path}' is a URI; FMI 3.0 passes the resource directory as a path"
        ));
    }
    Ok(PathBuf::from(path))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_paths_are_paths_not_uris() {
        assert_eq!(
            resource_dir("/tmp/fmu/resources/"),
            Ok(PathBuf::from("/tmp/fmu/resources/"))
        );
        let err = resource_dir("file:///tmp/fmu/resources").unwrap_err();
        assert!(err.contains("is a URI"), "{err}");
        assert!(resource_dir("FILE:/x").is_err());
    }
}
