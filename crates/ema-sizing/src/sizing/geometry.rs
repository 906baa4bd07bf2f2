//! Stage 1 — installation geometry: hinge moment and deflection range → rod force and stroke
//! through the RLC triangle (worst-case arm over the stroke), rod speed from the rate.

use super::SizingError;
use ema::model::elements::rlc::Rlc;
use ema_case::Requirements;

/// Samples of the deflection range used to find the worst-case arm.
const SAMPLES: usize = 200;

/// What the installation asks of the rod.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    pub rlc: Rlc,
    /// Smallest and largest effective arm over the deflection range (m).
    pub arm_min: f64,
    pub arm_max: f64,
    /// Rod force holding the hinge moment at the smallest arm (N).
    pub rod_force: f64,
    /// Rod travel over the deflection range (m).
    pub stroke: f64,
    /// Rod speed at the maximum surface rate and the largest arm (m/s).
    pub rod_speed: f64,
}

impl Geometry {
    pub fn new(req: &Requirements) -> Result<Self, SizingError> {
        let rlc = Rlc::new(req.horn_radius, req.anchor_distance, req.length_at_zero)
            .map_err(SizingError::Input)?;
        let (lo, hi) = req.deflection_range;
        let arms: Vec<f64> = (0..=SAMPLES)
            .map(|k| {
                rlc.length_and_arm(lo + (hi - lo) * k as f64 / SAMPLES as f64)
                    .1
            })
            .collect();
        let arm_min = arms.iter().cloned().fold(f64::INFINITY, f64::min);
        let arm_max = arms.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        if arm_min <= 0.0 {
            return Err(SizingError::Infeasible {
                cause: crate::sizing::Cause::Installation,
                constraint: "effective RLC arm > 0 over the travel".into(),
                detail: format!(
                    "the RLC geometry reaches a dead point (effective arm {arm_min:.4} m) within \
                     the deflection range"
                ),
            });
        }
        Ok(Geometry {
            rlc,
            arm_min,
            arm_max,
            rod_force: req.hinge_moment.abs() / arm_min,
            stroke: rlc.extension(hi) - rlc.extension(lo),
            rod_speed: req.max_rate * arm_max,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rudder_geometry_matches_a_hand_calculation() {
        let g = Geometry::new(&ema_case::rudder()).unwrap();
        // perpendicular rod at θ = 0: arm 0.15 m; at 30° (hand calc in rlc.rs) 0.1324 m
        assert!((g.arm_max - 0.15).abs() < 1e-6, "{}", g.arm_max);
        assert!((g.arm_min - 0.13242).abs() < 2e-4, "{}", g.arm_min);
        assert!((g.rod_force - 3050.0 / g.arm_min).abs() < 1e-9);
        assert!(g.rod_force > 22_000.0 && g.rod_force < 24_000.0);
        // stroke: L(30°) − L0 = 0.5753 − 0.5
        assert!((g.stroke - 0.0753).abs() < 5e-4, "{}", g.stroke);
    }
}
