//! The truncated tensor algebra in floating point: a faithful representation of the free
//! step-k nilpotent group on m generators, used for fast numeric products of exponentials,
//! for real-input synthesis, and as the independent side of symbolic-versus-numeric tests.
//!
//! A tensor is the dense vector of coefficients of all words of length ≤ k (word `w` of length
//! n at `offset[n] + Σ w_i m^{n-1-i}`).
//!
//! ```
//! use lie_core::tensor::TensorAlgebra;
//! use lie_core::BasisKind;
//! let t = TensorAlgebra::new(2, 3, BasisKind::Hall).unwrap();
//! // e^{a g1} e^{b g2} e^{-a g1} e^{-b g2} = exp(ab [g1,g2] + …)
//! let (a, b) = (0.3, -0.7);
//! let s = t.flow_product(&[(0, a), (1, b), (0, -a), (1, -b)]);
//! let z = t.hall_coordinates(&t.log(&s));
//! assert!((z[2] - a * b).abs() < 1e-15);
//! ```

use crate::basis::{Basis, BasisKind};
use crate::lie::{LieAlgebra, LieElement};
use crate::word::Letter;
use crate::LieError;

/// Dimensions and the precomputed expansions of a basis.
#[derive(Clone, Debug)]
pub struct TensorAlgebra {
    m: usize,
    k: usize,
    offset: Vec<usize>,
    basis: Basis,
    /// expansion of each basis element (dense tensors)
    expansions: Vec<Vec<f64>>,
    /// per Lyndon element `u` (of the Lyndon basis): its word index and the list of
    /// `(v, ⟨P_v, u⟩)` for Lyndon `v < u` of the same degree with nonzero pairing
    lyndon_rows: Vec<(usize, Vec<(usize, f64)>)>,
    /// Lyndon coordinates → this basis' coordinates (identity when the basis is Lyndon)
    to_basis: Option<Vec<Vec<(usize, f64)>>>,
    /// per word index: its last letter (`u8::MAX` for the empty word) and the index of the
    /// word without it, so that flows strip letters by table lookup, not division
    last_letter: Vec<u8>,
    prefix: Vec<u32>,
    /// per basis element `B`: for p = 1, 2, … while p·deg B ≤ k, the nonzero entries
    /// `(code of word u, ⟨B^p, u⟩ / p!)` of `B^p / p!` (all of degree p·deg B)
    exp_terms: Vec<Vec<Vec<(usize, f64)>>>,
}

impl TensorAlgebra {
    /// The algebra for `m` generators and step `k`, with coordinates in `kind`.
    pub fn new(m: usize, k: usize, kind: BasisKind) -> Result<Self, LieError> {
        crate::basis::check_size(m, k, 8, 1 << 30)?;
        let words_total: u128 = (0..=k as u32).map(|d| (m as u128).pow(d)).sum();
        if words_total > (1 << 24) {
            return Err(LieError::TooLarge {
                what: format!("tensor algebra of {m} generators to degree {k}"),
                elements: words_total,
                bytes: words_total * 8,
                limit: 8 << 24,
            });
        }
        let mut offset = vec![0usize; k + 2];
        for d in 0..=k {
            offset[d + 1] = offset[d] + m.pow(d as u32);
        }
        let basis = Basis::new(kind, m, k)?;
        let lyndon = Basis::new(BasisKind::Lyndon, m, k)?;
        let mut t = TensorAlgebra {
            m,
            k,
            offset,
            basis,
            expansions: Vec::new(),
            lyndon_rows: Vec::new(),
            to_basis: None,
            last_letter: Vec::new(),
            prefix: Vec::new(),
            exp_terms: Vec::new(),
        };
        (t.last_letter, t.prefix) = strip_tables(&t);
        t.expansions = expansions(&t, &t.basis);
        t.exp_terms = exp_terms(&t);
        let lyn_exp = if kind == BasisKind::Lyndon {
            t.expansions.clone()
        } else {
            expansions(&t, &lyndon)
        };
        for d in 1..=k {
            for u in lyndon.of_degree(d) {
                let wu = t.word_index(&lyndon.lyndon_words()[u]);
                let row = lyndon.of_degree(d).take_while(|&v| v < u).filter_map(|v| {
                    let x = lyn_exp[v][wu];
                    (x != 0.0).then_some((v, x))
                });
                t.lyndon_rows.push((wu, row.collect()));
            }
        }
        if kind != BasisKind::Lyndon {
            let mut alg = LieAlgebra::new(t.basis.clone());
            let table = alg.conversion_table(&lyndon)?;
            t.to_basis = Some(
                table
                    .iter()
                    .map(|x| x.iter().map(|(e, c)| (e, c.to_f64())).collect())
                    .collect(),
            );
        }
        Ok(t)
    }

