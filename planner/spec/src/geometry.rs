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
    chains: Vec<(Tape, Tape)>,
}

impl TapeGeometry {
    /// Compile the surface, every chain's points and its fingertip Jacobian.
    pub fn new(spec: &HandSpec) -> TapeGeometry {
        let ids: Vec<Id> = spec.surface.iter().flatten().copied().collect();
        let surface = Tape::compile(&spec.surface_pool, &ids);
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
        TapeGeometry { surface, chains }
    }
}

impl HandGeometry for TapeGeometry {
    fn surface(&self, u: f64, v: f64, p: &[f64], out: &mut [f64; 9]) {
        self.surface.eval(&[u, v], p, out);
    }
    fn chain_points(&self, k: usize, theta: &[f64], p: &[f64], out: &mut [f64]) {
        self.chains[k].0.eval(theta, p, out);
    }
    fn tip_jacobian(&self, k: usize, theta: &[f64], p: &[f64], out: &mut [f64]) {
        self.chains[k].1.eval(theta, p, out);
    }
}
