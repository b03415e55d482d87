//! Small dense symmetric factorisations over any [`Scalar`] (sizes up to about 15).
//!
//! Matrices are row-major slices. Pivot choices look only at [`Scalar::value`], so a
//! dual-number run takes the same path as the `f64` run.

use gaitopt_ad::Scalar;

/// Relative pivot threshold of the mass-matrix factorisation: a pivot
/// `d_k <= MASS_PIVOT_TOLERANCE * max_j M_jj` is rejected.
pub const MASS_PIVOT_TOLERANCE: f64 = 1e-12;

/// Relative pivot threshold of the contact Schur complement `S = J M^-1 J^T`
/// (diagonally pivoted LDL^T): the factorisation stops when the largest remaining
/// pivot is `<= SCHUR_PIVOT_TOLERANCE * max_j S_jj`, i.e. when the contact rows are
/// numerically dependent (a condition number beyond about `1e10`).
pub const SCHUR_PIVOT_TOLERANCE: f64 = 1e-10;

/// Solves `A x = b` in place with an LDL^T factor (unit-lower `L` in the strict lower
/// triangle, `D` on the diagonal).
pub(crate) fn ldl_solve<S: Scalar>(f: &[S], n: usize, b: &mut [S]) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= f[i * n + k] * b[k];
        }
        b[i] = s;
    }
    for i in 0..n {
        b[i] /= f[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= f[k * n + i] * b[k];
        }
        b[i] = s;
    }
}

/// LDL^T with symmetric diagonal pivoting of a symmetric positive-semidefinite
/// `n x n` matrix stored in full, in place; `perm[k]` is the original index of row `k`.
///
/// Returns `Err(ratio)` when the largest remaining pivot is not above `tol` times the
/// largest original diagonal entry (rank deficiency).
pub(crate) fn ldl_pivoted_in_place<S: Scalar>(
    a: &mut [S],
    n: usize,
    perm: &mut [usize],
    tol: f64,
) -> Result<(), f64> {
    for (k, p) in perm.iter_mut().enumerate().take(n) {
        *p = k;
    }
    let max_diag = (0..n).map(|i| a[i * n + i].value()).fold(0.0, f64::max);
    if !(max_diag.is_finite() && max_diag > 0.0) {
        return Err(0.0);
    }
    for k in 0..n {
        let mut p = k;
        for i in k + 1..n {
            if a[i * n + i].value() > a[p * n + p].value() {
                p = i;
            }
        }
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
            for i in 0..n {
                a.swap(i * n + k, i * n + p);
            }
            perm.swap(k, p);
        }
        let d = a[k * n + k];
        let dv = d.value();
        if !(dv.is_finite() && dv > tol * max_diag) {
            return Err(dv / max_diag);
        }
        let inv = S::one() / d;
        for i in k + 1..n {
            let aik = a[i * n + k];
            for j in k + 1..=i {
                let t = aik * a[j * n + k] * inv;
                a[i * n + j] -= t;
                if j != i {
                    a[j * n + i] = a[i * n + j];
                }
            }
        }
        for i in k + 1..n {
            a[i * n + k] *= inv;
            a[k * n + i] = a[i * n + k];
        }
    }
    Ok(())
}

/// Solves `A x = b` in place with the factor and permutation of
/// [`ldl_pivoted_in_place`]; `tmp` is scratch of length `n`.
pub(crate) fn ldl_pivoted_solve<S: Scalar>(
    f: &[S],
    n: usize,
    perm: &[usize],
    b: &mut [S],
    tmp: &mut [S],
) {
    for k in 0..n {
        tmp[k] = b[perm[k]];
    }
    ldl_solve(f, n, &mut tmp[..n]);
    for k in 0..n {
        b[perm[k]] = tmp[k];
    }
}

/// "No parent" marker in a coordinate-parent array.
pub(crate) const NO_PARENT: usize = usize::MAX;

