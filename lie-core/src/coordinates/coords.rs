//! Philip Hall coordinates of any order (seed §2, DESIGN.md §2): the backward coordinate ODE
//! `ḣ = A(h) v` and exact polynomial maps between backward, first-kind and forward coordinates.
//!
//! **Backward ODE (seed eqs. 6–8).** With `S = e^{h_s B_s} ⋯ e^{h_1 B_1}` and `Ṡ = S Σ B_k v_k`,
//! `S^{-1} Ṡ = Σ_j ḣ_j Ad_{e^{−h_1 B_1} ⋯ e^{−h_{j−1} B_{j−1}}} B_j`, and
//! `Ad_{e^{−h B}} X = e^{−h ad_B} X`. Writing `Ad_{…} B_j = Σ_k p_{jk}(h) B_k` (truncated at the
//! degree) gives `v_k = Σ_j p_{jk}(h) ḣ_j`; `P` is unit upper triangular, so
//! `ḣ_k = v_k − Σ_{j<k} p_{jk}(h) ḣ_j` by forward substitution.
//!
//! ```
//! use lie_core::coords::backward_ode;
//! use lie_core::BasisKind;
//! let ode = backward_ode(2, 3, BasisKind::Hall).unwrap();
//! assert_eq!(ode.row_string(3), "1/2 h1^2 v2 + h1 v3 + v4");
//! ```

use crate::basis::{BasisKind, Elem};
use crate::lie::LieAlgebra;
use crate::poly::Poly;
use crate::poly_lie::{exp_ad, BchProduct, PolyLie};
use crate::rational::Rational;
use crate::LieError;

/// `ḣ = A(h) v` for the free nilpotent Lie algebra of `m` generators and step `k`.
#[derive(Clone, Debug)]
pub struct BackwardOde {
    alg: LieAlgebra,
    /// `a[i][j]`: coefficient of `v_j` in `ḣ_i`.
    a: Vec<Vec<Poly>>,
    compiled: Vec<Vec<CompiledTerm>>,
}

/// One term `c · v_j · Π h_k^e` of a row, for numeric evaluation.
#[derive(Clone, Debug)]
struct CompiledTerm {
    coeff: f64,
    v: usize,
    mono: Vec<(usize, i32)>,
}

/// `Ad_{e^{−h_1 B_1} ⋯ e^{−h_{j−1} B_{j−1}}} B_j` as a Lie element with coefficients in `h`.
fn adjoint_row(alg: &mut LieAlgebra, j: Elem) -> PolyLie {
    let k = alg.basis().degree();
    let mut x = PolyLie::term(j, Poly::one());
    let dj = alg.basis().degree_of(j);
    for i in (0..j).rev() {
        if alg.basis().degree_of(i) + dj > k {
            continue; // ad_{B_i} kills everything of degree ≥ deg B_j
        }
        let minus_hi = Poly::var(i as u32).scaled(&Rational::int(-1));
        x = exp_ad(alg, i, &minus_hi, &x);
    }
    x
}

/// The memory ceiling of [`backward_ode`] (2 GiB).
pub const COORDS_MEMORY_LIMIT: u64 = 2 << 30;

/// Derive `ḣ = A(h) v` exactly for `m` generators to degree `k` in the given basis order.
///
/// Refused up front when the estimated memory passes [`COORDS_MEMORY_LIMIT`]: the polynomial
/// matrix `A(h)` grows like `s^1.7` in the basis size `s` (measured: 63 MiB at s = 747, 180 MiB
/// at 1377, 500 MiB at 2538, i.e. m = 2 to degree 12, 13, 14; the time like `s^2.2`, 8.6 s at
/// 2538), so m = 2 stops at degree 15 and m = 4 at degree 7.
pub fn backward_ode(m: usize, k: usize, kind: BasisKind) -> Result<BackwardOde, LieError> {
    backward_ode_with(m, k, kind, None)
}

