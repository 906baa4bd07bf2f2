//! The tube of Modelica regression testing: a band in time and value around a reference curve,
//! as csv-compare builds it (modelica-tools/csv-compare, "CSV Result Compare", the tool the
//! Modelica Association's library regression tests use; <https://github.com/modelica-tools/csv-compare>).
//!
//! # Definition
//!
//! The reference is the polyline r through its points (t_i, y_i), t non-decreasing (a repeated
//! time is a jump). Around every point of it sits a rectangle of half-width δt (time) and
//! half-height δv (value); the tube is their union, so at time t its bounds are
//!
//! ```text
//! upper(t) = max { r(s) : s ∈ [t − δt, t + δt] ∩ [t_0, t_N] } + δv
//! lower(t) = min { r(s) : s ∈ [t − δt, t + δt] ∩ [t_0, t_N] } − δv
//! ```
//!
//! defined for t ∈ [t_0 − δt, t_N + δt]. This is what csv-compare's `Rectangle` algorithm
//! computes (`CurveCompare/Algorithms/Rectangle.cs`: the corner of each point's rectangle
//! chosen by the signs of the slopes before and after it, and `removeLoop` cutting the
//! backward loops at local extrema back to the envelope): both are the boundary of the
//! Minkowski sum of the polyline with the rectangle. A value y at time t is **inside** when
//! lower(t) ≤ y ≤ upper(t) (`CurveCompare/Tube.cs`, `Validate`/`Compare`: an error is
//! `test < lower` or `test > upper`, the tube interpolated at the test's own times, so the
//! result may have any time grid). A step shifted by less than δt, or noise below δv, stays in.
//!
//! # Size
//!
//! csv-compare's file comparison (`CsvFile.cs`, `CompareFiles`) sizes the tube of each
//! variable from its reference with one relative tolerance R (`--tolerance`, default 0.002,
//! `Options.cs`) — `new TubeSize(reference, true)` then
//! `Calculate(R, Axes.X, Relativity.Relative)` (`CurveCompare/TubeSize.cs`,
//! `SetFormerBaseAndRatio`):
//!
//! ```text
//! baseX = (t_max − t_min) + |t_min|          δt = R · baseX
//! baseY = (y_max − y_min) + |y_min|          δv = max(0.0004, baseY / (t_max − t_min)) · δt
//! ```
//!
//! so for a run from t = 0 the tube is 0.2 % of the duration wide and 0.2 % of the value
//! range (plus |y_min|) high on each side. [`Size::csv_compare`] is this rule; a caller may
//! replace δt or δv by absolute values.

/// Half-width δt (time) and half-height δv (value) of the tube.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Size {
    pub dt: f64,
    pub dv: f64,
}

impl Size {
    /// csv-compare's size for relative tolerance `tolerance` around the reference (`time`,
    /// `values`), or `None` when the reference spans no time (csv-compare's calculation fails
    /// then: its ratio is 0).
    pub fn csv_compare(time: &[f64], values: &[f64], tolerance: f64) -> Option<Size> {
        let (t_min, t_max) = span(time)?;
        let (y_min, y_max) = span(values)?;
        if t_max <= t_min {
            return None;
        }
        let base_x = (t_max - t_min) + t_min.abs();
        let base_y = (y_max - y_min) + y_min.abs();
        let ratio = (base_y / (t_max - t_min)).max(0.0004);
        let dt = tolerance * base_x;
        Some(Size { dt, dv: ratio * dt })
    }
}

fn span(v: &[f64]) -> Option<(f64, f64)> {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo.is_finite() && hi.is_finite()).then_some((lo, hi))
}

/// Range minimum and maximum over the reference values in O(1) (sparse tables).
#[derive(Debug, Clone)]
struct RangeExtremes {
    min: Vec<Vec<f64>>,
    max: Vec<Vec<f64>>,
}

impl RangeExtremes {
    fn new(y: &[f64]) -> RangeExtremes {
        let (mut min, mut max) = (vec![y.to_vec()], vec![y.to_vec()]);
        let mut width = 1;
        while 2 * width <= y.len() {
            let (lo, hi) = (min.last().expect("a level"), max.last().expect("a level"));
            let n = y.len() + 1 - 2 * width;
            let next_min = (0..n).map(|i| lo[i].min(lo[i + width])).collect();
            let next_max = (0..n).map(|i| hi[i].max(hi[i + width])).collect();
            min.push(next_min);
            max.push(next_max);
            width *= 2;
        }
        RangeExtremes { min, max }
    }

    /// (min, max) of y[a..b], b > a.
    fn query(&self, a: usize, b: usize) -> (f64, f64) {
        let level = (usize::BITS - 1 - (b - a).leading_zeros()) as usize;
        let w = 1 << level;
        (
            self.min[level][a].min(self.min[level][b - w]),
            self.max[level][a].max(self.max[level][b - w]),
        )
    }
}

/// The tube around one reference curve.
#[derive(Debug, Clone)]
pub struct Tube {
    time: Vec<f64>,
    values: Vec<f64>,
    pub size: Size,
    extremes: RangeExtremes,
}

