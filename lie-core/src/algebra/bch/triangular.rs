//! Stage 2 of the BCH computation: the unit-triangular Lyndon system, solved one multidegree
//! class at a time on a hash-consed tape (see [`super`]).

use super::*;

use super::tape::{Lane, Run, Tape};
use crate::word::Words;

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

impl Solved {
    /// The chain in the solved values `c`.
    fn of<T>(self, c: &[T]) -> &[T] {
        &c[self.at as usize..self.at as usize + self.len as usize]
    }
}

/// A target's chain `c_x = h_x − Σ_y c_y d_xy` being accumulated. Machine integers run
/// without overflow checks, and the result is kept when the bit lengths prove that no partial
/// sum left `i128`: every partial sum is below
/// `2^(max(bits(h_x), max_y bits(c_y) + bits(d)) + bits(terms) + 1)`, and 126 bits leave room;
/// otherwise the chain is redone with checks ([`resolve_checked`]).
struct Chain<T> {
    c: Vec<T>,
    bound: u32,
    terms: usize,
}

impl<T: ExactInt> Chain<T> {
    fn new() -> Self {
        Chain {
            c: Vec::new(),
            bound: 0,
            terms: 0,
        }
    }

    /// Start again from the word numerators `h`.
    fn start(&mut self, h: &[T]) {
        self.c.clear();
        self.c.extend_from_slice(h);
        self.bound = T::bits_of(h).unwrap_or(u32::MAX);
        self.terms = 0;
    }

    /// `c_x −= c_y d`, where `s.bits` bounds `c_y`.
    #[inline(always)]
    fn sub(&mut self, cy: &[T], s: Solved, d: i64) {
        let bits = u32::from(s.bits) + 64 - d.unsigned_abs().leading_zeros();
        self.bound = self.bound.max(bits);
        self.terms += 1;
        for (ci, cyi) in self.c.iter_mut().zip(cy) {
            ci.sub_mul_unchecked(cyi, d);
        }
    }

    /// Whether the bound proves the unchecked sums exact (always, for big integers).
    fn exact(&self) -> bool {
        #[cfg(test)]
        if ALWAYS_CHECKED.load(std::sync::atomic::Ordering::Relaxed) {
            return false;
        }
        let count = usize::BITS - self.terms.leading_zeros();
        T::zero().bits().is_none() || self.bound.saturating_add(count + 1) <= 126
    }
}

/// Set by tests to send every chain through [`resolve_checked`], the path a failed bound takes.
#[cfg(test)]
pub(super) static ALWAYS_CHECKED: std::sync::atomic::AtomicBool =
    std::sync::atomic::AtomicBool::new(false);

/// `c_x = h_x − Σ c_y d` over `terms` with every operation checked (`None` on overflow).
fn resolve_checked<T: ExactInt>(
    h: &[T],
    terms: impl Iterator<Item = (Solved, i64)>,
    c: &[T],
) -> Option<Vec<T>> {
    let mut cx = h.to_vec();
    for (s, d) in terms {
        for (ci, cyi) in cx.iter_mut().zip(s.of(c)) {
            if !cyi.is_zero() {
                *ci = ci.sub(&cyi.mul_i64(d)?)?;
            }
        }
    }
    Some(cx)
}

/// A solved element whose chain is not all zero, as the pairing scan reads it (in order: no
/// indirection): its peeled run `k_y`, its tape root and where its chain lies.
#[derive(Clone, Copy)]
struct Active {
    ky: u32,
    root: [u32; 4],
    s: Solved,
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

/// The leading run of each word of the class: how many times its first letter repeats.
fn leading_runs(words: &Words, class: &[Elem]) -> Vec<usize> {
    class
        .iter()
        .map(|&w| {
            let w = &words[w];
            w.iter().take_while(|&&l| l == w[0]).count()
        })
        .collect()
}

/// The lower-degree words that ride along with each word of the class.
///
/// Lower degrees ride along (the chain of Hofstätter's method): for u = g1^k u', the words
/// u_i = g1^{k-i} u' (i ≤ k) are Lyndon, and for a pair u < w in this class
/// ⟨P_{u_i}, w_i⟩ = ⟨P_u, w⟩ for i ≤ min(k_u, k_w). Every Lyndon word of lower degree
/// except g1 is such a u_i for exactly one word of top degree, so only top-degree classes
/// are solved. Chains peel the letter g1 only (classes without g1 have no lower words).
fn lower_chains(basis: &Basis, class: &[Elem]) -> Vec<Vec<Elem>> {
    let words = basis.lyndon_words();
    class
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
        .collect()
}

/// The chains' word numerators, read under one lock: chain `x` is `of(x)`.
struct Starts<T> {
    h: Vec<T>,
    at: Vec<usize>,
}

impl<T: ExactInt> Starts<T> {
    fn read(h: &Mutex<Vec<T>>, chains: &[Vec<Elem>]) -> Self {
        let h = {
            let h = lock(h);
            chains.iter().flatten().map(|&e| h[e].clone()).collect()
        };
        let at = std::iter::once(0)
            .chain(chains.iter().scan(0, |n, ch| {
                *n += ch.len();
                Some(*n)
            }))
            .collect();
        Starts { h, at }
    }

