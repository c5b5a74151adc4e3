//! Bases of the free Lie algebra truncated at a degree: the classical Philip Hall basis in the
//! order of DESIGN.md §2, and the Lyndon basis (standard bracketing).
//!
//! Every element of degree ≥ 2 is the bracket `[left, right]` of two earlier elements, so a
//! basis is a flat list of nodes whose children point to earlier entries.
//!
//! ```
//! use lie_core::{Basis, BasisKind};
//! let hall = Basis::new(BasisKind::Hall, 2, 4).unwrap();
//! let names: Vec<String> = hall.iter().map(|e| hall.tree(e).to_string()).collect();
//! assert_eq!(&names[..6], ["g1", "g2", "[g1,g2]", "[g1,[g1,g2]]", "[g2,[g1,g2]]", "[g1,[g1,[g1,g2]]]"]);
//! let lyndon = Basis::new(BasisKind::Lyndon, 2, 3).unwrap();
//! assert_eq!(lyndon.tree(4).to_string(), "[[g1,g2],g2]");
//! ```

use crate::fxhash::FxHashMap;
use crate::tree::Tree;
use crate::word::{for_each_lyndon_word, Letter, Word, Words};
use crate::LieError;
use std::fmt;
use std::str::FromStr;

mod brackets;
mod content;
pub use brackets::Brackets;

/// Which Hall set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BasisKind {
    /// Classical Philip Hall basis (Murray–Li–Sastry §7.4.3), order of DESIGN.md §2.
    Hall,
    /// Lyndon words by degree then lexicographically, standard bracketing.
    Lyndon,
}

impl fmt::Display for BasisKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            BasisKind::Hall => "hall",
            BasisKind::Lyndon => "lyndon",
        })
    }
}

impl FromStr for BasisKind {
    type Err = LieError;
    fn from_str(s: &str) -> Result<Self, LieError> {
        match s.to_ascii_lowercase().as_str() {
            "hall" | "philip-hall" | "p-hall" => Ok(BasisKind::Hall),
            "lyndon" => Ok(BasisKind::Lyndon),
            other => Err(LieError::UnknownBasis(other.to_string())),
        }
    }
}

/// Index of a basis element (0-based; the text formats print it 1-based).
pub type Elem = usize;

/// One basis element.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Node {
    /// `Some(letter)` for a generator.
    pub letter: Option<Letter>,
    /// Children for a bracket `[left, right]` (both earlier elements).
    pub children: Option<(Elem, Elem)>,
    /// Degree (number of generators).
    pub degree: usize,
}

/// A Hall or Lyndon basis of the free Lie algebra on `generators` letters, degrees `1..=degree`.
#[derive(Clone, Debug)]
pub struct Basis {
    kind: BasisKind,
    generators: usize,
    degree: usize,
    nodes: Vec<Packed>,
    /// `degree_start[d]` = index of the first element of degree `d` (`d` in `1..=degree+1`).
    degree_start: Vec<usize>,
    /// built on first use (the BCH fast path never needs it)
    by_children: std::sync::OnceLock<FxHashMap<(Elem, Elem), Elem>>,
    /// Foliage words (Lyndon basis only: its order is lexicographic on them).
    words: Words,
}

/// Compact storage of a [`Node`]: 12 bytes instead of 40 (bases reach millions of elements).
#[derive(Clone, Copy, Debug)]
struct Packed {
    left: u32,
    right: u32,
    degree: u16,
    /// letter + 1, or 0 for a bracket
    letter: u8,
}

impl Packed {
    fn unpack(self) -> Node {
        Node {
            letter: self.letter.checked_sub(1),
            children: (self.letter == 0).then_some((self.left as Elem, self.right as Elem)),
            degree: self.degree as usize,
        }
    }
}

/// Witt's formula: the dimension of the degree-`n` part of the free Lie algebra on `m`
/// generators, `(1/n) Σ_{d | n} μ(d) m^{n/d}`. `None` on overflow of `u128`.
pub fn witt_dimension(m: usize, n: usize) -> Option<u128> {
    if n == 0 {
        return Some(0);
    }
    let mut sum: i128 = 0;
    for d in 1..=n {
        if n.is_multiple_of(d) {
            let mu = mobius(d);
            if mu != 0 {
                let p = (m as i128).checked_pow((n / d) as u32)?;
                sum = sum.checked_add(mu as i128 * p)?;
            }
        }
    }
    Some((sum / n as i128) as u128)
}

fn mobius(mut n: usize) -> i32 {
    let mut result = 1;
    let mut p = 2;
    while p * p <= n {
        if n.is_multiple_of(p) {
            n /= p;
            if n.is_multiple_of(p) {
                return 0;
            }
            result = -result;
        }
        p += 1;
    }
    if n > 1 {
        result = -result;
    }
    result
}

