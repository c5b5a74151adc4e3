//! The crate layout promises: a user who needs only the free Lie algebra (BCH, bases,
//! coordinates) compiles lie-core without syn, toml, serde or nalgebra.

use std::process::Command;

#[test]
fn lie_core_without_default_features_compiles_no_parser_or_linear_algebra() {
    let out = Command::new(env!("CARGO"))
        .args([
            "tree",
            "-p",
            "lie-core",
            "--no-default-features",
            "-e",
            "normal,build",
        ])
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let tree = String::from_utf8_lossy(&out.stdout);
    assert!(tree.contains("num-rational"), "{tree}");
    for dep in ["syn ", "toml ", "serde ", "nalgebra ", "proc-macro2 "] {
        assert!(
            !tree.contains(dep),
            "lie-core --no-default-features depends on {dep}:\n{tree}"
        );
    }
}
