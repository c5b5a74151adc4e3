//! Golden files of generated code: a smooth system, a stratified one, and a spec that uses
//! every supported function and operator. Regenerate with `UPDATE_SNAPSHOTS=1 cargo test -p lie-codegen`.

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
    let golden = root
        .join("tests/snapshots")
        .join(format!("{spec}_k{degree}.rs"));
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        std::fs::write(&golden, &a).unwrap();
    }
    let want = std::fs::read_to_string(&golden)
        .unwrap_or_else(|_| panic!("missing {}; run with UPDATE_SNAPSHOTS=1", golden.display()));
    assert!(
        a == want,
        "{spec}: generated code differs from {}",
        golden.display()
    );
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
    let sys = lie_codegen::load(&root.join("../examples/specs/biped.toml")).unwrap();
    let ext = lie_core::stratified::StratifiedExtension::new(&sys, None).unwrap();
    let a = lie_codegen::generate(&ext.system, 2, "biped.toml")
        .unwrap()
        .source;
    let b = lie_codegen::generate(&ext.system, 2, "biped.toml")
        .unwrap()
        .source;
    assert_eq!(a, b);
    let golden = root.join("tests/snapshots/biped_extended_k2.rs");
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        std::fs::write(&golden, &a).unwrap();
    }
    let want = std::fs::read_to_string(&golden).expect("run with UPDATE_SNAPSHOTS=1");
    assert!(a == want, "differs from {}", golden.display());
}

#[test]
fn hand_spec_generates_through_config() {
    // a hand spec goes through the same build-script flow: strata and extended system
    let out = std::env::temp_dir().join(format!("lie-codegen-hand-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let written = lie_codegen::Config::new()
        .system(root.join("../examples/specs/ellipsoid_hand.toml"))
        .degree(1)
        .out_dir(&out)
        .compile()
        .unwrap();
    let names: Vec<String> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["ellipsoid_hand.rs", "ellipsoid_hand_extended.rs"]);
    let text = std::fs::read_to_string(&written[1]).unwrap();
    assert!(text.contains("pub struct EllipsoidHandExtended;"));
    syn::parse_file(&text).unwrap();
    std::fs::remove_dir_all(&out).ok();
}
