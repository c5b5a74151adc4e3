//! The fingertip sphere of a tip link whose URDF gives no collision sphere: fitted to the
//! link's collision shapes (a mesh's convex hull, a box, a cylinder or a capsule).
//!
//! The planner's fingertip is a sphere — a contact point in the tip link and a radius (seed
//! §5's rolling fingertip). Where a maker's URDF models the fingertip as a mesh, the sphere
//! is the one whose *support function* best matches the link's end: with
//! `h(n) = max { n · x : x in the link's shapes }` ([`Shape::support`]), the centre `c` and
//! radius `r` minimise
//!
//! ```text
//! Σ_k ( c · n_k + r − h(n_k) )²
//! ```
//!
//! over the directions `n_k` within [`CONE_DEG`] of the link's distal axis `d` (a linear
//! least-squares problem; `c · n + r` is the sphere's support function). A contact whose
//! outward normal on the fingertip is `n` touches the real tip where the sphere's surface
//! is, within the fit's **deviation** `max_k |c · n_k + r − h(n_k)|` — reported with the
//! plan, and a fit deviating by more than [`MAX_DEVIATION`] of its radius is refused (the
//! link's end is then not like a sphere: give `contact` and `radius`). `d` is first the
//! direction in which the link reaches farthest from its origin (the joint into it), then the
//! direction of the fitted centre (refitted twice).
//!
//! ```
//! use strata_spec::collision::{Geometry, Shape};
//! use strata_spec::tip_sphere::fit_tip_sphere;
//! // a capsule of radius 0.01 along z, its far end sphere centred at z = 0.04
//! let eye = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
//! let capsule = Shape { rotation: eye, xyz: [0.0, 0.0, 0.02],
//!     geometry: Geometry::Capsule { radius: 0.01, length: 0.04 } };
//! let fit = fit_tip_sphere(&[capsule]).unwrap();
//! assert!((fit.radius - 0.01).abs() < 1e-3 && (fit.centre[2] - 0.04).abs() < 1e-3);
//! assert!(fit.deviation < 1e-3);
//! ```

use crate::collision::Shape;

/// The half-angle (degrees) of the cone of directions about the distal axis over which the
/// support functions are matched: where a contact pushes on the end of a finger.
pub const CONE_DEG: f64 = 60.0;

/// The largest deviation accepted, as a fraction of the fitted radius.
pub const MAX_DEVIATION: f64 = 0.15;

/// Directions sampled over the whole sphere (those in the cone are used).
const DIRECTIONS: usize = 2048;

/// A fingertip sphere fitted to a tip link's shapes (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct TipFit {
    /// The sphere's centre in the tip link's frame: the contact point.
    pub centre: [f64; 3],
    /// Its radius: the fingertip radius.
    pub radius: f64,
    /// The largest difference between the sphere's support function and the shapes' over
    /// the cone: how far the real fingertip's surface is from the sphere's where it touches.
    pub deviation: f64,
}

/// `n` directions spread evenly over the unit sphere (a Fibonacci lattice).
fn directions(n: usize) -> Vec<[f64; 3]> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|k| {
            let z = 1.0 - (2 * k + 1) as f64 / n as f64;
            let s = (1.0 - z * z).sqrt();
            let phi = golden * k as f64;
            [s * phi.cos(), s * phi.sin(), z]
        })
        .collect()
}

/// The support function of several shapes: the largest of theirs.
fn support(shapes: &[Shape], n: [f64; 3]) -> f64 {
    shapes
        .iter()
        .map(|s| s.support(n))
        .fold(f64::NEG_INFINITY, f64::max)
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The least-squares `(c, r)` of `c · n_k + r = h_k` over `samples` `(n_k, h_k)`.
fn least_squares(samples: &[([f64; 3], f64)]) -> Option<([f64; 3], f64)> {
    let mut a = nalgebra::Matrix4::<f64>::zeros();
    let mut b = nalgebra::Vector4::<f64>::zeros();
    for (n, h) in samples {
        let row = nalgebra::Vector4::new(n[0], n[1], n[2], 1.0);
        a += row * row.transpose();
        b += row * *h;
    }
    let x = a.cholesky()?.solve(&b);
    Some(([x[0], x[1], x[2]], x[3]))
}

/// Fit the sphere on the cone about `d`: centre, radius and deviation.
fn fit_on_cone(shapes: &[Shape], all: &[[f64; 3]], d: [f64; 3]) -> Option<TipFit> {
    let cos = CONE_DEG.to_radians().cos();
    let samples: Vec<([f64; 3], f64)> = all
        .iter()
        .filter(|n| dot(**n, d) >= cos)
        .map(|n| (*n, support(shapes, *n)))
        .collect();
    let (centre, radius) = least_squares(&samples)?;
    let deviation = samples
        .iter()
        .map(|(n, h)| (dot(centre, *n) + radius - h).abs())
        .fold(0.0, f64::max);
    Some(TipFit {
        centre,
        radius,
        deviation,
    })
}

/// The fingertip sphere of a tip link with these collision shapes (in the link's frame), or
/// why there is none: no shapes, a degenerate fit, or an end not like a sphere.
pub fn fit_tip_sphere(shapes: &[Shape]) -> Result<TipFit, String> {
    if shapes.is_empty() {
        return Err("it has no collision shapes to fit a fingertip sphere to".into());
    }
    let all = directions(DIRECTIONS);
    let mut d = *all
        .iter()
        .max_by(|a, b| support(shapes, **a).total_cmp(&support(shapes, **b)))
        .expect("directions are not empty");
    let mut fit = None;
    for _ in 0..3 {
        let f = fit_on_cone(shapes, &all, d)
            .ok_or("its shapes give no fingertip sphere (a degenerate fit)")?;
        let norm = dot(f.centre, f.centre).sqrt();
        if norm > 1e-12 * f.radius.abs() {
            d = f.centre.map(|v| v / norm);
        }
        fit = Some(f);
    }
    let fit = fit.expect("fitted at least once");
    if !(fit.radius > 0.0 && fit.radius.is_finite() && fit.centre.iter().all(|v| v.is_finite())) {
        return Err(format!(
            "the sphere fitted to its end has radius {:.4}; give `contact` and `radius`",
            fit.radius
        ));
    }
    if fit.deviation > MAX_DEVIATION * fit.radius {
        return Err(format!(
            "its end is not like a sphere: the best sphere (radius {:.4} at [{:.4}, {:.4}, {:.4}]) is {:.4} off its surface, more than {} of the radius; give `contact` and `radius`",
            fit.radius, fit.centre[0], fit.centre[1], fit.centre[2], fit.deviation, MAX_DEVIATION
        ));
    }
    Ok(fit)
}

#[cfg(test)]
mod tests;
