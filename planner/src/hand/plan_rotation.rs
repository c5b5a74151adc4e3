//! The finger-gaiting rotation task of seed §5 on a [`HandModel`]: every subsegment planned by
//! the [`StratifiedPlanner`] in the re-centred Cayley chart with `Ψ = μ/s − μ*` as the stability
//! function, the world frames of a traced plan (joint angles, μ*, the certifying squeeze), and
//! the least friction coefficient with which a task plans.
//!
//! The task: rotate the object by `angle` about `axis` in `subsegments` pieces, every finger
//! returning to its nominal contact (where its ray from the object centre meets the surface).
//! Each piece is planned in the Cayley chart re-centred at the orientation reached, with
//! `Ψ = μ/s − μ*` (force closure with the friction safety factor `s` of `[contact] safety`) as
//! the stability function, so every finger lift keeps the remaining fingers in force closure
//! with a margin: every grasp visited holds with `μ/s`.

use super::data::HandData;
use super::hand_plan::{
    Frame, HandPlan, PieceReport, Resume, StageTimes, RESUMED_LINK_ALLOWANCE, RESUMED_LINK_FLOOR,
};
use super::settings::PlanSettings;
use super::Task;
use crate::hand::Hand;
use crate::hand::{HandError, HandModel};
use crate::plan::PlanError;
use crate::rotation::{cayley_inv, mul, rodrigues, transpose, Rotation};
use crate::stratified::{Layout, StratPlan, StratifiedPlanner};
use lie_core::eval::SystemEval;
use std::cell::RefCell;
use std::time::{Duration, Instant};

/// The systems a hand plans over: all strata's fields with the contact constraints, the
/// stratified extended system on the bottom stratum, and their layout (generated or
/// interpreted; [`super::HandPlanner::systems`]).
#[derive(Clone, Copy)]
pub struct HandSystems<'a> {
    /// All strata's fields and the contact constraints.
    pub strata: &'a dyn SystemEval,
    /// The stratified extended system on the bottom stratum.
    pub ext: &'a dyn SystemEval,
    /// Fields per stratum, lifts, transfers.
    pub layout: &'a Layout,
}

/// `(u_i, v_i, h_i)` of the `nf` fingers in state `x`.
fn finger_coordinates(x: &[f64], nf: usize) -> Vec<[f64; 3]> {
    (0..nf)
        .map(|i| {
            let s = Hand::finger_state(i);
            [x[s], x[s + 1], x[s + 2]]
        })
        .collect()
}

