//! Every case of `cases/` reads, and sizes to a design that passes its own envelope
//! verification, or fails it naming, for every gear type tried, the worst condition, figure
//! and margin (issue 7 item 7); and the default sweep grid is the target's envelope.

use ema_size::requirements;
use ema_size::sizing::{self, SizingError, outcome::VerificationError};
use ema_size::workbench::sweep::{self, LOAD_FRACTION, TEMPERATURE, VOLTAGE};

use crate::common::catalogs;

fn case(name: &str) -> requirements::Requirements {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../cases")
        .join(format!("{name}.toml"));
    requirements::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn every_case_sizes_and_passes_or_names_its_worst_condition() {
    let (c, f) = catalogs();
    for name in ["rudder", "aileron", "elevator"] {
        let req = case(name);
        match sizing::size(&req, c, f) {
            Ok(outcome) => {
                assert_eq!(outcome.alternatives.len(), req.gear_types.len(), "{name}");
                for d in &outcome.alternatives {
                    let v = &d.verification;
                    assert_eq!(v.envelope.len(), req.envelope.corners(&req).len(), "{name}");
                    if v.pass {
                        continue;
                    }
                    let unmet = v.unmet();
                    let worst = &unmet[0];
                    assert!(
                        unmet.windows(2).all(|w| w[0].margin <= w[1].margin),
                        "{name}"
                    );
                    assert!(worst.margin < 0.0 && !worst.condition.is_empty(), "{worst}");
                    let e = VerificationError::Design {
                        scope: v.scope,
                        unmet: unmet.clone(),
                    }
                    .to_string();
                    assert!(e.contains(&format!("worst: {}", worst.name)), "{e}");
                    assert!(e.contains(&format!("at {}", worst.condition)), "{e}");
                }
            }
            Err(e @ SizingError::Infeasible { .. }) => {
                assert!(e.to_string().contains("binding constraint"), "{name}: {e}");
            }
            Err(e) => panic!("{name}: {e}"),
        }
    }
}

#[test]
fn the_default_sweep_grid_is_the_targets_envelope() {
    let req = case("aileron");
    let conds = sweep::envelope_conditions(&req);
    let corners = req.envelope.corners(&req);
    assert_eq!(conds.len(), corners.len());
    for (c, k) in conds.iter().zip(&corners) {
        assert_eq!(c.get(TEMPERATURE), Some(k.temperature));
        assert_eq!(c.get(VOLTAGE), Some(k.voltage));
        assert_eq!(c.get(LOAD_FRACTION), Some(k.load_fraction));
    }
    // aiding loads are negative fractions: the sweep's hinge moment is fraction × the case's
    assert!(conds.iter().any(|c| c.get(LOAD_FRACTION) == Some(-1.0)));
    assert_eq!(conds[0].get(TEMPERATURE), Some(req.temperature));
}
