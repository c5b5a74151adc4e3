//! A whole hand from one URDF (`[hand] urdf, palm, pose`): every finger's chain is the URDF's
//! path from the palm link to its `tip_link`, after the palm's pose relative to the object (a
//! fixed joint of `xyz` and `rpy`), with the contact point in the tip link and the fingertip
//! radius read from the tip link's collision sphere where the spec does not give them. Fingers
//! that share the palm (they all do) need no transforms written by hand.
//!
//! The expansion happens before the rest of the spec is read: each such finger becomes a
//! `[[kinematics]]` entry of its own name (`urdf = { file, base = palm, tip = tip_link }`,
//! `tip = contact`), so the chain, its limits, mimic joints and checks are those of any URDF
//! chain.

use super::chain_spec::RawUrdf;
use super::{err, RawFinger, RawHand, RawKinematics};
use crate::chain::{rpy_matrix, urdf_link_collisions};
use crate::collision::Shape;
use lie_core::system::SpecError;
use serde::Deserialize;

/// `pose = { xyz, rpy }`: the palm link's frame relative to the object at rest.
#[derive(Deserialize, Clone, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPose {
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
}

/// `[hand]`: the hand's URDF, its palm link and the palm's pose relative to the object.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawWholeHand {
    urdf: String,
    palm: String,
    #[serde(default)]
    pose: Option<RawPose>,
}

/// What a whole-hand URDF gives besides the fingers' chains.
#[derive(Default)]
pub(super) struct Expanded {
    /// The palm link's collision shapes, placed at the hand's pose (world frame).
    pub palm: Vec<Shape>,
}

/// Expand the fingers that name a `tip_link` into chains of `[hand]`'s URDF, each fingertip's
/// radius from its tip link's sphere (unless the finger gives one), and the palm's shapes.
/// Errors name the finger and the key.
pub(super) fn expand(raw: &mut RawHand, file: &str) -> Result<Expanded, SpecError> {
    let Some(hand) = raw.hand.take() else {
        if let Some(f) = raw.finger.iter().find(|f| f.tip_link.is_some()) {
            return Err(err(
                file,
                format!("finger `{}` tip_link", f.name),
                "needs a `[hand]` table (urdf, palm, pose) to read the link from",
            ));
        }
        return Ok(Expanded::default());
    };
    let path = std::path::Path::new(file)
        .parent()
        .map_or_else(|| hand.urdf.clone().into(), |d| d.join(&hand.urdf));
    let text =
        lie_core::input::read_text(&path, super::chain_spec::MAX_URDF_BYTES).map_err(|e| {
            err(
                file,
                "hand urdf",
                format!("cannot read {}: {e}", path.display()),
            )
        })?;
    for f in raw.finger.iter_mut() {
        let Some(tip_link) = f.tip_link.clone() else {
            return Err(err(
                file,
                format!("finger `{}`", f.name),
                "a hand with `[hand] urdf` gives every finger's `tip_link`",
            ));
        };
        let loc = format!("finger `{}`", f.name);
        if f.kinematics.is_some() || f.base.is_some() || f.yaw.is_some() || f.rpy.is_some() {
            return Err(err(
                file,
                &loc,
                "with `tip_link`, the chain and its base come from `[hand]`: leave out `kinematics`, `base`, `yaw` and `rpy`",
            ));
        }
        let collisions = urdf_link_collisions(&text, &tip_link)
            .map_err(|e| err(file, format!("{loc} tip_link"), e))?;
        let spheres: Vec<([f64; 3], f64)> = collisions
            .iter()
            .filter_map(|c| match c.geometry {
                crate::collision::UrdfGeometry::Sphere { radius } => Some((c.xyz, radius)),
                _ => None,
            })
            .collect();
        let contact = match (f.contact, spheres.first()) {
            (Some(c), _) => c,
            (None, Some((c, r))) => {
                f.radius.get_or_insert(*r);
                *c
            }
            (None, None) => {
                let fit = fitted_tip(&collisions, &path, &tip_link, &loc, file)?;
                f.radius.get_or_insert(fit.radius);
                let centre = fit.centre;
                f.tip_fit = Some(fit);
                centre
            }
        };
        raw.kinematics.push(RawKinematics::from_urdf(
            f.name.clone(),
            RawUrdf::new(hand.urdf.clone(), hand.palm.clone(), tip_link),
            contact,
        ));
        // every finger's base is the palm, at the hand's pose
        let pose = hand.pose.clone().unwrap_or_default();
        if pose.xyz.iter().chain(&pose.rpy).any(|v| !v.is_finite()) {
            return Err(err(file, "hand pose", "xyz and rpy must be finite numbers"));
        }
        (f.kinematics, f.base, f.rpy) = (Some(f.name.clone()), Some(pose.xyz), Some(pose.rpy));
    }
    Ok(Expanded {
        palm: palm_shapes(&text, &hand, &path, file)?,
    })
}

/// The fingertip sphere fitted to tip link `tip_link`'s collision shapes (it has no sphere
/// and the finger gives no `contact`; [`crate::tip_sphere`]), or an error naming the finger.
fn fitted_tip(
    collisions: &[crate::chain::UrdfCollision],
    urdf: &std::path::Path,
    tip_link: &str,
    loc: &str,
    file: &str,
) -> Result<crate::tip_sphere::TipFit, SpecError> {
    let dir = urdf.parent().unwrap_or(std::path::Path::new("."));
    let shapes = collisions
        .iter()
        .map(|c| Shape::from_urdf(c, dir))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| err(file, format!("{loc} tip_link"), e))?;
    crate::tip_sphere::fit_tip_sphere(&shapes).map_err(|e| {
        err(
            file,
            format!("{loc} tip_link"),
            format!("link `{tip_link}` has no collision sphere, and no fingertip sphere fits it: {e} (the contact point in the link's frame, e.g. `contact = [x, y, z]`)"),
        )
    })
}

/// The palm link's collision shapes at the hand's pose.
fn palm_shapes(
    text: &str,
    hand: &RawWholeHand,
    urdf: &std::path::Path,
    file: &str,
) -> Result<Vec<Shape>, SpecError> {
    let loc = format!("hand palm `{}`", hand.palm);
    let dir = urdf.parent().unwrap_or(std::path::Path::new("."));
    let pose = hand.pose.clone().unwrap_or_default();
    let (r, t) = (rpy_matrix(pose.rpy), pose.xyz);
    urdf_link_collisions(text, &hand.palm)
        .map_err(|e| err(file, &loc, e))?
        .iter()
        .map(|c| {
            let s = Shape::from_urdf(c, dir).map_err(|e| err(file, &loc, e))?;
            Ok(s.placed(&r, t))
        })
        .collect()
}

impl RawFinger {
    /// The base rotation's roll, pitch, yaw: `rpy`, or `yaw` alone, or none.
    pub(super) fn base_rpy(&self) -> [f64; 3] {
        self.rpy.unwrap_or([0.0, 0.0, self.yaw.unwrap_or(0.0)])
    }

    /// The finger's kinematics name, or the error of a finger that names none.
    pub(super) fn kinematics_name(&self, file: &str) -> Result<&str, SpecError> {
        self.kinematics.as_deref().ok_or_else(|| {
            err(
                file,
                format!("finger `{}`", self.name),
                "needs `kinematics` (a `[[kinematics]]` name), or `tip_link` with a `[hand]` URDF",
            )
        })
    }
}
