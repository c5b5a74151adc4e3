//! Unit tests of the commands' output formats.

use crate::bch::{bch_render, bch_series, bch_series_of};
use crate::check::check_output;
use crate::common::*;
use crate::coords::coords_output;
use crate::hall::hall_output;
use crate::plan::*;
use crate::realize::realize_output;
use lie_core::{BasisKind, LieError};
use serde_json::json;

#[test]
fn hall_formats() {
    let text = hall_output(3, 3, BasisKind::Hall, Format::Text).unwrap();
    assert!(text.contains("    14  [g3,[g2,g3]]"));
    let latex = hall_output(2, 2, BasisKind::Lyndon, Format::Latex).unwrap();
    assert!(latex.contains("B_{3} &= [X_{1},X_{2}]"));
    let v: serde_json::Value =
        serde_json::from_str(&hall_output(2, 3, BasisKind::Lyndon, Format::Json).unwrap()).unwrap();
    assert_eq!(v["elements"][4]["bracket"], "[[g1,g2],g2]");
}

#[test]
fn bch_json_matches_design() {
    let z = bch_series(2, 3, BasisKind::Hall, false, None).unwrap();
    let v: serde_json::Value = serde_json::from_str(&bch_render(&z, false, Format::Json)).unwrap();
    assert_eq!(
        v["terms"][2],
        json!({"bracket": "[g1,g2]", "degree": 2, "coeff": "1/2"})
    );
    assert_eq!(v["terms"][4]["coeff"], "-1/12");
}

#[test]
fn bad_input_is_an_error() {
    assert!(bch_series(2, 0, BasisKind::Hall, false, None).is_err());
    assert!(bch_series(0, 3, BasisKind::Hall, false, None).is_err());
    assert!(bch_series(3, 3, BasisKind::Hall, true, None).is_err());
    assert!(matches!(
        bch_series(2, 40, BasisKind::Lyndon, false, None),
        Err(LieError::TooLarge { .. })
    ));
}

#[test]
fn coords_json_matches_design() {
    let v: serde_json::Value =
        serde_json::from_str(&coords_output(2, 3, BasisKind::Hall, Format::Json, None).unwrap())
            .unwrap();
    assert_eq!(v["basis"][2], "[g1,g2]");
    // ḣ4 = 1/2 h1^2 v2 + h1 v3 + v4
    assert_eq!(
        v["hdot"][3][0],
        json!({"coeff": "1/2", "v": 2, "h": [[1, 2]]})
    );
    let text = coords_output(2, 3, BasisKind::Hall, Format::Text, None).unwrap();
    assert!(text.contains("h5' = h1 h2 v2 + h2 v3 + v5"));
}

#[test]
fn realize_checks_its_input() {
    assert!(parse_numbers("1, 2,x", "target").is_err());
    assert!(parse_numbers("1,inf", "target").is_err());
    let e = realize_output(
        2,
        3,
        BasisKind::Hall,
        &[1.0; 4],
        CoordArg::First,
        MethodArg::Commutator,
        Format::Text,
    );
    assert!(matches!(e, Err(LieError::Dimension(_))));
    let ok = realize_output(
        2,
        3,
        BasisKind::Hall,
        &[1.0, 2.0, 4.0, 5.0, 12.0],
        CoordArg::Backward,
        MethodArg::Commutator,
        Format::Json,
    )
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&ok).unwrap();
    assert!(v["residual"].as_f64().unwrap() < 1e-12);
}

