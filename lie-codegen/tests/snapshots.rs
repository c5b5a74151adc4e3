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
