//! The tape of stage 2 (see [`super`]): a flat, hash-consed straight-line program for the
//! pairings `⟨P_u, v⟩` of one multidegree class, run on eight target words at once.
//!
//! A node `(u, offset)` computes `⟨P_u, w[offset..offset + |u|]⟩`, which vanishes unless the
//! window of the target `w` has the content (letter counts) of `u`: `P_u` is homogeneous. The
//! nodes are therefore sorted into **groups** of equal `(|u|, offset, content)`, shortest
//! first (children are shorter than their parents, so this order is topological), and a batch
//! of targets runs only the groups whose content some target's window has — the *live*
//! groups. Every other node is zero in every lane, and stays zero in the values: a group that
//! was live in the previous batch and is not now is cleared before the run. At degree 22,
//! 84 % of the node evaluations of the whole tape were zero in all eight lanes; with the
//! groups (and the roots no other node uses left off the tape, see [`Tape::root`]) the
//! evaluations fell from 746 M to 185 M.

use crate::basis::{Basis, Elem};
use crate::word::Letter;

/// One instruction; children are indices of earlier (shorter) nodes.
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

/// Integer lane type for tape values.
pub(super) trait Lane:
    Copy
    + Default
    + PartialEq
    + From<u8>
    + Into<i64>
    + std::ops::Mul<Output = Self>
    + std::ops::Sub<Output = Self>
{
}
impl Lane for i32 {}
impl Lane for i64 {}

/// Nodes of one `(|u|, offset, content)`: `start..end` in the sorted tape.
struct Group {
    start: u32,
    end: u32,
}

/// All groups of one `(|u|, offset)`: `lookup[base + key]` is the group of window content
/// `key` (or `NONE`).
struct Pair {
    len: u8,
    offset: u8,
    base: u32,
}

const NONE: u32 = u32::MAX;

/// Dense keys of window contents: `key = Σ_j count_j · stride[len][j]` over the class's
/// letters but its last (the length fixes that count), each count at most
/// `min(len, class count)`.
struct Keys {
    letters: Vec<Letter>,
    /// `stride[len]`, one per letter, and `size[len]` the number of keys.
    stride: Vec<Vec<u32>>,
    size: Vec<u32>,
}

/// Largest total of lookup entries before content filtering is given up (every group then
/// counts as live, which is correct, only slower).
const LOOKUP_LIMIT: u64 = 1 << 22;

impl Keys {
    fn new(class_word: &[Letter], m: usize, limit: u64) -> Keys {
        let k = class_word.len();
        let count = crate::word::content(class_word, m);
        let mut letters: Vec<Letter> = (0..m as Letter)
            .filter(|&i| count[i as usize] > 0)
            .collect();
        letters.pop();
        let build = |letters: &[Letter]| {
            let (mut stride, mut size) = (vec![vec![]], vec![1u32]);
            for len in 1..=k as u32 {
                let mut s = Vec::with_capacity(letters.len());
                let mut n = 1u64;
                for &j in letters {
                    s.push(n as u32);
                    n = n.saturating_mul(u64::from(len.min(count[j as usize]) + 1));
                }
                stride.push(s);
                size.push(n.min(u64::from(u32::MAX)) as u32);
            }
            (stride, size)
        };
        let (stride, size) = build(&letters);
        // windows of length len: k + 1 − len offsets
        let total: u64 = (1..=k)
            .map(|len| u64::from(size[len]) * (k + 1 - len) as u64)
            .sum();
        if total > limit {
            let (stride, size) = build(&[]);
            return Keys {
                letters: vec![],
                stride,
                size,
            };
        }
        Keys {
            letters,
            stride,
            size,
        }
    }

    /// Key of the content of `word` (length ≥ 1).
    fn of_word(&self, word: &[Letter]) -> u32 {
        let s = &self.stride[word.len()];
        self.letters
            .iter()
            .zip(s)
            .map(|(&j, &st)| word.iter().filter(|&&l| l == j).count() as u32 * st)
            .sum()
    }
}

/// The sorted tape of one class, with its roots.
pub(super) struct Tape {
    ops: Vec<Op>,
    /// `orig[p]`: the node's place in building order (children before parents, and the nodes
    /// of earlier roots first), which bounds what a batch needs.
    orig: Vec<u32>,
    groups: Vec<Group>,
    pairs: Vec<Pair>,
    lookup: Vec<u32>,
    keys: Keys,
    /// Each class element's pairing as `x11 x22 − x12 x21` of four values: its node's
    /// children when no other node uses it (then it is left off the tape and evaluated only
    /// for the elements the substitution still needs), else `(node, ONE, ZERO, ZERO)`.
    roots: Vec<[u32; 4]>,
    /// `root_stop[y]`: the largest building-order index of the roots `0..=y`.
    root_stop: Vec<u32>,
}

