//! Options Ipopt refuses, or that are out of range, are `SolveError::InvalidOption`s
//! naming the option.

mod common;

use gaitopt_ipopt::check::Hs071;
use gaitopt_ipopt::{solve, Options, RawValue, SolveError};

fn solve_with_raw(name: &str, value: RawValue) -> SolveError {
    let options = Options {
        raw: vec![(name.to_owned(), value)],
        ..Options::default()
    };
    solve(&mut Hs071, &options, None, None).unwrap_err()
}

fn assert_names(err: &SolveError, expected_name: &str, expected_value: &str) {
    match err {
        SolveError::InvalidOption { name, value, .. } => {
            assert_eq!(
                (name.as_str(), value.as_str()),
                (expected_name, expected_value)
            );
        }
        other => panic!("expected InvalidOption, got {other:?}"),
    }
    assert!(err.to_string().contains(expected_name), "{err}");
}

#[test]
fn unknown_option_name_is_refused() {
    let err = solve_with_raw("no_such_option", RawValue::Int(3));
    assert_names(&err, "no_such_option", "3");
}

#[test]
fn bad_values_are_refused() {
    assert_names(
        &solve_with_raw("mu_strategy", "sideways".into()),
        "mu_strategy",
        "sideways",
    );
    assert_names(
        &solve_with_raw("max_iter", RawValue::Int(-4)),
        "max_iter",
        "-4",
    );
    // A Number option given as an integer: the reason says how to write it.
    let err = solve_with_raw("mu_init", RawValue::Int(1));
    assert_names(&err, "mu_init", "1");
    assert!(err.to_string().contains("decimal point"), "{err}");
}

#[test]
fn typed_option_out_of_range_is_refused_before_ipopt_runs() {
    let options = Options {
        acceptable_tol: 0.0,
        ..Options::default()
    };
    let err = solve(&mut Hs071, &options, None, None).unwrap_err();
    assert_names(&err, "acceptable_tol", "0");
}

#[test]
fn hsl_linear_solver_is_refused_instead_of_aborting() {
    let err = solve_with_raw("linear_solver", "ma97".into());
    assert_names(&err, "raw.linear_solver", "ma97");
}

#[test]
fn second_order_derivative_test_needs_an_exact_hessian() {
    let options = Options {
        hessian: gaitopt_ipopt::Hessian::LimitedMemory,
        derivative_test: gaitopt_ipopt::DerivativeTest::SecondOrder,
        ..Options::default()
    };
    let err = solve(&mut Hs071, &options, None, None).unwrap_err();
    assert_names(&err, "derivative_test", "second-order");
}
