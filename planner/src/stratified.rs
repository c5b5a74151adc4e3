//! Stratified motion planning (seed §§3–4, DESIGN.md §3 step 6).
//!
//! The smooth planner runs on the bottom stratum `S_B` over the stratified extended system
//! ([`lie_core::stratified::StratifiedExtension`]); every flow along a generator that comes from
//! a higher stratum `S` is executed as the gait
//! *lift* (the lift fields of `S` for `+ε`), *flow* (the field on `S`), *place* (the lift fields
//! for `−ε`, in reverse order), which is exactly the flow of the generator (seed eqs. 10–13 for
//! decoupled fields, the pull-back identity `φ^{-1} ∘ Φ^g_t ∘ φ = Φ^{φ^*g}_t` otherwise).
//! Consecutive flows on the same higher stratum share one lift and one place.
//!
//! **Gait choices at bracket degree 1** (where the flows on different strata realise no
//! bracket, so their order is free): the visits of the higher strata are ordered to keep the
//! least `Ψ` largest (`order.rs`: for a hand, which finger to lift when), and each is solved
//! from the state the visits before it reached (`aim.rs`: a finger lands on its goal in the
//! first pass, so no correction pass lifts it again).
//!
//! **Stability step control (seed §4).** With a stability function `Ψ` (`Ψ > 0` stable), each
//! subsegment reports the conservative step of eq. 15,
//! `Δ ≤ (R / (N K C))^k` — `R` the distance to `Ψ = 0` (first-order estimate `Ψ/‖∇Ψ‖`),
//! `K` the largest field norm at the point, `C = 1/σ_min` the bound of the fictitious inputs,
//! `N` the number of real flows, `k` the bracket degree — and the adaptive rule: a subsegment
//! whose simulated real motion (every segment end and `samples` points inside) reaches
//! `Ψ ≤ 0` is halved, up to `max_halvings` times; the plan reports the least `Ψ` met.

use crate::plan::{PlanError, Planner, PlannerConfig, Segment, Simulator};
use lie_core::controllability::{manipulability, Manipulability};
use lie_core::eval::SystemEval;

mod aim;
mod gait;
mod order;
pub use strata_spec::{Layout, StratumLayout};

/// What a segment of a stratified plan does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Role {
    /// Leave the bottom stratum: the lift fields of a higher stratum for `+ε`.
    Lift,
    /// Flow along one field (on the bottom stratum or on a lifted one).
    Flow,
    /// Return to the bottom stratum: the lift fields for `−ε`, in reverse order.
    Place,
}

impl Role {
    /// `lift`, `flow` or `place` (as in the plan JSON).
    pub fn as_str(self) -> &'static str {
        match self {
            Role::Lift => "lift",
            Role::Flow => "flow",
            Role::Place => "place",
        }
    }
}

