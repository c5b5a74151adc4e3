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
    if !(c.mu > 0.0 && c.mu.is_finite()) {
        return Err(err(file, "contact mu", "must be positive"));
    }
    let lift = c.lift.unwrap_or(lie_core::stratified::DEFAULT_LIFT);
    if !(lift > 0.0 && lift.is_finite()) {
        return Err(err(file, "contact lift", "must be positive"));
    }
    let safety = c.safety.unwrap_or(DEFAULT_SAFETY);
    if !(safety >= 1.0 && safety.is_finite()) {
        return Err(err(
            file,
            "contact safety",
            "must be at least 1 (the planner keeps μ* ≤ μ / safety)",
        ));
    }
    let positive = |v: Option<f64>, default: f64, key: &str| match v {
        Some(v) if !(v > 0.0 && v.is_finite()) => Err(err(file, key, "must be positive")),
        v => Ok(v.unwrap_or(default)),
    };
    let squeeze = positive(c.squeeze, 1.0, "contact squeeze")?;
    let stiffness = positive(c.stiffness, 1000.0, "contact stiffness")?;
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
