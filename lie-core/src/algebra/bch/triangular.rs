//! Stage 2 of the BCH computation: the unit-triangular Lyndon system, solved one multidegree
//! class at a time on a hash-consed tape (see [`super`]).

use super::*;

use super::tape::{Lane, Run, Tape};

/// Number of target words evaluated together on a tape (one 256-bit vector of `i32`).
const LANES: usize = 8;

pub(super) fn solve_class<T: ExactInt>(
    basis: &Basis,
    class: &[Elem],
    h: &Mutex<Vec<T>>,
) -> Option<()> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above).
        return unsafe { solve_class_avx2(basis, class, h) };
    }
    solve_class_portable::<T, LANES>(basis, class, h)
}

/// The same code compiled with AVX2 enabled, so the tape's lanes become 256-bit vectors.
/// (Sixteen lanes, with AVX-512 or two AVX2 vectors, and four were slower: 6.2–7.4 s and
/// 4.2–4.9 s against 3.3–4.1 s at degree 22 — the tape's values no longer fit the cache, or
/// the passes over it double; with the content groups, sixteen lanes still lose: 2.6–3.1 s
/// against 2.2–2.5 s.)
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn solve_class_avx2<T: ExactInt>(
    basis: &Basis,
    class: &[Elem],
    h: &Mutex<Vec<T>>,
) -> Option<()> {
    solve_class_portable::<T, LANES>(basis, class, h)
}

#[inline(always)]
fn solve_class_portable<T: ExactInt, const L: usize>(
    basis: &Basis,
    class: &[Elem],
    h: &Mutex<Vec<T>>,
) -> Option<()> {
    if basis.degree_of(class[0]) <= 31 {
        solve_class_with::<T, i32, L>(basis, class, h)
    } else {
        solve_class_with::<T, i64, L>(basis, class, h)
    }
}

/// Where a solved chain lies in the solved values, and the largest bit length in it
/// (`u16::MAX` for big integers).
#[derive(Clone, Copy)]
struct Solved {
    at: u32,
    len: u16,
    bits: u16,
}

/// `c_x = h_x − Σ c_y d` over `list` (`cx` holds `h_x`; the chains `c_y` lie in `c` as
/// `solved` says). Machine integers run without overflow checks and are kept when the bit
/// lengths prove that no partial sum left `i128`: every partial sum is below
/// `2^(max(bits(h_x), max_y bits(c_y) + bits(d)) + bits(len) + 1)`, and 126 bits leave room;
/// otherwise the substitution is redone with checks (`None` on overflow).
fn substitute<T: ExactInt>(
    cx: &mut [T],
    list: &[(u32, i64)],
    c: &[T],
    solved: &[Solved],
) -> Option<()> {
    let exact = T::zero().bits().is_none(); // big integers: every operation is exact
    let start: Vec<T> = if exact { Vec::new() } else { cx.to_vec() };
    let mut bound = T::bits_of(cx).unwrap_or(u32::MAX);
    for &(y, d) in list {
        let s = solved[y as usize];
        let cy = &c[s.at as usize..s.at as usize + s.len as usize];
        bound = bound.max(u32::from(s.bits) + 64 - d.unsigned_abs().leading_zeros());
        for (ci, cyi) in cx.iter_mut().zip(cy) {
            ci.sub_mul_unchecked(cyi, d);
        }
    }
    let count = usize::BITS - list.len().leading_zeros();
    if exact || bound.saturating_add(count + 1) <= 126 {
        return Some(());
    }
    cx.clone_from_slice(&start);
    for &(y, d) in list {
        let s = solved[y as usize];
        let cy = &c[s.at as usize..s.at as usize + s.len as usize];
        for (ci, cyi) in cx.iter_mut().zip(cy) {
            if !cyi.is_zero() {
                *ci = ci.sub(&cyi.mul_i64(d)?)?;
            }
        }
    }
    Some(())
}

/// Peel the leading letter: `P_u = ad_a^{k} P_{u'}` with `u = a^k u'` and `P_{u'}` not of the
/// form `[a, ·]`. Returns `(k, u')`.
fn peel_leading(basis: &Basis, mut u: Elem) -> (usize, Elem) {
    let a = basis.lyndon_words()[u][0];
    let mut k = 0;
    while let Some((left, right)) = basis.node(u).children {
        if basis.node(left).letter != Some(a) {
            break;
        }
        k += 1;
        u = right;
    }
    (k, u)
}

