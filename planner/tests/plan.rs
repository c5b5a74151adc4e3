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
    // fields undefined on the path (sqrt of a negative number): a located error, not NaN inputs
    let sys = lie_core::system::SystemBuilder::new("root")
        .states(["x", "y", "z"])
        .field("g1", ["1", "0", "0"])
        .field("g2", ["0", "1", "sqrt(x)"])
        .build()
        .unwrap();
    let root = InterpretedSystem::new(&sys, 2).unwrap();
    let planner = Planner::new(&root, &[], PlannerConfig::default()).unwrap();
    match planner.plan(&[0.5, 0.0, 0.0], &[-1.0, 0.0, 0.0]) {
        Err(PlanError::Input(msg)) => assert!(msg.contains("not finite"), "{msg}"),
        other => panic!("expected a non-finite error, got {other:?}"),
    }
}

#[test]
fn more_examples() {
    // the step-3 model system, steered 0 → (1, 2, 4, 5, 12) in one pass
    let (sys, interp) = load("model3", 3);
    let planner = Planner::new(
        &interp,
        &sys.param_values(),
        PlannerConfig {
            segments: 1,
            ..Default::default()
        },
    )
    .unwrap();
    let goal = [1.0, 2.0, 4.0, 5.0, 12.0];
    let plan = planner.plan(&[0.0; 5], &goal).unwrap();
    assert_eq!(plan.iterations, 1);
    assert!(
        dist(
            &rk4_segments(&interp, &[], &[0.0; 5], &plan.segments),
            &goal
        ) < 1e-9
    );
    // chained form with 6 states needs brackets of degree 5
    let (sys, interp) = load("chained6", 5);
    let planner = Planner::new(
        &interp,
        &sys.param_values(),
        PlannerConfig {
            segments: 1,
            ..Default::default()
        },
    )
    .unwrap();
    let goal = [0.3, -0.2, 0.1, 0.2, -0.1, 0.05];
    let plan = planner.plan(&[0.0; 6], &goal).unwrap();
    assert_eq!(plan.iterations, 1);
    assert!(
        dist(
            &rk4_segments(&interp, &[], &[0.0; 6], &plan.segments),
            &goal
        ) < 1e-9
    );
    // kinematic car with one trailer
    let (sys1, interp1) = load("car_one_trailer", 4);
    let p1 = Planner::new(
        &interp1,
        &sys1.param_values(),
        PlannerConfig {
            segments: 16,
            ..Default::default()
        },
    )
    .unwrap();
    let goal1 = [0.2, 0.1, 0.1, 0.0, 0.05];
    let plan1 = p1.plan(&[0.0; 5], &goal1).unwrap();
    assert!(
        plan1.errors.windows(2).all(|w| w[1] < w[0]),
        "{:?}",
        plan1.errors
    );
    assert!(
        dist(
            &rk4_segments(&interp1, &sys1.param_values(), &[0.0; 5], &plan1.segments),
            &goal1
        ) < 1e-8
    );
    // car with two trailers (not nilpotent): converges, error falling every pass
    let (sys, interp) = load("car_two_trailers", 4);
    // with few subsegments the real motion strays into a near-singular region: a clear error
    let coarse = Planner::new(
        &interp,
        &sys.param_values(),
        PlannerConfig {
            segments: 4,
            ..Default::default()
        },
    )
    .unwrap();
    let goal = [0.2, 0.1, 0.1, 0.05, 0.0];
    assert!(matches!(
        coarse.plan(&[0.0; 5], &goal),
        Err(PlanError::Singular { .. })
    ));
    // 24 subsegments: the benchmarked configuration (`plan_time`); 32: more, shorter ones
    for segments in [24, 32] {
        let planner = Planner::new(
            &interp,
            &sys.param_values(),
            PlannerConfig {
                segments,
                ..Default::default()
            },
        )
        .unwrap();
        let plan = planner.plan(&[0.0; 5], &goal).unwrap();
        assert!(plan.error <= 1e-8, "{segments}: {:?}", plan.errors);
        assert!(
            plan.errors.windows(2).all(|w| w[1] < w[0]),
            "{segments}: {:?}",
            plan.errors
        );
        assert!(
            dist(
                &rk4_segments(&interp, &sys.param_values(), &[0.0; 5], &plan.segments),
                &goal
            ) < 1e-8
        );
    }
}

