//! Lie elements in coordinates of a Hall or Lyndon basis, the Lie bracket on them, rewriting of
//! arbitrary bracket trees into a basis, and change of basis.
//!
//! The bracket of two basis elements is rewritten into the basis by the Hall-set rules, with
//! results memoised per pair:
//! - Philip Hall (DESIGN.md §2): for `A < B`, `[A,B]` is basic when `B` is a generator or
//!   `B = [B_l, B_r]` with `B_l ≤ A`; otherwise `[A,[B_l,B_r]] = [[A,B_l],B_r] + [B_l,[A,B_r]]`.
//! - Lyndon: for words `a < b`, `[a,b]` is basic when `a` is a letter or `a = [x,y]` with
//!   `y ≥ b`; otherwise `[[x,y],b] = [x,[y,b]] − [y,[x,b]]`.
//!
//! Antisymmetry fixes the order, and brackets above the truncation degree vanish (the free
//! nilpotent Lie algebra of step k).
//!
//! ```
//! use lie_core::{Basis, BasisKind, LieAlgebra};
//! let mut hall = LieAlgebra::new(Basis::new(BasisKind::Hall, 3, 3).unwrap());
//! // [g1,[g2,g3]] is not a Hall element: Jacobi gives [g2,[g1,g3]] − [g3,[g1,g2]].
//! let x = hall.from_tree(&"[g1,[g2,g3]]".parse().unwrap()).unwrap();
//! assert_eq!(hall.to_string(&x), "[g2,[g1,g3]] - [g3,[g1,g2]]");
//! ```

use crate::basis::{Basis, BasisKind, Elem};
use crate::fxhash::FxHashMap;
use crate::rational::Rational;
use crate::tree::Tree;
use crate::LieError;
use std::collections::BTreeMap;

/// A Lie element: sparse exact coordinates over basis indices.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct LieElement {
    coeffs: BTreeMap<Elem, Rational>,
}

impl LieElement {
    /// Zero.
    pub fn zero() -> Self {
        Self::default()
    }
    /// A single basis element with coefficient `c`.
    pub fn basis(e: Elem, c: Rational) -> Self {
        let mut x = Self::zero();
        x.add_term(e, &c);
        x
    }
    /// Whether zero.
    pub fn is_zero(&self) -> bool {
        self.coeffs.is_empty()
    }
    /// Number of nonzero terms.
    pub fn len(&self) -> usize {
        self.coeffs.len()
    }
    /// Whether there are no terms.
    pub fn is_empty(&self) -> bool {
        self.coeffs.is_empty()
    }
    /// Coefficient of basis element `e`.
    pub fn coeff(&self, e: Elem) -> Rational {
        self.coeffs.get(&e).cloned().unwrap_or_default()
    }
    /// `self += c · e`.
    pub fn add_term(&mut self, e: Elem, c: &Rational) {
        if c.is_zero() {
            return;
        }
        let entry = self.coeffs.entry(e).or_default();
        *entry += c;
        if entry.is_zero() {
            self.coeffs.remove(&e);
        }
    }
    /// `self += c · other`.
    pub fn add_scaled(&mut self, other: &LieElement, c: &Rational) {
        if c.is_zero() {
            return;
        }
        for (e, x) in &other.coeffs {
            self.add_term(*e, &(x * c));
        }
    }
    /// `c · self`.
    pub fn scaled(&self, c: &Rational) -> LieElement {
        let mut out = LieElement::zero();
        out.add_scaled(self, c);
        out
    }
    /// Nonzero terms in basis order.
    pub fn iter(&self) -> impl Iterator<Item = (Elem, &Rational)> + '_ {
        self.coeffs.iter().map(|(e, c)| (*e, c))
    }
}

impl std::ops::Add<&LieElement> for &LieElement {
    type Output = LieElement;
    fn add(self, o: &LieElement) -> LieElement {
        let mut out = self.clone();
        out.add_scaled(o, &Rational::one());
        out
    }
}

impl std::ops::Sub<&LieElement> for &LieElement {
    type Output = LieElement;
    fn sub(self, o: &LieElement) -> LieElement {
        let mut out = self.clone();
        out.add_scaled(o, &Rational::int(-1));
        out
    }
}

/// A basis together with a memo of rewritten brackets of basis elements.
#[derive(Clone, Debug)]
pub struct LieAlgebra {
    basis: Basis,
    memo: FxHashMap<(Elem, Elem), LieElement>,
}

impl LieAlgebra {
    /// The algebra of `basis` (free nilpotent of the basis' step).
    pub fn new(basis: Basis) -> Self {
        LieAlgebra {
            basis,
            memo: FxHashMap::default(),
        }
    }

