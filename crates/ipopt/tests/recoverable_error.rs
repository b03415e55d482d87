//! A recoverable evaluation error at a trial point makes Ipopt step back, not stop: the
//! solve still reaches the optimum and reports how many points it could not evaluate.

mod common;

use gaitopt_ipopt::check::Hs071;
use gaitopt_ipopt::{solve, EvalError, Problem};

/// HS071 whose objective cannot be evaluated at its 2nd and 3rd calls (trial points).
struct Flaky {
    calls: usize,
}

impl Problem for Flaky {
    fn num_variables(&self) -> usize {
        Hs071.num_variables()
    }
    fn num_constraints(&self) -> usize {
        Hs071.num_constraints()
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        Hs071.bounds(x_l, x_u, g_l, g_u)
    }
    fn initial_point(&self, x: &mut [f64]) {
        Hs071.initial_point(x)
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        Hs071.jacobian_structure()
    }
    fn objective(&mut self, x: &[f64], new_x: bool) -> Result<f64, EvalError> {
        self.calls += 1;
        if (2..=3).contains(&self.calls) {
            return Err(EvalError::recoverable("outside the model's domain"));
        }
        Hs071.objective(x, new_x)
    }
    fn gradient(&mut self, x: &[f64], new_x: bool, grad: &mut [f64]) -> Result<(), EvalError> {
        Hs071.gradient(x, new_x, grad)
    }
    fn constraints(&mut self, x: &[f64], new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        Hs071.constraints(x, new_x, g)
    }
    fn jacobian_values(
        &mut self,
        x: &[f64],
        new_x: bool,
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        Hs071.jacobian_values(x, new_x, values)
    }
    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        Hs071.hessian_structure()
    }
    fn hessian_values(
        &mut self,
        x: &[f64],
        new_x: bool,
        obj_factor: f64,
        mult_g: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        Hs071.hessian_values(x, new_x, obj_factor, mult_g, values)
    }
}

#[test]
fn recoverable_error_at_trial_points_lets_the_solve_go_on() {
    let mut problem = Flaky { calls: 0 };
    let result = solve(&mut problem, &common::tight(), None, None).unwrap();
    assert!(result.status.is_success(), "{:?}", result.status);
    assert_eq!(result.recoverable_failures, 2);
    assert_eq!(
        result.last_recoverable_failure.as_deref(),
        Some("outside the model's domain")
    );
    common::assert_hs071_optimum(&result, 1e-8);
}

#[test]
fn a_plain_error_still_stops_the_solve() {
    assert!(!EvalError::new("x").is_recoverable());
    assert!(EvalError::recoverable("x").is_recoverable());
}
