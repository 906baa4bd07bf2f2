//! A small generic plotting layer: a [`Figure`] of [`Panel`]s stacked vertically, each with
//! [`Line`]s (data curves, dashed limit lines), rendered as SVG ([`render_svg`]) and PNG
//! ([`render_png`]), or both written at once ([`write_figure`]).
//!
//! One rendering path: the figure is drawn as SVG with plotters' SVG backend (text as SVG
//! `<text>`), and the PNG is that SVG rasterised by `resvg` with DejaVu Sans embedded in the
//! binary (crate `dejavu`), so the PNG has the same layout and text as the SVG and needs no
//! font installed on the machine. One description for every figure of the tool: the sizing
//! report's plots ([`super::plots`]) use its axis-spanning reference lines ([`Line::hline`],
//! [`Line::vline`]), a legend corner ([`Legend`]) and the zero kept on the value axis, the
//! workbench's, the comparison's and the studies' the same types.
//!
//! Rules for the data: points with a non-finite coordinate are skipped (and, on a `log_x`
//! panel, points with x ≤ 0); a curve keeps at most [`MAX_POINTS`] points ([`decimate`], which
//! keeps each bucket's extremes); a panel without any point is drawn as empty axes with
//! "(no data)" after its title; lines with an empty label get no legend entry.

use super::ReportError;
use super::format::sig_trim;
use ema_base::IoError;
use plotters::coord::Shift;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

/// Distinguishable colours for curves (the first eight of the "tab10" palette, without its
/// grey and olive).
pub const PALETTE: [(u8, u8, u8); 8] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (23, 190, 207),
];

/// At most this many points per curve; longer ones are reduced by [`decimate`].
pub const MAX_POINTS: usize = 4000;
/// Width of a figure, pixels.
pub const WIDTH: u32 = 900;
/// Height of one panel, pixels.
pub const PANEL_HEIGHT: u32 = 450;
/// Height of the band holding a figure's title, when it has one, pixels.
pub const TITLE_HEIGHT: u32 = 40;

/// The figure as an SVG document.
pub fn render_svg(fig: &Figure) -> Result<String, RenderError> {
    render_figure_svg(fig)
}

/// The figure as a PNG image (RGBA, [`WIDTH`] wide): its SVG rasterised, so with the same
/// layout and text, drawn in the embedded DejaVu Sans.
pub fn render_png(fig: &Figure) -> Result<Vec<u8>, RenderError> {
    svg_to_png(&render_svg(fig)?)
}

/// Writes `<stem>.svg` and `<stem>.png` into `dir` (created if missing); returns both paths,
/// SVG first. `stem` is a file name without extension (no path separator). Nothing is
/// written when the figure cannot be rendered.
pub fn write_figure(dir: &Path, stem: &str, fig: &Figure) -> Result<Vec<PathBuf>, ReportError> {
    if stem.is_empty() || stem.contains(['/', '\\']) {
        return Err(ReportError::Render(RenderError(format!(
            "figure file stem {stem:?}: expected a file name without directory"
        ))));
    }
    let svg = render_svg(fig).map_err(|e| e.of(&format!("{stem}.svg")))?;
    let png = svg_to_png(&svg).map_err(|e| e.of(&format!("{stem}.png")))?;
    std::fs::create_dir_all(dir).map_err(IoError::at(dir))?;
    let mut written = Vec::new();
    for (ext, bytes) in [("svg", svg.as_bytes()), ("png", png.as_slice())] {
        let path = dir.join(format!("{stem}.{ext}"));
        std::fs::write(&path, bytes).map_err(IoError::at(&path))?;
        written.push(path);
    }
    Ok(written)
}

/// A figure that cannot be drawn: what plotters or resvg said (an internal failure, exit
/// code 1).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct RenderError(pub String);

impl RenderError {
    /// The error, prefixed with the figure or file it is about.
    pub fn of(self, what: &str) -> RenderError {
        RenderError(format!("{what}: {}", self.0))
    }
}

