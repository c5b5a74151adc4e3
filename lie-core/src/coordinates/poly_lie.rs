//! Lie elements whose coefficients are polynomials (in coordinates `h`, `b` or `c`): the bracket,
//! `e^{p · ad_B}` and the BCH product, all exact and truncated at the algebra's degree.

use crate::basis::{BasisKind, Elem};
use crate::bch::{self, LieSeries};
use crate::lie::LieAlgebra;
use crate::poly::Poly;
use crate::rational::Rational;
use crate::LieError;
use std::collections::BTreeMap;

/// `Σ_e p_e(x) B_e`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PolyLie {
    terms: BTreeMap<Elem, Poly>,
}

impl PolyLie {
    /// Zero.
    pub fn zero() -> Self {
        Self::default()
    }
    /// `p · B_e`.
    pub fn term(e: Elem, p: Poly) -> Self {
        let mut x = Self::zero();
        x.add_poly(e, &p);
        x
    }
    /// Coefficient of `B_e`.
    pub fn coeff(&self, e: Elem) -> Poly {
        self.terms.get(&e).cloned().unwrap_or_default()
    }
    /// Whether zero.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }
    /// Nonzero terms.
    pub fn iter(&self) -> impl Iterator<Item = (Elem, &Poly)> + '_ {
        self.terms.iter().map(|(e, p)| (*e, p))
    }
    /// `self += p · B_e`.
    pub fn add_poly(&mut self, e: Elem, p: &Poly) {
        if p.is_zero() {
            return;
        }
        let entry = self.terms.entry(e).or_default();
        *entry = &*entry + p;
        if entry.is_zero() {
            self.terms.remove(&e);
        }
    }
    /// `self += p · other`.
    pub fn add_scaled(&mut self, other: &PolyLie, p: &Poly) {
        for (e, q) in other.iter() {
            self.add_poly(e, &(q * p));
        }
    }
}

/// `[x, y]`.
pub fn bracket(alg: &mut LieAlgebra, x: &PolyLie, y: &PolyLie) -> PolyLie {
    let mut out = PolyLie::zero();
    for (a, p) in x.iter() {
        for (b, q) in y.iter() {
            let ab = alg.bracket_basis(a, b);
            if ab.is_zero() {
                continue;
            }
            let pq = p * q;
            for (e, c) in ab.iter() {
                out.add_poly(e, &pq.scaled(c));
            }
        }
    }
    out
}

/// `[B_e, x]`.
pub fn ad_basis(alg: &mut LieAlgebra, e: Elem, x: &PolyLie) -> PolyLie {
    let mut out = PolyLie::zero();
    for (b, q) in x.iter() {
        let eb = alg.bracket_basis(e, b);
        for (f, c) in eb.iter() {
            out.add_poly(f, &q.scaled(c));
        }
    }
    out
}

/// `e^{p · ad_{B_e}} x = Σ_n pⁿ/n! ad_{B_e}ⁿ x` (a finite sum in the nilpotent algebra).
pub fn exp_ad(alg: &mut LieAlgebra, e: Elem, p: &Poly, x: &PolyLie) -> PolyLie {
    let mut sum = x.clone();
    let mut term = x.clone();
    for n in 1.. {
        term = ad_basis(alg, e, &term);
        if term.is_zero() {
            break;
        }
        let mut scaled = PolyLie::zero();
        scaled.add_scaled(&term, &p.scaled(&Rational::new(1, n)));
        term = scaled;
        let one = Poly::one();
        sum.add_scaled(&term, &one);
    }
    sum
}

/// The BCH product `log(e^x e^y)` using a precomputed two-generator series.
pub struct BchProduct {
    series: LieSeries,
}

impl BchProduct {
    /// The two-generator BCH series to degree `k` (Lyndon basis).
    pub fn new(k: usize) -> Result<Self, LieError> {
        Ok(BchProduct {
            series: bch::bch(2, k, BasisKind::Lyndon)?,
        })
    }

    /// `log(e^x e^y)` in `alg`.
    pub fn apply(&self, alg: &mut LieAlgebra, x: &PolyLie, y: &PolyLie) -> PolyLie {
        let b = self.series.basis();
        let mut values: Vec<Option<PolyLie>> = vec![None; b.len()];
        let mut out = PolyLie::zero();
        for (e, c) in self.series.nonzero() {
            let v = self.value(alg, e, x, y, &mut values);
            out.add_scaled(&v, &Poly::constant(c.clone()));
        }
        out
    }

    fn value(
        &self,
        alg: &mut LieAlgebra,
        e: Elem,
        x: &PolyLie,
        y: &PolyLie,
        memo: &mut Vec<Option<PolyLie>>,
    ) -> PolyLie {
        if let Some(v) = &memo[e] {
            return v.clone();
        }
        let node = self.series.basis().node(e);
        let v = match (node.letter, node.children) {
            (Some(0), _) => x.clone(),
            (Some(_), _) => y.clone(),
            (None, Some((a, b))) => {
                let va = self.value(alg, a, x, y, memo);
                let vb = self.value(alg, b, x, y, memo);
                if va.is_zero() || vb.is_zero() {
                    PolyLie::zero()
                } else {
                    bracket(alg, &va, &vb)
                }
            }
            _ => unreachable!("node is a letter or a bracket"),
        };
        memo[e] = Some(v.clone());
        v
    }
}