/// [`backward_ode`], reporting `(stage, done, total)` to `progress` as it goes (the adjoint
/// rows, then the triangular solve; the `strata coords` progress bar).
pub fn backward_ode_with(
    m: usize,
    k: usize,
    kind: BasisKind,
    progress: Option<crate::bch::Progress>,
) -> Result<BackwardOde, LieError> {
    let report = |stage: &str, done: usize, total: usize| {
        if let Some(p) = progress {
            p(stage, done as u64, total as u64);
        }
    };
    crate::basis::check_size(m, k, 1 << 12, crate::basis::memory_limit())?;
    let s = crate::basis::truncated_dimension(m, k).unwrap_or(u128::MAX);
    let estimate = 820.0 * (s as f64).powf(1.7);
    let limit = (COORDS_MEMORY_LIMIT as u128).min(crate::basis::memory_limit());
    if estimate > limit as f64 {
        return Err(LieError::TooLarge {
            what: format!("the coordinate ODE for {m} generators to degree {k}"),
            elements: s,
            bytes: estimate.min(u128::MAX as f64) as u128,
            limit,
        });
    }
    let mut alg = LieAlgebra::with(kind, m, k)?;
    let s = alg.basis().len();
    // p[j][k]
    let p: Vec<PolyLie> = (0..s)
        .map(|j| {
            report("adjoint rows", j, s);
            adjoint_row(&mut alg, j)
        })
        .collect();
    let mut a: Vec<Vec<Poly>> = Vec::with_capacity(s);
    for kk in 0..s {
        report("triangular solve", kk, s);
        let mut row = vec![Poly::zero(); s];
        row[kk] = Poly::one();
        for (j, pj) in p.iter().enumerate().take(kk) {
            let pjk = pj.coeff(kk);
            if pjk.is_zero() {
                continue;
            }
            for (l, ajl) in a[j].iter().enumerate() {
                if !ajl.is_zero() {
                    row[l] = &row[l] - &(&pjk * ajl);
                }
            }
        }
        a.push(row);
    }
    let compiled = a
        .iter()
        .map(|row| {
            row.iter()
                .enumerate()
                .flat_map(|(v, p)| {
                    p.terms().map(move |(mono, c)| CompiledTerm {
                        coeff: c.to_f64(),
                        v,
                        mono: mono.iter().map(|&(x, e)| (x as usize, e as i32)).collect(),
                    })
                })
                .collect()
        })
        .collect();
    Ok(BackwardOde { alg, a, compiled })
}

impl BackwardOde {
    /// The algebra (basis B_1 … B_s).
    pub fn algebra(&self) -> &LieAlgebra {
        &self.alg
    }
    /// Number of coordinates s.
    pub fn dim(&self) -> usize {
        self.a.len()
    }
    /// `A_{ij}(h)`: coefficient of `v_j` in `ḣ_i` (0-based).
    pub fn entry(&self, i: usize, j: usize) -> &Poly {
        &self.a[i][j]
    }
    /// Row i of `A` (0-based).
    pub fn row(&self, i: usize) -> &[Poly] {
        &self.a[i]
    }
    /// `ḣ_i` as text: `1/2 h1^2 v2 + h1 v3 + v4` (0-based `i`).
    pub fn row_string(&self, i: usize) -> String {
        self.render_row(i, false)
    }
    /// `ḣ_i` in LaTeX.
    pub fn row_latex(&self, i: usize) -> String {
        self.render_row(i, true)
    }
    fn render_row(&self, i: usize, latex: bool) -> String {
        let mut s = String::new();
        for (j, p) in self.a[i].iter().enumerate() {
            if p.is_zero() {
                continue;
            }
            let v = if latex {
                format!("v_{{{}}}", j + 1)
            } else {
                format!("v{}", j + 1)
            };
            // print each term of the polynomial times v_j
            for (mono, c) in p.terms() {
                let mut single = Poly::zero();
                single.add_term(mono.clone(), c);
                let body = if latex {
                    single.to_latex_with("h")
                } else {
                    single.to_string_with("h")
                };
                let (neg, body) = match body.strip_prefix('-') {
                    Some(rest) => (true, rest.to_string()),
                    None => (false, body),
                };
                let term = if body == "1" {
                    v.clone()
                } else {
                    format!("{body} {v}")
                };
                s.push_str(match (s.is_empty(), neg) {
                    (true, true) => "-",
                    (true, false) => "",
                    (false, true) => " - ",
                    (false, false) => " + ",
                });
                s.push_str(&term);
            }
        }
        if s.is_empty() {
            s.push('0');
        }
        s
    }
    /// `ḣ = A(h) v` numerically (`h`, `v` of length s).
    pub fn eval(&self, h: &[f64], v: &[f64], hdot: &mut [f64]) {
        for (out, row) in hdot.iter_mut().zip(&self.compiled) {
            *out = row
                .iter()
                .map(|t| {
                    t.coeff * v[t.v] * t.mono.iter().map(|&(x, e)| h[x].powi(e)).product::<f64>()
                })
                .sum();
        }
    }
    /// Number of polynomial terms in `A` (a size measure).
    pub fn term_count(&self) -> usize {
        self.compiled.iter().map(Vec::len).sum()
    }
}

/// Which kind of coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `S = e^{h_s B_s} ⋯ e^{h_1 B_1}` (B_1 flows last).
    Backward,
    /// `S = exp(b_1 B_1 + ⋯ + b_s B_s)`.
    FirstKind,
    /// `S = e^{c_1 B_1} ⋯ e^{c_s B_s}` (B_1 flows first).
    Forward,
}

/// Exact polynomial coordinate maps for one algebra.
pub struct CoordinateMaps {
    alg: LieAlgebra,
    bch: BchProduct,
}

impl CoordinateMaps {
    /// Maps for `m` generators, step `k`, in the given basis.
    pub fn new(m: usize, k: usize, kind: BasisKind) -> Result<Self, LieError> {
        Ok(CoordinateMaps {
            alg: LieAlgebra::with(kind, m, k)?,
            bch: BchProduct::new(k)?,
        })
    }

    /// The algebra.
    pub fn algebra(&self) -> &LieAlgebra {
        &self.alg
    }

