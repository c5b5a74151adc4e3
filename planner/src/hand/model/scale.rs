//! The hand's lengths and forces against the object's size: what the planner's tolerances
//! can resolve (issue 23: a lift of 1e-9 once counted as contact and certified a false grasp).

use super::{HandError, HandModel};

/// The least lift, relative to the object's size: a thousand times the contact tolerance, so
/// that a lifted finger is never taken for one in contact.
pub const MIN_LIFT: f64 = 1e-6;

impl HandModel {
    /// Refuse lengths and forces of the spec that the planner cannot resolve at the object's
    /// size: a lift below [`MIN_LIFT`] of it (a lifted finger would count as touching), a
    /// fingertip radius above ten times it, a commanded penetration `squeeze / stiffness`
    /// beyond it (the tip targets would be meaningless, `inf` at `stiffness = 5e-324`).
    pub fn check_scale(&self) -> Result<(), HandError> {
        let h = &self.hand;
        let size = self.size();
        if !(size.is_finite() && size > 0.0) {
            return Err(HandError::Scale {
                key: "object surface",
                value: size,
                reason: "the surface's sample points have no finite, nonzero extent".into(),
            });
        }
        if h.lift < MIN_LIFT * size {
            return Err(HandError::Scale {
                key: "contact lift",
                value: h.lift,
                reason: format!("below {MIN_LIFT:e} of the object's size {size:.4e}: a lifted finger could not be told from one in contact (contact tolerance {:.1e}); lift by at least {:.1e}", self.contact_tol(), MIN_LIFT * size),
            });
        }
        if let Some(f) = h.fingers.iter().find(|f| f.radius > 10.0 * size) {
            return Err(HandError::Scale {
                key: "contact radius",
                value: f.radius,
                reason: format!(
                    "finger `{}`'s fingertip: more than ten times the object's size {size:.4e}",
                    f.name
                ),
            });
        }
        let depth = h.squeeze / h.stiffness;
        if depth.is_nan() || depth > size {
            return Err(HandError::Scale {
                key: "contact stiffness",
                value: h.stiffness,
                reason: format!("the commanded penetration squeeze / stiffness = {depth:.3e} is more than the object's size {size:.4e}; raise the stiffness or lower the squeeze"),
            });
        }
        Ok(())
    }
}
