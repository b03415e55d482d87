//! Shared drawing pieces: colours, line dashes, marker shapes, a legend drawn beside a
//! chart, axis ranges and notes.

use crate::canvas::{DrawResult, FONT};
use plotters::chart::DualCoordChartContext;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Biological leg (paper: black).
pub(crate) const BIO: RGBColor = RGBColor(34, 34, 34);
/// Prosthetic leg (paper: blue).
pub(crate) const PROS: RGBColor = RGBColor(31, 95, 191);
/// Second biological leg of a non-amputee.
pub(crate) const OTHER_LEG: RGBColor = RGBColor(150, 150, 150);
/// Asymmetric series (paper: blue).
pub(crate) const ASYM: RGBColor = RGBColor(31, 95, 191);
/// Symmetric series (paper: red).
pub(crate) const SYM: RGBColor = RGBColor(200, 40, 40);
/// Non-amputee references (paper: green).
pub(crate) const GREEN: RGBColor = RGBColor(30, 140, 60);
/// Passive prostheses (paper: grey).
pub(crate) const GREY: RGBColor = RGBColor(120, 120, 120);

/// A qualitative palette for groups (colour-blind friendly order).
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(120, 120, 120),
    RGBColor(0, 0, 0),
];

/// Colour `i` of the qualitative palette.
pub(crate) fn palette(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// A sequential colour for position `f` in `[0, 1]` (light to dark blue-purple), for
/// ordered values such as lambda.
pub(crate) fn sequential(f: f64) -> RGBColor {
    let f = f.clamp(0.0, 1.0);
    // from a light teal to a deep purple
    let a = (120.0, 200.0, 190.0);
    let b = (60.0, 20.0, 110.0);
    let mix = |x: f64, y: f64| (x + f * (y - x)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Line dash patterns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Dash {
    Solid,
    Dashed,
    Dotted,
}

impl Dash {
    fn pattern(self) -> Option<(u32, u32)> {
        match self {
            Dash::Solid => None,
            Dash::Dashed => Some((9, 5)),
            Dash::Dotted => Some((2, 4)),
        }
    }
}

/// Number of distinct marker shapes (enough for the 13 lambdas of `fig3a.toml`).
pub(crate) const MARKERS: usize = 13;

/// Vertex offsets (pixels) of marker shape `shape` with radius `r`.
pub(crate) fn marker_shape(shape: usize, r: f64) -> Vec<(i32, i32)> {
    let poly = |n: usize, phase: f64, radii: &[f64]| -> Vec<(i32, i32)> {
        (0..n)
            .map(|k| {
                let a = phase + std::f64::consts::TAU * k as f64 / n as f64;
                let rr = r * radii[k % radii.len()];
                (
                    (rr * a.cos()).round() as i32,
                    (-rr * a.sin()).round() as i32,
                )
            })
            .collect()
    };
    use std::f64::consts::FRAC_PI_2 as UP;
    match shape % MARKERS {
        0 => poly(16, 0.0, &[1.0]),       // circle
        1 => poly(4, UP / 2.0, &[1.15]),  // square
        2 => poly(3, UP, &[1.25]),        // triangle up
        3 => poly(4, 0.0, &[1.25]),       // diamond
        4 => poly(3, -UP, &[1.25]),       // triangle down
        5 => poly(10, UP, &[1.35, 0.55]), // star
        6 => poly(5, UP, &[1.15]),        // pentagon
        7 => poly(6, 0.0, &[1.1]),        // hexagon
        8 => {
            // plus
            let (a, b) = ((0.35 * r).round() as i32, (1.2 * r).round() as i32);
            vec![
                (-a, -b),
                (a, -b),
                (a, -a),
                (b, -a),
                (b, a),
                (a, a),
                (a, b),
                (-a, b),
                (-a, a),
                (-b, a),
                (-b, -a),
                (-a, -a),
            ]
        }
        9 => poly(3, 0.0, &[1.25]),           // triangle right
        10 => poly(3, 2.0 * UP, &[1.25]),     // triangle left
        11 => poly(8, 0.0, &[1.35, 0.5]),     // four-pointed star
        _ => poly(8, UP / 2.0, &[1.35, 0.5]), // four-pointed star, turned (an x)
    }
}

/// A chart with plain `f64` axes.
pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A chart with a secondary `f64` coordinate system (used for a right-hand axis in SI
/// units; left unused when there is none).
pub(crate) type DualChart<'a, DB> = DualCoordChartContext<
    'a,
    DB,
    Cartesian2d<RangedCoordf64, RangedCoordf64>,
    Cartesian2d<RangedCoordf64, RangedCoordf64>,
>;

/// Axes of one panel.
pub(crate) struct Axes {
    pub caption: String,
    pub x_desc: String,
    pub y_desc: String,
    pub x: (f64, f64),
    pub y: (f64, f64),
    /// Right-hand axis: factor from the left axis' values and its description.
    pub right: Option<(f64, String)>,
}

/// Builds a panel with labelled axes, light grid and an optional right-hand axis.
pub(crate) fn chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    axes: &Axes,
) -> Result<DualChart<'a, DB>, Box<dyn std::error::Error + Send + Sync>>
where
    DB::ErrorType: 'static,
{
    let (x0, x1) = axes.x;
    let (y0, y1) = axes.y;
    let factor = axes.right.as_ref().map_or(1.0, |r| r.0);
    let mut c = ChartBuilder::on(area)
        .caption(&axes.caption, caption_font())
        .margin(10)
        .x_label_area_size(50)
        .y_label_area_size(75)
        .right_y_label_area_size(if axes.right.is_some() { 75 } else { 0 })
        .build_cartesian_2d(x0..x1, y0..y1)?
        .set_secondary_coord(x0..x1, (y0 * factor)..(y1 * factor));
    let fx = |v: &f64| tick(*v, x1 - x0);
    let fy = |v: &f64| tick(*v, y1 - y0);
    let fy2 = |v: &f64| tick(*v, (y1 - y0) * factor);
    c.configure_mesh()
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .x_desc(axes.x_desc.as_str())
        .y_desc(axes.y_desc.as_str())
        .label_style(label_font())
        .axis_desc_style(desc_font())
        .light_line_style(WHITE)
        .bold_line_style(RGBColor(228, 228, 228))
        .x_labels(8)
        .y_labels(8)
        .draw()?;
    if let Some((_, desc)) = &axes.right {
        c.configure_secondary_axes()
            .y_label_formatter(&fy2)
            .y_desc(desc.as_str())
            .label_style(label_font())
            .axis_desc_style(desc_font())
            .y_labels(8)
            .draw()?;
    }
    Ok(c)
}

/// A tick label with as many decimals as a span of about 8 ticks needs.
pub(crate) fn tick(v: f64, span: f64) -> String {
    let step = (span.abs() / 8.0).max(1e-12);
    let decimals = (-step.log10()).ceil().max(0.0) as usize;
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// Draws text in chart coordinates.
pub(crate) fn text_at<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    at: (f64, f64),
    text: &str,
    color: RGBColor,
    pos: Pos,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let style = (FONT, 13).into_font().color(&color).pos(pos);
    chart.draw_series(std::iter::once(Text::new(text.to_string(), at, style)))?;
    Ok(())
}

/// Draws a polyline in chart coordinates.
pub(crate) fn line<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    points: Vec<(f64, f64)>,
    color: RGBColor,
    width: u32,
    dash: Dash,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let style = color.stroke_width(width);
    match dash.pattern() {
        None => {
            chart.draw_series(LineSeries::new(points, style))?;
        }
        Some((on, off)) => {
            chart.draw_series(DashedLineSeries::new(points, on, off, style))?;
        }
    }
    Ok(())
}

/// Draws the thin grey line `y = 0` across `x0 ..= x1`.
pub(crate) fn zero_line<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    (x0, x1): (f64, f64),
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    line(
        chart,
        vec![(x0, 0.0), (x1, 0.0)],
        RGBColor(170, 170, 170),
        1,
        Dash::Solid,
    )
}

/// Draws markers of one shape in chart coordinates (filled, with a white rim).
pub(crate) fn markers<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    points: &[(f64, f64)],
    shape: usize,
    color: RGBColor,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    rimmed_markers(chart, points, shape, (WHITE, color), 4.5)
}

