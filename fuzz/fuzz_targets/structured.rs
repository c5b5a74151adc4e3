//! Structure-aware: expressions built from the grammar (not byte strings), so nesting goes
//! hundreds deep and sums and products run long — the inputs that once overflowed the stack or
//! exhausted memory. Each is rendered as text with the shapes users write (parentheses, method
//! calls, prefix minus, right-associated sums), parsed, and, when accepted, differentiated twice
//! under a small node budget and evaluated; every outcome must be a value or an error, never a
//! panic, an abort or a stack overflow. (Systems built from accepted expressions are the `spec`
//! target's business.)
#![no_main]
use arbitrary::{Arbitrary, Unstructured};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
enum E {
    X,
    Y,
    K,
    Num(u8),
    Neg(Box<E>),
    Add(Box<E>, Box<E>),
    Mul(Box<E>, Box<E>),
    Div(Box<E>, Box<E>),
    Powi(Box<E>, i8),
    Call(u8, Box<E>),
    Method(Box<E>, u8),
    /// A run of the same shape, so length and depth grow fast: `n` copies of the operator.
    Repeat(u8, u16, Box<E>),
}

const FUNCS: [&str; 9] = ["sin", "cos", "exp", "ln", "sqrt", "tan", "atan", "abs", "asin"];

fn render(e: &E, out: &mut String, budget: &mut usize) {
    if *budget == 0 || out.len() > 20_000 {
        out.push('x');
        return;
    }
    *budget -= 1;
    match e {
        E::X => out.push('x'),
        E::Y => out.push('y'),
        E::K => out.push('k'),
        E::Num(n) => out.push_str(&n.to_string()),
        E::Neg(a) => {
            out.push_str("-(");
            render(a, out, budget);
            out.push(')');
        }
        E::Add(a, b) | E::Mul(a, b) | E::Div(a, b) => {
            let op = match e {
                E::Add(..) => " + ",
                E::Mul(..) => " * ",
                _ => " / ",
            };
            out.push('(');
            render(a, out, budget);
            out.push_str(op);
            render(b, out, budget);
            out.push(')');
        }
        E::Powi(a, n) => {
            out.push('(');
            render(a, out, budget);
            out.push_str(&format!(").powi({n})"));
        }
        E::Call(f, a) => {
            out.push_str(FUNCS[*f as usize % FUNCS.len()]);
            out.push('(');
            render(a, out, budget);
            out.push(')');
        }
        E::Method(a, f) => {
            out.push('(');
            render(a, out, budget);
            out.push_str(&format!(").{}()", FUNCS[*f as usize % FUNCS.len()]));
        }
        E::Repeat(kind, n, a) => {
            let n = (*n as usize) % 3000;
            match kind % 5 {
                0 => {
                    out.push_str(&"(".repeat(n));
                    render(a, out, budget);
                    out.push_str(&")".repeat(n));
                }
                1 => {
                    out.push_str(&"sin(".repeat(n));
                    render(a, out, budget);
                    out.push_str(&")".repeat(n));
                }
                2 => {
                    out.push_str(&"-".repeat(n));
                    render(a, out, budget);
                }
                3 => {
                    render(a, out, budget);
                    out.push_str(&".cos()".repeat(n));
                }
                _ => {
                    for i in 0..n {
                        out.push_str(&format!("(x + {i}) * "));
                    }
                    render(a, out, budget);
                }
            }
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let mut u = Unstructured::new(data);
    let Ok(e) = E::arbitrary(&mut u) else {
        return;
    };
    let mut text = String::new();
    let mut budget = 1500;
    render(&e, &mut text, &mut budget);
    if std::env::var_os("STRATA_FUZZ_PRINT").is_some() {
        eprintln!("{text}");
    }
    let mut pool = lie_core::expr::Pool::new();
    pool.set_budget(20_000);
    let names = ["x".to_string(), "y".to_string()];
    let Ok(id) = lie_core::parse::parse_expr(&mut pool, &text, &names, &["k".to_string()]) else {
        return;
    };
    let d = pool.diff(id, 0);
    let dd = pool.diff(d, 1);
    if !pool.exhausted() {
        let tape = lie_core::tape::Tape::compile(&pool, &[id, d, dd]);
        let mut out = [0.0; 3];
        tape.eval(&[0.3, -0.2], &[1.5], &mut out);
    }
});
