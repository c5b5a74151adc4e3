//! Hostile input, second round (issue 23): output paths that are not plain files, tolerances
//! that a spec's own lengths defeat, soft contacts and scales at the edge of f64, many
//! contacts, inputs that never end, numbers that pass a check and poison a result, errors
//! that name the wrong cause, silent acceptance, names the code generator cannot write, and
//! deep documents. Each class is run as a user runs it (`strata …` under a 3 GB
//! address-space limit and a 20 s deadline) and must give the right answer, or exit 2 with
//! one line naming the key and the real cause.

mod common;
use common::*;
use std::path::{Path, PathBuf};

const EGG: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../examples/specs/egg_hand.toml"
);
const URDF: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../examples/specs/seed3_finger.urdf"
);

/// The egg hand spec with `edit` applied (pairs of exact text to replace), written to `d`.
fn egg(d: &Path, name: &str, edits: &[(&str, &str)]) -> String {
    let mut text = std::fs::read_to_string(EGG).unwrap();
    for (a, b) in edits {
        assert!(text.contains(a), "the egg spec has no {a:?}");
        text = text.replacen(a, b, 1);
    }
    let p = d.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn mkfifo(p: &Path) -> bool {
    std::process::Command::new("mkfifo")
        .arg(p)
        .status()
        .is_ok_and(|s| s.success())
}

#[cfg(unix)]
fn is_fifo(p: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    std::fs::symlink_metadata(p).is_ok_and(|m| m.file_type().is_fifo())
}

/// `strata hall -m 2 -k 4 --output OUT`.
fn hall_to(out: &str) -> [&str; 7] {
    ["hall", "-m", "2", "-k", "4", "--output", out]
}

#[cfg(unix)]
#[test]
fn outputs_are_never_renamed_over_devices_fifos_links_or_inputs() {
    let d = Scratch::new("outputs");
    let run = |out: &str| strata(&hall_to(out));
    // /dev/null is written in place and stays a device
    let (code, err, _) = run("/dev/null");
    assert_eq!(code, Some(0), "{err}");
    assert!(!std::fs::metadata("/dev/null").unwrap().is_file());
    // /dev/full says it is full
    if Path::new("/dev/full").exists() {
        refused("output /dev/full", &hall_to("/dev/full"), "No space left");
    }
    // a FIFO is refused and left a FIFO (writing it would block without a reader)
    let fifo = d.join("out.fifo");
    if mkfifo(&fifo) {
        refused("output onto a FIFO", &hall_to(s(&fifo)), "FIFO");
        assert!(is_fifo(&fifo));
    }
    // a directory is refused
    refused("output onto a directory", &hall_to(s(&d)), "is a directory");
    // a symlink is written through: the link stays, its target gets the text
    std::fs::create_dir_all(d.join("real")).unwrap();
    let target = d.join("real").join("basis.txt");
    std::fs::write(&target, "old").unwrap();
    let link = d.join("link.txt");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let (code, err, _) = run(s(&link));
    assert_eq!(code, Some(0), "{err}");
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(std::fs::read_to_string(&target)
        .unwrap()
        .contains("[g1,g2]"));
    let left: Vec<_> = std::fs::read_dir(d.join("real"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 1, "{left:?}");
    // an output that is the command's own input is refused, the input untouched
    let unicycle = d.join("unicycle.toml");
    std::fs::copy(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../examples/specs/unicycle.toml"
        ),
        &unicycle,
    )
    .unwrap();
    let before = std::fs::read_to_string(&unicycle).unwrap();
    refused(
        "gen over its own spec",
        &["gen", s(&unicycle), "--output", s(&unicycle)],
        "input",
    );
    assert_eq!(std::fs::read_to_string(&unicycle).unwrap(), before);
    // … also through a symlink to it
    let alias = d.join("alias.toml");
    std::os::unix::fs::symlink(&unicycle, &alias).unwrap();
    refused(
        "gen over its own spec through a link",
        &["gen", s(&unicycle), "--output", s(&alias)],
        "input",
    );
    assert_eq!(std::fs::read_to_string(&unicycle).unwrap(), before);
}

#[test]
fn a_lift_below_the_contact_tolerance_is_refused_not_certified() {
    let d = Scratch::new("lift");
    let tiny = egg(
        &d,
        "tiny",
        &[("lift = 0.05", "lift = 1e-9"), ("mu = 0.7", "mu = 0.45")],
    );
    refused("lift 1e-9", &["hand", &tiny], "contact lift = 1e-9");
    // a small lift the tolerances resolve: the true gait needs μ = 0.5278 at safety 1.1
    let small = egg(
        &d,
        "small",
        &[("lift = 0.05", "lift = 1e-5"), ("mu = 0.7", "mu = 0.45")],
    );
    refused("lift 1e-5 at mu 0.45", &["hand", &small], "0.5278");
}

#[test]
fn inputs_that_never_end_are_refused() {
    let d = Scratch::new("fifo-in");
    let fifo = d.join("spec.toml");
    if mkfifo(&fifo) {
        refused("spec from a FIFO", &["check", s(&fifo)], "FIFO");
        refused("hand from a FIFO", &["hand", s(&fifo)], "FIFO");
        refused("grasp from a FIFO", &["grasp", s(&fifo)], "FIFO");
        let urdf_fifo = d.join("finger.urdf");
        assert!(mkfifo(&urdf_fifo));
        let spec = egg(
            &d,
            "urdf_fifo",
            &[(
                "[[kinematics]]\nname = \"seed3\"",
                "[[kinematics]]\nname = \"u\"\nurdf = { file = \"finger.urdf\", base = \"a\", tip = \"b\" }\n\n[[kinematics]]\nname = \"seed3\"",
            )],
        );
        refused("URDF from a FIFO", &["hand", &spec], "FIFO");
    }
    refused("spec that is a directory", &["check", s(&d)], "directory");
    refused(
        "hand --rate 1e9",
        &["hand", EGG, "--rate", "1e9"],
        "sample rate (--rate)",
    );
    refused("hand --rate NaN", &["hand", EGG, "--rate", "NaN"], "--rate");
    let dwell = egg(
        &d,
        "dwell",
        &[("[task]", "[motion]\ndwell = 1e5\n\n[task]")],
    );
    refused("dwell 1e5", &["hand", &dwell], "motion dwell");
    for (name, rate) in [("rate 0", "0"), ("rate 1e9", "1e9"), ("rate -3", "-3")] {
        let spec = egg(
            &d,
            &name.replace(' ', "_"),
            &[("[task]", &format!("[motion]\nrate = {rate}\n\n[task]"))],
        );
        refused(name, &["hand", &spec], "motion rate");
    }
    let slow = egg(
        &d,
        "slow",
        &[("[task]", "[motion]\njoint_speed = 5e-324\n\n[task]")],
    );
    refused("joint_speed 5e-324", &["hand", &slow], "motion joint_speed");
    // many fingers: refused up front with the bound
    let finger = "[[finger]]\nname = \"f4\"";
    let mut extra = String::new();
    for i in 5..=20 {
        extra += &format!(
            "[[finger]]\nname = \"f{i}\"\nkinematics = \"seed3\"\nbase = [1.7, -1.7, -1.0]\nray = [0.7, -0.7, 0.0]\n\n"
        );
    }
    let many = egg(&d, "many", &[(finger, &format!("{extra}{finger}"))]);
    refused("20 fingers", &["hand", &many], "limit of 8");
}

#[test]
fn numbers_that_would_poison_results_are_refused_with_their_key() {
    let d = Scratch::new("numbers");
    for (what, edit, key) in [
        (
            "stiffness 5e-324",
            ("stiffness = 200", "stiffness = 5e-324"),
            "contact stiffness",
        ),
        ("mu 5e-324", ("mu = 0.7", "mu = 5e-324"), "contact mu"),
        (
            "safety 1e308",
            ("lift = 0.05", "lift = 0.05\nsafety = 1e308"),
            "contact safety",
        ),
        (
            "squeeze 1e308",
            ("squeeze = 30", "squeeze = 1e308"),
            "contact squeeze",
        ),
        (
            "stiffness too low for the squeeze",
            ("stiffness = 200", "stiffness = 1e-3"),
            "squeeze / stiffness",
        ),
        (
            "yaw nan",
            ("guess = [-2.356194, 0.9, 1.8]", "guess = [-2.356194, 0.9, 1.8]\nyaw = nan"),
            "finger `f1` yaw",
        ),
        (
            "guess inf",
            ("guess = [-2.356194, 0.9, 1.8]", "guess = [-2.356194, inf, 1.8]"),
            "finger `f1` guess",
        ),
        ("u range inf", ("u = [-1.5, 1.5]", "u = [-inf, inf]"), "object u"),
        (
            "angle 1e300",
            ("angle = 6.283185307179586", "angle = 1e300"),
            "subsegment",
        ),
        (
            "a second kinematics of the same name",
            (
                "[[finger]]\nname = \"f1\"",
                "[[kinematics]]\nname = \"seed3\"\njoints = [\"a\", \"b\", \"c\"]\ntip = [\"a\", \"b\", \"c\"]\n\n[[finger]]\nname = \"f1\"",
            ),
            "duplicate kinematics name",
        ),
        (
            "a joint named like a number",
            ("joints = [\"t1\", \"t2\", \"t3\"]", "joints = [\"1\", \"t2\", \"t3\"]"),
            "joint name `1`",
        ),
    ] {
        let spec = egg(&d, "n", &[edit]);
        refused(what, &["hand", &spec], key);
    }
    // a tiny torsion is a soft finger close to a point one: it plans, or fails for friction,
    // never with a load that is not there
    let soft = egg(
        &d,
        "soft",
        &[("model = \"point\"", "model = \"soft\"\ntorsion = 5e-324")],
    );
    let (_, err, _) = strata(&["hand", &soft]);
    assert!(!err.contains("load"), "{err}");
    refused_or_fine("torsion 5e-324", &["hand", &soft], "friction");
    let unicycle = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/specs/unicycle.toml"
    );
    refused(
        "--tol NaN",
        &[
            "plan",
            unicycle,
            "--from",
            "0,0,0",
            "--to",
            "0.3,0.4,0.2",
            "--tol",
            "NaN",
        ],
        "goal tolerance (--tol)",
    );
}

