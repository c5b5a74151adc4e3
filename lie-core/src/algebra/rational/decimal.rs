//! Writing rationals fast: decimal digits appended to a byte buffer, no allocation for the
//! machine-size representations (for long series, `lie_series::write_series`).

use super::{Rational, Repr};

/// Append the decimal digits of `v` (with a `-` when negative) to `out`, no allocation: 19
/// digits at a time from one 128-bit division, then `u64` arithmetic (a 128-bit `/ 10` per
/// digit is a slow library call).
pub(crate) fn push_int(out: &mut Vec<u8>, v: i128) {
    const TEN19: u128 = 10_000_000_000_000_000_000;
    let mut buf = [0u8; 40];
    let mut i = buf.len();
    let mut u = v.unsigned_abs();
    while u > u128::from(u64::MAX) {
        let mut r = (u % TEN19) as u64;
        u /= TEN19;
        for _ in 0..19 {
            i -= 1;
            buf[i] = b'0' + (r % 10) as u8;
            r /= 10;
        }
    }
    let mut r = u as u64;
    loop {
        i -= 1;
        buf[i] = b'0' + (r % 10) as u8;
        r /= 10;
        if r == 0 {
            break;
        }
    }
    if v < 0 {
        i -= 1;
        buf[i] = b'-';
    }
    out.extend_from_slice(&buf[i..]);
}

impl Rational {
    /// Append `p` or `p/q` (as [`Display`](std::fmt::Display) writes it) to `out`, without
    /// allocating for the machine-size representations — for writing long series fast.
    ///
    /// ```
    /// use lie_core::Rational;
    /// let mut out = Vec::new();
    /// Rational::new(-1, 12).write_decimal(&mut out);
    /// out.push(b' ');
    /// Rational::int(7).write_decimal(&mut out);
    /// assert_eq!(out, b"-1/12 7");
    /// ```
    pub fn write_decimal(&self, out: &mut Vec<u8>) {
        match &self.0 {
            Repr::Small(n, d) => {
                push_int(out, *n as i128);
                if *d != 1 {
                    out.push(b'/');
                    push_int(out, *d as i128);
                }
            }
            Repr::Medium(m) => {
                push_int(out, m.0);
                if m.1 != 1 {
                    out.push(b'/');
                    push_int(out, m.1);
                }
            }
            Repr::Big(_) => out.extend_from_slice(self.to_string().as_bytes()),
        }
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn digits_as_display(v in any::<i128>(), s in 0u32..127) {
            for x in [v, v >> s, i128::MIN, i128::MAX, 0, -1, 10i128.pow(19), -(10i128.pow(19)) - 1] {
                let mut out = Vec::new();
                super::push_int(&mut out, x);
                prop_assert_eq!(String::from_utf8(out).unwrap(), x.to_string());
            }
        }
    }
}