/// Rasterises an SVG document (as made by [`render_svg`]) to PNG at its own pixel size,
/// every font family mapped to the embedded DejaVu Sans.
pub fn svg_to_png(svg: &str) -> Result<Vec<u8>, RenderError> {
    use resvg::{tiny_skia, usvg};
    let opts = usvg::Options {
        font_family: FONT_FAMILY.into(),
        fontdb: font_db(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &opts).map_err(|e| RenderError(format!("SVG: {e}")))?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| RenderError(format!("bad image size {}x{}", size.width(), size.height())))?;
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap
        .encode_png()
        .map_err(|e| RenderError(format!("PNG: {e}")))
}

/// The family name of the embedded font.
const FONT_FAMILY: &str = "DejaVu Sans";

/// A font database holding only DejaVu Sans (from the `dejavu` crate, embedded with
/// `include_bytes!`), which also stands for the generic families.
fn font_db() -> Arc<resvg::usvg::fontdb::Database> {
    use resvg::usvg::fontdb;
    static DB: OnceLock<Arc<fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = fontdb::Database::new();
        db.load_font_source(fontdb::Source::Binary(Arc::new(dejavu::sans::regular())));
        db.set_sans_serif_family(FONT_FAMILY);
        db.set_serif_family(FONT_FAMILY);
        db.set_monospace_family(FONT_FAMILY);
        db.set_cursive_family(FONT_FAMILY);
        db.set_fantasy_family(FONT_FAMILY);
        Arc::new(db)
    })
    .clone()
}

/// Min/max decimation to at most about `max` points: keeps, per bucket of consecutive
/// points, the ones with the smallest and largest y in their order, and the last point, so
/// that peaks and both ends survive. Shorter series (or `max` < 4) are returned as they are.
pub fn decimate(pts: Vec<(f64, f64)>, max: usize) -> Vec<(f64, f64)> {
    if pts.len() <= max || max < 4 {
        return pts;
    }
    let buckets = max / 2;
    let size = pts.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets + 2);
    for chunk in pts.chunks(size) {
        let (mut lo, mut hi) = (0, 0);
        for (k, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = k;
            }
            if p.1 > chunk[hi].1 {
                hi = k;
            }
        }
        let (a, b) = (lo.min(hi), lo.max(hi));
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    if let (Some(last), Some(kept)) = (pts.last(), out.last())
        && last.0 > kept.0
    {
        out.push(*last);
    }
    out
}

// ---- The description of a figure: lines in panels, panels in a figure. ----

/// The geometry of a line.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Points joined in order (or dots, [`Line::markers`]).
    Curve(Vec<(f64, f64)>),
    /// A horizontal line at this y across the whole x axis.
    HLine(f64),
    /// A vertical line at this x across the whole y axis.
    VLine(f64),
}

/// One line of a panel: a data curve (solid), or a limit or reference line (dashed): a
/// curve through given points, or a horizontal or vertical line across the axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// Legend text; empty for no legend entry.
    pub label: String,
    pub shape: Shape,
    /// RGB colour, e.g. one of [`PALETTE`].
    pub color: (u8, u8, u8),
    /// Drawn dashed and thin (limits, requirements, ratings).
    pub dashed: bool,
    /// Drawn as a dot at each point, not joined (discrete designs).
    pub markers: bool,
}

impl Line {
    fn new(label: &str, shape: Shape, color: (u8, u8, u8), dashed: bool, markers: bool) -> Line {
        Line {
            label: label.into(),
            shape,
            color,
            dashed,
            markers,
        }
    }

    /// A solid data curve.
    pub fn curve(label: &str, points: Vec<(f64, f64)>, color: (u8, u8, u8)) -> Line {
        Line::new(label, Shape::Curve(points), color, false, false)
    }

    /// Dots at the points, not joined (e.g. discrete designs).
    pub fn dots(label: &str, points: Vec<(f64, f64)>, color: (u8, u8, u8)) -> Line {
        Line::new(label, Shape::Curve(points), color, false, true)
    }

    /// A dashed limit line (a requirement, a rating) through `points`.
    pub fn limit(label: &str, points: Vec<(f64, f64)>, color: (u8, u8, u8)) -> Line {
        Line::new(label, Shape::Curve(points), color, true, false)
    }