impl std::fmt::Display for Role {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A piece of a stratified plan: constant inputs `u` over the fields of `stratum` (declared
/// order) for `duration ≥ 0`.
#[derive(Clone, Debug, PartialEq)]
pub struct StratSegment {
    /// Stratum index.
    pub stratum: usize,
    /// One input per field of the stratum.
    pub u: Vec<f64>,
    /// Duration.
    pub duration: f64,
    /// What the segment does.
    pub role: Role,
}

/// Flows on higher strata shorter than this are dropped rather than lifted for.
pub const MIN_LIFTED_FLOW: f64 = 1e-13;

/// Settings of the stratified planner.
#[derive(Clone, Debug, PartialEq)]
pub struct StratifiedConfig {
    /// Settings of the smooth planner on the bottom stratum.
    pub planner: PlannerConfig,
    /// Lift height `ε` (time along the lift fields).
    pub lift: f64,
    /// How often a subsegment may be halved when `Ψ ≤ 0` on its simulated motion.
    pub max_halvings: usize,
    /// Points checked inside each segment for `Ψ` (besides its end).
    pub samples: usize,
    /// Largest allowed `|Φ_j|` for the contacts of the stratum in force.
    pub contact_tol: f64,
    /// At bracket degree 1 with a `Ψ`: visit the lifted strata in the order that keeps the
    /// least `Ψ` largest (a gait choice that lowers μ* for a hand; see `order.rs`).
    pub order_strata: bool,
    /// At bracket degree 1: solve each lifted visit's inputs from the state the visits before
    /// it reached, not from the step's start (see `aim.rs`).
    pub aim_visits: bool,
}

impl Default for StratifiedConfig {
    fn default() -> Self {
        StratifiedConfig {
            planner: PlannerConfig::default(),
            lift: lie_core::stratified::DEFAULT_LIFT,
            max_halvings: 6,
            samples: 0,
            contact_tol: 1e-9,
            order_strata: true,
            aim_visits: true,
        }
    }
}

/// A stability function `Ψ(x)`: positive where the system is stable.
pub type Psi<'a> = &'a dyn Fn(&[f64]) -> f64;

/// A stratified plan.
#[derive(Clone, Debug)]
pub struct StratPlan {
    /// Segments in time order.
    pub segments: Vec<StratSegment>,
    /// Simulated final state.
    pub final_state: Vec<f64>,
    /// Goal error.
    pub error: f64,
    /// Passes made.
    pub iterations: usize,
    /// Goal error after each pass.
    pub errors: Vec<f64>,
    /// Smallest singular value of the extended system met.
    pub conditioning: f64,
    /// Least `Ψ` on the simulated motion (`+∞` without a `Ψ`).
    pub min_psi: f64,
    /// Least conservative step of seed eq. 15 over the subsegments (`+∞` without a `Ψ`).
    pub conservative_step: f64,
    /// Largest step actually taken.
    pub step: f64,
    /// How many times a subsegment was halved.
    pub halvings: usize,
    /// Number of lifts (finger or leg lifts) in the plan.
    pub lifts: usize,
}

/// The stratified planner.
pub struct StratifiedPlanner<'a> {
    strata: &'a dyn SystemEval,
    params: Vec<f64>,
    layout: &'a Layout,
    planner: Planner<'a>,
    ext_params: Vec<f64>,
    config: StratifiedConfig,
    psi: Option<Psi<'a>>,
}

impl<'a> StratifiedPlanner<'a> {
    /// A planner over the strata's fields `strata` (all strata's fields in declared order, as
    /// generated or interpreted for a stratified spec) and the extended system `ext` (the
    /// generators' Hall brackets), with the original parameters `params`.
    pub fn new(
        strata: &'a dyn SystemEval,
        ext: &'a dyn SystemEval,
        layout: &'a Layout,
        params: &[f64],
        config: StratifiedConfig,
    ) -> Result<Self, PlanError> {
        if strata.inputs() != layout.total_fields() {
            return Err(PlanError::Input(format!(
                "the strata system has {} fields, the layout {}",
                strata.inputs(),
                layout.total_fields()
            )));
        }
        if !(config.lift.is_finite() && config.lift > 0.0) {
            return Err(PlanError::Input(format!(
                "lift height must be positive, got {}",
                config.lift
            )));
        }
        let mut ext_params = params.to_vec();
        ext_params.push(config.lift);
        let codim = layout.strata[layout.bottom].contacts.len();
        let planner = Planner::new(ext, &ext_params, config.planner.clone())?.on_submanifold(codim);
        Ok(StratifiedPlanner {
            strata,
            params: params.to_vec(),
            layout,
            planner,
            ext_params,
            config,
            psi: None,
        })
    }

    /// Use the stability function `psi` for step control.
    pub fn with_psi(mut self, psi: Psi<'a>) -> Self {
        self.psi = Some(psi);
        self
    }

    /// Bracket degree of the extended system.
    pub fn degree(&self) -> usize {
        self.planner.degree()
    }

    /// Stratified manipulability at `x` ([`lie_core::controllability::manipulability`]).
    pub fn manipulability(&self, x: &[f64]) -> Manipulability {
        manipulability(
            self.strata,
            self.planner.system(),
            &self.layout.strata[self.layout.bottom].contacts,
            &self.params,
            &self.ext_params,
            x,
        )
    }

    fn check_on_bottom(&self, x: &[f64], what: &str) -> Result<(), PlanError> {
        let c = self.strata.constraints_len();
        let mut phi = vec![0.0; c];
        if x.len() != self.strata.dim() {
            return Err(PlanError::Input(format!(
                "{what} has {} numbers, the system has {} states",
                x.len(),
                self.strata.dim()
            )));
        }
        self.strata.constraints(x, &self.params, &mut phi);
        for &j in &self.layout.strata[self.layout.bottom].contacts {
            if phi[j].abs() > self.config.contact_tol {
                return Err(PlanError::Input(format!(
                    "{what} is not on the bottom stratum: constraint `{}` is {:.3e}, not 0",
                    self.layout.constraints[j], phi[j]
                )));
            }
        }
        Ok(())
    }

    fn check_tangency(&self, x: &[f64]) -> Result<(), PlanError> {
        let pairs = &self.layout.tangency;
        if !pairs.is_empty() {
            let (n, c) = (self.strata.dim(), self.strata.constraints_len());
            let mut grad = vec![0.0; n * c];
            self.strata.constraint_gradients(x, &self.params, &mut grad);
            let mut b = vec![0.0; n];
            for &(i, j) in pairs {
                self.planner.system().field(i, x, &self.ext_params, &mut b);
                let v: f64 = grad[j * n..(j + 1) * n]
                    .iter()
                    .zip(&b)
                    .map(|(g, f)| g * f)
                    .sum();
                if v.abs() > 1e-9 {
                    let (k, f, _) = self.layout.generators[i];
                    return Err(PlanError::Input(format!(
                        "the field `{}` of stratum {} is not tangent to the bottom stratum at {x:?}: ⟨dΦ_{}, b⟩ = {v:.3e} (seed eq. 14); it cannot be used there",
                        self.layout.strata[k].fields[f], k + 1, self.layout.constraints[j]
                    )));
                }
            }
        }
        Ok(())
    }

