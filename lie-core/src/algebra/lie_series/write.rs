//! Writing a series as the `strata bch` formats (text, the JSON of DESIGN.md §4, LaTeX) by
//! streaming into any `io::Write`: terms are formatted in chunks (brackets and rationals
//! appended to one reused buffer per chunk: no document string, no serde tree, no allocation
//! per term for machine-size coefficients), the chunks of a window in parallel, and written in
//! order — memory stays a window of chunks, whatever the series.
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
use crate::basis::{Brackets, Elem};
use crate::rational::push_int;
use rayon::prelude::*;
use std::io::{self, Write};

/// Terms formatted by one task, and chunks per thread in a window.
const CHUNK: usize = 1024;
const CHUNKS_PER_THREAD: usize = 2;

/// The work stack of [`Brackets::write`].
type BracketStack = Vec<(Elem, u8)>;

/// Write the terms `elems` in order: `term(index, e, buf, stack)` appends term `e` (the
/// `index`-th written) to `buf`. A window of chunks is formatted in parallel, then written.
fn write_terms(
    elems: impl Iterator<Item = Elem>,
    w: &mut impl Write,
    term: impl Fn(usize, Elem, &mut Vec<u8>, &mut BracketStack) + Sync,
) -> io::Result<()> {
    let chunks = CHUNKS_PER_THREAD * rayon::current_num_threads();
    let window = CHUNK * chunks;
    let mut elems = elems.peekable();
    let mut written = 0;
    let mut batch: Vec<Elem> = Vec::with_capacity(window);
    // one buffer per chunk, reused by every window (fresh ones would fault their pages in
    // again each time)
    let mut bufs: Vec<(Vec<u8>, BracketStack)> = vec![Default::default(); chunks];
    while elems.peek().is_some() {
        batch.clear();
        batch.extend(elems.by_ref().take(window));
        let parts = batch.par_chunks(CHUNK).enumerate();
        bufs.par_iter_mut()
            .zip(parts)
            .for_each(|((buf, stack), (c, part))| {
                buf.clear();
                for (i, &e) in part.iter().enumerate() {
                    term(written + c * CHUNK + i, e, buf, stack);
                }
            });
        for (buf, _) in bufs.iter().take(batch.len().div_ceil(CHUNK)) {
            w.write_all(buf)?;
        }
        written += batch.len();
    }
    Ok(())
}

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
    let brackets = Brackets::new(b, false);
    writeln!(
        w,
        "# {what} to degree {k}, {kind} basis: {} nonzero terms",
        counts.iter().sum::<usize>()
    )?;
    for d in 1..=k {
        writeln!(w, "# degree {d}: {} nonzero", counts[d - 1])?;
        let terms = b.of_degree(d).filter(|&e| !z.is_zero_at(e));
        write_terms(terms, w, |_, e, line, stack| {
            let start = line.len();
            z.coeff(e).write_decimal(line);
            // right-align the coefficient in 12 columns
            let pad = 12usize.saturating_sub(line.len() - start);
            line.resize(line.len() + pad, b' ');
            line[start..].rotate_right(pad);
            line.extend_from_slice(b"  ");
            brackets.write(e, line, stack);
            line.push(b'\n');
        })?;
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
    let terms = b.iter().filter(|&e| !z.is_zero_at(e));
    let brackets = Brackets::new(b, false);
    write_terms(terms, w, |i, e, line, stack| {
        if i > 0 {
            line.push(b',');
        }
        // brackets are `g`, digits, `[`, `,`, `]`; coefficients digits, `-`, `/`: no escaping
        line.extend_from_slice(b"{\"bracket\":\"");
        brackets.write(e, line, stack);
        line.extend_from_slice(b"\",\"degree\":");
        push_int(line, b.degree_of(e) as i128);
        line.extend_from_slice(b",\"coeff\":\"");
        z.coeff(e).write_decimal(line);
        line.extend_from_slice(b"\"}");
    })?;
    w.write_all(b"]")?;
    if symmetric {
        w.write_all(b",\"symmetric\":true")?;
    }
    w.write_all(b"}\n")
}

fn latex(z: &LieSeries, w: &mut impl Write) -> io::Result<()> {
    let b = z.basis();
    w.write_all(b"\\log(\\cdots) = ")?;
    let brackets = Brackets::new(b, true);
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
        brackets.write(e, &mut line, &mut stack);
        w.write_all(&line)?;
    }
    if first {
        w.write_all(b"0")?;
    }
    w.write_all(b"\n")
}
