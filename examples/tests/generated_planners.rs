//! Every generated module is a complete planner: `planner()` plans with no file I/O and no
//! symbolic work, and agrees with the run-time planner of the same spec.

use std::path::Path;

fn spec(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("specs/{name}.toml"))
}

#[test]
fn a_generated_smooth_planner_plans_like_the_run_time_one() {
    let (from, to) = ([0.0; 5], [0.2, 0.1, 0.1, 0.05, 0.0]);
    // 24 subsegments per pass: with the default 4 the real motion strays near a singularity
    let config = planner::plan::PlannerConfig {
        segments: 24,
        ..Default::default()
    };
    let mut generated = strata_examples::car_two_trailers::planner();
    generated.config = config.clone();
    assert_eq!(
        generated.degree(),
        strata_examples::car_two_trailers::DEGREE
    );
    let plan = generated.plan(&from, &to).unwrap();
    assert!(plan.error < 1e-8, "{}", plan.error);
    let sys = lie_core::system::System::from_file(&spec("car_two_trailers")).unwrap();
    let mut run_time = planner::SystemPlanner::interpreted(&sys, generated.degree()).unwrap();
    run_time.config = config;
    let other = run_time.plan(&from, &to).unwrap();
    assert_eq!(plan.segments.len(), other.segments.len());
    for (a, b) in plan.final_state.iter().zip(&other.final_state) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
}

#[test]
fn a_generated_stratified_planner_plans_the_biped_gait() {
    let generated = strata_examples::biped::planner();
    let plan = generated
        .plan(&[0.0; 5], &[1.0, 0.0, 0.0, 0.0, 0.0])
        .unwrap();
    assert!(
        plan.error < 1e-8 && plan.lifts > 0,
        "{} {}",
        plan.error,
        plan.lifts
    );
    let sys = lie_core::system::System::from_file(&spec("biped")).unwrap();
    let run_time =
        planner::StratifiedSystemPlanner::interpreted(&sys, Some(generated.degree()), &[]).unwrap();
    let other = run_time
        .plan(&[0.0; 5], &[1.0, 0.0, 0.0, 0.0, 0.0])
        .unwrap();
    assert_eq!(plan.segments, other.segments);
}

#[test]
fn a_generated_hand_planner_matches_the_run_time_one() {
    let generated = strata_examples::egg_hand::planner();
    assert_eq!(
        generated.fingerprint(),
        Some(strata_examples::egg_hand::FINGERPRINT)
    );
    let task = strata_examples::egg_hand::task();
    let untraced = generated.settings().traced(false);
    let mut data = planner::hand::HandData::new();
    let a = generated
        .plan_with(&task, &untraced, &mut data, &mut |_, _| {})
        .unwrap();
    let run_time = planner::hand::HandPlanner::from_file(&spec("egg_hand")).unwrap();
    assert_eq!(run_time.fingerprint(), None);
    let b = run_time
        .plan_with(
            &task,
            &untraced,
            &mut planner::hand::HandData::new(),
            &mut |_, _| {},
        )
        .unwrap();
    assert_eq!(a.segments.len(), b.segments.len());
    assert!((a.mu_max - b.mu_max).abs() < 1e-9);
    assert!(a.rotation_error < 1e-10 && b.rotation_error < 1e-10);
}

#[test]
fn the_allegro_from_its_urdf_generated_by_build_rs_plans_like_the_run_time_one() {
    // a real hand's module (examples/build.rs, from hands/allegro/sphere.toml and its URDF):
    // its chains, Jacobians and surface as code give the run-time planner's plan, and the
    // traced joints of every segment end (inverse kinematics on the generated chains)
    let generated = strata_examples::allegro_sphere::planner();
    assert_eq!(
        generated.fingerprint(),
        Some(strata_examples::allegro_sphere::FINGERPRINT)
    );
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("hands/allegro/sphere.toml");
    let run_time = planner::hand::HandPlanner::from_file(&path).unwrap();
    let task = run_time.task().unwrap();
    let (a, b) = (
        generated.plan(&task).unwrap(),
        run_time.plan(&task).unwrap(),
    );
    assert_eq!(a.segments.len(), b.segments.len());
    assert!(
        (a.mu_max - b.mu_max).abs() < 1e-9,
        "{} vs {}",
        a.mu_max,
        b.mu_max
    );
    assert!(a.rotation_error < 1e-10 && b.rotation_error < 1e-10);
    assert_eq!(a.frames.len(), b.frames.len());
    for (k, (fa, fb)) in a.frames.iter().zip(&b.frames).enumerate() {
        for (ja, jb) in fa.joints.iter().flatten().zip(fb.joints.iter().flatten()) {
            assert!((ja - jb).abs() < 1e-9, "frame {k}: {ja} vs {jb}");
        }
    }
}

#[test]
fn the_generated_surface_point_has_the_charts_bits() {
    // the generated geometry's `surface_point` (the point's nodes alone) against its own
    // chart and against the run-time tapes, bit for bit
    let generated = strata_examples::egg_hand::planner();
    let run_time = planner::hand::HandPlanner::from_file(&spec("egg_hand")).unwrap();
    let (g, t) = (&generated.model().surface, &run_time.model().surface);
    let bits = |p: [f64; 3]| p.map(f64::to_bits);
    for k in 0..200 {
        let (u, v) = (-1.4 + 0.014 * k as f64, -3.1 + 0.031 * k as f64);
        assert_eq!(
            bits(g.point(u, v).into()),
            bits(g.chart(u, v).0.into()),
            "at ({u}, {v})"
        );
        assert_eq!(
            bits(g.point(u, v).into()),
            bits(t.point(u, v).into()),
            "at ({u}, {v})"
        );
    }
}
