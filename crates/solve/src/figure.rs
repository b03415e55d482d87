//! Figures drawn straight from a solution file, as SVG: stick figures over one stride and
//! the joint angles (Fig. 2 of the paper).

use serde_json::Value;
use std::fmt::Write;

const LEG_COLOURS: [&str; 2] = ["#222222", "#1f5fbf"];

fn series(doc: &Value, key: &str) -> Vec<[f64; 4]> {
    doc["samples"]["points"][key]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|p| {
                    let v: Vec<f64> = p
                        .as_array()
                        .map(|r| r.iter().filter_map(Value::as_f64).collect())
                        .unwrap_or_default();
                    [
                        v.first().copied().unwrap_or(0.0),
                        v.get(1).copied().unwrap_or(0.0),
                        0.0,
                        0.0,
                    ]
                })
                .collect()
        })
        .unwrap_or_default()
}

/// Stick figures (top) and joint angles in degrees over the stride (bottom).
pub fn gait_svg(doc: &Value) -> Result<String, String> {
    let legs: Vec<String> = doc["legs"]
        .as_array()
        .ok_or("no legs")?
        .iter()
        .filter_map(|v| v.as_str().map(str::to_string))
        .collect();
    let t: Vec<f64> = doc["samples"]["t"]
        .as_array()
        .ok_or("no samples")?
        .iter()
        .filter_map(Value::as_f64)
        .collect();
    let q: Vec<Vec<f64>> = doc["samples"]["q"]
        .as_array()
        .ok_or("no q")?
        .iter()
        .map(|r| {
            r.as_array()
                .map(|a| a.iter().filter_map(Value::as_f64).collect())
                .unwrap_or_default()
        })
        .collect();
    let names: Vec<String> = doc["coordinates"]
        .as_array()
        .ok_or("no coordinates")?
        .iter()
        .filter_map(|v| v.as_str().map(str::to_string))
        .collect();
    if t.len() < 2 {
        return Err("fewer than two samples".into());
    }
    let period = t[t.len() - 1];
    let (w, h_top, h_bot, pad) = (1000.0, 330.0, 300.0, 50.0);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{}" font-family="sans-serif" font-size="13">"#,
        h_top + h_bot + 20.0
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let stride = doc["summary"]["stride_length"].as_f64().unwrap_or(1.0);
    let title = format!(
        "gait over one stride: period {:.3}, human cost rate {:.4}, prosthesis cost rate {:.4} (non-dimensional)",
        period,
        doc["summary"]["human_cost_rate"].as_f64().unwrap_or(f64::NAN),
        doc["summary"]["prosthesis_cost_rate"].as_f64().unwrap_or(f64::NAN)
    );
    let _ = writeln!(s, r#"<text x="{pad}" y="22">{title}</text>"#);
    // stick figures: 10 frames evenly spaced in time, drawn at their true x
    let xmin = -0.6;
    let xmax = stride + 0.6;
    let scale = ((w - 2.0 * pad) / (xmax - xmin)).min((h_top - 60.0) / 1.8);
    let ground = h_top - 20.0;
    let px = |x: f64| pad + (x - xmin) * scale;
    let py = |y: f64| ground - y * scale;
    let _ = writeln!(
        s,
        r##"<line x1="{pad}" y1="{ground}" x2="{}" y2="{ground}" stroke="#888"/>"##,
        w - pad
    );
    let hip = series(doc, "hip");
    let head = series(doc, "head");
    for k in 0..10 {
        let target = period * k as f64 / 10.0;
        let i = t.iter().position(|&ti| ti >= target).unwrap_or(0);
        let line = |s: &mut String, a: [f64; 4], b: [f64; 4], c: &str| {
            let _ = writeln!(
                s,
                r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{c}" stroke-width="2"/>"#,
                px(a[0]),
                py(a[1]),
                px(b[0]),
                py(b[1])
            );
        };
        if let (Some(&hp), Some(&hd)) = (hip.get(i), head.get(i)) {
            line(&mut s, hp, hd, "#555555");
        }
        for (li, leg) in legs.iter().enumerate() {
            let c = LEG_COLOURS[li % 2];
            let pts: Vec<[f64; 4]> = ["knee", "ankle", "heel", "toe"]
                .iter()
                .filter_map(|p| series(doc, &format!("{p}_{leg}")).get(i).copied())
                .collect();
            if let (Some(&hp), 4) = (hip.get(i), pts.len()) {
                line(&mut s, hp, pts[0], c);
                line(&mut s, pts[0], pts[1], c);
                line(&mut s, pts[1], pts[2], c);
                line(&mut s, pts[2], pts[3], c);
                line(&mut s, pts[3], pts[1], c);
            }
        }
    }
    // joint angles
    let top = h_top + 10.0;
    let (x0, x1, y0, y1) = (pad + 40.0, w - 200.0, top + 20.0, top + h_bot - 40.0);
    let (amin, amax) = (-120.0, 120.0);
    let ax = |tt: f64| x0 + (x1 - x0) * tt / period;
    let ay = |deg: f64| y1 - (y1 - y0) * (deg - amin) / (amax - amin);
    let _ = writeln!(
        s,
        r##"<rect x="{x0}" y="{y0}" width="{}" height="{}" fill="none" stroke="#888"/>"##,
        x1 - x0,
        y1 - y0
    );
    for deg in [-90.0, -45.0, 0.0, 45.0, 90.0] {
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{:.1}" text-anchor="end">{deg}</text>"#,
            x0 - 5.0,
            ay(deg) + 4.0
        );
        let _ = writeln!(
            s,
            r##"<line x1="{x0}" y1="{:.1}" x2="{x1}" y2="{:.1}" stroke="#eee"/>"##,
            ay(deg),
            ay(deg)
        );
    }
    for pct in [0, 25, 50, 75, 100] {
        let xx = x0 + (x1 - x0) * f64::from(pct) / 100.0;
        let _ = writeln!(
            s,
            r#"<text x="{xx:.1}" y="{}" text-anchor="middle">{pct}</text>"#,
            y1 + 16.0
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">stride (%)</text>"#,
        0.5 * (x0 + x1),
        y1 + 34.0
    );
    let _ = writeln!(
        s,
        r#"<text x="14" y="{}" transform="rotate(-90 14 {})">joint angle (deg)</text>"#,
        0.5 * (y0 + y1),
        0.5 * (y0 + y1)
    );
    let dashes = ["", "6,3", "2,2"];
    let mut legend_y = y0 + 10.0;
    for (li, leg) in legs.iter().enumerate() {
        for (ji, joint) in ["hip", "knee", "ankle"].iter().enumerate() {
            let name = format!("{joint}_{leg}");
            let Some(c) = names.iter().position(|n| *n == name) else {
                continue;
            };
            let pts: Vec<String> = t
                .iter()
                .zip(&q)
                .filter_map(|(tt, row)| {
                    row.get(c)
                        .map(|v| format!("{:.1},{:.1}", ax(*tt), ay(v.to_degrees())))
                })
                .collect();
            let colour = LEG_COLOURS[li % 2];
            let _ = writeln!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="1.5" stroke-dasharray="{}"/>"#,
                pts.join(" "),
                dashes[ji]
            );
            let _ = writeln!(
                s,
                r#"<line x1="{}" y1="{legend_y}" x2="{}" y2="{legend_y}" stroke="{colour}" stroke-width="1.5" stroke-dasharray="{}"/><text x="{}" y="{}">{name}</text>"#,
                x1 + 15.0,
                x1 + 45.0,
                dashes[ji],
                x1 + 52.0,
                legend_y + 4.0
            );
            legend_y += 18.0;
        }
    }
    let _ = writeln!(s, "</svg>");
    Ok(s)
}
