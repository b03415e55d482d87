//! A problem with no constraints (m = 0) and no finite bounds solves; the empty arrays
//! are handled at the C boundary.

mod common;

use gaitopt_ipopt::{solve, Hessian, Options, Status};

#[test]
fn rosenbrock_without_constraints_solves() {
    for hessian in [Hessian::Exact, Hessian::LimitedMemory] {
        let options = Options {
            hessian,
            ..common::tight()
        };
        let result = solve(&mut common::Rosenbrock, &options, None, None).unwrap();
        assert_eq!(result.status, Status::SolveSucceeded, "{hessian}");
        assert!(result.g.is_empty() && result.multipliers.g.is_empty());
        for x in &result.x {
            assert!((x - 1.0).abs() < 1e-6, "{hessian}: {:?}", result.x);
        }
        assert!(result.objective < 1e-12);
    }
}
