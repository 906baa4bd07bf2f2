//! When no gear type can be sized, the error names every type's reason (issue 15, "nothing
//! silent"): not only the last type's.

use ema_size::catalog::GearType;
use ema_size::error::SimulationError;
use ema_size::sizing::outcome::NotSized;
use ema_size::sizing::{Cause, SizingError, every_gear_type_fails};

fn infeasible(gear_type: GearType, cause: Cause, constraint: &str, detail: &str) -> NotSized {
    NotSized {
        gear_type,
        reason: SizingError::Infeasible {
            cause,
            constraint: constraint.into(),
            detail: detail.into(),
        },
    }
}

#[test]
fn different_causes_are_each_named_with_their_gear_types() {
    let not_sized = [
        infeasible(
            GearType::Spur,
            Cause::CatalogueRange,
            "peak pinion torque",
            "1.4 N.m against 0.62 N.m",
        ),
        infeasible(
            GearType::Helical,
            Cause::CatalogueRange,
            "peak pinion torque",
            "1.4 N.m against 0.62 N.m",
        ),
        infeasible(
            GearType::Worm,
            Cause::Bus,
            "supply_voltage",
            "no motor for 28 V",
        ),
        NotSized {
            gear_type: GearType::Bevel,
            reason: SizingError::Simulation(SimulationError("the solver diverged".into())),
        },
    ];
    let e = every_gear_type_fails(&not_sized);
    // the first infeasible type's cause and constraint head the message: an exit 3 names one
    let SizingError::Infeasible {
        cause, constraint, ..
    } = &e
    else {
        panic!("{e:?}")
    };
    assert_eq!(
        (*cause, constraint.as_str()),
        (Cause::CatalogueRange, "peak pinion torque")
    );
    let text = e.to_string();
    for part in [
        "[spur, helical] infeasible (catalogue range), binding constraint `peak pinion torque`: \
         1.4 N.m against 0.62 N.m",
        "[worm] infeasible (bus), binding constraint `supply_voltage`: no motor for 28 V",
        "[bevel] the simulation failed: the solver diverged",
    ] {
        assert!(text.contains(part), "{part:?} missing from {text}");
    }
}

#[test]
fn one_reason_for_every_type_is_that_reason_naming_the_types() {
    let same = |g| {
        infeasible(
            g,
            Cause::Kinematics,
            "settling_time",
            "needs 0.83 s, 0.78 s asked",
        )
    };
    let e = every_gear_type_fails(&[same(GearType::Spur), same(GearType::Bevel)]);
    assert_eq!(
        e,
        SizingError::Infeasible {
            cause: Cause::Kinematics,
            constraint: "settling_time".into(),
            detail: "needs 0.83 s, 0.78 s asked (the same for every gear type tried: spur, bevel)"
                .into()
        }
    );
    let failed = |g| NotSized {
        gear_type: g,
        reason: SizingError::Simulation(SimulationError("diverged".into())),
    };
    let e = every_gear_type_fails(&[failed(GearType::Hypoid)]);
    assert_eq!(
        e,
        SizingError::Simulation(SimulationError("diverged (gear type tried: hypoid)".into()))
    );
}