impl Tube {
    /// The tube of `size` around the reference (`time`, `values`): at least two points, times
    /// finite and non-decreasing, values finite, `size` finite and non-negative.
    pub fn new(time: &[f64], values: &[f64], size: Size) -> Result<Tube, super::CompareError> {
        if time.len() != values.len() {
            return Err(super::CompareError(format!(
                "{} times but {} values",
                time.len(),
                values.len()
            )));
        }
        if time.len() < 2 {
            return Err(super::CompareError(
                "a reference needs at least two points".into(),
            ));
        }
        if let Some(k) = (0..time.len()).find(|&k| !time[k].is_finite() || !values[k].is_finite()) {
            return Err(super::CompareError(format!(
                "point {} is not finite: ({}, {})",
                k + 1,
                time[k],
                values[k]
            )));
        }
        if let Some(k) = (1..time.len()).find(|&k| time[k] < time[k - 1]) {
            return Err(super::CompareError(format!(
                "time is not non-decreasing at point {}: {} after {}",
                k + 1,
                time[k],
                time[k - 1]
            )));
        }
        if !(size.dt >= 0.0 && size.dv >= 0.0 && size.dt.is_finite() && size.dv.is_finite()) {
            return Err(super::CompareError(format!(
                "tube size δt = {}, δv = {}: expected finite values ≥ 0",
                size.dt, size.dv
            )));
        }
        Ok(Tube {
            time: time.to_vec(),
            values: values.to_vec(),
            size,
            extremes: RangeExtremes::new(values),
        })
    }

    /// Times the tube is defined at: [t_0 − δt, t_N + δt].
    pub fn span(&self) -> (f64, f64) {
        (
            self.time[0] - self.size.dt,
            self.time[self.time.len() - 1] + self.size.dt,
        )
    }

    /// r(s) for s in [t_0, t_N], on the segment that holds s (at a jump, either side: the
    /// points of the jump are counted by the caller as vertices).
    fn at(&self, s: f64) -> f64 {
        let k = self.time.partition_point(|&t| t <= s);
        if k == 0 {
            return self.values[0];
        }
        if k == self.time.len() {
            return self.values[k - 1];
        }
        let (t0, t1, y0, y1) = (
            self.time[k - 1],
            self.time[k],
            self.values[k - 1],
            self.values[k],
        );
        y0 + (y1 - y0) * (s - t0) / (t1 - t0)
    }

