//! Stage 1 of the BCH computation: the word coefficients `h_w · n! · lcm(1..n)` of the Lyndon
//! words, by the prefix recursion over the blocks of each word (see [`super`]).

use super::*;

/// The factors `lcm(1..n) / kk` of one degree `n` (`kk = 0..=n`, 0 at `kk = 0`), also as `i64`
/// and with their largest bit length where they are machine integers.
struct LcmOverK<T> {
    exact: Vec<T>,
    small: Option<Vec<i64>>,
    bits: Option<u32>,
}

/// `Σ_kk (−1)^{kk+1} R_kk[n] · lcm(1..n)/kk`, the word's numerator; without overflow checks
/// when the bit lengths prove that its at most n terms stay below 2^126.
fn numerator<T: ExactInt>(row: &[T], row_bits: u32, l: &LcmOverK<T>) -> Option<T> {
    let room = 126 - (usize::BITS - row.len().leading_zeros());
    let fits = l.bits.and_then(|b| b.checked_add(row_bits));
    let mut num = T::zero();
    match (fits, &l.small) {
        (Some(b), Some(small)) if b <= room => {
            for (kk, (r, &d)) in row.iter().zip(small).enumerate().skip(1) {
                num.sub_mul_unchecked(r, if kk % 2 == 1 { -d } else { d });
            }
        }
        _ => {
            for (kk, (r, d)) in row.iter().zip(&l.exact).enumerate().skip(1) {
                if r.is_zero() {
                    continue;
                }
                let term = r.mul(d)?;
                num = if kk % 2 == 1 {
                    num.add(&term)?
                } else {
                    num.sub(&term)?
                };
            }
        }
    }
    Some(num)
}

pub(super) fn binomials(n: usize) -> Vec<Vec<u128>> {
    let mut c = vec![vec![0u128; n + 1]; n + 1];
    for i in 0..=n {
        c[i][0] = 1;
        for j in 1..=i {
            c[i][j] = c[i - 1][j - 1].saturating_add(if j < i { c[i - 1][j] } else { 0 });
        }
    }
    c
}

/// `W(b) = |b|! · coeff(b, e^{X_{s_0}} ⋯ e^{X_{s_{r-1}}})`, a sum over the ways to split `b`
/// into runs `X_{s_f}^{p_f}` of multinomials `|b|! / Π p_f!`.
pub(super) fn block_weight<T: ExactInt>(
    seq: &[Letter],
    b: &[Letter],
    binom: &[Vec<u128>],
) -> Option<T> {
    if b.is_empty() {
        return T::from_u128(1);
    }
    let Some((&first, rest)) = seq.split_first() else {
        return Some(T::zero());
    };
    let run = b.iter().take_while(|&&l| l == first).count();
    let mut total = T::zero();
    for p in 0..=run {
        let w = block_weight::<T>(rest, &b[p..], binom)?;
        if !w.is_zero() {
            total = total.add(&w.mul(&T::from_u128(binom[b.len()][p])?)?)?;
        }
    }
    Some(total)
}

/// Block weights `W(w[i..j])` for `i = j-1, j-2, …` down to the first non-admissible block.
fn block_weights<T: ExactInt>(
    seq: &[Letter],
    w: &[Letter],
    j: usize,
    binom: &[Vec<u128>],
    out: &mut Vec<T>,
) -> Option<()> {
    out.clear();
    let increasing = seq.windows(2).all(|p| p[0] < p[1]);
    if !increasing {
        for i in (0..j).rev() {
            let wt = block_weight::<T>(seq, &w[i..j], binom)?;
            if wt.is_zero() {
                break; // a block with a non-admissible suffix is not admissible
            }
            out.push(wt);
        }
        return Some(());
    }
    // Strictly increasing factor letters: admissible blocks are non-decreasing words over seq,
    // weighted by the multinomial |b|! / Π (run lengths)!, updated as the block grows left.
    if !seq.contains(&w[j - 1]) {
        return Some(());
    }
    let mut wt = T::from_u128(1)?;
    let mut first_run = 1u64;
    out.push(wt.clone());
    for i in (0..j - 1).rev() {
        let (c, next) = (w[i], w[i + 1]);
        let len = (j - i) as u64;
        if c == next {
            first_run += 1;
            wt = wt.mul_i64(len as i64)?.div_exact(first_run);
        } else if c < next && seq.contains(&c) {
            first_run = 1;
            wt = wt.mul_i64(len as i64)?;
        } else {
            break;
        }
        out.push(wt.clone());
    }
    Some(())
}

