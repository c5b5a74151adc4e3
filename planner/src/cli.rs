//! The `strata` command line: argument types and the commands' output, kept apart from
//! `main.rs` so that every format is unit-tested.
//!
//! ```
//! use planner::cli::{hall_output, Format};
//! use lie_core::BasisKind;
//! let out = hall_output(2, 2, BasisKind::Hall, Format::Json).unwrap();
//! assert!(out.starts_with(r#"{"basis":"hall","generators":2,"degree":2,"elements":[{"index":1,"bracket":"g1","degree":1}"#));
//! ```

use clap::{Parser, Subcommand, ValueEnum};
use lie_core::bch::{self, LieSeries, Progress};
use lie_core::lie::format_terms;
use lie_core::{Basis, BasisKind, LieError};
use serde_json::json;
use std::path::{Path, PathBuf};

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

/// strata: Lie-bracket motion planning for stratified systems.
#[derive(Parser, Debug)]
#[command(name = "strata", version, about)]
pub struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Command,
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
    },
    /// Generate the specialised Rust module for a system spec (what build.rs does).
    Gen {
        /// The system spec (TOML).
        spec: PathBuf,
        /// Bracket degree of the extended system.
        #[arg(short = 'k', long, default_value_t = 2)]
        degree: usize,
        /// Write to this file (atomically) instead of standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Controllability (Lie algebra rank condition) of a system spec at a point.
    Check {
        /// The system spec (TOML, DESIGN.md §4).
        spec: PathBuf,
        /// The point, comma-separated (default: the origin).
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

/// Output of `strata coords`.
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

/// Result of `strata check`: the report text and whether every checked field set is controllable.
pub struct CheckOutcome {
    /// Text or JSON.
    pub text: String,
    /// Rank condition holds.
    pub controllable: bool,
}

/// `strata check`: the Lie algebra rank condition of each field set (the system's fields, or
/// each stratum's) at a point, raising the bracket degree until the rank is full.
pub fn check_output(
    sys: &lie_core::system::System,
    at: Option<&[f64]>,
    max_degree: usize,
    format: Format,
) -> Result<CheckOutcome, String> {
    use lie_core::field::{basis_fields, rank_at};
    let n = sys.states().len();
    let x: Vec<f64> = match at {
        Some(x) if x.len() != n => {
            return Err(format!(
                "--at has {} numbers but {} has {} states ({})",
                x.len(),
                sys.name(),
                n,
                sys.states().join(", ")
            ))
        }
        Some(x) => x.to_vec(),
        None => vec![0.0; n],
    };
    if max_degree == 0 {
        return Err("--degree must be at least 1".into());
    }
    if sys.is_stratified() {
        return stratified_check(sys, &x, max_degree, format);
    }
    let sets: Vec<(String, Vec<lie_core::system::NamedField>)> = if sys.is_stratified() {
        sys.strata()
            .iter()
            .map(|st| {
                let names: Vec<&str> = st
                    .contacts
                    .iter()
                    .map(|&c| sys.constraints()[c].name.as_str())
                    .collect();
                (format!("stratum [{}]", names.join(", ")), st.fields.clone())
            })
            .collect()
    } else {
        vec![("fields".to_string(), sys.fields().to_vec())]
    };
    let mut sys = sys.clone();
    let params = sys.param_values();
    let mut all_ok = true;
    let mut text = format!(
        "# {} at ({})\n",
        sys.name(),
        x.iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let mut json_sets = Vec::new();
    for (label, fields) in sets {
        let vf: Vec<lie_core::field::VectorField> =
            fields.iter().map(|f| f.field.clone()).collect();
        let names: Vec<&str> = fields.iter().map(|f| f.name.as_str()).collect();
        let mut report = None;
        for k in 1..=max_degree {
            let basis = Basis::new(BasisKind::Hall, vf.len(), k).map_err(|e| e.to_string())?;
            let bf = basis_fields(sys.pool_mut(), &vf, &basis).map_err(|e| e.to_string())?;
            let r = rank_at(sys.pool(), &bf, &x, &params, 1e-9);
            let full = r.rank == n;
            report = Some((k, basis, r));
            if full {
                break;
            }
        }
        let (k, basis, r) = report.expect("max_degree >= 1");
        let rename = |e: usize| {
            let mut t = basis.tree(e).to_string();
            for (i, nm) in names.iter().enumerate().rev() {
                t = t.replace(&format!("g{}", i + 1), nm);
            }
            t
        };
        let ok = r.rank == n;
        all_ok &= ok;
        let brackets: Vec<String> = r.achieving.iter().map(|&e| rename(e)).collect();
        text.push_str(&format!(
            "{label}: rank {} of {n} with brackets up to degree {k} — {}\n  spanning set: {}\n  smallest singular value: {:.3e}\n",
            r.rank,
            if ok { "controllable (rank condition holds)" } else { "NOT controllable here" },
            brackets.join(", "),
            r.smallest_singular_value
        ));
        for m in &r.missing {
            let v: Vec<String> = m.iter().map(|c| format!("{c:.4}")).collect();
            text.push_str(&format!("  missing direction: ({})\n", v.join(", ")));
        }
        json_sets.push(json!({"set": label, "rank": r.rank, "dim": n, "degree": k, "controllable": ok,
            "brackets": brackets, "missing": r.missing, "smallest_singular_value": r.smallest_singular_value}));
    }
    let text = match format {
        Format::Json => {
            json!({"system": sys.name(), "at": x, "controllable": all_ok, "sets": json_sets})
                .to_string()
        }
        _ => text,
    };
    Ok(CheckOutcome {
        text,
        controllable: all_ok,
    })
}

/// `strata check` for a stratified spec: stratified manipulability on the bottom stratum (seed
/// §3) — the rank of the stratified extended system with brackets up to the least degree that
/// spans the bottom stratum's tangent space, its generators and how each was brought down.
fn stratified_check(
    sys: &lie_core::system::System,
    x: &[f64],
    max_degree: usize,
    format: Format,
) -> Result<CheckOutcome, String> {
    use crate::stratified::{manipulability, Layout};
    use lie_core::eval::InterpretedSystem;
    use lie_core::stratified::StratifiedExtension;
    let ext = StratifiedExtension::new(sys, None).map_err(|e| e.to_string())?;
    let layout = Layout::new(sys, &ext);
    let strata = InterpretedSystem::new(sys, 1).map_err(|e| e.to_string())?;
    let params = sys.param_values();
    let ext_params = ext.system.param_values();
    let mut found = None;
    for k in 1..=max_degree {
        let gen = InterpretedSystem::new(&ext.system, k).map_err(|e| e.to_string())?;
        let m = manipulability(&strata, &gen, &layout, &params, &ext_params, x);
        let done = m.rank == m.dim;
        found = Some((k, m));
        if done {
            break;
        }
    }
    let (k, m) = found.expect("max_degree >= 1");
    let ok = m.rank == m.dim;
    let bottom = layout.contact_names(layout.bottom).join(", ");
    let mut text = format!(
        "# {} (stratified) at ({})\nbottom stratum [{bottom}] (dimension {}): rank {} with brackets up to degree {k} — {}\n",
        sys.name(),
        x.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(", "),
        m.dim,
        m.rank,
        if ok { "stratified manipulable" } else { "NOT stratified manipulable here" }
    );
    for g in &ext.generators {
        text += &format!(
            "  generator {} from stratum [{}]: {:?}\n",
            g.name,
            layout.contact_names(g.stratum).join(", "),
            g.transfer
        );
    }
    for e in &ext.excluded {
        text += &format!("  not used: {}: {}\n", e.name, e.reason);
    }
    for d in &m.missing {
        let v: Vec<String> = d.iter().map(|c| format!("{c:.4}")).collect();
        text += &format!("  missing direction: ({})\n", v.join(", "));
    }
    let text = match format {
        Format::Json => json!({"system": sys.name(), "at": x, "controllable": ok, "bottom": bottom,
            "dim": m.dim, "rank": m.rank, "degree": k, "missing": m.missing,
            "generators": ext.generators.iter().map(|g| json!({"field": g.name,
                "stratum": layout.contact_names(g.stratum), "transfer": format!("{:?}", g.transfer)})).collect::<Vec<_>>()})
        .to_string(),
        _ => text,
    };
    Ok(CheckOutcome {
        text,
        controllable: ok,
    })
}

/// Options of `strata plan`.
pub struct PlanArgs<'a> {
    /// Start.
    pub from: &'a [f64],
    /// Goal.
    pub to: &'a [f64],
    /// Degree, or the least that works.
    pub degree: Option<usize>,
    /// Subsegments per pass.
    pub segments: usize,
    /// Tolerance.
    pub tol: f64,
    /// Intermediate points of a user path.
    pub via: &'a [Vec<f64>],
    /// Output format.
    pub format: Format,
    /// Directory for files.
    pub out: Option<&'a Path>,
}

/// The least bracket degree at which the rank condition holds at every point of `points`.
pub fn least_degree(
    sys: &lie_core::system::System,
    points: &[&[f64]],
    max: usize,
) -> Result<usize, String> {
    use lie_core::field::{basis_fields, rank_at};
    let mut sys = sys.clone();
    let vf: Vec<lie_core::field::VectorField> =
        sys.fields().iter().map(|f| f.field.clone()).collect();
    let p = sys.param_values();
    let n = sys.states().len();
    for k in 1..=max {
        let basis = Basis::new(BasisKind::Hall, vf.len(), k).map_err(|e| e.to_string())?;
        let bf = basis_fields(sys.pool_mut(), &vf, &basis).map_err(|e| e.to_string())?;
        if points
            .iter()
            .all(|x| rank_at(sys.pool(), &bf, x, &p, 1e-9).rank == n)
        {
            return Ok(k);
        }
    }
    let basis = Basis::new(BasisKind::Hall, vf.len(), max).map_err(|e| e.to_string())?;
    let bf = basis_fields(sys.pool_mut(), &vf, &basis).map_err(|e| e.to_string())?;
    let mut msg = format!(
        "{} is not controllable with brackets up to degree {max}:",
        sys.name()
    );
    for x in points {
        let r = rank_at(sys.pool(), &bf, x, &p, 1e-9);
        if r.rank < n {
            let dirs: Vec<String> = r
                .missing
                .iter()
                .map(|m| {
                    format!(
                        "({})",
                        m.iter()
                            .map(|c| format!("{c:.4}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                })
                .collect();
            msg.push_str(&format!(
                " at {x:?} the rank is {} of {n}; missing directions {}",
                r.rank,
                dirs.join(", ")
            ));
        }
    }
    Err(msg)
}

/// `strata plan`: plan, verify by simulation, and render.
pub fn plan_output(sys: &lie_core::system::System, a: &PlanArgs) -> Result<String, String> {
    use crate::plan::{sample_trajectory, Planner, PlannerConfig};
    use lie_core::eval::{InterpretedSystem, SystemEval};
    if sys.is_stratified() {
        return stratified_plan_output(sys, a);
    }
    let n = sys.states().len();
    for (what, x) in [("--from", a.from), ("--to", a.to)] {
        if x.len() != n {
            return Err(format!(
                "{what} has {} numbers but {} has {n} states ({})",
                x.len(),
                sys.name(),
                sys.states().join(", ")
            ));
        }
    }
    let degree = match a.degree {
        Some(k) => k,
        None => least_degree(sys, &[a.from, a.to], 8)?,
    };
    let interp = InterpretedSystem::new(sys, degree).map_err(|e| e.to_string())?;
    let params = sys.param_values();
    let config = PlannerConfig {
        segments: a.segments,
        tol: a.tol,
        ..Default::default()
    };
    let planner = Planner::new(&interp, &params, config).map_err(|e| e.to_string())?;
    let bar = (std::io::IsTerminal::is_terminal(&std::io::stderr())).then(|| {
        let pb = indicatif::ProgressBar::new_spinner();
        pb.set_style(
            indicatif::ProgressStyle::with_template("{spinner} {msg} {elapsed}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
        );
        pb
    });
    for (i, v) in a.via.iter().enumerate() {
        if v.len() != n {
            return Err(format!(
                "--via point {} has {} numbers but {} has {n} states",
                i + 1,
                v.len(),
                sys.name()
            ));
        }
    }
    let plan = planner
        .plan_via(a.from, a.via, a.to, &mut |p| {
            if let Some(pb) = &bar {
                pb.set_message(format!(
                    "pass {} subsegment {}/{}: error {:.3e}",
                    p.pass, p.subsegment, p.subsegments, p.error
                ));
                pb.tick();
            }
        })
        .map_err(|e| e.to_string());
    if let Some(pb) = &bar {
        pb.finish_and_clear();
    }
    let plan = plan?;
    let total: f64 = plan.segments.iter().map(|s| s.duration).sum();
    let segs: Vec<_> = plan
        .segments
        .iter()
        .map(|s| json!({"stratum": [], "u": s.u, "duration": s.duration}))
        .collect();
    let doc = json!({
        "system": sys.name(), "from": a.from, "to": a.to, "segments": segs,
        "final_state": plan.final_state, "error": plan.error, "iterations": plan.iterations,
        "errors": plan.errors, "degree": degree, "total_time": total, "conditioning": plan.conditioning,
    });
    if let Some(dir) = a.out {
        std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
        write_output(Some(&dir.join("plan.json")), &doc.to_string()).map_err(|e| e.to_string())?;
        let samples = sample_trajectory(&interp, &params, a.from, &plan.segments, 16)
            .map_err(|e| e.to_string())?;
        let mut csv = format!(
            "t,{},{}\n",
            sys.states().join(","),
            sys.fields()
                .iter()
                .map(|f| format!("u_{}", f.name))
                .collect::<Vec<_>>()
                .join(",")
        );
        for smp in &samples {
            let row: Vec<String> = std::iter::once(smp.t)
                .chain(smp.x.iter().copied())
                .chain(smp.u.iter().copied())
                .map(|v| v.to_string())
                .collect();
            csv.push_str(&row.join(","));
            csv.push('\n');
        }
        write_output(Some(&dir.join("trajectory.csv")), &csv).map_err(|e| e.to_string())?;
        let states: Vec<crate::svg::Curve> = (0..n)
            .map(|i| crate::svg::Curve {
                label: sys.states()[i].clone(),
                points: samples.iter().map(|s| (s.t, s.x[i])).collect(),
            })
            .collect();
        let inputs: Vec<crate::svg::Curve> = (0..interp.inputs())
            .map(|j| crate::svg::Curve {
                label: sys.fields()[j].name.clone(),
                points: samples.iter().map(|s| (s.t, s.u[j])).collect(),
            })
            .collect();
        let mut panels = vec![
            (format!("{}: states", sys.name()), states, false),
            ("inputs".to_string(), inputs, false),
        ];
        if n >= 2 && sys.states()[0] == "x" && sys.states()[1] == "y" {
            let path = vec![crate::svg::Curve {
                label: "path".into(),
                points: samples.iter().map(|s| (s.x[0], s.x[1])).collect(),
            }];
            panels.push(("path in the plane (x, y)".to_string(), path, true));
        }
        write_output(Some(&dir.join("plot.svg")), &crate::svg::document(&panels))
            .map_err(|e| e.to_string())?;
    }
    Ok(match a.format {
        Format::Json => doc.to_string(),
        _ => format!(
            "# {}: {} segments, total time {total:.6}, degree {degree}, {} pass(es), error {:.3e}\n# error after each pass: {}\n# smallest singular value on the path: {:.3e}\nfinal state: ({})\n",
            sys.name(),
            plan.segments.len(),
            plan.iterations,
            plan.error,
            plan.errors.iter().map(|e| format!("{e:.3e}")).collect::<Vec<_>>().join(", "),
            plan.conditioning,
            plan.final_state.iter().map(|v| format!("{v:.10}")).collect::<Vec<_>>().join(", ")
        ),
    })
}

/// `strata plan` for a stratified spec: the stratified extended system on the bottom stratum
/// (its least manipulable degree unless given), gaits with lift/flow/place segments.
fn stratified_plan_output(sys: &lie_core::system::System, a: &PlanArgs) -> Result<String, String> {
    use crate::plan::PlannerConfig;
    use crate::stratified::{Layout, StratifiedConfig, StratifiedPlanner};
    use lie_core::eval::InterpretedSystem;
    use lie_core::stratified::StratifiedExtension;
    let ext = StratifiedExtension::new(sys, None).map_err(|e| e.to_string())?;
    let strata = InterpretedSystem::new(sys, 1).map_err(|e| e.to_string())?;
    let layout = Layout::new(sys, &ext);
    let params = sys.param_values();
    let config = StratifiedConfig {
        planner: PlannerConfig {
            segments: a.segments,
            tol: a.tol,
            ..Default::default()
        },
        ..Default::default()
    };
    let degrees: Vec<usize> = match a.degree {
        Some(k) => vec![k],
        None => (1..=6).collect(),
    };
    let mut last = String::new();
    for degree in degrees {
        let gen = InterpretedSystem::new(&ext.system, degree).map_err(|e| e.to_string())?;
        let planner = StratifiedPlanner::new(&strata, &gen, &layout, &params, config.clone())
            .map_err(|e| e.to_string())?;
        let plan = match planner.plan_via(a.from, a.via, a.to) {
            Ok(p) => p,
            Err(e @ crate::plan::PlanError::NotManipulable { .. }) if a.degree.is_none() => {
                last = e.to_string();
                continue;
            }
            Err(e) => return Err(e.to_string()),
        };
        let total: f64 = plan.segments.iter().map(|s| s.duration).sum();
        let segs: Vec<_> = plan
            .segments
            .iter()
            .map(|s| json!({"stratum": layout.contact_names(s.stratum), "u": s.u, "duration": s.duration, "role": s.role}))
            .collect();
        let doc = json!({
            "system": sys.name(), "from": a.from, "to": a.to, "segments": segs,
            "final_state": plan.final_state, "error": plan.error, "iterations": plan.iterations,
            "errors": plan.errors, "degree": degree, "total_time": total, "lifts": plan.lifts,
            "generators": ext.generators.iter().map(|g| json!({"field": g.name, "stratum": layout.contact_names(g.stratum), "transfer": format!("{:?}", g.transfer)})).collect::<Vec<_>>(),
        });
        if let Some(dir) = a.out {
            std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
            write_output(Some(&dir.join("plan.json")), &doc.to_string())
                .map_err(|e| e.to_string())?;
            write_output(
                Some(&dir.join("plot.svg")),
                &gait_svg(sys, &layout, &strata, &params, a.from, &plan.segments)?,
            )
            .map_err(|e| e.to_string())?;
        }
        if a.format == Format::Json {
            return Ok(doc.to_string());
        }
        let mut text = format!(
            "# {} (stratified): {} segments ({} lifts), total time {total:.6}, degree {degree}, {} pass(es), error {:.3e}\n",
            sys.name(), plan.segments.len(), plan.lifts, plan.iterations, plan.error
        );
        for g in &ext.generators {
            text += &format!(
                "# generator {} from stratum [{}]: {:?}\n",
                g.name,
                layout.contact_names(g.stratum).join(", "),
                g.transfer
            );
        }
        text += "# gait (stratum: role field × duration)\n";
        for s in &plan.segments {
            let st = &layout.strata[s.stratum];
            let j = s.u.iter().position(|&v| v != 0.0).unwrap_or(0);
            text += &format!(
                "[{}] {} {}{} for {:.6}\n",
                layout.contact_names(s.stratum).join(", "),
                s.role,
                if s.u[j] < 0.0 { "-" } else { "" },
                st.fields[j],
                s.duration
            );
        }
        text += &format!(
            "final state: ({})\n",
            plan.final_state
                .iter()
                .map(|v| format!("{v:.10}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        return Ok(text);
    }
    Err(last)
}

/// States along a stratified plan, and how many contacts hold in each segment: the gait.
fn gait_svg(
    sys: &lie_core::system::System,
    layout: &crate::stratified::Layout,
    strata: &dyn lie_core::eval::SystemEval,
    params: &[f64],
    from: &[f64],
    segments: &[crate::stratified::StratSegment],
) -> Result<String, String> {
    let (mut t, mut x) = (0.0, from.to_vec());
    let mut pts: Vec<(f64, Vec<f64>, usize)> =
        vec![(0.0, x.clone(), layout.strata[layout.bottom].contacts.len())];
    for seg in segments {
        let piece = crate::stratified::StratSegment {
            duration: seg.duration / 8.0,
            ..seg.clone()
        };
        for _ in 0..8 {
            x = crate::stratified::simulate_strata(
                strata,
                layout,
                params,
                &x,
                std::slice::from_ref(&piece),
                None,
                0,
            )
            .map_err(|e| e.to_string())?
            .0;
            t += piece.duration;
            let mut phi = vec![0.0; strata.constraints_len()];
            strata.constraints(&x, params, &mut phi);
            let down = phi.iter().filter(|v| v.abs() <= 1e-9).count();
            pts.push((t, x.clone(), down));
        }
    }
    let states: Vec<crate::svg::Curve> = sys
        .states()
        .iter()
        .enumerate()
        .map(|(i, name)| crate::svg::Curve {
            label: name.clone(),
            points: pts.iter().map(|p| (p.0, p.1[i])).collect(),
        })
        .collect();
    let contacts = vec![crate::svg::Curve {
        label: "contacts".into(),
        points: pts.iter().map(|p| (p.0, p.2 as f64)).collect(),
    }];
    Ok(crate::svg::document(&[
        (
            format!("{}: states along the gait", sys.name()),
            states,
            false,
        ),
        (
            "contacts that hold (Φ = 0): lifts and placements".into(),
            contacts,
            false,
        ),
    ]))
}

/// Parse comma-separated finite numbers.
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

/// Compute the series asked for by `strata bch`.
pub fn bch_series(
    m: usize,
    k: usize,
    kind: BasisKind,
    symmetric: bool,
    progress: Option<Progress>,
) -> Result<LieSeries, LieError> {
    if symmetric {
        if m != 2 {
            return Err(LieError::Dimension(format!(
                "--symmetric needs exactly 2 generators (got {m})"
            )));
        }
        if k == 0 {
            return Err(LieError::ZeroDegree);
        }
        bch::symmetric_bch(k, kind)
    } else {
        bch::bch_with_progress(m, k, kind, progress)
    }
}

/// Render a series in a format.
pub fn bch_render(z: &LieSeries, symmetric: bool, format: Format) -> String {
    let b = z.basis();
    let (m, k, kind) = (b.generators(), b.degree(), b.kind());
    match format {
        Format::Json => {
            let terms: Vec<_> = z
                .nonzero()
                .map(|(e, c)| json!({"bracket": b.tree(e).to_string(), "degree": b.degree_of(e), "coeff": c.to_string()}))
                .collect();
            let mut v =
                json!({"basis": kind.to_string(), "generators": m, "degree": k, "terms": terms});
            if symmetric {
                v["symmetric"] = json!(true);
            }
            v.to_string()
        }
        Format::Text => {
            let what = if symmetric {
                "log(e^{g1/2} e^{g2} e^{g1/2})".to_string()
            } else {
                format!(
                    "log({})",
                    (1..=m)
                        .map(|i| format!("e^{{g{i}}}"))
                        .collect::<Vec<_>>()
                        .join(" ")
                )
            };
            let counts = z.nonzero_per_degree();
            let mut s = format!(
                "# {what} to degree {k}, {kind} basis: {} nonzero terms\n",
                counts.iter().sum::<usize>()
            );
            for d in 1..=k {
                s.push_str(&format!("# degree {d}: {} nonzero\n", counts[d - 1]));
                for e in b.of_degree(d) {
                    let c = z.coeff(e);
                    if !c.is_zero() {
                        s.push_str(&format!("{c:>12}  {}\n", b.tree(e)));
                    }
                }
            }
            s
        }
        Format::Latex => {
            let body = format_terms(
                z.nonzero().map(|(e, c)| (b.tree(e).to_latex(), c.clone())),
                true,
            );
            format!("\\log(\\cdots) = {body}\n")
        }
    }
}

/// Write `text` to `path` atomically, or to standard output ([`crate::atomic::write`]).
pub fn write_output(path: Option<&Path>, text: &str) -> std::io::Result<()> {
    crate::atomic::write(path, text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hall_formats() {
        let text = hall_output(3, 3, BasisKind::Hall, Format::Text).unwrap();
        assert!(text.contains("    14  [g3,[g2,g3]]"));
        let latex = hall_output(2, 2, BasisKind::Lyndon, Format::Latex).unwrap();
        assert!(latex.contains("B_{3} &= [X_{1},X_{2}]"));
        let v: serde_json::Value =
            serde_json::from_str(&hall_output(2, 3, BasisKind::Lyndon, Format::Json).unwrap())
                .unwrap();
        assert_eq!(v["elements"][4]["bracket"], "[[g1,g2],g2]");
    }

    #[test]
    fn bch_json_matches_design() {
        let z = bch_series(2, 3, BasisKind::Hall, false, None).unwrap();
        let v: serde_json::Value =
            serde_json::from_str(&bch_render(&z, false, Format::Json)).unwrap();
        assert_eq!(
            v["terms"][2],
            json!({"bracket": "[g1,g2]", "degree": 2, "coeff": "1/2"})
        );
        assert_eq!(v["terms"][4]["coeff"], "-1/12");
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(bch_series(2, 0, BasisKind::Hall, false, None).is_err());
        assert!(bch_series(0, 3, BasisKind::Hall, false, None).is_err());
        assert!(bch_series(3, 3, BasisKind::Hall, true, None).is_err());
        assert!(matches!(
            bch_series(2, 40, BasisKind::Lyndon, false, None),
            Err(LieError::TooLarge { .. })
        ));
    }

    #[test]
    fn coords_json_matches_design() {
        let v: serde_json::Value = serde_json::from_str(
            &coords_output(2, 3, BasisKind::Hall, Format::Json, None).unwrap(),
        )
        .unwrap();
        assert_eq!(v["basis"][2], "[g1,g2]");
        // ḣ4 = 1/2 h1^2 v2 + h1 v3 + v4
        assert_eq!(
            v["hdot"][3][0],
            json!({"coeff": "1/2", "v": 2, "h": [[1, 2]]})
        );
        let text = coords_output(2, 3, BasisKind::Hall, Format::Text, None).unwrap();
        assert!(text.contains("h5' = h1 h2 v2 + h2 v3 + v5"));
    }

    #[test]
    fn realize_checks_its_input() {
        assert!(parse_numbers("1, 2,x", "target").is_err());
        assert!(parse_numbers("1,inf", "target").is_err());
        let e = realize_output(
            2,
            3,
            BasisKind::Hall,
            &[1.0; 4],
            CoordArg::First,
            MethodArg::Commutator,
            Format::Text,
        );
        assert!(matches!(e, Err(LieError::Dimension(_))));
        let ok = realize_output(
            2,
            3,
            BasisKind::Hall,
            &[1.0, 2.0, 4.0, 5.0, 12.0],
            CoordArg::Backward,
            MethodArg::Commutator,
            Format::Json,
        )
        .unwrap();
        let v: serde_json::Value = serde_json::from_str(&ok).unwrap();
        assert!(v["residual"].as_f64().unwrap() < 1e-12);
    }

    #[test]
    fn check_reports_rank_and_missing_directions() {
        let sys = lie_core::system::SystemBuilder::new("brockett")
            .states(["x", "y", "z"])
            .field("g1", ["1", "0", "-y"])
            .field("g2", ["0", "1", "x"])
            .build()
            .unwrap();
        let ok = check_output(&sys, None, 3, Format::Text).unwrap();
        assert!(ok.controllable);
        assert!(
            ok.text.contains("rank 3 of 3 with brackets up to degree 2"),
            "{}",
            ok.text
        );
        assert!(
            ok.text.contains("spanning set: g1, g2, [g1,g2]"),
            "{}",
            ok.text
        );
        let flat = lie_core::system::SystemBuilder::new("flat")
            .states(["x", "y", "z"])
            .field("a", ["1", "0", "0"])
            .field("b", ["0", "1", "0"])
            .build()
            .unwrap();
        let bad = check_output(&flat, Some(&[0.0, 0.0, 0.0]), 4, Format::Json).unwrap();
        assert!(!bad.controllable);
        let v: serde_json::Value = serde_json::from_str(&bad.text).unwrap();
        assert_eq!(v["sets"][0]["missing"][0], json!([0.0, 0.0, 1.0]));
        assert!(check_output(&flat, Some(&[0.0]), 4, Format::Text).is_err());
    }

    #[test]
    fn plan_json_follows_design_and_files_are_written() {
        let sys = lie_core::system::SystemBuilder::new("brockett")
            .states(["x", "y", "z"])
            .field("g1", ["1", "0", "-y"])
            .field("g2", ["0", "1", "x"])
            .build()
            .unwrap();
        let dir = std::env::temp_dir().join(format!("strata-plan-{}", std::process::id()));
        let args = PlanArgs {
            from: &[0.0; 3],
            to: &[0.5, -0.5, 1.0],
            degree: None,
            segments: 1,
            tol: 1e-9,
            via: &[],
            format: Format::Json,
            out: Some(&dir),
        };
        let v: serde_json::Value =
            serde_json::from_str(&plan_output(&sys, &args).unwrap()).unwrap();
        assert_eq!(v["system"], "brockett");
        assert_eq!(v["degree"], 2);
        assert_eq!(v["segments"][0]["stratum"], json!([]));
        assert!(v["error"].as_f64().unwrap() < 1e-9);
        // the JSON segments, re-simulated independently (fixed-step RK4 on the spec's fields)
        let tape = lie_core::tape::Tape::compile(
            sys.pool(),
            &sys.fields()
                .iter()
                .flat_map(|f| f.field.0.clone())
                .collect::<Vec<_>>(),
        );
        let mut x = vec![0.0; 3];
        for seg in v["segments"].as_array().unwrap() {
            let u: Vec<f64> = seg["u"]
                .as_array()
                .unwrap()
                .iter()
                .map(|c| c.as_f64().unwrap())
                .collect();
            let d = seg["duration"].as_f64().unwrap();
            let f = |x: &[f64]| {
                let mut g = [0.0; 6];
                tape.eval(x, &[], &mut g);
                (0..3)
                    .map(|i| u[0] * g[i] + u[1] * g[3 + i])
                    .collect::<Vec<f64>>()
            };
            let steps = 2000;
            let h = d / steps as f64;
            for _ in 0..steps {
                let k1 = f(&x);
                let y: Vec<f64> = x.iter().zip(&k1).map(|(a, b)| a + 0.5 * h * b).collect();
                let k2 = f(&y);
                let y: Vec<f64> = x.iter().zip(&k2).map(|(a, b)| a + 0.5 * h * b).collect();
                let k3 = f(&y);
                let y: Vec<f64> = x.iter().zip(&k3).map(|(a, b)| a + h * b).collect();
                let k4 = f(&y);
                for i in 0..3 {
                    x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
        }
        let goal = [0.5, -0.5, 1.0];
        assert!(
            x.iter().zip(&goal).all(|(a, b)| (a - b).abs() < 1e-9),
            "{x:?}"
        );
        for f in ["plan.json", "trajectory.csv", "plot.svg"] {
            assert!(dir.join(f).exists(), "{f}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
        let bad = PlanArgs {
            from: &[0.0; 2],
            ..args
        };
        assert!(plan_output(&sys, &bad)
            .unwrap_err()
            .contains("--from has 2 numbers"));
    }

    #[test]
    fn stratified_plan_json_names_strata_and_resimulates() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/specs/biped.toml");
        let sys = lie_core::system::System::from_file(&path).unwrap();
        let dir = std::env::temp_dir().join(format!("strata-biped-{}", std::process::id()));
        let goal = [1.0, 0.0, 0.0, 0.0, 0.0];
        let args = PlanArgs {
            from: &[0.0; 5],
            to: &goal,
            degree: None,
            segments: 1,
            tol: 1e-9,
            via: &[],
            format: Format::Json,
            out: Some(&dir),
        };
        let v: serde_json::Value =
            serde_json::from_str(&plan_output(&sys, &args).unwrap()).unwrap();
        assert_eq!(v["degree"], 2);
        // re-simulate the JSON: each segment flows the fields of the stratum it names
        let mut x = vec![0.0; 5];
        for seg in v["segments"].as_array().unwrap() {
            let mut names: Vec<&str> = seg["stratum"]
                .as_array()
                .unwrap()
                .iter()
                .map(|c| c.as_str().unwrap())
                .collect();
            names.sort_unstable();
            let st = sys
                .strata()
                .iter()
                .find(|s| {
                    let mut c: Vec<&str> = s
                        .contacts
                        .iter()
                        .map(|&j| sys.constraints()[j].name.as_str())
                        .collect();
                    c.sort_unstable();
                    c == names
                })
                .unwrap();
            let d = seg["duration"].as_f64().unwrap();
            for (j, u) in seg["u"].as_array().unwrap().iter().enumerate() {
                // the biped's fields are constant or linear in a, which no flow changes at once
                let rate: Vec<f64> = st.fields[j]
                    .field
                    .0
                    .iter()
                    .map(|&c| sys.pool().eval(c, &x, &[]))
                    .collect();
                for i in 0..5 {
                    x[i] += u.as_f64().unwrap() * d * rate[i];
                }
            }
            for &c in &st.contacts {
                assert_eq!(
                    x[3 + c],
                    0.0,
                    "contact {c} lost in a segment on its stratum"
                );
            }
        }
        assert!(
            x.iter().zip(&goal).all(|(a, b)| (a - b).abs() < 1e-12),
            "{x:?}"
        );
        assert!(dir.join("plot.svg").exists() && dir.join("plan.json").exists());
        std::fs::remove_dir_all(&dir).unwrap();
        // a stratified check reports manipulability on the bottom stratum
        let out = check_output(&sys, None, 3, Format::Text).unwrap();
        assert!(
            out.controllable && out.text.contains("stratified manipulable"),
            "{}",
            out.text
        );
        let out = check_output(&sys, None, 1, Format::Text).unwrap();
        assert!(
            !out.controllable && out.text.contains("missing direction"),
            "{}",
            out.text
        );
    }

    #[test]
    fn atomic_write() {
        let dir = std::env::temp_dir().join(format!("strata-cli-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("out.json");
        write_output(Some(&p), "{}").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "{}\n");
        let leftovers: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert_eq!(leftovers.len(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
