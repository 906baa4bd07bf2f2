//! Both bus classes of ema-brief §7 (270 V DC and 28 V DC, MIL-STD-704): a 28 V tab sizes on
//! a motor wound for its bus through a real reduction, a 270 V case never gets a low-voltage
//! winding, and a case whose catalogue has no motor for its bus exits naming the bus — and
//! adding a winding for it removes the cause.

use ema_size::catalog::{Catalogs, GearType, Motor, fit, winding};
use ema_size::requirements::{self, Requirements};
use ema_size::sizing::assess::{STEP_LOAD_AMPLIFICATION, assess};
use ema_size::sizing::geometry::Geometry;
use ema_size::sizing::outcome::Scope;
use ema_size::sizing::{self, Cause, SizingError, snap};

use crate::common::catalogs;

/// A trim tab on the 28 V bus, in the class of ema-brief §7 and well-posed there: 60 N·m on
/// a 0.04 m horn (1.5 kN at the rod), 0.1 kg·m², ±20°, 60 °/s; 100 N/µm attachment: static
/// deflection 0.021° (< ⅓ of the 0.2° error allowance), ring ≈ M/√(k r² J) = 27 °/s
/// (< ⅔ × 60 °/s), mode r√(k/J) = 1265 rad/s. Damping ratio 0.05 on the attachment. Bus
/// 28 V, envelope 22…29 V (MIL-STD-704 normal), −55…+70 °C.
const TAB_28V: &str = r#"
name = "tab28"
description = "Trim tab on a 28 V DC bus (test case of tests/integration/bus.rs)"
[surface]
deflection_min = "-20 deg"
deflection_max = "20 deg"
inertia = "0.1 kg.m2"
hinge_moment = "60 N.m"
[installation]
horn_radius = "0.04 m"
anchor_distance = "0.25318 m"
length_at_zero = "0.25 m"
attachment_stiffness = "100 N/um"
attachment_damping = "7900 N.s/m"
[response]
step = "20 deg"
settling_time = "700 ms"
overshoot = "10 %"
steady_state_error = "1 %"
max_rate = "60 deg/s"
avg_rate = "45 deg/s"
stop_time = "1.5 s"
[supply]
voltage = "28 V"
[environment]
temperature = "20 degC"
[limits]
free_play = "0.1 deg"
[objective]
mass_weight = 1
current_weight = 0
[gears]
types = ["spur"]
[envelope]
temperature_min = "-55 degC"
temperature_max = "70 degC"
voltage_min = "22 V"
voltage_max = "29 V"
load_fractions = ["0 %", "100 %"]
load_directions = ["opposing", "aiding"]
[small_signal]
step_amplitudes = ["0.5 deg", "2 deg"]
step_starts = ["0 deg", "10 deg"]
overshoot = "10 %"
limit_cycle = "0.02 deg"
resonance_peak = "2 dB"
frequency_amplitude = "1 deg"
"#;

fn tab() -> Requirements {
    requirements::parse(TAB_28V, "tab28.toml").expect("the tab case reads")
}

/// The electrical check by hand: back-EMF at the peak speed plus R·i at the peak current
/// within the bus voltage, at each operating point of the problem (K_T and R at its
/// temperature).
fn runs_on_its_bus(p: &sizing::optimize::Problem, cand: &snap::Candidate) -> bool {
    let m = &cand.motor;
    p.operating.iter().all(|o| {
        let a = assess(
            p.req,
            &p.geometry,
            &p.reference,
            &cand.screw,
            &cand.gear,
            &cand.brake,
            m,
            std::slice::from_ref(o),
        );
        let kt = m.torque_constant() * o.kt_factor;
        let current = a.peak_motor_torque / kt;
        kt * a.peak_motor_speed + m.resistance * o.resistance_factor * current
            <= o.voltage * (1.0 + 1e-9)
    })
}

#[test]
fn a_28_v_tab_sizes_on_a_motor_wound_for_its_bus_through_a_real_reduction() {
    let (c, f) = catalogs();
    let req = tab();
    // every gear row of the series is a reduction (the minimum ratio rule)
    assert!(c.gears.iter().all(|g| g.gear_teeth > g.pinion_teeth));

    let p = sizing::problem(&req, c, f, GearType::Spur).unwrap();
    // no motor rated below the 28 V bus enters; the catalogue's (industrial, ≥ 283 V) frames
    // come with windings estimated for 28 V
    assert!(
        p.motors
            .iter()
            .all(|m| m.rated_bus_voltage.is_none_or(|u| u >= 28.0))
    );
    assert!(p.motors.iter().any(|m| m.estimate.is_some()));
    let cands = snap::candidates(&p, c, GearType::Spur);
    assert!(!cands.is_empty());
    for cand in &cands {
        assert!(runs_on_its_bus(&p, cand), "{:?}", cand.motor.item);
        assert!(cand.gear.ratio() > 1.0);
    }

    let d = sizing::size_gear_type(&req, c, f, GearType::Spur, Scope::Envelope).unwrap();
    assert!(d.verification.pass, "{:#?}", d.verification.checks);
    assert!(d.params.gear_teeth > d.params.pinion_teeth);
    let motor = &d.components[0];
    let item = cands
        .iter()
        .filter_map(|k| k.motor.item.as_ref())
        .find(|m| m.model == motor.model)
        .expect("the chosen motor is a candidate");
    assert!(winding::suits(item, 28.0), "{item:?}");
    match &item.estimate {
        // an estimated winding is marked in the BOM: model and source name the estimate, the
        // law and the reference item
        Some(e) => {
            assert!(
                motor.model.contains("winding estimated for 28 V"),
                "{motor:?}"
            );
            assert!(motor.model.starts_with(&e.reference_model));
            assert!(motor.source.starts_with("estimate: rewinding law"));
            assert!(motor.source.contains(&e.reference_model));
            assert_eq!(e.bus_voltage, 28.0);
        }
        None => assert!(!motor.source.contains("estimate")),
    }
    // the 270 V-class motor and 1:1 pair it had before weighed 11 kg and failed
    assert!(d.total_mass < 5.0, "{}", d.total_mass);
}

