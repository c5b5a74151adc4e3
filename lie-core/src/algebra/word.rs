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
/// i-th word as a slice. Consecutive words of equal length form a *run* that needs no
/// offsets: a basis (words sorted by degree) is `k` runs, whatever its size.
///
/// ```
/// use lie_core::word::Words;
/// let mut w = Words::default();
/// w.extend_run(2, &[0, 1, 1, 0]); // two words of length 2
/// w.push(&[0, 0, 1]);
/// assert_eq!((w.len(), &w[1], &w[2]), (3, &[1u8, 0][..], &[0u8, 0, 1][..]));
/// ```
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Words {
    data: Vec<Letter>,
    runs: Vec<WordRun>,
    count: usize,
}

/// Words `first..` of length `len`, starting at `data[offset]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct WordRun {
    first: usize,
    offset: usize,
    len: usize,
}

impl Words {
    /// Room for `letters` letters in all, reserved up front.
    pub fn with_capacity(letters: usize) -> Self {
        Words {
            data: Vec::with_capacity(letters),
            ..Words::default()
        }
    }
    /// Pack a list of words.
    pub fn from_words<'a>(words: impl IntoIterator<Item = &'a Word>) -> Self {
        let mut out = Words::default();
        for w in words {
            out.push(w);
        }
        out.data.shrink_to_fit();
        out
    }
    /// Append one word (the empty word too).
    pub fn push(&mut self, w: &[Letter]) {
        self.start_run(w.len());
        self.data.extend_from_slice(w);
        self.count += 1;
    }
    /// Append the words of length `len ≥ 1` laid out back to back in `letters`; a trailing
    /// part shorter than `len` is left out.
    pub fn extend_run(&mut self, len: usize, letters: &[Letter]) {
        let n = letters.len().checked_div(len).unwrap_or(0);
        if n == 0 {
            return;
        }
        self.start_run(len);
        self.data.extend_from_slice(&letters[..n * len]);
        self.count += n;
    }
    fn start_run(&mut self, len: usize) {
        if self.runs.last().map(|r| r.len) != Some(len) {
            self.runs.push(WordRun {
                first: self.count,
                offset: self.data.len(),
                len,
            });
        }
    }
    /// The last run that starts at or before word `i < len`. The last few runs are tried
    /// first: in a basis (one run per degree) they hold most words, as the number of Lyndon
    /// words grows about m-fold per degree, so this takes about two steps; the others are
    /// searched by halves.
    #[inline]
    fn run_of(&self, i: usize) -> &WordRun {
        const TAIL: usize = 4;
        let head = self.runs.len().saturating_sub(TAIL);
        match self.runs[head..].iter().rev().find(|r| r.first <= i) {
            Some(r) => r,
            None => &self.runs[self.runs[..head].partition_point(|r| r.first <= i) - 1],
        }
    }
    /// Number of words.
    pub fn len(&self) -> usize {
        self.count
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }
}

impl std::ops::Index<usize> for Words {
    type Output = [Letter];
    #[inline]
    fn index(&self, i: usize) -> &[Letter] {
        assert!(i < self.count, "word {i} of {}", self.count);
        let r = self.run_of(i);
        let at = r.offset + (i - r.first) * r.len;
        &self.data[at..at + r.len]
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
    use proptest::prelude::*;

    proptest! {
        /// Packed words read back as the list they were packed from, whatever the mix of
        /// lengths (empty words, runs of one length, alternations), pushed one by one or in
        /// runs.
        #[test]
        fn words_read_back(list in prop::collection::vec(prop::collection::vec(0u8..3, 0..5), 0..40)) {
            let packed = Words::from_words(&list);
            prop_assert_eq!(packed.len(), list.len());
            for (i, w) in list.iter().enumerate() {
                prop_assert_eq!(&packed[i], &w[..]);
            }
            let mut by_runs = Words::default();
            for chunk in list.chunk_by(|a, b| a.len() == b.len()) {
                match chunk[0].len() {
                    0 => chunk.iter().for_each(|w| by_runs.push(w)),
                    len => by_runs.extend_run(len, &chunk.concat()),
                }
            }
            prop_assert_eq!(by_runs, packed);
        }
    }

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
