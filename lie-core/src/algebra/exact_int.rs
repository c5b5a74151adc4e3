//! Integers for the exact fast paths: checked `i128` first, `BigInt` when that overflows.
//! An operation that would overflow returns `None`; the caller then reruns with `BigInt`.

use num_bigint::BigInt;
use num_traits::Zero;

pub(crate) trait ExactInt: Clone + Send + Sync + std::fmt::Debug {
    fn zero() -> Self;
    fn from_u128(x: u128) -> Option<Self>;
    fn is_zero(&self) -> bool;
    fn add(&self, o: &Self) -> Option<Self>;
    fn sub(&self, o: &Self) -> Option<Self>;
    fn mul(&self, o: &Self) -> Option<Self>;
    fn mul_i64(&self, k: i64) -> Option<Self>;
    /// Exact division by a positive integer known to divide `self`.
    fn div_exact(&self, k: u64) -> Self;
    /// Bits of `|self|` for machine integers; `None` for big integers (no fast path).
    fn bits(&self) -> Option<u32>;
    /// The largest [`ExactInt::bits`] in `v` (0 when empty or all zero).
    fn bits_of(v: &[Self]) -> Option<u32> {
        v.iter().map(Self::bits).try_fold(0, |m, b| Some(m.max(b?)))
    }
    /// `self − c·d` where the caller has proved from [`ExactInt::bits`] that it cannot
    /// overflow (no check).
    fn sub_mul_unchecked(&mut self, c: &Self, d: i64);
    /// `self` as an `i64` whose negation is an `i64` too (machine integers only).
    fn small(&self) -> Option<i64>;
    fn pack(v: Vec<Self>) -> crate::lie_series::Numerators;
}

impl ExactInt for i128 {
    fn zero() -> Self {
        0
    }
    fn from_u128(x: u128) -> Option<Self> {
        i128::try_from(x).ok()
    }
    fn is_zero(&self) -> bool {
        *self == 0
    }
    fn add(&self, o: &Self) -> Option<Self> {
        self.checked_add(*o)
    }
    fn sub(&self, o: &Self) -> Option<Self> {
        self.checked_sub(*o)
    }
    fn mul(&self, o: &Self) -> Option<Self> {
        self.checked_mul(*o)
    }
    fn mul_i64(&self, k: i64) -> Option<Self> {
        self.checked_mul(k as i128)
    }
    fn div_exact(&self, k: u64) -> Self {
        self / k as i128
    }
    fn bits(&self) -> Option<u32> {
        Some(128 - self.unsigned_abs().leading_zeros())
    }
    fn bits_of(v: &[Self]) -> Option<u32> {
        // the bit length of the OR of the magnitudes is the largest bit length
        Some(
            128 - v
                .iter()
                .fold(0, |m, x| m | x.unsigned_abs())
                .leading_zeros(),
        )
    }
    fn sub_mul_unchecked(&mut self, c: &Self, d: i64) {
        *self = self.wrapping_sub(c.wrapping_mul(d as i128));
    }
    fn small(&self) -> Option<i64> {
        i64::try_from(*self).ok().filter(|&d| d != i64::MIN)
    }
    fn pack(v: Vec<Self>) -> crate::lie_series::Numerators {
        crate::lie_series::Numerators::Small(v)
    }
}

impl ExactInt for BigInt {
    fn zero() -> Self {
        Zero::zero()
    }
    fn from_u128(x: u128) -> Option<Self> {
        Some(BigInt::from(x))
    }
    fn is_zero(&self) -> bool {
        Zero::is_zero(self)
    }
    fn add(&self, o: &Self) -> Option<Self> {
        Some(self + o)
    }
    fn sub(&self, o: &Self) -> Option<Self> {
        Some(self - o)
    }
    fn mul(&self, o: &Self) -> Option<Self> {
        Some(self * o)
    }
    fn mul_i64(&self, k: i64) -> Option<Self> {
        Some(self * k)
    }
    fn div_exact(&self, k: u64) -> Self {
        self / k
    }
    fn bits(&self) -> Option<u32> {
        None
    }
    fn sub_mul_unchecked(&mut self, c: &Self, d: i64) {
        *self -= c * d;
    }
    fn small(&self) -> Option<i64> {
        None
    }
    fn pack(v: Vec<Self>) -> crate::lie_series::Numerators {
        crate::lie_series::Numerators::Big(v)
    }
}