/// Total dimension of the free step-`k` nilpotent Lie algebra on `m` generators.
pub fn truncated_dimension(m: usize, k: usize) -> Option<u128> {
    (1..=k).try_fold(0u128, |acc, n| acc.checked_add(witt_dimension(m, n)?))
}

/// Refuse work whose size would exhaust memory. `bytes_per_element` is the caller's estimate.
pub fn check_size(
    m: usize,
    k: usize,
    bytes_per_element: u128,
    limit_bytes: u128,
) -> Result<(), LieError> {
    if m == 0 {
        return Err(LieError::NoGenerators);
    }
    if k == 0 {
        return Err(LieError::ZeroDegree);
    }
    let dim = truncated_dimension(m, k).unwrap_or(u128::MAX);
    let need = dim.saturating_mul(bytes_per_element);
    if need > limit_bytes {
        return Err(LieError::TooLarge {
            what: format!("{m} generators to degree {k}"),
            elements: dim,
            bytes: need,
            limit: limit_bytes,
        });
    }
    Ok(())
}

/// Default memory ceiling for refusing oversized requests (16 GiB).
pub const DEFAULT_MEMORY_LIMIT: u128 = 16 << 30;

/// The memory ceiling in force: [`DEFAULT_MEMORY_LIMIT`], or less where the process may use
/// less — 80 % of its address-space limit (`ulimit -v`) or of the memory available now (Linux:
/// `/proc/self/limits`, `/proc/meminfo`) — so a request is refused with its estimate instead of
/// aborting on an allocation.
pub fn memory_limit() -> u128 {
    let address_space = proc_number("/proc/self/limits", "Max address space", 3);
    let available = proc_number("/proc/meminfo", "MemAvailable:", 1).map(|kb| kb * 1024);
    [address_space, available]
        .into_iter()
        .flatten()
        .map(|bytes| bytes / 5 * 4)
        .fold(DEFAULT_MEMORY_LIMIT, u128::min)
}

/// The number in whitespace-separated column `column` of the first line of `path` that starts
/// with `key` (`None` where the file, the line or a number is missing, e.g. "unlimited").
fn proc_number(path: &str, key: &str, column: usize) -> Option<u128> {
    let text = std::fs::read_to_string(path).ok()?;
    let line = text.lines().find(|l| l.starts_with(key))?;
    line.split_whitespace().nth(column)?.parse().ok()
}

impl Basis {
    /// Enumerate the basis for `m` generators up to degree `k`.
    pub fn new(kind: BasisKind, m: usize, k: usize) -> Result<Self, LieError> {
        check_size(m, k, 64, memory_limit())?;
        if m > 254 {
            return Err(LieError::TooManyGenerators(m));
        }
        if k > u16::MAX as usize {
            return Err(LieError::Dimension(format!(
                "degree {k} is above the supported {}",
                u16::MAX
            )));
        }
        Ok(match kind {
            BasisKind::Hall => Self::hall(m, k),
            BasisKind::Lyndon => Self::lyndon(m, k),
        })
    }

    fn empty(kind: BasisKind, m: usize, k: usize) -> Self {
        let mut b = Basis {
            kind,
            generators: m,
            degree: k,
            nodes: Vec::new(),
            degree_start: vec![0; k + 2],
            by_children: std::sync::OnceLock::new(),
            words: Words::default(),
        };
        for l in 0..m {
            b.nodes.push(Packed {
                left: 0,
                right: 0,
                degree: 1,
                letter: l as u8 + 1,
            });
        }
        b.degree_start[1] = 0;
        b.degree_start[2] = m;
        b
    }

    fn push_bracket(&mut self, a: Elem, b: Elem, degree: usize) {
        // the size check bounds the element count far below 2^32
        self.nodes.push(Packed {
            left: a as u32,
            right: b as u32,
            degree: degree as u16,
            letter: 0,
        });
    }

    /// DESIGN.md §2: for each A in basis order, for each B in basis order with
    /// deg A + deg B = d, append `[A, B]` when A < B and (B is a generator or B = [B_l, B_r]
    /// with B_l ≤ A).
    fn hall(m: usize, k: usize) -> Self {
        let mut basis = Self::empty(BasisKind::Hall, m, k);
        for d in 2..=k {
            let before = basis.nodes.len();
            for a in 0..before {
                let da = basis.nodes[a].degree as usize;
                if da >= d {
                    break;
                }
                let db = d - da;
                let (lo, hi) = (basis.degree_start[db], basis.degree_start[db + 1]);
                for b in lo.max(a + 1)..hi {
                    let nb = basis.nodes[b];
                    let ok = nb.letter != 0 || nb.left as usize <= a;
                    if ok {
                        basis.push_bracket(a, b, d);
                    }
                }
            }
            basis.degree_start[d + 1] = basis.nodes.len();
        }
        basis
    }

