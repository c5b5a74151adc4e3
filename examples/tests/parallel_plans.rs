//! One [`HandPlanner`] shared by threads, one [`HandData`] each (the model is immutable,
//! `Send + Sync`): eight egg tasks about different axes planned in parallel (rayon) give the
//! serial plans bit for bit.

use planner::hand::{HandData, HandPlan, HandPlanner, Task};
use rayon::prelude::*;

/// Everything a plan says about the motion (not its timings), with every float printed
/// round-trip exactly.
fn motion(p: &HandPlan) -> String {
    format!(
        "{:?} {:?} {:?} {:?} {:?} {:?}",
        p.segments, p.frames, p.chart_states, p.mu_max, p.rotation_error, p.clearance
    )
}

/// Eight quarter turns about axes spread around the egg.
fn tasks() -> Vec<Task> {
    (0..8)
        .map(|k| {
            let a = k as f64 * std::f64::consts::PI / 4.0;
            let axis = [a.cos(), a.sin(), 0.5 + 0.1 * k as f64];
            let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
            Task {
                axis: axis.map(|c| c / n),
                angle: std::f64::consts::FRAC_PI_2,
                subsegments: 3,
            }
        })
        .collect()
}

fn plan_all(planner: &HandPlanner, tasks: &[Task], parallel: bool) -> Vec<String> {
    let settings = planner.settings();
    let one = |t: &Task| {
        let mut data = HandData::new();
        motion(
            &planner
                .plan_with(t, &settings, &mut data, &mut |_, _| {})
                .unwrap(),
        )
    };
    if parallel {
        tasks.par_iter().map(one).collect()
    } else {
        tasks.iter().map(one).collect()
    }
}

#[test]
fn eight_egg_tasks_in_parallel_equal_the_serial_plans_bit_for_bit() {
    let planner = strata_examples::egg_hand::planner();
    let tasks = tasks();
    let serial = plan_all(&planner, &tasks, false);
    let parallel = plan_all(&planner, &tasks, true);
    assert_eq!(serial.len(), 8);
    for (k, (a, b)) in serial.iter().zip(&parallel).enumerate() {
        assert!(
            a == b,
            "task {k}: the parallel plan differs from the serial one"
        );
    }
    // the tasks are different motions
    assert!(serial.windows(2).all(|w| w[0] != w[1]));
}
