//! The object's weight: `[object] mass` (kilograms, or the spec's mass unit) and `gravity`
//! (the gravitational acceleration in the hand's frame — the frame the fingers' bases and
//! the task are written in — so it also says how the hand is posed in the world: palm up
//! is `[0, 0, -9.81]`, palm sideways `[-9.81, 0, 0]`).
//!
//! The load the fingers carry at a sample is `load + m (g − a)`: the constant external force
//! of `[object] load`, the weight, and the object's inertia under the time law (`a` the
//! acceleration of its centre; [`Weight::load_at`]). Rotational inertia is not modelled.

use super::{err, RawObject};
use lie_core::system::SpecError;

/// Standard gravity (m/s²), the default magnitude when `[object] mass` is given alone.
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// The object's mass and the gravity it is under.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Weight {
    /// Mass `m` (> 0).
    pub mass: f64,
    /// Gravitational acceleration `g` in the hand's frame.
    pub gravity: [f64; 3],
}

impl Weight {
    /// `m g`.
    pub fn force(&self) -> [f64; 3] {
        self.gravity.map(|g| self.mass * g)
    }

    /// The load of weight and inertia, `m (g − a)`, for the object's centre accelerating at
    /// `a`.
    pub fn load_at(&self, a: [f64; 3]) -> [f64; 3] {
        [0, 1, 2].map(|k| self.mass * (self.gravity[k] - a[k]))
    }
}

/// `[object] mass` and `gravity`: gravity needs a mass; a mass alone falls along −z at
/// [`STANDARD_GRAVITY`].
pub(super) fn weight(object: &RawObject, file: &str) -> Result<Option<Weight>, SpecError> {
    let Some(mass) = object.mass else {
        return match object.gravity {
            Some(_) => Err(err(
                file,
                "object gravity",
                "needs `mass` as well (the weight is mass × gravity); without a mass give the force as `load`",
            )),
            None => Ok(None),
        };
    };
    if !(mass.is_finite() && mass > 0.0) {
        return Err(err(
            file,
            "object mass",
            format!("must be a positive finite number, got {mass}"),
        ));
    }
    let gravity = object.gravity.unwrap_or([0.0, 0.0, -STANDARD_GRAVITY]);
    if gravity.iter().any(|g| !g.is_finite()) {
        return Err(err(file, "object gravity", "must be three finite numbers"));
    }
    Ok(Some(Weight { mass, gravity }))
}

impl super::Hand {
    /// The load when the object is at rest: `[object] load` plus its weight `m g`.
    pub fn static_load(&self) -> [f64; 3] {
        match self.weight {
            None => self.load,
            Some(w) => {
                let f = w.force();
                [0, 1, 2].map(|k| self.load[k] + f[k])
            }
        }
    }
}