/// A URDF finger of the seed's shape with `edit` applied, and a spec using it.
fn urdf_spec(d: &Path, name: &str, edit: (&str, &str)) -> String {
    let text = std::fs::read_to_string(URDF).unwrap();
    assert!(text.contains(edit.0), "the URDF has no {:?}", edit.0);
    let file = format!("{name}.urdf");
    std::fs::write(d.join(&file), text.replacen(edit.0, edit.1, 1)).unwrap();
    urdf_hand(d, name, &file)
}

fn urdf_hand(d: &Path, name: &str, file: &str) -> String {
    let urdf = std::fs::read_to_string(URDF).unwrap();
    let base = link_after(&urdf, "<parent link=\"");
    let tip = urdf
        .rsplit("<child link=\"")
        .next()
        .and_then(|r| r.split('"').next())
        .unwrap()
        .to_string();
    egg(
        d,
        name,
        &[(
            "[[kinematics]]\nname = \"seed3\"",
            &format!("[[kinematics]]\nname = \"u\"\nurdf = {{ file = \"{file}\", base = \"{base}\", tip = \"{tip}\" }}\ntip = [\"0\", \"0\", \"0\"]\n\n[[kinematics]]\nname = \"seed3\""),
        )],
    )
}

fn link_after(text: &str, marker: &str) -> String {
    text.split(marker)
        .nth(1)
        .and_then(|r| r.split('"').next())
        .unwrap()
        .to_string()
}

