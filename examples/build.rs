//! Generates a planner module for every example system, exactly as a user's crate would.

fn main() {
    // (spec, bracket degree): the least degree at which each system's rank condition holds
    let specs = [
        ("unicycle", 3),
        ("brockett", 3),
        ("car", 3),
        ("car_one_trailer", 4),
        ("car_two_trailers", 4),
        ("chained4", 3),
        ("chained5", 4),
        ("chained6", 5),
        ("model3", 3),
        ("ball_plate", 3),
        ("walker", 1),
        ("biped", 2),
        ("egg_hand", 1),
        ("ellipsoid_hand", 1),
        ("all_functions", 3),
    ];
    for (spec, degree) in specs {
        let result = lie_codegen::Config::new()
            .system(format!("specs/{spec}.toml"))
            .degree(degree)
            .compile();
        if let Err(e) = result {
            // the located message was already printed as cargo::error=
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
    // the degree-3 bracket set of the car with two trailers, for the codegen benchmark
    // (issue 4's reference; planning needs degree 4)
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    let degree3 = out.join("degree3");
    std::fs::create_dir_all(&degree3).expect("creating OUT_DIR/degree3");
    let result = lie_codegen::Config::new()
        .system("specs/car_two_trailers.toml")
        .degree(3)
        .out_dir(&degree3)
        .compile();
    if let Err(e) = result {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