    /// Number of generators.
    pub fn generators(&self) -> usize {
        self.m
    }
    /// Step k.
    pub fn degree(&self) -> usize {
        self.k
    }
    /// The coordinate basis.
    pub fn basis(&self) -> &Basis {
        &self.basis
    }
    /// Length of a dense tensor.
    pub fn len(&self) -> usize {
        self.offset[self.k + 1]
    }
    /// Whether the algebra is trivial (never).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Index of a word.
    pub fn word_index(&self, w: &[Letter]) -> usize {
        self.offset[w.len()] + w.iter().fold(0usize, |acc, &l| acc * self.m + l as usize)
    }
    /// The unit.
    pub fn one(&self) -> Vec<f64> {
        let mut x = vec![0.0; self.len()];
        x[0] = 1.0;
        x
    }
    /// Truncated product.
    pub fn mul(&self, a: &[f64], b: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.len()];
        for da in 0..=self.k {
            let ra = self.offset[da]..self.offset[da + 1];
            for db in 0..=self.k - da {
                let nb = self.m.pow(db as u32);
                let base = self.offset[da + db];
                for (ia, &x) in a[ra.clone()].iter().enumerate() {
                    if x == 0.0 {
                        continue;
                    }
                    let dst = &mut out[base + ia * nb..base + (ia + 1) * nb];
                    for (o, &y) in dst.iter_mut().zip(&b[self.offset[db]..self.offset[db + 1]]) {
                        *o += x * y;
                    }
                }
            }
        }
        out
    }
    /// `x · e^{t g_l}` in place (a flow along generator `l` for time `t`, after `x`).
    pub fn mul_exp_generator(&self, x: &mut [f64], l: Letter, t: f64) {
        // (x e^{t g})_{w g^j} += x_w t^j / j!, processed from long words down so that updates
        // read only unmodified shorter entries
        for idx in (1..self.len()).rev() {
            if self.last_letter[idx] != l {
                continue;
            }
            // strip trailing copies of letter l: w = w' l^j
            let (mut c, mut coef, mut add, mut j) = (idx, 1.0, 0.0, 1.0);
            loop {
                c = self.prefix[c] as usize;
                coef *= t / j;
                add += coef * x[c];
                if self.last_letter[c] != l {
                    break;
                }
                j += 1.0;
            }
            x[idx] += add;
        }
    }
    /// The least degree `d ≥ 1` with a nonzero coefficient in `x` (`k + 1` when none).
    fn low_degree(&self, x: &[f64]) -> usize {
        (1..=self.k)
            .find(|&d| {
                x[self.offset[d]..self.offset[d + 1]]
                    .iter()
                    .any(|&v| v != 0.0)
            })
            .unwrap_or(self.k + 1)
    }
    /// Product of flows `e^{t_1 g_{l_1}} ⋯` (leftmost first), from the unit.
    pub fn flow_product(&self, flows: &[(Letter, f64)]) -> Vec<f64> {
        let mut x = self.one();
        for &(l, t) in flows {
            self.mul_exp_generator(&mut x, l, t);
        }
        x
    }
    /// `exp(x)` for `x` without constant term.
    pub fn exp(&self, x: &[f64]) -> Vec<f64> {
        let mut result = self.one();
        let mut term = self.one();
        // x^n has no terms below degree n·low: it vanishes in the truncation once n·low > k
        for n in 1..=self.k / self.low_degree(x) {
            term = self.mul(&term, x);
            term.iter_mut().for_each(|v| *v /= n as f64);
            result.iter_mut().zip(&term).for_each(|(r, t)| *r += t);
        }
        result
    }
    /// `log(x)` for `x` with constant term 1.
    pub fn log(&self, x: &[f64]) -> Vec<f64> {
        let mut y = x.to_vec();
        y[0] -= 1.0;
        let mut result = vec![0.0; self.len()];
        let mut power = self.one();
        for n in 1..=self.k / self.low_degree(&y) {
            power = self.mul(&power, &y);
            let c = if n % 2 == 1 { 1.0 } else { -1.0 } / n as f64;
            result.iter_mut().zip(&power).for_each(|(r, p)| *r += c * p);
        }
        result
    }
    /// Expansion of Lie coordinates `Σ z_i B_i`.
    pub fn from_coordinates(&self, z: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.len()];
        for (zi, e) in z.iter().zip(&self.expansions) {
            if *zi != 0.0 {
                out.iter_mut().zip(e).for_each(|(o, x)| *o += zi * x);
            }
        }
        out
    }
    /// Expansion of an exact Lie element.
    pub fn from_lie(&self, x: &LieElement) -> Vec<f64> {
        let mut z = vec![0.0; self.basis.len()];
        for (e, c) in x.iter() {
            z[e] = c.to_f64();
        }
        self.from_coordinates(&z)
    }
    /// Coordinates in the basis of a Lie polynomial given as a tensor (its Lyndon coordinates
    /// by the triangular system `P_u = u + larger words`, then the exact change of basis).
    pub fn hall_coordinates(&self, x: &[f64]) -> Vec<f64> {
        let mut lyn = vec![0.0; self.lyndon_rows.len()];
        for (u, (wu, row)) in self.lyndon_rows.iter().enumerate() {
            let mut c = x[*wu];
            for &(v, p) in row {
                c -= lyn[v] * p;
            }
            lyn[u] = c;
        }
        match &self.to_basis {
            None => lyn,
            Some(table) => {
                let mut out = vec![0.0; self.basis.len()];
                for (c, row) in lyn.iter().zip(table) {
                    for &(e, t) in row {
                        out[e] += c * t;
                    }
                }
                out
            }
        }
    }
    /// `x · e^{t B_i}` in place, for basis element `i`: `e^{tB} = Σ_p t^p B^p / p!` has
    /// few terms (`p·deg B ≤ k`) and few words, and `(x B^p)_{w u} = x_w (B^p)_u` reads only
    /// words shorter than those it writes, so degrees are updated from the top down.
    pub fn mul_exp_basis(&self, x: &mut [f64], i: usize, t: f64) {
        let terms = &self.exp_terms[i];
        let deg = self.basis.degree_of(i);
        for d in (1..=self.k).rev() {
            let mut tp = 1.0;
            for (p, entries) in terms.iter().enumerate() {
                tp *= t;
                let dp = (p + 1) * deg;
                if dp > d {
                    break;
                }
                // words w of degree d − dp, times words u of degree dp
                let (lw, nu) = (d - dp, self.m.pow(dp as u32));
                for cw in 0..self.m.pow(lw as u32) {
                    let xw = x[self.offset[lw] + cw];
                    if xw == 0.0 {
                        continue;
                    }
                    let base = self.offset[d] + cw * nu;
                    for &(cu, c) in entries {
                        x[base + cu] += tp * c * xw;
                    }
                }
            }
        }
    }
    /// `e^{x_s B_s} ⋯ e^{x_1 B_1}` (backward coordinates) as a group element.
    pub fn from_backward(&self, h: &[f64]) -> Vec<f64> {
        let mut g = self.one();
        for (i, &x) in h.iter().enumerate().rev() {
            self.mul_exp_basis(&mut g, i, x);
        }
        g
    }
    /// `e^{x_1 B_1} ⋯ e^{x_s B_s}` (forward coordinates) as a group element.
    pub fn from_forward(&self, c: &[f64]) -> Vec<f64> {
        let mut g = self.one();
        for (i, &x) in c.iter().enumerate() {
            self.mul_exp_basis(&mut g, i, x);
        }
        g
    }
}

