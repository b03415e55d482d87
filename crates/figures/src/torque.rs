//! Fig. 3B: prosthesis torque over one normalised stride, one line per lambda, one panel
//! per value of a key (the paper: without and with the symmetry constraint).

use crate::canvas::{DrawResult, Figure};
use crate::keys::{same_value, sorted_distinct, value_label};
use crate::legend::{
    chart, draw_legend, line, not_drawn, note, range, sequential, title_font, zero_line, Axes,
    Dash, Entry,
};
use crate::solution::fmt_num;
use crate::sweep::{SweepError, Sweeps};
use gaitopt_results::solution::Units;
use plotters::coord::Shift;
use plotters::prelude::*;

#[derive(Clone, Debug)]
struct Curve {
    lambda: f64,
    /// `(stride %, torque)`.
    points: Vec<(f64, f64)>,
}

#[derive(Clone, Debug)]
struct Panel {
    caption: String,
    curves: Vec<Curve>,
}

/// Prosthesis torque over a stride per lambda.
#[derive(Clone, Debug)]
pub struct TorqueFigure {
    name: String,
    title: String,
    panels: Vec<Panel>,
    lambdas: Vec<f64>,
    not_converged: Vec<String>,
    units: Units,
}

const PANEL_W: u32 = 700;
const PANEL_H: u32 = 560;
const LEGEND_W: u32 = 230;
const TITLE_H: u32 = 50;
const NOTE_H: u32 = 80;

impl TorqueFigure {
    /// Builds the figure from the converged robotic jobs of `sweeps` (reading each job's
    /// solution.json), one panel per value of `panel` (`None`: one panel).
    pub fn new(
        sweeps: &Sweeps,
        panel: Option<&str>,
        name: &str,
        title: &str,
    ) -> Result<Self, SweepError> {
        let mut s = sweeps.clone();
        s.fill("prosthesis.kind");
        let (_, mut rob) = s.split(|r| r.get("prosthesis.kind") == Some("passive"));
        let mut keys = vec!["lambda"];
        keys.extend(panel);
        rob.require(&keys, name)?;
        let values: Vec<Option<String>> = match panel {
            Some(k) => sorted_distinct(rob.converged().filter_map(|r| r.get(k).map(String::from)))
                .into_iter()
                .map(Some)
                .collect(),
            None => vec![None],
        };
        let mut lambdas: Vec<f64> = Vec::new();
        let mut units = None;
        let mut panels = Vec::new();
        for v in &values {
            let mut curves = Vec::new();
            for r in rob.converged() {
                if let (Some(k), Some(v)) = (panel, v) {
                    if !r.get(k).is_some_and(|x| same_value(x, v)) {
                        continue;
                    }
                }
                let lambda = rob.num(r, "lambda")?;
                let sol = rob.solution(r)?;
                units.get_or_insert(sol.units);
                if sol.samples.prosthesis_torque.is_empty() {
                    continue;
                }
                let points = (0..sol.samples.t.len())
                    .map(|i| (sol.stride_percent(i), sol.samples.prosthesis_torque[i]))
                    .collect();
                if !lambdas.iter().any(|l| (l - lambda).abs() <= 1e-9) {
                    lambdas.push(lambda);
                }
                curves.push(Curve { lambda, points });
            }
            curves.sort_by(|a, b| a.lambda.total_cmp(&b.lambda));
            let caption = match (panel, v) {
                (Some(k), Some(v)) => value_label(k, v),
                _ => String::new(),
            };
            panels.push(Panel { caption, curves });
        }
        lambdas.sort_by(f64::total_cmp);
        Ok(Self {
            name: name.into(),
            title: title.into(),
            panels,
            lambdas,
            not_converged: rob.not_converged(),
            // no solution read: the torque axis in N m is the paper subject's
            units: units.unwrap_or(Units::PAPER_SUBJECT),
        })
    }

    /// The figure title.
    pub fn title(&self) -> &str {
        &self.title
    }

    fn colour(&self, lambda: f64) -> RGBColor {
        let k = self
            .lambdas
            .iter()
            .position(|l| (l - lambda).abs() <= 1e-9)
            .unwrap_or(0);
        let n = self.lambdas.len().max(2) - 1;
        sequential(0.15 + 0.85 * k as f64 / n as f64)
    }
}

impl Figure for TorqueFigure {
    fn name(&self) -> &str {
        &self.name
    }

    fn size(&self) -> (u32, u32) {
        let n = self.panels.len().max(1) as u32;
        (n * PANEL_W + LEGEND_W, TITLE_H + PANEL_H + NOTE_H)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let (w, _) = self.size();
        let (title, rest) = root.split_vertically(TITLE_H);
        title.draw(&Text::new(self.title.clone(), (15, 15), title_font()))?;
        let (body, foot) = rest.split_vertically(PANEL_H);
        let (plots, legend) = body.split_horizontally(w - LEGEND_W);
        let areas = plots.split_evenly((1, self.panels.len().max(1)));
        let all = self
            .panels
            .iter()
            .flat_map(|p| p.curves.iter().flat_map(|c| c.points.iter().map(|q| q.1)));
        let (y0, y1) = range(all.chain([0.0]), 0.06, false);
        for (p, area) in self.panels.iter().zip(&areas) {
            let mut c = chart(
                area,
                &Axes {
                    caption: p.caption.clone(),
                    x_desc: "stride (%), from the biological heel strike".into(),
                    y_desc: "prosthesis torque (M g l; + dorsiflexing)".into(),
                    x: (0.0, 100.0),
                    y: (y0, y1),
                    right: Some((self.units.torque_nm(), "prosthesis torque (N m)".into())),
                },
            )?;
            zero_line(&mut c, (0.0, 100.0))?;
            for curve in &p.curves {
                line(
                    &mut c,
                    curve.points.clone(),
                    self.colour(curve.lambda),
                    2,
                    Dash::Solid,
                )?;
            }
        }
        let mut entries = vec![Entry::heading("weight λ of the human cost")];
        for l in &self.lambdas {
            entries.push(Entry::line(
                self.colour(*l),
                Dash::Solid,
                format!("λ = {}", fmt_num(*l)),
            ));
        }
        draw_legend(&legend, 20, &entries)?;
        let mut lines = vec![
            "Torque on the prosthetic foot, counter-clockwise (dorsiflexing) positive; only converged optima are drawn.".to_string(),
        ];
        lines.extend(not_drawn(&self.not_converged, 150));
        note(&foot, (15, 10), &lines)?;
        Ok(())
    }
}
