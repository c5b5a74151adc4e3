//! A `[[kinematics]]` entry given as joints (`chain = [...]`) or as a URDF file's chain
//! (`urdf = { file, base, tip }`), turned into the joint names, fingertip and link expressions
//! and limits every other entry has ([`crate::chain`]).

use super::{err, RawKinematics};
use crate::chain::{chain_nodes, urdf_chain, Joint, JointKind, Mimic};
use crate::collision::{LinkShape, Shape};
use crate::hand_spec::ChainExprs;
use crate::inertial::LinkInertial;
use lie_core::expr::Pool;
use lie_core::system::SpecError;
use serde::Deserialize;

/// A number or an expression (a parameter such as `l`).
#[derive(Deserialize, Clone)]
#[serde(untagged)]
pub(super) enum Scalar {
    Num(f64),
    Expr(String),
}

impl Scalar {
    fn text(&self) -> String {
        match self {
            Scalar::Num(v) => format!("{v:?}"),
            Scalar::Expr(s) => s.clone(),
        }
    }
}

/// One joint of `chain = [...]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawJoint {
    #[serde(rename = "type")]
    kind: String,
    #[serde(default)]
    origin: Option<[Scalar; 3]>,
    #[serde(default)]
    rpy: Option<[f64; 3]>,
    axis: Option<[f64; 3]>,
    #[serde(default)]
    mimic: Option<RawMimic>,
}

/// `mimic = { joint, multiplier, offset }` of a chain joint.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMimic {
    joint: String,
    #[serde(default)]
    multiplier: Option<f64>,
    #[serde(default)]
    offset: Option<f64>,
}

/// `urdf = { file, base, tip }`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawUrdf {
    file: String,
    base: String,
    tip: String,
}

impl RawUrdf {
    pub(super) fn new(file: String, base: String, tip: String) -> RawUrdf {
        RawUrdf { file, base, tip }
    }
}

impl super::RawKinematics {
    /// The entry of a finger of a whole-hand URDF: the chain from `urdf.base` (the palm) to
    /// `urdf.tip`, the fingertip at `contact` in the tip link.
    pub(super) fn from_urdf(name: String, urdf: RawUrdf, contact: [f64; 3]) -> Self {
        super::RawKinematics {
            name,
            joints: Vec::new(),
            tip: Some(contact.iter().map(|v| format!("{v:?}")).collect()),
            links: Vec::new(),
            limits: None,
            chain: None,
            urdf: Some(urdf),
        }
    }
}

/// The largest URDF file read (a robot description is kilobytes; this keeps a hostile path
/// such as `/dev/zero` from filling memory).
pub(super) const MAX_URDF_BYTES: u64 = 16 << 20;

fn read_bounded(path: &std::path::Path) -> std::io::Result<String> {
    lie_core::input::read_text(path, MAX_URDF_BYTES)
}

/// The refusal of a chain whose origin or tip text does not parse.
fn bad_entry(file: &str, loc: &str, why: String) -> SpecError {
    err(file, format!("{loc} chain"), why)
}

/// Joint names, tip and link expressions, limits of an entry.
pub(super) struct Resolved {
    pub joints: Vec<String>,
    pub tip: Vec<String>,
    pub links: Vec<Vec<String>>,
    pub limits: Option<Vec<[f64; 2]>>,
    /// The joints (origins evaluated) and the tip offset, for a chain.
    pub chain: Option<(Vec<Joint>, [f64; 3])>,
    /// The tip and link nodes, built directly for a chain (`None`: `tip` and `links` are
    /// expressions over the joints, parsed).
    pub exprs: Option<ChainExprs>,
    /// The links' collision shapes (a URDF chain's).
    pub shapes: Vec<LinkShape>,
    /// The links' inertials (a URDF chain's).
    pub inertials: Vec<LinkInertial>,
}

