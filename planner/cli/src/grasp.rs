//! `strata grasp`: force closure of one grasp (μ*, the grasp map's rank, the squeeze).

use crate::common::{write_output, Format};
use std::path::Path;
use std::process::ExitCode;

/// Analyse the grasp in `file`, also at `mu` when given.
pub fn run(file: &Path, mu: Option<f64>, format: Format) -> Result<ExitCode, String> {
    let located = |e: &dyn std::fmt::Display| format!("{}: {e}", file.display());
    let text = lie_core::input::read_text(file, lie_core::input::MAX_SPEC_BYTES)
        .map_err(|e| located(&format!("cannot read: {e}")))?;
    let grasp = planner::grasp::document::GraspFile::parse(&text).map_err(|e| located(&e))?;
    let report = grasp.analyse(mu).map_err(|e| located(&e))?;
    let out = match format {
        Format::Json => serde_json::to_string_pretty(&report).map_err(|e| e.to_string())? + "\n",
        _ => report.text(mu),
    };
    write_output(None, &out)?;
    Ok(ExitCode::SUCCESS)
}
