//! Stamping an FMU: the model description with the GUID and the design's start values, the
//! binary, the design file in `resources/` that the binary reads at `fmi2Instantiate` (so
//! the XML start values and what `fmi2GetReal` returns agree exactly), and the case the
//! design answers, `resources/case.toml` ([`CASE_FILE`]): the requirements the workbench
//! judges this FMU by (`ema-size simulate EMA.fmu --check`). The model does not read it.

use crate::error::IoError;
use crate::requirements::{self, InputError, Requirements};
use ema::model::EmaModel;
use ema::model::ema::{DESIGN_FILE, value_text};
use ema::model::variables::{self, GUID, MODEL_DESCRIPTION_TEMPLATE, Parameters};
use std::io::Write;
use std::path::{Path, PathBuf};

/// File name of the FMU binary inside `binaries/<platform>/`.
pub const BINARY_NAME: &str = "EMA.so";

/// File in the FMU's `resources/` holding the case the design was sized for, as a case file
/// ([`crate::requirements::to_toml`]).
pub const CASE_FILE: &str = "case.toml";

/// The FMI version of an FMU: the same binary serves both (it exports the fmi2* and the fmi3*
/// functions), the model description and the binary's folder differ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    /// FMI 2.0 Co-Simulation: `binaries/linux64/`.
    Fmi2,
    /// FMI 3.0 Co-Simulation: `binaries/x86_64-linux/`.
    Fmi3,
}

impl FmiVersion {
    /// From the major version number (`--fmi 2`, `--fmi 3`).
    pub fn from_major(major: u8) -> Option<Self> {
        match major {
            2 => Some(FmiVersion::Fmi2),
            3 => Some(FmiVersion::Fmi3),
            _ => None,
        }
    }

    /// The binary's path inside the FMU.
    pub fn binary_path(self) -> String {
        let platform = match self {
            FmiVersion::Fmi2 => "linux64",
            FmiVersion::Fmi3 => "x86_64-linux",
        };
        format!("binaries/{platform}/{BINARY_NAME}")
    }

    /// How the CLI names it.
    pub fn label(self) -> &'static str {
        match self {
            FmiVersion::Fmi2 => "FMI 2.0 Model Exchange and Co-Simulation",
            FmiVersion::Fmi3 => "FMI 3.0 Co-Simulation",
        }
    }
}

/// [`model_description`] in the standard of `version`, its comments those of `provenance`
/// when the design is a sized one (`None`: the template's, which describe the baseline).
pub fn model_description_as(
    params: &Parameters,
    version: FmiVersion,
    provenance: Option<&Provenance>,
) -> String {
    let mut fmi2 = model_description(params);
    if let Some(p) = provenance {
        fmi2 = p.rewrite(&fmi2);
    }
    match version {
        FmiVersion::Fmi2 => fmi2,
        FmiVersion::Fmi3 => {
            // Co-Simulation only: the knowns are the inputs, the unknowns the outputs and the
            // calculated parameters (no states are declared)
            let s = model_structure();
            let is_input = |vr: &u32| {
                variables::by_vr(*vr)
                    .is_some_and(|v| v.causality == fmi_export::contract::Causality::Input)
            };
            let is_state = |vr: u32| {
                s.states.iter().any(|(x, dx)| *x == vr || *dx == vr)
                    && variables::by_vr(vr)
                        .is_some_and(|v| v.causality == fmi_export::contract::Causality::Local)
            };
            let on_inputs = |unknowns: &[model_description::Dependencies]| {
                unknowns
                    .iter()
                    .filter(|(vr, _)| !is_state(*vr))
                    .map(|(vr, deps)| (*vr, deps.iter().copied().filter(is_input).collect()))
                    .collect::<Vec<_>>()
            };
            let initial: Vec<model_description::Dependencies> = s
                .initial_unknowns
                .iter()
                .filter(|(vr, _)| !is_state(*vr))
                .cloned()
                .collect();
            model_description::to_fmi3(&fmi2, &on_inputs(&s.outputs), &initial)
                .expect("the stamped FMI 2.0 description converts")
        }
    }
}

/// What a sized FMU's model description says of its design: a header naming the case and the
/// chosen components, and for each parameter the sizing sets, where its value comes from
/// ([`crate::sizing::stamp::sources`]). Parameters the sizing does not set keep the baseline's
/// value, and their comment says so before the template's source of that value.
#[derive(Debug, Clone, PartialEq)]
pub struct Provenance {
    pub header: String,
    pub sources: std::collections::BTreeMap<String, String>,
}

/// Prefix of the comment of a parameter a stamped design keeps at the baseline's value.
pub const BASELINE_KEPT: &str = "Baseline value kept (the sizing does not set it):";