/// The sparse terms `B^p / p!` of every basis element (see [`TensorAlgebra::mul_exp_basis`]).
fn exp_terms(t: &TensorAlgebra) -> Vec<Vec<Vec<(usize, f64)>>> {
    (0..t.basis.len())
        .map(|i| {
            let deg = t.basis.degree_of(i);
            let mut power = t.one();
            let mut out = Vec::new();
            for p in 1..=t.k / deg {
                power = t.mul(&power, &t.expansions[i]);
                power.iter_mut().for_each(|v| *v /= p as f64);
                let d = p * deg;
                let block = &power[t.offset[d]..t.offset[d + 1]];
                out.push(
                    block
                        .iter()
                        .enumerate()
                        .filter(|(_, &c)| c != 0.0)
                        .map(|(u, &c)| (u, c))
                        .collect(),
                );
            }
            out
        })
        .collect()
}

/// Last letter and prefix index of every word (see [`TensorAlgebra::mul_exp_generator`]).
fn strip_tables(t: &TensorAlgebra) -> (Vec<u8>, Vec<u32>) {
    let mut last = vec![u8::MAX; t.len()];
    let mut prefix = vec![0u32; t.len()];
    for d in 1..=t.k {
        for idx in t.offset[d]..t.offset[d + 1] {
            let code = idx - t.offset[d];
            last[idx] = (code % t.m) as u8;
            prefix[idx] = (t.offset[d - 1] + code / t.m) as u32;
        }
    }
    (last, prefix)
}

