//! Writing a series as the `strata bch` formats (text, the JSON of DESIGN.md §4, LaTeX) by
//! streaming: one term at a time into any `io::Write`, brackets and rationals appended to one
//! reused line buffer (no document string, no serde tree, no allocation per term for
//! machine-size coefficients).
//!
//! ```
//! use lie_core::{bch, BasisKind};
//! use lie_core::lie_series::{write_series, SeriesFormat};
//! let z = bch::bch(2, 3, BasisKind::Hall).unwrap();
//! let mut out = Vec::new();
//! write_series(&z, false, SeriesFormat::Json, &mut out).unwrap();
//! let text = String::from_utf8(out).unwrap();
//! assert!(text.starts_with(r#"{"basis":"hall","generators":2,"degree":3,"terms":[{"bracket":"g1","degree":1,"coeff":"1"}"#));
//! ```

use super::LieSeries;
use std::io::{self, Write};

/// An output format of a series.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeriesFormat {
    /// One term a line, by degree, coefficient right-aligned.
    Text,
    /// DESIGN.md §4: `{"basis", "generators", "degree", "terms": [{"bracket", "degree", "coeff"}]}`.
    Json,
    /// `\log(\cdots) = …` with `\frac` coefficients and `X_{i}` generators.
    Latex,
}

/// Write `z` (the symmetric BCH series when `symmetric`) to `w` in `format`.
pub fn write_series(
    z: &LieSeries,
    symmetric: bool,
    format: SeriesFormat,
    w: &mut dyn Write,
) -> io::Result<()> {
    let mut w = io::BufWriter::with_capacity(1 << 16, w);
    match format {
        SeriesFormat::Text => text(z, symmetric, &mut w)?,
        SeriesFormat::Json => json(z, symmetric, &mut w)?,
        SeriesFormat::Latex => latex(z, &mut w)?,
    }
    w.flush()
}

fn text(z: &LieSeries, symmetric: bool, w: &mut impl Write) -> io::Result<()> {
    let b = z.basis();
    let (m, k, kind) = (b.generators(), b.degree(), b.kind());
    let what = if symmetric {
        "log(e^{g1/2} e^{g2} e^{g1/2})".to_string()
    } else {
        let factors: Vec<String> = (1..=m).map(|i| format!("e^{{g{i}}}")).collect();
        format!("log({})", factors.join(" "))
    };
    let counts = z.nonzero_per_degree();
    writeln!(
        w,
        "# {what} to degree {k}, {kind} basis: {} nonzero terms",
        counts.iter().sum::<usize>()
    )?;
    let (mut line, mut coeff, mut stack) = (Vec::new(), Vec::new(), Vec::new());
    for d in 1..=k {
        writeln!(w, "# degree {d}: {} nonzero", counts[d - 1])?;
        for e in b.of_degree(d) {
            if z.is_zero_at(e) {
                continue;
            }
            line.clear();
            coeff.clear();
            z.coeff(e).write_decimal(&mut coeff);
            line.resize(12usize.saturating_sub(coeff.len()), b' ');
            line.extend_from_slice(&coeff);
            line.extend_from_slice(b"  ");
            b.write_bracket(e, false, &mut line, &mut stack);
            line.push(b'\n');
            w.write_all(&line)?;
        }
    }
    Ok(())
}

fn json(z: &LieSeries, symmetric: bool, w: &mut impl Write) -> io::Result<()> {
    let b = z.basis();
    write!(
        w,
        "{{\"basis\":\"{}\",\"generators\":{},\"degree\":{},\"terms\":[",
        b.kind(),
        b.generators(),
        b.degree()
    )?;
    let (mut line, mut stack) = (Vec::new(), Vec::new());
    let mut first = true;
    for e in b.iter().filter(|&e| !z.is_zero_at(e)) {
        line.clear();
        if !first {
            line.push(b',');
        }
        first = false;
        // brackets are `g`, digits, `[`, `,`, `]`; coefficients digits, `-`, `/`: no escaping
        line.extend_from_slice(b"{\"bracket\":\"");
        b.write_bracket(e, false, &mut line, &mut stack);
        line.extend_from_slice(b"\",\"degree\":");
        line.extend_from_slice(b.degree_of(e).to_string().as_bytes());
        line.extend_from_slice(b",\"coeff\":\"");
        z.coeff(e).write_decimal(&mut line);
        line.extend_from_slice(b"\"}");
        w.write_all(&line)?;
    }
    w.write_all(b"]")?;
    if symmetric {
        w.write_all(b",\"symmetric\":true")?;
    }
    w.write_all(b"}\n")
}

fn latex(z: &LieSeries, w: &mut impl Write) -> io::Result<()> {
    let b = z.basis();
    w.write_all(b"\\log(\\cdots) = ")?;
    let (mut line, mut stack) = (Vec::new(), Vec::new());
    let mut first = true;
    for e in b.iter().filter(|&e| !z.is_zero_at(e)) {
        let c = z.coeff(e);
        let neg = c.signum() < 0;
        let a = c.abs();
        line.clear();
        if first {
            if neg {
                line.push(b'-');
            }
        } else {
            line.extend_from_slice(if neg { b" - " } else { b" + " });
        }
        first = false;
        if !a.is_one() {
            line.extend_from_slice(a.to_latex().as_bytes());
            line.push(b' ');
        }
        b.write_bracket(e, true, &mut line, &mut stack);
        w.write_all(&line)?;
    }
    if first {
        w.write_all(b"0")?;
    }
    w.write_all(b"\n")
}
