//! The small-signal frequency response of the deflection to the command, measured by sine
//! dwells of the model in process: a layer below the sizing (whose verification judges the
//! resonance peak with it) and the workbench (`ema-size freq`, which parses its options and
//! draws the Bode plot).

use crate::analysis::SimulationError;
use ema::model::EmaModel;
use ema::model::variables::{Inputs, Parameters};
use ema_base::OptionError;
use ema_case::Requirements;
use fmi_export::contract::{FmuModel, StepError};
use rayon::prelude::*;
use std::f64::consts::PI;

/// `n` frequencies log-spaced from `a` to `b` inclusive (`n = 1` gives `a`); the caller
/// checks 0 < a < b when n > 1.
pub fn log_spaced(a: f64, b: f64, n: usize) -> Vec<f64> {
    if n == 1 {
        return vec![a];
    }
    let (la, lb) = (a.ln(), b.ln());
    (0..n)
        .map(|k| match k {
            0 => a,
            k if k + 1 == n => b,
            k => (la + (lb - la) * k as f64 / (n - 1) as f64).exp(),
        })
        .collect()
}

/// What to measure.
#[derive(Debug, Clone, PartialEq)]
pub struct FreqSpec {
    /// Command amplitude (rad).
    pub amplitude: f64,
    /// Frequencies (Hz).
    pub frequencies: Vec<f64>,
}

impl Default for FreqSpec {
    /// 1° over 0.1–20 Hz, 30 log-spaced points (`ema-size freq`'s defaults).
    fn default() -> Self {
        FreqSpec {
            amplitude: 1f64.to_radians(),
            frequencies: log_spaced(0.1, 20.0, 30),
        }
    }
}

/// Why a frequency response could not be measured.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FreqError {
    /// The amplitude or the frequencies (exit code 2).
    #[error(transparent)]
    Spec(#[from] OptionError),
    /// A dwell that could not be simulated (exit code 3).
    #[error(transparent)]
    Simulation(#[from] SimulationError),
}

/// The response at one frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreqPoint {
    /// Hz.
    pub frequency: f64,
    /// Amplitude ratio θ/θ_ref.
    pub gain: f64,
    /// 20·log10(gain).
    pub gain_db: f64,
    /// Phase of θ relative to θ_ref (deg, negative = lag), unwrapped across frequencies.
    pub phase_deg: f64,
    /// Fraction of the fitted samples at which a demand of the cascade was at its limit
    /// (command at the rate limit, speed demand at its limit, torque demand at the torque limit,
    /// full duty):
    /// 0 for a small-signal (linear) point; above 0 the amplitude is too large here.
    pub saturated: f64,
}

/// The frequency response and the figures specifications quote.
#[derive(Debug, Clone, PartialEq)]
pub struct FreqResult {
    /// Sorted by frequency.
    pub points: Vec<FreqPoint>,
    /// The first frequency where the gain falls below −3 dB, interpolated linearly in dB
    /// against log f between the points around it; `None` when the gain stays above −3 dB
    /// over the range or is below it at the lowest frequency.
    pub bandwidth_hz: Option<f64>,
    /// Phase at 1 Hz, interpolated linearly against log f; `None` when 1 Hz is outside the
    /// range.
    pub phase_at_1hz_deg: Option<f64>,
    /// Command amplitude of the dwell (rad).
    pub amplitude: f64,
}

/// Gain, wrapped phase (rad) and saturated fraction of one sine dwell at `f` Hz.
fn dwell(
    params: &Parameters,
    req: &Requirements,
    amplitude: f64,
    f: f64,
    load: f64,
) -> Result<(f64, f64, f64), SimulationError> {
    let period = 1.0 / f;
    let per_period = ((period / 1e-3) * (1.0 - 1e-12)).ceil().max(50.0) as usize;
    let step = period / per_period as f64;
    let transient = ((3.0 * period).max(0.5) / period * (1.0 - 1e-12)).ceil() as usize;
    let fitted = ((2.0 * f).ceil() as usize).clamp(4, 10);
    let periods = transient + fitted;
    let stop = periods as f64 * period;
    let w = 2.0 * PI * f;
    let first = transient * per_period;
    let last = periods * per_period; // exclusive: the samples span whole periods
    let (theta, saturated) = dwell_run(params, req, amplitude, w, load, stop, step, first)?;
    if theta.len() < last {
        return Err(SimulationError(format!(
            "the run has {} samples, fewer than the {last} of the dwell",
            theta.len()
        )));
    }
    // normal equations of y ≈ a·sin + b·cos + c
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut r = nalgebra::Vector3::<f64>::zeros();
    for (j, y) in theta.iter().enumerate().take(last).skip(first) {
        let t = j as f64 * step;
        let phi = nalgebra::Vector3::new((w * t).sin(), (w * t).cos(), 1.0);
        m += phi * phi.transpose();
        r += phi * *y;
    }
    let x = m
        .lu()
        .solve(&r)
        .ok_or_else(|| SimulationError("the sine fit is singular".into()))?;
    let (a, b) = (x[0], x[1]);
    if !(a.is_finite() && b.is_finite()) {
        return Err(SimulationError("the sine fit is not finite".into()));
    }
    Ok((
        a.hypot(b) / amplitude,
        b.atan2(a),
        saturated as f64 / (last - first) as f64,
    ))
}

