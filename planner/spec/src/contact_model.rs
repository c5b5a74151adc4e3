//! The contact model: what wrench one fingertip contact transmits and inside which cone
//! (seed §5, eq. 17: a grasp is force closure at μ when internal forces exist strictly inside
//! every contact's cone). The grasp analysis (`planner::grasp`) sizes its contact maps and
//! validates its inputs by these; a new model (an elliptic or a patch contact) is a new
//! variant here with its size and cone.
//!
//! ```
//! use strata_spec::ContactModel;
//! let soft = ContactModel::Soft { torsion: 0.01 };
//! assert_eq!((ContactModel::Point.wrench_size(), soft.wrench_size()), (3, 4));
//! // 1 N pressing along the inward normal z, 0.3 N sideways, at μ = 0.5: margin 0.2 N
//! let m = ContactModel::Point.cone_margin(0.5, [0.0, 0.0, 1.0], [0.3, 0.0, 1.0], 0.0);
//! assert!((m - 0.2).abs() < 1e-15);
//! ```

/// The contact model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactModel {
    /// Point contact with Coulomb friction (wrench basis: the three force directions).
    Point,
    /// Soft finger: point contact plus a torsional moment about the normal,
    /// `|τ_n| ≤ torsion · f_n`.
    Soft {
        /// Torsional friction coefficient (a length).
        torsion: f64,
    },
}

impl ContactModel {
    /// The components of the wrench one contact transmits: the force (3), and for a soft
    /// finger the torsional moment about the normal (4).
    pub fn wrench_size(&self) -> usize {
        match self {
            ContactModel::Point => 3,
            ContactModel::Soft { .. } => 4,
        }
    }

    /// The soft finger's torsional coefficient γ (a length); `None` for a point contact.
    pub fn torsion(&self) -> Option<f64> {
        match *self {
            ContactModel::Point => None,
            ContactModel::Soft { torsion } => Some(torsion),
        }
    }

    /// The margin of a contact force inside this model's cone at friction coefficient `mu`:
    /// `μ f_n − ‖f_t‖` (point), `μ f_n − ‖(f_t, τ/γ)‖` (soft), where `n` is the unit inward
    /// normal, `f_n = f · n`, `f_t = f − f_n n` and `τ` the moment about `n`. Positive strictly
    /// inside the cone.
    pub fn cone_margin(&self, mu: f64, n: [f64; 3], f: [f64; 3], tau: f64) -> f64 {
        let fn_ = n[0] * f[0] + n[1] * f[1] + n[2] * f[2];
        let ft = [0, 1, 2].map(|k| f[k] - fn_ * n[k]);
        let extra = self.torsion().map_or(0.0, |g| tau / g);
        mu * fn_ - (ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2] + extra * extra).sqrt()
    }
}
