//! `max_wall_time` stops the solve through the intermediate callback and is reported as
//! its own status.

mod common;

use std::time::Duration;

use gaitopt_ipopt::check::Hs071;
use gaitopt_ipopt::{solve, EvalError, Options, Problem, Status};

/// HS071 whose objective takes 5 ms, so that a 20 ms limit falls mid-solve.
struct Slow(Hs071);

impl Problem for Slow {
    fn num_variables(&self) -> usize {
        self.0.num_variables()
    }
    fn num_constraints(&self) -> usize {
        self.0.num_constraints()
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
        std::thread::sleep(Duration::from_millis(5));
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
}

#[test]
fn wall_time_limit_is_its_own_status() {
    let options = Options {
        max_wall_time: Some(0.02),
        ..Options::default()
    };
    let result = solve(&mut Slow(Hs071), &options, None, None).unwrap();
    assert_eq!(result.status, Status::WallTimeExceeded);
    assert_eq!(result.status.as_str(), "Maximum_WallTime_Exceeded");
    // An iteration costs at least one 5 ms objective call: at most 4 fit in 20 ms.
    assert!(result.iterations <= 4, "{}", result.iterations);
    assert!(result.wall_time >= Duration::from_millis(20));
    assert!(
        result.eval_time >= Duration::from_millis(5),
        "sleeping counts as evaluation"
    );
    assert!(result.eval_time <= result.wall_time);
}
