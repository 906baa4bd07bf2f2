//! Step-response figures by their textbook definitions (Ogata, *Modern Control Engineering*,
//! §5-3; MATLAB `stepinfo`), exactly as `ema-brief.md` §6.1 states them. One implementation,
//! used by the sizing verification, `simulate`, `sweep`, `freq`, the reports and the tests;
//! fmu-tests recompute the same figures in Python from the FMU's outputs.
//!
//! For a step from θ0 to the command θ_ref, with `y_ss` the steady-state value:
//! - `y_ss`: the mean of θ over the last [`FINAL_WINDOW`] of the run (time-weighted: the
//!   trapezoidal integral over the window divided by its length, θ interpolated linearly at
//!   the window's start);
//! - settling time: the first time after which |θ − y_ss| ≤ 2 % · |y_ss − θ0| holds to the end
//!   of the run (the band is around the *final value*), interpolated linearly between the
//!   last sample outside the band and the next one;
//! - overshoot: (max θ − y_ss)/|y_ss − θ0| for a rising step ((y_ss − min θ)/… for a falling
//!   one), 0 when negative;
//! - steady-state error: |θ_ref − y_ss| / |θ_ref − θ0|;
//! - average rate 15–85 %: 0.70 · |y_ss − θ0| / (t85 − t15), t15 and t85 the first crossings of
//!   θ0 + 0.15 (y_ss − θ0) and θ0 + 0.85 (y_ss − θ0), interpolated linearly;
//! - maximum rate: max |θ̇| over the run.
//!
//! Units are the caller's (rad and s in this project): every figure is in the units of its
//! inputs, overshoot and steady-state error are fractions.

use thiserror::Error;

/// Length of the end of the run whose mean is the steady-state value (s).
pub const FINAL_WINDOW: f64 = 0.05;
/// Half-width of the settling band, as a fraction of the step |y_ss − θ0|.
pub const SETTLING_BAND: f64 = 0.02;

/// The figures of one step response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepFigures {
    /// Steady-state value y_ss: mean of θ over the last [`FINAL_WINDOW`].
    pub final_value: f64,
    /// Time from which θ stays within ±2 % of the step around y_ss (s; the time of the first
    /// sample when it never leaves the band, infinite when the last sample is outside it).
    pub settling_time: f64,
    /// Peak beyond y_ss in the direction of the step, as a fraction of |y_ss − θ0|; ≥ 0.
    pub overshoot: f64,
    /// |θ_ref − y_ss| / |θ_ref − θ0|.
    pub steady_state_error: f64,
    /// Largest |θ̇| over the run.
    pub max_rate: f64,
    /// 0.70 · |y_ss − θ0| / (t85 − t15); 0 when θ never reaches 85 % of the step.
    pub avg_rate: f64,
}

/// Why the figures cannot be computed from the series given.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FigureError {
    #[error("the series differ in length: {time} times, {theta} angles, {rate} rates")]
    Lengths {
        time: usize,
        theta: usize,
        rate: usize,
    },
    #[error("the run has {0} samples; at least 2 are needed")]
    TooShort(usize),
    #[error("the run lasts {0} s, shorter than the {FINAL_WINDOW} s whose mean is the final value")]
    ShorterThanWindow(f64),
    #[error("times must increase strictly: t[{index}] = {value} s follows {previous} s")]
    TimeNotIncreasing {
        index: usize,
        value: f64,
        previous: f64,
    },
    #[error("sample {index} is not finite (t = {time} s, theta = {theta}, rate = {rate})")]
    NotFinite {
        index: usize,
        time: f64,
        theta: f64,
        rate: f64,
    },
    #[error("the command does not move: theta_ref = theta0 = {0}")]
    NoCommandedStep(f64),
    #[error("the response does not move: the final value {final_value} equals theta0")]
    NoResponse { final_value: f64 },
}

