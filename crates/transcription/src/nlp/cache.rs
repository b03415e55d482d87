//! The evaluation cache: every segment's integration (end state, costs, forces and their
//! sensitivities `dPhi/d(x_k, s_k, s_{k+1}, T_p)`), the end-of-phase forces and the
//! collision maps, computed once per point and shared by the objective, the constraints,
//! the Jacobian and the Hessian. Ipopt's `new_x` decides when it is recomputed.

use super::{EvalFailure, GaitNlp};
use crate::integrate::{chain_rows, ControlChain, SegmentInput, SegmentResult};
use crate::layout::Node;
use gaitopt_model::{impact, impact_jacobian, ImpactJacobian};
use std::time::Instant;

/// Cached results at one point.
#[derive(Default)]
pub(super) struct Cache {
    /// The point.
    pub z: Vec<f64>,
    /// Whether the values at `z` are valid.
    values: bool,
    /// Whether the derivatives at `z` are valid.
    jac: bool,
    /// Per segment (node ordinal): integrated end state, costs, forces, sensitivities.
    pub segs: Vec<SegmentResult>,
    /// Per phase: forces at the phase end and `nrows x np` derivatives.
    pub end_forces: Vec<Vec<f64>>,
    pub end_forces_jac: Vec<Vec<f64>>,
    /// Per phase `p`: collision into phase `p + 1` (values; derivatives in `impact_jac`).
    pub impact_qd: Vec<Vec<f64>>,
    pub impact_impulses: Vec<Vec<f64>>,
    pub impact_jac: Vec<Option<ImpactJacobian>>,
}

impl Cache {
    /// Forgets the cached point: the next evaluation recomputes.
    pub fn invalidate(&mut self) {
        self.values = false;
        self.jac = false;
    }

    /// Forgets the derivatives only (values stay valid).
    pub fn invalidate_jacobian(&mut self) {
        self.jac = false;
    }

    /// Whether the cache holds the values (and the derivatives when `with_jac`).
    pub fn holds(&self, with_jac: bool) -> bool {
        self.jac || (self.values && !with_jac)
    }
}

impl GaitNlp {
    /// Evaluates every segment, collision and end-of-phase force at `z`, with their
    /// derivatives when `with_jac`, as at a new point: the entry for callers outside
    /// Ipopt (verification, summaries, screening, tests), which always see `z`'s values.
    pub fn evaluate(&mut self, z: &[f64], with_jac: bool) -> Result<(), EvalFailure> {
        self.ensure(z, true, with_jac)
    }

    /// Makes the cache hold `z`'s values (and derivatives when `with_jac`), in Ipopt's
    /// protocol: `new_x` says `z` differs from the point of the previous call, so without
    /// it the cached results are `z`'s and are reused when they suffice.
    pub(super) fn ensure(
        &mut self,
        z: &[f64],
        new_x: bool,
        with_jac: bool,
    ) -> Result<(), EvalFailure> {
        if new_x {
            self.cache.invalidate();
        }
        if self.cache.holds(with_jac) {
            return Ok(());
        }
        self.compute(z, with_jac)
    }