    fn of(&self, x: usize) -> &[T] {
        &self.h[self.at[x]..self.at[x + 1]]
    }
}

/// The class solved so far: the solved chains one after another (where: `solved`),
/// contiguous so that the substitution reads them in order, and the solved elements whose
/// chain is not all zero (about half of them at even degree).
struct Solution<T> {
    c: Vec<T>,
    solved: Vec<Solved>,
    active: Vec<Active>,
}

impl<T: ExactInt> Solution<T> {
    fn new(class: usize, values: usize) -> Self {
        Solution {
            c: Vec::with_capacity(values),
            solved: Vec::with_capacity(class),
            active: Vec::with_capacity(class),
        }
    }

    /// Keep the chain of the next element, with its peeled run `ky` and tape root.
    fn push(&mut self, chain: &[T], ky: usize, root: [u32; 4]) {
        let b = T::bits_of(chain).unwrap_or(u32::MAX);
        // `c` holds at most one entry per basis element (whose indices are u32, see
        // `Basis::push_bracket`), and a chain has at most one per degree (u16)
        let s = Solved {
            at: self.c.len() as u32,
            len: chain.len() as u16,
            bits: b.min(u32::from(u16::MAX)) as u16,
        };
        if b != 0 {
            self.active.push(Active {
                ky: ky as u32,
                root,
                s,
            });
        }
        self.solved.push(s);
        self.c.extend_from_slice(chain);
    }
}

/// What one class's solve reads throughout: the tape, the words, their leading runs and
/// peeled runs.
struct Class<'a> {
    words: &'a Words,
    class: &'a [Elem],
    tape: Tape,
    leading: Vec<usize>,
    peeled: Vec<(usize, Elem)>,
    top: usize,
}

impl Class<'_> {
    /// `k_y`, capped past the longest leading run.
    fn ky(&self, y: usize) -> usize {
        self.peeled[y].0.min(self.top + 1)
    }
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
    let leading = leading_runs(words, class);
    // the leading runs never grow along a class (a^k b… < a^j b… for k > j)
    debug_assert!(leading.windows(2).all(|p| p[0] >= p[1]));
    let k = Class {
        words,
        class,
        tape: Tape::new(basis, &words[class[0]], &peeled),
        top: leading.first().copied().unwrap_or(0),
        leading,
        peeled,
    };
    let chains = lower_chains(basis, class);
    let start = Starts::read(h, &chains);
    let mut run = Run::<V, L>::new(&k.tape);
    let mut sol = Solution::new(class.len(), start.h.len());
    for x0 in (0..class.len()).step_by(L) {
        solve_batch(&k, &start, &mut run, &mut sol, x0)?;
    }
    // this class's words (and their chains) belong to no other class: write back in place
    let mut h = lock(h);
    for (e, v) in chains.into_iter().flatten().zip(sol.c) {
        h[e] = v;
    }
    Some(())
}