/// The joints with their origins, and the tip offset, evaluated with the spec's parameters.
fn numeric(
    joints: &[Joint],
    tip: &[String; 3],
    params: &[(String, f64)],
    loc: &str,
    file: &str,
) -> Result<(Vec<Joint>, [f64; 3]), SpecError> {
    let names: Vec<String> = params.iter().map(|p| p.0.clone()).collect();
    let values: Vec<f64> = params.iter().map(|p| p.1).collect();
    let mut pool = lie_core::expr::Pool::new();
    let mut eval = |s: &str, what: &str| -> Result<f64, SpecError> {
        let id = lie_core::parse::parse_expr(&mut pool, s, &[], &names)
            .map_err(|e| err(file, format!("{loc} {what}"), e.to_string()))?;
        Ok(pool.eval(id, &[], &values))
    };
    let mut out = Vec::with_capacity(joints.len());
    for (i, j) in joints.iter().enumerate() {
        let mut o = [0.0; 3];
        for (v, s) in o.iter_mut().zip(&j.origin) {
            *v = eval(s, &format!("chain, joint {} origin", i + 1))?;
        }
        out.push(Joint {
            origin: o.map(|v| format!("{v:?}")),
            ..j.clone()
        });
    }
    let mut t = [0.0; 3];
    for (v, s) in t.iter_mut().zip(tip) {
        *v = eval(s, "tip")?;
    }
    Ok((out, t))
}

fn joint(j: &RawJoint, loc: &str, file: &str, names: &[String]) -> Result<Joint, SpecError> {
    let kind = match j.kind.as_str() {
        "revolute" | "continuous" => JointKind::Revolute,
        "prismatic" => JointKind::Prismatic,
        "fixed" => JointKind::Fixed,
        other => {
            return Err(err(
                file,
                loc,
                format!(
                    "unknown joint type `{other}`; use revolute, continuous, prismatic or fixed"
                ),
            ))
        }
    };
    let axis = j.axis.unwrap_or([0.0; 3]);
    if kind != JointKind::Fixed
        && !(axis.iter().all(|v| v.is_finite()) && axis.iter().any(|v| *v != 0.0))
    {
        return Err(err(file, loc, "needs a nonzero finite `axis`"));
    }
    let rpy = j.rpy.unwrap_or([0.0; 3]);
    if rpy.iter().any(|v| !v.is_finite()) {
        return Err(err(file, loc, "`rpy` must be finite"));
    }
    let mimic = match &j.mimic {
        None => None,
        Some(_) if kind == JointKind::Fixed => {
            return Err(err(file, loc, "a fixed joint cannot mimic another"))
        }
        Some(m) => Some(Mimic {
            leader: names.iter().position(|n| *n == m.joint).ok_or_else(|| {
                err(
                    file,
                    format!("{loc} mimic"),
                    format!("`{}` is not one of `joints` {names:?}", m.joint),
                )
            })?,
            multiplier: finite(m.multiplier.unwrap_or(1.0), file, loc, "mimic multiplier")?,
            offset: finite(m.offset.unwrap_or(0.0), file, loc, "mimic offset")?,
        }),
    };
    Ok(Joint {
        mimic,
        kind,
        origin: j
            .origin
            .clone()
            .map_or(["0".into(), "0".into(), "0".into()], |o| {
                o.map(|s| s.text())
            }),
        rpy,
        axis,
    })
}

fn finite(v: f64, file: &str, loc: &str, what: &str) -> Result<f64, SpecError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(err(
            file,
            format!("{loc} {what}"),
            format!("must be finite, got {v}"),
        ))
    }
}

/// The chain's nodes in a fresh pool (state `k`: the `k`-th independent joint).
fn nodes(
    joints: &[Joint],
    off: &[String; 3],
    params: &[(String, f64)],
    loc: &str,
    file: &str,
) -> Result<ChainExprs, SpecError> {
    let names: Vec<String> = params.iter().map(|p| p.0.clone()).collect();
    let mut pool = Pool::new();
    let (tip, links) =
        chain_nodes(&mut pool, joints, off, &names).map_err(|e| bad_entry(file, loc, e))?;
    Ok(ChainExprs { pool, tip, links })
}

/// The entry `k` as joint names, expressions and limits (unchanged when it gives `tip` as
/// expressions over its joints).
pub(super) fn resolve(
    k: &RawKinematics,
    file: &str,
    params: &[(String, f64)],
) -> Result<Resolved, SpecError> {
    let loc = format!("kinematics `{}`", k.name);
    match (&k.chain, &k.urdf) {
        (None, None) => Ok(Resolved {
            joints: k.joints.clone(),
            tip: k.tip.clone().ok_or_else(|| {
                err(
                    file,
                    &loc,
                    "needs `tip` (expressions over its joints), `chain` or `urdf`",
                )
            })?,
            links: k.links.clone(),
            limits: k.limits.clone(),
            chain: None,
            exprs: None,
            shapes: Vec::new(),
            inertials: Vec::new(),
        }),
        (Some(_), Some(_)) => Err(err(file, &loc, "give either `chain` or `urdf`, not both")),
        (Some(chain), None) => resolve_chain(k, chain, file, params, &loc),
        (None, Some(u)) => resolve_urdf(k, u, file, params, &loc),
    }
}

