//! `strata`: the command-line front door. See `strata --help` and the README.

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use planner::cli::{
    bch_render, bch_series, check_output, coords_output, hall_output, parse_numbers, plan_output,
    realize_output, write_output, Cli, Command, PlanArgs,
};
use std::io::IsTerminal;
use std::process::ExitCode;
use std::sync::Mutex;

fn main() -> ExitCode {
    // an interrupted write leaves no temporary file behind (the target is never touched)
    let _ = ctrlc::set_handler(|| {
        planner::atomic::remove_temporaries();
        eprintln!("error: interrupted");
        std::process::exit(130);
    });
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
    }
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Hall(a) => {
            let text = hall_output(a.generators, a.degree, a.basis.into(), a.format)
                .map_err(|e| e.to_string())?;
            write_output(a.output.as_deref(), &text).map_err(|e| format!("writing output: {e}"))
        }
        Command::Bch { args: a, symmetric } => {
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
            let text = bch_render(&z, symmetric, a.format);
            write_output(a.output.as_deref(), &text).map_err(|e| format!("writing output: {e}"))
        }
        Command::Grasp { file, mu, format } => {
            let text =
                std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
            let grasp = planner::grasp::document::GraspFile::parse(&text)
                .map_err(|e| format!("{}: {e}", file.display()))?;
            let report = grasp
                .analyse(mu)
                .map_err(|e| format!("{}: {e}", file.display()))?;
            let out = match format {
                planner::cli::Format::Json => {
                    serde_json::to_string_pretty(&report).map_err(|e| e.to_string())? + "\n"
                }
                _ => report.text(mu),
            };
            write_output(None, &out).map_err(|e| format!("writing output: {e}"))
        }
        Command::Check {
            spec,
            at,
            degree,
            format,
        } => {
            // every kind of spec (smooth, stratified, hand) through the one loader
            let sys = lie_codegen::load(&spec).map_err(|e| e.to_string())?;
            let at = at
                .map(|t| parse_numbers(&t, "--at"))
                .transpose()
                .map_err(|e| e.to_string())?;
            let out = check_output(&sys, at.as_deref(), degree, format)?;
            write_output(None, &out.text).map_err(|e| format!("writing output: {e}"))?;
            if !out.controllable {
                std::process::exit(1);
            }
            Ok(())
        }
        Command::Plan {
            spec,
            from,
            to,
            degree,
            segments,
            tol,
            via,
            format,
            out,
        } => {
            let via: Vec<Vec<f64>> = via
                .as_deref()
                .map(|t| {
                    t.split(';')
                        .map(|p| parse_numbers(p, "--via"))
                        .collect::<Result<_, _>>()
                })
                .transpose()
                .map_err(|e| e.to_string())?
                .unwrap_or_default();
            let sys = lie_core::system::System::from_file(&spec).map_err(|e| e.to_string())?;
            let from = parse_numbers(&from, "--from").map_err(|e| e.to_string())?;
            let to = parse_numbers(&to, "--to").map_err(|e| e.to_string())?;
            let args = PlanArgs {
                from: &from,
                to: &to,
                degree,
                segments,
                tol,
                via: &via,
                format,
                out: out.as_deref(),
            };
            let text = plan_output(&sys, &args)?;
            write_output(None, &text).map_err(|e| format!("writing output: {e}"))
        }
        Command::Hand { spec, out, format } => {
            let hand = lie_core::hand::Hand::from_file(&spec).map_err(|e| e.to_string())?;
            let sys = hand.system().map_err(|e| e.to_string())?;
            let ext = lie_core::stratified::StratifiedExtension::new(&sys, None)
                .map_err(|e| e.to_string())?;
            let strata =
                lie_core::eval::InterpretedSystem::new(&sys, 1).map_err(|e| e.to_string())?;
            let gen = lie_core::eval::InterpretedSystem::new(&ext.system, 1)
                .map_err(|e| e.to_string())?;
            let layout = planner::stratified::Layout::new(&sys, &ext);
            let model = planner::hand::HandModel::new(hand);
            let bar = std::io::stderr().is_terminal().then(|| {
                let pb = ProgressBar::new(0);
                pb.set_style(
                    ProgressStyle::with_template("{bar:30} subsegment {pos}/{len} {elapsed}")
                        .unwrap_or_else(|_| ProgressStyle::default_bar()),
                );
                pb
            });
            let text = planner::hand_report::run_hand(
                &model,
                &strata,
                &gen,
                &layout,
                sys.states(),
                out.as_deref(),
                format == planner::cli::Format::Json,
                &mut |k, n| {
                    if let Some(pb) = &bar {
                        pb.set_length(n as u64);
                        pb.set_position(k as u64);
                    }
                },
            );
            if let Some(pb) = &bar {
                pb.finish_and_clear();
            }
            write_output(None, &text?).map_err(|e| format!("writing output: {e}"))
        }
        Command::Gen {
            spec,
            degree,
            output,
        } => {
            let sys = lie_codegen::load(&spec).map_err(|e| e.to_string())?;
            let label = spec
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default();
            let modules =
                lie_codegen::generate_modules(&sys, degree, &label).map_err(|e| e.to_string())?;
            let stem = spec
                .file_stem()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default();
            let mut text = String::new();
            for (suffix, g) in &modules {
                for (f, ops) in &g.ops {
                    eprintln!("{stem}{suffix}: {f}: {ops}");
                }
                if modules.len() > 1 {
                    // what build.rs writes as separate files
                    text += &format!("// ===== {stem}{suffix}.rs =====\n");
                }
                text += &g.source;
            }
            write_output(output.as_deref(), &text).map_err(|e| format!("writing output: {e}"))
        }
        Command::Coords(a) => {
            // from degree 12 at two generators the derivation takes seconds to minutes
            let long = lie_core::basis::truncated_dimension(a.generators, a.degree)
                .is_some_and(|s| s >= 700);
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
            write_output(a.output.as_deref(), &text).map_err(|e| format!("writing output: {e}"))
        }
        Command::Realize {
            args: a,
            target,
            kind,
            method,
        } => {
            let target = parse_numbers(&target, "--target").map_err(|e| e.to_string())?;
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
            write_output(a.output.as_deref(), &text).map_err(|e| format!("writing output: {e}"))
        }
    }
}

/// One progress bar per stage of a long computation (none when `show` is false).
struct Bars {
    show: bool,
    bar: Mutex<Option<(String, ProgressBar)>>,
}

impl Bars {
    fn new(show: bool) -> Bars {
        Bars {
            show,
            bar: Mutex::new(None),
        }
    }

    fn report(&self, stage: &str, done: u64, total: u64) {
        if !self.show {
            return;
        }
        let mut guard = self.bar.lock().unwrap_or_else(|e| e.into_inner());
        if guard.as_ref().map(|(s, _)| s != stage).unwrap_or(true) {
            if let Some((_, old)) = guard.take() {
                old.finish_and_clear();
            }
            let pb = ProgressBar::new(total);
            pb.set_style(
                ProgressStyle::with_template("{msg:>30} [{bar:40}] {pos}/{len} {elapsed}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            pb.set_message(stage.to_string());
            *guard = Some((stage.to_string(), pb));
        }
        if let Some((_, pb)) = guard.as_ref() {
            pb.set_position(done);
        }
    }

    fn finish(&self) {
        if let Some((_, pb)) = self.bar.lock().unwrap_or_else(|e| e.into_inner()).take() {
            pb.finish_and_clear();
        }
    }
}
