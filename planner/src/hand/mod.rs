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
//! | surface, contact frames, μ* along the motion | [`model`] |
//! | forward and inverse kinematics, the hand Jacobian | [`kinematics`] |
//! | links against the object and each other | [`clearance`] |
//! | the planner of a hand, generated or run-time | [`planner`] |
//! | the rotation task, the least μ that plans | [`task`] |
//! | joint trajectory at a rate, time law, commanded squeeze | [`trajectory`] |
//! | MuJoCo model and actuator targets | [`mjcf`] |
//! | plan JSON and figures | [`report`] |

pub mod chain;
pub mod clearance;
pub mod geometry;
pub mod kinematics;
pub mod mjcf;
pub mod model;
pub mod motion;
pub mod planner;
pub mod report;
pub mod rotation_task;
pub mod spec;
pub mod strata;
pub mod task;
pub mod trajectory;

pub use geometry::{HandGeometry, TapeGeometry};
pub use model::{HandError, HandModel};
pub use motion::Motion;
pub use planner::{GeneratedHand, HandPlanner};
pub use rotation_task::{Task, TaskError, MAX_SUBSEGMENTS};
pub use spec::{ChainExprs, ContactModel, Finger, Hand, HandSpec, Kinematics};
pub use task::{
    least_friction_for_task, plan_rotation, plan_rotation_from, Frame, HandPlan, PieceReport,
    Resume, StageTimes,
};
pub use trajectory::{Sample, Trajectory};
