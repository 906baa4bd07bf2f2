//! `ema-base`: the foundation of the sizing side of the workspace.
//!
//! - [`units`]: the one reader of quantities (`"30 deg"`, `-55degC`) for every input of
//!   `ema-size` (case files, command-line options, signal specs, sweep ranges);
//! - [`format`](mod@format): number and unit formatting shared by reports, plots and messages;
//! - [`IoError`]: a file operation that failed, with its path.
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
