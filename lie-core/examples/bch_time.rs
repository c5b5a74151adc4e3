use lie_core::{bch, BasisKind};
use std::time::Instant;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let k: usize = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(16);
    let kind: BasisKind = args
        .get(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(BasisKind::Lyndon);
    let t = Instant::now();
    let z = bch::bch(2, k, kind).unwrap();
    println!(
        "degree {k} {kind}: {:?} nonzero {:?}",
        t.elapsed(),
        z.nonzero_per_degree()
    );
}
