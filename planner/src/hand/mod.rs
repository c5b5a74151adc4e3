//! Hands: the spec (object surface, finger chains, contact model → stratified system), the
//! numeric model (kinematics, nominal contacts, force closure), the finger-gaiting task of seed
//! §5 and its outputs.
//!
//! | concept | module |
//! |---|---|
//! | hand specs | [`spec`] |
//! | finger chains as joints (URDF-style, or from a URDF file) | [`chain`] |
//! | the rotation task, the time law of the joints | [`rotation_task`], [`motion`] |
//! | the stratified system of a hand | [`strata`] |
//! | numeric evaluation of surface and chains (tapes or generated) | [`geometry`] |
//! | surface, contact frames, μ* along the motion (the immutable model) | [`model`] |
//! | the per-run workspace (μ* memo, force-closure time) | [`HandData`] |
//! | the settings of a plan (μ, safety, trace, the stratified planner's) | [`PlanSettings`] |
//! | forward and inverse kinematics, the hand Jacobian | [`kinematics`] |
//! | links against the object and each other | [`clearance`] |
//! | the planner of a hand, generated or run-time | [`planner`] |
//! | the rotation task, the least μ that plans | [`task`] |
//! | joint trajectory at a rate, time law, commanded squeeze | [`trajectory`] |
//! | MuJoCo model and actuator targets | [`mjcf`] |
//! | plan JSON and figures | [`report`] |

pub mod chain;
pub mod clearance;
mod data;
pub mod geometry;
mod hand_plan;
pub mod kinematics;
pub mod mjcf;
pub mod model;
pub mod motion;
pub mod planner;
#[cfg(feature = "outputs")]
pub mod report;
pub mod rotation_task;
mod settings;
pub mod spec;
pub mod strata;
mod summary;
pub mod task;
pub mod trajectory;
mod uv_grid;

pub use data::HandData;
pub use geometry::{HandGeometry, TapeGeometry};
pub use hand_plan::{Frame, HandPlan, PieceReport, Resume, StageTimes};
pub use model::{HandError, HandModel};
pub use motion::Motion;
pub use planner::{GeneratedHand, HandPlanner};
pub use rotation_task::{Task, TaskError, MAX_SUBSEGMENTS};
pub use settings::PlanSettings;
pub use spec::{ChainExprs, ContactModel, Finger, Hand, HandSpec, Kinematics};
pub use summary::PlanSummary;
pub use task::{least_friction_for_task, plan_rotation, with_least_friction, HandSystems};
pub use trajectory::{Sample, Trajectory};
