//! Barycentric interpolation at Chebyshev–Lobatto points on `[0, 1]`: the fictitious inputs
//! `v(τ)` along a straight subsegment are analytic in `τ`, so a handful of least-squares
//! solves at these points replaces one solve per integrator stage.
//!
//! ```
//! use planner::chebyshev::Chebyshev;
//! let c = Chebyshev::fit(17, |t, out: &mut Vec<f64>| { *out = vec![(3.0 * t).sin()]; Ok::<_, ()>(()) }).unwrap();
//! let mut v = [0.0];
//! c.eval(0.3, &mut v);
//! assert!((v[0] - 0.9f64.sin()).abs() < 1e-13);
//! ```

/// A vector-valued interpolant on `[0, 1]`.
#[derive(Clone, Debug)]
pub struct Chebyshev {
    nodes: Vec<f64>,
    weights: Vec<f64>,
    values: Vec<Vec<f64>>,
}

impl Chebyshev {
    /// The `n` Chebyshev–Lobatto points `(1 − cos(πk/(n−1)))/2` (n ≥ 2).
    pub fn nodes(n: usize) -> Vec<f64> {
        (0..n)
            .map(|k| 0.5 * (1.0 - (std::f64::consts::PI * k as f64 / (n - 1) as f64).cos()))
            .collect()
    }

    /// Interpolate `f` at `n` points; `f` fills its output vector (all of one length).
    pub fn fit<E>(
        n: usize,
        mut f: impl FnMut(f64, &mut Vec<f64>) -> Result<(), E>,
    ) -> Result<Self, E> {
        let mut values = Vec::with_capacity(n.max(2));
        for t in Self::nodes(n.max(2)) {
            let mut v = Vec::new();
            f(t, &mut v)?;
            values.push(v);
        }
        Ok(Self::from_values(values))
    }

    /// The interpolant through `values[k]` at the `values.len()` (≥ 2) points of
    /// [`Chebyshev::nodes`]: for callers that reuse values across nested point sets (the
    /// points for `n` are every other one of those for `2n − 1`).
    pub fn from_values(values: Vec<Vec<f64>>) -> Self {
        let n = values.len();
        assert!(n >= 2, "an interpolant needs two values");
        let nodes = Self::nodes(n);
        let weights = (0..n)
            .map(|k| {
                let w = if k % 2 == 0 { 1.0 } else { -1.0 };
                if k == 0 || k == n - 1 {
                    0.5 * w
                } else {
                    w
                }
            })
            .collect();
        Chebyshev {
            nodes,
            weights,
            values,
        }
    }

    /// The interpolant at `t` into `out`.
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        if let Some(k) = self.nodes.iter().position(|&x| x == t) {
            out.copy_from_slice(&self.values[k]);
            return;
        }
        out.iter_mut().for_each(|o| *o = 0.0);
        let mut den = 0.0;
        for ((x, w), v) in self.nodes.iter().zip(&self.weights).zip(&self.values) {
            let c = w / (t - x);
            den += c;
            out.iter_mut().zip(v).for_each(|(o, vi)| *o += c * vi);
        }
        out.iter_mut().for_each(|o| *o /= den);
    }
}

#[cfg(test)]
mod tests {
    use super::Chebyshev;

    /// The planner reuses solves across point sets: the points for `n` must be exactly (to the
    /// bit) every other point for `2n − 1`, and an interpolant built from reused values must
    /// be the one `fit` builds.
    #[test]
    fn point_sets_nest_exactly() {
        for n in [5, 9, 17, 33] {
            let (coarse, fine) = (Chebyshev::nodes(n), Chebyshev::nodes(2 * n - 1));
            for (k, t) in coarse.iter().enumerate() {
                assert_eq!(t.to_bits(), fine[2 * k].to_bits(), "n = {n}, point {k}");
            }
            let f = |t: f64, out: &mut Vec<f64>| {
                *out = vec![(2.0 * t).exp(), t.cos()];
                Ok::<_, ()>(())
            };
            let fitted = Chebyshev::fit(n, f).unwrap();
            let values = (0..n).map(|k| vec![(2.0 * fine[2 * k]).exp(), fine[2 * k].cos()]);
            let rebuilt = Chebyshev::from_values(values.collect());
            for t in [0.013, 0.5, 0.77] {
                let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
                fitted.eval(t, &mut a);
                rebuilt.eval(t, &mut b);
                assert_eq!(a, b, "n = {n}, t = {t}");
            }
        }
    }
}
