//! Starting from an earlier solution and its multipliers converges in fewer iterations.

mod common;

use common::StartedAt;
use gaitopt_ipopt::check::Hs071;
use gaitopt_ipopt::{solve, Multipliers, Options, SolveError};

#[test]
fn warm_start_from_multipliers_takes_fewer_iterations() {
    let loose = Options {
        tol: 1e-4,
        ..Options::default()
    };
    let first = solve(&mut Hs071, &loose, None, None).unwrap();
    assert!(first.status.is_success());

    let options = Options {
        warm_start_bound_push: 1e-9,
        warm_start_mult_bound_push: 1e-9,
        mu_init: 1e-6,
        ..common::tight()
    };
    let cold = solve(&mut Hs071, &common::tight(), None, None).unwrap();
    let mut problem = StartedAt {
        inner: Hs071,
        x0: first.x.clone(),
    };
    let warm = solve(&mut problem, &options, None, Some(&first.multipliers)).unwrap();
    common::assert_hs071_optimum(&warm, 1e-8);
    assert!(
        warm.iterations < cold.iterations,
        "warm {} vs cold {} iterations",
        warm.iterations,
        cold.iterations
    );
}

#[test]
fn warm_start_with_wrong_sizes_is_refused() {
    let wrong = Multipliers {
        g: vec![0.0; 3],
        x_l: vec![0.0; 4],
        x_u: vec![0.0; 4],
    };
    let err = solve(&mut Hs071, &Options::default(), None, Some(&wrong)).unwrap_err();
    assert!(matches!(err, SolveError::InvalidProblem { .. }), "{err:?}");
    assert!(
        err.to_string()
            .contains("multipliers.g has 3 entries, expected 2"),
        "{err}"
    );
}
