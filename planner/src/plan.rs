//! Lafferriere–Sussmann planning for smooth driftless systems (seed §2, DESIGN.md §3).
//!
//! For each subsegment of the straight path from the current state to the next waypoint:
//! 1. fictitious inputs from `γ̇ = Σ b_i(γ) v_i` (minimum-norm least squares over the extended
//!    system of Hall brackets, with its smallest singular value reported; a path through a
//!    singularity is an error);
//! 2. the backward Philip Hall coordinates `ḣ = A(h) v` integrated over the subsegment;
//! 3. the group element `e^{h_s B_s} ⋯ e^{h_1 B_1}` realised by real piecewise-constant
//!    inputs (nested commutators with compensation, exact in the free nilpotent group);
//! 4. the real inputs simulated on the real fields with an adaptive high-order integrator.
//!
//! Nilpotent systems (of step ≤ the degree) reach the goal in one pass; others are replanned
//! from the state reached until `‖x − goal‖ ≤ tol`.

use crate::integrate::{dopri5, Gbs, IntegrateError, Tolerances};
use lie_core::basis::truncated_dimension;
use lie_core::coords::{backward_ode, BackwardOde};
use lie_core::eval::SystemEval;
use lie_core::synthesis::realize_backward;
use lie_core::tensor::TensorAlgebra;
use lie_core::BasisKind;

/// Tolerances for integrating the coordinate ODE `ḣ = A(h) v` over a subsegment.
const COORDINATE_TOLERANCES: Tolerances = Tolerances {
    rtol: 1e-12,
    atol: 1e-13,
    max_steps: 200_000,
};

/// Planner settings.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerConfig {
    /// Number of subsegments of the nominal path in each pass.
    pub segments: usize,
    /// Goal tolerance (Euclidean norm).
    pub tol: f64,
    /// Maximum number of passes.
    pub max_iterations: usize,
    /// Smallest acceptable singular value of the extended system along the path.
    pub min_singular_value: f64,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig {
            segments: 4,
            tol: 1e-8,
            max_iterations: 30,
            min_singular_value: 1e-8,
        }
    }
}

/// One piece of a plan: constant inputs `u` (one per field) for `duration ≥ 0`.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Input values.
    pub u: Vec<f64>,
    /// Duration.
    pub duration: f64,
}

/// Where a running plan is: reported after every subsegment.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Pass (1-based).
    pub pass: usize,
    /// Subsegment just finished (1-based).
    pub subsegment: usize,
    /// Subsegments per pass.
    pub subsegments: usize,
    /// Distance to the goal now.
    pub error: f64,
}

/// A plan and how it was obtained.
#[derive(Clone, Debug)]
pub struct Plan {
    /// Piecewise-constant inputs in time order.
    pub segments: Vec<Segment>,
    /// State reached by simulating the segments.
    pub final_state: Vec<f64>,
    /// `‖final_state − goal‖`.
    pub error: f64,
    /// Number of passes.
    pub iterations: usize,
    /// Goal error after each pass.
    pub errors: Vec<f64>,
    /// Smallest singular value of the extended system met along the paths.
    pub conditioning: f64,
}

/// The most subsegments per pass a planner accepts.
pub const MAX_SEGMENTS: usize = 10_000;

