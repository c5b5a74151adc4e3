//! A `[[kinematics]]` entry given as joints (`chain = [...]`) or as a URDF file's chain
//! (`urdf = { file, base, tip }`), turned into the joint names, fingertip and link expressions
//! and limits every other entry has ([`crate::chain`]).

use super::{err, RawKinematics};
use crate::chain::{chain_expressions, urdf_chain, Joint, JointKind};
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
}

/// `urdf = { file, base, tip }`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawUrdf {
    file: String,
    base: String,
    tip: String,
}

/// The largest URDF file read (a robot description is kilobytes; this keeps a hostile path
/// such as `/dev/zero` from filling memory).
const MAX_URDF_BYTES: u64 = 16 << 20;

fn read_bounded(path: &std::path::Path) -> std::io::Result<String> {
    lie_core::input::read_text(path, MAX_URDF_BYTES)
}

/// The refusal of a chain whose composed expressions pass the expression limit at joint `j`.
fn too_long(file: &str, loc: &str, j: usize) -> SpecError {
    err(
        file,
        loc,
        format!(
            "the chain's kinematics, composed joint by joint as expression text, pass the limit of {} bytes at joint {j}: a chain is limited to the joints whose composed rotations fit that limit (typically three or four with general axes)",
            lie_core::parse::MAX_EXPR_LEN
        ),
    )
}

/// Joint names, tip and link expressions, limits of an entry.
pub(super) struct Resolved {
    pub joints: Vec<String>,
    pub tip: Vec<String>,
    pub links: Vec<Vec<String>>,
    pub limits: Option<Vec<[f64; 2]>>,
    /// The joints (origins evaluated) and the tip offset, for a chain.
    pub chain: Option<(Vec<Joint>, [f64; 3])>,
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

fn joint(j: &RawJoint, loc: &str, file: &str) -> Result<Joint, SpecError> {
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
    Ok(Joint {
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

/// The entry `k` as joint names, expressions and limits (unchanged when it gives `tip` as
/// expressions over its joints).
pub(super) fn resolve(
    k: &RawKinematics,
    file: &str,
    params: &[(String, f64)],
) -> Result<Resolved, SpecError> {
    let loc = format!("kinematics `{}`", k.name);
    let offset = |tip: &Option<Vec<String>>| -> Result<[String; 3], SpecError> {
        match tip {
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
    };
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
        }),
        (Some(_), Some(_)) => Err(err(file, &loc, "give either `chain` or `urdf`, not both")),
        (Some(chain), None) => {
            let joints: Vec<Joint> = chain
                .iter()
                .enumerate()
                .map(|(i, j)| joint(j, &format!("{loc} chain, joint {}", i + 1), file))
                .collect::<Result<_, _>>()?;
            let moving = joints.iter().filter(|j| j.kind != JointKind::Fixed).count();
            if moving != k.joints.len() {
                return Err(err(
                    file,
                    &loc,
                    format!(
                        "`joints` names {} joints, the chain has {moving} that move",
                        k.joints.len()
                    ),
                ));
            }
            let off = offset(&k.tip)?;
            let (tip, links) =
                chain_expressions(&joints, &k.joints, &off).map_err(|j| too_long(file, &loc, j))?;
            Ok(Resolved {
                joints: k.joints.clone(),
                tip: tip.to_vec(),
                links: links.into_iter().map(|l| l.to_vec()).collect(),
                limits: k.limits.clone(),
                chain: Some(numeric(&joints, &off, params, &loc, file)?),
            })
        }
        (None, Some(u)) => {
            // a relative path is relative to the spec's folder
            let path = std::path::Path::new(file)
                .parent()
                .map_or_else(|| u.file.clone().into(), |d| d.join(&u.file));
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
                    &loc,
                    format!("`joints` {:?} differ from the URDF chain's {:?} (leave `joints` out to take the URDF's)", k.joints, c.names),
                ));
            }
            let off = offset(&k.tip)?;
            let (tip, links) = chain_expressions(&c.joints, &c.names, &off)
                .map_err(|j| too_long(file, &loc, j))?;
            let chain = Some(numeric(&c.joints, &off, params, &loc, file)?);
            let limits = match (&k.limits, c.limits.iter().all(Option::is_some)) {
                (Some(l), _) => Some(l.clone()),
                (None, true) => Some(c.limits.iter().flatten().copied().collect()),
                (None, false) => None,
            };
            Ok(Resolved {
                joints: c.names,
                tip: tip.to_vec(),
                links: links.into_iter().map(|l| l.to_vec()).collect(),
                limits,
                chain,
            })
        }
    }
}
