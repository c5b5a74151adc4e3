//! Grasp mechanics for point contacts with friction: the grasp map (seed eq. 17) and the least
//! friction coefficient μ* that gives force closure, with exact (circular) friction cones.
//!
//! With contact i at `p_i` with inward unit normal `n_i`, a contact force `f_i ∈ R³` exerts the
//! wrench `(f_i, p_i × f_i)`; stacking gives `G f` (G is 6 × 3k). A grasp is force closure iff G
//! has rank 6 and some internal force `f ∈ ker G` lies strictly inside every friction cone
//! `‖f_i − (f_i·n_i) n_i‖ < μ f_i·n_i`. So `μ* = inf over f ∈ ker G of max_i tan∠(f_i, n_i)`,
//! a quasi-convex problem (its sublevel sets are intersections of second-order cones) over the
//! null-space coordinates, solved here by the central-cut ellipsoid method on the plane
//! `Σ f_n = 1` (cuts from the violated normal force or the gradient of the largest ratio).
//! [`least_friction_warm`] also offers a fast upper bound warm-started from a nearby optimum.
//!
//! ```
//! use planner::grasp::{least_friction, Contact};
//! // three contacts on the unit sphere at polar angle β, azimuths 0/120/240°: μ* = cot β
//! let beta = 1.1f64;
//! let contacts: Vec<Contact> = (0..3).map(|k| {
//!     let a = k as f64 * 2.0 * std::f64::consts::PI / 3.0;
//!     let p = [beta.sin() * a.cos(), beta.sin() * a.sin(), beta.cos()];
//!     Contact { p, n: [-p[0], -p[1], -p[2]] }
//! }).collect();
//! let mu = least_friction(&contacts).unwrap();
//! assert!((mu - 1.0 / beta.tan()).abs() < 1e-7);
//! ```

use nalgebra::DMatrix;

/// A point contact with friction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Contact point (object frame).
    pub p: [f64; 3],
    /// Unit normal pointing into the object.
    pub n: [f64; 3],
}

/// Why a grasp cannot be force closure.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GraspError {
    /// Too few or degenerate contacts: the grasp map cannot span all wrenches.
    #[error(
        "the grasp map has rank {0} < 6: these contacts cannot resist every wrench at any friction"
    )]
    RankDeficient(usize),
    /// No internal force pushes into every contact.
    #[error("no internal force presses into every contact: not force closure at any friction coefficient")]
    NoSqueeze,
    /// Bad input.
    #[error("bad contact data: {0}")]
    Input(String),
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The grasp map `G = [Ad^T_{g_{oc_i}} B_{c_i}]` for point contacts with friction, in the object
/// frame: column block i maps `f_i` to `(f_i, p_i × f_i)`.
pub fn grasp_map(contacts: &[Contact]) -> DMatrix<f64> {
    let mut g = DMatrix::zeros(6, 3 * contacts.len());
    for (i, c) in contacts.iter().enumerate() {
        for j in 0..3 {
            let mut e = [0.0; 3];
            e[j] = 1.0;
            let t = cross(c.p, e);
            for r in 0..3 {
                g[(r, 3 * i + j)] = e[r];
                g[(3 + r, 3 * i + j)] = t[r];
            }
        }
    }
    g
}

/// The grasp map of soft-finger contacts: column block i maps `(f_i, τ_i)` to
/// `(f_i, p_i × f_i + τ_i n_i)` (a torsional moment about the normal is transmitted).
pub fn grasp_map_soft(contacts: &[Contact]) -> DMatrix<f64> {
    let point = grasp_map(contacts);
    let mut g = DMatrix::zeros(6, 4 * contacts.len());
    for (i, c) in contacts.iter().enumerate() {
        for j in 0..3 {
            g.set_column(4 * i + j, &point.column(3 * i + j));
        }
        for r in 0..3 {
            g[(3 + r, 4 * i + 3)] = c.n[r];
        }
    }
    g
}

/// The least friction coefficient μ* for force closure (the grasp is force closure for every
/// μ > μ*).
pub fn least_friction(contacts: &[Contact]) -> Result<f64, GraspError> {
    least(contacts, None)
}

