//! The design figures, drawn with plotters on `gaitopt-figures`' canvas (its [`Figure`]
//! trait renders SVG and PNG with the bundled font): the torque-angle work loop and the
//! power over the stride (one curve per solution), the ideal torque against the fitted
//! impedance torque, and the front's human saving against battery mass and peak
//! electrical power.

use crate::fit::ImpedanceFit;
use crate::front::FrontPoint;
use crate::profile::Profile;
use gaitopt_figures::{DrawResult, Figure};
use plotters::coord::Shift;
use plotters::prelude::*;

const FONT: &str = "sans-serif";
const PANEL_W: u32 = 620;
const PANEL_H: u32 = 480;
const TITLE_H: u32 = 46;
const NOTE_H: u32 = 56;
const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// One curve or set of markers.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// `(x, y)` points in order.
    pub points: Vec<(f64, f64)>,
    /// Palette index.
    pub colour: usize,
    /// Draw a dashed line.
    pub dashed: bool,
    /// Draw markers (with a text label each when `marker_labels` has one per point).
    pub markers: bool,
    /// Per-point labels written beside the markers.
    pub marker_labels: Vec<String>,
    /// Per-point: draw the marker open (e.g. an infeasible point); empty: all filled.
    pub open: Vec<bool>,
}

/// One set of axes.
#[derive(Clone, Debug)]
pub struct Panel {
    /// Caption.
    pub caption: String,
    /// x axis text.
    pub x_desc: String,
    /// y axis text.
    pub y_desc: String,
    /// The series.
    pub series: Vec<Series>,
    /// Put the legend in the lower right corner (default upper right).
    pub legend_lower_right: bool,
}

/// A row of panels with a title and a note.
#[derive(Clone, Debug)]
pub struct Chart {
    /// File stem.
    pub name: String,
    /// Title.
    pub title: String,
    /// The panels, left to right.
    pub panels: Vec<Panel>,
    /// Lines under the panels.
    pub note: Vec<String>,
}

fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.06 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let pts = || p.series.iter().flat_map(|s| s.points.iter());
    let (x0, x1) = span(pts().map(|q| q.0));
    let (y0, y1) = span(pts().map(|q| q.1));
    let mut c = ChartBuilder::on(area)
        .caption(p.caption.clone(), (FONT, 17))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    c.configure_mesh()
        .x_desc(p.x_desc.clone())
        .y_desc(p.y_desc.clone())
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for s in &p.series {
        let colour = PALETTE[s.colour % PALETTE.len()];
        let style = colour.stroke_width(2);
        let legend = move |(x, y): (i32, i32)| PathElement::new(vec![(x, y), (x + 22, y)], style);
        if s.dashed {
            c.draw_series(DashedLineSeries::new(s.points.clone(), 8, 5, style))?
                .label(s.label.clone())
                .legend(legend);
        } else {
            c.draw_series(LineSeries::new(s.points.clone(), style))?
                .label(s.label.clone())
                .legend(legend);
        }
        if s.markers {
            let open = |k: usize| s.open.get(k).copied().unwrap_or(false);
            c.draw_series(s.points.iter().enumerate().map(|(k, &q)| {
                let style = if open(k) {
                    colour.stroke_width(2)
                } else {
                    colour.filled()
                };
                Circle::new(q, 5, style)
            }))?;
            for (q, text) in s.points.iter().zip(&s.marker_labels) {
                c.draw_series(std::iter::once(Text::new(
                    text.clone(),
                    *q,
                    (FONT, 13).into_font().color(&colour),
                )))?;
            }
        }
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .label_font((FONT, 13))
        .position(if p.legend_lower_right {
            SeriesLabelPosition::LowerRight
        } else {
            SeriesLabelPosition::UpperRight
        })
        .draw()?;
    Ok(())
}

impl Figure for Chart {
    fn name(&self) -> &str {
        &self.name
    }

    fn size(&self) -> (u32, u32) {
        let n = self.panels.len().max(1) as u32;
        (n * PANEL_W, TITLE_H + PANEL_H + NOTE_H)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let (title, rest) = root.split_vertically(TITLE_H);
        title.draw(&Text::new(self.title.clone(), (14, 13), (FONT, 21)))?;
        let (body, foot) = rest.split_vertically(PANEL_H);
        let areas = body.split_evenly((1, self.panels.len().max(1)));
        for (p, a) in self.panels.iter().zip(&areas) {
            draw_panel(a, p)?;
        }
        for (k, line) in self.note.iter().enumerate() {
            foot.draw(&Text::new(
                line.clone(),
                (14, 6 + 18 * k as i32),
                (FONT, 13),
            ))?;
        }
        Ok(())
    }
}

fn line(label: &str, points: Vec<(f64, f64)>, colour: usize) -> Series {
    Series {
        label: label.into(),
        points,
        colour,
        dashed: false,
        markers: false,
        marker_labels: Vec::new(),
        open: Vec::new(),
    }
}

