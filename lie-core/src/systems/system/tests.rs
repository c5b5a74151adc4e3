//! Tests of [`super`].

use super::*;

const UNICYCLE: &str = r#"
name = "unicycle"
states = ["x", "y", "theta"]
parameters = { l = 1.0 }
[[field]]
name = "drive"
components = ["cos(theta)", "sin(theta)", "0"]
[[field]]
name = "turn"
components = ["0", "0", "1 / l"]
"#;

fn err_of(text: &str) -> String {
    System::from_toml(text, "s.toml").unwrap_err().to_string()
}

#[test]
fn malformed_specs_are_reported_with_location() {
    assert!(System::from_toml(UNICYCLE, "s.toml").is_ok());
    let cases: [(String, &str); 10] = [
        (
            UNICYCLE.replace("\"sin(theta)\"", "\"sin(theta)**2\""),
            "field `drive`, component 2 (\"sin(theta)**2\"), column 11: `**`",
        ),
        (
            UNICYCLE.replace("\"cos(theta)\"", "\"2theta\""),
            "component 1 (\"2theta\"), column 1",
        ),
        (
            UNICYCLE.replace("\"1 / l\"", "\"1 / q\""),
            "field `turn`, component 3 (\"1 / q\"), column 5: unknown name `q`",
        ),
        (
            UNICYCLE.replace(", \"0\"]\n[[field]]", "]\n[[field]]"),
            "field `drive`, has 2 components but the system has 3 states",
        ),
        (
            UNICYCLE.replace("name = \"turn\"", "name = \"drive\""),
            "fields, duplicate name `drive`",
        ),
        (
            UNICYCLE.replace("[\"x\", \"y\"", "[\"x\", \"x\""),
            "states, duplicate name `x`",
        ),
        (UNICYCLE.replace("l = 1.0", "x = 1.0"), "duplicate name `x`"),
        (UNICYCLE.replace("components", "comps"), "not a valid spec"),
        (
            UNICYCLE.replace("name = \"unicycle\"", ""),
            "not a valid spec",
        ),
        (
            UNICYCLE.replace("[\"x\", \"y\", \"theta\"]", "[]"),
            "at least one state",
        ),
    ];
    for (text, want) in cases {
        let e = err_of(&text);
        assert!(e.contains(want), "want {want:?} in {e:?}");
    }
}

#[test]
fn stratified_specs() {
    let spec = r#"
name = "walker"
states = ["x", "h1", "h2"]
[[constraint]]
name = "leg1"
phi = "h1"
[[constraint]]
name = "leg2"
phi = "h2"
[[stratum]]
contacts = ["leg1", "leg2"]
[[stratum.field]]
name = "body"
components = ["1", "0", "0"]
[[stratum]]
contacts = ["leg2"]
[[stratum.field]]
name = "lift1"
components = ["0", "1", "0"]
"#;
    let s = System::from_toml(spec, "w.toml").unwrap();
    assert!(s.is_stratified());
    assert_eq!(s.strata()[1].contacts, vec![1]);
    let e = err_of(&spec.replace("contacts = [\"leg2\"]", "contacts = [\"leg3\"]"));
    assert!(
        e.contains("stratum 2") && e.contains("unknown constraint `leg3`"),
        "{e}"
    );
    let e = err_of(&spec.replace("phi = \"h2\"", "phi = \"2\""));
    assert!(
        e.contains("constraint `leg2`") && e.contains("names no state"),
        "{e}"
    );
    let e = err_of(&format!(
        "{spec}\n[[field]]\nname = \"f\"\ncomponents = [\"0\", \"0\", \"0\"]\n"
    ));
    assert!(e.contains("not both"), "{e}");
}
