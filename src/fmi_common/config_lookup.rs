//! The configuration an instantiation asks for: `config.json` in the FMU's resources or, when
//! there is none usable, the built-in configuration with the same GUID (the GUID is a hash of
//! the configuration, so both are the same).

use std::path::{Path, PathBuf};

use crate::fmi_common::status::Failure;
use crate::models::{builtin_configs, FmuConfig};

/// How a layer names the token it checks, for its messages.
pub struct TokenNames {
    /// The argument, e.g. `fmuGUID` or `instantiationToken`.
    pub argument: &'static str,
    /// What the token is called, e.g. `GUID` or `instantiation token`.
    pub noun: &'static str,
}

/// A configuration found, with the warning to log when the built-in one stood in.
pub struct Found {
    /// The configuration, its GUID checked against the token.
    pub config: FmuConfig,
    /// Why the resources were not used, if they were not.
    pub fallback_reason: Option<String>,
}

/// The configuration in `resources` (`Err`: why there is no usable resource directory) whose
/// GUID must equal `token`.
pub fn find_config(
    resources: Result<PathBuf, String>,
    token: &str,
    names: &TokenNames,
) -> Result<Found, Failure> {
    let from_resources = resources.and_then(|dir| read_config(&dir));
    let (config, fallback_reason) = match from_resources {
        Ok(config) => (config, None),
        Err(why) => {
            let builtin = builtin_configs().into_iter().find(|c| c.guid() == token);
            let Some(config) = builtin else {
                return Err(Failure::error(format!(
                    "{why}, and no built-in configuration has {} {token}",
                    names.noun
                )));
            };
            (config, Some(why))
        }
    };
    let expected = config.guid();
    if expected != token {
        return Err(Failure::error(format!(
            "{} {token} does not match this FMU's {} {expected} (from resources/config.json): \
             the modelDescription.xml and the FMU resources come from different builds",
            names.argument, names.noun
        )));
    }
    Ok(Found {
        config,
        fallback_reason,
    })
}

fn read_config(dir: &Path) -> Result<FmuConfig, String> {
    let path = dir.join("config.json");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    FmuConfig::from_json(&text).map_err(|e| format!("{}: {e}", path.display()))
}
