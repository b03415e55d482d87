//! Values and exact Jacobians of the forward dynamics and the impact map.
//!
//! Both maps solve a linear system `K(q) z = r(q, qd, u)` with the KKT matrix
//! `K = [M, -J^T; J, 0]`. With the residual `R(x, z) = K z - r`, the implicit-function
//! theorem gives `dz/dx = -K^-1 dR/dx` at the solution. `dR/dx` along the state
//! directions comes from one inverse-dynamics pass in dual numbers (`O(n)` in the
//! number of segments, no mass matrix in duals); the controls enter linearly through
//! the constant map `B`, so their columns are `K^-1 [B; 0]`. All solves reuse the
//! `f64` factorisations of `M` and of the Schur complement.

use crate::contact::{Axis, ContactSet, Stabilization};
use crate::dynamics::{backward_pass, forward_dynamics, impact, Data};
use crate::error::ModelError;
use crate::linalg::{ldl_pivoted_solve, ltdl_solve};
use crate::model::Model;
use gaitopt_ad::Dual;

/// Dual directions per pass of the dynamics residual (covers `2 nq = 18` in one pass).
const DYN_DIRS: usize = 18;
/// Dual directions per pass of the impact residual (covers `nq = 9` in one pass).
const IMP_DIRS: usize = 9;
/// Dual directions per pass of the residual along the velocities alone (`nq = 9`).
const VEL_DIRS: usize = 9;

/// Forward-dynamics values and Jacobians.
///
/// Jacobians are row-major with columns `[q (nq), qd (nq), controls (nu)]`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DynamicsJacobian {
    /// `qdd` (length `nq`).
    pub qdd: Vec<f64>,
    /// Contact forces, ground on body, in row order.
    pub forces: Vec<f64>,
    /// `d qdd / d [q, qd, u]`, `nq x (2 nq + nu)`.
    pub d_qdd: Vec<f64>,
    /// `d forces / d [q, qd, u]`, `n_rows x (2 nq + nu)`.
    pub d_forces: Vec<f64>,
}

/// Impact-map values and Jacobians.
///
/// Jacobians are row-major with columns `[q (nq), qd_minus (nq)]`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImpactJacobian {
    /// Post-impact velocities.
    pub qd_plus: Vec<f64>,
    /// Impulses, ground on body, in row order.
    pub impulses: Vec<f64>,
    /// `d qd_plus / d [q, qd_minus]`, `nq x 2 nq`.
    pub d_qd_plus: Vec<f64>,
    /// `d impulses / d [q, qd_minus]`, `n_rows x 2 nq`.
    pub d_impulses: Vec<f64>,
}

/// Preallocated workspace of [`forward_dynamics_jacobian`] and [`impact_jacobian`].
#[derive(Clone, Debug)]
pub struct JacobianWorkspace {
    data: Data<f64>,
    /// The residual's tangents along every state direction, and along the velocities
    /// alone (half as wide: [`forward_dynamics_weighted_rows_at_solution`]).
    dyn_t: Tangents<DYN_DIRS>,
    vel_t: Tangents<VEL_DIRS>,
    imp_data: Data<Dual<IMP_DIRS>>,
    iq: Vec<Dual<IMP_DIRS>>,
    iv: Vec<Dual<IMP_DIRS>>,
    idelta: Vec<Dual<IMP_DIRS>>,
    ilambda: Vec<Dual<IMP_DIRS>>,
    ir1: Vec<Dual<IMP_DIRS>>,
    ir2: Vec<Dual<IMP_DIRS>>,
    c1: Vec<f64>,
    c2: Vec<f64>,
    y: Vec<f64>,
    zq: Vec<f64>,
    zr: Vec<f64>,
    tmp: Vec<f64>,
    adjoints: Vec<f64>,
}

impl JacobianWorkspace {
    /// Allocates the workspace for `model`.
    pub fn new(model: &Model) -> Self {
        let nq = model.nq();
        let rows = model.max_contact_rows().max(2 * model.points().len());
        JacobianWorkspace {
            data: Data::new(model),
            dyn_t: Tangents::new(model, rows),
            vel_t: Tangents::new(model, rows),
            imp_data: Data::new(model),
            iq: vec![Dual::default(); nq],
            iv: vec![Dual::default(); nq],
            idelta: vec![Dual::default(); nq],
            ilambda: vec![Dual::default(); rows],
            ir1: vec![Dual::default(); nq],
            ir2: vec![Dual::default(); rows],
            c1: vec![0.0; nq],
            c2: vec![0.0; rows],
            y: vec![0.0; nq],
            zq: vec![0.0; nq],
            zr: vec![0.0; rows],
            tmp: vec![0.0; rows],
            adjoints: Vec::new(),
        }
    }
}

