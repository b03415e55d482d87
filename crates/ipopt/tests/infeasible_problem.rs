//! A problem without a feasible point is an outcome (a status on `Ok`), not an error.

mod common;

use gaitopt_ipopt::{solve, Options, Status};

#[test]
fn infeasible_problem_is_reported_as_status() {
    let result = solve(&mut common::Infeasible, &Options::default(), None, None).unwrap();
    assert_eq!(result.status, Status::InfeasibleProblemDetected);
    assert!(!result.status.is_success());
}
