//! A Lie series in a basis, stored compactly: integer numerators over one common denominator
//! per degree (as the BCH algorithm produces them), with exact reduced rationals on access.
//!
//! ```
//! use lie_core::{bch, BasisKind, Rational};
//! let z = bch::bch(2, 3, BasisKind::Lyndon).unwrap();
//! assert_eq!(z.coeff(2), Rational::new(1, 2));                 // [g1,g2]
//! assert_eq!(z.coeff_of("[[g1,g2],g2]").unwrap(), Rational::new(1, 12));
//! ```

mod write;
pub use write::{write_series, SeriesFormat};

use crate::basis::{Basis, Elem};
use crate::lie::LieElement;
use crate::rational::Rational;
use crate::tree::Tree;
use crate::LieError;
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, ToPrimitive, Zero};

/// Numerators: `i128` while they fit, big integers otherwise.
#[derive(Clone, Debug)]
pub(crate) enum Numerators {
    Small(Vec<i128>),
    Big(Vec<BigInt>),
}

/// Exact coefficients over a basis; see the [module docs](self).
#[derive(Clone, Debug)]
pub struct LieSeries {
    basis: Basis,
    numer: Numerators,
    /// `denom[d]`: the common denominator of degree d (index 0 unused)
    denom: Vec<BigInt>,
    denom_small: Vec<Option<i128>>,
}

impl LieSeries {
    pub(crate) fn from_numerators(basis: Basis, numer: Numerators, denom: Vec<BigInt>) -> Self {
        let denom_small = denom.iter().map(ToPrimitive::to_i128).collect();
        LieSeries {
            basis,
            numer,
            denom,
            denom_small,
        }
    }

    /// From one rational per basis element (a common denominator is found per degree).
    pub fn from_rationals(basis: Basis, coeffs: &[Rational]) -> Self {
        let denom: Vec<BigInt> = (0..=basis.degree())
            .map(|d| crate::rational::lcm_of_denominators(basis.of_degree(d).map(|e| &coeffs[e])))
            .collect();
        let big: Vec<BigInt> = basis
            .iter()
            .map(|e| {
                let c = &coeffs[e];
                c.numer() * (&denom[basis.degree_of(e)] / c.denom())
            })
            .collect();
        let numer = match big
            .iter()
            .map(ToPrimitive::to_i128)
            .collect::<Option<Vec<i128>>>()
        {
            Some(small) => Numerators::Small(small),
            None => Numerators::Big(big),
        };
        Self::from_numerators(basis, numer, denom)
    }

    /// The basis.
    pub fn basis(&self) -> &Basis {
        &self.basis
    }

    fn is_zero_at(&self, e: Elem) -> bool {
        match &self.numer {
            Numerators::Small(v) => v[e] == 0,
            Numerators::Big(v) => v[e].is_zero(),
        }
    }

    /// Coefficient of basis element `e`, reduced.
    pub fn coeff(&self, e: Elem) -> Rational {
        let d = self.basis.degree_of(e);
        match (&self.numer, self.denom_small[d]) {
            (Numerators::Small(v), Some(q)) => Rational::from_i128_pair(v[e], q),
            (Numerators::Small(v), None) => {
                Rational::from_bigints(v[e].into(), self.denom[d].clone())
            }
            (Numerators::Big(v), _) => Rational::from_bigints(v[e].clone(), self.denom[d].clone()),
        }
    }

    /// Coefficient of a basis element given as text, e.g. `"[g1,[g1,g2]]"`; an error if it is not
    /// a basis element.
    pub fn coeff_of(&self, bracket: &str) -> Result<Rational, LieError> {
        let t: Tree = bracket.parse()?;
        let e = self.basis.index_of(&t).ok_or_else(|| {
            LieError::Parse(format!(
                "{bracket} is not an element of the {} basis",
                self.basis.kind()
            ))
        })?;
        Ok(self.coeff(e))
    }

    /// Nonzero terms as (element index, coefficient), in basis order.
    pub fn nonzero(&self) -> impl Iterator<Item = (Elem, Rational)> + '_ {
        self.basis
            .iter()
            .filter(|&e| !self.is_zero_at(e))
            .map(|e| (e, self.coeff(e)))
    }

    /// Nonzero terms as (bracket tree, coefficient).
    pub fn terms(&self) -> impl Iterator<Item = (Tree, Rational)> + '_ {
        self.nonzero().map(|(e, c)| (self.basis.tree(e), c))
    }

    /// Number of nonzero coefficients of each degree `1..=k` (index 0 is degree 1).
    pub fn nonzero_per_degree(&self) -> Vec<usize> {
        (1..=self.basis.degree())
            .map(|d| {
                self.basis
                    .of_degree(d)
                    .filter(|&e| !self.is_zero_at(e))
                    .count()
            })
            .collect()
    }

    /// Least common denominator of the (reduced) coefficients of each degree (index 0 is degree 1).
    pub fn denominators_per_degree(&self) -> Vec<BigInt> {
        (1..=self.basis.degree())
            .map(|d| {
                let g = self
                    .basis
                    .of_degree(d)
                    .fold(BigInt::zero(), |g, e| match &self.numer {
                        Numerators::Small(v) => g.gcd(&BigInt::from(v[e])),
                        Numerators::Big(v) => g.gcd(&v[e]),
                    });
                // denominators of c_e = n_e / D reduce to D / gcd(n_e, D); their lcm is D / gcd(all n_e, D)
                let g = g.gcd(&self.denom[d]);
                if g.is_zero() {
                    BigInt::one()
                } else {
                    &self.denom[d] / g
                }
            })
            .collect()
    }

    /// As a sparse Lie element.
    pub fn to_element(&self) -> LieElement {
        let mut x = LieElement::zero();
        for (e, c) in self.nonzero() {
            x.add_term(e, &c);
        }
        x
    }

    /// Every coefficient as a rational.
    pub fn to_rationals(&self) -> Vec<Rational> {
        self.basis.iter().map(|e| self.coeff(e)).collect()
    }
}
