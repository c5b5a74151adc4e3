//! Hostile input (issue 13): generated specs, hand specs and arguments of the kinds that once
//! crashed `strata` — deep nesting, huge expressions, symbolic blow-up, absurd counts — each run
//! as a user would run it, under a 3 GB address-space limit and a 20 s deadline. Every one must
//! end with exit status 2 and a single `error:` line (or succeed), never a panic or a signal.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A scratch directory of one test, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(test: &str) -> Scratch {
        let d = std::env::temp_dir().join(format!("strata-hostile-{}-{test}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        Scratch(d)
    }
}

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Run `strata args…` under `ulimit -v` 3 GB; returns (status, stderr, seconds).
fn strata(args: &[&str]) -> (Option<i32>, String, f64) {
    strata_with(args, None)
}

fn strata_with(args: &[&str], budget: Option<&str>) -> (Option<i32>, String, f64) {
    let t0 = Instant::now();
    let mut cmd = Command::new("sh");
    if let Some(b) = budget {
        cmd.env("STRATA_NODE_BUDGET", b);
    }
    let mut child = cmd
        .arg("-c")
        .arg("ulimit -v 3145728; exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_strata"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Duration::from_secs(20);
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
            return (status.code(), err, t0.elapsed().as_secs_f64());
        }
        if t0.elapsed() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("strata {args:?} ran past 20 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The run ends with exit 2 and one `error:` line (naming `expect`), or succeeds.
fn refused_or_fine(what: &str, args: &[&str], expect: &str) {
    let (code, err, secs) = strata(args);
    assert!(!err.contains("panicked"), "{what}: {err}");
    match code {
        Some(0) => {}
        // `strata check` answers "not controllable" with exit 1 and its report
        Some(1) if args[0] == "check" => {}
        Some(2) => {
            // (clap adds its "For more information, try '--help'." to argument errors)
            let lines: Vec<&str> = err
                .lines()
                .filter(|l| !l.trim().is_empty() && !l.starts_with("For more information"))
                .collect();
            assert_eq!(lines.len(), 1, "{what}: {err}");
            assert!(lines[0].starts_with("error: "), "{what}: {err}");
            assert!(
                lines[0].len() < 600,
                "{what}: a {}-byte line",
                lines[0].len()
            );
            assert!(lines[0].contains(expect), "{what}: {err}");
        }
        other => panic!("{what}: exit {other:?} after {secs:.1} s: {err}"),
    }
}

fn refused(what: &str, args: &[&str], expect: &str) {
    let (code, err, _) = strata(args);
    assert_eq!(code, Some(2), "{what}: {err}");
    refused_or_fine(what, args, expect);
}

/// A smooth spec on (x, y, theta) whose first field's first component is `component`.
fn spec(d: &Path, name: &str, component: &str) -> String {
    let text = format!(
        "name = \"hostile\"\nstates = [\"x\", \"y\", \"theta\"]\n\n[[field]]\nname = \"a\"\ncomponents = [\"{component}\", \"0\", \"1\"]\n\n[[field]]\nname = \"b\"\ncomponents = [\"0\", \"1\", \"0\"]\n"
    );
    let p = d.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

fn nested(open: &str, core: &str, close: &str, n: usize) -> String {
    format!("{}{core}{}", open.repeat(n), close.repeat(n))
}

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
