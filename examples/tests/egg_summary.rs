//! The egg's summary is pinned: a snapshot of the lines the README quotes (segments and lifts,
//! the object's rotation path, passes, rotation and contact error, max μ*, clearance), and the
//! README must quote them verbatim — so the output and the docs cannot drift apart.

fn summary_lines() -> Vec<String> {
    let planner = strata_examples::egg_hand::planner();
    let text =
        planner::hand::report::run_hand(&planner, &Default::default(), &mut |_, _| {}).unwrap();
    text.lines()
        .filter(|l| {
            [
                "segments:",
                "object rotation path:",
                "passes per subsegment:",
                "final orientation error:",
                "force closure:",
                "clearance:",
            ]
            .iter()
            .any(|p| l.starts_with(p))
        })
        .map(String::from)
        .collect()
}

#[test]
fn the_egg_summary_is_pinned_and_the_readme_quotes_it() {
    let lines = summary_lines();
    assert_eq!(lines.len(), 6, "{lines:?}");
    insta::assert_snapshot!("egg_summary", lines.join("\n"));
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md")).unwrap();
    for l in &lines {
        assert!(readme.contains(l.as_str()), "README does not quote `{l}`");
    }
}
