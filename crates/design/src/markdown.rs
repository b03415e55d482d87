//! The Markdown text of a [`DesignReport`].

use crate::fit::ImpedanceFit;
use crate::mechanics::Mechanics;
use crate::report::{DesignReport, Drive};
use std::fmt::Write;

/// The report as Markdown.
pub fn markdown(r: &DesignReport) -> String {
    let mut o = String::new();
    let lambda = r.lambda.map(|l| format!(", λ = {l}")).unwrap_or_default();
    let _ = writeln!(o, "# Prosthesis drive design: `{}`{lambda}\n", r.solution);
    if !r.converged {
        let _ = writeln!(
            o,
            "> **WARNING: this solution did NOT converge** (`{}`).\n",
            r.solver_status
        );
    }
    for w in &r.warnings {
        let _ = writeln!(o, "- note: {w}");
    }
    if !r.warnings.is_empty() {
        o.push('\n');
    }
    mechanics(&mut o, &r.mechanics);
    drives(&mut o, r);
    fit(&mut o, &r.fit, &r.law);
    comparison(&mut o, r);
    assumptions(&mut o, r);
    o
}

fn comparison(o: &mut String, r: &DesignReport) {
    if r.comparison.is_empty() {
        return;
    }
    let _ = writeln!(o, "## Human cost against other prostheses\n");
    let _ = writeln!(
        o,
        "This solution: human cost rate {:.3} W/kg. A positive difference: this solution costs \
         the human more.\n",
        r.human_cost_rate_w_per_kg
    );
    let _ = writeln!(o, "| solution | prosthesis | λ | human (W/kg) | prosthesis cost rate | this minus it (W/kg) | (%) |");
    let _ = writeln!(o, "| --- | --- | --- | --- | --- | --- | --- |");
    for c in &r.comparison {
        let mut kind = c.kind.clone();
        if let Some(k) = c.stiffness {
            kind = format!("{kind}, K = {k}");
        }
        if c.best_of_kind {
            kind = format!("{kind} (best of its kind)");
        }
        if !c.converged {
            kind = format!("{kind}, NOT CONVERGED");
        }
        let _ = writeln!(
            o,
            "| `{}` | {kind} | {} | {:.3} | {:.4} | {:+.3} | {:+.1} |",
            c.file,
            c.lambda.map_or("-".into(), |l| l.to_string()),
            c.human_w_per_kg,
            c.prosthesis_cost_rate,
            c.human_penalty_w_per_kg,
            c.human_penalty_percent
        );
    }
    o.push('\n');
}

fn mechanics(o: &mut String, m: &Mechanics) {
    let _ = writeln!(o, "## Mechanics of the prosthetic ankle (per stride)\n");
    let _ = writeln!(o, "| quantity | value |\n| --- | --- |");
    let rows = [
        ("stride time", format!("{:.3} s", m.stride_time_s)),
        ("peak torque", format!("{:.1} N m", m.peak_torque_nm)),
        ("RMS torque", format!("{:.1} N m", m.rms_torque_nm)),
        ("peak power", format!("{:.1} W", m.peak_power_w)),
        (
            "mean positive power",
            format!("{:.1} W", m.mean_positive_power_w),
        ),
        (
            "mean negative power",
            format!("{:.1} W", m.mean_negative_power_w),
        ),
        (
            "work",
            format!(
                "+{:.2} / -{:.2} / net {:.2} J",
                m.positive_work_j, m.negative_work_j, m.net_work_j
            ),
        ),
        (
            "joint speed range",
            format!(
                "{:.2} to {:.2} rad/s (fastest in {})",
                m.speed_min_rad_s, m.speed_max_rad_s, m.peak_speed_phase
            ),
        ),
        (
            "angle range",
            format!(
                "{:.3} to {:.3} rad ({:.1}° to {:.1}°)",
                m.angle_min_rad,
                m.angle_max_rad,
                m.angle_min_rad.to_degrees(),
                m.angle_max_rad.to_degrees()
            ),
        ),
        (
            "range of motion",
            format!(
                "{:.4} to {:.4} rad ({:.1}° to {:.1}°), from {}",
                m.bounds.lower_rad,
                m.bounds.upper_rad,
                m.bounds.lower_rad.to_degrees(),
                m.bounds.upper_rad.to_degrees(),
                m.bounds.source
            ),
        ),
    ];
    for (k, v) in rows {
        let _ = writeln!(o, "| {k} | {v} |");
    }
    for s in &m.on_bound {
        let _ = writeln!(
            o,
            "| **on the {} bound** | {:.1}% to {:.1}% of the stride ({}){} |",
            s.bound,
            s.start_percent,
            s.end_percent,
            s.phases.join(", "),
            if s.beyond_rad >= 5e-4 {
                format!(
                    "; up to {:.3} rad ({:.1}°) beyond it between the solver's nodes",
                    s.beyond_rad,
                    s.beyond_rad.to_degrees()
                )
            } else {
                String::new()
            }
        );
    }
    o.push('\n');
}

