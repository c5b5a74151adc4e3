//! The object's surface `c(u, v)` as one type: chart, outward normal, contact frame, the one
//! (u, v) grid and the ray contact the nominal grasp starts from (seed §5: fingers touch the
//! object where the rays from its centre meet it).
//!
//! A [`Surface`] evaluates the chart through a [`HandGeometry`] (run-time tapes or generated
//! code) and orients it once: `c_u × c_v` is flipped where it points into the object, judged
//! by [`outward_sign`] over the grid (the one outward test, used by the symbolic hand system
//! too). A new kind of object (a superquadric, a smoothed polyhedron, a mesh) is a new chart:
//! everything else reads it through this type.
//!
//! ```
//! use strata_spec::{HandSpec, Surface, TapeGeometry};
//! use std::sync::{Arc, OnceLock};
//! let spec = HandSpec::from_file("../../examples/specs/egg_hand.toml".as_ref()).unwrap();
//! let surface = Surface::new(Arc::new(TapeGeometry::new(&spec)), &spec.hand);
//! let (c, n) = surface.point_normal(0.3, 0.2);
//! // the outward normal of an egg points away from its centre
//! assert!(c.coords.dot(&n) > 0.0);
//! ```

use crate::geometry::HandGeometry;
use crate::hand_spec::Hand;
use crate::uv_grid::{uv_grid, Rows};
use nalgebra::{Matrix3, Point3, Rotation3, Unit, Vector3};
use std::sync::{Arc, OnceLock};

/// The object's surface: its chart, evaluated and oriented outward.
#[derive(Clone)]
pub struct Surface {
    geometry: Arc<dyn HandGeometry>,
    params: Vec<f64>,
    u_range: [f64; 2],
    orient: f64,
    size: f64,
    samples: OnceLock<Samples>,
}

/// Surface points `(u, v, c(u, v))` over the chart (24 × 48), and the largest distance of one
/// from the object's origin: made once, on first use.
type Samples = (Vec<(f64, f64, Point3<f64>)>, f64);

impl std::fmt::Debug for Surface {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Surface")
            .field("u_range", &self.u_range)
            .field("size", &self.size)
            .finish_non_exhaustive()
    }
}

/// +1 when the raw normals `c_u × c_v` of `samples` (point, raw normal) point, on balance,
/// away from the samples' centroid, −1 otherwise; and the samples' size (their largest
/// distance from that centroid).
pub fn outward_sign(samples: &[(Point3<f64>, Vector3<f64>)]) -> (f64, f64) {
    let n = samples.len().max(1) as f64;
    let centroid = samples
        .iter()
        .fold(Vector3::zeros(), |s, (c, _)| s + c.coords)
        / n;
    let score: f64 = samples
        .iter()
        .map(|(c, nrm)| nrm.dot(&(c.coords - centroid)))
        .sum();
    let size = samples
        .iter()
        .map(|(c, _)| {
            let d = c.coords - centroid;
            d[0].hypot(d[1]).hypot(d[2])
        })
        .fold(0.0, f64::max);
    (if score >= 0.0 { 1.0 } else { -1.0 }, size)
}

impl Surface {
    /// The surface of `hand`'s object, evaluated by `geometry` at the hand's parameter values.
    pub fn new(geometry: Arc<dyn HandGeometry>, hand: &Hand) -> Surface {
        let mut s = Surface {
            geometry,
            params: hand.params.iter().map(|p| p.1).collect(),
            u_range: hand.u_range,
            orient: 1.0,
            size: 1.0,
            samples: OnceLock::new(),
        };
        let samples: Vec<_> = s
            .grid(9, 12, Rows::Centres)
            .map(|(u, v)| {
                let (c, cu, cv) = s.chart(u, v);
                (c, cu.cross(&cv))
            })
            .collect();
        (s.orient, s.size) = outward_sign(&samples);
        s
    }

    /// The hand's parameter values, in spec order (what the geometry is evaluated at).
    pub fn params(&self) -> &[f64] {
        &self.params
    }

    /// The range of `u` (`v` is periodic over `[−π, π)`).
    pub fn u_range(&self) -> [f64; 2] {
        self.u_range
    }

    /// The object's size: the largest distance of a sample of surface points from their
    /// centroid (what every tolerance of a hand is relative to).
    pub fn size(&self) -> f64 {
        self.size
    }

    /// `c(u, v)`, `c_u`, `c_v` (object frame).
    pub fn chart(&self, u: f64, v: f64) -> (Point3<f64>, Vector3<f64>, Vector3<f64>) {
        let mut o = [0.0; 9];
        self.geometry.surface(u, v, &self.params, &mut o);
        (
            Point3::new(o[0], o[1], o[2]),
            Vector3::new(o[3], o[4], o[5]),
            Vector3::new(o[6], o[7], o[8]),
        )
    }