/// `L^T D L` factorisation of a mass matrix with branch-induced sparsity, in place
/// (Featherstone's LTDL): `parent[k] < k` is the coordinate that `k`'s segment hangs
/// from (`NO_PARENT` for the first). Entries `(k, j)` with `j` not on `k`'s ancestor
/// chain are structurally zero and never read; eliminating the leaves first creates no
/// fill-in. Reads and writes the lower triangle only: afterwards `a[k][j]` (`j` an
/// ancestor of `k`) holds `L` and `a[k][k]` holds `D`.
///
/// Returns `Err(ratio)` with the failing pivot over the largest diagonal entry when a
/// pivot is not above `tol` times that entry (or not finite).
pub(crate) fn ltdl_in_place<S: Scalar>(
    a: &mut [S],
    n: usize,
    parent: &[usize],
    tol: f64,
) -> Result<(), f64> {
    let max_diag = (0..n).map(|i| a[i * n + i].value()).fold(0.0, f64::max);
    for k in (0..n).rev() {
        let d = a[k * n + k];
        let dv = d.value();
        if !(dv.is_finite() && dv > tol * max_diag) {
            return Err(dv / max_diag);
        }
        let inv = S::one() / d;
        let mut i = parent[k];
        while i != NO_PARENT {
            let l = a[k * n + i] * inv;
            let mut j = i;
            while j != NO_PARENT {
                let t = l * a[k * n + j];
                a[i * n + j] -= t;
                j = parent[j];
            }
            a[k * n + i] = l;
            i = parent[i];
        }
    }
    Ok(())
}