fn drives(o: &mut String, r: &DesignReport) {
    let b = &r.options.battery;
    let _ = writeln!(
        o,
        "## Drives and batteries ({} steps/day)\n",
        b.steps_per_day
    );
    let _ = writeln!(o, "| drive | ratio N | delivers | peak motor speed | peak / RMS current | peak electrical power | energy per stride (no regen / regen) | battery (no regen) | battery (regen) |");
    let _ = writeln!(o, "| --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for d in std::iter::once(&r.ideal).chain(&r.drives) {
        drive_row(o, d);
    }
    o.push('\n');
    for d in std::iter::once(&r.ideal).chain(&r.drives) {
        let _ = writeln!(o, "- **{}**: {}", d.name, d.verdict);
    }
    o.push('\n');
}

fn drive_row(o: &mut String, d: &Drive) {
    let (ratio, speed, current) = match &d.choice {
        Some(c) => (
            format!("{:.3}", c.sizing.ratio),
            format!("{:.0} rpm", c.sizing.peak_motor_speed_rpm),
            format!(
                "{:.1} / {:.2} A",
                c.sizing.peak_current_a, c.sizing.rms_current_a
            ),
        ),
        None => ("-".into(), "-".into(), "-".into()),
    };
    let _ = writeln!(
        o,
        "| {} | {ratio} | {} | {speed} | {current} | {:.0} W | {:.1} / {:.1} J | {:.1} Wh, {:.3} kg | {:.1} Wh, {:.3} kg |",
        d.name,
        if d.feasible { "yes" } else { "**no**" },
        d.peak_electrical_power_w,
        d.battery.energy_per_stride_j,
        d.battery_regen.energy_per_stride_j,
        d.battery.capacity_wh,
        d.battery.mass_kg,
        d.battery_regen.capacity_wh,
        d.battery_regen.mass_kg
    );
}

fn fit(o: &mut String, f: &ImpedanceFit, law: &str) {
    if law == "optimised" {
        let _ = writeln!(
            o,
            "## Impedance controller (optimised with the gait) `τ = -K (θ - θ0) - B θ̇`\n\n\
             The law's parameters are decision variables of the solve; the law holds at the \
             nodes and the torque is interpolated between them. R² and RMS error: the law at \
             the solution's states against the torque applied.\n"
        );
    } else {
        let _ = writeln!(o, "## Impedance controller fit `τ = -K (θ - θ0) - B θ̇`\n");
    }
    let _ = writeln!(o, "| phase | entered at | solution phases | stride % | K (N m/rad) | θ0 (rad) | θ0 (°) | B (N m s/rad) | R² | RMS error (N m) |");
    let _ = writeln!(
        o,
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    for p in &f.phases {
        let th = |v: Option<f64>, d: usize| v.map_or("-".into(), |x| format!("{x:.d$}"));
        let _ = writeln!(
            o,
            "| {}{} | {} | {} | {:.1}-{:.1} | {:.1} | {} | {} | {:.2} | {:.3} | {:.2} |",
            p.name,
            if p.rank_deficient {
                " (rank-deficient)"
            } else {
                ""
            },
            p.entered_at,
            p.solution_phases.join(" "),
            p.start_percent,
            p.end_percent,
            p.stiffness_nm_per_rad,
            th(p.equilibrium_rad, 4),
            th(p.equilibrium_deg, 1),
            p.damping_nm_s_per_rad,
            p.r_squared,
            p.rms_error_nm
        );
    }
    let _ = writeln!(
        o,
        "| **whole stride** | | | | | | | | {:.3} | {:.2} |\n",
        f.r_squared, f.rms_error_nm
    );
}

fn assumptions(o: &mut String, r: &DesignReport) {
    let op = &r.options;
    let t = &op.transmission;
    let b = &op.battery;
    let _ = writeln!(o, "## Assumptions\n");
    let lines = [
        format!("transmission: {}, efficiency {} both ways; ratios {} to {} (scan step {}, golden-section to {})", t.name, t.efficiency, t.ratio_min, t.ratio_max, t.coarse_step, t.tolerance),
        format!("regenerated electrical power recovered with efficiency {} (assumption)", op.regeneration_efficiency),
        format!("{} steps/day = {} strides/day", b.steps_per_day, b.steps_per_day / 2.0),
        format!("drive electronics efficiency {}, usable share of the capacity {}, pack {} Wh/kg", b.electronics_efficiency, b.usable_fraction, b.pack_wh_per_kg),
        "sources and conventions: docs/design.md".to_string(),
    ];
    for l in lines {
        let _ = writeln!(o, "- {l}");
    }
    for d in &r.drives {
        if let Some(s) = &d.source {
            let _ = writeln!(o, "- {}: {} <{}>", d.name, s.document, s.url);
        }
    }
}
