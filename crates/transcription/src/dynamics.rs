//! One evaluation of the contact-constrained dynamics as the integrator sees it:
//! `xdot = f(x, u)` for the state `x = (q, qd)` and physical controls `u`, with exact
//! Jacobians. The passive prosthesis law `tau = -K ankle - B ankle_rate` is applied here,
//! so that the rest of the transcription treats robotic and passive alike.

use crate::problem::{GaitProblem, Prosthesis};
use gaitopt_model::{
    forward_dynamics, forward_dynamics_jacobian, forward_dynamics_weighted_jacobian,
    forward_dynamics_weighted_rows_at_solution, ContactSet, Data, DynamicsJacobian,
    JacobianWorkspace, ModelError,
};

/// Reusable buffers for dynamics evaluations of one problem.
pub struct StageDynamics {
    data: Data<f64>,
    ws: JacobianWorkspace,
    /// Last Jacobian result: `d_qdd` is `nq x (2 nq + nu)`, columns `[q, qd, u]`.
    pub jac: DynamicsJacobian,
    u: Vec<f64>,
    nq: usize,
    nu: usize,
}

impl StageDynamics {
    /// Buffers sized for `problem`.
    pub fn new(problem: &GaitProblem) -> Self {
        let model = &problem.model;
        Self {
            data: Data::new(model),
            ws: JacobianWorkspace::new(model),
            jac: DynamicsJacobian::default(),
            u: vec![0.0; problem.nu()],
            nq: model.nq(),
            nu: problem.nu(),
        }
    }

    /// Applies the passive law to the controls (no-op for a robotic prosthesis).
    fn controls(&mut self, problem: &GaitProblem, x: &[f64], u: &[f64]) -> &[f64] {
        self.u.copy_from_slice(u);
        if let Prosthesis::Passive { stiffness, damping } = problem.prosthesis {
            let nm = problem.model.muscles().len();
            for (a, act) in problem.model.actuators().iter().enumerate() {
                let c = act.coordinate;
                self.u[nm + a] = -stiffness * x[c] - damping * x[self.nq + c];
            }
        }
        &self.u
    }

    /// Values only: returns `(qdd, contact forces)`.
    pub fn values(
        &mut self,
        problem: &GaitProblem,
        contacts: &ContactSet,
        x: &[f64],
        u: &[f64],
    ) -> Result<(&[f64], &[f64]), ModelError> {
        let nq = self.nq;
        self.controls(problem, x, u);
        forward_dynamics(
            &problem.model,
            &mut self.data,
            &x[..nq],
            &x[nq..],
            &self.u,
            contacts,
            problem.stabilization,
        )?;
        Ok((&self.data.qdd, &self.data.contact_forces))
    }

    /// Values and Jacobians into `self.jac`. With a passive prosthesis the actuator's
    /// control column is folded into the state columns and then zeroed.
    pub fn jacobian(
        &mut self,
        problem: &GaitProblem,
        contacts: &ContactSet,
        x: &[f64],
        u: &[f64],
    ) -> Result<(), ModelError> {
        let nq = self.nq;
        self.controls(problem, x, u);
        forward_dynamics_jacobian(
            &problem.model,
            &mut self.ws,
            &x[..nq],
            &x[nq..],
            &self.u,
            contacts,
            problem.stabilization,
            &mut self.jac,
        )?;
        fold_passive_rows(problem, nq, self.nu, &mut self.jac.d_qdd);
        fold_passive_rows(problem, nq, self.nu, &mut self.jac.d_forces);
        Ok(())
    }

    /// Weighted rows `w_i' d[qdd; forces] / d[x, u]` for the weight vectors `weights`
    /// (`nq + n_rows` each) into `out` (`m x (nx + nu)`), one KKT solve per weight
    /// vector instead of one per column; the passive law folded in as in
    /// [`StageDynamics::jacobian`].
    pub fn weighted_jacobian(
        &mut self,
        problem: &GaitProblem,
        contacts: &ContactSet,
        x: &[f64],
        u: &[f64],
        weights: &[f64],
        out: &mut Vec<f64>,
    ) -> Result<(), ModelError> {
        let nq = self.nq;
        self.controls(problem, x, u);
        forward_dynamics_weighted_jacobian(
            &problem.model,
            &mut self.ws,
            &x[..nq],
            &x[nq..],
            &self.u,
            contacts,
            problem.stabilization,
            weights,
            out,
        )?;
        fold_passive_rows(problem, nq, self.nu, out);
        Ok(())
    }

    /// The rows of the last [`StageDynamics::weighted_jacobian`] at the state `x` of the
    /// same positions, its solution and adjoints held fixed
    /// ([`gaitopt_model::forward_dynamics_weighted_rows_at_solution`]): their velocity
    /// columns differenced along the velocities are the weighted curvature there.
    pub fn weighted_rows_at_solution(
        &mut self,
        problem: &GaitProblem,
        contacts: &ContactSet,
        x: &[f64],
        out: &mut [f64],
    ) {
        let nq = self.nq;
        forward_dynamics_weighted_rows_at_solution(
            &problem.model,
            &mut self.ws,
            &x[..nq],
            &x[nq..],
            contacts,
            problem.stabilization,
            out,
        );
        fold_passive_rows(problem, nq, self.nu, out);
    }

    /// The controls actually applied at the last evaluation (passive torque filled in).
    pub fn applied_controls(&self) -> &[f64] {
        &self.u
    }
}

/// With a passive prosthesis, folds the actuator's control column of the row-major
/// Jacobian rows `m` (columns `[q, qd, u]`) into the state columns of its joint, through
/// `tau = -K angle - B rate`, and zeroes it (no-op for a robotic prosthesis).
fn fold_passive_rows(problem: &GaitProblem, nq: usize, nu: usize, m: &mut [f64]) {
    let Prosthesis::Passive { stiffness, damping } = problem.prosthesis else {
        return;
    };
    let nm = problem.model.muscles().len();
    let ncol = 2 * nq + nu;
    for (a, act) in problem.model.actuators().iter().enumerate() {
        let (c, cu) = (act.coordinate, 2 * nq + nm + a);
        for row in m.chunks_mut(ncol) {
            let g = row[cu];
            row[c] -= stiffness * g;
            row[nq + c] -= damping * g;
            row[cu] = 0.0;
        }
    }
}
