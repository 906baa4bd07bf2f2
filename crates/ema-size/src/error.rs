//! Errors by layer, and the one type that holds any of them.
//!
//! Each layer returns its own error type: [`InputError`] (a case file), [`UnitError`] (a
//! quantity), [`CatalogError`] and [`FitError`] (the catalogues), [`SizingError`] (the
//! sizing: bad inputs, or infeasible naming the binding constraint), [`VerificationError`]
//! (a design or a run that misses a requirement), [`TargetError`] (a workbench target that
//! cannot be read), [`OptionError`], [`SignalError`], [`SweepError`], [`ShardError`] and
//! [`FreqError`] (a workbench option value, a shard file, or a measurement that cannot be
//! made), [`CompareError`] (a CSV to compare), [`ExchangeError`] (an FMU's documentation,
//! icon or SSP package),
//! [`SimulationError`] (a model run that could not complete), [`PackageError`] (stamping an
//! FMU), [`ReportError`] (writing reports and plots) and [`IoError`] (a file that cannot be
//! written). [`Error`] holds any of them; the `ema-size` binary chooses its exit code by the
//! type (2 bad input, 3 infeasible or failing, 1 internal, 130 interrupted): no layer of the
//! library knows exit codes.

pub use crate::catalog::CatalogError;
pub use crate::catalog::fit::FitError;
pub use crate::compare::CompareError;
pub use crate::exchange::ExchangeError;
pub use crate::fmu_package::PackageError;
pub use crate::report::ReportError;
pub use crate::requirements::InputError;
pub use crate::sizing::SizingError;
pub use crate::sizing::outcome::VerificationError;
pub use crate::units::UnitError;
pub use crate::workbench::freq::FreqError;
pub use crate::workbench::shard::ShardError;
pub use crate::workbench::sweep::SweepError;
pub use crate::workbench::target::TargetError;
pub use crate::workbench::{OptionError, SignalError};

/// A file that cannot be read or written (the foundation's, `ema_base::IoError`).
pub use ema_base::IoError;

/// A simulation of the model that could not complete (`analysis`'s).
pub use crate::analysis::SimulationError;

/// Any failure of an `ema-size` command.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Input(#[from] InputError),
    #[error(transparent)]
    Option(#[from] OptionError),
    #[error(transparent)]
    Signal(#[from] SignalError),
    #[error(transparent)]
    Catalog(#[from] CatalogError),
    #[error(transparent)]
    Fit(#[from] FitError),
    #[error(transparent)]
    Target(#[from] TargetError),
    #[error(transparent)]
    Sweep(#[from] SweepError),
    #[error(transparent)]
    Shard(#[from] ShardError),
    #[error(transparent)]
    Compare(#[from] CompareError),
    #[error(transparent)]
    Exchange(#[from] ExchangeError),
    #[error(transparent)]
    Freq(#[from] FreqError),
    #[error(transparent)]
    Sizing(#[from] SizingError),
    #[error(transparent)]
    Verification(#[from] VerificationError),
    #[error(transparent)]
    Simulation(#[from] SimulationError),
    #[error(transparent)]
    Package(#[from] PackageError),
    #[error(transparent)]
    Report(#[from] ReportError),
    #[error(transparent)]
    Io(#[from] IoError),
    /// Stopped by Ctrl-C: what was kept (or not).
    #[error("interrupted: {0}")]
    Interrupted(String),
    /// Anything else that is not the user's doing.
    #[error("{0}")]
    Internal(String),
}
