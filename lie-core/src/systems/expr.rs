//! Symbolic expressions: a hash-consed DAG stored as a flat node list (children always point to
//! earlier entries), kept in a canonical form as it is built.
//!
//! Canonical form: sums are `c₀ + Σ cᵢ tᵢ` and products `c · Π bᵢ^{eᵢ}` with children sorted,
//! like terms and like factors collected, exact rational constants folded, and the trivial
//! identities (`x + 0`, `x · 1`, `x · 0`, `x^0`, `x^1`) applied. Differentiation is exact and
//! memoised; numeric evaluation goes through a compiled [`crate::tape::Tape`].
//!
//! ```
//! use lie_core::expr::Pool;
//! let mut p = Pool::new();
//! let (x, y) = (p.state(0), p.state(1));
//! let xy = p.mul(x, y);
//! let e = p.add(xy, xy);          // 2 x y
//! assert_eq!(p.display(e, &["x", "y"]), "2 * x * y");
//! let d = p.diff(e, 0);           // ∂/∂x
//! assert_eq!(p.display(d, &["x", "y"]), "2 * y");
//! ```

use crate::rational::Rational;
use std::collections::{BTreeMap, HashMap};

mod diff;
mod walk;

/// A node of one [`Pool`]: its index there and the pool's tag, so that an id of one pool
/// cannot silently index another (using it with a different pool is a programming error and
/// panics). A clone of a pool shares its tag: every id of the original is valid in it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id {
    pool: u32,
    index: u32,
}

impl Id {
    /// The node's index in its pool (ids are dense: `0..pool.len()`).
    pub fn index(self) -> usize {
        self.index as usize
    }
}

/// Tags of new pools.
static NEXT_POOL: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(1);

/// Elementary functions of one argument.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Func {
    /// sin
    Sin,
    /// cos
    Cos,
    /// tan
    Tan,
    /// asin
    Asin,
    /// acos
    Acos,
    /// atan
    Atan,
    /// exp
    Exp,
    /// natural logarithm
    Ln,
    /// absolute value
    Abs,
    /// sign, as Rust's `f64::signum`: −1 below zero, +1 from zero up (superquadrics:
    /// `signum(cos(u)) * abs(cos(u)).powf(e)`); its derivative is zero (almost everywhere)
    Signum,
}

impl Func {
    /// Rust method name.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Atan => "atan",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Abs => "abs",
            Func::Signum => "signum",
        }
    }
    /// From a Rust method name.
    pub fn from_name(s: &str) -> Option<Func> {
        Some(match s {
            "sin" => Func::Sin,
            "cos" => Func::Cos,
            "tan" => Func::Tan,
            "asin" => Func::Asin,
            "acos" => Func::Acos,
            "atan" => Func::Atan,
            "exp" => Func::Exp,
            "ln" => Func::Ln,
            "abs" => Func::Abs,
            "signum" => Func::Signum,
            _ => return None,
        })
    }
    /// Evaluate (`sin` and `cos` by [`crate::trig`], the generated code's own, so the tape and
    /// generated code give the same bits).
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Func::Sin => crate::trig::sin(x),
            Func::Cos => crate::trig::cos(x),
            Func::Tan => x.tan(),
            Func::Asin => x.asin(),
            Func::Acos => x.acos(),
            Func::Atan => x.atan(),
            Func::Exp => x.exp(),
            Func::Ln => x.ln(),
            Func::Abs => x.abs(),
            Func::Signum => x.signum(),
        }
    }
}

/// One node.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// An exact rational constant.
    Num(Rational),
    /// State variable `x_i`.
    State(u32),
    /// Parameter `p_j`.
    Param(u32),
    /// π
    Pi,
    /// e
    E,
    /// `c₀ + Σ cᵢ tᵢ` (terms sorted by id, at least two parts in all).
    Add(Rational, Vec<(Id, Rational)>),
    /// `c · Π bᵢ^{eᵢ}` (factors sorted by id, exponents nonzero).
    Mul(Rational, Vec<(Id, Rational)>),
    /// `x^y` for a non-constant exponent (`powf`).
    Powf(Id, Id),
    /// `f(x)`.
    Func(Func, Id),
    /// `atan2(y, x)`.
    Atan2(Id, Id),
}

