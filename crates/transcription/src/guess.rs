//! Built-in initial guesses that need no data file: kinematically plausible walks at the
//! requested speed, one family of them ([`family::GuessParams`]: stride time, stance-knee
//! posture, duty factor of each leg, trunk lean), and random perturbations.
//!
//! The hip moves forward at the average speed, at a constant height (bent stance knee) or
//! vaulting over the stance foot (straight stance knee), with the trunk upright or leaning
//! forward. Each foot rolls over the ground as in human walking: heel rocker after heel
//! strike, flat foot, toe rocker to toe-off; in swing the ankle follows a raised arc to
//! the next heel strike. The legs are placed by two-link inverse kinematics (knee
//! forward), their heel strikes where the duty factors put them (half a stride apart for
//! equal duty factors). Velocities are central differences of these positions. Muscle
//! forces start at a small uniform level and the prosthesis torque at zero. Phase
//! durations follow from the duty factors and the stride time. The default member
//! (duty factor 0.6, hip at 0.93 leg lengths, upright, stride 2.9 at 1.3 m/s) is the
//! single guess gaitopt always had: [`initial_guess`].

pub mod family;

use crate::layout::{Layout, Node};
use crate::problem::GaitProblem;
pub use family::GuessParams;
use family::{LegTiming, EVENTS};
use rand::Rng;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Stance height up to which the hip moves at a constant height.
const CONSTANT_HEIGHT_UP_TO: f64 = 0.93;
/// Lowest hip height of a vaulting hip, leg lengths above the flat-foot ankle.
const VAULT_FLOOR: f64 = 0.80;
/// Foot angle at heel strike and at toe-off, rad.
const FOOT_STRIKE: f64 = 0.25;
const FOOT_TOEOFF: f64 = -0.7;
/// Swing ankle lift, non-dimensional.
const SWING_LIFT: f64 = 0.06;
/// Initial muscle force as a fraction of `F_iso`.
const INITIAL_ACTIVATION: f64 = 0.02;

/// Stride time of the guess for a speed (non-dimensional): 2.9 at the paper's 0.425,
/// slower strides at lower speeds (stride frequency grows with about the square root of
/// speed).
pub fn guess_stride_time(speed: f64) -> f64 {
    GuessParams::default().stride_time_at(speed)
}

struct Geometry {
    thigh: f64,
    shank: f64,
    heel: [f64; 2],
    toe: [f64; 2],
}

impl Geometry {
    fn of(problem: &GaitProblem) -> Self {
        let m = &problem.model;
        let leg = &m.legs()[0];
        let seg = |i: usize| m.segments()[i].length;
        let thigh_i = m.segments()[leg.foot]
            .parent
            .and_then(|s| m.segments()[s].parent)
            .expect("leg chain");
        let shank_i = m.segments()[leg.foot].parent.expect("leg chain");
        Self {
            thigh: seg(thigh_i),
            shank: seg(shank_i),
            heel: m.points()[leg.heel].local,
            toe: m.points()[leg.toe].local,
        }
    }

    /// Ground-frame offset of a foot-local point from the ankle at foot angle `phi`.
    fn rotate(local: [f64; 2], phi: f64) -> [f64; 2] {
        let (s, c) = phi.sin_cos();
        // local x = (sin phi, -cos phi), local y = (cos phi, sin phi)
        [local[0] * s + local[1] * c, -local[0] * c + local[1] * s]
    }
}

/// Absolute foot angle and ankle position of one leg at leg-time `tau` in [0, 1) (0 =
/// heel strike) with the flat-foot ankle at `x_a`.
fn foot_pose(
    g: &Geometry,
    timing: &LegTiming,
    tau: f64,
    x_a: f64,
    stride_len: f64,
) -> (f64, [f64; 2]) {
    let heel_flat = Geometry::rotate(g.heel, 0.0);
    let toe_flat = Geometry::rotate(g.toe, 0.0);
    let ankle_h = -heel_flat[1];
    let flat = timing.flat;
    let heel_off = timing.heel_off;
    let duty = timing.duty;
    let pose_about = |pivot_local: [f64; 2], pivot: [f64; 2], phi: f64| {
        let off = Geometry::rotate(pivot_local, phi);
        (phi, [pivot[0] - off[0], pivot[1] - off[1]])
    };
    let heel_ground = [x_a + heel_flat[0], 0.0];
    let toe_ground = [x_a + toe_flat[0], 0.0];
    if tau < flat {
        let s = tau / flat;
        pose_about(g.heel, heel_ground, FOOT_STRIKE * (1.0 - s))
    } else if tau < heel_off {
        (0.0, [x_a, ankle_h])
    } else if tau < duty {
        let s = (tau - heel_off) / (duty - heel_off);
        pose_about(g.toe, toe_ground, FOOT_TOEOFF * s)
    } else {
        let s = (tau - duty) / (1.0 - duty);
        let (phi0, a0) = pose_about(g.toe, toe_ground, FOOT_TOEOFF);
        let (phi1, a1) = pose_about(g.heel, [heel_ground[0] + stride_len, 0.0], FOOT_STRIKE);
        let w = 0.5 - 0.5 * (std::f64::consts::PI * s).cos();
        let phi = phi0 + (phi1 - phi0) * w;
        let x = a0[0] + (a1[0] - a0[0]) * w;
        let y = a0[1] + (a1[1] - a0[1]) * s + SWING_LIFT * (std::f64::consts::PI * s).sin();
        (phi, [x, y])
    }
}

