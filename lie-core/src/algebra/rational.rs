//! Exact rational numbers with a checked 64-bit fast path and a big-integer fallback.
//!
//! Every operation first tries the `i64 / i64` representation, computing in `i128` and checking
//! that the reduced result fits back; only when it does not is a [`BigRational`] used. The
//! representation is canonical (reduced, positive denominator, small whenever it fits), so
//! equality and hashing are structural. Nothing ever overflows silently.
//!
//! ```
//! use lie_core::Rational;
//! let a = Rational::new(1, 12);
//! let b = Rational::new(-1, 24);
//! assert_eq!((&a + &b).to_string(), "1/24");
//! // Products that leave i64 move to big integers, exactly.
//! let big = Rational::from(i64::MAX);
//! assert_eq!((&big * &big).to_string(), "85070591730234615847396907784232501249");
//! ```

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::cmp::Ordering;
use std::fmt;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};
use std::str::FromStr;

mod decimal;
pub(crate) use decimal::push_int;

/// The most bits an integer power of a constant may have ([`Rational::pow`]).
pub const MAX_POW_BITS: u64 = 4096;

/// An exact rational number; see the [module docs](self).
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Rational(Repr);

#[derive(Clone, PartialEq, Eq, Hash)]
enum Repr {
    /// Reduced, `den > 0`.
    Small(i64, i64),
    /// Reduced, `den > 0`, fits `i128` but not `Small` (boxed: keeps `Rational` at 24 bytes
    /// and a coefficient of a high-degree series far smaller than a `BigRational`).
    Medium(Box<(i128, i128)>),
    /// Reduced, and never representable as `Small` or `Medium`.
    Big(Box<BigRational>),
}

/// Greatest common divisor, `gcd(0, b) = b`: Stein's binary algorithm (shifts and
/// subtractions; a 128-bit `%` is a slow library call), on `u64` once both fit.
pub(crate) fn gcd_u128(a: u128, b: u128) -> u128 {
    if a == 0 || b == 0 {
        return a | b;
    }
    let shift = (a | b).trailing_zeros();
    let (mut a, mut b) = (a >> a.trailing_zeros(), b);
    loop {
        if (a | b) >> 64 == 0 {
            return u128::from(gcd_u64(a as u64, b as u64)) << shift;
        }
        b >>= b.trailing_zeros();
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        b -= a; // both odd: b − a is even, or zero when they are equal
        if b == 0 {
            return a << shift;
        }
    }
}

/// [`gcd_u128`] on `u64`.
fn gcd_u64(a: u64, b: u64) -> u64 {
    if a == 0 || b == 0 {
        return a | b;
    }
    let shift = (a | b).trailing_zeros();
    let (mut a, mut b) = (a >> a.trailing_zeros(), b);
    loop {
        b >>= b.trailing_zeros();
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        b -= a;
        if b == 0 {
            return a << shift;
        }
    }
}

impl Rational {
    /// `num / den`, reduced. Panics if `den == 0` (a programming error, not bad input).
    pub fn new(num: i64, den: i64) -> Self {
        assert!(den != 0, "Rational::new: zero denominator");
        Self::from_i128(num as i128, den as i128)
    }

    /// Zero.
    pub const fn zero() -> Self {
        Rational(Repr::Small(0, 1))
    }

    /// One.
    pub const fn one() -> Self {
        Rational(Repr::Small(1, 1))
    }

    /// An integer.
    pub const fn int(n: i64) -> Self {
        Rational(Repr::Small(n, 1))
    }

    /// `num / den` from `i128`s (`den != 0`), reduced.
    pub fn from_i128_pair(num: i128, den: i128) -> Self {
        assert!(den != 0, "Rational::from_i128_pair: zero denominator");
        Self::from_i128(num, den)
    }

    /// Reduce `num / den` computed in `i128`, demoting to the small representation when it fits.
    fn from_i128(num: i128, den: i128) -> Self {
        debug_assert!(den != 0);
        if num == 0 {
            return Self::zero();
        }
        let g = gcd_u128(num.unsigned_abs(), den.unsigned_abs());
        if g > i128::MAX as u128 {
            return Self::from_big(BigRational::new(num.into(), den.into()));
        }
        // g >= 1 and divides both; quotients fit in i128 except for i128::MIN / 1 cases.
        let (mut n, mut d) = if g == 1 {
            (num, den)
        } else {
            let g = g as i128; // g <= |den| < 2^127 unless den == i128::MIN
            (num / g, den / g)
        };
        if d < 0 {
            match (n.checked_neg(), d.checked_neg()) {
                (Some(a), Some(b)) => {
                    n = a;
                    d = b;
                }
                _ => return Self::from_big(BigRational::new(num.into(), den.into())),
            }
        }
        match (i64::try_from(n), i64::try_from(d)) {
            (Ok(n), Ok(d)) => Rational(Repr::Small(n, d)),
            _ => Rational(Repr::Medium(Box::new((n, d)))),
        }
    }