/// Solves `A x = b` in place with the factor of [`ltdl_in_place`].
pub(crate) fn ltdl_solve<S: Scalar>(f: &[S], n: usize, parent: &[usize], b: &mut [S]) {
    // L^T y = b, leaves first.
    for i in (0..n).rev() {
        let yi = b[i];
        let mut j = parent[i];
        while j != NO_PARENT {
            let t = f[i * n + j] * yi;
            b[j] -= t;
            j = parent[j];
        }
    }
    for i in 0..n {
        b[i] /= f[i * n + i];
    }
    // L x = y, root first.
    for i in 0..n {
        let mut s = b[i];
        let mut j = parent[i];
        while j != NO_PARENT {
            s -= f[i * n + j] * b[j];
            j = parent[j];
        }
        b[i] = s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A symmetric positive-definite matrix with the sparsity of a two-branch tree
    /// 0 - 1 - {2, 3}, 3 - 4.
    fn tree_matrix() -> (Vec<f64>, Vec<usize>) {
        let parent = vec![NO_PARENT, 0, 1, 1, 3];
        let n = 5;
        // A = sum over chains of v v^T + diag: build from random-ish ancestor vectors.
        let mut a = vec![0.0; n * n];
        for k in 0..n {
            // v: ones on k's ancestor chain, scaled.
            let mut chain = vec![k];
            let mut j = parent[k];
            while j != NO_PARENT {
                chain.push(j);
                j = parent[j];
            }
            for &i in &chain {
                for &j in &chain {
                    a[i * n + j] +=
                        (1.0 + 0.1 * (i + 2 * j) as f64).min(1.0 + 0.1 * (j + 2 * i) as f64);
                }
            }
            a[k * n + k] += 1.0 + k as f64;
        }
        (a, parent)
    }

    fn mul(a: &[f64], n: usize, x: &[f64]) -> Vec<f64> {
        (0..n)
            .map(|i| (0..n).map(|j| a[i * n + j] * x[j]).sum())
            .collect()
    }

    #[test]
    fn factorisations_solve_a_tree_matrix() {
        let (a, parent) = tree_matrix();
        let n = 5;
        for i in 0..n {
            for j in 0..n {
                assert_eq!(a[i * n + j], a[j * n + i]);
            }
        }
        let x: Vec<f64> = (0..n).map(|i| 0.3 * i as f64 - 0.7).collect();
        let b = mul(&a, n, &x);
        let mut f = a.clone();
        ltdl_in_place(&mut f, n, &parent, 1e-12).unwrap();
        let mut y = b.clone();
        ltdl_solve(&f, n, &parent, &mut y);
        let mut f3 = a.clone();
        let mut perm = vec![0; n];
        ldl_pivoted_in_place(&mut f3, n, &mut perm, 1e-12).unwrap();
        let mut w = b.clone();
        let mut tmp = vec![0.0; n];
        ldl_pivoted_solve(&f3, n, &perm, &mut w, &mut tmp);
        for i in 0..n {
            assert!((y[i] - x[i]).abs() < 1e-12, "ltdl {i}");
            assert!((w[i] - x[i]).abs() < 1e-12, "pivoted {i}");
        }
    }

    #[test]
    fn rank_deficiency_is_reported() {
        // [1 1; 1 1] is singular.
        let mut a = vec![1.0, 1.0, 1.0, 1.0];
        let mut perm = vec![0; 2];
        let r = ldl_pivoted_in_place(&mut a, 2, &mut perm, 1e-10).unwrap_err();
        assert!(r.abs() < 1e-10);
        let mut c = vec![1.0, 1.0, 1.0, 1.0];
        assert!(ltdl_in_place(&mut c, 2, &[NO_PARENT, 0], 1e-10).is_err());
    }

    /// A random tree (`parent[k] < k`) and a symmetric positive-definite matrix with its
    /// sparsity: `A = L D L^T` with `L` unit lower-triangular on the ancestor pairs.
    fn tree_system() -> impl proptest::strategy::Strategy<Value = (Vec<usize>, Vec<f64>, Vec<f64>)>
    {
        use proptest::prelude::*;
        (1usize..=15).prop_flat_map(|n| {
            (
                proptest::collection::vec(any::<prop::sample::Index>(), n),
                proptest::collection::vec(-2.0f64..2.0, n * n),
                proptest::collection::vec(0.05f64..5.0, n),
            )
                .prop_map(move |(picks, l_raw, d)| {
                    let parent: Vec<usize> = (0..n)
                        .map(|k| if k == 0 { NO_PARENT } else { picks[k].index(k) })
                        .collect();
                    let ancestor = |k: usize, j: usize| {
                        let mut i = parent[k];
                        while i != NO_PARENT {
                            if i == j {
                                return true;
                            }
                            i = parent[i];
                        }
                        false
                    };
                    let mut l = vec![0.0; n * n];
                    for k in 0..n {
                        l[k * n + k] = 1.0;
                        for j in 0..k {
                            if ancestor(k, j) {
                                l[k * n + j] = l_raw[k * n + j];
                            }
                        }
                    }
                    // A = L^T D L (Featherstone's ordering: leaves eliminated first)
                    let mut a = vec![0.0; n * n];
                    for i in 0..n {
                        for j in 0..n {
                            a[i * n + j] = (0..n).map(|k| l[k * n + i] * d[k] * l[k * n + j]).sum();
                        }
                    }
                    (parent, a, d)
                })
        })
    }

    proptest::proptest! {
        #[test]
        fn both_factorisations_solve_any_tree_shaped_positive_definite_system(
            (parent, a, d) in tree_system(),
            seed in 0u64..1000,
        ) {
            let n = parent.len();
            let x: Vec<f64> = (0..n).map(|i| ((i as u64 * 7 + seed) % 11) as f64 * 0.3 - 1.5).collect();
            let b = mul(&a, n, &x);
            let scale = b.iter().chain(&x).fold(1.0f64, |m, v| m.max(v.abs()));
            let mut f = a.clone();
            ltdl_in_place(&mut f, n, &parent, 1e-12).unwrap();
            for k in 0..n {
                proptest::prop_assert!((f[k * n + k] - d[k]).abs() <= 1e-8 * d[k].max(1.0), "D[{k}]");
            }
            let mut y = b.clone();
            ltdl_solve(&f, n, &parent, &mut y);
            let mut g = a.clone();
            let mut perm = vec![0; n];
            ldl_pivoted_in_place(&mut g, n, &mut perm, 1e-14).unwrap();
            let mut w = b.clone();
            let mut tmp = vec![0.0; n];
            ldl_pivoted_solve(&g, n, &perm, &mut w, &mut tmp);
            for (name, sol) in [("ltdl", &y), ("pivoted ldl", &w)] {
                let r = mul(&a, n, sol);
                for i in 0..n {
                    proptest::prop_assert!((r[i] - b[i]).abs() <= 1e-7 * scale, "{name}: residual {} at {i}", r[i] - b[i]);
                }
            }
        }
    }
}
