//! Verification: the chosen actuator is simulated with the bond-graph model (in process, the
//! same code as the FMU) on the case's step command and step load; every response requirement
//! and every component's peak load is checked against its limit.

use super::snap::Candidate;
use crate::analysis::{Run, simulate, step_figures};
use crate::error::SimulationError;
use crate::requirements::Requirements;
use crate::sizing::outcome::{Check, Relation, Verification};
use ema::model::variables::{Inputs, Parameters};

/// Communication step of the verification run (s).
pub const STEP: f64 = 1e-3;

fn peak(run: &Run, f: impl Fn(&ema::model::variables::Outputs) -> f64) -> f64 {
    run.outputs.iter().map(|o| f(o).abs()).fold(0.0, f64::max)
}

/// Simulates `params` on the case and checks the result against `req` and the ratings of `c`.
pub fn verify(
    req: &Requirements,
    c: &Candidate,
    params: &Parameters,
) -> Result<(Verification, Run), SimulationError> {
    let inputs = Inputs {
        theta_ref: req.step_command,
        hinge_moment: req.hinge_moment,
        supply_voltage: req.supply_voltage,
        temperature: req.temperature,
        ..Inputs::default()
    };
    let run = simulate(params, |_| inputs.clone(), req.stop_time, STEP).map_err(SimulationError)?;
    let f = step_figures(&run, run.outputs[0].theta, req.step_command)
        .map_err(|e| SimulationError(format!("the case's step response: {e}")))?;
    let kt = params.motor_stall_torque / params.motor_stall_current;
    let electrical_limit = req.supply_voltage / kt;
    let peak_motor_torque = peak(&run, |o| o.motor_torque);
    let peak_screw_force = peak(&run, |o| o.screw_force);
    let peak_pinion = peak(&run, |o| o.pinion_torque);
    let peak_gear = peak(&run, |o| o.gear_torque);
    let peak_speed = peak(&run, |o| o.motor_speed);
    let checks = vec![
        Check::new(
            "settling time (2 %)",
            f.settling_time,
            Relation::AtMost,
            req.settling_time,
            "s",
        ),
        Check::new(
            "overshoot",
            f.overshoot * 100.0,
            Relation::Below,
            req.overshoot * 100.0,
            "%",
        ),
        Check::new(
            "steady-state error",
            f.steady_state_error * 100.0,
            Relation::Below,
            req.steady_state_error * 100.0,
            "%",
        ),
        Check::new(
            "max deflection rate",
            f.max_rate.to_degrees(),
            Relation::AtMost,
            req.max_rate.to_degrees(),
            "deg/s",
        ),
        Check::new(
            "15-85 % average rate",
            f.avg_rate.to_degrees(),
            Relation::AtLeast,
            req.avg_rate.to_degrees(),
            "deg/s",
        ),
        Check::new(
            "motor torque vs peak rating",
            peak_motor_torque,
            Relation::AtMost,
            c.motor.peak_torque,
            "N.m",
        ),
        Check::new(
            "motor speed vs U_S/K_V",
            peak_speed,
            Relation::AtMost,
            electrical_limit,
            "rad/s",
        ),
        Check::new(
            "pinion torque vs rating",
            peak_pinion,
            Relation::AtMost,
            c.gear.pinion_torque_rating,
            "N.m",
        ),
        Check::new(
            "gear torque vs rating",
            peak_gear,
            Relation::AtMost,
            c.gear.gear_torque_rating,
            "N.m",
        ),
        Check::new(
            "screw force vs static load rating",
            peak_screw_force,
            Relation::AtMost,
            c.screw.static_load,
            "N",
        ),
        Check::new(
            "brake holding torque vs 1.25 x back-driving torque",
            c.brake.holding_torque,
            Relation::AtLeast,
            c.assessment.brake_needed,
            "N.m",
        ),
    ];
    let pass = checks.iter().all(|c| c.pass);
    let v = Verification {
        settling_time_s: f.settling_time,
        overshoot: f.overshoot,
        steady_state_error: f.steady_state_error,
        max_rate_deg_s: f.max_rate.to_degrees(),
        avg_rate_deg_s: f.avg_rate.to_degrees(),
        peak_motor_torque_nm: peak_motor_torque,
        peak_screw_force_n: peak_screw_force,
        peak_supply_power_w: run
            .outputs
            .iter()
            .map(|o| o.supply_power)
            .fold(f64::NEG_INFINITY, f64::max),
        peak_supply_current_a: run
            .outputs
            .iter()
            .map(|o| o.supply_current)
            .fold(f64::NEG_INFINITY, f64::max),
        checks,
        pass,
    };
    Ok((v, run))
}