/// Thigh and shank absolute angles placing the ankle at `ankle` from the hip (knee forward).
fn leg_ik(g: &Geometry, hip: [f64; 2], ankle: [f64; 2]) -> (f64, f64) {
    let dx = ankle[0] - hip[0];
    let dy = ankle[1] - hip[1];
    let reach = (g.thigh + g.shank) * 0.998;
    let d = (dx * dx + dy * dy).sqrt().clamp(0.2, reach);
    let line = dx.atan2(-dy);
    let alpha = ((g.thigh.powi(2) + d * d - g.shank.powi(2)) / (2.0 * g.thigh * d))
        .clamp(-1.0, 1.0)
        .acos();
    let beta = ((g.shank.powi(2) + d * d - g.thigh.powi(2)) / (2.0 * g.shank * d))
        .clamp(-1.0, 1.0)
        .acos();
    (line + alpha, line - beta)
}

/// What [`coordinates`] needs besides the problem.
struct Shape {
    g: Geometry,
    period: f64,
    legs: [LegTiming; 2],
    /// Hip height at mid-stance above the ground (not the ankle).
    hip_height: f64,
    /// Flat-foot ankle height.
    ankle_h: f64,
    /// The hip vaults over the stance foot (else constant height).
    vault: bool,
    /// Stance height as a fraction of the leg length.
    stance_height: f64,
    lean: f64,
}

/// One foot at one time: absolute angle, ankle position, leg-time since heel strike and
/// the leg's duty factor (stride fractions).
struct Foot {
    phi: f64,
    ankle: [f64; 2],
    tau: f64,
    duty: f64,
}

/// Hip height of a vaulting hip at `hip_x`: on the arc of the stance leg kept at
/// `stance_height` of full length about its ankle; in double support blended smoothly
/// (smoothstep over the double support) from the trailing leg's arc to the leading
/// leg's, so that the height is continuous; capped at the mid-stance height and floored
/// at `VAULT_FLOOR` leg lengths.
fn vault_height(sh: &Shape, feet: &[Foot], hip_x: f64) -> f64 {
    let g = &sh.g;
    let reach = sh.stance_height * (g.thigh + g.shank);
    let arc = |f: &Foot| {
        let dx = (hip_x - f.ankle[0]).abs().min(reach);
        f.ankle[1] + (reach * reach - dx * dx).sqrt()
    };
    let stance: Vec<&Foot> = feet.iter().filter(|f| f.tau < f.duty).collect();
    let y = match stance.as_slice() {
        [one] => arc(one),
        [a, b] => {
            let (lead, trail) = if a.tau < b.tau { (a, b) } else { (b, a) };
            let left = (trail.duty - trail.tau).max(0.0);
            let p = (lead.tau / (lead.tau + left).max(1e-12)).clamp(0.0, 1.0);
            let w = p * p * (3.0 - 2.0 * p);
            (1.0 - w) * arc(trail) + w * arc(lead)
        }
        _ => sh.hip_height,
    };
    y.min(sh.hip_height)
        .max(sh.ankle_h + VAULT_FLOOR * (g.thigh + g.shank))
}

/// Generalised coordinates of the guess at time `t` of a stride.
fn coordinates(problem: &GaitProblem, sh: &Shape, t: f64) -> Vec<f64> {
    let model = &problem.model;
    let g = &sh.g;
    let period = sh.period;
    let v = problem.speed;
    let stride_len = v * period;
    let mut q = vec![0.0; model.nq()];
    let mut feet = Vec::with_capacity(model.legs().len());
    for (k, _) in model.legs().iter().enumerate() {
        let timing = &sh.legs[k.min(1)];
        let shift = timing.shift;
        let phase = (t / period - shift).rem_euclid(1.0);
        let cycles = ((t / period - shift) - phase).round();
        // ankle over which the hip passes at mid flat-foot
        let mid_flat = 0.5 * (timing.flat + timing.heel_off);
        let x_a = v * period * (mid_flat + shift) + cycles * stride_len;
        let (phi_f, ankle) = foot_pose(g, timing, phase, x_a, stride_len);
        feet.push(Foot {
            phi: phi_f,
            ankle,
            tau: phase,
            duty: timing.duty,
        });
    }
    let hip_x = v * t;
    let hip_y = if sh.vault {
        vault_height(sh, &feet, hip_x)
    } else {
        sh.hip_height
    };
    let hip = [hip_x, hip_y];
    q[0] = hip[0];
    q[1] = hip[1];
    q[2] = 0.0 - sh.lean;
    for (leg, foot) in model.legs().iter().zip(feet) {
        let (phi_t, phi_s) = leg_ik(g, hip, foot.ankle);
        q[leg.hip] = phi_t - q[2];
        q[leg.knee] = phi_s - phi_t;
        q[leg.ankle] = foot.phi - phi_s;
    }
    for (j, &(lo, hi)) in model.coordinate_limits().iter().enumerate() {
        if lo.is_finite() && hi.is_finite() {
            let margin = 0.02 * (hi - lo);
            q[j] = q[j].clamp(lo + margin, hi - margin);
        }
    }
    q
}

