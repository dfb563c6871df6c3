//! The library's typed errors. A user's mistake is always one of these, so the CLI can print
//! one line and exit with status 2 instead of panicking.

use std::path::PathBuf;

/// Everything the library can report to a user.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A configuration file is missing, unreadable, malformed, or holds a value out of range.
    /// `message` already names the key and value and says what is allowed.
    #[error("{}: {message}", file.display())]
    Config { file: PathBuf, message: String },
    /// A robot description (URDF) that cannot be read or is not a wheeled robot we can build,
    /// or a robot name that is not known.
    #[error("{source_name}: {message}")]
    Robot {
        source_name: String,
        message: String,
    },
    /// A command-line flag whose value is not allowed; `message` says what is.
    #[error("{flag}: {message}")]
    Flag { flag: String, message: String },
    /// A file the program had to write could not be written.
    #[error("{}: {message}", file.display())]
    Output { file: PathBuf, message: String },
}

impl Error {
    /// A configuration error in `file`.
    pub fn config(file: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Error::Config {
            file: file.into(),
            message: message.into(),
        }
    }
}

pub type Result<T> = std::result::Result<T, Error>;
