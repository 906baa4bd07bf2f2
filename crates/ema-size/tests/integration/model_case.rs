//! The baseline rudder actuator against the case study (ema-brief §6) and the numerical
//! properties the FMU promises: energy balance, convergence, step-size independence.

use ema::model::tuning::{self, Targets};
use ema::model::variables::Parameters;
use ema_size::analysis::{Run, simulate, step_figures, step_inputs};

const TARGET: f64 = 0.523_598_775_598_298_8; // 30°
const LOAD: f64 = 3050.0;

fn case(p: &Parameters, step: f64) -> Run {
    simulate(p, |_| step_inputs(TARGET, LOAD), 1.5, step).expect("the case runs")
}

#[test]
fn baseline_meets_the_case_study_requirements() {
    let run = case(&Parameters::default(), 1e-3);
    let f = step_figures(&run, 0.0, TARGET).unwrap();
    assert!(f.settling_time <= 0.85, "settling {} s", f.settling_time);
    assert!(f.overshoot < 0.10, "overshoot {}", f.overshoot);
    assert!(
        f.steady_state_error < 0.01,
        "steady-state error {}",
        f.steady_state_error
    );
    assert!(
        f.max_rate.to_degrees() <= 40.0,
        "max rate {} deg/s",
        f.max_rate.to_degrees()
    );
    assert!(
        f.avg_rate.to_degrees() >= 32.0,
        "average rate {} deg/s",
        f.avg_rate.to_degrees()
    );
}

#[test]
fn baseline_gains_are_the_tuning_rule_applied_to_the_baseline() {
    let p = Parameters::default();
    let targets = Targets {
        surface_rate: 38f64.to_radians(),
        max_rate: 40f64.to_radians(),
        avg_rate: 32f64.to_radians(),
        deflection_range: (0.0, TARGET),
        hinge_moment: LOAD,
        supply_voltage: 270.0,
        step: TARGET,
        settling_time: 0.85,
    };
    let mut designed = p.clone();
    tuning::design(&p, &targets).unwrap().apply(&mut designed);
    assert_eq!(
        designed, p,
        "modelDescription/EMA.xml gains differ from tuning::design"
    );
}

fn max_abs_residual(run: &Run) -> f64 {
    run.outputs
        .iter()
        .map(|o| o.energy_residual.abs())
        .fold(0.0, f64::max)
}

#[test]
fn energy_balance_closes_and_tightens_with_the_step() {
    let p = Parameters::default();
    let run = case(&p, 1e-3);
    let supplied = run.outputs.last().unwrap().energy_supplied;
    let coarse = max_abs_residual(&run);
    assert!(
        supplied > 1000.0,
        "the case draws about 2 kJ, got {supplied}"
    );
    assert!(
        coarse < 1e-3 * supplied,
        "residual {coarse} J of {supplied} J"
    );
    // the solver refines internal steps whose own balance error exceeds solver_tolerance, so
    // the residual tightens with that tolerance and the step together
    let fine = max_abs_residual(&case(
        &Parameters {
            solver_step: p.solver_step / 2.0,
            solver_tolerance: p.solver_tolerance / 100.0,
            ..p.clone()
        },
        1e-3,
    ));
    assert!(
        fine < 0.5 * coarse,
        "halving the step, solver_tolerance / 100: residual {coarse} -> {fine}"
    );
}

#[test]
fn halving_the_internal_step_changes_theta_by_less_than_1e_5_rad() {
    let p = Parameters::default();
    let a = case(&p, 1e-3).series(|o| o.theta);
    let b = case(
        &Parameters {
            solver_step: p.solver_step / 2.0,
            ..p
        },
        1e-3,
    )
    .series(|o| o.theta);
    let d = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(d < 1e-5, "max |dtheta| = {d}");
}

#[test]
fn outputs_do_not_depend_on_the_communication_step() {
    let p = Parameters::default();
    let fine = case(&p, 1e-4);
    let mid = case(&p, 1e-3);
    let coarse = case(&p, 1e-2);
    let (mut d_mid, mut d_fine) = (0.0f64, 0.0f64);
    for (k, t) in coarse.time.iter().enumerate() {
        let th = coarse.outputs[k].theta;
        let th_mid = mid.outputs[k * 10].theta;
        let th_fine = fine.outputs[k * 100].theta;
        d_mid = d_mid.max((th - th_mid).abs());
        d_fine = d_fine.max((th - th_fine).abs());
        assert!(
            (th - th_mid).abs() < 1e-4 && (th - th_fine).abs() < 1e-4,
            "t = {t}: {th} {th_mid} {th_fine}"
        );
    }
    eprintln!("max |dtheta|: 1e-2 vs 1e-3 s {d_mid:e} rad, vs 1e-4 s {d_fine:e} rad");
}
