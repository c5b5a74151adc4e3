//! Parsing expressions written in Rust syntax (DESIGN.md §4) into a [`Pool`].
//!
//! The text is parsed with `syn` and then checked against a whitelist: `+ - * /`, unary minus,
//! integer and decimal literals (kept exact: `0.1` is 1/10), `powi(x, n)` / `x.powi(n)`, `powf`,
//! `sqrt`, `exp`, `ln`, `sin`, `cos`, `tan`, `asin`, `acos`, `atan`, `atan2(y, x)`, `abs`, `signum`, and the
//! constants `PI` and `E`. Everything else is an error with its column and, where a common
//! mistake is recognised, the fix (`x^2` → `x.powi(2)`).
//!
//! ```
//! use lie_core::expr::Pool;
//! use lie_core::parse::parse_expr;
//! let mut p = Pool::new();
//! let names = ["x".to_string(), "theta".to_string()];
//! let e = parse_expr(&mut p, "x.powi(2) / 2 + sin(theta)", &names, &[]).unwrap();
//! assert_eq!(p.display(e, &["x", "theta"]), "1/2 * x.powi(2) + (theta).sin()");
//! let err = parse_expr(&mut p, "x^2", &names, &[]).unwrap_err();
//! assert_eq!(err.column, 2);
//! assert!(err.to_string().contains("x.powi(2)"));
//! ```

use crate::expr::{Func, Id, Pool};
use crate::rational::Rational;
use num_bigint::BigInt;
use syn::spanned::Spanned;
use syn::{BinOp, Expr, Lit, UnOp};

/// A parse error at a column (1-based) of the expression text.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("column {column}: {message}{}", hint.as_ref().map(|h| format!("; {h}")).unwrap_or_default())]
pub struct ExprError {
    /// 1-based column in the expression text.
    pub column: usize,
    /// What is wrong.
    pub message: String,
    /// How to fix it, when known.
    pub hint: Option<String>,
}

fn err(column: usize, message: impl Into<String>, hint: Option<String>) -> ExprError {
    ExprError {
        column,
        message: message.into(),
        hint,
    }
}

fn col(e: &impl Spanned) -> usize {
    e.span().start().column + 1
}

/// The longest expression accepted, in bytes. Hand-written component expressions are far
/// shorter; a longer one is refused before it is parsed, with this limit named.
pub const MAX_EXPR_LEN: usize = 4096;

/// The deepest nesting accepted: parentheses and brackets, prefix operators in a row, and
/// method calls in one chain (`x.sin().cos()…`) each count as a level. Parsing, lowering and
/// every later symbolic pass recurse over nesting, so this bound keeps them far from any stack
/// limit; past it the error names the limit and the column.
pub const MAX_DEPTH: usize = 64;

/// `text` for an error message: whole when short, else its first 48 characters and its length.
pub fn quote(text: &str) -> String {
    if text.chars().count() <= 60 {
        format!("{text:?}")
    } else {
        let head: String = text.chars().take(48).collect();
        format!("{head:?}… ({} bytes)", text.len())
    }
}

/// Refuse texts longer than [`MAX_EXPR_LEN`] or nested deeper than [`MAX_DEPTH`].
fn limits(text: &str) -> Result<(), ExprError> {
    if text.len() > MAX_EXPR_LEN {
        return Err(err(
            MAX_EXPR_LEN + 1,
            format!(
                "the expression is {} bytes long; the limit is {MAX_EXPR_LEN}",
                text.len()
            ),
            Some("name repeated parts as parameters, or split the field".into()),
        ));
    }
    let b = text.as_bytes();
    let (mut depth, mut prefix, mut chain) = (0usize, 0usize, 0usize);
    let mut prev = b' ';
    for (i, &c) in b.iter().enumerate() {
        match c {
            b'(' | b'[' => depth += 1,
            b')' | b']' => depth = depth.saturating_sub(1),
            _ => {}
        }
        // prefix operators in a row: `-`/`!` after an operator, an opening bracket or the start
        if (c == b'-' || c == b'!')
            && matches!(
                prev,
                b' ' | b'(' | b'[' | b',' | b'+' | b'-' | b'*' | b'/' | b'!'
            )
        {
            prefix += 1;
        } else if !c.is_ascii_whitespace() && c != b'(' {
            prefix = 0;
        }
        // a method call on a call's result continues a chain: `).name`
        if c == b'.' && prev == b')' && b.get(i + 1).is_some_and(|d| d.is_ascii_alphabetic()) {
            chain += 1;
        } else if matches!(c, b'+' | b'-' | b'*' | b'/' | b',') {
            chain = 0;
        }
        let level = depth + prefix + chain;
        if level > MAX_DEPTH {
            return Err(err(
                i + 1,
                format!("the expression nests deeper than {MAX_DEPTH} levels (parentheses, prefix operators, chained calls)"),
                Some("name inner parts as parameters, or simplify the expression".into()),
            ));
        }
        if !c.is_ascii_whitespace() {
            prev = c;
        }
    }
    Ok(())
}

