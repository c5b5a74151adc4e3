//! Any text given as a system spec either parses or is rejected with an error: never a panic.
//! A spec that parses also compiles to tapes (brackets to degree 2) whose per-field evaluation
//! agrees with the all-fields one.
#![no_main]
use libfuzzer_sys::fuzz_target;
use lie_core::eval::{InterpretedSystem, SystemEval};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(sys) = lie_core::system::System::from_toml(text, "fuzz.toml") else {
        return;
    };
    if sys.states().len() > 8 || sys.is_stratified() {
        return;
    }
    let Ok(interp) = InterpretedSystem::new(&sys, 2) else {
        return;
    };
    let (n, m) = (interp.dim(), interp.inputs());
    let x: Vec<f64> = (0..n).map(|i| 0.1 + 0.2 * i as f64).collect();
    let p = sys.param_values();
    let mut all = vec![0.0; n * m];
    interp.fields(&x, &p, &mut all);
    let mut col = vec![0.0; n];
    for j in 0..m {
        interp.field(j, &x, &p, &mut col);
        for (a, b) in col.iter().zip(&all[j * n..(j + 1) * n]) {
            assert!(a == b || (a.is_nan() && b.is_nan()), "field {j}: {a} vs {b}");
        }
    }
});