/// Draws open markers of one shape (a white inside with a rim of `color`): points that
/// certification found beaten.
pub(crate) fn open_markers<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    points: &[(f64, f64)],
    shape: usize,
    color: RGBColor,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    rimmed_markers(chart, points, shape, (color, WHITE), 3.5)
}

/// Markers of size 6 in the rim colour with an inner marker of `inner` in the fill colour.
fn rimmed_markers<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    points: &[(f64, f64)],
    shape: usize,
    (rim, fill): (RGBColor, RGBColor),
    inner: f64,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let outline = marker_shape(shape, 6.0);
    let inner = marker_shape(shape, inner);
    chart.draw_series(points.iter().map(|&p| {
        EmptyElement::at(p)
            + Polygon::new(outline.clone(), rim.filled())
            + Polygon::new(inner.clone(), fill.filled())
    }))?;
    Ok(())
}

/// The glyph drawn before a legend label.
#[derive(Clone, Debug)]
pub(crate) enum Glyph {
    /// A line sample.
    Line {
        color: RGBColor,
        width: u32,
        dash: Dash,
    },
    /// A marker sample.
    Marker { shape: usize, color: RGBColor },
    /// An open marker sample (a job not certified).
    OpenMarker { shape: usize, color: RGBColor },
    /// A line with a marker on it.
    LineMarker {
        color: RGBColor,
        dash: Dash,
        shape: usize,
    },
    /// No glyph: a heading or a note.
    Heading,
}

