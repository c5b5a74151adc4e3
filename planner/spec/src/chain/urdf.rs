//! A finger chain read from a URDF file: the joints from a base link to a tip link.

use super::{Joint, JointKind, Mimic};
use crate::collision::UrdfGeometry;
use crate::inertial::Inertial;

/// The chain between two links of a URDF robot.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfChain {
    /// The joints, base first (fixed ones included).
    pub joints: Vec<Joint>,
    /// The names of the independent joints (those that move and mimic none), in order.
    pub names: Vec<String>,
    /// Their `<limit lower upper>`, where given (revolute and prismatic joints).
    pub limits: Vec<Option<[f64; 2]>>,
    /// The collision shapes of the links on the chain: `(k, link, shape)` for a shape of the
    /// child link `link` of joint `k` (0-based in `joints`), in document order.
    pub collisions: Vec<(usize, String, UrdfCollision)>,
    /// The `<inertial>` of the links on the chain that have one: `(k, link, inertial)` for the
    /// child link `link` of joint `k`.
    pub inertials: Vec<(usize, String, Inertial)>,
}

/// One `<collision>` of a link: its origin in the link's frame and its geometry (a mesh not
/// yet read: see [`crate::collision`]).
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfCollision {
    /// `<origin xyz>`.
    pub xyz: [f64; 3],
    /// `<origin rpy>`.
    pub rpy: [f64; 3],
    /// `<geometry>`.
    pub geometry: UrdfGeometry,
}

/// The deepest element nesting read (a URDF is four or five levels deep; a hostile file
/// thousands deep would exhaust the stack of a recursive reader).
pub const MAX_XML_DEPTH: usize = 256;

fn number(t: &str, what: &str) -> Result<f64, String> {
    match t.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(v) => Err(format!("{what}: `{v}` is not a finite number")),
        Err(_) => Err(format!("{what}: `{t}` is not a number")),
    }
}

fn numbers(s: &str, what: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> = s
        .split_whitespace()
        .map(|t| number(t, what))
        .collect::<Result<_, _>>()?;
    <[f64; 3]>::try_from(v).map_err(|v| format!("{what}: needs 3 numbers, got {}", v.len()))
}

/// The chain from link `base` to link `tip` of the URDF document `text`: the joints on the path
/// (`<joint type>` with `<origin xyz rpy>`, `<axis xyz>` — default `1 0 0` — and `<limit>`),
/// or why there is none.
pub fn urdf_chain(text: &str, base: &str, tip: &str) -> Result<UrdfChain, String> {
    let depth = xml_depth(text);
    if depth > MAX_XML_DEPTH {
        return Err(format!(
            "elements are nested {depth} deep, more than the limit of {MAX_XML_DEPTH}"
        ));
    }
    let doc = roxmltree::Document::parse(text).map_err(|e| format!("not a URDF document: {e}"))?;
    let joints: Vec<roxmltree::Node> = doc
        .root_element()
        .children()
        .filter(|n| n.has_tag_name("joint"))
        .collect();
    check_tree(&joints)?;
    let path = joint_path(&joints, base, tip)?;
    let mut out = UrdfChain {
        joints: Vec::new(),
        names: Vec::new(),
        limits: Vec::new(),
        collisions: Vec::new(),
        inertials: Vec::new(),
    };
    let root = doc.root_element();
    for (k, j) in path.into_iter().enumerate() {
        let link = j
            .children()
            .find(|c| c.has_tag_name("child"))
            .and_then(|c| c.attribute("link"))
            .unwrap_or("?");
        for c in link_collisions(root, link)? {
            out.collisions.push((k, link.to_string(), c));
        }
        if let Some(i) = link_inertial(root, link)? {
            out.inertials.push((k, link.to_string(), i));
        }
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
        let (xyz, rpy, axis) = joint_frame(j, &what)?;
        if kind != JointKind::Fixed && axis.iter().all(|v| *v == 0.0) {
            return Err(format!("{what}: the axis is zero"));
        }
        let mimic = match child("mimic") {
            Some(m) if kind != JointKind::Fixed => Some(mimic(m, &what, &out.names)?),
            _ => None,
        };
        if kind != JointKind::Fixed && mimic.is_none() {
            let limit = match child("limit") {
                Some(l) if j.attribute("type") != Some("continuous") => limit(l, &what)?,
                _ => None,
            };
            out.names.push(name);
            out.limits.push(limit);
        }
        out.joints.push(Joint {
            kind,
            origin: xyz.map(|v| format!("{v:?}")),
            rpy,
            axis,
            mimic,
        });
    }
    Ok(out)
}

