//! Exact derivatives of [`Pool`] expressions: the chain and product rules on the canonical
//! nodes, memoised per (node, variable); long products in linear size.

use super::{Func, Id, Node, Pool};
use crate::rational::Rational;

/// Products with at least this many factors are differentiated in linear size
/// (`Pool::diff_long_product`).
const LONG_PRODUCT: usize = 12;

impl Pool {
    /// `∂ id / ∂ x_i`, exactly (memoised).
    pub fn diff(&mut self, id: Id, i: u32) -> Id {
        if self.exhausted {
            // the budget ran out: nothing computed from here on is used
            return self.placeholder();
        }
        if let Some(&d) = self.diff_memo.get(&(id, i)) {
            return d;
        }
        let d = self.diff_uncached(id, i);
        self.diff_memo.insert((id, i), d);
        d
    }

    /// [`Pool::depends_on`], memoised per (node, state): linear in the expression's size
    /// however much of it is shared.
    fn depends_memo(&mut self, id: Id, i: u32) -> bool {
        if let Some(&d) = self.dep_memo.get(&(id, i)) {
            return d;
        }
        let d = match self.node(id).clone() {
            Node::State(j) => j == i,
            Node::Num(_) | Node::Param(_) | Node::Pi | Node::E => false,
            Node::Add(_, t) | Node::Mul(_, t) => t.iter().any(|&(x, _)| self.depends_memo(x, i)),
            Node::Powf(a, b) | Node::Atan2(a, b) => {
                self.depends_memo(a, i) || self.depends_memo(b, i)
            }
            Node::Func(_, a) => self.depends_memo(a, i),
        };
        self.dep_memo.insert((id, i), d);
        d
    }

    fn diff_uncached(&mut self, id: Id, i: u32) -> Id {
        let zero = self.int(0);
        if !self.depends_memo(id, i) {
            return zero;
        }
        match self.node(id).clone() {
            Node::State(_) => self.int(1),
            Node::Num(_) | Node::Param(_) | Node::Pi | Node::E => zero,
            Node::Add(_, terms) => {
                let parts: Vec<Id> = terms
                    .iter()
                    .map(|(t, k)| {
                        let dt = self.diff(*t, i);
                        self.scale(dt, k)
                    })
                    .collect();
                self.sum(&parts)
            }
            Node::Mul(c, factors) if factors.len() >= LONG_PRODUCT => {
                self.diff_long_product(&c, &factors, i)
            }
            Node::Mul(c, factors) => {
                let mut parts = Vec::new();
                for (j, (b, e)) in factors.iter().enumerate() {
                    if self.exhausted {
                        break;
                    }
                    let Some(db) = self.nonzero_diff(*b, i) else {
                        continue;
                    };
                    let mut rest: Vec<(Id, Rational)> = factors.clone();
                    rest[j].1 = e - &Rational::one();
                    let rest = self.make_mul(&c * e, rest);
                    parts.push(self.mul(rest, db));
                }
                self.sum(&parts)
            }
            Node::Powf(a, b) => {
                // d(a^b) = a^b (b' ln a + b a'/a)
                let (da, db) = (self.diff(a, i), self.diff(b, i));
                let ln_a = self.func(Func::Ln, a);
                let t1 = self.mul(db, ln_a);
                let a_inv = self.pow_rational(a, &Rational::int(-1)).unwrap_or(zero);
                let t2 = self.product(&[b, da, a_inv]);
                let s = self.add(t1, t2);
                self.mul(id, s)
            }
            Node::Func(f, a) => {
                let da = self.diff(a, i);
                let outer = self.func_derivative(f, a);
                self.mul(outer, da)
            }
            Node::Atan2(y, x) => {
                // (x y' − y x') / (x² + y²)
                let (dy, dx) = (self.diff(y, i), self.diff(x, i));
                let a = self.mul(x, dy);
                let b = self.mul(y, dx);
                let num = self.sub(a, b);
                let x2 = self.pow_rational(x, &Rational::int(2)).unwrap_or(zero);
                let y2 = self.pow_rational(y, &Rational::int(2)).unwrap_or(zero);
                let den = self.add(x2, y2);
                let inv = self.pow_rational(den, &Rational::int(-1)).unwrap_or(zero);
                self.mul(num, inv)
            }
        }
    }

    /// `∂ b / ∂ x_i` unless it is zero (a factor the product rule skips).
    fn nonzero_diff(&mut self, b: Id, i: u32) -> Option<Id> {
        let db = self.diff(b, i);
        (!self.as_num(db).is_some_and(|r| r.is_zero())).then_some(db)
    }