    /// A dashed horizontal reference line across the axis.
    pub fn hline(label: &str, y: f64, color: (u8, u8, u8)) -> Line {
        Line::new(label, Shape::HLine(y), color, true, false)
    }

    /// A dashed vertical reference line across the axis.
    pub fn vline(label: &str, x: f64, color: (u8, u8, u8)) -> Line {
        Line::new(label, Shape::VLine(x), color, true, false)
    }
}

/// Where a panel's legend goes; in an upper corner, room is left above the data for it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Legend {
    #[default]
    UpperRight,
    UpperLeft,
    LowerRight,
    LowerLeft,
}

impl Legend {
    fn position(self) -> SeriesLabelPosition {
        match self {
            Legend::UpperRight => SeriesLabelPosition::UpperRight,
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
            Legend::LowerRight => SeriesLabelPosition::LowerRight,
            Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
        }
    }
}

/// One plot: a title above, labelled axes, its lines and a legend.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub lines: Vec<Line>,
    /// Logarithmic x axis (frequency axis of a Bode plot); points with x ≤ 0 are skipped.
    pub log_x: bool,
    pub legend: Legend,
    /// The value axis always includes 0.
    pub zero_in_range: bool,
    /// Said in parentheses after the title when there is no data point.
    pub no_data: String,
}

impl Default for Panel {
    /// No lines, a linear x axis, the legend upper right, the value axis on the data.
    fn default() -> Panel {
        Panel {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            lines: Vec::new(),
            log_x: false,
            legend: Legend::UpperRight,
            zero_in_range: false,
            no_data: "no data".into(),
        }
    }
}

/// A figure: an optional title on top, then the panels stacked vertically, each
/// [`WIDTH`] × [`PANEL_HEIGHT`] pixels.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Figure {
    /// Drawn above the panels; empty for none.
    pub title: String,
    pub panels: Vec<Panel>,
}

/// The drawable points of a curve: finite (and x > 0 on a log axis), at most [`MAX_POINTS`].
fn drawable(points: &[(f64, f64)], log_x: bool) -> Vec<(f64, f64)> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite() && (!log_x || *x > 0.0))
        .collect();
    decimate(pts, MAX_POINTS)
}

/// (min, max) of the finite values, `None` when there are none.
fn bounds(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    lo.is_finite().then_some((lo, hi))
}

