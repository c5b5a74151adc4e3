//! The Lyndon basis of one multidegree: the Lyndon words with a given letter content and their
//! standard factors — all that one class of the BCH computation reads ([`crate::bch::bch_of_content`]),
//! so a class of a degree whose full basis would not fit in memory can still be computed.

use super::{Basis, Letter};
use crate::LieError;
use std::collections::BTreeSet;

/// The most arrangements of a content enumerated (each is tested for being a Lyndon word).
pub const MAX_ARRANGEMENTS: u128 = 20_000_000;

impl Basis {
    /// The Lyndon words with `content[l]` letters `l` (in lexicographic order), their standard
    /// factors, and every generator.
    ///
    /// ```
    /// use lie_core::basis::Basis;
    /// let b = Basis::lyndon_of_content(2, &[3, 2]).unwrap();
    /// // degree 5 with three g1 and two g2: g1 g1 g2 g1 g2 and g1 g1 g1 g2 g2
    /// assert_eq!(b.of_degree(5).len(), 2);
    /// assert_eq!(b.tree(b.of_degree(5).start).to_string(), "[g1,[g1,[[g1,g2],g2]]]");
    /// ```
    pub fn lyndon_of_content(m: usize, content: &[usize]) -> Result<Self, LieError> {
        let k: usize = content.iter().sum();
        if content.len() != m || m == 0 || m > 254 {
            return Err(LieError::Dimension(format!(
                "a content names a count for each of the {m} generators (got {content:?})"
            )));
        }
        if k == 0 {
            return Err(LieError::ZeroDegree);
        }
        if k > 62 {
            return Err(LieError::Dimension(format!(
                "content {content:?} has degree {k}, above the supported 62"
            )));
        }
        let arrangements = multinomial(content);
        if arrangements > MAX_ARRANGEMENTS {
            return Err(LieError::Dimension(format!(
                "content {content:?} has {arrangements} arrangements to test, over the limit of {MAX_ARRANGEMENTS}"
            )));
        }
        let mut sets: Vec<BTreeSet<Vec<Letter>>> = vec![BTreeSet::new(); k + 1];
        sets[1] = (0..m as Letter).map(|l| vec![l]).collect();
        let mut w: Vec<Letter> = content
            .iter()
            .enumerate()
            .flat_map(|(l, &c)| std::iter::repeat_n(l as Letter, c))
            .collect();
        loop {
            if is_lyndon(&w) {
                add_with_factors(&w, &mut sets);
            }
            if !next_permutation(&mut w) {
                break;
            }
        }
        let by_len = sets
            .into_iter()
            .map(|set| set.into_iter().flatten().collect())
            .collect();
        Ok(Self::from_lyndon_words(m, k, by_len))
    }
}

/// `n! / Π c_l!` (saturating).
fn multinomial(content: &[usize]) -> u128 {
    let mut r: u128 = 1;
    let mut n: u128 = 0;
    for &c in content {
        for i in 1..=c as u128 {
            n += 1;
            r = r.saturating_mul(n) / i;
        }
    }
    r
}

/// A word is Lyndon when it is smaller than each of its proper suffixes.
fn is_lyndon(w: &[Letter]) -> bool {
    (1..w.len()).all(|i| w < &w[i..])
}

/// Add `w` and, recursively, its standard factors `w = u v` (`v` the least proper suffix).
fn add_with_factors(w: &[Letter], sets: &mut [BTreeSet<Vec<Letter>>]) {
    if w.len() < 2 || !sets[w.len()].insert(w.to_vec()) {
        return;
    }
    let s = (2..w.len()).fold(1, |best, i| if w[i..] < w[best..] { i } else { best });
    add_with_factors(&w[..s], sets);
    add_with_factors(&w[s..], sets);
}

/// The next arrangement in lexicographic order (false after the last).
fn next_permutation(w: &mut [Letter]) -> bool {
    let Some(i) = (1..w.len()).rev().find(|&i| w[i - 1] < w[i]) else {
        return false;
    };
    let j = (i..w.len())
        .rev()
        .find(|&j| w[j] > w[i - 1])
        .expect("w[i] qualifies");
    w.swap(i - 1, j);
    w[i..].reverse();
    true
}
