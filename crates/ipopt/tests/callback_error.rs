//! An `Err` from a problem callback stops the solve and comes back as an error carrying
//! the callback's reason; later solves are unaffected.

mod common;

use common::{Fault, Faulty};
use gaitopt_ipopt::check::Hs071;
use gaitopt_ipopt::{solve, Options, SolveError};

#[test]
fn error_in_objective_stops_the_solve_with_its_reason() {
    for at in [0, 5] {
        let mut problem = Faulty::new(Fault::Error, at);
        let err = solve(&mut problem, &Options::default(), None, None).unwrap_err();
        assert_eq!(
            err,
            SolveError::Evaluation {
                callback: "objective",
                reason: format!("muscle model undefined at call {at}"),
            }
        );
        assert_eq!(
            problem.calls,
            at + 1,
            "the problem is not called again after an error"
        );
        assert!(
            err.to_string().contains("objective callback failed"),
            "{err}"
        );
    }
    let result = solve(&mut Hs071, &common::tight(), None, None).unwrap();
    common::assert_hs071_optimum(&result, 1e-8);
}
