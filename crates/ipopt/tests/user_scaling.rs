//! A problem's own scaling factors are used (`nlp_scaling_method = user-scaling`) and do
//! not change the solution.

mod common;

use gaitopt_ipopt::check::Hs071;
use gaitopt_ipopt::{solve, EvalError, Problem, Scaling};

/// HS071 with the objective scaled down and the constraints scaled.
struct Scaled(Hs071);

impl Problem for Scaled {
    fn num_variables(&self) -> usize {
        4
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        self.0.bounds(x_l, x_u, g_l, g_u)
    }
    fn initial_point(&self, x: &mut [f64]) {
        self.0.initial_point(x)
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.0.jacobian_structure()
    }
    fn objective(&mut self, x: &[f64], new_x: bool) -> Result<f64, EvalError> {
        self.0.objective(x, new_x)
    }
    fn gradient(&mut self, x: &[f64], new_x: bool, grad: &mut [f64]) -> Result<(), EvalError> {
        self.0.gradient(x, new_x, grad)
    }
    fn constraints(&mut self, x: &[f64], new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        self.0.constraints(x, new_x, g)
    }
    fn jacobian_values(&mut self, x: &[f64], new_x: bool, v: &mut [f64]) -> Result<(), EvalError> {
        self.0.jacobian_values(x, new_x, v)
    }
    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        self.0.hessian_structure()
    }
    fn hessian_values(
        &mut self,
        x: &[f64],
        new_x: bool,
        obj_factor: f64,
        mult_g: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        self.0.hessian_values(x, new_x, obj_factor, mult_g, values)
    }
    fn scaling(&self) -> Option<Scaling> {
        Some(Scaling {
            objective: 0.1,
            variables: None,
            constraints: Some(vec![0.04, 0.025]),
        })
    }
}

#[test]
fn user_scaling_keeps_the_optimum() {
    let result = solve(&mut Scaled(Hs071), &common::tight(), None, None).unwrap();
    common::assert_hs071_optimum(&result, 1e-7);
}
