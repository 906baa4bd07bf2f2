//! Issue 15 item 4: installation-limited cases are named as such (exit 3, installation) before
//! sizing, with the attachment stiffness that would do, and that stiffness makes them size and
//! pass (the named cause is true). Nominal scope (the published method) for the runtime.

use crate::common::catalogs;
use ema_size::catalog::GearType;
use ema_size::requirements::{Feedback, Requirements, rudder};
use ema_size::sizing::outcome::Scope;
use ema_size::sizing::{self, Cause, SizingError, installation};

/// A case on horn `r` with the rod perpendicular to it at 0 (L0 = 5 r), attachment `k` with
/// the structural damping ratio 0.05 of the rudder case (2·0.05·√(k·I/r²)).
#[allow(clippy::too_many_arguments)]
fn case(
    name: &str,
    moment: f64,
    r: f64,
    inertia: f64,
    k: f64,
    travel_deg: f64,
    max_rate_deg: f64,
    steady_state_error: f64,
) -> Requirements {
    let mut req = rudder();
    req.name = name.into();
    req.hinge_moment = moment;
    req.horn_radius = r;
    req.length_at_zero = 5.0 * r;
    req.anchor_distance = (26.0f64).sqrt() * r;
    req.surface_inertia = inertia;
    req.attachment_stiffness = k;
    req.attachment_damping = 0.1 * (k * inertia / (r * r)).sqrt();
    req.deflection_range = (-travel_deg.to_radians(), travel_deg.to_radians());
    req.step_command = travel_deg.to_radians();
    req.max_rate = max_rate_deg.to_radians();
    req.avg_rate = 0.8 * req.max_rate;
    req.settling_time = 2.0 * req.step_command / req.max_rate;
    req.steady_state_error = steady_state_error;
    req.gear_types = vec![GearType::Spur];
    req
}

/// The stiffness the message states (N/µm → N/m): "an attachment of X N/um".
fn stated_stiffness(detail: &str) -> f64 {
    let at = detail.find("an attachment of ").expect(detail) + "an attachment of ".len();
    let number: String = detail[at..]
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.')
        .collect();
    number.parse::<f64>().expect(detail) * 1e6
}

/// Sizes `req` (nominal scope), which must exit 3 with the installation as the cause: its
/// binding constraint and detail.
fn installation_exit(req: &Requirements) -> (String, String) {
    let (c, f) = catalogs();
    let e = sizing::size_in(req, c, f, Scope::Nominal).unwrap_err();
    eprintln!("{}: {e}", req.name);
    let SizingError::Infeasible {
        cause,
        constraint,
        detail,
    } = &e
    else {
        panic!("{e:?}")
    };
    assert_eq!(*cause, Cause::Installation, "{e}");
    (constraint.clone(), detail.clone())
}

/// Exit 3, installation, naming `figure`; then the stated stiffness sizes and passes.
fn named_and_true(mut req: Requirements, figure: &str) {
    let (c, f) = catalogs();
    let (constraint, detail) = &installation_exit(&req);
    assert!(constraint.contains(figure), "{constraint}");
    assert!(
        detail.contains(&format!("{:.1} N/um", req.attachment_stiffness * 1e-6)),
        "{detail}"
    );
    let k = stated_stiffness(detail);
    assert!(k > req.attachment_stiffness, "{k}");
    let ratio = k / req.attachment_stiffness;
    req.attachment_stiffness = k;
    req.attachment_damping *= ratio.sqrt();
    let f_new = installation::check(&req).expect("the stated stiffness is well-posed");
    eprintln!("{}: with {:.1} N/um: {f_new:?}", req.name, k * 1e-6);
    let o = sizing::size_in(&req, c, f, Scope::Nominal).expect("sizes with the stated stiffness");
    let v = &o.chosen().verification;
    assert!(v.pass, "{}: {:?}", req.name, v.checks);
}

#[test]
fn an_aileron_ringing_on_a_soft_attachment_is_named_and_the_stated_stiffness_passes() {
    // 600 N.m, 0.06 m horn, 2 kg.m2, 50 N/um, 50 deg/s: rings at M/sqrt(k r^2 I) = 57 deg/s
    let req = case("aileron-soft", 600.0, 0.06, 2.0, 50e6, 20.0, 50.0, 0.01);
    let fig = installation::Figures::new(&req);
    assert!((fig.ring.to_degrees() - 57.0).abs() < 1.0, "{fig:?}");
    named_and_true(req, "ring");
}

#[test]
fn a_tab_deflecting_on_its_attachment_is_named_and_the_stated_stiffness_passes() {
    // 60 N.m tab, 0.03 m horn, 20 N/um: deflects 0.19 deg statically, the 10 deg step's 0.5 %
    // steady-state error allows 0.05 deg
    let req = case("tab-soft", 60.0, 0.03, 0.1, 20e6, 10.0, 60.0, 0.005);
    let fig = installation::Figures::new(&req);
    assert!(fig.static_deflection > fig.deflection_allowance, "{fig:?}");
    named_and_true(req, "static deflection");
}

#[test]
fn the_rudder_is_well_posed() {
    let f = installation::check(&rudder()).expect("the rudder's installation");
    // ema-brief §7: the rudder rings at about 21 deg/s against 40 deg/s
    assert!((f.ring.to_degrees() - 21.3).abs() < 0.5, "{f:?}");
    assert!(f.static_deflection < installation::WELL_POSED_DEFLECTION * f.deflection_allowance);
}

/// cases/rudder-hinge-sensor.toml: the rudder on a 120 N/um fin attachment held to 0.2 %.
fn hinge_sensor_case() -> Requirements {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../cases/rudder-hinge-sensor.toml");
    ema_size::requirements::load(&path).unwrap()
}

#[test]
fn a_static_deflection_the_rod_sensor_leaves_is_named_with_the_hinge_line_sensor_which_sizes() {
    let surface = hinge_sensor_case();
    assert_eq!(surface.feedback, Feedback::Surface);
    let fig = installation::Figures::new(&surface);
    // the fin attachment deflects more than the whole 0.2 % allowance: no rod-closed loop
    // can hold the surface there
    assert!(fig.static_deflection > fig.deflection_allowance, "{fig:?}");
    let mut rod = surface.clone();
    rod.feedback = Feedback::Rod;
    let (constraint, detail) = &installation_exit(&rod);
    assert!(constraint.contains("static deflection"), "{constraint}");
    assert!(
        detail.contains("[control] feedback = \"surface\""),
        "{detail}"
    );
    // the option it names: the same case with the sensor on the hinge line sizes and passes
    installation::check(&surface).expect("the ring and the mode leave room");
    let (c, f) = catalogs();
    let o = sizing::size_in(&surface, c, f, Scope::Nominal).expect("sizes");
    let v = &o.chosen().verification;
    assert!(v.pass, "{:?}", v.checks);
}
