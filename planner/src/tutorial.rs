//! # Tutorial: planning for a hand
//!
//! From a hand spec to a plan, its outputs and many plans at once — the README's hand
//! walkthrough, with every step compiled and run as a test.
//!
//! ## 1. The spec
//!
//! A hand spec (TOML, keys in [`crate::hand::spec`]) names the object's surface `c(u, v)`, the
//! fingers' kinematic chains (as `tip` expressions, as joints, or read from a URDF), where each
//! finger touches the object (a ray from its centre), the contact model, the friction
//! coefficient μ and the task. The spec layer (`strata-spec`, re-exported as
//! [`crate::spec`]) reads it — the one loader every front door uses:
//!
//! ```
//! let spec = planner::spec::load("../examples/specs/egg_hand.toml".as_ref()).unwrap();
//! let planner::spec::Spec::Hand(hand) = spec else { unreachable!() };
//! assert_eq!(hand.hand.fingers.len(), 4);
//! ```
//!
//! ## 2. The planner and a plan
//!
//! [`HandPlanner`](crate::hand::HandPlanner) derives the hand's stratified system (seed §5:
//! one stratum per lifted finger), finds the least degree at which it is stratified
//! manipulable at the nominal grasp, and compiles it. It is immutable; a plan of the spec's
//! task with the spec's settings is one call:
//!
//! ```
//! use planner::hand::HandPlanner;
//! let planner = HandPlanner::from_file("../examples/specs/egg_hand.toml".as_ref()).unwrap();
//! let task = planner.task().unwrap();
//! let plan = planner.plan(&task).unwrap();
//! assert!(plan.rotation_error < 1e-9);
//! // μ* along the motion stays below the spec's μ over its safety factor
//! let hand = &planner.model().hand;
//! assert!(plan.mu_max * hand.safety <= hand.mu);
//! ```
//!
//! ## 3. Settings and the workspace
//!
//! A plan's settings ([`PlanSettings`](crate::hand::PlanSettings): μ, safety, tracing, the
//! stratified planner's) and its per-run state ([`HandData`](crate::hand::HandData): the μ*
//! memo) are arguments, as Pinocchio keeps its `Model` apart from its `Data`. A lost grasp is
//! an error; [`HandPlanner::explain`](crate::hand::HandPlanner::explain) fills in the least μ
//! with which the task plans — a search of about twenty plans, made only when asked:
//!
//! ```
//! use planner::hand::{HandData, HandPlanner};
//! let planner = HandPlanner::from_file("../examples/specs/egg_hand.toml".as_ref()).unwrap();
//! let task = planner.task().unwrap();
//! let settings = planner.settings().traced(false).with_mu(0.8);
//! let mut data = HandData::new(); // one per thread
//! let plan = planner.plan_with(&task, &settings, &mut data, &mut |_, _| {}).unwrap();
//! assert_eq!(plan.settings.mu, 0.8);
//! ```
//!
//! ## 4. Outputs
//!
//! A plan is data ([`HandPlan`](crate::hand::HandPlan)); its summary is
//! [`PlanSummary`](crate::hand::PlanSummary) (`Display`), its joint trajectory at a rate is
//! [`trajectory`](crate::hand::trajectory()), and `report::write_plan` writes the document
//! (DESIGN.md §4), figures, `joints.csv` and the MuJoCo model of a plan already held, without
//! planning again. `strata hand SPEC --out DIR` and the egg example call exactly that.
//!
//! ## 5. Many plans at once
//!
//! One planner serves many threads, one `HandData` each (`HandPlanner: Send + Sync` is checked
//! at compile time); `examples/tests/parallel_plans.rs` plans eight tasks with rayon, bit for
//! bit the serial plans.
//!
//! ## 6. A generated planner
//!
//! `lie_codegen::Config` in a `build.rs` emits the same planner as Rust — the strata, the
//! extended system, the surface and every chain's points and Jacobian — and
//! `my_hand::planner()` returns a `HandPlanner` that plans with the same code
//! (`tests/external/` is such a crate; README, "A planner for your own hand").
