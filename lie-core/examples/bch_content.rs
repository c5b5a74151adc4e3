//! One multidegree class of the BCH series, past the degrees a full table reaches:
//! `cargo run --release -p lie-core --example bch_content -- 28,4 [symmetric]` (counts of g1,
//! g2; `symmetric`: `log(e^{g1/2} e^{g2} e^{g1/2})`, computed as `log(e^{g1} e^{g2} e^{g1})`,
//! whose classes of even degree vanish). Wrap in `/usr/bin/time -v` for memory.

use lie_core::bch;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let content: Vec<usize> = args
        .get(1)
        .map(|s| s.split(',').filter_map(|c| c.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![28, 4]);
    let symmetric = args.get(2).is_some_and(|s| s == "symmetric");
    let t = Instant::now();
    let z = if symmetric {
        bch::log_of_exponentials_of_content(&[0, 1, 0], content.len(), &content)
    } else {
        bch::bch_of_content(content.len(), &content)
    };
    match z {
        Ok(z) => {
            let k: usize = content.iter().sum();
            let b = z.basis();
            let terms = b.of_degree(k).len();
            let nonzero = z.nonzero_per_degree()[k - 1];
            let den = z.denominators_per_degree()[k - 1].clone();
            println!(
                "content {content:?} (degree {k}{}): {:?}, {terms} Lyndon words, {nonzero} nonzero, common denominator {} bits",
                if symmetric { ", symmetric" } else { "" },
                t.elapsed(),
                den.bits()
            );
            if let Some(e) = b.of_degree(k).find(|&e| !z.coeff(e).is_zero()) {
                println!("  e.g. {} {}", z.coeff(e), b.tree(e));
            }
        }
        Err(e) => eprintln!("error: {e}"),
    }
}
