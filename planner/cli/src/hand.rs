//! `strata hand`: plan a hand spec's task (finger gaiting, seed §5) at run time and write its
//! figures.

use crate::common::write_output;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::Path;
use std::process::ExitCode;

/// Plan `spec`'s task (interpreted evaluation), print the summary or the plan JSON, and write
/// the plan and figures into `out`.
pub fn run(spec: &Path, opts: &planner::hand::report::ReportOptions) -> Result<ExitCode, String> {
    if let Some(out) = opts.trajectory {
        planner::atomic::check(out, &[spec]).map_err(|e| format!("writing output: {e}"))?;
    }
    // every kind of spec through the one loader
    let planner = match planner::spec::load(spec).map_err(|e| e.to_string())? {
        planner::spec::Spec::Hand(h) => {
            planner::hand::HandPlanner::from_spec(&h).map_err(|e| e.to_string())?
        }
        planner::spec::Spec::System(_) => {
            return Err(format!(
                "{} is a system spec, not a hand spec (no [object] table): plan it with `strata plan {}`",
                spec.display(),
                spec.display()
            ))
        }
    };
    let bar = std::io::stderr().is_terminal().then(|| {
        let pb = ProgressBar::new(0);
        pb.set_style(
            ProgressStyle::with_template("{bar:30} subsegment {pos}/{len} {elapsed}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        pb
    });
    let text = planner::hand::report::run_hand(&planner, opts, &mut |k, n| {
        if let Some(pb) = &bar {
            pb.set_length(n as u64);
            pb.set_position(k as u64);
        }
    });
    if let Some(pb) = &bar {
        pb.finish_and_clear();
    }
    write_output(None, &text.map_err(|e| e.to_string())?)?;
    Ok(ExitCode::SUCCESS)
}
