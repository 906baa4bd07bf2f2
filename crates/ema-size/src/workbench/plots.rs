//! The figures of one workbench run, as SVG and PNG: surface deflection with the command and
//! the requirement envelope (±2 % band around a step command, settling-time limit), deflection
//! rate with its limit, motor torque (with its rating) and current, screw force (with its
//! rating when the target carries one), supply power and current.

use super::scenario::Scenario;
use super::target::Target;
use crate::analysis::Run;
use crate::report::ReportError;
use crate::report::chart::{Figure, Line, PALETTE, Panel, write_figure};
use ema::model::variables::Outputs;
use std::path::{Path, PathBuf};

fn series(run: &Run, f: impl Fn(&Outputs) -> f64, scale: f64) -> Vec<(f64, f64)> {
    run.time
        .iter()
        .zip(&run.outputs)
        .map(|(t, o)| (*t, scale * f(o)))
        .collect()
}

fn panel(title: &str, y_label: &str, lines: Vec<Line>) -> Panel {
    Panel {
        title: title.into(),
        x_label: "time (s)".into(),
        y_label: y_label.into(),
        lines,
        ..Panel::default()
    }
}

fn level(run: &Run, value: f64) -> Vec<(f64, f64)> {
    vec![
        (run.time[0], value),
        (*run.time.last().expect("a run"), value),
    ]
}

fn rating<'a>(t: &'a Target, output: &str) -> Option<&'a super::target::Rating> {
    t.ratings.iter().find(|r| r.output == output)
}

/// Writes the run's figures into `dir`; returns the files.
pub fn write_run(
    dir: &Path,
    t: &Target,
    s: &Scenario,
    run: &Run,
) -> Result<Vec<PathBuf>, ReportError> {
    let deg = 180.0 / std::f64::consts::PI;
    let req = &t.requirements;
    let command: Vec<(f64, f64)> = run
        .time
        .iter()
        .map(|&tt| (tt, deg * s.command.at(tt)))
        .collect();
    let mut deflection = vec![
        Line::curve("deflection", series(run, |o| o.theta, deg), PALETTE[0]),
        Line::limit("command", command, PALETTE[1]),
    ];
    if let Some(step) = s.command.step_value().filter(|v| *v != 0.0) {
        for k in [0.98, 1.02] {
            deflection.push(Line::limit(
                &format!("{:+.0} % band", (k - 1.0) * 100.0),
                level(run, deg * step * k),
                PALETTE[7],
            ));
        }
        let (lo, hi) = (deg * step.min(0.0), deg * step.max(0.0) * 1.1);
        deflection.push(Line::limit(
            "settling-time limit",
            vec![(req.settling_time, lo), (req.settling_time, hi)],
            PALETTE[3],
        ));
    }
    let max_rate = deg * req.max_rate;
    let rate = vec![
        Line::curve("rate", series(run, |o| o.theta_dot, deg), PALETTE[0]),
        Line::limit("max-rate limit", level(run, max_rate), PALETTE[3]),
        Line::limit("", level(run, -max_rate), PALETTE[3]),
    ];
    let mut torque = vec![Line::curve(
        "motor torque",
        series(run, |o| o.motor_torque, 1.0),
        PALETTE[0],
    )];
    if let Some(r) = rating(t, "motor_torque") {
        torque.push(Line::limit(&r.name, level(run, r.limit), PALETTE[3]));
        torque.push(Line::limit("", level(run, -r.limit), PALETTE[3]));
    }
    let mut force = vec![Line::curve(
        "screw force",
        series(run, |o| o.screw_force, 1e-3),
        PALETTE[0],
    )];
    if let Some(r) = rating(t, "screw_force") {
        force.push(Line::limit(&r.name, level(run, 1e-3 * r.limit), PALETTE[3]));
        force.push(Line::limit("", level(run, -1e-3 * r.limit), PALETTE[3]));
    }
    let figures = [
        (
            "deflection",
            Figure {
                title: "Surface deflection".into(),
                panels: vec![panel(
                    "deflection and command",
                    "deflection (deg)",
                    deflection,
                )],
            },
        ),
        (
            "rate",
            Figure {
                title: "Deflection rate".into(),
                panels: vec![panel("rate", "rate (deg/s)", rate)],
            },
        ),
        (
            "motor",
            Figure {
                title: "Motor".into(),
                panels: vec![
                    panel("torque", "torque (N.m)", torque),
                    panel(
                        "current",
                        "current (A)",
                        vec![Line::curve(
                            "winding current",
                            series(run, |o| o.motor_current, 1.0),
                            PALETTE[2],
                        )],
                    ),
                ],
            },
        ),
        (
            "screw_force",
            Figure {
                title: "Nut-screw force".into(),
                panels: vec![panel("screw force", "force (kN)", force)],
            },
        ),
        (
            "supply",
            Figure {
                title: "Supply".into(),
                panels: vec![
                    panel(
                        "power",
                        "power (kW)",
                        vec![Line::curve(
                            "supply power",
                            series(run, |o| o.supply_power, 1e-3),
                            PALETTE[0],
                        )],
                    ),
                    panel(
                        "current",
                        "current (A)",
                        vec![Line::curve(
                            "supply current",
                            series(run, |o| o.supply_current, 1.0),
                            PALETTE[2],
                        )],
                    ),
                ],
            },
        ),
    ];
    let mut written = Vec::new();
    for (stem, fig) in &figures {
        written.extend(write_figure(dir, stem, fig)?);
    }
    Ok(written)
}