/// μ* for soft-finger contacts with torsional coefficient `torsion` (γ), using the elliptic
/// soft-finger cone `‖(f_t, τ/γ)‖ ≤ μ f_n`; setting τ = 0 recovers the point contact, so this
/// never exceeds [`least_friction`].
pub fn least_friction_soft(contacts: &[Contact], torsion: f64) -> Result<f64, GraspError> {
    if !(torsion > 0.0 && torsion.is_finite()) {
        return Err(GraspError::Input(format!(
            "torsional coefficient must be positive, got {torsion}"
        )));
    }
    least(contacts, Some(torsion))
}

fn least(contacts: &[Contact], torsion: Option<f64>) -> Result<f64, GraspError> {
    least_friction_warm(contacts, torsion, None).map(|r| r.0)
}

/// μ* (point contacts for `torsion = None`, soft fingers otherwise) and the optimal internal
/// force (stacked per contact: 3 or 4 numbers each). With `warm` — the optimal force of a
/// nearby grasp of the same fingers — a single short search from its projection on the new
/// internal-force space replaces the cold search with restarts (a planner's fast path).
pub fn least_friction_warm(
    contacts: &[Contact],
    torsion: Option<f64>,
    warm: Option<&[f64]>,
) -> Result<(f64, Vec<f64>), GraspError> {
    for (i, c) in contacts.iter().enumerate() {
        let l = (c.n[0] * c.n[0] + c.n[1] * c.n[1] + c.n[2] * c.n[2]).sqrt();
        if !c.p.iter().chain(c.n.iter()).all(|v| v.is_finite()) || (l - 1.0).abs() > 1e-9 {
            return Err(GraspError::Input(format!(
                "contact {}: points must be finite and normals unit length",
                i + 1
            )));
        }
    }
    let g = if torsion.is_some() {
        grasp_map_soft(contacts)
    } else {
        grasp_map(contacts)
    };
    let cols_total = g.ncols();
    // rank and null space of G from the eigen decomposition of Gᵀ G
    let eig = (g.transpose() * &g).symmetric_eigen();
    let top = eig
        .eigenvalues
        .iter()
        .fold(0.0f64, |a, &s| a.max(s))
        .max(1.0);
    let tol = 1e-12 * top;
    let rank = eig.eigenvalues.iter().filter(|&&s| s > tol).count();
    if rank < 6 {
        return Err(GraspError::RankDeficient(rank));
    }
    let null: Vec<usize> = (0..eig.eigenvalues.len())
        .filter(|&i| eig.eigenvalues[i] <= tol)
        .collect();
    if null.is_empty() {
        return Err(GraspError::NoSqueeze);
    }
    let d = null.len();
    // N row-major: row r of the stacked force, column j of the null-space basis
    let nrow: Vec<f64> = (0..cols_total)
        .flat_map(|r| null.iter().map(move |&j| (r, j)))
        .map(|(r, j)| eig.eigenvectors[(r, j)])
        .collect();
    let w = if torsion.is_some() { 4 } else { 3 };
    let objective = |lam: &[f64]| -> f64 {
        let mut worst = 0.0f64;
        for (i, c) in contacts.iter().enumerate() {
            let mut f = [0.0f64; 4];
            for (r, fr) in f.iter_mut().enumerate().take(w) {
                let row = &nrow[(w * i + r) * d..(w * i + r + 1) * d];
                *fr = row.iter().zip(lam).map(|(a, b)| a * b).sum();
            }
            let fn_ = f[0] * c.n[0] + f[1] * c.n[1] + f[2] * c.n[2];
            let norm2 = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
            if fn_ <= 1e-12 * norm2.sqrt().max(1e-300) {
                return f64::INFINITY;
            }
            let tau = torsion.map_or(0.0, |g| f[3] / g);
            let ft = ((norm2 - fn_ * fn_).max(0.0) + tau * tau).sqrt();
            worst = worst.max(ft / fn_);
        }
        worst
    };
    let project = |force: &[f64]| -> Vec<f64> {
        (0..d)
            .map(|j| (0..cols_total).map(|r| nrow[r * d + j] * force[r]).sum())
            .collect()
    };
    let force_of = |lam: &[f64]| -> Vec<f64> {
        (0..cols_total)
            .map(|r| {
                nrow[r * d..(r + 1) * d]
                    .iter()
                    .zip(lam)
                    .map(|(a, b)| a * b)
                    .sum()
            })
            .collect()
    };
    let warm_best = warm.filter(|f| f.len() == cols_total).map(|f| {
        // Nelder–Mead restarted from its best point (plain Nelder–Mead stalls on the kinks
        // of the min–max, up to 8 % above the optimum on the tests' grasps)
        polish(&objective, project(f), 0.05, 600 * d)
    });
    let best = match warm_best.filter(|r| r.0.is_finite()) {
        Some(r) => r,
        None => {
            let e = ellipsoid_search(contacts, &nrow, d, w, torsion);
            if e.0.is_finite() {
                e
            } else {
                // start: the internal force closest to pushing along every normal
                let normals: Vec<f64> = contacts
                    .iter()
                    .flat_map(|c| c.n.into_iter().chain(torsion.map(|_| 0.0)))
                    .collect();
                polish(&objective, project(&normals), 0.5, 20000 * d)
            }
        }
    };
    if !best.0.is_finite() {
        return Err(GraspError::NoSqueeze);
    }
    Ok((best.0, force_of(&best.1)))
}

