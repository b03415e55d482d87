//! Limits on the prosthesis drive (`[prosthesis.limits]`): a joint-speed limit, a power
//! limit, and a catalogued motor's peak torque and torque-speed line through a
//! transmission. The rows are checked for their number, their units (against the motor
//! file, read here on its own), their derivatives against finite differences, and on a
//! coarse solve: a speed limit below the free optimum's peak holds at every node and
//! sub-step boundary.

use gaitopt_solve::{solve, Quiet};
use gaitopt_transcription::guess::{initial_guess, perturb};
use gaitopt_transcription::testing::{check_first_derivatives, PatternCheck};
use gaitopt_transcription::{GaitNlp, RowKind};
use std::path::{Path, PathBuf};

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

const MOTOR: &str = "configs/motors/maxon-ec-4pole-32-hd-48v.toml";

fn config(sets: &[&str]) -> gaitopt_solve::Config {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    gaitopt_solve::load(&repo("configs/paper/amputee.toml"), &sets).unwrap()
}

fn motor_set() -> String {
    format!(
        "prosthesis.limits.motor={:?}",
        repo(MOTOR).to_string_lossy()
    )
}

fn limited(extra: &[&str]) -> gaitopt_solve::Config {
    let motor = motor_set();
    let mut sets = vec![
        "segments=2",
        "substeps=2",
        "prosthesis.limits.speed=8.0",
        "prosthesis.limits.power=150.0",
        motor.as_str(),
        "prosthesis.limits.ratio=100.0",
    ];
    sets.extend_from_slice(extra);
    config(&sets)
}

fn count(nlp: &GaitNlp, kind: RowKind) -> usize {
    nlp.rows().kind.iter().filter(|k| **k == kind).count()
}

#[test]
fn each_limit_has_its_rows_in_the_problems_units() {
    let problem = limited(&[]).problem().unwrap();
    let u = *problem.model.units();
    let nodes = problem.phases.len() * problem.segments;
    // speed and torque-speed rows also at the sub-step boundaries and before collisions
    let impacts = problem
        .phases
        .iter()
        .filter(|p| p.starts_with_impact())
        .count();
    let between = nodes * (problem.substeps - 1) + impacts;
    let z = initial_guess(&problem, &problem.layout());
    let d = problem.drive;
    let nlp = GaitNlp::new(problem, z).unwrap();
    for (kind, n) in [
        (RowKind::DriveSpeed, nodes + between),
        (RowKind::DrivePeak, nodes),
        (RowKind::DriveEnvelope, nodes + between),
        (RowKind::DrivePower, nodes),
    ] {
        assert_eq!(count(&nlp, kind), n, "{kind:?}");
    }
    let rows = nlp.rows();
    for (k, kind) in rows.kind.iter().enumerate() {
        if kind.as_str().starts_with("drive_") {
            assert_eq!((rows.lower[k], rows.upper[k]), (-1.0, 1.0));
        }
    }
    // the limits by hand, from the motor file's datasheet values
    let text = std::fs::read_to_string(repo(MOTOR)).unwrap();
    let file: toml::Table = toml::from_str(&text).unwrap();
    let m = file["motor"].as_table().unwrap();
    let num = |k: &str| m[k].as_float().unwrap();
    let (kt, r, volts) = (
        num("torque_constant_nm_per_a"),
        num("winding_resistance_ohm"),
        num("nominal_voltage_v"),
    );
    let stall = 0.9 * 100.0 * kt * volts / r; // N m at the ankle
    let no_load = num("no_load_speed_rpm") * std::f64::consts::PI / 30.0 / 100.0; // rad/s
    let peak_current = m
        .get("peak_current_a")
        .and_then(|v| v.as_float())
        .unwrap_or(volts / r);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    assert!(close(d.speed.unwrap(), 8.0 * u.time()));
    assert!(close(d.power.unwrap(), 150.0 / u.power()));
    assert!(close(
        d.peak.unwrap(),
        0.9 * 100.0 * kt * peak_current / u.torque()
    ));
    let (s, w0) = d.line.unwrap();
    assert!(
        close(s, stall / u.torque()),
        "{s} against {}",
        stall / u.torque()
    );
    assert!(close(w0, no_load * u.time()));
    // the measures verify reports: each limit's row value at a torque and a rate
    let (tau, w) = (0.05, -3.0);
    let m: Vec<(&str, f64)> = d.measures(tau, w).collect();
    let names: Vec<&str> = m.iter().map(|x| x.0).collect();
    assert_eq!(
        names,
        ["speed", "power", "peak torque", "torque-speed line"]
    );
    let want = [
        w / d.speed.unwrap(),
        tau * w / d.power.unwrap(),
        tau / d.peak.unwrap(),
        tau / s + w / w0,
    ];
    for ((name, got), want) in m.iter().zip(want) {
        assert!(close(*got, want), "{name}: {got} against {want}");
    }
}

