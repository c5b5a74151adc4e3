//! A family of second-order cones over affine maps of a few variables `y`: for contact i a
//! "normal" part `s_i(y) = s0_i + a_i · y` and a "tangential" part `q_i(y) = q0_i + Q_i y ∈ R⁴`
//! (the tangential force or velocity and, for soft fingers, the scaled torsional part). The
//! primal problem (internal forces) and the dual one (twists) of the grasp analysis both take
//! this form; [`AffineCones::least_ratio`] and [`AffineCones::largest_margin`] are the two
//! searches on it.

use super::ellipsoid::{self, with_dim, Dim, Settings};

/// Affine cone data for `k` contacts over `n` variables.
///
/// Stored per contact as the offset `(s, q)` and one such 5-vector per variable, contiguous:
/// evaluation is a pass of fixed-width multiply-adds.
#[derive(Clone, Debug)]
pub(crate) struct AffineCones {
    pub k: usize,
    pub n: usize,
    offset: Vec<[f64; 5]>,
    coef: Vec<[f64; 5]>,
    sa: Vec<f64>,
}

impl AffineCones {
    /// From per-contact raw vectors `r_i(y) = r0_i + R_i y ∈ R⁴` (a 3-vector and an extra
    /// component), unit normals `normals[i]`, and the scale of the extra component:
    /// `s_i = n_i · r_i[..3]`, `q_i = (r_i[..3] − s_i n_i, extra_scale · r_i[3])`.
    /// `r0` has `4k` entries, `ra` is `4k × n` row-major (`n` may be 0).
    pub fn new(
        normals: &[[f64; 3]],
        extra_scale: f64,
        r0: &[f64],
        ra: &[f64],
        n: usize,
    ) -> AffineCones {
        let k = normals.len();
        let (mut offset, mut coef) = (vec![[0.0; 5]; k], vec![[0.0; 5]; k * n]);
        for (i, nv) in normals.iter().enumerate() {
            let split = |v: &[f64]| -> [f64; 5] {
                let s = nv[0] * v[0] + nv[1] * v[1] + nv[2] * v[2];
                [
                    s,
                    v[0] - s * nv[0],
                    v[1] - s * nv[1],
                    v[2] - s * nv[2],
                    extra_scale * v[3],
                ]
            };
            offset[i] = split(&r0[4 * i..4 * i + 4]);
            for a in 0..n {
                let col: Vec<f64> = (0..4).map(|r| ra[(4 * i + r) * n + a]).collect();
                coef[i * n + a] = split(&col);
            }
        }
        let sa = coef.iter().map(|c| c[0]).collect();
        AffineCones {
            k,
            n,
            offset,
            coef,
            sa,
        }
    }

    /// The coefficients of `s_i`.
    fn sa(&self, i: usize) -> &[f64] {
        &self.sa[i * self.n..(i + 1) * self.n]
    }

    /// `(s_i, q_i)` at `y`.
    pub fn at(&self, i: usize, y: &[f64]) -> (f64, [f64; 4]) {
        self.at_in(ellipsoid::Dynamic(self.n), i, y)
    }

    /// [`Self::at`] for `d = n` variables known at compile time (the same bits).
    #[inline(always)]
    fn at_in<D: Dim>(&self, d: D, i: usize, y: &[f64]) -> (f64, [f64; 4]) {
        let n = d.get();
        let mut v = self.offset[i];
        for (c, x) in self.coef[i * n..(i + 1) * n].iter().zip(&y[..n]) {
            for r in 0..5 {
                v[r] += c[r] * x;
            }
        }
        (v[0], [v[1], v[2], v[3], v[4]])
    }

    /// `Q_iᵀ q / ‖q‖`, the gradient of `‖q_i‖` (zero where `q = 0`), into `out`.
    #[inline(always)]
    fn norm_gradient<D: Dim>(&self, d: D, i: usize, q: &[f64; 4], out: &mut [f64]) -> f64 {
        let n = d.get();
        let nq = norm(q);
        out[..n].iter_mut().for_each(|o| *o = 0.0);
        if nq > 0.0 {
            let w = q.map(|x| x / nq);
            for (o, c) in out[..n].iter_mut().zip(&self.coef[i * n..(i + 1) * n]) {
                *o = c[1] * w[0] + c[2] * w[1] + c[3] * w[2] + c[4] * w[3];
            }
        }
        nq
    }

