//! The `[[finger]]` tables: each finger's chain found by name, its base, ray, guess and
//! fingertip radius.

use super::{checks, err, Finger, Kinematics, RawFinger, MAX_FINGERS};
use lie_core::system::SpecError;

/// Every `[[finger]]`, its kinematics found by name, its ray normalised.
pub(super) fn fingers_of(
    raw: &[RawFinger],
    kinematics: &[Kinematics],
    radius: f64,
    file: &str,
) -> Result<Vec<Finger>, SpecError> {
    if raw.len() < 2 {
        return Err(err(file, "finger", "a hand needs at least two fingers"));
    }
    if raw.len() > MAX_FINGERS {
        return Err(err(
            file,
            "finger",
            format!(
                "{} fingers is over the limit of {MAX_FINGERS}: every lifted finger is a stratum whose grasp is checked along the motion, so the plan's cost grows with the fingers (the egg: 4 fingers 0.05 s, 6 fingers 2 s); plan with the fingers that gait",
                raw.len()
            ),
        ));
    }
    let mut fingers: Vec<Finger> = Vec::new();
    for f in raw {
        let loc = format!("finger `{}`", f.name);
        if fingers.iter().any(|g| g.name == f.name) {
            return Err(err(file, &loc, "duplicate finger name"));
        }
        let kin_name = f.kinematics_name(file)?;
        let index = kinematics
            .iter()
            .position(|k| k.name == kin_name)
            .ok_or_else(|| {
                let known: Vec<&str> = kinematics.iter().map(|k| k.name.as_str()).collect();
                let known = known.join(", ");
                err(
                    file,
                    &loc,
                    format!("unknown kinematics `{kin_name}`; known: {known}"),
                )
            })?;
        let rn = checks::finger_numbers(f, file, &loc)?;
        let joints = kinematics[index].joints.len();
        if let Some(g) = f.guess.as_ref().filter(|g| g.len() != joints) {
            return Err(err(
                file,
                &loc,
                format!(
                    "guess has {} joint values, kinematics `{kin_name}` has {joints} joints",
                    g.len()
                ),
            ));
        }
        let radius = f.radius.unwrap_or(radius);
        if !(radius >= 0.0 && radius.is_finite()) {
            return Err(err(
                file,
                format!("{loc} radius"),
                "must be zero or positive",
            ));
        }
        fingers.push(Finger {
            radius,
            name: f.name.clone(),
            kinematics: index,
            base: f.base.unwrap_or([0.0; 3]),
            rpy: f.base_rpy(),
            ray: f.ray.map(|v| v / rn),
            guess: f.guess.clone(),
            tip_fit: f.tip_fit.clone(),
        });
    }
    Ok(fingers)
}
