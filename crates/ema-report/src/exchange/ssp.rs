//! `EMA.ssp`: the FMU as an SSP 1.0 package (Modelica Association, "System Structure and
//! Parameterization", SSP 1.0, 2019; schemas `SystemStructureDescription.xsd`,
//! `SystemStructureParameterValues.xsd`, `SystemStructureCommon.xsd`), so system-level tools
//! import the actuator with its design as a parameter set:
//!
//! ```text
//! EMA.ssp (zip)
//! ├── SystemStructure.ssd    system with one component EMA (source resources/EMA.fmu), its
//! │                          connectors (inputs, outputs, parameters) with ssc types and
//! │                          units, the unit definitions, the default experiment
//! └── resources/
//!     ├── EMA.fmu            the FMU, byte for byte
//!     └── EMA.ssv            the design: every parameter with its value (and unit), bound to
//!                            component EMA by an ssd:ParameterBinding
//! ```
//!
//! Everything is read from the FMU's own `modelDescription.xml`: connectors from its variables,
//! units from its `<UnitDefinitions>`, the parameter set from the parameter start values (which
//! are the design: the FMU's binary holds exactly them), the experiment from its
//! `<DefaultExperiment>`. The default experiment also carries the Open Simulation Platform
//! annotation `osp:FixedStepAlgorithm` with the FMU's step size, which libcosim's SSP loader
//! reads for its step (it is an `ssc:Annotation`, allowed anywhere by the schema).
//!
//! Namespace prefixes are the customary `ssd:`, `ssc:`, `ssv:`: libcosim's parser (boost
//! property_tree) matches element names with these literal prefixes.

use super::ExchangeError;

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use std::io::{self, Write};
use std::path::Path;

/// The system structure description at the root of the package (SSP 1.0 §2.1).
pub const SSD: &str = "SystemStructure.ssd";
/// The parameter set of the design, relative to the SSD.
pub const SSV: &str = "resources/EMA.ssv";
/// The FMU, relative to the SSD.
pub const FMU: &str = "resources/EMA.fmu";
/// Name of the component that is the FMU.
pub const COMPONENT: &str = "EMA";
/// Name of the parameter set.
pub const PARAMETER_SET: &str = "design";

const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
const NS_OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";

fn tool() -> String {
    format!("ema-size {}", env!("CARGO_PKG_VERSION"))
}

/// Writes `ssp` (the package of the FMU at `fmu`); `system` names the system (the case).
pub fn write(ssp: &Path, fmu: &Path, system: &str) -> Result<(), ExchangeError> {
    let contents = super::FmuContents::read(fmu)?;
    let ssd = system_structure(&contents.model_description, system)?;
    let ssv = parameter_values(&contents.model_description)?;
    let fmu_bytes = std::fs::read(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    if let Some(dir) = ssp.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let shown = ssp.display();
    let file = std::fs::File::create(ssp).map_err(|e| format!("{shown}: {e}"))?;
    let mut zip = zip::ZipWriter::new(file);
    let deflated = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    // the FMU is a zip already
    let stored =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    for (name, bytes, opts) in [
        (SSD, ssd.as_bytes(), deflated),
        (SSV, ssv.as_bytes(), deflated),
        (FMU, fmu_bytes.as_slice(), stored),
    ] {
        zip.start_file(name, opts)
            .map_err(|e| format!("{shown}: {name}: {e}"))?;
        zip.write_all(bytes)
            .map_err(|e| format!("{shown}: {name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("{shown}: {e}"))?;
    Ok(())
}

/// The SSP connector kind of an FMI 2.0 causality; `None` for what is no connector (local,
/// independent).
fn kind(causality: &str) -> Option<&'static str> {
    match causality {
        "input" => Some("input"),
        "output" => Some("output"),
        "parameter" => Some("parameter"),
        "calculatedParameter" => Some("calculatedParameter"),
        _ => None,
    }
}

fn start<'a>(name: &'a str, attrs: &[(&str, &str)]) -> BytesStart<'a> {
    let mut e = BytesStart::new(name);
    for a in attrs {
        e.push_attribute(*a);
    }
    e
}

/// `<ssc:Unit>` / `<ssc:BaseUnit>` of each unit in `used`, as `md` defines it.
fn write_units(
    w: &mut Writer<Vec<u8>>,
    md: &model_description::ModelDescription,
    used: &[&str],
    element: &str,
) -> Result<(), ExchangeError> {
    if used.is_empty() {
        return Ok(());
    }
    let io = |e: io::Error| e.to_string();
    w.write_event(Event::Start(start(element, &[])))
        .map_err(io)?;
    for name in used {
        let unit = md.units().iter().find(|u| u.name == *name).ok_or_else(|| {
            format!("modelDescription.xml: unit `{name}` is used but not in <UnitDefinitions>")
        })?;
        let b = unit.base_unit.clone().unwrap_or_default();
        let mut base = BytesStart::new("ssc:BaseUnit");
        for (key, exponent) in [
            ("kg", b.kg),
            ("m", b.m),
            ("s", b.s),
            ("A", b.a),
            ("K", b.k),
            ("mol", b.mol),
            ("cd", b.cd),
            ("rad", b.rad),
        ] {
            if exponent != 0 {
                base.push_attribute((key, exponent.to_string().as_str()));
            }
        }
        if b.factor != 1.0 {
            base.push_attribute(("factor", format!("{:?}", b.factor).as_str()));
        }
        if b.offset != 0.0 {
            base.push_attribute(("offset", format!("{:?}", b.offset).as_str()));
        }
        w.write_event(Event::Start(start("ssc:Unit", &[("name", name)])))
            .map_err(io)?;
        w.write_event(Event::Empty(base)).map_err(io)?;
        w.write_event(Event::End(BytesEnd::new("ssc:Unit")))
            .map_err(io)?;
    }
    Ok(w.write_event(Event::End(BytesEnd::new(element)))
        .map_err(io)?)
}

/// The units of `vars` (Real variables), each once, in first-use order.
fn units_of<'a>(vars: impl Iterator<Item = &'a model_description::ScalarVariable>) -> Vec<&'a str> {
    let mut used: Vec<&str> = Vec::new();
    for v in vars {
        if let ("Real", a) = v.type_element()
            && let Some(u) = a.unit.as_deref().filter(|u| !u.is_empty())
            && !used.contains(&u)
        {
            used.push(u);
        }
    }
    used
}