fn expansions(t: &TensorAlgebra, basis: &Basis) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(basis.len());
    for e in basis.iter() {
        let node = basis.node(e);
        let v = match (node.letter, node.children) {
            (Some(l), _) => {
                let mut v = vec![0.0; t.len()];
                v[t.word_index(&[l])] = 1.0;
                v
            }
            (None, Some((a, b))) => {
                let ab = t.mul(&out[a], &out[b]);
                let ba = t.mul(&out[b], &out[a]);
                ab.iter().zip(&ba).map(|(x, y)| x - y).collect()
            }
            _ => unreachable!("node is a letter or a bracket"),
        };
        out.push(v);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bch;

    #[test]
    fn log_of_product_matches_exact_bch() {
        let t = TensorAlgebra::new(2, 6, BasisKind::Hall).unwrap();
        let z = t.hall_coordinates(&t.log(&t.flow_product(&[(0, 1.0), (1, 1.0)])));
        let exact = bch::bch(2, 6, BasisKind::Hall).unwrap();
        for e in t.basis().iter() {
            assert!((z[e] - exact.coeff(e).to_f64()).abs() < 1e-14, "{e}");
        }
    }

    #[test]
    fn sparse_flows_match_dense_products() {
        // x · e^{t B_i} in place = the dense product with exp(t B_i), for every element;
        // x · e^{t g_l} likewise; on a dense x with a unit term
        for (m, k) in [(2, 4), (2, 6), (3, 4)] {
            let alg = TensorAlgebra::new(m, k, BasisKind::Hall).unwrap();
            let x: Vec<f64> = (0..alg.len()).map(|i| (i as f64 * 0.61).cos()).collect();
            for i in alg.basis().iter() {
                let t = 0.3 + 0.1 * i as f64;
                let scaled: Vec<f64> = alg.expansions[i].iter().map(|v| t * v).collect();
                let dense = alg.mul(&x, &alg.exp(&scaled));
                let mut sparse = x.clone();
                alg.mul_exp_basis(&mut sparse, i, t);
                for (a, b) in sparse.iter().zip(&dense) {
                    assert!((a - b).abs() < 1e-13 * (1.0 + b.abs()), "{m} {k} {i}");
                }
            }
            for l in 0..m as Letter {
                let mut e = vec![0.0; alg.len()];
                e[alg.word_index(&[l])] = -0.7;
                let dense = alg.mul(&x, &alg.exp(&e));
                let mut sparse = x.clone();
                alg.mul_exp_generator(&mut sparse, l, -0.7);
                for (a, b) in sparse.iter().zip(&dense) {
                    assert!(
                        (a - b).abs() < 1e-13 * (1.0 + b.abs()),
                        "{m} {k} letter {l}"
                    );
                }
            }
        }
    }

    #[test]
    fn exp_log_round_trip() {
        let t = TensorAlgebra::new(3, 4, BasisKind::Lyndon).unwrap();
        let z: Vec<f64> = (0..t.basis().len())
            .map(|i| (i as f64 * 0.37).sin())
            .collect();
        let back = t.hall_coordinates(&t.log(&t.exp(&t.from_coordinates(&z))));
        for (a, b) in z.iter().zip(&back) {
            assert!((a - b).abs() < 1e-12);
        }
    }
}
