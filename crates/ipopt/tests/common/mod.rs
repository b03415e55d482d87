//! Fixtures shared by the integration tests: HS071 and variants of it, a problem without
//! constraints and one without a feasible point.

#![allow(dead_code)] // each test binary uses a different part

use gaitopt_ipopt::check::{Hs071, HS071_OBJECTIVE, HS071_X};
use gaitopt_ipopt::{EvalError, Options, Problem, SolveResult, Status};

/// HS071's optimum (objective 17.0140173, x = [1, 4.74299963, 3.82114998, 1.37940829]).
pub const OBJECTIVE: f64 = HS071_OBJECTIVE;
pub const X: [f64; 4] = HS071_X;

/// Options for an accurate HS071 solve: tight tolerance, and no bound relaxation so that
/// the reported objective is the one at the returned `x`.
pub fn tight() -> Options {
    Options {
        tol: 1e-10,
        bound_relax_factor: 0.0,
        ..Options::default()
    }
}

/// Asserts a successful solve at HS071's optimum to within `tol`.
pub fn assert_hs071_optimum(result: &SolveResult, tol: f64) {
    assert_eq!(result.status, Status::SolveSucceeded, "{result:?}");
    assert!(
        (result.objective - OBJECTIVE).abs() < tol,
        "objective {} vs {OBJECTIVE}",
        result.objective
    );
    for (j, (got, want)) in result.x.iter().zip(X).enumerate() {
        assert!((got - want).abs() < tol, "x[{j}] = {got} vs {want}");
    }
    assert!(
        (result.g[1] - 40.0).abs() < tol,
        "equality constraint: {}",
        result.g[1]
    );
    assert!(
        result.g[0] >= 25.0 - tol,
        "inequality constraint: {}",
        result.g[0]
    );
}

/// Forwards every callback to `inner`, for wrappers that change one behaviour.
macro_rules! delegate_problem {
    () => {
        fn num_variables(&self) -> usize {
            self.inner.num_variables()
        }
        fn num_constraints(&self) -> usize {
            self.inner.num_constraints()
        }
        fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
            self.inner.bounds(x_l, x_u, g_l, g_u)
        }
        fn jacobian_structure(&self) -> Vec<(usize, usize)> {
            self.inner.jacobian_structure()
        }
        fn gradient(&mut self, x: &[f64], new_x: bool, grad: &mut [f64]) -> Result<(), EvalError> {
            self.inner.gradient(x, new_x, grad)
        }
        fn constraints(&mut self, x: &[f64], new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
            self.inner.constraints(x, new_x, g)
        }
        fn jacobian_values(
            &mut self,
            x: &[f64],
            new_x: bool,
            v: &mut [f64],
        ) -> Result<(), EvalError> {
            self.inner.jacobian_values(x, new_x, v)
        }
    };
}

/// HS071 without second derivatives: `hessian_structure` is `None`, so Ipopt must use its
/// limited-memory approximation and never call `hessian_values`.
pub struct NoHessian {
    pub inner: Hs071,
}

impl Problem for NoHessian {
    delegate_problem!();

    fn initial_point(&self, x: &mut [f64]) {
        self.inner.initial_point(x)
    }

    fn objective(&mut self, x: &[f64], new_x: bool) -> Result<f64, EvalError> {
        self.inner.objective(x, new_x)
    }
}

/// What [`Faulty`] does at its chosen objective call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fault {
    Panic,
    Error,
}

/// HS071 whose objective panics or fails on call number `at` (0-based) and counts every
/// objective call, so tests can check it is not called after the fault.
pub struct Faulty {
    pub inner: Hs071,
    pub fault: Fault,
    pub at: usize,
    pub calls: usize,
}

impl Faulty {
    pub fn new(fault: Fault, at: usize) -> Self {
        Self {
            inner: Hs071,
            fault,
            at,
            calls: 0,
        }
    }
}

impl Problem for Faulty {
    delegate_problem!();

    fn initial_point(&self, x: &mut [f64]) {
        self.inner.initial_point(x)
    }

    fn objective(&mut self, x: &[f64], new_x: bool) -> Result<f64, EvalError> {
        let call = self.calls;
        self.calls += 1;
        if call == self.at {
            match self.fault {
                Fault::Panic => panic!("objective exploded at call {call}"),
                Fault::Error => return Err(format!("muscle model undefined at call {call}").into()),
            }
        }
        self.inner.objective(x, new_x)
    }

    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        self.inner.hessian_structure()
    }

    fn hessian_values(
        &mut self,
        x: &[f64],
        new_x: bool,
        obj_factor: f64,
        mult_g: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        self.inner
            .hessian_values(x, new_x, obj_factor, mult_g, values)
    }
}

