//! Loading parameters from JSON files (missing fields take the SPEC defaults).

use std::path::Path;
use uam_core::params::PlantParams;

/// Why a parameter file could not be used.
#[derive(Debug)]
pub enum LoadError {
    Io(std::io::Error),
    Parse(serde_json::Error),
    Invalid(uam_core::params::ParamError),
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadError::Io(e) => write!(f, "cannot read parameter file: {e}"),
            LoadError::Parse(e) => write!(f, "cannot parse parameter file: {e}"),
            LoadError::Invalid(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for LoadError {}

/// Parse and validate plant parameters from JSON text.
pub fn params_from_json(text: &str) -> Result<PlantParams, LoadError> {
    let p: PlantParams = serde_json::from_str(text).map_err(LoadError::Parse)?;
    p.validate().map_err(LoadError::Invalid)?;
    Ok(p)
}

/// Read, parse and validate plant parameters from a JSON file.
pub fn load_params(path: &Path) -> Result<PlantParams, LoadError> {
    let text = std::fs::read_to_string(path).map_err(LoadError::Io)?;
    params_from_json(&text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partial_file_takes_defaults_and_bad_values_name_the_field() {
        let p = params_from_json(r#"{"payload": {"mass": 0.5}}"#).unwrap();
        assert_eq!(p.payload.mass, 0.5);
        assert_eq!(p.vehicle, PlantParams::default().vehicle);
        match params_from_json(r#"{"vehicle": {"mass": -2.0}}"#) {
            Err(LoadError::Invalid(e)) => assert_eq!(e.field, "vehicle.mass"),
            other => panic!("expected an invalid-parameter error, got {other:?}"),
        }
        assert!(matches!(
            params_from_json(r#"{"vehicle": {"mas": 2.0}}"#),
            Err(LoadError::Parse(_))
        ));
        // Round trip.
        let text = serde_json::to_string(&PlantParams::default()).unwrap();
        assert_eq!(params_from_json(&text).unwrap(), PlantParams::default());
    }
}
