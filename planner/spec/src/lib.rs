//! # strata-spec
//!
//! The spec layer of strata, what the generator (`lie-codegen`) and the planner (`planner`)
//! both build on, as prost-build builds on prost's types: specs and their one loader, the hand
//! as data, its stratified system, its geometry, and the one degree search. It depends on
//! `lie-core` only (no plotting, no JSON, no cone solver), so a user's `build.rs` links little.
//!
//! | concept | module |
//! |---|---|
//! | the one loader of every spec (system or hand), DESIGN.md §4 | [`load`](crate::load()) |
//! | hand specs: object surface, fingers, contact model, friction, motion, task | [`hand_spec`] |
//! | finger chains as joints (URDF-style, or from a URDF file) | [`chain`] |
//! | the links' and palm's collision shapes (URDF primitives, meshes as vertices) | [`collision`] |
//! | the fingertip sphere fitted to a tip link without one | [`tip_sphere`] |
//! | the stratified system of a hand (seed §5) | [`hand_system`] |
//! | the rotation task | [`Task`] |
//! | the time law of the joints | [`Motion`] |
//! | the joints' position servos (gains, torque limit) and own dynamics | [`Servo`], [`JointDynamics`] |
//! | numeric evaluation of surface and chains (tapes, or generated code) | [`HandGeometry`] |
//! | the object's surface: chart, outward normal, contact frame, grid, ray contacts | [`Surface`] |
//! | the contact model and the wrench each contact transmits | [`ContactModel`] |
//! | which fields and contacts each stratum has (the extended system's layout) | [`Layout`] |
//! | the least bracket degree, one bound for every kind | [`degree`] |
//!
//! ```
//! let spec = strata_spec::load("../../examples/specs/egg_hand.toml".as_ref()).unwrap();
//! let strata_spec::Spec::Hand(hand) = spec else { panic!("a hand spec") };
//! assert_eq!(hand.hand.fingers.len(), 4);
//! ```

pub mod chain;
pub mod collision;
mod contact_model;
pub mod degree;
mod geometry;
pub mod hand_spec;
pub mod hand_system;
pub mod inertial;
mod layout;
mod load;
mod motion;
mod servo;
mod surface;
mod task;
pub mod tip_sphere;
mod uv_grid;

pub use degree::{hand_degree, least_degree, DegreeError, RankFailure, MAX_DEGREE};
pub use geometry::{HandGeometry, TapeGeometry};
pub use hand_spec::{ChainExprs, ContactModel, Finger, Hand, HandSpec, Kinematics, Weight};
pub use layout::{Layout, StratumLayout};
pub use load::{load, parse, Spec};
pub use motion::{Motion, DEFAULT_RATE, MAX_RATE};
pub use servo::{JointDynamics, Servo, SERVO_RANGE};
pub use surface::{outward_sign, Surface};
pub use task::{Task, TaskError, MAX_SUBSEGMENTS};
pub use uv_grid::{uv_grid, Rows};
