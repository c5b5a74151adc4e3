//! Collision geometry from the URDF (issue 25, item 4): the links' and the palm's shapes are
//! what the plan is checked with — against the object and against each other — and a mesh is
//! its convex hull.

use planner::hand::{HandError, HandPlanner, HandSpec};
use std::path::{Path, PathBuf};

fn allegro_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/hands/allegro")
}

/// The Allegro sphere spec with `edit` applied to its text, written beside a copy of the URDF
/// with `urdf_edit` applied (in a fresh folder under the target directory).
fn variant(
    name: &str,
    edit: &dyn Fn(String) -> String,
    urdf_edit: &dyn Fn(String) -> String,
) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("collision_{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let spec = std::fs::read_to_string(allegro_dir().join("sphere.toml")).unwrap();
    let urdf = std::fs::read_to_string(allegro_dir().join("allegro_hand_right.urdf")).unwrap();
    std::fs::write(dir.join("allegro_hand_right.urdf"), urdf_edit(urdf)).unwrap();
    let path = dir.join("sphere.toml");
    std::fs::write(&path, edit(spec)).unwrap();
    path
}

fn planner(path: &Path) -> Result<HandPlanner, HandError> {
    HandPlanner::from_spec(&HandSpec::from_file(path).unwrap())
}

/// A binary STL of the box `size` centred at `centre` (12 triangles).
fn box_stl(size: [f32; 3], centre: [f32; 3]) -> Vec<u8> {
    let corner = |k: usize| -> [f32; 3] {
        std::array::from_fn(|i| {
            centre[i] + size[i] / 2.0 * if k >> i & 1 == 1 { 1.0 } else { -1.0 }
        })
    };
    // two triangles per face (orientation does not matter for a hull)
    let faces = [
        [0, 1, 3, 2],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 3, 7, 6],
        [0, 2, 6, 4],
        [1, 3, 7, 5],
    ];
    let mut b = vec![0u8; 80];
    b.extend(12u32.to_le_bytes());
    for f in faces {
        for t in [[f[0], f[1], f[2]], [f[0], f[2], f[3]]] {
            b.extend([0u8; 12]);
            for v in t {
                for x in corner(v) {
                    b.extend(x.to_le_bytes());
                }
            }
            b.extend([0u8; 2]);
        }
    }
    b
}

#[test]
fn the_plan_is_checked_with_the_links_and_palm_shapes() {
    let p = planner(&allegro_dir().join("sphere.toml")).unwrap();
    let plan = p.plan(&p.task().unwrap()).unwrap();
    // every link's box clears the sphere, and so does the palm's box
    let least = plan.clearance.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(least > 0.0 && least < 0.01, "clearance {least}");
    assert!(
        plan.palm_clearance > 0.03 && plan.palm_clearance < 0.05,
        "{}",
        plan.palm_clearance
    );
    assert!(plan.finger_distance > 0.0, "{}", plan.finger_distance);
    for f in &plan.frames {
        let (d, _, _) = p.model().hand_distance(&f.joints);
        assert!(d >= plan.finger_distance - 1e-12);
    }
}

#[test]
fn a_side_contact_is_refused_for_the_distal_box() {
    // past the sphere's side toward the thumb, the index fingertip touches with the side of
    // its distal link, whose box is wider than the tip sphere: refused, naming that link
    // (lines through the joints missed it)
    let path = variant(
        "side",
        &|s| s.replace("ray = [-0.2, 1.0, 0.0]", "ray = [0.6, 1.0, 0.0]"),
        &|u| u,
    );
    let err = planner(&path)
        .unwrap()
        .plan(&planner(&path).unwrap().task().unwrap())
        .unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, HandError::Collision { .. }), "{msg}");
    assert!(
        msg.contains("finger `index`") && msg.contains("link_3.0 inside the object"),
        "{msg}"
    );
}

#[test]
fn fingers_are_apart_by_their_boxes() {
    let p = planner(&allegro_dir().join("sphere.toml")).unwrap();
    let model = p.model();
    // index and middle straight, side by side: their boxes (27.5 mm wide, knuckles 43.5 mm
    // apart, the index splayed 5°) leave about 16 mm
    let zero = vec![0.0; 4];
    let (d, a, b) = model.finger_pair_distance(0, &zero, 1, &zero);
    assert!(d > 0.012 && d < 0.017, "{d} between {a} and {b}");
    let zero: Vec<Vec<f64>> = (0..4).map(|_| vec![0.0; 4]).collect();
    // the index turned about its long axis toward the middle finger, and the middle one
    // toward it, both bent: their boxes overlap
    let mut bent = zero.clone();
    bent[0] = vec![-0.47, 1.6, 1.7, 1.6];
    bent[1] = vec![0.47, 1.6, 1.7, 1.6];
    let (d, a, b) = model.finger_pair_distance(0, &bent[0], 1, &bent[1]);
    assert!(d < 0.0, "{d} between {a} and {b}");
    // (so curled, the fingers enter the palm too: the check names what overlaps most)
    let err = model.fingers_apart(&bent, "in the test").unwrap_err();
    assert!(err.to_string().contains("touch in the test"), "{err}");
}

