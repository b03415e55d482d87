//! Forward kinematics of the planar tree: segment poses, point positions, velocities,
//! accelerations and Jacobians; energies and momenta.
//!
//! Positions inside the workspace are relative to the floating base's origin
//! `(q[0], q[1])` (the hip), which keeps the mass-matrix sums free of cancellation when
//! the walker is far from the ground origin; velocities and accelerations are absolute.

use crate::contact::Axis;
use crate::model::Model;
use gaitopt_ad::Scalar;

/// `R(c, s) v`: rotate a local vector by the angle with cosine `c` and sine `s`.
#[inline]
pub(crate) fn rotate<S: Scalar>(cs: [S; 2], v: [f64; 2]) -> [S; 2] {
    [cs[0] * v[0] - cs[1] * v[1], cs[1] * v[0] + cs[0] * v[1]]
}

/// The planar cross product `a x b = a_x b_y - a_y b_x`.
#[inline]
pub(crate) fn cross<S: Scalar>(a: [S; 2], b: [S; 2]) -> S {
    a[0] * b[1] - a[1] * b[0]
}

/// Per-segment kinematic quantities.
#[derive(Clone, Debug)]
pub(crate) struct Kinematics<S> {
    /// Cosine and sine of each segment's absolute frame angle.
    pub cs: Vec<[S; 2]>,
    /// Absolute angular velocity.
    pub omega: Vec<S>,
    /// Absolute angular acceleration.
    pub alpha: Vec<S>,
    /// Origin (proximal joint) position relative to the base origin.
    pub origin: Vec<[S; 2]>,
    /// Origin velocity.
    pub v_origin: Vec<[S; 2]>,
    /// Origin acceleration.
    pub a_origin: Vec<[S; 2]>,
    /// Centre of mass relative to the base origin.
    pub com: Vec<[S; 2]>,
    /// Centre-of-mass velocity.
    pub v_com: Vec<[S; 2]>,
    /// Centre-of-mass acceleration.
    pub a_com: Vec<[S; 2]>,
    /// Base origin `(q[0], q[1])`.
    pub base: [S; 2],
}

impl<S: Scalar> Kinematics<S> {
    pub fn new(model: &Model) -> Self {
        let n = model.segments().len();
        let z2 = [S::zero(); 2];
        Kinematics {
            cs: vec![z2; n],
            omega: vec![S::zero(); n],
            alpha: vec![S::zero(); n],
            origin: vec![z2; n],
            v_origin: vec![z2; n],
            a_origin: vec![z2; n],
            com: vec![z2; n],
            v_com: vec![z2; n],
            a_com: vec![z2; n],
            base: z2,
        }
    }

    /// Computes poses; velocities when `qd` is given (else zero); accelerations from
    /// `qdd` when given, else only the velocity-product part (`Jdot qd`).
    pub fn compute(&mut self, model: &Model, q: &[S], qd: Option<&[S]>, qdd: Option<&[S]>) {
        self.base = [q[0], q[1]];
        let z = S::zero();
        for (i, seg) in model.segments().iter().enumerate() {
            let k = seg.coordinate;
            let qdk = qd.map_or(z, |v| v[k]);
            let qddk = qdd.map_or(z, |a| a[k]);
            let (sn, c) = (q[k] + seg.rest_angle).sin_cos();
            let (cs, origin, v_o, a_o, om, al) = match seg.parent {
                None => (
                    [c, sn],
                    [z, z],
                    qd.map_or([z, z], |v| [v[0], v[1]]),
                    qdd.map_or([z, z], |a| [a[0], a[1]]),
                    qdk,
                    qddk,
                ),
                Some(p) => {
                    let r = rotate(self.cs[p], seg.joint_position);
                    let [cp, sp] = self.cs[p];
                    let (wp, ap) = (self.omega[p], self.alpha[p]);
                    let w2 = wp * wp;
                    (
                        [cp * c - sp * sn, sp * c + cp * sn],
                        [self.origin[p][0] + r[0], self.origin[p][1] + r[1]],
                        [
                            self.v_origin[p][0] - wp * r[1],
                            self.v_origin[p][1] + wp * r[0],
                        ],
                        [
                            self.a_origin[p][0] - ap * r[1] - w2 * r[0],
                            self.a_origin[p][1] + ap * r[0] - w2 * r[1],
                        ],
                        wp + qdk,
                        ap + qddk,
                    )
                }
            };
            self.cs[i] = cs;
            self.origin[i] = origin;
            self.v_origin[i] = v_o;
            self.a_origin[i] = a_o;
            self.omega[i] = om;
            self.alpha[i] = al;
            let r = rotate(cs, seg.com);
            self.com[i] = [origin[0] + r[0], origin[1] + r[1]];
            self.v_com[i] = [v_o[0] - om * r[1], v_o[1] + om * r[0]];
            let w2 = om * om;
            self.a_com[i] = [
                a_o[0] - al * r[1] - w2 * r[0],
                a_o[1] + al * r[0] - w2 * r[1],
            ];
        }
    }