    fn vars(&self) -> Vec<PolyLie> {
        (0..self.alg.basis().len())
            .map(|i| PolyLie::term(i, Poly::var(i as u32)))
            .collect()
    }

    /// `log S` for `S` given by symbolic coordinates of `from` (`x_i` the i-th coordinate).
    fn log_of(&mut self, from: Kind) -> PolyLie {
        let factors = self.vars();
        match from {
            Kind::FirstKind => factors.into_iter().fold(PolyLie::zero(), |mut acc, f| {
                acc.add_scaled(&f, &Poly::one());
                acc
            }),
            // e^{x_1 B_1} ⋯ e^{x_s B_s}: fold from the right
            Kind::Forward => factors.iter().rev().fold(PolyLie::zero(), |acc, f| {
                self.bch.apply(&mut self.alg, f, &acc)
            }),
            // e^{x_s B_s} ⋯ e^{x_1 B_1}
            Kind::Backward => factors.iter().fold(PolyLie::zero(), |acc, f| {
                self.bch.apply(&mut self.alg, f, &acc)
            }),
        }
    }

    /// Coordinates of kind `to` of `e^Z` for a Lie element `Z` with polynomial coefficients,
    /// by peeling one factor at a time: for forward coordinates `c_i` is the `B_i`-coefficient
    /// of `Z_i` and `Z_{i+1} = log(e^{−c_i B_i} e^{Z_i})` (higher brackets never land on `B_i`);
    /// backward coordinates peel from the right.
    fn peel(&mut self, z: PolyLie, to: Kind) -> Vec<Poly> {
        let s = self.alg.basis().len();
        match to {
            Kind::FirstKind => (0..s).map(|i| z.coeff(i)).collect(),
            Kind::Forward | Kind::Backward => {
                let mut z = z;
                let mut out = Vec::with_capacity(s);
                for i in 0..s {
                    let ci = z.coeff(i);
                    let minus = PolyLie::term(i, ci.scaled(&Rational::int(-1)));
                    z = if to == Kind::Forward {
                        self.bch.apply(&mut self.alg, &minus, &z)
                    } else {
                        self.bch.apply(&mut self.alg, &z, &minus)
                    };
                    out.push(ci);
                }
                out
            }
        }
    }

    /// The exact polynomial map from coordinates of kind `from` to kind `to`: output `i` is the
    /// i-th coordinate of `to` as a polynomial in the `from` coordinates (variable `j` ↔ `x_{j+1}`).
    pub fn map(&mut self, from: Kind, to: Kind) -> Vec<Poly> {
        let z = self.log_of(from);
        self.peel(z, to)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn design_degree_3_and_4_odes() {
        let ode = backward_ode(2, 4, BasisKind::Hall).unwrap();
        let want = [
            "v1",
            "v2",
            "h1 v2 + v3",
            "1/2 h1^2 v2 + h1 v3 + v4",
            "h1 h2 v2 + h2 v3 + v5",
            "1/6 h1^3 v2 + 1/2 h1^2 v3 + h1 v4 + v6",
            "1/2 h1^2 h2 v2 + h1 h2 v3 + h2 v4 + h1 v5 + v7",
            "1/2 h1 h2^2 v2 + 1/2 h2^2 v3 + h2 v5 + v8",
        ];
        for (i, w) in want.iter().enumerate() {
            assert_eq!(ode.row_string(i), *w, "row {}", i + 1);
        }
    }

    #[test]
    fn design_point_value() {
        let ode = backward_ode(2, 3, BasisKind::Hall).unwrap();
        let mut out = [0.0; 5];
        ode.eval(&[1.0, 2.0, 3.0, 4.0, 5.0], &[1.0; 5], &mut out);
        assert_eq!(out, [1.0, 1.0, 2.0, 2.5, 5.0]);
    }

    #[test]
    fn design_backward_to_first_kind() {
        let mut maps = CoordinateMaps::new(2, 3, BasisKind::Hall).unwrap();
        let b = maps.map(Kind::Backward, Kind::FirstKind);
        let text: Vec<String> = b.iter().map(|p| p.to_string_with("h")).collect();
        assert_eq!(
            text,
            [
                "h1",
                "h2",
                "-1/2 h1 h2 + h3",
                "-1/2 h1 h3 + 1/12 h1^2 h2 + h4",
                "-1/12 h1 h2^2 - 1/2 h2 h3 + h5"
            ]
        );
    }

    #[test]
    fn maps_are_mutually_inverse() {
        let mut maps = CoordinateMaps::new(2, 4, BasisKind::Hall).unwrap();
        let kinds = [Kind::Backward, Kind::FirstKind, Kind::Forward];
        let s = maps.algebra().basis().len();
        let identity: Vec<Poly> = (0..s).map(|i| Poly::var(i as u32)).collect();
        for &from in &kinds {
            for &to in &kinds {
                let there = maps.map(from, to);
                let back = maps.map(to, from);
                let round: Vec<Poly> = back.iter().map(|p| p.compose(&there)).collect();
                assert_eq!(round, identity, "{from:?} -> {to:?} -> {from:?}");
            }
        }
    }
}
