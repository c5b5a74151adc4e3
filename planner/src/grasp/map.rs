//! The grasp map (seed eq. 17) and its scale-free form.
//!
//! `G` maps the stacked contact forces to the object wrench; its rank and null space (the
//! internal forces) do not change when the moment is taken about the contacts' centroid and
//! divided by their radius `L`, which makes every entry of order one whatever the object's
//! size: [`Scaled`] is that form, the one every computation here uses. Its null space comes
//! from a Householder QR of `G̃ᵀ` (orthonormal, no squared conditioning), its rank from the
//! singular values of `G̃`.

use super::{Contact, ContactModel};
use crate::rotation::cross;
use nalgebra::DMatrix;

/// The grasp map `G = [Ad^T_{g_{oc_i}} B_{c_i}]` for point contacts with friction, in the object
/// frame: column block i maps `f_i` to `(f_i, p_i × f_i)`.
pub fn grasp_map(contacts: &[Contact]) -> DMatrix<f64> {
    columns(contacts, None, [0.0; 3], 1.0)
}

/// The grasp map of soft-finger contacts: column block i maps `(f_i, τ_i)` to
/// `(f_i, p_i × f_i + τ_i n_i)` (a torsional moment about the normal is transmitted).
pub fn grasp_map_soft(contacts: &[Contact]) -> DMatrix<f64> {
    columns(contacts, Some(1.0), [0.0; 3], 1.0)
}

/// Columns of the grasp map with moments about `origin` divided by `length` (a soft finger's
/// column is then that of its torsional moment divided by `length` as well, `τ̃ = τ/L`).
fn columns(contacts: &[Contact], soft: Option<f64>, origin: [f64; 3], length: f64) -> DMatrix<f64> {
    let w = if soft.is_some() { 4 } else { 3 };
    let mut g = DMatrix::zeros(6, w * contacts.len());
    for (i, c) in contacts.iter().enumerate() {
        let p = [0, 1, 2].map(|r| (c.p[r] - origin[r]) / length);
        for j in 0..3 {
            let mut e = [0.0; 3];
            e[j] = 1.0;
            let t = cross(p, e);
            for r in 0..3 {
                g[(r, w * i + j)] = e[r];
                g[(3 + r, w * i + j)] = t[r];
            }
        }
        if soft.is_some() {
            for r in 0..3 {
                g[(3 + r, w * i + 3)] = c.n[r];
            }
        }
    }
    g
}

/// The contacts' centroid and their largest distance from it, overflow- and underflow-free
/// at any scale f64 holds (`hypot`, means of `p/k`).
pub(crate) fn centroid_and_radius(contacts: &[Contact]) -> ([f64; 3], f64) {
    let k = contacts.len().max(1) as f64;
    let mut o = [0.0; 3];
    for c in contacts {
        (0..3).for_each(|r| o[r] += c.p[r] / k);
    }
    let radius = contacts
        .iter()
        .map(|c| (c.p[0] - o[0]).hypot(c.p[1] - o[1]).hypot(c.p[2] - o[2]))
        .fold(0.0, f64::max);
    (o, radius)
}

/// A grasp in scale-free coordinates: contact points `p̃_i = (p_i − o)/L` about the centroid
/// `o`, torsional moments divided by `L` (so the soft-finger coefficient becomes `γ/L`).
#[derive(Clone, Debug)]
pub(crate) struct Scaled {
    /// Contact points, scaled.
    pub p: Vec<[f64; 3]>,
    /// Inward unit normals.
    pub n: Vec<[f64; 3]>,
    /// `L`.
    pub length: f64,
    /// `γ/L` for soft fingers (may overflow to `∞` or underflow to 0: the cone programs use
    /// [`Scaled::gamma`] and [`Scaled::length`] instead).
    pub torsion: Option<f64>,
    /// `γ` as given, for soft fingers.
    pub gamma: Option<f64>,
    /// `G̃` (6 × wk).
    pub g: DMatrix<f64>,
    /// The contact model (its wrench size is the width of a contact's block of `G̃`).
    pub model: ContactModel,
}

impl Scaled {
    pub fn new(contacts: &[Contact], model: ContactModel) -> Scaled {
        let torsion = model.torsion();
        let (o, length) = centroid_and_radius(contacts);
        let length = if length > 0.0 { length } else { 1.0 };
        Scaled {
            p: contacts
                .iter()
                .map(|c| [0, 1, 2].map(|r| (c.p[r] - o[r]) / length))
                .collect(),
            n: contacts.iter().map(|c| c.n).collect(),
            length,
            torsion: torsion.map(|g| g / length),
            gamma: torsion,
            g: columns(contacts, torsion, o, length),
            model,
        }
    }

