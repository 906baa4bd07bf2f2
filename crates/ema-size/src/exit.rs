//! The exit codes of `ema-size`, chosen in one place by the type of the error (the library's
//! `ema_size::error::Error` holds every layer's): 0 done; 1 internal (the FMU binary missing,
//! an output that cannot be written); 2 bad input (arguments, a case file, catalogues, a
//! workbench target, a CSV to compare); 3 infeasible requirements, or a design or run that
//! fails them; 130 a sweep stopped by Ctrl-C. No layer of the library knows them.

use ema_size::error::{Error, FreqError, SizingError, TargetError};

/// An internal failure: the FMU binary is missing, an output cannot be written.
const EXIT_INTERNAL: u8 = 1;
/// Bad input: arguments, a case file, catalogues, a workbench target.
const EXIT_INPUT: u8 = 2;
/// Infeasible requirements, or a design or run that fails its requirements.
const EXIT_FAILS: u8 = 3;
/// A sweep stopped by Ctrl-C (the finished rows are written): the shell's 128 + SIGINT.
const EXIT_INTERRUPTED: u8 = 130;

/// The exit code of `e`, chosen by its type (module doc).
pub(crate) fn exit_code(e: &Error) -> u8 {
    match e {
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

/// The exit code of a sizing error: 2 for an input the sizing cannot use, 3 for a physical
/// cause of the closed list or a simulation that could not complete.
fn sizing_exit(e: &SizingError) -> u8 {
    match e {
        SizingError::Input(_) => EXIT_INPUT,
        SizingError::Infeasible { .. } | SizingError::Simulation(_) => EXIT_FAILS,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ema_size::error::{
        IoError, OptionError, PackageError, ReportError, SignalError, SimulationError, SweepError,
        VerificationError,
    };
    use ema_size::sizing::Cause;

    #[test]
    fn the_exit_code_follows_the_type() {
        let infeasible = || SizingError::Infeasible {
            cause: Cause::Kinematics,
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
                ema_size::requirements::parse("x = 1", "t.toml")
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
            assert_eq!(exit_code(&e), code, "{e}");
        }
        let e: Error = infeasible().into();
        assert_eq!(
            e.to_string(),
            "infeasible (kinematics): the binding constraint is `settling_time`: too short"
        );
        assert_eq!(Error::from(io()).to_string(), "out/x: disk full");
    }
}
