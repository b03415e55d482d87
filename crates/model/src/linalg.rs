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

/// LDL^T of a symmetric positive-definite `n x n` matrix, without pivoting, in place.
///
/// Reads and writes the lower triangle only: afterwards the strict lower triangle holds
/// the unit-lower factor `L` and the diagonal holds `D`. Returns `Err(ratio)` with the
/// failing pivot over the largest diagonal entry when a pivot is not above `tol` times
/// that entry (or not finite).
pub(crate) fn ldl_in_place<S: Scalar>(a: &mut [S], n: usize, tol: f64) -> Result<(), f64> {
    let max_diag = (0..n).map(|i| a[i * n + i].value()).fold(0.0, f64::max);
    for k in 0..n {
        let d = a[k * n + k];
        let dv = d.value();
        if !(dv.is_finite() && dv > tol * max_diag) {
            return Err(dv / max_diag);
        }
        let inv = S::one() / d;
        for i in k + 1..n {
            let aik = a[i * n + k];
            let lik = aik * inv;
            for j in k + 1..=i {
                let t = lik * a[j * n + k];
                a[i * n + j] -= t;
            }
        }
        for i in k + 1..n {
            a[i * n + k] = a[i * n + k] * inv;
        }
    }
    Ok(())
}

/// Solves `A x = b` in place with the factor of [`ldl_in_place`].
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
            a[i * n + k] = a[i * n + k] * inv;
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
