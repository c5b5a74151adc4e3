//! The generated extended system of the car with two trailers at the benchmark point, as JSON:
//! what `examples/peers/casadi_brackets.py` checks CasADi's code against before timing it.
//!
//! `cargo run --release -p strata-examples --example extended_values [x0,x1,x2,x3,x4]`

use lie_core::eval::SystemEval;

fn main() {
    // the state: `x0,x1,x2,x3,x4` from the command line, else 0.1, 0.3, 0.5, 0.7, 0.9
    let x: Vec<f64> = match std::env::args().nth(1) {
        Some(s) => match s
            .split(',')
            .map(str::parse)
            .collect::<Result<Vec<f64>, _>>()
        {
            Ok(x) if x.len() == 5 => x,
            _ => {
                eprintln!(
                    "extended_values: the state is five numbers separated by commas, not {s:?}"
                );
                std::process::exit(2);
            }
        },
        None => (0..5).map(|i| 0.1 + 0.2 * i as f64).collect(),
    };
    let p = [1.0, 1.0];
    let systems: [(&str, &dyn SystemEval); 2] = [
        (
            "3",
            &strata_examples::car_two_trailers_degree3::CarTwoTrailers,
        ),
        ("4", &strata_examples::car_two_trailers::CarTwoTrailers),
    ];
    let parts: Vec<String> = systems
        .iter()
        .map(|(k, s)| {
            let mut out = vec![0.0; s.dim() * s.extended_len()];
            s.extended(&x, &p, &mut out);
            let v: Vec<String> = out.iter().map(|v| format!("{v:e}")).collect();
            format!("\"{k}\": [{}]", v.join(", "))
        })
        .collect();
    println!("{{\"x\": {x:?}, {}}}", parts.join(", "));
}
