//! The checks of a hand spec's names and numbers where they are read, each error naming its
//! key (issue 23: a NaN yaw once surfaced as "cannot reach", a joint named `1` as a frozen
//! finger).

use super::{err, RawFinger};
use lie_core::parse::is_expression_name;
use lie_core::system::SpecError;

/// Parameters: finite values, names that read as themselves inside an expression.
pub(super) fn parameters(params: &[(String, f64)], file: &str) -> Result<(), SpecError> {
    for (n, v) in params {
        if !v.is_finite() {
            return Err(err(file, format!("parameter `{n}`"), "value is not finite"));
        }
        if !is_expression_name(n) {
            return Err(err(
                file,
                format!("parameter `{n}`"),
                "not usable in expressions (letters, digits and _, not starting with a digit, not a keyword)",
            ));
        }
    }
    Ok(())
}

/// `[object] u`: finite, `low < high`.
pub(super) fn u_range([u0, u1]: [f64; 2], file: &str) -> Result<(), SpecError> {
    if u0.is_finite() && u1.is_finite() && u0 < u1 {
        return Ok(());
    }
    Err(err(
        file,
        "object u",
        format!("needs finite [low, high] with low < high, got [{u0}, {u1}]"),
    ))
}

/// Every `[[kinematics]]` has its own name (a second of one name was once silently ignored).
pub(super) fn unique_kinematics<'a>(
    names: impl Iterator<Item = &'a str>,
    file: &str,
) -> Result<(), SpecError> {
    let mut seen = std::collections::HashSet::new();
    for name in names {
        if !seen.insert(name) {
            return Err(err(
                file,
                format!("kinematics `{name}`"),
                "duplicate kinematics name (each [[kinematics]] needs its own)",
            ));
        }
    }
    Ok(())
}

/// A chain's joint names read as themselves inside its `tip` and `links` expressions.
pub(super) fn expression_joint_names(
    joints: &[String],
    file: &str,
    loc: &str,
) -> Result<(), SpecError> {
    match joints.iter().find(|j| !is_expression_name(j)) {
        Some(j) => Err(err(
            file,
            loc,
            format!("joint name `{j}` cannot be used in the chain's `tip` and `links` expressions (it reads as a number, keyword or operator there); rename it to letters, digits and _, or give the chain as joints (`chain = [...]` or `urdf = {{...}}`), where any name works"),
        )),
        None => Ok(()),
    }
}

/// Joint names are unique within a chain (any text otherwise: they never reach the expression
/// parser unless the chain is given as `tip` expressions over them).
pub(super) fn unique_joints(joints: &[String], file: &str, loc: &str) -> Result<(), SpecError> {
    if let Some((i, j)) = joints
        .iter()
        .enumerate()
        .find(|(i, j)| joints[..*i].contains(j))
    {
        return Err(err(
            file,
            loc,
            format!("joint `{j}` is named twice (joint {})", i + 1),
        ));
    }
    Ok(())
}

/// A finger's numbers — ray (nonzero, finite), base, yaw, guess (finite) — and the ray's
/// length, by which it is normalised.
pub(super) fn finger_numbers(f: &RawFinger, file: &str, loc: &str) -> Result<f64, SpecError> {
    let rn = f.ray.iter().map(|v| v * v).sum::<f64>().sqrt();
    if !(rn > 0.0 && rn.is_finite()) {
        return Err(err(
            file,
            format!("{loc} ray"),
            format!("must be a nonzero finite direction, got {:?}", f.ray),
        ));
    }
    match f.base {
        None if f.tip_link.is_none() => {
            return Err(err(file, loc, "needs `base` (the chain's base position)"))
        }
        Some(b) if b.iter().any(|v| !v.is_finite()) => {
            return Err(err(
                file,
                format!("{loc} base"),
                format!("must be three finite numbers, got {b:?}"),
            ))
        }
        _ => {}
    }
    if f.yaw.is_some() && f.rpy.is_some() {
        return Err(err(
            file,
            format!("{loc} yaw"),
            "give either `yaw` (a rotation about z) or `rpy`, not both",
        ));
    }
    if let Some(r) = f.rpy.filter(|r| r.iter().any(|v| !v.is_finite())) {
        return Err(err(
            file,
            format!("{loc} rpy"),
            format!("must be three finite angles (radians), got {r:?}"),
        ));
    }
    if let Some(y) = f.yaw.filter(|y| !y.is_finite()) {
        return Err(err(
            file,
            format!("{loc} yaw"),
            format!("must be a finite angle (radians), got {y}"),
        ));
    }
    if let Some(c) = f.contact.filter(|c| c.iter().any(|v| !v.is_finite())) {
        return Err(err(
            file,
            format!("{loc} contact"),
            format!("must be three finite numbers, got {c:?}"),
        ));
    }
    if let Some(g) = f
        .guess
        .as_ref()
        .filter(|g| g.iter().any(|v| !v.is_finite()))
    {
        return Err(err(
            file,
            format!("{loc} guess"),
            format!("joint values must be finite, got {g:?}"),
        ));
    }
    Ok(rn)
}

/// A chain's joint limits: one finite `[low, high]` with `low < high` per joint.
pub(super) fn limits(
    l: &[[f64; 2]],
    joints: &[String],
    file: &str,
    loc: &str,
) -> Result<(), SpecError> {
    if l.len() != joints.len() {
        return Err(err(
            file,
            format!("{loc} limits"),
            format!(
                "needs one [low, high] per joint ({}), got {}",
                joints.len(),
                l.len()
            ),
        ));
    }
    match l
        .iter()
        .enumerate()
        .find(|(_, b)| !(b[0].is_finite() && b[1].is_finite() && b[0] < b[1]))
    {
        Some((j, b)) => Err(err(
            file,
            format!("{loc} limits of `{}`", joints[j]),
            format!("needs finite low < high, got [{}, {}]", b[0], b[1]),
        )),
        None => Ok(()),
    }
}
