//! `strata plan`: plan real inputs (Lafferriere–Sussmann, stratified gaits), verify by
//! simulation, render.

use crate::common::*;
use std::path::{Path, PathBuf};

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

/// The least bracket degree at which the rank condition holds at every point of `points`
/// (the one search: [`planner::least_degree`]).
pub fn least_degree(sys: &lie_core::system::System, points: &[&[f64]]) -> Result<usize, String> {
    let points: Vec<Vec<f64>> = points.iter().map(|x| x.to_vec()).collect();
    planner::least_degree(sys, &points).map_err(|e| e.to_string())
}

/// `strata plan`: plan, verify by simulation, and render.
pub fn plan_output(sys: &lie_core::system::System, a: &PlanArgs) -> Result<String, String> {
    use planner::plan::{sample_trajectory, PlannerConfig};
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
        None => least_degree(sys, &[a.from, a.to])?,
    };
    let mut front = planner::SystemPlanner::interpreted(sys, degree).map_err(|e| e.to_string())?;
    front.config = PlannerConfig {
        segments: a.segments,
        tol: a.tol,
        ..Default::default()
    };
    let (interp, params) = (front.system(), front.params());
    let planner = front.planner().map_err(|e| e.to_string())?;
    let bar = spinner();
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
    let doc =
        planner::document::PlanDocument::smooth(sys.name(), a.from, a.to, &plan, degree).to_json();
    if let Some(dir) = a.out {
        std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
        write_output(Some(&dir.join("plan.json")), &doc)?;
        let samples = sample_trajectory(interp, params, a.from, &plan.segments, 16)
            .map_err(|e| e.to_string())?;
        write_output(
            Some(&dir.join("trajectory.csv")),
            &trajectory_csv(sys, &samples),
        )
        .map_err(|e| e.to_string())?;
        write_output(Some(&dir.join("plot.svg")), &trajectory_svg(sys, &samples))
            .map_err(|e| e.to_string())?;
    }
    Ok(match a.format {
        Format::Json => doc,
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

/// A spinner on stderr while planning, when stderr is a terminal.
fn spinner() -> Option<indicatif::ProgressBar> {
    (std::io::IsTerminal::is_terminal(&std::io::stderr())).then(|| {
        let pb = indicatif::ProgressBar::new_spinner();
        pb.set_style(
            indicatif::ProgressStyle::with_template("{spinner} {msg} {elapsed}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
        );
        pb
    })
}

/// `trajectory.csv`: time, the states and the inputs `u_<field>` at every sample.
fn trajectory_csv(sys: &lie_core::system::System, samples: &[planner::plan::Sample]) -> String {
    let mut csv = format!(
        "t,{},{}\n",
        sys.states().join(","),
        sys.fields()
            .iter()
            .map(|f| format!("u_{}", f.name))
            .collect::<Vec<_>>()
            .join(",")
    );
    for smp in samples {
        let row: Vec<String> = std::iter::once(smp.t)
            .chain(smp.x.iter().copied())
            .chain(smp.u.iter().copied())
            .map(|v| v.to_string())
            .collect();
        csv.push_str(&row.join(","));
        csv.push('\n');
    }
    csv
}

/// `plot.svg`: the states and inputs over time, and the path in the plane when the first two
/// states are `x` and `y`.
fn trajectory_svg(sys: &lie_core::system::System, samples: &[planner::plan::Sample]) -> String {
    use planner::svg::{Curve, Panel};
    let n = sys.states().len();
    let states: Vec<Curve> = (0..n)
        .map(|i| Curve {
            label: sys.states()[i].clone(),
            points: samples.iter().map(|s| (s.t, s.x[i])).collect(),
        })
        .collect();
    let inputs: Vec<Curve> = (0..sys.fields().len())
        .map(|j| Curve {
            label: sys.fields()[j].name.clone(),
            points: samples.iter().map(|s| (s.t, s.u[j])).collect(),
        })
        .collect();
    let mut panels = vec![
        Panel::new(
            &format!("{}: states", sys.name()),
            "time t",
            "state (spec units)",
            states,
        ),
        Panel::new("inputs", "time t", "u (per unit time)", inputs),
    ];
    if n >= 2 && sys.states()[0] == "x" && sys.states()[1] == "y" {
        let path = vec![Curve {
            label: "path".into(),
            points: samples.iter().map(|s| (s.x[0], s.x[1])).collect(),
        }];
        panels.push(Panel::new("path in the plane (x, y)", "x", "y", path).equal_axes());
    }
    planner::svg::document(&panels)
}

/// `strata plan` for a stratified spec: the stratified extended system on the bottom stratum
/// (its least manipulable degree unless given), gaits with lift/flow/place segments.
fn stratified_plan_output(sys: &lie_core::system::System, a: &PlanArgs) -> Result<String, String> {
    use planner::plan::PlannerConfig;
    let mut front = planner::StratifiedSystemPlanner::interpreted(
        sys,
        a.degree,
        &[a.from.to_vec(), a.to.to_vec()],
    )
    .map_err(|e| e.to_string())?;
    front.config.planner = PlannerConfig {
        segments: a.segments,
        tol: a.tol,
        ..Default::default()
    };
    let (layout, degree, params) = (front.layout(), front.degree(), front.params());
    let (strata, _) = front.systems();
    let plan = front
        .planner()
        .and_then(|p| p.plan_via(a.from, a.via, a.to))
        .map_err(|e| e.to_string())?;
    let total: f64 = plan.segments.iter().map(|s| s.duration).sum();
    let doc = planner::document::PlanDocument::stratified(
        sys.name(),
        a.from,
        a.to,
        &plan,
        layout,
        degree,
    )
    .to_json();
    if let Some(dir) = a.out {
        std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
        write_output(Some(&dir.join("plan.json")), &doc)?;
        write_output(
            Some(&dir.join("plot.svg")),
            &gait_svg(sys, layout, strata, params, a.from, &plan.segments)?,
        )?;
    }
    if a.format == Format::Json {
        return Ok(doc);
    }
    let mut text = format!(
        "# {} (stratified): {} segments ({} lifts), total time {total:.6}, degree {degree}, {} pass(es), error {:.3e}\n",
        sys.name(), plan.segments.len(), plan.lifts, plan.iterations, plan.error
    );
    for &(k, f, t) in &layout.generators {
        text += &format!(
            "# generator {} from stratum [{}]: {t:?}\n",
            layout.strata[k].fields[f],
            layout.contact_names(k).join(", "),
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
    Ok(text)
}

/// States along a stratified plan, and how many contacts hold in each segment: the gait.
fn gait_svg(
    sys: &lie_core::system::System,
    layout: &planner::stratified::Layout,
    strata: &dyn lie_core::eval::SystemEval,
    params: &[f64],
    from: &[f64],
    segments: &[planner::stratified::StratSegment],
) -> Result<String, String> {
    let (mut t, mut x) = (0.0, from.to_vec());
    let mut pts: Vec<(f64, Vec<f64>, usize)> =
        vec![(0.0, x.clone(), layout.strata[layout.bottom].contacts.len())];
    for seg in segments {
        let piece = planner::stratified::StratSegment {
            duration: seg.duration / 8.0,
            ..seg.clone()
        };
        for _ in 0..8 {
            x = planner::stratified::simulate_strata(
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
    let states: Vec<planner::svg::Curve> = sys
        .states()
        .iter()
        .enumerate()
        .map(|(i, name)| planner::svg::Curve {
            label: name.clone(),
            points: pts.iter().map(|p| (p.0, p.1[i])).collect(),
        })
        .collect();
    let contacts = vec![planner::svg::Curve {
        label: "contacts".into(),
        points: pts.iter().map(|p| (p.0, p.2 as f64)).collect(),
    }];
    use planner::svg::Panel;
    Ok(planner::svg::document(&[
        Panel::new(
            &format!("{}: states along the gait", sys.name()),
            "time t",
            "state (spec units)",
            states,
        ),
        Panel::new(
            "contacts that hold (Φ = 0): lifts and placements",
            "time t",
            "contacts",
            contacts,
        ),
    ]))
}

/// The options of `strata plan`, as parsed.
pub struct PlanOptions {
    /// The spec.
    pub spec: PathBuf,
    /// Start, comma-separated.
    pub from: String,
    /// Goal, comma-separated.
    pub to: String,
    /// Degree.
    pub degree: Option<usize>,
    /// Subsegments per pass.
    pub segments: usize,
    /// Tolerance.
    pub tol: f64,
    /// Intermediate points.
    pub via: Option<String>,
    /// Format.
    pub format: Format,
    /// Output directory.
    pub out: Option<PathBuf>,
}

/// `strata plan`: any system spec through the one loader (a hand is planned by `strata hand`).
pub fn run(o: PlanOptions) -> Result<std::process::ExitCode, String> {
    let via: Vec<Vec<f64>> = o
        .via
        .as_deref()
        .map(|t| {
            t.split(';')
                .map(|p| parse_numbers(p, "--via"))
                .collect::<Result<_, _>>()
        })
        .transpose()
        .map_err(|e| e.to_string())?
        .unwrap_or_default();
    let sys = match planner::spec::load(&o.spec).map_err(|e| e.to_string())? {
        planner::spec::Spec::System(s) => *s,
        planner::spec::Spec::Hand(_) => {
            return Err(format!(
                "{} is a hand spec: plan its task with `strata hand {}`",
                o.spec.display(),
                o.spec.display()
            ))
        }
    };
    let from = parse_numbers(&o.from, "--from").map_err(|e| e.to_string())?;
    let to = parse_numbers(&o.to, "--to").map_err(|e| e.to_string())?;
    let args = PlanArgs {
        from: &from,
        to: &to,
        degree: o.degree,
        segments: o.segments,
        tol: o.tol,
        via: &via,
        format: o.format,
        out: o.out.as_deref(),
    };
    write_output(None, &plan_output(&sys, &args)?)?;
    Ok(std::process::ExitCode::SUCCESS)
}
