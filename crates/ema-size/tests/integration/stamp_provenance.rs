//! A stamped FMU's model description names its own design (issue 8 item 6): the header names
//! the case and the chosen components, every parameter the sizing sets has a comment naming
//! where this design's value comes from, the others say they keep the baseline's value, and no
//! comment names a baseline component the design does not use.

use ema::model::variables::{Parameters, VARIABLES};
use ema_size::catalog::GearType;
use ema_size::fmu_package::{BASELINE_KEPT, FmiVersion, Provenance, model_description_as};
use ema_size::requirements::rudder;
use ema_size::sizing::{self, stamp};
use fmi_export::contract::Causality;
use std::collections::HashMap;

use crate::common::catalogs;

#[test]
fn a_sized_fmu_names_its_components_and_sources_never_the_baselines() {
    let (c, f) = catalogs();
    let mut req = rudder();
    req.gear_types = vec![
        GearType::Spur,
        GearType::Helical,
        GearType::Bevel,
        GearType::Worm,
    ];
    let outcome = sizing::size(&req, c, f).expect("the rudder sizes");
    let baseline = Parameters::default();
    let template: HashMap<String, String> =
        model_description::variable_comments(ema::model::variables::MODEL_DESCRIPTION_TEMPLATE)
            .unwrap()
            .into_iter()
            .collect();
    for design in &outcome.alternatives {
        let provenance = Provenance::of(design, &outcome.case);
        let sources: HashMap<_, _> = stamp::sources(design, &outcome.case).into_iter().collect();
        for fmi in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
            let xml = model_description_as(&design.params, fmi, Some(&provenance));
            let comments: HashMap<String, String> = model_description::variable_comments(&xml)
                .unwrap()
                .into_iter()
                .collect();
            for v in VARIABLES
                .iter()
                .filter(|v| v.causality == Causality::Parameter)
            {
                let comment = comments.get(v.name).map(String::as_str).unwrap_or("");
                let changed = ema::model::ema::value_text(&design.params, v)
                    != ema::model::ema::value_text(&baseline, v);
                // a value the sizing changed has its source; one it kept says so
                if changed {
                    assert!(
                        sources.contains_key(v.name),
                        "{}: {} = {} is set by the sizing but has no source",
                        design.gear_type,
                        v.name,
                        ema::model::ema::value_text(&design.params, v)
                    );
                }
                if let Some(source) = sources.get(v.name) {
                    assert_eq!(comment, source.as_str(), "{}", v.name);
                } else if template.contains_key(v.name) {
                    assert!(comment.starts_with(BASELINE_KEPT), "{}: {comment}", v.name);
                }
            }
            // the chosen components appear, the baseline's others do not
            for part in &design.components {
                assert!(xml.contains(&part.model), "{} missing", part.model);
            }
            let motor = &design.components[0].model;
            let screw = &design.components[3].model;
            if motor != "NX620EAJ" {
                assert!(
                    !xml.contains("NX620EAJ"),
                    "{}: baseline motor named",
                    design.gear_type
                );
            }
            if !screw.starts_with("DIK3210") {
                assert!(
                    !xml.contains("DIK3210"),
                    "{}: baseline screw named",
                    design.gear_type
                );
                assert!(!xml.contains("d = 32 mm"), "{}", design.gear_type);
            }
            if design.gear_type != GearType::Spur {
                let gear_comments: Vec<&String> = comments
                    .iter()
                    .filter(|(k, _)| k.starts_with("gear_") || k.starts_with("pinion_"))
                    .map(|(_, c)| c)
                    .collect();
                assert!(
                    gear_comments
                        .iter()
                        .all(|c| !c.to_lowercase().contains("spur")),
                    "{}: {gear_comments:?}",
                    design.gear_type
                );
            }
            assert!(xml.contains(&format!("sized for the case `{}`", outcome.case.name)));
            assert!(!xml.contains("In this template the start values are the baseline"));
        }
    }
    // every name the sources give is a parameter of the model
    for (name, _) in stamp::sources(outcome.chosen(), &outcome.case) {
        assert!(
            VARIABLES
                .iter()
                .any(|v| v.name == name && v.causality == Causality::Parameter),
            "{name}"
        );
    }
}

#[test]
fn the_exported_baseline_keeps_the_templates_comments() {
    let xml = model_description_as(&Parameters::default(), FmiVersion::Fmi2, None);
    assert!(xml.contains("In this template the start values are the baseline"));
    assert!(xml.contains("Parvex NX620EAJ"));
}
