//! A partitioned quasi-Newton approximation of the Hessian of the Lagrangian.
//!
//! Every nonlinear term of the gait NLP depends on the parameters of one shooting segment
//! only (`[x0, s0, s1, T_p]`, 47 columns in the default case): its integration, the forces
//! at its ends, the collision after it, the clearance at its start. The Lagrangian is
//! therefore a sum of element functions `phi_b(z_b)` over overlapping column blocks, plus
//! the objective's division by the stride time, whose second derivatives follow from first
//! derivatives and are added exactly by the caller. Each element keeps a dense quasi-Newton
//! matrix updated from its own step `s_b = z_b+ - z_b-` and gradient change
//! `y_b = grad phi_b(z+) - grad phi_b(z-)` (both gradients with the current multipliers),
//! the high-rank block update of direct multiple shooting (Bock & Plitt 1984). A global
//! L-BFGS with a few pairs sees rank 6 of a 1544-column problem; the blocks together see
//! up to rank 47 per segment from the same steps.
//!
//! This module owns the sparsity of the blocks, the secant pairs and the updates. It does
//! not know what the rows mean: the caller names the block of every row and passes the
//! extra element gradients (the segment cost integrals).

#![allow(clippy::needless_range_loop)] // dense index arithmetic reads best with indices

use std::collections::HashMap;

/// How each block is updated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BlockUpdate {
    /// BFGS with Powell's damping: every block stays positive definite, so Ipopt rarely
    /// has to correct the inertia.
    #[default]
    DampedBfgs,
    /// Symmetric rank one: may become indefinite, as the true Lagrangian blocks are.
    Sr1,
}

/// Counters of the updates made so far.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct UpdateStats {
    /// Points at which the blocks were updated.
    pub points: usize,
    /// Block updates made.
    pub updates: usize,
    /// BFGS updates that needed damping.
    pub damped: usize,
    /// Block updates skipped (step too small or SR1 denominator too small).
    pub skipped: usize,
}

/// The point of the last update.
struct Point {
    z: Vec<f64>,
    jac: Vec<f64>,
    extra: Vec<f64>,
}

/// One Jacobian entry that carries curvature of its row's block.
#[derive(Clone, Copy)]
struct Entry {
    nz: u32,
    row: u32,
    block: u32,
    local: u32,
}

/// Partitioned quasi-Newton Hessian over blocks of equal size.
pub struct PartitionedQuasiNewton {
    kind: BlockUpdate,
    init: f64,
    nb: usize,
    blocks: Vec<Vec<usize>>,
    pattern: Vec<(usize, usize)>,
    index: HashMap<(usize, usize), usize>,
    /// Per block, lower-triangle positions `(a, c)` with `a >= c` in row-major order.
    block_pos: Vec<Vec<usize>>,
    entries: Vec<Entry>,
    n_extra: usize,
    mats: Vec<Vec<f64>>,
    ready: Vec<bool>,
    /// The known part of every block at the current point (`n_blocks * nb * nb`), empty
    /// when there is none.
    exact: Vec<f64>,
    prev: Option<Point>,
    stats: UpdateStats,
    // scratch
    s: Vec<f64>,
    y: Vec<f64>,
    bs: Vec<f64>,
}

