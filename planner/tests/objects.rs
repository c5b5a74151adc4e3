//! Objects beyond smooth round charts (issue 25, item 5): a cube planned as a smoothed
//! manifold whose contacts are kept below a maximum curvature (examples/specs/cube_hand.toml).

use planner::hand::{HandError, HandPlanner, HandSpec};
use std::path::Path;

fn cube_text() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/specs/cube_hand.toml");
    std::fs::read_to_string(path).unwrap()
}

fn planner(text: &str) -> Result<HandPlanner, HandError> {
    HandPlanner::from_spec(&HandSpec::from_toml(text, "cube_hand.toml")?)
}

#[test]
fn curvature_is_the_surfaces() {
    // a sphere curves by 1/a everywhere
    let allegro =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/hands/allegro/sphere.toml");
    let sphere = HandPlanner::from_spec(&HandSpec::from_file(&allegro).unwrap()).unwrap();
    for (u, v) in [(0.0, 0.0), (0.7, -2.0), (-1.2, 3.0)] {
        let k = sphere.model().surface.curvature(u, v);
        assert!((k - 1.0 / 0.035).abs() < 1e-4 / 0.035, "{k}");
    }
    // the cube: flat at a face centre, sharply curved at an edge (the chart's v = 0, ±π/2, π
    // are face centres, ±π/4, ±3π/4 the vertical edges; the chart turns them 45° in the world)
    let cube = planner(&cube_text()).unwrap();
    let s = &cube.model().surface;
    // (0 exactly; the central differences of the normal leave ~1e-5)
    let face = s.curvature(0.0, 0.0);
    assert!(face < 1e-3, "{face}");
    assert!(s.curvature(0.0, std::f64::consts::FRAC_PI_4) > 5.0);
}

#[test]
fn the_cube_turns_by_two_pi_on_its_faces() {
    let p = planner(&cube_text()).unwrap();
    let plan = p.plan(&p.task().unwrap()).unwrap();
    let hand = &p.model().hand;
    assert!(plan.rotation_error < 1e-9, "{}", plan.rotation_error);
    assert!(plan.mu_max * hand.safety <= hand.mu);
    // every contact on a face: far below the limit of 3 and the edges' 5.7
    assert!(
        plan.contact_curvature > 0.0 && plan.contact_curvature < 0.2,
        "{}",
        plan.contact_curvature
    );
    // and MuJoCo's convex hull is the cube
    assert!(planner::hand::mjcf::check_convex(p.model()).is_ok());
}

#[test]
fn a_finger_on_an_edge_is_refused() {
    // in 16 pieces of 22.5°, the object turns by 45° after two: a ray meets it on an edge
    let text = cube_text().replace("subsegments = 12", "subsegments = 16");
    let p = planner(&text).unwrap();
    let err = p.plan(&p.task().unwrap()).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, HandError::Curvature { .. }), "{msg}");
    assert!(msg.contains("more than max_curvature 3"), "{msg}");
    // without the limit the same plan runs its fingers over the edges
    let free = planner(&text.replace("max_curvature = 3.0\n", "")).unwrap();
    assert!(free.plan(&free.task().unwrap()).is_ok());
    // a limit that is not a positive number is refused by name
    let bad = cube_text().replace("max_curvature = 3.0", "max_curvature = -1.0");
    let err = HandSpec::from_toml(&bad, "cube_hand.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("object max_curvature"), "{err}");
}

#[test]
fn a_rounded_cube_is_convex_for_the_mujoco_export() {
    // a cube with rounded edges as a radial superellipsoid, |x|^p + |y|^p + |z|^p = a^p over
    // the sphere's chart (p = 9.5 with `abs`, or an even p = 10 without: flat faces, edges
    // rounded): its flat faces made the old
    // test against each grid triangle's plane refuse it; every surface point lies on the
    // convex hull, so it is accepted — written with powers of `abs`, and with even powers
    let d = ["cos(u) * cos(v)", "cos(u) * sin(v)", "sin(u)"];
    let norm_abs = "(abs(cos(u) * cos(v)).powf(9.5) + abs(cos(u) * sin(v)).powf(9.5) + abs(sin(u)).powf(9.5)).powf(1.0 / 9.5)";
    let norm_even =
        "((cos(u) * cos(v)).powi(10) + (cos(u) * sin(v)).powi(10) + sin(u).powi(10)).powf(0.1)";
    let egg = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/specs/egg_hand.toml"),
    )
    .unwrap();
    for norm in [norm_abs, norm_even] {
        let mut text = egg.clone();
        for (k, old) in [
            "(1 + u / PI) * cos(u) * cos(v)",
            "(1 + u / PI) * cos(u) * sin(v)",
        ]
        .iter()
        .enumerate()
        {
            text = text.replace(old, &format!("1.2 * {} / {norm}", d[k]));
        }
        text = text.replace("\"1.5 * sin(u)\"", &format!("\"1.2 * {} / {norm}\"", d[2]));
        assert_eq!(text.matches(norm).count(), 3);
        let spec = HandSpec::from_toml(&text, "cube.toml").unwrap();
        let model = planner::hand::HandModel::from_spec(&spec);
        let (vs, _) = planner::hand::mjcf::check_convex(&model).unwrap();
        // the faces are flat: a face centre is 1.2 from the centre, an edge point farther
        let r = |v: &[f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        assert!(vs.iter().map(r).fold(0.0, f64::max) > 1.3);
        if norm == norm_even {
            // and the egg's fingers turn it by 2π about the task's axis
            let planner = HandPlanner::from_spec(&spec).unwrap();
            let plan = planner.plan(&planner.task().unwrap()).unwrap();
            assert!(plan.rotation_error < 1e-9, "{}", plan.rotation_error);
            assert!(plan.mu_max * model.hand.safety <= model.hand.mu);
        }
    }
}

