//! `sin` and `cos` of the expression evaluators: one implementation behind the tape
//! ([`crate::tape`]), the generated code's single-state functions and its kernels over many
//! states at once (lanes), so that all three compute the same bits, and the lanes version
//! runs in vector registers (the platform's `sin`/`cos` is one call per number).
//!
//! The method is the classic one of fdlibm (Sun's freely distributable libm, still FreeBSD's
//! `k_sin.c`, `k_cos.c` and the medium path of `e_rem_pio2.c`), written here without branches:
//!
//! 1. **Reduction.** `n = round(x · 2/π)` and `y = x − n π/2` as a head and a tail `y₀ + y₁`,
//!    with π/2 split into three 33-bit pieces and their tails (Cody–Waite): `n · piece` is
//!    exact for `|n| < 2²⁰`, and the three stages together carry ~118 bits of π/2, so `y` is
//!    accurate even where `x` lies close to a multiple of π/2. `n mod 4` picks the quadrant.
//! 2. **Kernels** on `|y| ≤ π/4`: `sin y ≈ y + y³ S(y²)` and `cos y ≈ 1 − y²/2 + y⁴ C(y²)`,
//!    fdlibm's minimax polynomials (degree 13 and 14), each using the tail `y₁`.
//! 3. **Quadrant**: `(sin x, cos x) = (±sin y or ±cos y, …)` by selects and sign flips.
//!
//! Both kernels are computed and the quadrant selects, so `sin_cos` costs what `sin` does, and
//! every operation is a plain IEEE `+`, `−` or `×` (Rust never fuses them), so each lane of
//! [`sin_cos_lanes`] gives the bits of [`sin_cos`] on its own, whatever the vector width.
//! Arguments beyond [`REDUCED_LIMIT`] in magnitude, infinities and NaN go to the platform's
//! `sin`/`cos`.
//!
//! Accuracy: within one unit in the last place of the platform's `sin`/`cos` (glibc's, correctly
//! rounded in practice), tested at four million arguments across the range and log-uniform
//! down to subnormals, and at the doubles next to 28 000 multiples of π/2 (`tests` below); on
//! [−10, 10] 97 % of the results are the platform's bits. Speed: below π/4 the reduction is
//! skipped (it would give `y = x` exactly); the three pairs of the car with two trailers take
//! ~14–23 ns in one four-lane call compiled with AVX2 against ~35–60 ns by the platform, but a
//! scalar call past π/4 is slower than glibc's (`cargo bench -p strata-examples --bench
//! generated -- trig`; BENCHMARKS.md).
//!
//! ```
//! use lie_core::trig;
//! let (s, c) = trig::sin_cos(1.0);
//! assert!((s - 1f64.sin()).abs() <= f64::EPSILON && (c - 1f64.cos()).abs() <= f64::EPSILON);
//! let (s4, c4) = trig::sin_cos_lanes([1.0, -2.0, 3.0e5, f64::NAN]);
//! assert_eq!((s4[0], c4[1]), (s, trig::cos(-2.0)));
//! assert!(s4[3].is_nan());
//! ```

/// Arguments up to this magnitude are reduced here (`|n| < 2²⁰` keeps `n · piece` exact);
/// larger ones, infinities and NaN go to the platform's `sin`/`cos`.
pub const REDUCED_LIMIT: f64 = 1_048_576.0;

/// `2/π`.
const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
/// The first 33 bits of π/2.
const PIO2_1: f64 = 1.5707963267341256;
/// The second 33 bits of π/2.
const PIO2_2: f64 = 6.077100506303966e-11;
/// The third 33 bits of π/2, and the tail after them.
const PIO2_3: f64 = 2.0222662487111665e-21;
const PIO2_3T: f64 = 8.4784276603689e-32;
/// `1.5 · 2⁵²`: adding it rounds to an integer (to nearest, ties to even) whose low bits are
/// the integer's low bits.
const SHIFT: f64 = 6_755_399_441_055_744.0;

/// fdlibm's `sin` kernel coefficients (`k_sin.c`).
const S1: f64 = -0.16666666666666632;
const S2: f64 = 0.00833333333332249;
const S3: f64 = -0.0001984126982985795;
const S4: f64 = 2.7557313707070068e-06;
const S5: f64 = -2.5050760253406863e-08;
const S6: f64 = 1.58969099521155e-10;
/// fdlibm's `cos` kernel coefficients (`k_cos.c`).
const C1: f64 = 0.0416666666666666;
const C2: f64 = -0.001388888888887411;
const C3: f64 = 2.480158728947673e-05;
const C4: f64 = -2.7557314351390663e-07;
const C5: f64 = 2.087572321298175e-09;
const C6: f64 = -1.1359647557788195e-11;

/// `(sin x, cos x)`.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if small(x) {
        unreduced(x)
    } else if within(x) {
        reduced(x)
    } else {
        (x.sin(), x.cos())
    }
}

/// `sin x`: the bits of [`sin_cos`]`(x).0`, with only the kernel its quadrant selects.
#[inline]
pub fn sin(x: f64) -> f64 {
    one_of_pair(x, 0)
}

/// `cos x`: the bits of [`sin_cos`]`(x).1`, with only the kernel its quadrant selects.
#[inline]
pub fn cos(x: f64) -> f64 {
    one_of_pair(x, 1)
}

