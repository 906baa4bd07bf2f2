//! Stage 3 — gear train: design variables module m and ratio N_g/N_p for the chosen gear type:
//! torque ratings of pinion and gear, masses, inertias, efficiency and backlash (fits of the
//! estimation series, or one of its rows).

use ema_catalog::fit::GearFits;
use ema_catalog::{GearPair, GearType};

#[derive(Debug, Clone, PartialEq)]
pub struct Gear {
    pub gear_type: GearType,
    pub module: f64,
    pub pinion_teeth: f64,
    pub gear_teeth: f64,
    pub face_width: f64,
    pub pinion_torque_rating: f64,
    pub gear_torque_rating: f64,
    pub pinion_mass: f64,
    pub gear_mass: f64,
    pub pinion_inertia: f64,
    pub gear_inertia: f64,
    pub efficiency: f64,
    pub backdrive_efficiency: f64,
    /// Circumferential backlash at the pitch circle (m).
    pub backlash: f64,
    pub item: Option<GearPair>,
}

impl Gear {
    pub fn ratio(&self) -> f64 {
        self.gear_teeth / self.pinion_teeth
    }
    pub fn pinion_radius(&self) -> f64 {
        0.5 * self.module * self.pinion_teeth
    }
    pub fn gear_radius(&self) -> f64 {
        0.5 * self.module * self.gear_teeth
    }
    pub fn mass(&self) -> f64 {
        self.pinion_mass + self.gear_mass
    }

    /// From the fits at module `m`, ratio `r` and `pinion_teeth` (the series' smallest).
    pub fn continuous(m: f64, r: f64, pinion_teeth: f64, f: &GearFits) -> Gear {
        let (np, ng) = (pinion_teeth, r * pinion_teeth);
        Gear {
            gear_type: f.gear_type,
            module: m,
            pinion_teeth: np,
            gear_teeth: ng,
            face_width: 10.0 * m,
            pinion_torque_rating: f.pinion_torque.eval(&[m, np]),
            gear_torque_rating: f.gear_torque.eval(&[m, ng]),
            pinion_mass: f.pinion_mass.eval(&[m, np]),
            gear_mass: f.gear_mass.eval(&[m, ng]),
            pinion_inertia: f.pinion_inertia.eval(&[m, np]),
            gear_inertia: f.gear_inertia.eval(&[m, ng]),
            efficiency: f.efficiency,
            backdrive_efficiency: f.backdrive_efficiency,
            backlash: f.backlash.eval(&[m]),
            item: None,
        }
    }

    /// One row of the estimation series.
    pub fn from_item(p: &GearPair) -> Gear {
        Gear {
            gear_type: p.gear_type,
            module: p.module,
            pinion_teeth: p.pinion_teeth as f64,
            gear_teeth: p.gear_teeth as f64,
            face_width: p.face_width,
            pinion_torque_rating: p.pinion_torque,
            gear_torque_rating: p.gear_torque,
            pinion_mass: p.pinion_mass,
            gear_mass: p.gear_mass,
            pinion_inertia: p.pinion_inertia,
            gear_inertia: p.gear_inertia,
            efficiency: p.efficiency,
            backdrive_efficiency: p.backdrive_efficiency,
            backlash: p.backlash,
            item: Some(p.clone()),
        }
    }
}