/// Murray–Sastry sinusoids on the chained form: u1 = a sin ωt, u2 = b cos kωt over 2π/ω give
/// Δx_{k+2} = (a/2ω)^k (b/k!) (2π/ω); and Brockett's integrator with u = (cos t, sin t) over 2π
/// gives Δz = 2π. Both through the same simulator the plans are checked with.
#[test]
fn classical_displacements() {
    use planner::integrate::{dopri5, Tolerances};
    let (_, ch) = load("chained6", 1);
    let (a, b, w) = (0.7, 0.4, 1.3f64);
    for k in 1..=3usize {
        let x = dopri5(
            |t, x, dx| {
                let mut g = vec![0.0; 12];
                ch.fields(x, &[], &mut g);
                let u = [a * (w * t).sin(), b * (k as f64 * w * t).cos()];
                for i in 0..6 {
                    dx[i] = u[0] * g[i] + u[1] * g[6 + i];
                }
            },
            0.0,
            2.0 * std::f64::consts::PI / w,
            &[0.0; 6],
            Tolerances::default(),
        )
        .unwrap();
        let fact: f64 = (1..=k).map(|i| i as f64).product();
        let want = (a / (2.0 * w)).powi(k as i32) * (b / fact) * (2.0 * std::f64::consts::PI / w);
        assert!(
            (x[k + 1] - want).abs() < 1e-10,
            "k = {k}: {} vs {want}",
            x[k + 1]
        );
    }
    let (_, br) = load("brockett", 1);
    let x = dopri5(
        |t, x, dx| {
            let mut g = vec![0.0; 6];
            br.fields(x, &[], &mut g);
            let u = [t.cos(), t.sin()];
            for i in 0..3 {
                dx[i] = u[0] * g[i] + u[1] * g[3 + i];
            }
        },
        0.0,
        2.0 * std::f64::consts::PI,
        &[0.0; 3],
        Tolerances::default(),
    )
    .unwrap();
    assert!(
        (x[2] - 2.0 * std::f64::consts::PI).abs() < 1e-10,
        "{}",
        x[2]
    );
}

