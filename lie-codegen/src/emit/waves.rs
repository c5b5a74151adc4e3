//! The sines and cosines of a function body, computed together: a sine and a cosine of one
//! argument are one [`lie_core::trig::sin_cos`], and the arguments whose values are known at
//! the same point of the body (a *wave*) go into one [`lie_core::trig::sin_cos_lanes`] call,
//! four to a vector. Each lane gives the bits of the argument alone, which the tape's
//! interpreter also computes, so grouping changes no bit.
//!
//! A node's *level* is the number of nested sine/cosine calls under it: leaves are at 0, a
//! sine or cosine one above its argument, any other node at its children's highest. The body
//! is emitted level by level: first the level's wave (the sines and cosines whose arguments
//! lie one level below, all emitted by then), then its other nodes in id order (their
//! children come earlier in that order or on lower levels).

use lie_core::expr::{Func, Id, Node, Pool};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};
use std::collections::HashMap;

/// One argument whose sine, cosine or both a body needs.
pub(super) struct TrigArg {
    pub arg: Id,
    pub sin: Option<Id>,
    pub cos: Option<Id>,
}

/// One level of the body: its wave of sines and cosines, then its other inner nodes.
#[derive(Default)]
pub(super) struct Level {
    pub wave: Vec<TrigArg>,
    pub inner: Vec<Id>,
}

/// The levels of the `needed` nodes of `pool` (leaves excluded).
pub(super) fn levels(pool: &Pool, needed: &[bool]) -> Vec<Level> {
    let mut level = vec![0usize; needed.len()];
    let mut levels: Vec<Level> = vec![Level::default()];
    let mut slot: HashMap<Id, (usize, usize)> = HashMap::new();
    for id in pool.ids().filter(|id| needed[id.index()]) {
        let node = pool.node(id);
        let l = match node {
            Node::Func(f @ (Func::Sin | Func::Cos), a) => {
                let l = level[a.index()] + 1;
                if levels.len() <= l {
                    levels.resize_with(l + 1, Level::default);
                }
                let (lv, k) = *slot.entry(*a).or_insert_with(|| {
                    levels[l].wave.push(TrigArg {
                        arg: *a,
                        sin: None,
                        cos: None,
                    });
                    (l, levels[l].wave.len() - 1)
                });
                let t = &mut levels[lv].wave[k];
                *(if *f == Func::Sin {
                    &mut t.sin
                } else {
                    &mut t.cos
                }) = Some(id);
                l
            }
            _ => {
                let l = children(node).iter().map(|c| level[c.index()]).max();
                if let Some(l) = l {
                    levels[l].inner.push(id);
                }
                l.unwrap_or(0)
            }
        };
        level[id.index()] = l;
    }
    levels
}

/// The ids a node reads.
fn children(node: &Node) -> Vec<Id> {
    match node {
        Node::Add(_, t) | Node::Mul(_, t) => t.iter().map(|(x, _)| *x).collect(),
        Node::Powf(a, b) | Node::Atan2(a, b) => vec![*a, *b],
        Node::Func(_, a) => vec![*a],
        _ => Vec::new(),
    }
}

/// Emit a wave: in a single-state body (`lanes` `None`) its arguments four at a time through
/// `sin_cos_lanes` (two lanes for two, `sin_cos` for one); in a body over `lanes` states one
/// `sin_cos_lanes` per argument. Names the sines and cosines in `names`; one call counted per
/// argument.
pub(super) fn emit_wave(
    wave: &[TrigArg],
    lanes: Option<usize>,
    names: &mut HashMap<Id, TokenStream>,
    body: &mut TokenStream,
    temp: &mut usize,
) {
    let mut fresh = |used: bool| {
        let t = format_ident!("t{}", *temp);
        *temp += 1;
        if used {
            t
        } else {
            format_ident!("_")
        }
    };
    match lanes {
        Some(k) => {
            let k = Literal::usize_unsuffixed(k);
            for t in wave {
                let (s, c) = (fresh(t.sin.is_some()), fresh(t.cos.is_some()));
                let a = &names[&t.arg];
                body.extend(quote! {
                    let (#s, #c): ([f64; #k], [f64; #k]) =
                        ::lie_core::trig::sin_cos_lanes(::core::array::from_fn(|l| #a));
                });
                name_lane(names, t, &s, &c, quote!(l));
            }
        }
        None => {
            for chunk in wave.chunks(4) {
                let (s, c) = (
                    fresh(chunk.iter().any(|t| t.sin.is_some())),
                    fresh(chunk.iter().any(|t| t.cos.is_some())),
                );
                if let [t] = chunk {
                    let a = &names[&t.arg];
                    body.extend(quote!(let (#s, #c): (f64, f64) = ::lie_core::trig::sin_cos(#a);));
                    name_lane(names, t, &s, &c, TokenStream::new());
                    continue;
                }
                let width = if chunk.len() == 2 { 2 } else { 4 };
                let args = (0..width).map(|i| match chunk.get(i) {
                    Some(t) => names[&t.arg].clone(),
                    None => quote!(0.0),
                });
                let w = Literal::usize_unsuffixed(width);
                body.extend(quote! {
                    let (#s, #c): ([f64; #w], [f64; #w]) =
                        ::lie_core::trig::sin_cos_lanes([#(#args),*]);
                });
                for (i, t) in chunk.iter().enumerate() {
                    let i = Literal::usize_unsuffixed(i);
                    name_lane(names, t, &s, &c, quote!(#i));
                }
            }
        }
    }
}

/// Name `t`'s sine `s[index]` and cosine `c[index]` (`s` and `c` alone for an empty index).
fn name_lane(
    names: &mut HashMap<Id, TokenStream>,
    t: &TrigArg,
    s: &Ident,
    c: &Ident,
    index: TokenStream,
) {
    let at = |v: &Ident| {
        if index.is_empty() {
            quote!(#v)
        } else {
            quote!(#v[#index])
        }
    };
    if let Some(id) = t.sin {
        names.insert(id, at(s));
    }
    if let Some(id) = t.cos {
        names.insert(id, at(c));
    }
}
