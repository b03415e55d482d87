//! Reaching `max_iter` is the `MaximumIterationsExceeded` outcome, with the count kept.

mod common;

use gaitopt_ipopt::check::Hs071;
use gaitopt_ipopt::{solve, Options, Status};

#[test]
fn iteration_limit_is_reported_as_status() {
    let options = Options {
        max_iter: 3,
        ..Options::default()
    };
    let result = solve(&mut Hs071, &options, None, None).unwrap();
    assert_eq!(result.status, Status::MaximumIterationsExceeded);
    assert_eq!(result.iterations, 3);
    assert_eq!(result.x.len(), 4, "the last iterate is returned");
}
