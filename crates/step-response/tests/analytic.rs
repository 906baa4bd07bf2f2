//! The figures of analytic step responses whose settling time, overshoot and rates are known
//! in closed form (or found by bisection on the continuous function, independently of the
//! sampled implementation).

use std::f64::consts::FRAC_PI_6;
use step_response::{FigureError, StepFigures, step_figures};

const DT: f64 = 1e-4;

fn sample(duration: f64, f: impl Fn(f64) -> (f64, f64)) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = (duration / DT).round() as usize;
    let time: Vec<f64> = (0..=n).map(|k| k as f64 * DT).collect();
    let (theta, rate) = time.iter().map(|&t| f(t)).unzip();
    (time, theta, rate)
}

fn figures(
    duration: f64,
    theta0: f64,
    theta_ref: f64,
    f: impl Fn(f64) -> (f64, f64),
) -> StepFigures {
    let (t, y, w) = sample(duration, f);
    step_figures(&t, &y, &w, theta0, theta_ref).unwrap()
}

#[test]
fn first_order_response() {
    // θ = A(1 − e^(−t/τ)): settles (2 %) at τ·ln 50, 15 → 85 % in τ·ln(0.85/0.15), peak rate A/τ
    let (a, tau) = (FRAC_PI_6, 0.1);
    let f = figures(3.0, 0.0, a, |t| {
        (a * (1.0 - (-t / tau).exp()), a / tau * (-t / tau).exp())
    });
    assert!((f.final_value - a).abs() < 1e-9 * a);
    assert!(
        (f.settling_time - tau * 50f64.ln()).abs() < 1e-6,
        "{}",
        f.settling_time
    );
    assert!(f.overshoot < 1e-9, "{}", f.overshoot); // y_ss is a mean, a hair below the last samples
    assert!(f.steady_state_error < 1e-8);
    assert!((f.max_rate - a / tau).abs() < 1e-12);
    let avg = 0.7 * a / (tau * (0.85f64 / 0.15).ln());
    assert!(
        (f.avg_rate - avg).abs() < 1e-6 * avg,
        "{} vs {avg}",
        f.avg_rate
    );
}

/// θ = A·[1 − e^(−ζωt)·(cos ω_d t + ζ/√(1−ζ²)·sin ω_d t)] and its derivative.
fn second_order(a: f64, zeta: f64, omega: f64) -> impl Fn(f64) -> (f64, f64) {
    let wd = omega * (1.0 - zeta * zeta).sqrt();
    let s = zeta / (1.0 - zeta * zeta).sqrt();
    move |t| {
        let e = (-zeta * omega * t).exp();
        let y = a * (1.0 - e * ((wd * t).cos() + s * (wd * t).sin()));
        let dy = a * e * omega / (1.0 - zeta * zeta).sqrt() * (wd * t).sin();
        (y, dy)
    }
}

#[test]
fn underdamped_second_order_response() {
    let (a, zeta, omega) = (FRAC_PI_6, 0.38, 12.0);
    let resp = second_order(a, zeta, omega);
    let f = figures(6.0, 0.0, a, &resp);

    // overshoot e^(−πζ/√(1−ζ²)) at t = π/ω_d
    let os = (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
    assert!((f.overshoot - os).abs() < 1e-6, "{} vs {os}", f.overshoot);

    // settling: the last time |θ − A| = 2 % A, by bisection on the continuous response,
    // scanning back from the end in steps shorter than a quarter period
    let g = |t: f64| (resp(t).0 - a).abs() - 0.02 * a;
    let mut hi = 6.0;
    while g(hi - 1e-3) < 0.0 {
        hi -= 1e-3;
    }
    let mut lo = hi - 1e-3;
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 { lo = mid } else { hi = mid }
    }
    assert!(
        (f.settling_time - hi).abs() < 1e-6,
        "{} vs {hi}",
        f.settling_time
    );
    // and it is of the order of the envelope estimate 4/(ζω), well past the first peak
    assert!(f.settling_time > 0.6 * 4.0 / (zeta * omega) && f.settling_time < 4.0 / (zeta * omega));

    let peak_rate = (0..60000)
        .map(|k| resp(k as f64 * 1e-4).1.abs())
        .fold(0.0, f64::max);
    assert!((f.max_rate - peak_rate).abs() < 1e-12);
}

#[test]
fn response_that_settles_off_the_command() {
    // a drooping servo: settles at 90 % of the command; the band is around where it settles
    let (cmd, tau) = (FRAC_PI_6, 0.1);
    let fin = 0.9 * cmd;
    let f = figures(3.0, 0.0, cmd, |t| {
        (fin * (1.0 - (-t / tau).exp()), fin / tau * (-t / tau).exp())
    });
    assert!((f.final_value - fin).abs() < 1e-9);
    assert!((f.steady_state_error - 0.1).abs() < 1e-8);
    assert!((f.settling_time - tau * 50f64.ln()).abs() < 1e-6);
    let avg = 0.7 * fin / (tau * (0.85f64 / 0.15).ln());
    assert!((f.avg_rate - avg).abs() < 1e-6 * avg);
}

