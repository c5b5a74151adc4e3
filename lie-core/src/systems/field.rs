//! Vector fields over symbolic expressions: the Lie bracket, Lie derivative, Jacobian, the
//! fields of Hall brackets of a system, and the Lie algebra rank condition at a point.
//!
//! Convention (DESIGN.md §2): `[f, g] = (∂g/∂x) f − (∂f/∂x) g`, which equals the commutator of
//! the fields as derivations, so it agrees with the free-algebra bracket.
//!
//! ```
//! use lie_core::expr::{Func, Pool};
//! use lie_core::field::{bracket, VectorField};
//! // unicycle: drive = (cos θ, sin θ, 0), turn = (0, 0, 1)
//! let mut p = Pool::new();
//! let th = p.state(2);
//! let (c, s, zero, one) = (p.func(Func::Cos, th), p.func(Func::Sin, th), p.int(0), p.int(1));
//! let drive = VectorField(vec![c, s, zero]);
//! let turn = VectorField(vec![zero, zero, one]);
//! let b = bracket(&mut p, &drive, &turn);
//! assert_eq!(p.display(b.0[0], &["x", "y", "th"]), "(th).sin()");
//! assert_eq!(p.display(b.0[1], &["x", "y", "th"]), "-(th).cos()");
//! ```

use crate::basis::{Basis, Elem};
use crate::expr::{Id, Pool};
use crate::tape::Tape;
use crate::LieError;

/// A vector field: one expression per state.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct VectorField(pub Vec<Id>);

/// `∂f/∂x` as rows `J[i][j] = ∂f_i/∂x_j`.
pub fn jacobian(pool: &mut Pool, f: &VectorField) -> Vec<Vec<Id>> {
    let n = f.0.len() as u32;
    f.0.iter()
        .map(|&fi| (0..n).map(|j| pool.diff(fi, j)).collect())
        .collect()
}

/// Lie derivative `L_f φ = Σ_i (∂φ/∂x_i) f_i`.
pub fn lie_derivative(pool: &mut Pool, phi: Id, f: &VectorField) -> Id {
    let terms: Vec<Id> =
        f.0.iter()
            .enumerate()
            .map(|(i, &fi)| {
                let d = pool.diff(phi, i as u32);
                pool.mul(d, fi)
            })
            .collect();
    pool.sum(&terms)
}

/// `[f, g] = (∂g/∂x) f − (∂f/∂x) g`, i.e. component i is `L_f g_i − L_g f_i`.
pub fn bracket(pool: &mut Pool, f: &VectorField, g: &VectorField) -> VectorField {
    VectorField(
        (0..f.0.len())
            .map(|i| {
                let a = lie_derivative(pool, g.0[i], f);
                let b = lie_derivative(pool, f.0[i], g);
                pool.sub(a, b)
            })
            .collect(),
    )
}

/// Pull-back `φ^* g = (Dφ)^{-1} (g ∘ φ)` of a field by a diffeomorphism `x ↦ φ(x)` given as
/// expressions (seed §3), by exact symbolic Gauss–Jordan elimination on `Dφ`. An error if `Dφ`
/// is symbolically singular (no usable pivot in some column).
pub fn pull_back(pool: &mut Pool, g: &VectorField, phi: &[Id]) -> Result<VectorField, LieError> {
    let n = g.0.len();
    if phi.len() != n {
        return Err(LieError::Dimension(format!(
            "pull-back of a field on {n} states by a map with {} components",
            phi.len()
        )));
    }
    let mut rhs: Vec<Id> = g.0.iter().map(|&gi| pool.substitute(gi, phi)).collect();
    let mut a: Vec<Vec<Id>> = jacobian(pool, &VectorField(phi.to_vec()));
    let is_zero = |pool: &Pool, id: Id| pool.as_num(id).is_some_and(|r| r.is_zero());
    for col in 0..n {
        // prefer a nonzero constant pivot, then any non-zero expression
        let candidates: Vec<usize> = (col..n).filter(|&r| !is_zero(pool, a[r][col])).collect();
        let pivot = candidates
            .iter()
            .copied()
            .find(|&r| pool.as_num(a[r][col]).is_some())
            .or_else(|| candidates.first().copied())
            .ok_or_else(|| {
                LieError::Dimension(format!("Dφ is singular: column {} has no pivot", col + 1))
            })?;
        a.swap(col, pivot);
        rhs.swap(col, pivot);
        let p = a[col][col];
        for r in 0..n {
            if r == col || is_zero(pool, a[r][col]) {
                continue;
            }
            let factor = pool
                .div(a[r][col], p)
                .ok_or_else(|| LieError::Dimension("zero pivot in the pull-back".into()))?;
            let pivot_row = a[col].clone();
            for (entry, &pc) in a[r].iter_mut().zip(&pivot_row).skip(col) {
                let t = pool.mul(factor, pc);
                *entry = pool.sub(*entry, t);
            }
            let t = pool.mul(factor, rhs[col]);
            rhs[r] = pool.sub(rhs[r], t);
        }
    }
    let mut out = Vec::with_capacity(n);
    for (i, &r) in rhs.iter().enumerate() {
        out.push(
            pool.div(r, a[i][i])
                .ok_or_else(|| LieError::Dimension("zero pivot in the pull-back".into()))?,
        );
    }
    Ok(VectorField(out))
}

