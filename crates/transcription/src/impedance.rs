//! The impedance prosthesis (`prosthesis.kind = "impedance"`): a motor whose torque follows
//! the phase-based law `tau = -K_k (theta - theta0_k) - B_k theta_rate`, with the parameters
//! of each controller phase `k` decision variables optimised with the gait.
//!
//! **Controller phases.** The runs of contact phases with the same contact of the
//! prosthetic foot: heel only (`H0`), flat foot (`HT`), toe only (`0T`) and swing (`00`),
//! each entered at a gait event of the prosthetic foot (heel strike, toe-down, heel-off,
//! toe-off), as a finite-state impedance controller switches. The phases present in the
//! contact sequence get parameters, in the order heel contact, flat foot, toe contact,
//! swing.
//!
//! **Parameters.** Per controller phase `(K, c, B)` with `c = K theta0`, so that the law
//! `tau = -K theta + c - B theta_rate` is bilinear in parameters and state. The bounds on
//! `theta0` are linear rows `K theta_lo <= c <= K theta_hi` ([`crate::RowKind::ImpedanceEquilibrium`]).
//!
//! **Where the law holds.** The motor torque stays the problem's control, piecewise linear
//! in time; a row per node ([`crate::RowKind::ImpedanceLaw`]) makes the node's torque equal
//! to the law at the node's state, with the parameters of the controller phase the node
//! belongs to. Between the nodes the torque ramps to the next node's command: the
//! controller's commands are those of a sampled controller running at the node rate with a
//! linear interpolation, not of a continuous law. `gaitopt verify` reports how far the
//! continuous law, evaluated on its fine integration, lies from the applied torque. This
//! keeps the stiff spring-damper dynamics out of the explicit integrator (a passive foot of
//! the same stiffness needs 30 RK4 sub-steps).

use crate::layout::Layout;
use crate::problem::{GaitProblem, Prosthesis};

/// The controller-phase codes of the prosthetic foot and their names, in parameter order.
pub const CONTROLLER_PHASES: [(&str, &str); 4] = [
    ("H0", "heel contact"),
    ("HT", "flat foot"),
    ("0T", "toe contact"),
    ("00", "swing"),
];

/// Parameters per controller phase: `K`, `c = K theta0`, `B`.
pub const PER_PHASE: usize = 3;

/// The impedance law of a problem: which controller phase every contact phase is in.
#[derive(Clone, Debug, PartialEq)]
pub struct ImpedanceLaw {
    /// Controller phase (index into [`Self::codes`]) of every contact phase.
    pub group: Vec<usize>,
    /// Contact codes of the controller phases present, in parameter order.
    pub codes: Vec<&'static str>,
    /// The prosthetic ankle's coordinate.
    pub coordinate: usize,
    /// The motor's control index (after the muscles) and its torque limit.
    pub control: usize,
    /// Torque limit, non-dimensional (the control's scale).
    pub torque_limit: f64,
}

impl ImpedanceLaw {
    /// The law of `problem`, `None` unless its prosthesis is an impedance one (or the model
    /// has no prosthetic leg).
    pub fn of(problem: &GaitProblem) -> Option<Self> {
        if !matches!(problem.prosthesis, Prosthesis::Impedance(_)) {
            return None;
        }
        let model = &problem.model;
        let actuator = model.actuators().first()?;
        let leg = model.legs().iter().position(|l| l.prosthesis)?;
        let code_of = |name: &str| {
            let c: String = name.chars().skip(2 * leg).take(2).collect();
            CONTROLLER_PHASES.iter().position(|(k, _)| *k == c)
        };
        let present: Vec<usize> = (0..CONTROLLER_PHASES.len())
            .filter(|k| problem.phases.iter().any(|p| code_of(&p.name) == Some(*k)))
            .collect();
        let group = problem
            .phases
            .iter()
            .map(|p| {
                let k = code_of(&p.name)?;
                present.iter().position(|&q| q == k)
            })
            .collect::<Option<Vec<_>>>()?;
        Some(Self {
            group,
            codes: present.iter().map(|&k| CONTROLLER_PHASES[k].0).collect(),
            coordinate: actuator.coordinate,
            control: model.muscles().len(),
            torque_limit: actuator.torque_limit,
        })
    }

    /// Number of controller phases.
    pub fn phases(&self) -> usize {
        self.codes.len()
    }

    /// Name of controller phase `k`.
    pub fn name(&self, k: usize) -> &'static str {
        let code = self.codes[k];
        CONTROLLER_PHASES
            .iter()
            .find(|(c, _)| *c == code)
            .map_or("?", |(_, n)| n)
    }

    /// Whether contact phase `p` is followed by another controller phase (the next contact
    /// phase, cyclically, switches the law).
    pub fn switches_after(&self, p: usize) -> bool {
        let n = self.group.len();
        self.group[p] != self.group[(p + 1) % n]
    }

    /// Columns of `(K, c, B)` of controller phase `k`.
    pub fn columns(&self, layout: &Layout, k: usize) -> [usize; 3] {
        let b = layout.param(PER_PHASE * k);
        [b, b + 1, b + 2]
    }

    /// The law's torque (non-dimensional) for parameters `(K, c, B)` at angle `theta` and
    /// rate `rate`.
    pub fn torque([k, c, b]: [f64; 3], theta: f64, rate: f64) -> f64 {
        -k * theta + c - b * rate
    }

    /// The parameters `(K, c, B)` of controller phase `k` in `z`.
    pub fn params(&self, layout: &Layout, z: &[f64], k: usize) -> [f64; 3] {
        self.columns(layout, k).map(|c| z[c])
    }
}