/// One legend line.
#[derive(Clone, Debug)]
pub(crate) struct Entry {
    pub glyph: Glyph,
    pub label: String,
}

impl Entry {
    pub fn line(color: RGBColor, dash: Dash, label: impl Into<String>) -> Self {
        Entry {
            glyph: Glyph::Line {
                color,
                width: 2,
                dash,
            },
            label: label.into(),
        }
    }
    pub fn marker(shape: usize, color: RGBColor, label: impl Into<String>) -> Self {
        Entry {
            glyph: Glyph::Marker { shape, color },
            label: label.into(),
        }
    }
    pub fn open_marker(shape: usize, color: RGBColor, label: impl Into<String>) -> Self {
        Entry {
            glyph: Glyph::OpenMarker { shape, color },
            label: label.into(),
        }
    }
    pub fn line_marker(
        color: RGBColor,
        dash: Dash,
        shape: usize,
        label: impl Into<String>,
    ) -> Self {
        Entry {
            glyph: Glyph::LineMarker { color, dash, shape },
            label: label.into(),
        }
    }
    pub fn heading(label: impl Into<String>) -> Self {
        Entry {
            glyph: Glyph::Heading,
            label: label.into(),
        }
    }
}

/// Row height of a legend line, pixels.
pub(crate) const LEGEND_ROW: i32 = 22;

fn pixel_line<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x0, x1, y): (i32, i32, i32),
    color: RGBColor,
    width: u32,
    dash: Dash,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let style = color.stroke_width(width);
    match dash.pattern() {
        None => area.draw(&PathElement::new(vec![(x0, y), (x1, y)], style))?,
        Some((on, off)) => {
            let mut x = x0;
            while x < x1 {
                let end = (x + on as i32).min(x1);
                area.draw(&PathElement::new(vec![(x, y), (end, y)], style))?;
                x = end + off as i32;
            }
        }
    }
    Ok(())
}

