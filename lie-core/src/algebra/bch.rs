//! Baker–Campbell–Hausdorff (CBH) series, exactly, to any degree.
//!
//! `log(e^{X_{s_1}} ⋯ e^{X_{s_r}})` for a sequence of generators (`bch(m, ..)` is the sequence
//! `g1, …, gm`; [`symmetric_bch`] is `log(e^{X/2} e^Y e^{X/2})`), computed in two stages:
//!
//! 1. **Word coefficients.** For a word `w` of length n, `⟨log(e^{X_{s_1}}⋯), w⟩ =
//!    Σ_k (−1)^{k+1}/k · ⟨(e^{X_{s_1}}⋯ − 1)^k, w⟩`, and the k-th power sums over the ways to cut
//!    `w` into k non-empty blocks, each block `b` weighted by its coefficient in
//!    `e^{X_{s_1}}⋯e^{X_{s_r}}` (a sum of `1/Π p_i!`). With `R_k[j] = j! · (weight of the
//!    k-block cuttings of the prefix of length j)` every quantity is an integer:
//!    `R_k[j] = Σ_i R_{k−1}[i] · C(j, i) · W(w[i..j])`, `W(b) = |b|! · coeff(b)` a sum of
//!    multinomials. This is the nilpotent-matrix method (the entries of `(M_w − 1)^k` for the
//!    (n+1)×(n+1) unipotent matrix of `w`) organised as a prefix recursion: Lyndon words are
//!    visited in basis order (lexicographic within a degree), so consecutive words share
//!    prefixes and only the new columns are computed, in parallel chunks. One common
//!    denominator `n! · lcm(1..n)` per degree.
//! 2. **Lyndon coordinates.** `P_u = u + (larger words)` for the standard bracketing `P_u` of a
//!    Lyndon word, so in each multidegree class the Lyndon coordinates solve the unit-triangular
//!    system `c_w = h_w − Σ_{u<w} c_u ⟨P_u, w⟩`. The integers `⟨P_u, w⟩` are evaluated for all
//!    `u` at once, eight targets `w` at a time, on a flat, hash-consed tape of nodes
//!    `(u, offset)` using `⟨[P_a,P_b], v⟩ = ⟨P_a, v'⟩⟨P_b, v''⟩ − ⟨P_b, ·⟩⟨P_a, ·⟩` over the
//!    two splits of `v`; a node whose window has another content than `u` is zero, so only the
//!    groups of nodes some target's windows match are run (`bch/tape.rs`), and a `u` whose
//!    solved coordinates are all zero is not paired at all. Classes are independent and run
//!    in parallel.
//!
//! All arithmetic is integer: checked `i128`, rerun in big integers on overflow, so results are
//! exact at any degree. Hall-basis coordinates are obtained from Lyndon ones by rewriting
//! ([`crate::lie`]).
//!
//! ```
//! use lie_core::{bch, BasisKind, Rational};
//! let z = bch::bch(2, 4, BasisKind::Lyndon).unwrap();
//! assert_eq!(z.coeff_of("[g1,[[g1,g2],g2]]").unwrap(), Rational::new(1, 24));
//! let s = bch::symmetric_bch(6, BasisKind::Lyndon).unwrap();
//! assert_eq!(s.nonzero_per_degree()[1], 0); // no even-degree terms
//! ```

use crate::assoc::Series;
use crate::basis::{check_size, memory_limit, Basis, BasisKind, Elem};
use crate::exact_int::ExactInt;
use crate::lie::{LieAlgebra, LieElement};
use crate::lie_series::Numerators;
use crate::rational::{gcd_u128, Rational};
use crate::word::Letter;
use crate::LieError;
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::One;
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::Mutex;

/// Progress observer: `(stage, done, total)`.
pub type Progress<'a> = &'a (dyn Fn(&str, u64, u64) + Sync);

pub use crate::lie_series::LieSeries;

