//! Collision geometry of a hand: the shapes of its links and palm as its URDF gives them
//! (`<collision>`: box, cylinder, sphere, capsule or mesh), as data the planner checks
//! against the object and against each other (`planner::hand` builds the solids).
//!
//! A mesh is read here, once, from its file (binary or ASCII STL, or Wavefront OBJ) and kept
//! as its scaled vertices: the planner checks its **convex hull**. The file is found from the
//! URDF's `filename`: a path relative to the URDF's folder, an absolute path or `file://`
//! path, or `package://NAME/REST`, which is `REST` inside the nearest folder named `NAME`
//! among the URDF's folder and its ancestors (or a folder `NAME` beside one of them) — the
//! layout of a ROS description package, with no ROS needed.
//!
//! ```
//! use strata_spec::collision::read_mesh_points;
//! // an ASCII STL of one triangle
//! let stl = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
//! let points = read_mesh_points(stl.as_bytes(), "t.stl", [2.0, 2.0, 2.0]).unwrap();
//! assert_eq!(points, vec![[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]]);
//! ```

use crate::chain::{rpy_matrix, UrdfCollision};
use std::path::{Path, PathBuf};

/// A shape as the URDF gives it, a mesh by its file name (not yet read).
#[derive(Clone, Debug, PartialEq)]
pub enum UrdfGeometry {
    /// `<box size>`: full edge lengths along the shape frame's axes.
    Box {
        /// Edge lengths.
        size: [f64; 3],
    },
    /// `<cylinder radius length>`, its axis along the shape frame's z.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length along z.
        length: f64,
    },
    /// `<sphere radius>`.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// `<capsule radius length>` (an extension some URDFs use): a cylinder of `length` along
    /// z with hemispherical ends.
    Capsule {
        /// Radius.
        radius: f64,
        /// Length of the cylindrical part.
        length: f64,
    },
    /// `<mesh filename scale>`.
    Mesh {
        /// The file name as written.
        filename: String,
        /// Scale per axis.
        scale: [f64; 3],
    },
}

/// A solid: the URDF's primitives, or the convex hull of a mesh's vertices.
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    /// A box of these edge lengths, centred on the shape frame.
    Box {
        /// Edge lengths.
        size: [f64; 3],
    },
    /// A cylinder along z, centred.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length.
        length: f64,
    },
    /// A sphere, centred.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// A capsule along z, centred: `length` between the centres of its end spheres.
    Capsule {
        /// Radius.
        radius: f64,
        /// Length between the end spheres' centres.
        length: f64,
    },
    /// The convex hull of these points (a mesh's scaled vertices).
    Hull {
        /// The vertices.
        points: Vec<[f64; 3]>,
    },
}

/// A solid at a pose: `x ↦ rotation · x + xyz` from its own frame to the frame it is given in
/// (a link's, or the world's for the palm).
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    /// Rotation, row-major.
    pub rotation: [[f64; 3]; 3],
    /// Translation.
    pub xyz: [f64; 3],
    /// The solid.
    pub geometry: Geometry,
}

/// A shape carried by a chain's link: the child link of joint `joint` (0-based in the chain's
/// joints), named `link`, the shape in that link's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkShape {
    /// The joint whose child link carries the shape.
    pub joint: usize,
    /// The link's name.
    pub link: String,
    /// The shape in the link's frame.
    pub shape: Shape,
}

/// The largest mesh file read (a link's mesh is kilobytes to a few megabytes).
pub const MAX_MESH_BYTES: u64 = 64 << 20;

/// The most vertices a mesh may have (its hull is taken at planning time).
pub const MAX_MESH_VERTICES: usize = 1 << 20;

