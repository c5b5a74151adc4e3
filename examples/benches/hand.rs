//! The egg plan of seed §5 (10 subsegments, force closure checked through Ψ at every segment
//! end) with generated and with interpreted code, the traced report stage, and a closed
//! loop's re-plan of the last subsegment from a measured state; the Allegro's plan and joint
//! trajectory.
//!
//! `cargo bench -p strata-examples --bench hand`

use criterion::{criterion_group, criterion_main, Criterion};
use lie_core::eval::{InterpretedSystem, SystemEval};
use lie_core::stratified::StratifiedExtension;
use planner::hand::{HandData, HandPlanner, HandSpec};
use std::path::PathBuf;

fn hands(c: &mut Criterion) {
    let mut g = c.benchmark_group("hand");
    g.sample_size(10)
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2));
    for (spec, strata, ext) in strata_examples::generated_stratified() {
        // the seed's hands (the Allegro has its own group below)
        if !spec.starts_with("specs/") || !spec.contains("hand") {
            continue;
        }
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(spec);
        let hand = HandSpec::from_file(&path).unwrap().hand;
        let sys = hand.system().unwrap();
        let extension = StratifiedExtension::new(&sys, None).unwrap();
        let is = InterpretedSystem::new(&sys, 1).unwrap();
        let ie = InterpretedSystem::new(&extension.system, 1).unwrap();
        let name = sys.name().to_string();
        // the hand's fields (all strata) and its stratified extended system, one evaluation
        let n = is.dim();
        let x: Vec<f64> = (0..n).map(|i| 0.05 + 0.03 * i as f64).collect();
        let p = sys.param_values();
        let mut pe = p.clone();
        pe.push(hand.lift);
        let mut out = vec![0.0; n * is.inputs()];
        g.bench_function(format!("{name}/fields/generated"), |b| {
            b.iter(|| strata.fields(std::hint::black_box(&x), &p, &mut out))
        });
        g.bench_function(format!("{name}/fields/interpreted"), |b| {
            b.iter(|| is.fields(std::hint::black_box(&x), &p, &mut out))
        });
        let mut oe = vec![0.0; n * ie.extended_len()];
        g.bench_function(format!("{name}/extended/generated"), |b| {
            b.iter(|| ext.extended(std::hint::black_box(&x), &pe, &mut oe))
        });
        g.bench_function(format!("{name}/extended/interpreted"), |b| {
            b.iter(|| ie.extended(std::hint::black_box(&x), &pe, &mut oe))
        });
        let generated = match spec {
            "specs/egg_hand.toml" => strata_examples::egg_hand::planner,
            _ => strata_examples::ellipsoid_hand::planner,
        };
        let interpreted = HandPlanner::from_file(&path).unwrap();
        let task = interpreted.task().unwrap();
        g.bench_function(format!("{name}/plan/generated"), |b| {
            // a fresh planner (generated: no I/O, no symbolic work): no force-closure results
            // carried between runs
            b.iter(|| {
                let p = generated();
                let untraced = p.settings().traced(false);
                p.plan_with(&task, &untraced, &mut HandData::new(), &mut |_, _| {})
                    .unwrap()
            })
        });
        g.bench_function(format!("{name}/plan/interpreted"), |b| {
            let untraced = interpreted.settings().traced(false);
            // a fresh workspace each run: no force-closure results carried between runs
            b.iter(|| {
                interpreted
                    .plan_with(&task, &untraced, &mut HandData::new(), &mut |_, _| {})
                    .unwrap()
            })
        });
        g.bench_function(format!("{name}/plan+trace/generated"), |b| {
            b.iter(|| generated().plan(&task).unwrap())
        });
        // closed loop: the last subsegment re-planned from a measured state (here the task's
        // pose there, the contacts under the rays), traced as `replan` always is
        let p = generated();
        let last = task.subsegments - 1;
        let rotation = planner::rotation::rodrigues(
            task.axis,
            task.angle * last as f64 / task.subsegments as f64,
        );
        let contacts = (0..p.model().hand.fingers.len())
            .map(|i| p.model().nominal_contact(i, &rotation, None).unwrap())
            .collect();
        let mut resume = planner::hand::Resume {
            subsegment: last,
            rotation,
            position: [0.0; 3],
            contacts,
            joints: None,
        };
        // the hand's measured joints, as a closed loop passes them: those of a first re-plan
        let first = p
            .replan(&task, &resume, &p.settings(), &mut HandData::new())
            .unwrap();
        resume.joints = Some(first.frames[0].joints.clone());
        // a fresh workspace each run: measured contacts are new, so no μ* is memoised yet
        g.bench_function(format!("{name}/replan-one-subsegment/generated"), |b| {
            b.iter(|| {
                p.replan(&task, &resume, &p.settings(), &mut HandData::new())
                    .unwrap()
            })
        });
    }
    g.finish();
}

/// The Allegro hand from its URDF (examples/hands/allegro/sphere.toml): its 2π plan (traced),
/// run time and generated (`strata_examples::allegro_sphere`), and the plan's joint trajectory
/// at 50 samples a second (4 881 samples: inverse kinematics one after another, then the
/// links', fingers' and palm's clearances on every core).
fn allegro(c: &mut Criterion) {
    let mut g = c.benchmark_group("hand");
    g.sample_size(10)
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(5));
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("hands/allegro/sphere.toml");
    let p = HandPlanner::from_file(&path).unwrap();
    let task = p.task().unwrap();
    g.bench_function("allegro_sphere/plan", |b| {
        b.iter(|| {
            p.plan_with(&task, &p.settings(), &mut HandData::new(), &mut |_, _| {})
                .unwrap()
        })
    });
    // the same plan from the module build.rs generates (chains, Jacobians and surface as code)
    let generated = strata_examples::allegro_sphere::planner();
    g.bench_function("allegro_sphere/plan/generated", |b| {
        b.iter(|| {
            generated
                .plan_with(&task, &p.settings(), &mut HandData::new(), &mut |_, _| {})
                .unwrap()
        })
    });
    let plan = p.plan(&task).unwrap();
    g.bench_function("allegro_sphere/trajectory", |b| {
        b.iter(|| p.trajectory(&plan, 50.0).unwrap())
    });
    g.finish();
}

criterion_group!(benches, hands, allegro);
criterion_main!(benches);
