//! Words over the generators `g1 … gm` (letters `0 … m-1`) and Lyndon-word combinatorics.
//!
//! A Lyndon word is strictly smaller (lexicographically, `g1 < g2 < …`) than each of its proper
//! rotations. Its *standard factorisation* `w = u v` takes `v` the longest proper suffix that is
//! itself Lyndon; bracketing recursively gives the Lyndon basis of the free Lie algebra.
//!
//! ```
//! use lie_core::word::{is_lyndon, standard_factorization, lyndon_words};
//! assert!(is_lyndon(&[0, 0, 1]));
//! assert!(!is_lyndon(&[0, 1, 0]));
//! assert_eq!(standard_factorization(&[0, 1, 1]), Some(2)); // [g1g2, g2]
//! assert_eq!(lyndon_words(2, 3).len(), 5); // g1 g2 g1g2 g1g1g2 g1g2g2
//! ```

/// A letter: generator `g(k+1)` is letter `k`.
pub type Letter = u8;

/// A word: a sequence of letters.
pub type Word = Vec<Letter>;

/// Many words stored back to back (one allocation instead of one per word); `words[i]` is the
/// i-th word as a slice.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Words {
    data: Vec<Letter>,
    start: Vec<usize>,
}

impl Words {
    /// Pack words already laid out back to back, with `start` offsets (`start[0] = 0`, one
    /// more entry than words).
    pub fn from_parts(data: Vec<Letter>, start: Vec<usize>) -> Self {
        Words { data, start }
    }
    /// Pack a list of words.
    pub fn from_words<'a>(words: impl IntoIterator<Item = &'a Word>) -> Self {
        let mut out = Words {
            data: Vec::new(),
            start: vec![0],
        };
        for w in words {
            out.data.extend_from_slice(w);
            out.start.push(out.data.len());
        }
        out.data.shrink_to_fit();
        out
    }
    /// Number of words.
    pub fn len(&self) -> usize {
        self.start.len().saturating_sub(1)
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl std::ops::Index<usize> for Words {
    type Output = [Letter];
    fn index(&self, i: usize) -> &[Letter] {
        &self.data[self.start[i]..self.start[i + 1]]
    }
}

/// Whether `w` is a (non-empty) Lyndon word.
pub fn is_lyndon(w: &[Letter]) -> bool {
    if w.is_empty() {
        return false;
    }
    // Duval: w is Lyndon iff the longest Lyndon prefix factorisation is w itself.
    let n = w.len();
    let (mut i, mut j) = (0usize, 1usize);
    while j < n {
        match w[i].cmp(&w[j]) {
            std::cmp::Ordering::Less => {
                i = 0;
                j += 1;
            }
            std::cmp::Ordering::Equal => {
                i += 1;
                j += 1;
            }
            std::cmp::Ordering::Greater => return false,
        }
    }
    i == 0
}

/// Split point `k` of the standard factorisation `w = w[..k] w[k..]` (right factor the longest
/// proper Lyndon suffix), or `None` for a single letter or a non-Lyndon word.
pub fn standard_factorization(w: &[Letter]) -> Option<usize> {
    if w.len() < 2 || !is_lyndon(w) {
        return None;
    }
    // the longest proper Lyndon suffix is the smallest proper suffix
    Some(1 + min_suffix_start(&w[1..]))
}

/// All Lyndon words over `m` letters of length `1..=max_len`, in lexicographic order
/// (Duval's generation algorithm).
pub fn lyndon_words(m: usize, max_len: usize) -> Vec<Word> {
    let mut out = Vec::new();
    for_each_lyndon_word(m, max_len, |w| out.push(w.to_vec()));
    out
}

/// Visit every Lyndon word over `m` letters of length `1..=max_len` in lexicographic order,
/// without storing them.
pub fn for_each_lyndon_word(m: usize, max_len: usize, mut visit: impl FnMut(&[Letter])) {
    if m == 0 || max_len == 0 {
        return;
    }
    let top = (m - 1) as Letter;
    let mut w: Word = vec![0];
    loop {
        visit(&w);
        // Extend periodically to max_len, then strip trailing maximal letters and increment.
        let k = w.len();
        while w.len() < max_len {
            let c = w[w.len() - k];
            w.push(c);
        }
        while w.last() == Some(&top) {
            w.pop();
        }
        match w.last_mut() {
            None => break,
            Some(c) => *c += 1,
        }
    }
}

/// Where the lexicographically smallest suffix of a non-empty `s` starts: the start of the
/// last factor of its Lyndon factorization (Duval's algorithm, linear time).
///
/// ```
/// use lie_core::word::min_suffix_start;
/// assert_eq!(min_suffix_start(&[1, 0, 1, 1]), 1); // 011
/// assert_eq!(min_suffix_start(&[0, 1, 0, 1, 1]), 0); // the word itself: it is Lyndon
/// assert_eq!(min_suffix_start(&[1, 0, 0]), 2); // 0
/// ```
pub fn min_suffix_start(s: &[Letter]) -> usize {
    let n = s.len();
    let (mut i, mut last) = (0, 0);
    while i < n {
        let (mut j, mut k) = (i + 1, i);
        while j < n && s[k] <= s[j] {
            k = if s[k] < s[j] { i } else { k + 1 };
            j += 1;
        }
        while i <= k {
            last = i;
            i += j - k;
        }
    }
    last
}

/// Letter counts of a word (its multidegree) over `m` letters.
pub fn content(w: &[Letter], m: usize) -> Vec<u32> {
    let mut c = vec![0u32; m];
    for &l in w {
        c[l as usize] += 1;
    }
    c
}

/// Text of a word: `g1g1g2`.
pub fn word_to_string(w: &[Letter]) -> String {
    if w.is_empty() {
        return "1".into();
    }
    w.iter().map(|l| format!("g{}", l + 1)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute_lyndon(w: &[Letter]) -> bool {
        !w.is_empty() && (1..w.len()).all(|k| w < &[&w[k..], &w[..k]].concat()[..])
    }

    #[test]
    fn duval_matches_definition() {
        for m in 1..=3usize {
            for n in 1..=7usize {
                let words = lyndon_words(m, n);
                // sorted, distinct, all Lyndon, and complete
                assert!(words.windows(2).all(|p| p[0] < p[1]));
                assert!(words.iter().all(|w| brute_lyndon(w) && is_lyndon(w)));
                let mut count = 0;
                for len in 1..=n {
                    for code in 0..m.pow(len as u32) {
                        let w: Word = (0..len)
                            .map(|i| ((code / m.pow(i as u32)) % m) as Letter)
                            .collect();
                        if brute_lyndon(&w) {
                            count += 1;
                        }
                    }
                }
                assert_eq!(words.len(), count, "m={m} n={n}");
            }
        }
    }

    #[test]
    fn standard_factorization_is_longest_lyndon_suffix() {
        assert_eq!(standard_factorization(&[0, 0, 1]), Some(1));
        assert_eq!(standard_factorization(&[0, 0, 1, 0, 1]), Some(3));
        assert_eq!(standard_factorization(&[0]), None);
        assert_eq!(standard_factorization(&[1, 0]), None);
        // every Lyndon word to length 9 over three letters, against the definition
        for w in lyndon_words(3, 9).iter().filter(|w| w.len() > 1) {
            let longest = (1..w.len()).find(|&k| is_lyndon(&w[k..]));
            assert_eq!(standard_factorization(w), longest, "{w:?}");
        }
    }

    #[test]
    fn min_suffix_is_the_smallest_suffix() {
        for m in 1..=3usize {
            for len in 1..=8usize {
                for code in 0..m.pow(len as u32) {
                    let w: Word = (0..len)
                        .map(|i| ((code / m.pow(i as u32)) % m) as Letter)
                        .collect();
                    let smallest = (0..len).min_by(|&a, &b| w[a..].cmp(&w[b..])).unwrap();
                    assert_eq!(min_suffix_start(&w), smallest, "{w:?}");
                }
            }
        }
    }
}
