//! The plan document of DESIGN.md §4 as serde types, written in this one place for every front
//! door: a smooth plan (`strata plan`), a stratified gait (`strata plan` on a stratified spec)
//! and a hand's task (`strata hand`, the egg, a generated planner's `plan.json`).
//!
//! Every document has the §4 fields — `system`, `from`, `to`, `segments` (`stratum`: the
//! contacts that hold, `u`, `duration`), `final_state`, `error`, `iterations` — and then the
//! fields of its kind ([`Details`]).

use crate::hand::{HandPlan, HandPlanner, Trajectory};
use crate::plan::Plan;
use crate::stratified::{Layout, Role, StratPlan};
use serde::Serialize;

/// A plan as written to `plan.json`.
#[derive(Clone, Debug, Serialize)]
pub struct PlanDocument {
    /// System name.
    pub system: String,
    /// State names (hands).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub states: Option<Vec<String>>,
    /// Start.
    pub from: Vec<f64>,
    /// Goal.
    pub to: Vec<f64>,
    /// Segments in time order.
    pub segments: Vec<SegmentDoc>,
    /// State reached.
    pub final_state: Vec<f64>,
    /// Goal error.
    pub error: f64,
    /// Passes.
    pub iterations: usize,
    /// What the kind of plan adds.
    #[serde(flatten)]
    pub details: Details,
}

/// One segment: constant inputs `u` over the fields of the stratum where the contacts
/// `stratum` hold, for `duration`.
#[derive(Clone, Debug, Serialize)]
pub struct SegmentDoc {
    /// Contacts that hold (empty for a smooth system).
    pub stratum: Vec<String>,
    /// The stratum's field names (hands).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fields: Option<Vec<String>>,
    /// Inputs, one per field of the stratum in declared order.
    pub u: Vec<f64>,
    /// Duration.
    pub duration: f64,
    /// Lift, flow or place (stratified plans).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub role: Option<Role>,
}

/// The fields a kind of plan adds after the common ones.
#[derive(Clone, Debug, Serialize)]
#[serde(untagged)]
pub enum Details {
    /// A smooth system's plan.
    Smooth {
        /// Goal error after each pass.
        errors: Vec<f64>,
        /// Bracket degree.
        degree: usize,
        /// Total input time.
        total_time: f64,
        /// Smallest singular value met.
        conditioning: f64,
    },
    /// A stratified gait.
    Stratified {
        /// Goal error after each pass.
        errors: Vec<f64>,
        /// Bracket degree.
        degree: usize,
        /// Total input time.
        total_time: f64,
        /// Finger or foot lifts.
        lifts: usize,
        /// How each generator of the extended system was brought to the bottom stratum.
        generators: Vec<GeneratorDoc>,
    },
    /// A hand's task.
    Hand(Box<HandDetails>),
}

/// A generator of the stratified extended system.
#[derive(Clone, Debug, Serialize)]
pub struct GeneratorDoc {
    /// Field name.
    pub field: String,
    /// Contacts of its stratum.
    pub stratum: Vec<String>,
    /// `Bottom`, `Direct` or `PullBack`.
    pub transfer: String,
}

/// What a hand's plan adds: charts, errors, friction, forces, subsegments.
#[derive(Clone, Debug, Serialize)]
pub struct HandDetails {
    /// Segment indices where the Cayley chart is re-centred (`q` reset to 0).
    pub charts: Vec<usize>,
    /// The state there.
    pub chart_states: Vec<Vec<f64>>,
    /// `max |R_final − R_goal|`.
    pub rotation_error: f64,
    /// Largest distance of a finger from its nominal contact at the end.
    pub contact_error: f64,
    /// Length of the object's rotation path (rad; at least the task's turn).
    pub rotation_path: f64,
    /// Friction coefficient of the contacts.
    pub mu: f64,
    /// Friction safety factor `s`: every grasp visited holds with `μ / s`.
    pub safety: f64,
    /// Largest μ* met.
    pub mu_max: f64,
    /// Least `Ψ = μ/s − μ*` (`s` the safety factor).
    pub min_psi: f64,
    /// The object's final orientation (rows).
    pub final_rotation: [[f64; 3]; 3],
    /// μ* after every segment.
    pub mu_star: Vec<MuStarDoc>,
    /// The certifying squeeze after every segment.
    pub contact_forces: Vec<ForcesDoc>,
    /// Per subsegment, the stratified planner's summary.
    pub subsegments: Vec<crate::hand::PieceReport>,
    /// The joint trajectory (see `planner::hand::trajectory`).
    pub trajectory: TrajectoryDoc,
}