    /// Position (relative to the base origin), velocity and acceleration of a point.
    #[inline]
    pub fn point(&self, model: &Model, point: usize) -> PointKin<S> {
        let p = &model.points()[point];
        let i = p.segment;
        let r = rotate(self.cs[i], p.local);
        let o = self.origin[i];
        let (om, al) = (self.omega[i], self.alpha[i]);
        let w2 = om * om;
        PointKin {
            pos: [o[0] + r[0], o[1] + r[1]],
            vel: [
                self.v_origin[i][0] - om * r[1],
                self.v_origin[i][1] + om * r[0],
            ],
            acc: [
                self.a_origin[i][0] - al * r[1] - w2 * r[0],
                self.a_origin[i][1] + al * r[0] - w2 * r[1],
            ],
        }
    }

    /// Row of the point Jacobian along `axis` (length `nq`), written into `out`.
    pub fn point_jacobian_row(&self, model: &Model, point: usize, axis: Axis, out: &mut [S]) {
        let seg = model.points()[point].segment;
        let pos = self.point(model, point).pos;
        for v in out.iter_mut() {
            *v = S::zero();
        }
        match axis {
            Axis::X => out[0] = S::one(),
            Axis::Y => out[1] = S::one(),
        }
        let mut a = Some(seg);
        while let Some(i) = a {
            let o = self.origin[i];
            let k = model.segments()[i].coordinate;
            out[k] = match axis {
                Axis::X => o[1] - pos[1],
                Axis::Y => pos[0] - o[0],
            };
            a = model.segments()[i].parent;
        }
    }
}

/// Kinematics of one point.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PointKin<S> {
    /// Position relative to the base origin.
    pub pos: [S; 2],
    /// Velocity.
    pub vel: [S; 2],
    /// Acceleration (or its velocity-product part).
    pub acc: [S; 2],
}

/// Frame (cosine, sine), origin and origin velocity and angular velocity of a segment,
/// walking up the tree (no workspace, no allocation).
fn chain<S: Scalar>(
    model: &Model,
    q: &[S],
    qd: Option<&[S]>,
    seg: usize,
) -> ([S; 2], [S; 2], [S; 2], S) {
    let s = &model.segments()[seg];
    let k = s.coordinate;
    let z = S::zero();
    let qdk = qd.map_or(z, |v| v[k]);
    let (sn, c) = (q[k] + s.rest_angle).sin_cos();
    match s.parent {
        None => (
            [c, sn],
            [q[0], q[1]],
            qd.map_or([z, z], |v| [v[0], v[1]]),
            qdk,
        ),
        Some(p) => {
            let (cs_p, o_p, v_p, w_p) = chain(model, q, qd, p);
            let r = rotate(cs_p, s.joint_position);
            let cs = [cs_p[0] * c - cs_p[1] * sn, cs_p[1] * c + cs_p[0] * sn];
            (
                cs,
                [o_p[0] + r[0], o_p[1] + r[1]],
                [v_p[0] - w_p * r[1], v_p[1] + w_p * r[0]],
                w_p + qdk,
            )
        }
    }
}

/// Ground-frame `[x, y, vx, vy]` of a point.
///
/// # Panics
/// When `q` or `qd` is shorter than `nq` or `point` is out of range.
pub fn point_state<S: Scalar>(model: &Model, q: &[S], qd: &[S], point: usize) -> [S; 4] {
    let p = &model.points()[point];
    let (cs, o, v, w) = chain(model, q, Some(qd), p.segment);
    let r = rotate(cs, p.local);
    [o[0] + r[0], o[1] + r[1], v[0] - w * r[1], v[1] + w * r[0]]
}

