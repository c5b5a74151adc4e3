//! μ* and the squeeze by second-order cone programming (Clarabel, an interior-point solver):
//! polynomial in the number of contacts, with both bounds on μ* certified by arithmetic that
//! does not trust the solver.
//!
//! **The margin problem** at μ with weights `d_i > 0`, in each contact's own frame
//! (`f_i = f_n n_i + a e_1 + b e_2`, and for soft fingers `s = τ/γ`):
//!
//! ```text
//! t(μ) = max t   subject to   G̃ f = 0,   Σ_i f_n,i = 1,   ‖(a_i, b_i, s_i)‖ ≤ μ f_n,i − d_i t
//! ```
//!
//! A soft finger's torsional variable is `s = τ/γ`, so its column of `G̃` is `γ̃ (0, n_i)`
//! (`γ̃ = γ/L`): scale-free in the torsion — never `1/γ`. As `γ → 0` the column vanishes, but
//! μ*(soft) need not tend to μ*(point): where the point optimum unloads a finger, a soft finger
//! pressing nothing still carries torsion in the limit.
//!
//! **Upper bounds.** A solution with `t > 0` is an internal force strictly inside every cone
//! at μ; projected exactly onto `ker G̃`, its largest ratio `‖(a, b, s)‖ / f_n` is a μ with
//! force closure for every larger μ. Re-solving at that ratio with `d_i = f_n,i` (the weights of
//! Crouzeix, Ferland and Schaible's generalised Dinkelbach method) lowers it superlinearly to μ*.
//!
//! **Lower bounds.** The multipliers `w` of `G̃ f = 0` are a twist; its contact velocities
//! `y_i = G̃_iᵀ w` with `y_n,i ≥ μ' ‖z_i‖` for every contact prove that no internal force lies in
//! the open cones at μ' (theorem of alternatives; see the module docs of `grasp`), so
//! `μ' = min_i y_n,i / ‖z_i‖` is a lower bound on μ*, whatever the solver's accuracy. The search
//! ends when the two bounds agree to [`GAP`]; μ* is reported as the upper one (the safe side:
//! the grasp is force closure for every μ above it).
//!
//! **The search** (`grasp/search.rs`). `t(μ)` with weights 1 is increasing, with its root at
//! μ*: the secant through the last two probes above μ* (regula falsi, Illinois variant, once a
//! probe lands below) finds the root in a handful of cone programs, every probe's twist raising
//! the lower bound and its force lowering the upper one. Near the root the unweighted optimum
//! may unload a finger, so its ratio certifies little; from there Dinkelbach rounds (weights =
//! the best force's loads) close the upper bound superlinearly, usually in two programs. Ten
//! to twelve programs in all, where Dinkelbach from μ = 1 alone took twenty to thirty.

use super::map::Scaled;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{DMatrix, DVector, Matrix6, Vector6};

/// The relative gap between the certified bounds at which μ* is accepted.
pub(crate) const GAP: f64 = 1e-9;

/// The largest μ searched: a grasp that needs more is not force closure at any real friction.
pub(crate) const MAX_MU: f64 = 1e6;

/// A grasp in its contact frames: `G̃` with columns `(n_i, e_1, e_2[, γ̃ n_i])` per contact.
pub(crate) struct Local {
    /// `6 × wk`.
    pub g: DMatrix<f64>,
    /// Components per contact: 3 (point) or 4 (soft).
    pub w: usize,
    /// Per contact `[n, e_1, e_2]` (inward normal first).
    pub frames: Vec<[[f64; 3]; 3]>,
    /// Soft fingers: how the torsional variable enters (see [`Soft`]).
    pub soft: Option<Soft>,
}

/// A soft finger's torsional variable `v`, kept of order one at any `γ̃ = γ/L`: its column of
/// `G̃` is `col · (0, n_i)` and its cone coordinate `cone · v` (`= s = τ/γ`). For `γ̃ ≤ 1`,
/// `v = s` (`col = γ̃`, `cone = 1`); for `γ̃ > 1`, `v = τ/L` (`col = 1`, `cone = 1/γ̃`). No
/// entry exceeds 1, and neither `γ̃` nor `1/γ̃` is formed where it would overflow.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Soft {
    /// The column factor.
    pub col: f64,
    /// The cone factor.
    pub cone: f64,
    /// The torsional moment of a unit `v`: `γ` for `γ̃ ≤ 1`, `L` beyond.
    pub tau_per_v: f64,
}