/// Building state: hash-consed nodes in building order.
struct Builder<'a> {
    basis: &'a Basis,
    ops: Vec<Op>,
    /// `(|u|, offset, content key of u)` per node
    sig: Vec<(u8, u8, Elem)>,
    index: crate::fxhash::FxHashMap<(Elem, u8), u32>,
}

impl Builder<'_> {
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
        self.sig.push((self.basis.degree_of(u) as u8, offset, u));
        self.index.insert((u, offset), id);
        id
    }
}

impl Tape {
    /// The tape whose root `y` computes `⟨P_{u_y}, w[k_y..]⟩` for `(k_y, u_y) = peeled[y]`.
    pub(super) fn new(basis: &Basis, class_word: &[Letter], peeled: &[(usize, Elem)]) -> Tape {
        Tape::with_lookup_limit(basis, class_word, peeled, LOOKUP_LIMIT)
    }

    /// [`Tape::new`] with content filtering given up past `limit` lookup entries (0: never
    /// filter).
    fn with_lookup_limit(
        basis: &Basis,
        class_word: &[Letter],
        peeled: &[(usize, Elem)],
        limit: u64,
    ) -> Tape {
        let mut b = Builder {
            basis,
            ops: Vec::new(),
            sig: Vec::new(),
            index: Default::default(),
        };
        let root_orig: Vec<u32> = peeled.iter().map(|&(k, u)| b.node(u, k as u8)).collect();
        drop(std::mem::take(&mut b.index));
        let keys = Keys::new(class_word, basis.generators(), limit);
        let words = basis.lyndon_words();
        let sig: Vec<(u8, u8, u32)> = b
            .sig
            .iter()
            .map(|&(len, off, u)| (len, off, keys.of_word(&words[u])))
            .collect();
        let mut order = kept_nodes(&b.ops, &root_orig);
        order.sort_by_key(|&p| (sig[p as usize], p));
        let mut new_of = vec![NONE; b.ops.len()];
        for (new, &old) in order.iter().enumerate() {
            new_of[old as usize] = new as u32;
        }
        let renumber = |op: Op| match op {
            Op::Node { a11, a22, a12, a21 } => Op::Node {
                a11: new_of[a11 as usize],
                a22: new_of[a22 as usize],
                a12: new_of[a12 as usize],
                a21: new_of[a21 as usize],
            },
            leaf => leaf,
        };
        let ops = order
            .iter()
            .map(|&old| renumber(b.ops[old as usize]))
            .collect();
        let (groups, pairs, lookup) = group_by_pair(&order, &sig, &keys);
        // two slots past the tape's values: all ones and all zeros
        let (one, zero) = (order.len() as u32, order.len() as u32 + 1);
        let roots = root_orig
            .iter()
            .map(
                |&r| match (new_of[r as usize], renumber(b.ops[r as usize])) {
                    (NONE, Op::Node { a11, a22, a12, a21 }) => [a11, a22, a12, a21],
                    (at, _) => [at, one, zero, zero],
                },
            )
            .collect();
        Tape {
            ops,
            orig: order,
            groups,
            pairs,
            lookup,
            keys,
            roots,
            root_stop: root_orig
                .iter()
                .scan(0, |m, &r| {
                    *m = r.max(*m);
                    Some(*m)
                })
                .collect(),
        }
    }

    pub(super) fn len(&self) -> usize {
        self.ops.len()
    }

    /// The building-order index of root `y`: a batch whose targets pair with `y < need` runs
    /// The last building-order index that a batch pairing its targets with the class
    /// elements `y < need` (need ≥ 1) reads.
    pub(super) fn stop(&self, need: usize) -> u32 {
        self.root_stop[need - 1]
    }

    /// The four values whose `x11 x22 − x12 x21` is class element `y`'s pairing.
    pub(super) fn root(&self, y: usize) -> [u32; 4] {
        self.roots[y]
    }
}

/// The values of a tape over a sequence of batches.
pub(super) struct Run<V, const L: usize> {
    vals: Vec<[V; L]>,
    /// per group: the batch that last found it live, and how many of its nodes are evaluated
    stamp: Vec<u32>,
    cursor: Vec<u32>,
    live: Vec<u32>,
    prev_live: Vec<u32>,
    batch: u32,
    /// per lane, the running content key of each prefix of the target, per letter
    prefix: Vec<[u32; L]>,
}

impl<V: Lane, const L: usize> Run<V, L> {
    pub(super) fn new(tape: &Tape) -> Self {
        Run {
            // the tape's values, then ONE and ZERO (see `Tape::roots`)
            vals: (0..tape.len() + 2)
                .map(|p| [V::from(u8::from(p == tape.len())); L])
                .collect(),
            stamp: vec![0; tape.groups.len()],
            cursor: vec![0; tape.groups.len()],
            live: Vec::new(),
            prev_live: Vec::new(),
            batch: 0,
            prefix: Vec::new(),
        }
    }