/// Ground-frame position of a point.
///
/// # Panics
/// When `q` is shorter than `nq` or `point` is out of range.
pub fn point_position<S: Scalar>(model: &Model, q: &[S], point: usize) -> [S; 2] {
    let p = &model.points()[point];
    let (cs, o, _, _) = chain(model, q, None, p.segment);
    let r = rotate(cs, p.local);
    [o[0] + r[0], o[1] + r[1]]
}

fn kinematics<S: Scalar>(model: &Model, q: &[S], qd: Option<&[S]>) -> Kinematics<S> {
    let mut k = Kinematics::new(model);
    k.compute(model, q, qd, None);
    k
}

/// Kinetic energy `sum_i m_i |v_ci|^2 / 2 + I_i omega_i^2 / 2`.
///
/// # Panics
/// When `q` or `qd` is shorter than `nq`. (Allocates; meant for tests and reports.)
pub fn kinetic_energy<S: Scalar>(model: &Model, q: &[S], qd: &[S]) -> S {
    let k = kinematics(model, q, Some(qd));
    let mut e = S::zero();
    for (i, s) in model.segments().iter().enumerate() {
        let v = k.v_com[i];
        e += (v[0] * v[0] + v[1] * v[1]) * (0.5 * s.mass)
            + k.omega[i] * k.omega[i] * (0.5 * s.inertia);
    }
    e
}

/// Gravitational potential energy `sum_i m_i g y_ci` (zero at ground level).
///
/// # Panics
/// As [`kinetic_energy`].
pub fn potential_energy<S: Scalar>(model: &Model, q: &[S]) -> S {
    let k = kinematics(model, q, None);
    let mut e = S::zero();
    for (i, s) in model.segments().iter().enumerate() {
        e += (k.com[i][1] + q[1]) * (s.mass * model.gravity());
    }
    e
}

/// Whole-body centre of mass in the ground frame.
///
/// # Panics
/// As [`kinetic_energy`].
pub fn center_of_mass<S: Scalar>(model: &Model, q: &[S]) -> [S; 2] {
    let k = kinematics(model, q, None);
    let mut c = [S::zero(); 2];
    for (i, s) in model.segments().iter().enumerate() {
        c[0] += k.com[i][0] * s.mass;
        c[1] += k.com[i][1] * s.mass;
    }
    let m = model.total_mass();
    [c[0] / m + q[0], c[1] / m + q[1]]
}

/// Linear momentum `sum_i m_i v_ci`.
///
/// # Panics
/// As [`kinetic_energy`].
pub fn linear_momentum<S: Scalar>(model: &Model, q: &[S], qd: &[S]) -> [S; 2] {
    let k = kinematics(model, q, Some(qd));
    let mut p = [S::zero(); 2];
    for (i, s) in model.segments().iter().enumerate() {
        p[0] += k.v_com[i][0] * s.mass;
        p[1] += k.v_com[i][1] * s.mass;
    }
    p
}

/// Angular momentum about a fixed ground point `about` (CCW positive):
/// `sum_i (c_i - about) x m_i v_ci + I_i omega_i`.
///
/// # Panics
/// As [`kinetic_energy`].
pub fn angular_momentum_about<S: Scalar>(model: &Model, q: &[S], qd: &[S], about: [S; 2]) -> S {
    let k = kinematics(model, q, Some(qd));
    let mut h = S::zero();
    for (i, s) in model.segments().iter().enumerate() {
        let r = [k.com[i][0] + q[0] - about[0], k.com[i][1] + q[1] - about[1]];
        let v = k.v_com[i];
        h += cross(r, [v[0] * s.mass, v[1] * s.mass]) + k.omega[i] * s.inertia;
    }
    h
}

/// Ground-frame position of every segment's origin and of its distal end
/// (`length` along local `x`), for stick figures.
///
/// # Panics
/// As [`kinetic_energy`].
pub fn segment_endpoints(model: &Model, q: &[f64]) -> Vec<([f64; 2], [f64; 2])> {
    let k = kinematics(model, q, None);
    model
        .segments()
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let o = [k.origin[i][0] + q[0], k.origin[i][1] + q[1]];
            let r = rotate(k.cs[i], [s.length, 0.0]);
            (o, [o[0] + r[0], o[1] + r[1]])
        })
        .collect()
}