/// The joints from `base` down to `tip`, in order from the base.
fn joint_path<'a, 'i>(
    joints: &[roxmltree::Node<'a, 'i>],
    base: &str,
    tip: &str,
) -> Result<Vec<roxmltree::Node<'a, 'i>>, String> {
    let link_of = |j: &roxmltree::Node, tag: &str| {
        j.children()
            .find(|c| c.has_tag_name(tag))
            .and_then(|c| c.attribute("link"))
            .map(str::to_string)
    };
    let mut path = Vec::new();
    let mut link = tip.to_string();
    while link != base {
        let j = joints
            .iter()
            .find(|j| link_of(j, "child").as_deref() == Some(link.as_str()))
            .ok_or_else(|| {
                format!(
                    "no joint has link `{link}` as its child: `{tip}` does not hang from `{base}`"
                )
            })?;
        if path.len() > joints.len() {
            return Err("the joints form a cycle".into());
        }
        path.push(*j);
        link = link_of(j, "parent").ok_or_else(|| "a joint has no <parent link>".to_string())?;
    }
    path.reverse();
    Ok(path)
}

/// A joint's `<origin xyz>`, `<origin rpy>` (zero when left out) and `<axis xyz>` (x when
/// left out).
type JointFrame = ([f64; 3], [f64; 3], [f64; 3]);

/// Reads a joint's [`JointFrame`].
fn joint_frame(j: roxmltree::Node, what: &str) -> Result<JointFrame, String> {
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
    Ok((xyz, rpy, axis))
}

/// `<mimic joint multiplier offset>`: the leader must be an independent joint earlier on the
/// chain (a leader on another finger, or later on this one, is refused by name).
fn mimic(m: roxmltree::Node, what: &str, independent: &[String]) -> Result<Mimic, String> {
    let leader = m
        .attribute("joint")
        .ok_or_else(|| format!("{what}: <mimic> has no `joint`"))?;
    let index = independent.iter().position(|n| n == leader).ok_or_else(|| {
        format!("{what} mimics `{leader}`, which is not an independent joint before it on this chain (the chain's joints: {independent:?})")
    })?;
    let attr = |key: &str, default: f64| match m.attribute(key) {
        Some(t) => number(t, &format!("{what} mimic {key}")),
        None => Ok(default),
    };
    Ok(Mimic {
        leader: index,
        multiplier: attr("multiplier", 1.0)?,
        offset: attr("offset", 0.0)?,
    })
}

/// The collision shapes of link `link` (`<collision>`: `<origin xyz rpy>` and one of
/// `<geometry>`'s `box size`, `cylinder radius length`, `sphere radius`, `capsule radius
/// length` or `mesh filename scale`), in document order; an error where the link is missing,
/// a number is not finite and positive, or the geometry is none of these.
pub fn urdf_link_collisions(text: &str, link: &str) -> Result<Vec<UrdfCollision>, String> {
    let depth = xml_depth(text);
    if depth > MAX_XML_DEPTH {
        return Err(format!(
            "elements are nested {depth} deep, more than the limit of {MAX_XML_DEPTH}"
        ));
    }
    let doc = roxmltree::Document::parse(text).map_err(|e| format!("not a URDF document: {e}"))?;
    let root = doc.root_element();
    if !root
        .children()
        .any(|n| n.has_tag_name("link") && n.attribute("name") == Some(link))
    {
        return Err(format!("no link is named `{link}`"));
    }
    link_collisions(root, link)
}

/// [`urdf_link_collisions`] in a parsed document (no shapes where the link is not there).
fn link_collisions(root: roxmltree::Node, link: &str) -> Result<Vec<UrdfCollision>, String> {
    let Some(node) = root
        .children()
        .find(|n| n.has_tag_name("link") && n.attribute("name") == Some(link))
    else {
        return Ok(Vec::new());
    };
    let what = format!("link `{link}` collision");
    node.children()
        .filter(|c| c.has_tag_name("collision"))
        .map(|c| collision(c, &what))
        .collect()
}

