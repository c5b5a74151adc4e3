//! `strata bch`: the BCH series, exactly.

use crate::common::*;
use lie_core::bch::{self, LieSeries, Progress};
use lie_core::lie_series::{write_series, SeriesFormat};
use lie_core::{BasisKind, LieError};

/// Compute the series asked for by `strata bch` (the whole series).
#[cfg(test)]
pub fn bch_series(
    m: usize,
    k: usize,
    kind: BasisKind,
    symmetric: bool,
    progress: Option<Progress>,
) -> Result<LieSeries, LieError> {
    bch_series_of(m, k, kind, symmetric, None, progress)
}

/// The series asked for by `strata bch`, or with `content` only its terms of that multidegree.
pub fn bch_series_of(
    m: usize,
    k: usize,
    kind: BasisKind,
    symmetric: bool,
    content: Option<&[usize]>,
    progress: Option<Progress>,
) -> Result<LieSeries, LieError> {
    if let Some(c) = content {
        return one_class(m, k, kind, symmetric, c);
    }
    if symmetric {
        if m != 2 {
            return Err(LieError::Dimension(format!(
                "--symmetric needs exactly 2 generators (got {m})"
            )));
        }
        if k == 0 {
            return Err(LieError::ZeroDegree);
        }
        bch::symmetric_bch(k, kind)
    } else {
        bch::bch_with_progress(m, k, kind, progress)
    }
}

/// `--content`: one multidegree class, Lyndon basis (the symmetric series as
/// `log(e^{g1} e^{g2} e^{g1})` with every term scaled by `2^{-#g1}`).
fn one_class(
    m: usize,
    k: usize,
    kind: BasisKind,
    symmetric: bool,
    content: &[usize],
) -> Result<LieSeries, LieError> {
    let sum: usize = content.iter().sum();
    let wrong = if sum != k {
        Some(format!("-k {sum} (got {k})"))
    } else if kind != BasisKind::Lyndon {
        Some(format!("--basis lyndon (got {kind})"))
    } else if symmetric && m != 2 {
        Some(format!("-m 2 with --symmetric (got {m})"))
    } else {
        None
    };
    if let Some(w) = wrong {
        return Err(LieError::Dimension(format!(
            "--content {content:?} needs {w}: one class of the Lyndon basis"
        )));
    }
    if !symmetric {
        return bch::bch_of_content(m, content);
    }
    let z = bch::log_of_exponentials_of_content(&[0, 1, 0], m, content)?;
    // content[0] ≤ 62 (the class is refused above that), so 2^{-content[0]} is a small rational
    let half = lie_core::Rational::new(1, 2)
        .pow(content[0] as i32)
        .ok_or_else(|| LieError::Dimension(format!("2^-{} does not fit", content[0])))?;
    let scaled: Vec<lie_core::Rational> = z.to_rationals().iter().map(|c| c * &half).collect();
    Ok(LieSeries::from_rationals(z.basis().clone(), &scaled))
}

/// The library's series format of a command-line format.
fn series_format(format: Format) -> SeriesFormat {
    match format {
        Format::Text => SeriesFormat::Text,
        Format::Json => SeriesFormat::Json,
        Format::Latex => SeriesFormat::Latex,
    }
}

/// Render a series in a format (as one string: for tests; `strata bch` streams).
#[cfg(test)]
pub fn bch_render(z: &LieSeries, symmetric: bool, format: Format) -> String {
    let mut out = Vec::new();
    write_series(z, symmetric, series_format(format), &mut out).expect("writing to memory");
    String::from_utf8(out).expect("series output is ASCII")
}

/// `strata bch`, with a progress bar on a terminal from degree 14.
pub fn run(
    a: AlgebraArgs,
    symmetric: bool,
    content: Option<&[usize]>,
) -> Result<std::process::ExitCode, String> {
    use std::io::IsTerminal;
    let bars = Bars::new(!a.quiet && std::io::stderr().is_terminal() && a.degree >= 14);
    let progress = |stage: &str, done: u64, total: u64| bars.report(stage, done, total);
    let z = bch_series_of(
        a.generators,
        a.degree,
        a.basis.into(),
        symmetric,
        content,
        Some(&progress),
    )
    .map_err(|e| e.to_string())?;
    bars.finish();
    // streamed: the table is written term by term, never built as one document
    planner::atomic::write_with(a.output.as_deref(), |w| {
        write_series(&z, symmetric, series_format(a.format), w)
    })
    .map_err(|e| format!("writing output: {e}"))?;
    Ok(std::process::ExitCode::SUCCESS)
}