/// Draws `entries` top-down in `area`, starting at pixel row `top`.
pub(crate) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    top: i32,
    entries: &[Entry],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let text = (FONT, 15).into_font().color(&BLACK);
    let heading = (FONT, 15).into_font().color(&RGBColor(80, 80, 80));
    let (x0, x1, tx) = (8, 40, 48);
    for (k, e) in entries.iter().enumerate() {
        let y = top + LEGEND_ROW * k as i32 + LEGEND_ROW / 2;
        match &e.glyph {
            Glyph::Line { color, width, dash } => {
                pixel_line(area, (x0, x1, y), *color, *width, *dash)?;
            }
            Glyph::Marker { shape, color } => {
                draw_pixel_marker(area, ((x0 + x1) / 2, y), *shape, *color)?;
            }
            Glyph::OpenMarker { shape, color } => {
                let at = ((x0 + x1) / 2, y);
                draw_pixel_marker(area, at, *shape, *color)?;
                let inner: Vec<(i32, i32)> = marker_shape(*shape, 3.5)
                    .into_iter()
                    .map(|(x, y)| (x + at.0, y + at.1))
                    .collect();
                area.draw(&Polygon::new(inner, WHITE.filled()))?;
            }
            Glyph::LineMarker { color, dash, shape } => {
                pixel_line(area, (x0, x1, y), *color, 2, *dash)?;
                draw_pixel_marker(area, ((x0 + x1) / 2, y), *shape, *color)?;
            }
            Glyph::Heading => {}
        }
        let style = if matches!(e.glyph, Glyph::Heading) {
            heading.clone().pos(Pos::new(HPos::Left, VPos::Center))
        } else {
            text.clone().pos(Pos::new(HPos::Left, VPos::Center))
        };
        let x = if matches!(e.glyph, Glyph::Heading) {
            x0
        } else {
            tx
        };
        area.draw(&Text::new(e.label.clone(), (x, y), style))?;
    }
    Ok(())
}

fn draw_pixel_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    at: (i32, i32),
    shape: usize,
    color: RGBColor,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let shift = |v: Vec<(i32, i32)>| -> Vec<(i32, i32)> {
        v.into_iter().map(|(x, y)| (x + at.0, y + at.1)).collect()
    };
    area.draw(&Polygon::new(
        shift(marker_shape(shape, 6.0)),
        WHITE.filled(),
    ))?;
    area.draw(&Polygon::new(
        shift(marker_shape(shape, 4.5)),
        color.filled(),
    ))?;
    Ok(())
}

/// Draws a note (several lines of small grey text) starting at pixel `(x, y)`.
pub(crate) fn note<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    lines: &[String],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let style = (FONT, 14).into_font().color(&RGBColor(90, 90, 90));
    for (k, l) in lines.iter().enumerate() {
        area.draw(&Text::new(l.clone(), (x, y + 18 * k as i32), style.clone()))?;
    }
    Ok(())
}

/// Wraps comma-separated items into lines of at most `width` characters.
pub(crate) fn wrap(prefix: &str, items: &[String], width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut cur = prefix.to_string();
    for (k, item) in items.iter().enumerate() {
        let piece = if k + 1 < items.len() {
            format!("{item}, ")
        } else {
            item.clone()
        };
        if cur.len() + piece.len() > width && cur.len() > prefix.len() {
            lines.push(cur.trim_end().to_string());
            cur = "    ".into();
            if lines.len() + 1 == MAX_NOTE_LINES {
                // the note has room for so many lines: the rest is counted, not named
                let rest = items.len() - k;
                cur.push_str(&format!("and {rest} more (every job: summary.csv)"));
                break;
            }
        }
        cur.push_str(&piece);
    }
    lines.push(cur);
    lines
}

/// What the note of a figure of fronts says about its jobs: those it does not draw and
/// the certification marks of those it draws.
#[derive(Clone, Debug)]
pub(crate) struct JobsNote {
    /// Jobs that did not converge or did not run.
    pub not_converged: Vec<String>,
    /// Converged jobs marked not certified (drawn with open markers).
    pub not_certified: Vec<String>,
    /// Converged jobs without a certification mark.
    pub certification_unknown: usize,
}

impl JobsNote {
    /// The note's lines on the jobs ([`not_drawn`], then [`certification_note`]), wrapped
    /// at 150 characters.
    pub fn lines(&self) -> Vec<String> {
        let mut lines = not_drawn(&self.not_converged, 150);
        lines.extend(certification_note(
            &self.not_certified,
            self.certification_unknown,
            150,
        ));
        lines
    }
}

/// A figure note's lines on the jobs it does not draw: "Every job converged." or the
/// names, wrapped at `width` characters.
pub(crate) fn not_drawn(jobs: &[String], width: usize) -> Vec<String> {
    if jobs.is_empty() {
        return vec!["Every job converged.".into()];
    }
    let prefix = format!(
        "Not drawn ({} did not converge or did not run): ",
        jobs.len()
    );
    wrap(&prefix, jobs, width)
}

