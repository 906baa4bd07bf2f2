//! Number and unit formatting shared by the Markdown report and the plots: significant
//! figures, percentages, and the conversion of SI values to the units an engineer reads
//! (degrees for angles and rates, kN, mm, %).

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// `x` with `n` significant figures (n ≥ 1); scientific notation below 1e-3 and from 1e6 on.
/// `∞`/`−∞` for infinities, `n/a` for NaN.
pub fn sig(x: f64, n: usize) -> String {
    let n = n.max(1);
    if x.is_nan() {
        return "n/a".into();
    }
    if x.is_infinite() {
        return if x > 0.0 {
            "∞".into()
        } else {
            "−∞".into()
        };
    }
    if x == 0.0 {
        return "0".into();
    }
    // Round to n significant figures first, so that e.g. 9.996 becomes 10.0, not 10.00.
    let rounded: f64 = format!("{:.*e}", n - 1, x).parse().unwrap_or(x);
    let mag = rounded.abs().log10().floor() as i32;
    if !(-3..6).contains(&mag) {
        format!("{:.*e}", n - 1, rounded)
    } else {
        let decimals = (n as i32 - 1 - mag).max(0) as usize;
        format!("{rounded:.decimals$}")
    }
}

/// `sig` without trailing zeros after the decimal point: 0.8500 → "0.85", 30.000 → "30".
/// For exact-looking values (SI data, parameters); `sig` keeps the zeros that say precision.
pub fn sig_trim(x: f64, n: usize) -> String {
    let s = sig(x, n);
    let (mantissa, exponent) = match s.find('e') {
        Some(k) => (&s[..k], &s[k..]),
        None => (s.as_str(), ""),
    };
    if !mantissa.contains('.') {
        return s;
    }
    let m = mantissa.trim_end_matches('0').trim_end_matches('.');
    format!("{m}{exponent}")
}

/// A fraction as a signed percentage with 3 significant figures: 0.123 → "+12.3 %";
/// below 0.0005 % in magnitude (solver round-off on an active constraint) it is "0 %".
pub fn signed_pct(frac: f64) -> String {
    if !frac.is_finite() {
        return sig(frac * 100.0, 3) + " %";
    }
    if (frac * 100.0).abs() < 5e-4 {
        return "0 %".into();
    }
    let s = sig(frac * 100.0, 3);
    if frac > 0.0 {
        format!("+{s} %")
    } else {
        format!("{s} %")
    }
}

/// A fraction as a percentage with 3 significant figures: 0.019 → "1.90 %".
pub fn pct(frac: f64) -> String {
    sig(frac * 100.0, 3) + " %"
}

/// A number with a sign, 3 significant figures: 0.5 → "+0.500".
pub fn signed(x: f64, n: usize) -> String {
    if x > 0.0 && x.is_finite() {
        format!("+{}", sig(x, n))
    } else {
        sig(x, n)
    }
}

/// The typographic form of an FMI unit name: "N.m" → "N·m", "kg.m2" → "kg·m²", "Ohm" → "Ω",
/// "1" → "" (dimensionless).
pub fn pretty_unit(unit: &str) -> String {
    if unit == "1" {
        return String::new();
    }
    let mut u = unit.replace("Ohm", "Ω").replace('.', "·");
    for (plain, sup) in [("m2", "m²"), ("m3", "m³"), ("s2", "s²"), ("d2", "d²")] {
        u = u.replace(plain, sup);
    }
    u
}

/// Degrees per radian.
pub const DEG: f64 = 180.0 / std::f64::consts::PI;

/// Converts an SI value with its unit name to the unit an engineer reads in the report:
/// rad → deg, rad/s → deg/s (rpm when `name` is about the motor), N → kN, m → mm,
/// W → kW, a dimensionless fraction → %. Other units are kept, typeset.
pub fn engineering(value: f64, unit: &str, name: &str) -> (f64, String) {
    let lname = name.to_ascii_lowercase();
    match unit {
        "rad" => (value * DEG, "deg".into()),
        "rad/s" if lname.contains("motor") => (value * 30.0 / std::f64::consts::PI, "rpm".into()),
        "rad/s" => (value * DEG, "deg/s".into()),
        "N" => (value / 1e3, "kN".into()),
        "m" => (value * 1e3, "mm".into()),
        "W" => (value / 1e3, "kW".into()),
        "1" | "" | "-" | "fraction" => (value * 100.0, "%".into()),
        other => (value, pretty_unit(other)),
    }
}

/// `engineering` as text: "30.0 deg", "39.2 kN", "1.90 %".
pub fn eng(value: f64, unit: &str, name: &str) -> String {
    let (v, u) = engineering(value, unit, name);
    with_unit(&sig(v, 3), &u)
}

/// "value unit", or "value" when the unit is empty.
pub fn with_unit(value: &str, unit: &str) -> String {
    if unit.is_empty() {
        value.to_string()
    } else {
        format!("{value} {unit}")
    }
}

/// "≤", "<", "≥" for people.
pub fn relation(rel: Relation) -> &'static str {
    match rel {
        Relation::AtMost => "≤",
        Relation::Below => "<",
        Relation::AtLeast => "≥",
    }
}