fn parse(md_xml: &str) -> Result<model_description::ModelDescription, ExchangeError> {
    model_description::parse(md_xml)
        .map_err(|e| ExchangeError(format!("modelDescription.xml: {e}")))
}

/// `SystemStructure.ssd` for the FMU described by `md_xml`, in a system named `system`.
pub fn system_structure(md_xml: &str, system: &str) -> Result<String, ExchangeError> {
    let md = parse(md_xml)?;
    let header = model_description::header(md_xml).map_err(|e| e.to_string())?;
    let io = |e: io::Error| e.to_string();
    let connectors: Vec<_> = md
        .variables()
        .iter()
        .filter_map(|v| kind(&v.causality).map(|k| (v, k)))
        .collect();
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .map_err(io)?;
    let tool = tool();
    w.write_event(Event::Start(start(
        "ssd:SystemStructureDescription",
        &[
            ("xmlns:ssd", NS_SSD),
            ("xmlns:ssc", NS_SSC),
            ("xmlns:osp", NS_OSP),
            ("version", "1.0"),
            ("name", COMPONENT),
            ("description", &md.model_name),
            ("generationTool", &tool),
        ],
    )))
    .map_err(io)?;
    w.write_event(Event::Start(start(
        "ssd:System",
        &[
            ("name", system),
            (
                "description",
                "The actuator alone: connect its inputs and outputs here",
            ),
        ],
    )))
    .map_err(io)?;
    w.write_event(Event::Start(start("ssd:Elements", &[])))
        .map_err(io)?;
    w.write_event(Event::Start(start(
        "ssd:Component",
        &[
            ("name", COMPONENT),
            ("type", "application/x-fmu-sharedlibrary"),
            ("source", FMU),
        ],
    )))
    .map_err(io)?;
    w.write_event(Event::Start(start("ssd:Connectors", &[])))
        .map_err(io)?;
    for (v, k) in &connectors {
        let mut attrs = vec![("name", v.name.as_str()), ("kind", *k)];
        if !v.description.is_empty() {
            attrs.push(("description", v.description.as_str()));
        }
        w.write_event(Event::Start(start("ssd:Connector", &attrs)))
            .map_err(io)?;
        let (ty, a) = v.type_element();
        let mut t = BytesStart::new(format!("ssc:{ty}"));
        if let Some(u) = a.unit.as_deref().filter(|u| !u.is_empty() && ty == "Real") {
            t.push_attribute(("unit", u));
        }
        w.write_event(Event::Empty(t)).map_err(io)?;
        w.write_event(Event::End(BytesEnd::new("ssd:Connector")))
            .map_err(io)?;
    }
    w.write_event(Event::End(BytesEnd::new("ssd:Connectors")))
        .map_err(io)?;
    w.write_event(Event::Start(start("ssd:ParameterBindings", &[])))
        .map_err(io)?;
    w.write_event(Event::Empty(start(
        "ssd:ParameterBinding",
        &[
            (
                "description",
                "The design: every parameter of the FMU with its value",
            ),
            ("type", "application/x-ssp-parameter-set"),
            ("source", SSV),
        ],
    )))
    .map_err(io)?;
    for tag in [
        "ssd:ParameterBindings",
        "ssd:Component",
        "ssd:Elements",
        "ssd:System",
    ] {
        w.write_event(Event::End(BytesEnd::new(tag))).map_err(io)?;
    }
    write_units(
        &mut w,
        &md,
        &units_of(connectors.iter().map(|(v, _)| *v)),
        "ssd:Units",
    )?;
    let mut experiment = Vec::new();
    for key in ["startTime", "stopTime"] {
        if let Some(v) = header.experiment(key) {
            experiment.push((key, v));
        }
    }
    w.write_event(Event::Start(start("ssd:DefaultExperiment", &experiment)))
        .map_err(io)?;
    if let Some(step) = header.experiment("stepSize") {
        w.write_event(Event::Start(start("ssd:Annotations", &[])))
            .map_err(io)?;
        w.write_event(Event::Start(start(
            "ssc:Annotation",
            &[("type", "com.opensimulationplatform")],
        )))
        .map_err(io)?;
        w.write_event(Event::Start(start("osp:Algorithm", &[])))
            .map_err(io)?;
        w.write_event(Event::Empty(start(
            "osp:FixedStepAlgorithm",
            &[("baseStepSize", step)],
        )))
        .map_err(io)?;
        for tag in ["osp:Algorithm", "ssc:Annotation", "ssd:Annotations"] {
            w.write_event(Event::End(BytesEnd::new(tag))).map_err(io)?;
        }
    }
    for tag in ["ssd:DefaultExperiment", "ssd:SystemStructureDescription"] {
        w.write_event(Event::End(BytesEnd::new(tag))).map_err(io)?;
    }
    String::from_utf8(w.into_inner()).map_err(|e| ExchangeError(e.to_string()))
}

