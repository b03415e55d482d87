//! A small problem with a known solution, to check that Ipopt is installed, linked and
//! driven correctly: Hock & Schittkowski problem 71, the example shipped with Ipopt.
//!
//! ```text
//! minimise    x1 x4 (x1 + x2 + x3) + x3
//! subject to  x1 x2 x3 x4 >= 25
//!             x1² + x2² + x3² + x4² = 40
//!             1 <= x1, x2, x3, x4 <= 5,    starting from (1, 5, 5, 1)
//! ```

use crate::problem::{EvalError, Problem};

/// Objective value at the optimum of HS071 (from its KKT conditions, solved to 1e-15).
///
/// With Ipopt's default `bound_relax_factor` (1e-8) the reported objective is about 1.5e-7
/// lower, since `x1` then sits at `1 - 1e-8` inside Ipopt.
pub const HS071_OBJECTIVE: f64 = 17.014_017_289_156_3;

/// The optimum of HS071; the lower bound of `x1` is active.
pub const HS071_X: [f64; 4] = [
    1.0,
    4.742_999_637_264_417,
    3.821_149_984_184_874,
    1.379_408_293_172_672,
];

/// HS071 with exact first and second derivatives.
#[derive(Debug, Clone, Copy, Default)]
pub struct Hs071;

impl Problem for Hs071 {
    fn num_variables(&self) -> usize {
        4
    }

    fn num_constraints(&self) -> usize {
        2
    }

    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        x_l.fill(1.0);
        x_u.fill(5.0);
        g_l.copy_from_slice(&[25.0, 40.0]);
        g_u.copy_from_slice(&[f64::INFINITY, 40.0]);
    }

    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&[1.0, 5.0, 5.0, 1.0]);
    }

    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        (0..2)
            .flat_map(|row| (0..4).map(move |col| (row, col)))
            .collect()
    }

    fn objective(&mut self, x: &[f64], _new_x: bool) -> Result<f64, EvalError> {
        Ok(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
    }

    fn gradient(&mut self, x: &[f64], _new_x: bool, grad: &mut [f64]) -> Result<(), EvalError> {
        grad[0] = x[3] * (2.0 * x[0] + x[1] + x[2]);
        grad[1] = x[0] * x[3];
        grad[2] = x[0] * x[3] + 1.0;
        grad[3] = x[0] * (x[0] + x[1] + x[2]);
        Ok(())
    }

    fn constraints(&mut self, x: &[f64], _new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = x[0] * x[1] * x[2] * x[3];
        g[1] = x.iter().map(|v| v * v).sum();
        Ok(())
    }

    fn jacobian_values(
        &mut self,
        x: &[f64],
        _new_x: bool,
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        values.copy_from_slice(&[
            x[1] * x[2] * x[3],
            x[0] * x[2] * x[3],
            x[0] * x[1] * x[3],
            x[0] * x[1] * x[2],
            2.0 * x[0],
            2.0 * x[1],
            2.0 * x[2],
            2.0 * x[3],
        ]);
        Ok(())
    }

    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        Some(
            (0..4)
                .flat_map(|row| (0..=row).map(move |col| (row, col)))
                .collect(),
        )
    }

    fn hessian_values(
        &mut self,
        x: &[f64],
        _new_x: bool,
        obj_factor: f64,
        mult_g: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        let (s, l0, l1) = (obj_factor, mult_g[0], mult_g[1]);
        // Row by row, lower triangle: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) ...
        values.copy_from_slice(&[
            s * 2.0 * x[3] + l1 * 2.0,
            s * x[3] + l0 * x[2] * x[3],
            l1 * 2.0,
            s * x[3] + l0 * x[1] * x[3],
            l0 * x[0] * x[3],
            l1 * 2.0,
            s * (2.0 * x[0] + x[1] + x[2]) + l0 * x[1] * x[2],
            s * x[0] + l0 * x[0] * x[2],
            s * x[0] + l0 * x[0] * x[1],
            l1 * 2.0,
        ]);
        Ok(())
    }
}