/// The fingertip in the last link's frame (`tip` of a chain or URDF kinematics; the origin
/// when left out).
fn tip_offset(k: &RawKinematics, file: &str, loc: &str) -> Result<[String; 3], SpecError> {
    match &k.tip {
        None => Ok(["0".into(), "0".into(), "0".into()]),
        Some(t) => <[String; 3]>::try_from(t.clone()).map_err(|t| {
            err(
                file,
                format!("{loc} tip"),
                format!(
                    "needs 3 components (the fingertip in the last link's frame), got {}",
                    t.len()
                ),
            )
        }),
    }
}

/// A `chain = [...]` kinematics: its joints, whose moving, non-mimic ones must be `joints`.
fn resolve_chain(
    k: &RawKinematics,
    chain: &[RawJoint],
    file: &str,
    params: &[(String, f64)],
    loc: &str,
) -> Result<Resolved, SpecError> {
    let joints: Vec<Joint> = chain
        .iter()
        .enumerate()
        .map(|(i, j)| joint(j, &format!("{loc} chain, joint {}", i + 1), file, &k.joints))
        .collect::<Result<_, _>>()?;
    let moving = joints
        .iter()
        .filter(|j| j.kind != JointKind::Fixed && j.mimic.is_none())
        .count();
    if moving != k.joints.len() {
        return Err(err(
            file,
            loc,
            format!(
                "`joints` names {} joints, the chain has {moving} that move and mimic none",
                k.joints.len()
            ),
        ));
    }
    let off = tip_offset(k, file, loc)?;
    Ok(Resolved {
        joints: k.joints.clone(),
        tip: Vec::new(),
        links: Vec::new(),
        limits: k.limits.clone(),
        exprs: Some(nodes(&joints, &off, params, loc, file)?),
        chain: Some(numeric(&joints, &off, params, loc, file)?),
        shapes: Vec::new(),
        inertials: Vec::new(),
    })
}

/// A `urdf = { file, base, tip }` kinematics: the chain from `base` to `tip` in the URDF (a
/// relative path is relative to the spec's folder); its limits unless the spec gives them.
fn resolve_urdf(
    k: &RawKinematics,
    u: &RawUrdf,
    file: &str,
    params: &[(String, f64)],
    loc: &str,
) -> Result<Resolved, SpecError> {
    let path = std::path::Path::new(file)
        .parent()
        .map_or_else(|| u.file.clone().into(), |d| d.join(&u.file));
    let urdf_dir = path
        .parent()
        .unwrap_or(std::path::Path::new("."))
        .to_path_buf();
    let text = read_bounded(&path).map_err(|e| {
        err(
            file,
            format!("{loc} urdf"),
            format!("cannot read {}: {e}", path.display()),
        )
    })?;
    let c = urdf_chain(&text, &u.base, &u.tip)
        .map_err(|e| err(file, format!("{loc} urdf {}", u.file), e))?;
    if !k.joints.is_empty() && k.joints != c.names {
        return Err(err(
            file,
            loc,
            format!("`joints` {:?} differ from the URDF chain's {:?} (leave `joints` out to take the URDF's)", k.joints, c.names),
        ));
    }
    let off = tip_offset(k, file, loc)?;
    let exprs = Some(nodes(&c.joints, &off, params, loc, file)?);
    let chain = Some(numeric(&c.joints, &off, params, loc, file)?);
    let limits = match (&k.limits, c.limits.iter().all(Option::is_some)) {
        (Some(l), _) => Some(l.clone()),
        (None, true) => Some(c.limits.iter().flatten().copied().collect()),
        (None, false) => None,
    };
    let shapes = c
        .collisions
        .iter()
        .map(|(joint, link, shape)| {
            Ok(LinkShape {
                joint: *joint,
                link: link.clone(),
                shape: Shape::from_urdf(shape, &urdf_dir)
                    .map_err(|e| err(file, format!("{loc} urdf {} link `{link}`", u.file), e))?,
            })
        })
        .collect::<Result<_, SpecError>>()?;
    let inertials = c
        .inertials
        .iter()
        .map(|(joint, link, inertial)| LinkInertial {
            joint: *joint,
            link: link.clone(),
            inertial: *inertial,
        })
        .collect();
    Ok(Resolved {
        joints: c.names,
        tip: Vec::new(),
        links: Vec::new(),
        limits,
        chain,
        exprs,
        shapes,
        inertials,
    })
}
