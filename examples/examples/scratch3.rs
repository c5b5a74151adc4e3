use lie_core::eval::{InterpretedSystem, SystemEval};
use std::hint::black_box;
use std::time::Instant;

fn time(f: &mut dyn FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..15 {
        let t0 = Instant::now();
        for _ in 0..20000 {
            f();
        }
        best = best.min(t0.elapsed().as_secs_f64() / 20000.0 * 1e9);
    }
    best
}

fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for (spec, strata, ext) in strata_examples::generated_stratified() {
        if !spec.contains("egg") {
            continue;
        }
        let sys = lie_codegen::load(&root.join(spec)).unwrap();
        let is = InterpretedSystem::new(&sys, 1).unwrap();
        let n = is.dim();
        let x: Vec<f64> = (0..n).map(|i| 0.05 + 0.03 * i as f64).collect();
        let p = sys.param_values();
        let mut out = vec![0.0; n * is.inputs()];
        let g = time(&mut || strata.fields(black_box(&x), &p, &mut out));
        let i = time(&mut || is.fields(black_box(&x), &p, &mut out));
        let z = time(&mut || black_box(&mut out[..]).fill(0.0));
        println!("memset 324: {z:.1} ns");
        println!(
            "egg fields: gen {g:.1} ns interp {i:.1} ns ratio {:.1}",
            i / g
        );
        let extension = lie_core::stratified::StratifiedExtension::new(&sys, None).unwrap();
        let ie = InterpretedSystem::new(&extension.system, 1).unwrap();
        let mut pe = p.clone();
        pe.push(0.1);
        let mut oe = vec![0.0; n * ie.extended_len()];
        let g = time(&mut || ext.extended(black_box(&x), &pe, &mut oe));
        let i = time(&mut || ie.extended(black_box(&x), &pe, &mut oe));
        println!(
            "egg extended: gen {g:.1} ns interp {i:.1} ns ratio {:.1}",
            i / g
        );
    }
    for (spec, generated) in strata_examples::generated_systems() {
        if !spec.contains("two_trailers") {
            continue;
        }
        let sys = lie_core::system::System::from_file(&root.join(spec)).unwrap();
        let is = InterpretedSystem::new(&sys, 3).unwrap();
        let gen3 = strata_examples::generated_systems();
        let _ = gen3;
        let n = is.dim();
        let x: Vec<f64> = (0..n).map(|i| 0.05 + 0.03 * i as f64).collect();
        let p = sys.param_values();
        let is4 =
            InterpretedSystem::new(&sys, strata_examples::degree_of(generated.as_ref())).unwrap();
        let mut out = vec![0.0; n * is4.extended_len()];
        let g = time(&mut || generated.extended(black_box(&x), &p, &mut out));
        let i = time(&mut || is4.extended(black_box(&x), &p, &mut out));
        let mut acc = [0.0f64; 6];
        let z = time(&mut || {
            let x = black_box(&x);
            let (a, b) = x[2].sin_cos();
            let (c, d) = (x[2] - x[3]).sin_cos();
            let (e, f) = (x[3] - x[4]).sin_cos();
            acc = [a, b, c, d, e, f];
            black_box(&acc);
        });
        println!("three sin_cos: {z:.1} ns");
        println!(
            "car2 extended (degree {}): gen {g:.1} ns interp {i:.1} ns ratio {:.1}",
            strata_examples::degree_of(generated.as_ref()),
            i / g
        );
        let mut out = vec![0.0; n * is4.inputs()];
        let g = time(&mut || generated.fields(black_box(&x), &p, &mut out));
        let i = time(&mut || is4.fields(black_box(&x), &p, &mut out));
        println!(
            "car2 fields: gen {g:.1} ns interp {i:.1} ns ratio {:.1}",
            i / g
        );
    }
}