/// Catch the common mistakes before `syn` reads them as something else.
fn precheck(text: &str) -> Result<(), ExprError> {
    let b = text.as_bytes();
    for (i, &c) in b.iter().enumerate() {
        if c == b'^' {
            let (base, exp) = (operand_before(text, i), operand_after(text, i + 1));
            return Err(err(
                i + 1,
                "`^` is not exponentiation in Rust",
                Some(format!(
                    "write {base}.powi({exp}) (or .powf for a real exponent)"
                )),
            ));
        }
        if c == b'*' && b.get(i + 1) == Some(&b'*') {
            let (base, exp) = (operand_before(text, i), operand_after(text, i + 2));
            return Err(err(
                i + 1,
                "`**` is not exponentiation in Rust",
                Some(format!("write {base}.powi({exp})")),
            ));
        }
        if c.is_ascii_digit()
            && !(i > 0
                && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_' || b[i - 1] == b'.'))
        {
            // a number directly followed by a name: 2x
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_digit() || b[j] == b'.') {
                j += 1;
            }
            let exponent = j < b.len()
                && (b[j] == b'e' || b[j] == b'E')
                && b.get(j + 1)
                    .is_some_and(|&d| d.is_ascii_digit() || d == b'-' || d == b'+');
            let suffix = text[j..].starts_with("f64") || text[j..].starts_with("f32");
            if j < b.len() && (b[j].is_ascii_alphabetic() || b[j] == b'_') && !exponent && !suffix {
                let name: String = text[j..]
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                return Err(err(
                    i + 1,
                    format!("`{}` is not a number and a name", &text[i..j + name.len()]),
                    Some(format!("write {} * {name}", &text[i..j])),
                ));
            }
        }
    }
    Ok(())
}

fn operand_before(text: &str, i: usize) -> String {
    let head: Vec<char> = text[..i].trim_end().chars().collect();
    let mut start = head.len();
    // a parenthesised group (with the call before it): sin(theta)^2 → sin(theta)
    if head.last() == Some(&')') {
        let mut depth = 0;
        while start > 0 {
            start -= 1;
            match head[start] {
                ')' => depth += 1,
                '(' => {
                    depth -= 1;
                    if depth == 0 {
                        break;
                    }
                }
                _ => {}
            }
        }
    }
    while start > 0
        && (head[start - 1].is_alphanumeric() || head[start - 1] == '_' || head[start - 1] == '.')
    {
        start -= 1;
    }
    let s: String = head[start..].iter().collect();
    if s.is_empty() {
        "x".into()
    } else {
        s
    }
}

fn operand_after(text: &str, i: usize) -> String {
    let s: String = text[i..]
        .trim_start()
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == '.')
        .collect();
    if s.is_empty() {
        "2".into()
    } else {
        s
    }
}

/// Whether `name` can stand for a state or parameter in an expression: it parses, alone, as
/// that name (not as a number, a keyword, a constant or an operator).
///
/// ```
/// use lie_core::parse::is_expression_name;
/// assert!(is_expression_name("theta_1"));
/// assert!(!is_expression_name("1") && !is_expression_name("joint-2") && !is_expression_name("fn"));
/// ```
pub fn is_expression_name(name: &str) -> bool {
    if name.len() > 256 {
        return false;
    }
    let mut pool = Pool::new();
    let me = [name.to_string()];
    match parse_expr(&mut pool, name, &me, &[]) {
        Ok(id) => id == pool.state(0),
        Err(_) => false,
    }
}