/// The fields of every element of a Hall or Lyndon basis over a system's fields `g_1 … g_m`,
/// each computed once from its two children.
pub fn basis_fields(
    pool: &mut Pool,
    fields: &[VectorField],
    basis: &Basis,
) -> Result<Vec<VectorField>, LieError> {
    if fields.len() != basis.generators() {
        return Err(LieError::Dimension(format!(
            "{} fields for a basis on {} generators",
            fields.len(),
            basis.generators()
        )));
    }
    let mut out: Vec<VectorField> = Vec::with_capacity(basis.len());
    for e in basis.iter() {
        let v = match basis.node(e).children {
            None => fields[e].clone(),
            Some((a, b)) => {
                let (fa, fb) = (out[a].clone(), out[b].clone());
                let v = bracket(pool, &fa, &fb);
                if pool.exhausted() {
                    return Err(LieError::Budget {
                        what: format!(
                            "the field of bracket {} (degree {})",
                            basis.tree(e),
                            basis.degree_of(e)
                        ),
                        budget: pool.budget(),
                    });
                }
                v
            }
        };
        out.push(v);
    }
    Ok(out)
}

/// Result of the Lie algebra rank condition at a point.
#[derive(Clone, Debug)]
pub struct RankReport {
    /// Dimension of the state space.
    pub dim: usize,
    /// Rank of the span of all brackets up to the degree.
    pub rank: usize,
    /// Basis elements (in basis order) whose fields achieve the rank, chosen greedily.
    pub achieving: Vec<Elem>,
    /// An orthonormal basis of the directions not reached (empty when controllable).
    pub missing: Vec<Vec<f64>>,
    /// Smallest singular value of the chosen fields (conditioning).
    pub smallest_singular_value: f64,
}

