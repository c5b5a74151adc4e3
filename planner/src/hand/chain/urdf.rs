//! A finger chain read from a URDF file: the joints from a base link to a tip link.

use super::{Joint, JointKind};

/// The chain between two links of a URDF robot.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfChain {
    /// The joints, base first (fixed ones included).
    pub joints: Vec<Joint>,
    /// The names of the joints that move, in order.
    pub names: Vec<String>,
    /// Their `<limit lower upper>`, where given (revolute and prismatic joints).
    pub limits: Vec<Option<[f64; 2]>>,
}

fn numbers(s: &str, what: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> = s
        .split_whitespace()
        .map(|t| {
            t.parse::<f64>()
                .map_err(|_| format!("{what}: `{t}` is not a number"))
        })
        .collect::<Result<_, _>>()?;
    <[f64; 3]>::try_from(v).map_err(|v| format!("{what}: needs 3 numbers, got {}", v.len()))
}

/// The chain from link `base` to link `tip` of the URDF document `text`: the joints on the path
/// (`<joint type>` with `<origin xyz rpy>`, `<axis xyz>` — default `1 0 0` — and `<limit>`),
/// or why there is none.
pub fn urdf_chain(text: &str, base: &str, tip: &str) -> Result<UrdfChain, String> {
    let doc = roxmltree::Document::parse(text).map_err(|e| format!("not a URDF document: {e}"))?;
    let joints: Vec<roxmltree::Node> = doc
        .root_element()
        .children()
        .filter(|n| n.has_tag_name("joint"))
        .collect();
    let child_of = |link: &str| {
        joints.iter().find(|j| {
            j.children()
                .find(|c| c.has_tag_name("child"))
                .and_then(|c| c.attribute("link"))
                == Some(link)
        })
    };
    let mut path = Vec::new();
    let mut link = tip.to_string();
    while link != base {
        let j = child_of(&link).ok_or_else(|| {
            format!("no joint has link `{link}` as its child: `{tip}` does not hang from `{base}`")
        })?;
        if path.len() > joints.len() {
            return Err("the joints form a cycle".into());
        }
        path.push(*j);
        link = j
            .children()
            .find(|c| c.has_tag_name("parent"))
            .and_then(|c| c.attribute("link"))
            .ok_or_else(|| "a joint has no <parent link>".to_string())?
            .to_string();
    }
    path.reverse();
    let mut out = UrdfChain {
        joints: Vec::new(),
        names: Vec::new(),
        limits: Vec::new(),
    };
    for j in path {
        let name = j.attribute("name").unwrap_or("?").to_string();
        let what = format!("joint `{name}`");
        let kind = match j.attribute("type") {
            Some("revolute") | Some("continuous") => JointKind::Revolute,
            Some("prismatic") => JointKind::Prismatic,
            Some("fixed") => JointKind::Fixed,
            other => {
                return Err(format!(
                    "{what}: type {other:?} is not revolute, continuous, prismatic or fixed"
                ))
            }
        };
        let child = |tag: &str| j.children().find(|c| c.has_tag_name(tag));
        let origin = child("origin");
        let xyz = match origin.and_then(|o| o.attribute("xyz")) {
            Some(s) => numbers(s, &format!("{what} origin xyz"))?,
            None => [0.0; 3],
        };
        let rpy = match origin.and_then(|o| o.attribute("rpy")) {
            Some(s) => numbers(s, &format!("{what} origin rpy"))?,
            None => [0.0; 3],
        };
        let axis = match child("axis").and_then(|a| a.attribute("xyz")) {
            Some(s) => numbers(s, &format!("{what} axis"))?,
            None => [1.0, 0.0, 0.0],
        };
        if kind != JointKind::Fixed && axis.iter().all(|v| *v == 0.0) {
            return Err(format!("{what}: the axis is zero"));
        }
        if kind != JointKind::Fixed {
            let limit = child("limit").and_then(|l| {
                let lo = l.attribute("lower")?.parse().ok()?;
                let hi = l.attribute("upper")?.parse().ok()?;
                (j.attribute("type") != Some("continuous")).then_some([lo, hi])
            });
            out.names.push(name);
            out.limits.push(limit);
        }
        out.joints.push(Joint {
            kind,
            origin: xyz.map(|v| format!("{v:?}")),
            rpy,
            axis,
        });
    }
    Ok(out)
}
