//! Outputs of a hand plan: the plan JSON (DESIGN.md §4, extended with the chart re-centrings and
//! grasp data), the contact coordinates over the motion (seed Figure 6), snapshots of hand and
//! object (seed Figure 7) and μ*(t), as SVG.

use super::summary::PlanSummary;
use crate::hand::{
    joint_space, Frame, HandData, HandError, HandModel, HandPlan, HandPlanner, Task, Trajectory,
};
use crate::rotation::apply;
use crate::svg::{document, Curve, Panel};

/// Joint angles of every finger along the trajectory (see [`super::trajectory`]: sampled at its
/// rate, every segment end among the samples), as CSV: `time` (s, the time law of the spec's
/// `[motion]`: each segment a rest-to-rest move of its largest joint change at the joint speed
/// and acceleration limits, with `dwell` before every lift and after every placement), `t` (the
/// plan's input time), `segment` (1-based; 0 for the start), the segment's stratum (its
/// contacts) and role, then every finger's joints (`finger.joint`, radians or lengths: the
/// kinematic angles), their velocities (`finger.joint.velocity`, per s), the feed-forward
/// torques with which they press the planned contact forces (`finger.joint.torque` = `J_cᵀ f`, at the contact:
/// what a torque-controlled hand is sent) and, when the spec has `[servo]`, every joint's
/// position-servo target (`finger.joint.target` = `q + τ / kp`: what a position-servo hand is
/// sent) — see [`joint_space`]. Each configuration comes from inverse kinematics warm-started
/// at the previous one (a continuous branch) and keeps the spec's joint limits.
pub fn joints_csv(planner: &HandPlanner, plan: &HandPlan, traj: &Trajectory) -> String {
    let (model, layout) = (planner.model(), planner.layout());
    let servo = model.hand.servo;
    let mut header = vec![
        "time".to_string(),
        "t".into(),
        "segment".into(),
        "stratum".into(),
        "role".into(),
    ];
    let names: Vec<String> = model
        .hand
        .fingers
        .iter()
        .flat_map(|f| {
            let joints = &model.hand.kinematics[f.kinematics].joints;
            joints.iter().map(move |j| format!("{}.{j}", f.name))
        })
        .collect();
    header.extend(names.iter().cloned());
    header.extend(names.iter().map(|n| format!("{n}.velocity")));
    header.extend(names.iter().map(|n| format!("{n}.torque")));
    if servo.is_some() {
        header.extend(names.iter().map(|n| format!("{n}.target")));
    }
    let mut out = crate::csv::line(&header) + "\n";
    for (s, js) in traj.samples.iter().zip(joint_space(model, traj)) {
        let (stratum, role) = match s.segment {
            None => (layout.bottom, "start"),
            Some(k) => (plan.segments[k].stratum, plan.segments[k].role.as_str()),
        };
        let mut row = vec![
            format!("{}", s.time),
            format!("{}", s.t),
            format!("{}", s.segment.map_or(0, |k| k + 1)),
            layout.contact_names(stratum).join(" "),
            role.to_string(),
        ];
        row.extend(s.joints.iter().flatten().map(|v| format!("{v}")));
        row.extend(js.velocity.iter().flatten().map(|v| format!("{v}")));
        row.extend(js.torque.iter().flatten().map(|v| format!("{v}")));
        if let Some(sv) = servo {
            let q = s.joints.iter().flatten();
            row.extend(
                q.zip(js.torque.iter().flatten())
                    .map(|(q, t)| format!("{}", sv.target(*q, *t))),
            );
        }
        out += &(crate::csv::line(&row) + "\n");
    }
    out
}

/// Contact coordinates `(u_i, v_i)` of every finger against time (seed Figure 6).
pub fn contacts_svg(model: &HandModel, plan: &HandPlan) -> String {
    let names: Vec<&str> = model.hand.fingers.iter().map(|f| f.name.as_str()).collect();
    let curve = |c: usize| -> Vec<Curve> {
        names
            .iter()
            .enumerate()
            .map(|(i, n)| Curve {
                label: format!("{} {n}", ["u", "v", "h"][c]),
                points: plan.frames.iter().map(|f| (f.t, f.fingers[i][c])).collect(),
            })
            .collect()
    };
    let t = "input time t";
    document(&[
        Panel::new(
            &format!("{}: contact coordinate u of each finger", model.hand.name),
            t,
            "u (surface parameter)",
            curve(0),
        ),
        Panel::new("contact coordinate v", t, "v (surface parameter)", curve(1)),
        Panel::new(
            "height above the surface h (lifts)",
            t,
            "h (spec length unit)",
            curve(2),
        ),
    ])
}

