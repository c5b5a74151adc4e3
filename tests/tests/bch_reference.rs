//! BCH against the reference values of DESIGN.md §5 and against algebraic identities.

use lie_core::bch::{self, log_product};
use lie_core::{BasisKind, LieAlgebra, LieElement, Rational, Series};
use num_bigint::BigInt;
use proptest::prelude::*;

#[test]
fn two_generator_lyndon_counts_to_degree_22_and_denominators_to_20() {
    let z = bch::bch(2, 22, BasisKind::Lyndon).unwrap();
    let counts = [
        2, 1, 2, 1, 6, 5, 18, 17, 55, 55, 186, 185, 630, 629, 2181, 2181, 7710, 7709, 27594, 27593,
        99857, 99857,
    ];
    assert_eq!(z.nonzero_per_degree(), counts);
    assert_eq!(counts[..20].iter().sum::<usize>(), 76_760);
    // least common denominator of degree n is n! a(n) (OEIS A338025)
    let a = [
        1u64, 1, 2, 1, 6, 2, 6, 3, 10, 2, 6, 2, 210, 30, 12, 3, 30, 10, 210, 42,
    ];
    let dens = z.denominators_per_degree();
    let mut fact = BigInt::from(1);
    for n in 1..=20usize {
        fact *= n;
        assert_eq!(dens[n - 1], &fact * a[n - 1], "degree {n}");
    }
}

#[test]
fn low_degree_coefficients() {
    let hall = bch::bch(2, 4, BasisKind::Hall).unwrap();
    for (b, c) in [
        ("g1", Rational::one()),
        ("g2", Rational::one()),
        ("[g1,g2]", Rational::new(1, 2)),
        ("[g1,[g1,g2]]", Rational::new(1, 12)),
        ("[g2,[g1,g2]]", Rational::new(-1, 12)),
        ("[g2,[g1,[g1,g2]]]", Rational::new(-1, 24)),
    ] {
        assert_eq!(hall.coeff_of(b).unwrap(), c, "{b}");
    }
    let lyn = bch::bch(2, 4, BasisKind::Lyndon).unwrap();
    assert_eq!(lyn.coeff_of("[g1,[g1,g2]]").unwrap(), Rational::new(1, 12));
    assert_eq!(lyn.coeff_of("[[g1,g2],g2]").unwrap(), Rational::new(1, 12));
    assert_eq!(
        lyn.coeff_of("[g1,[[g1,g2],g2]]").unwrap(),
        Rational::new(1, 24)
    );
}

#[test]
fn symmetric_bch_has_no_even_terms() {
    let s = bch::symmetric_bch(11, BasisKind::Lyndon).unwrap();
    let counts = s.nonzero_per_degree();
    for d in (2..=11).step_by(2) {
        assert_eq!(counts[d - 1], 0, "degree {d}");
    }
    assert!(counts[2] > 0 && counts[10] > 0);
    // log(e^{X/2} e^Y e^{X/2}) = X + Y - 1/24 [X,[X,Y]] - 1/12 [Y,[X,Y]] + ...
    // and [Y,[X,Y]] = -[[X,Y],Y].
    assert_eq!(s.coeff_of("[g1,[g1,g2]]").unwrap(), Rational::new(-1, 24));
    assert_eq!(s.coeff_of("[[g1,g2],g2]").unwrap(), Rational::new(1, 12));
}

#[test]
fn three_factor_counts_to_degree_8() {
    let z = bch::bch(3, 8, BasisKind::Lyndon).unwrap();
    assert_eq!(z.nonzero_per_degree(), [3, 3, 8, 9, 48, 82, 312, 622]);
}

#[test]
fn exp_of_bch_is_product_of_exponentials_degree_10() {
    let k = 10;
    let z = bch::bch(2, k, BasisKind::Hall).unwrap();
    let alg = LieAlgebra::new(z.basis().clone());
    let lhs = Series::from_lie(&alg, &z.to_element(), k).exp().unwrap();
    let rhs = &Series::generator(0, k).exp().unwrap() * &Series::generator(1, k).exp().unwrap();
    assert_eq!(lhs, rhs);
}

#[test]
fn hall_from_lyndon_agrees_with_direct_projection() {
    // The Hall series is obtained by rewriting the Lyndon one; check it against projecting
    // log(e^X e^Y) computed in the associative algebra straight into the Hall basis.
    let k = 8;
    let fast = bch::bch(2, k, BasisKind::Hall).unwrap().to_element();
    let mut alg = LieAlgebra::with(BasisKind::Hall, 2, k).unwrap();
    let z = (&Series::generator(0, k).exp().unwrap() * &Series::generator(1, k).exp().unwrap())
        .log()
        .unwrap();
    assert_eq!(fast, z.to_lie(&mut alg).unwrap());
}

#[test]
fn bad_input() {
    assert!(bch::bch(0, 3, BasisKind::Hall).is_err());
    assert!(bch::bch(2, 0, BasisKind::Hall).is_err());
    let e = bch::bch(2, 45, BasisKind::Lyndon).unwrap_err().to_string();
    assert!(e.contains("MiB"), "{e}");
}

