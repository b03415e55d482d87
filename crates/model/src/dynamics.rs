//! Equations of motion: mass matrix, bias forces, joint torques, constrained forward
//! dynamics and the inelastic impact map.
//!
//! Unconstrained equations (Kane's form, exact for any planar tree):
//! `M(q) qdd + h(q, qd) = tau(u) + J(q)^T f`, where `M = sum_i m_i Jc_i^T Jc_i +
//! I_i Jw_i^T Jw_i`, `h = sum_i m_i Jc_i^T (Jcdot_i qd + g e_y)` and `f` are the contact
//! forces (ground on body). Contact rows add `J qdd = -gamma`, solved through the Schur
//! complement `S = J M^-1 J^T`.

use crate::contact::{Axis, ContactSet, Stabilization};
use crate::error::ModelError;
use crate::kinematics::{cross, Kinematics};
use crate::linalg::{
    ldl_pivoted_in_place, ldl_pivoted_solve, ltdl_in_place, ltdl_solve, MASS_PIVOT_TOLERANCE,
    SCHUR_PIVOT_TOLERANCE,
};
use crate::model::Model;
use gaitopt_ad::Scalar;

/// Workspace and results of the dynamics algorithms, preallocated for one model.
///
/// The algorithms write their results into the public fields; the rest is scratch
/// that can be inspected through the accessors after a call.
#[derive(Clone, Debug)]
pub struct Data<S> {
    /// Generalised accelerations from [`forward_dynamics`] (length `nq`).
    pub qdd: Vec<S>,
    /// Contact forces from [`forward_dynamics`], ground on body, one per row of the
    /// contact set in [`ContactSet::rows`] order.
    pub contact_forces: Vec<S>,
    /// Post-impact velocities from [`impact`] (length `nq`).
    pub qd_plus: Vec<S>,
    /// Contact impulses from [`impact`], ground on body, one per row.
    pub impulses: Vec<S>,
    pub(crate) kin: Kinematics<S>,
    pub(crate) mass: Vec<S>,
    pub(crate) factor: Vec<S>,
    pub(crate) bias: Vec<S>,
    pub(crate) tau: Vec<S>,
    pub(crate) a0: Vec<S>,
    pub(crate) jac: Vec<S>,
    pub(crate) x: Vec<S>,
    pub(crate) schur: Vec<S>,
    pub(crate) perm: Vec<usize>,
    pub(crate) rows_tmp: Vec<S>,
    pub(crate) rows_tmp2: Vec<S>,
    sub_s1: Vec<[S; 2]>,
    sub_s2: Vec<S>,
    sub_f: Vec<[S; 2]>,
    sub_n: Vec<S>,
    sub_m: Vec<f64>,
    pub(crate) n_rows: usize,
    nq: usize,
}

impl<S: Scalar> Data<S> {
    /// Allocates the workspace for `model` (room for any contact set of the model).
    pub fn new(model: &Model) -> Self {
        let nq = model.nq();
        let ns = model.segments().len();
        let rows = model.max_contact_rows().max(2 * model.points().len());
        let z = S::zero();
        Data {
            qdd: vec![z; nq],
            contact_forces: Vec::with_capacity(rows),
            qd_plus: vec![z; nq],
            impulses: Vec::with_capacity(rows),
            kin: Kinematics::new(model),
            mass: vec![z; nq * nq],
            factor: vec![z; nq * nq],
            bias: vec![z; nq],
            tau: vec![z; nq],
            a0: vec![z; nq],
            jac: vec![z; rows * nq],
            x: vec![z; rows * nq],
            schur: vec![z; rows * rows],
            perm: vec![0; rows],
            rows_tmp: vec![z; rows],
            rows_tmp2: vec![z; rows],
            sub_s1: vec![[z; 2]; ns],
            sub_s2: vec![z; ns],
            sub_f: vec![[z; 2]; ns],
            sub_n: vec![z; ns],
            sub_m: vec![0.0; ns],
            n_rows: 0,
            nq,
        }
    }

    /// The mass matrix of the last call (row-major `nq x nq`, full).
    pub fn mass_matrix(&self) -> &[S] {
        &self.mass
    }
    /// The bias forces `h(q, qd)` (Coriolis, centrifugal, gravity) of the last
    /// [`forward_dynamics`] call.
    pub fn bias_forces(&self) -> &[S] {
        &self.bias
    }
    /// The contact Jacobian of the last call (row-major `n_rows x nq`).
    pub fn contact_jacobian(&self) -> &[S] {
        &self.jac[..self.n_rows * self.nq]
    }
    /// The number of contact rows of the last call.
    pub fn n_rows(&self) -> usize {
        self.n_rows
    }
}

