//! The ellipsoid method with deep cuts (Shor; Yudin–Nemirovski; Bland–Goldfarb–Todd), for the
//! two searches of the grasp analysis: a quasi-convex minimum (every sublevel set convex) and a
//! concave maximum.
//!
//! At each point the problem reports its value and a convex function `c` that is positive
//! there and non-positive on every point at least as good as the best one met (the active
//! cone constraint at that level); `c(y) + ∇c · (y' − y) ≤ 0` then keeps every such `y'`, a
//! cut that removes more than the central one. Everything at least as good as the best point
//! survives each cut, so the best point converges to the optimum at a fixed rate with no
//! starting guess — what makes μ* reliable.
//!
//! Kept hand-written: the problems have 0–8 variables and problem-specific cuts; a general
//! interior-point solver is far slower here (see `BENCHMARKS.md`) and serves as the
//! independent oracle in the tests instead.

/// Search settings.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Settings {
    /// Radius of the starting ball (centred at the origin).
    pub radius: f64,
    /// Stop when the ellipsoid's widest semi-axis is below `rel · radius`.
    pub rel: f64,
    /// Only points better than this level are of interest (`+∞`: any).
    pub level: f64,
    /// Stop as soon as a point this good is found (a known bound on the optimum).
    pub enough: f64,
}

impl Settings {
    /// A plain search of the ball of `radius` to a relative precision of 1e-13.
    pub fn ball(radius: f64) -> Settings {
        Settings {
            radius,
            rel: 1e-13,
            level: f64::INFINITY,
            enough: f64::NEG_INFINITY,
        }
    }
}

/// The number of variables, known when the code is compiled ([`Fixed`]) or only when it runs
/// ([`Dynamic`]). The search is written once over a `Dim`; the small dimensions the grasp
/// analysis meets run as [`Fixed`] copies, whose loops have constant trip counts the compiler
/// unrolls — the same operations in the same order, so the same bits.
pub(crate) trait Dim: Copy {
    /// The number of variables.
    fn get(self) -> usize;
}

/// A dimension fixed at compile time.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fixed<const N: usize>;

impl<const N: usize> Dim for Fixed<N> {
    #[inline(always)]
    fn get(self) -> usize {
        N
    }
}

/// A dimension known only at run time.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Dynamic(pub usize);

impl Dim for Dynamic {
    #[inline(always)]
    fn get(self) -> usize {
        self.0
    }
}

/// `with_dim!(n, |d| body)`: `body` with `d` a [`Fixed`] dimension for `n` in 2..=8 and a
/// [`Dynamic`] one otherwise (each arm a copy of `body`, compiled for its dimension).
macro_rules! with_dim {
    ($n:expr, |$d:ident| $body:expr) => {
        $crate::grasp::ellipsoid::with_dim!(@arms $n, $d, $body, 2 3 4 5 6 7 8)
    };
    (@arms $n:expr, $d:ident, $body:expr, $($k:literal)*) => {
        match $n {
            $($k => {
                let $d = $crate::grasp::ellipsoid::Fixed::<$k>;
                $body
            })*
            n => {
                let $d = $crate::grasp::ellipsoid::Dynamic(n);
                $body
            }
        }
    };
}
pub(crate) use with_dim;

/// Minimise over the ball of `settings.radius` in `dim` variables. `eval(y, level, cut)` —
/// what a problem reports at a point: its value (`+∞` where infeasible), and through `cut`
/// the gradient `g` of the cut function, returning its value `c ≥ 0` at the point — gets
/// the level to cut at (the best value so far, or the point's own value where that is better).
/// Returns the best point met that is better than `settings.level`, with its value.
pub(crate) fn minimise<D: Dim>(
    dim: D,
    s: Settings,
    mut eval: impl FnMut(&[f64], f64, &mut [f64]) -> (f64, f64),
) -> Option<(f64, Vec<f64>)> {
    let n = dim.get();
    let mut best: Option<(f64, Vec<f64>)> = None;
    let mut level = s.level;
    let mut cut = vec![0.0; n];
    let mut visit = |y: &[f64], level: &mut f64, cut: &mut [f64]| -> f64 {
        let (v, c) = eval(y, *level, cut);
        if v < *level {
            *level = v;
            best = Some((v, y.to_vec()));
        }
        c
    };
    match n {
        0 => {
            visit(&[], &mut level, &mut cut);
        }
        1 => {
            // bisection on the sign of the cut
            let (mut lo, mut hi) = (-s.radius, s.radius);
            while hi - lo > s.rel * s.radius && level > s.enough {
                let m = 0.5 * (lo + hi);
                visit(&[m], &mut level, &mut cut);
                if cut[0] > 0.0 {
                    hi = m;
                } else if cut[0] < 0.0 {
                    lo = m;
                } else {
                    break;
                }
            }
        }
        _ => shrink(dim, s, &mut level, &mut visit),
    }
    best
}

