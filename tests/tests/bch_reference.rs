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