/// The most bits an exact constant of an expression may have; a larger one exhausts the pool
/// like the node budget does (exact arithmetic on such numbers makes every later step slow).
pub const MAX_CONSTANT_BITS: u64 = 4096;

/// The default budget of a [`Pool`]: total size of its nodes (one per node plus one per term
/// or factor of sums and products), about 1 GB of memory at the limit. Overridden by the
/// `STRATA_NODE_BUDGET` environment variable or [`Pool::set_budget`].
pub const DEFAULT_NODE_BUDGET: usize = 8_000_000;

/// The node list and its hash-consing index.
///
/// Symbolic work is bounded: once the nodes' total size would pass the pool's budget the pool
/// is *exhausted* — it stops growing, every new node is answered with a placeholder, and the
/// caller that started the work (bracket fields, Jacobians, pull-backs, code generation) turns
/// [`Pool::exhausted`] into an error that names what it was computing. Results computed after
/// exhaustion are never used.
#[derive(Clone, Debug)]
pub struct Pool {
    tag: u32,
    nodes: Vec<Node>,
    index: HashMap<Node, Id>,
    diff_memo: HashMap<(Id, u32), Id>,
    /// Whether a node depends on a state, memoised for [`Pool::diff`] (a walk per node would
    /// cost exponential time on a deeply shared expression such as a long kinematic chain).
    dep_memo: HashMap<(Id, u32), bool>,
    weight: usize,
    budget: usize,
    exhausted: bool,
}

impl Default for Pool {
    fn default() -> Self {
        let budget = std::env::var("STRATA_NODE_BUDGET")
            .ok()
            .and_then(|v| v.trim().parse().ok())
            .unwrap_or(DEFAULT_NODE_BUDGET);
        Pool {
            tag: NEXT_POOL.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            nodes: Vec::new(),
            index: HashMap::default(),
            diff_memo: HashMap::default(),
            dep_memo: HashMap::default(),
            weight: 0,
            budget,
            exhausted: false,
        }
    }
}

impl Pool {
    /// An empty pool.
    pub fn new() -> Self {
        Self::default()
    }

    /// Set the budget (see [`DEFAULT_NODE_BUDGET`]).
    pub fn set_budget(&mut self, budget: usize) {
        self.budget = budget;
    }

    /// The budget.
    pub fn budget(&self) -> usize {
        self.budget
    }

    /// Whether the budget ran out: every result since is a placeholder.
    pub fn exhausted(&self) -> bool {
        self.exhausted
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }
    /// Whether empty.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }
    /// The node of an id.
    pub fn node(&self, id: Id) -> &Node {
        assert_eq!(id.pool, self.tag, "an expression id of another pool");
        &self.nodes[id.index()]
    }

    /// The id of the node at `index` (`index < len()`).
    pub fn id_at(&self, index: usize) -> Id {
        assert!(index < self.nodes.len(), "node index {index} out of range");
        Id {
            pool: self.tag,
            index: index as u32,
        }
    }