fn random_element(alg: &LieAlgebra, coeffs: &[i64]) -> LieElement {
    let mut x = LieElement::zero();
    for (e, &c) in alg.basis().iter().zip(coeffs) {
        x.add_term(e, &Rational::new(c, 3));
    }
    x
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn bch_is_associative(a in prop::collection::vec(-3i64..=3, 14),
                          b in prop::collection::vec(-3i64..=3, 14),
                          c in prop::collection::vec(-3i64..=3, 14)) {
        let mut alg = LieAlgebra::with(BasisKind::Hall, 2, 5).unwrap();
        let (x, y, z) = (random_element(&alg, &a), random_element(&alg, &b), random_element(&alg, &c));
        let xy = log_product(&mut alg, &[x.clone(), y.clone()]).unwrap();
        let yz = log_product(&mut alg, &[y.clone(), z.clone()]).unwrap();
        let left = log_product(&mut alg, &[xy, z.clone()]).unwrap();
        let right = log_product(&mut alg, &[x.clone(), yz]).unwrap();
        prop_assert_eq!(&left, &right);
        prop_assert_eq!(&left, &log_product(&mut alg, &[x, y, z]).unwrap());
    }

    #[test]
    fn bracket_antisymmetry_and_jacobi(a in prop::collection::vec(-3i64..=3, 14),
                                       b in prop::collection::vec(-3i64..=3, 14),
                                       c in prop::collection::vec(-3i64..=3, 14)) {
        for kind in [BasisKind::Hall, BasisKind::Lyndon] {
            let mut alg = LieAlgebra::with(kind, 2, 6).unwrap();
            let (x, y, z) = (random_element(&alg, &a), random_element(&alg, &b), random_element(&alg, &c));
            let xy = alg.bracket(&x, &y);
            prop_assert_eq!(&xy, &alg.bracket(&y, &x).scaled(&Rational::int(-1)));
            let yz = alg.bracket(&y, &z);
            let zx = alg.bracket(&z, &x);
            let j = &(&alg.bracket(&x, &yz) + &alg.bracket(&y, &zx)) + &alg.bracket(&z, &xy);
            prop_assert!(j.is_zero());
        }
    }
}

/// Bernoulli numbers `B⁺_0..=B⁺_n` (`B⁺_1 = +1/2`) by the recurrence
/// `B⁺_m = 1 − Σ_{k<m} C(m, k) B⁺_k / (m − k + 1)`.
fn bernoulli_plus(n: usize) -> Vec<Rational> {
    let mut b: Vec<Rational> = Vec::with_capacity(n + 1);
    for m in 0..=n {
        let mut v = Rational::one();
        let mut binom = BigInt::from(1); // C(m, k)
        for (k, bk) in b.iter().enumerate() {
            let term = &(bk * &Rational::from_bigints(binom.clone(), BigInt::from(1)))
                / &Rational::new((m - k + 1) as i64, 1);
            v -= &term;
            binom = binom * BigInt::from(m - k) / BigInt::from(k + 1);
        }
        b.push(v);
    }
    b
}

#[test]
fn one_class_alone_equals_the_full_series() {
    for (m, content) in [(2, vec![10, 6]), (2, vec![13, 3]), (3, vec![4, 3, 2])] {
        let k: usize = content.iter().sum();
        let full = bch::bch(m, k, BasisKind::Lyndon).unwrap();
        let part = bch::bch_of_content(m, &content).unwrap();
        let b = part.basis();
        let mut terms = 0;
        for e in b.of_degree(k) {
            let bracket = b.tree(e).to_string();
            assert_eq!(part.coeff(e), full.coeff_of(&bracket).unwrap(), "{bracket}");
            terms += 1;
        }
        // every Lyndon word of that content is there, and nothing of lower degree
        let expected = full
            .basis()
            .of_degree(k)
            .filter(|&e| {
                lie_core::word::content(&full.basis().word(e), m)
                    == content.iter().map(|&c| c as u32).collect::<Vec<_>>()
            })
            .count();
        assert_eq!(terms, expected, "{content:?}");
        assert!(part.nonzero_per_degree()[..k - 1].iter().all(|&c| c == 0));
    }
}

#[test]
fn past_degree_thirty_the_single_g2_class_is_bernoulli_numbers() {
    // log(e^X e^Y) is, to first order in Y, Σ B⁺_n / n! ad_X^n Y: the class with one g2 at
    // degree n + 1 has one Lyndon word, g1^n g2, whose coefficient is B⁺_n / n! — checked to
    // degree 41, where the common denominators (41! lcm(1..41) > 2^127) need big integers
    let n = 40;
    let b = bernoulli_plus(n);
    let mut fact = BigInt::from(1);
    for (i, bi) in b.iter().enumerate().skip(1) {
        fact *= i;
        if i < 28 && i % 9 != 0 {
            continue;
        }
        let z = bch::bch_of_content(2, &[i, 1]).unwrap();
        let e = z.basis().of_degree(i + 1).start;
        let expect = bi / &Rational::from_bigints(fact.clone(), BigInt::from(1));
        assert_eq!(z.coeff(e), expect, "degree {}", i + 1);
    }
    assert_eq!(
        b[40],
        Rational::from_bigints(
            "-261082718496449122051".parse().unwrap(),
            "13530".parse().unwrap(),
        )
    );
}

#[test]
fn past_degree_thirty_the_symmetric_series_has_no_even_class() {
    // log(e^X e^Y e^X) = −log(e^{−X} e^{−Y} e^{−X}): its terms of even degree vanish — the class
    // with three g2 at degree 32 (155 Lyndon words) entirely, at degree 31 none of its 145 does
    let even = bch::log_of_exponentials_of_content(&[0, 1, 0], 2, &[29, 3]).unwrap();
    assert_eq!(even.basis().of_degree(32).len(), 155);
    assert_eq!(even.nonzero_per_degree()[31], 0);
    let odd = bch::log_of_exponentials_of_content(&[0, 1, 0], 2, &[28, 3]).unwrap();
    assert_eq!(odd.nonzero_per_degree()[30], 145);
    // and a class too big to enumerate is refused before any work
    let e = bch::bch_of_content(2, &[30, 30]).unwrap_err().to_string();
    assert!(
        e.contains("arrangements") && e.contains("over the limit"),
        "{e}"
    );
}
