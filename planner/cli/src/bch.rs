//! `strata bch`: the BCH series, exactly.

use crate::common::*;
use lie_core::bch::{self, LieSeries, Progress};
use lie_core::lie_series::{write_series, SeriesFormat};
use lie_core::{BasisKind, LieError};

/// Compute the series asked for by `strata bch`.
pub fn bch_series(
    m: usize,
    k: usize,
    kind: BasisKind,
    symmetric: bool,
    progress: Option<Progress>,
) -> Result<LieSeries, LieError> {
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
pub fn run(a: AlgebraArgs, symmetric: bool) -> Result<std::process::ExitCode, String> {
    use std::io::IsTerminal;
    let bars = Bars::new(!a.quiet && std::io::stderr().is_terminal() && a.degree >= 14);
    let progress = |stage: &str, done: u64, total: u64| bars.report(stage, done, total);
    let z = bch_series(
        a.generators,
        a.degree,
        a.basis.into(),
        symmetric,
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