    /// Shortcut for `LieAlgebra::new(Basis::new(kind, m, k)?)`.
    pub fn with(kind: BasisKind, m: usize, k: usize) -> Result<Self, LieError> {
        Ok(Self::new(Basis::new(kind, m, k)?))
    }

    /// The basis.
    pub fn basis(&self) -> &Basis {
        &self.basis
    }

    /// Degree of a homogeneous element's terms (highest term degree; 0 for zero).
    pub fn max_degree(&self, x: &LieElement) -> usize {
        x.iter()
            .map(|(e, _)| self.basis.degree_of(e))
            .max()
            .unwrap_or(0)
    }

    /// `[a, b]` for basis elements, rewritten into the basis (memoised).
    pub fn bracket_basis(&mut self, a: Elem, b: Elem) -> LieElement {
        if a == b || self.basis.degree_of(a) + self.basis.degree_of(b) > self.basis.degree() {
            return LieElement::zero();
        }
        if let Some(x) = self.memo.get(&(a, b)) {
            return x.clone();
        }
        let x = if self.less(b, a) {
            self.bracket_basis(b, a).scaled(&Rational::int(-1))
        } else {
            match self.basis.kind() {
                BasisKind::Hall => self.hall_rule(a, b),
                BasisKind::Lyndon => self.lyndon_rule(a, b),
            }
        };
        self.memo.insert((a, b), x.clone());
        x
    }

    /// The Hall-set order: basis index for Hall, lexicographic on words for Lyndon.
    fn less(&self, a: Elem, b: Elem) -> bool {
        match self.basis.kind() {
            BasisKind::Hall => a < b,
            BasisKind::Lyndon => {
                let w = self.basis.lyndon_words();
                w[a] < w[b]
            }
        }
    }

    fn hall_rule(&mut self, a: Elem, b: Elem) -> LieElement {
        match self.basis.node(b).children {
            Some((bl, br)) if bl > a => {
                // [a,[bl,br]] = [[a,bl],br] + [bl,[a,br]]
                let left = self.bracket_basis(a, bl);
                let mut out = self.bracket_left(&left, br);
                let right = self.bracket_basis(a, br);
                out.add_scaled(&self.bracket_right(bl, &right), &Rational::one());
                out
            }
            _ => LieElement::basis(
                self.basis
                    .find(a, b)
                    .expect("Hall-basic bracket within degree"),
                Rational::one(),
            ),
        }
    }

    fn lyndon_rule(&mut self, a: Elem, b: Elem) -> LieElement {
        match self.basis.node(a).children {
            Some((x, y)) if self.less(y, b) => {
                // [[x,y],b] = [x,[y,b]] − [y,[x,b]]
                let yb = self.bracket_basis(y, b);
                let mut out = self.bracket_right(x, &yb);
                let xb = self.bracket_basis(x, b);
                out.add_scaled(&self.bracket_right(y, &xb), &Rational::int(-1));
                out
            }
            _ => LieElement::basis(
                self.basis
                    .find(a, b)
                    .expect("standard bracketing within degree"),
                Rational::one(),
            ),
        }
    }

    /// `[x, b]` for an element x and a basis element b.
    fn bracket_left(&mut self, x: &LieElement, b: Elem) -> LieElement {
        let mut out = LieElement::zero();
        for (e, c) in x.iter() {
            let t = self.bracket_basis(e, b);
            out.add_scaled(&t, c);
        }
        out
    }

    /// `[a, y]` for a basis element a and an element y.
    fn bracket_right(&mut self, a: Elem, y: &LieElement) -> LieElement {
        let mut out = LieElement::zero();
        for (e, c) in y.iter() {
            let t = self.bracket_basis(a, e);
            out.add_scaled(&t, c);
        }
        out
    }

    /// The bracket `[x, y]`, truncated at the basis degree.
    pub fn bracket(&mut self, x: &LieElement, y: &LieElement) -> LieElement {
        let mut out = LieElement::zero();
        for (a, ca) in x.iter() {
            for (b, cb) in y.iter() {
                let t = self.bracket_basis(a, b);
                out.add_scaled(&t, &(ca * cb));
            }
        }
        out
    }

    /// Coordinates of a bracket tree (any bracketing) in this basis.
    pub fn from_tree(&mut self, t: &Tree) -> Result<LieElement, LieError> {
        if t.generators_needed() > self.basis.generators() {
            return Err(LieError::Dimension(format!(
                "{t} uses g{} but the algebra has {} generators",
                t.generators_needed(),
                self.basis.generators()
            )));
        }
        Ok(self.tree_coords(t))
    }