    /// Minimise `max_i ‖q_i‖ / s_i` subject to `s_i ≥ floor` (`floor = 0`: `s_i > 0`, or
    /// `s_i = 0` with `q_i = 0`, the cone's apex, whose ratio counts as 0). Deep cuts: at level
    /// t every better point has `‖q_i‖ − t s_i ≤ 0` for all i (a second-order cone), and an
    /// infeasible one is cut by `s_i ≥ floor`. Returns the best point better than
    /// `settings.level`.
    pub fn least_ratio(&self, floor: f64, settings: Settings) -> Option<(f64, Vec<f64>)> {
        with_dim!(self.n, |d| self.least_ratio_in(d, floor, settings))
    }

    /// [`Self::least_ratio`] for `d = n` variables.
    fn least_ratio_in<D: Dim>(
        &self,
        d: D,
        floor: f64,
        settings: Settings,
    ) -> Option<(f64, Vec<f64>)> {
        let mut g = vec![0.0; self.n];
        let mut eval = |y: &[f64], level: f64, cut: &mut [f64]| -> (f64, f64) {
            // the largest ratio, compared squared and cross-multiplied (no root or division
            // per contact): `(‖q‖², s, contact)`
            let mut worst = (0.0f64, 1.0f64, usize::MAX, [0.0; 4]);
            for i in 0..self.k {
                let (s, q) = self.at_in(d, i, y);
                let q2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
                let apex = floor == 0.0 && s == 0.0 && q2 == 0.0;
                if !apex && s <= floor {
                    // keep the side where s_i grows
                    for (c, a) in cut.iter_mut().zip(self.sa(i)) {
                        *c = -a;
                    }
                    return (f64::INFINITY, floor - s);
                }
                if !apex && q2 * worst.1 * worst.1 >= worst.0 * s * s {
                    worst = (q2, s, i, q);
                }
            }
            let (_, s, at, q) = worst;
            if at == usize::MAX {
                // every contact at its apex
                cut.iter_mut().for_each(|c| *c = 0.0);
                return (0.0, 0.0);
            }
            // the cut of the worst contact's cone at the level t: ‖q‖ − t s ≤ 0
            let nq = self.norm_gradient(d, at, &q, &mut g);
            let v = nq / s;
            let t = level.min(v);
            for ((c, ga), sa) in cut.iter_mut().zip(&g).zip(self.sa(at)) {
                *c = ga - t * sa;
            }
            (v, (nq - t * s).max(0.0))
        };
        ellipsoid::minimise(d, settings, &mut eval)
    }

    /// Maximise the least cone margin `min_i (μ s_i − ‖q_i‖)` (a concave function; deep cuts
    /// by the least margin's constraint at the best level). Returns the largest margin met and
    /// its `y`.
    pub fn largest_margin(&self, mu: f64, settings: Settings) -> (f64, Vec<f64>) {
        with_dim!(self.n, |d| self.largest_margin_in(d, mu, settings))
    }

    /// [`Self::largest_margin`] for `d = n` variables.
    fn largest_margin_in<D: Dim>(&self, d: D, mu: f64, settings: Settings) -> (f64, Vec<f64>) {
        let mut g = vec![0.0; self.n];
        let mut eval = |y: &[f64], level: f64, cut: &mut [f64]| -> (f64, f64) {
            let (m, i, q) = self.least_margin(d, mu, y);
            // minimise −m; better points have ‖q_i‖ − μ s_i ≤ level for every i
            self.norm_gradient(d, i, &q, &mut g);
            for ((c, ga), sa) in cut.iter_mut().zip(&g).zip(self.sa(i)) {
                *c = ga - mu * sa;
            }
            (-m, (-m - level.min(-m)).max(0.0))
        };
        let settings = Settings {
            level: f64::INFINITY,
            enough: f64::NEG_INFINITY,
            ..settings
        };
        ellipsoid::minimise(d, settings, &mut eval)
            .map(|(v, y)| (-v, y))
            .unwrap_or((f64::NEG_INFINITY, vec![0.0; self.n]))
    }

    /// The least margin at `y`, the contact attaining it and its `q`.
    fn least_margin<D: Dim>(&self, d: D, mu: f64, y: &[f64]) -> (f64, usize, [f64; 4]) {
        let mut worst = (f64::INFINITY, 0, [0.0; 4]);
        for i in 0..self.k {
            let (s, q) = self.at_in(d, i, y);
            let m = mu * s - norm(&q);
            if m < worst.0 {
                worst = (m, i, q);
            }
        }
        worst
    }
}

fn norm(q: &[f64; 4]) -> f64 {
    (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt()
}