    fn lyndon(m: usize, k: usize) -> Self {
        // Duval's order is lexicographic; bucketing by length keeps it within each degree.
        // Words of degree d are stored back to back with fixed stride d (no per-word vectors).
        let mut by_len: Vec<Vec<Letter>> = vec![Vec::new(); k + 1];
        for_each_lyndon_word(m, k, |w| by_len[w.len()].extend_from_slice(w));
        Self::from_lyndon_words(m, k, by_len)
    }

    /// The Lyndon basis on the Lyndon words `by_len[d]` of each degree `d` (back to back,
    /// lexicographic, closed under standard factorisation, every letter at degree 1).
    fn from_lyndon_words(m: usize, k: usize, mut by_len: Vec<Vec<Letter>>) -> Self {
        let mut basis = Self::empty(BasisKind::Lyndon, m, k);
        let mut start = vec![0usize; k + 2];
        for d in 1..=k {
            start[d + 1] = start[d] + by_len[d].len() / d;
        }
        basis.nodes.reserve_exact(start[k + 1] - m);
        // a word as a number in base m (lexicographic = numeric within a degree), where the
        // degree allows: the factor search then compares machine integers
        let code = |w: &[Letter]| -> Option<u64> {
            w.iter().try_fold(0u64, |c, &l| {
                c.checked_mul(m as u64)?.checked_add(u64::from(l))
            })
        };
        let codes: Vec<Option<Vec<u64>>> = by_len
            .iter()
            .enumerate()
            .map(|(d, block)| match d {
                0 => None,
                _ => block.chunks_exact(d).map(code).collect(),
            })
            .collect();
        let find = |w: &[Letter]| -> Elem {
            // factors of Lyndon words are Lyndon, so the search ends on an exact hit
            let at = match (&codes[w.len()], code(w)) {
                (Some(c), Some(x)) => c.partition_point(|&y| y < x),
                _ => {
                    let block = &by_len[w.len()];
                    let n = block.len() / w.len();
                    let (mut lo, mut hi) = (0, n);
                    while lo < hi {
                        let mid = (lo + hi) / 2;
                        if word_less(&block[mid * w.len()..(mid + 1) * w.len()], w) {
                            lo = mid + 1;
                        } else {
                            hi = mid;
                        }
                    }
                    lo
                }
            };
            start[w.len()] + at
        };
        for (d, words) in by_len.iter().enumerate().skip(2) {
            // the factors found in parallel, pushed in order
            use rayon::prelude::*;
            let factors: Vec<(Elem, Elem)> = words
                .par_chunks_exact(d)
                .with_min_len(1024)
                .map(|w| {
                    // the right standard factor is the lexicographically smallest proper suffix
                    // (the last Lyndon factor of w[1..])
                    let s = 1 + crate::word::min_suffix_start(&w[1..]);
                    (find(&w[..s]), find(&w[s..]))
                })
                .collect();
            for (a, b) in factors {
                basis.push_bracket(a, b, d);
            }
        }
        // one run of fixed stride per degree: no offsets stored
        drop(codes);
        basis.words = Words::with_capacity(by_len.iter().map(Vec::len).sum());
        for (d, block) in by_len.iter_mut().enumerate() {
            basis.words.extend_run(d, block);
            drop(std::mem::take(block));
        }
        basis.degree_start = start;
        basis.degree_start[1] = 0;
        basis
    }

