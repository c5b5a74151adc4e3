//! Singular values and minimum-norm least squares for the small matrices of the extended
//! system (`n × s`), by one-sided Jacobi (Hestenes) rotations: the rows of `B` (of `Bᵀ` when
//! `n > s`) are rotated until mutually orthogonal, `B = U Σ Vᵀ` with `U` the accumulated
//! rotations, `Σ` the row norms and `V` the normalised rows. It computes the
//! singular values to high relative accuracy (Demmel & Veselić 1992) and, for a 5 × 8 matrix,
//! takes a fraction of the time of a bidiagonalising SVD.
//!
//! ```
//! use planner::jacobi_svd::JacobiSvd;
//! // B = [[1, 0, 1], [0, 2, 0]]: σ = 2, √2; min-norm v with B v = (2, 2) is (1, 1, 1)
//! let svd = JacobiSvd::new(&[1.0, 0.0, 0.0, 2.0, 1.0, 0.0], 2, 3);
//! assert!((svd.singular_values()[0] - 2.0).abs() < 1e-15);
//! assert!((svd.singular_values()[1] - 2f64.sqrt()).abs() < 1e-15);
//! let v = svd.solve(&[2.0, 2.0], 1e-12);
//! assert!(v.iter().all(|x| (x - 1.0).abs() < 1e-15));
//! ```

/// The decomposition `B = U Σ Vᵀ` of an `n × s` matrix. The rotations act on the shorter
/// side: the `n` rows of `B` when `n ≤ s`, otherwise the `s` rows of `Bᵀ` (its columns).
#[derive(Clone, Debug)]
pub struct JacobiSvd {
    n: usize,
    s: usize,
    /// whether the rotated matrix `M` is `Bᵀ` (`n > s`) rather than `B`
    transposed: bool,
    /// the positions along `M`'s rows (of length `c`) that are nonzero in some row
    kept: Vec<usize>,
    /// `M`'s `r` rows, rotated, holding only the `kept` positions (row i at
    /// `rows[i*kept.len()..]`): `σ_i` times a unit vector
    rows: Vec<f64>,
    /// accumulated rotations (`r × r`), column i at `rot[i*r..]`
    rot: Vec<f64>,
    /// singular values in decreasing order, and the row each belongs to
    sigma: Vec<f64>,
    order: Vec<usize>,
}

impl JacobiSvd {
    /// Decompose the column-major `n × s` matrix `b`.
    pub fn new(b: &[f64], n: usize, s: usize) -> Self {
        assert_eq!(b.len(), n * s, "matrix of the wrong size");
        let transposed = n > s;
        let (r, c) = if transposed { (s, n) } else { (n, s) };
        // M's entry (i, k): B's (k, i) when transposed, (i, k) otherwise
        let entry = |i: usize, k: usize| {
            if transposed {
                b[i * n + k]
            } else {
                b[k * n + i]
            }
        };
        // the positions along M's rows that are nonzero in some row: a zero column of M
        // stays zero under every rotation, so the rows are stored without them (the egg's
        // 18 × 14 system has four zero rows, the lifted heights of its stratum)
        let kept: Vec<usize> = (0..c)
            .filter(|&k| (0..r).any(|i| entry(i, k) != 0.0))
            .collect();
        let cc = kept.len();
        let mut rows = vec![0.0; r * cc];
        for i in 0..r {
            for (slot, &k) in kept.iter().enumerate() {
                rows[i * cc + slot] = entry(i, k);
            }
        }
        let mut svd = JacobiSvd {
            n,
            s,
            transposed,
            kept,
            rows,
            rot: vec![0.0; r * r],
            sigma: Vec::new(),
            order: Vec::new(),
        };
        (0..r).for_each(|i| svd.rot[i * r + i] = 1.0);
        svd.rotate_until_orthogonal(r, cc);
        let norms: Vec<f64> = (0..r)
            .map(|i| norm(&svd.rows[i * cc..(i + 1) * cc]))
            .collect();
        svd.order = (0..r).collect();
        svd.order.sort_by(|&a, &b| norms[b].total_cmp(&norms[a]));
        svd.sigma = svd.order.iter().map(|&i| norms[i]).collect();
        svd
    }

