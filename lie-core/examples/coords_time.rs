use lie_core::{coords::backward_ode, BasisKind};
use std::time::Instant;
fn main() {
    let a: Vec<usize> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let t = Instant::now();
    let ode = backward_ode(a[0], a[1], BasisKind::Hall).unwrap();
    println!(
        "m={} k={}: s={} terms={} in {:?}",
        a[0],
        a[1],
        ode.dim(),
        ode.term_count(),
        t.elapsed()
    );
}
