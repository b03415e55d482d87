//! Simple bounds on the unknowns `x_l <= z <= x_u`: phase durations, coordinate limits,
//! generous physical bounds on the hip height, trunk lean and velocities, controls in
//! their ranges, and the first node's hip x fixed at 0.

use crate::layout::{Layout, Node};
use crate::problem::{GaitProblem, Prosthesis};

/// Simple bounds on the unknowns.
pub(super) fn variable_bounds(p: &GaitProblem, l: &Layout) -> (Vec<f64>, Vec<f64>) {
    let n = l.len();
    let mut lo = vec![f64::NEG_INFINITY; n];
    let mut hi = vec![f64::INFINITY; n];
    for k in 0..l.phases {
        lo[l.duration(k)] = p.duration_bounds.0;
        hi[l.duration(k)] = p.duration_bounds.1;
    }
    let nq = p.model.nq();
    let limits = p.model.coordinate_limits();
    let nm = p.model.muscles().len();
    for node in l.all_nodes() {
        let xs = l.state(node).start;
        for (j, &(a, b)) in limits.iter().enumerate() {
            lo[xs + j] = a;
            hi[xs + j] = b;
        }
        // hip height and trunk lean: generous physical bounds that keep the solver away
        // from meaningless regions (never active at a walking optimum)
        lo[xs + 1] = lo[xs + 1].max(0.3);
        hi[xs + 1] = hi[xs + 1].min(1.5);
        lo[xs + 2] = lo[xs + 2].max(-1.0);
        hi[xs + 2] = hi[xs + 2].min(1.0);
        // generalised velocities: 20 units is 61 m/s or 64 rad/s, far above walking (and
        // never active at a walking optimum), but it keeps trial points away from states
        // the explicit integrator cannot follow
        for j in nq..2 * nq {
            lo[xs + j] = -20.0;
            hi[xs + j] = 20.0;
        }
        let cs = l.controls(node).start;
        for i in 0..l.nu {
            if i < nm {
                lo[cs + i] = 0.0;
                hi[cs + i] = 1.0;
            } else if p.prosthesis.torque_is_control() {
                lo[cs + i] = -1.0;
                hi[cs + i] = 1.0;
            } else {
                lo[cs + i] = 0.0;
                hi[cs + i] = 0.0;
            }
        }
    }
    // the impedance law's parameters (K, K theta0, B) per controller phase; K theta0 is
    // bounded by rows (its bounds move with K), here only by the widest it can be
    if let (Some(law), Prosthesis::Impedance(b)) =
        (crate::impedance::ImpedanceLaw::of(p), p.prosthesis)
    {
        let (lo_t, hi_t) = b.equilibrium;
        let c_max = b.stiffness.1 * lo_t.abs().max(hi_t.abs());
        for k in 0..law.phases() {
            let [ck, cc, cb] = law.columns(l, k);
            (lo[ck], hi[ck]) = b.stiffness;
            (lo[cc], hi[cc]) = (-c_max, c_max);
            (lo[cb], hi[cb]) = b.damping;
        }
    }
    // the stride starts with the hip at x = 0 (removes the free horizontal translation)
    let first = l.state(Node { phase: 0, seg: 0 }).start;
    lo[first] = 0.0;
    hi[first] = 0.0;
    (lo, hi)
}