/// μ*(t) of the fingers in contact, with the hand's μ (and, for the seed's own egg
/// `egg_hand`, the seed's 0.40); below it, each finger's share of the squeeze that certifies
/// force closure.
pub fn mu_svg(model: &HandModel, plan: &HandPlan) -> String {
    let t1 = plan.frames.last().map_or(1.0, |f| f.t);
    let flat = |label: &str, v: f64| Curve {
        label: label.into(),
        points: vec![(0.0, v), (t1, v)],
    };
    let mut curves = vec![
        Curve {
            label: "μ*(t)".into(),
            points: plan.frames.iter().map(|f| (f.t, f.mu_star)).collect(),
        },
        flat(&format!("μ = {}", plan.settings.mu), plan.settings.mu),
    ];
    if model.hand.name == "egg_hand" {
        // the seed's value is for its own egg only (§5)
        curves.push(flat("seed: 0.40", 0.40));
    }
    document(&[Panel::new(
        &format!(
            "{}: least friction coefficient μ* for force closure (max {:.3})",
            model.hand.name, plan.mu_max
        ),
        "input time t",
        "μ* (dimensionless)",
        curves,
    ), Panel::new(
        "share of the total normal force each finger carries in the certifying squeeze (0: lifted)",
        "input time t",
        "f_n,i / Σ f_n",
        model
            .hand
            .fingers
            .iter()
            .enumerate()
            .map(|(i, f)| Curve {
                label: f.name.clone(),
                points: plan
                    .frames
                    .iter()
                    .filter(|fr| !fr.forces.is_empty())
                    .map(|fr| (fr.t, share(model, fr, i)))
                    .collect(),
            })
            .collect(),
    )])
}

/// Finger `i`'s share of the total normal force in frame `fr` (0 while lifted).
fn share(model: &HandModel, fr: &Frame, i: usize) -> f64 {
    fr.forces[i].map_or(0.0, |c| {
        // the surface's normal is outward; the finger pushes inward
        let (_, n) = model.surface(fr.fingers[i][0], fr.fingers[i][1]);
        -(0..3).map(|r| c.force[r] * n[r]).sum::<f64>()
    })
}

/// Orthographic view: world point → (x, y) on the page (y down).
fn project(p: [f64; 3]) -> (f64, f64) {
    // view from azimuth −60°, elevation 25°
    let (az, el) = (-60f64.to_radians(), 25f64.to_radians());
    let right = [-az.sin(), az.cos(), 0.0];
    let up = [-el.sin() * az.cos(), -el.sin() * az.sin(), el.cos()];
    (
        right.iter().zip(&p).map(|(a, b)| a * b).sum(),
        -up.iter().zip(&p).map(|(a, b)| a * b).sum::<f64>(),
    )
}

fn polyline(pts: &[[f64; 3]], ox: f64, oy: f64, scale: f64, style: &str) -> String {
    let s: Vec<String> = pts
        .iter()
        .map(|&p| {
            let (x, y) = project(p);
            format!("{:.1},{:.1}", ox + scale * x, oy + scale * y)
        })
        .collect();
    format!(
        "<polyline fill=\"none\" {style} points=\"{}\"/>\n",
        s.join(" ")
    )
}