/// Solves `[M, -J^T; J, 0] [zq; zr] = -[c1; c2]` for the workspace's `c1` and `c2` into
/// its `zq` and `zr`, with the factorisations of its last `f64` evaluation (`data`).
fn kkt_solve(model: &Model, ws: &mut JacobianWorkspace) {
    let JacobianWorkspace {
        data,
        c1,
        c2,
        y,
        zq,
        zr,
        tmp,
        ..
    } = ws;
    let nq = model.nq();
    let nr = data.n_rows;
    y.copy_from_slice(c1);
    ltdl_solve(&data.factor, nq, model.coordinate_parents(), y);
    for r in 0..nr {
        let jr = &data.jac[r * nq..(r + 1) * nq];
        zr[r] = jr.iter().zip(y.iter()).map(|(a, b)| a * b).sum::<f64>() - c2[r];
    }
    ldl_pivoted_solve(
        &data.schur[..nr * nr],
        nr,
        &data.perm[..nr],
        &mut zr[..nr],
        &mut tmp[..nr],
    );
    for k in 0..nq {
        zq[k] = -y[k];
    }
    for r in 0..nr {
        let xr = &data.x[r * nq..(r + 1) * nq];
        for k in 0..nq {
            zq[k] += xr[k] * zr[r];
        }
    }
}

/// Stores column `col` of the two Jacobian blocks.
fn store_column(d_a: &mut [f64], d_b: &mut [f64], ncol: usize, col: usize, a: &[f64], b: &[f64]) {
    for (i, v) in a.iter().enumerate() {
        d_a[i * ncol + col] = *v;
    }
    for (i, v) in b.iter().enumerate() {
        d_b[i * ncol + col] = *v;
    }
}

/// Forward dynamics in `f64` with exact Jacobians with respect to `q`, `qd` and the
/// controls (see [`DynamicsJacobian`]); values equal [`forward_dynamics`]'s.
///
/// # Errors
/// As [`forward_dynamics`].
#[allow(clippy::too_many_arguments)]
pub fn forward_dynamics_jacobian(
    model: &Model,
    ws: &mut JacobianWorkspace,
    q: &[f64],
    qd: &[f64],
    controls: &[f64],
    contacts: &ContactSet,
    stab: Stabilization,
    out: &mut DynamicsJacobian,
) -> Result<(), ModelError> {
    forward_dynamics(model, &mut ws.data, q, qd, controls, contacts, stab)?;
    let nq = model.nq();
    let nu = model.n_controls();
    let nr = contacts.n_rows();
    let ncol = 2 * nq + nu;
    out.qdd.clear();
    out.qdd.extend_from_slice(&ws.data.qdd);
    out.forces.clear();
    out.forces.extend_from_slice(&ws.data.contact_forces);
    out.d_qdd.resize(nq * ncol, 0.0);
    out.d_forces.resize(nr * ncol, 0.0);
    let mut start = 0;
    while start < 2 * nq {
        let end = (start + DYN_DIRS).min(2 * nq);
        let sol = (&ws.data.qdd[..], &ws.data.contact_forces[..]);
        ws.dyn_t
            .residual(model, q, qd, sol, contacts, stab, start..end);
        for j in start..end {
            for k in 0..nq {
                ws.c1[k] = ws.dyn_t.r1[k].eps[j - start];
            }
            for r in 0..nr {
                ws.c2[r] = ws.dyn_t.r2[r].eps[j - start];
            }
            kkt_solve(model, ws);
            store_column(
                &mut out.d_qdd,
                &mut out.d_forces,
                ncol,
                j,
                &ws.zq,
                &ws.zr[..nr],
            );
        }
        start = end;
    }
    // Controls: R1 = ... - B u, so dR1/du = -B and dz/du = -K^-1 [-B; 0].
    let map = model.control_map();
    for c in ws.c2.iter_mut() {
        *c = 0.0;
    }
    for u in 0..nu {
        for k in 0..nq {
            ws.c1[k] = -map[k * nu + u];
        }
        kkt_solve(model, ws);
        store_column(
            &mut out.d_qdd,
            &mut out.d_forces,
            ncol,
            2 * nq + u,
            &ws.zq,
            &ws.zr[..nr],
        );
    }
    Ok(())
}

