//! Exact inertia of symmetric integer matrices (the knot signature's Goeritz matrix).
//!
//! Floating-point linear algebra lives elsewhere: nalgebra (the FTLE's 3×3 SVD, the fits' QR,
//! contact's small dense solves) and the hand-written banded LU of the fiber solves
//! (`fiber/banded.rs`), since neither nalgebra nor faer has a banded solver.

/// Signature (number of positive minus number of negative eigenvalues) of the symmetric integer
/// matrix `a`, computed exactly; `None` if an intermediate overflows i128.
///
/// Symmetric fraction-free (Bareiss) elimination: the k-th pivot is the k-th leading principal
/// minor M_k of a congruent matrix, so the LDLᵀ pivots are d_k = M_k / M_(k−1) and their signs
/// are sign(M_k)·sign(M_(k−1)) (Jacobi). A zero pivot is avoided by a symmetric swap with a
/// non-zero diagonal entry or, when the whole remaining diagonal is zero, by adding a row and
/// column to another (a congruence, `a_kk ← 2a_kj`). Both act on the rows and columns not yet
/// eliminated, so every entry stays a minor of one integer matrix congruent to `a` and the
/// Bareiss divisions stay exact. Entries are minors, bounded by Hadamard's inequality: for the
/// Goeritz matrix of a diagram of n crossings, about 5^(n/2), so i128 suffices to about 50
/// crossings.
///
/// ```
/// use engine::linalg::symmetric_signature;
/// // eigenvalues 1, 3, −3
/// assert_eq!(symmetric_signature(vec![vec![2, 1, 0], vec![1, 2, 0], vec![0, 0, -3]]), Some(1));
/// // zero diagonal: eigenvalues ±1
/// assert_eq!(symmetric_signature(vec![vec![0, 1], vec![1, 0]]), Some(0));
/// ```
pub fn symmetric_signature(mut a: Vec<Vec<i128>>) -> Option<i32> {
    let n = a.len();
    debug_assert!(a.iter().all(|r| r.len() == n), "square matrix");
    let swap = |a: &mut Vec<Vec<i128>>, i: usize, j: usize| {
        a.swap(i, j);
        for row in a.iter_mut() {
            row.swap(i, j);
        }
    };
    let mut prev: i128 = 1;
    let mut signature = 0i32;
    for k in 0..n {
        if a[k][k] == 0 {
            if let Some(i) = (k + 1..n).find(|&i| a[i][i] != 0) {
                swap(&mut a, k, i);
            } else {
                // All remaining diagonal entries are zero: find a non-zero off-diagonal one.
                let Some((i, j)) = (k..n)
                    .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
                    .find(|&(i, j)| a[i][j] != 0)
                else {
                    break; // the rest is zero: zero eigenvalues
                };
                swap(&mut a, k, i);
                // Row and column j added to row and column k.
                for c in 0..n {
                    a[k][c] = a[k][c].checked_add(a[j][c])?;
                }
                for r in 0..n {
                    a[r][k] = a[r][k].checked_add(a[r][j])?;
                }
            }
        }
        let p = a[k][k];
        signature += (p.signum() * prev.signum()) as i32;
        for i in k + 1..n {
            for j in k + 1..n {
                let num = a[i][j]
                    .checked_mul(p)?
                    .checked_sub(a[i][k].checked_mul(a[k][j])?)?;
                a[i][j] = num / prev;
            }
        }
        for i in k + 1..n {
            a[i][k] = 0;
            a[k][i] = 0;
        }
        prev = p;
    }
    Some(signature)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// Signature from a congruence we choose: `Pᵀ D P` with D diagonal has D's signs.
    #[test]
    fn signature_of_seeded_congruent_matrices() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
        for _ in 0..200 {
            let n = rng.gen_range(1..9);
            let d: Vec<i128> = (0..n).map(|_| rng.gen_range(-2..=2)).collect();
            // Unimodular P (upper triangular, unit diagonal) then a random permutation: P is
            // invertible, so PᵀDP has the inertia of D, zeros included.
            let mut p = vec![vec![0i128; n]; n];
            for i in 0..n {
                p[i][i] = 1;
                for j in i + 1..n {
                    p[i][j] = rng.gen_range(-2..=2);
                }
            }
            let perm: Vec<usize> = {
                let mut v: Vec<usize> = (0..n).collect();
                for i in (1..n).rev() {
                    v.swap(i, rng.gen_range(0..=i));
                }
                v
            };
            let m: Vec<Vec<i128>> = (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| (0..n).map(|k| p[k][perm[i]] * d[k] * p[k][perm[j]]).sum())
                        .collect()
                })
                .collect();
            let want: i32 = d.iter().map(|&x| x.signum() as i32).sum();
            assert_eq!(symmetric_signature(m.clone()), Some(want), "{m:?}");
        }
    }

    #[test]
    fn overflow_is_reported() {
        let big = i128::MAX / 2;
        assert_eq!(symmetric_signature(vec![vec![big, 1], vec![1, big]]), None);
    }
}