/// Evaluate all basis fields at `x` and test the rank condition with relative tolerance `tol`.
pub fn rank_at(
    pool: &Pool,
    fields: &[VectorField],
    x: &[f64],
    params: &[f64],
    tol: f64,
) -> RankReport {
    let n = x.len();
    let outputs: Vec<Id> = fields.iter().flat_map(|f| f.0.iter().copied()).collect();
    let tape = Tape::compile(pool, &outputs);
    let mut vals = vec![0.0; outputs.len()];
    tape.eval(x, params, &mut vals);
    let scale = vals.iter().fold(0.0f64, |a, v| a.max(v.abs())).max(1.0);
    // greedy Gram–Schmidt in basis order
    let mut ortho: Vec<Vec<f64>> = Vec::new();
    let mut achieving = Vec::new();
    for (e, col) in vals.chunks(n).enumerate() {
        let mut v = col.to_vec();
        for q in &ortho {
            let d: f64 = v.iter().zip(q).map(|(a, b)| a * b).sum();
            v.iter_mut().zip(q).for_each(|(a, b)| *a -= d * b);
        }
        let norm = v.iter().map(|a| a * a).sum::<f64>().sqrt();
        if norm > tol * scale {
            v.iter_mut().for_each(|a| *a /= norm);
            ortho.push(v);
            achieving.push(e);
            if ortho.len() == n {
                break;
            }
        }
    }
    // complement of the span
    let mut missing: Vec<Vec<f64>> = Vec::new();
    for k in 0..n {
        let mut v = vec![0.0; n];
        v[k] = 1.0;
        for q in ortho.iter().chain(missing.iter()) {
            let d: f64 = v.iter().zip(q).map(|(a, b)| a * b).sum();
            v.iter_mut().zip(q).for_each(|(a, b)| *a -= d * b);
        }
        let norm = v.iter().map(|a| a * a).sum::<f64>().sqrt();
        if norm > 1e-8 && ortho.len() + missing.len() < n {
            v.iter_mut().for_each(|a| *a /= norm);
            missing.push(v);
        }
    }
    let chosen: Vec<f64> = achieving
        .iter()
        .flat_map(|&e| vals[e * n..(e + 1) * n].iter().copied())
        .collect();
    let smallest = if achieving.is_empty() {
        0.0
    } else {
        let m = nalgebra::DMatrix::from_column_slice(n, achieving.len(), &chosen);
        m.singular_values()
            .iter()
            .fold(f64::INFINITY, |a, &s| a.min(s))
    };
    RankReport {
        dim: n,
        rank: ortho.len(),
        achieving,
        missing,
        smallest_singular_value: smallest,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::basis::BasisKind;

    #[test]
    fn pull_back_by_a_shear() {
        // φ(x, y) = (x + y², y): φ^*∂x = ∂x, φ^*∂y = −2y ∂x + ∂y
        let mut p = Pool::new();
        let (x, y) = (p.state(0), p.state(1));
        let y2 = p.mul(y, y);
        let phi = [p.add(x, y2), y];
        let (zero, one) = (p.int(0), p.int(1));
        let dx = pull_back(&mut p, &VectorField(vec![one, zero]), &phi).unwrap();
        let dy = pull_back(&mut p, &VectorField(vec![zero, one]), &phi).unwrap();
        let show = |p: &Pool, f: &VectorField| {
            f.0.iter()
                .map(|&c| p.display(c, &["x", "y"]))
                .collect::<Vec<_>>()
        };
        assert_eq!(show(&p, &dx), ["1", "0"]);
        assert_eq!(show(&p, &dy), ["-2 * y", "1"]);
        // a field depending on the state is composed with φ: g = (y, x) ⇒ Dφ·φ^*g = g∘φ
        let g = VectorField(vec![y, x]);
        let pb = pull_back(&mut p, &g, &phi).unwrap();
        let pt = [0.3, -0.4];
        let v: Vec<f64> = pb.0.iter().map(|&c| p.eval(c, &pt, &[])).collect();
        let gphi = [pt[1], pt[0] + pt[1] * pt[1]];
        let dphi_v = [v[0] + 2.0 * pt[1] * v[1], v[1]];
        assert!((dphi_v[0] - gphi[0]).abs() < 1e-14 && (dphi_v[1] - gphi[1]).abs() < 1e-14);
        // a singular map is an error
        let bad = [y, y];
        assert!(pull_back(&mut p, &VectorField(vec![one, zero]), &bad).is_err());
    }

    #[test]
    fn brockett_bracket_and_rank() {
        // g1 = (1, 0, -y), g2 = (0, 1, x): [g1, g2] = (0, 0, 2)
        let mut p = Pool::new();
        let (x, y) = (p.state(0), p.state(1));
        let (zero, one) = (p.int(0), p.int(1));
        let my = p.neg(y);
        let g1 = VectorField(vec![one, zero, my]);
        let g2 = VectorField(vec![zero, one, x]);
        let b = bracket(&mut p, &g1, &g2);
        assert_eq!(
            b.0.iter().map(|&c| p.display(c, &[])).collect::<Vec<_>>(),
            ["0", "0", "2"]
        );
        let basis = Basis::new(BasisKind::Hall, 2, 2).unwrap();
        let fs = basis_fields(&mut p, &[g1.clone(), g2.clone()], &basis).unwrap();
        let r = rank_at(&p, &fs, &[0.3, 0.2, 0.0], &[], 1e-10);
        assert_eq!((r.rank, r.achieving.clone()), (3, vec![0, 1, 2]));
        // without brackets the z direction is missing
        let r1 = rank_at(&p, &fs[..2], &[0.0, 0.0, 0.0], &[], 1e-10);
        assert_eq!(r1.rank, 2);
        assert_eq!(r1.missing.len(), 1);
        assert!((r1.missing[0][2].abs() - 1.0).abs() < 1e-12);
    }
}