    /// The largest principal curvature `max |κ|` of the surface at `(u, v)`: the eigenvalues
    /// of the shape operator `I⁻¹ II`, with the second fundamental form `II = −(n_a · c_b)` from
    /// central differences of the unit normal (step `1e-5` in `u` and `v`). A sphere of radius
    /// `a` has `1/a` everywhere; a rounded cube's faces have about 0, its edges much more.
    pub fn curvature(&self, u: f64, v: f64) -> f64 {
        let h = 1e-5;
        let (_, cu, cv) = self.chart(u, v);
        let dn = |du: f64, dv: f64| {
            let a = self.point_normal(u + du, v + dv).1.into_inner();
            let b = self.point_normal(u - du, v - dv).1.into_inner();
            (a - b) / (2.0 * h)
        };
        let (nu, nv) = (dn(h, 0.0), dn(0.0, h));
        let (e, f, g) = (cu.dot(&cu), cu.dot(&cv), cv.dot(&cv));
        let (l, m, n) = (
            -nu.dot(&cu),
            -0.5 * (nu.dot(&cv) + nv.dot(&cu)),
            -nv.dot(&cv),
        );
        let det = e * g - f * f;
        let k = (l * n - m * m) / det;
        let mean = (e * n - 2.0 * f * m + g * l) / (2.0 * det);
        let d = (mean * mean - k).max(0.0).sqrt();
        (mean + d).abs().max((mean - d).abs())
    }

    /// `c(u, v)` alone (object frame; the same bits as [`Surface::chart`]'s point).
    pub fn point(&self, u: f64, v: f64) -> Point3<f64> {
        let mut o = [0.0; 3];
        self.geometry.surface_point(u, v, &self.params, &mut o);
        Point3::new(o[0], o[1], o[2])
    }

    /// `c(u, v)` and the outward unit normal `n = ±(c_u × c_v)/‖c_u × c_v‖`.
    pub fn point_normal(&self, u: f64, v: f64) -> (Point3<f64>, Unit<Vector3<f64>>) {
        let (c, cu, cv) = self.chart(u, v);
        let n = cu.cross(&cv);
        let l = n.norm() * self.orient;
        (c, Unit::new_unchecked(n / l))
    }

    /// The contact frame at `(u, v)`: the point and the rotation with columns
    /// `(c_u/‖c_u‖, n × c_u/‖c_u‖, n)`.
    pub fn frame(&self, u: f64, v: f64) -> (Point3<f64>, Rotation3<f64>) {
        let (c, cu, _) = self.chart(u, v);
        let (_, n) = self.point_normal(u, v);
        let t1 = cu / cu.norm();
        let t2 = n.cross(&t1);
        let m = Matrix3::from_columns(&[t1, t2, n.into_inner()]);
        (c, Rotation3::from_matrix_unchecked(m))
    }

    /// The (u, v) grid of `nu` rows over the `u` range and `nv` columns over `[−π, π)` — the one
    /// grid every surface sample uses.
    pub fn grid(&self, nu: usize, nv: usize, rows: Rows) -> impl Iterator<Item = (f64, f64)> {
        uv_grid(self.u_range, nu, nv, rows)
    }

    /// Points `(u, v, c(u, v))` of a 24 × 48 grid over the chart (made once).
    pub fn samples(&self) -> &[(f64, f64, Point3<f64>)] {
        &self.samples_and_radius().0
    }

    /// The largest distance of a [`Surface::samples`] point from the object's origin.
    pub fn bounding_radius(&self) -> f64 {
        self.samples_and_radius().1
    }

    fn samples_and_radius(&self) -> &Samples {
        self.samples.get_or_init(|| {
            let g: Vec<_> = self
                .grid(24, 48, Rows::Centres)
                .map(|(u, v)| (u, v, self.point(u, v)))
                .collect();
            let radius = g.iter().map(|p| p.2.coords.norm()).fold(0.0, f64::max);
            (g, radius)
        })
    }

    /// The signed distance of `p` (object frame) to the surface, negative inside: `±‖p − c‖`
    /// at the nearest surface point `c(u*, v*)`, found from the nearest [`Surface::samples`]
    /// point by Gauss–Newton on `‖c(u, v) − p‖²` (each step halved until it brings the surface
    /// point nearer), with the sign of `(p − c) · n`. The chart's `u` range bounds the search:
    /// polar caps outside it are not reached.
    pub fn signed_distance(&self, p: &Point3<f64>) -> f64 {
        let (mut best, mut u, mut v) = (f64::INFINITY, 0.0, 0.0);
        for &(gu, gv, c) in self.samples() {
            let d = (p - c).norm_squared();
            if d < best {
                (best, u, v) = (d, gu, gv);
            }
        }
        for _ in 0..12 {
            match self.nearer(p, (u, v), best) {
                Some((d, uv)) => (best, (u, v)) = (d, uv),
                None => break,
            }
        }
        let (c, n) = self.point_normal(u, v);
        let e = p - c;
        e.norm().copysign(e.dot(&n))
    }

