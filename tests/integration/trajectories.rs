//! No hidden behaviour change: the model's trajectories on a set of scenarios equal the ones
//! recorded in `tests/reference/` (every output, simulated with 1 ms steps and recorded every
//! 10 ms: ≤ 1e-12 rad in angle and a relative 1e-12 elsewhere). A deliberate change of the physics re-records them with
//! `EMA_WRITE_REFERENCE=1 cargo test --release -p ema --test integration trajectories::` and says why in
//! its commit.

use ema::model::EmaModel;
use ema::model::variables::{Inputs, Parameters, VARIABLES};
use fmi_export::contract::{Causality, FmuModel, VarType};
use std::fmt::Write as _;
use std::path::PathBuf;

/// One scenario: inputs as a function of time, run 0 … `stop` s with 1 ms steps.
struct Scenario {
    name: &'static str,
    stop: f64,
    inputs: fn(f64) -> Inputs,
}

const SCENARIOS: &[Scenario] = &[
    // ema-brief §6: 30° step against a 3050 N·m step hinge moment.
    Scenario {
        name: "rudder_case",
        stop: 1.5,
        inputs: |_| Inputs {
            theta_ref: 30f64.to_radians(),
            hinge_moment: 3050.0,
            ..Inputs::default()
        },
    },
    // 2 Hz ±5° sine with a reversing load, cold and at low bus voltage.
    Scenario {
        name: "sine_cold_low_voltage",
        stop: 1.0,
        inputs: crate::common::sine_cold_low_voltage,
    },
    // slewing, then the drive switched off and the brake engaged under load.
    Scenario {
        name: "drive_off_brake",
        stop: 1.2,
        inputs: crate::common::drive_off_brake,
    },
];

/// Steps between two recorded rows.
const RECORD_EVERY: usize = 10;

fn reference_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/reference")
        .join(format!("{name}.csv"))
}

/// Simulates a scenario; returns the header and one row of outputs per communication point.
fn run(s: &Scenario) -> (Vec<&'static str>, Vec<Vec<f64>>) {
    let outputs: Vec<_> = VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
        .collect();
    let mut m = EmaModel::with_parameters(Parameters::default());
    m.set_inputs((s.inputs)(0.0));
    m.initialize(0.0).expect("initialises");
    let n = (s.stop / 1e-3_f64).round() as usize;
    let row = |m: &EmaModel, t: f64| {
        std::iter::once(t)
            .chain(outputs.iter().map(|v| m.get_real(v.vr)))
            .collect::<Vec<f64>>()
    };
    let mut rows = vec![row(&m, 0.0)];
    for k in 0..n {
        let t = k as f64 * 1e-3;
        m.set_inputs((s.inputs)(t));
        m.do_step(t, 1e-3).expect("steps");
        if (k + 1) % RECORD_EVERY == 0 {
            rows.push(row(&m, (k + 1) as f64 * 1e-3));
        }
    }
    let header = std::iter::once("time")
        .chain(outputs.iter().map(|v| v.name))
        .collect();
    (header, rows)
}

#[test]
fn trajectories_equal_the_recorded_reference() {
    for s in SCENARIOS {
        let (header, rows) = run(s);
        let path = reference_path(s.name);
        if std::env::var_os("EMA_WRITE_REFERENCE").is_some() {
            let mut text = header.join(",") + "\n";
            for r in &rows {
                let cells: Vec<String> = r.iter().map(|x| format!("{x:e}")).collect();
                writeln!(text, "{}", cells.join(",")).unwrap();
            }
            std::fs::write(&path, text).unwrap();
            continue;
        }
        let text =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut lines = text.lines();
        let ref_header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(ref_header, header, "{}: the outputs changed", s.name);
        let reference: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
            .collect();
        assert_eq!(reference.len(), rows.len(), "{}: number of points", s.name);
        for (k, (got, want)) in rows.iter().zip(&reference).enumerate() {
            for (j, (g, w)) in got.iter().zip(want).enumerate() {
                let tol = if header[j] == "theta" {
                    1e-12
                } else {
                    1e-12 * w.abs().max(1e-9)
                };
                assert!(
                    (g - w).abs() <= tol,
                    "{}: {} at t = {} s is {g:e}, reference {w:e}",
                    s.name,
                    header[j],
                    reference[k][0]
                );
            }
        }
    }
}
