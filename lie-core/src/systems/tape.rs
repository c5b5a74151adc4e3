//! A compiled evaluator for expressions: the nodes that a set of outputs needs, in topological
//! order, as a flat list of slot operations — no tree walking per call. This is the
//! interpreted path that generated code is measured against.
//!
//! ```
//! use lie_core::expr::{Func, Pool};
//! use lie_core::tape::Tape;
//! let mut p = Pool::new();
//! let th = p.state(2);
//! let (c, s) = (p.func(Func::Cos, th), p.func(Func::Sin, th));
//! let tape = Tape::compile(&p, &[c, s]);
//! let mut out = [0.0; 2];
//! tape.eval(&[0.0, 0.0, 0.0], &[], &mut out);
//! assert_eq!(out, [1.0, 0.0]);
//! ```

use crate::expr::{Func, Id, Node, Pool};
use std::collections::HashMap;

#[derive(Clone, Debug)]
enum Op {
    Const(f64),
    State(usize),
    Param(usize),
    /// terms `(slot, |k|, negative)`, then the constant: evaluated left to right
    Add(Vec<(usize, f64, bool)>, f64),
    /// `±(c · Π num) / Π den`, the same association as the generated code
    Mul {
        neg: bool,
        c: Option<f64>,
        num: Vec<(usize, Pow)>,
        den: Vec<(usize, Pow)>,
    },
    Powf(usize, usize),
    Func(Func, usize),
    /// The sine and cosine of one argument, by one `trig::sin_cos`: the value of slot `sin` and
    /// of slot `cos`, one of which is this op's own; the other is [`Op::Filled`].
    SinCos {
        arg: usize,
        sin: usize,
        cos: usize,
    },
    /// A value an earlier op wrote (the second of a [`Op::SinCos`] pair).
    Filled,
    Atan2(usize, usize),
}

#[derive(Clone, Copy, Debug)]
enum Pow {
    Int(i32),
    Sqrt,
    Real(f64),
}

fn c_is_negative(pool: &Pool, id: Id) -> bool {
    matches!(pool.node(id), Node::Mul(c, _) if c.signum() < 0)
}

/// The arguments whose sine and cosine are both needed: their slots (`sin`, `cos`, in the
/// order [`Tape::compile`] assigns them, one per needed node) and the node of the pair that comes
/// first, which computes both ([`crate::trig::sin_cos`], the bits of each alone).
fn sin_cos_pairs(pool: &Pool, needed: &[bool]) -> HashMap<Id, (usize, usize, Id)> {
    let mut found: HashMap<Id, [Option<(Id, usize)>; 2]> = HashMap::new();
    let ids = pool.ids().filter(|id| needed[id.index()]);
    for (slot, id) in ids.enumerate() {
        if let Node::Func(f @ (Func::Sin | Func::Cos), a) = pool.node(id) {
            found.entry(*a).or_default()[usize::from(*f == Func::Cos)] = Some((id, slot));
        }
    }
    found
        .into_iter()
        .filter_map(|(a, pair)| match pair {
            [Some((si, ss)), Some((ci, cs))] => Some((a, (ss, cs, si.min(ci)))),
            _ => None,
        })
        .collect()
}

/// Compiled straight-line program for a list of outputs.
#[derive(Clone, Debug)]
pub struct Tape {
    ops: Vec<Op>,
    outputs: Vec<usize>,
}

