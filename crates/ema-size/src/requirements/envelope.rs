//! `[envelope]` and `[small_signal]`: where the actuator must meet its response, and the
//! quality of its small-signal response (ema-brief §6.2), read from the case file to SI and
//! checked; and the operating conditions ([`Condition`]) the verification simulates.
//!
//! The corners of an envelope ([`Envelope::corners`]): the design point first (the case's
//! `[environment]` temperature, `[supply]` voltage and its full hinge moment, opposing: the
//! published case step), then every combination of the temperature and voltage extremes and
//! the design point's temperature and voltage, each with every load: a load fraction of 0
//! once, every other fraction once per direction (opposing, then aiding). Conditions that
//! coincide (an envelope of one temperature, say) are listed once.

use super::Requirements;
use super::convert::si_of;
use super::document::{Document, InputError};
use super::schema::{self, Dim, Directions, Entry, QList, Raw};
use std::ops::Range;

/// Which way the hinge moment acts on a motion of positive deflection.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Direction {
    /// Against the motion: the hinge moment input is positive (the case's sign).
    Opposing,
    /// With the motion: the hinge moment input is negative.
    Aiding,
}

impl Direction {
    pub const ALL: [Direction; 2] = [Direction::Opposing, Direction::Aiding];

    /// "opposing", "aiding": the name in case files.
    pub fn name(self) -> &'static str {
        match self {
            Direction::Opposing => "opposing",
            Direction::Aiding => "aiding",
        }
    }

    /// The sign of the hinge-moment input.
    pub fn sign(self) -> f64 {
        match self {
            Direction::Opposing => 1.0,
            Direction::Aiding => -1.0,
        }
    }
}

/// `[envelope]`, in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    /// K, (min, max).
    pub temperature: (f64, f64),
    /// V, (min, max).
    pub voltage: (f64, f64),
    /// Fractions of the case hinge moment, each in [0, 1], as written.
    pub load_fractions: Vec<f64>,
    /// As written.
    pub load_directions: Vec<Direction>,
}

/// `[small_signal]`, in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct SmallSignal {
    /// rad, each > 0.
    pub step_amplitudes: Vec<f64>,
    /// rad: every small step is run from each of these angles.
    pub step_starts: Vec<f64>,
    /// Upper limit of the small steps' overshoot (fraction).
    pub overshoot: f64,
    /// rad: upper limit of the amplitude (half peak-to-peak) of a sustained oscillation at the
    /// end of a small step.
    pub limit_cycle: f64,
    /// dB: upper limit of the resonance peak of the closed-loop frequency response.
    pub resonance_peak_db: f64,
    /// rad: command amplitude of the frequency response.
    pub frequency_amplitude: f64,
}

/// One operating condition of the verification.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Condition {
    /// K.
    pub temperature: f64,
    /// V.
    pub voltage: f64,
    /// Hinge moment as a signed fraction of the case's: > 0 opposing, < 0 aiding.
    pub load_fraction: f64,
}

impl Condition {
    /// The case's design point: its temperature and voltage, its full hinge moment opposing.
    pub fn design_point(r: &Requirements) -> Condition {
        Condition {
            temperature: r.temperature,
            voltage: r.supply_voltage,
            load_fraction: 1.0,
        }
    }

    /// For people: "-55 °C, 250 V, 100 % load opposing" ("no load" at 0).
    pub fn describe(&self) -> String {
        let load = if self.load_fraction == 0.0 {
            "no load".to_string()
        } else {
            format!(
                "{} % load {}",
                crate::report::format::sig_trim(100.0 * self.load_fraction.abs(), 4),
                if self.load_fraction > 0.0 {
                    "opposing"
                } else {
                    "aiding"
                }
            )
        };
        format!(
            "{} °C, {} V, {load}",
            crate::report::format::sig_trim(self.temperature - 273.15, 5),
            crate::report::format::sig_trim(self.voltage, 5)
        )
    }
}

