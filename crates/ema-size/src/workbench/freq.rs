//! Small-signal frequency response of the surface deflection θ to the command θ_ref, by
//! sine dwell: at each frequency the actuator is simulated with `θ_ref = A·sin(2πft)` (and a
//! constant hinge moment), the transient is discarded, and the steady part of θ is fitted by
//! least squares to `a·sin(2πft) + b·cos(2πft) + c` over a whole number of periods. The gain
//! is `√(a² + b²)/A`, the phase `atan2(b, a)`, unwrapped across frequencies.
//!
//! Timing of each dwell at frequency f (period T = 1/f): the communication step is
//! T/m with m = max(⌈T/1 ms⌉, 50) steps per period (1 ms up to 20 Hz, at least 50 samples per
//! period above), the transient max(3 T, 0.5 s) rounded up to whole periods, then
//! k = clamp(⌈2 s·f⌉, 4, 10) periods are fitted; the stop time is a whole number of periods,
//! so the step divides it. The command held over each step is the sine at the step's
//! midpoint, so the hold adds no half-step delay (it leaves a gain factor sinc(πf·step),
//! within 7e-4 at 20 Hz).
//!
//! The surface rate limit (the saturated speed demand), the torque limit and the bridge's full
//! duty make the actuator nonlinear for large amplitudes; each point records the fraction of
//! its fitted samples at which one of them was reached ([`FreqPoint::saturated`]), and
//! `freq.md` names the points that are not small-signal. On the rudder baseline the speed
//! demand saturates at a 1.3° position error, which a 1° command reaches near the resonance
//! (3.5–5 Hz, where the error is about 1.7× the command): 1° lowers the −3 dB bandwidth by
//! about 5 % against 0.2°, which is linear over 0.1–20 Hz.

use super::OptionError;
use super::target::Target;
use crate::error::{IoError, SimulationError};
use crate::report::ReportError;
use crate::report::chart::{Figure, Line, PALETTE, Panel, write_figure};
use crate::requirements::Requirements;
use crate::units::{self, Dimension};
use ema::model::EmaModel;
use ema::model::variables::{Inputs, Parameters};
use fmi_export::contract::{FmuModel, StepError};
use rayon::prelude::*;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// Default `--frequencies` (Hz, log-spaced).
pub const DEFAULT_FREQUENCIES: &str = "0.1:20:30";
/// Default `--amplitude` (deg).
pub const DEFAULT_AMPLITUDE_DEG: f64 = 1.0;

/// What to measure.
#[derive(Debug, Clone, PartialEq)]
pub struct FreqSpec {
    /// Command amplitude (rad).
    pub amplitude: f64,
    /// Frequencies (Hz).
    pub frequencies: Vec<f64>,
}

impl Default for FreqSpec {
    /// 1° over 0.1–20 Hz, 30 log-spaced points.
    fn default() -> Self {
        FreqSpec {
            amplitude: DEFAULT_AMPLITUDE_DEG.to_radians(),
            frequencies: parse_frequencies(DEFAULT_FREQUENCIES).expect("the default parses"),
        }
    }
}

/// Parses `--frequencies A:B:N`: N log-spaced frequencies from A to B Hz inclusive
/// (`N = 1` gives A; B > A when N > 1).
pub fn parse_frequencies(text: &str) -> Result<Vec<f64>, OptionError> {
    let fail = |why: String| OptionError::new("--frequencies", text, why);
    // an endpoint: a frequency (a bare number is in Hz, [`crate::units`]), positive
    let hertz = |t: &str| match units::parse_cli(t, Dimension::Frequency) {
        Ok(f) if f > 0.0 => Ok(f),
        Ok(_) => Err(format!("`{t}`: a frequency must be positive and finite")),
        Err(e) => Err(e.to_string()),
    };
    let (a, b, n) = units::parse_range(
        text,
        "A:B:N (from, to in Hz, number of log-spaced points), e.g. 0.1:20:30",
        &hertz,
    )
    .map_err(fail)?;
    if n == 1 {
        return Ok(vec![a]);
    }
    if b <= a {
        return Err(fail(format!(
            "B = {b} Hz must be above A = {a} Hz for {n} log-spaced points"
        )));
    }
    let (la, lb) = (a.ln(), b.ln());
    Ok((0..n)
        .map(|k| match k {
            0 => a,
            k if k + 1 == n => b,
            k => (la + (lb - la) * k as f64 / (n - 1) as f64).exp(),
        })
        .collect())
}