/// One snapshot: the object's wireframe at the frame's pose and every finger's chain.
fn snapshot(model: &HandModel, f: &Frame, ox: f64, oy: f64, scale: f64) -> String {
    let mut s = String::new();
    let [u0, u1] = model.hand.u_range;
    let world = |p: [f64; 3]| {
        let w = apply(&f.r, p);
        [w[0] + f.p[0], w[1] + f.p[1], w[2] + f.p[2]]
    };
    let pi = std::f64::consts::PI;
    for a in 0..7 {
        let u = u0 + (u1 - u0) * (a as f64 + 0.5) / 7.0;
        let pts: Vec<[f64; 3]> = (0..=36)
            .map(|b| world(model.surface(u, -pi + 2.0 * pi * b as f64 / 36.0).0))
            .collect();
        s.push_str(&polyline(
            &pts,
            ox,
            oy,
            scale,
            "stroke=\"#bbb\" stroke-width=\"0.7\"",
        ));
    }
    for b in 0..12 {
        let v = -pi + 2.0 * pi * b as f64 / 12.0;
        let pts: Vec<[f64; 3]> = (0..=24)
            .map(|a| world(model.surface(u0 + (u1 - u0) * a as f64 / 24.0, v).0))
            .collect();
        s.push_str(&polyline(
            &pts,
            ox,
            oy,
            scale,
            "stroke=\"#bbb\" stroke-width=\"0.7\"",
        ));
    }
    const COLORS: [&str; 6] = [
        "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
    ];
    for (i, j) in f.joints.iter().enumerate() {
        let chain = model.forward(i, j);
        let c = COLORS[i % COLORS.len()];
        s.push_str(&polyline(
            &chain,
            ox,
            oy,
            scale,
            &format!("stroke=\"{c}\" stroke-width=\"2.5\" stroke-linejoin=\"round\""),
        ));
        let (x, y) = project(*chain.last().expect("a chain has a tip"));
        let fill = if f.fingers[i][2].abs() <= model.contact_tol() {
            c
        } else {
            "white"
        };
        s.push_str(&format!(
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3.5\" fill=\"{fill}\" stroke=\"{c}\"/>\n",
            ox + scale * x,
            oy + scale * y
        ));
    }
    s
}

/// `count` snapshots of hand and object (seed Figure 7) at the starts of the subsegments (evenly
/// in time when there are fewer subsegments): filled tips touch the object, hollow ones are
/// lifted.
pub fn snapshots_svg(model: &HandModel, plan: &HandPlan, count: usize) -> String {
    let t1 = plan.frames.last().map_or(0.0, |f| f.t);
    let (cols, w, h, scale) = (5usize, 240.0, 240.0, 45.0);
    let rows = count.div_ceil(cols);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
        w * cols as f64,
        h * rows as f64 + 30.0
    );
    s.push_str(&format!(
        "<text x=\"10\" y=\"20\" font-size=\"14\" font-family=\"sans-serif\">{}: {count} snapshots (filled fingertip: in contact)</text>\n",
        crate::svg::escape(&model.hand.name)
    ));
    for k in 0..count {
        // the start of each subsegment when there are enough, else evenly in time
        let f = if count <= plan.charts.len() {
            &plan.frames[plan.charts[k * plan.charts.len() / count]]
        } else {
            let t = t1 * k as f64 / count.max(1) as f64;
            plan.frames
                .iter()
                .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
                .expect("a plan has frames")
        };
        let (ox, oy) = (
            w * (k % cols) as f64 + w / 2.0,
            30.0 + h * (k / cols) as f64 + h / 2.0,
        );
        s.push_str(&format!(
            "<text x=\"{:.0}\" y=\"{:.0}\" font-size=\"11\" font-family=\"sans-serif\">t = {:.2}</text>\n",
            ox - w / 2.0 + 8.0,
            oy - h / 2.0 + 14.0,
            f.t
        ));
        s.push_str(&snapshot(model, f, ox, oy, scale));
    }
    s.push_str("</svg>\n");
    s
}

/// What stops [`run_hand`].
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// The spec has no task to plan.
    #[error("{hand}: the hand spec has no [task] to plan")]
    NoTask {
        /// The hand.
        hand: String,
    },
    /// Planning failed.
    #[error("{hand}: {source}")]
    Plan {
        /// The hand.
        hand: String,
        /// Why.
        #[source]
        source: Box<HandError>,
    },
    /// Writing an output failed.
    #[error("writing {path}: {source}")]
    Io {
        /// The file or directory.
        path: std::path::PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
}

/// What [`run_hand`] writes.
#[derive(Clone, Debug, Default)]
pub struct ReportOptions<'a> {
    /// Write `plan.json`, `joints.csv`, `contacts.svg`, `snapshots.svg` and `mu.svg` here.
    pub out: Option<&'a std::path::Path>,
    /// Return the plan JSON instead of the text summary.
    pub json: bool,
    /// Samples per second of the joint trajectory; `None`: the spec's (`[motion] rate`,
    /// default [`DEFAULT_RATE`]).
    pub rate: Option<f64>,
    /// Write a MuJoCo model of hand and object and the trajectory's actuator targets here
    /// ([`super::mjcf`]).
    pub mjcf: Option<&'a std::path::Path>,
    /// Write the joint trajectory (as `joints.csv`) to this file.
    pub trajectory: Option<&'a std::path::Path>,
}