/// Dual copies, in `N` directions, of the state, of a solution `[qdd; forces]` held
/// constant (the residual is differentiated at fixed `z`) and of the residual.
#[derive(Clone, Debug)]
struct Tangents<const N: usize> {
    data: Data<Dual<N>>,
    q: Vec<Dual<N>>,
    qd: Vec<Dual<N>>,
    qdd: Vec<Dual<N>>,
    forces: Vec<Dual<N>>,
    /// Equations of motion.
    r1: Vec<Dual<N>>,
    /// Contact rows.
    r2: Vec<Dual<N>>,
}

impl<const N: usize> Tangents<N> {
    fn new(model: &Model, rows: usize) -> Self {
        let nq = model.nq();
        Self {
            data: Data::new(model),
            q: vec![Dual::default(); nq],
            qd: vec![Dual::default(); nq],
            qdd: vec![Dual::default(); nq],
            forces: vec![Dual::default(); rows],
            r1: vec![Dual::default(); nq],
            r2: vec![Dual::default(); rows],
        }
    }

    /// The residual's derivatives along the state directions `dirs` (at most `N` of the
    /// `2 nq`) into `r1` and `r2`, at `(q, qd)` and the solution `sol = (qdd, forces)`: one
    /// inverse-dynamics pass in dual numbers.
    #[allow(clippy::too_many_arguments)]
    fn residual(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        sol: (&[f64], &[f64]),
        contacts: &ContactSet,
        stab: Stabilization,
        dirs: std::ops::Range<usize>,
    ) {
        debug_assert!(dirs.len() <= N);
        let nq = model.nq();
        let nr = contacts.n_rows();
        let alpha = stab.alpha;
        let seed = |v: f64, i: usize| {
            if dirs.contains(&i) {
                Dual::variable(v, i - dirs.start)
            } else {
                Dual::constant(v)
            }
        };
        for k in 0..nq {
            self.q[k] = seed(q[k], k);
            self.qd[k] = seed(qd[k], nq + k);
            self.qdd[k] = Dual::constant(sol.0[k]);
        }
        for r in 0..nr {
            self.forces[r] = Dual::constant(sol.1[r]);
        }
        let d = &mut self.data;
        d.kin
            .compute(model, &self.q, Some(&self.qd), Some(&self.qdd));
        backward_pass(
            model,
            d,
            model.gravity(),
            contacts,
            &self.forces[..nr],
            &mut self.r1,
        );
        for (r, row) in contacts.rows().iter().enumerate() {
            let pk = d.kin.point(model, row.point);
            self.r2[r] = match row.axis {
                Axis::X => pk.acc[0] + pk.vel[0] * (2.0 * alpha),
                Axis::Y => {
                    pk.acc[1]
                        + pk.vel[1] * (2.0 * alpha)
                        + (pk.pos[1] + self.q[1]) * (alpha * alpha)
                }
            };
        }
    }

    /// `out[i][j] = -a_i' dR1/dx_j + b_i' dR2/dx_j` for the columns `j` of `dirs`, passes
    /// of at most `N` directions, each adjoint `[a_i; b_i]` (`nq + n_rows`) of `adjoints`.
    #[allow(clippy::too_many_arguments)]
    fn weighted_columns(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        sol: (&[f64], &[f64]),
        contacts: &ContactSet,
        stab: Stabilization,
        dirs: std::ops::Range<usize>,
        adjoints: &[f64],
        out: &mut [f64],
    ) {
        let nq = model.nq();
        let nr = contacts.n_rows();
        let nw = nq + nr;
        let ncol = 2 * nq + model.n_controls();
        let mut start = dirs.start;
        while start < dirs.end {
            let end = (start + N).min(dirs.end);
            self.residual(model, q, qd, sol, contacts, stab, start..end);
            for (i, ab) in adjoints.chunks(nw).enumerate() {
                let (a, b) = ab.split_at(nq);
                let row = &mut out[i * ncol..(i + 1) * ncol];
                for j in start..end {
                    let mut v = 0.0;
                    for k in 0..nq {
                        v -= a[k] * self.r1[k].eps[j - start];
                    }
                    for r in 0..nr {
                        v += b[r] * self.r2[r].eps[j - start];
                    }
                    row[j] = v;
                }
            }
            start = end;
        }
    }
}