impl PartitionedQuasiNewton {
    /// Blocks of `nb` columns each; `row_block[i]` names the block holding the curvature
    /// of constraint row `i` (`None`: a linear row); `jac_pattern` is the Jacobian's
    /// `(row, col)` list in value order; `extra_pairs` are further structural entries
    /// (either triangle) the caller fills itself; `n_extra` element gradients per block
    /// come with every update.
    pub fn new(
        kind: BlockUpdate,
        blocks: Vec<Vec<usize>>,
        jac_pattern: &[(usize, usize)],
        row_block: &[Option<usize>],
        extra_pairs: impl IntoIterator<Item = (usize, usize)>,
        n_extra: usize,
    ) -> Self {
        let nb = blocks.first().map_or(0, Vec::len);
        assert!(
            blocks.iter().all(|b| b.len() == nb),
            "blocks must have equal sizes"
        );
        let lower = |a: usize, c: usize| (a.max(c), a.min(c));
        let mut pairs: Vec<(usize, usize)> = Vec::new();
        for b in &blocks {
            for a in 0..nb {
                for c in 0..=a {
                    pairs.push(lower(b[a], b[c]));
                }
            }
        }
        pairs.extend(extra_pairs.into_iter().map(|(a, c)| lower(a, c)));
        pairs.sort_unstable();
        pairs.dedup();
        let index: HashMap<(usize, usize), usize> =
            pairs.iter().enumerate().map(|(k, &p)| (p, k)).collect();
        let block_pos = blocks
            .iter()
            .map(|b| {
                let mut pos = Vec::with_capacity(nb * (nb + 1) / 2);
                for a in 0..nb {
                    for c in 0..=a {
                        pos.push(index[&lower(b[a], b[c])]);
                    }
                }
                pos
            })
            .collect();
        let local_of: Vec<HashMap<usize, usize>> = blocks
            .iter()
            .map(|b| b.iter().enumerate().map(|(k, &c)| (c, k)).collect())
            .collect();
        let entries = jac_pattern
            .iter()
            .enumerate()
            .filter_map(|(nz, &(row, col))| {
                let block = row_block[row]?;
                let local = *local_of[block].get(&col)?;
                Some(Entry {
                    nz: nz as u32,
                    row: row as u32,
                    block: block as u32,
                    local: local as u32,
                })
            })
            .collect();
        let n_blocks = blocks.len();
        Self {
            kind,
            init: 1.0,
            nb,
            blocks,
            pattern: pairs,
            index,
            block_pos,
            entries,
            n_extra,
            mats: vec![vec![0.0; nb * nb]; n_blocks],
            ready: vec![false; n_blocks],
            exact: Vec::new(),
            prev: None,
            stats: UpdateStats::default(),
            s: vec![0.0; nb],
            y: vec![0.0; n_blocks * nb],
            bs: vec![0.0; nb],
        }
    }

    /// Lower-triangle `(row, col)` structure, `row >= col`.
    pub fn pattern(&self) -> &[(usize, usize)] {
        &self.pattern
    }

    /// Position of the entry `(a, c)` (either order) in [`Self::pattern`].
    pub fn position(&self, a: usize, c: usize) -> Option<usize> {
        self.index.get(&(a.max(c), a.min(c))).copied()
    }

    /// Update counters.
    pub fn stats(&self) -> UpdateStats {
        self.stats
    }

    /// Forgets every pair (the next point starts from scaled identities again).
    pub fn reset(&mut self) {
        self.prev = None;
        self.ready.fill(false);
        self.stats = UpdateStats::default();
    }

