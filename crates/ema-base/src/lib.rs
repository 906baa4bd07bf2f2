//! `ema-base`: the foundation of the sizing side of the workspace.
//!
//! - [`units`]: the one reader of quantities (`"30 deg"`, `-55degC`) for every input of
//!   `ema-size` (case files, command-line options, signal specs, sweep ranges);
//! - [`format`](mod@format): number and unit formatting shared by reports, plots and messages;
//! - [`OptionError`]: a command-line option value that cannot be used, and why;
//! - [`IoError`]: a file operation that failed, with its path; [`message_error!`], a layer's
//!   error that is the message it composed.
//!
//! It may use only the standard library, serde and thiserror. It must not know catalogues,
//! cases, sizing, the model or the FMI: every other sizing crate builds on it, never the
//! other way round (Cargo enforces the direction).

pub mod format;
pub mod units;

use std::path::{Path, PathBuf};

/// A file or folder that cannot be read or written: its path and the system's reason.
#[derive(Debug, thiserror::Error)]
#[error("{}: {source}", path.display())]
pub struct IoError {
    pub path: PathBuf,
    #[source]
    pub source: std::io::Error,
}

impl IoError {
    /// For `map_err`: the error of an operation on `path`.
    pub fn at(path: &Path) -> impl Fn(std::io::Error) -> IoError + Copy + '_ {
        move |source| IoError {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// A workbench option whose value cannot be used: the option, the value as given, and what
/// was expected (exit code 2).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{option} {value}: {problem}")]
pub struct OptionError {
    /// e.g. "--temperature".
    pub option: String,
    pub value: String,
    pub problem: String,
}

impl OptionError {
    pub fn new(option: &str, value: &str, problem: impl std::fmt::Display) -> OptionError {
        OptionError {
            option: option.to_string(),
            value: value.to_string(),
            problem: problem.to_string(),
        }
    }
}

/// Declares a layer's error that carries the message the layer composed (naming its file,
/// line or option), with `From<String>` and `From<&str>`: for layers whose failures are one
/// kind (a shard file, a CSV to compare, an FMU's documentation). The crate that
/// uses it depends on thiserror.
#[macro_export]
macro_rules! message_error {
    ($(#[$meta:meta])* $name:ident) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, ::thiserror::Error)]
        #[error("{0}")]
        pub struct $name(pub String);

        impl From<String> for $name {
            fn from(message: String) -> $name {
                $name(message)
            }
        }

        impl From<&str> for $name {
            fn from(message: &str) -> $name {
                $name(message.to_string())
            }
        }
    };
}
