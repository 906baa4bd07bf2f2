//! The discrete step the original method left to hand work: the best combination of real
//! catalogue items (and rows of the gear estimation series).
//!
//! The search is exhaustive over the catalogues, pruned by the constraints that involve one
//! item alone: pre-loaded ball screws whose static rating carries the peak rod force, gear
//! pairs of the type whose ratings carry the quasi-static torques of that screw; for each
//! screw/gear pair the lightest brake that holds the back-driving torque; then every motor.
//! Every combination is assessed with the same function as the continuous problem, and the
//! feasible ones are ranked by objective (the verification walks down this list if the first
//! fails). A neighbourhood of the continuous optimum alone is not enough: its motor speed and
//! winding may exist in no catalogue, so the best real actuator can sit far from it (the snap
//! penalty reports the distance).

use super::assess::{Assessment, STEP_LOAD_AMPLIFICATION, assess};
use super::brake::{self, Brake};
use super::gear::Gear;
use super::motor::Motor;
use super::optimize::Problem;
use super::screw::Screw;
use crate::catalog::{Catalogs, GearType};

/// How many of the best combinations are kept.
pub const KEPT: usize = 8;

/// A real combination.
#[derive(Debug, Clone)]
pub struct Candidate {
    pub screw: Screw,
    pub gear: Gear,
    pub brake: Brake,
    pub motor: Motor,
    pub assessment: Assessment,
}

/// Feasible real combinations, best first (at most [`KEPT`]).
pub fn candidates(p: &Problem, c: &Catalogs, gear_type: GearType) -> Vec<Candidate> {
    ranked(p, c, gear_type, KEPT)
}

/// Feasible real combinations, best objective first (at most `keep`; `usize::MAX` for all).
pub fn ranked(p: &Problem, c: &Catalogs, gear_type: GearType, keep: usize) -> Vec<Candidate> {
    let peak_force = STEP_LOAD_AMPLIFICATION * p.geometry.rod_force;
    let screws: Vec<Screw> = c
        .screws
        .iter()
        .filter(|s| s.preloaded && s.static_load >= peak_force)
        .map(|s| Screw::from_item(s, &p.geometry, p.fits))
        .collect();
    let gears: Vec<Gear> = c
        .gears
        .iter()
        .filter(|g| g.gear_type == gear_type)
        .map(Gear::from_item)
        .collect();
    let motors: Vec<Motor> = c.motors.iter().map(Motor::from_item).collect();
    let mut brakes: Vec<Brake> = c
        .brakes
        .iter()
        .map(|b| Brake::from_item(b, p.fits))
        .collect();
    brakes.sort_by(|a, b| a.mass.total_cmp(&b.mass));

    // (objective, peak current, screw, gear, brake, motor) of every feasible combination that
    // can be among the `keep` best: the objective α1·M + α2·i_peak is at least α1·M (weights
    // and current ≥ 0), so a combination whose α1·M already exceeds the keep-th best
    // objective found so far is not assessed (branch and bound; the result is the same)
    let mut found: Vec<(f64, f64, usize, usize, usize, usize)> = Vec::new();
    // the `keep` smallest objectives so far, largest on top (non-negative f64s order as their
    // bits)
    let mut best: std::collections::BinaryHeap<u64> = std::collections::BinaryHeap::new();
    let bounded = keep < usize::MAX && p.req.mass_weight >= 0.0 && p.req.current_weight >= 0.0;
    for (si, screw) in screws.iter().enumerate() {
        let screw_torque = p.geometry.rod_force * screw.ratio / screw.efficiency;
        for (gi, gear) in gears.iter().enumerate() {
            if gear.gear_torque_rating < screw_torque
                || gear.pinion_torque_rating * gear.ratio() * gear.efficiency < screw_torque
            {
                continue;
            }
            let need = brake::needed(&p.geometry, screw, gear);
            let Some(bi) = brakes.iter().position(|b| b.holding_torque >= need) else {
                continue;
            };
            for (mi, motor) in motors.iter().enumerate() {
                if bounded && best.len() >= keep {
                    let bound =
                        p.req.mass_weight * super::assess::mass(screw, gear, &brakes[bi], motor);
                    let kth = f64::from_bits(*best.peek().expect("keep best"));
                    if bound > kth {
                        continue;
                    }
                }
                let a = assess(
                    p.req,
                    &p.geometry,
                    &p.reference,
                    screw,
                    gear,
                    &brakes[bi],
                    motor,
                    &p.operating,
                );
                if a.feasible() {
                    found.push((a.objective, a.peak_current, si, gi, bi, mi));
                    if bounded {
                        best.push(a.objective.max(0.0).to_bits());
                        if best.len() > keep {
                            best.pop();
                        }
                    }
                }
            }
        }
    }
    // on equal objective (same-frame motors of different windings weigh the same) the lower
    // peak current first: the limit of a vanishing current weight α2
    found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    found
        .into_iter()
        .take(keep)
        .map(|(_, _, si, gi, bi, mi)| {
            let (screw, gear, brake, motor) = (&screws[si], &gears[gi], &brakes[bi], &motors[mi]);
            Candidate {
                assessment: assess(
                    p.req,
                    &p.geometry,
                    &p.reference,
                    screw,
                    gear,
                    brake,
                    motor,
                    &p.operating,
                ),
                screw: screw.clone(),
                gear: gear.clone(),
                brake: brake.clone(),
                motor: motor.clone(),
            }
        })
        .collect()
}