    /// From a big rational, demoting when it fits.
    pub fn from_big(r: BigRational) -> Self {
        match (r.numer().to_i64(), r.denom().to_i64()) {
            (Some(n), Some(d)) => Rational(Repr::Small(n, d)),
            _ => match (r.numer().to_i128(), r.denom().to_i128()) {
                (Some(n), Some(d)) => Rational(Repr::Medium(Box::new((n, d)))),
                _ => Rational(Repr::Big(Box::new(r))),
            },
        }
    }

    /// `num / den` from big integers.
    pub fn from_bigints(num: BigInt, den: BigInt) -> Self {
        Self::from_big(BigRational::new(num, den))
    }

    /// The value as a big rational.
    pub fn to_big(&self) -> BigRational {
        match &self.0 {
            Repr::Small(n, d) => BigRational::new_raw((*n).into(), (*d).into()),
            Repr::Medium(m) => BigRational::new_raw(m.0.into(), m.1.into()),
            Repr::Big(b) => (**b).clone(),
        }
    }

    /// Numerator (sign carried here) as a big integer.
    pub fn numer(&self) -> BigInt {
        match &self.0 {
            Repr::Small(n, _) => (*n).into(),
            Repr::Medium(m) => m.0.into(),
            Repr::Big(b) => b.numer().clone(),
        }
    }

    /// Denominator (positive) as a big integer.
    pub fn denom(&self) -> BigInt {
        match &self.0 {
            Repr::Small(_, d) => (*d).into(),
            Repr::Medium(m) => m.1.into(),
            Repr::Big(b) => b.denom().clone(),
        }
    }

    /// Whether this is zero.
    pub fn is_zero(&self) -> bool {
        matches!(self.0, Repr::Small(0, _))
    }

    /// Whether this is one.
    pub fn is_one(&self) -> bool {
        matches!(self.0, Repr::Small(1, 1))
    }

    /// Whether the value is held in big integers (outside the 64-bit fast path).
    pub fn is_big(&self) -> bool {
        !matches!(self.0, Repr::Small(..))
    }

    /// Whether the value is an integer.
    pub fn is_integer(&self) -> bool {
        match &self.0 {
            Repr::Small(_, d) => *d == 1,
            Repr::Medium(m) => m.1 == 1,
            Repr::Big(b) => b.is_integer(),
        }
    }

    /// Sign: -1, 0 or 1.
    pub fn signum(&self) -> i32 {
        match &self.0 {
            Repr::Small(n, _) => n.signum() as i32,
            Repr::Medium(m) => m.0.signum() as i32,
            Repr::Big(b) => {
                if b.is_negative() {
                    -1
                } else {
                    1
                }
            }
        }
    }

    /// Absolute value.
    pub fn abs(&self) -> Self {
        if self.signum() < 0 {
            -self
        } else {
            self.clone()
        }
    }

    /// Multiplicative inverse, or `None` for zero.
    pub fn recip(&self) -> Option<Self> {
        if self.is_zero() {
            return None;
        }
        Some(match &self.0 {
            Repr::Small(n, d) => Self::from_i128(*d as i128, *n as i128),
            Repr::Medium(m) => Self::from_i128(m.1, m.0),
            Repr::Big(b) => Self::from_big(b.recip()),
        })
    }

    /// The larger of the numerator's and the denominator's bit lengths, or 0 for numbers in
    /// the fixed-width fast paths (at most 128 bits each).
    pub fn big_bits(&self) -> u64 {
        match &self.0 {
            Repr::Big(b) => b.numer().bits().max(b.denom().bits()),
            _ => 0,
        }
    }

    /// Integer power (negative exponents invert; `0^negative` is `None`; `None` too when the
    /// result would need more than [`MAX_POW_BITS`] bits — exact, but no longer a constant
    /// anyone can use: `2.powi(100).powi(100).powi(100)`).
    pub fn pow(&self, e: i32) -> Option<Self> {
        let bits = self.numer().bits().max(self.denom().bits());
        if bits > 1 && bits.saturating_mul(e.unsigned_abs() as u64) > MAX_POW_BITS {
            return None;
        }
        let base = if e < 0 { self.recip()? } else { self.clone() };
        let mut result = Self::one();
        let mut b = base;
        let mut k = e.unsigned_abs();
        while k > 0 {
            if k & 1 == 1 {
                result = &result * &b;
            }
            k >>= 1;
            if k > 0 {
                b = &b * &b;
            }
        }
        Some(result)
    }