    /// Simulate stratified segments from `x`; returns the final state and the least `Ψ` met.
    pub fn simulate(&self, x: &[f64], segs: &[StratSegment]) -> Result<(Vec<f64>, f64), PlanError> {
        simulate_strata(
            self.strata,
            self.layout,
            &self.params,
            x,
            segs,
            self.psi,
            self.config.samples,
        )
    }

    /// Plan from `from` to `to` (both on the bottom stratum).
    pub fn plan(&self, from: &[f64], to: &[f64]) -> Result<StratPlan, PlanError> {
        self.plan_via(from, &[], to)
    }

    /// Plan along the polyline `from → via… → to`.
    pub fn plan_via(
        &self,
        from: &[f64],
        via: &[Vec<f64>],
        to: &[f64],
    ) -> Result<StratPlan, PlanError> {
        self.check_on_bottom(from, "the start")?;
        self.check_on_bottom(to, "the goal")?;
        for (i, v) in via.iter().enumerate() {
            self.check_on_bottom(v, &format!("via point {}", i + 1))?;
        }
        self.check_tangency(from)?;
        let report = self.manipulability(from);
        if report.rank < report.dim {
            return Err(PlanError::NotManipulable {
                rank: report.rank,
                dim: report.dim,
                degree: self.degree(),
                missing: report.missing,
            });
        }
        let cfg = &self.config.planner;
        let dist = |a: &[f64]| norm(&diff(a, to));
        let mut st = State {
            x: from.to_vec(),
            segments: Vec::new(),
            conditioning: f64::INFINITY,
            min_psi: self.psi.map_or(f64::INFINITY, |p| p(from)),
            conservative: f64::INFINITY,
            step: 0.0,
            halvings: 0,
            pass: 0,
        };
        let mut errors = Vec::new();
        for pass in 0..cfg.max_iterations {
            st.pass = pass;
            let mut corners = vec![st.x.clone()];
            if pass == 0 {
                corners.extend(via.iter().cloned());
            }
            corners.push(to.to_vec());
            let k = cfg.segments;
            for leg in corners.windows(2) {
                for i in 1..=k {
                    let w: Vec<f64> = leg[0]
                        .iter()
                        .zip(&leg[1])
                        .map(|(a, b)| a + (b - a) * i as f64 / k as f64)
                        .collect();
                    self.advance(&mut st, &w, 0)?;
                }
            }
            errors.push(dist(&st.x));
            if dist(&st.x) <= cfg.tol {
                let lifts = st.segments.iter().filter(|s| s.role == Role::Lift).count();
                return Ok(StratPlan {
                    error: dist(&st.x),
                    final_state: st.x,
                    segments: st.segments,
                    iterations: errors.len(),
                    errors,
                    conditioning: st.conditioning,
                    min_psi: st.min_psi,
                    conservative_step: st.conservative,
                    step: st.step,
                    halvings: st.halvings,
                    lifts,
                });
            }
        }
        Err(PlanError::NoConvergence {
            iterations: errors.len(),
            errors,
        })
    }

    /// Move from `st.x` towards `w`, halving while `Ψ ≤ 0` on the simulated motion.
    fn advance(&self, st: &mut State, w: &[f64], depth: usize) -> Result<(), PlanError> {
        let (gens, sigma) = self.planner.step(&st.x, w)?;
        let segs = self.order_strata(&st.x, self.gait(&gens))?;
        let segs = self.aim_visits(&st.x, w, segs)?;
        // the states visited feed the eq. 15 bound, reported for the first pass only
        let mut visited = Vec::new();
        let (x1, psi) = simulate_strata_recording(
            self.strata,
            self.layout,
            &self.params,
            &st.x,
            &segs,
            self.psi,
            self.config.samples,
            (st.pass == 0).then_some(&mut visited),
        )?;
        if psi <= 0.0 {
            if depth >= self.config.max_halvings {
                return Err(PlanError::Unstable {
                    at: st.x.clone(),
                    psi,
                    halvings: depth,
                });
            }
            st.halvings += 1;
            let mid: Vec<f64> = st.x.iter().zip(w).map(|(a, b)| 0.5 * (a + b)).collect();
            self.advance(st, &mid, depth + 1)?;
            return self.advance(st, w, depth + 1);
        }
        self.check_tangency(&x1)?;
        let delta = norm(&diff(w, &st.x));
        // the bound of eq. 15 is reported for the nominal steps (first pass), where the step
        // size is chosen; correction passes are tiny
        if self.psi.is_some() && st.pass == 0 {
            let bound = self.conservative_step(&st.x, &visited, sigma, gens.len());
            st.conservative = st.conservative.min(bound);
        }
        st.step = st.step.max(delta);
        st.conditioning = st.conditioning.min(sigma);
        st.min_psi = st.min_psi.min(psi);
        st.x = x1;
        st.segments.extend(segs);
        Ok(())
    }

