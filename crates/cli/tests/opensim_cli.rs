//! `gaitopt export --format opensim|osim|mot`, and OpenSim 4's own inverse dynamics on the
//! export (`scripts/opensim_check.py`), which needs OpenSim's Python package
//! (`python3 -m pip install opensim`; `scripts/test.sh` installs it when missing). Without
//! it the check fails, it is not skipped.
//!
//! The fixture `tests/golden/opensim-amputee.json` is the paper's default case as
//! `scripts/main.sh` solves it (16 starts, 4 seeds, 6 segments, 4 sub-steps, lambda =
//! 0.95), every sample at full precision, without its decision vector, multipliers and
//! per-seed records. `tests/golden/opensim-non-amputee.json` is the non-amputee of
//! `configs/sweeps/fig3a-non-amputee.toml` (16 starts, 4 seeds) and
//! `tests/golden/opensim-passive.json` a passive prosthesis (`prosthesis.kind = "passive"`,
//! stiffness 0.5, lambda 1, 30 sub-steps, started from the default case's solution), both
//! stored the same way, the passive one with every third sample of each segment (its 30
//! sub-steps sample it more than once a millisecond) to keep the file near 1 MB.

mod common;
use common::{gaitopt, repo, run};

use std::path::{Path, PathBuf};
use std::process::Command;

fn opensim_fixture() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/opensim-amputee.json")
}

const FILES: [&str; 7] = [
    "model.osim",
    "motion.mot",
    "grf.mot",
    "external_loads.xml",
    "controls.sto",
    "joint_torques.sto",
    "setup_id.xml",
];

fn export_folder(dir: &Path) {
    export_solution(&opensim_fixture(), dir)
}

fn export_solution(solution: &Path, dir: &Path) {
    let (code, out, err) = run(gaitopt()
        .arg("export")
        .arg(solution)
        .args(["--format", "opensim", "--out"])
        .arg(dir));
    assert_eq!(code, 0, "{err}");
    for f in FILES {
        assert!(
            out.contains(&format!("wrote {}", dir.join(f).display())),
            "{out}"
        );
    }
}

/// Runs the OpenSim check on `dir`: exit code and output. Panics with how to install
/// OpenSim when its Python package is missing.
fn opensim_check(dir: &Path) -> (i32, String, String) {
    let probe = Command::new("python3")
        .args(["-c", "import opensim"])
        .output();
    let importable = probe.map(|o| o.status.success()).unwrap_or(false);
    assert!(
        importable,
        "OpenSim's Python package is not importable by python3: install it with `python3 -m pip install opensim` (scripts/test.sh does so)"
    );
    run(Command::new("python3")
        .arg(repo().join("scripts/opensim_check.py"))
        .arg(dir)
        .current_dir(dir))
}

#[test]
fn opensims_inverse_dynamics_reproduces_gaitopts_joint_torques_with_small_residuals() {
    let dir = tempfile::tempdir().unwrap();
    export_folder(dir.path());
    let (code, out, err) = opensim_check(dir.path());
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(out.contains("opensim_check: passed"), "{out}");
    for joint in ["hip_flexion_r", "knee_angle_l", "ankle_angle_l"] {
        assert!(out.contains(&format!("{joint}_moment")), "{out}");
    }
}

/// OpenSim's check of the export of `fixture` (in `tests/golden`) passes, naming `joints`.
fn passes_opensims_check(fixture: &str, joints: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let solution = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(fixture);
    export_solution(&solution, dir.path());
    let (code, out, err) = opensim_check(dir.path());
    assert_eq!(code, 0, "{fixture}: {out}\n{err}");
    assert!(out.contains("opensim_check: passed"), "{out}");
    for joint in joints {
        assert!(out.contains(&format!("{joint}_moment")), "{out}");
    }
}

#[test]
fn opensims_inverse_dynamics_agrees_on_a_non_amputee_gait() {
    passes_opensims_check(
        "opensim-non-amputee.json",
        &["hip_flexion_r", "ankle_angle_r", "ankle_angle_l"],
    );
}