    /// Nearest `f64`.
    pub fn to_f64(&self) -> f64 {
        match &self.0 {
            Repr::Small(n, d) => *n as f64 / *d as f64,
            Repr::Medium(_) | Repr::Big(_) => self.to_big().to_f64().unwrap_or(f64::NAN),
        }
    }

    /// `1 / n!` exactly.
    pub fn inv_factorial(n: u32) -> Self {
        let mut f = BigInt::one();
        for i in 2..=n {
            f *= i;
        }
        Self::from_bigints(BigInt::one(), f)
    }

    /// The exact value of a finite `f64` (every finite double is a dyadic rational).
    pub fn from_f64_exact(x: f64) -> Option<Self> {
        BigRational::from_float(x).map(Self::from_big)
    }

    /// LaTeX: `\frac{p}{q}` or `p`.
    pub fn to_latex(&self) -> String {
        if self.is_integer() {
            self.to_string()
        } else {
            let n = self.numer();
            let sign = if n.is_negative() { "-" } else { "" };
            format!("{sign}\\frac{{{}}}{{{}}}", n.abs(), self.denom())
        }
    }
}

impl Default for Rational {
    fn default() -> Self {
        Self::zero()
    }
}

impl From<i64> for Rational {
    fn from(n: i64) -> Self {
        Rational::int(n)
    }
}

impl From<i32> for Rational {
    fn from(n: i32) -> Self {
        Rational::int(n as i64)
    }
}

impl From<BigInt> for Rational {
    fn from(n: BigInt) -> Self {
        Self::from_bigints(n, BigInt::one())
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match &self.0 {
            Repr::Small(n, 1) => n.to_string(),
            Repr::Small(n, d) => format!("{n}/{d}"),
            Repr::Medium(m) if m.1 == 1 => m.0.to_string(),
            Repr::Medium(m) => format!("{}/{}", m.0, m.1),
            Repr::Big(b) if b.is_integer() => b.numer().to_string(),
            Repr::Big(b) => format!("{}/{}", b.numer(), b.denom()),
        };
        f.pad(&s)
    }
}

impl fmt::Debug for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

/// Error from parsing a rational.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParseRationalError(pub String);

impl fmt::Display for ParseRationalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "invalid rational {:?}: expected an integer or \"p/q\" with q != 0",
            self.0
        )
    }
}

impl std::error::Error for ParseRationalError {}

impl FromStr for Rational {
    type Err = ParseRationalError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let err = || ParseRationalError(s.to_string());
        let t = s.trim();
        let (n, d) = match t.split_once('/') {
            Some((n, d)) => (n.trim(), d.trim()),
            None => (t, "1"),
        };
        let n: BigInt = n.parse().map_err(|_| err())?;
        let d: BigInt = d.parse().map_err(|_| err())?;
        if d.is_zero() {
            return Err(err());
        }
        Ok(Self::from_bigints(n, d))
    }
}

impl Ord for Rational {
    fn cmp(&self, other: &Self) -> Ordering {
        match (&self.0, &other.0) {
            (Repr::Small(a, b), Repr::Small(c, d)) => {
                ((*a as i128) * (*d as i128)).cmp(&((*c as i128) * (*b as i128)))
            }
            _ => self.to_big().cmp(&other.to_big()),
        }
    }
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Neg for &Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        match &self.0 {
            Repr::Small(n, d) => Rational::from_i128(-(*n as i128), *d as i128),
            Repr::Medium(_) | Repr::Big(_) => Rational::from_big(-self.to_big()),
        }
    }
}

impl Neg for Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        -&self
    }
}

fn add_small(a: i64, b: i64, c: i64, d: i64) -> Option<Rational> {
    // a/b + c/d with b, d > 0; every product fits i128 and so does the sum.
    let n = (a as i128) * (d as i128) + (c as i128) * (b as i128);
    let den = (b as i128) * (d as i128);
    Some(Rational::from_i128(n, den))
}

impl Add for &Rational {
    type Output = Rational;
    fn add(self, o: &Rational) -> Rational {
        match (&self.0, &o.0) {
            (Repr::Small(0, _), _) => o.clone(),
            (_, Repr::Small(0, _)) => self.clone(),
            (Repr::Small(a, b), Repr::Small(c, d)) => add_small(*a, *b, *c, *d).unwrap(),
            _ => Rational::from_big(self.to_big() + o.to_big()),
        }
    }
}

impl Sub for &Rational {
    type Output = Rational;
    fn sub(self, o: &Rational) -> Rational {
        match (&self.0, &o.0) {
            (_, Repr::Small(0, _)) => self.clone(),
            (Repr::Small(a, b), Repr::Small(c, d)) => {
                let n = (*a as i128) * (*d as i128) - (*c as i128) * (*b as i128);
                Rational::from_i128(n, (*b as i128) * (*d as i128))
            }
            _ => Rational::from_big(self.to_big() - o.to_big()),
        }
    }
}

