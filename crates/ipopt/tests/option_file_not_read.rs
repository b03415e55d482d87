//! An `ipopt.opt` in the working directory is not read unless asked for.
//!
//! This file holds a single test because it changes the process's working directory,
//! which would disturb other tests running in parallel in the same binary.

mod common;

use gaitopt_ipopt::check::Hs071;
use gaitopt_ipopt::{solve, Options, RawValue, Status};

#[test]
fn stray_option_file_is_ignored_unless_named() {
    let dir = tempfile::tempdir().unwrap();
    // If read, this file would stop the solve at once.
    std::fs::write(dir.path().join("ipopt.opt"), "max_iter 0\nprint_level 0\n").unwrap();
    std::env::set_current_dir(dir.path()).unwrap();

    let result = solve(&mut Hs071, &Options::default(), None, None).unwrap();
    assert_eq!(
        result.status,
        Status::SolveSucceeded,
        "ipopt.opt was read silently"
    );

    // Control: naming the file does read it, so the file above would have mattered.
    let options = Options {
        raw: vec![("option_file_name".into(), RawValue::from("ipopt.opt"))],
        ..Options::default()
    };
    let result = solve(&mut Hs071, &options, None, None).unwrap();
    assert_eq!(result.status, Status::MaximumIterationsExceeded);
    assert_eq!(result.iterations, 0);
}
