//! What went wrong with a hand, its spec or its task: [`HandError`], each variant naming the
//! key or the finger and the real cause, with the least μ or squeeze that would do where one
//! exists.

use crate::grasp::GraspError;
use crate::plan::PlanError;
use strata_spec::DegreeError;

/// What went wrong with a hand or its task.
#[derive(Debug, thiserror::Error)]
pub enum HandError {
    /// A finger cannot reach a point.
    #[error("finger `{finger}` cannot reach {what} at {target:?} (distance {distance:.4} from its base; inverse kinematics left a residual of {residual:.2e}): move the base closer or lengthen the links")]
    Unreachable {
        /// Finger name.
        finger: String,
        /// What was to be reached.
        what: String,
        /// Target (world).
        target: [f64; 3],
        /// Distance from the base.
        distance: f64,
        /// IK residual.
        residual: f64,
    },
    /// A ray misses the object.
    #[error("the ray of finger `{finger}` does not meet the object surface ({reason})")]
    Ray {
        /// Finger name.
        finger: String,
        /// Why.
        reason: String,
    },
    /// Force closure is lost.
    #[error("force closure is lost {when}: {source}")]
    Closure {
        /// When.
        when: String,
        /// Why.
        source: GraspError,
    },
    /// Force closure needs more friction than the hand has.
    #[error("force closure is lost {when}: μ* = {seen:.4} there, the contacts have μ = {mu}{}; {}", with_safety(*mu, *safety), suggestion(*least, *safety))]
    Friction {
        /// When.
        when: String,
        /// μ* where it was lost.
        seen: f64,
        /// μ available.
        mu: f64,
        /// The safety factor: grasps must hold with `μ / safety`.
        safety: f64,
        /// The least μ (4 significant digits, rounded up) with which the task plans — found by
        /// re-planning — or `None` if no μ up to 10 does.
        least: Option<f64>,
    },
    /// The trajectory cannot be sampled.
    #[error("trajectory: {0}")]
    Trajectory(String),
    /// The object is not convex, so MuJoCo (which collides with a mesh's convex hull) cannot
    /// model it.
    #[error("the object is not convex (a surface point lies {height:.3e} outside the tangent plane at ({at})): MuJoCo collides with a mesh's convex hull; decompose the object into convex parts first")]
    NotConvex {
        /// How far the point lies outside.
        height: f64,
        /// The surface point whose tangent plane it is.
        at: String,
    },
    /// A measured state to re-plan from does not fit the hand.
    #[error("the measured state has {contacts} contacts, the hand {fingers} fingers")]
    ResumeMismatch {
        /// Contacts measured.
        contacts: usize,
        /// Fingers of the hand.
        fingers: usize,
    },
    /// The hand has no task.
    #[error("the hand spec has no [task]")]
    NoTask,
    /// The task is invalid.
    #[error(transparent)]
    Task(#[from] strata_spec::TaskError),
    /// The hand spec is invalid.
    #[error(transparent)]
    Spec(#[from] lie_core::system::SpecError),
    /// The symbolic work on the spec (the stratified extended system) failed.
    #[error("{0}")]
    Lie(#[from] lie_core::LieError),
    /// Every inverse-kinematics solution for a target puts a link inside the object.
    #[error("finger `{finger}` reaches {what} only with its {link} inside the object (by {depth:.4}): move the base, change the kinematics or the task")]
    Collision {
        /// Finger name.
        finger: String,
        /// The link: `link k` (1-based from the base) or its URDF name.
        link: String,
        /// How far inside (the least over the solutions tried).
        depth: f64,
        /// What was to be reached.
        what: String,
    },
    /// A joint's feed-forward torque passes the servo's limit.
    #[error("finger `{finger}` joint `{joint}` needs a torque of {torque:.4} at t = {time:.3} s, past the servo's torque_limit {limit}: lower the squeeze or the load, or raise the limit")]
    TorqueLimit {
        /// The finger.
        finger: String,
        /// The joint.
        joint: String,
        /// When (time law, s).
        time: f64,
        /// The torque.
        torque: f64,
        /// The limit.
        limit: f64,
    },
    /// A contact sits where the surface curves more than `[object] max_curvature` allows (an
    /// edge of a smoothed object).
    #[error("finger `{finger}` touches the object where it curves by {curvature:.4} {when}, more than max_curvature {max}: aim the rays at the faces, use more subsegments, or raise max_curvature")]
    Curvature {
        /// The finger.
        finger: String,
        /// The surface's largest principal curvature there.
        curvature: f64,
        /// The limit.
        max: f64,
        /// Where on the plan.
        when: String,
    },
    /// The palm's collision shape enters the object.
    #[error("the palm enters the object {when} (by {depth:.4}): move the hand's pose, change the object or the task")]
    PalmCollision {
        /// How far inside.
        depth: f64,
        /// Where on the plan.
        when: String,
    },
    /// Two fingers' solids, or a finger's and the palm's, touch or overlap.
    #[error("{a} and {b} touch {when} (signed distance {distance:.4}; negative: overlapping): move the bases, change the kinematics or the task")]
    FingerCollision {
        /// One part: `finger `name` (link)`.
        a: String,
        /// The other part, or `the palm`.
        b: String,
        /// The signed distance between their solids.
        distance: f64,
        /// Where on the plan.
        when: String,
    },
    /// Under the object's load the commanded forces would leave the friction margin.
    #[error("under the load {load:?} the commanded forces leave the friction margin: finger `{finger}` would use more than {:.1} % of its friction cone {when} (safety factor {safety}); {}", 100.0 / safety, squeeze_suggestion(*least))]
    Load {
        /// The load (`[object] load`).
        load: [f64; 3],
        /// The finger.
        finger: String,
        /// Where on the trajectory.
        when: String,
        /// The safety factor.
        safety: f64,
        /// The least `squeeze` that keeps every commanded force within the margin (`None`: none
        /// does).
        least: Option<f64>,
    },
    /// Every inverse-kinematics solution for a target leaves a joint's limits.
    #[error("finger `{finger}` reaches {what} only with joint `{joint}` = {value:.4}, outside its limits [{}, {}]: widen the limits, move the base or change the task", limits[0], limits[1])]
    JointLimit {
        /// Finger name.
        finger: String,
        /// Joint name.
        joint: String,
        /// The joint value of the first solution found.
        value: f64,
        /// Its limits.
        limits: [f64; 2],
        /// What was to be reached.
        what: String,
    },
    /// The strata are not manipulable at the nominal grasp.
    #[error("the hand is not stratified manipulable at its nominal grasp: rank {rank} of {dim} with brackets up to degree {degree} (the fingers' rays or the object leave directions no finger motion can produce)")]
    NotManipulable {
        /// Highest degree tried.
        degree: usize,
        /// Rank reached.
        rank: usize,
        /// Dimension of the bottom stratum.
        dim: usize,
    },
    /// A length or force of the spec that the planner's tolerances cannot resolve at the
    /// object's size (or that makes the commanded forces meaningless).
    #[error("{key} = {value:e}: {reason}")]
    Scale {
        /// The spec key (`contact lift`, `contact stiffness`, …).
        key: &'static str,
        /// Its value.
        value: f64,
        /// Why it is refused, with the object's size.
        reason: String,
    },
    /// Planning failed.
    #[error("subsegment {subsegment}: {source}")]
    Plan {
        /// Subsegment (1-based).
        subsegment: usize,
        /// Why.
        source: PlanError,
    },
}

fn with_safety(mu: f64, safety: f64) -> String {
    if safety == 1.0 {
        String::new()
    } else {
        format!(
            " and the plan keeps μ* ≤ μ / {safety} = {:.4} (`safety` in [contact])",
            mu / safety
        )
    }
}

fn suggestion(least: Option<f64>, safety: f64) -> String {
    match least {
        Some(m) if safety != 1.0 => format!(
            "the least μ with which this task plans with safety factor {safety} is {m} (set `mu` in [contact], or lower `safety`)"
        ),
        Some(m) => format!("the least μ with which this task plans is {m} (set `mu` in [contact])"),
        None => "no friction coefficient up to 10 makes this task plan".into(),
    }
}

fn squeeze_suggestion(least: Option<f64>) -> String {
    match least {
        Some(q) => format!("raise `squeeze` in [contact] to at least {q:.4}, or lower the load"),
        None => "no squeeze carries it with this grasp: lower the load".into(),
    }
}

impl From<DegreeError> for HandError {
    fn from(e: DegreeError) -> HandError {
        match e {
            DegreeError::NotControllable(f) => HandError::NotManipulable {
                degree: f.degree,
                rank: f.rank,
                dim: f.dim,
            },
            DegreeError::Ray { finger, reason } => HandError::Ray { finger, reason },
            DegreeError::Lie(e) => HandError::Lie(e),
            DegreeError::Spec(e) => HandError::Spec(e),
        }
    }
}