/// The joint trajectory of a hand plan, sampled in time.
#[derive(Clone, Debug, Serialize)]
pub struct TrajectoryDoc {
    /// Samples per second.
    pub rate: f64,
    /// Joint names, `finger.joint`, in the order of each sample's `joints`.
    pub names: Vec<String>,
    /// Time of every sample (s, the spec's time law).
    pub time: Vec<f64>,
    /// Segment of every sample (1-based; 0 for the start).
    pub segment: Vec<usize>,
    /// Joint angles of every sample.
    pub joints: Vec<Vec<f64>>,
    /// Per finger, the force it presses on the object at every sample (world frame).
    pub forces: Vec<Vec<[f64; 3]>>,
    /// Per finger, the least clearance of its links from the object.
    pub clearance: Vec<f64>,
    /// The least signed distance between two fingers' solids, or a finger's and the palm's.
    pub finger_distance: f64,
    /// The palm's least clearance from the object (absent without a palm shape).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub palm_clearance: Option<f64>,
}

/// μ* at a time.
#[derive(Clone, Debug, Serialize)]
pub struct MuStarDoc {
    /// Time.
    pub t: f64,
    /// μ*.
    pub mu_star: f64,
}

/// Contact forces at a time: per finger its force (object frame; soft fingers add the
/// torsional moment as a fourth entry) or `null` while lifted, and its cone margin.
#[derive(Clone, Debug, Serialize)]
pub struct ForcesDoc {
    /// Time.
    pub t: f64,
    /// Forces.
    pub forces: Vec<Option<Vec<f64>>>,
    /// Margins `μ f_n − ‖f_t‖`.
    pub margins: Vec<Option<f64>>,
}

impl PlanDocument {
    /// The document of a smooth plan.
    pub fn smooth(system: &str, from: &[f64], to: &[f64], plan: &Plan, degree: usize) -> Self {
        PlanDocument {
            system: system.into(),
            states: None,
            from: from.to_vec(),
            to: to.to_vec(),
            segments: plan
                .segments
                .iter()
                .map(|s| SegmentDoc {
                    stratum: Vec::new(),
                    fields: None,
                    u: s.u.clone(),
                    duration: s.duration,
                    role: None,
                })
                .collect(),
            final_state: plan.final_state.clone(),
            error: plan.error,
            iterations: plan.iterations,
            details: Details::Smooth {
                errors: plan.errors.clone(),
                degree,
                total_time: plan.segments.iter().map(|s| s.duration).sum(),
                conditioning: plan.conditioning,
            },
        }
    }

    /// The document of a stratified gait.
    pub fn stratified(
        system: &str,
        from: &[f64],
        to: &[f64],
        plan: &StratPlan,
        layout: &Layout,
        degree: usize,
    ) -> Self {
        PlanDocument {
            system: system.into(),
            states: None,
            from: from.to_vec(),
            to: to.to_vec(),
            segments: plan
                .segments
                .iter()
                .map(|s| SegmentDoc {
                    stratum: layout.contact_names(s.stratum),
                    fields: None,
                    u: s.u.clone(),
                    duration: s.duration,
                    role: Some(s.role),
                })
                .collect(),
            final_state: plan.final_state.clone(),
            error: plan.error,
            iterations: plan.iterations,
            details: Details::Stratified {
                errors: plan.errors.clone(),
                degree,
                total_time: plan.segments.iter().map(|s| s.duration).sum(),
                lifts: plan.lifts,
                generators: layout
                    .generators
                    .iter()
                    .map(|&(k, f, t)| GeneratorDoc {
                        field: layout.strata[k].fields[f].clone(),
                        stratum: layout.contact_names(k),
                        transfer: format!("{t:?}"),
                    })
                    .collect(),
            },
        }
    }