/// (min, max) of the finite values, widened by 5 % (or by 10 % of the value, or ±1, when
/// flat), (0, 1) when there are none.
fn padded(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let Some((lo, hi)) = bounds(values) else {
        return (0.0, 1.0);
    };
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(1.0) {
        let w = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - w, hi + w);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// The x axis: exactly the span of the curves and vertical lines; (0, 1), or a decade from
/// 1 on a log axis, when empty.
fn x_range(traces: &[Line], log_x: bool) -> (f64, f64) {
    let xs = traces.iter().flat_map(|t| match &t.shape {
        Shape::Curve(p) => p.iter().map(|q| q.0).collect::<Vec<_>>(),
        Shape::VLine(x) => vec![*x],
        Shape::HLine(_) => vec![],
    });
    if log_x {
        // Widened by a hair, so that a range from one decade to another (0.1 to 1000 Hz)
        // keeps its end ticks despite the rounding of the logarithms.
        return match bounds(xs.filter(|x| *x > 0.0)) {
            Some((lo, hi)) if hi > lo * (1.0 + 1e-9) => (lo * (1.0 - 1e-9), hi * (1.0 + 1e-9)),
            Some((lo, _)) => (lo / 10f64.sqrt(), lo * 10f64.sqrt()),
            None => (1.0, 10.0),
        };
    }
    match bounds(xs) {
        Some((lo, hi)) if hi - lo > 1e-12 * lo.abs().max(1.0) => (lo, hi),
        Some((lo, _)) => (lo, lo + 1.0),
        None => (0.0, 1.0),
    }
}

/// The value axis: the curves and the horizontal lines (and zero if asked), padded; with
/// `headroom` (a fraction of the axis) left free above the data for a legend in an upper
/// corner.
fn y_range(traces: &[Line], zero: bool, headroom: f64) -> (f64, f64) {
    let (y0, y1) = padded(
        traces
            .iter()
            .flat_map(|t| match &t.shape {
                Shape::Curve(p) => p.iter().map(|q| q.1).collect::<Vec<_>>(),
                Shape::HLine(y) => vec![*y],
                Shape::VLine(_) => vec![],
            })
            .chain(zero.then_some(0.0)),
    );
    let f = headroom.clamp(0.0, 0.6);
    (y0, (y1 - f * y0) / (1.0 - f))
}

/// A tick label of a log axis: 0.1, 1, 20, 1000, 1e6.
fn log_tick(x: &f64) -> String {
    sig_trim(*x, 4)
}

fn render_figure_svg(fig: &Figure) -> Result<String, RenderError> {
    let n = fig.panels.len().max(1);
    let title_h = if fig.title.trim().is_empty() {
        0
    } else {
        TITLE_HEIGHT
    };
    let height = PANEL_HEIGHT * n as u32 + title_h;
    let err = |e: DrawingAreaErrorKind<_>| RenderError(e.to_string());
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let body = if title_h > 0 {
            let (top, body) = root.split_vertically(title_h);
            let style = TextStyle::from(("sans-serif", 26).into_font())
                .pos(Pos::new(HPos::Center, VPos::Center));
            top.draw_text(
                fig.title.trim(),
                &style,
                (WIDTH as i32 / 2, title_h as i32 / 2),
            )
            .map_err(err)?;
            body
        } else {
            root.clone()
        };
        let areas = body.split_evenly((n, 1));
        for (panel, area) in fig.panels.iter().zip(&areas) {
            draw_panel(area, panel)?;
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
) -> Result<(), RenderError>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| RenderError(e.to_string());
    let traces: Vec<Line> = p
        .lines
        .iter()
        .map(|t| Line {
            label: t.label.clone(),
            shape: match &t.shape {
                Shape::Curve(pts) => Shape::Curve(drawable(pts, p.log_x)),
                other => other.clone(),
            },
            color: t.color,
            dashed: t.dashed,
            markers: t.markers,
        })
        .filter(|t| match t.shape {
            Shape::Curve(_) => true,
            Shape::HLine(y) => y.is_finite(),
            Shape::VLine(x) => x.is_finite() && (!p.log_x || x > 0.0),
        })
        .collect();
    let (x0, x1) = x_range(&traces, p.log_x);
    let entries = traces.iter().filter(|t| !t.label.is_empty()).count();
    let upper = matches!(p.legend, Legend::UpperLeft | Legend::UpperRight);
    // About 20 px per legend entry plus the frame, of a plot area of about 340 px.
    let headroom = if upper && entries > 0 {
        (20.0 * entries as f64 + 20.0) / (plot_area_height(area) as f64)
    } else {
        0.0
    };
    let (y0, y1) = y_range(&traces, p.zero_in_range, headroom);
    let no_data = !traces
        .iter()
        .any(|t| matches!(&t.shape, Shape::Curve(pts) if !pts.is_empty()));
    let title = match (no_data, p.title.is_empty()) {
        (false, _) => p.title.clone(),
        (true, true) => format!("({})", p.no_data),
        (true, false) => format!("{} ({})", p.title, p.no_data),
    };
    let mut builder = ChartBuilder::on(area);
    if !title.is_empty() {
        builder.caption(title, ("sans-serif", 22));
    }
    builder
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70);
    let axes = Axes {
        x: (x0, x1),
        y: (y0, y1),
    };
    if p.log_x {
        let chart = builder
            .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
            .map_err(err)?;
        draw_chart(chart, p, &traces, axes, Some(&log_tick))
    } else {
        let chart = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(err)?;
        draw_chart(chart, p, &traces, axes, None)
    }
}