#[test]
fn urdf_defects_are_named() {
    let d = Scratch::new("urdf");
    let urdf = std::fs::read_to_string(URDF).unwrap();
    let axis = urdf
        .split("<axis xyz=\"")
        .nth(1)
        .and_then(|r| r.split('"').next())
        .unwrap()
        .to_string();
    let spec = urdf_spec(&d, "nan_axis", (&axis, "NaN 0 1"));
    refused("URDF axis NaN", &["hand", &spec], "not a finite number");
    let origin = urdf
        .split("<origin xyz=\"")
        .nth(1)
        .and_then(|r| r.split('"').next())
        .unwrap()
        .to_string();
    let spec = urdf_spec(&d, "inf_origin", (&origin, "inf 0 0"));
    refused("URDF origin inf", &["hand", &spec], "not a finite number");
    // two joints of one name; a link with two parents; a mimic joint (honoured)
    let first = link_after(&urdf, "<joint name=\"");
    let second = urdf
        .split("<joint name=\"")
        .nth(2)
        .and_then(|r| r.split('"').next())
        .unwrap()
        .to_string();
    let spec = urdf_spec(
        &d,
        "twice",
        (
            &format!("<joint name=\"{second}\""),
            &format!("<joint name=\"{first}\""),
        ),
    );
    refused(
        "URDF duplicate joint names",
        &["hand", &spec],
        "two joints are named",
    );
    let spec = urdf_spec(
        &d,
        "parents",
        (
            "</robot>",
            &format!(
                "<joint name=\"extra\" type=\"fixed\"><parent link=\"{}\"/><child link=\"{}\"/></joint></robot>",
                link_after(&urdf, "<parent link=\""),
                link_after(&urdf, "<child link=\"")
            ),
        ),
    );
    refused(
        "URDF link with two parents",
        &["hand", &spec],
        "two parent joints",
    );
    let spec = urdf_spec(
        &d,
        "mimic",
        (
            "<axis xyz=\"0 1 0\"/>",
            "<axis xyz=\"0 1 0\"/><mimic joint=\"t1\" multiplier=\"1\"/>",
        ),
    );
    // a mimic joint follows its leader, it is not planned as free: the finger plans with the
    // two joints that remain (planner/tests/urdf_import.rs checks the kinematics)
    let (code, err, _) = strata(&["hand", &spec]);
    assert_eq!(code, Some(0), "URDF mimic: {err}");
    // 30 000 elements deep
    let deep = d.join("deep.urdf");
    std::fs::write(
        &deep,
        format!(
            "<robot name=\"r\">{}{}</robot>",
            "<link name=\"x\">".repeat(30_000),
            "</link>".repeat(30_000)
        ),
    )
    .unwrap();
    let spec = urdf_hand(&d, "deep", "deep.urdf");
    refused("URDF 30 000 deep", &["hand", &spec], "nested");
    // a 40-joint chain (5.7 kB)
    let mut chain = String::from("<robot name=\"long\"><link name=\"l0\"/>");
    for i in 1..=40 {
        chain += &format!(
            "<link name=\"l{i}\"/><joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/><origin xyz=\"0 0 0.1\" rpy=\"0.1 0.2 0.3\"/><axis xyz=\"0.3 0.4 0.866\"/></joint>",
            i - 1
        );
    }
    chain += "</robot>";
    std::fs::write(d.join("long.urdf"), chain).unwrap();
    let spec = egg(
        &d,
        "long",
        &[(
            "[[kinematics]]\nname = \"seed3\"",
            "[[kinematics]]\nname = \"u\"\nurdf = { file = \"long.urdf\", base = \"l0\", tip = \"l40\" }\ntip = [\"0\", \"0\", \"0\"]\n\n[[kinematics]]\nname = \"seed3\"",
        )],
    );
    // built as expression nodes it imports (issue 25), and the hand plans with it beside the
    // fingers' chains, inside the harness's 20 s
    let (code, err, secs) = strata(&["hand", &spec]);
    assert_eq!(code, Some(0), "a 40-joint URDF chain: {err}");
    assert!(secs < 20.0);
}

