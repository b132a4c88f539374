//! The case file: one TOML file read by every process, each taking its
//! section. Parsed in two phases: [`raw`] (syntax, types, unknown keys, by
//! serde) then [`validate`] (ranges, cross-checks, every error named by its
//! key path). SI units throughout.

pub mod error;
pub mod model;
pub mod raw;
pub mod validate;

pub use error::{CaseError, KeyError};
pub use model::*;

use std::path::Path;

/// Read and validate a case file.
pub fn load(path: &Path) -> Result<Case, CaseError> {
    let text = std::fs::read_to_string(path)
        .map_err(|source| CaseError::Io { path: path.display().to_string(), source })?;
    parse(&text, path)
}

/// Validate case text; `path` is used in messages and to resolve nothing else.
pub fn parse(text: &str, path: &Path) -> Result<Case, CaseError> {
    let p = path.display().to_string();
    let raw: raw::RawCase = toml::from_str(text)
        .map_err(|e| CaseError::Syntax { path: p.clone(), message: e.to_string() })?;
    validate::validate(raw, path).map_err(|errors| CaseError::Invalid { path: p, errors })
}

#[cfg(test)]
mod tests;
