//! Generates a planner module for every example system, exactly as a user's crate would.

fn main() {
    let specs = [
        "unicycle",
        "brockett",
        "car",
        "car_two_trailers",
        "chained4",
        "chained5",
        "chained6",
        "walker",
        "all_functions",
    ];
    let mut config = lie_codegen::Config::new().degree(3);
    for s in specs {
        config = config.system(format!("specs/{s}.toml"));
    }
    if let Err(e) = config.compile() {
        // the located message was already printed as cargo::error=
        eprintln!("{e}");
        std::process::exit(1);
    }
}