/// The §6.1 figures of the response `theta(time)` (with rate `theta_dot`) to a step of the
/// command from `theta0` to `theta_ref`.
pub fn step_figures(
    time: &[f64],
    theta: &[f64],
    theta_dot: &[f64],
    theta0: f64,
    theta_ref: f64,
) -> Result<StepFigures, FigureError> {
    check(time, theta, theta_dot)?;
    if theta_ref == theta0 {
        return Err(FigureError::NoCommandedStep(theta0));
    }
    let final_value = final_value(time, theta)?;
    let step = final_value - theta0;
    if step == 0.0 {
        return Err(FigureError::NoResponse { final_value });
    }
    let dir = step.signum();
    let size = step.abs();

    let band = SETTLING_BAND * size;
    let settling_time = match theta.iter().rposition(|y| (y - final_value).abs() > band) {
        None => time[0],
        // still outside the band at the end (it rings about its mean): it never settles
        Some(k) if k + 1 == time.len() => f64::INFINITY,
        Some(k) => {
            let (e0, e1) = (
                (theta[k] - final_value).abs() - band,
                (theta[k + 1] - final_value).abs() - band,
            );
            time[k] + (time[k + 1] - time[k]) * e0 / (e0 - e1)
        }
    };

    let peak = theta
        .iter()
        .map(|y| dir * (y - final_value))
        .fold(f64::NEG_INFINITY, f64::max);
    let overshoot = (peak / size).max(0.0);
    let steady_state_error = (theta_ref - final_value).abs() / (theta_ref - theta0).abs();
    let max_rate = theta_dot.iter().map(|w| w.abs()).fold(0.0, f64::max);

    let avg_rate = match (
        first_crossing(time, theta, theta0 + 0.15 * step, dir),
        first_crossing(time, theta, theta0 + 0.85 * step, dir),
    ) {
        (Some(t15), Some(t85)) if t85 > t15 => 0.70 * size / (t85 - t15),
        _ => 0.0,
    };

    Ok(StepFigures {
        final_value,
        settling_time,
        overshoot,
        steady_state_error,
        max_rate,
        avg_rate,
    })
}

fn check(time: &[f64], theta: &[f64], rate: &[f64]) -> Result<(), FigureError> {
    if time.len() != theta.len() || time.len() != rate.len() {
        return Err(FigureError::Lengths {
            time: time.len(),
            theta: theta.len(),
            rate: rate.len(),
        });
    }
    if time.len() < 2 {
        return Err(FigureError::TooShort(time.len()));
    }
    for k in 0..time.len() {
        if !(time[k].is_finite() && theta[k].is_finite() && rate[k].is_finite()) {
            return Err(FigureError::NotFinite {
                index: k,
                time: time[k],
                theta: theta[k],
                rate: rate[k],
            });
        }
        if k > 0 && time[k] <= time[k - 1] {
            return Err(FigureError::TimeNotIncreasing {
                index: k,
                value: time[k],
                previous: time[k - 1],
            });
        }
    }
    let duration = time[time.len() - 1] - time[0];
    if duration < FINAL_WINDOW {
        return Err(FigureError::ShorterThanWindow(duration));
    }
    Ok(())
}

/// Time-weighted mean of θ over the last [`FINAL_WINDOW`] (trapezoidal rule; θ interpolated
/// linearly at the window's start).
pub fn final_value(time: &[f64], theta: &[f64]) -> Result<f64, FigureError> {
    check(time, theta, theta)?;
    let end = time[time.len() - 1];
    let start = end - FINAL_WINDOW;
    // first sample strictly after the window's start
    let k = time.partition_point(|&t| t <= start);
    let y_start = if k == 0 {
        theta[0]
    } else {
        let (t0, t1) = (time[k - 1], time[k]);
        theta[k - 1] + (theta[k] - theta[k - 1]) * (start - t0) / (t1 - t0)
    };
    let mut area = 0.0;
    let (mut t_prev, mut y_prev) = (start, y_start);
    for j in k..time.len() {
        area += 0.5 * (y_prev + theta[j]) * (time[j] - t_prev);
        (t_prev, y_prev) = (time[j], theta[j]);
    }
    Ok(area / FINAL_WINDOW)
}

/// First time θ reaches `level` moving in direction `dir` (±1), interpolated linearly.
fn first_crossing(time: &[f64], theta: &[f64], level: f64, dir: f64) -> Option<f64> {
    let k = theta.iter().position(|y| dir * (y - level) >= 0.0)?;
    if k == 0 {
        return Some(time[0]);
    }
    let (t0, t1, y0, y1) = (time[k - 1], time[k], theta[k - 1], theta[k]);
    Some(t0 + (level - y0) * (t1 - t0) / (y1 - y0))
}
