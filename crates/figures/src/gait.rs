//! Fig. 2: stick figures over one stride (A) and joint angles (B) for one or several
//! solutions (the paper: amputee asymmetric and symmetric at lambda = 0.95, non-amputee).

use crate::canvas::{DrawResult, Figure};
use crate::legend::{
    caption_font, chart, draw_legend, line, note, range, title_font, Axes, Chart, Dash, Entry, BIO,
    OTHER_LEG, PROS,
};
use crate::solution::{fmt_num, is_prosthetic_leg, Solution};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Number of stick figures drawn per stride.
const FRAMES: usize = 10;
/// Extra horizontal shift between consecutive stick figures (leg lengths), so that they
/// do not overlap; the true forward progress is added on top.
const SPREAD: f64 = 0.55;
/// One stick figure: segment chains `(colour, points)` in drawing order.
type Frame = Vec<(RGBColor, Vec<(f64, f64)>)>;

/// Trunk colour.
const TRUNK: RGBColor = RGBColor(70, 70, 70);
/// The joints drawn in panel B, per leg.
const JOINTS: [&str; 3] = ["hip", "knee", "ankle"];

const WIDTH: u32 = 1400;
const LEGEND_W: u32 = 230;
const TITLE_H: u32 = 50;
/// Strip height besides the drawing: caption and margins.
const STRIP_EXTRA: u32 = 44;
/// Head radius (leg lengths).
const HEAD_R: f64 = 0.055;
const ANGLE_H: u32 = 250;
const NOTE_H: u32 = 60;

/// Stick figures and joint angles of one or more solutions.
#[derive(Clone, Debug)]
pub struct GaitFigure {
    name: String,
    title: String,
    solutions: Vec<(Solution, String)>,
    /// Height of each solution's stick-figure strip, pixels.
    strips: Vec<u32>,
}

/// The note an unconverged solution's title and caption end with (empty when it
/// converged): `" [NOT CONVERGED: <solver status>]"`.
pub fn not_converged_mark(s: &Solution) -> String {
    if s.status.converged {
        String::new()
    } else {
        format!(" [NOT CONVERGED: {}]", s.status.solver_status)
    }
}

impl GaitFigure {
    /// A figure of `solutions`, each with a label (the solution's own description when
    /// `None`). `name` is the file stem. An unconverged solution says so in the title
    /// and in its row's caption ([`not_converged_mark`]).
    pub fn new(name: &str, solutions: Vec<(Solution, Option<String>)>) -> Self {
        let solutions: Vec<(Solution, String)> = solutions
            .into_iter()
            .map(|(s, l)| {
                let label = l.unwrap_or_else(|| s.label());
                (s, label)
            })
            .collect();
        let title = match solutions.as_slice() {
            [(s, label)] => {
                let mut t = format!(
                    "Gait over one stride: {label}; period {} ({:.3} s), human cost rate {}",
                    fmt_num(s.summary.stride_time),
                    s.summary.stride_time * s.units.time_s(),
                    fmt_num(s.summary.human_cost_rate),
                );
                if s.is_amputee() {
                    t.push_str(&format!(
                        ", prosthesis cost rate {}",
                        fmt_num(s.summary.prosthesis_cost_rate)
                    ));
                }
                t.push_str(&not_converged_mark(s));
                t
            }
            _ => "Fig. 2: optimal gait kinematics (A) and joint angles over one stride (B)".into(),
        };
        let strips = solutions
            .iter()
            .map(|(s, _)| {
                let ((x0, x1), (y0, y1)) = extent(&frames(s));
                let w = f64::from(WIDTH - LEGEND_W - 20);
                let h = w * (y1 - y0) / (x1 - x0);
                (h.round() as u32).clamp(120, 380) + STRIP_EXTRA
            })
            .collect();
        Self {
            name: name.into(),
            title,
            solutions,
            strips,
        }
    }

    /// The figure title.
    pub fn title(&self) -> &str {
        &self.title
    }

    fn n(&self) -> u32 {
        self.solutions.len().max(1) as u32
    }
}