impl Shape {
    /// The shape of `c`, a mesh read from its file (found from `urdf_dir`, see the module
    /// docs); an error names the file and why it cannot be used.
    pub fn from_urdf(c: &UrdfCollision, urdf_dir: &Path) -> Result<Shape, String> {
        let geometry = match &c.geometry {
            UrdfGeometry::Box { size } => Geometry::Box { size: *size },
            UrdfGeometry::Cylinder { radius, length } => Geometry::Cylinder {
                radius: *radius,
                length: *length,
            },
            UrdfGeometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
            UrdfGeometry::Capsule { radius, length } => Geometry::Capsule {
                radius: *radius,
                length: *length,
            },
            UrdfGeometry::Mesh { filename, scale } => {
                let path = mesh_path(filename, urdf_dir)?;
                let bytes = lie_core::input::read_bytes(&path, MAX_MESH_BYTES).map_err(|e| {
                    format!("mesh `{filename}`: cannot read {}: {e}", path.display())
                })?;
                let points = read_mesh_points(&bytes, filename, *scale)?;
                Geometry::Hull { points }
            }
        };
        Ok(Shape {
            rotation: rpy_matrix(c.rpy),
            xyz: c.xyz,
            geometry,
        })
    }

    /// This shape placed by `(rotation, xyz)`: the composition `x ↦ R (R_s x + t_s) + t`.
    pub fn placed(&self, rotation: &[[f64; 3]; 3], xyz: [f64; 3]) -> Shape {
        let r = |i: usize, j: usize| (0..3).map(|k| rotation[i][k] * self.rotation[k][j]).sum();
        let t = |i: usize| (0..3).map(|k| rotation[i][k] * self.xyz[k]).sum::<f64>() + xyz[i];
        Shape {
            rotation: std::array::from_fn(|i| std::array::from_fn(|j| r(i, j))),
            xyz: std::array::from_fn(t),
            geometry: self.geometry.clone(),
        }
    }

    /// The support function `h(n) = max { n · x : x in the shape }` for a direction `n` in
    /// the frame the shape is given in: how far the shape reaches along `n` (for a unit `n`,
    /// the distance from the origin to its supporting plane with normal `n`).
    ///
    /// ```
    /// use strata_spec::collision::{Geometry, Shape};
    /// let ball = Shape { rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    ///     xyz: [0.0, 0.0, 2.0], geometry: Geometry::Sphere { radius: 0.5 } };
    /// assert_eq!(ball.support([0.0, 0.0, 1.0]), 2.5);
    /// assert_eq!(ball.support([1.0, 0.0, 0.0]), 0.5);
    /// ```
    pub fn support(&self, n: [f64; 3]) -> f64 {
        let r = &self.rotation;
        // n in the shape's own frame: Rᵀ n
        let m: [f64; 3] = std::array::from_fn(|j| (0..3).map(|i| r[i][j] * n[i]).sum());
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let own = match &self.geometry {
            Geometry::Box { size } => (0..3).map(|k| 0.5 * size[k] * m[k].abs()).sum(),
            Geometry::Cylinder { radius, length } => {
                radius * m[0].hypot(m[1]) + 0.5 * length * m[2].abs()
            }
            Geometry::Sphere { radius } => radius * dot(m, m).sqrt(),
            Geometry::Capsule { radius, length } => {
                radius * dot(m, m).sqrt() + 0.5 * length * m[2].abs()
            }
            Geometry::Hull { points } => points
                .iter()
                .map(|p| dot(*p, m))
                .fold(f64::NEG_INFINITY, f64::max),
        };
        dot(self.xyz, n) + own
    }

    /// The radius of a sphere about the shape's origin that holds it.
    pub fn bounding_radius(&self) -> f64 {
        let norm = |p: [f64; 3]| p.iter().map(|v| v * v).sum::<f64>().sqrt();
        match &self.geometry {
            Geometry::Box { size } => norm(size.map(|s| s / 2.0)),
            Geometry::Cylinder { radius, length } => radius.hypot(length / 2.0),
            Geometry::Sphere { radius } => *radius,
            Geometry::Capsule { radius, length } => radius + length / 2.0,
            Geometry::Hull { points } => points.iter().map(|p| norm(*p)).fold(0.0, f64::max),
        }
    }
}