/// The `<inertial>` of `link` in a parsed document (`None` where the link or its inertial is
/// not there): a positive mass, finite numbers, and a tensor a body can have.
fn link_inertial(root: roxmltree::Node, link: &str) -> Result<Option<Inertial>, String> {
    let Some(node) = root
        .children()
        .find(|n| n.has_tag_name("link") && n.attribute("name") == Some(link))
        .and_then(|l| l.children().find(|c| c.has_tag_name("inertial")))
    else {
        return Ok(None);
    };
    let what = format!("link `{link}` inertial");
    let child = |tag: &str| node.children().find(|c| c.has_tag_name(tag));
    let origin = child("origin");
    let triple = |key: &str| match origin.and_then(|o| o.attribute(key)) {
        Some(s) => numbers(s, &format!("{what} origin {key}")),
        None => Ok([0.0; 3]),
    };
    let mass = number(
        child("mass")
            .and_then(|m| m.attribute("value"))
            .unwrap_or(""),
        &format!("{what} mass value"),
    )?;
    if mass <= 0.0 {
        return Err(format!("{what} mass value: {mass} is not positive"));
    }
    let tensor = child("inertia").ok_or_else(|| format!("{what}: no <inertia>"))?;
    let mut inertia = [0.0; 6];
    for (k, key) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]
        .iter()
        .enumerate()
    {
        if let Some(v) = tensor.attribute(*key) {
            inertia[k] = number(v, &format!("{what} inertia {key}"))?;
        }
    }
    let out = Inertial {
        mass,
        xyz: triple("xyz")?,
        rpy: triple("rpy")?,
        inertia,
    };
    if !out.is_physical() {
        return Err(format!(
            "{what} inertia: {inertia:?} (ixx ixy ixz iyy iyz izz) is not the tensor of a body (positive definite, principal moments obeying a + b ≥ c)"
        ));
    }
    Ok(Some(out))
}

/// One `<collision>` element.
fn collision(c: roxmltree::Node, what: &str) -> Result<UrdfCollision, String> {
    let origin = c.children().find(|o| o.has_tag_name("origin"));
    let triple = |key: &str| match origin.and_then(|o| o.attribute(key)) {
        Some(s) => numbers(s, &format!("{what} origin {key}")),
        None => Ok([0.0; 3]),
    };
    let (xyz, rpy) = (triple("xyz")?, triple("rpy")?);
    let shape = c
        .children()
        .filter(|g| g.has_tag_name("geometry"))
        .flat_map(|g| g.children())
        .find(|g| g.is_element())
        .ok_or_else(|| format!("{what}: no <geometry> shape"))?;
    let positive = |key: &str| -> Result<f64, String> {
        let at = format!("{what} {} {key}", shape.tag_name().name());
        let v = number(shape.attribute(key).unwrap_or(""), &at)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(format!("{at}: {v} is not positive"))
        }
    };
    let geometry = match shape.tag_name().name() {
        "box" => {
            let size = numbers(
                shape.attribute("size").unwrap_or(""),
                &format!("{what} box size"),
            )?;
            if size.iter().any(|v| *v <= 0.0) {
                return Err(format!("{what} box size: {size:?} is not positive"));
            }
            UrdfGeometry::Box { size }
        }
        "sphere" => UrdfGeometry::Sphere {
            radius: positive("radius")?,
        },
        "cylinder" => UrdfGeometry::Cylinder {
            radius: positive("radius")?,
            length: positive("length")?,
        },
        "capsule" => UrdfGeometry::Capsule {
            radius: positive("radius")?,
            length: positive("length")?,
        },
        "mesh" => {
            let filename = shape
                .attribute("filename")
                .ok_or_else(|| format!("{what} mesh: no `filename`"))?;
            let scale = match shape.attribute("scale") {
                Some(s) => numbers(s, &format!("{what} mesh scale"))?,
                None => [1.0; 3],
            };
            if scale.contains(&0.0) {
                return Err(format!("{what} mesh scale: {scale:?} has a zero"));
            }
            UrdfGeometry::Mesh {
                filename: filename.to_string(),
                scale,
            }
        }
        other => {
            return Err(format!(
                "{what}: <{other}> is not box, cylinder, sphere, capsule or mesh"
            ))
        }
    };
    Ok(UrdfCollision { xyz, rpy, geometry })
}

/// `<limit lower upper>` of a joint: `None` where either is missing; an error where one is
/// not a finite number or `lower > upper`.
fn limit(l: roxmltree::Node, what: &str) -> Result<Option<[f64; 2]>, String> {
    let (Some(lo), Some(hi)) = (l.attribute("lower"), l.attribute("upper")) else {
        return Ok(None);
    };
    let lo = number(lo, &format!("{what} limit lower"))?;
    let hi = number(hi, &format!("{what} limit upper"))?;
    if lo > hi {
        return Err(format!("{what} limit: lower {lo} is above upper {hi}"));
    }
    Ok(Some([lo, hi]))
}