    /// Every id, in creation order (children before parents).
    pub fn ids(&self) -> impl Iterator<Item = Id> + '_ {
        (0..self.nodes.len() as u32).map(|index| Id {
            pool: self.tag,
            index,
        })
    }

    /// The placeholder an exhausted pool answers with (the pool's first node).
    fn placeholder(&self) -> Id {
        Id {
            pool: self.tag,
            index: 0,
        }
    }

    fn intern(&mut self, n: Node) -> Id {
        if let Some(&id) = self.index.get(&n) {
            return id;
        }
        let w = 1 + match &n {
            Node::Add(_, t) | Node::Mul(_, t) => t.len(),
            _ => 0,
        };
        let huge = match &n {
            Node::Num(c) => c.big_bits() > MAX_CONSTANT_BITS,
            Node::Add(c, t) | Node::Mul(c, t) => {
                c.big_bits() > MAX_CONSTANT_BITS
                    || t.iter().any(|(_, k)| k.big_bits() > MAX_CONSTANT_BITS)
            }
            _ => false,
        };
        if self.exhausted || huge || (self.weight + w > self.budget && !self.nodes.is_empty()) {
            self.exhausted = true;
            return self.placeholder();
        }
        self.weight += w;
        let id = Id {
            pool: self.tag,
            index: self.nodes.len() as u32,
        };
        self.nodes.push(n.clone());
        self.index.insert(n, id);
        id
    }

    /// A rational constant.
    pub fn num(&mut self, r: Rational) -> Id {
        self.intern(Node::Num(r))
    }
    /// An integer constant.
    pub fn int(&mut self, n: i64) -> Id {
        self.num(Rational::int(n))
    }
    /// State `x_i`.
    pub fn state(&mut self, i: u32) -> Id {
        self.intern(Node::State(i))
    }
    /// Parameter `p_j`.
    pub fn param(&mut self, j: u32) -> Id {
        self.intern(Node::Param(j))
    }
    /// π.
    pub fn pi(&mut self) -> Id {
        self.intern(Node::Pi)
    }
    /// e.
    pub fn e(&mut self) -> Id {
        self.intern(Node::E)
    }

    /// The exact constant value of a node, if it is one.
    pub fn as_num(&self, id: Id) -> Option<&Rational> {
        match self.node(id) {
            Node::Num(r) => Some(r),
            _ => None,
        }
    }

    /// `(term, coefficient)` view used by sums.
    fn as_term(&mut self, id: Id) -> (Option<Id>, Rational) {
        match self.node(id).clone() {
            Node::Num(r) => (None, r),
            Node::Mul(c, f) if !c.is_one() => {
                let t = self.make_mul(Rational::one(), f);
                (Some(t), c)
            }
            _ => (Some(id), Rational::one()),
        }
    }

    fn make_add(&mut self, c: Rational, terms: BTreeMap<Id, Rational>) -> Id {
        let terms: Vec<(Id, Rational)> = terms.into_iter().filter(|(_, k)| !k.is_zero()).collect();
        match (terms.len(), c.is_zero()) {
            (0, _) => self.num(c),
            (1, true) => {
                let (t, k) = terms[0].clone();
                self.scale(t, &k)
            }
            _ => self.intern(Node::Add(c, terms)),
        }
    }

    /// `c · t` without re-collecting.
    fn scale(&mut self, t: Id, k: &Rational) -> Id {
        if k.is_zero() {
            return self.int(0);
        }
        if k.is_one() {
            return t;
        }
        let (c, f) = self.as_factors(t);
        self.make_mul(&c * k, f)
    }

    /// `a + b`.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        self.sum(&[a, b])
    }

    /// `Σ xs`.
    pub fn sum(&mut self, xs: &[Id]) -> Id {
        let mut c = Rational::zero();
        let mut terms: BTreeMap<Id, Rational> = BTreeMap::new();
        for &x in xs {
            let (t, k) = self.as_term(x);
            let parts: Vec<(Option<Id>, Rational)> = match t.map(|t| self.node(t).clone()) {
                // a (scaled) sum is flattened into this one
                Some(Node::Add(c0, ts)) => std::iter::once((None, &c0 * &k))
                    .chain(ts.into_iter().map(|(t, kt)| (Some(t), &kt * &k)))
                    .collect(),
                _ => vec![(t, k)],
            };
            for (t, k) in parts {
                match t {
                    None => c += &k,
                    Some(t) => *terms.entry(t).or_default() += &k,
                }
            }
        }
        self.make_add(c, terms)
    }

    /// `-a`.
    pub fn neg(&mut self, a: Id) -> Id {
        self.scale_expr(a, &Rational::int(-1))
    }

    /// `k · a`.
    pub fn scale_expr(&mut self, a: Id, k: &Rational) -> Id {
        let kk = self.num(k.clone());
        self.mul(kk, a)
    }

    /// `a - b`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        let nb = self.neg(b);
        self.add(a, nb)
    }

    /// `(coefficient, factors)` view used by products.
    fn as_factors(&mut self, id: Id) -> (Rational, Vec<(Id, Rational)>) {
        match self.node(id).clone() {
            Node::Num(r) => (r, vec![]),
            Node::Mul(c, f) => (c, f),
            _ => (Rational::one(), vec![(id, Rational::one())]),
        }
    }

    fn make_mul(&mut self, c: Rational, factors: Vec<(Id, Rational)>) -> Id {
        if c.is_zero() {
            return self.int(0);
        }
        let mut map: BTreeMap<Id, Rational> = BTreeMap::new();
        for (b, e) in factors {
            *map.entry(b).or_default() += &e;
        }
        let f: Vec<(Id, Rational)> = map.into_iter().filter(|(_, e)| !e.is_zero()).collect();
        // a constant times a sum distributes: c (a + b) = c a + c b
        if f.len() == 1 && f[0].1.is_one() && !c.is_one() {
            if let Node::Add(c0, ts) = self.node(f[0].0).clone() {
                let terms = ts.into_iter().map(|(t, k)| (t, &k * &c)).collect();
                return self.make_add(&c0 * &c, terms);
            }
        }
        match (f.len(), c.is_one()) {
            (0, _) => self.num(c),
            (1, true) if f[0].1.is_one() => f[0].0,
            _ => self.intern(Node::Mul(c, f)),
        }
    }

    /// `a · b`.
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        self.product(&[a, b])
    }

    /// `Π xs`.
    pub fn product(&mut self, xs: &[Id]) -> Id {
        let mut c = Rational::one();
        let mut f = Vec::new();
        for &x in xs {
            let (cx, fx) = self.as_factors(x);
            c = &c * &cx;
            f.extend(fx);
        }
        self.make_mul(c, f)
    }

    /// `a / b`; `None` when `b` is the constant 0.
    pub fn div(&mut self, a: Id, b: Id) -> Option<Id> {
        if self.as_num(b).is_some_and(|r| r.is_zero()) {
            return None;
        }
        let inv = self.pow_rational(b, &Rational::int(-1))?;
        Some(self.mul(a, inv))
    }

    /// `a^r` for a rational exponent (`powi` for integers, `sqrt` for 1/2). `None` for `0^r`
    /// with `r ≤ 0`.
    pub fn pow_rational(&mut self, a: Id, r: &Rational) -> Option<Id> {
        if r.is_zero() {
            return Some(self.int(1));
        }
        if r.is_one() {
            return Some(a);
        }
        if let Some(c) = self.as_num(a).cloned() {
            if c.is_zero() {
                return (r.signum() > 0).then(|| self.int(0));
            }
            if r.is_integer() {
                let n = i32::try_from(r.numer()).ok()?;
                return Some(self.num(c.pow(n)?));
            }
            // an irrational constant power stays symbolic, with the constant as base
            return Some(self.intern(Node::Mul(Rational::one(), vec![(a, r.clone())])));
        }
        let (c, f) = self.as_factors(a);
        if r.is_integer() {
            let n = i32::try_from(r.numer()).ok()?;
            let f = f.into_iter().map(|(b, e)| (b, &e * r)).collect();
            return Some(self.make_mul(c.pow(n)?, f));
        }
        // non-integer powers distribute only over a positive-free single factor with
        // exponent 1 (x^(1/2)); anything else keeps the whole expression as the base
        if c.is_one() && f.len() == 1 && f[0].1.is_one() {
            return Some(self.make_mul(Rational::one(), vec![(f[0].0, r.clone())]));
        }
        Some(self.intern(Node::Mul(Rational::one(), vec![(a, r.clone())])))
    }

    /// `a^b` (`powf`); folds to [`Self::pow_rational`] when `b` is a constant.
    pub fn powf(&mut self, a: Id, b: Id) -> Option<Id> {
        match self.as_num(b).cloned() {
            Some(r) => self.pow_rational(a, &r),
            None => Some(self.intern(Node::Powf(a, b))),
        }
    }

    /// `f(a)` with exact folding at the obvious points.
    pub fn func(&mut self, f: Func, a: Id) -> Id {
        if let Some(c) = self.as_num(a) {
            let folded = match (f, c.is_zero(), c.is_one()) {
                (Func::Sin | Func::Tan | Func::Asin | Func::Atan, true, _) => Some(0),
                (Func::Cos | Func::Exp, true, _) => Some(1),
                (Func::Ln, _, true) => Some(0),
                _ => None,
            };
            if let Some(v) = folded {
                return self.int(v);
            }
            if f == Func::Abs {
                let v = c.abs();
                return self.num(v);
            }
            if f == Func::Signum {
                return self.int(if c.signum() < 0 { -1 } else { 1 });
            }
        }
        if f == Func::Exp && matches!(self.node(a), Node::Func(Func::Ln, _)) {
            if let Node::Func(_, x) = *self.node(a) {
                return x;
            }
        }
        self.intern(Node::Func(f, a))
    }

    /// `atan2(y, x)`.
    pub fn atan2(&mut self, y: Id, x: Id) -> Id {
        self.intern(Node::Atan2(y, x))
    }
}

pub use walk::pow_f64;

#[cfg(test)]
mod tests;