    /// Which basis.
    pub fn kind(&self) -> BasisKind {
        self.kind
    }
    /// Number of generators m.
    pub fn generators(&self) -> usize {
        self.generators
    }
    /// Truncation degree k.
    pub fn degree(&self) -> usize {
        self.degree
    }
    /// Number of elements (degrees 1..=k).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }
    /// Whether empty (never, for a valid basis).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }
    /// All element indices.
    pub fn iter(&self) -> std::ops::Range<Elem> {
        0..self.nodes.len()
    }
    /// The element's node.
    pub fn node(&self, e: Elem) -> Node {
        self.nodes[e].unpack()
    }
    /// Degree of an element.
    pub fn degree_of(&self, e: Elem) -> usize {
        self.nodes[e].degree as usize
    }
    /// Indices of the elements of degree `d`.
    pub fn of_degree(&self, d: usize) -> std::ops::Range<Elem> {
        if d == 0 || d > self.degree {
            return 0..0;
        }
        self.degree_start[d]..self.degree_start[d + 1]
    }
    /// Element `[a, b]` if it is itself a basis element.
    pub fn find(&self, a: Elem, b: Elem) -> Option<Elem> {
        let map = self.by_children.get_or_init(|| {
            self.nodes
                .iter()
                .enumerate()
                .filter(|(_, p)| p.letter == 0)
                .map(|(i, p)| ((p.left as Elem, p.right as Elem), i))
                .collect()
        });
        map.get(&(a, b)).copied()
    }
    /// The generator `g(l+1)`.
    pub fn generator(&self, l: Letter) -> Elem {
        l as Elem
    }
    /// Foliage (leaves left to right).
    pub fn word(&self, e: Elem) -> Word {
        if self.kind == BasisKind::Lyndon {
            return self.words[e].to_vec();
        }
        let mut w = Word::new();
        self.push_word(e, &mut w);
        w
    }
    fn push_word(&self, e: Elem, w: &mut Word) {
        match (self.node(e).letter, self.node(e).children) {
            (Some(l), _) => w.push(l),
            (None, Some((a, b))) => {
                self.push_word(a, w);
                self.push_word(b, w);
            }
            _ => unreachable!("node is a letter or a bracket"),
        }
    }
    /// Lyndon words of the elements (empty for the Hall basis).
    pub fn lyndon_words(&self) -> &Words {
        &self.words
    }
    /// The element as a bracket tree.
    pub fn tree(&self, e: Elem) -> Tree {
        match (self.node(e).letter, self.node(e).children) {
            (Some(l), _) => Tree::Gen(l),
            (None, Some((a, b))) => Tree::br(self.tree(a), self.tree(b)),
            _ => unreachable!("node is a letter or a bracket"),
        }
    }
    /// Index of a bracket tree if it is literally a basis element.
    pub fn index_of(&self, t: &Tree) -> Option<Elem> {
        match t {
            Tree::Gen(l) => ((*l as usize) < self.generators).then_some(*l as Elem),
            Tree::Br(a, b) => self.find(self.index_of(a)?, self.index_of(b)?),
        }
    }
}

/// `a < b` lexicographically, for the short words of a basis (a byte loop: the library
/// comparison calls `memcmp`, which costs more than the comparison itself here).
#[inline]
fn word_less(a: &[Letter], b: &[Letter]) -> bool {
    for (x, y) in a.iter().zip(b) {
        if x != y {
            return x < y;
        }
    }
    a.len() < b.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn witt_reference_values() {
        let m2 = [
            2, 1, 2, 3, 6, 9, 18, 30, 56, 99, 186, 335, 630, 1161, 2182, 4080, 7710, 14532, 27594,
            52377,
        ];
        for (i, &w) in m2.iter().enumerate() {
            assert_eq!(witt_dimension(2, i + 1), Some(w));
        }
        assert_eq!(truncated_dimension(2, 20), Some(111_013));
        let m3 = [3, 3, 8, 18, 48, 116, 312, 810];
        for (i, &w) in m3.iter().enumerate() {
            assert_eq!(witt_dimension(3, i + 1), Some(w));
        }
    }

    #[test]
    fn sizes_equal_witt() {
        for (m, k) in [(2usize, 20usize), (3, 10), (4, 7), (1, 3), (5, 4)] {
            for kind in [BasisKind::Hall, BasisKind::Lyndon] {
                let b = Basis::new(kind, m, k).unwrap();
                for d in 1..=k {
                    assert_eq!(
                        b.of_degree(d).len() as u128,
                        witt_dimension(m, d).unwrap(),
                        "{kind} m={m} d={d}"
                    );
                }
            }
        }
    }

    #[test]
    fn hall_m3_degree3_reference() {
        let b = Basis::new(BasisKind::Hall, 3, 3).unwrap();
        let names: Vec<String> = b.iter().map(|e| b.tree(e).to_string()).collect();
        let want = [
            "g1",
            "g2",
            "g3",
            "[g1,g2]",
            "[g1,g3]",
            "[g2,g3]",
            "[g1,[g1,g2]]",
            "[g1,[g1,g3]]",
            "[g2,[g1,g2]]",
            "[g2,[g1,g3]]",
            "[g2,[g2,g3]]",
            "[g3,[g1,g2]]",
            "[g3,[g1,g3]]",
            "[g3,[g2,g3]]",
        ];
        assert_eq!(names, want);
        assert_eq!(b.index_of(&"[g1,[g2,g3]]".parse().unwrap()), None);
    }

    #[test]
    fn errors() {
        assert!(matches!(
            Basis::new(BasisKind::Hall, 0, 3),
            Err(LieError::NoGenerators)
        ));
        assert!(matches!(
            Basis::new(BasisKind::Hall, 2, 0),
            Err(LieError::ZeroDegree)
        ));
        assert!(matches!(
            Basis::new(BasisKind::Lyndon, 2, 60),
            Err(LieError::TooLarge { .. })
        ));
        assert!("nope".parse::<BasisKind>().is_err());
    }
}
