//! Generates a planner module for every example system, exactly as a user's crate would.

fn main() {
    // hands and the biped: the degree is found (the least at which the hand is stratified
    // manipulable at its nominal grasp, or the biped at the origin)
    let found = ["biped", "egg_hand", "ellipsoid_hand"];
    // smooth systems at a chosen degree (at or above the least that works; the benchmarks and
    // tests compare generated against interpreted code at these)
    let chosen = [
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
        ("all_functions", 3),
    ];
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    let mut configs: Vec<lie_codegen::Config> = found
        .iter()
        .map(|s| lie_codegen::Config::new().system(format!("specs/{s}.toml")))
        .collect();
    configs.extend(chosen.iter().map(|(s, k)| {
        lie_codegen::Config::new()
            .system(format!("specs/{s}.toml"))
            .degree(*k)
    }));
    // a real hand from its URDF, generated as a user's build.rs would (into its own folder:
    // the module is named by the spec's file, `sphere.rs`)
    configs.push(
        lie_codegen::Config::new()
            .system("hands/allegro/sphere.toml")
            .out_dir(out.join("allegro")),
    );
    std::fs::create_dir_all(out.join("allegro")).expect("creating OUT_DIR/allegro");
    for config in configs {
        if let Err(e) = config.compile() {
            // the located message was already printed as cargo::error=
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
    // the degree-3 bracket set of the car with two trailers, for the codegen benchmark (issue
    // 4's reference): not a planner (planning needs degree 4, so `Config` refuses degree 3),
    // only its `SystemEval`, from the bare system generator
    let degree3 = out.join("degree3");
    std::fs::create_dir_all(&degree3).expect("creating OUT_DIR/degree3");
    let generated = lie_codegen::load(std::path::Path::new("specs/car_two_trailers.toml"))
        .and_then(|spec| Ok(spec.system()?))
        .and_then(|sys| lie_codegen::generate(&sys, 3, "car_two_trailers.toml"));
    match generated {
        Ok(g) => std::fs::write(degree3.join("car_two_trailers.rs"), g.source)
            .expect("writing OUT_DIR/degree3"),
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}