    /// Takes the point `z` with Jacobian values `jac` (pattern order) and extra element
    /// gradients `extra` (`[block][k][local]`, `n_blocks * n_extra * nb`), and updates every
    /// block with the step from the previous point. The gradients of both points are
    /// weighted by the current multipliers `mult_g` and extra weights `weights`.
    ///
    /// `exact` (`[block][a][c]`, dense symmetric, or empty) is a known part `E_b` of each
    /// block at `z`: the blocks then approximate only the rest, from the structured secant
    /// pair `(s, y - E_b s)` (Dennis, Martinez & Tapia 1989), and [`Self::add_to`] adds
    /// `E_b` back.
    pub fn update(
        &mut self,
        z: &[f64],
        jac: &[f64],
        extra: &[f64],
        mult_g: &[f64],
        weights: &[f64],
        exact: &[f64],
    ) {
        let (nb, ne) = (self.nb, self.n_extra);
        debug_assert_eq!(extra.len(), self.blocks.len() * ne * nb);
        debug_assert_eq!(weights.len(), ne);
        debug_assert!(exact.is_empty() || exact.len() == self.blocks.len() * nb * nb);
        self.exact.clear();
        self.exact.extend_from_slice(exact);
        let Some(prev) = self.prev.as_mut() else {
            self.prev = Some(Point {
                z: z.to_vec(),
                jac: jac.to_vec(),
                extra: extra.to_vec(),
            });
            return;
        };
        if prev.z == z {
            return;
        }
        // gradient changes of every element
        self.y.fill(0.0);
        for e in &self.entries {
            let nz = e.nz as usize;
            self.y[e.block as usize * nb + e.local as usize] +=
                mult_g[e.row as usize] * (jac[nz] - prev.jac[nz]);
        }
        for b in 0..self.blocks.len() {
            for k in 0..ne {
                let off = (b * ne + k) * nb;
                for a in 0..nb {
                    self.y[b * nb + a] += weights[k] * (extra[off + a] - prev.extra[off + a]);
                }
            }
        }
        for b in 0..self.blocks.len() {
            for (a, &col) in self.blocks[b].iter().enumerate() {
                self.s[a] = z[col] - prev.z[col];
            }
            if !exact.is_empty() {
                let e = &exact[b * nb * nb..(b + 1) * nb * nb];
                for a in 0..nb {
                    self.y[b * nb + a] -= dot(&e[a * nb..(a + 1) * nb], &self.s);
                }
            }
            let y = &self.y[b * nb..(b + 1) * nb];
            let outcome = update_block(
                self.kind,
                self.init,
                &mut self.mats[b],
                &mut self.ready[b],
                &self.s,
                y,
                &mut self.bs,
            );
            match outcome {
                Outcome::Updated => self.stats.updates += 1,
                Outcome::Damped => {
                    self.stats.updates += 1;
                    self.stats.damped += 1;
                }
                Outcome::Skipped => self.stats.skipped += 1,
            }
        }
        self.stats.points += 1;
        prev.z.copy_from_slice(z);
        prev.jac.copy_from_slice(jac);
        prev.extra.copy_from_slice(extra);
    }

    /// Adds the dense symmetric `nb x nb` matrix `m` of block `b` into `values`.
    pub fn add_dense_block(&self, b: usize, m: &[f64], values: &mut [f64]) {
        let nb = self.nb;
        let mut k = 0;
        for a in 0..nb {
            for c in 0..=a {
                values[self.block_pos[b][k]] += m[a * nb + c];
                k += 1;
            }
        }
    }

    /// Adds `scale` times every block matrix (with its known part) into `values` (pattern
    /// order). Blocks not updated yet contribute `init` times the identity.
    pub fn add_to(&self, scale: f64, values: &mut [f64]) {
        let nb = self.nb;
        for (b, pos) in self.block_pos.iter().enumerate() {
            let m = &self.mats[b];
            let mut k = 0;
            for a in 0..nb {
                for c in 0..=a {
                    let mut v = if self.ready[b] {
                        m[a * nb + c]
                    } else if a == c {
                        self.init
                    } else {
                        0.0
                    };
                    if !self.exact.is_empty() {
                        v += self.exact[(b * nb + a) * nb + c];
                    }
                    values[pos[k]] += scale * v;
                    k += 1;
                }
            }
        }
    }
}