/// μ* by the central-cut ellipsoid method for quasi-convex functions: on the plane
/// `Σ_i f_n,i = 1` of internal forces, a point where some `f_n,i ≤ 0` is cut by that
/// constraint, a feasible one by the gradient of its largest ratio (every better point lies
/// on the other side, as sublevel sets are convex). Reliable: the result agrees with
/// restarted Nelder–Mead to ~1e-12 where that converges (tests).
fn ellipsoid_search(
    contacts: &[Contact],
    nrow: &[f64],
    d: usize,
    w: usize,
    torsion: Option<f64>,
) -> (f64, Vec<f64>) {
    let k = contacts.len();
    let rows = |i: usize| &nrow[w * i * d..w * (i + 1) * d];
    // b = Σ_i ∂f_n,i/∂λ; λ0 = b/‖b‖² has Σ f_n = 1; Z: orthonormal basis of b^⊥
    let mut b = vec![0.0; d];
    for (i, c) in contacts.iter().enumerate() {
        let r = rows(i);
        for (j, bj) in b.iter_mut().enumerate() {
            *bj += c.n[0] * r[j] + c.n[1] * r[d + j] + c.n[2] * r[2 * d + j];
        }
    }
    let bb: f64 = b.iter().map(|v| v * v).sum();
    if bb < 1e-24 {
        return (f64::INFINITY, vec![0.0; d]);
    }
    let lam0: Vec<f64> = b.iter().map(|v| v / bb).collect();
    let mut z: Vec<Vec<f64>> = Vec::new();
    let bn: Vec<f64> = b.iter().map(|v| v / bb.sqrt()).collect();
    for e in 0..d {
        let mut v = vec![0.0; d];
        v[e] = 1.0;
        for q in std::iter::once(&bn).chain(z.iter()) {
            let t: f64 = v.iter().zip(q).map(|(a, b)| a * b).sum();
            v.iter_mut().zip(q).for_each(|(a, b)| *a -= t * b);
        }
        let nv = v.iter().map(|a| a * a).sum::<f64>().sqrt();
        if nv > 1e-8 && z.len() < d - 1 {
            v.iter_mut().for_each(|a| *a /= nv);
            z.push(v);
        }
    }
    let n = z.len();
    let point = |y: &[f64]| -> Vec<f64> {
        (0..d)
            .map(|j| lam0[j] + (0..n).map(|a| z[a][j] * y[a]).sum::<f64>())
            .collect()
    };
    // in the coordinates y of the plane, contact i's force is affine: row r of it is
    // c0[i][r] + A[i][r]·y (A = rows·Z, c0 = rows·λ0), its normal force s0[i] + sa[i]·y
    let (mut c0, mut amat) = (vec![0.0; k * w], vec![0.0; k * w * n]);
    for i in 0..k {
        let r = rows(i);
        for row in 0..w {
            let rr = &r[row * d..(row + 1) * d];
            c0[i * w + row] = rr.iter().zip(&lam0).map(|(x, y)| x * y).sum();
            for (a, za) in z.iter().enumerate() {
                amat[(i * w + row) * n + a] = rr.iter().zip(za).map(|(x, y)| x * y).sum();
            }
        }
    }
    let (mut s0, mut sa) = (vec![0.0; k], vec![0.0; k * n]);
    for (i, c) in contacts.iter().enumerate() {
        for row in 0..3 {
            s0[i] += c.n[row] * c0[i * w + row];
            for a in 0..n {
                sa[i * n + a] += c.n[row] * amat[(i * w + row) * n + a];
            }
        }
    }
    let inv_g2 = torsion.map_or(1.0, |g| 1.0 / (g * g));
    // contact i's force rows at y
    let forces = |i: usize, y: &[f64]| -> [f64; 4] {
        let mut f = [0.0f64; 4];
        for (row, fr) in f.iter_mut().enumerate().take(w) {
            let ar = &amat[(i * w + row) * n..(i * w + row + 1) * n];
            *fr = c0[i * w + row] + ar.iter().zip(y).map(|(x, y)| x * y).sum::<f64>();
        }
        f
    };
    // ratio r_i = √q / s with q = |f|² − s² (+ τ²/γ²), s the normal force
    let ratio_at = |i: usize, f: &[f64; 4]| -> (f64, f64, f64) {
        let c = &contacts[i];
        let s = f[0] * c.n[0] + f[1] * c.n[1] + f[2] * c.n[2];
        let q = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - s * s).max(0.0)
            + if w == 4 { f[3] * f[3] * inv_g2 } else { 0.0 };
        (q.sqrt() / s, s, q.sqrt())
    };
    // value and cut at y: an infeasible point (some s_i ≤ 0) is cut by that constraint, a
    // feasible one by the gradient of its largest ratio
    let eval = |y: &[f64], cut: &mut Vec<f64>| -> f64 {
        let mut worst = (f64::NEG_INFINITY, usize::MAX, [0.0f64; 4], 0.0, 0.0);
        for i in 0..k {
            let f = forces(i, y);
            let (r, s, sq) = ratio_at(i, &f);
            if s <= 0.0 {
                // keep the side where s_i grows
                for (ca, g) in cut.iter_mut().zip(&sa[i * n..(i + 1) * n]) {
                    *ca = -g;
                }
                return f64::INFINITY;
            }
            if r > worst.0 {
                worst = (r, i, f, s, sq);
            }
        }
        let (r, i, f, s, sq) = worst;
        // ∂(√q/s) = ∂q / (2 √q s) − √q ∂s / s², ∂q = 2 Σ f_row A_row − 2 s ∂s (+ 2 τ A_τ/γ²)
        let inv_dq = if sq > 0.0 { 1.0 / (2.0 * sq * s) } else { 0.0 };
        let inv_ds = sq / (s * s);
        for (a, ca) in cut.iter_mut().enumerate() {
            let ds = sa[i * n + a];
            let mut dq = -2.0 * s * ds;
            for (row, fr) in f.iter().enumerate().take(w) {
                let g = if row == 3 { inv_g2 } else { 1.0 };
                dq += 2.0 * fr * amat[(i * w + row) * n + a] * g;
            }
            *ca = dq * inv_dq - ds * inv_ds;
        }
        r
    };
    let scale = (1.0 / bb).sqrt();
    let radius = 100.0 * scale * (k as f64);
    let mut y = vec![0.0; n];
    let mut cut = vec![0.0; n];
    let mut best = (eval(&y, &mut cut), y.clone());
    if n == 0 {
        return (best.0, point(&best.1));
    }
    if n == 1 {
        // bisection with the cut's sign
        let (mut lo, mut hi) = (-radius, radius);
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            let v = eval(&[m], &mut cut);
            if v < best.0 {
                best = (v, vec![m]);
            }
            if cut[0] > 0.0 {
                hi = m;
            } else if cut[0] < 0.0 {
                lo = m;
            } else {
                break;
            }
            if hi - lo < 1e-13 * scale {
                break;
            }
        }
        return (best.0, point(&best.1));
    }
    // the ellipsoid {y + L u : ‖u‖ ≤ 1} in square-root form, so it stays positive definite
    let nf = n as f64;
    let mut l = vec![0.0; n * n];
    for a in 0..n {
        l[a * n + a] = radius;
    }
    let grow = (nf * nf / (nf * nf - 1.0)).sqrt();
    let shrink = 1.0 - ((nf - 1.0) / (nf + 1.0)).sqrt();
    let mut a = vec![0.0; n];
    let mut la = vec![0.0; n];
    for _ in 0..(80 * n * n + 200) {
        let v = eval(&y, &mut cut);
        if v < best.0 {
            best = (v, y.clone());
        }
        // a = Lᵀ g, the cut in the ellipsoid's own coordinates
        for c in 0..n {
            a[c] = (0..n).map(|r| l[r * n + c] * cut[r]).sum();
        }
        let na = a.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !na.is_finite() || na < 1e-14 * (1.0 + if v.is_finite() { v } else { 0.0 }) {
            break;
        }
        a.iter_mut().for_each(|x| *x /= na);
        for r in 0..n {
            la[r] = (0..n).map(|c| l[r * n + c] * a[c]).sum();
        }
        for r in 0..n {
            y[r] -= la[r] / (nf + 1.0);
        }
        for r in 0..n {
            for c in 0..n {
                l[r * n + c] = grow * (l[r * n + c] - shrink * la[r] * a[c]);
            }
        }
    }
    (best.0, point(&best.1))
}

