//! `ema-report`: what a sizing run writes and hands to other toolchains.
//!
//! - [`report`]: report.md, report.json and the plots of a sizing outcome, and the one chart
//!   API ([`report::chart`]) every figure of the tool is drawn with;
//! - [`fmu_package`]: the FMU of a design assembled in memory (model description stamped with
//!   the design, binary, `resources/`) and written once, run through its FMI API before it is
//!   kept;
//! - [`exchange`]: what the FMU carries for other toolchains (documentation page, icon) and the
//!   SSP 1.0 package around it;
//! - [`compare`]: a result against a stored reference, by the tube method of csv-compare.
//!
//! Layer: it uses the sizing method (`ema-sizing`), the case files, the catalogues, the
//! foundation and the model. It must not know the workbench, the CLI or exit codes: `ema-size`
//! builds on it (and re-exports it as `ema_size::{report, fmu_package, exchange, compare}`).

pub mod compare;
pub mod exchange;
pub mod fmu_package;
pub mod report;