enum Outcome {
    Updated,
    Damped,
    Skipped,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// One dense block update (`m` row-major, symmetric).
fn update_block(
    kind: BlockUpdate,
    init: f64,
    m: &mut [f64],
    ready: &mut bool,
    s: &[f64],
    y: &[f64],
    bs: &mut [f64],
) -> Outcome {
    let n = s.len();
    let ss = dot(s, s);
    let yy = dot(y, y);
    if ss <= 1e-28 || !yy.is_finite() {
        return Outcome::Skipped;
    }
    let sy = dot(s, y);
    if !*ready {
        // scaled identity first (Shanno-Phua), so the first update sees the right size
        let gamma = if sy > 0.0 {
            yy / sy
        } else if yy > 0.0 {
            (yy / ss).sqrt()
        } else {
            init
        };
        let gamma = gamma.clamp(1e-8, 1e8);
        m.fill(0.0);
        for a in 0..n {
            m[a * n + a] = gamma;
        }
        *ready = true;
    }
    for a in 0..n {
        bs[a] = dot(&m[a * n..(a + 1) * n], s);
    }
    let sbs = dot(s, bs);
    match kind {
        BlockUpdate::DampedBfgs => {
            if sbs <= 1e-300 {
                return Outcome::Skipped;
            }
            let (theta, damped) = if sy >= 0.2 * sbs {
                (1.0, false)
            } else {
                (0.8 * sbs / (sbs - sy), true)
            };
            // r = theta y + (1 - theta) B s, with s'r >= 0.2 s'Bs > 0
            let r: Vec<f64> = (0..n)
                .map(|a| theta * y[a] + (1.0 - theta) * bs[a])
                .collect();
            let sr = dot(s, &r);
            for a in 0..n {
                for c in 0..n {
                    m[a * n + c] += r[a] * r[c] / sr - bs[a] * bs[c] / sbs;
                }
            }
            if damped {
                Outcome::Damped
            } else {
                Outcome::Updated
            }
        }
        BlockUpdate::Sr1 => {
            // v = y - B s; skip when v's s is small against |s||v| (Nocedal & Wright 6.26)
            let v: Vec<f64> = (0..n).map(|a| y[a] - bs[a]).collect();
            let vs = dot(&v, s);
            let vv = dot(&v, &v);
            if vv <= 1e-28 * yy.max(1e-300) || vs.abs() < 1e-8 * (ss * vv).sqrt() {
                return Outcome::Skipped;
            }
            for a in 0..n {
                for c in 0..n {
                    m[a * n + c] += v[a] * v[c] / vs;
                }
            }
            Outcome::Updated
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Two overlapping blocks over 5 columns, no constraint rows: only extra gradients.
    fn two_blocks(kind: BlockUpdate) -> PartitionedQuasiNewton {
        PartitionedQuasiNewton::new(kind, vec![vec![0, 1, 2], vec![2, 3, 4]], &[], &[], [], 1)
    }

    /// A partially separable quadratic `1/2 z_b' H_b z_b` per block and its gradients.
    fn quadratic() -> [[f64; 9]; 2] {
        [
            [4.0, 1.0, 0.5, 1.0, 3.0, -0.2, 0.5, -0.2, 2.0],
            [1.0, 0.3, 0.0, 0.3, 5.0, 1.0, 0.0, 1.0, 2.5],
        ]
    }

    fn block_gradients(h: &[[f64; 9]; 2], z: &[f64]) -> Vec<f64> {
        let cols = [[0, 1, 2], [2, 3, 4]];
        let mut g = Vec::new();
        for b in 0..2 {
            for a in 0..3 {
                g.push((0..3).map(|c| h[b][a * 3 + c] * z[cols[b][c]]).sum());
            }
        }
        g
    }

    #[test]
    fn pattern_is_lower_triangle_without_duplicates() {
        let q = two_blocks(BlockUpdate::DampedBfgs);
        let p = q.pattern();
        assert!(p.iter().all(|&(r, c)| r >= c));
        let mut sorted = p.to_vec();
        sorted.dedup();
        assert_eq!(sorted.len(), p.len());
        // 6 + 6 entries minus the shared diagonal (2, 2)
        assert_eq!(p.len(), 11);
        assert_eq!(q.position(1, 2), q.position(2, 1));
        assert_eq!(q.position(0, 4), None);
    }

    #[test]
    fn sr1_recovers_a_separable_quadratic() {
        let h = quadratic();
        let mut q = two_blocks(BlockUpdate::Sr1);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..12 {
            let z: Vec<f64> = (0..5).map(|_| rng.gen_range(-1.0..1.0)).collect();
            q.update(&z, &[], &block_gradients(&h, &z), &[], &[1.0], &[]);
        }
        let mut values = vec![0.0; q.pattern().len()];
        q.add_to(1.0, &mut values);
        let cols = [[0, 1, 2], [2, 3, 4]];
        let mut exact = vec![0.0; values.len()];
        for b in 0..2 {
            for a in 0..3 {
                for c in 0..=a {
                    let pos = q.position(cols[b][a], cols[b][c]).unwrap();
                    exact[pos] += h[b][a * 3 + c];
                }
            }
        }
        for (v, e) in values.iter().zip(&exact) {
            assert!((v - e).abs() < 1e-8, "{v} vs {e}");
        }
    }

    #[test]
    fn damped_bfgs_meets_the_secant_condition_and_stays_positive() {
        let h = quadratic();
        let mut q = two_blocks(BlockUpdate::DampedBfgs);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut z_prev: Vec<f64> = (0..5).map(|_| rng.gen_range(-1.0..1.0)).collect();
        q.update(
            &z_prev,
            &[],
            &block_gradients(&h, &z_prev),
            &[],
            &[1.0],
            &[],
        );
        for _ in 0..6 {
            let z: Vec<f64> = (0..5).map(|_| rng.gen_range(-1.0..1.0)).collect();
            let g = block_gradients(&h, &z);
            q.update(&z, &[], &g, &[], &[1.0], &[]);
            let g_prev = block_gradients(&h, &z_prev);
            // the blocks are positive definite: no damping, and B s = y exactly
            let cols = [[0, 1, 2], [2, 3, 4]];
            for b in 0..2 {
                let m = &q.mats[b];
                for a in 0..3 {
                    let bs: f64 = (0..3)
                        .map(|c| m[a * 3 + c] * (z[cols[b][c]] - z_prev[cols[b][c]]))
                        .sum();
                    let y = g[b * 3 + a] - g_prev[b * 3 + a];
                    assert!((bs - y).abs() < 1e-10, "block {b} row {a}: {bs} vs {y}");
                }
                // Cholesky-free positivity check: a 3x3 symmetric matrix is positive
                // definite when its leading minors are
                let d1 = m[0];
                let d2 = m[0] * m[4] - m[1] * m[3];
                let d3 = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6])
                    + m[2] * (m[3] * m[7] - m[4] * m[6]);
                assert!(d1 > 0.0 && d2 > 0.0 && d3 > 0.0);
            }
            z_prev = z;
        }
        assert_eq!(q.stats().damped, 0);
        assert_eq!(q.stats().updates, 12);
    }

    #[test]
    fn damping_keeps_negative_curvature_out() {
        // a concave block: y = -s, so s'y < 0 and every update is damped
        let mut q =
            PartitionedQuasiNewton::new(BlockUpdate::DampedBfgs, vec![vec![0, 1]], &[], &[], [], 1);
        let pts = [[0.0, 0.0], [1.0, 0.5], [0.3, -0.4], [-0.8, 0.1]];
        for p in pts {
            q.update(&p, &[], &[-p[0], -p[1]], &[], &[1.0], &[]);
        }
        let m = &q.mats[0];
        assert!(m[0] > 0.0 && m[0] * m[3] - m[1] * m[2] > 0.0);
        assert_eq!(q.stats().damped, 3);
    }

    #[test]
    fn constraint_rows_enter_with_their_multipliers() {
        // one row c(z) = z0^2 z1 in block 0 and one linear row (no block); the Jacobian
        // pattern carries both, and an extra column (2) of row 0 outside the block
        let pattern = [(0, 0), (0, 1), (0, 2), (1, 1)];
        let mut q = PartitionedQuasiNewton::new(
            BlockUpdate::Sr1,
            vec![vec![0, 1]],
            &pattern,
            &[Some(0), None],
            [],
            0,
        );
        let mult_g = [2.0, 5.0];
        let jac_at = |z: &[f64]| vec![2.0 * z[0] * z[1], z[0] * z[0], 1.0, 1.0];
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        // near a point the quadratic model is nearly exact: SR1 recovers the Hessian of
        // lambda_0 c to the size of the steps
        let base = [0.7, -0.4, 0.0];
        for _ in 0..8 {
            let z: Vec<f64> = base
                .iter()
                .map(|b| b + 1e-4 * rng.gen_range(-1.0..1.0))
                .collect();
            q.update(&z, &jac_at(&z), &[], &mult_g, &[], &[]);
        }
        let mut values = vec![0.0; q.pattern().len()];
        q.add_to(1.0, &mut values);
        let h = |a, c| values[q.position(a, c).unwrap()];
        // lambda_0 * [[2 z1, 2 z0], [2 z0, 0]]
        assert!((h(0, 0) - 2.0 * 2.0 * base[1]).abs() < 1e-3);
        assert!((h(1, 0) - 2.0 * 2.0 * base[0]).abs() < 1e-3);
        assert!(h(1, 1).abs() < 1e-3);
    }
}