/// The built-in guess as a decision vector: the default member of the family.
pub fn initial_guess(problem: &GaitProblem, layout: &Layout) -> Vec<f64> {
    guess_from(problem, layout, &GuessParams::default())
}

/// The member of the guess family with parameters `params` as a decision vector. With
/// a phase sequence other than the paper's 8 phases the phases get equal durations.
pub fn guess_from(problem: &GaitProblem, layout: &Layout, params: &GuessParams) -> Vec<f64> {
    let g = Geometry::of(problem);
    let period = params.stride_time_at(problem.speed);
    let ankle_h = -Geometry::rotate(g.heel, 0.0)[1];
    let hip_height = ankle_h + params.stance_height * (g.thigh + g.shank);
    let shape = Shape {
        period,
        legs: params.leg_timing(),
        hip_height,
        ankle_h,
        vault: params.stance_height > CONSTANT_HEIGHT_UP_TO,
        stance_height: params.stance_height,
        lean: params.lean,
        g,
    };
    let mut z = vec![0.0; layout.len()];
    let n_phases = layout.phases;
    let events: Vec<f64> = if n_phases == EVENTS.len() {
        params.events().to_vec()
    } else {
        (0..n_phases).map(|k| k as f64 / n_phases as f64).collect()
    };
    let mut starts = Vec::with_capacity(n_phases);
    for k in 0..n_phases {
        let end = if k + 1 < n_phases { events[k + 1] } else { 1.0 };
        z[layout.duration(k)] = (end - events[k]) * period;
        starts.push(events[k] * period);
    }
    let nq = problem.model.nq();
    let nm = problem.model.muscles().len();
    let dt = 1e-5;
    for node in layout.all_nodes() {
        let t = starts[node.phase]
            + node.seg as f64 * z[layout.duration(node.phase)] / layout.segments as f64;
        let q = coordinates(problem, &shape, t);
        let qa = coordinates(problem, &shape, t + dt);
        let qb = coordinates(problem, &shape, t - dt);
        let xs = layout.state(node).start;
        for j in 0..nq {
            z[xs + j] = q[j];
            z[xs + nq + j] = (qa[j] - qb[j]) / (2.0 * dt);
        }
        let cs = layout.controls(node).start;
        for i in 0..layout.nu {
            z[cs + i] = if i < nm { INITIAL_ACTIVATION } else { 0.0 };
        }
    }
    z[layout.state(Node { phase: 0, seg: 0 }).start] = 0.0;
    crate::impedance::fill_initial_params(problem, &mut z);
    z
}

/// A random perturbation of `base` for seed number `seed` (seed 0 returns `base`):
/// durations scaled by up to +-10%, coordinates moved by up to 0.03 (rad or leg lengths),
/// velocities by up to 0.1, muscle forces raised by up to 0.05 `F_iso`, torque by up to
/// 0.1 of its bound; then clipped into the variable bounds.
pub fn perturb(
    base: &[f64],
    layout: &Layout,
    bounds: (&[f64], &[f64]),
    seed: u64,
    nm: usize,
) -> Vec<f64> {
    let mut z = base.to_vec();
    if seed == 0 {
        return z;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for k in 0..layout.phases {
        z[layout.duration(k)] *= 1.0 + rng.gen_range(-0.1..0.1);
    }
    let nq = layout.nx / 2;
    for node in layout.all_nodes() {
        let xs = layout.state(node).start;
        for j in 0..layout.nx {
            let amp = if j < nq { 0.03 } else { 0.1 };
            z[xs + j] += rng.gen_range(-amp..amp);
        }
        let cs = layout.controls(node).start;
        for i in 0..layout.nu {
            z[cs + i] += if i < nm {
                rng.gen_range(0.0..0.05)
            } else {
                rng.gen_range(-0.1..0.1)
            };
        }
    }
    let (lo, hi) = bounds;
    for i in 0..z.len() {
        z[i] = z[i].clamp(lo[i], hi[i]);
    }
    z
}