#[test]
fn the_surface_point_alone_has_the_charts_bits() {
    // `Surface::point` evaluates only c(u, v)'s nodes (what the distance searches call most):
    // the same operations as the full chart, so the same bits — on the cube's superellipsoid
    // (abs powers) and the egg's chart
    let egg = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/specs/egg_hand.toml");
    let egg = HandPlanner::from_spec(&HandSpec::from_file(&egg).unwrap()).unwrap();
    let cube = planner(&cube_text()).unwrap();
    for p in [&egg, &cube] {
        let s = &p.model().surface;
        for k in 0..200 {
            let (u, v) = (-1.4 + 0.014 * k as f64, -3.1 + 0.031 * k as f64);
            let (c, _, _) = s.chart(u, v);
            let q = s.point(u, v);
            assert_eq!(
                [c.x.to_bits(), c.y.to_bits(), c.z.to_bits()],
                [q.x.to_bits(), q.y.to_bits(), q.z.to_bits()],
                "at ({u}, {v})"
            );
        }
    }
}

/// The shape the MJCF export gives the object of spec `file` with its surface replaced by
/// `surface` (three expressions) where given.
fn mujoco_shape(file: &str, surface: Option<&str>) -> planner::hand::mjcf::ObjectShape {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples")
        .join(file);
    let mut text = std::fs::read_to_string(&path).unwrap();
    if let Some(s) = surface {
        let start = text.find("surface = [").unwrap();
        let end = start + text[start..].find('\n').unwrap();
        text.replace_range(start..end, &format!("surface = [{s}]"));
    }
    let spec = HandSpec::from_toml(&text, &path.to_string_lossy()).unwrap();
    planner::hand::mjcf::ObjectShape::of(&planner::hand::HandModel::from_spec(&spec)).unwrap()
}

#[test]
fn mujoco_gets_the_exact_sphere_or_ellipsoid_where_the_object_is_one() {
    use planner::hand::mjcf::ObjectShape;
    // the Allegro's ball (its chart without the poles): MuJoCo's sphere of radius a
    match mujoco_shape("hands/allegro/sphere.toml", None) {
        ObjectShape::Sphere { centre, radius } => {
            assert!((radius - 0.035).abs() < 1e-15, "{radius}");
            assert_eq!(centre, [0.0; 3]);
        }
        other => panic!("{other:?}"),
    }
    // the ellipsoid: its three semi-axes
    match mujoco_shape("specs/ellipsoid_hand.toml", None) {
        ObjectShape::Ellipsoid { centre, axes } => {
            for (a, want) in axes.iter().zip([1.2, 0.9, 0.8]) {
                assert!((a - want).abs() < 1e-12, "{axes:?}");
            }
            assert!(centre.iter().all(|c| c.abs() < 1e-12), "{centre:?}");
        }
        other => panic!("{other:?}"),
    }
    // a ball off the object's origin: its centre found
    let off = r#""0.01 + a * cos(u) * cos(v)", "a * cos(u) * sin(v)", "-0.02 + a * sin(u)""#;
    match mujoco_shape("hands/allegro/sphere.toml", Some(off)) {
        ObjectShape::Sphere { centre, radius } => {
            assert!((radius - 0.035).abs() < 1e-12, "{radius}");
            assert!((centre[0] - 0.01).abs() < 1e-12 && (centre[2] + 0.02).abs() < 1e-12);
            assert!(centre[1].abs() < 1e-12, "{centre:?}");
        }
        other => panic!("{other:?}"),
    }
    // the egg, the cube, a sphere dented by one part in a million and a dome (the upper half
    // of the ball's chart: it lies on the sphere, but is not all of it) stay meshes
    let dented =
        r#""a * (1 + 1e-6 * cos(3 * v)) * cos(u) * cos(v)", "a * cos(u) * sin(v)", "a * sin(u)""#;
    let dome = r#""a * cos(0.75 + u / 2) * cos(v)", "a * cos(0.75 + u / 2) * sin(v)", "a * sin(0.75 + u / 2)""#;
    for (file, surface) in [
        ("specs/egg_hand.toml", None),
        ("specs/cube_hand.toml", None),
        ("hands/allegro/sphere.toml", Some(dented)),
        ("hands/allegro/sphere.toml", Some(dome)),
    ] {
        let shape = mujoco_shape(file, surface);
        assert!(matches!(shape, ObjectShape::Mesh(_)), "{file}: {shape:?}");
    }
}
