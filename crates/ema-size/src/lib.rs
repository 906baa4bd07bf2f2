//! `ema-size`: the sizing tool and analysis workbench around the EMA model (crate `ema`).
//!
//! Data flows one way, in the order of the modules:
//! - [`units`]: the one reader of quantities (`"30 deg"`, `-55degC`) for every input.
//! - [`catalog`], [`requirements`]: the inputs of sizing (component data and fits, the case).
//! - [`sizing`]: the sizing pipeline, its modules the method's stages in order.
//! - [`analysis`]: in-process simulation and step-response figures.
//! - [`frequency`]: the small-signal frequency response, measured by sine dwells.
//! - [`fmu_package`]: stamping a design into an FMU.
//! - [`report`]: what a sizing run writes (report.md, report.json, plots).
//! - [`workbench`]: simulate, sweep and frequency response of an actuator.
//! - [`exchange`]: what an FMU carries for other toolchains (documentation, icon) and the
//!   SSP package around it.
//! - [`compare`]: a result against a stored reference, by the tube method of csv-compare.
//! - [`run`]: the commands' pipelines (`size`) as library functions, without clap.
//! - [`error`]: the errors of every layer and the exit code of each.

/// Quantities with units: crate `ema-base`.
pub use ema_base::units;
/// Case files: crate `ema-case`.
pub use ema_case as requirements;
/// The catalogues and their fits: crate `ema-catalog`.
pub use ema_catalog as catalog;

pub mod analysis;
pub mod compare;
pub mod error;
pub mod exchange;
pub mod fmu_package;
pub mod frequency;
pub mod report;
pub mod run;
pub mod sizing;
pub mod workbench;
