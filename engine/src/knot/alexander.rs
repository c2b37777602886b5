//! The Alexander polynomial: determinant of a minor of the Alexander matrix, computed exactly
//! by fraction-free (Bareiss) elimination over Z[t] with overflow-checked i128 arithmetic.

use super::diagram::Diagram;
use super::poly::Laurent;

/// Rows of the Alexander matrix: one per crossing, one column per arc; entry `[c0, c1]` is
/// `c0 + c1 t`. Fox derivatives of the Wirtinger relation at the crossing.
pub(crate) fn alexander_matrix(d: &Diagram) -> Vec<Vec<[i64; 2]>> {
    let n = d.crossings();
    let l = d.seq.len();
    // Arc of edge p (edge p leaves position p); a new arc starts at each under-passage.
    let mut arc = vec![0usize; l];
    let mut cur = 0usize;
    for p in 0..l {
        if !d.seq[p].1 {
            cur += 1;
        }
        arc[p] = if cur == 0 { n - 1 } else { cur - 1 };
    }
    let mut m = vec![vec![[0i64; 2]; n]; n];
    for (x, &[pu, po]) in d.positions().iter().enumerate() {
        let over = arc[po];
        let in_u = arc[(pu + l - 1) % l];
        let out_u = arc[pu];
        let row = &mut m[x];
        row[over][0] += 1;
        row[over][1] -= 1;
        if d.sign[x] > 0 {
            row[in_u][1] += 1;
            row[out_u][0] -= 1;
        } else {
            row[in_u][0] -= 1;
            row[out_u][1] += 1;
        }
    }
    m
}

type P = Vec<i128>;

fn trim(mut p: P) -> P {
    while p.last() == Some(&0) {
        p.pop();
    }
    p
}

fn mul(a: &P, b: &P) -> Option<P> {
    if a.is_empty() || b.is_empty() {
        return Some(Vec::new());
    }
    let mut c = vec![0i128; a.len() + b.len() - 1];
    for (i, &x) in a.iter().enumerate() {
        if x == 0 {
            continue;
        }
        for (j, &y) in b.iter().enumerate() {
            c[i + j] = c[i + j].checked_add(x.checked_mul(y)?)?;
        }
    }
    Some(trim(c))
}

fn sub(a: &P, b: &P) -> Option<P> {
    let mut c = vec![0i128; a.len().max(b.len())];
    for (k, v) in c.iter_mut().enumerate() {
        *v = a.get(k).copied().unwrap_or(0).checked_sub(b.get(k).copied().unwrap_or(0))?;
    }
    Some(trim(c))
}

fn div_exact(a: &P, b: &P) -> Option<P> {
    if a.is_empty() {
        return Some(Vec::new());
    }
    let mut rem = a.clone();
    let dl = b.len();
    if dl == 0 || rem.len() < dl {
        return None;
    }
    let lead = b[dl - 1];
    let qlen = rem.len() - dl + 1;
    let mut q = vec![0i128; qlen];
    for k in (0..qlen).rev() {
        let top = rem[k + dl - 1];
        if top % lead != 0 {
            return None;
        }
        let f = top / lead;
        q[k] = f;
        for (j, &d) in b.iter().enumerate() {
            rem[k + j] = rem[k + j].checked_sub(f.checked_mul(d)?)?;
        }
    }
    if rem.iter().any(|&c| c != 0) {
        return None;
    }
    Some(trim(q))
}

/// Determinant over Z[t] by Bareiss elimination; `None` on i128 overflow.
fn det_poly(mut m: Vec<Vec<P>>) -> Option<P> {
    let n = m.len();
    if n == 0 {
        return Some(vec![1]);
    }
    let mut prev: P = vec![1];
    let mut negate = false;
    for k in 0..n - 1 {
        if m[k][k].is_empty() {
            let r = (k + 1..n).find(|&r| !m[r][k].is_empty())?;
            m.swap(k, r);
            negate = !negate;
        }
        for i in k + 1..n {
            for j in k + 1..n {
                let num = sub(&mul(&m[i][j], &m[k][k])?, &mul(&m[i][k], &m[k][j])?)?;
                m[i][j] = div_exact(&num, &prev)?;
            }
            m[i][k] = Vec::new();
        }
        prev = m[k][k].clone();
    }
    let mut d = m[n - 1][n - 1].clone();
    if negate {
        d.iter_mut().for_each(|c| *c = -*c);
    }
    Some(d)
}

/// Integer determinant by Bareiss elimination; `None` on overflow.
fn det_int(mut m: Vec<Vec<i128>>) -> Option<i128> {
    let n = m.len();
    if n == 0 {
        return Some(1);
    }
    let mut prev = 1i128;
    let mut negate = false;
    for k in 0..n - 1 {
        if m[k][k] == 0 {
            match (k + 1..n).find(|&r| m[r][k] != 0) {
                Some(r) => {
                    m.swap(k, r);
                    negate = !negate;
                }
                None => return Some(0),
            }
        }
        for i in k + 1..n {
            for j in k + 1..n {
                let num = m[i][j].checked_mul(m[k][k])?.checked_sub(m[i][k].checked_mul(m[k][j])?)?;
                m[i][j] = num / prev;
            }
            m[i][k] = 0;
        }
        prev = m[k][k];
    }
    let d = m[n - 1][n - 1];
    Some(if negate { -d } else { d })
}

/// |Δ(−1)|, the knot determinant; a quick test that needs no polynomial arithmetic.
pub(crate) fn determinant(d: &Diagram) -> Option<u64> {
    let m = alexander_matrix(d);
    let n = m.len();
    if n <= 1 {
        return Some(1);
    }
    let minor: Vec<Vec<i128>> =
        m[..n - 1].iter().map(|row| row[..n - 1].iter().map(|e| (e[0] - e[1]) as i128).collect()).collect();
    det_int(minor).and_then(|v| u64::try_from(v.unsigned_abs()).ok())
}

/// Alexander polynomial in normal form (lowest degree 0, lowest coefficient positive);
/// `None` if intermediate coefficients overflow i128.
pub(crate) fn alexander(d: &Diagram) -> Option<Laurent> {
    let m = alexander_matrix(d);
    let n = m.len();
    if n <= 1 {
        return Some(Laurent::one());
    }
    let minor: Vec<Vec<P>> = m[..n - 1]
        .iter()
        .map(|row| row[..n - 1].iter().map(|e| trim(vec![e[0] as i128, e[1] as i128])).collect())
        .collect();
    let det = det_poly(minor)?;
    let coeffs: Option<Vec<i64>> = det.iter().map(|&c| i64::try_from(c).ok()).collect();
    let p = Laurent::new(0, coeffs?);
    if p.is_zero() {
        return None;
    }
    Some(p.alexander_normal())
}
