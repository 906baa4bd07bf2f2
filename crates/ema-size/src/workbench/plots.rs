//! The figures of one workbench run, as SVG and PNG: surface deflection with the command and
//! the requirement envelope, and the deflection rate with its limit — the sizing report's
//! step-run panels (`report::plots::deflection_panel`, `rate_panel`) —, motor torque (with
//! its rating) and current, screw force (with its rating when the target carries one), supply
//! power and current.

use super::scenario::Scenario;
use super::target::Target;
use crate::analysis::Run;
use crate::report::ReportError;
use crate::report::chart::{Figure, Line, PALETTE, Panel, write_figure};
use crate::report::plots::{Command, deflection_panel, rate_panel, series};
use std::path::{Path, PathBuf};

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
    // the deflection and rate panels are the sizing report's (one step-run figure)
    let command = match s.command.step_value().filter(|v| *v != 0.0) {
        Some(step) => Command::Step(step),
        None => Command::Curve(
            run.time
                .iter()
                .map(|&tt| (tt, deg * s.command.at(tt)))
                .collect(),
        ),
    };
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
                title: String::new(),
                panels: vec![deflection_panel(run, req, &command, None)],
            },
        ),
        (
            "rate",
            Figure {
                title: String::new(),
                panels: vec![rate_panel(run, req)],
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
