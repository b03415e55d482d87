//! An animated SVG of the walk (Video V1): two strides at real-time speed, looping.
//!
//! Every body segment is one `<line>` whose endpoints are animated with SMIL
//! `<animate attributeName="x1" values="..." dur="..." repeatCount="indefinite"/>`;
//! the frames are evenly spaced in time (`FPS` per real second, the stride period being
//! `stride_time x sqrt(l/g)`), interpolated linearly by the viewer. The second stride is
//! the first shifted forward by the stride length (the gait is periodic). The view is
//! fixed; the ground has a tick every 0.5 m. Prosthetic leg blue, biological legs grey,
//! trunk black. Browsers play it; a static viewer shows the first frame.

use crate::markup::escape;
use crate::solution::{fmt_num, is_prosthetic_leg, Solution};
use std::fmt::Write;

/// Frames per real second.
pub const FPS: f64 = 30.0;
/// Strides shown per loop.
pub const STRIDES: usize = 2;

const WIDTH: f64 = 960.0;
const PAD: f64 = 30.0;
const TOP: f64 = 80.0;
/// Head radius (leg lengths).
const HEAD_R: f64 = 0.055;

/// One animated segment: colour, width, endpoint names.
struct Segment {
    colour: &'static str,
    width: f64,
    a: String,
    b: String,
}

/// The segments drawn, back to front: each leg's thigh, shank and foot (the second leg
/// first), then the trunk; a segment whose points the solution lacks is left out.
fn segments(s: &Solution) -> Vec<Segment> {
    let mut v = Vec::new();
    // the second leg first, so that the first leg is drawn in front
    for (k, leg) in s.legs.iter().enumerate().rev() {
        let colour = if is_prosthetic_leg(leg) {
            "#1f5fbf"
        } else if k == 0 {
            "#6e6e6e"
        } else {
            "#a8a8a8"
        };
        let p = |n: &str| format!("{n}_{leg}");
        for (a, b) in [
            ("hip".to_string(), p("knee")),
            (p("knee"), p("ankle")),
            (p("ankle"), p("heel")),
            (p("heel"), p("toe")),
            (p("toe"), p("ankle")),
        ] {
            if s.samples.points.contains_key(&a) && s.samples.points.contains_key(&b) {
                v.push(Segment {
                    colour,
                    width: 4.0,
                    a,
                    b,
                });
            }
        }
    }
    if s.samples.points.contains_key("hip") && s.samples.points.contains_key("head") {
        v.push(Segment {
            colour: "#111111",
            width: 5.0,
            a: "hip".into(),
            b: "head".into(),
        });
    }
    v
}

/// The animated SVG of a solution; `title` defaults to the solution's description.
pub fn animated_svg(s: &Solution, title: Option<&str>) -> String {
    let period = s.summary.stride_time;
    let real = period * s.units.time_s() * STRIDES as f64;
    let segs = segments(s);
    let frames = Frames::sample(s, &segs, ((real * FPS).ceil() as usize).max(2) + 1);
    let view = View::fitting(&frames);
    let title = title.map(String::from).unwrap_or_else(|| s.label());
    let dur = format!("{real:.4}s");
    let mut o = String::new();
    write_header(&mut o, s, &title, &view, real);
    write_ground(&mut o, &view, s.units.length_m);
    write_segments(&mut o, &segs, &frames.positions, &view, &dur);
    write_head(&mut o, &frames.heads, &view, &dur);
    let _ = writeln!(o, "</svg>");
    o
}

/// A segment's endpoints `(a, b)` in one frame (leg lengths).
type Endpoints = ([f64; 2], [f64; 2]);

/// The frames of the loop, evenly spaced in time over [`STRIDES`] strides.
struct Frames {
    /// `positions[f][segment]`: the segment's endpoints in frame `f`.
    positions: Vec<Vec<Endpoints>>,
    /// The head's centre per frame (empty without a hip and a head).
    heads: Vec<[f64; 2]>,
}

