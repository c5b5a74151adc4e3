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
    "/../../examples/specs/egg_hand.toml"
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
fn check_names_the_nominal_grasp_and_the_degree() {
    let (code, out, err) = strata(&["check", EGG]);
    assert_eq!(code, 0, "{err}");
    // the nominal grasp: fingers on their rays' contacts, not the origin of the chart
    assert!(
        out.contains("(dimension 14): rank 14 with brackets up to degree 1"),
        "{out}"
    );
}

#[test]
fn gen_prints_a_hands_whole_planner() {
    let (code, out, err) = strata(&["gen", EGG]);
    assert_eq!(code, 0, "{err}");
    for item in [
        "(hand, degree 1,",
        "impl ::lie_core::eval::SystemEval for EggHandExtended",
        "impl ::planner::hand::HandGeometry for EggHandGeometry",
        "pub fn planner() -> ::planner::hand::HandPlanner",
    ] {
        assert!(
            out.contains(item),
            "missing `{item}` in {}",
            &out[..out.len().min(2000)]
        );
    }
}

#[test]
fn gen_refuses_a_wrong_degree_for_a_hand() {
    let (code, _, err) = strata(&["gen", EGG, "-k", "3"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("bracket degree 3") && err.contains(".degree(1)"),
        "{err}"
    );
}

#[test]
fn plan_sends_a_hand_to_strata_hand() {
    let (code, _, err) = strata(&["plan", EGG, "--from", "0", "--to", "1"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("is a hand spec") && err.contains("strata hand"),
        "{err}"
    );
}

#[test]
fn hand_sends_a_system_spec_to_strata_plan() {
    let car = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/specs/car.toml");
    let (code, _, err) = strata(&["hand", car]);
    assert_eq!(code, 2);
    assert!(
        err.contains("not a hand spec") && err.contains("strata plan"),
        "{err}"
    );
}

#[test]
fn an_unknown_key_lists_the_keys_of_the_kind_read() {
    let dir = std::env::temp_dir().join(format!("strata-keys-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let hand = std::fs::read_to_string(EGG)
        .unwrap()
        .replace("[contact]", "[contact]\nfriction = 1");
    let system = "name = \"s\"\nstates = [\"x\"]\nfeilds = []\n";
    let (ph, ps) = (dir.join("hand.toml"), dir.join("system.toml"));
    std::fs::write(&ph, hand).unwrap();
    std::fs::write(&ps, system).unwrap();
    let (code, _, err) = strata(&["check", ph.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("friction") && err.contains("`mu`") && err.contains("`model`"),
        "{err}"
    );
    let (code, _, err) = strata(&["check", ps.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("feilds") && err.contains("`field`"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn hand_writes_the_joint_trajectory_and_the_mujoco_model() {
    let dir = std::env::temp_dir().join(format!("strata-robot-{}", std::process::id()));
    let traj = dir.join("joints.csv");
    let mjcf = dir.join("mujoco");
    let (code, out, err) = strata(&[
        "hand",
        EGG,
        "--rate",
        "5",
        "--trajectory",
        traj.to_str().unwrap(),
        "--mjcf",
        mjcf.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("samples at 5/s"), "{out}");
    let csv = std::fs::read_to_string(&traj).unwrap();
    assert!(
        csv.starts_with("time,t,segment,stratum,role,f1.t1"),
        "{csv:.80}"
    );
    let xml = std::fs::read_to_string(mjcf.join("hand.xml")).unwrap();
    assert!(xml.contains("<mujoco model=\"egg_hand\">") && xml.contains("cone=\"elliptic\""));
    let targets = std::fs::read_to_string(mjcf.join("targets.csv")).unwrap();
    assert_eq!(targets.lines().count(), csv.lines().count());
    let _ = std::fs::remove_dir_all(&dir);
    // a rate that is not positive is refused
    let (code, _, err) = strata(&["hand", EGG, "--rate", "0"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("sample rate (--rate) must be in (0, 10000]"),
        "{err}"
    );
}
