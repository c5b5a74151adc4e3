//! The free associative algebra over `g1 … gm`, truncated at a degree: sparse exact series of
//! words, products, `exp`, `log`, and the expansion of Lie elements into it (`[A,B] = AB − BA`).
//!
//! This is the independent, brute-force path: BCH computed here by `log(exp(X) exp(Y))` is the
//! test oracle for the fast algorithms in [`crate::bch`].
//!
//! ```
//! use lie_core::{Series, Rational};
//! let x = Series::generator(0, 3);
//! let y = Series::generator(1, 3);
//! let z = (x.exp().unwrap() * y.exp().unwrap()).log().unwrap();
//! // degree-2 part of log(e^X e^Y) is ½(XY − YX)
//! assert_eq!(z.coeff(&[0, 1]), Rational::new(1, 2));
//! assert_eq!(z.coeff(&[1, 0]), Rational::new(-1, 2));
//! ```

use crate::basis::Elem;
use crate::lie::{LieAlgebra, LieElement};
use crate::rational::Rational;
use crate::word::{Letter, Word};
use crate::LieError;
use std::collections::HashMap;
use std::ops::{Add, Mul, Sub};

/// A truncated series `Σ c_w w` over words of length `≤ degree`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Series {
    degree: usize,
    terms: HashMap<Word, Rational>,
}

impl Series {
    /// Zero, truncated at `degree`.
    pub fn zero(degree: usize) -> Self {
        Series {
            degree,
            terms: HashMap::new(),
        }
    }
    /// The unit `1`.
    pub fn one(degree: usize) -> Self {
        Self::monomial(Word::new(), Rational::one(), degree)
    }
    /// The generator `g(l+1)`.
    pub fn generator(l: Letter, degree: usize) -> Self {
        Self::monomial(vec![l], Rational::one(), degree)
    }
    /// `c · w` (zero if `w` is longer than `degree`).
    pub fn monomial(w: Word, c: Rational, degree: usize) -> Self {
        let mut s = Self::zero(degree);
        s.add_term(w, &c);
        s
    }
    /// Truncation degree.
    pub fn degree(&self) -> usize {
        self.degree
    }
    /// Coefficient of a word.
    pub fn coeff(&self, w: &[Letter]) -> Rational {
        self.terms.get(w).cloned().unwrap_or_default()
    }
    /// Nonzero terms (unordered).
    pub fn terms(&self) -> impl Iterator<Item = (&Word, &Rational)> {
        self.terms.iter()
    }
    /// Number of nonzero terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }
    /// Whether zero.
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }
    /// `self += c · w`.
    pub fn add_term(&mut self, w: Word, c: &Rational) {
        if c.is_zero() || w.len() > self.degree {
            return;
        }
        let sum = &self.coeff(&w) + c;
        if sum.is_zero() {
            self.terms.remove(&w);
        } else {
            self.terms.insert(w, sum);
        }
    }
    /// `c · self`.
    pub fn scaled(&self, c: &Rational) -> Series {
        let mut out = Series::zero(self.degree);
        if !c.is_zero() {
            for (w, x) in &self.terms {
                out.terms.insert(w.clone(), x * c);
            }
        }
        out
    }
    /// Constant term.
    pub fn constant(&self) -> Rational {
        self.coeff(&[])
    }
    /// The part of degree exactly `d`.
    pub fn homogeneous(&self, d: usize) -> Series {
        let terms = self
            .terms
            .iter()
            .filter(|(w, _)| w.len() == d)
            .map(|(w, c)| (w.clone(), c.clone()))
            .collect();
        Series {
            degree: self.degree,
            terms,
        }
    }

    /// `exp(self) = Σ selfⁿ/n!`; requires a zero constant term.
    pub fn exp(&self) -> Result<Series, LieError> {
        if !self.constant().is_zero() {
            return Err(LieError::NotLie(
                "exp needs a series without constant term".into(),
            ));
        }
        let mut result = Series::one(self.degree);
        let mut term = Series::one(self.degree);
        for n in 1..=self.degree {
            term = (&term * self).scaled(&Rational::new(1, n as i64));
            result = &result + &term;
        }
        Ok(result)
    }

    /// `log(self) = Σ (−1)^{n+1} (self − 1)ⁿ / n`; requires constant term 1.
    pub fn log(&self) -> Result<Series, LieError> {
        if !self.constant().is_one() {
            return Err(LieError::NotLie(
                "log needs a series with constant term 1".into(),
            ));
        }
        let x = self - &Series::one(self.degree);
        let mut result = Series::zero(self.degree);
        let mut power = Series::one(self.degree);
        for n in 1..=self.degree {
            power = &power * &x;
            let sign = if n % 2 == 1 { 1 } else { -1 };
            result = &result + &power.scaled(&Rational::new(sign, n as i64));
        }
        Ok(result)
    }

    /// Expansion of a Lie element of `alg`'s basis: `[A,B] ↦ AB − BA`.
    pub fn from_lie(alg: &LieAlgebra, x: &LieElement, degree: usize) -> Series {
        let mut cache = HashMap::new();
        let mut out = Series::zero(degree);
        for (e, c) in x.iter() {
            let p = expand_basis(alg, e, degree, &mut cache);
            out = &out + &p.scaled(c);
        }
        out
    }

    /// Coordinates of a Lie polynomial (zero constant term) in `alg`'s basis, exactly; an error
    /// if the series is not a Lie element.
    ///
    /// Lyndon coordinates come from the triangular structure `P_u = u + (larger words)`:
    /// in each degree, for Lyndon words `u` in increasing order, the coefficient of `u` is the
    /// current coefficient of the word `u`, and `c_u P_u` is subtracted. Hall coordinates are
    /// obtained from Lyndon ones by rewriting.
    pub fn to_lie(&self, alg: &mut LieAlgebra) -> Result<LieElement, LieError> {
        use crate::basis::{Basis, BasisKind};
        let m = alg.basis().generators();
        let k = self.degree.min(alg.basis().degree());
        if !self.constant().is_zero() {
            return Err(LieError::NotLie("nonzero constant term".into()));
        }
        let lyndon_alg;
        let lyn: &LieAlgebra = if alg.basis().kind() == BasisKind::Lyndon {
            alg
        } else {
            lyndon_alg = LieAlgebra::new(Basis::new(BasisKind::Lyndon, m, k)?);
            &lyndon_alg
        };
        let mut rest = self.clone();
        let mut coords = LieElement::zero();
        let mut cache = HashMap::new();
        for d in 1..=k {
            for u in lyn.basis().of_degree(d) {
                let c = rest.coeff(&lyn.basis().lyndon_words()[u]);
                if !c.is_zero() {
                    let p = expand_basis(lyn, u, k, &mut cache);
                    rest = &rest - &p.scaled(&c);
                    coords.add_term(u, &c);
                }
            }
        }
        if let Some((w, c)) = rest.terms.iter().find(|(w, _)| w.len() <= k) {
            return Err(LieError::NotLie(format!(
                "residual {c} · {} after removing Lyndon components",
                crate::word::word_to_string(w)
            )));
        }
        if alg.basis().kind() == BasisKind::Lyndon {
            Ok(coords)
        } else {
            let from = lyn.basis().clone();
            alg.convert(&from, &coords)
        }
    }
}

