//! HS071 with the problem's exact Hessian reaches the known optimum.

mod common;

use gaitopt_ipopt::check::Hs071;
use gaitopt_ipopt::{solve, Hessian, Options, Status};

#[test]
fn exact_hessian_reaches_known_optimum() {
    let options = Options {
        hessian: Hessian::Exact,
        ..common::tight()
    };
    let result = solve(&mut Hs071, &options, None, None).unwrap();
    common::assert_hs071_optimum(&result, 1e-8);
    assert!(
        result.iterations > 0 && result.iterations < 20,
        "{}",
        result.iterations
    );
    assert!(result.eval_time <= result.wall_time);
    // The constraint multipliers at the optimum: both constraints are active.
    assert_eq!(result.multipliers.g.len(), 2);
    assert!(
        result.multipliers.g.iter().all(|l| l.abs() > 1e-3),
        "{:?}",
        result.multipliers
    );
}

#[test]
fn default_options_solve_to_within_the_bound_relaxation() {
    let result = solve(&mut Hs071, &Options::default(), None, None).unwrap();
    assert_eq!(result.status, Status::SolveSucceeded);
    // Ipopt's 1e-8 bound relaxation shifts the reported objective by about 1.5e-7.
    assert!(
        (result.objective - common::OBJECTIVE).abs() < 1e-6,
        "{}",
        result.objective
    );
}
