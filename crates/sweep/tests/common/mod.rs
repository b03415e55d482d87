//! What the sweep tests share: the repository root and a temporary folder with a stand-in
//! for `gaitopt solve` (a shell script each test file writes for its own needs).

use std::path::{Path, PathBuf};

/// The repository root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A temporary folder (`root`, removed on drop) holding `script` as the executable
/// `program` (`root/fake-gaitopt`).
pub struct StandIn {
    _dir: tempfile::TempDir,
    pub root: PathBuf,
    pub program: PathBuf,
}

/// Writes `script` as the stand-in solver into a new temporary folder.
pub fn stand_in(script: &str) -> StandIn {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().to_path_buf();
    let program = root.join("fake-gaitopt");
    std::fs::write(&program, script).unwrap();
    std::fs::set_permissions(&program, std::fs::Permissions::from_mode(0o755)).unwrap();
    StandIn {
        _dir: dir,
        root,
        program,
    }
}

/// The start of every stand-in solver script: the shebang and the parsing of the arguments
/// `gaitopt solve` gets from a sweep into `out`, `init`, `lambda`, `sym` (`symmetry`,
/// default `false`) and `speed`.
const SOLVER_ARGS: &str = r#"#!/bin/sh
out=""; init=""; lambda=""; sym="false"; speed=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift ;;
    --init) init="$2"; shift ;;
    --set) case "$2" in
        lambda=*) lambda="${2#lambda=}" ;;
        symmetry=*) sym="${2#symmetry=}" ;;
        speed=*) speed="${2#speed=}" ;;
      esac; shift ;;
  esac
  shift
done
"#;

/// A stand-in solver script: [`SOLVER_ARGS`], then `body`.
pub fn solver_script(body: &str) -> String {
    format!("{SOLVER_ARGS}{body}")
}