impl Frames {
    /// Samples `count` frames of solution `s`; the second stride is the first shifted
    /// forward by the stride length.
    fn sample(s: &Solution, segs: &[Segment], count: usize) -> Frames {
        let period = s.summary.stride_time;
        let t0 = s.samples.t[0];
        let has_head =
            s.samples.points.contains_key("hip") && s.samples.points.contains_key("head");
        let mut positions = Vec::with_capacity(count);
        let mut heads = Vec::new();
        for f in 0..count {
            let tau = STRIDES as f64 * period * f as f64 / (count - 1) as f64;
            let k = ((tau / period).floor() as usize).min(STRIDES - 1);
            let t = t0 + tau - k as f64 * period;
            let dx = k as f64 * s.summary.stride_length;
            let at = |n: &str| {
                s.point_at(n, t)
                    .map(|p| [p[0] + dx, p[1]])
                    .unwrap_or([0.0, 0.0])
            };
            positions.push(segs.iter().map(|g| (at(&g.a), at(&g.b))).collect());
            if has_head {
                heads.push(head_centre(at("hip"), at("head")));
            }
        }
        Frames { positions, heads }
    }
}

/// The head's centre: one head radius beyond the `head` point, away from the hip.
fn head_centre(h: [f64; 2], d: [f64; 2]) -> [f64; 2] {
    let len = ((d[0] - h[0]).powi(2) + (d[1] - h[1]).powi(2))
        .sqrt()
        .max(1e-9);
    [
        d[0] + HEAD_R * (d[0] - h[0]) / len,
        d[1] + HEAD_R * (d[1] - h[1]) / len,
    ]
}

/// The fixed view: the ground range `x0 ..= x1` (leg lengths) that every frame fits in,
/// and the pixels per leg length.
struct View {
    x0: f64,
    x1: f64,
    scale: f64,
    /// Picture height, px.
    height: f64,
    /// The ground line's `y`, px.
    ground: f64,
}

impl View {
    /// The view of every segment endpoint and the top of the head in every frame, with
    /// a margin.
    fn fitting(frames: &Frames) -> View {
        let all = frames
            .positions
            .iter()
            .flatten()
            .flat_map(|(a, b)| [*a, *b])
            .chain(frames.heads.iter().map(|c| [c[0], c[1] + HEAD_R]));
        let (mut x0, mut x1, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64);
        for p in all {
            x0 = x0.min(p[0]);
            x1 = x1.max(p[0]);
            y1 = y1.max(p[1]);
        }
        let (x0, x1) = (x0 - 0.15, x1 + 0.15);
        let scale = (WIDTH - 2.0 * PAD) / (x1 - x0);
        let height = TOP + (y1 + 0.1) * scale + 50.0;
        View {
            x0,
            x1,
            scale,
            height,
            ground: height - 40.0,
        }
    }

    /// Ground `x` (leg lengths) to pixels.
    fn px(&self, x: f64) -> f64 {
        PAD + (x - self.x0) * self.scale
    }

    /// Height `y` (leg lengths) to pixels.
    fn py(&self, y: f64) -> f64 {
        self.ground - y * self.scale
    }
}

/// The `<svg>` element, the title, the caption lines and the white background.
fn write_header(o: &mut String, s: &Solution, title: &str, view: &View, real: f64) {
    let height = view.height;
    let period = s.summary.stride_time;
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH:.0}" height="{height:.0}" viewBox="0 0 {WIDTH:.0} {height:.0}" font-family="sans-serif" font-size="15">"#
    );
    let _ = writeln!(o, "<title>{}</title>", escape(title));
    let _ = writeln!(o, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        o,
        r#"<text x="{PAD}" y="26" font-size="18">{}</text>"#,
        escape(title)
    );
    let _ = writeln!(
        o,
        r##"<text x="{PAD}" y="48" fill="#555">{STRIDES} strides in real time: stride period {} ({:.3} s), speed {:.2} m/s, looping every {:.3} s</text>"##,
        fmt_num(period),
        period * s.units.time_s(),
        s.summary.speed * s.units.speed_m_s(),
        real
    );
    let _ = writeln!(
        o,
        r##"<text x="{PAD}" y="68" fill="#555">blue: prosthetic leg; grey: biological legs; black: trunk and head</text>"##
    );
}

