//! Plans checked by an independent simulation of their segments.

use lie_core::eval::{InterpretedSystem, SystemEval};
use lie_core::system::System;
use planner::plan::{PlanError, Planner, PlannerConfig, Segment};

fn load(name: &str, degree: usize) -> (System, InterpretedSystem) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../examples/specs/{name}.toml"));
    let sys = System::from_file(&path).unwrap();
    let interp = InterpretedSystem::new(&sys, degree).unwrap();
    (sys, interp)
}

/// Fixed-step RK4, independent of the planner's adaptive integrator.
fn rk4_segments(sys: &dyn SystemEval, p: &[f64], x0: &[f64], segs: &[Segment]) -> Vec<f64> {
    let (n, m) = (sys.dim(), sys.inputs());
    let f = |x: &[f64], u: &[f64]| {
        let mut g = vec![0.0; n * m];
        sys.fields(x, p, &mut g);
        (0..n)
            .map(|i| (0..m).map(|j| u[j] * g[j * n + i]).sum::<f64>())
            .collect::<Vec<f64>>()
    };
    let mut x = x0.to_vec();
    for s in segs {
        let steps = (s.duration * 2000.0).ceil().max(1.0) as usize;
        let h = s.duration / steps as f64;
        for _ in 0..steps {
            let k1 = f(&x, &s.u);
            let y: Vec<f64> = x.iter().zip(&k1).map(|(a, b)| a + 0.5 * h * b).collect();
            let k2 = f(&y, &s.u);
            let y: Vec<f64> = x.iter().zip(&k2).map(|(a, b)| a + 0.5 * h * b).collect();
            let k3 = f(&y, &s.u);
            let y: Vec<f64> = x.iter().zip(&k3).map(|(a, b)| a + h * b).collect();
            let k4 = f(&y, &s.u);
            for i in 0..n {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
    }
    x
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn nilpotent_systems_reach_the_goal_in_one_pass() {
    for (name, degree, goal) in [
        ("brockett", 2, vec![1.0, -0.5, 0.7]),
        ("chained4", 3, vec![1.0, 0.5, -0.3, 0.2]),
        ("chained5", 4, vec![0.5, -0.5, 0.2, 0.1, -0.1]),
    ] {
        let (sys, interp) = load(name, degree);
        let planner = Planner::new(
            &interp,
            &sys.param_values(),
            PlannerConfig {
                segments: 1,
                ..Default::default()
            },
        )
        .unwrap();
        let from = vec![0.0; goal.len()];
        let plan = planner.plan(&from, &goal).unwrap();
        assert_eq!(plan.iterations, 1, "{name}: {:?}", plan.errors);
        assert!(plan.error < 1e-9, "{name}: {}", plan.error);
        let x = rk4_segments(&interp, &sys.param_values(), &from, &plan.segments);
        assert!(
            dist(&x, &goal) < 1e-9,
            "{name}: independent simulation {}",
            dist(&x, &goal)
        );
    }
}

#[test]
fn unicycle_converges_with_falling_error() {
    let (sys, interp) = load("unicycle", 2);
    let planner = Planner::new(
        &interp,
        &[],
        PlannerConfig {
            segments: 4,
            ..Default::default()
        },
    )
    .unwrap();
    let (from, goal) = ([0.0, 0.0, 0.0], [0.3, 0.4, 0.2]);
    let plan = planner.plan(&from, &goal).unwrap();
    assert!(plan.error <= 1e-8, "{:?}", plan.errors);
    assert!(
        plan.errors.windows(2).all(|w| w[1] < w[0]),
        "{:?}",
        plan.errors
    );
    let x = rk4_segments(&interp, &sys.param_values(), &from, &plan.segments);
    assert!(dist(&x, &goal) < 1e-8);
}

#[test]
fn bad_input_and_singularities() {
    let (_, interp) = load("unicycle", 2);
    let planner = Planner::new(&interp, &[], PlannerConfig::default()).unwrap();
    assert!(matches!(
        planner.plan(&[0.0, 0.0], &[1.0, 0.0, 0.0]),
        Err(PlanError::Input(_))
    ));
    assert!(matches!(
        planner.plan(&[0.0, 0.0, f64::NAN], &[1.0, 0.0, 0.0]),
        Err(PlanError::Input(_))
    ));
    // without brackets the unicycle is not controllable: a clear error, not a plan
    let (_, flat) = load("unicycle", 1);
    let p1 = Planner::new(&flat, &[], PlannerConfig::default()).unwrap();
    assert!(matches!(
        p1.plan(&[0.0; 3], &[0.0, 1.0, 0.0]),
        Err(PlanError::Singular { .. })
    ));
    assert!(Planner::new(&interp, &[1.0], PlannerConfig::default()).is_err());
}