    /// Cyclic sweeps of [`rotate_pair`] over the `r` rows (of length `c`) until a sweep
    /// rotates none. Two kinds of pair are skipped without changing any result: rows with
    /// disjoint supports, which are exactly orthogonal (a hand's extended system is block
    /// diagonal: the object's fields, and unit fields for each fingertip), and pairs found
    /// orthogonal before whose rows have not been rotated since (the same test again).
    fn rotate_until_orthogonal(&mut self, r: usize, c: usize) {
        // which entries of each row may be nonzero (rows up to 128 long)
        let mut support: Vec<u128> = (0..r)
            .map(|i| {
                self.rows[i * c..(i + 1) * c]
                    .iter()
                    .enumerate()
                    .filter(|(_, &v)| v != 0.0)
                    .fold(
                        0u128,
                        |m, (k, _)| if k < 128 { m | 1 << k } else { u128::MAX },
                    )
            })
            .collect();
        // how often each row was rotated, and the counts when a pair was last found orthogonal
        let mut version = vec![0u32; r];
        let mut orthogonal_at = vec![(u32::MAX, u32::MAX); r * r];
        for _sweep in 0..60 {
            let mut rotated = false;
            for i in 0..r {
                for j in i + 1..r {
                    if support[i] & support[j] == 0
                        || orthogonal_at[i * r + j] == (version[i], version[j])
                    {
                        continue;
                    }
                    if rotate_pair(&mut self.rows, c, i, j, &mut self.rot, r) {
                        rotated = true;
                        version[i] += 1;
                        version[j] += 1;
                        support[i] |= support[j];
                        support[j] = support[i];
                    } else {
                        orthogonal_at[i * r + j] = (version[i], version[j]);
                    }
                }
            }
            if !rotated {
                break;
            }
        }
    }

    /// Singular values, largest first (`min(n, s)` of them).
    pub fn singular_values(&self) -> &[f64] {
        &self.sigma
    }