    /// One Gauss–Newton step of [`Surface::signed_distance`] from `(u, v)`, halved until it
    /// brings the surface point nearer than `best` (a squared distance): the new squared
    /// distance and point, or `None` when no step does.
    fn nearer(&self, p: &Point3<f64>, (u, v): (f64, f64), best: f64) -> Option<(f64, (f64, f64))> {
        let [u0, u1] = self.u_range;
        let (c, cu, cv) = self.chart(u, v);
        let e = p - c;
        let (a, b, d) = (cu.dot(&cu), cu.dot(&cv), cv.dot(&cv));
        let (g1, g2) = (cu.dot(&e), cv.dot(&e));
        let det = a * d - b * b;
        if det.abs() < 1e-300 {
            return None;
        }
        let (du, dv) = ((d * g1 - b * g2) / det, (a * g2 - b * g1) / det);
        let mut step = 1.0;
        while step >= 1e-3 {
            let (nu, nv) = ((u + step * du).clamp(u0, u1), v + step * dv);
            let d = (p - self.point(nu, nv)).norm_squared();
            if d < best {
                return Some((d, (nu, nv)));
            }
            step *= 0.5;
        }
        None
    }

    /// Where the ray from the object's centre along `ray` (object frame) meets the surface:
    /// damped Newton from `guess`, and when that fails (a large step between calls), from a
    /// coarse search, with `v` then shifted by whole turns to the one nearest the guess where
    /// the surface is periodic in `v`. Errors say why Newton failed.
    pub fn ray_contact(
        &self,
        ray: &Vector3<f64>,
        guess: Option<[f64; 2]>,
    ) -> Result<[f64; 2], String> {
        if let Some(Ok(uv)) = guess.map(|g| self.ray_newton(ray, g)) {
            return Ok(uv);
        }
        let mut uv = self.ray_newton(ray, self.ray_start(ray))?;
        if let Some(g) = guess {
            let turn = 2.0 * std::f64::consts::PI;
            let shifted = uv[1] + turn * ((g[1] - uv[1]) / turn).round();
            let (a, _) = self.point_normal(uv[0], uv[1]);
            let (b, _) = self.point_normal(uv[0], shifted);
            if (a - b).iter().all(|d| d.abs() < 1e-12 * self.size) {
                uv[1] = shifted;
            }
        }
        Ok(uv)
    }

    /// The point of a coarse grid best aligned with `ray`.
    fn ray_start(&self, ray: &Vector3<f64>) -> [f64; 2] {
        let mut best = (f64::NEG_INFINITY, [0.0, 0.0]);
        for (u, v) in self.grid(25, 48, Rows::Centres) {
            let (c, _) = self.point_normal(u, v);
            let s = c.coords.dot(ray) / c.coords.norm();
            if s > best.0 {
                best = (s, [u, v]);
            }
        }
        best.1
    }

    /// Damped Newton on `c(u, v) = s · ray` from `uv`; the contact, or why it failed.
    fn ray_newton(&self, ray: &Vector3<f64>, mut uv: [f64; 2]) -> Result<[f64; 2], String> {
        let [u0, u1] = self.u_range;
        let mut s = self.chart(uv[0], uv[1]).0.coords.dot(ray);
        for _ in 0..60 {
            let (c, cu, cv) = self.chart(uv[0], uv[1]);
            let e = c.coords - s * ray;
            if e.norm() < 1e-14 {
                break;
            }
            let j = Matrix3::from_columns(&[cu, cv, -ray]);
            let Some(d) = j.lu().solve(&-e) else {
                return Err(format!("the surface chart is singular at (u, v) = {uv:?}"));
            };
            // damp long steps so Newton stays on the branch it started on
            let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
            let k = if len > 0.3 { 0.3 / len } else { 1.0 };
            uv[0] += k * d[0];
            uv[1] += k * d[1];
            s += k * d[2];
        }
        let e = (self.chart(uv[0], uv[1]).0.coords - s * ray).norm();
        if e > 1e-10 * self.size || s <= 0.0 || !(u0 < uv[0] && uv[0] < u1) {
            return Err(format!(
                "Newton ended at (u, v) = {uv:?}, s = {s:.3}, residual {e:.2e}"
            ));
        }
        Ok(uv)
    }

    /// The nominal grasp of `hand` (whose surface this is): object at rest at the origin with
    /// the identity orientation, every finger on its ray's contact (`h = 0`). Errors name the
    /// finger whose ray misses.
    pub fn nominal_state(&self, hand: &Hand) -> Result<Vec<f64>, (String, String)> {
        let mut x = vec![0.0; 6 + 3 * hand.fingers.len()];
        for (i, f) in hand.fingers.iter().enumerate() {
            let uv = self
                .ray_contact(&Vector3::from(f.ray), None)
                .map_err(|reason| (f.name.clone(), reason))?;
            let s = Hand::finger_state(i);
            x[s..s + 2].copy_from_slice(&uv);
        }
        Ok(x)
    }
}