    /// The document of a hand's task: the segments in chart coordinates (`charts` says where
    /// `q` is reset to 0), `final_state` in the last subsegment's chart, the real final
    /// orientation in `final_rotation`.
    pub fn hand(planner: &HandPlanner, plan: &HandPlan, traj: &Trajectory) -> Self {
        let (model, layout) = (planner.model(), planner.layout());
        let last = plan.frames.last().expect("a plan has frames");
        let first = &plan.chart_states[0];
        let mut final_state = first.clone();
        for (i, f) in last.fingers.iter().enumerate() {
            let s = crate::hand::Hand::finger_state(i);
            final_state[s..s + 3].copy_from_slice(f);
        }
        final_state[..3].copy_from_slice(&last.p);
        let soft = matches!(model.hand.model, crate::hand::ContactModel::Soft { .. });
        let trajectory = TrajectoryDoc::of(model, traj);
        let details = HandDetails {
            trajectory,
            charts: plan.charts.clone(),
            chart_states: plan.chart_states.clone(),
            rotation_error: plan.rotation_error,
            contact_error: plan.contact_error,
            rotation_path: plan.rotation_path,
            mu: plan.settings.mu,
            safety: plan.settings.safety,
            mu_max: plan.mu_max,
            min_psi: plan.min_psi,
            final_rotation: crate::rotation::rows(&last.r),
            mu_star: plan
                .frames
                .iter()
                .map(|f| MuStarDoc {
                    t: f.t,
                    mu_star: f.mu_star,
                })
                .collect(),
            contact_forces: plan.frames.iter().map(|f| ForcesDoc::of(f, soft)).collect(),
            subsegments: plan.pieces.clone(),
        };
        PlanDocument {
            system: model.hand.name.clone(),
            states: Some(planner.states().to_vec()),
            from: first.clone(),
            to: first.clone(),
            segments: plan
                .segments
                .iter()
                .map(|s| SegmentDoc {
                    stratum: layout.contact_names(s.stratum),
                    fields: Some(layout.strata[s.stratum].fields.clone()),
                    u: s.u.clone(),
                    duration: s.duration,
                    role: Some(s.role),
                })
                .collect(),
            final_state,
            error: plan.rotation_error.max(plan.contact_error),
            iterations: plan.pieces.iter().map(|p| p.iterations).sum(),
            details: Details::Hand(Box::new(details)),
        }
    }

    /// The document as compact JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a plan document serialises")
    }
}

impl TrajectoryDoc {
    /// The joint trajectory as written: names `finger.joint`, samples, forces, clearances.
    fn of(model: &crate::hand::HandModel, traj: &Trajectory) -> Self {
        let names = model
            .hand
            .fingers
            .iter()
            .flat_map(|f| {
                model.hand.kinematics[f.kinematics]
                    .joints
                    .iter()
                    .map(move |j| format!("{}.{j}", f.name))
            })
            .collect();
        TrajectoryDoc {
            rate: traj.rate,
            names,
            time: traj.samples.iter().map(|s| s.time).collect(),
            segment: traj
                .samples
                .iter()
                .map(|s| s.segment.map_or(0, |k| k + 1))
                .collect(),
            joints: traj
                .samples
                .iter()
                .map(|s| s.joints.iter().flatten().copied().collect())
                .collect(),
            forces: (0..model.hand.fingers.len())
                .map(|i| traj.samples.iter().map(|s| s.forces[i]).collect())
                .collect(),
            clearance: traj.clearance.clone(),
            finger_distance: traj.finger_distance,
            palm_clearance: Some(traj.palm_clearance).filter(|c| c.is_finite()),
        }
    }
}

impl ForcesDoc {
    /// A frame's contact forces (a soft finger's torsion appended) and margins.
    fn of(f: &crate::hand::Frame, soft: bool) -> Self {
        ForcesDoc {
            t: f.t,
            forces: f
                .forces
                .iter()
                .map(|c| {
                    c.map(|c| {
                        let mut v = c.force.to_vec();
                        if soft {
                            v.push(c.torsion);
                        }
                        v
                    })
                })
                .collect(),
            margins: f.forces.iter().map(|c| c.map(|c| c.margin)).collect(),
        }
    }
}