    fn tree_coords(&mut self, t: &Tree) -> LieElement {
        match t {
            Tree::Gen(l) => LieElement::basis(*l as Elem, Rational::one()),
            Tree::Br(a, b) => {
                let (x, y) = (self.tree_coords(a), self.tree_coords(b));
                self.bracket(&x, &y)
            }
        }
    }

    /// Rewrite every element of `from`'s basis into this basis, memoised; used by [`Self::convert`].
    pub fn conversion_table(&mut self, from: &Basis) -> Result<Vec<LieElement>, LieError> {
        if from.generators() != self.basis.generators() || from.degree() > self.basis.degree() {
            return Err(LieError::Dimension(format!(
                "cannot convert from {} generators / degree {} into {} generators / degree {}",
                from.generators(),
                from.degree(),
                self.basis.generators(),
                self.basis.degree()
            )));
        }
        let mut table: Vec<LieElement> = Vec::with_capacity(from.len());
        for e in from.iter() {
            let x = match from.node(e).children {
                None => LieElement::basis(e, Rational::one()),
                Some((a, b)) => {
                    let (xa, xb) = (table[a].clone(), table[b].clone());
                    self.bracket(&xa, &xb)
                }
            };
            table.push(x);
        }
        Ok(table)
    }

    /// Convert `x`, given in `from`'s basis, into this basis.
    pub fn convert(&mut self, from: &Basis, x: &LieElement) -> Result<LieElement, LieError> {
        let table = self.conversion_table(from)?;
        Ok(apply_table(&table, x))
    }

    /// Human text: `1/2 [g1,g2] - 1/12 [g2,[g1,g2]]` (coefficient 1 omitted).
    pub fn to_string(&self, x: &LieElement) -> String {
        format_terms(
            x.iter()
                .map(|(e, c)| (self.basis.tree(e).to_string(), c.clone())),
            false,
        )
    }

    /// LaTeX text.
    pub fn to_latex(&self, x: &LieElement) -> String {
        format_terms(
            x.iter()
                .map(|(e, c)| (self.basis.tree(e).to_latex(), c.clone())),
            true,
        )
    }
}

/// `Σ x_e · table[e]`.
pub fn apply_table(table: &[LieElement], x: &LieElement) -> LieElement {
    let mut out = LieElement::zero();
    for (e, c) in x.iter() {
        out.add_scaled(&table[e], c);
    }
    out
}

/// Format a sum of `coefficient · name` terms.
pub fn format_terms(terms: impl Iterator<Item = (String, Rational)>, latex: bool) -> String {
    let mut s = String::new();
    for (name, c) in terms {
        let neg = c.signum() < 0;
        let a = c.abs();
        if s.is_empty() {
            if neg {
                s.push('-');
            }
        } else {
            s.push_str(if neg { " - " } else { " + " });
        }
        if !a.is_one() {
            s.push_str(&if latex { a.to_latex() } else { a.to_string() });
            s.push(' ');
        }
        s.push_str(&name);
    }
    if s.is_empty() {
        s.push('0');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn antisymmetry_and_jacobi_on_basis_elements() {
        for kind in [BasisKind::Hall, BasisKind::Lyndon] {
            let mut alg = LieAlgebra::with(kind, 3, 5).unwrap();
            let n = alg.basis().of_degree(2).end;
            for a in 0..n {
                for b in 0..n {
                    let ab = alg.bracket_basis(a, b);
                    let ba = alg.bracket_basis(b, a);
                    assert_eq!(ab, ba.scaled(&Rational::int(-1)));
                    for c in 0..n {
                        let (ea, eb, ec) = (
                            LieElement::basis(a, Rational::one()),
                            LieElement::basis(b, Rational::one()),
                            LieElement::basis(c, Rational::one()),
                        );
                        let bc = alg.bracket(&eb, &ec);
                        let ca = alg.bracket(&ec, &ea);
                        let ab = alg.bracket(&ea, &eb);
                        let j = &(&alg.bracket(&ea, &bc) + &alg.bracket(&eb, &ca))
                            + &alg.bracket(&ec, &ab);
                        assert!(j.is_zero(), "{kind}: Jacobi fails for {a},{b},{c}");
                    }
                }
            }
        }
    }

    #[test]
    fn hall_lyndon_round_trip() {
        let mut hall = LieAlgebra::with(BasisKind::Hall, 2, 8).unwrap();
        let mut lyn = LieAlgebra::with(BasisKind::Lyndon, 2, 8).unwrap();
        let h2l = lyn.conversion_table(&hall.basis().clone()).unwrap();
        let l2h = hall.conversion_table(&lyn.basis().clone()).unwrap();
        for e in hall.basis().iter() {
            let back = apply_table(&l2h, &h2l[e]);
            assert_eq!(back, LieElement::basis(e, Rational::one()));
        }
    }
}
