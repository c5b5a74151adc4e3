//! `strata realize`: piecewise-constant real inputs for a group element.

use crate::common::*;
use lie_core::{BasisKind, LieError};
use serde_json::json;

/// Output of `strata realize`.
pub fn realize_output(
    m: usize,
    k: usize,
    kind: BasisKind,
    target: &[f64],
    coords: CoordArg,
    method: MethodArg,
    format: Format,
) -> Result<String, LieError> {
    use lie_core::synthesis;
    let t = lie_core::tensor::TensorAlgebra::new(m, k, kind)?;
    let s = t.basis().len();
    if target.len() != s {
        return Err(LieError::Dimension(format!(
            "--target has {} numbers but the step-{k} algebra on {m} generators has {s} coordinates",
            target.len()
        )));
    }
    let group = match coords {
        CoordArg::First => t.exp(&t.from_coordinates(target)),
        CoordArg::Backward => t.from_backward(target),
        CoordArg::Forward => t.from_forward(target),
    };
    let z = t.hall_coordinates(&t.log(&group));
    let plan = match method {
        MethodArg::Commutator => synthesis::realize(&t, &z)?,
        MethodArg::Newton => synthesis::realize_newton(&t, &z)?,
    };
    Ok(match format {
        Format::Json => {
            let segs: Vec<_> = plan
                .segments
                .iter()
                .map(|&(l, d)| json!({"input": l as usize + 1, "duration": d}))
                .collect();
            json!({"generators": m, "degree": k, "basis": kind.to_string(), "target_first_kind": z,
                   "segments": segs, "segment_count": plan.segments.len(), "total_time": plan.total_time,
                   "residual": plan.residual})
            .to_string()
        }
        _ => {
            let mut out = format!(
                "# {} segments, total time {:.6}, residual {:.2e}\n# input  duration\n",
                plan.segments.len(),
                plan.total_time,
                plan.residual
            );
            for (l, d) in &plan.segments {
                out.push_str(&format!("u{:<5} {d:+.12}\n", l + 1));
            }
            out
        }
    })
}

/// `strata realize`.
pub fn run(
    a: AlgebraArgs,
    target: &str,
    kind: CoordArg,
    method: MethodArg,
) -> Result<std::process::ExitCode, String> {
    let target = parse_numbers(target, "--target").map_err(|e| e.to_string())?;
    let text = realize_output(
        a.generators,
        a.degree,
        a.basis.into(),
        &target,
        kind,
        method,
        a.format,
    )
    .map_err(|e| e.to_string())?;
    write_output(a.output.as_deref(), &text)?;
    Ok(std::process::ExitCode::SUCCESS)
}
