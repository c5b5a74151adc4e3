//! `strata bch`: the BCH series, exactly.

use crate::common::*;
use lie_core::bch::{self, LieSeries, Progress};
use lie_core::lie::format_terms;
use lie_core::{BasisKind, LieError};
use serde_json::json;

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

/// Render a series in a format.
pub fn bch_render(z: &LieSeries, symmetric: bool, format: Format) -> String {
    let b = z.basis();
    let (m, k, kind) = (b.generators(), b.degree(), b.kind());
    match format {
        Format::Json => {
            let terms: Vec<_> = z
                .nonzero()
                .map(|(e, c)| json!({"bracket": b.tree(e).to_string(), "degree": b.degree_of(e), "coeff": c.to_string()}))
                .collect();
            let mut v =
                json!({"basis": kind.to_string(), "generators": m, "degree": k, "terms": terms});
            if symmetric {
                v["symmetric"] = json!(true);
            }
            v.to_string()
        }
        Format::Text => {
            let what = if symmetric {
                "log(e^{g1/2} e^{g2} e^{g1/2})".to_string()
            } else {
                format!(
                    "log({})",
                    (1..=m)
                        .map(|i| format!("e^{{g{i}}}"))
                        .collect::<Vec<_>>()
                        .join(" ")
                )
            };
            let counts = z.nonzero_per_degree();
            let mut s = format!(
                "# {what} to degree {k}, {kind} basis: {} nonzero terms\n",
                counts.iter().sum::<usize>()
            );
            for d in 1..=k {
                s.push_str(&format!("# degree {d}: {} nonzero\n", counts[d - 1]));
                for e in b.of_degree(d) {
                    let c = z.coeff(e);
                    if !c.is_zero() {
                        s.push_str(&format!("{c:>12}  {}\n", b.tree(e)));
                    }
                }
            }
            s
        }
        Format::Latex => {
            let body = format_terms(
                z.nonzero().map(|(e, c)| (b.tree(e).to_latex(), c.clone())),
                true,
            );
            format!("\\log(\\cdots) = {body}\n")
        }
    }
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
    write_output(a.output.as_deref(), &bch_render(&z, symmetric, a.format))?;
    Ok(std::process::ExitCode::SUCCESS)
}