/// Where the mesh `filename` of a URDF in `urdf_dir` is (module docs), or why it is not found.
pub fn mesh_path(filename: &str, urdf_dir: &Path) -> Result<PathBuf, String> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let (package, inner) = rest.split_once('/').unwrap_or((rest, ""));
        for dir in urdf_dir.ancestors() {
            let candidates = [
                (dir.file_name().is_some_and(|n| n == package)).then(|| dir.join(inner)),
                Some(dir.join(package).join(inner)),
            ];
            if let Some(p) = candidates.into_iter().flatten().find(|p| p.is_file()) {
                return Ok(p);
            }
        }
        return Err(format!(
            "mesh `{filename}`: no folder `{package}` holding `{inner}` among {} and its ancestors (put the description package's folder beside the URDF, or give the mesh as a path relative to the URDF)",
            urdf_dir.display()
        ));
    }
    let path = filename.strip_prefix("file://").unwrap_or(filename);
    let p = urdf_dir.join(path);
    if p.is_file() {
        Ok(p)
    } else {
        Err(format!("mesh `{filename}`: {} is not a file", p.display()))
    }
}

/// The vertices of a mesh file's bytes (binary or ASCII STL, or OBJ, by `name`'s extension
/// and, for STL, its content), each scaled by `scale`; an error where the mesh is malformed,
/// empty, has a number that is not finite, or more than [`MAX_MESH_VERTICES`] vertices.
pub fn read_mesh_points(
    bytes: &[u8],
    name: &str,
    scale: [f64; 3],
) -> Result<Vec<[f64; 3]>, String> {
    let ext = Path::new(name)
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let raw = match ext.as_deref() {
        Some("stl") => stl_points(bytes),
        Some("obj") => obj_points(bytes),
        _ => Err("only STL and OBJ meshes are read; convert it (e.g. with meshlab or trimesh), or give a box, cylinder, sphere or capsule".to_string()),
    }
    .map_err(|e| format!("mesh `{name}`: {e}"))?;
    if raw.is_empty() {
        return Err(format!("mesh `{name}`: it has no vertices"));
    }
    if raw.len() > MAX_MESH_VERTICES {
        return Err(format!(
            "mesh `{name}`: {} vertices, more than the limit of {MAX_MESH_VERTICES}",
            raw.len()
        ));
    }
    if raw.iter().flatten().any(|v| !v.is_finite()) {
        return Err(format!("mesh `{name}`: a vertex is not finite"));
    }
    let mut points: Vec<[f64; 3]> = raw
        .into_iter()
        .map(|p| std::array::from_fn(|i| p[i] * scale[i]))
        .collect();
    // shared vertices appear once per facet in an STL: keep each once, in first-seen order
    let mut seen = std::collections::HashSet::new();
    points.retain(|p| seen.insert(p.map(f64::to_bits)));
    Ok(points)
}

/// An STL's vertices: binary when the length matches its facet count, ASCII otherwise.
fn stl_points(b: &[u8]) -> Result<Vec<[f64; 3]>, String> {
    if b.is_empty() {
        return Err(
            "the file is empty (a mesh that was not downloaded, e.g. a Git LFS file not pulled?)"
                .into(),
        );
    }
    if b.len() >= 84 {
        let n = u32::from_le_bytes([b[80], b[81], b[82], b[83]]) as usize;
        if n.checked_mul(50).and_then(|m| m.checked_add(84)) == Some(b.len()) {
            let f = |o: usize| f64::from(f32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]));
            return Ok((0..n)
                .flat_map(|t| (0..3).map(move |v| 84 + 50 * t + 12 + 12 * v))
                .map(|o| [f(o), f(o + 4), f(o + 8)])
                .collect());
        }
    }
    let text = std::str::from_utf8(b).map_err(|_| {
        "neither a binary STL (its length does not match its facet count) nor ASCII text"
            .to_string()
    })?;
    if !text.trim_start().starts_with("solid") {
        return Err("neither a binary STL (its length does not match its facet count) nor an ASCII STL (`solid …`)".into());
    }
    text.lines()
        .map(str::trim)
        .filter_map(|l| l.strip_prefix("vertex"))
        .map(|l| three(l).ok_or_else(|| format!("`vertex{l}` is not three numbers")))
        .collect()
}

