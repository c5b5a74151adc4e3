//! The one degree search: the least bracket degree at which the rank condition holds — the
//! Lie algebra rank condition of a smooth system (seed §2), stratified manipulability on the
//! bottom stratum of a stratified one (seed §3, Definition 3.1), at the nominal grasp for a
//! hand — under one bound: degree at most [`MAX_DEGREE`], and an extended system of at most
//! [`MAX_EXTENDED_FIELDS`] Hall brackets (Witt's formula counts them before any algebra is
//! done; the limit every extended system is built under), so that a system with many fields
//! stops where the exact algebra would grow past what planning can use.
//!
//! The generator (`lie-codegen`) and the planners call [`least_degree`] and [`hand_degree`];
//! nothing else searches.
//!
//! ```
//! use strata_spec::degree::{degree_bound, least_degree};
//! let spec = strata_spec::load("../../examples/specs/unicycle.toml".as_ref()).unwrap();
//! let sys = spec.system().unwrap();
//! assert_eq!(least_degree(&sys, &[vec![0.0; 3]]).unwrap(), 2);
//! assert_eq!(degree_bound(&sys).unwrap().0, 8); // two fields: 71 brackets at degree 8
//! ```

use crate::geometry::HandGeometry;
use crate::hand_spec::Hand;
use crate::surface::Surface;
use lie_core::basis::truncated_dimension;
use lie_core::controllability::{least_controllable_degree, Manipulability};
pub use lie_core::eval::MAX_EXTENDED_FIELDS;
use lie_core::stratified::StratifiedExtension;
use lie_core::system::System;
use lie_core::LieError;
use std::sync::Arc;

/// The highest bracket degree any search tries.
pub const MAX_DEGREE: usize = 8;

/// Where and how the rank condition fails at the highest degree the bound allows.
#[derive(Clone, Debug, thiserror::Error)]
#[error("`{system}` is {what} with brackets up to degree {degree} ({why}): rank {rank} of {dim} at {at:?}; missing directions {}", directions(missing))]
pub struct RankFailure {
    /// The system.
    pub system: String,
    /// "not controllable" (smooth) or "not stratified manipulable" (stratified).
    pub what: &'static str,
    /// Highest degree tried.
    pub degree: usize,
    /// Why the search stopped there.
    pub why: String,
    /// The point where the rank is lowest.
    pub at: Vec<f64>,
    /// Rank reached there.
    pub rank: usize,
    /// Dimension needed.
    pub dim: usize,
    /// Orthonormal directions no bracket reaches there.
    pub missing: Vec<Vec<f64>>,
}

/// Why no degree was found.
#[derive(Debug, thiserror::Error)]
pub enum DegreeError {
    /// The rank condition fails at every degree the bound allows.
    #[error("{0}")]
    NotControllable(Box<RankFailure>),
    /// A hand's finger ray misses the object, so there is no nominal grasp to test at.
    #[error(
        "finger `{finger}`: its ray from the object's centre does not meet the surface ({reason})"
    )]
    Ray {
        /// The finger.
        finger: String,
        /// What Newton reported.
        reason: String,
    },
    /// The algebra failed.
    #[error(transparent)]
    Lie(#[from] LieError),
    /// The hand's system could not be built.
    #[error(transparent)]
    Spec(#[from] lie_core::system::SpecError),
}

/// `(0.7071, 0.7071, 0.0000), …` — directions to four places.
pub fn directions(d: &[Vec<f64>]) -> String {
    let each: Vec<String> = d
        .iter()
        .map(|v| {
            let c: Vec<String> = v.iter().map(|x| format!("{x:.4}")).collect();
            format!("({})", c.join(", "))
        })
        .collect();
    each.join(", ")
}

/// The highest degree the bound allows for `sys`: at most [`MAX_DEGREE`], and no more than
/// [`MAX_EXTENDED_FIELDS`] Hall brackets of the fields the search brackets (for a stratified
/// system, its extended system's) — with the reason it stops there.
pub fn degree_bound(sys: &System) -> Result<(usize, String), LieError> {
    let m = if sys.is_stratified() {
        StratifiedExtension::new(sys, None)?.system.fields().len()
    } else {
        sys.fields().len()
    };
    let k = (1..=MAX_DEGREE)
        .take_while(|&k| k == 1 || brackets(m, k) <= MAX_EXTENDED_FIELDS as u128)
        .last()
        .unwrap_or(1);
    let why = if k == MAX_DEGREE {
        format!("the highest degree searched, MAX_DEGREE = {MAX_DEGREE}")
    } else {
        format!(
            "degree {} would have {} Hall brackets of its {m} fields, past MAX_EXTENDED_FIELDS = {MAX_EXTENDED_FIELDS}",
            k + 1,
            brackets(m, k + 1)
        )
    };
    Ok((k, why))
}

/// The Hall brackets of degree at most `k` over `m` fields (saturating).
fn brackets(m: usize, k: usize) -> u128 {
    truncated_dimension(m, k).unwrap_or(u128::MAX)
}

/// The least degree at which `sys`'s rank condition holds at every point of `points` (for a
/// stratified system, on the bottom stratum), within [`degree_bound`].
pub fn least_degree(sys: &System, points: &[Vec<f64>]) -> Result<usize, DegreeError> {
    let (bound, why) = degree_bound(sys)?;
    let found = least_controllable_degree(sys, points, bound)?;
    found.degree.ok_or_else(|| {
        // the point where the rank falls shortest (none when every point was skipped)
        let (i, m) = found
            .reports
            .iter()
            .enumerate()
            .min_by_key(|(_, m)| m.rank as isize - m.dim as isize)
            .map(|(i, m)| (i, m.clone()))
            .unwrap_or((
                0,
                Manipulability {
                    dim: sys.states().len(),
                    rank: 0,
                    missing: Vec::new(),
                },
            ));
        DegreeError::NotControllable(Box::new(RankFailure {
            system: sys.name().into(),
            what: if sys.is_stratified() {
                "not stratified manipulable"
            } else {
                "not controllable"
            },
            degree: found.tried,
            why,
            at: points.get(i).cloned().unwrap_or_default(),
            rank: m.rank,
            dim: m.dim,
            missing: m.missing,
        }))
    })
}

/// The degree a hand plans at: the least at which its stratified system is manipulable at the
/// nominal grasp ([`Surface::nominal_state`]), within [`degree_bound`].
pub fn hand_degree(hand: &Hand, geometry: Arc<dyn HandGeometry>) -> Result<usize, DegreeError> {
    let surface = Surface::new(geometry, hand);
    let x = surface
        .nominal_state(hand)
        .map_err(|(finger, reason)| DegreeError::Ray { finger, reason })?;
    let sys = hand.system()?;
    least_degree(&sys, &[x])
}
