//! Print the generated module for a spec: `cargo run -p lie-codegen --example gen -- SPEC DEGREE`
//! (the `strata gen` command does the same).

fn main() {
    let mut args = std::env::args().skip(1);
    let (Some(path), Some(k)) = (args.next(), args.next().and_then(|k| k.parse().ok())) else {
        eprintln!("usage: gen SPEC DEGREE");
        std::process::exit(2);
    };
    let sys = match lie_core::system::System::from_file(std::path::Path::new(&path)) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    match lie_codegen::generate(&sys, k, &path) {
        Ok(g) => print!("{}", g.source),
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    }
}