/// Colour of leg `index` named `name`.
pub(crate) fn leg_colour(index: usize, name: &str) -> RGBColor {
    if is_prosthetic_leg(name) {
        PROS
    } else if index == 0 {
        BIO
    } else {
        OTHER_LEG
    }
}

pub(crate) fn leg_label(name: &str) -> String {
    match name {
        "bio" => "biological leg".into(),
        "pros" => "prosthetic leg".into(),
        other => format!("{other} leg"),
    }
}

/// Segment chains of one stick figure: `(colour, points)`, drawn in order (the second
/// leg first, so the first leg is in front).
fn stick(s: &Solution, t: f64, dx: f64) -> Frame {
    let at = |name: &str| s.point_at(name, t).map(|p| (p[0] + dx, p[1]));
    let mut chains = Vec::new();
    for (k, leg) in s.legs.iter().enumerate().rev() {
        let names = [
            "hip".to_string(),
            format!("knee_{leg}"),
            format!("ankle_{leg}"),
            format!("heel_{leg}"),
            format!("toe_{leg}"),
            format!("ankle_{leg}"),
        ];
        let pts: Option<Vec<(f64, f64)>> = names.iter().map(|n| at(n)).collect();
        if let Some(pts) = pts {
            chains.push((leg_colour(k, leg), pts));
        }
    }
    if let (Some(h), Some(d)) = (at("hip"), at("head")) {
        chains.push((TRUNK, vec![h, d]));
    }
    chains
}

/// x and y ranges of the stick figures (with room for the head and the ground).
fn extent(frames: &[Frame]) -> ((f64, f64), (f64, f64)) {
    let pts = || frames.iter().flatten().flat_map(|(_, pts)| pts.iter());
    let (x0, x1) = range(pts().map(|p| p.0), 0.02, false);
    let (y0, y1) = range(pts().map(|p| p.1).chain([0.0]), 0.0, false);
    ((x0, x1), (y0 - 0.03, y1 + 2.0 * HEAD_R + 0.03))
}

fn frames(s: &Solution) -> Vec<Frame> {
    let t0 = s.samples.t[0];
    (0..FRAMES)
        .map(|k| {
            let t = t0 + s.summary.stride_time * k as f64 / FRAMES as f64;
            stick(s, t, SPREAD * k as f64)
        })
        .collect()
}

impl Figure for GaitFigure {
    fn name(&self) -> &str {
        &self.name
    }

