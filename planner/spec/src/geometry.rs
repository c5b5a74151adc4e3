//! The numeric evaluation of a hand's surface and chains: [`HandGeometry`], implemented by the
//! run-time tapes ([`TapeGeometry`], from a [`HandSpec`]) and by the code `lie-codegen`
//! generates for a hand, so the same `planner::hand::HandModel` plans with either.

use crate::hand_spec::HandSpec;
use lie_core::expr::Id;
use lie_core::tape::Tape;

/// What planning evaluates of a hand's geometry. Parameters `p` are the hand's, in spec order.
pub trait HandGeometry: Send + Sync {
    /// `c(u, v)`, `c_u`, `c_v` (object frame), nine numbers in that order.
    fn surface(&self, u: f64, v: f64, p: &[f64], out: &mut [f64; 9]);
    /// `c(u, v)` alone: the first three outputs of [`HandGeometry::surface`], which an
    /// implementation may compute without the tangents (the same operations, so the same
    /// bits); by default through [`HandGeometry::surface`].
    fn surface_point(&self, u: f64, v: f64, p: &[f64], out: &mut [f64; 3]) {
        let mut o = [0.0; 9];
        self.surface(u, v, p, &mut o);
        out.copy_from_slice(&o[..3]);
    }
    /// The points of chain `k` at joint angles `theta` (its base frame): every intermediate
    /// link point, base to tip, then the fingertip; three numbers each.
    fn chain_points(&self, k: usize, theta: &[f64], p: &[f64], out: &mut [f64]);
    /// The fingertip's Jacobian `∂tip/∂θ` of chain `k` (base frame), 3 × joints, column-major.
    fn tip_jacobian(&self, k: usize, theta: &[f64], p: &[f64], out: &mut [f64]);
}

/// [`HandGeometry`] by compiled tapes of the spec's expressions (the run-time path).
#[derive(Clone, Debug)]
pub struct TapeGeometry {
    surface: Tape,
    /// The surface point's nodes alone (what the distance searches evaluate most).
    point: Tape,
    chains: Vec<(Tape, Tape)>,
}

impl TapeGeometry {
    /// Compile the surface, every chain's points and its fingertip Jacobian.
    pub fn new(spec: &HandSpec) -> TapeGeometry {
        let ids: Vec<Id> = spec.surface.iter().flatten().copied().collect();
        let surface = Tape::compile(&spec.surface_pool, &ids);
        let point = Tape::compile(&spec.surface_pool, &spec.surface[0]);
        let chains = spec
            .chains
            .iter()
            .zip(&spec.hand.kinematics)
            .map(|(c, k)| {
                let (pool, points, jacobian) = c.points_and_jacobian(k.joints.len());
                (
                    Tape::compile(&pool, &points),
                    Tape::compile(&pool, &jacobian),
                )
            })
            .collect();
        TapeGeometry {
            surface,
            point,
            chains,
        }
    }
}

impl HandGeometry for TapeGeometry {
    fn surface(&self, u: f64, v: f64, p: &[f64], out: &mut [f64; 9]) {
        self.surface.eval(&[u, v], p, out);
    }
    fn surface_point(&self, u: f64, v: f64, p: &[f64], out: &mut [f64; 3]) {
        self.point.eval(&[u, v], p, out);
    }
    fn chain_points(&self, k: usize, theta: &[f64], p: &[f64], out: &mut [f64]) {
        self.chains[k].0.eval(theta, p, out);
    }
    fn tip_jacobian(&self, k: usize, theta: &[f64], p: &[f64], out: &mut [f64]) {
        self.chains[k].1.eval(theta, p, out);
    }
}