/// A 28 V winding of a real frame, as a catalogue row would give it (a test item made with the
/// rewinding law, not a catalogue row): Parvex NX310EAK for a 28 V bus.
fn wound_for_28_v(c: &Catalogs) -> Motor {
    let reference = c
        .motors
        .iter()
        .find(|m| m.model == "NX310EAK")
        .expect("the Parvex NX310EAK row");
    let n = 28.0 / reference.rated_bus_voltage.unwrap();
    Motor {
        model: "NX310 28 V test winding".into(),
        estimate: None,
        ..winding::rewound(reference, n, 28.0)
    }
}

#[test]
fn a_270_v_case_never_gets_a_low_voltage_winding() {
    let (c, _) = catalogs();
    let mut with_lv = c.clone();
    with_lv.motors.push(wound_for_28_v(c));
    let f = fit::fit(&with_lv).unwrap();
    let rudder = requirements::rudder();
    let p = sizing::problem(&rudder, &with_lv, &f, GearType::Helical).unwrap();
    // the 28 V winding is refused, and no estimate is made: every frame has a 270 V winding
    assert!(
        p.motors
            .iter()
            .all(|m| m.model != "NX310 28 V test winding")
    );
    assert!(p.motors.iter().all(|m| m.estimate.is_none()));
    assert_eq!(p.motors.len(), c.motors.len());
    for cand in snap::candidates(&p, &with_lv, GearType::Helical) {
        assert!(runs_on_its_bus(&p, &cand));
        let item = cand.motor.item.as_ref().unwrap();
        assert!(
            item.rated_bus_voltage.is_none_or(|u| u >= 270.0),
            "{item:?}"
        );
    }
    // on the 28 V bus the same item is welcome and, rated for it, needs no estimate of its
    // frame
    let tab = tab();
    let p28 = sizing::problem(&tab, &with_lv, &f, GearType::Spur).unwrap();
    assert!(
        p28.motors
            .iter()
            .any(|m| m.model == "NX310 28 V test winding")
    );
    assert!(
        p28.motors
            .iter()
            .filter_map(|m| m.estimate.as_ref())
            .all(|e| e.reference_model != "NX310EAK" && e.reference_model != "NX310EAP")
    );
}

#[test]
fn no_motor_for_the_bus_exits_naming_the_bus_and_a_winding_for_it_removes_the_cause() {
    let (c, _) = catalogs();
    // the catalogue's small frames (stall torque ≤ 2 N·m) with their rated voltage unknown:
    // no winding can be estimated, and with their high K_T and R none reaches the tab's speed
    // at its torque on 22…29 V (on a high enough bus they would: the exit says so)
    let mut small = c.clone();
    small.motors.retain(|m| m.stall_torque <= 2.0);
    for m in &mut small.motors {
        m.rated_bus_voltage = None;
    }
    assert!(small.motors.len() >= 4);
    let f = fit::fit(&small).unwrap();
    let req = tab();
    match sizing::size_gear_type(&req, &small, &f, GearType::Spur, Scope::Envelope) {
        Err(e @ SizingError::Infeasible { .. }) => {
            let SizingError::Infeasible {
                cause,
                constraint,
                detail,
            } = &e
            else {
                unreachable!()
            };
            assert_eq!(*cause, Cause::Bus, "{e}");
            assert_eq!(constraint, snap::BUS_CONSTRAINT);
            // the exit names the component, the bound and the bus
            assert!(detail.contains("motor"), "{detail}");
            assert!(detail.contains("28 V bus (22…29 V"), "{detail}");
            assert!(detail.contains("rad/s"), "{detail}");
        }
        other => panic!("expected the bus as the cause, got {other:?}"),
    }
    // removing exactly that cause: one motor wound for the bus
    let mut with_item = small.clone();
    with_item.motors.push(wound_for_28_v(c));
    let f = fit::fit(&with_item).unwrap();
    let d = sizing::size_gear_type(&req, &with_item, &f, GearType::Spur, Scope::Envelope)
        .expect("a motor for the bus makes the tab size");
    assert_eq!(d.components[0].model, "NX310 28 V test winding");
    assert!(d.verification.pass, "{:#?}", d.verification.checks);
}

#[test]
fn a_catalogue_range_exit_names_the_component_kind_and_its_bound() {
    let (c, _) = catalogs();
    let rudder = requirements::rudder();
    // the pre-loaded screws that carry the rudder's peak rod force taken out
    let peak = STEP_LOAD_AMPLIFICATION * Geometry::new(&rudder).unwrap().rod_force;
    let mut weak = c.clone();
    weak.screws.retain(|s| !s.preloaded || s.static_load < peak);
    assert!(weak.screws.iter().any(|s| s.preloaded));
    let f = fit::fit(&weak).unwrap();
    match sizing::size_gear_type(&rudder, &weak, &f, GearType::Helical, Scope::Nominal) {
        Err(SizingError::Infeasible {
            cause,
            constraint,
            detail,
        }) => {
            assert_eq!(cause, Cause::CatalogueRange, "{detail}");
            assert_eq!(constraint, "peak screw force");
            assert_eq!(snap::constraint_kind(&constraint), "ball screw");
            assert!(detail.contains("ball screw"), "{detail}");
            assert!(detail.contains("largest static load"), "{detail}");
        }
        other => panic!("expected a catalogue-range exit, got {other:?}"),
    }
}
