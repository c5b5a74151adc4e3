//! [`HandPlanner`]: everything planning a hand's task needs, behind one type — the strata's
//! fields, the stratified extended system, its layout and the hand's numeric model — built at
//! run time from a spec ([`HandPlanner::from_file`], interpreted tapes) or by the code
//! `lie-codegen` generates for the hand ([`HandPlanner::generated`], nothing read or derived at
//! run time). Both plan with the same code.
//!
//! ```no_run
//! // in a crate whose build.rs runs lie_codegen::Config::new().system("my_hand.toml").compile():
//! // mod my_hand { include!(concat!(env!("OUT_DIR"), "/my_hand.rs")); }
//! // let plan = my_hand::planner().plan(&my_hand::task())?;
//! // and at run time from the spec instead:
//! let planner = planner::hand::HandPlanner::from_file("examples/specs/egg_hand.toml".as_ref())?;
//! let plan = planner.plan(&planner.task().unwrap_or_default())?;
//! println!("{} segments, rotation error {:.1e}", plan.segments.len(), plan.rotation_error);
//! # Ok::<(), planner::hand::HandError>(())
//! ```

use super::data::HandData;
use super::hand_plan::{HandPlan, Resume};
use super::least_friction::{least_friction_for_task, with_least_friction};
use super::model::{HandError, HandModel};
use super::plan_rotation::{plan_rotation, HandSystems};
use super::settings::PlanSettings;
use super::spec::{Hand, HandSpec};
use super::HandGeometry;
use super::Task;
use crate::stratified::Layout;
use lie_core::eval::{InterpretedSystem, SystemEval};
use lie_core::stratified::StratifiedExtension;
use nalgebra::Vector3;
use std::path::Path;

/// The parts of a generated hand planner, as the generated module passes them (see
/// [`HandPlanner::generated`]).
pub struct GeneratedHand {
    /// The hand (names, parameters, fingers, contact model, friction, task).
    pub hand: Hand,
    /// Its surface and chains, evaluated by generated code.
    pub geometry: Box<dyn HandGeometry>,
    /// All strata's fields and the contact constraints (generated).
    pub strata: Box<dyn SystemEval>,
    /// The stratified extended system on the bottom stratum (generated).
    pub extended: Box<dyn SystemEval>,
    /// Fields per stratum, lifts, transfers.
    pub layout: Layout,
    /// State names.
    pub states: Vec<String>,
    /// The bracket degree of the extended system.
    pub degree: usize,
    /// Fingerprint of the spec it was generated from.
    pub fingerprint: u64,
}

/// A hand's planner (see the module docs).
pub struct HandPlanner {
    model: HandModel,
    strata: Box<dyn SystemEval>,
    ext: Box<dyn SystemEval>,
    layout: Layout,
    states: Vec<String>,
    degree: usize,
    generated: Option<u64>,
}

impl std::fmt::Debug for HandPlanner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HandPlanner")
            .field("hand", &self.model.hand.name)
            .field("degree", &self.degree)
            .field("generated", &self.generated.is_some())
            .finish_non_exhaustive()
    }
}

/// A planner is shared between threads (one [`HandData`] per thread): checked at compile time.
const fn assert_send_sync<T: Send + Sync>() {}
const _: () = assert_send_sync::<HandPlanner>();

impl HandPlanner {
    /// Read, derive and compile a hand spec at run time (interpreted evaluation).
    pub fn from_file(path: &Path) -> Result<HandPlanner, HandError> {
        HandPlanner::from_spec(&HandSpec::from_file(path)?)
    }

    /// Derive the stratified system of `spec`, its extended system at the least degree of
    /// stratified manipulability ([`HandPlanner::least_degree`]), and compile both to tapes.
    pub fn from_spec(spec: &HandSpec) -> Result<HandPlanner, HandError> {
        let model = HandModel::from_spec(spec);
        let degree = Self::least_degree_of(&model)?;
        let sys = spec.hand.system()?;
        let ext = StratifiedExtension::new(&sys, None)?;
        let layout = Layout::new(&sys, &ext);
        Ok(HandPlanner {
            strata: Box::new(InterpretedSystem::new(&sys, 1)?),
            ext: Box::new(InterpretedSystem::new(&ext.system, degree)?),
            layout,
            states: sys.states().to_vec(),
            degree,
            generated: None,
            model,
        })
    }