/// Number of decision variables the impedance law adds to `problem` (0 for the others).
pub fn n_params(problem: &GaitProblem) -> usize {
    ImpedanceLaw::of(problem).map_or(0, |law| PER_PHASE * law.phases())
}

/// Fills the impedance parameters of `z` (a decision vector of `problem`'s layout whose
/// nodes are set) by fitting the law to the node torques: per controller phase, least
/// squares of `tau ~ -K theta + c - B rate` over its nodes, then `K` and `B` clipped into
/// their bounds, `c` refitted for them and clipped into `[K theta_lo, K theta_hi]`. A start,
/// not a solution: the law rows hold only as far as the torques are such a law. No-op for
/// other prostheses.
pub fn fill_initial_params(problem: &GaitProblem, z: &mut [f64]) {
    let (Some(law), Prosthesis::Impedance(bounds)) =
        (ImpedanceLaw::of(problem), problem.prosthesis)
    else {
        return;
    };
    let layout = problem.layout();
    let nq = problem.model.nq();
    for k in 0..law.phases() {
        let samples: Vec<[f64; 3]> = layout
            .all_nodes()
            .filter(|n| law.group[n.phase] == k)
            .map(|n| {
                let xs = layout.state(n).start;
                let tau = z[layout.controls(n).start + law.control] * law.torque_limit;
                [z[xs + law.coordinate], z[xs + nq + law.coordinate], tau]
            })
            .collect();
        let [kk, c, b] = fit_phase(&samples, bounds);
        for (col, v) in law.columns(&layout, k).into_iter().zip([kk, c, b]) {
            z[col] = v;
        }
    }
}

/// The bounded least-squares start of one controller phase from `(theta, rate, tau)`
/// samples.
fn fit_phase(samples: &[[f64; 3]], bounds: crate::problem::ImpedanceBounds) -> [f64; 3] {
    let clip = |v: f64, (lo, hi): (f64, f64)| v.clamp(lo, hi);
    // normal equations of tau = a theta + c + d rate, with a tiny ridge so that a phase
    // whose angle or rate does not vary still has a solution
    let mut m = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    for &[theta, rate, tau] in samples {
        let f = [theta, 1.0, rate];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += f[i] * f[j];
            }
            r[i] += f[i] * tau;
        }
    }
    let scale = (0..3).map(|i| m[i][i]).fold(0.0, f64::max).max(1e-12);
    for (i, row) in m.iter_mut().enumerate() {
        row[i] += 1e-9 * scale;
    }
    let sol = solve3(m, r).unwrap_or([0.0; 3]);
    let k = clip(-sol[0], bounds.stiffness);
    let b = clip(-sol[2], bounds.damping);
    // c for the clipped K and B: the mean residual
    let n = samples.len().max(1) as f64;
    let c: f64 = samples
        .iter()
        .map(|&[theta, rate, tau]| tau + k * theta + b * rate)
        .sum::<f64>()
        / n;
    let (lo, hi) = bounds.equilibrium;
    let c = c.clamp((k * lo).min(k * hi), (k * lo).max(k * hi));
    [k, c, b]
}

/// Solves the 3 x 3 system `m x = r` by Cramer's rule (`None` when singular).
fn solve3(m: [[f64; 3]; 3], r: [f64; 3]) -> Option<[f64; 3]> {
    let det = |a: [[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(m);
    if d.abs() < 1e-300 || !d.is_finite() {
        return None;
    }
    let mut out = [0.0; 3];
    for (j, o) in out.iter_mut().enumerate() {
        let mut a = m;
        for i in 0..3 {
            a[i][j] = r[i];
        }
        *o = det(a) / d;
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::ImpedanceBounds;

    const WIDE: ImpedanceBounds = ImpedanceBounds {
        stiffness: (-10.0, 10.0),
        damping: (-10.0, 10.0),
        equilibrium: (-1.5, 1.5),
    };

    #[test]
    fn the_start_fit_recovers_a_law_that_generated_its_samples() {
        let (k, theta0, b) = (0.8, 0.1, 0.05);
        let samples: Vec<[f64; 3]> = (0..12)
            .map(|i| {
                let theta = -0.3 + 0.05 * i as f64;
                let rate = (i as f64 * 0.7).sin();
                [
                    theta,
                    rate,
                    ImpedanceLaw::torque([k, k * theta0, b], theta, rate),
                ]
            })
            .collect();
        let [fk, fc, fb] = fit_phase(&samples, WIDE);
        assert!((fk - k).abs() < 1e-6, "{fk}");
        assert!((fb - b).abs() < 1e-6, "{fb}");
        assert!((fc / fk - theta0).abs() < 1e-6, "{}", fc / fk);
    }

    #[test]
    fn the_start_fit_honours_the_bounds() {
        // a torque that rises with the angle: negative stiffness, clipped to 0
        let samples: Vec<[f64; 3]> = (0..6)
            .map(|i| {
                let theta = 0.1 * i as f64;
                [theta, 0.0, 0.5 * theta + 2.0]
            })
            .collect();
        let bounds = ImpedanceBounds {
            stiffness: (0.0, 1.0),
            damping: (0.0, 1.0),
            equilibrium: (-0.5, 0.5),
        };
        let [k, c, b] = fit_phase(&samples, bounds);
        assert_eq!(k, 0.0);
        assert_eq!(c, 0.0, "with K = 0 the offset K theta0 is 0");
        assert!((0.0..=1.0).contains(&b));
    }
}