/// A figure note's lines on certification: the converged jobs drawn with open markers
/// because another job's solution beats them (`not certified: ...`), and how many drawn
/// jobs have no mark (a summary without the `certified` column).
pub(crate) fn certification_note(beaten: &[String], unknown: usize, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    if !beaten.is_empty() {
        let prefix = format!(
            "Not certified ({}, open markers, not joined: another job's solution beats it under its own weights): ",
            beaten.len()
        );
        lines.extend(wrap(&prefix, beaten, width));
    }
    if unknown > 0 {
        lines.push(format!(
            "Certification unknown for {unknown} drawn job(s): their summary has no `certified` column (made before certification or with --no-certify)."
        ));
    }
    if lines.is_empty() {
        lines.push("Every drawn job is certified (no other job's solution beats it).".into());
    }
    lines
}

/// Most lines a wrapped list takes in a figure's note.
const MAX_NOTE_LINES: usize = 3;

/// An axis range covering `values` with a margin of `pad` of the span on each side;
/// `floor_zero` starts it at 0 when every value is non-negative.
pub(crate) fn range(
    values: impl IntoIterator<Item = f64>,
    pad: f64,
    floor_zero: bool,
) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if floor_zero && lo >= 0.0 {
        lo = 0.0;
    }
    let span = if hi > lo { hi - lo } else { hi.abs().max(1e-3) };
    let lo = if floor_zero && lo == 0.0 {
        0.0
    } else {
        lo - pad * span
    };
    (lo, hi + pad * span)
}

/// Axis text styles.
pub(crate) fn label_font() -> TextStyle<'static> {
    (FONT, 14).into_font().color(&BLACK)
}

/// Axis description style.
pub(crate) fn desc_font() -> TextStyle<'static> {
    (FONT, 16).into_font().color(&BLACK)
}

/// Panel caption style.
pub(crate) fn caption_font() -> TextStyle<'static> {
    (FONT, 18).into_font().color(&BLACK)
}

/// Figure title style.
pub(crate) fn title_font() -> TextStyle<'static> {
    (FONT, 22).into_font().color(&BLACK)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_marker_shape_is_distinct() {
        let shapes: Vec<Vec<(i32, i32)>> = (0..MARKERS).map(|k| marker_shape(k, 6.0)).collect();
        for a in 0..MARKERS {
            for b in 0..a {
                assert_ne!(shapes[a], shapes[b], "shapes {a} and {b}");
            }
        }
        assert_eq!(marker_shape(MARKERS, 6.0), shapes[0]);
    }

    #[test]
    fn range_pads_and_floors() {
        assert_eq!(range([1.0, 3.0], 0.5, false), (0.0, 4.0));
        assert_eq!(range([1.0, 3.0], 0.5, true), (0.0, 4.5));
        assert_eq!(range([], 0.1, true), (0.0, 1.0));
    }

    #[test]
    fn ticks_have_enough_decimals() {
        assert_eq!(tick(50.0, 100.0), "50");
        assert_eq!(tick(0.126, 0.1), "0.13");
        assert_eq!(tick(-0.0001, 1.0), "0.0");
    }

    #[test]
    fn wrap_breaks_long_lists() {
        let items: Vec<String> = (0..20).map(|k| format!("job-{k}")).collect();
        let lines = wrap("not converged: ", &items, 40);
        assert!(lines.len() > 1);
        assert!(lines.iter().all(|l| l.len() <= 48));
        // a list too long for the note ends with a count of the jobs not named
        let items: Vec<String> = (0..60).map(|k| format!("job-{k}")).collect();
        let lines = wrap("not converged: ", &items, 40);
        assert_eq!(lines.len(), MAX_NOTE_LINES);
        let last = lines.last().unwrap();
        let named = lines.join(" ").matches("job-").count();
        assert!(
            last.ends_with(&format!("and {} more (every job: summary.csv)", 60 - named)),
            "{last}"
        );
    }
}