    /// The minimum-norm least-squares solution of `B v = d`, singular values below
    /// `cutoff` treated as zero: `v = Σ_{σ_i > cutoff} v_i (u_iᵀ d) / σ_i`.
    pub fn solve(&self, d: &[f64], cutoff: f64) -> Vec<f64> {
        assert_eq!(d.len(), self.n, "right-hand side of the wrong size");
        let r = if self.transposed { self.s } else { self.n };
        let c = self.kept.len();
        let mut v = vec![0.0; self.s];
        for (&i, &sigma) in self.order.iter().zip(&self.sigma) {
            if sigma <= cutoff || sigma == 0.0 {
                continue;
            }
            let (row, rot) = (
                &self.rows[i * c..(i + 1) * c],
                &self.rot[i * r..(i + 1) * r],
            );
            let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
            // M = B: row i is σ_i v_iᵀ and rot's column i is u_i, so the term is
            // row_i (u_iᵀ d) / σ_i²; M = Bᵀ: the roles swap, rot_i (row_iᵀ d) / σ_i²
            // (a row's dropped positions are zero: they add nothing to a sum)
            if self.transposed {
                let k = row
                    .iter()
                    .zip(&self.kept)
                    .map(|(x, &p)| x * d[p])
                    .sum::<f64>()
                    / (sigma * sigma);
                for (x, y) in v.iter_mut().zip(rot) {
                    *x += k * y;
                }
            } else {
                let k = dot(rot, d) / (sigma * sigma);
                for (y, &p) in row.iter().zip(&self.kept) {
                    v[p] += k * y;
                }
            }
        }
        v
    }
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// One Jacobi rotation making rows `i` and `j` orthogonal (applied to `u`'s columns too, `u`
/// being `n × n`);
/// `false` when they already are, to working precision.
fn rotate_pair(rows: &mut [f64], s: usize, i: usize, j: usize, u: &mut [f64], n: usize) -> bool {
    let (head, tail) = rows.split_at_mut(j * s);
    let (ri, rj) = (&mut head[i * s..(i + 1) * s], &mut tail[..s]);
    let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
    for (x, y) in ri.iter().zip(rj.iter()) {
        a += x * x;
        b += y * y;
        c += x * y;
    }
    if c == 0.0 || c.abs() <= f64::EPSILON * (a * b).sqrt() {
        return false;
    }
    let zeta = (b - a) / (2.0 * c);
    let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
    let cs = 1.0 / (1.0 + t * t).sqrt();
    let sn = cs * t;
    for (x, y) in ri.iter_mut().zip(rj.iter_mut()) {
        let (p, q) = (*x, *y);
        *x = cs * p - sn * q;
        *y = sn * p + cs * q;
    }
    let (uh, ut) = u.split_at_mut(j * n);
    for (x, y) in uh[i * n..(i + 1) * n].iter_mut().zip(ut[..n].iter_mut()) {
        let (p, q) = (*x, *y);
        *x = cs * p - sn * q;
        *y = sn * p + cs * q;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pseudo_random(len: usize, seed: u64) -> Vec<f64> {
        let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        (0..len)
            .map(|_| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
            })
            .collect()
    }

    /// Block-diagonal and unit rows (the structure the support test skips over) decompose
    /// like dense ones: same singular values as nalgebra, exact solves.
    #[test]
    fn sparse_structure() {
        for seed in 0..50u64 {
            // 18 × 14 like the egg: a dense 6 × 6 block, then unit columns e_{6+k} for k < 8,
            // the rest zero; and its transpose
            let dense = pseudo_random(36, seed + 3);
            let (n, s) = (18, 14);
            let mut b = vec![0.0; n * s];
            for j in 0..6 {
                for i in 0..6 {
                    b[j * n + i] = dense[j * 6 + i];
                }
            }
            for k in 0..8 {
                b[(6 + k) * n + 6 + k] = 1.0 + 0.1 * k as f64;
            }
            let bt: Vec<f64> = (0..n * s).map(|k| b[(k % s) * n + k / s]).collect();
            for (m, rows, cols) in [(&b, n, s), (&bt, s, n)] {
                let ours = JacobiSvd::new(m, rows, cols);
                let svd = nalgebra::DMatrix::from_column_slice(rows, cols, m).svd(false, false);
                let mut theirs: Vec<f64> = svd.singular_values.iter().copied().collect();
                theirs.sort_by(|a, b| b.total_cmp(a));
                for (x, y) in ours.singular_values().iter().zip(&theirs) {
                    assert!((x - y).abs() <= 1e-13 * theirs[0], "{seed}: {x} vs {y}");
                }
                // a right-hand side in the range: B w for a random w
                let w = pseudo_random(cols, seed + 11);
                let d: Vec<f64> = (0..rows)
                    .map(|i| (0..cols).map(|j| m[j * rows + i] * w[j]).sum())
                    .collect();
                let v = ours.solve(&d, 1e-12 * theirs[0]);
                for (i, di) in d.iter().enumerate() {
                    let bv: f64 = (0..cols).map(|j| m[j * rows + i] * v[j]).sum();
                    assert!((bv - di).abs() < 1e-12, "{seed}: row {i}: {bv} vs {di}");
                }
            }
        }
    }

    /// Tall matrices (a hand's extended system: more states than fields): the least-squares
    /// solution has a residual orthogonal to the columns (Bᵀ(Bv − d) = 0), and when the
    /// columns are dependent it is the one orthogonal to the null space.
    #[test]
    fn tall_least_squares() {
        for seed in 0..200u64 {
            let (n, s) = (7 + seed as usize % 12, 2 + seed as usize % 5);
            let mut b = pseudo_random(n * s, seed + 7);
            let d = pseudo_random(n, seed + 2000);
            let deficient = seed % 2 == 0 && s > 2;
            if deficient {
                // column s−1 = column 0 + 2 column 1: B z = 0 for z = e_{s−1} − e_0 − 2 e_1
                for i in 0..n {
                    b[(s - 1) * n + i] = b[i] + 2.0 * b[n + i];
                }
            }
            let ours = JacobiSvd::new(&b, n, s);
            let svd = nalgebra::DMatrix::from_column_slice(n, s, &b).svd(false, false);
            let mut theirs: Vec<f64> = svd.singular_values.iter().copied().collect();
            theirs.sort_by(|a, b| b.total_cmp(a));
            assert_eq!(ours.singular_values().len(), s);
            for (x, y) in ours.singular_values().iter().zip(&theirs) {
                assert!((x - y).abs() <= 1e-13 * theirs[0], "{seed}: {x} vs {y}");
            }
            let v = ours.solve(&d, 1e-12 * theirs[0]);
            let res: Vec<f64> = (0..n)
                .map(|i| (0..s).map(|j| b[j * n + i] * v[j]).sum::<f64>() - d[i])
                .collect();
            let kept = if deficient {
                theirs[s - 2]
            } else {
                theirs[s - 1]
            };
            let tol = 4.0 * (n * s) as f64 * f64::EPSILON * theirs[0] / kept;
            for j in 0..s {
                let g: f64 = (0..n).map(|i| b[j * n + i] * res[i]).sum();
                assert!(g.abs() <= tol * theirs[0], "{seed}: (Bᵀr)_{j} = {g}");
            }
            if deficient {
                let vz = v[s - 1] - v[0] - 2.0 * v[1];
                assert!(vz.abs() <= tol, "{seed}: v · z = {vz}");
            }
        }
    }

    /// Singular values agree with nalgebra's SVD; min-norm solutions solve the system to
    /// rounding (B v = d), lie in the row space (they equal Bᵀ (B Bᵀ)⁻¹ d of the rows that
    /// are independent), also when a row is a combination of others or tiny.
    #[test]
    fn singular_values_and_min_norm_solutions() {
        for seed in 0..300u64 {
            let (n, s) = (1 + seed as usize % 6, 6 + seed as usize % 5);
            let mut b = pseudo_random(n * s, seed + 1);
            let mut d = pseudo_random(n, seed + 1000);
            let deficient = seed % 3 == 0 && n > 2;
            if deficient {
                // row n−1 = row 0 + 2 row 1 (rank n − 1), and d consistent with it
                for j in 0..s {
                    b[j * n + n - 1] = b[j * n] + 2.0 * b[j * n + 1];
                }
                d[n - 1] = d[0] + 2.0 * d[1];
            }
            let tiny = seed % 5 == 0 && !deficient;
            if tiny {
                // one row scaled by 1e-9: a singular value ~1e-9
                for j in 0..s {
                    b[j * n] *= 1e-9;
                }
            }
            let ours = JacobiSvd::new(&b, n, s);
            let svd = nalgebra::DMatrix::from_column_slice(n, s, &b).svd(false, false);
            let mut theirs: Vec<f64> = svd.singular_values.iter().copied().collect();
            theirs.sort_by(|a, b| b.total_cmp(a));
            for (x, y) in ours.singular_values().iter().zip(&theirs) {
                assert!((x - y).abs() <= 1e-13 * theirs[0], "{seed}: {x} vs {y}");
            }
            let cutoff = 1e-12 * theirs[0];
            let v = ours.solve(&d, cutoff);
            let c = 4.0 * (n * s) as f64 * f64::EPSILON;
            let vmax = v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            for i in 0..n {
                let r: f64 = (0..s).map(|j| b[j * n + i] * v[j]).sum::<f64>() - d[i];
                assert!(
                    r.abs() <= c * (theirs[0] * vmax + 1.0),
                    "{seed}: residual {r}"
                );
            }
            if tiny {
                continue; // κ ~ 1e9: the normal equations below would lose all digits
            }
            // independent rows: all but the last when deficient
            let k = if deficient { n - 1 } else { n };
            let bk = nalgebra::DMatrix::from_fn(k, s, |i, j| b[j * n + i]);
            let y = (&bk * bk.transpose())
                .lu()
                .solve(&nalgebra::DVector::from_column_slice(&d[..k]))
                .unwrap();
            let w = bk.transpose() * y;
            let kept = theirs[..k].last().unwrap();
            let kappa = theirs[0] / kept;
            for (x, y) in v.iter().zip(w.iter()) {
                assert!(
                    (x - y).abs() <= c * kappa * kappa * vmax,
                    "{seed}: {x} vs {y}"
                );
            }
        }
    }
}
