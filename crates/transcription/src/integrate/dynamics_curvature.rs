//! The dynamics' curvature for the second-order pass: forward differences of the
//! weighted dynamics Jacobian along the state directions (the dynamics are linear in the
//! controls, so these hold every second derivative a weighted sum of `[qdd; forces]`
//! has), and its split into the state-state and state-control weights of the chain rule.

use crate::problem::GaitProblem;
use gaitopt_model::ModelError;

/// Relative step of the forward differences of the dynamics Jacobian.
const FD_STEP: f64 = 1e-7;

/// Buffers of [`weighted_curvature`].
#[derive(Clone, Debug, Default)]
pub(crate) struct FdBuffers {
    xp: Vec<f64>,
    base_rows: Vec<f64>,
    rows: Vec<f64>,
}

impl FdBuffers {
    /// The weighted rows at the base point of the last [`weighted_curvature`]
    /// (`m x (nx + nu)`): its first derivatives.
    pub(crate) fn base_rows(&self) -> &[f64] {
        &self.base_rows
    }
}

/// Forward differences of the weighted dynamics Jacobian along the state directions at
/// `(x, u)`: for each of the weight vectors `w_i` on `[qdd; forces]` (`nq + n_rows` each,
/// one after another), `out[(i nx + j) ncol + c] = d (w_i' d[qdd; forces] / d[x, u]_c) / d x_j`
/// (`ncol = nx + nu`). The dynamics are linear in the controls, so these hold every second
/// derivative the weights see. A position direction costs one weighted Jacobian (one KKT
/// solve per weight vector, [`gaitopt_model::forward_dynamics_weighted_jacobian`]); a
/// velocity direction only a residual pass at the base point's solution
/// ([`gaitopt_model::forward_dynamics_weighted_rows_at_solution`]), for its
/// velocity-velocity block, its velocity-position block being the position directions'
/// transposed (the curvature in the state is symmetric) and its control block zero.
#[allow(clippy::too_many_arguments)]
pub(crate) fn weighted_curvature(
    dyn_: &mut crate::dynamics::StageDynamics,
    problem: &GaitProblem,
    contacts: &gaitopt_model::ContactSet,
    x: &[f64],
    u: &[f64],
    weights: &[f64],
    fd: &mut FdBuffers,
    out: &mut Vec<f64>,
) -> Result<(), ModelError> {
    let nx = x.len();
    let nq = nx / 2;
    dyn_.weighted_jacobian(problem, contacts, x, u, weights, &mut fd.base_rows)?;
    let ncol = nx + problem.nu();
    let m = fd.base_rows.len() / ncol;
    out.clear();
    out.resize(m * nx * ncol, 0.0);
    let diff =
        |out: &mut [f64], fd: &FdBuffers, j: usize, hj: f64, cols: std::ops::Range<usize>| {
            for i in 0..m {
                let dst = &mut out[(i * nx + j) * ncol..(i * nx + j + 1) * ncol];
                let (a, b) = (
                    &fd.rows[i * ncol..(i + 1) * ncol],
                    &fd.base_rows[i * ncol..(i + 1) * ncol],
                );
                for c in cols.clone() {
                    dst[c] = (a[c] - b[c]) / hj;
                }
            }
        };
    // along the velocities first, while the dynamics' solution and adjoints are the base
    // point's: `K` does not depend on the velocities, so the velocity-velocity block is
    // the residual's curvature at that solution (no forward-dynamics solve), the control
    // columns' is zero (`w' dz/du = mu(q)' B`), and the velocity-position block is the
    // position directions' by symmetry (below)
    for j in nq..nx {
        let hj = FD_STEP * (1.0 + x[j].abs());
        fd.xp.clear();
        fd.xp.extend_from_slice(x);
        fd.xp[j] += hj;
        fd.rows.resize(fd.base_rows.len(), 0.0);
        dyn_.weighted_rows_at_solution(problem, contacts, &fd.xp, &mut fd.rows);
        diff(out, fd, j, hj, nq..nx);
    }
    for j in 0..nq {
        let hj = FD_STEP * (1.0 + x[j].abs());
        fd.xp.clear();
        fd.xp.extend_from_slice(x);
        fd.xp[j] += hj;
        dyn_.weighted_jacobian(problem, contacts, &fd.xp, u, weights, &mut fd.rows)?;
        diff(out, fd, j, hj, 0..ncol);
    }
    for i in 0..m {
        for j in nq..nx {
            for c in 0..nq {
                out[(i * nx + j) * ncol + c] = out[(i * nx + c) * ncol + j];
            }
        }
    }
    Ok(())
}

/// Adds one weight vector's curvature `t` (`nx x (nx + nu)`, from [`weighted_curvature`])
/// to `w_xx` (`nx x nx`, symmetrised) and `w_xu` (`nx x nu`).
pub(crate) fn add_curvature(t: &[f64], nx: usize, nu: usize, w_xx: &mut [f64], w_xu: &mut [f64]) {
    let ncol = nx + nu;
    for j in 0..nx {
        let row = &t[j * ncol..(j + 1) * ncol];
        for c in 0..nx {
            let v = 0.5 * row[c];
            w_xx[j * nx + c] += v;
            w_xx[c * nx + j] += v;
        }
        for c in 0..nu {
            w_xu[j * nu + c] += row[nx + c];
        }
    }
}