/// Parse `text` over state names `states` and parameter names `params`.
pub fn parse_expr(
    pool: &mut Pool,
    text: &str,
    states: &[String],
    params: &[String],
) -> Result<Id, ExprError> {
    if text.trim().is_empty() {
        return Err(err(
            1,
            "empty expression",
            Some("write 0 for a zero component".into()),
        ));
    }
    limits(text)?;
    precheck(text)?;
    let expr: Expr = syn::parse_str(text).map_err(|e| {
        err(
            e.span().start().column + 1,
            format!("not a Rust expression: {e}"),
            None,
        )
    })?;
    Lower {
        pool,
        states,
        params,
    }
    .lower(&expr)
}

struct Lower<'a> {
    pool: &'a mut Pool,
    states: &'a [String],
    params: &'a [String],
}

impl Lower<'_> {
    fn lower(&mut self, e: &Expr) -> Result<Id, ExprError> {
        match e {
            Expr::Lit(l) => self.literal(&l.lit),
            Expr::Paren(p) => self.lower(&p.expr),
            Expr::Group(g) => self.lower(&g.expr),
            Expr::Path(p) => {
                let name = p.path.get_ident().map(|i| i.to_string()).ok_or_else(|| {
                    err(
                        col(p),
                        "paths are not supported",
                        Some("use a plain state or parameter name".into()),
                    )
                })?;
                self.name(&name, col(p))
            }
            Expr::Unary(u) => match u.op {
                UnOp::Neg(_) => {
                    let x = self.lower(&u.expr)?;
                    Ok(self.pool.neg(x))
                }
                UnOp::Deref(_) => Err(err(
                    col(u),
                    "`*` before a value is not allowed",
                    Some("for powers write x.powi(n)".into()),
                )),
                _ => Err(err(col(u), "unsupported unary operator", None)),
            },
            Expr::Binary(b) => {
                let (l, r) = (self.lower(&b.left)?, self.lower(&b.right)?);
                match b.op {
                    BinOp::Add(_) => Ok(self.pool.add(l, r)),
                    BinOp::Sub(_) => Ok(self.pool.sub(l, r)),
                    BinOp::Mul(_) => Ok(self.pool.mul(l, r)),
                    BinOp::Div(_) => self
                        .pool
                        .div(l, r)
                        .ok_or_else(|| err(col(&b.right), "division by zero", None)),
                    _ => Err(err(
                        col(&b.op),
                        "unsupported operator",
                        Some("only + - * / are allowed".into()),
                    )),
                }
            }
            Expr::Call(c) => {
                let name = match &*c.func {
                    Expr::Path(p) => p.path.get_ident().map(|i| i.to_string()),
                    _ => None,
                }
                .ok_or_else(|| err(col(&c.func), "only named functions can be called", None))?;
                let args: Vec<&Expr> = c.args.iter().collect();
                self.call(&name, &args, col(&c.func))
            }
            Expr::MethodCall(m) => {
                let mut args: Vec<&Expr> = vec![&m.receiver];
                args.extend(m.args.iter());
                self.call(&m.method.to_string(), &args, col(&m.method))
            }
            other => Err(err(
                col(other),
                "unsupported construct",
                Some(
                    "expressions may use + - * /, literals, names and the listed functions".into(),
                ),
            )),
        }
    }

    fn name(&mut self, name: &str, column: usize) -> Result<Id, ExprError> {
        if let Some(i) = self.states.iter().position(|s| s == name) {
            return Ok(self.pool.state(i as u32));
        }
        if let Some(j) = self.params.iter().position(|s| s == name) {
            return Ok(self.pool.param(j as u32));
        }
        match name {
            "PI" => Ok(self.pool.pi()),
            "E" => Ok(self.pool.e()),
            "pi" => Err(err(column, "unknown name `pi`", Some("write PI".into()))),
            _ => {
                let mut known: Vec<&str> = self
                    .states
                    .iter()
                    .chain(self.params)
                    .map(String::as_str)
                    .collect();
                known.extend(["PI", "E"]);
                Err(err(
                    column,
                    format!("unknown name `{name}`"),
                    Some(format!("known names: {}", known.join(", "))),
                ))
            }
        }
    }

    fn literal(&mut self, lit: &Lit) -> Result<Id, ExprError> {
        let column = col(lit);
        let (digits, suffix) = match lit {
            Lit::Int(i) => (i.base10_digits().to_string(), i.suffix().to_string()),
            Lit::Float(f) => (f.base10_digits().to_string(), f.suffix().to_string()),
            _ => return Err(err(column, "only numeric literals are allowed", None)),
        };
        if !suffix.is_empty() && suffix != "f64" && suffix != "f32" {
            return Err(err(
                column,
                format!("unsupported literal suffix `{suffix}`"),
                None,
            ));
        }
        let r = exact_decimal(&digits)
            .ok_or_else(|| err(column, format!("cannot read the number {digits}"), None))?;
        Ok(self.pool.num(r))
    }

    fn call(&mut self, name: &str, args: &[&Expr], column: usize) -> Result<Id, ExprError> {
        let arity = |n: usize| -> Result<(), ExprError> {
            if args.len() == n {
                Ok(())
            } else {
                Err(err(
                    column,
                    format!("`{name}` takes {n} argument(s), got {}", args.len()),
                    None,
                ))
            }
        };
        if let Some(f) = Func::from_name(name) {
            arity(1)?;
            let x = self.lower(args[0])?;
            return Ok(self.pool.func(f, x));
        }
        match name {
            "sqrt" => {
                arity(1)?;
                let x = self.lower(args[0])?;
                self.pool
                    .pow_rational(x, &Rational::new(1, 2))
                    .ok_or_else(|| err(column, "sqrt of 0 to a negative power", None))
            }
            "powi" => {
                arity(2)?;
                let x = self.lower(args[0])?;
                let n = self.lower(args[1])?;
                match self.pool.as_num(n).cloned() {
                    Some(r) if r.is_integer() => self.pool.pow_rational(x, &r).ok_or_else(|| {
                        if self.pool.as_num(x).is_some_and(|c| c.is_zero()) {
                            err(column, "0 to a negative power", None)
                        } else {
                            err(
                                column,
                                format!(
                                    "this power of a constant needs more than {} bits exactly (or an exponent beyond 32 bits)",
                                    crate::rational::MAX_POW_BITS
                                ),
                                Some("use a parameter for the constant".into()),
                            )
                        }
                    }),
                    _ => Err(err(
                        col(args[1]),
                        "powi needs an integer literal exponent",
                        Some("use powf for a real exponent".into()),
                    )),
                }
            }
            "powf" => {
                arity(2)?;
                let (x, y) = (self.lower(args[0])?, self.lower(args[1])?);
                self.pool
                    .powf(x, y)
                    .ok_or_else(|| err(column, "0 to a negative power", None))
            }
            "atan2" => {
                arity(2)?;
                let (y, x) = (self.lower(args[0])?, self.lower(args[1])?);
                Ok(self.pool.atan2(y, x))
            }
            "log" | "log10" | "log2" => Err(err(
                column,
                format!("`{name}` is not supported"),
                Some("use ln (natural logarithm)".into()),
            )),
            _ => Err(err(
                column,
                format!("unknown function `{name}`"),
                Some(
                    "supported: powi powf sqrt exp ln sin cos tan asin acos atan atan2 abs signum"
                        .into(),
                ),
            )),
        }
    }
}

