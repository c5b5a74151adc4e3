//! Example systems for strata, each with a module generated at build time by `lie-codegen`
//! from the spec in `examples/specs/` (see `build.rs`) — the flow a user follows for a new
//! robot; `allegro_sphere` is a real hand's, from `examples/hands/allegro/sphere.toml` and the
//! hand's URDF. Each module is a complete planner: a unit struct implementing
//! [`lie_core::eval::SystemEval`] (for stratified specs and hands also the extended system and
//! `layout()`, for hands the geometry, `hand()` and `task()`), `DEGREE`, `FINGERPRINT` and
//! `planner()`.
//!
//! ```
//! let plan = strata_examples::biped::planner().plan(&[0.0; 5], &[1.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
//! assert!(plan.error < 1e-8 && plan.lifts > 0);
//! ```
//!
//! ```
//! use lie_core::eval::SystemEval;
//! use strata_examples::unicycle::Unicycle;
//! let mut b = [0.0; 15]; // 3 states × 5 brackets up to degree 3
//! Unicycle.extended(&[0.0, 0.0, 0.0], &[], &mut b);
//! assert_eq!(&b[6..9], &[0.0, -1.0, 0.0]); // [drive, turn] at θ = 0
//! ```

use lie_core::eval::SystemEval;

macro_rules! generated {
    ($($name:ident => $ty:ident),* $(,)?) => {
        $(
            #[allow(missing_docs)]
            pub mod $name {
                include!(concat!(env!("OUT_DIR"), "/", stringify!($name), ".rs"));
            }
        )*
        /// Every example: its spec path (relative to this crate) and its generated system.
        pub fn generated_systems() -> Vec<(&'static str, Box<dyn SystemEval>)> {
            vec![$((concat!("specs/", stringify!($name), ".toml"), Box::new($name::$ty) as Box<dyn SystemEval>)),*]
        }
    };
}

macro_rules! generated_stratified {
    ($($name:ident => $ty:ident, $ety:ident, $spec:literal, $file:literal);* $(;)?) => {
        $(
            #[allow(missing_docs)]
            pub mod $name {
                include!(concat!(env!("OUT_DIR"), $file));
            }
        )*
        /// Every stratified example and hand: its spec path, the generated strata (all strata's
        /// fields and the constraints) and the generated stratified extended system.
        pub fn generated_stratified() -> Vec<(&'static str, Box<dyn SystemEval>, Box<dyn SystemEval>)> {
            vec![$((
                $spec,
                Box::new($name::$ty) as Box<dyn SystemEval>,
                Box::new($name::$ety) as Box<dyn SystemEval>,
            )),*]
        }
    };
}

generated_stratified!(
    biped => Biped, BipedExtended, "specs/biped.toml", "/biped.rs";
    egg_hand => EggHand, EggHandExtended, "specs/egg_hand.toml", "/egg_hand.rs";
    ellipsoid_hand => EllipsoidHand, EllipsoidHandExtended, "specs/ellipsoid_hand.toml", "/ellipsoid_hand.rs";
    allegro_sphere => AllegroSphere, AllegroSphereExtended, "hands/allegro/sphere.toml", "/allegro/sphere.rs";
);

/// The car with two trailers generated with brackets to degree 3 only (5 extended fields;
/// planning needs degree 4): the reference set of the codegen benchmark.
pub mod car_two_trailers_degree3 {
    include!(concat!(env!("OUT_DIR"), "/degree3/car_two_trailers.rs"));
}

/// The bracket degree a generated system was built with (its extended fields are the Hall
/// basis of its fields up to that degree; see `build.rs`).
pub fn degree_of(sys: &dyn SystemEval) -> usize {
    (1..=16)
        .find(|&k| {
            lie_core::basis::truncated_dimension(sys.inputs(), k)
                == Some(sys.extended_len() as u128)
        })
        .unwrap_or(1)
}

generated!(
    unicycle => Unicycle,
    brockett => Brockett,
    car => Car,
    car_one_trailer => CarOneTrailer,
    car_two_trailers => CarTwoTrailers,
    chained4 => Chained4,
    chained5 => Chained5,
    chained6 => Chained6,
    model3 => Model3,
    ball_plate => BallPlate,
    walker => Walker,
    all_functions => AllFunctions,
);
