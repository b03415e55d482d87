//! An animated SVG of the walk (Video V1): two strides at real-time speed, looping.
//!
//! Every body segment is one `<line>` whose endpoints are animated with SMIL
//! `<animate attributeName="x1" values="..." dur="..." repeatCount="indefinite"/>`;
//! the frames are evenly spaced in time (`FPS` per real second, the stride period being
//! `stride_time x sqrt(l/g)`), interpolated linearly by the viewer. The second stride is
//! the first shifted forward by the stride length (the gait is periodic). The view is
//! fixed; the ground has a tick every 0.5 m. Prosthetic leg blue, biological legs grey,
//! trunk black. Browsers play it; a static viewer shows the first frame.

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
    let frames = ((real * FPS).ceil() as usize).max(2) + 1;
    let t0 = s.samples.t[0];
    let segs = segments(s);
    // positions[f][segment] = (a, b)
    let mut positions: Vec<Vec<([f64; 2], [f64; 2])>> = Vec::with_capacity(frames);
    let has_head = s.samples.points.contains_key("hip") && s.samples.points.contains_key("head");
    let mut heads: Vec<[f64; 2]> = Vec::new();
    for f in 0..frames {
        let tau = STRIDES as f64 * period * f as f64 / (frames - 1) as f64;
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
            let (h, d) = (at("hip"), at("head"));
            let len = ((d[0] - h[0]).powi(2) + (d[1] - h[1]).powi(2))
                .sqrt()
                .max(1e-9);
            heads.push([
                d[0] + HEAD_R * (d[0] - h[0]) / len,
                d[1] + HEAD_R * (d[1] - h[1]) / len,
            ]);
        }
    }
    let all = positions
        .iter()
        .flatten()
        .flat_map(|(a, b)| [*a, *b])
        .chain(heads.iter().map(|c| [c[0], c[1] + HEAD_R]));
    let (mut x0, mut x1, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64);
    for p in all {
        x0 = x0.min(p[0]);
        x1 = x1.max(p[0]);
        y1 = y1.max(p[1]);
    }
    let (x0, x1) = (x0 - 0.15, x1 + 0.15);
    let scale = (WIDTH - 2.0 * PAD) / (x1 - x0);
    let height = TOP + (y1 + 0.1) * scale + 50.0;
    let ground = height - 40.0;
    let px = |x: f64| PAD + (x - x0) * scale;
    let py = |y: f64| ground - y * scale;

    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH:.0}" height="{height:.0}" viewBox="0 0 {WIDTH:.0} {height:.0}" font-family="sans-serif" font-size="15">"#
    );
    let title = title.map(String::from).unwrap_or_else(|| s.label());
    let _ = writeln!(o, "<title>{}</title>", xml(&title));
    let _ = writeln!(o, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        o,
        r#"<text x="{PAD}" y="26" font-size="18">{}</text>"#,
        xml(&title)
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
    // ground with ticks every 0.5 m
    let _ = writeln!(
        o,
        r##"<line x1="{PAD}" y1="{ground:.1}" x2="{:.1}" y2="{ground:.1}" stroke="#888" stroke-width="1.5"/>"##,
        WIDTH - PAD
    );
    let step = 0.5 / s.units.length_m;
    let mut k = (x0 / step).ceil() as i64;
    while (k as f64) * step <= x1 {
        let x = px(k as f64 * step);
        let _ = writeln!(
            o,
            r##"<line x1="{x:.1}" y1="{ground:.1}" x2="{x:.1}" y2="{:.1}" stroke="#888"/><text x="{x:.1}" y="{:.1}" text-anchor="middle" fill="#666" font-size="12">{} m</text>"##,
            ground + 6.0,
            ground + 20.0,
            fmt_num(k as f64 * 0.5)
        );
        k += 1;
    }
    let dur = format!("{real:.4}s");
    for (j, g) in segs.iter().enumerate() {
        let (a0, b0) = positions[0][j];
        let _ = writeln!(
            o,
            r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{}" stroke-width="{}" stroke-linecap="round">"#,
            px(a0[0]),
            py(a0[1]),
            px(b0[0]),
            py(b0[1]),
            g.colour,
            g.width
        );
        for (attr, pick) in [("x1", 0usize), ("y1", 1), ("x2", 2), ("y2", 3)] {
            let values: Vec<String> = positions
                .iter()
                .map(|f| {
                    let (a, b) = f[j];
                    let v = match pick {
                        0 => px(a[0]),
                        1 => py(a[1]),
                        2 => px(b[0]),
                        _ => py(b[1]),
                    };
                    format!("{v:.1}")
                })
                .collect();
            let _ = writeln!(
                o,
                r#"  <animate attributeName="{attr}" dur="{dur}" repeatCount="indefinite" values="{}"/>"#,
                values.join(";")
            );
        }
        let _ = writeln!(o, "</line>");
    }
    if let Some(first) = heads.first() {
        let _ = writeln!(
            o,
            r##"<circle cx="{:.1}" cy="{:.1}" r="{:.1}" fill="white" stroke="#111111" stroke-width="4">"##,
            px(first[0]),
            py(first[1]),
            HEAD_R * scale
        );
        for (attr, k) in [("cx", 0usize), ("cy", 1)] {
            let values: Vec<String> = heads
                .iter()
                .map(|c| format!("{:.1}", if k == 0 { px(c[0]) } else { py(c[1]) }))
                .collect();
            let _ = writeln!(
                o,
                r#"  <animate attributeName="{attr}" dur="{dur}" repeatCount="indefinite" values="{}"/>"#,
                values.join(";")
            );
        }
        let _ = writeln!(o, "</circle>");
    }
    let _ = writeln!(o, "</svg>");
    o
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