/// Integers `h_w · n! · lcm(1..n)` for every element of the Lyndon basis, `n = |w|`.
pub(super) fn word_numerators<T: ExactInt>(seq: &[Letter], basis: &Basis) -> Option<Vec<T>> {
    let k = basis.degree();
    let binom = binomials(k);
    let binom_t: Vec<Vec<T>> = binom
        .iter()
        .map(|row| {
            row.iter()
                .map(|&b| T::from_u128(b))
                .collect::<Option<Vec<T>>>()
        })
        .collect::<Option<_>>()?;
    // lcm(1..n) / kk, as T
    let mut lcm = 1u128;
    let mut l_over_k: Vec<LcmOverK<T>> = Vec::with_capacity(k + 1);
    for n in 0..=k as u128 {
        lcm = lcm / gcd_u128(lcm, n.max(1)) * n.max(1);
        let exact: Vec<T> = (0..=n)
            .map(|kk| lcm.checked_div(kk).map_or(Some(T::zero()), T::from_u128))
            .collect::<Option<_>>()?;
        let small = exact.iter().map(T::small).collect();
        let bits = T::bits_of(&exact);
        l_over_k.push(LcmOverK { exact, small, bits });
    }
    let tables = Tables {
        seq,
        binom: &binom,
        binom_t: &binom_t,
        l_over_k: &l_over_k,
    };
    // Within a degree the basis is in lexicographic order, so consecutive words share
    // prefixes: each chunk of the top degree runs the prefix recursion on its own (only its
    // first word starts from scratch), in parallel, straight into its slice of the result.
    // The lower degrees come along: a Lyndon word u other than the largest letter z is a
    // prefix of the top-degree Lyndon word u z^r, so its row is computed there, and the
    // Lyndon prefixes met are recorded (about 45 % of stage 1 was the lower degrees' own
    // recursion). The words no top-degree word starts with are then done on their own.
    let top = basis.of_degree(basis.degree());
    let chunk = top
        .len()
        .div_ceil(8 * rayon::current_num_threads())
        .max(256);
    let mut out = vec![T::zero(); basis.len()];
    let (lower, upper) = out.split_at_mut(top.start);
    let found = Mutex::new((lower, vec![false; top.start]));
    upper
        .par_chunks_mut(chunk)
        .enumerate()
        .try_for_each(|(c, part)| {
            let mut prefixes = Vec::new();
            chunk_numerators(
                &tables,
                basis,
                top.start + c * chunk,
                part,
                Some(&mut prefixes),
            )?;
            let mut found = lock(&found);
            let (lower, seen) = &mut *found;
            for (e, v) in prefixes {
                (lower[e], seen[e]) = (v, true);
            }
            Some(())
        })?;
    let (lower, seen) = found.into_inner().unwrap_or_else(|p| p.into_inner());
    for e in (0..top.start).filter(|&e| !seen[e]) {
        chunk_numerators(&tables, basis, e, &mut lower[e..=e], None)?;
    }
    Some(out)
}

/// What every chunk of [`word_numerators`] shares: the factor sequence, binomials and the
/// `lcm(1..n) / kk` factors.
struct Tables<'a, T> {
    seq: &'a [Letter],
    binom: &'a [Vec<u128>],
    binom_t: &'a [Vec<T>],
    l_over_k: &'a [LcmOverK<T>],
}

