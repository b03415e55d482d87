//! The cost integrand at one integrator stage, with its exact partial derivatives.
//!
//! Human: the sum over muscles of the chosen cost model's rate, a function of the muscle
//! force `F`, its rate `Fdot` (elastic tendon) and the muscle-tendon shortening velocity
//! `v_mtu = sum_j d_j qd_j`. Prosthesis: the matching cost of the actuator torque, its rate
//! and the joint angular velocity. Each muscle is differentiated with a 3-direction dual
//! number, which is exact and cheap.

use crate::problem::{GaitProblem, Prosthesis};
use gaitopt_ad::{Dual, Dual2, Scalar};
use gaitopt_costs as costs;

/// Values and partial derivatives of the two cost rates at one stage.
#[derive(Clone, Debug)]
pub struct StageCost {
    /// Human metabolic cost rate.
    pub met: f64,
    /// Prosthesis cost rate.
    pub pros: f64,
    /// `d met / d x` (length `nx`).
    pub met_x: Vec<f64>,
    /// `d met / d u` (physical controls).
    pub met_u: Vec<f64>,
    /// `d met / d udot`.
    pub met_udot: Vec<f64>,
    /// `d pros / d x`.
    pub pros_x: Vec<f64>,
    /// `d pros / d u`.
    pub pros_u: Vec<f64>,
    /// `d pros / d udot`.
    pub pros_udot: Vec<f64>,
    /// Per muscle, the Hessian of its rate in `(F, Fdot, v_mtu)` (from [`hessians`]).
    pub met_hess: Vec<[[f64; 3]; 3]>,
    /// Per actuator, the Hessian of its rate in `(tau, tau_rate, omega)`; zero with a
    /// passive prosthesis (its cost has no weight).
    pub pros_hess: Vec<[[f64; 3]; 3]>,
}

impl StageCost {
    /// Zeroed buffers for `problem`.
    pub fn new(problem: &GaitProblem) -> Self {
        let (nx, nu) = (problem.nx(), problem.nu());
        Self {
            met: 0.0,
            pros: 0.0,
            met_x: vec![0.0; nx],
            met_u: vec![0.0; nu],
            met_udot: vec![0.0; nu],
            pros_x: vec![0.0; nx],
            pros_u: vec![0.0; nu],
            pros_udot: vec![0.0; nu],
            met_hess: vec![[[0.0; 3]; 3]; problem.model.muscles().len()],
            pros_hess: vec![[[0.0; 3]; 3]; problem.model.actuators().len()],
        }
    }

    fn clear(&mut self) {
        self.met = 0.0;
        self.pros = 0.0;
        for v in [
            &mut self.met_x,
            &mut self.met_u,
            &mut self.met_udot,
            &mut self.pros_x,
            &mut self.pros_u,
            &mut self.pros_udot,
        ] {
            v.fill(0.0);
        }
    }
}

/// Muscle parameters in the cost crate's form.
pub fn muscle_params(problem: &GaitProblem) -> Vec<costs::MuscleParams> {
    problem
        .model
        .muscles()
        .iter()
        .map(|m| costs::MuscleParams {
            f_iso: m.f_iso,
            v_max: m.v_max,
            k_tendon: m.k_tendon,
        })
        .collect()
}

/// Human cost rate of one muscle from force, force rate and muscle-tendon velocity.
pub fn muscle_rate<S: Scalar>(
    problem: &GaitProblem,
    params: &costs::MuscleParams,
    force: S,
    force_rate: S,
    v_mtu: S,
) -> S {
    let state = costs::MuscleState::new(params, problem.tendon, force, force_rate, v_mtu);
    problem.cost.human_rate(params, &state, &problem.smoothing)
}

/// Prosthesis cost rate from torque, torque rate and joint angular velocity.
pub fn prosthesis_rate<S: Scalar>(problem: &GaitProblem, tau: S, tau_rate: S, omega: S) -> S {
    let params = costs::ProsthesisCostParams {
        r: problem.cost_moment_arm,
        epsilon: problem.eps,
    };
    problem
        .cost
        .prosthesis_rate(&params, tau, tau_rate, omega, &problem.smoothing)
}