    /// `∂/∂x_i` of `c Π b_j^{e_j}` with many factors in linear size: each term
    /// `c e_j b_j^{e_j−1} b_j' · P_j · S_j` uses the prefix product `P_j = p_0 ⋯ p_{j−1}` and
    /// the suffix product `S_j = p_{j+1} ⋯ p_{n−1}` (`p_j = b_j^{e_j}`), each built as a product
    /// of two factors — the previous prefix (suffix) and one more power — and shared by all
    /// terms. The flat form would repeat n − 1 factors in each of n terms.
    fn diff_long_product(&mut self, c: &Rational, factors: &[(Id, Rational)], i: u32) -> Id {
        let n = factors.len();
        let one = self.int(1);
        let powers: Vec<Id> = factors
            .iter()
            .map(|(b, e)| self.make_mul(Rational::one(), vec![(*b, e.clone())]))
            .collect();
        let pair = |p: &mut Pool, a: Id, b: Id| -> Id {
            if a == one {
                b
            } else if b == one {
                a
            } else {
                p.make_mul(
                    Rational::one(),
                    vec![(a, Rational::one()), (b, Rational::one())],
                )
            }
        };
        let mut prefix = vec![one; n];
        for j in 1..n {
            prefix[j] = pair(self, prefix[j - 1], powers[j - 1]);
        }
        let mut suffix = vec![one; n];
        for j in (0..n.saturating_sub(1)).rev() {
            suffix[j] = pair(self, powers[j + 1], suffix[j + 1]);
        }
        let mut parts = Vec::new();
        for (j, (b, e)) in factors.iter().enumerate() {
            if self.exhausted {
                break;
            }
            let Some(db) = self.nonzero_diff(*b, i) else {
                continue;
            };
            let inner = self.make_mul(c * e, vec![(*b, e - &Rational::one())]);
            parts.push(self.product(&[inner, db, prefix[j], suffix[j]]));
        }
        self.sum(&parts)
    }

    fn func_derivative(&mut self, f: Func, a: Id) -> Id {
        let one = self.int(1);
        let two = Rational::int(2);
        let a2 = self.pow_rational(a, &two).unwrap_or(one);
        match f {
            Func::Sin => self.func(Func::Cos, a),
            Func::Cos => {
                let s = self.func(Func::Sin, a);
                self.neg(s)
            }
            Func::Tan => {
                let t = self.func(Func::Tan, a);
                let t2 = self.pow_rational(t, &two).unwrap_or(one);
                self.add(one, t2)
            }
            Func::Asin | Func::Acos => {
                let m = self.sub(one, a2);
                let r = self.pow_rational(m, &Rational::new(-1, 2)).unwrap_or(one);
                if f == Func::Asin {
                    r
                } else {
                    self.neg(r)
                }
            }
            Func::Atan => {
                let s = self.add(one, a2);
                self.pow_rational(s, &Rational::int(-1)).unwrap_or(one)
            }
            Func::Exp => self.func(Func::Exp, a),
            Func::Ln => self.pow_rational(a, &Rational::int(-1)).unwrap_or(one),
            Func::Signum => self.int(0),
            Func::Abs => {
                // d|a|/da = a / |a| (undefined at 0)
                let abs = self.func(Func::Abs, a);
                let inv = self.pow_rational(abs, &Rational::int(-1)).unwrap_or(one);
                self.mul(a, inv)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::expr::Pool;
    use crate::parse::parse_expr;

    #[test]
    fn superquadric_powers_differentiate_through_signum_and_abs() {
        // f = signum(x) |x|^1.5 (a superquadric's coordinate): f' = 1.5 |x|^0.5 on both sides
        let mut p = Pool::new();
        let f = parse_expr(&mut p, "signum(x) * abs(x).powf(1.5)", &["x".into()], &[]).unwrap();
        let df = p.diff(f, 0);
        for x in [-0.7, -0.2, 0.3, 0.9] {
            let want = 1.5 * f64::abs(x).sqrt();
            assert!((p.eval(df, &[x], &[]) - want).abs() < 1e-14, "{x}");
            assert!((p.eval(f, &[x], &[]) - x.signum() * f64::abs(x).powf(1.5)).abs() < 1e-15);
        }
        // a constant's sign folds exactly
        let c = parse_expr(&mut p, "signum(-2.5)", &[], &[]).unwrap();
        assert_eq!(p.eval(c, &[], &[]), -1.0);
    }
}