/// The word numerators of the basis elements `first..first + out.len()` into `out`, by the
/// prefix recursion; with `prefixes`, also `(element, numerator)` of every shorter prefix met
/// on the way that is itself an element of the basis.
fn chunk_numerators<T: ExactInt>(
    t: &Tables<T>,
    basis: &Basis,
    first: Elem,
    out: &mut [T],
    mut prefixes: Option<&mut Vec<(Elem, T)>>,
) -> Option<()> {
    let k = basis.degree();
    let words = basis.lyndon_words();
    // the prefixes looked up are non-decreasing per degree (the words are sorted): the search
    // goes on from the last hit
    let mut cursor: Vec<Option<Elem>> = vec![None; k + 1];
    // rows[j][kk] = R_kk[j] for the current word's prefix of length j.
    let mut rows: Vec<Vec<T>> = (0..=k).map(|j| vec![T::zero(); j + 1]).collect();
    rows[0][0] = T::from_u128(1)?;
    // row_bits[j]: the largest bit length in rows[j] (u32::MAX for big integers)
    let mut row_bits: Vec<u32> = vec![0; k + 1];
    row_bits[0] = 1;
    let mut prev: &[Letter] = &[];
    let mut weights: Vec<T> = Vec::with_capacity(k);
    for (i, slot) in out.iter_mut().enumerate() {
        let w = &words[first + i];
        let common = prev
            .iter()
            .zip(w.iter())
            .take_while(|(a, b)| a == b)
            .count();
        #[allow(clippy::needless_range_loop)]
        for j in common + 1..=w.len() {
            block_weights(t.seq, w, j, t.binom, &mut weights)?;
            let (done, rest) = rows.split_at_mut(j);
            let row = &mut rest[0];
            row.iter_mut().for_each(|r| *r = T::zero());
            // each entry of the row sums at most j products: below 2^126 when every product
            // is below 2^(126 − bits(j)), then no check is needed
            let room = 126 - (usize::BITS - j.leading_zeros());
            for (step, wt) in weights.iter().enumerate() {
                let i = j - 1 - step;
                let coef = wt.mul(&t.binom_t[j][i])?;
                let fits = coef.bits().and_then(|b| row_bits[i].checked_add(b));
                match (fits, coef.small()) {
                    (Some(b), Some(d)) if b <= room => {
                        for (kk, src) in done[i].iter().enumerate() {
                            row[kk + 1].sub_mul_unchecked(src, -d);
                        }
                    }
                    _ => {
                        for (kk, src) in done[i].iter().enumerate() {
                            if !src.is_zero() {
                                row[kk + 1] = row[kk + 1].add(&src.mul(&coef)?)?;
                            }
                        }
                    }
                }
            }
            row_bits[j] = T::bits_of(row).unwrap_or(u32::MAX);
            if let Some(found) = prefixes.as_deref_mut() {
                if j < w.len() && crate::word::is_lyndon(&w[..j]) {
                    if let Some(e) = find_prefix(basis, &w[..j], &mut cursor[j]) {
                        found.push((e, numerator(&rows[j], row_bits[j], &t.l_over_k[j])?));
                    }
                }
            }
        }
        let n = w.len();
        *slot = numerator(&rows[n], row_bits[n], &t.l_over_k[n])?;
        prev = w;
    }
    Some(())
}

/// The element whose Lyndon word is `p`, if the basis has it: searched from `cursor` (the last
/// hit of this degree; the words of a degree are sorted and the `p` asked for never decrease).
fn find_prefix(basis: &Basis, p: &[Letter], cursor: &mut Option<Elem>) -> Option<Elem> {
    let words = basis.lyndon_words();
    let degree = basis.of_degree(p.len());
    let mut e = match *cursor {
        Some(e) => e,
        None => {
            let (mut lo, mut hi) = (degree.start, degree.end);
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if &words[mid] < p {
                    lo = mid + 1;
                } else {
                    hi = mid;
                }
            }
            lo
        }
    };
    while e < degree.end && &words[e] < p {
        e += 1;
    }
    *cursor = Some(e);
    (e < degree.end && &words[e] == p).then_some(e)
}