#[test]
fn the_drive_rows_first_derivatives_match_central_differences() {
    let problem = limited(&[]).problem().unwrap();
    let layout = problem.layout();
    let z0 = initial_guess(&problem, &layout);
    let mut nlp = GaitNlp::new(problem, z0.clone()).unwrap();
    let z = {
        let (lo, hi) = nlp.variable_bounds();
        perturb(&z0, &layout, (lo, hi), 3, 13)
    };
    let worst = check_first_derivatives(&mut nlp, &z, 0..z.len(), PatternCheck::Complete);
    eprintln!(
        "worst Jacobian error {:.2e}, worst gradient error {:.2e}",
        worst.jacobian, worst.gradient
    );
}

#[test]
fn bad_limits_are_refused_by_name() {
    let path = repo("configs/paper/amputee.toml");
    let refused = |sets: &[&str]| -> String {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        gaitopt_solve::load(&path, &sets).unwrap_err().to_string()
    };
    let e = refused(&["prosthesis.limits.speed=-1.0"]);
    assert!(
        e.contains("prosthesis.limits.speed") && e.contains("-1"),
        "{e}"
    );
    let e = refused(&["prosthesis.limits.power=0.0"]);
    assert!(e.contains("prosthesis.limits.power"), "{e}");
    let motor = motor_set();
    let e = refused(&[motor.as_str()]);
    assert!(
        e.contains("prosthesis.limits.ratio") && e.contains("gaitopt design"),
        "{e}"
    );
    let e = refused(&["prosthesis.limits.ratio=50.0"]);
    assert!(
        e.contains("only together with prosthesis.limits.motor"),
        "{e}"
    );
    let e = refused(&[
        "prosthesis.limits.motor=\"no-such-motor.toml\"",
        "prosthesis.limits.ratio=50.0",
    ]);
    assert!(
        e.contains("no-such-motor.toml") && e.contains("existing motor file"),
        "{e}"
    );
    let e = refused(&[
        motor.as_str(),
        "prosthesis.limits.ratio=50.0",
        "prosthesis.limits.efficiency=1.5",
    ]);
    assert!(
        e.contains("prosthesis.limits.efficiency") && e.contains("1.5"),
        "{e}"
    );
    let e = refused(&[
        "prosthesis.kind=\"passive\"",
        "lambda=1.0",
        "prosthesis.limits.speed=5.0",
    ]);
    assert!(e.contains("robotic"), "{e}");
    let e = refused(&["prosthesis.limits.torque=5.0"]);
    assert!(e.contains("torque"), "an unknown key is named: {e}");
}

/// The largest prosthetic-ankle speed (rad/s) of solution `z` at its nodes, and at every
/// RK4 sub-step boundary and segment end of its own integration.
fn peak_speeds(cfg: &gaitopt_solve::Config, z: &[f64]) -> (f64, f64) {
    use gaitopt_transcription::integrate::{Integrator, SegmentInput, SegmentResult};
    let problem = cfg.problem().unwrap();
    let l = problem.layout();
    let c = problem.model.nq() + problem.model.actuators()[0].coordinate;
    let per_time = 1.0 / problem.model.units().time();
    let nodes = l
        .all_nodes()
        .map(|n| z[l.state(n)][c].abs() * per_time)
        .fold(0.0, f64::max);
    let mut integ = Integrator::new(&problem);
    let mut all = nodes;
    for node in l.all_nodes() {
        let seg = SegmentInput::at(&problem, z, node);
        let (mut rec, mut out) = (Vec::new(), SegmentResult::default());
        integ
            .values(&problem, &seg, problem.substeps, Some(&mut rec), &mut out)
            .unwrap();
        for x in rec.iter().map(|s| &s.x).chain([&out.x_end]) {
            all = all.max(x[c].abs() * per_time);
        }
    }
    (nodes, all)
}

#[test]
fn a_speed_limit_below_the_free_peak_holds_at_every_node_and_sub_step() {
    // 2 clearance samples per sub-step: the paper config's 4 are for its own 6 x 4 grid,
    // and on this one a cold solve with them ends in restoration
    let coarse = [
        "segments=2",
        "substeps=2",
        "seeds=1",
        "strategy.starts=1",
        "clearance_per_substep=2",
    ];
    let free_cfg = config(&coarse);
    let free = solve(&free_cfg, None, &mut Quiet).unwrap();
    assert!(free.best().converged, "{}", free.best().result.status);
    let (_, free_peak) = peak_speeds(&free_cfg, &free.best().result.x);
    let limit = (0.6 * free_peak * 100.0).round() / 100.0;
    let set = format!("prosthesis.limits.speed={limit}");
    let sets: Vec<&str> = coarse.iter().copied().chain([set.as_str()]).collect();
    let cfg = config(&sets);
    let out = solve(&cfg, None, &mut Quiet).unwrap();
    let best = out.best();
    assert!(best.converged, "{}", best.result.status);
    let (at_nodes, peak) = peak_speeds(&cfg, &best.result.x);
    eprintln!(
        "free: peak {free_peak:.2} rad/s, objective {:.5}; limited to {limit} rad/s: peak {peak:.3} (nodes {at_nodes:.3}), objective {:.5}",
        free.best().result.objective,
        best.result.objective
    );
    assert!(peak <= limit * (1.0 + 1e-6), "{peak} > {limit}");
}
