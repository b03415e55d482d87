//! A plain-text report of a solution's derived numbers: costs in non-dimensional units and
//! W/kg, muscle and ankle-muscle shares, prosthesis torque, power and work, and for a
//! non-amputee gait the muscle-replacement cost.

use crate::keys::{cost_model_label, human_cost_is_energy};
use crate::solution::{fmt_num, Solution};
use std::fmt::Write;

/// A share as a percentage with one decimal, without a negative zero.
fn pct(share: f64) -> String {
    let s = format!("{:.1}", 100.0 * share);
    if s == "-0.0" {
        "0.0".into()
    } else {
        s
    }
}

/// The report of one solution.
pub fn text(s: &Solution) -> String {
    let u = s.units;
    let wkg = u.power_w_per_kg();
    let sm = &s.summary;
    let mut o = String::new();
    let _ = writeln!(o, "{}", s.path.display());
    let _ = writeln!(
        o,
        "  {}; {} human cost; {}",
        s.label(),
        cost_model_label(&s.cost_model()),
        if s.status.converged {
            "converged".to_string()
        } else {
            format!("NOT converged ({})", s.status.solver_status)
        }
    );
    let _ = writeln!(
        o,
        "  stride time {} ({:.3} s), stride length {} ({:.3} m), speed {} ({:.3} m/s)",
        fmt_num(sm.stride_time),
        sm.stride_time * u.time_s(),
        fmt_num(sm.stride_length),
        sm.stride_length * u.length_m,
        fmt_num(sm.speed),
        sm.speed * u.speed_m_s()
    );
    let _ = writeln!(o, "  {:<24}{:>12}{:>12}", "cost rate", "non-dim", "W/kg");
    for (name, v) in [
        ("human", sm.human_cost_rate),
        ("prosthesis", sm.prosthesis_cost_rate),
        ("total (weighted)", sm.total_cost_rate),
    ] {
        let _ = writeln!(o, "  {name:<24}{v:>12.5}{:>12.3}", v * wkg);
    }
    let model = s.cost_model();
    let _ = writeln!(
        o,
        "  (W/kg = non-dim x g^1.5 l^0.5 = {wkg:.2}; {})",
        match (human_cost_is_energy(&model), model == "work") {
            (true, true) => "both costs are energy rates",
            (true, false) =>
                "the human cost is an energy rate; the prosthesis cost (torque squared) is not, its W/kg only scales it",
            _ => "neither cost is an energy rate; W/kg only scales them",
        }
    );
    if !sm.duty_factor.is_empty() {
        let d: Vec<String> = s
            .legs
            .iter()
            .filter_map(|l| sm.duty_factor.get(l).map(|v| format!("{l} {v:.3}")))
            .collect();
        let _ = writeln!(o, "  duty factor: {}", d.join(", "));
    }
    for l in &s.legs {
        if let Some(c) = sm.swing_clearance.get(l) {
            let mid = c
                .mid_swing_toe_mm
                .map_or("-".to_string(), |v| format!("{v:.1} mm"));
            let _ = writeln!(
                o,
                "  swing clearance, {l} foot: lowest {:+.2} mm ({} in {}), mid-swing toe {mid}",
                c.lowest_mm, c.lowest_point, c.lowest_phase
            );
        }
    }
    if !sm.muscle_cost_share.is_empty() {
        let mut shares: Vec<(&String, &f64)> = sm.muscle_cost_share.iter().collect();
        shares.sort_by(|a, b| b.1.total_cmp(a.1));
        let _ = writeln!(o, "  muscle cost shares:");
        for (m, v) in shares {
            let _ = writeln!(o, "    {m:<24}{:>7}%", pct(*v));
        }
    }
    if !sm.ankle_muscle_cost_share.is_empty() {
        let a: Vec<String> = s
            .legs
            .iter()
            .filter_map(|l| {
                sm.ankle_muscle_cost_share
                    .get(l)
                    .map(|v| format!("{l} {}%", pct(*v)))
            })
            .collect();
        let _ = writeln!(
            o,
            "  share of muscles crossing each ankle: {}",
            a.join(", ")
        );
    }
    if s.is_amputee() {
        let p = &sm.prosthesis;
        let _ = writeln!(
            o,
            "  prosthesis: peak torque {} ({:.1} N m), peak power {} ({:.1} W), work +{} / -{} / net {} ({:.2} / {:.2} / {:.2} J per stride)",
            fmt_num(p.peak_torque),
            p.peak_torque * u.torque_nm(),
            fmt_num(p.peak_power),
            p.peak_power * u.power_w(),
            fmt_num(p.positive_work),
            fmt_num(p.negative_work),
            fmt_num(p.net_work),
            p.positive_work * u.energy_j(),
            p.negative_work * u.energy_j(),
            p.net_work * u.energy_j()
        );
        if let Some(imp) = &sm.impedance {
            let _ = writeln!(
                o,
                "  impedance law (optimised), tau = -K (theta - theta0) - B thetadot; the continuous law \
                 against the applied torque: RMS {:.2} N m, largest {:.2} N m; away from the phase \
                 switches RMS {:.2} N m, largest {:.2} N m",
                imp.between_nodes_rms_nm,
                imp.between_nodes_max_nm,
                imp.away_from_switches_rms_nm,
                imp.away_from_switches_max_nm
            );
            for ph in &imp.phases {
                let _ = writeln!(
                    o,
                    "    {:<14} ({}) K {:>8.1} N m/rad  theta0 {:>7}  B {:>7.2} N m s/rad",
                    ph.name,
                    ph.solution_phases.join(" "),
                    ph.stiffness_nm_per_rad,
                    ph.equilibrium_deg
                        .map_or("-".to_string(), |d| format!("{d:.1} deg")),
                    ph.damping_nm_s_per_rad
                );
            }
        }
    } else if let (Some(share), Some(c)) = (s.first_ankle_share(), s.replacement_cost()) {
        let leg = s.legs.first().map(String::as_str).unwrap_or("first");
        let _ = writeln!(
            o,
            "  muscle replacement (muscles crossing the {leg} ankle cost-free): {:.5} = {:.5} x (1 - {:.4}), {:.3} W/kg, a {:.1}% reduction",
            c,
            sm.human_cost_rate,
            share,
            c * wkg,
            100.0 * share
        );
    }
    o
}