/// HS071 started from a given point (e.g. an earlier solution, for warm starts).
pub struct StartedAt {
    pub inner: Hs071,
    pub x0: Vec<f64>,
}

impl Problem for StartedAt {
    delegate_problem!();

    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.x0)
    }

    fn objective(&mut self, x: &[f64], new_x: bool) -> Result<f64, EvalError> {
        self.inner.objective(x, new_x)
    }

    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        self.inner.hessian_structure()
    }

    fn hessian_values(
        &mut self,
        x: &[f64],
        new_x: bool,
        obj_factor: f64,
        mult_g: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        self.inner
            .hessian_values(x, new_x, obj_factor, mult_g, values)
    }
}

/// No point satisfies both constraints:
///
/// ```text
/// minimise (x1 - 1)² + (x2 - 1)²  s.t.  x1² + x2² <= 1,  x1 + x2 >= 3
/// ```
pub struct Infeasible;

impl Problem for Infeasible {
    fn num_variables(&self) -> usize {
        2
    }

    fn num_constraints(&self) -> usize {
        2
    }

    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        x_l.fill(f64::NEG_INFINITY);
        x_u.fill(f64::INFINITY);
        g_l.copy_from_slice(&[f64::NEG_INFINITY, 3.0]);
        g_u.copy_from_slice(&[1.0, f64::INFINITY]);
    }

    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&[0.5, 0.5]);
    }

    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        vec![(0, 0), (0, 1), (1, 0), (1, 1)]
    }

    fn objective(&mut self, x: &[f64], _new_x: bool) -> Result<f64, EvalError> {
        Ok((x[0] - 1.0).powi(2) + (x[1] - 1.0).powi(2))
    }

    fn gradient(&mut self, x: &[f64], _new_x: bool, grad: &mut [f64]) -> Result<(), EvalError> {
        grad[0] = 2.0 * (x[0] - 1.0);
        grad[1] = 2.0 * (x[1] - 1.0);
        Ok(())
    }

    fn constraints(&mut self, x: &[f64], _new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = x[0] * x[0] + x[1] * x[1];
        g[1] = x[0] + x[1];
        Ok(())
    }

    fn jacobian_values(&mut self, x: &[f64], _new_x: bool, v: &mut [f64]) -> Result<(), EvalError> {
        v.copy_from_slice(&[2.0 * x[0], 2.0 * x[1], 1.0, 1.0]);
        Ok(())
    }

    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        Some(vec![(0, 0), (1, 1)])
    }

    fn hessian_values(
        &mut self,
        _x: &[f64],
        _new_x: bool,
        obj_factor: f64,
        mult_g: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        values.fill(2.0 * obj_factor + 2.0 * mult_g[0]);
        Ok(())
    }
}

/// The Rosenbrock function, unconstrained (m = 0) and unbounded; minimum 0 at (1, 1).
pub struct Rosenbrock;

impl Problem for Rosenbrock {
    fn num_variables(&self) -> usize {
        2
    }

    fn num_constraints(&self) -> usize {
        0
    }

    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], _g_l: &mut [f64], _g_u: &mut [f64]) {
        x_l.fill(f64::NEG_INFINITY);
        x_u.fill(f64::INFINITY);
    }

    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&[-1.2, 1.0]);
    }

    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        Vec::new()
    }

    fn objective(&mut self, x: &[f64], _new_x: bool) -> Result<f64, EvalError> {
        Ok(100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2))
    }

    fn gradient(&mut self, x: &[f64], _new_x: bool, grad: &mut [f64]) -> Result<(), EvalError> {
        grad[0] = -400.0 * x[0] * (x[1] - x[0] * x[0]) - 2.0 * (1.0 - x[0]);
        grad[1] = 200.0 * (x[1] - x[0] * x[0]);
        Ok(())
    }

    fn constraints(&mut self, _x: &[f64], _new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        assert!(g.is_empty());
        Ok(())
    }

    fn jacobian_values(
        &mut self,
        _x: &[f64],
        _new_x: bool,
        v: &mut [f64],
    ) -> Result<(), EvalError> {
        assert!(v.is_empty());
        Ok(())
    }

    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        Some(vec![(0, 0), (1, 0), (1, 1)])
    }

    fn hessian_values(
        &mut self,
        x: &[f64],
        _new_x: bool,
        obj_factor: f64,
        mult_g: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        assert!(mult_g.is_empty());
        values[0] = obj_factor * (1200.0 * x[0] * x[0] - 400.0 * x[1] + 2.0);
        values[1] = obj_factor * (-400.0 * x[0]);
        values[2] = obj_factor * 200.0;
        Ok(())
    }
}
