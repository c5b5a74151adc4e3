//! `strata hall`: a Philip Hall or Lyndon basis.

use crate::common::*;
use lie_core::{Basis, BasisKind, LieError};
use serde_json::json;

/// Output of `strata hall`.
pub fn hall_output(
    m: usize,
    k: usize,
    kind: BasisKind,
    format: Format,
) -> Result<String, LieError> {
    let basis = Basis::new(kind, m, k)?;
    Ok(match format {
        Format::Json => {
            let elements: Vec<_> = basis
                .iter()
                .map(|e| json!({"index": e + 1, "bracket": basis.tree(e).to_string(), "degree": basis.degree_of(e)}))
                .collect();
            json!({"basis": kind.to_string(), "generators": m, "degree": k, "elements": elements})
                .to_string()
        }
        Format::Text => {
            let mut s = format!(
                "# {kind} basis, {m} generators, degree ≤ {k}: {} elements\n",
                basis.len()
            );
            for d in 1..=k {
                s.push_str(&format!(
                    "# degree {d}: {} elements\n",
                    basis.of_degree(d).len()
                ));
                for e in basis.of_degree(d) {
                    s.push_str(&format!("{:>6}  {}\n", e + 1, basis.tree(e)));
                }
            }
            s
        }
        Format::Latex => {
            let mut s = String::from("\\begin{align*}\n");
            for e in basis.iter() {
                s.push_str(&format!(
                    "B_{{{}}} &= {} \\\\\n",
                    e + 1,
                    basis.tree(e).to_latex()
                ));
            }
            s.push_str("\\end{align*}\n");
            s
        }
    })
}

/// `strata hall`.
pub fn run(a: AlgebraArgs) -> Result<std::process::ExitCode, String> {
    let text =
        hall_output(a.generators, a.degree, a.basis.into(), a.format).map_err(|e| e.to_string())?;
    write_output(a.output.as_deref(), &text)?;
    Ok(std::process::ExitCode::SUCCESS)
}