fn rz(a: f64) -> [[f64; 3]; 3] {
    [
        [a.cos(), -a.sin(), 0.0],
        [a.sin(), a.cos(), 0.0],
        [0.0, 0.0, 1.0],
    ]
}
fn ry(a: f64) -> [[f64; 3]; 3] {
    [
        [a.cos(), 0.0, a.sin()],
        [0.0, 1.0, 0.0],
        [-a.sin(), 0.0, a.cos()],
    ]
}
fn mm(a: [[f64; 3]; 3], b: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// The ball–plate spec against rolling itself: Ṙ = ŵ R with w = (wx, wy, 0), ẋ = wy, ẏ = −wx,
/// integrated directly on rotation matrices, must match the Euler-angle model.
#[test]
fn ball_plate_model_matches_rolling_and_plans() {
    let (sys, ball) = load("ball_plate", 3);
    let x0 = [0.0, 0.0, 0.3, 1.2, -0.4];
    let segs: Vec<Segment> = [
        (1.0, 0.0, 0.4),
        (0.0, 1.0, 0.3),
        (-1.0, 0.0, 0.2),
        (0.0, -1.0, 0.5),
        (1.0, 0.0, 0.1),
    ]
    .iter()
    .map(|&(a, b, t)| Segment {
        u: vec![a, b],
        duration: t,
    })
    .collect();
    let x = rk4_segments(&ball, &[], &x0, &segs);
    let mut r = mm(mm(rz(x0[2]), ry(x0[3])), rz(x0[4]));
    let mut pos = [0.0, 0.0];
    for s in &segs {
        let (wx, wy) = (s.u[0], s.u[1]);
        let steps = 20000;
        let h = s.duration / steps as f64;
        let what = [[0.0, 0.0, wy], [0.0, 0.0, -wx], [-wy, wx, 0.0]];
        for _ in 0..steps {
            // RK4 on Ṙ = ŵ R (ŵ constant on the segment)
            let f = |r: [[f64; 3]; 3]| mm(what, r);
            let add = |a: [[f64; 3]; 3], b: [[f64; 3]; 3], c: f64| {
                let mut o = a;
                for i in 0..3 {
                    for j in 0..3 {
                        o[i][j] += c * b[i][j];
                    }
                }
                o
            };
            let k1 = f(r);
            let k2 = f(add(r, k1, h / 2.0));
            let k3 = f(add(r, k2, h / 2.0));
            let k4 = f(add(r, k3, h));
            for i in 0..3 {
                for j in 0..3 {
                    r[i][j] += h / 6.0 * (k1[i][j] + 2.0 * k2[i][j] + 2.0 * k3[i][j] + k4[i][j]);
                }
            }
        }
        pos[0] += wy * s.duration;
        pos[1] -= wx * s.duration;
    }
    let re = mm(mm(rz(x[2]), ry(x[3])), rz(x[4]));
    for i in 0..3 {
        for j in 0..3 {
            assert!(
                (re[i][j] - r[i][j]).abs() < 1e-9,
                "R[{i}][{j}]: {} vs {}",
                re[i][j],
                r[i][j]
            );
        }
    }
    assert!((x[0] - pos[0]).abs() < 1e-12 && (x[1] - pos[1]).abs() < 1e-12);
    // and the planner steers it, the error falling every pass
    let planner = Planner::new(
        &ball,
        &sys.param_values(),
        PlannerConfig {
            segments: 4,
            ..Default::default()
        },
    )
    .unwrap();
    let (from, goal) = (
        [0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0],
        [0.2, -0.1, 0.1, 1.5, 0.1],
    );
    let plan = planner.plan(&from, &goal).unwrap();
    assert!(
        plan.errors.windows(2).all(|w| w[1] < w[0]),
        "{:?}",
        plan.errors
    );
    assert!(dist(&rk4_segments(&ball, &[], &from, &plan.segments), &goal) < 1e-8);
}

#[test]
fn user_path_and_parallel_parking() {
    let (_, interp) = load("unicycle", 2);
    let planner = Planner::new(&interp, &[], PlannerConfig::default()).unwrap();
    // parallel parking: a pure sideways displacement
    let plan = planner.plan(&[0.0; 3], &[0.0, 0.5, 0.0]).unwrap();
    assert!(
        dist(
            &rk4_segments(&interp, &[], &[0.0; 3], &plan.segments),
            &[0.0, 0.5, 0.0]
        ) < 1e-8
    );
    // a user path through a via point
    let goal = [1.0, 0.0, 0.0];
    let via = vec![vec![0.3, 0.2, 0.0]];
    let plan = planner
        .plan_via(&[0.0; 3], &via, &goal, &mut |_| {})
        .unwrap();
    assert!(
        dist(
            &rk4_segments(&interp, &[], &[0.0; 3], &plan.segments),
            &goal
        ) < 1e-8
    );
    assert!(planner
        .plan_via(&[0.0; 3], &[vec![0.0]], &goal, &mut |_| {})
        .is_err());
}

#[test]
fn constant_fields_flow_exactly() {
    // `slide` depends on a parameter only, so it is constant: its segments are the exact
    // flow x + t g; mixed with a non-constant field the simulation still matches RK4
    let sys = lie_core::system::SystemBuilder::new("slider")
        .states(["x", "y", "z"])
        .param("a", 0.7)
        .field("slide", ["a", "0", "1"])
        .field("lift", ["0", "1", "x"])
        .build()
        .unwrap();
    let interp = InterpretedSystem::new(&sys, 2).unwrap();
    assert!(interp.field_is_constant(0) && !interp.field_is_constant(1));
    let p = sys.param_values();
    let seg = |u: [f64; 2], duration| Segment {
        u: u.to_vec(),
        duration,
    };
    let x =
        planner::plan::simulate(&interp, &p, &[0.1, 0.2, 0.3], &[seg([-1.0, 0.0], 2.5)]).unwrap();
    assert_eq!(x, vec![0.1 - 0.7 * 2.5, 0.2, 0.3 - 2.5]);
    let segs = [
        seg([1.0, 0.0], 0.4),
        seg([0.0, 1.0], 0.3),
        seg([-1.0, 0.0], 0.4),
        seg([0.5, -1.0], 0.3),
    ];
    let x0 = [0.0, 0.0, 0.0];
    let x = planner::plan::simulate(&interp, &p, &x0, &segs).unwrap();
    assert!(dist(&x, &rk4_segments(&interp, &p, &x0, &segs)) < 1e-11);
}

/// A user's own `SystemEval` with only the required methods (no per-field evaluation, no
/// constant-field flags) plans exactly like the interpreted system it wraps.
#[test]
fn required_methods_suffice() {
    struct Minimal<'a>(&'a dyn SystemEval);
    impl SystemEval for Minimal<'_> {
        fn name(&self) -> &str {
            self.0.name()
        }
        fn dim(&self) -> usize {
            self.0.dim()
        }
        fn params(&self) -> usize {
            self.0.params()
        }
        fn inputs(&self) -> usize {
            self.0.inputs()
        }
        fn extended_len(&self) -> usize {
            self.0.extended_len()
        }
        fn constraints_len(&self) -> usize {
            self.0.constraints_len()
        }
        fn fields(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
            self.0.fields(x, p, out)
        }
        fn extended(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
            self.0.extended(x, p, out)
        }
        fn extended_jacobians(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
            self.0.extended_jacobians(x, p, out)
        }
        fn constraints(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
            self.0.constraints(x, p, out)
        }
        fn constraint_gradients(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
            self.0.constraint_gradients(x, p, out)
        }
    }
    let (sys, interp) = load("unicycle", 2);
    let minimal = Minimal(&interp);
    assert!(!minimal.field_is_constant(1) && interp.field_is_constant(1));
    let mut col = [0.0; 3];
    minimal.field(0, &[0.0, 0.0, 0.3], &[], &mut col);
    assert_eq!(col, [0.3f64.cos(), 0.3f64.sin(), 0.0]);
    let config = PlannerConfig {
        segments: 4,
        ..Default::default()
    };
    let p = sys.param_values();
    let goal = [0.3, 0.4, 0.2];
    let a = Planner::new(&interp, &p, config.clone())
        .unwrap()
        .plan(&[0.0; 3], &goal)
        .unwrap();
    let b = Planner::new(&minimal, &p, config)
        .unwrap()
        .plan(&[0.0; 3], &goal)
        .unwrap();
    assert_eq!(a.segments.len(), b.segments.len());
    assert!(a.error <= 1e-8 && b.error <= 1e-8);
    assert!(dist(&a.final_state, &b.final_state) < 1e-12);
}