/// `EMA.ssv`: every parameter of the FMU described by `md_xml` with its start value (the
/// design), Reals with their unit, as written in the model description.
pub fn parameter_values(md_xml: &str) -> Result<String, ExchangeError> {
    let md = parse(md_xml)?;
    let io = |e: io::Error| e.to_string();
    let params: Vec<_> = md
        .variables()
        .iter()
        .filter(|v| v.causality == "parameter")
        .collect();
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .map_err(io)?;
    let tool = tool();
    let description = format!("Design of {}", md.model_name);
    w.write_event(Event::Start(start(
        "ssv:ParameterSet",
        &[
            ("xmlns:ssv", NS_SSV),
            ("xmlns:ssc", NS_SSC),
            ("version", "1.0"),
            ("name", PARAMETER_SET),
            ("description", &description),
            ("generationTool", &tool),
        ],
    )))
    .map_err(io)?;
    w.write_event(Event::Start(start("ssv:Parameters", &[])))
        .map_err(io)?;
    for v in &params {
        let (ty, a) = v.type_element();
        let value = a.start.as_deref().ok_or_else(|| {
            format!(
                "modelDescription.xml: parameter `{}` has no start value",
                v.name
            )
        })?;
        w.write_event(Event::Start(start("ssv:Parameter", &[("name", &v.name)])))
            .map_err(io)?;
        let element = format!("ssv:{ty}");
        let mut t = start(&element, &[("value", value)]);
        if let Some(u) = a.unit.as_deref().filter(|u| !u.is_empty() && ty == "Real") {
            t.push_attribute(("unit", u));
        }
        w.write_event(Event::Empty(t)).map_err(io)?;
        w.write_event(Event::End(BytesEnd::new("ssv:Parameter")))
            .map_err(io)?;
    }
    w.write_event(Event::End(BytesEnd::new("ssv:Parameters")))
        .map_err(io)?;
    write_units(&mut w, &md, &units_of(params.iter().copied()), "ssv:Units")?;
    w.write_event(Event::End(BytesEnd::new("ssv:ParameterSet")))
        .map_err(io)?;
    String::from_utf8(w.into_inner()).map_err(|e| ExchangeError(e.to_string()))
}