impl Provenance {
    /// The provenance of `design`, sized for `case`.
    pub fn of(design: &crate::sizing::outcome::Design, case: &Requirements) -> Self {
        let parts: Vec<String> = design
            .components
            .iter()
            .map(|c| format!("{} {} ({})", c.maker, c.model, c.kind.name()))
            .collect();
        let header = format!(
            "Stamped by ema-size {}: the start values are the {} gear design sized for the case \
             `{}`: {}. The comment above each parameter says where this design's value comes from \
             (the chosen component and its catalogue source, a cited derivation, the case, or the \
             baseline's value where the sizing does not set one); descriptions name no component: \
             they hold for every design. The binary reads the same values from \
             resources/{DESIGN_FILE}.",
            env!("CARGO_PKG_VERSION"),
            design.gear_type,
            case.name,
            parts.join(", "),
        );
        Provenance {
            header,
            sources: crate::sizing::stamp::sources(design, case)
                .into_iter()
                .collect(),
        }
    }

    /// `xml` (a stamped FMI 2.0 description) with this provenance's comments.
    pub fn rewrite(&self, xml: &str) -> String {
        let template: std::collections::HashMap<String, String> =
            model_description::variable_comments(MODEL_DESCRIPTION_TEMPLATE)
                .expect("the embedded template is valid XML")
                .into_iter()
                .collect();
        model_description::rewrite_comments(xml, Some(&self.header), |name| {
            let parameter = variables::by_name(name)
                .is_some_and(|v| v.causality == fmi_export::contract::Causality::Parameter);
            match self.sources.get(name) {
                Some(source) => Some(source.clone()),
                None if parameter => template.get(name).map(|c| format!("{BASELINE_KEPT} {c}")),
                None => None,
            }
        })
        .expect("a stamped description is valid XML")
    }
}

/// The model description for `params`: the template with the GUID filled in, every
/// parameter's `start` set to the design value, and the `<ModelStructure>` derived from the model.
pub fn model_description(params: &Parameters) -> String {
    let stamped = model_description::stamp(MODEL_DESCRIPTION_TEMPLATE, GUID, |name| {
        variables::by_name(name)
            .filter(|v| v.causality == fmi_export::contract::Causality::Parameter)
            .map(|v| value_text(params, v))
    })
    .expect("the embedded template is valid XML");
    let s = model_structure();
    let with_states = model_description::with_derivatives(&stamped, &s.states)
        .expect("the model's states name the template's variables");
    model_description::with_full_model_structure(
        &with_states,
        &s.outputs,
        &s.derivatives,
        &s.initial_unknowns,
    )
    .expect("the derived structure names the template's variables")
}

/// The model's `<ModelStructure>` dependencies (value references), derived once per process:
/// they are the model's, not the design's.
pub struct Structure {
    /// Dependencies on the inputs and (Model Exchange) the continuous states.
    pub outputs: Vec<model_description::Dependencies>,
    /// Model Exchange: each state derivative, in the order of the state vector.
    pub derivatives: Vec<model_description::Dependencies>,
    pub initial_unknowns: Vec<model_description::Dependencies>,
    /// Value references of each continuous state and its derivative.
    pub states: Vec<(u32, u32)>,
}

pub fn model_structure() -> &'static Structure {
    static STRUCTURE: std::sync::OnceLock<Structure> = std::sync::OnceLock::new();
    STRUCTURE.get_or_init(|| {
        let s = fmi_export::structure::derive_model_exchange::<EmaModel>()
            .expect("the EMA instantiates without resources");
        let pairs = |u: Vec<fmi_export::structure::Unknown>| {
            u.into_iter().map(|u| (u.vr, u.dependencies)).collect()
        };
        use fmi_export::contract::ModelExchange;
        Structure {
            outputs: pairs(s.outputs),
            derivatives: pairs(s.derivatives),
            initial_unknowns: pairs(s.initial_unknowns),
            states: EmaModel::states()
                .iter()
                .map(|x| (x.state, x.derivative))
                .collect(),
        }
    })
}

