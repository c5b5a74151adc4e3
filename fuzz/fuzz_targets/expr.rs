//! Any expression text either parses (and then differentiates and evaluates) or is rejected.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let mut pool = lie_core::expr::Pool::new();
        let names = ["x".to_string(), "y".to_string()];
        if let Ok(e) = lie_core::parse::parse_expr(&mut pool, text, &names, &["k".to_string()]) {
            let d = pool.diff(e, 0);
            let tape = lie_core::tape::Tape::compile(&pool, &[e, d]);
            let mut out = [0.0; 2];
            tape.eval(&[0.3, -0.2], &[1.5], &mut out);
        }
    }
});