#[test]
fn check_reports_rank_and_missing_directions() {
    let sys = lie_core::system::SystemBuilder::new("brockett")
        .states(["x", "y", "z"])
        .field("g1", ["1", "0", "-y"])
        .field("g2", ["0", "1", "x"])
        .build()
        .unwrap();
    let ok = check_output(&sys, None, 3, Format::Text).unwrap();
    assert!(ok.controllable);
    assert!(
        ok.text.contains("rank 3 of 3 with brackets up to degree 2"),
        "{}",
        ok.text
    );
    assert!(
        ok.text.contains("spanning set: g1, g2, [g1,g2]"),
        "{}",
        ok.text
    );
    let flat = lie_core::system::SystemBuilder::new("flat")
        .states(["x", "y", "z"])
        .field("a", ["1", "0", "0"])
        .field("b", ["0", "1", "0"])
        .build()
        .unwrap();
    let bad = check_output(&flat, Some(&[0.0, 0.0, 0.0]), 4, Format::Json).unwrap();
    assert!(!bad.controllable);
    let v: serde_json::Value = serde_json::from_str(&bad.text).unwrap();
    assert_eq!(v["sets"][0]["missing"][0], json!([0.0, 0.0, 1.0]));
    assert!(check_output(&flat, Some(&[0.0]), 4, Format::Text).is_err());
}