/// The default sample rate of the joint trajectory (per second).
pub const DEFAULT_RATE: f64 = strata_spec::DEFAULT_RATE;

impl ReportOptions<'_> {
    /// The sample rate these options ask for: theirs, else the spec's `[motion] rate`.
    pub fn rate_for(&self, model: &HandModel) -> f64 {
        self.rate.unwrap_or(model.hand.motion.rate)
    }
}

/// Plan the spec's task with `planner` (generated or run-time), sample its joint trajectory,
/// write the outputs `opts` asks for, and return the text summary (or the JSON).
pub fn run_hand(
    planner: &HandPlanner,
    opts: &ReportOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<String, ReportError> {
    let model = planner.model();
    let hand_err = |source| ReportError::Plan {
        hand: model.hand.name.clone(),
        source: Box::new(source),
    };
    let task = planner.task().ok_or_else(|| ReportError::NoTask {
        hand: model.hand.name.clone(),
    })?;
    super::trajectory::check_rate(opts.rate_for(model)).map_err(hand_err)?;
    let (settings, mut data) = (planner.settings(), HandData::new());
    let t0 = std::time::Instant::now();
    let plan = planner
        .plan_with(&task, &settings, &mut data, progress)
        .map_err(|e| hand_err(planner.explain(e, &task, &settings, &mut data)))?;
    let elapsed = t0.elapsed();
    write_plan(planner, &task, &plan, Some(elapsed), opts)
}

/// Write a plan already made: its joint trajectory sampled at `opts.rate`, and the outputs
/// `opts` asks for (plan document, figures, joints CSV, MJCF); the text summary (or the
/// JSON document) returned. `elapsed` is the plan's wall time, reported where given.
pub fn write_plan(
    planner: &HandPlanner,
    task: &Task,
    plan: &HandPlan,
    elapsed: Option<std::time::Duration>,
    opts: &ReportOptions,
) -> Result<String, ReportError> {
    let model = planner.model();
    let hand_err = |source| ReportError::Plan {
        hand: model.hand.name.clone(),
        source: Box::new(source),
    };
    let traj = planner
        .trajectory(plan, opts.rate_for(model))
        .map_err(hand_err)?;
    let doc = crate::document::PlanDocument::hand(planner, plan, &traj).to_json();
    let write = |dir: &std::path::Path, name: &str, text: &str| {
        std::fs::create_dir_all(dir).map_err(|source| ReportError::Io {
            path: dir.to_path_buf(),
            source,
        })?;
        let path = dir.join(name);
        crate::atomic::write(Some(&path), text).map_err(|source| ReportError::Io { path, source })
    };
    if let Some(dir) = opts.out {
        write(dir, "plan.json", &doc)?;
        write(dir, "contacts.svg", &contacts_svg(model, plan))?;
        write(dir, "snapshots.svg", &snapshots_svg(model, plan, 10))?;
        write(dir, "mu.svg", &mu_svg(model, plan))?;
        write(dir, "joints.csv", &joints_csv(planner, plan, &traj))?;
    }
    if let Some(path) = opts.trajectory {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => std::path::Path::new("."),
        };
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .ok_or_else(|| ReportError::Io {
                path: path.to_path_buf(),
                source: std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name"),
            })?;
        write(dir, name, &joints_csv(planner, plan, &traj))?;
    }
    if let Some(dir) = opts.mjcf {
        let model_xml = super::mjcf::model_xml(model, &traj).map_err(hand_err)?;
        write(dir, "hand.xml", &model_xml)?;
        write(
            dir,
            "targets.csv",
            &super::mjcf::targets_csv(model, plan, &traj),
        )?;
    }
    if opts.json {
        return Ok(doc);
    }
    let mut s = PlanSummary {
        model,
        task,
        plan,
        trajectory: &traj,
        elapsed,
    }
    .to_string();
    if let Some(dir) = opts.out {
        s += &format!(
            "wrote {0}/plan.json, {0}/joints.csv, {0}/contacts.svg, {0}/snapshots.svg, {0}/mu.svg\n",
            dir.display()
        );
    }
    if let Some(path) = opts.trajectory {
        s += &format!("wrote {}\n", path.display());
    }
    if let Some(dir) = opts.mjcf {
        s += &format!(
            "wrote {0}/hand.xml and {0}/targets.csv (MuJoCo: replay with examples/replay/mujoco_replay.py {0})\n",
            dir.display()
        );
    }
    Ok(s)
}