fn check_len<S>(argument: &'static str, v: &[S], expected: usize) -> Result<(), ModelError> {
    if v.len() == expected {
        Ok(())
    } else {
        Err(ModelError::Dimension {
            argument,
            expected,
            got: v.len(),
        })
    }
}

fn check_finite<S: Scalar>(argument: &'static str, v: &[S]) -> Result<(), ModelError> {
    match v.iter().position(|x| !x.value().is_finite()) {
        None => Ok(()),
        Some(index) => Err(ModelError::NonFinite {
            argument,
            index,
            value: v[index].value(),
        }),
    }
}

pub(crate) fn check_state<S: Scalar>(
    model: &Model,
    data: &Data<S>,
    q: (&'static str, &[S]),
    qd: (&'static str, &[S]),
    contacts: &ContactSet,
) -> Result<(), ModelError> {
    let nq = model.nq();
    if data.nq != nq || data.sub_m.len() != model.segments().len() {
        return Err(ModelError::Dimension {
            argument: "data (Data::new of another model)",
            expected: nq,
            got: data.nq,
        });
    }
    check_len(q.0, q.1, nq)?;
    check_len(qd.0, qd.1, nq)?;
    check_finite(q.0, q.1)?;
    check_finite(qd.0, qd.1)?;
    for r in contacts.rows() {
        if r.point >= model.points().len() {
            return Err(ModelError::PointIndex {
                index: r.point,
                count: model.points().len(),
            });
        }
    }
    if contacts.n_rows() > data.perm.len() {
        return Err(ModelError::Dimension {
            argument: "contacts (rows)",
            expected: data.perm.len(),
            got: contacts.n_rows(),
        });
    }
    Ok(())
}

/// Joint torques from the controls: `out = B u`, i.e. `d_j F` of every muscle at each
/// joint it crosses plus each actuator's torque at its joint; zero on `x, y, phi`.
///
/// # Panics
/// When `controls.len() != n_controls` or `out.len() != nq`.
pub fn generalized_forces<S: Scalar>(model: &Model, controls: &[S], out: &mut [S]) {
    let nu = model.n_controls();
    assert_eq!(controls.len(), nu, "generalized_forces: controls length");
    assert_eq!(out.len(), model.nq(), "generalized_forces: out length");
    for o in out.iter_mut() {
        *o = S::zero();
    }
    for &(j, u, b) in model.control_entries() {
        out[j] += controls[u] * b;
    }
}

/// Muscle-tendon shortening velocities `v_mtu = sum_j d_j qd_j` (shortening positive),
/// one per muscle.
///
/// # Panics
/// When `qd.len() != nq` or `out.len() != muscles.len()`.
pub fn muscle_tendon_velocities<S: Scalar>(model: &Model, qd: &[S], out: &mut [S]) {
    assert_eq!(qd.len(), model.nq(), "muscle_tendon_velocities: qd length");
    assert_eq!(
        out.len(),
        model.muscles().len(),
        "muscle_tendon_velocities: out length"
    );
    for (m, o) in model.muscles().iter().zip(out.iter_mut()) {
        let mut s = S::zero();
        for (j, &d) in m.moment_arms.iter().enumerate() {
            if d != 0.0 {
                s += qd[j] * d;
            }
        }
        *o = s;
    }
}

/// Fills `data.mass` from the kinematics in `data.kin` (composite sums per subtree).
pub(crate) fn assemble_mass_matrix<S: Scalar>(model: &Model, data: &mut Data<S>) {
    let nq = model.nq();
    let segs = model.segments();
    let kin = &data.kin;
    for (i, s) in segs.iter().enumerate() {
        let d = [
            kin.com[i][0] - kin.origin[i][0],
            kin.com[i][1] - kin.origin[i][1],
        ];
        data.sub_m[i] = s.mass;
        data.sub_s1[i] = [d[0] * s.mass, d[1] * s.mass];
        data.sub_s2[i] = (d[0] * d[0] + d[1] * d[1]) * s.mass + s.inertia;
    }
    for i in (1..segs.len()).rev() {
        let p = segs[i].parent.expect("non-root segment has a parent");
        let d = [
            kin.origin[i][0] - kin.origin[p][0],
            kin.origin[i][1] - kin.origin[p][1],
        ];
        let (m, s1, s2) = (data.sub_m[i], data.sub_s1[i], data.sub_s2[i]);
        data.sub_m[p] += m;
        data.sub_s1[p] = [
            data.sub_s1[p][0] + s1[0] + d[0] * m,
            data.sub_s1[p][1] + s1[1] + d[1] * m,
        ];
        data.sub_s2[p] +=
            s2 + (s1[0] * d[0] + s1[1] * d[1]) * 2.0 + (d[0] * d[0] + d[1] * d[1]) * m;
    }
    let mm = &mut data.mass;
    for v in mm.iter_mut() {
        *v = S::zero();
    }
    let total = S::from_f64(data.sub_m[0]);
    mm[0] = total;
    mm[nq + 1] = total;
    for (b, sb) in segs.iter().enumerate() {
        let kb = sb.coordinate;
        let s1 = data.sub_s1[b];
        mm[kb] = -s1[1];
        mm[kb * nq] = -s1[1];
        mm[nq + kb] = s1[0];
        mm[kb * nq + 1] = s1[0];
        let ob = kin.origin[b];
        let mut a = Some(b);
        while let Some(ia) = a {
            let ka = segs[ia].coordinate;
            let oa = kin.origin[ia];
            let v = data.sub_s2[b] + s1[0] * (ob[0] - oa[0]) + s1[1] * (ob[1] - oa[1]);
            mm[ka * nq + kb] = v;
            mm[kb * nq + ka] = v;
            a = segs[ia].parent;
        }
    }
}

/// Backward pass: `out = sum_i J_i^T (m_i (a_ci + gravity e_y)) + Jw_i^T I_i alpha_i
/// - J_c^T f`, using the accelerations stored in `data.kin`.
pub(crate) fn backward_pass<S: Scalar>(
    model: &Model,
    data: &mut Data<S>,
    gravity: f64,
    contacts: &ContactSet,
    forces: &[S],
    out: &mut [S],
) {
    let segs = model.segments();
    let kin = &data.kin;
    for (i, s) in segs.iter().enumerate() {
        let f = [
            kin.a_com[i][0] * s.mass,
            (kin.a_com[i][1] + gravity) * s.mass,
        ];
        let d = [
            kin.com[i][0] - kin.origin[i][0],
            kin.com[i][1] - kin.origin[i][1],
        ];
        data.sub_f[i] = f;
        data.sub_n[i] = cross(d, f) + kin.alpha[i] * s.inertia;
    }
    for (row, &fv) in contacts.rows().iter().zip(forces) {
        let i = model.points()[row.point].segment;
        let pos = kin.point(model, row.point).pos;
        let d = [pos[0] - kin.origin[i][0], pos[1] - kin.origin[i][1]];
        match row.axis {
            Axis::X => {
                data.sub_f[i][0] -= fv;
                data.sub_n[i] += d[1] * fv;
            }
            Axis::Y => {
                data.sub_f[i][1] -= fv;
                data.sub_n[i] -= d[0] * fv;
            }
        }
    }
    for i in (0..segs.len()).rev() {
        out[segs[i].coordinate] = data.sub_n[i];
        if let Some(p) = segs[i].parent {
            let d = [
                kin.origin[i][0] - kin.origin[p][0],
                kin.origin[i][1] - kin.origin[p][1],
            ];
            let (f, n) = (data.sub_f[i], data.sub_n[i]);
            data.sub_f[p] = [data.sub_f[p][0] + f[0], data.sub_f[p][1] + f[1]];
            data.sub_n[p] += n + cross(d, f);
        }
    }
    out[0] = data.sub_f[0][0];
    out[1] = data.sub_f[0][1];
}

fn singular(matrix: &'static str, ratio: f64, threshold: f64, contacts: &ContactSet) -> ModelError {
    ModelError::Singular {
        matrix,
        ratio,
        threshold,
        contacts: if contacts.name().is_empty() {
            "none".into()
        } else {
            contacts.name().to_string()
        },
    }
}

/// Copies `data.mass` into `data.factor` and factorises it.
pub(crate) fn factor_mass<S: Scalar>(
    model: &Model,
    data: &mut Data<S>,
    contacts: &ContactSet,
) -> Result<(), ModelError> {
    let nq = model.nq();
    data.factor.copy_from_slice(&data.mass);
    ltdl_in_place(
        &mut data.factor,
        nq,
        model.coordinate_parents(),
        MASS_PIVOT_TOLERANCE,
    )
    .map_err(|r| singular("mass matrix", r, MASS_PIVOT_TOLERANCE, contacts))
}

/// Builds `J`, `X = M^-1 J^T` (stored by rows) and factorises `S = J X`; needs the
/// kinematics and the mass factor in `data`.
pub(crate) fn factor_contacts<S: Scalar>(
    model: &Model,
    data: &mut Data<S>,
    contacts: &ContactSet,
) -> Result<(), ModelError> {
    let nq = model.nq();
    let nr = contacts.n_rows();
    data.n_rows = nr;
    for (r, row) in contacts.rows().iter().enumerate() {
        let jr = &mut data.jac[r * nq..(r + 1) * nq];
        data.kin.point_jacobian_row(model, row.point, row.axis, jr);
        data.x[r * nq..(r + 1) * nq].copy_from_slice(jr);
        ltdl_solve(
            &data.factor,
            nq,
            model.coordinate_parents(),
            &mut data.x[r * nq..(r + 1) * nq],
        );
    }
    for r in 0..nr {
        for s in 0..=r {
            let mut v = S::zero();
            for k in 0..nq {
                v += data.jac[r * nq + k] * data.x[s * nq + k];
            }
            data.schur[r * nr + s] = v;
            data.schur[s * nr + r] = v;
        }
    }
    ldl_pivoted_in_place(
        &mut data.schur[..nr * nr],
        nr,
        &mut data.perm[..nr],
        SCHUR_PIVOT_TOLERANCE,
    )
    .map_err(|r| {
        singular(
            "contact Schur complement J M^-1 J^T",
            r,
            SCHUR_PIVOT_TOLERANCE,
            contacts,
        )
    })
}

/// Solves `S y = b` in place for `b = data.rows_tmp[..n_rows]` with the factor in
/// `data` (`rows_tmp2` is scratch).
pub(crate) fn schur_solve<S: Scalar>(data: &mut Data<S>) {
    let nr = data.n_rows;
    ldl_pivoted_solve(
        &data.schur[..nr * nr],
        nr,
        &data.perm[..nr],
        &mut data.rows_tmp[..nr],
        &mut data.rows_tmp2[..nr],
    );
}

/// Constrained forward dynamics: accelerations and contact forces.
///
/// Solves `M qdd + h = tau(u) + J^T f` with `J qdd + Jdot qd = -2 alpha J qd -
/// alpha^2 c(q)` for the rows of `contacts` (see [`Stabilization`]). Results go to
/// `data.qdd` and `data.contact_forces` (ground on body, in row order).
///
/// # Errors
/// Wrong argument lengths, non-finite inputs, a point index out of range, or a
/// singular / ill-conditioned mass matrix or contact configuration
/// ([`ModelError::Singular`], see [`crate::SCHUR_PIVOT_TOLERANCE`]).
pub fn forward_dynamics<S: Scalar>(
    model: &Model,
    data: &mut Data<S>,
    q: &[S],
    qd: &[S],
    controls: &[S],
    contacts: &ContactSet,
    stab: Stabilization,
) -> Result<(), ModelError> {
    check_state(model, data, ("q", q), ("qd", qd), contacts)?;
    check_len("controls", controls, model.n_controls())?;
    check_finite("controls", controls)?;
    if !(stab.alpha.is_finite() && stab.alpha >= 0.0) {
        return Err(ModelError::invalid(
            "forward_dynamics",
            "Stabilization.alpha",
            stab.alpha,
            "a finite number >= 0",
        ));
    }
    let nq = model.nq();
    data.kin.compute(model, q, Some(qd), None);
    let mut bias = std::mem::take(&mut data.bias);
    backward_pass(
        model,
        data,
        model.gravity(),
        &ContactSet::none(),
        &[],
        &mut bias,
    );
    data.bias = bias;
    assemble_mass_matrix(model, data);
    factor_mass(model, data, contacts)?;
    generalized_forces(model, controls, &mut data.tau);
    for k in 0..nq {
        data.a0[k] = data.tau[k] - data.bias[k];
    }
    ltdl_solve(&data.factor, nq, model.coordinate_parents(), &mut data.a0);
    data.contact_forces.clear();
    if contacts.is_empty() {
        data.n_rows = 0;
        data.qdd.copy_from_slice(&data.a0);
        return Ok(());
    }
    factor_contacts(model, data, contacts)?;
    let nr = contacts.n_rows();
    let alpha = stab.alpha;
    for (r, row) in contacts.rows().iter().enumerate() {
        let pk = data.kin.point(model, row.point);
        let (acc, vel, pos) = match row.axis {
            Axis::X => (pk.acc[0], pk.vel[0], None),
            Axis::Y => (pk.acc[1], pk.vel[1], Some(pk.pos[1] + q[1])),
        };
        let mut gamma = acc;
        if alpha != 0.0 {
            gamma += vel * (2.0 * alpha);
            if let Some(y) = pos {
                gamma += y * (alpha * alpha);
            }
        }
        let mut ja0 = S::zero();
        for k in 0..nq {
            ja0 += data.jac[r * nq + k] * data.a0[k];
        }
        data.rows_tmp[r] = -gamma - ja0;
    }
    schur_solve(data);
    data.qdd.copy_from_slice(&data.a0);
    for r in 0..nr {
        let f = data.rows_tmp[r];
        data.contact_forces.push(f);
        for k in 0..nq {
            let t = data.x[r * nq + k] * f;
            data.qdd[k] += t;
        }
    }
    Ok(())
}

/// Perfectly inelastic impact: every row of the new contact set gets zero velocity.
///
/// Solves `[M J^T; J 0] [qd+; -Lambda] = [M qd-; 0]`; results go to `data.qd_plus`
/// and `data.impulses` (ground on body, in row order). Positions are unchanged. This
/// map does not check that the normal impulses are compressive: the caller
/// constrains `impulses` of `Y` rows (the NLP: at least a floor just below zero, so
/// that a landing at zero approach speed stays a regular point).
///
/// # Errors
/// As [`forward_dynamics`].
pub fn impact<S: Scalar>(
    model: &Model,
    data: &mut Data<S>,
    q: &[S],
    qd_minus: &[S],
    contacts: &ContactSet,
) -> Result<(), ModelError> {
    check_state(model, data, ("q", q), ("qd_minus", qd_minus), contacts)?;
    let nq = model.nq();
    data.kin.compute(model, q, None, None);
    assemble_mass_matrix(model, data);
    factor_mass(model, data, contacts)?;
    data.impulses.clear();
    data.qd_plus.copy_from_slice(qd_minus);
    if contacts.is_empty() {
        data.n_rows = 0;
        return Ok(());
    }
    factor_contacts(model, data, contacts)?;
    let nr = contacts.n_rows();
    for r in 0..nr {
        let mut v = S::zero();
        for k in 0..nq {
            v += data.jac[r * nq + k] * qd_minus[k];
        }
        data.rows_tmp[r] = -v;
    }
    schur_solve(data);
    for r in 0..nr {
        let l = data.rows_tmp[r];
        data.impulses.push(l);
        for k in 0..nq {
            let t = data.x[r * nq + k] * l;
            data.qd_plus[k] += t;
        }
    }
    Ok(())
}

/// Computes the mass matrix `M(q)` into `data` (read it with [`Data::mass_matrix`]).
///
/// # Errors
/// Wrong length or non-finite `q`.
pub fn mass_matrix<S: Scalar>(
    model: &Model,
    data: &mut Data<S>,
    q: &[S],
) -> Result<(), ModelError> {
    let zeros = vec![S::zero(); model.nq()];
    check_state(model, data, ("q", q), ("qd", &zeros), &ContactSet::none())?;
    data.kin.compute(model, q, None, None);
    assemble_mass_matrix(model, data);
    Ok(())
}

/// Inverse dynamics with contact: `out = M qdd + h(q, qd) - J^T f`, the generalised
/// forces the controls must supply for accelerations `qdd` under contact forces
/// `contact_forces` (one per row of `contacts`). The equations of motion are
/// `out = B u` (see [`generalized_forces`]).
///
/// # Errors
/// Wrong argument lengths or non-finite inputs.
#[allow(clippy::too_many_arguments)]
pub fn inverse_dynamics<S: Scalar>(
    model: &Model,
    data: &mut Data<S>,
    q: &[S],
    qd: &[S],
    qdd: &[S],
    contacts: &ContactSet,
    contact_forces: &[S],
    out: &mut [S],
) -> Result<(), ModelError> {
    check_state(model, data, ("q", q), ("qd", qd), contacts)?;
    check_len("qdd", qdd, model.nq())?;
    check_len("contact_forces", contact_forces, contacts.n_rows())?;
    check_len("out", out, model.nq())?;
    data.kin.compute(model, q, Some(qd), Some(qdd));
    backward_pass(model, data, model.gravity(), contacts, contact_forces, out);
    Ok(())
}