/// A source text for Markdown: each http(s) URL in it becomes a link whose text is the host
/// and the (percent-decoded) last path segment, e.g.
/// `[github.com/…/brushlessmotor.xlsx](https://github.com/…/brushlessmotor.xlsx)`.
pub fn linkify_sources(source: &str) -> String {
    source
        .split(' ')
        .map(|word| {
            let trail = word.len() - word.trim_end_matches([',', ';', ')', '.']).len();
            let (url, rest) = word.split_at(word.len() - trail);
            if !(url.starts_with("https://") || url.starts_with("http://")) {
                return word.to_string();
            }
            let text = url_label(url).replace(['[', ']'], "");
            format!("[{text}]({}){rest}", url.replace(')', "%29"))
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The short text of a link to `url`: the host and the (percent-decoded) last path segment,
/// `github.com/…/brushlessmotor.xlsx`.
pub fn url_label(url: &str) -> String {
    let after = url.split_once("://").map(|x| x.1).unwrap_or(url);
    let host = after.split('/').next().unwrap_or(after);
    let path = after[host.len()..].split(['?', '#']).next().unwrap_or("");
    let last = path.trim_end_matches('/').rsplit('/').next().unwrap_or("");
    if last.is_empty() {
        host.to_string()
    } else if path.trim_end_matches('/').matches('/').count() > 1 {
        format!("{host}/…/{}", percent_decode(last))
    } else {
        format!("{host}/{}", percent_decode(last))
    }
}

/// Decodes %XX escapes (UTF-8); malformed escapes are kept as they are.
fn percent_decode(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut k = 0;
    while k < b.len() {
        let hex = |c: u8| (c as char).to_digit(16);
        if b[k] == b'%'
            && k + 2 < b.len()
            && let (Some(h), Some(l)) = (hex(b[k + 1]), hex(b[k + 2]))
        {
            out.push((h * 16 + l) as u8);
            k += 3;
            continue;
        }
        out.push(b[k]);
        k += 1;
    }
    String::from_utf8(out).unwrap_or_else(|_| s.to_string())
}

/// Text safe inside a Markdown table cell: pipes escaped, line breaks flattened.
pub fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// How a value must compare with its limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Relation {
    /// value ≤ limit.
    #[serde(rename = "<=")]
    AtMost,
    /// value < limit.
    #[serde(rename = "<")]
    Below,
    /// value ≥ limit.
    #[serde(rename = ">=")]
    AtLeast,
}

impl Relation {
    pub const ALL: [Relation; 3] = [Relation::AtMost, Relation::Below, Relation::AtLeast];

    /// "<=", "<", ">=" (as in report.json).
    pub fn symbol(self) -> &'static str {
        match self {
            Relation::AtMost => "<=",
            Relation::Below => "<",
            Relation::AtLeast => ">=",
        }
    }
}

impl fmt::Display for Relation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

impl FromStr for Relation {
    type Err = String;

    /// "<=", "<" or ">=".
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Relation::ALL
            .into_iter()
            .find(|r| r.symbol() == s)
            .ok_or_else(|| format!("expected a relation <=, < or >=, found {s:?}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_figures() {
        assert_eq!(sig(26.64, 3), "26.6");
        assert_eq!(sig(0.8201, 3), "0.820");
        assert_eq!(sig(9.996, 3), "10.0");
        assert_eq!(sig(52200.0, 3), "52200");
        assert_eq!(sig(1.5e-5, 2), "1.5e-5");
        assert_eq!(sig(2.5e7, 3), "2.50e7");
        assert_eq!(sig(0.0, 3), "0");
        assert_eq!(sig(-0.05, 2), "-0.050");
        assert_eq!(sig(f64::INFINITY, 3), "∞");
        assert_eq!(sig(f64::NAN, 3), "n/a");
        assert_eq!(sig_trim(0.85, 5), "0.85");
        assert_eq!(sig_trim(30.0, 5), "30");
        assert_eq!(sig_trim(293.15, 6), "293.15");
        assert_eq!(sig_trim(5e-8, 6), "5e-8");
        assert_eq!(sig_trim(1.5e8, 6), "1.5e8");
        assert_eq!(sig_trim(52200.0, 6), "52200");
    }

    #[test]
    fn percentages_and_units() {
        assert_eq!(signed_pct(0.123), "+12.3 %");
        assert_eq!(signed_pct(-0.05), "-5.00 %");
        assert_eq!(pct(0.019), "1.90 %");
        assert_eq!(pretty_unit("N.m"), "N·m");
        assert_eq!(pretty_unit("kg.m2"), "kg·m²");
        assert_eq!(pretty_unit("Ohm/s"), "Ω/s");
        assert_eq!(eng(30f64.to_radians(), "rad", "step"), "30.0 deg");
        assert_eq!(eng(39_200.0, "N", "screw force"), "39.2 kN");
        assert_eq!(
            eng(0.5f64.to_radians() * 80.0, "rad/s", "max rate"),
            "40.0 deg/s"
        );
        assert_eq!(
            eng(100.0 * std::f64::consts::PI, "rad/s", "motor speed"),
            "3000 rpm"
        );
        assert_eq!(relation(Relation::AtMost), "≤");
        assert_eq!(relation(Relation::AtLeast), "≥");
        assert_eq!(cell("a|b"), "a\\|b");
        assert_eq!(signed_pct(-2.2e-16), "0 %");
        assert_eq!(signed_pct(2.84e-4), "+0.0284 %");
    }

    #[test]
    fn sources_become_short_links() {
        assert_eq!(
            linkify_sources("https://example.org/a/b/motors.xlsx (sheet Parvex)"),
            "[example.org/…/motors.xlsx](https://example.org/a/b/motors.xlsx) (sheet Parvex)"
        );
        assert_eq!(
            linkify_sources("see https://x.io/%D0%9A%20THK.md, row 3"),
            "see [x.io/К THK.md](https://x.io/%D0%9A%20THK.md), row 3"
        );
        assert_eq!(
            linkify_sources("catalogs/motors.csv row 7"),
            "catalogs/motors.csv row 7"
        );
        assert_eq!(percent_decode("100%"), "100%");
    }
}
