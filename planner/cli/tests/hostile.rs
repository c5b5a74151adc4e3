//! Hostile input (issue 13): generated specs, hand specs and arguments of the kinds that once
//! crashed `strata` — deep nesting, huge expressions, symbolic blow-up, absurd counts — each run
//! as a user would run it, under a 3 GB address-space limit and a 20 s deadline. Every one must
//! end with exit status 2 and a single `error:` line (or succeed), never a panic or a signal.

mod common;
use common::*;

#[test]
fn deep_and_huge_expressions_are_refused_with_the_limit() {
    let d = Scratch::new("expressions");
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "parentheses 3000 deep",
            nested("(", "x", ")", 3000),
            "limit",
        ),
        (
            "negations 10 000 deep",
            nested("-(", "x", ")", 10_000),
            "limit",
        ),
        ("sin 10 000 deep", nested("sin(", "x", ")", 10_000), "limit"),
        (
            "sin 300 deep",
            nested("sin(", "x", ")", 300),
            "nests deeper than 64",
        ),
        (
            "right-associated sum 3000 deep",
            nested("x + (", "x", ")", 3000),
            "limit",
        ),
        (
            "product of 10 000 linear factors",
            (0..10_000)
                .map(|i| format!("(x+{i})"))
                .collect::<Vec<_>>()
                .join("*"),
            "limit",
        ),
        (
            "sum of 100 000 terms",
            (0..100_000)
                .map(|i| format!("{i}*x"))
                .collect::<Vec<_>>()
                .join(" + "),
            "limit",
        ),
        (
            "method chain 400 long",
            format!("x{}", ".sin().cos()".repeat(200)),
            "nests deeper than 64",
        ),
        (
            "prefix minus 100 in a row",
            format!("{}x", "- ".repeat(100)),
            "nests deeper than 64",
        ),
    ];
    for (what, component, expect) in &cases {
        let p = spec(&d, "case", component);
        refused(what, &["check", &p, "--at", "0,0,0.3"], expect);
        refused(what, &["gen", &p], expect);
    }
}

#[test]
fn symbolic_blow_up_stops_at_the_budget_or_finishes() {
    let d = Scratch::new("blow_up");
    // within the length and depth limits, but with derivatives that grow fast
    let cases = [
        (
            "product of 400 linear factors",
            (0..400)
                .map(|i| format!("(x+{i})"))
                .collect::<Vec<_>>()
                .join("*"),
        ),
        ("sin 60 deep", nested("sin(", "x*theta", ")", 60)),
        (
            "powers 60 deep",
            nested("(", "x + theta", ").powi(3)", 60).replace(").powi(3)(", ").powi(3)*("),
        ),
    ];
    for (what, component) in &cases {
        let p = spec(&d, "blow", component);
        refused_or_fine(what, &["check", &p, "--at", "0.1,0.2,0.3", "-k", "6"], "");
        refused_or_fine(what, &["gen", &p, "-k", "4"], "");
    }
}

#[test]
fn the_node_budget_names_the_bracket_and_suggests_a_lower_degree() {
    let car = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/specs/car_two_trailers.toml"
    );
    let (code, err, _) = strata_with(&["gen", car, "-k", "5"], Some("500"));
    assert_eq!(code, Some(2), "{err}");
    // the budget runs out in the check of the degree (the rank test at the least degree, 4)
    assert!(
        err.contains("ran out of its budget of 500 expression nodes")
            && err.contains("the degree-4 extended system")
            && err.contains("lower bracket degree"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
}

#[test]
fn absurd_counts_are_refused_up_front() {
    let unicycle = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/specs/unicycle.toml"
    );
    fn plan<'a>(unicycle: &'a str, segments: &'a str) -> Vec<&'a str> {
        vec![
            "plan",
            unicycle,
            "--from",
            "0,0,0",
            "--to",
            "0.3,0.4,0.2",
            "--segments",
            segments,
        ]
    }
    refused(
        "segments u64::MAX",
        &plan(unicycle, "18446744073709551615"),
        "limit",
    );
    refused(
        "segments 10⁶",
        &plan(unicycle, "1000000"),
        "over the limit of 10000",
    );
    refused("segments 1e7", &plan(unicycle, "1e7"), "invalid value");
    refused(
        "coords m4 k9",
        &["coords", "-m", "4", "-k", "9"],
        "MiB limit",
    );
    refused(
        "coords m5 k10",
        &["coords", "-m", "5", "-k", "10"],
        "MiB limit",
    );
    refused(
        "coords m2 k16",
        &["coords", "-m", "2", "-k", "16"],
        "MiB limit",
    );
    refused("hall m255 k30", &["hall", "-m", "255", "-k", "30"], "MiB");
    refused("hall m2 k30", &["hall", "-m", "2", "-k", "30"], "MiB limit");
    refused("bch m2 k30", &["bch", "-m", "2", "-k", "30"], "MiB limit");
    let car = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/specs/car_two_trailers.toml"
    );
    refused(
        "gen car k12",
        &["gen", car, "-k", "12"],
        "over the limit of 500",
    );
    refused(
        "gen unicycle k30",
        &["gen", unicycle, "-k", "30"],
        "over the limit of 500",
    );
    refused(
        "plan unicycle k30",
        &[
            "plan", unicycle, "--from", "0,0,0", "--to", "1,0,0", "-k", "30",
        ],
        "over the limit of 500",
    );
    refused("bch m9 k30", &["bch", "-m", "9", "-k", "30"], "MiB");
    let d = Scratch::new("counts");
    let egg = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/specs/egg_hand.toml"
    ))
    .unwrap();
    let hand = d.join("many.toml");
    let text = egg
        .lines()
        .map(|l| {
            if l.trim_start().starts_with("subsegments") {
                "subsegments = 1000000".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert!(text.contains("subsegments = 1000000"));
    std::fs::write(&hand, text).unwrap();
    refused(
        "hand with 10⁶ subsegments",
        &["hand", hand.to_str().unwrap()],
        "over the limit of 10000",
    );
    // a hand whose object surface nests too deep
    let deep = d.join("deep_hand.toml");
    let surface = nested("(", "1.5 * sin(u)", ")", 2000);
    let text = egg.replace("\"1.5 * sin(u)\"]", &format!("\"{surface}\"]"));
    assert_ne!(text, egg);
    std::fs::write(&deep, text).unwrap();
    refused(
        "hand surface 2000 deep",
        &["hand", deep.to_str().unwrap()],
        "nests deeper",
    );
}

#[test]
fn failed_writes_leave_no_temporary_files() {
    let d = Scratch::new("writes");
    std::fs::create_dir_all(d.join("target.txt").join("inside")).unwrap();
    let target = d.join("target.txt");
    refused(
        "output onto a non-empty directory",
        &[
            "hall",
            "-m",
            "2",
            "-k",
            "4",
            "--output",
            target.to_str().unwrap(),
        ],
        "writing output",
    );
    let left: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}