#[test]
fn toml_errors_are_one_clipped_line() {
    let d = Scratch::new("toml");
    let deep = d.join("deep.toml");
    std::fs::write(
        &deep,
        format!("name = {}1{}\n", "[".repeat(50_000), "]".repeat(50_000)),
    )
    .unwrap();
    refused_or_fine("a 50 000-deep array", &["check", s(&deep)], "line 1");
    let (code, _, _) = strata(&["check", s(&deep)]);
    assert_eq!(code, Some(2));
    let bad = d.join("bad.toml");
    std::fs::write(&bad, "name = \"x\"\nstates = [\"a\"\n[[field]]\n").unwrap();
    refused("an unclosed array", &["check", s(&bad)], "line ");
}

#[test]
fn every_spec_name_generates() {
    let d = Scratch::new("names");
    for name in ["self", "Self", "fn", "crate", "名前"] {
        let path: PathBuf = d.join("n.toml");
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../examples/specs/unicycle.toml"
        ))
        .unwrap()
        .replacen("name = \"unicycle\"", &format!("name = {name:?}"), 1);
        std::fs::write(&path, text).unwrap();
        let (code, err, _) = strata(&["gen", s(&path)]);
        assert_eq!(code, Some(0), "{name}: {err}");
    }
}

/// A grasp file of `k` contacts in three patches of an ellipsoid (a whole-hand grasp), every
/// point times `scale`.
fn patches(k: usize, scale: f64, soft: Option<f64>) -> String {
    let centres = [(0.0f64, 0.0f64), (2.2, 0.3), (4.1, -0.3)];
    let ax = [1.0, 0.6, 0.4];
    let mut contacts = Vec::new();
    for i in 0..k {
        let (a0, z0) = centres[i % 3];
        let jitter = |j: usize| ((i * 7 + j * 13) % 11) as f64 / 11.0 - 0.5;
        let a = a0 + 0.5 * jitter(0);
        let z = (z0 + 0.5 * jitter(1)).clamp(-0.95, 0.95);
        let r = (1.0 - z * z).sqrt();
        let u = [r * a.cos(), r * a.sin(), z];
        let p: Vec<f64> = (0..3).map(|j| ax[j] * u[j]).collect();
        let g: Vec<f64> = (0..3).map(|j| p[j] / (ax[j] * ax[j])).collect();
        let l = g.iter().map(|x| x * x).sum::<f64>().sqrt();
        let n: Vec<f64> = g.iter().map(|x| x / l).collect();
        let p: Vec<f64> = p.iter().map(|x| scale * (x + 0.1)).collect();
        contacts.push(format!("{{\"p\": {p:?}, \"n\": {n:?}}}"));
    }
    let model = match soft {
        Some(t) => format!("\"model\": \"soft\", \"torsion\": {t:e}"),
        None => "\"model\": \"point\"".into(),
    };
    format!("{{{model}, \"contacts\": [{}]}}", contacts.join(", "))
}