/// Expand one basis element into words (memoised in `cache`).
fn expand_basis(
    alg: &LieAlgebra,
    e: Elem,
    degree: usize,
    cache: &mut HashMap<Elem, Series>,
) -> Series {
    if let Some(s) = cache.get(&e) {
        return s.clone();
    }
    let node = alg.basis().node(e);
    let s = match (node.letter, node.children) {
        (Some(l), _) => Series::generator(l, degree),
        (None, Some((a, b))) => {
            let (pa, pb) = (
                expand_basis(alg, a, degree, cache),
                expand_basis(alg, b, degree, cache),
            );
            &(&pa * &pb) - &(&pb * &pa)
        }
        _ => unreachable!("node is a letter or a bracket"),
    };
    cache.insert(e, s.clone());
    s
}

impl Add<&Series> for &Series {
    type Output = Series;
    fn add(self, o: &Series) -> Series {
        let mut out = self.clone();
        out.degree = self.degree.min(o.degree);
        out.terms.retain(|w, _| w.len() <= out.degree);
        for (w, c) in &o.terms {
            if w.len() <= out.degree {
                let e = out.terms.entry(w.clone()).or_default();
                *e += c;
            }
        }
        out.terms.retain(|_, c| !c.is_zero());
        out
    }
}

impl Sub<&Series> for &Series {
    type Output = Series;
    fn sub(self, o: &Series) -> Series {
        self + &o.scaled(&Rational::int(-1))
    }
}

impl Mul<&Series> for &Series {
    type Output = Series;
    /// Concatenation product, truncated at the smaller degree.
    fn mul(self, o: &Series) -> Series {
        let degree = self.degree.min(o.degree);
        let mut terms: HashMap<Word, Rational> = HashMap::new();
        for (u, a) in &self.terms {
            for (v, b) in &o.terms {
                if u.len() + v.len() <= degree {
                    let mut w = Word::with_capacity(u.len() + v.len());
                    w.extend_from_slice(u);
                    w.extend_from_slice(v);
                    let e = terms.entry(w).or_default();
                    *e += &(a * b);
                }
            }
        }
        terms.retain(|_, c| !c.is_zero());
        Series { degree, terms }
    }
}

impl Mul for Series {
    type Output = Series;
    fn mul(self, o: Series) -> Series {
        &self * &o
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::basis::BasisKind;

    #[test]
    fn exp_log_inverse() {
        let k = 6;
        let x = &Series::generator(0, k) + &Series::monomial(vec![1, 0], Rational::new(3, 7), k);
        let back = x.exp().unwrap().log().unwrap();
        assert_eq!(back, x);
    }

    #[test]
    fn lie_projection_round_trip_and_rejects_non_lie() {
        let mut alg = LieAlgebra::with(BasisKind::Hall, 2, 5).unwrap();
        let t = alg
            .from_tree(&"[g2,[g1,[g1,g2]]]".parse().unwrap())
            .unwrap();
        let s = Series::from_lie(&alg, &t, 5);
        assert_eq!(s.to_lie(&mut alg).unwrap(), t);
        let not_lie = Series::monomial(vec![0, 1], Rational::one(), 5);
        assert!(matches!(not_lie.to_lie(&mut alg), Err(LieError::NotLie(_))));
    }
}