    /// The planner from generated parts (called by the module `lie-codegen` emits for a hand).
    pub fn generated(parts: GeneratedHand) -> HandPlanner {
        HandPlanner {
            model: HandModel::new(parts.hand, parts.geometry),
            strata: parts.strata,
            ext: parts.extended,
            layout: parts.layout,
            states: parts.states,
            degree: parts.degree,
            generated: Some(parts.fingerprint),
        }
    }

    /// The least bracket degree at which the hand's stratified extended system spans the
    /// bottom stratum's tangent space at the nominal grasp (every finger on its ray's contact,
    /// object at rest): the degree a hand plans at.
    pub fn least_degree(spec: &HandSpec) -> Result<usize, HandError> {
        Self::least_degree_of(&HandModel::from_spec(spec))
    }

    /// The one degree search ([`strata_spec::least_degree`]) at the model's nominal grasp.
    fn least_degree_of(model: &HandModel) -> Result<usize, HandError> {
        let x = model.nominal_state()?;
        Ok(strata_spec::least_degree(&model.hand.system()?, &[x])?)
    }

    /// The spec's settings ([`PlanSettings::of`]): its μ and safety factor, traced.
    pub fn settings(&self) -> PlanSettings {
        PlanSettings::of(&self.model)
    }

    /// Plan `task` with the spec's settings, every segment end traced (world frames, joint
    /// angles, exact μ*, the certifying squeeze), in a fresh workspace.
    pub fn plan(&self, task: &Task) -> Result<HandPlan, HandError> {
        self.plan_with(task, &self.settings(), &mut HandData::new(), &mut |_, _| {})
    }

    /// Plan `task` with `settings` in the caller's workspace `data` (one per thread; its μ*
    /// memo is reused by later plans of the same hand); `progress(k, n)` is called as
    /// subsegment `k` of `n` starts ([`plan_rotation`]).
    pub fn plan_with(
        &self,
        task: &Task,
        settings: &PlanSettings,
        data: &mut HandData,
        progress: &mut dyn FnMut(usize, usize),
    ) -> Result<HandPlan, HandError> {
        plan_rotation(
            &self.model,
            self.parts(),
            task,
            None,
            settings,
            data,
            progress,
        )
    }

    /// Re-plan the rest of `task` from a measured state (closed-loop execution,
    /// [`plan_rotation`]): from subsegment `resume.subsegment` on, where the object and the
    /// contacts really are, with `settings` (traced, so that [`Self::trajectory`] samples it).
    pub fn replan(
        &self,
        task: &Task,
        resume: &Resume,
        settings: &PlanSettings,
        data: &mut HandData,
    ) -> Result<HandPlan, HandError> {
        let settings = settings.clone().traced(true);
        plan_rotation(
            &self.model,
            self.parts(),
            task,
            Some(resume),
            &settings,
            data,
            &mut |_, _| {},
        )
    }

    /// The fingertip targets of trajectory sample `s` re-anchored on the measured object pose
    /// `(rotation, position)` (closed-loop execution, each control cycle): every finger's
    /// contact, height and commanded squeeze are the plan's, in the object frame, carried
    /// rigidly to where the object is — at the planned pose they are [`Sample::targets`].
    ///
    /// [`Sample::targets`]: super::trajectory::Sample::targets
    pub fn targets_at(
        &self,
        s: &super::trajectory::Sample,
        rotation: &crate::rotation::Rotation,
        position: [f64; 3],
    ) -> Vec<[f64; 3]> {
        use crate::rotation::{apply, transpose};
        let k = self.model.hand.stiffness;
        let back = transpose(&s.rotation);
        (0..s.fingers.len())
            .map(|i| {
                let [u, v, h] = s.fingers[i];
                let (c, n) = self.model.surface(u, v);
                let f = apply(&back, s.forces[i]);
                let h = h + self.model.hand.fingers[i].radius;
                let local = Vector3::from(c) + Vector3::from(n) * h + Vector3::from(f) / k;
                let w = apply(rotation, local.into());
                (Vector3::from(position) + Vector3::from(w)).into()
            })
            .collect()
    }

    /// The fingertip targets of sample `s` under object-pose feedback of gain `gain`
    /// (closed-loop execution, each control cycle): the targets of the plan's grasp with the
    /// object at the pose corrected past the planned one `(R_p, p_p)` by `gain` times the measured
    /// error, `R_c = exp(−g log(R_m R_pᵀ)) R_p`, `p_c = p_p − g (p_m − p_p)` ([`Self::targets_at`]).
    /// The fingers then push the object back toward the plan through their servo stiffness, in
    /// proportion to the error. `gain = 0` gives the open-loop targets, `gain = −1` the targets
    /// re-anchored on the measured pose (no correction).
    pub fn feedback_targets(
        &self,
        s: &super::trajectory::Sample,
        rotation: &crate::rotation::Rotation,
        position: [f64; 3],
        gain: f64,
    ) -> Vec<[f64; 3]> {
        let (_, corrected, p) = corrected_pose(s, rotation, position, gain);
        self.targets_at(s, &corrected, p.into())
    }

