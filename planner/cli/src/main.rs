//! `strata`: the command-line front door. See `strata --help` and the README.
//!
//! One file per command; each turns its options into a call of the libraries (`lie_core`,
//! `lie_codegen`, `planner`) and renders the result. Nothing here is called by library code.

mod alloc;
mod args;
mod bch;
mod check;
mod common;
mod coords;
mod gen;
mod grasp;
mod hall;
mod hand;
mod plan;
mod realize;
#[cfg(test)]
mod tests;

use args::{Cli, Command};
use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    alloc::tune();
    // an interrupted write leaves no temporary file behind (the target is never touched)
    let _ = ctrlc::set_handler(|| {
        planner::atomic::remove_temporaries();
        eprintln!("error: interrupted");
        std::process::exit(130);
    });
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Hall(a) => hall::run(a),
        Command::Bch {
            args,
            symmetric,
            content,
        } => bch::run(args, symmetric, content.as_deref()),
        Command::Coords(a) => coords::run(a),
        Command::Realize {
            args,
            target,
            kind,
            method,
        } => realize::run(args, &target, kind, method),
        Command::Check {
            spec,
            at,
            degree,
            format,
        } => check::run(&spec, at.as_deref(), degree, format),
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
        } => plan::run(plan::PlanOptions {
            spec,
            from,
            to,
            degree,
            segments,
            tol,
            via,
            format,
            out,
        }),
        Command::Hand {
            spec,
            out,
            format,
            rate,
            mjcf,
            trajectory,
        } => {
            let opts = planner::hand::report::ReportOptions {
                out: out.as_deref(),
                json: format == common::Format::Json,
                rate,
                mjcf: mjcf.as_deref(),
                trajectory: trajectory.as_deref(),
            };
            hand::run(&spec, &opts)
        }
        Command::Gen {
            spec,
            degree,
            output,
        } => gen::run(&spec, degree, output.as_deref()),
        Command::Grasp { file, mu, format } => grasp::run(&file, mu, format),
    };
    match result {
        Ok(code) => code,
        Err(msg) => {
            // one line, always: a message that quotes its input is joined and clipped
            eprintln!("error: {}", lie_core::system::one_line(&msg, 1000));
            ExitCode::from(2)
        }
    }
}
