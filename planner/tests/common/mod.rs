//! Helpers shared by the hand tests: the example specs, variants of them, planning.

#![allow(dead_code)]

use planner::hand::{HandPlan, HandPlanner, HandSpec};

/// The path of an example spec.
pub fn spec(name: &str) -> String {
    format!(
        "{}/../examples/specs/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// Plan the spec's task with the run-time planner.
pub fn plan(spec: HandSpec) -> Result<(HandPlanner, HandPlan), planner::hand::HandError> {
    let planner = HandPlanner::from_spec(&spec)?;
    let task = planner.task().ok_or(planner::hand::HandError::NoTask)?;
    // as the front doors do: a lost grasp is explained by the least μ that plans (an explicit
    // search, not a side effect of the error)
    let (settings, mut data) = (planner.settings(), planner::hand::HandData::new());
    let p = planner
        .plan_with(&task, &settings, &mut data, &mut |_, _| {})
        .map_err(|e| planner.explain(e, &task, &settings, &mut data))?;
    Ok((planner, p))
}

/// The egg's spec, as written.
pub fn egg_text() -> String {
    std::fs::read_to_string(spec("egg_hand")).unwrap()
}

/// The egg with point fingers (`radius = 0`), for the independent simulation of the hand
/// tests (which integrates contacts that stay put while the object turns).
pub fn point_egg() -> String {
    let text = egg_text();
    assert!(text.contains("radius = 0.02"));
    text.replace("radius = 0.02", "radius = 0.0")
}

/// A spec from `text` with `old` replaced by `new` (which must be there).
pub fn with(text: &str, old: &str, new: &str) -> HandSpec {
    assert!(text.contains(old), "{old}");
    HandSpec::from_toml(&text.replace(old, new), "variant.toml").unwrap()
}

/// `text` (a copy of the egg's spec) with its kinematics replaced by `kinematics`, read as if
/// it sat beside the example specs (so `urdf` files there resolve).
pub fn with_kinematics(text: &str, kinematics: &str) -> HandSpec {
    let a = text.find("[[kinematics]]").unwrap();
    let b = text.find("[[finger]]").unwrap();
    let spec = format!("{}{kinematics}\n\n{}", &text[..a], &text[b..]);
    let label = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/specs/egg_variant.toml"
    );
    HandSpec::from_toml(&spec, label).unwrap()
}
