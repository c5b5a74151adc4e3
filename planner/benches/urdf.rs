//! URDF import: a whole 16-joint hand from one URDF (the Allegro example), and a 40-joint chain
//! built as expression nodes. `cargo bench -p planner --bench urdf`; BENCHMARKS.md.

use criterion::{criterion_group, criterion_main, Criterion};
use planner::hand::HandSpec;
use std::hint::black_box;

fn import(c: &mut Criterion) {
    let mut g = c.benchmark_group("urdf");
    let allegro = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/hands/allegro/sphere.toml"
    );
    g.bench_function("allegro_whole_hand", |b| {
        b.iter(|| black_box(HandSpec::from_file(allegro.as_ref()).unwrap()))
    });
    let text = strata_tests::urdf::long_chain(40);
    g.bench_function("chain_40", |b| {
        b.iter(|| {
            let c = strata_spec::chain::urdf_chain(&text, "l0", "l40").unwrap();
            let mut pool = lie_core::expr::Pool::new();
            let tip = ["0".into(), "0".into(), "0.02".into()];
            black_box(strata_spec::chain::chain_nodes(&mut pool, &c.joints, &tip, &[]).unwrap());
            pool.len()
        })
    });
    g.finish();
}

criterion_group!(benches, import);
criterion_main!(benches);