/// Joint names are unique and every link has at most one parent joint (the joints form a
/// tree), or the error names the offending joints.
fn check_tree(joints: &[roxmltree::Node]) -> Result<(), String> {
    let mut names = std::collections::HashSet::new();
    let mut children = std::collections::HashMap::new();
    for j in joints {
        let name = j.attribute("name").unwrap_or("?");
        if !names.insert(name) {
            return Err(format!("two joints are named `{name}`"));
        }
        let child = j
            .children()
            .find(|c| c.has_tag_name("child"))
            .and_then(|c| c.attribute("link"));
        if let Some(link) = child {
            if let Some(other) = children.insert(link, name) {
                return Err(format!(
                    "link `{link}` has two parent joints, `{other}` and `{name}` (a URDF is a tree)"
                ));
            }
        }
    }
    Ok(())
}

/// The deepest nesting of elements in an XML text, by a scan of its tags (comments, CDATA,
/// processing instructions and declarations skipped): cheap, and bounded before the parser
/// sees the text.
fn xml_depth(text: &str) -> usize {
    let b = text.as_bytes();
    let (mut i, mut depth, mut most) = (0usize, 0usize, 0usize);
    let skip_to = |from: usize, end: &str| {
        text[from..]
            .find(end)
            .map_or(b.len(), |k| from + k + end.len())
    };
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &text[i..];
        if rest.starts_with("<!--") {
            i = skip_to(i, "-->");
        } else if rest.starts_with("<![CDATA[") {
            i = skip_to(i, "]]>");
        } else if rest.starts_with("<?") || rest.starts_with("<!") {
            i = skip_to(i, ">");
        } else if rest.starts_with("</") {
            depth = depth.saturating_sub(1);
            i = skip_to(i, ">");
        } else {
            let end = skip_to(i, ">");
            if !text[i..end].ends_with("/>") {
                depth += 1;
                most = most.max(depth);
            }
            i = end;
        }
    }
    most
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A one-joint robot whose child link has the inertial `inertial`.
    fn robot(inertial: &str) -> String {
        format!(
            r#"<robot name="r"><link name="base"/><link name="l1">{inertial}</link>
            <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
            <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/></joint></robot>"#
        )
    }

    #[test]
    fn inertials_are_read_and_checked() {
        let good = robot(
            r#"<inertial><origin xyz="0 0 0.02" rpy="0 0 1.5"/><mass value="0.03"/><inertia ixx="2e-6" iyy="3e-6" izz="4e-6" ixy="1e-7"/></inertial>"#,
        );
        let c = urdf_chain(&good, "base", "l1").unwrap();
        let (k, link, i) = &c.inertials[0];
        assert_eq!((*k, link.as_str()), (0, "l1"));
        assert_eq!(i.mass, 0.03);
        assert_eq!(i.xyz, [0.0, 0.0, 0.02]);
        assert_eq!(i.rpy, [0.0, 0.0, 1.5]);
        assert_eq!(i.inertia, [2e-6, 1e-7, 0.0, 3e-6, 0.0, 4e-6]);
        // no inertial, none read
        assert!(urdf_chain(&robot(""), "base", "l1")
            .unwrap()
            .inertials
            .is_empty());
        for (bad, says) in [
            (
                r#"<mass value="-1"/><inertia ixx="1" iyy="1" izz="1"/>"#,
                "link `l1` inertial mass value: -1 is not positive",
            ),
            (
                r#"<mass value="nan"/><inertia ixx="1" iyy="1" izz="1"/>"#,
                "link `l1` inertial mass value",
            ),
            (
                r#"<inertia ixx="1" iyy="1" izz="1"/>"#,
                "link `l1` inertial mass value",
            ),
            (r#"<mass value="1"/>"#, "link `l1` inertial: no <inertia>"),
            (
                r#"<mass value="1"/><inertia ixx="1" iyy="1" izz="3"/>"#,
                "is not the tensor of a body",
            ),
            (
                r#"<mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="2"/>"#,
                "is not the tensor of a body",
            ),
            (
                r#"<mass value="1"/><inertia ixx="x" iyy="1" izz="1"/>"#,
                "link `l1` inertial inertia ixx: `x` is not a number",
            ),
        ] {
            let e = urdf_chain(&robot(&format!("<inertial>{bad}</inertial>")), "base", "l1")
                .unwrap_err();
            assert!(e.contains(says), "{bad}: {e}");
        }
    }

    #[test]
    fn depth_counts_nesting_not_siblings() {
        assert_eq!(xml_depth("<a><b/><c><d></d></c><!-- <x><y> --></a>"), 3);
        let deep = format!("{}{}", "<a>".repeat(30_000), "</a>".repeat(30_000));
        let err = urdf_chain(&deep, "a", "b").unwrap_err();
        assert!(err.contains("nested 30000 deep"), "{err}");
    }
}