    /// Evaluate, for the targets `words` (one per lane), every node up to building index
    /// `stop` whose group some target's window matches; all other nodes hold zero.
    #[inline(always)]
    pub(super) fn batch(&mut self, tape: &Tape, words: &[&[Letter]; L], stop: u32) {
        self.batch += 1;
        self.find_live(tape, words);
        let batch = self.batch;
        for &g in &self.prev_live {
            if self.stamp[g as usize] != batch {
                let start = tape.groups[g as usize].start as usize;
                let n = self.cursor[g as usize] as usize;
                self.vals[start..start + n].fill([V::default(); L]);
            }
        }
        for &g in &self.live {
            let group = &tape.groups[g as usize];
            let (start, end) = (group.start as usize, group.end as usize);
            let mut n = self.cursor[g as usize] as usize;
            while start + n < end && tape.orig[start + n] <= stop {
                n += 1;
            }
            self.cursor[g as usize] = n as u32;
            eval(&mut self.vals, tape, words, start..start + n);
        }
    }

    /// The live groups of this batch, in pair order (shortest first), into `live`.
    fn find_live(&mut self, tape: &Tape, words: &[&[Letter]; L]) {
        std::mem::swap(&mut self.live, &mut self.prev_live);
        self.live.clear();
        let n = words[0].len();
        let letters = tape.keys.letters.len();
        // prefix[i * letters + j][l] = count of letter j in words[l][..i]
        self.prefix.clear();
        self.prefix.resize((n + 1) * letters, [0; L]);
        for (j, &letter) in tape.keys.letters.iter().enumerate() {
            #[allow(clippy::needless_range_loop)] // i indexes a flat table and every lane
            for i in 0..n {
                let next: [u32; L] = std::array::from_fn(|l| {
                    self.prefix[i * letters + j][l] + u32::from(words[l][i] == letter)
                });
                self.prefix[(i + 1) * letters + j] = next;
            }
        }
        for pair in &tape.pairs {
            let (o, len) = (pair.offset as usize, pair.len as usize);
            let stride = &tape.keys.stride[len];
            let mut key = [pair.base; L];
            for (j, &s) in stride.iter().enumerate() {
                let (hi, lo) = (
                    self.prefix[(o + len) * letters + j],
                    self.prefix[o * letters + j],
                );
                for l in 0..L {
                    key[l] += (hi[l] - lo[l]) * s;
                }
            }
            // lanes are consecutive words: neighbours often share the window
            for (l, &kl) in key.iter().enumerate() {
                if l > 0 && kl == key[l - 1] {
                    continue;
                }
                let g = tape.lookup[kl as usize];
                if g != NONE && self.stamp[g as usize] != self.batch {
                    self.stamp[g as usize] = self.batch;
                    self.live.push(g);
                }
            }
        }
    }

    /// The pairings with the batch's targets of a class element whose [`Tape::root`] is
    /// `[a11, a22, a12, a21]` (after [`Run::batch`] with a `stop` at or past it).
    #[inline(always)]
    pub(super) fn pairing(&self, [a11, a22, a12, a21]: [u32; 4]) -> [V; L] {
        let (x11, x22) = (self.vals[a11 as usize], self.vals[a22 as usize]);
        let (x12, x21) = (self.vals[a12 as usize], self.vals[a21 as usize]);
        std::array::from_fn(|l| x11[l] * x22[l] - x12[l] * x21[l])
    }
}

/// Evaluate the nodes `range` of the sorted tape (their children are evaluated or zero).
/// Values are bounded by `2^{|u|-1}` and each product by `2^{|u|-2}`, so `i32` lanes are
/// exact for degree ≤ 31 and `i64` lanes for degree ≤ 62 (the caller picks).
#[inline(always)]
fn eval<V: Lane, const L: usize>(
    vals: &mut [[V; L]],
    tape: &Tape,
    words: &[&[Letter]; L],
    range: std::ops::Range<usize>,
) {
    for p in range {
        vals[p] = value(vals, words, tape.ops[p]);
    }
}

/// The value of one instruction from its children's values.
#[inline(always)]
fn value<V: Lane, const L: usize>(vals: &[[V; L]], words: &[&[Letter]; L], op: Op) -> [V; L] {
    match op {
        Op::Leaf { letter, offset } => {
            std::array::from_fn(|l| V::from(u8::from(words[l][offset as usize] == letter)))
        }
        Op::Node { a11, a22, a12, a21 } => {
            let (x11, x22) = (vals[a11 as usize], vals[a22 as usize]);
            let (x12, x21) = (vals[a12 as usize], vals[a21 as usize]);
            std::array::from_fn(|l| x11[l] * x22[l] - x12[l] * x21[l])
        }
    }
}