/// An exact rational from decimal text such as `12`, `0.25`, `1e-3`, `2.5E+2`.
pub fn exact_decimal(text: &str) -> Option<Rational> {
    let t = text.replace('_', "");
    let (mant, exp) = match t.find(['e', 'E']) {
        Some(i) => (&t[..i], t[i + 1..].parse::<i32>().ok()?),
        None => (&t[..], 0),
    };
    let (int, frac) = mant.split_once('.').unwrap_or((mant, ""));
    if int.is_empty() && frac.is_empty() {
        return None;
    }
    let digits: BigInt = format!("{int}{frac}").parse().ok()?;
    let scale = exp - frac.len() as i32;
    let ten = Rational::int(10).pow(scale)?;
    Some(&Rational::from(digits) * &ten)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names() -> Vec<String> {
        vec!["x".into(), "y".into(), "theta".into()]
    }

    #[test]
    fn length_and_nesting_limits_name_themselves() {
        let mut p = Pool::new();
        let n = names();
        let deep = format!("{}x{}", "(".repeat(65), ")".repeat(65));
        let e = parse_expr(&mut p, &deep, &n, &[]).unwrap_err();
        assert!(
            e.message.contains("nests deeper than 64") && e.column == 65,
            "{e}"
        );
        let ok = format!("{}x{}", "(".repeat(64), ")".repeat(64));
        assert!(parse_expr(&mut p, &ok, &n, &[]).is_ok());
        let long = vec!["x"; 3000].join(" + ");
        let e = parse_expr(&mut p, &long, &n, &[]).unwrap_err();
        assert!(e.message.contains("the limit is 4096"), "{e}");
        // the longest accepted sum lowers without exhausting a 2 MB test-thread stack
        let sum = vec!["x"; 2000].join("+");
        assert!(sum.len() <= MAX_EXPR_LEN);
        assert!(parse_expr(&mut p, &sum, &n, &[]).is_ok());
        let chain = format!("x{}", ".sin()".repeat(66));
        assert!(parse_expr(&mut p, &chain, &n, &[])
            .unwrap_err()
            .message
            .contains("nests deeper"));
        let minus = format!("{}x", "-".repeat(70));
        assert!(parse_expr(&mut p, &minus, &n, &[])
            .unwrap_err()
            .message
            .contains("nests deeper"));
        assert_eq!(quote("short"), "\"short\"");
        // found by the structure-aware fuzz target: exact powers of powers of constants
        let tower = "(2 * PI).powi(100).powi(100).powi(100) * x";
        let t0 = std::time::Instant::now();
        let e = parse_expr(&mut p, tower, &n, &[]).unwrap_err();
        assert!(e.message.contains("more than 4096 bits"), "{e}");
        assert!(t0.elapsed().as_secs_f64() < 1.0);
        // the structure-aware target's timeout (fuzz/regressions/): a long product times
        // (101/82)^6806 — once 2 minutes and a stack overflow, now refused in milliseconds
        let found = include_str!("testdata/fuzz_timeout_product_tower.txt").trim();
        let t0 = std::time::Instant::now();
        let e = parse_expr(&mut p, found, &n, &[]).unwrap_err();
        assert!(e.message.contains("4096 bits"), "{e}");
        assert!(t0.elapsed().as_secs_f64() < 1.0);
        let tower = "(7 * x).powi(1000).powi(100)";
        assert!(parse_expr(&mut p, tower, &n, &[])
            .unwrap_err()
            .message
            .contains("bits"));
        assert!(quote(&"y".repeat(100)).ends_with("… (100 bytes)"));
    }

    #[test]
    fn whitelist_and_errors() {
        let mut p = Pool::new();
        let ok = [
            "cos(theta)",
            "x.powi(2) - y",
            "powi(x, -2)",
            "atan2(y, x)",
            "y.atan2(x)",
            "-x / 2.5",
            "sqrt(x) * PI",
            "E.powf(x)",
            "1e-3 * x",
            "(x + y) * (x - y)",
            "abs(x)",
            "x.ln() + theta.exp()",
            "l * x",
        ];
        for s in ok {
            assert!(
                parse_expr(&mut p, s, &names(), &["l".into()]).is_ok(),
                "{s}"
            );
        }
        let bad: [(&str, usize, &str); 10] = [
            ("x^2", 2, "x.powi(2)"),
            ("1 + sin(theta)^3", 15, "sin(theta).powi(3)"),
            ("x**2", 2, "x.powi(2)"),
            ("2x", 1, "2 * x"),
            ("z + 1", 1, "unknown name `z`"),
            ("foo(x)", 1, "unknown function"),
            ("x % 2", 3, "only + - * /"),
            ("x / 0", 5, "division by zero"),
            ("powi(x, y)", 9, "integer literal"),
            ("", 1, "empty"),
        ];
        for (s, c, what) in bad {
            let e = parse_expr(&mut p, s, &names(), &[]).unwrap_err();
            assert_eq!(e.column, c, "{s}: {e}");
            assert!(e.to_string().contains(what), "{s}: {e}");
        }
    }

    #[test]
    fn decimals_are_exact() {
        assert_eq!(exact_decimal("0.1"), Some(Rational::new(1, 10)));
        assert_eq!(exact_decimal("2.5e2"), Some(Rational::int(250)));
        assert_eq!(exact_decimal("1e-3"), Some(Rational::new(1, 1000)));
    }
}