#[test]
fn plan_json_follows_design_and_files_are_written() {
    let sys = lie_core::system::SystemBuilder::new("brockett")
        .states(["x", "y", "z"])
        .field("g1", ["1", "0", "-y"])
        .field("g2", ["0", "1", "x"])
        .build()
        .unwrap();
    let dir = std::env::temp_dir().join(format!("strata-plan-{}", std::process::id()));
    let args = PlanArgs {
        from: &[0.0; 3],
        to: &[0.5, -0.5, 1.0],
        degree: None,
        segments: 1,
        tol: 1e-9,
        via: &[],
        format: Format::Json,
        out: Some(&dir),
    };
    let v: serde_json::Value = serde_json::from_str(&plan_output(&sys, &args).unwrap()).unwrap();
    assert_eq!(v["system"], "brockett");
    assert_eq!(v["degree"], 2);
    assert_eq!(v["segments"][0]["stratum"], json!([]));
    assert!(v["error"].as_f64().unwrap() < 1e-9);
    // the JSON segments, re-simulated independently (fixed-step RK4 on the spec's fields)
    let tape = lie_core::tape::Tape::compile(
        sys.pool(),
        &sys.fields()
            .iter()
            .flat_map(|f| f.field.0.clone())
            .collect::<Vec<_>>(),
    );
    let mut x = vec![0.0; 3];
    for seg in v["segments"].as_array().unwrap() {
        let u: Vec<f64> = seg["u"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_f64().unwrap())
            .collect();
        let d = seg["duration"].as_f64().unwrap();
        let f = |x: &[f64]| {
            let mut g = [0.0; 6];
            tape.eval(x, &[], &mut g);
            (0..3)
                .map(|i| u[0] * g[i] + u[1] * g[3 + i])
                .collect::<Vec<f64>>()
        };
        let steps = 2000;
        let h = d / steps as f64;
        for _ in 0..steps {
            let k1 = f(&x);
            let y: Vec<f64> = x.iter().zip(&k1).map(|(a, b)| a + 0.5 * h * b).collect();
            let k2 = f(&y);
            let y: Vec<f64> = x.iter().zip(&k2).map(|(a, b)| a + 0.5 * h * b).collect();
            let k3 = f(&y);
            let y: Vec<f64> = x.iter().zip(&k3).map(|(a, b)| a + h * b).collect();
            let k4 = f(&y);
            for i in 0..3 {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
    }
    let goal = [0.5, -0.5, 1.0];
    assert!(
        x.iter().zip(&goal).all(|(a, b)| (a - b).abs() < 1e-9),
        "{x:?}"
    );
    for f in ["plan.json", "trajectory.csv", "plot.svg"] {
        assert!(dir.join(f).exists(), "{f}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
    let bad = PlanArgs {
        from: &[0.0; 2],
        ..args
    };
    assert!(plan_output(&sys, &bad)
        .unwrap_err()
        .contains("--from has 2 numbers"));
}

#[test]
fn stratified_plan_json_names_strata_and_resimulates() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/specs/biped.toml");
    let sys = lie_core::system::System::from_file(&path).unwrap();
    let dir = std::env::temp_dir().join(format!("strata-biped-{}", std::process::id()));
    let goal = [1.0, 0.0, 0.0, 0.0, 0.0];
    let args = PlanArgs {
        from: &[0.0; 5],
        to: &goal,
        degree: None,
        segments: 1,
        tol: 1e-9,
        via: &[],
        format: Format::Json,
        out: Some(&dir),
    };
    let v: serde_json::Value = serde_json::from_str(&plan_output(&sys, &args).unwrap()).unwrap();
    assert_eq!(v["degree"], 2);
    // re-simulate the JSON: each segment flows the fields of the stratum it names
    let mut x = vec![0.0; 5];
    for seg in v["segments"].as_array().unwrap() {
        let mut names: Vec<&str> = seg["stratum"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_str().unwrap())
            .collect();
        names.sort_unstable();
        let st = sys
            .strata()
            .iter()
            .find(|s| {
                let mut c: Vec<&str> = s
                    .contacts
                    .iter()
                    .map(|&j| sys.constraints()[j].name.as_str())
                    .collect();
                c.sort_unstable();
                c == names
            })
            .unwrap();
        let d = seg["duration"].as_f64().unwrap();
        for (j, u) in seg["u"].as_array().unwrap().iter().enumerate() {
            // the biped's fields are constant or linear in a, which no flow changes at once
            let rate: Vec<f64> = st.fields[j]
                .field
                .0
                .iter()
                .map(|&c| sys.pool().eval(c, &x, &[]))
                .collect();
            for i in 0..5 {
                x[i] += u.as_f64().unwrap() * d * rate[i];
            }
        }
        for &c in &st.contacts {
            assert_eq!(
                x[3 + c],
                0.0,
                "contact {c} lost in a segment on its stratum"
            );
        }
    }
    assert!(
        x.iter().zip(&goal).all(|(a, b)| (a - b).abs() < 1e-12),
        "{x:?}"
    );
    assert!(dir.join("plot.svg").exists() && dir.join("plan.json").exists());
    std::fs::remove_dir_all(&dir).unwrap();
    // a stratified check reports manipulability on the bottom stratum
    let out = check_output(&sys, None, 3, Format::Text).unwrap();
    assert!(
        out.controllable && out.text.contains("stratified manipulable"),
        "{}",
        out.text
    );
    let out = check_output(&sys, None, 1, Format::Text).unwrap();
    assert!(
        !out.controllable && out.text.contains("missing direction"),
        "{}",
        out.text
    );
}

#[test]
fn atomic_write() {
    let dir = std::env::temp_dir().join(format!("strata-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("out.json");
    write_output(Some(&p), "{}").unwrap();
    assert_eq!(std::fs::read_to_string(&p).unwrap(), "{}\n");
    let leftovers: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert_eq!(leftovers.len(), 1);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bch_of_one_content_is_that_class_alone() {
    let z = bch_series_of(2, 5, BasisKind::Lyndon, false, Some(&[4, 1]), None).unwrap();
    assert_eq!(
        z.coeff_of("[g1,[g1,[g1,[g1,g2]]]]").unwrap(),
        lie_core::Rational::new(-1, 720)
    );
    assert_eq!(z.nonzero_per_degree(), [0, 0, 0, 0, 1]);
    // log(e^{X/2} e^Y e^{X/2}) = X + Y − 1/24 [X,[X,Y]] + …
    let s = bch_series_of(2, 3, BasisKind::Lyndon, true, Some(&[2, 1]), None).unwrap();
    assert_eq!(
        s.coeff_of("[g1,[g1,g2]]").unwrap(),
        lie_core::Rational::new(-1, 24)
    );
    let e = bch_series_of(2, 6, BasisKind::Lyndon, false, Some(&[4, 1]), None).unwrap_err();
    assert!(e.to_string().contains("needs -k 5 (got 6)"), "{e}");
    assert!(bch_series_of(2, 5, BasisKind::Hall, false, Some(&[4, 1]), None).is_err());
}
