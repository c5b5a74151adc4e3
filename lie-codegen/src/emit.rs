//! Printing expression DAGs as Rust: one SSA temporary per shared node (the pool is
//! hash-consed, so common subexpressions across all outputs of a function are computed once),
//! typed `f64` literals, and operation counts. Sines and cosines are computed together, the
//! arguments known at one point of the body in one vector call (`waves`).

use lie_core::expr::{Id, Node, Pool};
use lie_core::Rational;
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};
use std::collections::HashMap;

mod waves;

/// Operation counts of one emitted function (after CSE).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Calls: powi, sqrt, powf, tan, … — a sine and a cosine of one argument together count
    /// as one call (one `lie_core::trig::sin_cos`).
    pub call: usize,
}

impl OpCount {
    /// Total.
    pub fn total(&self) -> usize {
        self.add + self.mul + self.div + self.call
    }
}

impl std::fmt::Display for OpCount {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} ops: {} add, {} mul, {} div, {} call",
            self.total(),
            self.add,
            self.mul,
            self.div,
            self.call
        )
    }
}

fn lit(x: f64) -> TokenStream {
    let l = Literal::f64_suffixed(x.abs());
    if x < 0.0 {
        quote!((-#l))
    } else {
        quote!(#l)
    }
}

fn rat(r: &Rational) -> f64 {
    r.to_f64()
}

/// The body of a function computing `outputs` into `out[0..]`, and its op counts.
pub fn function_body(pool: &Pool, outputs: &[Id]) -> (TokenStream, OpCount) {
    body(pool, outputs, None)
}

/// The body of a kernel computing `outputs` at `lanes` states at once, from
/// `x: [[f64; n]; lanes]` into `out: &mut [[f64; outputs.len()]; lanes]`, and its op counts
/// (per state). Every temporary is an array over the lanes and every operation runs lane by
/// lane — the same IEEE operations as [`function_body`]'s, so the same bits — which the
/// compiler turns into vector instructions; sines and cosines too (`lie_core::trig`), the
/// other calls (`tan`, `powf`, …) stay one per lane.
pub fn lanes_body(pool: &Pool, outputs: &[Id], lanes: usize) -> (TokenStream, OpCount) {
    body(pool, outputs, Some(lanes))
}

fn body(pool: &Pool, outputs: &[Id], lanes: Option<usize>) -> (TokenStream, OpCount) {
    let needed = pool.reachable(outputs);
    let mut names: HashMap<Id, TokenStream> = HashMap::new();
    let mut body = TokenStream::new();
    let mut ops = OpCount::default();
    let mut temp = 0usize;
    for j in reciprocal_params(pool, &needed) {
        let (r, jl) = (
            format_ident!("r{}", j),
            Literal::usize_unsuffixed(j as usize),
        );
        ops.div += 1;
        body.extend(quote!(let #r: f64 = 1.0 / p[#jl];));
    }
    for id in pool.ids().filter(|id| needed[id.index()]) {
        if let Some(l) = leaf(pool.node(id), lanes.is_some()) {
            names.insert(id, l);
        }
    }
    for level in waves::levels(pool, &needed) {
        ops.call += level.wave.len();
        waves::emit_wave(&level.wave, lanes, &mut names, &mut body, &mut temp);
        for id in level.inner {
            let expr = node_expr(pool, id, &names, &mut ops);
            let t = format_ident!("t{}", temp);
            temp += 1;
            match lanes {
                None => {
                    body.extend(quote!(let #t: f64 = #expr;));
                    names.insert(id, quote!(#t));
                }
                Some(k) => {
                    let k = Literal::usize_unsuffixed(k);
                    body.extend(quote!(let #t: [f64; #k] = ::core::array::from_fn(|l| #expr);));
                    names.insert(id, quote!(#t[l]));
                }
            }
        }
    }
    match lanes {
        None => store_outputs(pool, outputs, &names, &mut body),
        Some(k) => {
            let mut stores = TokenStream::new();
            store_outputs(pool, outputs, &names, &mut stores);
            let k = Literal::usize_unsuffixed(k);
            body.extend(quote! {
                for l in 0..#k {
                    let out = &mut out[l];
                    #stores
                }
            });
        }
    }
    (body, ops)
}

/// The parameters some needed product divides by (an integer power): a division by a
/// parameter power becomes a product with its reciprocal, computed once per call — divisions
/// cost several multiplications, and parameters divide everywhere (hitch lengths, link
/// lengths).
fn reciprocal_params(pool: &Pool, needed: &[bool]) -> Vec<u32> {
    let mut recip: Vec<u32> = pool
        .ids()
        .filter(|id| needed[id.index()])
        .filter_map(|id| match pool.node(id) {
            Node::Mul(_, factors) => Some(factors.clone()),
            _ => None,
        })
        .flatten()
        .filter(|(b, e)| {
            e.signum() < 0 && e.is_integer() && matches!(pool.node(*b), Node::Param(_))
        })
        .filter_map(|(b, _)| match pool.node(b) {
            Node::Param(j) => Some(*j),
            _ => None,
        })
        .collect();
    recip.sort_unstable();
    recip.dedup();
    recip
}

/// A leaf's tokens (constants, states — lane `l`'s in a lanes body —, parameters, π, e);
/// `None` for an inner node.
fn leaf(node: &Node, lanes: bool) -> Option<TokenStream> {
    match node {
        Node::Num(c) => Some(lit(rat(c))),
        Node::State(i) => {
            let i = Literal::usize_unsuffixed(*i as usize);
            Some(if lanes {
                quote!(x[l][#i])
            } else {
                quote!(x[#i])
            })
        }
        Node::Param(j) => {
            let j = Literal::usize_unsuffixed(*j as usize);
            Some(quote!(p[#j]))
        }
        Node::Pi => Some(quote!(::core::f64::consts::PI)),
        Node::E => Some(quote!(::core::f64::consts::E)),
        _ => None,
    }
}

/// An inner node's expression over the names of its children, its operations counted.
fn node_expr(
    pool: &Pool,
    id: Id,
    names: &HashMap<Id, TokenStream>,
    ops: &mut OpCount,
) -> TokenStream {
    let r = |x: &Id| names[x].clone();
    match pool.node(id) {
        Node::Add(c, terms) => sum_expr(c, terms, names, ops),
        Node::Mul(c, factors) => product_expr(pool, c, factors, names, ops),
        Node::Powf(a, b) => {
            ops.call += 1;
            let (a, b) = (r(a), r(b));
            quote!(#a.powf(#b))
        }
        Node::Func(f, a) => {
            ops.call += 1;
            let a = r(a);
            let m = Ident::new(f.name(), Span::call_site());
            quote!(#a.#m())
        }
        Node::Atan2(y, x) => {
            ops.call += 1;
            let (y, x) = (r(y), r(x));
            quote!(#y.atan2(#x))
        }
        _ => unreachable!("leaves are named, not emitted"),
    }
}

/// `c₀ + Σ cᵢ tᵢ` with the signs folded into `+`/`−`.
fn sum_expr(
    c: &Rational,
    terms: &[(Id, Rational)],
    names: &HashMap<Id, TokenStream>,
    ops: &mut OpCount,
) -> TokenStream {
    let mut parts: Vec<(bool, TokenStream)> = Vec::new();
    for (t, k) in terms {
        let v = names[t].clone();
        let (neg, a) = (k.signum() < 0, k.abs());
        if a.is_one() {
            parts.push((neg, v));
        } else {
            let kl = lit(rat(&a));
            ops.mul += 1;
            parts.push((neg, quote!(#kl * #v)));
        }
    }
    if !c.is_zero() {
        parts.push((c.signum() < 0, lit(rat(&c.abs()))));
    }
    ops.add += parts.len() - 1;
    let (first_neg, first) = parts[0].clone();
    let mut e = if first_neg { quote!(-#first) } else { first };
    for (neg, p) in parts.into_iter().skip(1) {
        e = if neg {
            quote!(#e - #p)
        } else {
            quote!(#e + #p)
        };
    }
    e
}

/// `c · Π bᵢ^{eᵢ}` as a numerator over one denominator (a parameter's negative integer power
/// through its reciprocal).
fn product_expr(
    pool: &Pool,
    c: &Rational,
    factors: &[(Id, Rational)],
    names: &HashMap<Id, TokenStream>,
    ops: &mut OpCount,
) -> TokenStream {
    let mut num: Vec<TokenStream> = Vec::new();
    let mut den: Vec<TokenStream> = Vec::new();
    for (b, e) in factors {
        let reciprocal = match pool.node(*b) {
            Node::Param(j) if e.signum() < 0 && e.is_integer() => Some(*j),
            _ => None,
        };
        let v = match reciprocal {
            Some(j) => {
                let r = format_ident!("r{}", j);
                quote!(#r)
            }
            None => names[b].clone(),
        };
        let (list, e) = if reciprocal.is_some() {
            (&mut num, e.abs())
        } else if e.signum() < 0 {
            (&mut den, e.abs())
        } else {
            (&mut num, e.clone())
        };
        list.push(power(v, &e, ops));
    }
    let neg = c.signum() < 0;
    let a = c.abs();
    if !a.is_one() || num.is_empty() {
        num.insert(0, lit(rat(&a)));
    }
    ops.mul += num.len() - 1;
    let mut e = num[0].clone();
    for t in &num[1..] {
        e = quote!(#e * #t);
    }
    if !den.is_empty() {
        ops.div += 1;
        ops.mul += den.len() - 1;
        let mut d = den[0].clone();
        for t in &den[1..] {
            d = quote!(#d * #t);
        }
        e = if den.len() > 1 {
            quote!(#e / (#d))
        } else {
            quote!(#e / #d)
        };
    }
    if neg {
        quote!(-(#e))
    } else {
        e
    }
}

/// `v^e` for a positive exponent: `v`, `sqrt`, `powi` or `powf`.
fn power(v: TokenStream, e: &Rational, ops: &mut OpCount) -> TokenStream {
    if e.is_one() {
        v
    } else if *e == Rational::new(1, 2) {
        ops.call += 1;
        quote!(#v.sqrt())
    } else if e.is_integer() {
        ops.call += 1;
        let n = Literal::i32_unsuffixed(e.to_f64() as i32);
        quote!(#v.powi(#n))
    } else {
        ops.call += 1;
        let l = lit(rat(e));
        quote!(#v.powf(#l))
    }
}

/// The stores to `out`: sparse outputs (most entries of a hand's field matrix are 0) get one
/// vectorised fill, then only the nonzero entries.
fn store_outputs(
    pool: &Pool,
    outputs: &[Id],
    names: &HashMap<Id, TokenStream>,
    body: &mut TokenStream,
) {
    let is_zero = |o: &Id| matches!(pool.node(*o), Node::Num(c) if c.signum() == 0);
    let zeros = outputs.iter().filter(|o| is_zero(o)).count();
    let fill = zeros >= 16 && 4 * zeros >= outputs.len();
    if fill {
        let len = Literal::usize_unsuffixed(outputs.len());
        body.extend(quote!(out[..#len].fill(0.0);));
    }
    for (i, o) in outputs.iter().enumerate() {
        if fill && is_zero(o) {
            continue;
        }
        let v = match pool.node(*o) {
            Node::Num(c) if c.signum() < 0 => {
                let l = Literal::f64_suffixed(rat(&c.abs()));
                quote!(-#l)
            }
            _ => names[o].clone(),
        };
        let i = Literal::usize_unsuffixed(i);
        body.extend(quote!(out[#i] = #v;));
    }
}