/// An orthonormal tangent pair for the unit normal `n`.
fn tangents(n: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let a = if n[0].abs() < 0.6 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let e1 = crate::rotation::cross(n, a);
    let l = crate::rotation::dot(e1, e1).sqrt();
    let e1 = e1.map(|v| v / l);
    (e1, crate::rotation::cross(n, e1))
}

impl Local {
    pub fn new(sc: &Scaled) -> Local {
        let w = sc.width();
        let k = sc.n.len();
        let mut g = DMatrix::zeros(6, w * k);
        let mut frames = Vec::with_capacity(k);
        let soft = sc.gamma.map(|gamma| {
            let l = sc.length;
            if gamma <= l {
                Soft {
                    col: gamma / l,
                    cone: 1.0,
                    tau_per_v: gamma,
                }
            } else {
                Soft {
                    col: 1.0,
                    cone: l / gamma,
                    tau_per_v: l,
                }
            }
        });
        for i in 0..k {
            let n = sc.n[i];
            let (e1, e2) = tangents(n);
            for (j, d) in [n, e1, e2].iter().enumerate() {
                let m = crate::rotation::cross(sc.p[i], *d);
                for r in 0..3 {
                    g[(r, w * i + j)] = d[r];
                    g[(3 + r, w * i + j)] = m[r];
                }
            }
            if let Some(t) = soft {
                for r in 0..3 {
                    g[(3 + r, w * i + 3)] = t.col * n[r];
                }
            }
            frames.push([n, e1, e2]);
        }
        Local { g, w, frames, soft }
    }

    /// The number of contacts.
    pub fn k(&self) -> usize {
        self.frames.len()
    }

    /// `f` made internal to rounding: `f − W G̃ᵀ (G̃ W G̃ᵀ)⁻¹ G̃ f`, twice, with `W` the squares of
    /// the contacts' normal forces — the correction goes to the loaded contacts, so a nearly
    /// unloaded finger's ratio is not disturbed by the solver's residual. Whether `‖G̃ f‖` is
    /// then at rounding level (`1e-13 ‖f‖`): no certificate is made of an `f` for which it is
    /// not.
    #[must_use]
    pub fn project(&self, f: &mut [f64]) -> bool {
        self.project_onto(f, &[0.0; 6])
    }

    /// [`Self::project`] onto the affine set `G̃ f = rhs` instead (a force that balances the
    /// wrench `−rhs`): `f − W G̃ᵀ (G̃ W G̃ᵀ)⁻¹ (G̃ f − rhs)`, twice; whether `‖G̃ f − rhs‖` is then
    /// at rounding level.
    #[must_use]
    pub fn project_onto(&self, f: &mut [f64], rhs: &[f64; 6]) -> bool {
        let w = self.w;
        let top = (0..self.k()).map(|i| f[w * i].abs()).fold(0.0, f64::max);
        let weight: Vec<f64> = (0..self.k() * w)
            .map(|c| (f[c - c % w].abs().max(1e-6 * top)).powi(2))
            .collect();
        let mut gw = self.g.clone();
        for (c, wc) in weight.iter().enumerate() {
            gw.column_mut(c).scale_mut(*wc);
        }
        let m: Matrix6<f64> = (&gw * self.g.transpose()).fixed_view::<6, 6>(0, 0).into();
        if let Some(chol) = m.cholesky() {
            for _ in 0..2 {
                let r = &self.g * DVector::from_column_slice(f) - Vector6::from_column_slice(rhs);
                let y = chol.solve(&Vector6::from_column_slice(r.as_slice()));
                let corr = gw.transpose() * DVector::from_column_slice(y.as_slice());
                f.iter_mut().zip(corr.iter()).for_each(|(a, c)| *a -= c);
            }
        }
        let size = f.iter().map(|v| v * v).sum::<f64>().sqrt();
        let residual =
            (&self.g * DVector::from_column_slice(f) - Vector6::from_column_slice(rhs)).norm();
        size > 0.0 && residual <= 1e-13 * size.max(Vector6::from_column_slice(rhs).norm())
    }