#[test]
fn a_mesh_is_its_convex_hull() {
    // the index finger's distal box as an STL mesh in a description package beside the URDF,
    // named `package://…` as published URDFs do: the same clearance as the box
    let path = variant("mesh", &|s| s, &|u| {
        let link = u.find("<link name=\"link_3.0\">").unwrap();
        let box_at = link
            + u[link..]
                .find("<box size=\"0.0196 0.0275 0.0157\"/>")
                .unwrap();
        let origin = link
            + u[link..]
                .find("<origin xyz=\"0 0 0.00785\" rpy=\"0 0 0\"/><geometry>")
                .unwrap();
        let mut u = u;
        u.replace_range(box_at..box_at + "<box size=\"0.0196 0.0275 0.0157\"/>".len(), "<mesh filename=\"package://allegro_meshes/meshes/link_3.0.stl\" scale=\"0.001 0.001 0.001\"/>");
        u.replace_range(
            origin..origin + "<origin xyz=\"0 0 0.00785\" rpy=\"0 0 0\"/>".len(),
            "<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>",
        );
        u
    });
    let meshes = path.parent().unwrap().join("allegro_meshes/meshes");
    std::fs::create_dir_all(&meshes).unwrap();
    // in millimetres, scaled by the URDF's `scale`
    std::fs::write(
        meshes.join("link_3.0.stl"),
        box_stl([19.6, 27.5, 15.7], [0.0, 0.0, 7.85]),
    )
    .unwrap();
    let mesh = planner(&path).unwrap();
    let boxed = planner(&allegro_dir().join("sphere.toml")).unwrap();
    let k = &mesh.model().hand.kinematics[0];
    let hull = k.shapes.iter().find(|s| s.link == "link_3.0").unwrap();
    assert!(
        matches!(hull.shape.geometry, strata_spec::collision::Geometry::Hull { ref points } if points.len() == 8)
    );
    let (a, b) = (
        mesh.plan(&mesh.task().unwrap()).unwrap(),
        boxed.plan(&boxed.task().unwrap()).unwrap(),
    );
    for (x, y) in a.clearance.iter().zip(&b.clearance) {
        // f32 vertices: the same to their precision
        assert!((x - y).abs() < 1e-6, "{x} against {y}");
    }
    // a missing mesh is named with where it was looked for
    let path = variant("missing", &|s| s, &|u| {
        u.replacen(
            "<box size=\"0.0196 0.0275 0.0157\"/>",
            "<mesh filename=\"package://nowhere/m.stl\"/>",
            1,
        )
    });
    let err = HandSpec::from_file(&path).unwrap_err().to_string();
    assert!(err.contains("no folder `nowhere`"), "{err}");
}

#[test]
fn each_fingertip_has_its_own_radius() {
    // the thumb's tip sphere made larger in the URDF (13 mm), the ring finger's radius given
    // in the spec (12.5 mm): each finger plans with its own — its fingertip's centre is its
    // radius off the surface along the normal
    let path = variant(
        "radii",
        &|s| {
            s.replace(
                "tip_link = \"link_11.0_tip\"",
                "tip_link = \"link_11.0_tip\"\nradius = 0.0125",
            )
        },
        &|u| {
            let at = u.find("<link name=\"link_15.0_tip\">").unwrap();
            let mut u = u;
            let sphere = at + u[at..].find("<sphere radius=\"0.012\"/>").unwrap();
            u.replace_range(
                sphere..sphere + "<sphere radius=\"0.012\"/>".len(),
                "<sphere radius=\"0.013\"/>",
            );
            u
        },
    );
    let spec = HandSpec::from_file(&path).unwrap();
    let radii: Vec<f64> = spec.hand.fingers.iter().map(|f| f.radius).collect();
    assert_eq!(radii, vec![0.012, 0.012, 0.0125, 0.013]);
    let p = HandPlanner::from_spec(&spec).unwrap();
    let model = p.model();
    let x = model.nominal_state().unwrap();
    for (i, r) in radii.iter().enumerate() {
        let s = planner::hand::Hand::finger_state(i);
        let (c, _) = model.surface(x[s], x[s + 1]);
        let tip = model.tip_object(&x, i);
        let d = (nalgebra::Vector3::from(tip) - nalgebra::Vector3::from(c)).norm();
        assert!((d - r).abs() < 1e-12, "finger {i}: {d} against {r}");
    }
    let plan = p.plan(&p.task().unwrap()).unwrap();
    assert!(plan.rotation_error < 1e-9);
    // a negative radius is refused by name
    let bad = variant(
        "bad_radius",
        &|s| {
            s.replace(
                "tip_link = \"link_11.0_tip\"",
                "tip_link = \"link_11.0_tip\"\nradius = -0.01",
            )
        },
        &|u| u,
    );
    let err = HandSpec::from_file(&bad).unwrap_err().to_string();
    assert!(
        err.contains("finger `ring` radius") && err.contains("zero or positive"),
        "{err}"
    );
}

