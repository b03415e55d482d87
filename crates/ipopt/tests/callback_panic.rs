//! A panic inside a problem callback stops the solve and comes back as an error; the
//! process and later solves are unaffected.

mod common;

use common::{Fault, Faulty};
use gaitopt_ipopt::check::Hs071;
use gaitopt_ipopt::{solve, Options, SolveError};

#[test]
fn panic_in_objective_is_an_error_and_later_solves_work() {
    for at in [0, 5] {
        let mut problem = Faulty::new(Fault::Panic, at);
        let err = solve(&mut problem, &Options::default(), None, None).unwrap_err();
        match &err {
            SolveError::Panic { callback, message } => {
                assert_eq!(*callback, "objective");
                assert!(
                    message.contains(&format!("exploded at call {at}")),
                    "{message}"
                );
            }
            other => panic!("expected a panic error, got {other:?}"),
        }
        assert_eq!(
            problem.calls,
            at + 1,
            "the problem is not called again after a panic"
        );
    }
    let result = solve(&mut Hs071, &common::tight(), None, None).unwrap();
    common::assert_hs071_optimum(&result, 1e-8);
}

#[test]
fn panic_in_observer_is_an_error() {
    let mut observer = |info: &gaitopt_ipopt::IterationInfo| {
        assert!(
            info.iteration < 2,
            "observer gave up at iteration {}",
            info.iteration
        );
        std::ops::ControlFlow::Continue(())
    };
    let err = solve(&mut Hs071, &Options::default(), Some(&mut observer), None).unwrap_err();
    assert!(
        matches!(&err, SolveError::Panic { callback: "observer", message } if message.contains("iteration 2")),
        "{err:?}"
    );
}