/// Plan the hand's rotation task (see the module docs) over `sys`, from the nominal grasp or,
/// with `resume`, from a measured state: the rest of the task (subsegments
/// `resume.subsegment..`) planned from where the object and the contacts really are, toward the
/// task's own subsegment goals — what the Lafferriere–Sussmann iterations do within a
/// subsegment, applied to the real state. With `settings.trace`, every segment end is recorded
/// as a [`Frame`] (inverse kinematics of every finger and the exact μ*); without, only the plan
/// is made (force closure checked through Ψ, reachability at the end of every subsegment).
/// μ* is memoised in `data`.
///
/// Where force closure is lost the error says so; the least μ with which the task plans is a
/// separate search ([`least_friction_for_task`](super::least_friction_for_task),
/// [`with_least_friction`](super::with_least_friction)).
pub fn plan_rotation(
    model: &HandModel,
    sys: HandSystems<'_>,
    task: &Task,
    resume: Option<&Resume>,
    settings: &PlanSettings,
    data: &mut HandData,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<HandPlan, HandError> {
    model.check_scale()?;
    task.check()?;
    // the loaded μ* search starts from the previous sample's, within this plan only: a plan
    // does not depend on what the workspace planned before
    data.loaded_guess.clear();
    let data = RefCell::new(data);
    let mu_p = settings.planning_mu();
    let psi = |x: &[f64]| model.psi(&mut data.borrow_mut(), x, mu_p);
    let stratified = StratifiedPlanner::new(
        sys.strata,
        sys.ext,
        sys.layout,
        model.surface.params(),
        settings.stratified.clone(),
    )
    .map_err(|e| HandError::Plan {
        subsegment: 0,
        source: e,
    })?
    .with_psi(&psi);
    let mut run = Run::start(model, sys, settings, &data, resume)?;
    for k in run.first..task.subsegments {
        progress(k + 1, task.subsegments);
        run.subsegment(&stratified, task, k)?;
    }
    run.finish(task)
}

/// One run of the rotation task: its context and what it has built so far.
struct Run<'a, 'd> {
    model: &'a HandModel,
    sys: HandSystems<'a>,
    settings: &'a PlanSettings,
    data: &'a RefCell<&'d mut HandData>,
    /// The first subsegment planned.
    first: usize,
    /// The chart's centre `R_0` and the state in that chart.
    r0: Rotation,
    x: Vec<f64>,
    joints: Vec<Vec<f64>>,
    clearance: Vec<f64>,
    /// How deep each finger's links may be inside the object ([`HandPlan::link_allowance`]).
    allowance: Vec<f64>,
    finger_distance: f64,
    palm_clearance: f64,
    curvature: f64,
    min_psi: f64,
    t: f64,
    frames: Vec<Frame>,
    segments: Vec<crate::stratified::StratSegment>,
    charts: Vec<usize>,
    chart_states: Vec<Vec<f64>>,
    pieces: Vec<PieceReport>,
    kin_time: Duration,
    plan_time: Duration,
    closure0: Duration,
}

impl<'a, 'd> Run<'a, 'd> {
    fn closure_time(&self) -> Duration {
        self.data.borrow().closure_time
    }

    fn mu_star(&self, x: &[f64], when: &str) -> Result<f64, HandError> {
        self.model
            .mu_star(&mut self.data.borrow_mut(), x)
            .map_err(|e| HandError::Closure {
                when: when.into(),
                source: e,
            })
    }

    fn squeeze(
        &self,
        x: &[f64],
        when: &str,
    ) -> Result<Vec<Option<crate::grasp::ContactForce>>, HandError> {
        self.model
            .squeeze(&mut self.data.borrow_mut(), x, self.settings.planning_mu())
            .map_err(|e| HandError::Closure {
                when: when.into(),
                source: e,
            })
    }

    /// The initial grasp (seed §5): the nominal one or the measured one, every finger's joints
    /// by inverse kinematics, its links clear of the object, force closure with `μ / s`.
    fn start(
        model: &'a HandModel,
        sys: HandSystems<'a>,
        settings: &'a PlanSettings,
        data: &'a RefCell<&'d mut HandData>,
        resume: Option<&Resume>,
    ) -> Result<Self, HandError> {
        let t_kin = Instant::now();
        let nf = model.hand.fingers.len();
        let (r0, x, first) = match resume {
            None => (Rotation::identity(), model.nominal_state()?, 0),
            Some(m) => (m.rotation, resumed_state(m, model)?, m.subsegment),
        };
        let p0 = [x[0], x[1], x[2]];
        let measured = resume.and_then(|m| m.joints.as_ref());
        let mut joints: Vec<Vec<f64>> = Vec::new();
        for i in 0..nf {
            let target = model.tip_world(&x, &r0, i);
            let what = "its contact at the start";
            joints.push(match measured {
                Some(q) => model.inverse(i, target, Some(&q[i]), what)?,
                None => model.inverse_clear(i, target, &r0, p0, what)?,
            });
        }
        let closure0 = data.borrow().closure_time;
        data.borrow_mut().centre = r0;
        let mut run = Run {
            model,
            sys,
            settings,
            data,
            first,
            r0,
            x,
            joints,
            clearance: vec![f64::INFINITY; nf],
            allowance: vec![0.0; nf],
            finger_distance: f64::INFINITY,
            palm_clearance: f64::INFINITY,
            curvature: 0.0,
            min_psi: f64::INFINITY,
            t: 0.0,
            frames: Vec::new(),
            segments: Vec::new(),
            charts: Vec::new(),
            chart_states: Vec::new(),
            pieces: Vec::new(),
            kin_time: Duration::ZERO,
            plan_time: Duration::ZERO,
            closure0,
        };
        let x = run.x.clone();
        if resume.is_some() {
            run.allow_measured_contacts(&x);
        }
        run.check_clearance(&x, "at the start")?;
        let mu0 = run.mu_star(&x, "at the start")?;
        if mu0 >= settings.planning_mu() {
            return Err(run.friction_lost("at the start".into(), mu0));
        }
        run.kin_time += t_kin.elapsed();
        let forces = if settings.trace {
            run.squeeze(&x, "at the start")?
        } else {
            Vec::new()
        };
        run.frames.push(Frame {
            t: 0.0,
            r: r0,
            p: p0,
            fingers: finger_coordinates(&x, nf),
            joints: run.joints.clone(),
            mu_star: mu0,
            forces,
            stratum: sys.layout.bottom,
        });
        Ok(run)
    }

    fn friction_lost(&self, when: String, seen: f64) -> HandError {
        let h = &self.model.hand;
        let load = h.static_load();
        let when = if load == [0.0; 3] {
            when
        } else {
            format!(
                "{when}, carrying the load {load:?} with squeeze {}",
                h.squeeze
            )
        };
        HandError::Friction {
            when,
            seen,
            mu: self.settings.mu,
            safety: self.settings.safety,
            least: None,
        }
    }

    /// A resumed (measured) start: every finger whose links already touch the object there
    /// may keep them as deep as [`RESUMED_LINK_ALLOWANCE`] times that.
    fn allow_measured_contacts(&mut self, y: &[f64]) {
        let r = HandModel::orientation(y, &self.r0);
        let p = [y[0], y[1], y[2]];
        let floor = RESUMED_LINK_FLOOR * self.model.size();
        for (i, th) in self.joints.iter().enumerate() {
            let (d, _) = self.model.clearance_below(i, th, &r, p, f64::INFINITY);
            self.allowance[i] = (RESUMED_LINK_ALLOWANCE * (-d).max(0.0)).max(floor);
        }
    }

    /// Check every finger's links against the object (and each other) in state `y` (chart at
    /// the run's `R_0`) with the run's joints; keep the least clearances seen; refuse a link
    /// inside the object (deeper than its allowance) or two fingers touching.
    fn check_clearance(&mut self, y: &[f64], when: &str) -> Result<(), HandError> {
        let r = HandModel::orientation(y, &self.r0);
        let p = [y[0], y[1], y[2]];
        for (i, th) in self.joints.iter().enumerate() {
            let (d, link) = self.model.clearance_below(i, th, &r, p, self.clearance[i]);
            if link_inside(d, self.allowance[i]) {
                return Err(HandError::Collision {
                    finger: self.model.hand.fingers[i].name.clone(),
                    link,
                    depth: -d,
                    what: format!("its fingertip {when}"),
                });
            }
            self.clearance[i] = self.clearance[i].min(d);
        }
        self.finger_distance = self
            .finger_distance
            .min(self.model.fingers_apart(&self.joints, when)?);
        let palm = self
            .model
            .palm_apart_below(&r, p, self.palm_clearance, when)?;
        self.palm_clearance = self.palm_clearance.min(palm);
        self.check_curvature(y, when)
    }

    /// Refuse a finger in contact where the surface curves more than the spec's
    /// `max_curvature` (an edge of a smoothed object); keep the largest contact curvature.
    fn check_curvature(&mut self, y: &[f64], when: &str) -> Result<(), HandError> {
        let Some(max) = self.model.hand.max_curvature else {
            return Ok(());
        };
        for (i, f) in self.model.hand.fingers.iter().enumerate() {
            let s = Hand::finger_state(i);
            if y[s + 2].abs() > self.model.contact_tol() {
                continue;
            }
            let k = self.model.surface.curvature(y[s], y[s + 1]);
            if k > max {
                return Err(HandError::Curvature {
                    finger: f.name.clone(),
                    curvature: k,
                    max,
                    when: when.to_string(),
                });
            }
            self.curvature = self.curvature.max(k);
        }
        Ok(())
    }

    /// Every finger's joints by inverse kinematics (warm-started) for its tip in state `y`.
    fn follow(&mut self, y: &[f64], what: &str) -> Result<(), HandError> {
        for (i, j) in self.joints.iter_mut().enumerate() {
            let target = self.model.tip_world(y, &self.r0, i);
            *j = self.model.inverse(i, target, Some(j), what)?;
        }
        Ok(())
    }

    /// The goal of subsegment `k` in the chart re-centred at `R_0` (`R = R_0 cay(q)`): the
    /// task's orientation after `k + 1` pieces, the object at the origin, every finger on its
    /// nominal contact for that orientation.
    fn goal(&self, task: &Task, k: usize) -> Result<Vec<f64>, HandError> {
        let target_r = rodrigues(
            task.axis,
            task.angle * (k + 1) as f64 / task.subsegments as f64,
        );
        let rel = mul(&transpose(&self.r0), &target_r);
        let q = cayley_inv(&rel).ok_or_else(|| HandError::Plan {
            subsegment: k + 1,
            source: PlanError::Input(
                "a subsegment turns by half a turn or more: use more subsegments".into(),
            ),
        })?;
        let mut goal = self.x.clone();
        goal[..3].copy_from_slice(&[0.0; 3]);
        goal[3..6].copy_from_slice(&q);
        for i in 0..self.model.hand.fingers.len() {
            let s = Hand::finger_state(i);
            let uv = self
                .model
                .nominal_contact(i, &target_r, Some([self.x[s], self.x[s + 1]]))?;
            goal[s] = uv[0];
            goal[s + 1] = uv[1];
            goal[s + 2] = 0.0;
        }
        Ok(goal)
    }

    /// Subsegment `k`: its goal, the stratified plan to it (seed §§3–4, `Ψ` as the stability
    /// function), its world frames or reachability, then the chart re-centred where it ends.
    fn subsegment(
        &mut self,
        stratified: &StratifiedPlanner<'_>,
        task: &Task,
        k: usize,
    ) -> Result<(), HandError> {
        let tk = Instant::now();
        let goal = self.goal(task, k)?;
        self.kin_time += tk.elapsed();
        let tp = Instant::now();
        let c0 = self.closure_time();
        let plan: StratPlan = stratified.plan(&self.x, &goal).map_err(|e| match e {
            PlanError::Unstable { psi, halvings, .. } => self.friction_lost(
                format!(
                    "in subsegment {} while a finger is lifted (even after {halvings} halvings of the step)",
                    k + 1
                ),
                self.settings.planning_mu() - psi,
            ),
            e => HandError::Plan {
                subsegment: k + 1,
                source: e,
            },
        })?;
        self.plan_time += tp.elapsed() - (self.closure_time() - c0);
        self.charts.push(self.segments.len());
        self.chart_states.push(self.x.clone());
        let tk = Instant::now();
        let c0 = self.closure_time();
        if self.settings.trace {
            self.trace(stratified, &plan, k)?;
        } else {
            self.reach(&plan, k)?;
        }
        self.kin_time += tk.elapsed() - (self.closure_time() - c0);
        self.pieces.push(PieceReport {
            iterations: plan.iterations,
            error: plan.error,
            lifts: plan.lifts,
            halvings: plan.halvings,
            conservative_step: plan.conservative_step,
            step: plan.step,
        });
        self.segments.extend(plan.segments);
        // re-centre the chart at the orientation reached
        self.r0 = HandModel::orientation(&plan.final_state, &self.r0);
        self.data.borrow_mut().centre = self.r0;
        self.x = plan.final_state;
        self.x[3..6].copy_from_slice(&[0.0; 3]);
        Ok(())
    }

    /// Untraced: the fingers reach where the subsegment ends, clear of the object.
    fn reach(&mut self, plan: &StratPlan, k: usize) -> Result<(), HandError> {
        let y = &plan.final_state;
        self.follow(y, &format!("its fingertip after subsegment {}", k + 1))?;
        self.min_psi = self.min_psi.min(plan.min_psi);
        self.check_clearance(y, &format!("after subsegment {}", k + 1))
    }

    /// Traced: every segment simulated from the subsegment's start, with the world frame at its
    /// end (joints, clearance, exact μ*, the certifying squeeze).
    fn trace(
        &mut self,
        stratified: &StratifiedPlanner<'_>,
        plan: &StratPlan,
        k: usize,
    ) -> Result<(), HandError> {
        let mut y = self.x.clone();
        let when = format!("in subsegment {}", k + 1);
        for seg in &plan.segments {
            let (y1, _) = stratified
                .simulate(&y, std::slice::from_ref(seg))
                .map_err(|e| HandError::Plan {
                    subsegment: k + 1,
                    source: e,
                })?;
            y = y1;
            self.t += seg.duration;
            self.follow(&y, &format!("its fingertip in subsegment {}", k + 1))?;
            self.check_clearance(&y, &when)?;
            let mu = self.mu_star(&y, &when)?;
            let forces = self.squeeze(&y, &when)?;
            self.frames.push(Frame {
                t: self.t,
                r: HandModel::orientation(&y, &self.r0),
                p: [y[0], y[1], y[2]],
                fingers: finger_coordinates(&y, self.model.hand.fingers.len()),
                joints: self.joints.clone(),
                mu_star: mu,
                forces,
                stratum: seg.stratum,
            });
        }
        Ok(())
    }

    /// The plan: final errors against the task's goal, the largest μ* met, the rotation path.
    fn finish(self, task: &Task) -> Result<HandPlan, HandError> {
        let model = self.model;
        let goal_r = rodrigues(task.axis, task.angle);
        let x = &self.x;
        let mut contact_error = 0.0f64;
        for i in 0..model.hand.fingers.len() {
            let s = Hand::finger_state(i);
            let uv = model.nominal_contact(i, &goal_r, Some([x[s], x[s + 1]]))?;
            contact_error = contact_error
                .max((uv[0] - x[s]).abs())
                .max((uv[1] - x[s + 1]).abs())
                .max(x[s + 2].abs());
        }
        let mu_p = self.settings.planning_mu();
        let mu_max = if self.settings.trace {
            self.frames.iter().map(|f| f.mu_star).fold(0.0, f64::max)
        } else {
            mu_p - self.min_psi
        };
        let bottom = self.sys.layout.bottom;
        let rotation_path = self
            .segments
            .iter()
            .filter(|s| s.stratum == bottom)
            .map(|s| s.u[3..6].iter().map(|w| w * w).sum::<f64>().sqrt() * s.duration)
            .sum();
        let closure = self.closure_time() - self.closure0;
        Ok(HandPlan {
            clearance: self.clearance,
            link_allowance: self.allowance,
            finger_distance: self.finger_distance,
            palm_clearance: self.palm_clearance,
            contact_curvature: self.curvature,
            rotation_path,
            segments: self.segments,
            charts: self.charts,
            chart_states: self.chart_states,
            rotation_error: crate::rotation::distance(&self.r0, &goal_r),
            contact_error,
            mu_max,
            min_psi: mu_p - mu_max,
            traced: self.settings.trace,
            frames: self.frames,
            pieces: self.pieces,
            times: StageTimes {
                kinematics: self.kin_time,
                planning: self.plan_time,
                closure,
            },
            settings: self.settings.clone(),
        })
    }
}

/// The chart state of a measured start (Cayley chart centred at the measured orientation).
fn resumed_state(m: &Resume, model: &HandModel) -> Result<Vec<f64>, HandError> {
    let nf = model.hand.fingers.len();
    if m.contacts.len() != nf {
        return Err(HandError::ResumeMismatch {
            contacts: m.contacts.len(),
            fingers: nf,
        });
    }
    if let Some(q) = &m.joints {
        let want: Vec<usize> = (0..nf)
            .map(|i| {
                model.hand.kinematics[model.hand.fingers[i].kinematics]
                    .joints
                    .len()
            })
            .collect();
        let got: Vec<usize> = q.iter().map(Vec::len).collect();
        if got != want || q.iter().flatten().any(|v| !v.is_finite()) {
            return Err(HandError::Trajectory(format!(
                "the measured joints have {got:?} finite angles per finger, the hand's fingers {want:?} joints"
            )));
        }
    }
    let mut x = vec![0.0; 6 + 3 * nf];
    x[..3].copy_from_slice(&m.position);
    for (i, c) in m.contacts.iter().enumerate() {
        let s = Hand::finger_state(i);
        x[s..s + 2].copy_from_slice(c);
    }
    Ok(x)
}

/// Whether a link at signed distance `d` from the object is inside it beyond `allowance`
/// (`allowance = 0`: any `d ≤ 0`).
pub(super) fn link_inside(d: f64, allowance: f64) -> bool {
    if allowance > 0.0 {
        d < -allowance
    } else {
        d <= 0.0
    }
}