/// A binary STL whose vertices are `points` (three to a facet; a hull needs only the points).
fn points_stl(points: &[[f32; 3]]) -> Vec<u8> {
    let mut p = points.to_vec();
    while !p.len().is_multiple_of(3) {
        p.push(points[0]);
    }
    let mut b = vec![0u8; 80];
    b.extend((p.len() as u32 / 3).to_le_bytes());
    for t in p.chunks(3) {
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

/// A fingertip mesh of the thumb's last link: a cylinder of radius `r` along z from the joint
/// to `z = l`, closed by a hemisphere there (in millimetres).
fn fingertip_points(r: f32, l: f32) -> Vec<[f32; 3]> {
    let mut p = Vec::new();
    for i in 0..48 {
        let a = std::f32::consts::TAU * i as f32 / 48.0;
        for j in 0..=8 {
            p.push([r * a.cos(), r * a.sin(), l * j as f32 / 8.0]);
        }
        for j in 1..=12 {
            let b = std::f32::consts::FRAC_PI_2 * j as f32 / 12.0;
            p.push([
                r * b.cos() * a.cos(),
                r * b.cos() * a.sin(),
                l + r * b.sin(),
            ]);
        }
    }
    p
}

/// The thumb's last link `link_15.0` given a fingertip mesh (radius 12 mm, its end centred where
/// the URDF's tip sphere is, 42.3 mm out), and the thumb's `tip_link` that link.
fn mesh_thumb(name: &str, points: &[[f32; 3]]) -> PathBuf {
    let path = variant(
        name,
        &|s| s.replace("tip_link = \"link_15.0_tip\"", "tip_link = \"link_15.0\""),
        &|u| {
            u.replacen(
                "<collision><origin xyz=\"0 0 0.01565\" rpy=\"0 0 0\"/><geometry><box size=\"0.0196 0.0275 0.0313\"/></geometry></collision>",
                "<collision><geometry><mesh filename=\"thumb_tip.stl\" scale=\"0.001 0.001 0.001\"/></geometry></collision>",
                1,
            )
        },
    );
    std::fs::write(path.with_file_name("thumb_tip.stl"), points_stl(points)).unwrap();
    path
}

#[test]
fn a_mesh_fingertip_gets_a_fitted_sphere() {
    // the thumb touches with its last link's mesh: its fingertip sphere is fitted to the
    // mesh's rounded end — the URDF's own tip sphere, to the mesh's faceting — and plans
    let path = mesh_thumb("fitted_tip", &fingertip_points(12.0, 42.3));
    let spec = HandSpec::from_file(&path).unwrap();
    let thumb = &spec.hand.fingers[3];
    let fit = thumb.tip_fit.as_ref().expect("the thumb's tip is fitted");
    assert!((fit.radius - 0.012).abs() < 2e-4, "{fit:?}");
    for (c, e) in fit.centre.iter().zip([0.0, 0.0, 0.0423]) {
        assert!((c - e).abs() < 3e-4, "{fit:?}");
    }
    assert!(fit.deviation < 3e-4, "{fit:?}");
    assert_eq!(thumb.radius, fit.radius);
    assert!(spec.hand.fingers[..3].iter().all(|f| f.tip_fit.is_none()));
    let p = HandPlanner::from_spec(&spec).unwrap();
    let plan = p.plan(&p.task().unwrap()).unwrap();
    assert!(plan.rotation_error < 1e-9, "{}", plan.rotation_error);
    // in MuJoCo the thumb touches with its own mesh; the planner's sphere is only shown
    let traj = p.trajectory(&plan, 5.0).unwrap();
    let xml = planner::hand::mjcf::model_xml(p.model(), &traj).unwrap();
    assert!(
        xml.contains("<geom name=\"thumb\" type=\"mesh\""),
        "the thumb's mesh touches"
    );
    assert!(xml.contains("name=\"thumb_planned\" contype=\"0\" conaffinity=\"0\""));
    assert!(xml.contains("<geom name=\"index\" type=\"sphere\""));
}

#[test]
fn a_flat_fingertip_is_refused_by_name() {
    // a box-ended link is not like a sphere at its end: the error names the finger and link
    let corners: Vec<[f32; 3]> = (0..8)
        .map(|k| {
            let s = |i: usize, h: f32| if k >> i & 1 == 1 { h } else { -h };
            [s(0, 12.0), s(1, 12.0), 21.15 + s(2, 21.15)]
        })
        .collect();
    let path = mesh_thumb("flat_tip", &corners);
    let err = HandSpec::from_file(&path).unwrap_err().to_string();
    assert!(
        err.contains("finger `thumb` tip_link")
            && err.contains("link `link_15.0` has no collision sphere")
            && err.contains("not like a sphere"),
        "{err}"
    );
    // with the contact point and radius given, the same link plans
    let given = variant(
        "flat_tip_given",
        &|s| {
            s.replace(
                "tip_link = \"link_15.0_tip\"",
                "tip_link = \"link_15.0\"\ncontact = [0.0, 0.0, 0.0423]\nradius = 0.012",
            )
        },
        &|u| u,
    );
    let spec = HandSpec::from_file(&given).unwrap();
    assert!(spec.hand.fingers[3].tip_fit.is_none());
}
