//! Stratified planning, specified by behaviour: plans are re-simulated here by a fixed-step
//! RK4 over the strata's own field expressions (tree-walking evaluation, not the planner's
//! tapes or integrator), and every segment keeps the contacts of its stratum.

use lie_core::eval::InterpretedSystem;
use lie_core::stratified::{StratifiedExtension, Transfer};
use lie_core::system::System;
use planner::plan::PlanError;
use planner::stratified::{Layout, StratSegment, StratifiedConfig, StratifiedPlanner};

fn spec(name: &str) -> System {
    let path = format!(
        "{}/../examples/specs/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    System::from_file(std::path::Path::new(&path)).unwrap()
}

/// Fixed-step RK4 of each segment over the stratum's fields; asserts the stratum's contacts hold
/// at every step; returns the final state.
fn resimulate(sys: &System, x0: &[f64], segs: &[StratSegment]) -> Vec<f64> {
    let p = sys.param_values();
    let pool = sys.pool();
    let mut x = x0.to_vec();
    for (k, s) in segs.iter().enumerate() {
        let st = &sys.strata()[s.stratum];
        let f = |x: &[f64]| -> Vec<f64> {
            let mut d = vec![0.0; x.len()];
            for (j, fld) in st.fields.iter().enumerate() {
                for (i, &c) in fld.field.0.iter().enumerate() {
                    d[i] += s.u[j] * pool.eval(c, x, &p);
                }
            }
            d
        };
        let steps = 200;
        let h = s.duration / steps as f64;
        for _ in 0..steps {
            let k1 = f(&x);
            let y: Vec<f64> = x.iter().zip(&k1).map(|(a, b)| a + 0.5 * h * b).collect();
            let k2 = f(&y);
            let y: Vec<f64> = x.iter().zip(&k2).map(|(a, b)| a + 0.5 * h * b).collect();
            let k3 = f(&y);
            let y: Vec<f64> = x.iter().zip(&k3).map(|(a, b)| a + h * b).collect();
            let k4 = f(&y);
            for i in 0..x.len() {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            for &c in &st.contacts {
                let phi = pool.eval(sys.constraints()[c].phi, &x, &p);
                assert!(
                    phi.abs() <= 1e-9,
                    "segment {k} ({}) leaves contact `{}`: Φ = {phi}",
                    s.role,
                    sys.constraints()[c].name
                );
            }
        }
    }
    x
}

struct Setup {
    sys: System,
    ext: StratifiedExtension,
    strata: InterpretedSystem,
    gen: InterpretedSystem,
    layout: Layout,
}

fn setup(sys: System, degree: usize) -> Setup {
    let ext = StratifiedExtension::new(&sys, None).unwrap();
    let strata = InterpretedSystem::new(&sys, 1).unwrap();
    let gen = InterpretedSystem::new(&ext.system, degree).unwrap();
    let layout = Layout::new(&sys, &ext);
    Setup {
        sys,
        ext,
        strata,
        gen,
        layout,
    }
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn biped_body_advances_only_by_the_bracket_of_two_strata() {
    let s = setup(spec("biped"), 2);
    let names: Vec<&str> = s.ext.generators.iter().map(|g| g.name.as_str()).collect();
    assert_eq!(names, ["reach", "stroke"]);
    assert!(s
        .ext
        .generators
        .iter()
        .all(|g| g.transfer == Transfer::Direct));
    let p = s.sys.param_values();
    let planner = StratifiedPlanner::new(
        &s.strata,
        &s.gen,
        &s.layout,
        &p,
        StratifiedConfig::default(),
    )
    .unwrap();
    // without brackets the body cannot move: degree 1 is not manipulable, missing ∂x
    let s1 = setup(spec("biped"), 1);
    let p1 =
        StratifiedPlanner::new(&s1.strata, &s1.gen, &s1.layout, &p, Default::default()).unwrap();
    match p1.plan(&[0.0; 5], &[1.0, 0.0, 0.0, 0.0, 0.0]) {
        Err(PlanError::NotManipulable {
            rank, dim, missing, ..
        }) => {
            assert_eq!((rank, dim), (2, 3));
            assert!((missing[0][0].abs() - 1.0).abs() < 1e-9, "{missing:?}");
        }
        other => panic!("{other:?}"),
    }
    let goal = [1.0, 0.0, 0.0, 0.0, 0.0];
    let plan = planner.plan(&[0.0; 5], &goal).unwrap();
    // nilpotent: one pass, exact
    assert_eq!(plan.iterations, 1);
    assert!(plan.error < 1e-9, "{}", plan.error);
    let x = resimulate(&s.sys, &[0.0; 5], &plan.segments);
    assert!(dist(&x, &goal) < 1e-9, "{x:?}");
    // the gait alternates strata: lift, flow, place on S_2, then on S_1, …
    let roles: Vec<&str> = plan
        .segments
        .iter()
        .take(6)
        .map(|s| s.role.as_str())
        .collect();
    assert_eq!(roles, ["lift", "flow", "place", "lift", "flow", "place"]);
    assert_ne!(plan.segments[0].stratum, plan.segments[3].stratum);
    // no segment flows on the bottom stratum (nothing moves there)
    assert!(plan.segments.iter().all(|g| g.stratum != s.layout.bottom));
}

#[test]
fn walker_plans_and_keeps_contacts() {
    let s = setup(spec("walker"), 2);
    let p = s.sys.param_values();
    let planner = StratifiedPlanner::new(
        &s.strata,
        &s.gen,
        &s.layout,
        &p,
        StratifiedConfig::default(),
    )
    .unwrap();
    let goal = [1.0, 0.3, 0.0, 0.0];
    let plan = planner.plan(&[0.0; 4], &goal).unwrap();
    assert!(plan.error < 1e-8);
    assert!(
        plan.errors.windows(2).all(|w| w[1] < w[0]),
        "{:?}",
        plan.errors
    );
    let x = resimulate(&s.sys, &[0.0; 4], &plan.segments);
    assert!(dist(&x, &goal) < 1e-8, "{x:?}");
    // at degree 2 the order of the flows realises the brackets: every flow stays one-hot
    // (only at degree 1 are a stratum's flows merged into one with all inputs at once)
    assert!(plan
        .segments
        .iter()
        .all(|g| g.u.iter().filter(|&&v| v != 0.0).count() == 1));
}

fn variant(reach: &str) -> System {
    let text = std::fs::read_to_string(format!(
        "{}/../examples/specs/biped.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let old = r#"components = ["0", "1", "0", "0", "0"]"#;
    assert!(text.contains(old));
    System::from_toml(&text.replace(old, reach), "biped-variant.toml").unwrap()
}

#[test]
fn fields_that_do_not_commute_with_the_lift_are_pulled_back() {
    // reach = ∂a + h1 ∂b: [lift1, reach] = ∂b ≠ 0, so reach is pulled back by the lift
    // φ(x) = x + ε e_h1: φ^* reach = ∂a + (h1 + ε) ∂b
    let sys = variant(r#"components = ["0", "1", "h1", "0", "0"]"#);
    let s = setup(sys, 2);
    assert_eq!(s.ext.generators[0].transfer, Transfer::PullBack);
    let pb = &s.ext.system.fields()[0].field;
    let eps = 0.05;
    let at = [0.0, 0.0, 0.0, 0.0, 0.0];
    let mut pv = s.sys.param_values();
    pv.push(eps);
    let v: Vec<f64> =
        pb.0.iter()
            .map(|&c| s.ext.system.pool().eval(c, &at, &pv))
            .collect();
    assert_eq!(v, [0.0, 1.0, eps, 0.0, 0.0]);
    let cfg = StratifiedConfig {
        lift: eps,
        ..Default::default()
    };
    let p = s.sys.param_values();
    let planner = StratifiedPlanner::new(&s.strata, &s.gen, &s.layout, &p, cfg).unwrap();
    let goal = [0.5, 0.2, -0.3, 0.0, 0.0];
    let plan = planner.plan(&[0.0; 5], &goal).unwrap();
    let x = resimulate(&s.sys, &[0.0; 5], &plan.segments);
    assert!(
        dist(&x, &goal) < 1e-8,
        "{x:?} after {} passes",
        plan.iterations
    );
}

#[test]
fn a_pulled_back_field_that_leaves_the_bottom_stratum_is_refused() {
    // reach = ∂a + h1 ∂h2: φ^* reach = ∂a + (h1 + ε) ∂h2 is not tangent to {h1 = h2 = 0}
    let sys = variant(r#"components = ["0", "1", "0", "0", "h1"]"#);
    let s = setup(sys, 2);
    assert_eq!(s.ext.generators[0].tangency.len(), 1);
    let p = s.sys.param_values();
    let planner =
        StratifiedPlanner::new(&s.strata, &s.gen, &s.layout, &p, Default::default()).unwrap();
    let e = planner
        .plan(&[0.0; 5], &[0.5, 0.0, 0.0, 0.0, 0.0])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("not tangent to the bottom stratum") && e.contains("reach"),
        "{e}"
    );
}

#[test]
fn start_and_goal_must_lie_on_the_bottom_stratum() {
    let s = setup(spec("biped"), 2);
    let p = s.sys.param_values();
    let planner =
        StratifiedPlanner::new(&s.strata, &s.gen, &s.layout, &p, Default::default()).unwrap();
    let e = planner
        .plan(&[0.0; 5], &[1.0, 0.0, 0.0, 0.2, 0.0])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("the goal is not on the bottom stratum") && e.contains("foot1"),
        "{e}"
    );
    let e = planner.plan(&[0.0; 4], &[0.0; 5]).unwrap_err().to_string();
    assert!(e.contains("4 numbers"), "{e}");
}

#[test]
fn the_adaptive_step_halves_until_psi_stays_positive() {
    // Ψ = 0.3 − |a|: the reach of the gait must stay small; a long straight move needs halving
    let s = setup(spec("biped"), 2);
    let p = s.sys.param_values();
    let psi = |x: &[f64]| 0.3 - x[1].abs();
    let cfg = StratifiedConfig {
        samples: 4,
        ..Default::default()
    };
    let planner = StratifiedPlanner::new(&s.strata, &s.gen, &s.layout, &p, cfg)
        .unwrap()
        .with_psi(&psi);
    let goal = [1.0, 0.0, 0.0, 0.0, 0.0];
    let plan = planner.plan(&[0.0; 5], &goal).unwrap();
    assert!(plan.halvings > 0);
    assert!(plan.min_psi > 0.0);
    assert!(plan.conservative_step.is_finite() && plan.conservative_step > 0.0);
    let x = resimulate(&s.sys, &[0.0; 5], &plan.segments);
    assert!(dist(&x, &goal) < 1e-9);
    // an impossible margin is an error that says so
    let never = |_: &[f64]| -1.0;
    let planner = StratifiedPlanner::new(&s.strata, &s.gen, &s.layout, &p, Default::default())
        .unwrap()
        .with_psi(&never);
    let e = planner.plan(&[0.0; 5], &goal).unwrap_err().to_string();
    assert!(e.contains("not stable"), "{e}");
}

#[test]
fn a_stratum_set_that_is_not_manipulable_names_the_missing_direction() {
    // without the lever (stroke = ∂b), no bracket of the strata's fields moves the body
    let text = std::fs::read_to_string(format!(
        "{}/../examples/specs/biped.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let old = r#"components = ["a", "0", "1", "0", "0"]"#;
    assert!(text.contains(old));
    let sys = System::from_toml(
        &text.replace(old, r#"components = ["0", "0", "1", "0", "0"]"#),
        "biped-no-lever.toml",
    )
    .unwrap();
    for degree in 1..=3 {
        let s = setup(sys.clone(), degree);
        let p = s.sys.param_values();
        let planner =
            StratifiedPlanner::new(&s.strata, &s.gen, &s.layout, &p, Default::default()).unwrap();
        let e = planner
            .plan(&[0.0; 5], &[1.0, 0.0, 0.0, 0.0, 0.0])
            .unwrap_err();
        match &e {
            PlanError::NotManipulable {
                rank, dim, missing, ..
            } => {
                assert_eq!((*rank, *dim), (2, 3));
                assert!((missing[0][0].abs() - 1.0).abs() < 1e-9, "{missing:?}");
            }
            other => panic!("{other:?}"),
        }
        assert!(e.to_string().contains("not stratified manipulable"));
    }
}
