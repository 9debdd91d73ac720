use super::{FmuConfig, FmuModel, ModelError};

pub(super) fn build(_config: &FmuConfig) -> Result<Box<dyn FmuModel>, ModelError> {
    Err(ModelError::Config(
        "safety controller model not linked in this build".into(),
    ))
}
