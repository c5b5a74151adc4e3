//! The command line: `strata <command>` and every command's options.

use crate::common::{AlgebraArgs, CoordArg, Format, MethodArg};
use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// strata: Lie-bracket motion planning for stratified systems.
#[derive(Parser, Debug)]
#[command(name = "strata", version, about)]
pub struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// List a Philip Hall or Lyndon basis of the free Lie algebra.
    Hall(AlgebraArgs),
    /// The BCH series log(e^{g1} ⋯ e^{gm}) (or the symmetric one) in a basis, exactly.
    Bch {
        /// Shared options.
        #[command(flatten)]
        args: AlgebraArgs,
        /// log(e^{g1/2} e^{g2} e^{g1/2}) instead (two generators).
        #[arg(long)]
        symmetric: bool,
        /// Only the terms of one multidegree, e.g. `28,4` (28 × g1, 4 × g2; their sum is -k),
        /// in the Lyndon basis: one class, exact at any degree up to 62.
        #[arg(long, value_delimiter = ',')]
        content: Option<Vec<usize>>,
    },
    /// The backward Philip Hall coordinate ODE ḣ = A(h) v, exactly.
    Coords(AlgebraArgs),
    /// Plan real inputs from one state to another (Lafferriere–Sussmann) and verify them by
    /// simulation.
    Plan {
        /// The system spec (TOML).
        spec: PathBuf,
        /// Start state, comma-separated.
        #[arg(long, allow_hyphen_values = true)]
        from: String,
        /// Goal state, comma-separated.
        #[arg(long, allow_hyphen_values = true)]
        to: String,
        /// Bracket degree (default: the least at which the rank condition holds at start and goal).
        #[arg(short = 'k', long)]
        degree: Option<usize>,
        /// Subsegments of the nominal path per pass.
        #[arg(long, default_value_t = 4)]
        segments: usize,
        /// Goal tolerance.
        #[arg(long, default_value_t = 1e-8)]
        tol: f64,
        /// A user path: intermediate points, `;`-separated, each comma-separated.
        #[arg(long, allow_hyphen_values = true)]
        via: Option<String>,
        /// Output format (text summary or DESIGN.md §4 JSON).
        #[arg(short, long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// Also write plan.json, trajectory.csv and plot.svg into this directory.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Plan a hand spec's task (finger gaiting, seed §5) and write its figures.
    Hand {
        /// The hand spec (TOML: object surface, fingers, contact model, task).
        spec: PathBuf,
        /// Write plan.json, contacts.svg, snapshots.svg and mu.svg into this directory.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Output format (text summary or the plan JSON).
        #[arg(short, long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// Samples per second of the joint trajectory (joints.csv, plan.json, the MuJoCo
        /// targets); default: the spec's `[motion] rate` (50 unless it says otherwise).
        #[arg(long)]
        rate: Option<f64>,
        /// Write the joint trajectory (the CSV of joints.csv) to this file.
        #[arg(long)]
        trajectory: Option<PathBuf>,
        /// Write a MuJoCo model of object and fingertips (hand.xml) and the actuator targets
        /// over time (targets.csv) into this directory.
        #[arg(long)]
        mjcf: Option<PathBuf>,
    },
    /// Generate the specialised Rust module for a system spec (what build.rs does).
    Gen {
        /// The system spec (TOML).
        spec: PathBuf,
        /// Bracket degree of the extended system (default: the least that works; for a hand,
        /// the least at which it is stratified manipulable at its nominal grasp).
        #[arg(short = 'k', long)]
        degree: Option<usize>,
        /// Write to this file (atomically) instead of standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Controllability (Lie algebra rank condition) of a system spec at a point.
    Check {
        /// The system spec (TOML, DESIGN.md §4).
        spec: PathBuf,
        /// The point, comma-separated (default: the origin; for a hand, its nominal grasp).
        #[arg(long, allow_hyphen_values = true)]
        at: Option<String>,
        /// Highest bracket degree to try.
        #[arg(short = 'k', long, default_value_t = 6)]
        degree: usize,
        /// Output format (text or json).
        #[arg(short, long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// Force closure of a grasp: the least friction coefficient μ*, the rank of the grasp map
    /// and the internal (squeeze) forces (the JSON file of DESIGN.md §4).
    Grasp {
        /// The grasp (JSON: model, torsion, contacts with points and outward normals).
        file: PathBuf,
        /// Also decide force closure at this friction coefficient (and give the forces with the
        /// largest cone margin at it).
        #[arg(long)]
        mu: Option<f64>,
        /// Output format (text or json).
        #[arg(short, long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// Piecewise-constant real inputs realising a group element given in coordinates.
    Realize {
        /// Shared options.
        #[command(flatten)]
        args: AlgebraArgs,
        /// Target coordinates, comma-separated (one per basis element).
        #[arg(long, allow_hyphen_values = true)]
        target: String,
        /// Coordinates of the target.
        #[arg(long, value_enum, default_value_t = CoordArg::First)]
        kind: CoordArg,
        /// Synthesis method.
        #[arg(long, value_enum, default_value_t = MethodArg::Commutator)]
        method: MethodArg,
    },
}
