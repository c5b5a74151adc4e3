//! Golden files of generated code (insta snapshots in `tests/snapshots/`, printed as a diff when
//! they change): a smooth system, a stratified one, a spec that uses every supported function
//! and operator, the biped's extended system, and a hand's complete module. Review changes
//! with `cargo insta review` or accept them with `INSTA_UPDATE=always cargo test -p lie-codegen`.

use lie_core::system::System;
use std::path::Path;

fn check(spec: &str, degree: usize) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = root.join("../examples/specs").join(format!("{spec}.toml"));
    let sys = System::from_file(&path).unwrap();
    let label = format!("{spec}.toml");
    let a = lie_codegen::generate(&sys, degree, &label).unwrap().source;
    let b = lie_codegen::generate(&sys, degree, &label).unwrap().source;
    assert_eq!(a, b, "{spec}: generation is not deterministic");
    // a fresh parse of the spec must give the same bytes too
    let sys2 = System::from_file(&path).unwrap();
    assert_eq!(
        a,
        lie_codegen::generate(&sys2, degree, &label).unwrap().source
    );
    insta::assert_snapshot!(format!("{spec}_k{degree}"), a);
}

#[test]
fn smooth_system_snapshot() {
    check("unicycle", 3);
}

#[test]
fn stratified_system_snapshot() {
    check("walker", 1);
}

#[test]
fn every_function_and_operator_snapshot() {
    check("all_functions", 2);
}

#[test]
fn stratified_extended_system_snapshot() {
    // the biped's extended system on its bottom stratum (generators from two strata and their
    // bracket), as `Config` writes it to `biped_extended.rs`
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let sys = lie_codegen::load(&root.join("../examples/specs/biped.toml"))
        .unwrap()
        .system()
        .unwrap();
    let ext = lie_core::stratified::StratifiedExtension::new(&sys, None).unwrap();
    let a = lie_codegen::generate(&ext.system, 2, "biped.toml")
        .unwrap()
        .source;
    let b = lie_codegen::generate(&ext.system, 2, "biped.toml")
        .unwrap()
        .source;
    assert_eq!(a, b);
    insta::assert_snapshot!("biped_extended_k2", a);
}

#[test]
fn hand_module_snapshot() {
    // the whole planner of a hand: strata, extended system, layout, geometry, hand, task,
    // planner() — deterministic, at the degree found
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let spec = root.join("../examples/specs/ellipsoid_hand.toml");
    let a = lie_codegen::generate_spec(&spec, None).unwrap();
    let b = lie_codegen::generate_spec(&spec, None).unwrap();
    assert_eq!(a.source, b.source, "generation is not deterministic");
    assert_eq!(a.degree, 1);
    syn::parse_file(&a.source).unwrap();
    insta::assert_snapshot!("ellipsoid_hand_module", a.source);
}

#[test]
fn hand_spec_generates_through_config() {
    // a hand spec goes through the same build-script flow: one complete module
    let out = std::env::temp_dir().join(format!("lie-codegen-hand-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let written = lie_codegen::Config::new()
        .system(root.join("../examples/specs/ellipsoid_hand.toml"))
        .out_dir(&out)
        .compile()
        .unwrap();
    let names: Vec<String> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["ellipsoid_hand.rs"]);
    let text = std::fs::read_to_string(&written[0]).unwrap();
    for item in [
        "pub struct EllipsoidHand;",
        "pub struct EllipsoidHandExtended;",
        "pub struct EllipsoidHandGeometry;",
        "pub fn layout()",
        "pub fn hand()",
        "pub fn task()",
        "pub fn planner() -> ::planner::hand::HandPlanner",
        "pub const DEGREE: usize = 1;",
    ] {
        assert!(text.contains(item), "missing `{item}`");
    }
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn a_wrong_degree_is_an_error_naming_the_right_one() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // a hand plans at the least degree of stratified manipulability
    let hand = root.join("../examples/specs/egg_hand.toml");
    let e = lie_codegen::generate_spec(&hand, Some(3))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bracket degree 3") && e.contains("use .degree(1)"),
        "{e}"
    );
    // a smooth system below its least degree (the car with two trailers needs 4)
    let car = root.join("../examples/specs/car_two_trailers.toml");
    let e = lie_codegen::generate_spec(&car, Some(3))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("is too low") && e.contains("use .degree(4)"),
        "{e}"
    );
    // and without a degree the least is found
    assert_eq!(lie_codegen::generate_spec(&car, None).unwrap().degree, 4);
    assert_eq!(lie_codegen::generate_spec(&hand, None).unwrap().degree, 1);
    // above the least is fine for a smooth system
    assert_eq!(lie_codegen::generate_spec(&car, Some(5)).unwrap().degree, 5);
}

#[test]
fn every_example_spec_finds_its_least_degree() {
    // the degree search against the degrees known by hand: unicycle and car need one
    // bracket, the chained forms n − 2, the trailers 4
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/specs");
    for (spec, least) in [
        ("unicycle", 2),
        ("brockett", 2),
        ("car", 3),
        ("car_one_trailer", 4),
        ("car_two_trailers", 4),
        ("chained4", 3),
        ("chained5", 4),
        ("chained6", 5),
        ("biped", 2),
        ("walker", 1),
        ("egg_hand", 1),
        ("ellipsoid_hand", 1),
    ] {
        let spec_path = root.join(format!("{spec}.toml"));
        let loaded = lie_codegen::load(&spec_path).unwrap();
        let found = lie_codegen::resolve_degree(&loaded, spec, None).unwrap();
        assert_eq!(found, least, "{spec}");
    }
}

#[test]
fn divisions_by_parameters_become_one_reciprocal_each() {
    // the hitch lengths d1, d2 divide throughout the trailers' brackets: one `1.0 / p[j]`
    // each per function, products after
    check("car_two_trailers", 3);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let sys = System::from_file(&root.join("../examples/specs/car_two_trailers.toml")).unwrap();
    let g = lie_codegen::generate(&sys, 3, "car_two_trailers.toml").unwrap();
    let (_, extended) = g.ops.iter().find(|(f, _)| *f == "extended").unwrap();
    assert_eq!(extended.div, 2, "{extended}");
}

#[test]
fn a_hand_on_joint_servos_carries_their_gains_and_dynamics() {
    // the Allegro on its servos: the generated hand() holds the spec's [servo], the joints'
    // own armature and damping included, as Rust that parses
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let spec = root.join("../examples/hands/allegro/sphere_servo.toml");
    let g = lie_codegen::generate_spec(&spec, None).unwrap();
    syn::parse_file(&g.source).unwrap();
    let flat: String = g.source.split_whitespace().collect();
    for want in [
        "::planner::hand::Servo{kp:0.75f64,kd:0.019f64,torque_limit:Some(0.7f64),",
        "dynamics:::planner::hand::JointDynamics{armature:0.0003f64,damping:0.01f64,},",
    ] {
        let at = flat
            .find("hand::Servo{")
            .map_or("", |i| &flat[i..(i + 200).min(flat.len())]);
        assert!(flat.contains(want), "missing `{want}` in `{at}`");
    }
}