/// Solve the batch of up to `L` targets from `x0`: their pairings with every solved element
/// before the batch, then, target by target, with the batch's own earlier targets.
#[inline(always)]
fn solve_batch<T: ExactInt, V: Lane, const L: usize>(
    k: &Class,
    start: &Starts<T>,
    run: &mut Run<V, L>,
    sol: &mut Solution<T>,
    x0: usize,
) -> Option<()> {
    let batch = L.min(k.class.len() - x0);
    // the batch's chains, one per lane, accumulated while the pairings are scanned
    let mut cx: [Chain<T>; L] = std::array::from_fn(|_| Chain::new());
    for (l, ch) in cx.iter_mut().enumerate().take(batch) {
        ch.start(start.of(x0 + l));
    }
    let before = sol.active.len();
    // pairings with this batch's own earlier targets, applied once those are solved
    let inner = pair_before_batch(k, run, sol, &mut cx, x0, batch);
    for l in 0..batch {
        let x = x0 + l;
        let d_inner = |y: usize| -> i64 {
            match k.ky(y) <= k.leading[x] {
                true => inner[y - x0][l].into(),
                false => 0,
            }
        };
        for (y, &s) in sol.solved.iter().enumerate().skip(x0) {
            let d = d_inner(y);
            if d != 0 {
                cx[l].sub(s.of(&sol.c), s, d);
            }
        }
        if !cx[l].exact() {
            let outer = sol.active[..before]
                .iter()
                .filter(|a| a.ky as usize <= k.leading[x])
                .map(|a| (a.s, run.pairing(a.root)[l].into()));
            let inner = (x0..x).map(|y| (sol.solved[y], d_inner(y)));
            cx[l].c = resolve_checked(start.of(x), outer.chain(inner), &sol.c)?;
        }
        sol.push(&cx[l].c, k.ky(x), k.tape.root(x));
    }
    Some(())
}

/// Run the tape on the batch, subtract the pairings with every active element solved
/// before it from the batch's chains `cx`, and return the pairings among the batch's own
/// targets (`inner[y − x0][l]`).
#[inline(always)]
fn pair_before_batch<T: ExactInt, V: Lane, const L: usize>(
    k: &Class,
    run: &mut Run<V, L>,
    sol: &Solution<T>,
    cx: &mut [Chain<T>; L],
    x0: usize,
    batch: usize,
) -> [[V; L]; L] {
    let zero = [V::default(); L];
    let mut inner = [zero; L];
    let need = x0 + batch - 1; // entries y < need are read
    if need == 0 {
        return inner;
    }
    let stop = k.tape.stop(need);
    let targets: [&[Letter]; L] =
        std::array::from_fn(|l| &k.words[k.class[x0 + l.min(batch - 1)]][..]);
    run.batch(&k.tape, &targets, stop);
    // lanes[j] = how many of the batch's targets start with a^j: a prefix of the lanes
    let lanes: Vec<usize> = (0..k.top + 2)
        .map(|j| k.leading[x0..x0 + batch].partition_point(|&r| r >= j))
        .collect();
    for a in &sol.active {
        // ⟨P_{u_y}, w⟩ needs w to start with a^{k_y} (a tenth of the pairs do not)
        let end = lanes[a.ky as usize];
        if end == 0 {
            continue;
        }
        let v = run.pairing(a.root);
        // most pairing integers vanish: skip all eight lanes at once
        if v == zero {
            continue;
        }
        let cy = a.s.of(&sol.c);
        for (ch, &d) in cx.iter_mut().zip(&v).take(end) {
            let d: i64 = d.into();
            if d != 0 {
                ch.sub(cy, a.s, d);
            }
        }
    }
    for y in x0..need {
        inner[y - x0] = run.pairing(k.tape.root(y));
    }
    inner
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solved(bits: u16) -> Solved {
        Solved {
            at: 0,
            len: 1,
            bits,
        }
    }

    /// The bound keeps what it proves and sends the rest to the checked sums, which find a
    /// true overflow.
    #[test]
    fn chain_bound_and_checked_sums() {
        let mut ch = Chain::<i128>::new();
        ch.start(&[1 << 100]);
        ch.sub(&[1 << 60], solved(61), 3);
        assert!(ch.exact());
        assert_eq!(ch.c, [(1 << 100) - 3 * (1 << 60)]);
        // 2^124 − 2^124 = 0 fits, but the bound (125 + 1 bits, one term) cannot prove it
        let big = 1i128 << 124;
        ch.start(&[big]);
        ch.sub(&[big], solved(125), 1);
        assert!(!ch.exact());
        let terms = [(solved(125), 1)].into_iter();
        assert_eq!(resolve_checked(&[big], terms, &[big]), Some(vec![0]));
        // i128::MAX / 2 + 3 · (i128::MAX / 4) does not fit
        let (h, cy) = (i128::MAX / 2, i128::MAX / 4);
        ch.start(&[h]);
        ch.sub(&[cy], solved(125), -3);
        assert!(!ch.exact());
        assert_eq!(
            resolve_checked(&[h], [(solved(125), -3)].into_iter(), &[cy]),
            None
        );
    }
}