/// Why an FMU could not be stamped (exit code 1: not the user's input at fault).
#[derive(Debug, thiserror::Error)]
pub enum PackageError {
    /// The FMU binary is not where it is looked for.
    #[error(
        "the FMU binary libema.so is not next to {} — build it with `cargo build --release`",
        .exe.display()
    )]
    NoBinary { exe: PathBuf },
    /// The model refuses the design (the model's own message).
    #[error("the model refuses the design: {0}")]
    Design(String),
    /// The case would not read back from the FMU.
    #[error("the case to stamp does not read back: {0}")]
    Case(#[from] InputError),
    #[error(transparent)]
    Io(#[from] IoError),
    #[error("{}: {source}", .path.display())]
    Zip {
        path: PathBuf,
        #[source]
        source: zip::result::ZipError,
    },
}

/// The FMU binary built beside the running executable (`cargo build --release` puts
/// `libema.so` next to `ema-size`).
pub fn default_library() -> Result<PathBuf, PackageError> {
    let exe = std::env::current_exe().map_err(IoError::at(Path::new("/proc/self/exe")))?;
    let dir = exe.parent().unwrap_or(Path::new("."));
    // tests run from target/<profile>/deps
    for candidate in [dir.join("libema.so"), dir.join("../libema.so")] {
        if candidate.exists() {
            return Ok(candidate);
        }
    }
    Err(PackageError::NoBinary { exe })
}

/// The `resources/case.toml` of an FMU whose design answers `case`, read from `source`
/// (named in its header, e.g. `cases/slow.toml`).
pub fn case_file(case: &Requirements, source: &str) -> String {
    requirements::to_toml(
        case,
        &format!(
            "The case this FMU's design answers: `{}`, read from {source}.\n\
             Written by ema-size {} in SI units, the values as the sizing used them, bit for bit.\n\
             `ema-size simulate`, `sweep` and `freq` judge this FMU against these requirements;\n\
             the model itself does not read this file. Accepted units: ema_size::units.",
            case.name,
            env!("CARGO_PKG_VERSION")
        ),
    )
}

/// Writes an FMI 2.0 FMU with design `params`, sized for the case file `case` (written as
/// `resources/case.toml`), to `path`, using the shared library `library`.
pub fn write_fmu(
    path: &Path,
    params: &Parameters,
    case: &str,
    library: &Path,
) -> Result<(), PackageError> {
    write_fmu_as(path, params, case, library, FmiVersion::Fmi2, None)
}

/// [`write_fmu`] in the standard of `version`, the model description's comments those of
/// `provenance` for a sized design (`None`: the template's, which describe the baseline).
pub fn write_fmu_as(
    path: &Path,
    params: &Parameters,
    case: &str,
    library: &Path,
    version: FmiVersion,
    provenance: Option<&Provenance>,
) -> Result<(), PackageError> {
    // refuse a case the workbench could not read back, and a design the binary would
    // refuse at instantiation
    requirements::parse(case, &format!("resources/{CASE_FILE}"))?;
    let mut check = EmaModel::with_parameters(params.clone());
    fmi_export::contract::FmuModel::initialize(&mut check, 0.0).map_err(PackageError::Design)?;
    let binary = std::fs::read(library).map_err(IoError::at(library))?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(IoError::at(dir))?;
    }
    let file = std::fs::File::create(path).map_err(IoError::at(path))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let zip_error = |source| PackageError::Zip {
        path: path.to_path_buf(),
        source,
    };
    let mut add = |name: &str, bytes: &[u8]| -> Result<(), PackageError> {
        zip.start_file(name, opts).map_err(zip_error)?;
        zip.write_all(bytes).map_err(IoError::at(path))?;
        Ok(())
    };
    add(
        "modelDescription.xml",
        model_description_as(params, version, provenance).as_bytes(),
    )?;
    add(&version.binary_path(), &binary)?;
    add(
        &format!("resources/{DESIGN_FILE}"),
        check.design_file().as_bytes(),
    )?;
    add(&format!("resources/{CASE_FILE}"), case.as_bytes())?;
    zip.finish().map_err(zip_error)?;
    Ok(())
}

/// Adds `files` (path in the archive, contents) to the FMU at `path`, keeping every entry it
/// holds; a path it already has is refused.
pub fn add_files(path: &Path, files: &[(&str, &[u8])]) -> Result<(), PackageError> {
    let file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open(path)
        .map_err(IoError::at(path))?;
    let zip_error = |source| PackageError::Zip {
        path: path.to_path_buf(),
        source,
    };
    let mut zip = zip::ZipWriter::new_append(file).map_err(zip_error)?;
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    for (name, bytes) in files {
        zip.start_file(*name, opts).map_err(zip_error)?;
        zip.write_all(bytes)
            .map_err(IoError::at(&path.join(name)))?;
    }
    zip.finish().map_err(zip_error)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stamped_description_carries_guid_and_design_start_values() {
        let p = Parameters {
            screw_lead: 0.005,
            pinion_teeth: 19,
            ..Parameters::default()
        };
        let xml = model_description(&p);
        assert!(xml.contains(&format!("guid=\"{GUID}\"")));
        assert!(!xml.contains("@GUID@"));
        assert!(
            xml.contains("<Real unit=\"m\" min=\"0.0005\" max=\"0.1\" start=\"0.005\"/>"),
            "screw_lead"
        );
        assert!(xml.contains("start=\"19\""), "pinion_teeth");
        // inputs keep their template start values
        assert!(xml.contains("start=\"270\""));
    }

    #[test]
    fn design_file_round_trips_every_parameter() {
        let p = Parameters {
            gear_backlash: 1.23456789e-5,
            noback_enable: true,
            ..Parameters::default()
        };
        let dir = std::env::temp_dir().join(format!("ema-design-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join(DESIGN_FILE),
            EmaModel::with_parameters(p.clone()).design_file(),
        )
        .unwrap();
        let m = <EmaModel as fmi_export::contract::FmuModel>::instantiate(Some(&dir)).unwrap();
        assert_eq!(m.params, p);
        std::fs::write(dir.join(DESIGN_FILE), "screw_lead = 0.0\n").unwrap();
        let e = <EmaModel as fmi_export::contract::FmuModel>::instantiate(Some(&dir)).unwrap_err();
        assert!(
            e.contains("parameters.toml") && e.contains("screw_lead = 0"),
            "{e}"
        );
        std::fs::write(dir.join(DESIGN_FILE), "screw_leed = 0.01\n").unwrap();
        let e = <EmaModel as fmi_export::contract::FmuModel>::instantiate(Some(&dir)).unwrap_err();
        assert!(e.contains("screw_leed"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
