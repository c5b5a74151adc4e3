//! `strata gen`: the module `build.rs` would generate for a spec, on standard output.

use crate::common::write_output;
use std::path::Path;
use std::process::ExitCode;

/// Generate `spec`'s module(s) at `degree` (the least that works when `None`); op counts go
/// to standard error.
pub fn run(spec: &Path, degree: Option<usize>, output: Option<&Path>) -> Result<ExitCode, String> {
    if let Some(out) = output {
        planner::atomic::check(out, &[spec]).map_err(|e| format!("writing output: {e}"))?;
    }
    let generated = lie_codegen::generate_spec(spec, degree).map_err(|e| e.to_string())?;
    write_output(output, &generated.source)?;
    for (f, ops) in &generated.ops {
        eprintln!("{}: {f}: {ops}", generated.stem);
    }
    Ok(ExitCode::SUCCESS)
}