    /// Per contact `(f_n, ‖(a, b, s)‖)`, `s = cone · v`.
    pub fn parts(&self, f: &[f64], i: usize) -> (f64, f64) {
        let c = &f[self.w * i..self.w * i + self.w];
        let s = self.soft.map_or(0.0, |t| t.cone * c[3]);
        (c[0], c[1].hypot(c[2]).hypot(s))
    }

    /// The largest ratio `‖(a, b, s)‖ / f_n` (`∞` where a normal force is not positive).
    pub fn ratio(&self, f: &[f64]) -> f64 {
        (0..self.k())
            .map(|i| match self.parts(f, i) {
                (n, q) if n > 0.0 => q / n,
                _ => f64::INFINITY,
            })
            .fold(0.0, f64::max)
    }

    /// The lower bound `min_i y_n,i / ‖z_i‖` a twist certifies (0 where it certifies nothing);
    /// a soft finger's `z_i = (y_a, y_b, y_v / cone)`.
    ///
    /// Contacts the twist nearly holds at rest (`‖y_i‖` below 1e-6 of the largest) are first
    /// put exactly at rest — the twist projected onto those that keep them still — since an
    /// optimum that unloads a finger is certified only by a twist that holds it still (the
    /// solver's twist leaves it moving by its tolerance, with any direction). A contact at rest
    /// to rounding (1e-12 of the largest velocity) imposes nothing: the bound holds to rounding.
    pub fn lower(&self, twist: &[f64]) -> f64 {
        [1.0, -1.0]
            .iter()
            .map(|sign| {
                let w: Vec<f64> = twist.iter().map(|v| sign * v).collect();
                self.lower_signed(&w)
                    .max(self.lower_signed(&self.rest_projected(&w)))
            })
            .fold(0.0, f64::max)
    }

    /// Per contact the velocity `y_i = G̃_iᵀ w` (contact coordinates).
    fn velocities(&self, twist: &[f64]) -> DVector<f64> {
        self.g.transpose() * DVector::from_column_slice(twist)
    }

    fn speed(&self, y: &DVector<f64>, i: usize) -> f64 {
        y.as_slice()[self.w * i..self.w * i + self.w]
            .iter()
            .map(|v| v * v)
            .sum::<f64>()
            .sqrt()
    }

    /// `twist` projected onto the twists that hold still the contacts it nearly holds still.
    fn rest_projected(&self, twist: &[f64]) -> Vec<f64> {
        let y = self.velocities(twist);
        let top = (0..self.k()).map(|i| self.speed(&y, i)).fold(0.0, f64::max);
        let rest: Vec<usize> = (0..self.k())
            .filter(|&i| self.speed(&y, i) <= 1e-6 * top)
            .collect();
        if rest.is_empty() {
            return twist.to_vec();
        }
        let w = self.w;
        let b = DMatrix::from_fn(w * rest.len(), 6, |r, c| {
            self.g[(c, w * rest[r / w] + r % w)]
        });
        let svd = b.svd(false, true);
        let Some(vt) = svd.v_t else {
            return twist.to_vec();
        };
        let smax = svd.singular_values.iter().fold(0.0f64, |a, &v| a.max(v));
        // remove the components along the rows that the resting contacts constrain
        let mut out = DVector::from_column_slice(twist);
        for (r, &sigma) in svd.singular_values.iter().enumerate() {
            if sigma > 1e-10 * smax {
                let v = vt.row(r).transpose();
                let along = v.dot(&out);
                out -= &v * along;
            }
        }
        out.as_slice().to_vec()
    }

    fn lower_signed(&self, twist: &[f64]) -> f64 {
        let y = self.velocities(twist);
        let top = (0..self.k()).map(|i| self.speed(&y, i)).fold(0.0, f64::max);
        if top == 0.0 {
            return 0.0;
        }
        let mut lo = f64::INFINITY;
        for i in 0..self.k() {
            if self.speed(&y, i) <= 1e-12 * top {
                continue; // at rest: inside its dual cone
            }
            let c = &y.as_slice()[self.w * i..self.w * i + self.w];
            let z = self.soft.map_or(0.0, |t| c[3] / t.cone);
            let (n, q) = (c[0], c[1].hypot(c[2]).hypot(z));
            if n < 0.0 || (n == 0.0 && q > 0.0) {
                return 0.0;
            }
            if q > 0.0 {
                lo = lo.min(n / q);
            }
        }
        lo
    }