/// `log(e^{g1} e^{g2} ⋯ e^{gm})` to degree `k` in the chosen basis (BCH for m = 2).
pub fn bch(m: usize, k: usize, kind: BasisKind) -> Result<LieSeries, LieError> {
    bch_with_progress(m, k, kind, None)
}

/// [`bch`] reporting progress.
pub fn bch_with_progress(
    m: usize,
    k: usize,
    kind: BasisKind,
    progress: Option<Progress>,
) -> Result<LieSeries, LieError> {
    if m == 0 {
        return Err(LieError::NoGenerators);
    }
    let seq: Vec<Letter> = (0..m.min(255)).map(|l| l as Letter).collect();
    log_of_exponentials(&seq, m, k, kind, progress)
}

/// The symmetric BCH series `log(e^{g1/2} e^{g2} e^{g1/2})` (no even-degree terms).
pub fn symmetric_bch(k: usize, kind: BasisKind) -> Result<LieSeries, LieError> {
    let z = log_of_exponentials(&[0, 1, 0], 2, k, kind, None)?;
    // log(e^{A} e^{Y} e^{A}) with A = X/2: a term with p letters g1 scales by 2^{-p}.
    let mut coeffs = z.to_rationals();
    for (e, c) in coeffs.iter_mut().enumerate() {
        if !c.is_zero() {
            let p = z.basis().word(e).iter().filter(|&&l| l == 0).count() as i32;
            *c = &*c * &Rational::new(1, 2).pow(p).unwrap_or_default();
        }
    }
    Ok(LieSeries::from_rationals(z.basis().clone(), &coeffs))
}

/// The terms of `log(e^{g1} ⋯ e^{gm})` of one multidegree `content` (`content[l]` letters `gl`),
/// in the Lyndon basis, exactly — one class of the computation on a basis of just that content
/// and its factors ([`Basis::lyndon_of_content`]), so degrees far past what a full table needs
/// in memory: every other coefficient of the series returned is zero.
///
/// ```
/// use lie_core::{bch, Rational};
/// // ad_{g1}^4 g2 has the coefficient B_4 / 4! = −1/720
/// let z = bch::bch_of_content(2, &[4, 1]).unwrap();
/// assert_eq!(z.coeff_of("[g1,[g1,[g1,[g1,g2]]]]").unwrap(), Rational::new(-1, 720));
/// ```
pub fn bch_of_content(m: usize, content: &[usize]) -> Result<LieSeries, LieError> {
    let seq: Vec<Letter> = (0..m.min(255) as Letter).collect();
    log_of_exponentials_of_content(&seq, m, content)
}

/// [`bch_of_content`] for `log(e^{g_{s_1}} ⋯ e^{g_{s_r}})`, the letter sequence `seq` (e.g.
/// `[0, 1, 0]`: the symmetric BCH series with `g1` doubled, which has no term of even degree).
pub fn log_of_exponentials_of_content(
    seq: &[Letter],
    m: usize,
    content: &[usize],
) -> Result<LieSeries, LieError> {
    if seq.is_empty() || seq.iter().any(|&l| l as usize >= m) {
        return Err(LieError::Dimension(format!(
            "factor sequence {seq:?} must name generators below {m}"
        )));
    }
    let basis = Basis::lyndon_of_content(m, content)?;
    let k = basis.degree();
    let (numer, denom) = match lyndon_coefficients::<i128>(seq, &basis, None) {
        Some(c) => c,
        None => {
            lyndon_coefficients::<BigInt>(seq, &basis, None).expect("big integers do not overflow")
        }
    };
    let series = LieSeries::from_numerators(basis, numer, denom);
    // the factors of lower degree keep their word coefficients (no class of theirs was solved)
    let mut coeffs = series.to_rationals();
    for e in series.basis().iter() {
        if series.basis().degree_of(e) < k {
            coeffs[e] = Rational::zero();
        }
    }
    Ok(LieSeries::from_rationals(series.basis().clone(), &coeffs))
}

