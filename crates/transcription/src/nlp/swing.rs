//! Where the clearance rows between the nodes look: swing-point coordinates along a
//! segment's integration, as functions of the segment parameters.
//!
//! Sub-step `k` of a segment (of `S`) runs from the sub-step boundary state `x_k` to
//! `x_(k+1)` (`x_0` the segment start, `x_S` the integrated end state) in time
//! `h = T_p / (N S)`. Inside it, at fraction `s` in [0, 1), the coordinates are taken
//! from the cubic Hermite interpolant of the positions and their rates at both ends,
//!
//! `q(s) = h00(s) q_k + h01(s) q_(k+1) + h (h10(s) qd_k + h11(s) qd_(k+1))`,
//!
//! RK4's own dense output for the positions, accurate to `O(h^4)`; at `s = 0` it is the
//! boundary state itself. `q(s)` is linear in the boundary states and bilinear in `h`
//! and their velocities, so its derivatives follow from the integration's sensitivities.

use crate::integrate::SegmentResult;

/// The cubic Hermite basis at `s`: `[h00, h10, h01, h11]`.
pub(super) fn hermite(s: f64) -> [f64; 4] {
    let (s2, s3) = (s * s, s * s * s);
    [
        2.0 * s3 - 3.0 * s2 + 1.0,
        s3 - 2.0 * s2 + s,
        -2.0 * s3 + 3.0 * s2,
        s3 - s2,
    ]
}

/// A swing sample of one segment: sub-step `step` at fraction `frac`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct SwingSample {
    pub step: usize,
    pub frac: f64,
}

/// The samples of a segment of `substeps` sub-steps with `per_substep` samples each
/// (the boundaries and `per_substep - 1` interior points), without the segment start
/// (the node, which has its own row).
pub(super) fn samples(substeps: usize, per_substep: usize) -> impl Iterator<Item = SwingSample> {
    (0..substeps)
        .flat_map(move |step| {
            (0..per_substep).map(move |i| SwingSample {
                step,
                frac: i as f64 / per_substep as f64,
            })
        })
        .filter(|s| s.step > 0 || s.frac > 0.0)
}

/// Read access to a segment's boundary states and their sensitivities.
pub(super) struct Boundaries<'a> {
    pub x0: &'a [f64],
    pub seg: &'a SegmentResult,
    pub substeps: usize,
    pub nx: usize,
    pub np: usize,
}

impl Boundaries<'_> {
    /// State at boundary `k` (0 ..= substeps).
    pub fn state(&self, k: usize) -> &[f64] {
        if k == 0 {
            self.x0
        } else if k == self.substeps {
            &self.seg.x_end
        } else {
            &self.seg.sub_x[(k - 1) * self.nx..k * self.nx]
        }
    }

    /// Row `i` of `d x_k / d params` into `out` (`np`).
    pub fn sens_row(&self, k: usize, i: usize, out: &mut [f64]) {
        let np = self.np;
        if k == 0 {
            out.fill(0.0);
            out[i] = 1.0;
        } else if k == self.substeps {
            out.copy_from_slice(&self.seg.sens[i * np..(i + 1) * np]);
        } else {
            let base = (k - 1) * self.nx * np + i * np;
            out.copy_from_slice(&self.seg.sub_sens[base..base + np]);
        }
    }
}

/// Coordinates at a swing sample and their tangent `d q / d params` (`nq x np`).
pub(super) struct SwingPoint {
    pub q: Vec<f64>,
    pub tangent: Vec<f64>,
    /// `h * [h10, h11]`: the weights of the boundary velocities in `q`.
    pub vel_weights: [f64; 2],
    /// `[h00, h01]`: the weights of the boundary positions.
    pub pos_weights: [f64; 2],
}

/// `q(s)` of `sample` and, `with_tangent`, its tangent (else left empty); `h` is the
/// sub-step, `dh_dt` its derivative in the phase duration (parameter `col_t`).
pub(super) fn swing_point(
    b: &Boundaries,
    sample: SwingSample,
    nq: usize,
    (h, dh_dt, col_t): (f64, f64, usize),
    with_tangent: bool,
) -> SwingPoint {
    let np = b.np;
    let [h00, h10, h01, h11] = hermite(sample.frac);
    let (k0, k1) = (sample.step, sample.step + 1);
    let (x0, x1) = (b.state(k0), b.state(k1));
    let interior = sample.frac > 0.0;
    let q: Vec<f64> = (0..nq)
        .map(|a| {
            if interior {
                h00 * x0[a] + h01 * x1[a] + h * (h10 * x0[nq + a] + h11 * x1[nq + a])
            } else {
                x0[a]
            }
        })
        .collect();
    let mut tangent = vec![0.0; if with_tangent { nq * np } else { 0 }];
    let mut row = vec![0.0; np];
    for a in (0..nq).filter(|_| with_tangent) {
        let t = &mut tangent[a * np..(a + 1) * np];
        if !interior {
            b.sens_row(k0, a, t);
            continue;
        }
        for (k, i, w) in [
            (k0, a, h00),
            (k1, a, h01),
            (k0, nq + a, h * h10),
            (k1, nq + a, h * h11),
        ] {
            b.sens_row(k, i, &mut row);
            for (tv, rv) in t.iter_mut().zip(&row) {
                *tv += w * rv;
            }
        }
        t[col_t] += dh_dt * (h10 * x0[nq + a] + h11 * x1[nq + a]);
    }
    let (pos_weights, vel_weights) = if interior {
        ([h00, h01], [h * h10, h * h11])
    } else {
        ([1.0, 0.0], [0.0, 0.0])
    };
    SwingPoint {
        q,
        tangent,
        vel_weights,
        pos_weights,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_interpolates_a_cubic_exactly() {
        // q(t) = 1 + 2t - t^2 + 0.5 t^3 on [0, h]
        let h = 0.3;
        let q = |t: f64| 1.0 + 2.0 * t - t * t + 0.5 * t * t * t;
        let qd = |t: f64| 2.0 - 2.0 * t + 1.5 * t * t;
        for s in [0.0, 0.25, 0.5, 0.75, 1.0] {
            let [a, b, c, d] = hermite(s);
            let v = a * q(0.0) + c * q(h) + h * (b * qd(0.0) + d * qd(h));
            assert!((v - q(s * h)).abs() < 1e-14, "s = {s}: {v} vs {}", q(s * h));
        }
    }

    #[test]
    fn samples_skip_the_node_and_cover_every_substep() {
        let all: Vec<SwingSample> = samples(3, 2).collect();
        assert_eq!(all.len(), 5);
        assert_eq!(all[0], SwingSample { step: 0, frac: 0.5 });
        assert_eq!(all[1], SwingSample { step: 1, frac: 0.0 });
        assert_eq!(samples(4, 1).count(), 3);
    }
}