    /// The force of contact `i` in the object frame and its torsional moment `τ = s γ`.
    pub fn force(&self, f: &[f64], i: usize) -> ([f64; 3], f64) {
        let c = &f[self.w * i..self.w * i + self.w];
        let [n, e1, e2] = self.frames[i];
        let v = [0, 1, 2].map(|r| c[0] * n[r] + c[1] * e1[r] + c[2] * e2[r]);
        let tau = self.soft.map_or(0.0, |t| c[3] * t.tau_per_v);
        (v, tau)
    }
}

/// A solution of the margin problem.
pub(crate) struct Margin {
    /// The optimal least weighted margin `t`.
    pub t: f64,
    /// The internal force in contact coordinates (projected onto `ker G̃`).
    pub f: Vec<f64>,
    /// The multipliers of `G̃ f = 0`: a twist.
    pub twist: [f64; 6],
    /// `dt*/dμ` by the envelope theorem: `Σ_i z_i f̃_n,i`, the multipliers of the cones' first
    /// rows (`μ f_n,i − d_i t ≥ ‖·‖`, where μ enters) times the normal forces (solver values,
    /// before the projection; zero for the problems without μ).
    pub slope: f64,
}

/// Solve the margin problem at `mu` with weights `d` (`None` where the solver fails).
pub(crate) fn margin(local: &Local, mu: f64, d: &[f64]) -> Option<Margin> {
    margin_for(local, mu, d, None)
}

/// The margin problem with `G̃ f = rhs` in place of `G̃ f = 0` where `rhs` is given (the
/// loaded problem of `grasp/loaded.rs`: the forces balance the wrench `−rhs`; they are then
/// not rescaled to `Σ f_n = 1` after the projection, which would unbalance them).
pub(crate) fn margin_for(
    local: &Local,
    mu: f64,
    d: &[f64],
    rhs: Option<&[f64; 6]>,
) -> Option<Margin> {
    let (a, b, cones) = margin_program(local, mu, d, rhs);
    let (x, z) = maximise_last(&a, &b, &cones, Some(1e-13))?;
    let nx = a.n;
    let mut f = x[..nx - 1].to_vec();
    if !local.project_onto(&mut f, rhs.unwrap_or(&[0.0; 6])) {
        return None;
    }
    let (w, k) = (local.w, local.k());
    let total: f64 = (0..k).map(|i| f[w * i]).sum();
    if total > 0.0 && rhs.is_none() {
        f.iter_mut().for_each(|v| *v /= total);
    }
    let mut twist = [0.0; 6];
    twist.copy_from_slice(&z[..6]);
    let slope = (0..k).map(|i| z[7 + k + w * i] * x[w * i]).sum();
    Some(Margin {
        t: x[nx - 1],
        f,
        twist,
        slope,
    })
}

/// The cone program of [`margin_for`]: `A`, `b` and the cones.
fn margin_program(
    local: &Local,
    mu: f64,
    d: &[f64],
    rhs: Option<&[f64; 6]>,
) -> (CscMatrix<f64>, Vec<f64>, Vec<SupportedConeT<f64>>) {
    let (w, k) = (local.w, local.k());
    let nx = w * k + 1;
    // rows: G̃ f = 0 (6), Σ f_n = 1, f_n,i ≥ 0 (k: bounds the loads, so the interior-point
    // iterates stay bounded where the margin is negative; no certificate is lost, a force
    // inside every cone has them), then the cones
    let m = 7 + k + w * k;
    let cone_row = |i: usize| 7 + k + w * i;
    let mut cols: Vec<Vec<(usize, f64)>> = Vec::with_capacity(nx);
    for i in 0..k {
        for j in 0..w {
            let c = w * i + j;
            let mut col: Vec<(usize, f64)> = (0..6)
                .map(|r| (r, local.g[(r, c)]))
                .filter(|e| e.1 != 0.0)
                .collect();
            let scale = if j == 3 {
                local.soft.map_or(1.0, |t| t.cone)
            } else {
                1.0
            };
            if j == 0 {
                col.push((6, 1.0));
                col.push((7 + i, -1.0));
                col.push((cone_row(i), -mu));
            } else if scale != 0.0 {
                col.push((cone_row(i) + j, -scale));
            }
            cols.push(col);
        }
    }
    cols.push((0..k).map(|i| (cone_row(i), d[i])).collect());
    let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
    for col in cols {
        for (r, v) in col {
            rowval.push(r);
            nzval.push(v);
        }
        colptr.push(rowval.len());
    }
    let a = CscMatrix::new(m, nx, colptr, rowval, nzval);
    let mut b = vec![0.0; m];
    if let Some(r) = rhs {
        b[..6].copy_from_slice(r);
    }
    b[6] = 1.0;
    let mut cones = vec![
        SupportedConeT::ZeroConeT(7),
        SupportedConeT::NonnegativeConeT(k),
    ];
    cones.extend((0..k).map(|_| SupportedConeT::SecondOrderConeT(w)));
    (a, b, cones)
}