/// The nodes that go on the tape: every leaf, every node that is not a root, and every root
/// that another node uses (a root no other node uses, about a third of the nodes, is left off:
/// its four children are read directly).
fn kept_nodes(ops: &[Op], roots: &[u32]) -> Vec<u32> {
    let mut used = vec![false; ops.len()];
    for op in ops {
        if let Op::Node { a11, a22, a12, a21 } = *op {
            for c in [a11, a22, a12, a21] {
                used[c as usize] = true;
            }
        }
    }
    let mut is_root = vec![false; ops.len()];
    roots.iter().for_each(|&p| is_root[p as usize] = true);
    (0..ops.len() as u32)
        .filter(|&p| {
            let leaf = matches!(ops[p as usize], Op::Leaf { .. });
            used[p as usize] || !is_root[p as usize] || leaf
        })
        .collect()
}

/// The tape's nodes, sorted by signature, in groups of one `(len, offset, key)` each, and per
/// `(len, offset)` pair a lookup table from key to group.
fn group_by_pair(
    order: &[u32],
    sig: &[(u8, u8, u32)],
    keys: &Keys,
) -> (Vec<Group>, Vec<Pair>, Vec<u32>) {
    let (mut groups, mut pairs, mut lookup) = (Vec::new(), Vec::<Pair>::new(), Vec::new());
    for (new, &old) in order.iter().enumerate() {
        let (len, offset, key) = sig[old as usize];
        let prev = new.checked_sub(1).map(|p| sig[order[p] as usize]);
        if prev.map(|(l, o, _)| (l, o)) != Some((len, offset)) {
            pairs.push(Pair {
                len,
                offset,
                base: lookup.len() as u32,
            });
            lookup.resize(lookup.len() + keys.size[len as usize] as usize, NONE);
        }
        if prev != Some((len, offset, key)) {
            let pair = pairs.last().expect("a pair was pushed");
            lookup[(pair.base + key) as usize] = groups.len() as u32;
            groups.push(Group {
                start: new as u32,
                end: new as u32,
            });
        }
        groups.last_mut().expect("a group was pushed").end = new as u32 + 1;
    }
    (groups, pairs, lookup)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::basis::BasisKind;

    /// `⟨P_u, v⟩` straight from the bracketing (`[P_a, P_b] = P_a P_b − P_b P_a`).
    fn pairing(basis: &Basis, u: Elem, v: &[Letter]) -> i64 {
        let node = basis.node(u);
        match (node.letter, node.children) {
            (Some(letter), _) => i64::from(v == [letter]),
            (None, Some((a, b))) => {
                let (da, db) = (basis.degree_of(a), basis.degree_of(b));
                pairing(basis, a, &v[..da]) * pairing(basis, b, &v[da..])
                    - pairing(basis, b, &v[..db]) * pairing(basis, a, &v[db..])
            }
            _ => unreachable!(),
        }
    }

    /// Every root against every batch of targets, as the solver runs them (growing `stop`),
    /// with and without content filtering, equals the pairing from the bracketing.
    #[test]
    fn roots_pair_as_the_bracketing_says() {
        for (m, k) in [(2, 9), (3, 6), (4, 5)] {
            let basis = Basis::new(BasisKind::Lyndon, m, k).unwrap();
            let words = basis.lyndon_words();
            let mut classes: std::collections::BTreeMap<Vec<u32>, Vec<Elem>> = Default::default();
            for e in basis.of_degree(k) {
                classes
                    .entry(crate::word::content(&words[e], m))
                    .or_default()
                    .push(e);
            }
            for class in classes.values() {
                let peeled: Vec<(usize, Elem)> = class.iter().map(|&u| (0, u)).collect();
                for limit in [LOOKUP_LIMIT, 0] {
                    let tape = Tape::with_lookup_limit(&basis, &words[class[0]], &peeled, limit);
                    let mut run = Run::<i32, 4>::new(&tape);
                    for x0 in (0..class.len()).step_by(4) {
                        let targets: [&[Letter]; 4] =
                            std::array::from_fn(|l| &words[class[(x0 + l).min(class.len() - 1)]]);
                        let need = (x0 + 4).min(class.len());
                        let stop = tape.stop(need);
                        run.batch(&tape, &targets, stop);
                        for (y, &u) in class.iter().enumerate().take(need) {
                            let got = run.pairing(tape.root(y));
                            for l in 0..4 {
                                let want = pairing(&basis, u, targets[l]);
                                assert_eq!(
                                    i64::from(got[l]),
                                    want,
                                    "m {m} k {k} y {y} limit {limit}"
                                );
                            }
                        }
                    }
                }
            }
        }
    }
}
