//! The egg plan of seed §5 (10 subsegments, force closure checked through Ψ at every segment
//! end) with generated and with interpreted code, and the traced report stage.
//!
//! `cargo bench -p strata-examples --bench hand`

use criterion::{criterion_group, criterion_main, Criterion};
use lie_core::eval::{InterpretedSystem, SystemEval};
use lie_core::hand::Hand;
use lie_core::stratified::StratifiedExtension;
use planner::hand::{plan_rotation, HandModel};
use planner::stratified::Layout;
use std::path::PathBuf;

fn hands(c: &mut Criterion) {
    let mut g = c.benchmark_group("hand");
    g.sample_size(10);
    for (spec, strata, ext) in strata_examples::generated_stratified() {
        if !spec.contains("hand") {
            continue;
        }
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(spec);
        let hand = Hand::from_file(&path).unwrap();
        let sys = hand.system().unwrap();
        let extension = StratifiedExtension::new(&sys, None).unwrap();
        let layout = Layout::new(&sys, &extension);
        let is = InterpretedSystem::new(&sys, 1).unwrap();
        let ie = InterpretedSystem::new(&extension.system, 1).unwrap();
        let name = sys.name().to_string();
        let variants: [(&str, &dyn SystemEval, &dyn SystemEval); 2] = [
            ("generated", strata.as_ref(), ext.as_ref()),
            ("interpreted", &is, &ie),
        ];
        for (kind, s, e) in variants {
            g.bench_function(format!("{name}/plan/{kind}"), |b| {
                b.iter(|| {
                    // a fresh model: no force-closure results carried between runs
                    let model = HandModel::new(hand.clone());
                    plan_rotation(&model, s, e, &layout, false, &mut |_, _| {}).unwrap()
                })
            });
        }
        g.bench_function(format!("{name}/plan+trace/generated"), |b| {
            b.iter(|| {
                let model = HandModel::new(hand.clone());
                plan_rotation(
                    &model,
                    strata.as_ref(),
                    ext.as_ref(),
                    &layout,
                    true,
                    &mut |_, _| {},
                )
                .unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, hands);
criterion_main!(benches);
