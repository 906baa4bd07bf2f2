//! Errors by layer, and the one place that maps them to `ema-size`'s exit codes.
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
//! written). [`Error`] holds any of them, and [`Error::exit_code`] chooses the exit code
//! by type: 2 bad input, 3 infeasible or failing, 1 internal, 130 interrupted.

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

/// Success.
pub const EXIT_OK: u8 = 0;
/// An internal failure: the FMU binary is missing, an output cannot be written.
pub const EXIT_INTERNAL: u8 = 1;
/// Bad input: arguments, a case file, catalogues, a workbench target.
pub const EXIT_INPUT: u8 = 2;
/// Infeasible requirements, or a design or run that fails its requirements.
pub const EXIT_FAILS: u8 = 3;
/// A sweep stopped by Ctrl-C (the finished rows are written): the shell's 128 + SIGINT.
pub const EXIT_INTERRUPTED: u8 = 130;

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

impl Error {
    /// The exit code of this failure (module doc).
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Input(_)
            | Error::Option(_)
            | Error::Signal(_)
            | Error::Catalog(_)
            | Error::Fit(_)
            | Error::Sweep(_)
            | Error::Shard(_)
            | Error::Compare(_)
            | Error::Freq(FreqError::Spec(_)) => EXIT_INPUT,
            Error::Freq(FreqError::Simulation(_)) => EXIT_FAILS,
            Error::Target(TargetError::Sizing(e)) | Error::Sizing(e) => sizing_exit(e),
            Error::Target(_) => EXIT_INPUT,
            Error::Verification(_) | Error::Simulation(_) => EXIT_FAILS,
            Error::Package(_)
            | Error::Report(_)
            | Error::Io(_)
            | Error::Exchange(_)
            | Error::Internal(_) => EXIT_INTERNAL,
            Error::Interrupted(_) => EXIT_INTERRUPTED,
        }
    }
}

/// The exit code of a sizing error: 2 for an input the sizing cannot use, 3 for a physical
/// cause of the closed list or a simulation that could not complete.
pub fn sizing_exit(e: &SizingError) -> u8 {
    match e {
        SizingError::Input(_) => EXIT_INPUT,
        SizingError::Infeasible { .. } | SizingError::Simulation(_) => EXIT_FAILS,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_exit_code_follows_the_type() {
        let infeasible = || SizingError::Infeasible {
            cause: crate::sizing::Cause::Kinematics,
            constraint: "settling_time".into(),
            detail: "too short".into(),
        };
        let io = || IoError {
            path: "out/x".into(),
            source: std::io::Error::other("disk full"),
        };
        let option = || OptionError::new("--voltage", "0", "must be positive");
        let cases: Vec<(Error, u8)> = vec![
            (
                crate::requirements::parse("x = 1", "t.toml")
                    .unwrap_err()
                    .into(),
                2,
            ),
            (option().into(), 2),
            (SignalError::Spec(option()).into(), 2),
            (SizingError::Input("no spur pairs".into()).into(), 2),
            (TargetError::NoCase("a.fmu".into()).into(), 2),
            (TargetError::Sizing(infeasible()).into(), 3),
            (SweepError::NothingToSweep.into(), 2),
            (FreqError::Spec(option()).into(), 2),
            (
                FreqError::Simulation(SimulationError("diverged".into())).into(),
                3,
            ),
            (infeasible().into(), 3),
            (
                SizingError::Simulation(SimulationError("diverged".into())).into(),
                3,
            ),
            (VerificationError::Run(Vec::new()).into(), 3),
            (SimulationError("diverged".into()).into(), 3),
            (io().into(), 1),
            (PackageError::NoBinary { exe: "x".into() }.into(), 1),
            (ReportError::Io(io()).into(), 1),
            (
                Error::Interrupted("3 finished rows kept in out".into()),
                130,
            ),
        ];
        for (e, code) in cases {
            assert_eq!(e.exit_code(), code, "{e}");
        }
        let e: Error = infeasible().into();
        assert_eq!(
            e.to_string(),
            "infeasible (kinematics): the binding constraint is `settling_time`: too short"
        );
        assert_eq!(Error::from(io()).to_string(), "out/x: disk full");
    }
}
