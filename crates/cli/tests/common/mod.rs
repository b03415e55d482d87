//! Helpers shared by the end-to-end tests of the `gaitopt` binary.

#![allow(dead_code)] // each test binary uses its own subset

use std::path::{Path, PathBuf};
use std::process::Command;

/// The `gaitopt` binary under test.
pub fn gaitopt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gaitopt"))
}

/// The repository root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The committed solution fixture (input of the golden files).
pub fn fixture() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/amputee-solution.json")
}

/// Runs `cmd` to its end: exit code (-1 for a signal), stdout, stderr.
pub fn run(cmd: &mut Command) -> (i32, String, String) {
    let out = cmd.output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Writes `dir/name` with the line `key = "<repo>/target"` followed by `body`: a config
/// or sweep file that points at the repository's files from a temporary folder.
pub fn write_pointing_at(dir: &Path, name: &str, key: &str, target: &str, body: &str) -> PathBuf {
    let path = dir.join(name);
    let target = repo().join(target);
    std::fs::write(
        &path,
        format!("{key} = {:?}\n{body}", target.to_str().unwrap()),
    )
    .unwrap();
    path
}