fn mu_star(d: &Path, name: &str, grasp: &str) -> f64 {
    let p = d.join(format!("{name}.json"));
    std::fs::write(&p, grasp).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_strata"))
        .args(["grasp", s(&p), "--format", "json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    v["mu_star"].as_f64().unwrap()
}

#[test]
fn grasps_at_any_scale_and_size_give_the_same_mu_star() {
    let d = Scratch::new("grasps");
    let reference = mu_star(&d, "one", &patches(3, 1.0, None));
    for scale in [1e-200, 1e-100, 1e160, 1e200] {
        let m = mu_star(&d, "scaled", &patches(3, scale, None));
        assert!(
            (m - reference).abs() <= 1e-9 * reference,
            "scale {scale}: {m} vs {reference}"
        );
    }
    // past what f64 resolves: refused, naming the span
    let p = d.join("tiny.json");
    std::fs::write(&p, patches(3, 1e-300, None)).unwrap();
    refused(
        "a grasp 1e-300 across",
        &["grasp", s(&p)],
        "the contacts span",
    );
    // thirty contacts, the whole-hand case: answered (the time is in BENCHMARKS.md)
    let m30 = mu_star(&d, "thirty", &patches(30, 1.0, None));
    assert!(m30 > 0.0 && m30 < reference, "{m30}");
    // 20 000 contacts: refused up front
    let p = d.join("many.json");
    std::fs::write(&p, patches(20_000, 1.0, None)).unwrap();
    refused("20 000 contacts", &["grasp", s(&p)], "limit of 1000");
    // soft contacts at a vanishing torsion: never above the point contact's μ*, never 0
    let point = mu_star(&d, "point", &patches(4, 1.0, None));
    for t in [1e-300, 5e-324, 1e-100, 1e-20] {
        let m = mu_star(&d, "soft", &patches(4, 1.0, Some(t)));
        assert!(
            m > 0.0 && m <= point * (1.0 + 1e-9),
            "torsion {t}: {m} vs {point}"
        );
    }
}