#[inline(always)]
fn solve_class_with<T: ExactInt, V: Lane, const L: usize>(
    basis: &Basis,
    class: &[Elem],
    h: &Mutex<Vec<T>>,
) -> Option<()> {
    let words = basis.lyndon_words();
    // A Lyndon word w of length ≥ 2 ends with a letter other than its first letter a, so of
    // ad_a^k Q = Σ_i ±C(k,i) a^i Q a^{k-i} only a^k Q meets w:
    // ⟨P_u, w⟩ = [w starts with a^k] · ⟨P_{u'}, w[k..]⟩ for u = a^k u'.
    let peeled: Vec<(usize, Elem)> = class.iter().map(|&u| peel_leading(basis, u)).collect();
    let tape = Tape::new(basis, &words[class[0]], &peeled);
    let leading: Vec<usize> = class
        .iter()
        .map(|&w| {
            let w = &words[w];
            w.iter().take_while(|&&l| l == w[0]).count()
        })
        .collect();
    // Lower degrees ride along (the chain of Hofstätter's method): for u = g1^k u', the words
    // u_i = g1^{k-i} u' (i ≤ k) are Lyndon, and for a pair u < w in this class
    // ⟨P_{u_i}, w_i⟩ = ⟨P_u, w⟩ for i ≤ min(k_u, k_w). Every Lyndon word of lower degree
    // except g1 is such a u_i for exactly one word of top degree, so only top-degree classes
    // are solved. Chains peel the letter g1 only (classes without g1 have no lower words).
    let chains: Vec<Vec<Elem>> = class
        .iter()
        .map(|&u| {
            let mut chain = vec![u];
            if words[u][0] == 0 {
                let mut e = u;
                while let Some((left, right)) = basis.node(e).children {
                    if basis.node(left).letter != Some(0) {
                        break;
                    }
                    chain.push(right);
                    e = right;
                }
            }
            chain
        })
        .collect();
    let mut run = Run::<V, L>::new(&tape);
    // the solved chains, one after another (where: `solved`): contiguous, so the
    // substitution reads them in order
    let mut c: Vec<T> = Vec::with_capacity(chains.iter().map(Vec::len).sum());
    // the chains' word numerators, read under one lock (chain x is start[chain_at[x]..chain_at[x + 1]])
    let start: Vec<T> = {
        let h = lock(h);
        chains.iter().flatten().map(|&e| h[e].clone()).collect()
    };
    let chain_at: Vec<usize> = std::iter::once(0)
        .chain(chains.iter().scan(0, |n, ch| {
            *n += ch.len();
            Some(*n)
        }))
        .collect();
    let mut solved: Vec<Solved> = Vec::with_capacity(class.len());
    // the solved elements whose chain is not all zero, ascending
    // with their roots (read in order: no indirection)
    let mut active: Vec<(u32, u32, [u32; 4])> = Vec::with_capacity(class.len());
    // lanes[k] = how many of the batch's targets start with a^k: a prefix of the lanes, as
    // the leading runs never grow along a class (a^k b… < a^j b… for k > j)
    debug_assert!(leading.windows(2).all(|p| p[0] >= p[1]));
    let top = leading.first().copied().unwrap_or(0);
    let mut lanes = vec![0usize; top + 2];
    let entry = |y: usize| (y as u32, peeled[y].0.min(top + 1) as u32, tape.root(y));
    // nz[l] = the nonzero (y, ⟨P_{u_y}, w_{x0+l}⟩), y < x0+l, for the batch's targets
    let mut nz: Vec<Vec<(u32, i64)>> = vec![Vec::new(); L];
    for x0 in (0..class.len()).step_by(L) {
        let batch = L.min(class.len() - x0);
        let need = x0 + batch - 1; // entries y < need are read
        nz.iter_mut().for_each(Vec::clear);
        if need >= 1 {
            let stop = tape.stop(need);
            let targets: [&[Letter]; L] =
                std::array::from_fn(|l| &words[class[x0 + l.min(batch - 1)]][..]);
            run.batch(&tape, &targets, stop);
            let zero = [V::default(); L];
            for (k, n) in lanes.iter_mut().enumerate() {
                *n = leading[x0..x0 + batch].partition_point(|&r| r >= k);
            }
            // the solved chains that are not all zero (about half of them at even degree),
            // then this batch's own earlier targets
            let solved = active.len();
            active.extend((x0..need).map(entry));
            for &(y, ky, root) in &active {
                // ⟨P_{u_y}, w⟩ needs w to start with a^{k_y} (a tenth of the pairs do not)
                let end = lanes[ky as usize];
                if end == 0 {
                    continue;
                }
                let v = run.pairing(root);
                // most pairing integers vanish: skip all eight lanes at once
                if v == zero {
                    continue;
                }
                // the targets after y
                let y = y as usize;
                let first = (y + 1).saturating_sub(x0);
                for (l, list) in nz.iter_mut().enumerate().take(end).skip(first) {
                    let d: i64 = v[l].into();
                    if d != 0 {
                        list.push((y as u32, d));
                    }
                }
            }
            active.truncate(solved);
        }
        for (l, list) in nz.iter().enumerate().take(batch) {
            let x = x0 + l;
            let mut cx: Vec<T> = start[chain_at[x]..chain_at[x + 1]].to_vec();
            substitute(&mut cx, list, &c, &solved)?;
            let b = T::bits_of(&cx).unwrap_or(u32::MAX);
            if b != 0 {
                active.push(entry(x));
            }
            solved.push(Solved {
                at: c.len() as u32,
                len: cx.len() as u16,
                bits: b.min(u32::from(u16::MAX)) as u16,
            });
            c.extend(cx);
        }
    }
    // this class's words (and their chains) belong to no other class: write back in place
    let mut h = lock(h);
    for (e, v) in chains.into_iter().flatten().zip(c) {
        h[e] = v;
    }
    Some(())
}
