//! Kinetics of one solution over its stride, the standard figures of a gait paper: ground
//! reaction forces, joint moments and powers, muscle forces and activations, and the
//! swing clearance of heels and toes. Each panel draws the two legs (biological against
//! prosthetic, or right against left) with each leg's stance shaded in its colour.
//! `gaitopt plot --figure kinetics` draws all of them in one figure; `grf`, `moments`,
//! `muscles` and `clearance` one kind each.

mod series;

use crate::canvas::{DrawResult, Figure};
use crate::gait::{leg_label, not_converged_mark};
use crate::legend::{
    chart, draw_legend, line, note, range, title_font, zero_line, Axes, Dash, Entry, BIO, PROS,
};
use crate::solution::{fmt_num, Solution};
use plotters::coord::Shift;
use plotters::prelude::*;
use series::{
    ground_force, height, joint_moment, joint_power, muscle, muscle_kinds, stance, JOINTS,
};
use series::{integral, Trace};

/// Which kinetics a figure draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KineticsPart {
    /// Every part below, one block of rows each.
    All,
    /// Ground reaction forces, fore-aft and vertical.
    GroundForces,
    /// Joint moments and joint powers.
    Moments,
    /// Muscle forces and activations.
    Muscles,
    /// Heights of heels and toes above the ground.
    Clearance,
}

impl KineticsPart {
    fn title(self) -> &'static str {
        match self {
            KineticsPart::All => "Kinetics over one stride",
            KineticsPart::GroundForces => "Ground reaction forces over one stride",
            KineticsPart::Moments => "Joint moments and powers over one stride",
            KineticsPart::Muscles => "Muscle forces and activations over one stride",
            KineticsPart::Clearance => "Heel and toe heights over one stride",
        }
    }

    fn parts(self) -> Vec<KineticsPart> {
        match self {
            KineticsPart::All => vec![
                KineticsPart::GroundForces,
                KineticsPart::Moments,
                KineticsPart::Muscles,
                KineticsPart::Clearance,
            ],
            p => vec![p],
        }
    }
}

/// One panel: a quantity of both legs.
#[derive(Clone, Debug)]
struct Panel {
    caption: String,
    y_desc: String,
    /// SI axis on the right: factor and description.
    right: Option<(f64, String)>,
    traces: Vec<Trace>,
    /// A fixed y range (activations), else fitted to the traces and 0.
    y: Option<(f64, f64)>,
}

/// A figure of one solution's kinetics.
#[derive(Clone, Debug)]
pub struct KineticsFigure {
    name: String,
    title: String,
    legs: Vec<String>,
    /// Stance intervals per leg, stride percent.
    stance: Vec<Vec<(f64, f64)>>,
    rows: Vec<Vec<Panel>>,
    notes: Vec<String>,
}

const COLS: usize = 4;
const PANEL_W: u32 = 420;
const PANEL_H: u32 = 300;
const LEGEND_W: u32 = 250;
const TITLE_H: u32 = 50;
const NOTE_ROW: u32 = 18;
const X_DESC: &str = "stride (%)";

/// Line colour and dash of leg `k`: the first leg dark and solid, the second blue and
/// dashed (the prosthetic leg of an amputee, the left leg of a non-amputee).
fn leg_style(k: usize) -> (RGBColor, Dash) {
    if k == 0 {
        (BIO, Dash::Solid)
    } else {
        (PROS, Dash::Dashed)
    }
}

fn both(s: &Solution, f: impl Fn(usize) -> Option<Trace>) -> Vec<Trace> {
    (0..s.legs.len()).filter_map(f).collect()
}

fn panel(caption: String, y_desc: &str, right: Option<(f64, String)>, traces: Vec<Trace>) -> Panel {
    Panel {
        caption,
        y_desc: y_desc.into(),
        right,
        traces,
        y: None,
    }
}

