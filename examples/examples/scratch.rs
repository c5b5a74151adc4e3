use lie_core::system::System;
use planner::plan::{Planner, PlannerConfig};
use strata_examples::generated_systems;

fn main() {
    let spec = "specs/car_two_trailers.toml";
    let (_, generated) = generated_systems()
        .into_iter()
        .find(|(s, _)| *s == spec)
        .unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let sys = System::from_file(&root.join(spec)).unwrap();
    let p = sys.param_values();
    let goal = [0.2, 0.1, 0.1, 0.05, 0.0];
    for segs in [16, 20, 24, 28, 32, 40] {
        let config = PlannerConfig {
            segments: segs,
            ..Default::default()
        };
        let planner = Planner::new(generated.as_ref(), &p, config).unwrap();
        let mut best = f64::INFINITY;
        let mut plan = None;
        for _ in 0..20 {
            let t0 = std::time::Instant::now();
            let mut per = vec![];
            let r = planner.plan_with_progress(&[0.0; 5], &goal, &mut |pr| {
                per.push((pr.pass, pr.subsegments))
            });
            best = best.min(t0.elapsed().as_secs_f64() * 1e3);
            plan = Some((r, per));
        }
        let (r, per) = plan.unwrap();
        match r {
            Ok(plan) => {
                let mut passes: Vec<usize> = vec![];
                for (pa, k) in &per {
                    if passes.len() < *pa {
                        passes.push(*k);
                    }
                }
                println!(
                    "segs {segs}: {best:.2} ms, {} segments, errors {:?}, subsegs per pass {:?}",
                    plan.segments.len(),
                    plan.errors
                        .iter()
                        .map(|e| format!("{e:.1e}"))
                        .collect::<Vec<_>>(),
                    passes
                );
            }
            Err(e) => println!("segs {segs}: error {e}"),
        }
    }
}
