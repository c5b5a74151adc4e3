//! The car with two trailers planned with different numbers of first-pass subsegments: time
//! (min of 20 plans, generated code), passes, real segments and the error after each pass —
//! the table behind the benchmark's choice of 24 in `BENCHMARKS.md`.
//!
//! `cargo run --release -p strata-examples --example subsegment_scan`

use lie_core::system::System;
use planner::plan::{Planner, PlannerConfig};
use strata_examples::generated_systems;

fn main() {
    let spec = "specs/car_two_trailers.toml";
    let (_, generated) = generated_systems()
        .into_iter()
        .find(|(s, _)| *s == spec)
        .expect("the car with two trailers is generated");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let sys = System::from_file(&root.join(spec)).expect("spec parses");
    let p = sys.param_values();
    let goal = [0.2, 0.1, 0.1, 0.05, 0.0];
    for segments in [16, 20, 24, 28, 32, 40] {
        let config = PlannerConfig {
            segments,
            ..Default::default()
        };
        let planner = Planner::new(generated.as_ref(), &p, config).expect("planner");
        let mut best = f64::INFINITY;
        let mut result = None;
        for _ in 0..20 {
            let t0 = std::time::Instant::now();
            let r = planner.plan(&[0.0; 5], &goal);
            best = best.min(t0.elapsed().as_secs_f64() * 1e3);
            result = Some(r);
        }
        match result.expect("20 runs") {
            Ok(plan) => {
                let errors: Vec<String> = plan.errors.iter().map(|e| format!("{e:.1e}")).collect();
                println!(
                    "{segments} subsegments: {best:.2} ms, {} passes, {} segments, errors {}",
                    plan.iterations,
                    plan.segments.len(),
                    errors.join(" ")
                );
            }
            Err(e) => println!("{segments} subsegments: {e}"),
        }
    }
}
