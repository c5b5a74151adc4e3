//! A user's crate outside the workspace (`tests/external`, path dependencies only) generates
//! a planner for a hand spec in its build.rs and plans with it in five lines; the spec is
//! removed after the build and the program still plans — nothing is read at run time.

use std::path::Path;
use std::process::Command;

#[test]
fn an_external_crate_plans_a_hand_generated_in_build_rs() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let krate = root.join("external");
    let spec = krate.join("hand.toml");
    std::fs::copy(root.join("../examples/specs/ellipsoid_hand.toml"), &spec).unwrap();
    let target = root.join("../target/external");
    let status = Command::new(env!("CARGO"))
        .args(["build", "--quiet", "--manifest-path"])
        .arg(krate.join("Cargo.toml"))
        .env("CARGO_TARGET_DIR", &target)
        .status()
        .unwrap();
    std::fs::remove_file(&spec).unwrap();
    assert!(status.success(), "the external crate does not build");
    let out = Command::new(target.join("debug/my-hand"))
        .current_dir(std::env::temp_dir())
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // the ellipsoid hand's plan, as the workspace's own generated planner makes it
    let want = planner_summary();
    assert_eq!(text.trim(), want, "external: {text}");
}

/// The same summary from the run-time planner of the same spec.
fn planner_summary() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let p =
        planner::hand::HandPlanner::from_file(&root.join("../examples/specs/ellipsoid_hand.toml"))
            .unwrap();
    let plan = p.plan(&p.task().unwrap()).unwrap();
    format!(
        "{} segments, rotation error {:.1e}, max mu* {:.4}",
        plan.segments.len(),
        plan.rotation_error,
        plan.mu_max
    )
}
