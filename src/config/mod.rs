//! Configuration files: serde structs for every TOML, loaded strictly (every key required,
//! unknown keys rejected) and validated key by key, so a bad file gets one line that names the
//! file, the key, the value and what is allowed.

mod check;
mod distill;
mod dwa;
mod locomotion;
mod quadruped;
mod robot;
mod train;
mod wheel;

pub use check::Check;
pub use distill::*;
pub use dwa::DwaConfig;
pub use locomotion::*;
pub use quadruped::*;
pub use robot::*;
pub use train::*;
pub use wheel::*;

use crate::error::{Error, Result};
use serde::de::DeserializeOwned;
use std::path::Path;

/// A configuration that can say which of its values are out of range.
pub trait Validate {
    /// Reports the first key whose value is not allowed.
    fn validate(&self, check: &mut Check);
}

/// Reads, parses and validates a TOML configuration file.
pub fn load<T: DeserializeOwned + Validate>(path: &Path) -> Result<T> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::config(path, format!("cannot read the file: {e}")))?;
    parse(&text, path)
}

/// Parses and validates configuration text; `path` names it in messages.
pub fn parse<T: DeserializeOwned + Validate>(text: &str, path: &Path) -> Result<T> {
    let value: T = toml::from_str(text).map_err(|e| Error::config(path, toml_message(&e, text)))?;
    let mut check = Check::default();
    value.validate(&mut check);
    match check.into_error() {
        Some(message) => Err(Error::config(path, message)),
        None => Ok(value),
    }
}

/// toml's own message spans several lines with a source excerpt; this keeps it to one line:
/// `line N (the offending line): what is wrong`.
fn toml_message(e: &toml::de::Error, text: &str) -> String {
    let reason = e.message().replace('\n', " ");
    match e.span() {
        Some(span) => {
            let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
            let source = text.lines().nth(line - 1).unwrap_or("").trim();
            format!("line {line} (`{source}`): {reason}")
        }
        None => reason,
    }
}