/// Minimise a scale-invariant function by Nelder–Mead restarted from its best point, with a
/// fresh simplex of relative size `step` shrinking whenever a round gains nothing, until the
/// simplex is below 1e-10 or `budget` evaluations are spent (restarts are what make
/// Nelder–Mead reliable on the kinks of a min–max).
fn polish(
    f: &dyn Fn(&[f64]) -> f64,
    x0: Vec<f64>,
    mut step: f64,
    budget: usize,
) -> (f64, Vec<f64>) {
    let d = x0.len();
    let unit = |x: &[f64]| {
        let n = x.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-300);
        x.iter().map(|v| v / n).collect::<Vec<f64>>()
    };
    let mut best = (f(&x0), unit(&x0));
    let mut spent = 0;
    while step > 1e-10 && spent < budget {
        let r = nelder_mead(f, &best.1, step, 100 * d + 50);
        spent += 100 * d + 50;
        if r.0 < best.0 - 1e-13 * best.0.abs() {
            best = (r.0, unit(&r.1));
        } else {
            step *= 0.25;
        }
    }
    best
}

/// Nelder–Mead minimisation (adaptive parameters for dimension d).
fn nelder_mead(
    f: &dyn Fn(&[f64]) -> f64,
    x0: &[f64],
    step: f64,
    max_evals: usize,
) -> (f64, Vec<f64>) {
    let d = x0.len();
    let dn = d as f64;
    let (alpha, gamma, rho, sigma) = (1.0, 1.0 + 2.0 / dn, 0.75 - 1.0 / (2.0 * dn), 1.0 - 1.0 / dn);
    let mut simplex: Vec<(f64, Vec<f64>)> = (0..=d)
        .map(|i| {
            let mut x = x0.to_vec();
            if i > 0 {
                x[i - 1] += step * (1.0 + x0[i - 1].abs());
            }
            (f(&x), x)
        })
        .collect();
    let mut evals = d + 1;
    while evals < max_evals {
        simplex.sort_by(|a, b| a.0.total_cmp(&b.0));
        let spread = simplex[d].0 - simplex[0].0;
        if simplex[0].0.is_finite() && spread.abs() <= 1e-15 * simplex[0].0.abs().max(1e-15) {
            break;
        }
        let centroid: Vec<f64> = (0..d)
            .map(|j| simplex[..d].iter().map(|s| s.1[j]).sum::<f64>() / dn)
            .collect();
        let along = |t: f64| -> Vec<f64> {
            centroid
                .iter()
                .zip(&simplex[d].1)
                .map(|(c, w)| c + t * (c - w))
                .collect()
        };
        let xr = along(alpha);
        let fr = f(&xr);
        evals += 1;
        if fr < simplex[0].0 {
            let xe = along(gamma);
            let fe = f(&xe);
            evals += 1;
            simplex[d] = if fe < fr { (fe, xe) } else { (fr, xr) };
        } else if fr < simplex[d - 1].0 {
            simplex[d] = (fr, xr);
        } else {
            let xc = if fr < simplex[d].0 {
                along(rho)
            } else {
                along(-rho)
            };
            let fc = f(&xc);
            evals += 1;
            if fc < simplex[d].0.min(fr) {
                simplex[d] = (fc, xc);
            } else {
                let best = simplex[0].1.clone();
                for s in simplex.iter_mut().skip(1) {
                    s.1 = best
                        .iter()
                        .zip(&s.1)
                        .map(|(b, x)| b + sigma * (x - b))
                        .collect();
                    s.0 = f(&s.1);
                }
                evals += d;
            }
        }
    }
    simplex.sort_by(|a, b| a.0.total_cmp(&b.0));
    simplex.swap_remove(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn egg_equator_reference_value() {
        // the seed's egg c(u, v) at u = 0: c = (cos v, sin v, 0), c_u = (cos v / π, sin v / π, 3/2)
        let contacts: Vec<Contact> = (0..3)
            .map(|k| {
                let v = k as f64 * 2.0 * PI / 3.0;
                let p = [v.cos(), v.sin(), 0.0];
                let cu = [v.cos() / PI, v.sin() / PI, 1.5];
                let cv = [-v.sin(), v.cos(), 0.0];
                let nn = cross(cu, cv); // points inward for this parametrisation
                let l = (nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]).sqrt();
                Contact {
                    p,
                    n: [nn[0] / l, nn[1] / l, nn[2] / l],
                }
            })
            .collect();
        let mu = least_friction(&contacts).unwrap();
        assert!((mu - 2.0 / (3.0 * PI)).abs() < 1e-7, "{mu}");
    }

    #[test]
    fn degenerate_grasps_are_errors() {
        let two = [
            Contact {
                p: [1.0, 0.0, 0.0],
                n: [-1.0, 0.0, 0.0],
            },
            Contact {
                p: [-1.0, 0.0, 0.0],
                n: [1.0, 0.0, 0.0],
            },
        ];
        assert!(matches!(
            least_friction(&two),
            Err(GraspError::RankDeficient(_))
        ));
        // three contacts all pushing the same way: no squeezing internal force
        let same: Vec<Contact> = (0..3)
            .map(|k| {
                let a = k as f64 * 2.0 * PI / 3.0;
                Contact {
                    p: [a.cos(), a.sin(), 0.0],
                    n: [0.0, 0.0, 1.0],
                }
            })
            .collect();
        assert!(least_friction(&same).is_err());
        let bad = [Contact {
            p: [0.0; 3],
            n: [0.0, 0.0, 2.0],
        }];
        assert!(matches!(least_friction(&bad), Err(GraspError::Input(_))));
    }
}