impl Envelope {
    /// The smallest and largest of `load_fractions` (the list is never empty).
    pub fn load_range(&self) -> (f64, f64) {
        self.load_fractions
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &f| {
                (a.min(f), b.max(f))
            })
    }

    /// The signed load fractions of the envelope: 0 once, every other fraction per direction
    /// in the order written (> 0 opposing, < 0 aiding).
    pub fn loads(&self) -> Vec<f64> {
        let mut out: Vec<f64> = Vec::new();
        for &f in &self.load_fractions {
            let signed: Vec<f64> = if f == 0.0 {
                vec![0.0]
            } else {
                self.load_directions.iter().map(|d| d.sign() * f).collect()
            };
            for s in signed {
                if !out.contains(&s) {
                    out.push(s);
                }
            }
        }
        out
    }

    /// The conditions the large step is verified in (module doc): the design point of `r`
    /// first, then the temperature and voltage extremes and the design point's, with every
    /// load; each once.
    pub fn corners(&self, r: &Requirements) -> Vec<Condition> {
        let (t, u) = (r.temperature, r.supply_voltage);
        let (t0, t1) = self.temperature;
        let (u0, u1) = self.voltage;
        let points = [(t, u), (t0, u0), (t0, u1), (t1, u0), (t1, u1)];
        let mut out = vec![Condition::design_point(r)];
        for (temperature, voltage) in points {
            for load_fraction in self.loads() {
                let c = Condition {
                    temperature,
                    voltage,
                    load_fraction,
                };
                if !out.contains(&c) {
                    out.push(c);
                }
            }
        }
        out
    }

    /// The (temperature, voltage) pairs of [`Envelope::corners`], design point first: where
    /// the sizing's constraints are evaluated, each at its worst.
    pub fn operating_points(&self, r: &Requirements) -> Vec<(f64, f64)> {
        let mut out: Vec<(f64, f64)> = Vec::new();
        for c in self.corners(r) {
            if !out.contains(&(c.temperature, c.voltage)) {
                out.push((c.temperature, c.voltage));
            }
        }
        out
    }
}

impl<D: Dim> QList<D> {
    /// The SI values of the elements, each with its span; errors name the element's line.
    fn values(&self, doc: &Document) -> Result<Vec<(f64, Range<usize>)>, InputError> {
        let span = self.raw.span();
        let items = doc.array_items(&self.raw, &Self::expected(), || {
            format!("the array is empty; expected {}", Self::expected())
        })?;
        items
            .iter()
            .map(|item| {
                si_of::<D>(item.get_ref())
                    .map(|v| (v, item.span()))
                    .map_err(|m| doc.at_item(&span, &item.span(), m))
            })
            .collect()
    }
}

