//! URDF import without text (issue 25, item 1): chains are built as expression nodes, so any
//! joint name works, long chains grow linearly, and mimic joints follow their leader.

mod common;

use common::egg_text;
use planner::hand::{HandPlanner, HandSpec};
use std::path::PathBuf;

/// The seed's finger (examples/specs/seed3_finger.urdf) with its joints renamed.
fn seed3_urdf(names: [&str; 3]) -> String {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/specs/seed3_finger.urdf"
    );
    let mut text = std::fs::read_to_string(path).unwrap();
    for (old, new) in ["t1", "t2", "t3"].iter().zip(names) {
        let new = new
            .replace('&', "&amp;")
            .replace('"', "&quot;")
            .replace('<', "&lt;");
        text = text.replace(&format!("name=\"{old}\""), &format!("name=\"{new}\""));
    }
    text
}

/// A scratch folder under the target directory, one per test.
fn scratch(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(test);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The egg spec with its fingers' kinematics read from `urdf` (written to `dir`).
fn egg_from_urdf(dir: &std::path::Path, stem: &str, urdf: &str, base: &str, tip: &str) -> HandSpec {
    let file = dir.join(format!("{stem}.urdf"));
    std::fs::write(&file, urdf).unwrap();
    let text = egg_text();
    let a = text.find("[[kinematics]]").unwrap();
    let b = text.find("[[finger]]").unwrap();
    let kin = format!(
        "[[kinematics]]\nname = \"seed3\"\nurdf = {{ file = {:?}, base = \"{base}\", tip = \"{tip}\" }}\n\n",
        file.display().to_string()
    );
    let spec = format!("{}{kin}{}", &text[..a], &text[b..]);
    HandSpec::from_toml(
        &spec,
        &dir.join(format!("{stem}.toml")).display().to_string(),
    )
    .unwrap_or_else(|e| panic!("{stem}: {e}"))
}

#[test]
fn any_joint_name_plans_exactly_like_t1_t2_t3() {
    let dir = scratch("names");
    let reference = egg_from_urdf(&dir, "t", &seed3_urdf(["t1", "t2", "t3"]), "base", "tip");
    let planner = HandPlanner::from_spec(&reference).unwrap();
    let task = planner.task().unwrap();
    let want = planner.plan(&task).unwrap();
    let names: [[&str; 3]; 6] = [
        ["1", "2", "3"],
        ["joint-1", "joint-2", "joint-3"],
        ["joint_0.0", "joint_1.0", "joint_2.0"],
        ["sin", "cos", "pi"],
        ["u", "v", "self"],
        ["θ₁", "a b", "x\"&<y"],
    ];
    for (k, n) in names.iter().enumerate() {
        let spec = egg_from_urdf(&dir, &format!("n{k}"), &seed3_urdf(*n), "base", "tip");
        assert_eq!(spec.hand.kinematics[0].joints, n.map(String::from), "{n:?}");
        let got = HandPlanner::from_spec(&spec).unwrap().plan(&task).unwrap();
        // bit for bit: the same segments, frames and joint angles
        assert_eq!(got.segments.len(), want.segments.len(), "{n:?}");
        assert_eq!(
            got.rotation_error.to_bits(),
            want.rotation_error.to_bits(),
            "{n:?}"
        );
        for (a, b) in got.frames.iter().zip(&want.frames) {
            assert_eq!(a.joints, b.joints, "{n:?}");
            assert_eq!(a.fingers, b.fingers, "{n:?}");
        }
    }
}

use strata_tests::urdf::long_chain;

#[test]
fn a_40_joint_chain_builds_a_linear_expression() {
    // the text path composed rotations as text: 30 joints built an 85 MB expression before it
    // was refused, 40 exhausted memory. As nodes, each joint adds a bounded number of them
    // (its rotation's and position's entries), so the pool grows linearly.
    let nodes = |n: usize| {
        let text = long_chain(n);
        let c = strata_spec::chain::urdf_chain(&text, "l0", &format!("l{n}")).unwrap();
        let mut pool = lie_core::expr::Pool::new();
        strata_spec::chain::chain_nodes(
            &mut pool,
            &c.joints,
            &["0".into(), "0".into(), "0.02".into()],
            &[],
        )
        .unwrap();
        pool.len()
    };
    let (n20, n40) = (nodes(20), nodes(40));
    eprintln!("pool nodes: 20 joints {n20}, 40 joints {n40}");
    assert!(
        n40 < 2 * n20 + 200,
        "20 joints: {n20} nodes, 40 joints: {n40}"
    );
    assert!(n40 < 10_000, "{n40} nodes for 40 joints");
}

#[test]
fn a_mimic_joint_follows_its_leader() {
    // t3 mimics t2 (multiplier −0.8, offset 0.1): the finger has two joints, and its tip is the
    // three-joint finger's at t3 = −0.8 t2 + 0.1
    let mimic = seed3_urdf(["t1", "t2", "t3"]).replace(
        "<axis xyz=\"0 -1 0\"/>",
        "<axis xyz=\"0 -1 0\"/>\n    <mimic joint=\"t2\" multiplier=\"-0.8\" offset=\"0.1\"/>",
    );
    let tip = |text: &str| {
        let c = strata_spec::chain::urdf_chain(text, "base", "tip").unwrap();
        let mut pool = lie_core::expr::Pool::new();
        let (tip, _) = strata_spec::chain::chain_nodes(
            &mut pool,
            &c.joints,
            &["0".into(), "0".into(), "0".into()],
            &[],
        )
        .unwrap();
        (c.names, pool, tip)
    };
    let (names, pool, t) = tip(&mimic);
    assert_eq!(names, ["t1", "t2"]);
    let (_, full_pool, full) = tip(&seed3_urdf(["t1", "t2", "t3"]));
    for th in [[0.3, 0.5], [-2.0, 1.7], [1.0, -0.2]] {
        let three = [th[0], th[1], -0.8 * th[1] + 0.1];
        for k in 0..3 {
            let (a, b) = (
                pool.eval(t[k], &th, &[]),
                full_pool.eval(full[k], &three, &[]),
            );
            assert!((a - b).abs() < 1e-14, "{a} vs {b}");
        }
    }
    // a leader that is not on the chain is refused by name
    let bad = mimic.replace("mimic joint=\"t2\"", "mimic joint=\"thumb_2\"");
    let e = strata_spec::chain::urdf_chain(&bad, "base", "tip").unwrap_err();
    assert!(e.contains("mimics `thumb_2`"), "{e}");
}