/// The plot-area height the legend headroom is reckoned on: the panel less the caption,
/// margins and x-label area (340 px of a 450 px panel).
fn plot_area_height<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>) -> u32 {
    area.dim_in_pixel().1.saturating_sub(110).max(100)
}

#[derive(Clone, Copy)]
struct Axes {
    x: (f64, f64),
    y: (f64, f64),
}

type XFormat<'a> = &'a dyn Fn(&f64) -> String;

fn draw_chart<'a, DB, X>(
    mut chart: ChartContext<'a, DB, Cartesian2d<X, RangedCoordf64>>,
    p: &Panel,
    traces: &[Line],
    axes: Axes,
    x_format: Option<XFormat>,
) -> Result<(), RenderError>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| RenderError(e.to_string());
    let ((x0, x1), (y0, y1)) = (axes.x, axes.y);
    {
        let mut mesh = chart.configure_mesh();
        mesh.x_desc(p.x_label.as_str())
            .y_desc(p.y_label.as_str())
            .light_line_style(RGBColor(235, 235, 235))
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 16));
        if let Some(f) = x_format {
            mesh.x_label_formatter(f);
        }
        mesh.draw().map_err(err)?;
    }
    let mut labelled = 0;
    for t in traces {
        let points = match &t.shape {
            Shape::Curve(pts) => pts.clone(),
            Shape::HLine(y) => vec![(x0, *y), (x1, *y)],
            Shape::VLine(x) => vec![(*x, y0), (*x, y1)],
        };
        if points.len() < 2 && !(t.markers && points.len() == 1) {
            continue;
        }
        let (r, g, b) = t.color;
        let style = ShapeStyle {
            color: RGBColor(r, g, b).to_rgba(),
            filled: false,
            stroke_width: if t.dashed { 1 } else { 2 },
        };
        let anno = if t.markers {
            chart
                .draw_series(points.iter().map(|p| Circle::new(*p, 4, style.filled())))
                .map_err(err)?
        } else if t.dashed {
            chart
                .draw_series(DashedLineSeries::new(points, 8, 5, style))
                .map_err(err)?
        } else {
            chart
                .draw_series(LineSeries::new(points, style))
                .map_err(err)?
        };
        if !t.label.is_empty() {
            labelled += 1;
            if t.markers {
                anno.label(t.label.clone())
                    .legend(move |(x, y)| Circle::new((x + 10, y), 4, style.filled()));
            } else {
                anno.label(t.label.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            }
        }
    }
    if labelled > 0 {
        chart
            .configure_series_labels()
            .position(p.legend.position())
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_peaks_and_ends() {
        let pts: Vec<(f64, f64)> = (0..10_000)
            .map(|k| (k as f64, if k == 5_003 { 100.0 } else { 0.0 }))
            .collect();
        let out = decimate(pts, 100);
        assert!(out.len() <= 102);
        assert!(out.iter().any(|p| p.1 == 100.0));
        assert_eq!(out.first().unwrap().0, 0.0);
        assert_eq!(out.last().unwrap().0, 9_999.0);
        assert!(out.windows(2).all(|w| w[0].0 < w[1].0));
    }

    #[test]
    fn ranges_are_never_degenerate() {
        assert_eq!(padded(std::iter::empty()), (0.0, 1.0));
        let (a, b) = padded([5.0, 5.0].into_iter());
        assert!(a < 5.0 && b > 5.0);
        let (a, b) = padded([0.0, 10.0, f64::NAN].into_iter());
        assert!((a + 0.5).abs() < 1e-12 && (b - 10.5).abs() < 1e-12);
        assert_eq!(x_range(&[], true), (1.0, 10.0));
        let one = [Line::curve("", vec![(100.0, 1.0)], PALETTE[0])];
        let (a, b) = x_range(&one, true);
        assert!(a > 0.0 && a < 100.0 && b > 100.0, "{a}..{b}");
    }

    #[test]
    fn log_ticks_are_plain_numbers() {
        assert_eq!(log_tick(&1000.0000000000001), "1000");
        assert_eq!(log_tick(&0.1), "0.1");
        assert_eq!(log_tick(&1e6), "1e6");
    }
}