/// `sin x` (`shift` 0) or `cos x = sin(x + π/2)` (`shift` 1: the quadrant one further on).
#[inline(always)]
fn one_of_pair(x: f64, shift: u64) -> f64 {
    let cosine = shift == 1;
    if small(x) {
        return if cosine {
            kernel_cos(x, 0.0)
        } else {
            kernel_sin(x, 0.0)
        };
    }
    if !within(x) {
        return if cosine { x.cos() } else { x.sin() };
    }
    let (y0, y1, quadrant) = reduce(x);
    let q = quadrant + shift;
    let a = if q & 1 == 1 {
        kernel_cos(y0, y1)
    } else {
        kernel_sin(y0, y1)
    };
    f64::from_bits(a.to_bits() ^ ((q & 2) << 62))
}

/// `(sin xₗ, cos xₗ)` for every lane `l`, each the bits of [`sin_cos`]`(xₗ)`; branch-free over
/// the lanes (vector instructions): the kernels alone when every lane is below π/4 (0.78),
/// the reduction too otherwise, and the platform's functions for a lane beyond
/// [`REDUCED_LIMIT`] or not finite.
#[inline(always)]
pub fn sin_cos_lanes<const L: usize>(x: [f64; L]) -> ([f64; L], [f64; L]) {
    let mut s = [0.0; L];
    let mut c = [0.0; L];
    // bitwise ors, not `all`: one vector compare instead of a branch per lane
    let (mut large, mut beyond) = (false, false);
    for v in x {
        large |= !small(v);
        beyond |= !within(v);
    }
    if !large {
        for l in 0..L {
            (s[l], c[l]) = unreduced(x[l]);
        }
        return (s, c);
    }
    for l in 0..L {
        (s[l], c[l]) = reduced(x[l]);
    }
    if beyond {
        for l in 0..L {
            if !within(x[l]) {
                (s[l], c[l]) = (x[l].sin(), x[l].cos());
            }
        }
    }
    (s, c)
}

/// Below this magnitude `x · 2/π` rounds to `n = 0` (it is below 0.4966), where the reduction
/// gives `y₀ = x`, `y₁ = +0` and the first quadrant exactly (every product with `n` is `+0`
/// and every difference exact): it is skipped, the same bits (tested), half the work.
const UNREDUCED: f64 = 0.78;

/// Whether `|x| < UNREDUCED` (false for NaN): no reduction needed.
#[inline(always)]
fn small(x: f64) -> bool {
    x.abs() < UNREDUCED
}

/// Whether `x` is reduced here: `|x| ≤ REDUCED_LIMIT` (false for NaN).
#[inline(always)]
fn within(x: f64) -> bool {
    x.abs() <= REDUCED_LIMIT
}

/// Steps 2–3 for `|x| < UNREDUCED`: the kernels at `y = x`, the first quadrant.
#[inline(always)]
fn unreduced(x: f64) -> (f64, f64) {
    (kernel_sin(x, 0.0), kernel_cos(x, 0.0))
}

/// Steps 1–3 of the module's method for `|x| ≤ REDUCED_LIMIT` (meaningless bits beyond).
#[inline(always)]
fn reduced(x: f64) -> (f64, f64) {
    let (y0, y1, quadrant) = reduce(x);
    let (s, c) = (kernel_sin(y0, y1), kernel_cos(y0, y1));
    let swap = quadrant & 1 == 1;
    let (a, b) = if swap { (c, s) } else { (s, c) };
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = ((quadrant + 1) & 2) << 62;
    (
        f64::from_bits(a.to_bits() ^ sin_sign),
        f64::from_bits(b.to_bits() ^ cos_sign),
    )
}

/// `x − n π/2 = y₀ + y₁` and `n mod 4` (fdlibm's medium reduction with its three stages
/// always taken, and the rounding error of each kept: `x − n P₁` is exact, and each later
/// piece's subtraction is split into its result and error exactly, [`two_diff`]).
#[inline(always)]
fn reduce(x: f64) -> (f64, f64, u64) {
    let shifted = x * INV_PIO2 + SHIFT;
    let n = shifted - SHIFT;
    let quadrant = shifted.to_bits() & 3;
    let r1 = x - n * PIO2_1;
    let (r2, e2) = two_diff(r1, n * PIO2_2);
    let (r3, e3) = two_diff(r2, n * PIO2_3);
    let w = n * PIO2_3T - e3 - e2;
    let y0 = r3 - w;
    (y0, (r3 - y0) - w, quadrant)
}

/// `a − b = s + e` exactly, `s` the rounded difference (Knuth's two-sum, no ordering needed).
#[inline(always)]
fn two_diff(a: f64, b: f64) -> (f64, f64) {
    let s = a - b;
    let bb = a - s;
    (s, (a - (s + bb)) + (bb - b))
}

/// `sin(y₀ + y₁)` for `|y₀| ≤ π/4`, `|y₁|` below half an ulp of `y₀` (fdlibm's `__kernel_sin`).
#[inline(always)]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// `cos(y₀ + y₁)` for `|y₀| ≤ π/4` (fdlibm's `__kernel_cos`).
#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

#[cfg(test)]
mod tests;