/// Weighted rows of the forward-dynamics Jacobian without the Jacobian: for each of the
/// `m` weight vectors `w_i` on `[qdd; forces]` (`weights` holds them one after another,
/// `nq + n_rows` each), `out[i] = w_i' d[qdd; forces] / d[q, qd, u]` (`m x (2 nq + nu)`,
/// row-major, columns as [`DynamicsJacobian`]).
///
/// With the columns `z_c = -K^-1 c_c` of the Jacobian, `w' z_c = -mu' c_c` for the
/// adjoint `mu = K^-T w`: one KKT solve per weight vector instead of one per column
/// (`K^T [a; b] = w` is `K [a; -b] = [w_q; -w_f]`, so the same factorisations serve).
///
/// # Errors
/// As [`forward_dynamics`]; `weights` must hold a whole number of vectors.
#[allow(clippy::too_many_arguments)]
pub fn forward_dynamics_weighted_jacobian(
    model: &Model,
    ws: &mut JacobianWorkspace,
    q: &[f64],
    qd: &[f64],
    controls: &[f64],
    contacts: &ContactSet,
    stab: Stabilization,
    weights: &[f64],
    out: &mut Vec<f64>,
) -> Result<(), ModelError> {
    forward_dynamics(model, &mut ws.data, q, qd, controls, contacts, stab)?;
    let nq = model.nq();
    let nu = model.n_controls();
    let nr = contacts.n_rows();
    let nw = nq + nr;
    let ncol = 2 * nq + nu;
    if weights.len() % nw != 0 {
        return Err(ModelError::Dimension {
            argument: "weights (a multiple of nq + contact rows)",
            expected: nw * (weights.len() / nw + 1),
            got: weights.len(),
        });
    }
    let m = weights.len() / nw;
    out.clear();
    out.resize(m * ncol, 0.0);
    // the adjoints first, from the f64 factorisations
    let mut adjoints = std::mem::take(&mut ws.adjoints);
    adjoints.clear();
    for w in weights.chunks(nw) {
        for k in 0..nq {
            ws.c1[k] = -w[k];
        }
        ws.c2[..nr].copy_from_slice(&w[nq..]);
        kkt_solve(model, ws);
        adjoints.extend_from_slice(&ws.zq);
        adjoints.extend_from_slice(&ws.zr[..nr]);
    }
    ws.adjoints = adjoints;
    weighted_rows(model, ws, q, qd, contacts, stab, false, out);
    Ok(())
}

/// The weighted rows of [`forward_dynamics_weighted_jacobian`]'s last call, re-evaluated
/// at `(q, qd)` with that call's solution `[qdd; forces]` and adjoints held fixed: the
/// rows `-mu' dR/d[q, qd, u]` of the residual `R = K(q) z - r(q, qd, u)` at the old `z`.
///
/// `K` depends on `q` alone, so along the velocities (the same `q` as that call) the
/// derivative of these rows is the derivative of the weighted Jacobian itself in its
/// velocity columns: `d2 (w' z) / dqd dqd = -mu' d2R/dqd2`, with no term through `z`.
/// That is what the dynamics curvature needs, for a residual pass in the velocity
/// directions alone instead of a whole forward-dynamics solve. Only the velocity and
/// control columns of `out` are written (the position columns, which would miss the term
/// through `z`, `-mu' dK/dq dz/dqd`, keep what they held).
///
/// # Panics
/// If `out` does not hold that call's number of rows (`m x (2 nq + nu)`).
pub fn forward_dynamics_weighted_rows_at_solution(
    model: &Model,
    ws: &mut JacobianWorkspace,
    q: &[f64],
    qd: &[f64],
    contacts: &ContactSet,
    stab: Stabilization,
    out: &mut [f64],
) {
    weighted_rows(model, ws, q, qd, contacts, stab, true, out);
}

