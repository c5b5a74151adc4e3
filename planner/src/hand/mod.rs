//! Hands: the spec (object surface, finger chains, contact model → stratified system), the
//! numeric model (kinematics, nominal contacts, force closure), the finger-gaiting task of seed
//! §5 and its outputs. The modules are private; what a user needs is re-exported here, the
//! spec layer's part (`strata-spec`) under the same names.
//!
//! | concept | items (defined in) |
//! |---|---|
//! | hand specs (object surface, fingers, contact model, friction, task) | [`HandSpec`], [`Hand`], [`Finger`], [`ContactModel`] ([`spec`]) |
//! | finger chains as joints (URDF-style, or from a URDF file) | [`chain`] |
//! | the rotation task, the time law of the joints | [`Task`], [`Motion`] |
//! | the stratified system of a hand | [`hand_system`] |
//! | numeric evaluation of surface and chains (tapes or generated) | [`HandGeometry`], [`TapeGeometry`] |
//! | the object's surface: chart, normal, signed distance, ray contacts | [`Surface`] |
//! | the immutable model: contacts, frames, μ*, kinematics, clearance | [`HandModel`] (`model.rs`, `kinematics.rs`, `clearance.rs`) |
//! | the per-run workspace (μ* memo, force-closure time) | [`HandData`] |
//! | the settings of a plan (μ, safety, trace, the stratified planner's) | [`PlanSettings`] |
//! | the planner of a hand, generated or run-time | [`HandPlanner`] (`hand_planner.rs`) |
//! | the finger-gaiting algorithm, the least μ that plans | [`plan_rotation`] (`plan_rotation.rs`), [`least_friction_for_task`] (`least_friction.rs`) |
//! | a plan, its frames and pieces; its summary | [`HandPlan`], [`PlanSummary`] |
//! | joint trajectory at a rate, time law, commanded squeeze | [`trajectory()`], [`Trajectory`] (`trajectory.rs`) |
//! | the forces the fingers press with a load: the loaded grasp of largest margin at every sample, the object's acceleration, the least squeeze | `load.rs` ([`acceleration`]; [`crate::grasp::loaded_squeeze`], [`crate::grasp::least_squeeze`]); the object's [`Weight`] |
//! | a load the plan did not include, carried on top of a sample's forces (a closed loop's estimate) | [`HandPlanner::carrying`] (`unplanned_load.rs`) |
//! | joint space: velocities, feed-forward torques `J_cᵀ f`, servo targets | [`joint_space()`], [`JointSample`] (`joint_space.rs`) |
//! | what went wrong | [`HandError`] |
//! | MuJoCo model and actuator targets | [`mjcf`] |
//! | plan JSON, joints CSV and figures | [`report`] |

mod clearance;
mod data;
mod error;
mod hand_plan;
mod hand_planner;
mod joint_space;
mod kinematics;
mod least_friction;
mod link_roll;
mod load;
pub mod mjcf;
mod model;
mod plan_rotation;
#[cfg(feature = "outputs")]
pub mod report;
mod settings;
mod solids;
mod summary;
mod trajectory;
mod unplanned_load;

pub use data::HandData;
pub use solids::Part;
// The spec layer (`strata-spec`), under the paths the hand's users and generated code name.
pub use error::HandError;
pub use hand_plan::{
    Frame, HandPlan, PieceReport, Resume, StageTimes, RESUMED_LINK_ALLOWANCE, RESUMED_LINK_FLOOR,
};
pub use hand_planner::{GeneratedHand, HandPlanner};
pub use joint_space::{joint_space, JointSample};
pub use least_friction::{least_friction_for_task, with_least_friction};
pub use load::acceleration;
pub use model::{HandModel, MIN_LIFT};
pub use plan_rotation::{plan_rotation, HandSystems};
pub use settings::PlanSettings;
pub use strata_spec::hand_spec as spec;
pub use strata_spec::tip_sphere::TipFit;
pub use strata_spec::{chain, collision, hand_system, inertial, Surface};
pub use strata_spec::{ChainExprs, ContactModel, Finger, Hand, HandSpec, Kinematics};
pub use strata_spec::{HandGeometry, TapeGeometry};
pub use strata_spec::{JointDynamics, Motion, Servo, Task, TaskError, Weight, MAX_SUBSEGMENTS};
pub use summary::PlanSummary;
pub use trajectory::{
    check_rate, check_torques, profile, spin, trajectory, Sample, Trajectory, MAX_RATE, MAX_SAMPLES,
};