#[cfg(test)]
mod warm_tests {
    use super::*;

    fn egg(u: f64, v: f64) -> Contact {
        // the egg of seed §5 and its inward normal
        let pi = std::f64::consts::PI;
        let r = (1.0 + u / pi) * u.cos();
        let p = [r * v.cos(), r * v.sin(), 1.5 * u.sin()];
        let dr = u.cos() / pi - (1.0 + u / pi) * u.sin();
        let cu = [dr * v.cos(), dr * v.sin(), 1.5 * u.cos()];
        let cv = [-r * v.sin(), r * v.cos(), 0.0];
        let n = cross(cu, cv);
        let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        Contact {
            p,
            n: n.map(|x| x / l),
        }
    }

    #[test]
    fn warm_started_search_is_a_tight_upper_bound() {
        // a sequence of slowly changing grasps, as a planner produces them
        let mut warm: Option<Vec<f64>> = None;
        let mut warm3: Option<Vec<f64>> = None;
        for k in 0..40 {
            let s = k as f64 * 0.05;
            let c: Vec<Contact> = [0.1, 1.7, 3.3, 4.6]
                .iter()
                .enumerate()
                .map(|(i, v)| egg(0.3 * (s + i as f64).sin(), v + 0.2 * s))
                .collect();
            for (cs, w) in [(&c[..], &mut warm), (&c[..3], &mut warm3)] {
                let cold = least_friction(cs).unwrap();
                let (fast, f) = least_friction_warm(cs, None, w.as_deref()).unwrap();
                assert!(
                    fast >= cold - 1e-9 * cold,
                    "{k}: warm {fast} below the cold optimum {cold}"
                );
                // an upper bound, and a tight one: the planner's fast path
                assert!(fast - cold < 0.05 * cold, "{k}: warm {fast} vs cold {cold}");
                *w = Some(f);
            }
        }
    }
}