/// Why planning failed.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// Start or goal of the wrong size, or non-finite.
    #[error("bad input: {0}")]
    Input(String),
    /// The extended system does not span the tangent space on the path.
    #[error("the extended system is (nearly) singular at {at:?} (smallest singular value {sigma:.3e}, brackets up to degree {degree}): the system is not controllable there; if the real motion strayed there from the nominal path, use more subsegments")]
    Singular {
        /// Where.
        at: Vec<f64>,
        /// The smallest singular value.
        sigma: f64,
        /// Bracket degree.
        degree: usize,
    },
    /// The algebra refused.
    #[error(transparent)]
    Lie(#[from] lie_core::LieError),
    /// Simulation failed.
    #[error("simulation failed: {0}")]
    Simulate(#[from] IntegrateError),
    /// The simulated motion left the stable region (`Ψ ≤ 0`) even after halving the step.
    #[error("the motion is not stable: Ψ = {psi:.3e} ≤ 0 on the simulated motion from {at:?} even after {halvings} halvings of the step (seed §4); the task leaves the stable region (for a grasp: force closure is lost)")]
    Unstable {
        /// Start of the subsegment.
        at: Vec<f64>,
        /// Least Ψ met.
        psi: f64,
        /// Halvings tried.
        halvings: usize,
    },
    /// The stratified extended system does not span the bottom stratum's tangent space.
    #[error("not stratified manipulable: the extended system (brackets up to degree {degree}) has rank {rank} on the {dim}-dimensional bottom stratum; missing directions {missing:?}")]
    NotManipulable {
        /// Rank reached.
        rank: usize,
        /// Dimension of the bottom stratum.
        dim: usize,
        /// Bracket degree.
        degree: usize,
        /// Missing directions (orthonormal, in state coordinates).
        missing: Vec<Vec<f64>>,
    },
    /// Did not converge.
    #[error("no convergence after {iterations} passes: errors {errors:?}")]
    NoConvergence {
        /// Passes made.
        iterations: usize,
        /// Error after each.
        errors: Vec<f64>,
    },
}

/// The Lafferriere–Sussmann planner over any [`SystemEval`].
pub struct Planner<'a> {
    sys: &'a dyn SystemEval,
    params: Vec<f64>,
    degree: usize,
    ode: BackwardOde,
    group: TensorAlgebra,
    config: PlannerConfig,
    codim: usize,
}

impl<'a> Planner<'a> {
    /// A planner for `sys` (whose extended system must be the Hall brackets up to some degree)
    /// with parameter values `params`.
    pub fn new(
        sys: &'a dyn SystemEval,
        params: &[f64],
        config: PlannerConfig,
    ) -> Result<Self, PlanError> {
        let (m, s) = (sys.inputs(), sys.extended_len());
        let degree = (1..=32)
            .find(|&k| truncated_dimension(m, k) == Some(s as u128))
            .ok_or_else(|| {
                PlanError::Input(format!(
                    "{s} extended fields are not a Hall basis on {m} fields"
                ))
            })?;
        if params.len() != sys.params() {
            return Err(PlanError::Input(format!(
                "{} parameter values for a system with {}",
                params.len(),
                sys.params()
            )));
        }
        if config.segments == 0 {
            return Err(PlanError::Input("segments must be at least 1".into()));
        }
        if !(config.tol > 0.0 && config.tol.is_finite()) {
            return Err(PlanError::Input(format!(
                "the goal tolerance (--tol) must be positive and finite, got {}",
                config.tol
            )));
        }
        if config.segments > MAX_SEGMENTS {
            return Err(PlanError::Input(format!(
                "{} subsegments per pass is over the limit of {MAX_SEGMENTS} (each costs a least-squares solve and a simulation per pass; a few dozen are enough for any path, and --via gives a finer one)",
                config.segments
            )));
        }
        Ok(Planner {
            sys,
            params: params.to_vec(),
            degree,
            ode: backward_ode(m, degree, BasisKind::Hall)?,
            group: TensorAlgebra::new(m, degree, BasisKind::Hall)?,
            config,
            codim: 0,
        })
    }

    /// Plan on a submanifold of codimension `c` (the bottom stratum of a stratified system):
    /// the extended system must span its `n − c`-dimensional tangent space, not all of `Rⁿ`.
    pub fn on_submanifold(mut self, c: usize) -> Self {
        self.codim = c.min(self.sys.dim());
        self
    }