#[test]
fn opensims_inverse_dynamics_agrees_on_a_passive_prosthesis_gait() {
    passes_opensims_check("opensim-passive.json", &["hip_flexion_r", "ankle_angle_l"]);
}

#[test]
fn the_check_fails_when_the_joint_torques_do_not_match_the_motion() {
    let dir = tempfile::tempdir().unwrap();
    export_folder(dir.path());
    // scale gaitopt's knee_angle_r torque by 1.1: OpenSim's moments no longer match it
    let path = dir.path().join("joint_torques.sto");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines: Vec<String> = Vec::new();
    let mut body = false;
    let mut col = 0;
    for line in text.lines() {
        if body && !line.starts_with("time") {
            let mut cells: Vec<String> = line.split('\t').map(str::to_string).collect();
            let v: f64 = cells[col].parse().unwrap();
            cells[col] = format!("{}", v * 1.1);
            lines.push(cells.join("\t"));
            continue;
        }
        if line.starts_with("time") {
            col = line
                .split('\t')
                .position(|c| c == "knee_angle_r_moment")
                .unwrap();
        }
        body |= line == "endheader";
        lines.push(line.to_string());
    }
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    let (code, out, err) = opensim_check(dir.path());
    assert_eq!(code, 1, "{out}\n{err}");
    assert!(
        err.contains("knee_angle_r_moment") && err.contains("exceeds"),
        "{err}"
    );
}

#[test]
fn an_existing_export_is_not_overwritten_without_force() {
    let dir = tempfile::tempdir().unwrap();
    export_folder(dir.path());
    let again = || {
        let mut cmd = gaitopt();
        cmd.arg("export")
            .arg(opensim_fixture())
            .args(["--format", "opensim", "--out"])
            .arg(dir.path());
        cmd
    };
    let (code, _, err) = run(&mut again());
    assert_eq!(code, 3, "an existing output is invalid input");
    assert!(
        err.contains("model.osim exists") && err.contains("--force"),
        "{err}"
    );
    let (code, _, err) = run(again().arg("--force"));
    assert_eq!(code, 0, "{err}");
}

#[test]
fn an_existing_sto_is_not_overwritten_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("walk.sto");
    std::fs::write(&out, "keep me").unwrap();
    let (code, _, err) = run(gaitopt()
        .arg("export")
        .arg(opensim_fixture())
        .arg("--out")
        .arg(&out));
    assert_eq!(code, 3, "an existing output is invalid input");
    assert!(
        err.contains("walk.sto exists") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "keep me");
}

#[test]
fn osim_and_mot_write_the_model_and_the_motion_alone() {
    let dir = tempfile::tempdir().unwrap();
    for (format, file, needle) in [
        ("osim", "walk.osim", "<PlanarJoint name=\"ground_hat\">"),
        (
            "mot",
            "walk.mot",
            "time\tpelvis_tilt\tpelvis_tx\tpelvis_ty\thip_flexion_r",
        ),
    ] {
        let out = dir.path().join(file);
        let (code, _, err) = run(gaitopt()
            .arg("export")
            .arg(opensim_fixture())
            .args(["--format", format, "--out"])
            .arg(&out));
        assert_eq!(code, 0, "{err}");
        let text = std::fs::read_to_string(&out).unwrap();
        assert!(
            text.contains(needle),
            "{format}: {}",
            &text[..200.min(text.len())]
        );
    }
}

#[test]
fn a_solution_that_is_not_the_biped_is_refused_by_field() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(opensim_fixture()).unwrap();
    let mut doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    doc["segments"]
        .as_array_mut()
        .unwrap()
        .retain(|s| s["name"] != "shank_pros");
    let path = dir.path().join("solution.json");
    std::fs::write(&path, doc.to_string()).unwrap();
    let (code, _, err) = run(gaitopt()
        .arg("export")
        .arg(&path)
        .args(["--format", "opensim", "--out"])
        .arg(dir.path().join("out")));
    assert_eq!(code, 1);
    assert!(err.contains("segments has no `shank_pros`"), "{err}");
    assert!(!dir.path().join("out").exists());
}