    /// Sample `s` with a load the plan did not include also carried: `extra` (world force on
    /// the object through its centre — a closed loop's estimate of unplanned weight) shared by
    /// the pressing fingers in proportion to their normal forces, `Δf = W Gᵀ (G W Gᵀ)⁺
    /// (−F_extra, 0)` on top of the planned forces (seed eq. 17; `unplanned_load.rs`), the
    /// fingertip targets moved by `Δf / stiffness`. Feed it to [`Self::feedback_targets`] or
    /// [`Self::feedback_joint_targets`], whose `q + τ / kp` then carries it through the servos.
    /// A non-finite `extra` is refused ([`HandError::Trajectory`]), not carried into the targets.
    pub fn carrying(
        &self,
        s: &super::trajectory::Sample,
        extra: [f64; 3],
    ) -> Result<super::trajectory::Sample, HandError> {
        if !extra.iter().all(|v| v.is_finite()) {
            return Err(HandError::Trajectory(format!(
                "the extra load {extra:?} must be finite in every component"
            )));
        }
        Ok(super::unplanned_load::carrying(&self.model, s, extra))
    }

    /// Every finger's contact `(u, v)` measured from its fingertip: `tips[i]` the fingertip
    /// sphere's centre (world) with the object at `(rotation, position)`, the contact is the
    /// surface point whose offset by the fingertip radius along its outward normal is nearest
    /// it — Gauss–Newton on `c(u, v) + r n(u, v) − tip` from `guess[i]` (the plan's contact;
    /// central differences of the chart). What a re-plan starts from ([`Resume::contacts`])
    /// once the contacts have rolled or slipped off the plan's.
    pub fn contacts_at(
        &self,
        tips: &[[f64; 3]],
        rotation: &crate::rotation::Rotation,
        position: [f64; 3],
        guess: &[[f64; 2]],
    ) -> Result<Vec<[f64; 2]>, HandError> {
        let nf = self.model.hand.fingers.len();
        if tips.len() != nf || guess.len() != nf {
            return Err(HandError::ResumeMismatch {
                contacts: tips.len().min(guess.len()),
                fingers: nf,
            });
        }
        let back = rotation.inverse();
        Ok((0..nf)
            .map(|i| {
                let t = back * (Vector3::from(tips[i]) - Vector3::from(position));
                let r = self.model.hand.fingers[i].radius;
                let centre = |u: f64, v: f64| {
                    let (c, n) = self.model.surface(u, v);
                    Vector3::from(c) + Vector3::from(n) * r
                };
                let mut x = nalgebra::Vector2::from(guess[i]);
                for _ in 0..30 {
                    let e = centre(x[0], x[1]) - t;
                    let h = 1e-6;
                    let du = (centre(x[0] + h, x[1]) - centre(x[0] - h, x[1])) / (2.0 * h);
                    let dv = (centre(x[0], x[1] + h) - centre(x[0], x[1] - h)) / (2.0 * h);
                    let j = nalgebra::Matrix3x2::from_columns(&[du, dv]);
                    let Some(step) = (j.transpose() * j)
                        .try_inverse()
                        .map(|m| m * j.transpose() * e)
                    else {
                        break;
                    };
                    x -= step;
                    if step.norm() < 1e-13 {
                        break;
                    }
                }
                [x[0], x[1]]
            })
            .collect())
    }

