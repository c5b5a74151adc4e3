//! A planned rotation task as data: every segment, the world frames of a traced plan, the
//! summaries of the subsegments, the settings it was planned with and where its time went; and
//! [`Resume`], where a re-plan starts.

use super::settings::PlanSettings;
use crate::grasp::ContactForce;
use crate::rotation::Rotation;
use crate::stratified::StratSegment;
use std::time::Duration;

/// One moment of a hand plan, in world terms (chart-free).
#[derive(Clone, Debug)]
pub struct Frame {
    /// Time since the start.
    pub t: f64,
    /// Object orientation.
    pub r: Rotation,
    /// Object position.
    pub p: [f64; 3],
    /// `(u_i, v_i, h_i)` of every finger.
    pub fingers: Vec<[f64; 3]>,
    /// Joint angles of every finger.
    pub joints: Vec<Vec<f64>>,
    /// μ* of the fingers in contact.
    pub mu_star: f64,
    /// The squeeze that certifies force closure at the hand's μ: per finger, its contact force
    /// (object frame, normal components summing to 1 over the fingers in contact; `None` for a
    /// lifted finger) and, for soft fingers, the torsional moment.
    pub forces: Vec<Option<ContactForce>>,
    /// Stratum of the segment that ended here (the bottom for the start).
    pub stratum: usize,
}

/// Time split of a hand plan.
#[derive(Clone, Copy, Debug, Default)]
pub struct StageTimes {
    /// Nominal contacts and inverse kinematics.
    pub kinematics: Duration,
    /// Stratified planning and simulation (excluding force closure).
    pub planning: Duration,
    /// Force-closure (μ*) computations.
    pub closure: Duration,
}

/// How much deeper than measured a resumed plan lets a link that already touches the object
/// at its start go ([`HandPlan::link_allowance`]).
pub const RESUMED_LINK_ALLOWANCE: f64 = 2.0;

/// The least allowance of a resumed plan, as a fraction of the object's size: a measured state
/// is known to the contacts' softness and the sensors' noise, so a link that merely reaches the
/// object along the re-planned motion (by less than this) does not stop a closed loop.
pub const RESUMED_LINK_FLOOR: f64 = 0.01;

/// A planned rotation task.
#[derive(Clone, Debug)]
pub struct HandPlan {
    /// All segments in time order.
    pub segments: Vec<StratSegment>,
    /// Index of the first segment of each subsegment (the chart is re-centred there).
    pub charts: Vec<usize>,
    /// The state (in the re-centred chart, so `q = 0`) at the start of each subsegment.
    pub chart_states: Vec<Vec<f64>>,
    /// The world state after every segment (and at the start).
    pub frames: Vec<Frame>,
    /// Per subsegment: the stratified plan's summary.
    pub pieces: Vec<PieceReport>,
    /// Final orientation error `max |R_final − R_goal|`.
    pub rotation_error: f64,
    /// Largest distance of a finger from its nominal contact at the end.
    pub contact_error: f64,
    /// Largest μ* over the motion (every stratum visited): exact when traced, else the
    /// largest upper bound the planner's force-closure checks met.
    pub mu_max: f64,
    /// Whether every segment end was traced (frames, IK, exact μ*).
    pub traced: bool,
    /// Least `Ψ = μ/s − μ*` met (`s` the safety factor).
    pub min_psi: f64,
    /// Length of the object's rotation path (rad): every flow on the bottom stratum turns the
    /// object at the constant body angular velocity `ω = (u_rx, u_ry, u_rz)` (the Cayley-chart
    /// field `q̇ = ½(ω + q × ω + (q·ω) q)`), so this is `Σ ‖ω‖ t` over those flows. A task that turns by
    /// `θ` needs at least `θ`.
    pub rotation_path: f64,
    /// Per finger, the least clearance of its links from the object over the frames
    /// ([`HandModel::clearance`](super::HandModel::clearance); the subsegment ends when not traced). Positive: a plan whose
    /// links enter the object is refused — beyond `link_allowance`.
    pub clearance: Vec<f64>,
    /// Per finger, how deep its links may be inside the object: 0 in a plan from the nominal
    /// grasp; in a plan resumed from a measured state (a closed loop's), [`RESUMED_LINK_FLOOR`]
    /// of the object's size, or [`RESUMED_LINK_ALLOWANCE`] times the depth measured there
    /// where a link already touches the object (a contact that cannot be undone) — the plan and
    /// its trajectory refuse only deeper.
    pub link_allowance: Vec<f64>,
    /// The least signed distance between two fingers' solids, or a finger's and the palm's,
    /// over the same frames.
    pub finger_distance: f64,
    /// The palm's least clearance from the object over the same frames (infinite without a
    /// palm shape).
    pub palm_clearance: f64,
    /// The largest curvature a contact sat at over the same frames (checked, and kept, only
    /// with `[object] max_curvature`; 0 otherwise).
    pub contact_curvature: f64,
    /// Time split.
    pub times: StageTimes,
    /// The settings it was planned with.
    pub settings: PlanSettings,
}

/// Summary of one subsegment (also the plan document's `subsegments` entry).
#[derive(Clone, Debug, serde::Serialize)]
pub struct PieceReport {
    /// Passes of the stratified planner.
    pub iterations: usize,
    /// Goal error reached.
    pub error: f64,
    /// Finger lifts.
    pub lifts: usize,
    /// Halvings of the adaptive step.
    pub halvings: usize,
    /// Conservative step of seed eq. 15.
    pub conservative_step: f64,
    /// Step taken.
    pub step: f64,
}

/// Where a re-plan starts (closed-loop execution): the object's measured pose, every finger's
/// measured contact `(u, v)` on it (all fingers touching: a controller re-plans between gait
/// cycles, after a placement), and the subsegment of the task to go on with (0-based).
#[derive(Clone, Debug)]
pub struct Resume {
    /// The next subsegment of the task (0-based).
    pub subsegment: usize,
    /// The measured object orientation (world; the task's start is the identity).
    pub rotation: Rotation,
    /// The measured object position.
    pub position: [f64; 3],
    /// Every finger's measured contact `(u, v)` on the object.
    pub contacts: Vec<[f64; 2]>,
    /// The hand's measured joint angles, per finger: inverse kinematics starts from them, so
    /// the re-plan goes on with the branch the hand is on (a joint-servo hand switched to
    /// another branch would swing through it). `None`: the branch that clears the object most.
    pub joints: Option<Vec<Vec<f64>>>,
}
