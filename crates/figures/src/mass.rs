//! Fig. S4: human (A) and prosthesis (B) cost rate against prosthetic foot mass, one
//! least-squares line per lambda with its R^2 in the legend.

use crate::canvas::{DrawResult, Figure};
use crate::legend::{
    chart, draw_legend, line, markers, not_drawn, note, range, sequential, title_font, Axes, Dash,
    Entry, LEGEND_ROW,
};
use crate::solution::fmt_num;
use crate::stats::{linear_fit, LinearFit};
use crate::sweep::{SweepError, Sweeps};
use crate::units::Units;
use plotters::coord::Shift;
use plotters::prelude::*;

const MASS: &str = "prosthesis.mass_factor";
const COSTS: [(&str, &str, &str); 2] = [
    (
        "human_cost_rate",
        "A: human cost rate",
        "human cost rate (non-dimensional)",
    ),
    (
        "prosthesis_cost_rate",
        "B: prosthesis cost rate",
        "prosthesis cost rate (non-dimensional)",
    ),
];

/// Points `(mass factor, cost)` and their fit.
type Fitted = (Vec<(f64, f64)>, Option<LinearFit>);

#[derive(Clone, Debug)]
struct Group {
    lambda: f64,
    /// Per cost: `(mass factor, cost)` points and their fit.
    data: [Fitted; 2],
}

/// Cost against prosthesis mass with linear fits.
#[derive(Clone, Debug)]
pub struct MassFigure {
    name: String,
    title: String,
    groups: Vec<Group>,
    not_converged: Vec<String>,
    skipped_symmetric: usize,
    units: Option<Units>,
}

const PANEL_W: u32 = 640;
const PANEL_H: u32 = 560;
const LEGEND_W: u32 = 400;
const TITLE_H: u32 = 50;
const NOTE_H: u32 = 80;

impl MassFigure {
    /// Builds the figure from the converged, robotic, asymmetric jobs of `sweeps`.
    pub fn new(sweeps: &Sweeps, name: &str, title: &str) -> Result<Self, SweepError> {
        let mut s = sweeps.clone();
        s.fill("prosthesis.kind");
        s.fill("symmetry");
        let (_, rob) = s.split(|r| r.get("prosthesis.kind") == Some("passive"));
        let (sym, mut rob) = rob.split(|r| r.flag("symmetry") == Some(true));
        rob.require(&["lambda", MASS, COSTS[0].0, COSTS[1].0], name)?;
        let mut groups: Vec<Group> = Vec::new();
        for r in rob.converged() {
            let lambda = rob.num(r, "lambda")?;
            let m = rob.num(r, MASS)?;
            let idx = match groups
                .iter()
                .position(|g| (g.lambda - lambda).abs() <= 1e-9)
            {
                Some(i) => i,
                None => {
                    groups.push(Group {
                        lambda,
                        data: Default::default(),
                    });
                    groups.len() - 1
                }
            };
            for (k, (key, _, _)) in COSTS.iter().enumerate() {
                let v = rob.num(r, key)?;
                groups[idx].data[k].0.push((m, v));
            }
        }
        groups.sort_by(|a, b| a.lambda.total_cmp(&b.lambda));
        for g in &mut groups {
            for d in &mut g.data {
                d.0.sort_by(|a, b| a.0.total_cmp(&b.0));
                d.1 = linear_fit(&d.0);
            }
        }
        Ok(Self {
            name: name.into(),
            title: title.into(),
            groups,
            not_converged: rob.not_converged(),
            skipped_symmetric: sym.rows.len(),
            units: sweeps.units(),
        })
    }

    /// The figure title.
    pub fn title(&self) -> &str {
        &self.title
    }

    /// The fitted lines: `(lambda, human fit, prosthesis fit)`.
    pub fn fits(&self) -> Vec<(f64, Option<LinearFit>, Option<LinearFit>)> {
        self.groups
            .iter()
            .map(|g| (g.lambda, g.data[0].1, g.data[1].1))
            .collect()
    }