    /// The system planned on.
    pub fn system(&self) -> &'a dyn SystemEval {
        self.sys
    }

    /// The settings.
    pub fn config(&self) -> &PlannerConfig {
        &self.config
    }

    /// Plan one subsegment: real inputs (one-hot `±1` over the fields) that move `x` along the
    /// straight line to `w` in the free nilpotent approximation, and the smallest singular
    /// value of the extended system met on the line.
    pub fn step(&self, x: &[f64], w: &[f64]) -> Result<(Vec<Segment>, f64), PlanError> {
        self.check_point(x, "state")?;
        self.check_point(w, "waypoint")?;
        let mut sigma = f64::INFINITY;
        let real = self.subsegment(x, w, &mut sigma)?;
        Ok((one_hot(&real, self.sys.inputs()), sigma))
    }

    /// Bracket degree of the extended system.
    pub fn degree(&self) -> usize {
        self.degree
    }

    fn check_point(&self, x: &[f64], what: &str) -> Result<(), PlanError> {
        let n = self.sys.dim();
        if x.len() != n {
            return Err(PlanError::Input(format!(
                "{what} has {} numbers, the system has {n} states",
                x.len()
            )));
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(PlanError::Input(format!(
                "{what} entry {} is {}",
                i + 1,
                x[i]
            )));
        }
        Ok(())
    }

    /// Minimum-norm `v` with `B(x) v = d`, and the smallest singular value of `B(x)`.
    fn fictitious(&self, x: &[f64], d: &[f64]) -> Result<(Vec<f64>, f64), PlanError> {
        let (n, s) = (self.sys.dim(), self.sys.extended_len());
        let mut b = vec![0.0; n * s];
        self.sys.extended(x, &self.params, &mut b);
        if let Some(k) = b.iter().position(|v| !v.is_finite()) {
            return Err(PlanError::Input(format!(
                "extended field {} is not finite at {x:?} (component {}: {}): the state left the fields' domain",
                k / n.max(1) + 1,
                k % n.max(1) + 1,
                b[k]
            )));
        }
        let svd = crate::jacobi_svd::JacobiSvd::new(&b, n, s);
        let sv = svd.singular_values();
        let r = n - self.codim;
        let sigma = if r == 0 {
            f64::INFINITY
        } else if sv.len() >= r {
            sv[r - 1]
        } else {
            0.0
        };
        if sigma < self.config.min_singular_value {
            return Err(PlanError::Singular {
                at: x.to_vec(),
                sigma,
                degree: self.degree,
            });
        }
        Ok((svd.solve(d, 1e-12 * sv[0]), sigma))
    }

    /// The fictitious inputs along `x + τ d` as a Chebyshev interpolant on 5, 9, 17 or 33 points,
    /// accepted when it matches direct solves at three off-node points to 1e-11 (relative);
    /// `None` when none does (the caller then solves at every integrator stage). Also the
    /// smallest singular value met at the interpolant's points.
    ///
    /// The point sets are nested (those for `n` are every other one of those for `2n − 1`) and
    /// the three checks sit at points of the next set, so a finer interpolant reuses every
    /// solve made for the coarser one and its checks: 17 points cost 20 solves, not 40.
    fn fictitious_interpolant(
        &self,
        x: &[f64],
        d: &[f64],
    ) -> Result<Option<(crate::chebyshev::Chebyshev, f64)>, PlanError> {
        use crate::chebyshev::Chebyshev;
        const LEVELS: [usize; 4] = [5, 9, 17, 33];
        let finest = 2 * LEVELS[3] - 1; // the last level's checks are points of the next set
        let grid = Chebyshev::nodes(finest);
        let mut solved: Vec<Option<(Vec<f64>, f64)>> = vec![None; finest];
        let mut solve = |g: usize| -> Result<Vec<f64>, PlanError> {
            if solved[g].is_none() {
                let at: Vec<f64> = x.iter().zip(d).map(|(a, b)| a + grid[g] * b).collect();
                solved[g] = Some(self.fictitious(&at, d)?);
            }
            Ok(solved[g].as_ref().map_or_else(Vec::new, |s| s.0.clone()))
        };
        let mut v = vec![0.0; self.sys.extended_len()];
        for n in LEVELS {
            let stride = (finest - 1) / (n - 1);
            let values = (0..n)
                .map(|k| solve(k * stride))
                .collect::<Result<_, _>>()?;
            let cheb = Chebyshev::from_values(values);
            let mut ok = true;
            for k in [0, n / 2, n - 2] {
                let g = k * stride + stride / 2;
                let direct = solve(g)?;
                cheb.eval(grid[g], &mut v);
                let scale = direct.iter().fold(1e-300f64, |m, a| m.max(a.abs()));
                if direct
                    .iter()
                    .zip(&v)
                    .any(|(a, b)| (a - b).abs() > 1e-11 * scale)
                {
                    ok = false;
                    break;
                }
            }
            if ok {
                let sig = (0..n)
                    .filter_map(|k| solved[k * stride].as_ref().map(|s| s.1))
                    .fold(f64::INFINITY, f64::min);
                return Ok(Some((cheb, sig)));
            }
        }
        Ok(None)
    }

    /// Plan one subsegment from `x` along the straight line to `w`: the real inputs.
    fn subsegment(
        &self,
        x: &[f64],
        w: &[f64],
        sigma_min: &mut f64,
    ) -> Result<Vec<(u8, f64)>, PlanError> {
        let d: Vec<f64> = w.iter().zip(x).map(|(a, b)| a - b).collect();
        let s = self.sys.extended_len();
        let mut failure: Option<PlanError> = None;
        let mut sig = f64::INFINITY;
        let mut worst: Vec<f64> = x.to_vec();
        // v(τ) from a Chebyshev interpolant when one reproduces the direct solves
        if let Some((cheb, sigma)) = self.fictitious_interpolant(x, &d)? {
            let mut v = vec![0.0; s];
            let h = dopri5(
                |tau, h, hdot| {
                    cheb.eval(tau, &mut v);
                    self.ode.eval(h, &v, hdot);
                },
                0.0,
                1.0,
                &vec![0.0; s],
                COORDINATE_TOLERANCES,
            )?;
            *sigma_min = sigma_min.min(sigma);
            return self.real_inputs(&h);
        }
        let h = dopri5(
            |tau, h, hdot| {
                let g: Vec<f64> = x.iter().zip(&d).map(|(a, b)| a + tau * b).collect();
                match self.fictitious(&g, &d) {
                    Ok((v, sigma)) => {
                        if sigma < sig {
                            sig = sigma;
                            worst.clone_from(&g);
                        }
                        self.ode.eval(h, &v, hdot);
                    }
                    Err(e) => {
                        failure.get_or_insert(e);
                        hdot.iter_mut().for_each(|v| *v = 0.0);
                    }
                }
            },
            0.0,
            1.0,
            &vec![0.0; s],
            COORDINATE_TOLERANCES,
        );
        // a failure inside the right-hand side explains a failed integration best
        if let Some(e) = failure {
            return Err(e);
        }
        // fictitious inputs blowing up near a singularity make the integration fail: say so
        let h = match h {
            Err(_) if sig < 1e-4 => {
                return Err(PlanError::Singular {
                    at: worst,
                    sigma: sig,
                    degree: self.degree,
                })
            }
            other => other?,
        };
        *sigma_min = sigma_min.min(sig);
        self.real_inputs(&h)
    }

    /// Real flows realising the backward coordinates `h` (in forward/first-kind form).
    fn real_inputs(&self, h: &[f64]) -> Result<Vec<(u8, f64)>, PlanError> {
        Ok(realize_backward(&self.group, h)?.segments)
    }

    /// Simulate real segments from `x` on the system's fields.
    pub fn simulate(&self, x: &[f64], segments: &[Segment]) -> Result<Vec<f64>, PlanError> {
        simulate(self.sys, &self.params, x, segments)
    }

    /// Plan from `from` to `to`.
    pub fn plan(&self, from: &[f64], to: &[f64]) -> Result<Plan, PlanError> {
        self.plan_with_progress(from, to, &mut |_| {})
    }

    /// [`Self::plan`], calling `progress` after every subsegment.
    pub fn plan_with_progress(
        &self,
        from: &[f64],
        to: &[f64],
        progress: &mut dyn FnMut(Progress),
    ) -> Result<Plan, PlanError> {
        self.plan_via(from, &[], to, progress)
    }

    /// Plan along a user path: the polyline `from → via[0] → … → to` (each leg cut into the
    /// configured number of subsegments) on the first pass; replanning passes go straight to
    /// the goal from the state reached.
    pub fn plan_via(
        &self,
        from: &[f64],
        via: &[Vec<f64>],
        to: &[f64],
        progress: &mut dyn FnMut(Progress),
    ) -> Result<Plan, PlanError> {
        self.check_point(from, "start")?;
        self.check_point(to, "goal")?;
        for (i, v) in via.iter().enumerate() {
            self.check_point(v, &format!("via point {}", i + 1))?;
        }
        let m = self.sys.inputs();
        let mut x = from.to_vec();
        let mut segments: Vec<Segment> = Vec::new();
        let mut errors = Vec::new();
        let mut conditioning = f64::INFINITY;
        let dist = |a: &[f64]| {
            a.iter()
                .zip(to)
                .map(|(p, q)| (p - q).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        for pass in 0..self.config.max_iterations {
            // correction passes cover a tiny distance Δ; their error, ~ N (Δ/N)^{1+1/k} over N
            // subsegments, hardly depends on N, so they use just enough subsegments to keep
            // each no longer than one of the first pass
            let k = if pass == 0 {
                self.config.segments
            } else {
                let first = dist(from) / self.config.segments as f64;
                ((dist(&x) / first.max(1e-300)).ceil() as usize).clamp(1, self.config.segments)
            };
            // the nominal path of this pass as a polyline, cut into k subsegments per leg
            let mut corners: Vec<Vec<f64>> = vec![x.clone()];
            if pass == 0 {
                corners.extend(via.iter().cloned());
            }
            corners.push(to.to_vec());
            let waypoints: Vec<Vec<f64>> = corners
                .windows(2)
                .flat_map(|leg| {
                    (1..=k).map(move |i| {
                        leg[0]
                            .iter()
                            .zip(&leg[1])
                            .map(|(a, b)| a + (b - a) * i as f64 / k as f64)
                            .collect()
                    })
                })
                .collect();
            let total = waypoints.len();
            for (i, w) in waypoints.into_iter().enumerate() {
                let i = i + 1;
                let real = self.subsegment(&x, &w, &mut conditioning)?;
                let segs = one_hot(&real, m);
                x = self.simulate(&x, &segs)?;
                segments.extend(segs);
                progress(Progress {
                    pass: errors.len() + 1,
                    subsegment: i,
                    subsegments: total,
                    error: dist(&x),
                });
            }
            errors.push(dist(&x));
            if dist(&x) <= self.config.tol {
                return Ok(Plan {
                    segments,
                    error: dist(&x),
                    final_state: x,
                    iterations: errors.len(),
                    errors,
                    conditioning,
                });
            }
        }
        Err(PlanError::NoConvergence {
            iterations: errors.len(),
            errors,
        })
    }
}

/// Real flows `(field, signed time)` as segments with one-hot inputs `±1`; zero times dropped.
fn one_hot(real: &[(u8, f64)], m: usize) -> Vec<Segment> {
    real.iter()
        .filter(|&&(_, t)| t != 0.0)
        .map(|&(l, t)| {
            let mut u = vec![0.0; m];
            u[l as usize] = t.signum();
            Segment {
                u,
                duration: t.abs(),
            }
        })
        .collect()
}

mod simulate;
pub use simulate::{sample_trajectory, simulate, Sample, Simulator};