/// The ellipsoid `{y + L u : ‖u‖ ≤ 1}` kept in square-root form (it stays positive definite);
/// `visit(y, level, cut)` evaluates a point, updates the level and returns the cut's depth.
fn shrink<D: Dim>(
    dim: D,
    s: Settings,
    level: &mut f64,
    visit: &mut impl FnMut(&[f64], &mut f64, &mut [f64]) -> f64,
) {
    let n = dim.get();
    let nf = n as f64;
    let mut l = vec![0.0; n * n];
    for a in 0..n {
        l[a * n + a] = s.radius;
    }
    let (mut y, mut cut) = (vec![0.0; n], vec![0.0; n]);
    let (mut a, mut la) = (vec![0.0; n], vec![0.0; n]);
    let stop2 = (s.rel * s.radius).powi(2);
    for step in 0..(80 * n * n + 200) {
        let c = visit(&y, level, &mut cut);
        if *level <= s.enough {
            break;
        }
        // a = Lᵀ g, the cut in the ellipsoid's own coordinates; α its depth
        for col in 0..n {
            a[col] = (0..n).map(|r| l[r * n + col] * cut[r]).sum();
        }
        let na = a.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !na.is_finite() || na == 0.0 {
            break;
        }
        let alpha = (c / na).max(0.0);
        if alpha >= 1.0 {
            // nothing in the ellipsoid is better than the level
            break;
        }
        a.iter_mut().for_each(|x| *x /= na);
        for r in 0..n {
            la[r] = (0..n).map(|col| l[r * n + col] * a[col]).sum();
        }
        let tau = 2.0 * (1.0 + nf * alpha) / ((nf + 1.0) * (1.0 + alpha));
        let sigma = (nf * nf * (1.0 - alpha * alpha) / (nf * nf - 1.0)).sqrt();
        let gamma = 1.0 - (1.0 - tau).max(0.0).sqrt();
        let move_by = (1.0 + nf * alpha) / (nf + 1.0);
        for r in 0..n {
            y[r] -= move_by * la[r];
        }
        for r in 0..n {
            for col in 0..n {
                l[r * n + col] = sigma * (l[r * n + col] - gamma * la[r] * a[col]);
            }
        }
        // the widest semi-axis is at most the Frobenius norm of L
        if step % 8 == 7 && l.iter().map(|x| x * x).sum::<f64>() < stop2 {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings(radius: f64) -> Settings {
        Settings {
            radius,
            rel: 1e-13,
            level: f64::INFINITY,
            enough: f64::NEG_INFINITY,
        }
    }

    #[test]
    fn finds_the_minimum_of_a_max_of_distances() {
        // max(|y − a|, |y − b|) is least at the midpoint of a and b
        let (a, b) = ([1.0, 2.0, -1.0], [3.0, 0.0, 1.0]);
        let mut eval = |y: &[f64], level: f64, cut: &mut [f64]| {
            let d = |c: &[f64; 3]| {
                y.iter()
                    .zip(c)
                    .map(|(p, q)| (p - q).powi(2))
                    .sum::<f64>()
                    .sqrt()
            };
            let (da, db) = (d(&a), d(&b));
            let v = da.max(db);
            let (dc, c) = if da > db { (da, &a) } else { (db, &b) };
            for i in 0..3 {
                cut[i] = (y[i] - c[i]) / dc;
            }
            (v, (dc - level.min(v)).max(0.0))
        };
        let (v, y) = minimise(Fixed::<3>, settings(10.0), &mut eval).unwrap();
        assert!((v - 3f64.sqrt()).abs() < 1e-9, "{v}");
        assert!((y[0] - 2.0).abs() < 1e-6 && (y[1] - 1.0).abs() < 1e-6 && y[2].abs() < 1e-6);
    }

    #[test]
    fn one_variable_bisects() {
        let mut eval = |y: &[f64], _: f64, cut: &mut [f64]| {
            cut[0] = (y[0] - 0.3).signum();
            ((y[0] - 0.3).abs(), 0.0)
        };
        let (v, _) = minimise(Dynamic(1), settings(1.0), &mut eval).unwrap();
        assert!(v < 1e-13);
    }

    #[test]
    fn nothing_better_than_the_level_is_none() {
        let mut eval = |y: &[f64], level: f64, cut: &mut [f64]| {
            let v = (y[0] * y[0] + y[1] * y[1]).sqrt() + 1.0;
            cut[0] = y[0] / (v - 1.0).max(1e-300);
            cut[1] = y[1] / (v - 1.0).max(1e-300);
            (v, (v - level.min(v)).max(0.0))
        };
        let s = Settings {
            level: 0.5,
            ..settings(1.0)
        };
        assert!(minimise(Fixed::<2>, s, &mut eval).is_none());
    }
}
