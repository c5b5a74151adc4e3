//! `strata coords`: the backward Philip Hall coordinate ODE ḣ = A(h) v, exactly.

use crate::common::*;
use lie_core::bch::Progress;
use lie_core::{BasisKind, LieError};
use serde_json::json;

pub fn coords_output(
    m: usize,
    k: usize,
    kind: BasisKind,
    format: Format,
    progress: Option<Progress>,
) -> Result<String, LieError> {
    let ode = lie_core::coords::backward_ode_with(m, k, kind, progress)?;
    let basis = ode.algebra().basis();
    Ok(match format {
        Format::Json => {
            let names: Vec<String> = basis.iter().map(|e| basis.tree(e).to_string()).collect();
            let rows: Vec<Vec<serde_json::Value>> = (0..ode.dim())
                .map(|i| {
                    ode.row(i)
                        .iter()
                        .enumerate()
                        .flat_map(|(j, p)| {
                            p.terms().map(move |(mono, c)| {
                                let h: Vec<[u32; 2]> =
                                    mono.iter().map(|&(v, e)| [v + 1, e]).collect();
                                json!({"coeff": c.to_string(), "v": j + 1, "h": h})
                            })
                        })
                        .collect()
                })
                .collect();
            json!({"generators": m, "degree": k, "basis": names, "hdot": rows}).to_string()
        }
        Format::Text => {
            let mut s = format!("# backward P. Hall coordinates, {m} generators, degree {k}, {kind} basis ({} coordinates)\n", ode.dim());
            for i in 0..ode.dim() {
                s.push_str(&format!(
                    "# B{} = {}\nh{}' = {}\n",
                    i + 1,
                    basis.tree(i),
                    i + 1,
                    ode.row_string(i)
                ));
            }
            s
        }
        Format::Latex => {
            let mut s = String::from("\\begin{align*}\n");
            for i in 0..ode.dim() {
                s.push_str(&format!(
                    "\\dot h_{{{}}} &= {} \\\\\n",
                    i + 1,
                    ode.row_latex(i)
                ));
            }
            s.push_str("\\end{align*}\n");
            s
        }
    })
}

/// `strata coords`, with a progress bar on a terminal where the derivation is long.
pub fn run(a: AlgebraArgs) -> Result<std::process::ExitCode, String> {
    use std::io::IsTerminal;
    // from degree 12 at two generators the derivation takes seconds to minutes
    let long =
        lie_core::basis::truncated_dimension(a.generators, a.degree).is_some_and(|s| s >= 700);
    let bars = Bars::new(!a.quiet && std::io::stderr().is_terminal() && long);
    let progress = |stage: &str, done: u64, total: u64| bars.report(stage, done, total);
    let text = coords_output(
        a.generators,
        a.degree,
        a.basis.into(),
        a.format,
        Some(&progress),
    )
    .map_err(|e| e.to_string())?;
    bars.finish();
    write_output(a.output.as_deref(), &text)?;
    Ok(std::process::ExitCode::SUCCESS)
}