    fn size(&self) -> (u32, u32) {
        let n = self.n();
        (
            WIDTH,
            TITLE_H + self.strips.iter().sum::<u32>() + n * ANGLE_H + NOTE_H,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let n = self.n();
        let (title, rest) = root.split_vertically(TITLE_H);
        title.draw(&Text::new(self.title.clone(), (15, 15), title_font()))?;
        let (main, legend) = rest.split_horizontally(WIDTH - LEGEND_W);
        let (mut strips, rest) = main.split_vertically(self.strips.iter().sum::<u32>());
        let (angles, foot) = rest.split_vertically(n * ANGLE_H);

        // A: stick figures
        for ((s, label), h) in self.solutions.iter().zip(&self.strips) {
            let (strip, below) = strips.split_vertically(*h);
            draw_strip(&strip, s, label)?;
            strips = below;
        }

        // B: joint angles, one row per solution, one column per joint; shared y range
        // per joint
        let cells = angles.split_evenly((n as usize, JOINTS.len()));
        for (j, joint) in JOINTS.iter().enumerate() {
            let all = self.solutions.iter().flat_map(|(s, _)| {
                s.legs.iter().filter_map(move |leg| {
                    s.coordinate(&format!("{joint}_{leg}"))
                        .map(|c| s.samples.q.iter().map(move |r| r[c].to_degrees()))
                })
            });
            let (y0, y1) = range(all.flatten(), 0.08, false);
            for (i, (s, label)) in self.solutions.iter().enumerate() {
                let cell = &cells[i * JOINTS.len() + j];
                draw_angles(cell, s, &format!("{joint} angle: {label}"), joint, (y0, y1))?;
            }
        }

        // legend: one entry per distinct leg
        let mut entries = vec![Entry::heading("legs")];
        let mut seen: Vec<(RGBColor, String)> = Vec::new();
        for (s, _) in &self.solutions {
            for (k, leg) in s.legs.iter().enumerate() {
                let e = (leg_colour(k, leg), leg_label(leg));
                if !seen.contains(&e) {
                    seen.push(e);
                }
            }
        }
        for (c, l) in &seen {
            entries.push(Entry::line(*c, Dash::Solid, l.clone()));
        }
        entries.push(Entry::line(TRUNK, Dash::Solid, "trunk (HAT) and head"));
        draw_legend(&legend, 10, &entries)?;

        note(
            &foot,
            (15, 8),
            &[
                format!(
                    "A: {FRAMES} frames per stride, evenly spaced in time; each frame is shifted a further {SPREAD} leg lengths to the right so they do not overlap. Ground at y = 0."
                ),
                "B: angles in degrees as the model defines them: hip flexion, knee extension and ankle dorsiflexion positive; stride from the first leg's heel strike (phase 1).".into(),
            ],
        )?;
        Ok(())
    }
}

fn draw_strip<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &Solution,
    label: &str,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let caption = format!(
        "A: {label} (period {}, {:.3} s; stride length {}, {:.2} m){}",
        fmt_num(s.summary.stride_time),
        s.summary.stride_time * s.units.time_s(),
        fmt_num(s.summary.stride_length),
        s.summary.stride_length * s.units.length_m,
        not_converged_mark(s)
    );
    let body = area.titled(&caption, caption_font())?;
    let body = body.margin(4, 4, 10, 10);
    let frames = frames(s);
    let ((x0, x1), (y0, y1)) = extent(&frames);
    // equal scales on both axes: widen whichever span is short, keeping the left and
    // bottom edges
    let (w, h) = body.dim_in_pixel();
    let (w, h) = (f64::from(w.max(1)), f64::from(h.max(1)));
    let scale = (w / (x1 - x0)).min(h / (y1 - y0));
    let (x1, y1) = (x0 + w / scale, y0 + h / scale);
    let mut chart: Chart<'_, DB> = ChartBuilder::on(&body).build_cartesian_2d(x0..x1, y0..y1)?;
    line(
        &mut chart,
        vec![(x0, 0.0), (x1, 0.0)],
        RGBColor(160, 160, 160),
        1,
        Dash::Solid,
    )?;
    let r = (HEAD_R * scale).round().max(2.0) as i32;
    let trunk = TRUNK;
    for frame in &frames {
        for (c, pts) in frame {
            line(&mut chart, pts.clone(), *c, 2, Dash::Solid)?;
            if *c == trunk {
                // head: a circle on the end of the trunk, pointing along it
                if let [hip, top] = pts[..] {
                    let len = ((top.0 - hip.0).powi(2) + (top.1 - hip.1).powi(2))
                        .sqrt()
                        .max(1e-9);
                    let centre = (
                        top.0 + HEAD_R * (top.0 - hip.0) / len,
                        top.1 + HEAD_R * (top.1 - hip.1) / len,
                    );
                    chart.draw_series(std::iter::once(Circle::new(
                        centre,
                        r,
                        trunk.stroke_width(2),
                    )))?;
                }
            }
        }
    }
    Ok(())
}

fn draw_angles<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &Solution,
    caption: &str,
    joint: &str,
    (y0, y1): (f64, f64),
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let mut chart = chart(
        area,
        &Axes {
            caption: caption.to_string(),
            x_desc: "stride (%)".into(),
            y_desc: format!("{joint} angle (deg)"),
            x: (0.0, 100.0),
            y: (y0, y1),
            right: None,
        },
    )?;
    for (k, leg) in s.legs.iter().enumerate() {
        let Some(c) = s.coordinate(&format!("{joint}_{leg}")) else {
            continue;
        };
        let pts: Vec<(f64, f64)> = (0..s.samples.t.len())
            .map(|i| (s.stride_percent(i), s.samples.q[i][c].to_degrees()))
            .collect();
        line(&mut chart, pts, leg_colour(k, leg), 2, Dash::Solid)?;
    }
    Ok(())
}