/// Parses `--amplitude` (`1deg`, `0.02rad`; the unit is required), positive.
pub fn parse_amplitude(text: &str) -> Result<f64, OptionError> {
    let t = text.trim();
    let fail = |why: String| OptionError::new("--amplitude", t, why);
    let v = units::parse_cli(t, Dimension::Angle).map_err(|e| fail(e.to_string()))?;
    if v <= 0.0 {
        return Err(fail("the amplitude must be positive".into()));
    }
    Ok(v)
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

/// The frequency response of `target` (its case temperature and voltage) under a constant
/// hinge moment `load` (N·m); the frequencies run in parallel (rayon's global pool).
pub fn run(target: &Target, spec: &FreqSpec, load: f64) -> Result<FreqResult, FreqError> {
    response(&target.params, &target.requirements, spec, load)
}

/// The frequency response of the actuator `params` at the temperature and supply voltage of
/// case `req`, under a constant hinge moment `load` (N·m), as [`run`] (the sizing
/// verification's frequency response).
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

/// Writes `freq.csv` (frequency_hz,gain,gain_db,phase_deg), `bode.svg`/`bode.png` (gain in
/// dB and phase against log frequency) and `freq.md` (bandwidth, phase at 1 Hz, the points)
/// into `dir` (created if missing); returns the paths written.
pub fn write(dir: &Path, r: &FreqResult) -> Result<Vec<PathBuf>, ReportError> {
    std::fs::create_dir_all(dir).map_err(IoError::at(dir))?;
    let mut written = Vec::new();
    let csv_path = dir.join("freq.csv");
    let io = |e: csv::Error| IoError::at(&csv_path)(e.into());
    let mut w = csv::Writer::from_path(&csv_path).map_err(io)?;
    w.write_record(["frequency_hz", "gain", "gain_db", "phase_deg"])
        .map_err(io)?;
    for p in &r.points {
        w.write_record([p.frequency, p.gain, p.gain_db, p.phase_deg].map(|x| format!("{x:?}")))
            .map_err(io)?;
    }
    w.flush().map_err(IoError::at(&csv_path))?;
    written.push(csv_path);

    let fmt = |v: f64| crate::report::format::sig_trim(v, 4);
    let gain: Vec<(f64, f64)> = r.points.iter().map(|p| (p.frequency, p.gain_db)).collect();
    let phase: Vec<(f64, f64)> = r
        .points
        .iter()
        .map(|p| (p.frequency, p.phase_deg))
        .collect();
    let (f0, f1) = (
        r.points.first().map_or(0.1, |p| p.frequency),
        r.points.last().map_or(10.0, |p| p.frequency),
    );
    let span = |v: &[(f64, f64)]| {
        v.iter()
            .map(|p| p.1)
            .filter(|y| y.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
                (a.min(y), b.max(y))
            })
    };
    let mut gain_lines = vec![
        Line::curve("|θ/θ_ref|", gain.clone(), PALETTE[0]),
        Line::limit("−3 dB", vec![(f0, -3.0), (f1, -3.0)], PALETTE[3]),
    ];
    let mut phase_lines = vec![Line::curve("phase of θ/θ_ref", phase.clone(), PALETTE[0])];
    if let Some(bw) = r.bandwidth_hz {
        let (lo, hi) = span(&gain);
        gain_lines.push(Line::limit(
            &format!("bandwidth {} Hz", fmt(bw)),
            vec![(bw, lo.min(-3.0)), (bw, hi.max(-3.0))],
            PALETTE[2],
        ));
    }
    if let Some(p1) = r.phase_at_1hz_deg {
        let (lo, hi) = span(&phase);
        phase_lines.push(Line::limit(
            &format!("1 Hz: {}°", fmt(p1)),
            vec![(1.0, lo), (1.0, hi)],
            PALETTE[2],
        ));
    }
    let fig = Figure {
        title: format!(
            "Frequency response of the surface deflection to the command ({}° amplitude)",
            fmt(r.amplitude.to_degrees())
        ),
        panels: vec![
            Panel {
                title: "Gain".into(),
                x_label: "frequency [Hz]".into(),
                y_label: "gain [dB]".into(),
                lines: gain_lines,
                log_x: true,
            },
            Panel {
                title: "Phase".into(),
                x_label: "frequency [Hz]".into(),
                y_label: "phase [deg]".into(),
                lines: phase_lines,
                log_x: true,
            },
        ],
    };
    written.extend(write_figure(dir, "bode", &fig)?);

    let md_path = dir.join("freq.md");
    let mut md = String::from("# Frequency response\n\n");
    md += &format!(
        "Surface deflection θ against the command θ_ref, by sine dwell at {}° amplitude \
         (transient discarded, a whole number of periods fitted by least squares).\n\n",
        fmt(r.amplitude.to_degrees())
    );
    md += "| figure | value |\n|---|---|\n";
    md += &format!(
        "| −3 dB bandwidth | {} |\n",
        r.bandwidth_hz.map_or(
            "not reached in the range measured".to_string(),
            |b| format!("{} Hz", fmt(b))
        )
    );
    md += &format!(
        "| phase at 1 Hz | {} |\n",
        r.phase_at_1hz_deg.map_or(
            "1 Hz is outside the range measured".to_string(),
            |p| format!("{}° (lag {}°)", fmt(p), fmt(-p))
        )
    );
    if let Some(peak) = r
        .points
        .iter()
        .max_by(|a, b| a.gain_db.total_cmp(&b.gain_db))
    {
        md += &format!(
            "| peak gain | {} dB at {} Hz |\n",
            fmt(peak.gain_db),
            fmt(peak.frequency)
        );
    }
    let saturated: Vec<String> = r
        .points
        .iter()
        .filter(|p| p.saturated > 0.0)
        .map(|p| fmt(p.frequency))
        .collect();
    if saturated.is_empty() {
        md += "\nNo demand of the cascade reached its limit: the response is small-signal at every frequency.\n";
    } else {
        md += &format!(
            "\n**Not small-signal at {} Hz**: a demand of the cascade (command at the rate limit, \
             speed demand at its limit, torque demand at the torque limit, or full duty) reached its limit there, so the gain and \
             phase depend on the amplitude; use a smaller --amplitude for the linear response.\n",
            saturated.join(", ")
        );
    }
    md += "\n| frequency [Hz] | gain | gain [dB] | phase [deg] | saturated [% of samples] |\n\
           |---|---|---|---|---|\n";
    for p in &r.points {
        md += &format!(
            "| {} | {} | {} | {} | {} |\n",
            fmt(p.frequency),
            fmt(p.gain),
            fmt(p.gain_db),
            fmt(p.phase_deg),
            fmt(100.0 * p.saturated)
        );
    }
    md += "\n![Bode plot](bode.svg)\n";
    std::fs::write(&md_path, md).map_err(IoError::at(&md_path))?;
    written.push(md_path);
    Ok(written)
}
