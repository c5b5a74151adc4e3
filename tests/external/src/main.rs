mod my_hand {
    include!(concat!(env!("OUT_DIR"), "/hand.rs"));
}

fn main() -> Result<(), planner::hand::HandError> {
    let plan = my_hand::planner().plan(&my_hand::task())?;
    println!(
        "{} segments, rotation error {:.1e}, max mu* {:.4}",
        plan.segments.len(),
        plan.rotation_error,
        plan.mu_max
    );
    Ok(())
}
