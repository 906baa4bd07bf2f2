//! `ema-size`: the analysis workbench and the `ema-size` tool around the EMA model (crate
//! `ema`).
//!
//! Below it, in crates of their own (Cargo enforces the direction): `ema-base` (re-exported
//! as [`units`], with number formatting and the option and file errors), `ema-catalog`
//! ([`catalog`]), `ema-case` ([`requirements`]), `ema-sizing` ([`analysis`], [`frequency`],
//! [`sizing`]) and `ema-report` ([`report`], [`fmu_package`], [`exchange`], [`compare`]).
//! In this crate, from the bottom up (no module reaches itself through the others,
//! `tests/integration/layers.rs`):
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
/// Reports, charts, the FMU package, its documentation and SSP, comparison: crate
/// `ema-report`.
pub use ema_report::{compare, exchange, fmu_package, report};
/// The model run in process, the frequency response and the sizing method: crate
/// `ema-sizing`.
pub use ema_sizing::{analysis, frequency, sizing};

pub mod error;
pub mod run;
pub mod workbench;