    /// Force components per contact: 3 (point) or 4 (soft).
    pub fn width(&self) -> usize {
        self.model.wrench_size()
    }

    /// Rank of `G̃` (singular values above `1e-10 σ_max`) and its least singular value among
    /// the six.
    pub fn rank(&self) -> (usize, f64) {
        if self.g.ncols() == 0 {
            return (0, 0.0);
        }
        let sv = self.g.clone().singular_values();
        let top = sv.iter().fold(0.0f64, |a, &s| a.max(s));
        let rank = sv.iter().filter(|&&s| s > 1e-10 * top).count();
        let least = if sv.len() < 6 {
            0.0
        } else {
            sv.iter().fold(f64::INFINITY, |a, &s| a.min(s))
        };
        (rank, least)
    }

    /// An orthonormal basis of `ker G̃` (the internal forces), `wk × (wk − 6)`, for `G̃` of rank
    /// 6: the last columns of `Q` in the Householder QR of `G̃ᵀ`.
    pub fn null_space(&self) -> DMatrix<f64> {
        let a = self.g.transpose();
        let m = a.nrows();
        let reflectors = householder(a);
        let mut q = DMatrix::zeros(m, m.saturating_sub(6));
        for j in 0..q.ncols() {
            let mut e = vec![0.0; m];
            e[6 + j] = 1.0;
            for v in reflectors.iter().rev() {
                reflect(v, &mut e);
            }
            q.column_mut(j).copy_from_slice(&e);
        }
        q
    }
}

/// Householder vectors (unit, `None`-free) reducing the columns of `a` to upper triangular form.
fn householder(mut a: DMatrix<f64>) -> Vec<Vec<f64>> {
    let (m, n) = a.shape();
    let mut out = Vec::new();
    for j in 0..n.min(m) {
        let mut v: Vec<f64> = (0..m)
            .map(|r| if r < j { 0.0 } else { a[(r, j)] })
            .collect();
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm == 0.0 {
            continue;
        }
        v[j] += if v[j] >= 0.0 { norm } else { -norm };
        let nv = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        v.iter_mut().for_each(|x| *x /= nv);
        for c in j..n {
            let mut col: Vec<f64> = (0..m).map(|r| a[(r, c)]).collect();
            reflect(&v, &mut col);
            for r in 0..m {
                a[(r, c)] = col[r];
            }
        }
        out.push(v);
    }
    out
}

/// `x ← (I − 2 v vᵀ) x` for a unit `v`.
fn reflect(v: &[f64], x: &mut [f64]) {
    let t: f64 = 2.0 * v.iter().zip(x.iter()).map(|(a, b)| a * b).sum::<f64>();
    x.iter_mut().zip(v).for_each(|(a, b)| *a -= t * b);
}

/// An orthonormal basis of the complement of the unit vector `c` in `R^d` (`d × (d − 1)`,
/// column-major as `Vec` of columns).
pub(crate) fn complement(c: &[f64]) -> Vec<Vec<f64>> {
    let d = c.len();
    let h = householder(DMatrix::from_column_slice(d, 1, c));
    (1..d)
        .map(|j| {
            let mut e = vec![0.0; d];
            e[j] = 1.0;
            for v in h.iter().rev() {
                reflect(v, &mut e);
            }
            e
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn null_space_is_orthonormal_and_annihilated() {
        let contacts: Vec<Contact> = (0..4)
            .map(|k| {
                let a = k as f64 * 1.3 + 0.2;
                let p = [a.cos(), a.sin(), 0.3 * (k as f64 - 1.5)];
                let l = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
                Contact {
                    p: p.map(|x| 1e3 * x),
                    n: p.map(|x| -x / l),
                }
            })
            .collect();
        for model in [ContactModel::Point, ContactModel::Soft { torsion: 0.1 }] {
            let s = Scaled::new(&contacts, model);
            assert_eq!(s.rank().0, 6);
            let q = s.null_space();
            assert_eq!(q.ncols(), s.width() * 4 - 6);
            assert!((&s.g * &q).abs().max() < 1e-14);
            let id = q.transpose() * &q;
            assert!((id - DMatrix::identity(q.ncols(), q.ncols())).abs().max() < 1e-14);
        }
    }

    #[test]
    fn complement_is_orthonormal() {
        let c = [0.6, 0.0, -0.8, 0.0, 0.0, 0.0];
        let z = complement(&c);
        for (i, a) in z.iter().enumerate() {
            assert!(a.iter().zip(&c).map(|(x, y)| x * y).sum::<f64>().abs() < 1e-15);
            for (j, b) in z.iter().enumerate() {
                let d: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
                assert!((d - if i == j { 1.0 } else { 0.0 }).abs() < 1e-15);
            }
        }
    }
}
