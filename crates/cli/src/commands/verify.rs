//! `gaitopt verify solution.json`: independent re-integration and constraint check.

use clap::Args as ClapArgs;
use gaitopt_solve::verify::{verify, Tolerances};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `gaitopt verify`.
#[derive(Debug, ClapArgs)]
pub struct Args {
    /// A solution.json written by `gaitopt solve` (or a folder holding one).
    pub solution: PathBuf,
    /// Fine integrator sub-steps as a multiple of the solve's.
    #[arg(long, default_value_t = Tolerances::default().refine)]
    pub refine: usize,
    /// Largest allowed end-of-segment state drift.
    #[arg(long, default_value_t = Tolerances::default().state_drift)]
    pub state_tol: f64,
    /// Largest allowed constraint violation.
    #[arg(long, default_value_t = Tolerances::default().constraint)]
    pub constraint_tol: f64,
    /// Largest allowed relative cost difference.
    #[arg(long, default_value_t = Tolerances::default().cost)]
    pub cost_tol: f64,
    /// Largest allowed drift of stance contact points.
    #[arg(long, default_value_t = Tolerances::default().contact_drift)]
    pub contact_tol: f64,
    /// Deepest allowed penetration of a swing heel or toe below the clearance, mm.
    #[arg(long, default_value_t = 1e3 * Tolerances::default().penetration_m)]
    pub penetration_tol_mm: f64,
}

/// Runs the command.
pub fn exec(args: Args) -> anyhow::Result<ExitCode> {
    let tol = Tolerances {
        refine: args.refine.max(1),
        state_drift: args.state_tol,
        constraint: args.constraint_tol,
        cost: args.cost_tol,
        contact_drift: args.contact_tol,
        penetration_m: 1e-3 * args.penetration_tol_mm,
    };
    let path = crate::files::solution(&args.solution)?;
    let r = verify(&path, tol).map_err(anyhow::Error::msg)?;
    crate::say!(
        "verify {} (fine integrator: {}x sub-steps)",
        path.display(),
        tol.refine
    );
    crate::say!(
        "  state drift (fine vs nodes)   {:.3e}  (tol {:.1e})",
        r.state_drift,
        tol.state_drift
    );
    crate::say!(
        "  stance contact drift          {:.3e}  (tol {:.1e})",
        r.contact_drift,
        tol.contact_drift
    );
    crate::say!(
        "  constraint violation          {:.3e}  ({}; tol {:.1e})",
        r.constraint.0,
        r.constraint.1,
        tol.constraint
    );
    for (k, v) in &r.by_kind {
        crate::say!("    {k:<26} {v:.3e}");
    }
    for f in &r.clearance {
        let mm = |v: f64| 1e3 * v * r.length_m;
        crate::say!(
            "  swing clearance, {:<12} lowest {:+.2} mm ({} in {}; tol -{:.1} mm), mid-swing toe {}",
            format!("{} foot", f.leg),
            mm(f.lowest),
            f.lowest_at.0,
            f.lowest_at.1,
            1e3 * tol.penetration_m,
            f.mid_swing_toe
                .map_or("-".to_string(), |v| format!("{:.1} mm", mm(v)))
        );
    }
    match r.range_of_motion.first() {
        None => crate::say!("  range of motion between nodes within every bound"),
        Some(e) => crate::say!(
            "  range of motion between nodes {:.2} deg past the {} bound ({} in {}; reported, \
             not checked: the problem bounds the nodes){}",
            e.beyond.to_degrees(),
            e.bound,
            e.coordinate,
            e.phase,
            match r.range_of_motion.len() {
                1 => String::new(),
                n => format!(", and {} more joint(s)", n - 1),
            }
        ),
    }
    for d in &r.drive {
        crate::say!(
            "  drive limit, {:<17} largest {:.1}% of it on the fine integration ({}; reported, \
             not checked: the problem imposes it at its samples)",
            d.limit,
            100.0 * d.fraction,
            d.phase
        );
    }
    if let Some(m) = &r.impedance {
        crate::say!(
            "  impedance law between nodes   RMS {:.2} N m, largest {:.2} N m in {}; away from the \
             phase switches RMS {:.2} N m, largest {:.2} N m (the continuous law at the fine \
             states minus the applied torque, which ramps into the next phase's law over the \
             last segment before a switch; reported, not checked: the problem holds the law at \
             the nodes)",
            m.rms_nm,
            m.max_nm,
            m.phase,
            m.away_rms_nm,
            m.away_max_nm
        );
    }
    crate::say!(
        "  human cost rate               stored {:.6}  recomputed {:.6}",
        r.human.0,
        r.human.1
    );
    crate::say!(
        "  prosthesis cost rate          stored {:.6}  recomputed {:.6}",
        r.prosthesis.0,
        r.prosthesis.1
    );
    if r.passed {
        crate::say!("PASSED");
        Ok(ExitCode::SUCCESS)
    } else {
        for f in &r.failures {
            println!("FAILED: {f}");
        }
        Ok(crate::exit::code(crate::exit::VERIFY_FAILED))
    }
}