    /// (lower, upper) at time `t`, or `None` outside [`Tube::span`].
    pub fn bounds(&self, t: f64) -> Option<(f64, f64)> {
        if !t.is_finite() {
            return None;
        }
        let (first, last) = (self.time[0], self.time[self.time.len() - 1]);
        let a = (t - self.size.dt).max(first);
        let b = (t + self.size.dt).min(last);
        if a > b {
            return None;
        }
        let (ra, rb) = (self.at(a), self.at(b));
        let (mut lo, mut hi) = (ra.min(rb), ra.max(rb));
        let i = self.time.partition_point(|&s| s < a);
        let j = self.time.partition_point(|&s| s <= b);
        if j > i {
            let (vlo, vhi) = self.extremes.query(i, j);
            lo = lo.min(vlo);
            hi = hi.max(vhi);
        }
        Some((lo - self.size.dv, hi + self.size.dv))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit step at `at`, sampled every `dt` on [0, 1] (the jump as two points at one time).
    fn step(at: f64, dt: f64) -> (Vec<f64>, Vec<f64>) {
        let n = (1.0 / dt).round() as usize;
        let mut t = Vec::new();
        let mut y = Vec::new();
        for k in 0..=n {
            let tk = k as f64 * dt;
            if (tk - at).abs() < 1e-12 {
                t.push(tk);
                y.push(0.0);
            }
            t.push(tk);
            y.push(if tk < at - 1e-12 { 0.0 } else { 1.0 });
        }
        (t, y)
    }

    /// The tube of half-width 10 ms and half-height 0.001 around a unit step at 0.5 s.
    fn step_tube() -> Tube {
        let (t, y) = step(0.5, 0.001);
        Tube::new(
            &t,
            &y,
            Size {
                dt: 0.01,
                dv: 0.001,
            },
        )
        .unwrap()
    }

    /// The times of the points of (t, y) outside `tube`.
    fn outside_times(tube: &Tube, t: &[f64], y: &[f64]) -> Vec<f64> {
        t.iter()
            .zip(y)
            .filter(|&(&tt, &yy)| {
                let (lo, hi) = tube.bounds(tt).expect("in span");
                !(lo <= yy && yy <= hi)
            })
            .map(|(&tt, _)| tt)
            .collect()
    }

    #[test]
    fn csv_compare_size_is_its_published_rule() {
        // from t = 0: 0.2 % of the duration and of range + |min|
        let s = Size::csv_compare(&[0.0, 1.5], &[-1.0, 3.0], 0.002).unwrap();
        assert!((s.dt - 0.003).abs() < 1e-15);
        assert!((s.dv - 0.002 * 5.0).abs() < 1e-15, "{}", s.dv);
        // a start time other than 0 widens baseX by |t_min|
        let s = Size::csv_compare(&[10.0, 11.0], &[0.0, 2.0], 0.01).unwrap();
        assert!((s.dt - 0.11).abs() < 1e-12);
        assert!((s.dv - 2.0 * 0.11).abs() < 1e-12);
        // a flat reference keeps the 0.0004 floor of the ratio
        let s = Size::csv_compare(&[0.0, 2.0], &[0.0, 0.0], 0.002).unwrap();
        assert!((s.dv - 0.0004 * 0.004).abs() < 1e-18);
        assert_eq!(Size::csv_compare(&[1.0, 1.0], &[0.0, 1.0], 0.002), None);
    }

    #[test]
    fn a_step_shifted_within_the_time_tolerance_stays_inside() {
        let tube = step_tube();
        for shift in [0.003, 0.009, -0.009] {
            let (tr, yr) = step(0.5 + shift, 0.001);
            assert_eq!(
                outside_times(&tube, &tr, &yr),
                Vec::<f64>::new(),
                "shift {shift}"
            );
        }
    }

    #[test]
    fn a_step_shifted_beyond_it_leaves_the_tube_at_the_step() {
        let tube = step_tube();
        let (tr, yr) = step(0.52, 0.001);
        let out = outside_times(&tube, &tr, &yr);
        // outside where the late step is still 0 and the reference has been 1 for more than δt
        assert!(!out.is_empty());
        assert!(
            out.iter().all(|&x| x > 0.51 - 1e-9 && x < 0.52 + 1e-9),
            "{out:?}"
        );
        assert!((out[0] - 0.511).abs() < 1e-9, "{out:?}");
    }

    #[test]
    fn value_tolerance_is_the_half_height() {
        let t: Vec<f64> = (0..=100).map(|k| k as f64 * 0.01).collect();
        let y: Vec<f64> = t.iter().map(|x| (6.0 * x).sin()).collect();
        let tube = Tube::new(&t, &y, Size { dt: 0.0, dv: 0.01 }).unwrap();
        let up = |d: f64| y.iter().map(|v| v + d).collect::<Vec<_>>();
        assert!(outside_times(&tube, &t, &up(0.0099)).is_empty());
        assert_eq!(outside_times(&tube, &t, &up(0.0101)).len(), t.len());
        // between the reference's points the tube follows the polyline
        let (lo, hi) = tube.bounds(0.005).unwrap();
        let mid = 0.5 * (y[0] + y[1]);
        assert!((lo - (mid - 0.01)).abs() < 1e-12 && (hi - (mid + 0.01)).abs() < 1e-12);
    }

    #[test]
    fn bounds_are_the_window_extremes_and_the_span_ends_a_time_tolerance_out() {
        // a tent 0 → 1 → 0 on [0, 2]: near the peak the upper bound is the peak
        let tube = Tube::new(
            &[0.0, 1.0, 2.0],
            &[0.0, 1.0, 0.0],
            Size { dt: 0.1, dv: 0.0 },
        )
        .unwrap();
        assert_eq!(tube.bounds(0.95).unwrap().1, 1.0);
        let (lo, hi) = tube.bounds(0.5).unwrap();
        assert!(
            (lo - 0.4).abs() < 1e-12 && (hi - 0.6).abs() < 1e-12,
            "{lo} {hi}"
        );
        assert_eq!(tube.span(), (-0.1, 2.1));
        assert!(tube.bounds(2.1).is_some() && tube.bounds(2.1001).is_none());
        assert!(tube.bounds(-0.2).is_none());
        // the sparse-table extremes equal a direct scan on a long irregular curve
        let t: Vec<f64> = (0..997).map(|k| k as f64).collect();
        let y: Vec<f64> = (0..997).map(|k| ((k * 7919) % 101) as f64).collect();
        let tube = Tube::new(&t, &y, Size { dt: 13.0, dv: 0.0 }).unwrap();
        for k in [0usize, 5, 500, 990, 996] {
            let (a, b) = (k.saturating_sub(13), (k + 13).min(996));
            let want_hi = y[a..=b].iter().copied().fold(f64::MIN, f64::max);
            let want_lo = y[a..=b].iter().copied().fold(f64::MAX, f64::min);
            assert_eq!(tube.bounds(k as f64).unwrap(), (want_lo, want_hi), "at {k}");
        }
    }

    #[test]
    fn a_bad_reference_is_refused_with_its_point() {
        let e = Tube::new(&[0.0, 1.0, 0.5], &[0.0; 3], Size { dt: 0.0, dv: 0.0 })
            .unwrap_err()
            .to_string();
        assert!(e.contains("point 3"), "{e}");
        let e = Tube::new(&[0.0, 1.0], &[0.0, f64::NAN], Size { dt: 0.0, dv: 0.0 })
            .unwrap_err()
            .to_string();
        assert!(e.contains("point 2"), "{e}");
        assert!(Tube::new(&[0.0], &[0.0], Size { dt: 0.0, dv: 0.0 }).is_err());
    }
}
