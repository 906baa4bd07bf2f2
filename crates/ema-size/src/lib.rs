//! `ema-size`: the sizing tool and analysis workbench around the EMA model (crate `ema`).
//!
//! Below it, in crates of their own (Cargo enforces the direction): `ema-base` (re-exported
//! as [`units`], with number formatting and the option and file errors), `ema-catalog`
//! ([`catalog`]) and `ema-case` ([`requirements`]). In this crate no module reaches itself
//! through the others (`tests/integration/layers.rs`); from the bottom up:
//! - [`analysis`]: in-process simulation and step-response figures; [`frequency`]: the
//!   small-signal frequency response, measured by sine dwells.
//! - [`sizing`]: the sizing pipeline, its modules the method's stages in order.
//! - [`fmu_package`]: an FMU assembled in memory and written once.
//! - [`report`]: what a sizing run writes (report.md, report.json, plots) and the one chart
//!   API.
//! - [`exchange`]: what an FMU carries for other toolchains (documentation, icon) and the
//!   SSP package around it; [`compare`]: a result against a stored reference, by the tube
//!   method of csv-compare.
//! - [`workbench`]: simulate, sweep, frequency response and studies of an actuator.
//! - [`run`]: the commands' pipelines (`size`) as library functions, without clap.
//! - [`error`]: the one type that holds every layer's error (the binary maps it to exit
//!   codes).

/// Quantities with units: crate `ema-base`.
pub use ema_base::units;
/// Case files: crate `ema-case`.
pub use ema_case as requirements;
/// The catalogues and their fits: crate `ema-catalog`.
pub use ema_catalog as catalog;
/// The model run in process, the frequency response and the sizing method: crate
/// `ema-sizing`.
pub use ema_sizing::{analysis, frequency, sizing};

pub mod compare;
pub mod error;
pub mod exchange;
pub mod fmu_package;
pub mod report;
pub mod run;
pub mod workbench;