impl Mul for &Rational {
    type Output = Rational;
    fn mul(self, o: &Rational) -> Rational {
        match (&self.0, &o.0) {
            (Repr::Small(0, _), _) | (_, Repr::Small(0, _)) => Rational::zero(),
            (Repr::Small(a, b), Repr::Small(c, d)) => {
                Rational::from_i128((*a as i128) * (*c as i128), (*b as i128) * (*d as i128))
            }
            _ => Rational::from_big(self.to_big() * o.to_big()),
        }
    }
}

#[allow(clippy::suspicious_arithmetic_impl)]
impl Div for &Rational {
    type Output = Rational;
    /// Panics on division by zero (callers check; see [`Rational::recip`]).
    fn div(self, o: &Rational) -> Rational {
        let inv = o.recip().expect("Rational division by zero");
        self * &inv
    }
}

macro_rules! forward_binop {
    ($tr:ident, $f:ident) => {
        impl $tr for Rational {
            type Output = Rational;
            fn $f(self, o: Rational) -> Rational {
                (&self).$f(&o)
            }
        }
        impl $tr<&Rational> for Rational {
            type Output = Rational;
            fn $f(self, o: &Rational) -> Rational {
                (&self).$f(o)
            }
        }
    };
}
forward_binop!(Add, add);
forward_binop!(Sub, sub);
forward_binop!(Mul, mul);
forward_binop!(Div, div);

impl AddAssign<&Rational> for Rational {
    fn add_assign(&mut self, o: &Rational) {
        *self = &*self + o;
    }
}
impl SubAssign<&Rational> for Rational {
    fn sub_assign(&mut self, o: &Rational) {
        *self = &*self - o;
    }
}
impl MulAssign<&Rational> for Rational {
    fn mul_assign(&mut self, o: &Rational) {
        *self = &*self * o;
    }
}

impl std::iter::Sum for Rational {
    fn sum<I: Iterator<Item = Rational>>(iter: I) -> Self {
        iter.fold(Rational::zero(), |a, b| &a + &b)
    }
}

/// Least common multiple of the denominators of `values` (1 when empty).
pub fn lcm_of_denominators<'a>(values: impl IntoIterator<Item = &'a Rational>) -> BigInt {
    values
        .into_iter()
        .fold(BigInt::one(), |acc, r| acc.lcm(&r.denom()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn canonical_forms() {
        assert_eq!(Rational::new(2, -4), Rational::new(-1, 2));
        assert_eq!(Rational::new(0, -5), Rational::zero());
        assert_eq!("6/-8".parse::<Rational>().unwrap(), Rational::new(-3, 4));
        assert!("1/0".parse::<Rational>().is_err());
        assert!("x".parse::<Rational>().is_err());
    }

    #[test]
    fn overflow_goes_big_and_comes_back() {
        let m = Rational::from(i64::MIN);
        let neg = -&m;
        assert!(neg.is_big());
        assert_eq!((&neg + &m), Rational::zero());
        let p = &Rational::from(i64::MAX) * &Rational::from(i64::MAX);
        assert!(p.is_big());
        let q = &p / &Rational::from(i64::MAX);
        assert!(!q.is_big());
        assert_eq!(q, Rational::from(i64::MAX));
    }

    fn arb() -> impl Strategy<Value = Rational> {
        (any::<i64>(), 1..i64::MAX).prop_map(|(n, d)| Rational::new(n, d))
    }

    fn euclid(mut a: u128, mut b: u128) -> u128 {
        while b != 0 {
            (a, b) = (b, a % b);
        }
        a
    }

    proptest! {
        #[test]
        fn binary_gcd_is_euclid(a in any::<u128>(), b in any::<u128>(), s in 0u32..64, t in 0u32..64) {
            for (x, y) in [(a, b), (a >> s, b >> t), (a >> 64, b >> 64), (a << s, b << t), (0, b), (a, a)] {
                prop_assert_eq!(gcd_u128(x, y), euclid(x, y), "{} {}", x, y);
            }
        }

        #[test]
        fn agrees_with_bigrational(a in arb(), b in arb()) {
            let (x, y) = (a.to_big(), b.to_big());
            prop_assert_eq!((&a + &b).to_big(), &x + &y);
            prop_assert_eq!((&a - &b).to_big(), &x - &y);
            prop_assert_eq!((&a * &b).to_big(), &x * &y);
            if !b.is_zero() {
                prop_assert_eq!((&a / &b).to_big(), &x / &y);
            }
            prop_assert_eq!(a.cmp(&b), x.cmp(&y));
            // canonical: small whenever it fits
            let s = &a * &b;
            prop_assert_eq!(s.is_big(), s.numer().to_i64().is_none() || s.denom().to_i64().is_none());
        }
    }
}
