//! The `[contact]` table of a hand spec: contact model, friction and its safety factor, lift,
//! fingertip radius, squeeze and stiffness — checked, with defaults.

use super::{err, ContactModel};
use lie_core::system::SpecError;
use serde::Deserialize;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawContact {
    #[serde(default = "default_model")]
    model: String,
    mu: f64,
    #[serde(default)]
    torsion: Option<f64>,
    #[serde(default)]
    lift: Option<f64>,
    #[serde(default)]
    safety: Option<f64>,
    #[serde(default)]
    squeeze: Option<f64>,
    #[serde(default)]
    radius: Option<f64>,
    #[serde(default)]
    stiffness: Option<f64>,
}

/// The default friction safety factor: the planner keeps `μ* ≤ μ / 1.1` on every stratum.
pub const DEFAULT_SAFETY: f64 = 1.1;

/// Friction coefficients accepted: from 10⁻⁶ (less is no friction) to 100 (no material pair
/// comes near; past it μ / safety and μ* lose their meaning).
pub const MU_RANGE: [f64; 2] = [1e-6, 100.0];

/// The largest safety factor.
pub const MAX_SAFETY: f64 = 100.0;

/// The range of `squeeze` (force) and `stiffness` (force per length): twelve orders of
/// magnitude either way, so that their products and quotients with the hand's lengths stay
/// far inside f64 (the lengths are checked against the object's size when the plan starts).
pub const FORCE_RANGE: [f64; 2] = [1e-12, 1e12];

fn default_model() -> String {
    "point".into()
}

/// The contact settings, checked.
pub(super) struct Contact {
    pub model: ContactModel,
    pub mu: f64,
    pub safety: f64,
    pub squeeze: f64,
    pub stiffness: f64,
    pub radius: f64,
    pub lift: f64,
}

/// Check `[contact]` and fill in the defaults.
pub(super) fn contact(c: &RawContact, file: &str) -> Result<Contact, SpecError> {
    let model = match (c.model.as_str(), c.torsion) {
        ("point", None) => ContactModel::Point,
        ("point", Some(_)) => {
        return Err(err(
            file,
            "contact",
            "`torsion` belongs to model = \"soft\"",
        ))
        }
        ("soft", Some(t)) if t > 0.0 && t.is_finite() => ContactModel::Soft { torsion: t },
        ("soft", _) => {
        return Err(err(
            file,
            "contact",
            "model = \"soft\" needs torsion = a positive coefficient",
        ))
        }
        (m, _) => {
        return Err(err(
            file,
            "contact model",
            format!("unknown model `{m}`; use \"point\" (point contact with friction) or \"soft\" (soft finger)"),
        ))
        }
    };
    if !(MU_RANGE[0]..=MU_RANGE[1]).contains(&c.mu) {
        return Err(err(
            file,
            "contact mu",
            format!(
                "must be a friction coefficient in [{:e}, {}], got {:e}",
                MU_RANGE[0], MU_RANGE[1], c.mu
            ),
        ));
    }
    let lift = c.lift.unwrap_or(lie_core::stratified::DEFAULT_LIFT);
    if !(lift > 0.0 && lift.is_finite()) {
        return Err(err(file, "contact lift", "must be positive"));
    }
    let safety = c.safety.unwrap_or(DEFAULT_SAFETY);
    if !(1.0..=MAX_SAFETY).contains(&safety) {
        return Err(err(
            file,
            "contact safety",
            format!(
                "must be in [1, {MAX_SAFETY}] (the planner keeps μ* ≤ μ / safety), got {safety:e}"
            ),
        ));
    }
    let within = |v: Option<f64>, default: f64, key: &str| match v {
        Some(v) if !(FORCE_RANGE[0]..=FORCE_RANGE[1]).contains(&v) => Err(err(
            file,
            key,
            format!(
                "must be in [{:e}, {:e}], got {v:e}",
                FORCE_RANGE[0], FORCE_RANGE[1]
            ),
        )),
        v => Ok(v.unwrap_or(default)),
    };
    let squeeze = within(c.squeeze, 1.0, "contact squeeze")?;
    let stiffness = within(c.stiffness, 1000.0, "contact stiffness")?;
    let radius = c.radius.unwrap_or(0.0);
    if !(radius >= 0.0 && radius.is_finite()) {
        return Err(err(file, "contact radius", "must be zero or positive"));
    }
    Ok(Contact {
        model,
        mu: c.mu,
        safety,
        squeeze,
        stiffness,
        radius,
        lift,
    })
}
