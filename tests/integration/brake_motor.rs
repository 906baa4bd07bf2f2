//! The brake's coil delays, the motor cannot drive through an engaged brake without slipping
//! it, and K_T falls with the magnet temperature — against hand calculations.

use crate::common::{Hand, deg, simulate};
use ema::model::variables::{Inputs, Parameters};

#[test]
fn the_brake_engages_and_releases_after_its_coil_delays() {
    // holding 10 deg against 2000 N·m, the coil is switched off at 0.3 s and on at 0.8 s: the
    // brake grips after brake_engage_delay (40 ms) and lets go after brake_release_delay
    // (155 ms), on the next internal step (1/6 ms) of each
    let p = Parameters::default();
    let run = simulate(
        &p,
        |t| Inputs {
            theta_ref: deg(10.0),
            hinge_moment: 2000.0,
            brake_release: !(0.3..0.8).contains(&t),
            ..Inputs::default()
        },
        1.2,
        1e-4,
    );
    assert!(run.error.is_none());
    let gripped =
        |o: &ema::model::variables::Outputs| o.brake_torque.abs() > 1.5 * p.brake_residual_torque;
    let engaged_at = run.time[run.out.iter().position(gripped).unwrap()];
    let released_at = run.time[run.out.iter().rposition(gripped).unwrap() + 1];
    println!("brake grips at {engaged_at:.4} s, lets go at {released_at:.4} s");
    let h = p.solver_step;
    assert!(engaged_at >= 0.3 + p.brake_engage_delay - 1e-9);
    assert!(engaged_at <= 0.3 + p.brake_engage_delay + h + 1e-4);
    assert!(released_at >= 0.8 + p.brake_release_delay - 1e-9);
    assert!(released_at <= 0.8 + p.brake_release_delay + h + 1e-4);
}

#[test]
fn the_motor_cannot_drive_through_an_engaged_brake_without_slipping_it() {
    let p = Parameters::default();
    let engaged = |p: &Parameters| {
        simulate(
            p,
            |_| Inputs {
                theta_ref: deg(10.0),
                brake_release: false,
                ..Inputs::default()
            },
            1.0,
            1e-4,
        )
    };
    // the torque limit (26.7 N·m) exceeds the holding torque (14.5 N·m): the motor slips the
    // brake, which dissipates its sliding torque times the motor angle it slid through
    // (∫|ω_m|·dt, trapezoidal on the 0.1 ms samples)
    let run = engaged(&p);
    assert!(run.error.is_none());
    let o = run.last();
    let path: f64 = run
        .out
        .windows(2)
        .map(|w| 0.5 * (w[0].motor_speed.abs() + w[1].motor_speed.abs()) * 1e-4)
        .sum();
    let hand = p.brake_kinetic_torque * path;
    println!(
        "slipped through {path:.1} rad (net {:.1}): brake dissipated {:.2} J (hand T_k·angle = {hand:.2} J), theta {:.3} deg",
        o.motor_angle,
        o.energy_loss_brake,
        o.theta.to_degrees()
    );
    assert!(o.theta > deg(9.0), "it does get there, slipping");
    assert!((o.energy_loss_brake / hand - 1.0).abs() < 0.02);
    // below the holding torque it cannot move at all
    let weak = Parameters {
        ctrl_torque_limit: 0.9 * p.brake_static_torque,
        ..p.clone()
    };
    let run = engaged(&weak);
    assert!(run.error.is_none());
    assert!(
        run.max_abs(|o| o.motor_angle) < 1e-3,
        "{}",
        run.max_abs(|o| o.motor_angle)
    );
    assert!(run.max_abs(|o| o.theta) < 1e-5);
}

#[test]
fn the_torque_constant_falls_with_the_magnet_temperature() {
    // K_T(T) = K_T,20·(1 + α·(T − 293.15 K)), α = −1.19e-3/K: −5.95 % at +70 °C, +8.9 % at −55 °C
    let p = Parameters::default();
    let h = Hand::new(&p);
    for temperature in [218.15, 293.15, 343.15] {
        let run = simulate(
            &p,
            |_| Inputs {
                theta_ref: deg(10.0),
                hinge_moment: 3050.0,
                temperature,
                ..Inputs::default()
            },
            0.3,
            1e-3,
        );
        assert!(run.error.is_none());
        let o = run.at(0.1);
        let kt = o.motor_torque / o.motor_current;
        let hand = h.kt * (1.0 + p.motor_magnet_temp_coeff * (temperature - 293.15));
        println!("{temperature} K: K_T = {kt:.5} N.m/A (hand {hand:.5})");
        assert!((kt / hand - 1.0).abs() < 1e-12);
        // the gyrator: the back-EMF constant is the same K_T (power conserving)
        assert!(run.relative_residual() < 1e-5);
    }
}