/// The internal force with the largest least cone margin at `mu` (weights 1).
pub(crate) fn largest_margin(local: &Local, mu: f64) -> Option<Margin> {
    margin(local, mu, &vec![1.0; local.k()])
}

/// Frictionless force closure: whether some internal force presses along the normals alone
/// with every normal force positive (then μ* = 0). Solved as the margin problem at μ = 0 with
/// the tangential parts left out.
pub(crate) fn frictionless(local: &Local) -> Option<Vec<f64>> {
    let (w, k) = (local.w, local.k());
    let normals = Local {
        g: DMatrix::from_fn(6, k, |r, i| local.g[(r, w * i)]),
        w: 1,
        frames: local.frames.clone(),
        soft: None,
    };
    let m = margin_nonneg(&normals)?;
    (m.t > 1e-9 / k as f64).then(|| {
        let mut f = vec![0.0; w * k];
        (0..k).for_each(|i| f[w * i] = m.f[i]);
        f
    })
}

/// `max t` subject to `G̃ f = 0`, `Σ f = 1`, `f_i ≥ t` (one normal component per contact).
fn margin_nonneg(local: &Local) -> Option<Margin> {
    let k = local.k();
    let nx = k + 1;
    let mut trip = (Vec::new(), Vec::new(), Vec::new());
    let mut push = |r: usize, c: usize, v: f64| {
        trip.0.push(r);
        trip.1.push(c);
        trip.2.push(v);
    };
    for i in 0..k {
        for r in 0..6 {
            if local.g[(r, i)] != 0.0 {
                push(r, i, local.g[(r, i)]);
            }
        }
        push(6, i, 1.0);
        push(7 + i, i, -1.0);
        push(7 + i, k, 1.0);
    }
    let a = CscMatrix::new_from_triplets(7 + k, nx, trip.0, trip.1, trip.2);
    let mut b = vec![0.0; 7 + k];
    b[6] = 1.0;
    let cones = [
        SupportedConeT::ZeroConeT(7),
        SupportedConeT::NonnegativeConeT(k),
    ];
    let (x, _) = maximise_last(&a, &b, &cones, None)?;
    let mut f = x[..k].to_vec();
    if !local.project(&mut f) {
        return None;
    }
    let t = f.iter().copied().fold(f64::INFINITY, f64::min);
    Some(Margin {
        t,
        f,
        twist: [0.0; 6],
        slope: 0.0,
    })
}

/// Maximise the last variable of `x` subject to `A x + s = b`, `s ∈ cones` (Clarabel, quiet, at
/// most 100 iterations, tolerances `tol` where given); the primal and dual solutions where the
/// solver reports success.
pub(crate) fn maximise_last(
    a: &CscMatrix<f64>,
    b: &[f64],
    cones: &[SupportedConeT<f64>],
    tol: Option<f64>,
) -> Option<(Vec<f64>, Vec<f64>)> {
    let nx = a.n;
    let p = CscMatrix::zeros((nx, nx));
    let mut q = vec![0.0; nx];
    q[nx - 1] = -1.0;
    let mut settings = DefaultSettingsBuilder::default();
    settings.verbose(false).max_iter(100);
    if let Some(t) = tol {
        settings.tol_gap_abs(t).tol_gap_rel(t).tol_feas(t);
    }
    let mut solver = DefaultSolver::new(&p, &q, a, b, cones, settings.build().ok()?).ok()?;
    solver.solve();
    let s = solver.solution;
    matches!(s.status, SolverStatus::Solved | SolverStatus::AlmostSolved).then_some((s.x, s.z))
}
