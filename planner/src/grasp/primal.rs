//! The primal search: internal forces `f ∈ ker G̃` on the plane `Σ f_n = 1`, with every normal
//! force at least a floor; exact where the floor is inactive at the optimum (a strictly
//! feasible optimum of the floored problem is the optimum of the open one). Also the space the
//! squeeze certificate is searched in.

use super::cones::AffineCones;
use super::ellipsoid::Settings;
use super::map::{complement, Scaled};

/// The floor on each normal force (relative to their sum) in the primal search.
pub(super) const FLOOR: f64 = 1e-4;

/// The internal forces on the plane `Σ f_n = 1`: `f = N (λ0 + Z y)` with `N` an orthonormal
/// basis of `ker G̃`.
pub(super) struct Internal {
    n: nalgebra::DMatrix<f64>,
    lam0: Vec<f64>,
    z: Vec<Vec<f64>>,
    pub(super) cones: AffineCones,
}

impl Internal {
    pub(super) fn new(sc: &Scaled) -> Option<Internal> {
        let n = sc.null_space();
        let (w, d) = (sc.width(), n.ncols());
        if d == 0 {
            return None;
        }
        // b = ∂(Σ f_n)/∂λ
        let b: Vec<f64> = (0..d)
            .map(|j| {
                sc.n.iter()
                    .enumerate()
                    .map(|(i, nv)| (0..3).map(|r| nv[r] * n[(w * i + r, j)]).sum::<f64>())
                    .sum()
            })
            .collect();
        let bb: f64 = b.iter().map(|v| v * v).sum();
        if bb < 1e-24 {
            return None;
        }
        let lam0: Vec<f64> = b.iter().map(|v| v / bb).collect();
        let unit: Vec<f64> = b.iter().map(|v| v / bb.sqrt()).collect();
        let z = complement(&unit);
        let k = sc.n.len();
        let m = z.len();
        let (mut r0, mut ra) = (vec![0.0; 4 * k], vec![0.0; 4 * k * m]);
        for i in 0..k {
            for r in 0..w {
                let row = n.row(w * i + r);
                r0[4 * i + r] = (0..d).map(|j| row[j] * lam0[j]).sum();
                for (a, za) in z.iter().enumerate() {
                    ra[(4 * i + r) * m + a] = (0..d).map(|j| row[j] * za[j]).sum();
                }
            }
        }
        let extra = sc.torsion.map_or(0.0, |g| 1.0 / g);
        let cones = AffineCones::new(&sc.n, extra, &r0, &ra, m);
        Some(Internal { n, lam0, z, cones })
    }

    pub(super) fn force(&self, y: &[f64]) -> Vec<f64> {
        let lam: Vec<f64> = (0..self.lam0.len())
            .map(|j| self.lam0[j] + self.z.iter().zip(y).map(|(z, v)| z[j] * v).sum::<f64>())
            .collect();
        (&self.n * nalgebra::DVector::from_vec(lam))
            .as_slice()
            .to_vec()
    }

    /// The largest ratio at `y` if every normal share is at least `floor`.
    fn ratio_at(&self, y: &[f64], floor: f64) -> Option<f64> {
        let mut worst = 0.0f64;
        for i in 0..self.cones.k {
            let (s, q) = self.cones.at(i, y);
            if s < floor {
                return None;
            }
            worst = worst.max(q.iter().map(|v| v * v).sum::<f64>().sqrt() / s);
        }
        Some(worst)
    }
}

/// What the floored primal search tells.
pub(super) enum Primal {
    /// μ*, exactly: the floor is not active at the optimum.
    Exact(f64),
    /// An upper bound on μ* (a strictly feasible force), the floor active.
    Upper(f64),
    /// Nothing (no internal force with every normal force above the floor).
    Unknown,
}

/// The primal search over internal forces with every normal force at least `FLOOR` of the
/// total.
pub(super) fn primal(sc: &Scaled) -> Primal {
    let Some(internal) = Internal::new(sc) else {
        return Primal::Unknown;
    };
    let start = internal.ratio_at(&vec![0.0; internal.z.len()], FLOOR);
    let bound = start.unwrap_or(1e4);
    let gt = sc.torsion.unwrap_or(1.0).max(1.0);
    let radius = (1.0 + (bound * gt).powi(2)).sqrt();
    match internal.cones.least_ratio(FLOOR, Settings::ball(radius)) {
        Some((v, y)) if v <= bound => {
            // exact only if no normal force sits on the floor
            if internal.ratio_at(&y, 2.0 * FLOOR).is_some() {
                Primal::Exact(v)
            } else {
                Primal::Upper(v)
            }
        }
        _ => Primal::Unknown,
    }
}
