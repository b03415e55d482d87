//! The impedance prosthesis end to end on a coarse problem: an ideal-torque solve, the
//! impedance solve started from it (`--init` fits the law to its node torques), `verify`
//! reporting the law between the nodes, `report` listing the optimised law, and `design
//! --compare` giving the human-cost difference, the firmware table of the optimised law and
//! the torque comparison figure.

mod common;
use common::{gaitopt, run, write_pointing_at};
use std::path::Path;

const COARSE: &str = "seeds = 1\nsegments = 2\nsubsteps = 2\n[strategy]\nstarts = 1\n";

fn solve(dir: &Path, name: &str, sets: &[&str], init: Option<&Path>) -> (i32, String) {
    let cfg = write_pointing_at(
        dir,
        &format!("{name}.toml"),
        "model",
        "configs/models/amputee.toml",
        COARSE,
    );
    let mut cmd = gaitopt();
    cmd.args(["solve", "-q"])
        .arg(&cfg)
        .arg("--out")
        .arg(dir.join(name));
    for s in sets {
        cmd.args(["--set", s]);
    }
    if let Some(f) = init {
        cmd.arg("--init").arg(f);
    }
    let (code, out, err) = run(&mut cmd);
    (code, format!("{out}\n{err}"))
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn an_impedance_solve_from_an_ideal_one_is_verified_reported_and_compared() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (code, log) = solve(d, "ideal", &[], None);
    assert_eq!(code, 0, "{log}");
    let ideal = d.join("ideal/solution.json");
    let (code, log) = solve(d, "imp", &["prosthesis.kind=\"impedance\""], Some(&ideal));
    assert_eq!(code, 0, "{log}");
    let imp = d.join("imp/solution.json");
    let doc = json(&imp);
    assert_eq!(doc["status"]["converged"], true);
    assert_eq!(doc["layout"]["params"], 12);
    let law = doc["summary"]["impedance"]["phases"].as_array().unwrap();
    let names: Vec<&str> = law.iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["heel contact", "flat foot", "toe contact", "swing"]);
    for p in law {
        assert!(p["stiffness_nm_per_rad"].as_f64().unwrap() >= 0.0, "{p}");
        assert!(p["damping_nm_s_per_rad"].as_f64().unwrap() >= 0.0, "{p}");
    }
    assert!(json(&ideal)["layout"].get("params").is_none());

    // this coarse grid's integration error fails verify's drift checks (exit 5); the law's
    // line is what is looked for here
    let (code, out, err) = run(gaitopt().arg("verify").arg(&imp));
    assert!(code == 0 || code == 5, "{out}\n{err}");
    let line = out
        .lines()
        .find(|l| l.contains("impedance law between nodes"))
        .unwrap_or_else(|| panic!("{out}"));
    assert!(line.contains("RMS") && line.contains("N m"), "{line}");
    let (code, out, err) = run(gaitopt().arg("report").arg(&imp));
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("impedance law (optimised)"), "{out}");

    let (code, md, err) = run(gaitopt()
        .arg("design")
        .arg(&imp)
        .arg("--compare")
        .arg(&ideal)
        .arg("--out")
        .arg(d.join("design")));
    assert_eq!(code, 0, "{err}");
    assert!(
        md.contains("## Impedance controller (optimised with the gait)"),
        "{md}"
    );
    assert!(
        md.contains("## Human cost against other prostheses"),
        "{md}"
    );
    let report = json(&d.join("design/design.json"));
    assert_eq!(report["law"], "optimised");
    let c = &report["comparison"][0];
    assert_eq!(c["kind"], "robotic");
    let want = report["human_cost_rate_w_per_kg"].as_f64().unwrap()
        - c["human_w_per_kg"].as_f64().unwrap();
    assert!((c["human_penalty_w_per_kg"].as_f64().unwrap() - want).abs() < 1e-12);
    // the firmware table holds the optimised law, not a fit of it
    let table = json(&d.join("design/impedance.json"));
    let rows = table["phase"].as_array().unwrap();
    assert_eq!(rows.len(), law.len());
    for row in rows {
        let p = law.iter().find(|p| p["code"] == row["code"]).unwrap();
        let (a, b) = (
            row["k_nm_per_rad"].as_f64().unwrap(),
            p["stiffness_nm_per_rad"].as_f64().unwrap(),
        );
        assert!(
            (a - b).abs() <= 1e-9 * b.abs().max(1.0),
            "{row} against {p}"
        );
    }
    for f in [
        "torque-compare.svg",
        "torque-compare.png",
        "impedance-fit.svg",
    ] {
        assert!(d.join("design").join(f).is_file(), "{f}");
    }
    // a folder without solutions is refused by name
    let (code, _, err) = run(gaitopt()
        .arg("design")
        .arg(&imp)
        .arg("--compare")
        .arg(d.join("design"))
        .arg("--out")
        .arg(d.join("design2")));
    assert_ne!(code, 0);
    assert!(
        err.contains("--compare") && err.contains("no solution.json"),
        "{err}"
    );
}