    /// The step bound of seed eq. 15 at `x`: `(R / (N K C))^k`, with `R = Ψ(x)/L` and `L` the
    /// largest secant slope `|Ψ(y) − Ψ(x)| / ‖y − x‖` over the states `y` the simulated motion
    /// visited (a Lipschitz estimate that costs no extra evaluations of `Ψ`).
    fn conservative_step(
        &self,
        x: &[f64],
        samples: &[(Vec<f64>, f64)],
        sigma: f64,
        flows: usize,
    ) -> f64 {
        let n = x.len();
        let Some(p0) = samples.first().map(|s| s.1) else {
            return f64::INFINITY;
        };
        let slope = samples
            .iter()
            .skip(1)
            .map(|(y, p)| (p - p0).abs() / norm(&diff(y, x)).max(1e-300))
            .fold(0.0f64, f64::max);
        let r = if slope > 0.0 {
            p0 / slope
        } else {
            f64::INFINITY
        };
        let m = self.strata.inputs();
        let mut g = vec![0.0; n * m];
        self.strata.fields(x, &self.params, &mut g);
        let k_bound = g.chunks(n).map(norm).fold(0.0f64, f64::max).max(1e-300);
        let c = 1.0 / sigma;
        (r / (flows.max(1) as f64 * k_bound * c)).powi(self.degree() as i32)
    }
}

struct State {
    x: Vec<f64>,
    segments: Vec<StratSegment>,
    conditioning: f64,
    min_psi: f64,
    conservative: f64,
    step: f64,
    halvings: usize,
    pass: usize,
}

fn diff(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(p, q)| p - q).collect()
}

fn norm(a: &[f64]) -> f64 {
    a.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// Simulate stratified segments on the strata's fields from `x0`; returns the final state and
/// the least `Ψ` at the segment ends (and `samples` inner points per segment).
pub fn simulate_strata(
    strata: &dyn SystemEval,
    layout: &Layout,
    params: &[f64],
    x0: &[f64],
    segs: &[StratSegment],
    psi: Option<Psi>,
    samples: usize,
) -> Result<(Vec<f64>, f64), PlanError> {
    simulate_strata_recording(strata, layout, params, x0, segs, psi, samples, None)
}

/// [`simulate_strata`], also recording `(state, Ψ)` at the start and every checked point.
#[allow(clippy::too_many_arguments)]
fn simulate_strata_recording(
    strata: &dyn SystemEval,
    layout: &Layout,
    params: &[f64],
    x0: &[f64],
    segs: &[StratSegment],
    psi: Option<Psi>,
    samples: usize,
    mut record: Option<&mut Vec<(Vec<f64>, f64)>>,
) -> Result<(Vec<f64>, f64), PlanError> {
    let m = strata.inputs();
    let mut x = x0.to_vec();
    let mut sim = Simulator::new(strata, params);
    let mut min_psi = f64::INFINITY;
    if let (Some(p), Some(r)) = (psi, record.as_deref_mut()) {
        r.push((x.clone(), p(&x)));
    }
    for s in segs {
        let st = layout.strata.get(s.stratum).ok_or_else(|| {
            PlanError::Input(format!("segment on unknown stratum {}", s.stratum + 1))
        })?;
        if s.u.len() != st.fields.len() {
            return Err(PlanError::Input(format!(
                "segment on stratum {} has {} inputs, the stratum has {} fields",
                s.stratum + 1,
                s.u.len(),
                st.fields.len()
            )));
        }
        let mut u = vec![0.0; m];
        u[st.offset..st.offset + s.u.len()].copy_from_slice(&s.u);
        let pieces = samples + 1;
        for _ in 0..pieces {
            let piece = Segment {
                u: u.clone(),
                duration: s.duration / pieces as f64,
            };
            sim.run(&mut x, &piece)?;
            if let Some(p) = psi {
                let v = p(&x);
                min_psi = min_psi.min(v);
                if let Some(r) = record.as_deref_mut() {
                    r.push((x.clone(), v));
                }
            }
        }
    }
    Ok((x, min_psi))
}