/// The rows of joint moments and joint powers, and their notes; only a note when the file
/// has no muscle forces.
fn moment_rows(s: &Solution, rows: &mut Vec<Vec<Panel>>, notes: &mut Vec<String>) {
    let u = s.units;
    let moments: Vec<Panel> = JOINTS
        .iter()
        .map(|j| {
            panel(
                format!("{j} moment"),
                "moment (M g l)",
                Some((u.torque_nm(), "moment (N m)".into())),
                both(s, |k| joint_moment(s, k, j)),
            )
        })
        .filter(|p| !p.traces.is_empty())
        .collect();
    if moments.is_empty() {
        notes.push("No muscle forces in the file: no joint moments or powers.".into());
        return;
    }
    let powers: Vec<(&str, Vec<Trace>)> = JOINTS
        .iter()
        .map(|j| (*j, both(s, |k| joint_power(s, k, j))))
        .collect();
    let work = work_note(s, &powers);
    let powers: Vec<Panel> = powers
        .into_iter()
        .map(|(j, traces)| {
            panel(
                format!("{j} power"),
                "power (M g^1.5 l^0.5)",
                Some((u.power_w(), "power (W)".into())),
                traces,
            )
        })
        .filter(|p| !p.traces.is_empty())
        .collect();
    rows.push(moments);
    rows.push(powers);
    notes.push("Joint moment: muscle force x moment arm, summed over the leg's muscles, plus the motor at the prosthetic ankle; positive = hip flexion, knee extension, ankle dorsiflexion.".into());
    notes.push("Joint power: moment x joint angular velocity; positive = generating. Hip, knee and ankle positive work per stride (J): ".to_string() + &work);
}

impl KineticsFigure {
    /// The figure of `part` for solution `s`; `name` is the file stem. Parts the file has
    /// no data for (a file without muscles has no moments) are left out and named in
    /// the note.
    pub fn new(s: &Solution, part: KineticsPart, name: &str) -> Self {
        let u = s.units;
        let mut rows: Vec<Vec<Panel>> = Vec::new();
        let mut notes = Vec::new();
        for p in part.parts() {
            match p {
                KineticsPart::GroundForces => {
                    let row: Vec<Panel> = [(0, "fore-aft"), (1, "vertical")]
                        .into_iter()
                        .map(|(axis, what)| {
                            panel(
                                format!("ground reaction force, {what}"),
                                "force (body weights)",
                                Some((u.force_n(), "force (N)".into())),
                                both(s, |k| ground_force(s, k, axis)),
                            )
                        })
                        .filter(|p| !p.traces.is_empty())
                        .collect();
                    if row.is_empty() {
                        notes.push("No ground forces in the file.".into());
                    } else {
                        rows.push(row);
                        notes.push("Ground reaction force: sum over a foot's heel and toe, forward and up positive; 1 body weight = M g.".into());
                    }
                }
                KineticsPart::Moments => moment_rows(s, &mut rows, &mut notes),
                KineticsPart::Muscles => {
                    let kinds = muscle_kinds(s);
                    if kinds.is_empty() {
                        notes.push("No muscles in the file.".into());
                        continue;
                    }
                    for activation in [false, true] {
                        let panels: Vec<Panel> = kinds
                            .iter()
                            .map(|m| {
                                let traces = both(s, |k| muscle(s, k, m, activation));
                                let mut p = if activation {
                                    panel(format!("{m}, activation"), "activation", None, traces)
                                } else {
                                    panel(
                                        format!("{m}, force"),
                                        "force (body weights)",
                                        Some((u.force_n(), "force (N)".into())),
                                        traces,
                                    )
                                };
                                if activation {
                                    p.y = Some((0.0, 1.02));
                                }
                                p
                            })
                            .filter(|p| !p.traces.is_empty())
                            .collect();
                        for chunk in panels.chunks(COLS) {
                            rows.push(chunk.to_vec());
                        }
                    }
                    notes.push("Muscles: tension (force >= 0) and activation (0-1); a muscle the prosthetic leg lacks is drawn for the other leg only.".into());
                }
                KineticsPart::Clearance => {
                    let mm = u.length_m * 1000.0;
                    let row: Vec<Panel> = ["heel", "toe"]
                        .into_iter()
                        .map(|pt| {
                            let traces = both(s, |k| height(s, k, pt))
                                .into_iter()
                                .map(|mut t| {
                                    t.points.iter_mut().for_each(|p| p.1 *= mm);
                                    t
                                })
                                .collect();
                            panel(
                                format!("{pt} height"),
                                "height above the ground (mm)",
                                None,
                                traces,
                            )
                        })
                        .filter(|p| !p.traces.is_empty())
                        .collect();
                    if !row.is_empty() {
                        rows.push(row);
                    }
                    notes.push(clearance_note(s));
                }
                KineticsPart::All => unreachable!("All expands into the other parts"),
            }
        }
        let title = format!(
            "{}: {}; period {} ({:.3} s){}",
            part.title(),
            s.label(),
            fmt_num(s.summary.stride_time),
            s.summary.stride_time * u.time_s(),
            not_converged_mark(s)
        );
        Self {
            name: name.into(),
            title,
            legs: s.legs.clone(),
            stance: (0..s.legs.len()).map(|k| stance(s, k)).collect(),
            rows,
            notes,
        }
    }

