//! Sparse multivariate polynomials over the exact rationals.
//!
//! Variables are indexed from 0 and printed with a name prefix (`h1, h2, …`). A monomial is a
//! sorted list of `(variable, exponent)` pairs. With weights `deg B_i` on `h_i`, the
//! coordinate polynomials of [`crate::coords`] are weighted-homogeneous.
//!
//! ```
//! use lie_core::poly::Poly;
//! use lie_core::Rational;
//! let h1 = Poly::var(0);
//! let h2 = Poly::var(1);
//! let p = &(&h1 * &h1).scaled(&Rational::new(1, 2)) - &h2;
//! assert_eq!(p.to_string_with("h"), "1/2 h1^2 - h2");
//! assert_eq!(p.eval_f64(&[2.0, 1.0]), 1.0);
//! ```

use crate::rational::Rational;
use std::collections::BTreeMap;
use std::ops::{Add, Mul, Sub};

/// A monomial: sorted `(variable, exponent)` pairs, exponents ≥ 1.
pub type Monomial = Vec<(u32, u32)>;

/// A polynomial `Σ c_α h^α`.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Poly {
    terms: BTreeMap<Monomial, Rational>,
}

fn mono_mul(a: &Monomial, b: &Monomial) -> Monomial {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        if j == b.len() || (i < a.len() && a[i].0 < b[j].0) {
            out.push(a[i]);
            i += 1;
        } else if i == a.len() || b[j].0 < a[i].0 {
            out.push(b[j]);
            j += 1;
        } else {
            out.push((a[i].0, a[i].1 + b[j].1));
            i += 1;
            j += 1;
        }
    }
    out
}