/// `log(e^{g_{s_1}} ⋯ e^{g_{s_r}})` for the letter sequence `seq` over `m` generators.
pub fn log_of_exponentials(
    seq: &[Letter],
    m: usize,
    k: usize,
    kind: BasisKind,
    progress: Option<Progress>,
) -> Result<LieSeries, LieError> {
    check_size(m, k, 96, memory_limit())?;
    if seq.is_empty() || seq.iter().any(|&l| l as usize >= m) {
        return Err(LieError::Dimension(format!(
            "factor sequence {seq:?} must name generators below {m}"
        )));
    }
    if k > 62 {
        return Err(LieError::TooLarge {
            what: format!("BCH to degree {k}"),
            elements: crate::basis::truncated_dimension(m, k).unwrap_or(u128::MAX),
            bytes: u128::MAX,
            limit: memory_limit(),
        });
    }
    let lyndon = Basis::new(BasisKind::Lyndon, m, k)?;
    let (numer, denom) = match lyndon_coefficients::<i128>(seq, &lyndon, progress) {
        Some(c) => c,
        None => lyndon_coefficients::<BigInt>(seq, &lyndon, progress)
            .expect("big integers do not overflow"),
    };
    let series = LieSeries::from_numerators(lyndon, numer, denom);
    match kind {
        BasisKind::Lyndon => Ok(series),
        BasisKind::Hall => lyndon_to_hall(&series, progress),
    }
}

/// Rewrite a Lyndon-basis series into the Philip Hall basis.
pub fn lyndon_to_hall(
    series: &LieSeries,
    progress: Option<Progress>,
) -> Result<LieSeries, LieError> {
    let b = series.basis();
    let mut hall = LieAlgebra::with(BasisKind::Hall, b.generators(), b.degree())?;
    if let Some(p) = progress {
        p("rewriting into the Hall basis", 0, 1);
    }
    let mut memo = crate::fxhash::FxHashMap::default();
    let x = lyndon_series_to_hall(&mut hall, b, &series.to_element(), &mut memo);
    let mut coeffs = vec![Rational::zero(); hall.basis().len()];
    for (e, c) in x.iter() {
        coeffs[e] = c.clone();
    }
    if let Some(p) = progress {
        p("rewriting into the Hall basis", 1, 1);
    }
    Ok(LieSeries::from_rationals(hall.basis().clone(), &coeffs))
}

/// Rewrite a Lyndon-basis element into the Hall basis, factoring out left factors:
/// `Σ_l c_l [P_{l'}, P_{l''}] = Σ_a [hall(P_a), hall(Σ_{l' = a} c_l P_{l''})]`, so each distinct left
/// factor costs one bracket instead of one per term.
fn lyndon_series_to_hall(
    hall: &mut LieAlgebra,
    lyndon: &Basis,
    x: &LieElement,
    memo: &mut crate::fxhash::FxHashMap<Elem, LieElement>,
) -> LieElement {
    let mut out = LieElement::zero();
    let mut by_left: std::collections::BTreeMap<Elem, LieElement> =
        std::collections::BTreeMap::new();
    for (e, c) in x.iter() {
        match lyndon.node(e).children {
            // generators are listed first, in the same order, in both bases
            None => out.add_term(e, c),
            Some((a, b)) => by_left.entry(a).or_default().add_term(b, c),
        }
    }
    for (a, y) in by_left {
        let ha = match memo.get(&a) {
            Some(h) => h.clone(),
            None => {
                let h = lyndon_series_to_hall(
                    hall,
                    lyndon,
                    &LieElement::basis(a, Rational::one()),
                    memo,
                );
                memo.insert(a, h.clone());
                h
            }
        };
        let hy = lyndon_series_to_hall(hall, lyndon, &y, memo);
        out.add_scaled(&hall.bracket(&ha, &hy), &Rational::one());
    }
    out
}

