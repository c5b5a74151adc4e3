//! Walking a pool: which nodes outputs reach, dependence on a state, substitution, numeric
//! evaluation and printing.

use super::*;

impl Pool {
    /// Which nodes `outputs` depend on (themselves included), indexed by id.
    pub fn reachable(&self, outputs: &[Id]) -> Vec<bool> {
        let mut needed = vec![false; self.len()];
        let mut stack: Vec<Id> = outputs.to_vec();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut needed[id.index()], true) {
                continue;
            }
            match self.node(id) {
                Node::Add(_, t) | Node::Mul(_, t) => stack.extend(t.iter().map(|(x, _)| *x)),
                Node::Powf(a, b) | Node::Atan2(a, b) => stack.extend([*a, *b]),
                Node::Func(_, a) => stack.push(*a),
                _ => {}
            }
        }
        needed
    }

    /// Whether the expression mentions state `i`: a walk that visits each node once (linear in
    /// the expression's size however much of it is shared).
    pub fn depends_on(&self, id: Id, i: u32) -> bool {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack = vec![id];
        while let Some(x) = stack.pop() {
            if std::mem::replace(&mut seen[x.index()], true) {
                continue;
            }
            match self.node(x) {
                Node::State(j) if *j == i => return true,
                Node::State(_) | Node::Num(_) | Node::Param(_) | Node::Pi | Node::E => {}
                Node::Add(_, t) | Node::Mul(_, t) => stack.extend(t.iter().map(|&(y, _)| y)),
                Node::Powf(a, b) | Node::Atan2(a, b) => stack.extend([*a, *b]),
                Node::Func(_, a) => stack.push(*a),
            }
        }
        false
    }

    /// Replace states by expressions (`subs[i]` for `x_i`; states beyond `subs` stay).
    pub fn substitute(&mut self, id: Id, subs: &[Id]) -> Id {
        let mut memo = HashMap::new();
        self.subst_rec(id, subs, &mut memo)
    }

    fn subst_rec(&mut self, id: Id, subs: &[Id], memo: &mut HashMap<Id, Id>) -> Id {
        if self.exhausted {
            return self.placeholder();
        }
        if let Some(&r) = memo.get(&id) {
            return r;
        }
        let zero = self.int(0);
        let r = match self.node(id).clone() {
            Node::State(i) => subs.get(i as usize).copied().unwrap_or(id),
            Node::Num(_) | Node::Param(_) | Node::Pi | Node::E => id,
            Node::Add(c, terms) => {
                let mut parts = vec![self.num(c)];
                for (t, k) in terms {
                    let s = self.subst_rec(t, subs, memo);
                    parts.push(self.scale(s, &k));
                }
                self.sum(&parts)
            }
            Node::Mul(c, factors) => {
                let mut parts = vec![self.num(c)];
                for (b, e) in factors {
                    let s = self.subst_rec(b, subs, memo);
                    parts.push(self.pow_rational(s, &e).unwrap_or(zero));
                }
                self.product(&parts)
            }
            Node::Powf(a, b) => {
                let (sa, sb) = (self.subst_rec(a, subs, memo), self.subst_rec(b, subs, memo));
                self.powf(sa, sb).unwrap_or(zero)
            }
            Node::Func(f, a) => {
                let sa = self.subst_rec(a, subs, memo);
                self.func(f, sa)
            }
            Node::Atan2(y, x) => {
                let (sy, sx) = (self.subst_rec(y, subs, memo), self.subst_rec(x, subs, memo));
                self.atan2(sy, sx)
            }
        };
        memo.insert(id, r);
        r
    }

    /// Direct recursive evaluation (reference path for tests; use a tape for speed).
    pub fn eval(&self, id: Id, x: &[f64], params: &[f64]) -> f64 {
        match self.node(id) {
            Node::Num(r) => r.to_f64(),
            Node::State(i) => x[*i as usize],
            Node::Param(j) => params[*j as usize],
            Node::Pi => std::f64::consts::PI,
            Node::E => std::f64::consts::E,
            Node::Add(c, t) => {
                c.to_f64()
                    + t.iter()
                        .map(|(a, k)| k.to_f64() * self.eval(*a, x, params))
                        .sum::<f64>()
            }
            Node::Mul(c, f) => {
                c.to_f64()
                    * f.iter()
                        .map(|(b, e)| pow_f64(self.eval(*b, x, params), e))
                        .product::<f64>()
            }
            Node::Powf(a, b) => self.eval(*a, x, params).powf(self.eval(*b, x, params)),
            Node::Func(f, a) => f.apply(self.eval(*a, x, params)),
            Node::Atan2(y, xx) => self.eval(*y, x, params).atan2(self.eval(*xx, x, params)),
        }
    }

    /// Rust-like text, with state names from `names` (parameters print as `p1, p2, …`).
    pub fn display(&self, id: Id, names: &[&str]) -> String {
        self.display_with(id, names, &[])
    }

    /// Rust-like text with state and parameter names.
    pub fn display_with(&self, id: Id, states: &[&str], params: &[&str]) -> String {
        let name = |v: &str, i: u32, list: &[&str]| {
            list.get(i as usize)
                .map(|s| s.to_string())
                .unwrap_or(format!("{v}{}", i + 1))
        };
        match self.node(id) {
            Node::Num(r) => r.to_string(),
            Node::State(i) => name("x", *i, states),
            Node::Param(j) => name("p", *j, params),
            Node::Pi => "PI".into(),
            Node::E => "E".into(),
            Node::Add(c, terms) => {
                let mut s = String::new();
                for (t, k) in terms {
                    let body = self.display_with(*t, states, params);
                    let body = if matches!(self.node(*t), Node::Add(..)) {
                        format!("({body})")
                    } else {
                        body
                    };
                    let neg = k.signum() < 0;
                    let a = k.abs();
                    let term = if a.is_one() {
                        body
                    } else {
                        format!("{a} * {body}")
                    };
                    s.push_str(match (s.is_empty(), neg) {
                        (true, true) => "-",
                        (true, false) => "",
                        (false, true) => " - ",
                        (false, false) => " + ",
                    });
                    s.push_str(&term);
                }
                if !c.is_zero() {
                    s.push_str(&format!(
                        " {} {}",
                        if c.signum() < 0 { "-" } else { "+" },
                        c.abs()
                    ));
                }
                s
            }
            Node::Mul(c, factors) => {
                let mut parts: Vec<String> = Vec::new();
                if !c.is_one() {
                    parts.push(if c.is_integer() {
                        c.to_string()
                    } else {
                        format!("({c})")
                    });
                }
                for (b, e) in factors {
                    let base = self.display_with(*b, states, params);
                    let base = if matches!(self.node(*b), Node::Add(..) | Node::Mul(..)) {
                        format!("({base})")
                    } else {
                        base
                    };
                    parts.push(if e.is_one() {
                        base
                    } else if *e == Rational::new(1, 2) {
                        format!("{base}.sqrt()")
                    } else if e.is_integer() {
                        format!("{base}.powi({e})")
                    } else {
                        format!("{base}.powf({})", e.to_f64())
                    });
                }
                if parts.first().is_some_and(|p| p == "-1") && parts.len() > 1 {
                    parts.remove(0);
                    return format!("-{}", parts.join(" * "));
                }
                parts.join(" * ")
            }
            Node::Powf(a, b) => format!(
                "({}).powf({})",
                self.display_with(*a, states, params),
                self.display_with(*b, states, params)
            ),
            Node::Func(f, a) => {
                format!("({}).{}()", self.display_with(*a, states, params), f.name())
            }
            Node::Atan2(y, x) => format!(
                "({}).atan2({})",
                self.display_with(*y, states, params),
                self.display_with(*x, states, params)
            ),
        }
    }
}

/// `x^e` in floating point (`powi` for integer exponents).
pub fn pow_f64(x: f64, e: &Rational) -> f64 {
    if e.is_integer() {
        match i32::try_from(e.numer()) {
            Ok(n) => x.powi(n),
            Err(_) => x.powf(e.to_f64()),
        }
    } else if *e == Rational::new(1, 2) {
        x.sqrt()
    } else {
        x.powf(e.to_f64())
    }
}