/// An OBJ's `v x y z` lines.
fn obj_points(b: &[u8]) -> Result<Vec<[f64; 3]>, String> {
    let text =
        std::str::from_utf8(b).map_err(|_| "an OBJ file is text, this is not UTF-8".to_string())?;
    text.lines()
        .map(str::trim)
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| three(l).ok_or_else(|| format!("`v {l}` is not three numbers")))
        .collect()
}

/// The first three numbers of `s` (an OBJ vertex may carry a fourth, its weight).
fn three(s: &str) -> Option<[f64; 3]> {
    let mut it = s.split_whitespace().map(|t| t.parse::<f64>().ok());
    Some([it.next()??, it.next()??, it.next()??])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn binary_stl(tris: &[[[f32; 3]; 3]]) -> Vec<u8> {
        let mut b = vec![0u8; 80];
        b.extend((tris.len() as u32).to_le_bytes());
        for t in tris {
            b.extend([0u8; 12]);
            for v in t {
                for x in v {
                    b.extend(x.to_le_bytes());
                }
            }
            b.extend([0u8; 2]);
        }
        b
    }

    #[test]
    fn binary_stl_vertices_scaled_and_shared_once() {
        let b = binary_stl(&[
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        ]);
        let p = read_mesh_points(&b, "a.STL", [0.001, 0.001, 0.001]).unwrap();
        assert_eq!(p.len(), 4);
        assert_eq!(p[3], [0.0, 0.0, 0.001]);
        let err = read_mesh_points(&b[..100], "a.stl", [1.0; 3]).unwrap_err();
        assert!(err.contains("neither a binary STL"), "{err}");
        let err = read_mesh_points(b"", "m.stl", [1.0; 3]).unwrap_err();
        assert!(err.contains("the file is empty"), "{err}");
    }

    #[test]
    fn obj_and_refusals() {
        let p = read_mesh_points(b"# c\nv 1 2 3\nv 4 5 6 1\nf 1 2 2\n", "m.obj", [1.0; 3]).unwrap();
        assert_eq!(p, vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
        let err = read_mesh_points(b"", "m.dae", [1.0; 3]).unwrap_err();
        assert!(err.contains("only STL and OBJ"), "{err}");
        let err = read_mesh_points(b"v 1 nan 3\n", "m.obj", [1.0; 3]).unwrap_err();
        assert!(err.contains("not finite"), "{err}");
        let err = read_mesh_points(b"v 1 x 3\n", "m.obj", [1.0; 3]).unwrap_err();
        assert!(err.contains("not three numbers"), "{err}");
    }

    #[test]
    fn package_paths_found_by_folder_name() {
        let dir = std::env::temp_dir().join(format!("strata_pkg_{}", std::process::id()));
        let urdf_dir = dir.join("my_hand").join("robots");
        std::fs::create_dir_all(dir.join("my_hand").join("meshes")).unwrap();
        std::fs::create_dir_all(&urdf_dir).unwrap();
        std::fs::write(dir.join("my_hand/meshes/a.stl"), "solid a\nendsolid a\n").unwrap();
        let p = mesh_path("package://my_hand/meshes/a.stl", &urdf_dir).unwrap();
        assert!(p.ends_with("my_hand/meshes/a.stl"));
        let err = mesh_path("package://other/meshes/a.stl", &urdf_dir).unwrap_err();
        assert!(err.contains("no folder `other`"), "{err}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