/// The group law of the free nilpotent group: `log(e^{Φ_1} ⋯ e^{Φ_s})` for Lie elements `Φ_i`
/// of `alg`, truncated at the algebra's degree, computed in the truncated associative algebra.
pub fn log_product(alg: &mut LieAlgebra, factors: &[LieElement]) -> Result<LieElement, LieError> {
    let k = alg.basis().degree();
    let mut prod = Series::one(k);
    for f in factors {
        prod = &prod * &Series::from_lie(alg, f, k).exp()?;
    }
    prod.log()?.to_lie(alg)
}

mod tape;
mod words;
use words::{binomials, block_weight, word_numerators};
mod triangular;
use triangular::solve_class;

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

fn lyndon_coefficients<T: ExactInt>(
    seq: &[Letter],
    basis: &Basis,
    progress: Option<Progress>,
) -> Option<(Numerators, Vec<BigInt>)> {
    let m = basis.generators();
    let k = basis.degree();
    if let Some(p) = progress {
        p("word coefficients", 0, k as u64);
    }
    let h = word_numerators::<T>(seq, basis)?;
    // classes of top degree by content, each in lexicographic (= basis) order; the lower
    // degrees are solved along their chains (see `solve_class_with`), except g1 itself
    let mut classes: Vec<Vec<Elem>> = Vec::new();
    let mut by_content: HashMap<Vec<u32>, usize> = HashMap::new();
    for e in basis.of_degree(k) {
        let key = crate::word::content(&basis.lyndon_words()[e], m);
        let slot = *by_content.entry(key).or_insert_with(|| {
            classes.push(Vec::new());
            classes.len() - 1
        });
        classes[slot].push(e);
    }
    if k > 1 {
        classes.push(vec![0]);
    }
    // biggest classes first for load balance
    classes.sort_by_key(|c| std::cmp::Reverse(c.len()));
    let total = classes.len() as u64;
    let done = std::sync::atomic::AtomicU64::new(0);
    let h = Mutex::new(h);
    let solved: Option<Vec<()>> = classes
        .par_iter()
        .with_max_len(1)
        .map(|class| {
            let r = solve_class(basis, class, &h);
            if let Some(p) = progress {
                let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                p("Lyndon coordinates", n, total);
            }
            r
        })
        .collect();
    drop(classes);
    solved?;
    // the solved numerators have overwritten the word numerators in place
    let h = h
        .into_inner()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let denominators: Vec<BigInt> = (0..=k)
        .map(|n| {
            let (mut f, mut l) = (BigInt::one(), BigInt::one());
            for i in 1..=n {
                f *= i;
                l = l.lcm(&BigInt::from(i));
            }
            f * l
        })
        .collect();
    Some((T::pack(h), denominators))
}

/// Word coefficient `⟨log(e^{g_{s_1}}⋯), w⟩` for one word (the stage-1 recursion on its own);
/// useful for spot checks of single coefficients at very high degree.
pub fn word_coefficient(seq: &[Letter], w: &[Letter]) -> Rational {
    let n = w.len();
    if n == 0 {
        return Rational::zero();
    }
    let binom = binomials(n);
    let mut rows: Vec<Vec<BigInt>> = vec![vec![BigInt::one()]];
    for j in 1..=n {
        let mut row = vec![BigInt::from(0); j + 1];
        for i in (0..j).rev() {
            let wt = block_weight::<BigInt>(seq, &w[i..j], &binom).expect("big integers");
            if num_traits::Zero::is_zero(&wt) {
                break;
            }
            let coef = wt * BigInt::from(binom[j][i]);
            for kk in 1..=i + 1 {
                row[kk] += &rows[i][kk - 1] * &coef;
            }
        }
        rows.push(row);
    }
    let mut f = BigInt::one();
    for i in 2..=n {
        f *= i;
    }
    (1..=n)
        .map(|kk| {
            let sign = if kk % 2 == 1 { 1 } else { -1 };
            Rational::from_bigints(&rows[n][kk] * sign, &f * kk)
        })
        .sum()
}

#[cfg(test)]
mod tests;
