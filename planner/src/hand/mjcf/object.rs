//! The object's geometry in the MJCF model: MuJoCo's own `sphere` or `ellipsoid` where the
//! chart `c(u, v)` lies on one, its convex mesh otherwise.
//!
//! A mesh is a polyhedron inscribed in the surface: between its vertices it lies inside by the
//! chord's sag (0.04 mm on the Allegro's 35 mm ball at the 40 × 64 grid), and a fingertip
//! rolling over it meets an edge every few degrees. MuJoCo collides with its primitives
//! exactly (sphere–sphere in closed form, an ellipsoid by its support function), so an object
//! that is a sphere or an ellipsoid with axes along the object frame's is exported as that
//! primitive. On the Allegro sphere on its maker's servos this took the open loop's error at
//! the end of a 2π turn from 3.68° to 1.05° (`BENCHMARKS.md`, "The ball as MuJoCo's sphere").
//!
//! The test is a fit: the axis-aligned quadric `A x² + B y² + C z² + D x + E y + F z = 1`
//! by least squares through the chart's points on the mesh grid and on a second, interleaved
//! grid, accepted where every point's `Σ ((p − c)_k / a_k)² − 1` is within [`ON_QUADRIC`] and
//! the chart reaches within 5 % of both ends of every axis (a dome stays a mesh). Where the
//! chart leaves out a little of the quadric (a sphere without its poles), the primitive closes
//! it round where the mesh would close it with flat caps; the plan touches only the chart.

use super::{check_convex, num, vec3, Mesh};
use crate::hand::model::{HandError, HandModel};
use nalgebra::{DMatrix, DVector};

/// How far from the fitted quadric a chart point may be (its implicit residual, about twice
/// the relative distance) for the object to be exported as the primitive.
pub const ON_QUADRIC: f64 = 1e-9;

/// The object as MuJoCo models it.
#[derive(Clone, Debug)]
pub enum ObjectShape {
    /// A sphere (object frame): MuJoCo's `sphere`.
    Sphere {
        /// Centre.
        centre: [f64; 3],
        /// Radius.
        radius: f64,
    },
    /// An ellipsoid with axes along the object frame's: MuJoCo's `ellipsoid`.
    Ellipsoid {
        /// Centre.
        centre: [f64; 3],
        /// Semi-axes along x, y, z.
        axes: [f64; 3],
    },
    /// Any other convex object: its mesh (checked convex).
    Mesh(Mesh),
}

impl ObjectShape {
    /// The object's shape for MuJoCo: a primitive where the chart lies on one, else the mesh
    /// ([`check_convex`]: a concave object is refused).
    pub fn of(model: &HandModel) -> Result<ObjectShape, HandError> {
        match quadric(model) {
            Some((centre, axes)) => {
                let (lo, hi) = axes
                    .iter()
                    .fold((f64::INFINITY, 0.0f64), |(l, h), a| (l.min(*a), h.max(*a)));
                Ok(if hi - lo <= ON_QUADRIC * hi {
                    ObjectShape::Sphere {
                        centre,
                        radius: (axes[0] + axes[1] + axes[2]) / 3.0,
                    }
                } else {
                    ObjectShape::Ellipsoid { centre, axes }
                })
            }
            None => check_convex(model).map(ObjectShape::Mesh),
        }
    }

    /// The `<geom>` attributes that give the object body its shape.
    pub(super) fn geom_attributes(&self) -> String {
        match self {
            ObjectShape::Sphere { centre, radius } => format!(
                "type=\"sphere\" size=\"{}\" pos=\"{}\"",
                num(*radius),
                vec3(*centre)
            ),
            ObjectShape::Ellipsoid { centre, axes } => format!(
                "type=\"ellipsoid\" size=\"{}\" pos=\"{}\"",
                vec3(*axes),
                vec3(*centre)
            ),
            ObjectShape::Mesh(_) => "type=\"mesh\" mesh=\"object\"".to_string(),
        }
    }

    /// What the banner says the object is.
    pub(super) fn describe(&self) -> &'static str {
        match self {
            ObjectShape::Sphere { .. } => "object: MuJoCo's sphere, on which c(u, v) lies",
            ObjectShape::Ellipsoid { .. } => "object: MuJoCo's ellipsoid, on which c(u, v) lies",
            ObjectShape::Mesh(_) => "object mesh from c(u, v)",
        }
    }
}

/// The centre and semi-axes of the axis-aligned ellipsoid through every chart point of two
/// grids (see the module docs), or `None` where the chart does not lie on one.
fn quadric(model: &HandModel) -> Option<([f64; 3], [f64; 3])> {
    let (nu, nv) = super::MESH;
    let points: Vec<[f64; 3]> = model
        .surface
        .grid(nu, nv, strata_spec::Rows::Ends)
        .chain(
            model
                .surface
                .grid(nu - 1, nv - 3, strata_spec::Rows::Centres),
        )
        .map(|(u, v)| model.surface(u, v).0)
        .collect();
    if points.iter().flatten().any(|x| !x.is_finite()) {
        return None;
    }
    let rows = DMatrix::from_fn(points.len(), 6, |r, k| {
        let p = points[r];
        if k < 3 {
            p[k] * p[k]
        } else {
            p[k - 3]
        }
    });
    let coef = rows
        .svd(true, true)
        .solve(&DVector::from_element(points.len(), 1.0), 1e-14)
        .ok()?;
    let square = [coef[0], coef[1], coef[2]];
    if square.iter().any(|a| a.is_nan() || *a <= 0.0) {
        return None;
    }
    // a centre at the origin to rounding is written as the origin (no `-0.000000000`)
    let size = points.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    let centre = [0, 1, 2].map(|k| -coef[3 + k] / (2.0 * square[k]));
    let centre = centre.map(|c| if c.abs() <= 1e-12 * size { 0.0 } else { c });
    let scale = 1.0
        + (0..3)
            .map(|k| square[k] * centre[k] * centre[k])
            .sum::<f64>();
    if scale.is_nan() || scale <= 0.0 {
        return None;
    }
    let axes = square.map(|a| (scale / a).sqrt());
    let on = |p: &[f64; 3]| {
        let s: f64 = (0..3).map(|k| ((p[k] - centre[k]) / axes[k]).powi(2)).sum();
        (s - 1.0).abs() <= ON_QUADRIC
    };
    // the chart must reach both ends of every axis (within `COVERS` of it): a dome's chart
    // lies on a sphere too, and the whole sphere is not that object
    let covers = (0..3).all(|k| {
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                (l.min(p[k] - centre[k]), h.max(p[k] - centre[k]))
            });
        lo <= -COVERS * axes[k] && hi >= COVERS * axes[k]
    });
    (covers && points.iter().all(on)).then_some((centre, axes))
}

/// How far along each semi-axis, both ways, the chart must reach for the object to be the
/// whole quadric (the Allegro ball's chart, `u ∈ [−1.5, 1.5]`, reaches 0.9975 of its radius).
const COVERS: f64 = 0.95;