/// `out[i] = -mu_i' dR/d[q, qd, u]` for the adjoints in `ws.adjoints` at the solution in
/// `ws.data`, the residual's tangents taken at `(q, qd)`; with `velocities_only`, the
/// velocity and control columns alone.
#[allow(clippy::too_many_arguments)]
fn weighted_rows(
    model: &Model,
    ws: &mut JacobianWorkspace,
    q: &[f64],
    qd: &[f64],
    contacts: &ContactSet,
    stab: Stabilization,
    velocities_only: bool,
    out: &mut [f64],
) {
    let nq = model.nq();
    let nu = model.n_controls();
    let nr = contacts.n_rows();
    let nw = nq + nr;
    let ncol = 2 * nq + nu;
    let adjoints = std::mem::take(&mut ws.adjoints);
    assert_eq!(out.len(), adjoints.len() / nw * ncol, "weighted rows");
    let sol = (&ws.data.qdd[..], &ws.data.contact_forces[..]);
    if velocities_only {
        let t = &mut ws.vel_t;
        t.weighted_columns(
            model,
            q,
            qd,
            sol,
            contacts,
            stab,
            nq..2 * nq,
            &adjoints,
            out,
        );
    } else {
        let t = &mut ws.dyn_t;
        t.weighted_columns(model, q, qd, sol, contacts, stab, 0..2 * nq, &adjoints, out);
    }
    // controls: c = -[B_u; 0], so w' z_u = a' B_u
    let map = model.control_map();
    for (i, ab) in adjoints.chunks(nw).enumerate() {
        let a = &ab[..nq];
        for u in 0..nu {
            out[i * ncol + 2 * nq + u] = (0..nq).map(|k| a[k] * map[k * nu + u]).sum();
        }
    }
    ws.adjoints = adjoints;
}

/// The impact map in `f64` with exact Jacobians with respect to `q` and `qd_minus`
/// (see [`ImpactJacobian`]); values equal [`impact`]'s.
///
/// # Errors
/// As [`impact`].
pub fn impact_jacobian(
    model: &Model,
    ws: &mut JacobianWorkspace,
    q: &[f64],
    qd_minus: &[f64],
    contacts: &ContactSet,
    out: &mut ImpactJacobian,
) -> Result<(), ModelError> {
    impact(model, &mut ws.data, q, qd_minus, contacts)?;
    let nq = model.nq();
    let nr = contacts.n_rows();
    let ncol = 2 * nq;
    out.qd_plus.clear();
    out.qd_plus.extend_from_slice(&ws.data.qd_plus);
    out.impulses.clear();
    out.impulses.extend_from_slice(&ws.data.impulses);
    out.d_qd_plus.resize(nq * ncol, 0.0);
    out.d_impulses.resize(nr * ncol, 0.0);
    for k in 0..nq {
        ws.iv[k] = Dual::constant(ws.data.qd_plus[k]);
        ws.idelta[k] = Dual::constant(ws.data.qd_plus[k] - qd_minus[k]);
    }
    for r in 0..nr {
        ws.ilambda[r] = Dual::constant(ws.data.impulses[r]);
    }
    // R1 = M(q) (qd+ - qd-) - J^T Lambda, R2 = J(q) qd+.
    let mut start = 0;
    while start < nq {
        let end = (start + IMP_DIRS).min(nq);
        for k in 0..nq {
            ws.iq[k] = if (start..end).contains(&k) {
                Dual::variable(q[k], k - start)
            } else {
                Dual::constant(q[k])
            };
        }
        let d = &mut ws.imp_data;
        d.kin.compute(model, &ws.iq, None, Some(&ws.idelta));
        backward_pass(model, d, 0.0, contacts, &ws.ilambda[..nr], &mut ws.ir1);
        d.kin.compute(model, &ws.iq, Some(&ws.iv), None);
        for (r, row) in contacts.rows().iter().enumerate() {
            let v = d.kin.point(model, row.point).vel;
            ws.ir2[r] = match row.axis {
                Axis::X => v[0],
                Axis::Y => v[1],
            };
        }
        for j in start..end {
            for k in 0..nq {
                ws.c1[k] = ws.ir1[k].eps[j - start];
            }
            for r in 0..nr {
                ws.c2[r] = ws.ir2[r].eps[j - start];
            }
            kkt_solve(model, ws);
            store_column(
                &mut out.d_qd_plus,
                &mut out.d_impulses,
                ncol,
                j,
                &ws.zq,
                &ws.zr[..nr],
            );
        }
        start = end;
    }
    // qd_minus: dR1/dqd- = -M, dR2/dqd- = 0.
    for c in ws.c2.iter_mut() {
        *c = 0.0;
    }
    for j in 0..nq {
        for k in 0..nq {
            ws.c1[k] = -ws.data.mass[k * nq + j];
        }
        kkt_solve(model, ws);
        store_column(
            &mut out.d_qd_plus,
            &mut out.d_impulses,
            ncol,
            nq + j,
            &ws.zq,
            &ws.zr[..nr],
        );
    }
    Ok(())
}
