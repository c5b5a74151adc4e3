//! Rotations in 3D as nalgebra's [`Rotation3`] (products, axis–angle rotations, cross
//! products), plus what nalgebra lacks: the Cayley (Gibbs) chart used for the object
//! orientation of a hand (`R = R_0 cay(q)`). The plan document writes a rotation row-major
//! ([`rows`]).
//!
//! ```
//! use planner::rotation::{cayley, cayley_inv, rodrigues};
//! let r = rodrigues([0.0, 0.0, 1.0], 0.5);
//! let q = cayley_inv(&r).unwrap();
//! assert!((q[2] - (0.25f64).tan()).abs() < 1e-15); // q = tan(θ/2) · axis
//! let back = cayley(q);
//! assert!((back[(0, 1)] - r[(0, 1)]).abs() < 1e-15);
//! ```

pub use nalgebra::Rotation3;
use nalgebra::{Matrix3, Unit, Vector3};

/// A rotation of 3-space (an orthogonal matrix of determinant 1).
pub type Rotation = Rotation3<f64>;

/// A rotation's matrix, row-major: the plain-data form the plan document writes
/// (`final_rotation` in `plan.json`).
pub fn rows(r: &Rotation) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| r[(i, j)]))
}

/// The rotation with the given row-major matrix (trusted to be orthogonal, as a URDF's `rpy`
/// gives it).
pub fn from_rows(m: [[f64; 3]; 3]) -> Rotation {
    Rotation3::from_matrix_unchecked(Matrix3::from_fn(|i, j| m[i][j]))
}

/// `â` with `â b = a × b`.
pub fn hat(a: [f64; 3]) -> Matrix3<f64> {
    Vector3::from(a).cross_matrix()
}

/// `a b`.
pub fn mul(a: &Rotation, b: &Rotation) -> Rotation {
    a * b
}

/// `aᵀ` (the inverse).
pub fn transpose(a: &Rotation) -> Rotation {
    a.transpose()
}

/// `a x`.
pub fn apply(a: &Rotation, x: [f64; 3]) -> [f64; 3] {
    (a * Vector3::from(x)).into()
}

/// `a × b`.
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    Vector3::from(a).cross(&Vector3::from(b)).into()
}

/// `a · b`.
pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    Vector3::from(a).dot(&Vector3::from(b))
}

/// Largest entry of `|a − b|`.
pub fn distance(a: &Rotation, b: &Rotation) -> f64 {
    (a.matrix() - b.matrix()).amax()
}

/// The rotation by `angle` about the unit `axis`: `e^{θ ω̂}` (Rodrigues), by nalgebra.
pub fn rodrigues(axis: [f64; 3], angle: f64) -> Rotation {
    let axis = Unit::new_unchecked(Vector3::from(axis));
    Rotation3::from_axis_angle(&axis, angle)
}

/// The Cayley map `cay(q) = I + 2 (q̂ + q̂²) / (1 + q·q)`: the rotation by `2 atan‖q‖` about
/// `q/‖q‖` (nalgebra has no Cayley chart).
pub fn cayley(q: [f64; 3]) -> Rotation {
    let v = Vector3::from(q);
    let w = v.cross_matrix();
    Rotation3::from_matrix_unchecked(Matrix3::identity() + (w + w * w) * (2.0 / (1.0 + v.dot(&v))))
}

/// The inverse Cayley map `q = vee(R − Rᵀ) / (1 + tr R)`; `None` for a half turn.
pub fn cayley_inv(r: &Rotation) -> Option<[f64; 3]> {
    let d = 1.0 + r[(0, 0)] + r[(1, 1)] + r[(2, 2)];
    if d.abs() < 1e-9 {
        return None;
    }
    Some([
        (r[(2, 1)] - r[(1, 2)]) / d,
        (r[(0, 2)] - r[(2, 0)]) / d,
        (r[(1, 0)] - r[(0, 1)]) / d,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_chart_fields_are_spatial_angular_velocities() {
        // q̇ = ½(ω + ω × q + (q·ω) q) integrated by RK4 matches Ṙ = ω̂ R (spatial)
        let f = |q: [f64; 3], w: [f64; 3]| {
            let c = cross(w, q);
            let d = dot(q, w);
            [0, 1, 2].map(|i| 0.5 * (w[i] + c[i] + d * q[i]))
        };
        let q0 = [0.3, -0.2, 0.5];
        let w = [0.2, 0.7, -0.4];
        let t = 0.8;
        let steps = 2000;
        let h = t / steps as f64;
        let mut q = q0;
        for _ in 0..steps {
            let add = |a: [f64; 3], b: [f64; 3], s: f64| [0, 1, 2].map(|i| a[i] + s * b[i]);
            let k1 = f(q, w);
            let k2 = f(add(q, k1, h / 2.0), w);
            let k3 = f(add(q, k2, h / 2.0), w);
            let k4 = f(add(q, k3, h), w);
            q = [0, 1, 2].map(|i| q[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        }
        let n = dot(w, w).sqrt();
        let expected = mul(&rodrigues(w.map(|v| v / n), n * t), &cayley(q0));
        assert!(distance(&cayley(q), &expected) < 1e-12);
        // and not the body-frame one (which is ½(ω + q × ω + (q·ω) q))
        let body = mul(&cayley(q0), &rodrigues(w.map(|v| v / n), n * t));
        assert!(distance(&cayley(q), &body) > 1e-3);
    }

    #[test]
    fn cayley_round_trip() {
        let r = rodrigues([1.0 / 3f64.sqrt(); 3], 2.0);
        let q = cayley_inv(&r).unwrap();
        assert!(distance(&cayley(q), &r) < 1e-14);
        assert!(cayley_inv(&rodrigues([1.0, 0.0, 0.0], std::f64::consts::PI)).is_none());
    }
}