/// The work loop (torque against angle) and the power over the stride, one curve per
/// labelled profile.
pub fn work_loop(profiles: &[(String, &Profile)], title: &str) -> Chart {
    let mut torque = Vec::new();
    let mut power = Vec::new();
    for (k, (label, p)) in profiles.iter().enumerate() {
        let pts = (0..p.len())
            .map(|i| (p.theta[i].to_degrees(), p.tau[i]))
            .collect();
        torque.push(line(label, pts, k));
        let pw = p.power();
        power.push(line(
            label,
            (0..p.len()).map(|i| (p.percent(i), pw[i])).collect(),
            k,
        ));
    }
    Chart {
        name: "work-loop".into(),
        title: title.into(),
        panels: vec![
            Panel {
                caption: "torque-angle loop (area = net work per stride)".into(),
                x_desc: "ankle angle (deg, dorsiflexion +)".into(),
                y_desc: "ankle torque (N m, dorsiflexing +)".into(),
                series: torque,
                legend_lower_right: false,
            },
            Panel {
                caption: "mechanical power over the stride".into(),
                x_desc: "stride (%), from the biological heel strike".into(),
                y_desc: "ankle power (W, + delivered to the ankle)".into(),
                series: power,
                legend_lower_right: false,
            },
        ],
        note: vec!["The optimal prosthesis torque and ankle motion of the solution(s); with these signs a clockwise loop adds work (net work = the loop integral of torque d angle).".into()],
    }
}

/// The prosthesis torque over the stride of several solutions, one curve each (e.g. an
/// impedance prosthesis's optimum against the ideal-torque optimum at the same λ).
pub fn torque_chart(profiles: &[(String, &Profile)], title: &str) -> Chart {
    let series = profiles
        .iter()
        .enumerate()
        .map(|(k, (label, p))| {
            let pts = (0..p.len()).map(|i| (p.percent(i), p.tau[i])).collect();
            line(label, pts, k)
        })
        .collect();
    Chart {
        name: "torque-compare".into(),
        title: title.into(),
        panels: vec![Panel {
            caption: "prosthesis torque over the stride".into(),
            x_desc: "stride (%), from the biological heel strike".into(),
            y_desc: "ankle torque (N m, dorsiflexing +)".into(),
            series,
            legend_lower_right: false,
        }],
        note: vec!["Each curve over its own stride: the gait events fall at other percentages when the gaits differ.".into()],
    }
}

/// The optimal torque against the fitted phase-based impedance torque (`law` = `fitted`),
/// or an impedance prosthesis's applied torque against its optimised law at the
/// solution's states (`optimised`).
pub fn fit_chart(p: &Profile, f: &ImpedanceFit, law: &str, title: &str) -> Chart {
    let ideal = (0..p.len()).map(|i| (p.percent(i), p.tau[i])).collect();
    let fitted = (0..p.len())
        .map(|i| (p.percent(i), f.fitted_torque_nm[i]))
        .collect();
    let (applied, law_label) = if law == "optimised" {
        ("applied torque", "optimised law at the states")
    } else {
        ("optimal torque", "fitted impedance law")
    };
    let mut fitted = line(law_label, fitted, 1);
    fitted.dashed = true;
    let phases: Vec<String> = f
        .phases
        .iter()
        .map(|q| {
            format!(
                "{} {:.0}-{:.0}%, R² {:.2}",
                q.name, q.start_percent, q.end_percent, q.r_squared
            )
        })
        .collect();
    Chart {
        name: "impedance-fit".into(),
        title: title.into(),
        panels: vec![Panel {
            caption: format!(
                "whole stride: R² {:.3}, RMS error {:.2} N m",
                f.r_squared, f.rms_error_nm
            ),
            x_desc: "stride (%), from the biological heel strike".into(),
            y_desc: "ankle torque (N m, dorsiflexing +)".into(),
            series: vec![line(applied, ideal, 0), fitted],
            legend_lower_right: false,
        }],
        note: phases.chunks(2).map(|c| c.join("; ")).collect(),
    }
}

/// The front: human saving against battery mass per day and against peak electrical
/// power, one series per drive, one point per lambda.
pub fn front_chart(drives: &[(String, Vec<FrontPoint>)], title: &str, note: Vec<String>) -> Chart {
    let mut mass = Vec::new();
    let mut power = Vec::new();
    for (k, (name, pts)) in drives.iter().enumerate() {
        // λ written once, beside the first drive's points
        let labels: Vec<String> = if k == 0 {
            pts.iter().map(|p| format!("  λ = {}", p.lambda)).collect()
        } else {
            Vec::new()
        };
        let open: Vec<bool> = pts.iter().map(|p| !p.feasible).collect();
        let mk = |f: &dyn Fn(&FrontPoint) -> f64| Series {
            label: name.clone(),
            points: pts.iter().map(|p| (f(p), p.saving_w_per_kg)).collect(),
            colour: k,
            dashed: false,
            markers: true,
            marker_labels: labels.clone(),
            open: open.clone(),
        };
        mass.push(mk(&|p| p.battery_kg));
        power.push(mk(&|p| p.peak_electrical_power_w));
    }
    let y = "human saving (W/kg) vs the front's highest human cost";
    Chart {
        name: "design-front".into(),
        title: title.into(),
        panels: vec![
            Panel {
                caption: "saving against battery mass for a day".into(),
                x_desc: "battery mass per day (kg)".into(),
                y_desc: y.into(),
                series: mass,
                legend_lower_right: true,
            },
            Panel {
                caption: "saving against peak electrical power".into(),
                x_desc: "peak electrical power (W)".into(),
                y_desc: y.into(),
                series: power,
                legend_lower_right: true,
            },
        ],
        note,
    }
}
