//! What the installation allows, before sizing (ema-brief §7): the surface on its attachment
//! (stiffness k at the horn's arm b, surface inertia I_s) under the design hinge-moment step M.
//! No actuator changes these figures:
//! - **static deflection** M/(k·b²) of the surface on its attachment: with the loop closed on
//!   the rod (`[control] feedback = "rod"`, the default) part of the steady-state error
//!   whatever the actuator holds; it must be below the allowance (steady-state error × step).
//!   With the sensor on the surface's hinge line (`feedback = "surface"`) the loop holds the
//!   surface and corrects it, so it is no criterion; the error names that option;
//! - **ring** after the hinge-moment step, rate amplitude M/(b·√(k·I_s)) = M/√(k·b²·I_s): it adds
//!   to the slew rate and must leave room below the maximum rate (the ring rule's bound of
//!   `ema::model::tuning::ring_filter_floor`);
//! - **mode** b·√(k/I_s): reported; the controller caps its position crossover at 1/8 of it.
//!
//! A figure beyond its limit is [`Cause::Installation`], naming the figure and the attachment
//! stiffness that would do: the one whose figure is at ema-brief §7's well-posed fraction
//! (⅓ of the allowance for the deflection, ⅔ of the maximum rate for the ring).

use super::reference::{RATE_FRACTION, ring};
use super::{Cause, SizingError};
use ema::model::tuning::RING_ALLOWANCE;
use ema_case::{Feedback, Requirements};

/// ema-brief §7: a well-posed installation deflects statically by less than this fraction of
/// the steady-state-error allowance ...
pub const WELL_POSED_DEFLECTION: f64 = 1.0 / 3.0;
/// ... and rings after the hinge-moment step by less than this fraction of the maximum rate.
pub const WELL_POSED_RING: f64 = 2.0 / 3.0;

/// The installation's figures of case `req`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Figures {
    /// Arm at the end of the step, where the surface is held (m).
    pub arm: f64,
    /// Static deflection of the surface on its attachment under the design hinge moment (rad).
    pub static_deflection: f64,
    /// The steady-state error allowance, steady_state_error × |step| (rad).
    pub deflection_allowance: f64,
    /// Ring rate amplitude after the hinge-moment step (rad/s, at the arm at θ = 0).
    pub ring: f64,
    /// The ring's bound: max_rate − RING_ALLOWANCE·(max_rate − design rate) (rad/s).
    pub ring_bound: f64,
    /// Surface mode on the attachment (rad/s).
    pub mode: f64,
}

impl Figures {
    pub fn new(req: &Requirements) -> Figures {
        let rlc = ema::model::elements::rlc::Rlc::new(
            req.horn_radius,
            req.anchor_distance,
            req.length_at_zero,
        )
        .ok();
        let arm_at = |theta: f64| rlc.map_or(req.horn_radius, |r| r.length_and_arm(theta).1);
        let (arm, arm0) = (arm_at(req.step_command), arm_at(0.0));
        let (ring, _) = ring(req);
        Figures {
            arm,
            static_deflection: req.hinge_moment.abs() / (req.attachment_stiffness * arm * arm),
            deflection_allowance: req.steady_state_error * req.step_command.abs(),
            ring,
            ring_bound: req.max_rate * (1.0 - RING_ALLOWANCE * (1.0 - RATE_FRACTION)),
            mode: arm0 * (req.attachment_stiffness / req.surface_inertia).sqrt(),
        }
    }
}

/// The attachment stiffness (N/m) at which the static deflection is at the well-posed fraction
/// of the allowance (deflection ∝ 1/k).
fn deflection_stiffness(f: &Figures, k: f64) -> f64 {
    k * f.static_deflection / (WELL_POSED_DEFLECTION * f.deflection_allowance)
}

/// The attachment stiffness (N/m) at which the ring is at the well-posed fraction of the
/// maximum rate (ring ∝ 1/√k).
fn ring_stiffness(f: &Figures, k: f64, max_rate: f64) -> f64 {
    k * (f.ring / (WELL_POSED_RING * max_rate)).powi(2)
}

/// The static deflection is part of the surface's error: the loop is closed on the rod.
fn deflection_counts(req: &Requirements) -> bool {
    req.feedback == Feedback::Rod
}

/// The attachment stiffness (N/m) at which the figures that count ([`check`]) are at
/// ema-brief §7's well-posed fractions, never below the case's own: what [`check`] names when
/// it fails.
pub fn stiffness_that_would_do(req: &Requirements) -> f64 {
    let f = Figures::new(req);
    let k = req.attachment_stiffness;
    let deflection = if deflection_counts(req) {
        deflection_stiffness(&f, k)
    } else {
        0.0
    };
    deflection.max(ring_stiffness(&f, k, req.max_rate)).max(k)
}

/// [`Cause::Installation`] when the attachment's static deflection or its ring leaves no room
/// for an actuator: every figure at fault named, and the stiffness that mends them all.
pub fn check(req: &Requirements) -> Result<Figures, SizingError> {
    let f = Figures::new(req);
    let k = req.attachment_stiffness;
    let mut faults: Vec<(&str, String, f64)> = Vec::new();
    if deflection_counts(req) && f.static_deflection >= f.deflection_allowance {
        faults.push((
            "static deflection",
            format!(
                "deflects the surface statically by {:.4}° under {:.0} N.m at the {:.4} m arm, \
                 not below the steady-state-error allowance {:.4}° ({:.2} % of the {:.2}° step) \
                 with the loop closed on the rod",
                f.static_deflection.to_degrees(),
                req.hinge_moment,
                f.arm,
                f.deflection_allowance.to_degrees(),
                req.steady_state_error * 100.0,
                req.step_command.to_degrees(),
            ),
            deflection_stiffness(&f, k),
        ));
    }
    if f.ring >= f.ring_bound {
        faults.push((
            "ring after the hinge-moment step",
            format!(
                "rings after the {:.0} N.m hinge-moment step at {:.1}°/s (M/sqrt(k.b^2.I), \
                 surface {} kg.m2, mode {:.0} rad/s), not below {:.1}°/s (the room of the \
                 {:.1}°/s max_rate) whatever the actuator",
                req.hinge_moment,
                f.ring.to_degrees(),
                req.surface_inertia,
                f.mode,
                f.ring_bound.to_degrees(),
                req.max_rate.to_degrees(),
            ),
            ring_stiffness(&f, k, req.max_rate),
        ));
    }
    if faults.is_empty() {
        return Ok(f);
    }
    let needed = faults.iter().map(|x| x.2).fold(k, f64::max);
    let surface_sensor = if faults.iter().any(|x| x.0 == "static deflection") {
        "; or, for the static deflection, the position sensor on the surface's hinge line \
         ([control] feedback = \"surface\"): the loop then holds the surface and corrects it"
    } else {
        ""
    };
    Err(SizingError::Infeasible {
        cause: Cause::Installation,
        constraint: format!(
            "attachment_stiffness: {}",
            faults.iter().map(|x| x.0).collect::<Vec<_>>().join(", ")
        ),
        detail: format!(
            "the installation (attachment {:.1} N/um) {}; an attachment of {:.1} N/um \
             (static deflection at most 1/3 of the allowance, ring at most 2/3 of max_rate: \
             ema-brief §7) would do{surface_sensor}",
            k * 1e-6,
            faults
                .iter()
                .map(|x| x.1.as_str())
                .collect::<Vec<_>>()
                .join("; and it "),
            needed * 1e-6
        ),
    })
}
