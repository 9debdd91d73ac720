//! Online identification of the human motion model (recursive least squares with forgetting).
