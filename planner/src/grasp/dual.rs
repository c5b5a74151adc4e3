//! The dual search: twists `w` on the plane `c·w = 1` (`c = Σ G_i n_i`), minimising
//! `max_i ‖z_i(w)‖ / y_n,i(w)` = 1/μ* over all twists and over those that hold one contact or a
//! pair at rest; and the closed-form bound of three point contacts with one finger unloaded.

use super::cones::AffineCones;
use super::ellipsoid::Settings;
use super::map::{complement, Scaled};
use super::GraspError;

/// For three point contacts, the least μ* of the internal forces in which one finger j
/// carries a vanishing share: the other two squeeze along their line (their ratios `A_j`) and
/// finger j's force, which has no moment about that line, lies in the plane through the line
/// and `p_j` (its best ratio `B_j`, the tangent of the angle between `n_j` and that plane).
/// Every `max(A_j, B_j)` is an upper bound on μ* (add ε of finger j to the squeeze); where the
/// primal floor is active the optimum is one of them, which lets the dual stop there. `+∞` for
/// other grasps.
pub(super) fn unloaded_limit(sc: &Scaled) -> f64 {
    use crate::rotation::{cross, dot};
    if sc.torsion.is_some() || sc.n.len() != 3 {
        return f64::INFINITY;
    }
    let tan = |v: [f64; 3], n: [f64; 3]| -> f64 {
        let c = dot(v, n);
        let s = cross(v, n);
        if c > 0.0 {
            dot(s, s).sqrt() / c
        } else {
            f64::INFINITY
        }
    };
    let mut best = f64::INFINITY;
    for j in 0..3 {
        let (i, l) = ((j + 1) % 3, (j + 2) % 3);
        let u = [0, 1, 2].map(|r| sc.p[l][r] - sc.p[i][r]);
        let a = tan(u, sc.n[i]).max(tan(u.map(|x| -x), sc.n[l]));
        let nu = cross(u, [0, 1, 2].map(|r| sc.p[j][r] - sc.p[i][r]));
        let ln = dot(nu, nu).sqrt();
        if ln == 0.0 {
            continue;
        }
        let nu = nu.map(|x| x / ln);
        let t = dot(sc.n[j], nu);
        let in_plane = [0, 1, 2].map(|r| sc.n[j][r] - t * nu[r]);
        let b = tan(in_plane, sc.n[j]);
        best = best.min(a.max(b));
    }
    best
}

/// The dual search over twists on the plane `c·w = 1`: the least `max_i ‖z_i‖/y_n,i` over all
/// twists, and over the twists that leave one contact or a pair of contacts at rest (`y_i = 0`,
/// the apex of its dual cone). The restricted searches are what make the dual exact: where the
/// optimal twist holds contacts at rest (the primal optimum loads them), the twists at least as
/// good form a set of lower dimension, which no search of the full space can hit; within the
/// subspace of twists that keep those contacts at rest it is a full-dimensional set again.
pub(super) fn dual(sc: &Scaled, sigma: f64, upper: Option<f64>) -> Result<f64, GraspError> {
    let k = sc.n.len();
    let mut c = [0.0; 6];
    for (p, n) in sc.p.iter().zip(&sc.n) {
        let m = crate::rotation::cross(*p, *n);
        for r in 0..3 {
            c[r] += n[r];
            c[3 + r] += m[r];
        }
    }
    if c.iter().map(|v| v * v).sum::<f64>().sqrt() < 1e-12 * k as f64 {
        // the normal forces alone balance: a squeeze along every normal, force closure at any μ > 0
        return Ok(0.0);
    }
    // pairs at rest first (single twists), then single contacts, then all twists: each search
    // looks only for twists better than the best so far, and stops at the primal's bound
    let mut rests: Vec<Vec<usize>> = (0..k)
        .flat_map(|i| (i + 1..k).map(move |j| vec![i, j]))
        .collect();
    rests.extend((0..k).map(|i| vec![i]));
    rests.push(vec![]);
    let enough = upper.map_or(f64::NEG_INFINITY, |u| (1.0 + 1e-13) / u);
    let mut best = f64::INFINITY;
    for rest in &rests {
        let basis = resting_twists(sc, rest);
        if let Some(h) = restricted_dual(sc, sigma, &c, &basis, rest, best, enough) {
            best = best.min(h);
        }
        if best <= enough {
            break;
        }
    }
    if best <= 1e-12 {
        Err(GraspError::NoSqueeze)
    } else if best.is_finite() {
        Ok(1.0 / best)
    } else {
        // no twist is resisted by friction at any μ ≥ 1e-12: μ* is 0 to that precision
        Ok(0.0)
    }
}

