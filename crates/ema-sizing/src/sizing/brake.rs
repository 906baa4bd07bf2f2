//! Stage 4 — brake: the static torque that holds the worst hinge moment referred to the motor
//! shaft through the back-driving efficiencies, times a safety factor; mass and inertia from
//! the catalogue fit (or an item).

use super::gear::Gear;
use super::geometry::Geometry;
use super::screw::Screw;
use ema_catalog::fit::Fits;

/// Engineering assumption: holding torque ≥ 1.25 × the back-driving torque (the baseline's
/// B&R brake holds 1.34 ×).
pub const SAFETY_FACTOR: f64 = 1.25;
/// Engineering assumption (as the baseline): sliding torque 0.8 × holding torque.
pub const KINETIC_RATIO: f64 = 0.8;

#[derive(Debug, Clone, PartialEq)]
pub struct Brake {
    pub holding_torque: f64,
    pub mass: f64,
    pub inertia: f64,
    pub item: Option<ema_catalog::Brake>,
}

/// Torque the load applies to the motor shaft when it back-drives the actuator (N·m): rod force
/// at the smallest arm through the screw and gear back-drive efficiencies (none when either
/// is self-locking).
pub fn back_driving_torque(g: &Geometry, screw: &Screw, gear: &Gear) -> f64 {
    g.rod_force
        * screw.ratio
        * screw.backdrive_efficiency().max(0.0)
        * gear.backdrive_efficiency.max(0.0)
        / gear.ratio()
}

/// Holding torque the brake needs (N·m).
pub fn needed(g: &Geometry, screw: &Screw, gear: &Gear) -> f64 {
    SAFETY_FACTOR * back_driving_torque(g, screw, gear)
}

impl Brake {
    pub fn continuous(holding_torque: f64, f: &Fits) -> Brake {
        let t = holding_torque.max(1e-3);
        Brake {
            holding_torque,
            mass: f.brake_mass.eval(&[t]),
            inertia: f.brake_inertia.eval(&[t]),
            item: None,
        }
    }

    pub fn from_item(b: &ema_catalog::Brake, f: &Fits) -> Brake {
        Brake {
            holding_torque: b.holding_torque,
            mass: b.mass,
            inertia: b
                .inertia
                .unwrap_or_else(|| f.brake_inertia.eval(&[b.holding_torque])),
            item: Some(b.clone()),
        }
    }
}
