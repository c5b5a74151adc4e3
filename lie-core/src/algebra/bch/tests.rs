//! Tests of [`super`].

use super::*;

fn brute(seq: &[Letter], m: usize, k: usize, kind: BasisKind) -> LieElement {
    let mut alg = LieAlgebra::with(kind, m, k).unwrap();
    let mut prod = Series::one(k);
    for &l in seq {
        prod = &prod * &Series::generator(l, k).exp().unwrap();
    }
    prod.log().unwrap().to_lie(&mut alg).unwrap()
}

#[test]
fn fast_matches_brute_force() {
    for (seq, m, k) in [
        (vec![0u8, 1], 2, 8),
        (vec![0, 1, 2], 3, 5),
        (vec![0, 1, 0], 2, 7),
        (vec![1, 0, 1, 1], 2, 6),
    ] {
        for kind in [BasisKind::Lyndon, BasisKind::Hall] {
            let fast = log_of_exponentials(&seq, m, k, kind, None)
                .unwrap()
                .to_element();
            assert_eq!(fast, brute(&seq, m, k, kind), "{seq:?} {kind} k={k}");
        }
    }
}

#[test]
fn bignum_path_agrees_with_i128_path() {
    let b = Basis::new(BasisKind::Lyndon, 2, 9).unwrap();
    let series = |(n, d)| LieSeries::from_numerators(b.clone(), n, d).to_rationals();
    let small = series(lyndon_coefficients::<i128>(&[0, 1], &b, None).unwrap());
    let big = series(lyndon_coefficients::<BigInt>(&[0, 1], &b, None).unwrap());
    assert!(matches!(
        lyndon_coefficients::<BigInt>(&[0, 1], &b, None),
        Some((Numerators::Big(_), _))
    ));
    assert_eq!(small, big);
}

/// Every chain through the checked substitution (the path a failed overflow bound takes, which
/// real tables reach only near the `i128` limit) gives the same coefficients.
#[test]
fn checked_substitution_agrees() {
    use std::sync::atomic::Ordering::Relaxed;
    for (seq, m, k) in [
        (vec![0u8, 1], 2, 12),
        (vec![0, 1, 2], 3, 7),
        (vec![0, 1, 0], 2, 10),
    ] {
        let b = Basis::new(BasisKind::Lyndon, m, k).unwrap();
        let series = |(n, d)| LieSeries::from_numerators(b.clone(), n, d).to_rationals();
        let fast = series(lyndon_coefficients::<i128>(&seq, &b, None).unwrap());
        triangular::ALWAYS_CHECKED.store(true, Relaxed);
        let checked = lyndon_coefficients::<i128>(&seq, &b, None);
        triangular::ALWAYS_CHECKED.store(false, Relaxed);
        assert_eq!(series(checked.unwrap()), fast, "{seq:?} m={m} k={k}");
    }
}

#[test]
fn single_word_coefficient() {
    // coefficient of XY in log(e^X e^Y) is 1/2, of YX is -1/2
    assert_eq!(word_coefficient(&[0, 1], &[0, 1]), Rational::new(1, 2));
    assert_eq!(word_coefficient(&[0, 1], &[1, 0]), Rational::new(-1, 2));
    assert_eq!(word_coefficient(&[0, 1], &[0, 0, 1]), Rational::new(1, 12));
}