/// An orthonormal basis (columns in `R⁶`) of the twists `w = (a, b)` that leave the contacts
/// `rest` at rest, in closed form: `a = p̃_i × b` keeps `p̃_i` still; a pair also needs
/// `b ∥ p̃_j − p̃_i`; a soft finger also needs `b ⊥ n_i` (no spin about its normal).
fn resting_twists(sc: &Scaled, rest: &[usize]) -> Vec<Vec<f64>> {
    let e = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let Some(&first) = rest.first() else {
        return e
            .iter()
            .flat_map(|v| {
                [
                    [v[0], v[1], v[2], 0.0, 0.0, 0.0],
                    [0.0, 0.0, 0.0, v[0], v[1], v[2]],
                ]
            })
            .map(|w| w.to_vec())
            .collect();
    };
    // candidate rotation axes b, then the constraints on them
    let mut axes: Vec<[f64; 3]> = match rest {
        [_] => e.to_vec(),
        [i, j] => vec![[0, 1, 2].map(|r| sc.p[*j][r] - sc.p[*i][r])],
        _ => vec![],
    };
    if sc.torsion.is_some() {
        // b ⊥ n_i for every resting soft finger: one constraint for one finger; for a pair,
        // the axis b ∥ p̃_j − p̃_i must satisfy both (rarely: then it is kept as it is)
        let n = sc.n[first];
        axes = if rest.len() == 1 {
            axes.iter()
                .map(|b| {
                    let t: f64 = (0..3).map(|r| b[r] * n[r]).sum();
                    [0, 1, 2].map(|r| b[r] - t * n[r])
                })
                .collect()
        } else {
            axes.into_iter()
                .filter(|b| {
                    let l = (0..3).map(|r| b[r] * b[r]).sum::<f64>().sqrt();
                    rest.iter()
                        .all(|&i| (0..3).map(|r| b[r] * sc.n[i][r]).sum::<f64>().abs() <= 1e-12 * l)
                })
                .collect()
        };
    }
    let p = sc.p[first];
    let twists: Vec<Vec<f64>> = axes
        .iter()
        .map(|b| {
            let a = crate::rotation::cross(p, *b);
            vec![a[0], a[1], a[2], b[0], b[1], b[2]]
        })
        .collect();
    orthonormal(twists)
}

/// Modified Gram–Schmidt, applied twice, dropping vectors that are dependent on the others.
fn orthonormal(vs: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let scale = vs
        .iter()
        .map(|v| v.iter().map(|x| x * x).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    let mut out: Vec<Vec<f64>> = Vec::new();
    for mut v in vs {
        for _ in 0..2 {
            for q in &out {
                let t: f64 = v.iter().zip(q).map(|(a, b)| a * b).sum();
                v.iter_mut().zip(q).for_each(|(a, b)| *a -= t * b);
            }
        }
        let l = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if l > 1e-9 * scale {
            out.push(v.into_iter().map(|x| x / l).collect());
        }
    }
    out
}

/// The least dual ratio below `level` over twists `w = B u` (B = `basis`) with `c·w = 1`, the
/// contacts in `rest` left out (they are at rest); `None` when no such twist is below `level`.
fn restricted_dual(
    sc: &Scaled,
    sigma: f64,
    c: &[f64; 6],
    basis: &[Vec<f64>],
    rest: &[usize],
    level: f64,
    enough: f64,
) -> Option<f64> {
    let r = basis.len();
    if r == 0 {
        return None;
    }
    let cb: Vec<f64> = basis
        .iter()
        .map(|b| b.iter().zip(c).map(|(x, y)| x * y).sum())
        .collect();
    let cc: f64 = cb.iter().map(|v| v * v).sum();
    if cc < 1e-24 {
        return None;
    }
    let twist = |u: &[f64]| -> Vec<f64> {
        (0..6)
            .map(|row| basis.iter().zip(u).map(|(b, x)| b[row] * x).sum())
            .collect()
    };
    let w0 = twist(&cb.iter().map(|v| v / cc).collect::<Vec<_>>());
    let unit: Vec<f64> = cb.iter().map(|v| v / cc.sqrt()).collect();
    let z: Vec<Vec<f64>> = complement(&unit).iter().map(|u| twist(u)).collect();
    // y_i = a + b × p̃_i and y_τ = b · n_i, for w = (a, b)
    let raw = |w: &[f64], p: &[f64; 3], n: &[f64; 3]| -> [f64; 4] {
        let (a, b) = ([w[0], w[1], w[2]], [w[3], w[4], w[5]]);
        let v = crate::rotation::cross(b, *p);
        [
            a[0] + v[0],
            a[1] + v[1],
            a[2] + v[2],
            b[0] * n[0] + b[1] * n[1] + b[2] * n[2],
        ]
    };
    let moving: Vec<usize> = (0..sc.n.len()).filter(|i| !rest.contains(i)).collect();
    let (k, m) = (moving.len(), z.len());
    let (mut r0, mut ra) = (vec![0.0; 4 * k], vec![0.0; 4 * k * m]);
    for (a, &i) in moving.iter().enumerate() {
        let v0 = raw(&w0, &sc.p[i], &sc.n[i]);
        r0[4 * a..4 * a + 4].copy_from_slice(&v0);
        for (col, za) in z.iter().enumerate() {
            let v = raw(za, &sc.p[i], &sc.n[i]);
            for row in 0..4 {
                ra[(4 * a + row) * m + col] = v[row];
            }
        }
    }
    let normals: Vec<[f64; 3]> = moving.iter().map(|&i| sc.n[i]).collect();
    let cones = AffineCones::new(&normals, sc.torsion.unwrap_or(0.0), &r0, &ra, m);
    let origin = vec![0.0; m];
    let start = (0..k).try_fold(0.0f64, |acc, i| {
        let (s, q) = cones.at(i, &origin);
        let nq = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        (s > 0.0).then(|| acc.max(nq / s))
    });
    // a twist with ratio below `bound` has ‖w‖ ≤ ‖G̃ᵀw‖/σ ≤ max(1, 1/γ̃) √(1 + bound²) / σ
    let gi = sc.torsion.map_or(1.0, |g| (1.0 / g).max(1.0));
    let mut bound = if level.is_finite() {
        level
    } else {
        start.unwrap_or(1e4).max(1e-3)
    };
    loop {
        let settings = Settings {
            radius: gi * (1.0 + bound * bound).sqrt() / sigma,
            rel: 1e-13,
            level,
            enough,
        };
        match cones.least_ratio(0.0, settings) {
            Some((h, _)) if h <= bound => return Some(h),
            _ if level.is_finite() || bound >= 1e12 => return None,
            _ => bound *= 1e4,
        }
    }
}