/// Evaluates both rates and their derivatives at state `x`, physical controls `u` and
/// control rates `udot`. With a passive prosthesis the prosthesis rate is reported as the
/// cost an ideal motor would spend on the same torque (its objective weight is zero) and
/// carries no derivatives.
pub fn evaluate(
    problem: &GaitProblem,
    params: &[costs::MuscleParams],
    x: &[f64],
    u: &[f64],
    udot: &[f64],
    qdd: Option<&[f64]>,
    out: &mut StageCost,
) {
    out.clear();
    let model = &problem.model;
    let nq = model.nq();
    let qd = &x[nq..];
    for (i, (m, p)) in model.muscles().iter().zip(params).enumerate() {
        let v_mtu: f64 = m.moment_arms.iter().zip(qd).map(|(d, v)| d * v).sum();
        let r = muscle_rate(
            problem,
            p,
            Dual::<3>::variable(u[i], 0),
            Dual::<3>::variable(udot[i], 1),
            Dual::<3>::variable(v_mtu, 2),
        );
        out.met += r.re;
        out.met_u[i] += r.eps[0];
        out.met_udot[i] += r.eps[1];
        for (j, &d) in m.moment_arms.iter().enumerate() {
            out.met_x[nq + j] += r.eps[2] * d;
        }
    }
    let nm = model.muscles().len();
    for (a, act) in model.actuators().iter().enumerate() {
        let c = act.coordinate;
        let k = nm + a;
        match problem.prosthesis {
            Prosthesis::Robotic | Prosthesis::Impedance(_) => {
                let r = prosthesis_rate(
                    problem,
                    Dual::<3>::variable(u[k], 0),
                    Dual::<3>::variable(udot[k], 1),
                    Dual::<3>::variable(qd[c], 2),
                );
                out.pros += r.re;
                out.pros_u[k] += r.eps[0];
                out.pros_udot[k] += r.eps[1];
                out.pros_x[nq + c] += r.eps[2];
            }
            Prosthesis::Passive { stiffness, damping } => {
                let tau = -stiffness * x[c] - damping * qd[c];
                let tau_rate = -stiffness * qd[c] - damping * qdd.map_or(0.0, |a| a[c]);
                out.pros += prosthesis_rate(problem, tau, tau_rate, qd[c]);
            }
        }
    }
}

/// The Hessian of every cost term in its own three inputs at state `x`, physical controls
/// `u` and rates `udot` (exact, second-order dual numbers). Each muscle's rate depends on
/// `(F_i, Fdot_i, v_mtu_i)` only and each actuator's on `(tau, tau_rate, omega)`, so these
/// small matrices hold all the curvature of the integrand outside the state trajectory.
pub fn hessians(
    problem: &GaitProblem,
    params: &[costs::MuscleParams],
    x: &[f64],
    u: &[f64],
    udot: &[f64],
    out: &mut StageCost,
) {
    let model = &problem.model;
    let nq = model.nq();
    let qd = &x[nq..];
    for (i, (m, p)) in model.muscles().iter().zip(params).enumerate() {
        let v_mtu: f64 = m.moment_arms.iter().zip(qd).map(|(d, v)| d * v).sum();
        let r = muscle_rate(
            problem,
            p,
            Dual2::<3>::variable(u[i], 0),
            Dual2::<3>::variable(udot[i], 1),
            Dual2::<3>::variable(v_mtu, 2),
        );
        out.met_hess[i] = r.hess;
    }
    let nm = model.muscles().len();
    for (a, act) in model.actuators().iter().enumerate() {
        let k = nm + a;
        out.pros_hess[a] = match problem.prosthesis {
            Prosthesis::Robotic | Prosthesis::Impedance(_) => {
                prosthesis_rate(
                    problem,
                    Dual2::<3>::variable(u[k], 0),
                    Dual2::<3>::variable(udot[k], 1),
                    Dual2::<3>::variable(qd[act.coordinate], 2),
                )
                .hess
            }
            Prosthesis::Passive { .. } => [[0.0; 3]; 3],
        };
    }
}