    /// The joint-servo targets of sample `s` under object-pose feedback of gain `gain` (the
    /// control cycle of a position-servo hand, `[servo]`): per finger, the joint angles that
    /// put its fingertip on the plan's contact at the corrected pose of
    /// [`Self::feedback_targets`] (inverse kinematics from the sample's joints), plus the
    /// squeeze through the servos' stiffness, `q + τ / kp` with `τ = J_cᵀ f` (the planned force
    /// turned with the corrected pose, at the contact: [`HandModel::joint_torques`]) — at
    /// `gain = 0` and the planned pose, what `targets.csv` sends. A corrected contact past a joint's limit or out of reach is replaced by the
    /// nearest point the finger reaches within its limits
    /// ([`HandModel::inverse_within_limits`]: the servo stops at its limit, as a real one
    /// does). An error without `[servo]`.
    pub fn feedback_joint_targets(
        &self,
        s: &super::trajectory::Sample,
        rotation: &crate::rotation::Rotation,
        position: [f64; 3],
        gain: f64,
    ) -> Result<Vec<Vec<f64>>, HandError> {
        use crate::rotation::apply;
        let servo = self.model.hand.servo.ok_or_else(|| {
            HandError::Trajectory("joint-servo targets need the spec's [servo]".into())
        })?;
        let (turn, corrected, p) = corrected_pose(s, rotation, position, gain);
        (0..s.fingers.len())
            .map(|i| {
                let [u, v, h] = s.fingers[i];
                let (c, n) = self.model.surface(u, v);
                let h = h + self.model.hand.fingers[i].radius;
                let local = Vector3::from(c) + Vector3::from(n) * h;
                let tip: [f64; 3] = (p + Vector3::from(apply(&corrected, local.into()))).into();
                let q = self
                    .model
                    .inverse_within_limits(i, tip, &s.joints[i], "under feedback")?;
                let f = apply(&turn, s.forces[i]);
                let tau = self.model.joint_torques(i, &q, f, apply(&corrected, n));
                Ok(q.iter()
                    .zip(&tau)
                    .map(|(q, t)| servo.target(*q, *t))
                    .collect())
            })
            .collect()
    }

    /// The joint trajectory of a traced `plan`, sampled at `rate` per second with the spec's
    /// time law, links checked against the object and the commanded squeeze
    /// ([`super::trajectory`]).
    pub fn trajectory(
        &self,
        plan: &HandPlan,
        rate: f64,
    ) -> Result<super::trajectory::Trajectory, HandError> {
        super::trajectory::trajectory(&self.model, self.parts(), plan, rate)
    }

    /// The least friction coefficient with which `task` plans with `settings`' safety factor
    /// ([`least_friction_for_task`]: about twenty whole plans).
    pub fn least_friction(
        &self,
        task: &Task,
        settings: &PlanSettings,
        data: &mut HandData,
    ) -> Result<Option<f64>, HandError> {
        least_friction_for_task(&self.model, self.parts(), task, settings, data)
    }

    /// `err` with the least μ that plans `task` filled in where it is a lost grasp
    /// ([`with_least_friction`]); what the front doors report.
    pub fn explain(
        &self,
        err: HandError,
        task: &Task,
        settings: &PlanSettings,
        data: &mut HandData,
    ) -> HandError {
        with_least_friction(err, &self.model, self.parts(), task, settings, data)
    }

    /// The spec's task, if it has one.
    pub fn task(&self) -> Option<Task> {
        self.model.hand.task
    }

    /// The hand's numeric model.
    pub fn model(&self) -> &HandModel {
        &self.model
    }

    /// The layout of the stratified system.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The strata's fields and the extended system.
    pub fn systems(&self) -> (&dyn SystemEval, &dyn SystemEval) {
        (self.strata.as_ref(), self.ext.as_ref())
    }

    /// The systems the hand plans over, with their layout.
    pub fn parts(&self) -> HandSystems<'_> {
        HandSystems {
            strata: self.strata.as_ref(),
            ext: self.ext.as_ref(),
            layout: &self.layout,
        }
    }

    /// State names.
    pub fn states(&self) -> &[String] {
        &self.states
    }

    /// Bracket degree of the extended system.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The fingerprint of the spec when generated; `None` for a run-time planner.
    pub fn fingerprint(&self) -> Option<u64> {
        self.generated
    }
}

/// The pose of feedback of gain `gain` on sample `s` measured at `(rotation, position)`: the turn
/// `exp(−g log(R_m R_pᵀ))` applied to the planned orientation, the corrected orientation and
/// position ([`HandPlanner::feedback_targets`]).
fn corrected_pose(
    s: &super::trajectory::Sample,
    rotation: &crate::rotation::Rotation,
    position: [f64; 3],
    gain: f64,
) -> (
    crate::rotation::Rotation,
    crate::rotation::Rotation,
    Vector3<f64>,
) {
    let error = (rotation * s.rotation.inverse()).scaled_axis();
    let turn = crate::rotation::Rotation::new(error * -gain);
    let p =
        Vector3::from(s.position) - (Vector3::from(position) - Vector3::from(s.position)) * gain;
    (turn, turn * s.rotation, p)
}
