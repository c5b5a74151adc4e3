//! Minimum and median wall time of N plans of the car with two trailers (generated and
//! interpreted), the target of issue 5 — min-of-N is steadier than a mean on a noisy machine.
//!
//! `cargo run --release -p strata-examples --example plan_time -- [N] [generated|interpreted]`

use lie_core::eval::InterpretedSystem;
use lie_core::system::System;
use planner::plan::{Planner, PlannerConfig};
use strata_examples::{degree_of, generated_systems};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(30);
    let spec = "specs/car_two_trailers.toml";
    let (_, generated) = generated_systems()
        .into_iter()
        .find(|(s, _)| *s == spec)
        .unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let sys = System::from_file(&root.join(spec)).unwrap();
    let interp = InterpretedSystem::new(&sys, degree_of(generated.as_ref())).unwrap();
    let p = sys.param_values();
    let config = PlannerConfig {
        segments: 24,
        ..Default::default()
    };
    let goal = [0.2, 0.1, 0.1, 0.05, 0.0];
    let only = std::env::args().nth(2);
    for (kind, s) in [
        ("generated", generated.as_ref()),
        ("interpreted", &interp as _),
    ] {
        if only.as_deref().is_some_and(|o| o != kind) {
            continue;
        }
        let planner = Planner::new(s, &p, config.clone()).unwrap();
        let mut times = Vec::new();
        let mut plan = None;
        for _ in 0..n {
            let t0 = std::time::Instant::now();
            plan = Some(planner.plan(&[0.0; 5], &goal).unwrap());
            times.push(t0.elapsed().as_secs_f64() * 1e3);
        }
        times.sort_by(f64::total_cmp);
        let plan = plan.unwrap();
        println!(
            "car_two_trailers {kind}: min {:.2} ms, median {:.2} ms ({} segments, {} passes, error {:.1e})",
            times[0],
            times[n / 2],
            plan.segments.len(),
            plan.iterations,
            plan.error
        );
    }
}
