//! Tests of [`super`].

use super::*;

#[test]
fn long_products_differentiate_in_linear_size_and_agree() {
    for n in [5usize, 12, 40, 300] {
        let mut p = Pool::new();
        let (x, y) = (p.state(0), p.state(1));
        let factors: Vec<Id> = (0..n)
            .map(|k| {
                let c = p.num(Rational::new(k as i64 + 1, 3 * n as i64));
                let t = p.mul(c, y);
                let s = p.add(x, t);
                if k % 3 == 0 {
                    p.pow_rational(s, &Rational::int(2)).unwrap()
                } else {
                    s
                }
            })
            .collect();
        let prod = p.product(&factors);
        let before = p.len();
        let d = p.diff(prod, 0);
        let grown = p.len() - before;
        assert!(grown < 12 * n + 40, "{n} factors: {grown} new nodes");
        // against central differences of the product itself, also at a (simple) root of a
        // factor, where the logarithmic-derivative shortcut would divide by zero
        for pt in [[0.3, -0.7], [-2.0 / (3.0 * n as f64), 1.0]] {
            let h = 1e-6;
            let f = |x0: f64| p.eval(prod, &[x0, pt[1]], &[]);
            let fd = (f(pt[0] + h) - f(pt[0] - h)) / (2.0 * h);
            let exact = p.eval(d, &pt, &[]);
            let scale = fd.abs().max(exact.abs());
            assert!((fd - exact).abs() <= 1e-5 * scale, "{n}: {fd} vs {exact}");
        }
    }
}

#[test]
fn the_budget_stops_growth_and_is_reported() {
    let mut p = Pool::new();
    p.set_budget(200);
    let x = p.state(0);
    // the derivative of a product of 40 linear factors has 40 terms of 39 factors each
    let factors: Vec<Id> = (0..40)
        .map(|i| {
            let c = p.int(i);
            p.add(x, c)
        })
        .collect();
    assert!(!p.exhausted());
    let prod = p.product(&factors);
    let before = p.len();
    let _ = p.diff(prod, 0);
    assert!(p.exhausted());
    assert!(
        p.len() <= before + 200,
        "the pool kept growing: {}",
        p.len()
    );
    assert_eq!(p.budget(), 200);
}

#[test]
fn canonical_forms() {
    let mut p = Pool::new();
    let (x, y) = (p.state(0), p.state(1));
    let a = p.add(x, y);
    let b = p.add(y, x);
    assert_eq!(a, b, "sums are sorted and hash-consed");
    let z = p.sub(a, b);
    assert_eq!(p.as_num(z), Some(&Rational::zero()));
    let xx = p.mul(x, x);
    let x2 = p.pow_rational(x, &Rational::int(2)).unwrap();
    assert_eq!(xx, x2);
    let one = p.div(x, x).unwrap();
    assert_eq!(p.as_num(one), Some(&Rational::one()));
    let zero = p.int(0);
    assert!(p.div(x, zero).is_none());
    let s = p.func(Func::Sin, zero);
    assert_eq!(s, zero);
}

#[test]
fn derivatives_match_finite_differences() {
    let mut p = Pool::new();
    let (x, y) = (p.state(0), p.state(1));
    let sx = p.func(Func::Sin, x);
    let xy = p.mul(x, y);
    let e = p.func(Func::Exp, xy);
    let at = p.atan2(y, x);
    let half = Rational::new(1, 2);
    let r = p.pow_rational(e, &half).unwrap();
    let f = p.sum(&[sx, r, at]);
    let df = p.diff(f, 0);
    let pt = [0.3, -0.7];
    let h = 1e-6;
    let fd =
        (p.eval(f, &[pt[0] + h, pt[1]], &[]) - p.eval(f, &[pt[0] - h, pt[1]], &[])) / (2.0 * h);
    assert!((p.eval(df, &pt, &[]) - fd).abs() < 1e-8);
}

#[test]
#[should_panic(expected = "an expression id of another pool")]
fn an_id_of_one_pool_cannot_index_another() {
    let mut a = Pool::new();
    let mut b = Pool::new();
    let x = a.state(0);
    b.int(1);
    b.node(x);
}

#[test]
fn a_clone_shares_its_ids() {
    let mut a = Pool::new();
    let x = a.state(0);
    let b = a.clone();
    assert_eq!(b.node(x), a.node(x));
}
