//! Inconsistent problem definitions are refused before Ipopt runs, naming what is wrong.

mod common;

use gaitopt_ipopt::check::Hs071;
use gaitopt_ipopt::{solve, EvalError, Options, Problem, SolveError};

/// HS071 with one thing broken.
struct Broken {
    inner: Hs071,
    jacobian: Option<Vec<(usize, usize)>>,
    x_u0: f64,
    x0: f64,
}

impl Broken {
    fn new() -> Self {
        Self {
            inner: Hs071,
            jacobian: None,
            x_u0: 5.0,
            x0: 1.0,
        }
    }
}

impl Problem for Broken {
    fn num_variables(&self) -> usize {
        4
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        self.inner.bounds(x_l, x_u, g_l, g_u);
        x_u[0] = self.x_u0;
    }
    fn initial_point(&self, x: &mut [f64]) {
        self.inner.initial_point(x);
        x[0] = self.x0;
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.jacobian
            .clone()
            .unwrap_or_else(|| self.inner.jacobian_structure())
    }
    fn objective(&mut self, x: &[f64], new_x: bool) -> Result<f64, EvalError> {
        self.inner.objective(x, new_x)
    }
    fn gradient(&mut self, x: &[f64], new_x: bool, grad: &mut [f64]) -> Result<(), EvalError> {
        self.inner.gradient(x, new_x, grad)
    }
    fn constraints(&mut self, x: &[f64], new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        self.inner.constraints(x, new_x, g)
    }
    fn jacobian_values(&mut self, x: &[f64], new_x: bool, v: &mut [f64]) -> Result<(), EvalError> {
        self.inner.jacobian_values(x, new_x, v)
    }
}

fn reason(problem: &mut Broken) -> String {
    match solve(problem, &Options::default(), None, None) {
        Err(SolveError::InvalidProblem { reason }) => reason,
        other => panic!("expected InvalidProblem, got {other:?}"),
    }
}

#[test]
fn jacobian_entry_out_of_range_is_refused() {
    let mut problem = Broken {
        jacobian: Some(vec![(0, 0), (2, 3)]),
        ..Broken::new()
    };
    assert!(reason(&mut problem).contains("entry 1 at (2, 3) is outside the 2 x 4"));
}

#[test]
fn nan_or_crossed_bounds_are_refused() {
    let mut problem = Broken {
        x_u0: f64::NAN,
        ..Broken::new()
    };
    assert!(reason(&mut problem).contains("x[0] is NaN"));
    let mut problem = Broken {
        x_u0: 0.5,
        ..Broken::new()
    };
    assert!(reason(&mut problem).contains("x_l[0] = 1 is above x_u[0] = 0.5"));
}

#[test]
fn non_finite_start_is_refused() {
    let mut problem = Broken {
        x0: f64::INFINITY,
        ..Broken::new()
    };
    assert!(reason(&mut problem).contains("x[0] = inf is not finite"));
}
