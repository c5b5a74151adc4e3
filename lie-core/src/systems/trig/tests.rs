//! Against the platform's `sin`/`cos` (glibc's, correctly rounded in practice): within one
//! unit in the last place everywhere, the signs of zeros kept, the lanes bit for bit the
//! scalar's.

use super::*;

/// Distance in units in the last place: the bits of IEEE doubles are ordered like the numbers
/// once negative ones are flipped.
fn ulps(a: f64, b: f64) -> u64 {
    let ord = |x: f64| {
        let i = x.to_bits() as i64;
        if i < 0 {
            i64::MIN - i
        } else {
            i
        }
    };
    ord(a).abs_diff(ord(b))
}

/// A seeded xorshift, uniform in `[0, 1)`.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn worst_over(args: impl Iterator<Item = f64>) -> (u64, f64, usize) {
    let (mut worst, mut at, mut count) = (0, 0.0, 0);
    for x in args {
        let (s, c) = sin_cos(x);
        assert_eq!(
            (s.to_bits(), c.to_bits()),
            (sin(x).to_bits(), cos(x).to_bits()),
            "sin and cos alone at {x:e}"
        );
        let d = ulps(s, x.sin()).max(ulps(c, x.cos()));
        if d > worst {
            (worst, at) = (d, x);
        }
        count += 1;
    }
    (worst, at, count)
}

#[test]
fn within_one_ulp_of_the_platform_across_the_range() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for (label, scale) in [
        ("a turn", 2.0 * std::f64::consts::PI),
        ("a hundred", 100.0),
        ("the reduced range", REDUCED_LIMIT),
    ] {
        let args = (0..1_000_000).map(|_| scale * (2.0 * rng.next() - 1.0));
        let (worst, at, count) = worst_over(args);
        assert!(
            worst <= 1,
            "{label}: {worst} ulps at {at:e} ({count} arguments)"
        );
    }
    // magnitudes from subnormal to the limit, log-uniform
    let args = (0..1_000_000).map(|_| {
        let e = -1074.0 + rng.next() * (1074.0 + REDUCED_LIMIT.log2());
        let x = 2f64.powf(e);
        if rng.next() < 0.5 {
            -x
        } else {
            x
        }
    });
    let (worst, at, _) = worst_over(args);
    assert!(worst <= 1, "log-uniform magnitudes: {worst} ulps at {at:e}");
}

#[test]
fn within_one_ulp_next_to_the_multiples_of_a_quarter_turn() {
    // the doubles nearest k π/2 and a few ulps either side, where the reduction cancels
    let quarter = std::f64::consts::FRAC_PI_2;
    let args = (1..200_000i64).step_by(7).flat_map(|k| {
        let x = k as f64 * quarter;
        let b = x.to_bits();
        (b - 3..=b + 3).flat_map(|b| [f64::from_bits(b), -f64::from_bits(b)])
    });
    let (worst, at, count) = worst_over(args);
    assert!(worst <= 1, "{worst} ulps at {at:e} ({count} arguments)");
}

#[test]
fn below_a_quarter_turn_the_skipped_reduction_changes_no_bit() {
    let mut rng = Rng(7);
    let args = (0..200_000).map(|_| 1.6 * (rng.next() - 0.5)).chain([
        0.0,
        -0.0,
        f64::from_bits(1),
        UNREDUCED.next_down(),
        -UNREDUCED.next_down(),
    ]);
    for x in args {
        let (s, c) = reduced(x);
        let (s1, c1) = sin_cos(x);
        assert_eq!(
            (s.to_bits(), c.to_bits()),
            (s1.to_bits(), c1.to_bits()),
            "{x:e}"
        );
    }
}

#[test]
fn zeros_keep_their_sign_and_the_rest_goes_to_the_platform() {
    assert_eq!(sin(0.0).to_bits(), 0.0f64.to_bits());
    assert_eq!(sin(-0.0).to_bits(), (-0.0f64).to_bits());
    assert_eq!((cos(0.0), cos(-0.0)), (1.0, 1.0));
    let tiny = f64::from_bits(1);
    assert_eq!((sin(tiny), sin(-tiny), cos(tiny)), (tiny, -tiny, 1.0));
    for x in [REDUCED_LIMIT * 1.5, -1e300, f64::MAX] {
        assert_eq!(sin_cos(x), (x.sin(), x.cos()), "{x:e}");
    }
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = sin_cos(x);
        assert!(s.is_nan() && c.is_nan(), "{x}");
    }
}

#[test]
fn every_lane_gives_the_bits_of_one_argument_alone() {
    fn check<const L: usize>(rng: &mut Rng) {
        for round in 0..2_000 {
            // every third round all lanes below a quarter turn (the kernels alone)
            let x: [f64; L] = std::array::from_fn(|l| match (round + l) % 9 {
                _ if round % 3 == 0 => 1.56 * (rng.next() - 0.5),
                0 => 3.0 * REDUCED_LIMIT * (rng.next() - 0.5),
                1 if round % 5 == 0 => f64::NAN,
                _ => 20.0 * (rng.next() - 0.5),
            });
            let (s, c) = sin_cos_lanes(x);
            for l in 0..L {
                let (s1, c1) = sin_cos(x[l]);
                assert_eq!(
                    (s[l].to_bits(), c[l].to_bits()),
                    (s1.to_bits(), c1.to_bits()),
                    "lane {l} of {L}: {:e}",
                    x[l]
                );
            }
        }
    }
    let mut rng = Rng(42);
    check::<1>(&mut rng);
    check::<2>(&mut rng);
    check::<4>(&mut rng);
    check::<8>(&mut rng);
}