impl Tape {
    /// Compile the nodes reachable from `outputs`.
    pub fn compile(pool: &Pool, outputs: &[Id]) -> Tape {
        let needed = pool.reachable(outputs);
        let pairs = sin_cos_pairs(pool, &needed);
        let mut slot: HashMap<Id, usize> = HashMap::new();
        let mut ops = Vec::new();
        for id in pool.ids() {
            if !needed[id.index()] {
                continue;
            }
            let s = |x: &Id| slot[x];
            let op = match pool.node(id) {
                Node::Num(r) => Op::Const(r.to_f64()),
                Node::State(i) => Op::State(*i as usize),
                Node::Param(j) => Op::Param(*j as usize),
                Node::Pi => Op::Const(std::f64::consts::PI),
                Node::E => Op::Const(std::f64::consts::E),
                Node::Add(c, t) => Op::Add(
                    t.iter()
                        .map(|(x, k)| (s(x), k.abs().to_f64(), k.signum() < 0))
                        .collect(),
                    c.to_f64(),
                ),
                Node::Mul(c, f) => {
                    let pow = |e: &crate::Rational| {
                        if e.is_integer() {
                            i32::try_from(e.numer())
                                .map(Pow::Int)
                                .unwrap_or(Pow::Real(e.to_f64()))
                        } else if *e == crate::Rational::new(1, 2) {
                            Pow::Sqrt
                        } else {
                            Pow::Real(e.to_f64())
                        }
                    };
                    let num: Vec<(usize, Pow)> = f
                        .iter()
                        .filter(|(_, e)| e.signum() > 0)
                        .map(|(x, e)| (s(x), pow(e)))
                        .collect();
                    let den: Vec<(usize, Pow)> = f
                        .iter()
                        .filter(|(_, e)| e.signum() < 0)
                        .map(|(x, e)| (s(x), pow(&e.abs())))
                        .collect();
                    let a = c.abs();
                    let c = (!a.is_one() || num.is_empty()).then(|| a.to_f64());
                    Op::Mul {
                        neg: c_is_negative(pool, id),
                        c,
                        num,
                        den,
                    }
                }
                Node::Powf(a, b) => Op::Powf(s(a), s(b)),
                Node::Func(f, a) => match pairs.get(a) {
                    Some(&(sin, cos, first)) if first == id => Op::SinCos {
                        arg: s(a),
                        sin,
                        cos,
                    },
                    Some(_) if matches!(f, Func::Sin | Func::Cos) => Op::Filled,
                    _ => Op::Func(*f, s(a)),
                },
                Node::Atan2(y, x) => Op::Atan2(s(y), s(x)),
            };
            slot.insert(id, ops.len());
            ops.push(op);
        }
        let outputs = outputs.iter().map(|o| slot[o]).collect();
        Tape { ops, outputs }
    }

    /// Number of operations.
    pub fn len(&self) -> usize {
        self.ops.len()
    }
    /// Whether there are no operations.
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }
    /// Number of outputs.
    pub fn outputs(&self) -> usize {
        self.outputs.len()
    }

    /// Evaluate at state `x` with parameters `p` into `out` (one value per output).
    pub fn eval(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        thread_local! {
            static SCRATCH: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
        }
        SCRATCH.with(|s| match s.try_borrow_mut() {
            Ok(mut v) => {
                if v.len() < self.ops.len() {
                    v.resize(self.ops.len(), 0.0);
                }
                self.eval_with(x, p, &mut v, out)
            }
            // re-entrant use (never in this crate): fall back to a fresh buffer
            Err(_) => self.eval_with(x, p, &mut vec![0.0; self.ops.len()], out),
        })
    }

    /// [`Self::eval`] with a caller-provided scratch buffer of length [`Self::len`].
    pub fn eval_with(&self, x: &[f64], p: &[f64], v: &mut [f64], out: &mut [f64]) {
        for (i, op) in self.ops.iter().enumerate() {
            v[i] = match op {
                Op::Const(c) => *c,
                Op::State(j) => x[*j],
                Op::Param(j) => p[*j],
                Op::Add(t, c) => {
                    let term =
                        |&(s, k, _): &(usize, f64, bool)| if k == 1.0 { v[s] } else { k * v[s] };
                    let mut acc = if t[0].2 { -term(&t[0]) } else { term(&t[0]) };
                    for x in &t[1..] {
                        acc = if x.2 { acc - term(x) } else { acc + term(x) };
                    }
                    if *c < 0.0 {
                        acc - c.abs()
                    } else if *c > 0.0 {
                        acc + c
                    } else {
                        acc
                    }
                }
                Op::Mul { neg, c, num, den } => {
                    let powv = |&(s, e): &(usize, Pow)| match e {
                        Pow::Int(1) => v[s],
                        Pow::Int(n) => v[s].powi(n),
                        Pow::Sqrt => v[s].sqrt(),
                        Pow::Real(r) => v[s].powf(r),
                    };
                    let mut it = num.iter();
                    let mut e = match c {
                        Some(c) => *c,
                        None => powv(it.next().expect("a product without constant has a factor")),
                    };
                    for f in it {
                        e *= powv(f);
                    }
                    if let Some((first, rest)) = den.split_first() {
                        let d = rest.iter().fold(powv(first), |acc, f| acc * powv(f));
                        e /= d;
                    }
                    if *neg {
                        -e
                    } else {
                        e
                    }
                }
                Op::Powf(a, b) => v[*a].powf(v[*b]),
                Op::Func(f, a) => f.apply(v[*a]),
                Op::SinCos { arg, sin, cos } => {
                    let (sv, cv) = crate::trig::sin_cos(v[*arg]);
                    if *sin == i {
                        v[*cos] = cv;
                        sv
                    } else {
                        v[*sin] = sv;
                        cv
                    }
                }
                Op::Filled => v[i],
                Op::Atan2(y, x) => v[*y].atan2(v[*x]),
            };
        }
        for (o, &s) in out.iter_mut().zip(&self.outputs) {
            *o = v[s];
        }
    }
}
