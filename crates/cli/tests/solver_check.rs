//! `gaitopt solver-check` and `gaitopt --version`, run as a user would, each in its own
//! temporary directory.

use std::process::{Command, Output};

fn gaitopt(args: &[&str]) -> Output {
    let dir = tempfile::tempdir().unwrap();
    Command::new(env!("CARGO_BIN_EXE_gaitopt"))
        .args(args)
        .current_dir(dir.path())
        .output()
        .unwrap()
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

#[test]
fn solver_check_reports_a_solved_status() {
    for hessian in ["exact", "limited-memory"] {
        let output = gaitopt(&["solver-check", "--hessian", hessian]);
        let text = stdout(&output);
        assert!(
            output.status.success(),
            "{text}\n{}",
            String::from_utf8_lossy(&output.stderr)
        );
        assert!(text.contains("Ipopt          3.11"), "{text}");
        assert!(text.contains("linear solver  mumps"), "{text}");
        assert!(
            text.contains(&format!("Hessian        {hessian}")),
            "{text}"
        );
        assert!(text.contains("status         Solve_Succeeded"), "{text}");
        assert!(text.contains("objective      17.01401"), "{text}");
        assert!(text.contains("iterations     "), "{text}");
    }
}

#[test]
fn solver_check_rejects_an_unknown_hessian_mode() {
    let output = gaitopt(&["solver-check", "--hessian", "bfgs"]);
    assert_eq!(output.status.code(), Some(2), "clap usage error");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("valid names: exact, limited-memory"),
        "{stderr}"
    );
}

#[test]
fn version_names_the_program() {
    let output = gaitopt(&["--version"]);
    assert!(output.status.success());
    assert_eq!(
        stdout(&output).trim(),
        format!("gaitopt {}", env!("CARGO_PKG_VERSION"))
    );
}
