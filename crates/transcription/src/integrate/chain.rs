//! The chain rule from a stage's own inputs to the segment parameters
//! `p = [x0, s0, s1, T_p]`: `d f / d p = J_x dY/dp + J_u du/dp` for rows of the dynamics
//! ([`chain_rows`], [`ControlChain`]), and `w D' H D` for the curvature of one cost term in
//! its inputs `(u, udot, v)` ([`TermGeometry`]).

#![allow(clippy::needless_range_loop)] // dense index arithmetic reads best with indices

/// Where one cost term's inputs `(u_k, udot_k, v)` sit among the segment parameters:
/// `u_k` on `s0_k, s1_k`, `udot_k = sc (s1_k - s0_k) / h_seg` on those and `T`, and `v`
/// with a dense sensitivity row `g`.
pub(crate) struct TermGeometry {
    pub np: usize,
    pub col_s0: usize,
    pub col_s1: usize,
    pub col_t: usize,
    pub theta: f64,
    pub h_seg: f64,
    pub t_phase: f64,
}

impl TermGeometry {
    /// Adds `w D' H D` to the lower triangle of `m` (`np x np`), `D` the 3 x np
    /// sensitivities of control `k`'s term.
    #[allow(clippy::too_many_arguments)]
    pub fn add(
        &self,
        m: &mut [f64],
        w: f64,
        hm: &[[f64; 3]; 3],
        k: usize,
        sc: f64,
        udot: f64,
        g: &[f64],
    ) {
        let np = self.np;
        let (d0, d1) = self.sparse(k, sc, udot);
        let sparse: [&[(usize, f64)]; 2] = [&d0, &d1];
        // dense-dense: H_vv g g'
        let hvv = w * hm[2][2];
        if hvv != 0.0 {
            for r in 0..np {
                let gr = hvv * g[r];
                if gr != 0.0 {
                    for c in 0..=r {
                        m[r * np + c] += gr * g[c];
                    }
                }
            }
        }
        // sparse-dense: H_av (d_a g' + g d_a')
        for (ai, da) in sparse.iter().enumerate() {
            add_sparse_dense(m, np, w * hm[ai][2], da, g);
        }
        add_sparse_sparse(m, np, w, hm, sparse);
    }

    /// The part of [`TermGeometry::add`] that is not a state-space weight when the
    /// term's `v = a' x` is linear in the state: the cross terms of `udot` (and `T`) with
    /// `v` and the sparse-sparse block. The rest, `w H_vv g g'` and `w H_uv (d_u g' + g d_u')`
    /// with `g = ds' a`, is `ds' (w H_vv a a') ds` and a cross weight `w H_uv a` on control
    /// `k`, which the caller takes through the stage tangent in one product.
    #[allow(clippy::too_many_arguments)]
    pub fn add_outside_state(
        &self,
        m: &mut [f64],
        w: f64,
        hm: &[[f64; 3]; 3],
        k: usize,
        sc: f64,
        udot: f64,
        g: &[f64],
    ) {
        let np = self.np;
        let (d0, d1) = self.sparse(k, sc, udot);
        add_sparse_dense(m, np, w * hm[1][2], &d1, g);
        add_sparse_sparse(m, np, w, hm, [&d0, &d1]);
    }
}

/// A term's sparse sensitivities: of `u` (2 columns) and of `udot` (3 columns).
type Sparse = ([(usize, f64); 2], [(usize, f64); 3]);

impl TermGeometry {
    /// The sparse sensitivities of control `k`'s term: of `u` (`s0`, `s1` columns) and
    /// of `udot` (`s0`, `s1` and `T` columns).
    fn sparse(&self, k: usize, sc: f64, udot: f64) -> Sparse {
        let (a, b) = (self.col_s0 + k, self.col_s1 + k);
        let d0 = [(a, (1.0 - self.theta) * sc), (b, self.theta * sc)];
        let d1 = [
            (a, -sc / self.h_seg),
            (b, sc / self.h_seg),
            (self.col_t, -udot / self.t_phase),
        ];
        (d0, d1)
    }
}

/// `hav (d g' + g d')` for the sparse sensitivity `d` and the dense `g`, lower triangle.
fn add_sparse_dense(m: &mut [f64], np: usize, hav: f64, d: &[(usize, f64)], g: &[f64]) {
    if hav == 0.0 {
        return;
    }
    for &(j, vj) in d {
        let f = hav * vj;
        for c in 0..=j {
            m[j * np + c] += f * g[c];
        }
        for r in j..np {
            m[r * np + j] += f * g[r];
        }
    }
}

/// `w d_a' H_ab d_b` over the sparse sensitivities `d0` (of `u`) and `d1` (of `udot`),
/// lower triangle.
fn add_sparse_sparse(
    m: &mut [f64],
    np: usize,
    w: f64,
    hm: &[[f64; 3]; 3],
    sparse: [&[(usize, f64)]; 2],
) {
    for (ai, da) in sparse.iter().enumerate() {
        for (bi, db) in sparse.iter().enumerate() {
            let hab = w * hm[ai][bi];
            if hab == 0.0 {
                continue;
            }
            for &(i, vi) in da.iter() {
                for &(j, vj) in db.iter() {
                    if i >= j {
                        m[i * np + j] += hab * vi * vj;
                    }
                }
            }
        }
    }
}

/// `out (nr x np) = J_x ds + J_u du` where `jac` is `nr x (nx + nu)` with columns
/// `[q, qd, u]` (`J_x` its first `nx` columns) and `du = d u / d params` is diagonal in two
/// blocks: `d u_i / d s0_i = c0[i]` (columns `col_s0 + i`) and `d u_i / d s1_i = c1[i]`
/// (columns `col_s1 + i`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn chain_rows(
    jac: &[f64],
    nr: usize,
    nx: usize,
    nu: usize,
    ds: &[f64],
    np: usize,
    controls: ControlChain,
    out: &mut [f64],
) {
    let ncol = nx + nu;
    for r in 0..nr {
        let o = &mut out[r * np..(r + 1) * np];
        o.fill(0.0);
        let jr = &jac[r * ncol..(r + 1) * ncol];
        for (i, &g) in jr[..nx].iter().enumerate() {
            if g != 0.0 {
                let src = &ds[i * np..(i + 1) * np];
                for (a, b) in o.iter_mut().zip(src) {
                    *a += g * b;
                }
            }
        }
        for (i, &g) in jr[nx..].iter().enumerate() {
            o[controls.col_s0 + i] += g * controls.c0[i];
            o[controls.col_s1 + i] += g * controls.c1[i];
        }
    }
}

/// How the physical controls depend on the segment parameters (see [`chain_rows`]).
#[derive(Clone, Copy)]
pub(crate) struct ControlChain<'a> {
    pub col_s0: usize,
    pub col_s1: usize,
    pub c0: &'a [f64],
    pub c1: &'a [f64],
}