/// The ground line with a labelled tick every 0.5 m (`length_m`: the leg length, m).
fn write_ground(o: &mut String, view: &View, length_m: f64) {
    let ground = view.ground;
    let _ = writeln!(
        o,
        r##"<line x1="{PAD}" y1="{ground:.1}" x2="{:.1}" y2="{ground:.1}" stroke="#888" stroke-width="1.5"/>"##,
        WIDTH - PAD
    );
    let step = 0.5 / length_m;
    let mut k = (view.x0 / step).ceil() as i64;
    while (k as f64) * step <= view.x1 {
        let x = view.px(k as f64 * step);
        let _ = writeln!(
            o,
            r##"<line x1="{x:.1}" y1="{ground:.1}" x2="{x:.1}" y2="{:.1}" stroke="#888"/><text x="{x:.1}" y="{:.1}" text-anchor="middle" fill="#666" font-size="12">{} m</text>"##,
            ground + 6.0,
            ground + 20.0,
            fmt_num(k as f64 * 0.5)
        );
        k += 1;
    }
}

/// One `<line>` per segment at its first-frame position, its four endpoint coordinates
/// animated over the frames.
fn write_segments(
    o: &mut String,
    segs: &[Segment],
    positions: &[Vec<Endpoints>],
    view: &View,
    dur: &str,
) {
    for (j, g) in segs.iter().enumerate() {
        let (a0, b0) = positions[0][j];
        let _ = writeln!(
            o,
            r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{}" stroke-width="{}" stroke-linecap="round">"#,
            view.px(a0[0]),
            view.py(a0[1]),
            view.px(b0[0]),
            view.py(b0[1]),
            g.colour,
            g.width
        );
        // (attribute, endpoint a or b, ground x or height y)
        for (attr, end, axis) in [("x1", 0, 0), ("y1", 0, 1), ("x2", 1, 0), ("y2", 1, 1)] {
            let values = positions.iter().map(|f| {
                let p = if end == 0 { f[j].0 } else { f[j].1 };
                if axis == 0 {
                    view.px(p[0])
                } else {
                    view.py(p[1])
                }
            });
            write_animate(o, attr, dur, values);
        }
        let _ = writeln!(o, "</line>");
    }
}

/// The head: a circle at its first-frame centre, `cx` and `cy` animated (nothing
/// without head positions).
fn write_head(o: &mut String, heads: &[[f64; 2]], view: &View, dur: &str) {
    let Some(first) = heads.first() else {
        return;
    };
    let _ = writeln!(
        o,
        r##"<circle cx="{:.1}" cy="{:.1}" r="{:.1}" fill="white" stroke="#111111" stroke-width="4">"##,
        view.px(first[0]),
        view.py(first[1]),
        HEAD_R * view.scale
    );
    write_animate(o, "cx", dur, heads.iter().map(|c| view.px(c[0])));
    write_animate(o, "cy", dur, heads.iter().map(|c| view.py(c[1])));
    let _ = writeln!(o, "</circle>");
}

/// An `<animate>` of attribute `attr` through `values` (px, one decimal), looping every
/// `dur`.
fn write_animate(o: &mut String, attr: &str, dur: &str, values: impl Iterator<Item = f64>) {
    let values: Vec<String> = values.map(|v| format!("{v:.1}")).collect();
    let _ = writeln!(
        o,
        r#"  <animate attributeName="{attr}" dur="{dur}" repeatCount="indefinite" values="{}"/>"#,
        values.join(";")
    );
}
