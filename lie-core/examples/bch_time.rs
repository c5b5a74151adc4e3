//! Time one BCH computation: `cargo run --release -p lie-core --example bch_time -- 20 lyndon`.
//! Used for the high-degree rows of BENCHMARKS.md (wrap in `/usr/bin/time -v` for memory).

use lie_core::{bch, BasisKind};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let k: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(16);
    let kind: BasisKind = args
        .get(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(BasisKind::Lyndon);
    let t = Instant::now();
    match bch::bch(2, k, kind) {
        Ok(z) => println!(
            "degree {k} {kind}: {:?}, nonzero per degree {:?}",
            t.elapsed(),
            z.nonzero_per_degree()
        ),
        Err(e) => eprintln!("error: {e}"),
    }
}