/// θ at every communication point of a dwell (θ[j] at t = j·step), and at how many of the
/// points from `count_from` on a demand of the cascade was at its limit (speed demand at the
/// surface-rate limit, torque demand at the torque limit, or the bridge at full duty).
///
/// The command is held over each step at the sine's value at the step's midpoint.
#[allow(clippy::too_many_arguments)]
fn dwell_run(
    params: &Parameters,
    req: &Requirements,
    amplitude: f64,
    w: f64,
    load: f64,
    stop: f64,
    step: f64,
    count_from: usize,
) -> Result<(Vec<f64>, usize), SimulationError> {
    let command = |t: f64| amplitude * (w * (t + 0.5 * step)).sin();
    let mut m = EmaModel::with_parameters(params.clone());
    let mut inputs = Inputs {
        theta_ref: command(0.0),
        hinge_moment: load,
        supply_voltage: req.supply_voltage,
        temperature: req.temperature,
        ..Inputs::default()
    };
    m.set_inputs(inputs.clone());
    m.initialize(0.0).map_err(SimulationError)?;
    let n = (stop / step).round() as usize;
    let mut theta = Vec::with_capacity(n + 1);
    theta.push(m.outputs().theta);
    let mut saturated = 0;
    for k in 0..n {
        let t = k as f64 * step;
        let u = command(t);
        inputs.theta_ref = u;
        m.set_inputs(inputs.clone());
        m.do_step(t, step).map_err(|e| match e {
            StepError::Discard(s) | StepError::Error(s) => {
                SimulationError(format!("t = {t} s: {s}"))
            }
        })?;
        theta.push(m.outputs().theta);
        if (count_from..n).contains(&(k + 1)) && m.controller_saturated() {
            saturated += 1;
        }
    }
    Ok((theta, saturated))
}

/// The frequency response of the actuator `params` at the temperature and supply voltage of
/// case `req`, under a constant hinge moment `load` (N·m), the
/// sizing verification's frequency response and `ema-size freq`'s; the frequencies run in
/// parallel (rayon's global pool).
pub fn response(
    params: &Parameters,
    req: &Requirements,
    spec: &FreqSpec,
    load: f64,
) -> Result<FreqResult, FreqError> {
    if !(spec.amplitude > 0.0 && spec.amplitude.is_finite()) {
        return Err(OptionError::new(
            "--amplitude",
            &format!("{} rad", spec.amplitude),
            "expected a positive angle",
        )
        .into());
    }
    if spec.frequencies.is_empty() {
        return Err(OptionError::new("--frequencies", "", "no frequency to measure").into());
    }
    if let Some(f) = spec
        .frequencies
        .iter()
        .find(|f| !(**f > 0.0 && f.is_finite()))
    {
        return Err(OptionError::new(
            "--frequencies",
            &format!("{f} Hz"),
            "not a positive frequency",
        )
        .into());
    }
    let mut freqs = spec.frequencies.clone();
    freqs.sort_by(f64::total_cmp);
    freqs.dedup();
    let measured: Vec<Result<(f64, f64, f64), SimulationError>> = freqs
        .par_iter()
        .map(|&f| {
            dwell(params, req, spec.amplitude, f, load)
                .map_err(|e| SimulationError(format!("at {f} Hz: {}", e.0)))
        })
        .collect();
    let mut points = Vec::with_capacity(freqs.len());
    let mut previous: Option<f64> = None;
    for (&f, m) in freqs.iter().zip(measured) {
        let (gain, phase, saturated) = m?;
        let mut deg = phase.to_degrees();
        if let Some(p) = previous {
            deg += 360.0 * ((p - deg) / 360.0).round();
        }
        previous = Some(deg);
        points.push(FreqPoint {
            frequency: f,
            gain,
            gain_db: 20.0 * gain.log10(),
            phase_deg: deg,
            saturated,
        });
    }
    Ok(FreqResult {
        bandwidth_hz: bandwidth(&points),
        phase_at_1hz_deg: phase_at(&points, 1.0),
        points,
        amplitude: spec.amplitude,
    })
}

/// The −3 dB bandwidth of sorted points (see [`FreqResult::bandwidth_hz`]).
pub fn bandwidth(points: &[FreqPoint]) -> Option<f64> {
    let k = points.iter().position(|p| p.gain_db < -3.0)?;
    if k == 0 {
        return None;
    }
    let (p0, p1) = (&points[k - 1], &points[k]);
    let (l0, l1) = (p0.frequency.log10(), p1.frequency.log10());
    Some(10f64.powf(l0 + (-3.0 - p0.gain_db) * (l1 - l0) / (p1.gain_db - p0.gain_db)))
}

/// The phase at `f` Hz interpolated against log f, if `f` is within the points.
pub fn phase_at(points: &[FreqPoint], f: f64) -> Option<f64> {
    let k = points.iter().position(|p| p.frequency >= f)?;
    let p1 = &points[k];
    if p1.frequency == f {
        return Some(p1.phase_deg);
    }
    if k == 0 {
        return None;
    }
    let p0 = &points[k - 1];
    let (l0, l1, l) = (p0.frequency.log10(), p1.frequency.log10(), f.log10());
    Some(p0.phase_deg + (p1.phase_deg - p0.phase_deg) * (l - l0) / (l1 - l0))
}