impl Poly {
    /// Zero.
    pub fn zero() -> Self {
        Self::default()
    }
    /// A constant.
    pub fn constant(c: Rational) -> Self {
        let mut p = Self::zero();
        p.add_term(Vec::new(), &c);
        p
    }
    /// One.
    pub fn one() -> Self {
        Self::constant(Rational::one())
    }
    /// The variable `x_i`.
    pub fn var(i: u32) -> Self {
        let mut p = Self::zero();
        p.add_term(vec![(i, 1)], &Rational::one());
        p
    }
    /// Whether zero.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }
    /// Number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }
    /// Whether there are no terms.
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }
    /// Terms in monomial order.
    pub fn terms(&self) -> impl Iterator<Item = (&Monomial, &Rational)> {
        self.terms.iter()
    }
    /// `self += c · mono`.
    pub fn add_term(&mut self, mono: Monomial, c: &Rational) {
        if c.is_zero() {
            return;
        }
        let sum = match self.terms.get(&mono) {
            Some(x) => x + c,
            None => c.clone(),
        };
        if sum.is_zero() {
            self.terms.remove(&mono);
        } else {
            self.terms.insert(mono, sum);
        }
    }
    /// `self += c · other`.
    pub fn add_scaled(&mut self, other: &Poly, c: &Rational) {
        if c.is_zero() {
            return;
        }
        for (m, x) in &other.terms {
            self.add_term(m.clone(), &(x * c));
        }
    }
    /// `c · self`.
    pub fn scaled(&self, c: &Rational) -> Poly {
        let mut out = Poly::zero();
        out.add_scaled(self, c);
        out
    }
    /// The constant term.
    pub fn constant_term(&self) -> Rational {
        self.terms.get(&Vec::new()).cloned().unwrap_or_default()
    }
    /// Weighted degree of the highest term, with `weights[i]` for variable i.
    pub fn weighted_degree(&self, weights: &[usize]) -> Option<usize> {
        self.terms
            .keys()
            .map(|m| {
                m.iter()
                    .map(|&(v, e)| weights[v as usize] * e as usize)
                    .sum()
            })
            .max()
    }
    /// Evaluate in floating point.
    pub fn eval_f64(&self, x: &[f64]) -> f64 {
        self.terms
            .iter()
            .map(|(m, c)| {
                c.to_f64()
                    * m.iter()
                        .map(|&(v, e)| x[v as usize].powi(e as i32))
                        .product::<f64>()
            })
            .sum()
    }
    /// Evaluate exactly.
    pub fn eval(&self, x: &[Rational]) -> Rational {
        self.terms
            .iter()
            .map(|(m, c)| {
                m.iter().fold(c.clone(), |acc, &(v, e)| {
                    &acc * &x[v as usize].pow(e as i32).unwrap_or_default()
                })
            })
            .sum()
    }
    /// Substitute polynomials for the variables (`subs[i]` for `x_i`).
    pub fn compose(&self, subs: &[Poly]) -> Poly {
        let mut out = Poly::zero();
        for (m, c) in &self.terms {
            let mut t = Poly::constant(c.clone());
            for &(v, e) in m {
                for _ in 0..e {
                    t = &t * &subs[v as usize];
                }
            }
            out = &out + &t;
        }
        out
    }
    /// Text with variables `{name}1, {name}2, …`: `1/2 h1^2 - h2`.
    pub fn to_string_with(&self, name: &str) -> String {
        self.render(name, false)
    }
    /// LaTeX with variables `{name}_{1}, …`.
    pub fn to_latex_with(&self, name: &str) -> String {
        self.render(name, true)
    }
    fn render(&self, name: &str, latex: bool) -> String {
        let mut s = String::new();
        for (m, c) in &self.terms {
            let neg = c.signum() < 0;
            s.push_str(match (s.is_empty(), neg) {
                (true, true) => "-",
                (true, false) => "",
                (false, true) => " - ",
                (false, false) => " + ",
            });
            let a = c.abs();
            let coeff = if latex { a.to_latex() } else { a.to_string() };
            if m.is_empty() {
                s.push_str(&coeff);
                continue;
            }
            if !a.is_one() {
                s.push_str(&coeff);
                s.push(' ');
            }
            let mono: Vec<String> = m
                .iter()
                .map(|&(v, e)| match (latex, e) {
                    (false, 1) => format!("{name}{}", v + 1),
                    (false, _) => format!("{name}{}^{e}", v + 1),
                    (true, 1) => format!("{name}_{{{}}}", v + 1),
                    (true, _) => format!("{name}_{{{}}}^{{{e}}}", v + 1),
                })
                .collect();
            s.push_str(&mono.join(" "));
        }
        if s.is_empty() {
            s.push('0');
        }
        s
    }
}

impl Add<&Poly> for &Poly {
    type Output = Poly;
    fn add(self, o: &Poly) -> Poly {
        let mut out = self.clone();
        out.add_scaled(o, &Rational::one());
        out
    }
}

impl Sub<&Poly> for &Poly {
    type Output = Poly;
    fn sub(self, o: &Poly) -> Poly {
        let mut out = self.clone();
        out.add_scaled(o, &Rational::int(-1));
        out
    }
}

impl Mul<&Poly> for &Poly {
    type Output = Poly;
    fn mul(self, o: &Poly) -> Poly {
        let mut out = Poly::zero();
        for (ma, ca) in &self.terms {
            for (mb, cb) in &o.terms {
                out.add_term(mono_mul(ma, mb), &(ca * cb));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_and_printing() {
        let (x, y) = (Poly::var(0), Poly::var(1));
        let p = &(&x + &y) * &(&x - &y);
        assert_eq!(p.to_string_with("h"), "h1^2 - h2^2");
        assert_eq!(
            Poly::constant(Rational::new(-3, 2)).to_string_with("h"),
            "-3/2"
        );
        assert_eq!(p.weighted_degree(&[1, 2]), Some(4));
        let q = p.compose(&[Poly::var(1), Poly::var(0)]);
        assert_eq!(q, p.scaled(&Rational::int(-1)));
        assert_eq!(
            p.eval(&[Rational::int(3), Rational::int(1)]),
            Rational::int(8)
        );
    }
}
