//! Writing rationals fast: decimal digits appended to a byte buffer, no allocation for the
//! machine-size representations (for long series, `lie_series::write_series`).

use super::{Rational, Repr};

/// Append the decimal digits of `v` (with a `-` when negative) to `out`, no allocation.
fn push_int(out: &mut Vec<u8>, v: i128) {
    let mut buf = [0u8; 40];
    let mut i = buf.len();
    let mut u = v.unsigned_abs();
    loop {
        i -= 1;
        buf[i] = b'0' + (u % 10) as u8;
        u /= 10;
        if u == 0 {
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