#[test]
fn overshooting_response_settles_by_the_final_value_not_the_command() {
    // settles at 99 % of the command after ringing: a band around the command (±2 % of it)
    // would end the settling on the low side, the band around y_ss on both sides
    let (a, zeta, omega) = (0.99 * FRAC_PI_6, 0.5, 10.0);
    let resp = second_order(a, zeta, omega);
    let f = figures(5.0, 0.0, FRAC_PI_6, &resp);
    assert!((f.final_value - a).abs() < 1e-9);
    assert!((f.steady_state_error - 0.01).abs() < 1e-8);
    let os = (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
    assert!((f.overshoot - os).abs() < 1e-6);
}

#[test]
fn falling_step_from_a_deflected_surface() {
    // 15° → 14.5°, first order: figures are relative to the step, signs to its direction
    let (th0, cmd, tau) = (15f64.to_radians(), 14.5f64.to_radians(), 0.05);
    let d = cmd - th0;
    let f = figures(2.0, th0, cmd, |t| {
        (
            th0 + d * (1.0 - (-t / tau).exp()),
            d / tau * (-t / tau).exp(),
        )
    });
    assert!(f.overshoot < 1e-9, "{}", f.overshoot); // y_ss is a mean, a hair below the last samples
    assert!((f.settling_time - tau * 50f64.ln()).abs() < 1e-6);
    assert!((f.max_rate - d.abs() / tau).abs() < 1e-12);
    let avg = 0.7 * d.abs() / (tau * (0.85f64 / 0.15).ln());
    assert!((f.avg_rate - avg).abs() < 1e-6 * avg);
}

#[test]
fn final_value_is_the_mean_of_the_last_50_ms() {
    // a ramp over the last window: the mean is its middle value
    let (t, y, w) = sample(1.0, |t| {
        (if t < 0.5 { t } else { 0.5 + 0.1 * (t - 0.5) }, 1.0)
    });
    let y_ss = step_response::final_value(&t, &y).unwrap();
    assert!((y_ss - (0.5 + 0.1 * 0.475)).abs() < 1e-12, "{y_ss}");
    // non-uniform samples give the same mean
    let (t2, y2): (Vec<f64>, Vec<f64>) = t
        .iter()
        .zip(&y)
        .enumerate()
        .filter(|(k, _)| k % 7 == 0 || *k == t.len() - 1)
        .map(|(_, (a, b))| (*a, *b))
        .unzip();
    let y_ss2 = step_response::final_value(&t2, &y2).unwrap();
    assert!((y_ss2 - y_ss).abs() < 1e-12);
    let _ = w;
}

#[test]
fn a_response_ringing_at_the_end_never_settles() {
    // a sustained 20 Hz oscillation of ±5 % about 1: the last 50 ms are one period, whose mean
    // is 1; the run ends at a crest, outside the ±2 % band
    let w = 2.0 * std::f64::consts::PI * 20.0;
    let f = figures(1.0125, 0.0, 1.0, |t| {
        (1.0 + 0.05 * (w * t).sin(), 0.05 * w * (w * t).cos())
    });
    assert!((f.final_value - 1.0).abs() < 1e-6, "{}", f.final_value);
    assert_eq!(f.settling_time, f64::INFINITY);
}

#[test]
fn refusals_name_the_problem() {
    let (t, y, w) = sample(1.0, |t| (t, 1.0));
    assert_eq!(
        step_figures(&t, &y[..10], &w, 0.0, 1.0),
        Err(FigureError::Lengths {
            time: t.len(),
            theta: 10,
            rate: t.len()
        })
    );
    assert_eq!(
        step_figures(&t, &y, &w, 0.3, 0.3),
        Err(FigureError::NoCommandedStep(0.3))
    );
    let flat = vec![0.0; t.len()];
    assert!(matches!(
        step_figures(&t, &flat, &w, 0.0, 1.0),
        Err(FigureError::NoResponse { .. })
    ));
    assert!(matches!(
        step_figures(&t[..100], &y[..100], &w[..100], 0.0, 1.0),
        Err(FigureError::ShorterThanWindow(_))
    ));
    let mut bad = y.clone();
    bad[7] = f64::NAN;
    assert!(matches!(
        step_figures(&t, &bad, &w, 0.0, 1.0),
        Err(FigureError::NotFinite { index: 7, .. })
    ));
    let mut back = t.clone();
    back[5] = back[4];
    assert!(matches!(
        step_figures(&back, &y, &w, 0.0, 1.0),
        Err(FigureError::TimeNotIncreasing { index: 5, .. })
    ));
}