    /// Evaluates at `z` (the cache holds nothing valid until it succeeds).
    fn compute(&mut self, z: &[f64], with_jac: bool) -> Result<(), EvalFailure> {
        self.cache.invalidate();
        let t0 = Instant::now();
        let l = self.layout;
        let n_nodes = l.nodes();
        self.cache.segs.resize_with(n_nodes, SegmentResult::default);
        self.cache.end_forces.resize_with(l.phases, Vec::new);
        self.cache.end_forces_jac.resize_with(l.phases, Vec::new);
        self.cache.impact_qd.resize_with(l.phases, Vec::new);
        self.cache.impact_impulses.resize_with(l.phases, Vec::new);
        self.cache.impact_jac.resize_with(l.phases, || None);
        for node in l.all_nodes() {
            let p = &self.problem;
            let seg = SegmentInput::at(p, z, node);
            let out = &mut self.cache.segs[l.ordinal(node)];
            let res = if with_jac {
                self.integrator.with_sensitivities(p, &seg, p.substeps, out)
            } else {
                self.integrator.values(p, &seg, p.substeps, None, out)
            };
            res.map_err(|source| EvalFailure::Dynamics {
                phase: node.phase,
                seg: node.seg,
                source,
            })?;
            if node.seg + 1 < l.segments {
                continue;
            }
            self.phase_end(z, node, with_jac)?;
        }
        self.cache.z.clear();
        self.cache.z.extend_from_slice(z);
        self.cache.values = true;
        self.cache.jac = with_jac;
        let dt = t0.elapsed();
        if with_jac {
            self.stats.jacobian_evals += 1;
            self.stats.jacobian_time += dt;
        } else {
            self.stats.value_evals += 1;
            self.stats.value_time += dt;
        }
        Ok(())
    }

    /// At the end of `node`'s phase (its last segment, just integrated): the contact
    /// forces with the end controls, and the collision into the next phase.
    fn phase_end(&mut self, z: &[f64], node: Node, with_jac: bool) -> Result<(), EvalFailure> {
        let l = self.layout;
        let p = &self.problem;
        let next = l.next(node);
        let scales = p.control_scales();
        let (nq, nx, nu) = (p.model.nq(), l.nx, l.nu);
        let np = self.integrator.np();
        // end of phase: forces with the end controls, and the collision into `next`
        let out = &self.cache.segs[l.ordinal(node)];
        let x_end = out.x_end.clone();
        let u_end: Vec<f64> = z[l.controls(next)]
            .iter()
            .zip(&scales)
            .map(|(s, c)| s * c)
            .collect();
        let err = |source| EvalFailure::Dynamics {
            phase: node.phase,
            seg: node.seg,
            source,
        };
        let contacts = &p.phases[node.phase].contacts;
        if with_jac {
            let dy = self.integrator.dynamics();
            dy.jacobian(p, contacts, &x_end, &u_end).map_err(err)?;
            let nr = dy.jac.forces.len();
            let zeros = vec![0.0; nu];
            let controls = ControlChain {
                col_s0: nx,
                col_s1: nx + nu,
                c0: &zeros,
                c1: &scales,
            };
            let mut jac = vec![0.0; nr * np];
            chain_rows(
                &dy.jac.d_forces,
                nr,
                nx,
                nu,
                &out.sens,
                np,
                controls,
                &mut jac,
            );
            self.cache.end_forces[node.phase] = dy.jac.forces.clone();
            self.cache.end_forces_jac[node.phase] = jac;
        } else {
            let (_, f) = self
                .integrator
                .dynamics()
                .values(p, contacts, &x_end, &u_end)
                .map_err(err)?;
            self.cache.end_forces[node.phase] = f.to_vec();
        }
        let next_phase = &p.phases[next.phase];
        if next_phase.starts_with_impact() {
            let (q, qd) = x_end.split_at(nq);
            if with_jac {
                let mut ij = self.cache.impact_jac[node.phase].take().unwrap_or_default();
                impact_jacobian(
                    &p.model,
                    &mut self.impact_ws,
                    q,
                    qd,
                    &next_phase.contacts,
                    &mut ij,
                )
                .map_err(err)?;
                self.cache.impact_qd[node.phase] = ij.qd_plus.clone();
                self.cache.impact_impulses[node.phase] = ij.impulses.clone();
                self.cache.impact_jac[node.phase] = Some(ij);
            } else {
                impact(&p.model, &mut self.impact_data, q, qd, &next_phase.contacts)
                    .map_err(err)?;
                self.cache.impact_qd[node.phase] = self.impact_data.qd_plus.clone();
                self.cache.impact_impulses[node.phase] = self.impact_data.impulses.clone();
            }
        }
        Ok(())
    }
}
