//! `ema-sizing`: the sizing method of ema-brief §5 and the model runs it is judged by.
//!
//! - [`analysis`]: the bond-graph model (crate `ema`) simulated in process, and the
//!   step-response figures of ema-brief §6.1 (crate `step-response`);
//! - [`frequency`]: the small-signal frequency response, measured by sine dwells;
//! - [`sizing`]: the pipeline from a case (`ema-case`) and the catalogues (`ema-catalog`) to
//!   the verified design, its modules the method's stages in order.
//!
//! Layer: it uses the model, the foundation (`ema-base`), the catalogues and the case files.
//! It must not know reports, FMU packaging, the workbench, the CLI or exit codes: `ema-size`
//! builds on it (and re-exports it as `ema_size::{analysis, frequency, sizing}`), never the
//! other way round.

pub mod analysis;
pub mod frequency;
pub mod sizing;
