//! What the commands share: output formats, basis and algebra options, number lists, atomic
//! output, progress bars.

use clap::ValueEnum;
use indicatif::{ProgressBar, ProgressStyle};
use lie_core::{BasisKind, LieError};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Human-readable text.
    Text,
    /// LaTeX.
    Latex,
    /// JSON of DESIGN.md §4.
    Json,
}

/// Basis choice on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BasisArg {
    /// Classical Philip Hall basis.
    Hall,
    /// Lyndon basis.
    Lyndon,
}

impl From<BasisArg> for BasisKind {
    fn from(b: BasisArg) -> Self {
        match b {
            BasisArg::Hall => BasisKind::Hall,
            BasisArg::Lyndon => BasisKind::Lyndon,
        }
    }
}

/// Options shared by the algebra commands.
#[derive(clap::Args, Debug, Clone)]
pub struct AlgebraArgs {
    /// Number of generators m.
    #[arg(short = 'm', long, default_value_t = 2)]
    pub generators: usize,
    /// Truncation degree k.
    #[arg(short = 'k', long)]
    pub degree: usize,
    /// Basis.
    #[arg(short, long, value_enum, default_value_t = BasisArg::Hall)]
    pub basis: BasisArg,
    /// Output format.
    #[arg(short, long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Write to this file (atomically) instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Never show a progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Which coordinates a target is given in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum CoordArg {
    /// First kind: S = exp(Σ b_i B_i).
    First,
    /// Backward P. Hall: S = e^{h_s B_s} ⋯ e^{h_1 B_1}.
    Backward,
    /// Forward P. Hall: S = e^{c_1 B_1} ⋯ e^{c_s B_s}.
    Forward,
}

/// Synthesis method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Nested commutator sequences with compensation (always succeeds).
    Commutator,
    /// Newton on a fixed alternating word (shorter; may fail to converge).
    Newton,
}

/// Commands.
pub fn parse_numbers(text: &str, what: &str) -> Result<Vec<f64>, LieError> {
    text.split(',')
        .enumerate()
        .map(|(i, t)| {
            let x: f64 = t.trim().parse().map_err(|_| {
                LieError::Parse(format!("{what}: entry {} ({t:?}) is not a number", i + 1))
            })?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(LieError::NonFinite(format!(
                    "{what}: entry {} is {x}",
                    i + 1
                )))
            }
        })
        .collect()
}

/// Write `text` to `path` atomically, or to standard output.
pub fn write_output(path: Option<&Path>, text: &str) -> Result<(), String> {
    planner::atomic::write(path, text).map_err(|e| format!("writing output: {e}"))
}

/// One progress bar per stage of a long computation (none when `show` is false).
pub struct Bars {
    show: bool,
    bar: Mutex<Option<(String, ProgressBar)>>,
}

impl Bars {
    pub fn new(show: bool) -> Bars {
        Bars {
            show,
            bar: Mutex::new(None),
        }
    }

    pub fn report(&self, stage: &str, done: u64, total: u64) {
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

    pub fn finish(&self) {
        if let Some((_, pb)) = self.bar.lock().unwrap_or_else(|e| e.into_inner()).take() {
            pb.finish_and_clear();
        }
    }
}
