//! `strata check` and `strata gen` read every kind of spec through the one loader
//! (`lie_codegen::load`): smooth, stratified, and hand specs.

use std::process::Command;

fn strata(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_strata"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const EGG: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../examples/specs/egg_hand.toml"
);

#[test]
fn check_reports_a_hands_stratified_manipulability() {
    let (code, out, err) = strata(&["check", EGG]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("(stratified)") && out.contains("stratified manipulable"),
        "{out}"
    );
}

#[test]
fn gen_prints_a_hands_modules() {
    let (code, out, err) = strata(&["gen", EGG, "-k", "1"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("// ===== egg_hand.rs =====")
            && out.contains("// ===== egg_hand_extended.rs =====")
    );
    assert!(
        out.contains("impl ::lie_core::eval::SystemEval for EggHandExtended"),
        "{}",
        &out[..out.len().min(2000)]
    );
}