    /// The figure title.
    pub fn title(&self) -> &str {
        &self.title
    }

    /// Number of panels drawn.
    pub fn panels(&self) -> usize {
        self.rows.iter().map(Vec::len).sum()
    }
}

/// Positive work per stride at each joint of each leg, in J, from the joints' power
/// traces: `hip 12.3 / 4.5` (first leg / second leg; `-` for a leg without the trace).
fn work_note(s: &Solution, powers: &[(&str, Vec<Trace>)]) -> String {
    let joules = s.units.torque_nm();
    powers
        .iter()
        .map(|(j, traces)| {
            let w: Vec<String> = (0..s.legs.len())
                .map(|k| {
                    traces.iter().find(|t| t.leg == k).map_or("-".into(), |p| {
                        format!(
                            "{:.1}",
                            integral(p, s.summary.stride_time, |v| v.max(0.0)) * joules
                        )
                    })
                })
                .collect();
            format!("{j} {}", w.join(" / "))
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The lowest swing clearance of each leg between the nodes, from the file's summary
/// (`gaitopt verify`'s fine integration when the solve recorded it).
fn clearance_note(s: &Solution) -> String {
    let legs: Vec<String> = s
        .legs
        .iter()
        .filter_map(|l| {
            let c = s.summary.swing_clearance.get(l)?;
            Some(format!(
                "{} {:.3} mm ({} in {})",
                l, c.lowest_mm, c.lowest_point, c.lowest_phase
            ))
        })
        .collect();
    if legs.is_empty() {
        "Heights of the sampled points; the file records no swing clearance.".into()
    } else {
        format!(
            "Heights of the sampled points. Lowest swing clearance between the nodes (fine integration): {}.",
            legs.join(", ")
        )
    }
}

impl Figure for KineticsFigure {
    fn name(&self) -> &str {
        &self.name
    }

    fn size(&self) -> (u32, u32) {
        let rows = self.rows.len().max(1) as u32;
        let notes = (self.notes.len() as u32 + 1) * NOTE_ROW + 20;
        (
            COLS as u32 * PANEL_W + LEGEND_W,
            TITLE_H + rows * PANEL_H + notes,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let (w, _) = self.size();
        let (title, rest) = root.split_vertically(TITLE_H);
        title.draw(&Text::new(self.title.clone(), (15, 15), title_font()))?;
        let (body, foot) = rest.split_vertically(self.rows.len().max(1) as u32 * PANEL_H);
        let (plots, legend) = body.split_horizontally(w - LEGEND_W);
        let cells = plots.split_evenly((self.rows.len().max(1), COLS));
        for (r, row) in self.rows.iter().enumerate() {
            for (c, p) in row.iter().enumerate() {
                self.draw_panel(&cells[r * COLS + c], p)?;
            }
        }
        let mut entries = vec![Entry::heading("legs (shaded: stance)")];
        for (k, leg) in self.legs.iter().enumerate() {
            let (colour, dash) = leg_style(k);
            entries.push(Entry::line(colour, dash, leg_label(leg)));
        }
        draw_legend(&legend, 20, &entries)?;
        note(&foot, (15, 10), &self.notes)?;
        Ok(())
    }
}

impl KineticsFigure {
    fn draw_panel<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, p: &Panel) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let values = p.traces.iter().flat_map(|t| t.points.iter().map(|q| q.1));
        let (y0, y1) =
            p.y.unwrap_or_else(|| range(values.chain([0.0]), 0.06, false));
        let mut c = chart(
            area,
            &Axes {
                caption: p.caption.clone(),
                x_desc: X_DESC.into(),
                y_desc: p.y_desc.clone(),
                x: (0.0, 100.0),
                y: (y0, y1),
                right: p.right.clone(),
            },
        )?;
        for (k, intervals) in self.stance.iter().enumerate() {
            let (colour, _) = leg_style(k);
            c.draw_series(intervals.iter().map(|&(a, b)| {
                Rectangle::new([(a, y0), (b.min(100.0), y1)], colour.mix(0.09).filled())
            }))?;
        }
        zero_line(&mut c, (0.0, 100.0))?;
        for t in &p.traces {
            let (colour, dash) = leg_style(t.leg);
            line(&mut c, t.points.clone(), colour, 2, dash)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