impl Directions {
    fn directions(&self, doc: &Document) -> Result<Vec<Direction>, InputError> {
        let span = self.raw.span();
        let valid = || {
            Direction::ALL
                .iter()
                .map(|d| d.name())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let items = doc.array_items(&self.raw, &Self::expected(), || {
            format!("the list is empty; give at least one of {}", valid())
        })?;
        let mut out = Vec::new();
        for item in items {
            let err = |message: String| doc.at_item(&span, &item.span(), message);
            let Raw::Value(toml::Value::String(s)) = item.get_ref() else {
                return Err(err(format!(
                    "expected load directions (strings: {}); found {}",
                    valid(),
                    item.get_ref().found()
                )));
            };
            let Some(d) = Direction::ALL.into_iter().find(|d| d.name() == s) else {
                return Err(err(format!(
                    "unknown load direction {s:?}; valid: {}",
                    valid()
                )));
            };
            if out.contains(&d) {
                return Err(err(format!(
                    "duplicate load direction {s:?}; list each once"
                )));
            }
            out.push(d);
        }
        Ok(out)
    }
}

fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// `[envelope]` in SI (each value through [`crate::units`]; the checks are [`validate`]'s).
pub(super) fn envelope(e: &schema::Envelope, doc: &Document) -> Result<Envelope, InputError> {
    Ok(Envelope {
        temperature: (e.temperature_min.si(doc)?, e.temperature_max.si(doc)?),
        voltage: (e.voltage_min.si(doc)?, e.voltage_max.si(doc)?),
        load_fractions: e
            .load_fractions
            .values(doc)?
            .into_iter()
            .map(|(f, _)| f)
            .collect(),
        load_directions: e.load_directions.directions(doc)?,
    })
}

/// `[small_signal]` in SI (each value through [`crate::units`]; the checks are
/// [`validate`]'s).
pub(super) fn small_signal(
    s: &schema::SmallSignal,
    doc: &Document,
) -> Result<SmallSignal, InputError> {
    let list = |q: &QList<schema::Angle>| -> Result<Vec<f64>, InputError> {
        Ok(q.values(doc)?.into_iter().map(|(v, _)| v).collect())
    };
    Ok(SmallSignal {
        step_amplitudes: list(&s.step_amplitudes)?,
        step_starts: list(&s.step_starts)?,
        overshoot: s.overshoot.si(doc)?,
        limit_cycle: s.limit_cycle.si(doc)?,
        resonance_peak_db: s.resonance_peak.si(doc)?,
        frequency_amplitude: s.frequency_amplitude.si(doc)?,
    })
}

/// The checks of `[envelope]` and `[small_signal]` against the rest of the case `r` (after
/// the other sections' checks): positive temperatures and voltages, min ≤ design value ≤ max,
/// load fractions in [0, 1] and distinct; positive small-step amplitudes, each small step
/// (start, start + largest amplitude) inside the travel, limits in range.
pub(super) fn validate(
    c: &schema::CaseFile,
    r: &Requirements,
    doc: &Document,
) -> Result<(), InputError> {
    validate_envelope(&c.envelope, r, doc)?;
    validate_small_signal(&c.small_signal, r, doc)
}

fn validate_envelope(
    e: &schema::Envelope,
    r: &Requirements,
    doc: &Document,
) -> Result<(), InputError> {
    let (t, u) = (r.envelope.temperature, r.envelope.voltage);
    let (temperature, voltage) = (r.temperature, r.supply_voltage);
    let fractions = e.load_fractions.values(doc)?;
    // (span, as written) of each bound
    let key = |raw: &toml::Spanned<Raw>| (raw.span(), raw.get_ref().written());
    let ranges = [
        (
            key(&e.temperature_min.raw),
            key(&e.temperature_max.raw),
            t,
            temperature,
            "the absolute temperature",
            "[environment] temperature",
            "K",
        ),
        (
            key(&e.voltage_min.raw),
            key(&e.voltage_max.raw),
            u,
            voltage,
            "the supply voltage",
            "[supply] voltage",
            "V",
        ),
    ];
    for (lo, hi, (a, b), value, what, design, unit) in ranges {
        for ((span, written), v) in [(&lo, a), (&hi, b)] {
            if v <= 0.0 {
                return Err(doc.at(
                    span,
                    format!("{what} must be positive (> 0), found {written}"),
                ));
            }
        }
        if a > b {
            return Err(doc.at(
                &hi.0,
                format!(
                    "the envelope's maximum {} is below its minimum {}",
                    hi.1, lo.1
                ),
            ));
        }
        if !(a..=b).contains(&value) {
            let span = if value < a { &lo.0 } else { &hi.0 };
            return Err(doc.at(
                span,
                format!(
                    "the design point ({design} = {} {unit}) must lie inside the envelope \
                     [{}, {}]",
                    round6(value),
                    lo.1,
                    hi.1
                ),
            ));
        }
    }
    let list = e.load_fractions.raw.span();
    let mut seen: Vec<f64> = Vec::new();
    for (f, span) in &fractions {
        if !(0.0..=1.0).contains(f) {
            return Err(doc.at_item(
                &list,
                span,
                format!(
                    "a load fraction must be in [0, 1] (0 % to 100 % of [surface] \
                     hinge_moment; aiding loads are `load_directions`), found {}",
                    round6(*f)
                ),
            ));
        }
        if seen.contains(f) {
            return Err(doc.at_item(
                &list,
                span,
                format!("duplicate load fraction {}; list each once", round6(*f)),
            ));
        }
        seen.push(*f);
    }
    Ok(())
}

fn validate_small_signal(
    s: &schema::SmallSignal,
    r: &Requirements,
    doc: &Document,
) -> Result<(), InputError> {
    let amplitudes = s.step_amplitudes.values(doc)?;
    let starts = s.step_starts.values(doc)?;
    let (min, max) = r.deflection_range;
    let travel = || {
        format!(
            "[{} deg, {} deg]",
            round6(min.to_degrees()),
            round6(max.to_degrees())
        )
    };
    let amp_list = s.step_amplitudes.raw.span();
    for (a, span) in &amplitudes {
        if *a <= 0.0 {
            return Err(doc.at_item(
                &amp_list,
                span,
                format!(
                    "a small-step amplitude must be positive (> 0), found {} deg",
                    round6(a.to_degrees())
                ),
            ));
        }
    }
    let largest = amplitudes.iter().map(|(a, _)| *a).fold(0.0, f64::max);
    let start_list = s.step_starts.raw.span();
    for (start, span) in &starts {
        if !(min..=max).contains(start) || start + largest > max {
            return Err(doc.at_item(
                &start_list,
                span,
                format!(
                    "a small step from {} deg by up to {} deg leaves the travel {}",
                    round6(start.to_degrees()),
                    round6(largest.to_degrees()),
                    travel()
                ),
            ));
        }
    }
    let overshoot = r.small_signal.overshoot;
    if !(0.0..1.0).contains(&overshoot) {
        return Err(doc.at(
            &s.overshoot.raw.span(),
            format!(
                "the overshoot limit must be in [0, 1) (0 % to under 100 %), found {}",
                s.overshoot.written()
            ),
        ));
    }
    let limit_cycle = r.small_signal.limit_cycle;
    if limit_cycle < 0.0 {
        return Err(doc.at(
            &s.limit_cycle.raw.span(),
            format!(
                "the limit-cycle amplitude limit must be zero or positive, found {}",
                s.limit_cycle.written()
            ),
        ));
    }
    let resonance_peak_db = r.small_signal.resonance_peak_db;
    if resonance_peak_db < 0.0 {
        return Err(doc.at(
            &s.resonance_peak.raw.span(),
            format!(
                "the resonance peak limit is a level above the low-frequency gain: zero or \
                 positive, found {}",
                s.resonance_peak.written()
            ),
        ));
    }
    let frequency_amplitude = r.small_signal.frequency_amplitude;
    if !(frequency_amplitude > 0.0 && 2.0 * frequency_amplitude <= max - min) {
        return Err(doc.at(
            &s.frequency_amplitude.raw.span(),
            format!(
                "the frequency-response amplitude must be positive and its peak-to-peak \
                 within the travel {}, found {}",
                travel(),
                s.frequency_amplitude.written()
            ),
        ));
    }
    Ok(())
}

/// The `[envelope]` and `[small_signal]` lines of a case file in SI, read back exactly.
pub(super) fn to_toml(r: &Requirements) -> [(&'static str, Vec<(&'static str, String)>); 2] {
    let list = |xs: &[f64], unit: &str| {
        format!(
            "[{}]",
            xs.iter()
                .map(|x| format!("\"{x:?} {unit}\""))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    let si = |x: f64, unit: &str| format!("\"{x:?} {unit}\"");
    let (e, s) = (&r.envelope, &r.small_signal);
    [
        (
            "envelope",
            vec![
                ("temperature_min", si(e.temperature.0, "K")),
                ("temperature_max", si(e.temperature.1, "K")),
                ("voltage_min", si(e.voltage.0, "V")),
                ("voltage_max", si(e.voltage.1, "V")),
                (
                    "load_fractions",
                    format!(
                        "[{}]",
                        e.load_fractions
                            .iter()
                            .map(|f| format!("{f:?}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ),
                (
                    "load_directions",
                    format!(
                        "[{}]",
                        e.load_directions
                            .iter()
                            .map(|d| format!("\"{}\"", d.name()))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ),
            ],
        ),
        (
            "small_signal",
            vec![
                ("step_amplitudes", list(&s.step_amplitudes, "rad")),
                ("step_starts", list(&s.step_starts, "rad")),
                ("overshoot", format!("{:?}", s.overshoot)),
                ("limit_cycle", si(s.limit_cycle, "rad")),
                ("resonance_peak", si(s.resonance_peak_db, "dB")),
                ("frequency_amplitude", si(s.frequency_amplitude, "rad")),
            ],
        ),
    ]
}
