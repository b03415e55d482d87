//! Fig. S5: duty factor (stance time over stride time) of each leg against lambda, solid
//! without and dashed with the symmetry constraint.

use crate::canvas::{DrawResult, Figure};
use crate::gait::leg_colour;
use crate::legend::{
    chart, draw_legend, line, markers, not_drawn, note, range, title_font, Axes, Dash, Entry,
};
use crate::sweep::{SweepError, Sweeps};
use plotters::coord::Shift;
use plotters::prelude::*;

const PREFIX: &str = "duty_factor_";

#[derive(Clone, Debug)]
struct Curve {
    leg: String,
    leg_index: usize,
    symmetric: bool,
    /// `(lambda, duty factor)` by lambda.
    points: Vec<(f64, f64)>,
}

/// Duty factor per leg against lambda.
#[derive(Clone, Debug)]
pub struct DutyFigure {
    name: String,
    title: String,
    curves: Vec<Curve>,
    not_converged: Vec<String>,
}

const W: u32 = 1100;
const H: u32 = 600;
const LEGEND_W: u32 = 330;
const TITLE_H: u32 = 50;
const NOTE_H: u32 = 70;

impl DutyFigure {
    /// Builds the figure from the converged robotic jobs of `sweeps`; the legs are the
    /// `duty_factor_<leg>` columns (or, when there are none, the first job's legs).
    pub fn new(sweeps: &Sweeps, name: &str, title: &str) -> Result<Self, SweepError> {
        let mut s = sweeps.clone();
        s.fill("prosthesis.kind");
        s.fill("symmetry");
        let (_, mut rob) = s.split(|r| r.get("prosthesis.kind") == Some("passive"));
        let mut legs: Vec<String> = rob
            .columns()
            .iter()
            .filter_map(|c| c.strip_prefix(PREFIX).map(String::from))
            .collect();
        if legs.is_empty() {
            if let Some(r) = rob.converged().next() {
                if let Ok(sol) = rob.solution(r) {
                    legs = sol.legs.clone();
                }
            }
        }
        if legs.is_empty() {
            legs = vec!["bio".into(), "pros".into()];
        }
        // first leg first: the leg named in the first two letters of a phase
        legs.sort_by_key(|l| (l != "bio" && l != "right", l.clone()));
        let keys: Vec<String> = std::iter::once("lambda".to_string())
            .chain(legs.iter().map(|l| format!("{PREFIX}{l}")))
            .collect();
        let refs: Vec<&str> = keys.iter().map(String::as_str).collect();
        rob.require(&refs, name)?;
        let mut curves = Vec::new();
        for symmetric in [false, true] {
            for (k, leg) in legs.iter().enumerate() {
                let mut points = Vec::new();
                for r in rob.converged() {
                    if r.flag("symmetry").unwrap_or(false) != symmetric {
                        continue;
                    }
                    points.push((
                        rob.num(r, "lambda")?,
                        rob.num(r, &format!("{PREFIX}{leg}"))?,
                    ));
                }
                if points.is_empty() {
                    continue;
                }
                points.sort_by(|a, b| a.0.total_cmp(&b.0));
                curves.push(Curve {
                    leg: leg.clone(),
                    leg_index: k,
                    symmetric,
                    points,
                });
            }
        }
        Ok(Self {
            name: name.into(),
            title: title.into(),
            curves,
            not_converged: rob.not_converged(),
        })
    }

    /// The figure title.
    pub fn title(&self) -> &str {
        &self.title
    }
}

fn leg_name(leg: &str) -> String {
    match leg {
        "bio" => "biological leg".into(),
        "pros" => "prosthetic leg".into(),
        other => format!("{other} leg"),
    }
}

impl Figure for DutyFigure {
    fn name(&self) -> &str {
        &self.name
    }

    fn size(&self) -> (u32, u32) {
        (W, TITLE_H + H + NOTE_H)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let (title, rest) = root.split_vertically(TITLE_H);
        title.draw(&Text::new(self.title.clone(), (15, 15), title_font()))?;
        let (body, foot) = rest.split_vertically(H);
        let (plot, legend) = body.split_horizontally(W - LEGEND_W);
        let (x0, x1) = range(
            self.curves
                .iter()
                .flat_map(|c| c.points.iter().map(|p| p.0)),
            0.05,
            false,
        );
        let (y0, y1) = range(
            self.curves
                .iter()
                .flat_map(|c| c.points.iter().map(|p| p.1)),
            0.15,
            false,
        );
        let mut ch = chart(
            &plot,
            &Axes {
                caption: String::new(),
                x_desc: "weight λ of the human cost".into(),
                y_desc: "duty factor (stance time / stride time)".into(),
                x: (x0, x1),
                y: (y0, y1),
                right: None,
            },
        )?;
        let mut entries = Vec::new();
        for c in &self.curves {
            let colour = leg_colour(c.leg_index, &c.leg);
            let dash = if c.symmetric {
                Dash::Dashed
            } else {
                Dash::Solid
            };
            line(&mut ch, c.points.clone(), colour, 2, dash)?;
            markers(&mut ch, &c.points, c.leg_index, colour)?;
            entries.push(Entry::line_marker(
                colour,
                dash,
                c.leg_index,
                format!(
                    "{}, {}",
                    leg_name(&c.leg),
                    if c.symmetric {
                        "symmetric"
                    } else {
                        "asymmetric"
                    }
                ),
            ));
        }
        draw_legend(&legend, 20, &entries)?;
        let mut lines = vec!["Solid: without the symmetry constraint; dashed: with it. Only converged optima are drawn.".to_string()];
        lines.extend(not_drawn(&self.not_converged, 120));
        note(&foot, (15, 10), &lines)?;
        Ok(())
    }
}
