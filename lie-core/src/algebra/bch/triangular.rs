//! Stage 2 of the BCH computation: the unit-triangular Lyndon system, solved one multidegree
//! class at a time on a hash-consed tape (see [`super`]).

use super::*;

#[derive(Clone, Copy)]
enum Op {
    Leaf {
        letter: Letter,
        offset: u8,
    },
    Node {
        a11: u32,
        a22: u32,
        a12: u32,
        a21: u32,
    },
}

/// A straight-line program computing `⟨P_u, w[offset..offset+|u|]⟩` for hash-consed `(u, offset)`.
struct Tape<'a> {
    basis: &'a Basis,
    ops: Vec<Op>,
    index: crate::fxhash::FxHashMap<(Elem, u8), u32>,
}

impl<'a> Tape<'a> {
    fn new(basis: &'a Basis) -> Self {
        Tape {
            basis,
            ops: Vec::new(),
            index: Default::default(),
        }
    }

    fn node(&mut self, u: Elem, offset: u8) -> u32 {
        if let Some(&id) = self.index.get(&(u, offset)) {
            return id;
        }
        let node = self.basis.node(u);
        let op = match (node.letter, node.children) {
            (Some(letter), _) => Op::Leaf { letter, offset },
            (None, Some((a, b))) => {
                let (da, db) = (self.basis.degree_of(a) as u8, self.basis.degree_of(b) as u8);
                let a11 = self.node(a, offset);
                let a22 = self.node(b, offset + da);
                let a12 = self.node(b, offset);
                let a21 = self.node(a, offset + db);
                Op::Node { a11, a22, a12, a21 }
            }
            _ => unreachable!("node is a letter or a bracket"),
        };
        let id = self.ops.len() as u32;
        self.ops.push(op);
        self.index.insert((u, offset), id);
        id
    }

    /// Evaluate ops `0..=stop` on `LANES` words at once (one lane per word; lanes vectorise).
    /// Values are bounded by `2^{|u|-1}` and each product by `2^{|u|-2}`, so `i32` lanes are
    /// exact for degree ≤ 31 and `i64` lanes for degree ≤ 62 (the caller picks).
    #[inline(always)]
    fn run<V: Lane>(&self, words: &[&[Letter]; LANES], stop: usize, vals: &mut [[V; LANES]]) {
        for (p, op) in self.ops[..=stop].iter().enumerate() {
            vals[p] = match *op {
                Op::Leaf { letter, offset } => {
                    std::array::from_fn(|l| V::from(u8::from(words[l][offset as usize] == letter)))
                }
                Op::Node { a11, a22, a12, a21 } => {
                    let (x11, x22) = (vals[a11 as usize], vals[a22 as usize]);
                    let (x12, x21) = (vals[a12 as usize], vals[a21 as usize]);
                    std::array::from_fn(|l| x11[l] * x22[l] - x12[l] * x21[l])
                }
            };
        }
    }
}

/// Number of target words evaluated together on a tape.
const LANES: usize = 8;

/// Integer lane type for tape values.
trait Lane:
    Copy + Default + From<u8> + Into<i64> + std::ops::Mul<Output = Self> + std::ops::Sub<Output = Self>
{
}
impl Lane for i32 {}
impl Lane for i64 {}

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
    solve_class_portable(basis, class, h)
}

/// The same code compiled with AVX2 enabled, so the tape's lanes become 256-bit vectors.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn solve_class_avx2<T: ExactInt>(
    basis: &Basis,
    class: &[Elem],
    h: &Mutex<Vec<T>>,
) -> Option<()> {
    solve_class_portable(basis, class, h)
}

#[inline(always)]
fn solve_class_portable<T: ExactInt>(
    basis: &Basis,
    class: &[Elem],
    h: &Mutex<Vec<T>>,
) -> Option<()> {
    if basis.degree_of(class[0]) <= 31 {
        solve_class_with::<T, i32>(basis, class, h)
    } else {
        solve_class_with::<T, i64>(basis, class, h)
    }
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
fn solve_class_with<T: ExactInt, V: Lane>(
    basis: &Basis,
    class: &[Elem],
    h: &Mutex<Vec<T>>,
) -> Option<()> {
    let words = basis.lyndon_words();
    let mut tape = Tape::new(basis);
    // A Lyndon word w of length ≥ 2 ends with a letter other than its first letter a, so of
    // ad_a^k Q = Σ_i ±C(k,i) a^i Q a^{k-i} only a^k Q meets w:
    // ⟨P_u, w⟩ = [w starts with a^k] · ⟨P_{u'}, w[k..]⟩ for u = a^k u'.
    let peeled: Vec<(usize, Elem)> = class.iter().map(|&u| peel_leading(basis, u)).collect();
    let roots: Vec<u32> = peeled.iter().map(|&(k, u)| tape.node(u, k as u8)).collect();
    drop(std::mem::take(&mut tape.index)); // only needed while building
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
    let mut vals = vec![[V::default(); LANES]; tape.ops.len()];
    let mut c: Vec<Vec<T>> = Vec::with_capacity(class.len());
    // nz[l] = the nonzero (y, ⟨P_{u_y}, w_{x0+l}⟩), y < x0+l, for the batch's targets
    let mut nz: Vec<Vec<(u32, i64)>> = vec![Vec::new(); LANES];
    for x0 in (0..class.len()).step_by(LANES) {
        let batch = LANES.min(class.len() - x0);
        let need = x0 + batch - 1; // entries y < need are read
        nz.iter_mut().for_each(Vec::clear);
        if need >= 1 {
            let stop = roots[..need].iter().copied().max().unwrap_or(0) as usize;
            let targets: [&[Letter]; LANES] =
                std::array::from_fn(|l| &words[class[x0 + l.min(batch - 1)]][..]);
            tape.run(&targets, stop, &mut vals);
            for y in 0..need {
                let v = &vals[roots[y] as usize];
                let ky = peeled[y].0;
                for (l, list) in nz.iter_mut().enumerate().take(batch) {
                    let d: i64 = v[l].into();
                    if d != 0 && y < x0 + l && ky <= leading[x0 + l] {
                        list.push((y as u32, d));
                    }
                }
            }
        }
        for (l, list) in nz.iter().enumerate().take(batch) {
            let mut cx: Vec<T> = {
                let h = lock(h);
                chains[x0 + l].iter().map(|&e| h[e].clone()).collect()
            };
            for &(y, d) in list {
                for (ci, cyi) in cx.iter_mut().zip(&c[y as usize]) {
                    if !cyi.is_zero() {
                        *ci = ci.sub(&cyi.mul_i64(d)?)?;
                    }
                }
            }
            c.push(cx);
        }
    }
    // this class's words (and their chains) belong to no other class: write back in place
    let mut h = lock(h);
    for (es, cs) in chains.into_iter().zip(c) {
        for (e, v) in es.into_iter().zip(cs) {
            h[e] = v;
        }
    }
    Some(())
}