    fn colour(&self, k: usize) -> RGBColor {
        let n = self.groups.len().max(2) - 1;
        sequential(0.15 + 0.85 * k as f64 / n as f64)
    }

    fn legend(&self) -> Vec<Entry> {
        let mut e = Vec::new();
        for (c, (_, panel, _)) in COSTS.iter().enumerate() {
            e.push(Entry::heading(format!("{panel}: fit a + b m per λ")));
            for (k, g) in self.groups.iter().enumerate() {
                let fit = match g.data[c].1 {
                    Some(f) => format!(
                        "{:.4} {} {:.4} m, R² = {:.3}",
                        f.intercept,
                        if f.slope < 0.0 { "−" } else { "+" },
                        f.slope.abs(),
                        f.r2
                    ),
                    None => "too few masses to fit".into(),
                };
                e.push(Entry::line_marker(
                    self.colour(k),
                    Dash::Solid,
                    k,
                    format!("λ = {}: {fit}", fmt_num(g.lambda)),
                ));
            }
        }
        e
    }
}

impl Figure for MassFigure {
    fn name(&self) -> &str {
        &self.name
    }

    fn size(&self) -> (u32, u32) {
        let rows = self.legend().len() as u32 * LEGEND_ROW as u32 + 40;
        (2 * PANEL_W + LEGEND_W, TITLE_H + PANEL_H.max(rows) + NOTE_H)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let (w, h) = self.size();
        let (title, rest) = root.split_vertically(TITLE_H);
        title.draw(&Text::new(self.title.clone(), (15, 15), title_font()))?;
        let (body, foot) = rest.split_vertically(h - TITLE_H - NOTE_H);
        let (plots, legend) = body.split_horizontally(w - LEGEND_W);
        let (plots, _) = plots.split_vertically(PANEL_H);
        let areas = plots.split_evenly((1, 2));
        let masses = self
            .groups
            .iter()
            .flat_map(|g| g.data[0].0.iter().map(|p| p.0));
        let (x0, x1) = range(masses, 0.08, false);
        for (c, ((_, caption, desc), area)) in COSTS.iter().zip(&areas).enumerate() {
            let ys = self
                .groups
                .iter()
                .flat_map(|g| g.data[c].0.iter().map(|p| p.1));
            let (y0, y1) = range(ys, 0.08, false);
            let right = match (self.units, c) {
                (Some(u), 0) => Some((u.power_w_per_kg(), "human cost rate (W/kg)".to_string())),
                _ => None,
            };
            let mut ch = chart(
                area,
                &Axes {
                    caption: caption.to_string(),
                    x_desc: "prosthetic foot mass (× biological foot)".into(),
                    y_desc: desc.to_string(),
                    x: (x0, x1),
                    y: (y0, y1),
                    right,
                },
            )?;
            for (k, g) in self.groups.iter().enumerate() {
                let (pts, fit) = &g.data[c];
                if let Some(f) = fit {
                    line(
                        &mut ch,
                        vec![(x0, f.at(x0)), (x1, f.at(x1))],
                        self.colour(k),
                        1,
                        Dash::Dashed,
                    )?;
                }
                markers(&mut ch, pts, k, self.colour(k))?;
            }
        }
        draw_legend(&legend, 20, &self.legend())?;
        let mut lines = vec![
            "Points: converged optima; dashed lines: least-squares fits per λ (cost = intercept + slope × mass).".to_string(),
        ];
        if self.skipped_symmetric > 0 {
            lines.push(format!(
                "{} symmetric job(s) left out (the figure is of asymmetric gaits).",
                self.skipped_symmetric
            ));
        }
        lines.extend(not_drawn(&self.not_converged, 150));
        note(&foot, (15, 10), &lines)?;
        Ok(())
    }
}
