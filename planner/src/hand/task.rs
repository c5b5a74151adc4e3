//! The finger-gaiting rotation task of seed §5 on a [`HandModel`]: every subsegment planned by
//! the [`StratifiedPlanner`] in the re-centred Cayley chart with `Ψ = μ/s − μ*` as the stability
//! function, the world frames of a traced plan (joint angles, μ*, the certifying squeeze), and
//! the least friction coefficient with which a task plans.
//!
//! The task: rotate the object by `angle` about `axis` in `subsegments` pieces, every finger
//! returning to its nominal contact (where its ray from the object centre meets the surface).
//! Each piece is planned in the Cayley chart re-centred at the orientation reached, with
//! `Ψ = μ/s − μ*` (force closure with the friction safety factor `s` of `[contact] safety`) as
//! the stability function, so every finger lift keeps the remaining fingers in force closure
//! with a margin: every grasp visited holds with `μ/s`.

use super::planner::HandPlanner;
use super::rotation_task::Task;
use crate::grasp::ContactForce;
use crate::hand::Hand;
use crate::hand::{HandError, HandModel};
use crate::plan::PlanError;
use crate::rotation::{cayley_inv, mul, rodrigues, transpose, Mat3};
use crate::stratified::{StratPlan, StratSegment, StratifiedPlanner};
use std::time::{Duration, Instant};

/// `(u_i, v_i, h_i)` of the `nf` fingers in state `x`.
fn finger_coordinates(x: &[f64], nf: usize) -> Vec<[f64; 3]> {
    (0..nf)
        .map(|i| {
            let s = Hand::finger_state(i);
            [x[s], x[s + 1], x[s + 2]]
        })
        .collect()
}

/// One moment of a hand plan, in world terms (chart-free).
#[derive(Clone, Debug)]
pub struct Frame {
    /// Time since the start.
    pub t: f64,
    /// Object orientation.
    pub r: Mat3,
    /// Object position.
    pub p: [f64; 3],
    /// `(u_i, v_i, h_i)` of every finger.
    pub fingers: Vec<[f64; 3]>,
    /// Joint angles of every finger.
    pub joints: Vec<Vec<f64>>,
    /// μ* of the fingers in contact.
    pub mu_star: f64,
    /// The squeeze that certifies force closure at the hand's μ: per finger, its contact force
    /// (object frame, normal components summing to 1 over the fingers in contact; `None` for a
    /// lifted finger) and, for soft fingers, the torsional moment.
    pub forces: Vec<Option<ContactForce>>,
    /// Stratum of the segment that ended here (the bottom for the start).
    pub stratum: usize,
}

/// Time split of a hand plan.
#[derive(Clone, Copy, Debug, Default)]
pub struct StageTimes {
    /// Nominal contacts and inverse kinematics.
    pub kinematics: Duration,
    /// Stratified planning and simulation (excluding force closure).
    pub planning: Duration,
    /// Force-closure (μ*) computations.
    pub closure: Duration,
}

/// A planned rotation task.
#[derive(Clone, Debug)]
pub struct HandPlan {
    /// All segments in time order.
    pub segments: Vec<StratSegment>,
    /// Index of the first segment of each subsegment (the chart is re-centred there).
    pub charts: Vec<usize>,
    /// The state (in the re-centred chart, so `q = 0`) at the start of each subsegment.
    pub chart_states: Vec<Vec<f64>>,
    /// The world state after every segment (and at the start).
    pub frames: Vec<Frame>,
    /// Per subsegment: the stratified plan's summary.
    pub pieces: Vec<PieceReport>,
    /// Final orientation error `max |R_final − R_goal|`.
    pub rotation_error: f64,
    /// Largest distance of a finger from its nominal contact at the end.
    pub contact_error: f64,
    /// Largest μ* over the motion (every stratum visited): exact when traced, else the
    /// largest upper bound the planner's force-closure checks met.
    pub mu_max: f64,
    /// Whether every segment end was traced (frames, IK, exact μ*).
    pub traced: bool,
    /// Least `Ψ = μ/s − μ*` met (`s` the safety factor).
    pub min_psi: f64,
    /// Length of the object's rotation path (rad): every flow on the bottom stratum turns the
    /// object at the constant body angular velocity `ω = (u_rx, u_ry, u_rz)` (the Cayley-chart
    /// field `q̇ = ½(ω + q × ω + (q·ω) q)`), so this is `Σ ‖ω‖ t` over those flows. A task that turns by
    /// `θ` needs at least `θ`.
    pub rotation_path: f64,
    /// Per finger, the least clearance of its links from the object over the frames
    /// ([`super::clearance`]; the subsegment ends when not traced). Positive: a plan whose
    /// links enter the object is refused.
    pub clearance: Vec<f64>,
    /// The least distance between the links of two fingers over the same frames.
    pub finger_distance: f64,
    /// Time split.
    pub times: StageTimes,
}

/// Summary of one subsegment.
#[derive(Clone, Debug)]
pub struct PieceReport {
    /// Passes of the stratified planner.
    pub iterations: usize,
    /// Goal error reached.
    pub error: f64,
    /// Finger lifts.
    pub lifts: usize,
    /// Halvings of the adaptive step.
    pub halvings: usize,
    /// Conservative step of seed eq. 15.
    pub conservative_step: f64,
    /// Step taken.
    pub step: f64,
}

/// Plan the hand's rotation task (see the module docs) over the strata's fields `strata` and
/// the extended system `ext` (generated or interpreted), with `layout` from the hand's system.
/// With `trace`, every segment end is recorded as a [`Frame`] (inverse kinematics of every
/// finger and the exact μ*); without, only the plan is made (force closure checked through Ψ,
/// reachability at the end of every subsegment).
///
/// Where force closure is lost, the error names the least μ with which the task plans
/// ([`least_friction_for_task`]).
pub fn plan_rotation(
    planner: &HandPlanner,
    task: &Task,
    trace: bool,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<HandPlan, HandError> {
    plan_rotation_from(planner, task, None, trace, progress)
}

/// Where a re-plan starts (closed-loop execution): the object's measured pose, every finger's
/// measured contact `(u, v)` on it (all fingers touching: a controller re-plans between gait
/// cycles, after a placement), and the subsegment of the task to go on with (0-based).
#[derive(Clone, Debug)]
pub struct Resume {
    /// The next subsegment of the task (0-based).
    pub subsegment: usize,
    /// The measured object orientation (world; the task's start is the identity).
    pub rotation: Mat3,
    /// The measured object position.
    pub position: [f64; 3],
    /// Every finger's measured contact `(u, v)` on the object.
    pub contacts: Vec<[f64; 2]>,
}

/// [`plan_rotation`] from a measured state: the rest of the task (subsegments
/// `resume.subsegment..`) planned from where the object and the contacts really are, toward the
/// task's own subsegment goals — what the Lafferriere–Sussmann iterations do within a
/// subsegment, applied to the real state. `None` plans the whole task from the nominal grasp.
pub fn plan_rotation_from(
    planner: &HandPlanner,
    task: &Task,
    resume: Option<&Resume>,
    trace: bool,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<HandPlan, HandError> {
    planner.model().check_scale()?;
    match plan_once(planner, task, resume, trace, progress) {
        Err(HandError::Friction {
            when,
            seen,
            mu,
            safety,
            ..
        }) => {
            let least = least_friction_for_task(planner, task)?;
            Err(HandError::Friction {
                when,
                seen,
                mu,
                safety,
                least,
            })
        }
        r => r,
    }
}

/// The least friction coefficient with which the hand's task plans, to 4 significant digits
/// rounded up (re-planned with it, it plans; with 1 % less it does not), or `None` if it does
/// not plan with μ = 10. Found by bisection over whole plans: where the planner meets a lost
/// grasp it halves its step and tries other motions, so the answer is a property of the
/// planner's search, not of one motion. The model's μ is left as it was.
pub fn least_friction_for_task(
    planner: &HandPlanner,
    task: &Task,
) -> Result<Option<f64>, HandError> {
    let model = planner.model();
    let original = model.mu();
    let plans = |mu: f64| -> Result<bool, HandError> {
        model.set_mu(mu);
        match plan_once(planner, task, None, false, &mut |_, _| {}) {
            Ok(_) => Ok(true),
            Err(HandError::Friction { .. }) => Ok(false),
            Err(e) => Err(e),
        }
    };
    let result = (|| {
        let mut lo = original;
        let mut hi = original;
        loop {
            hi = (hi * 1.25).max(hi + 0.01);
            if hi > 10.0 {
                return Ok(None);
            }
            if plans(hi)? {
                break;
            }
            lo = hi;
        }
        while hi - lo > 1e-5 * hi {
            let m = 0.5 * (lo + hi);
            if plans(m)? {
                hi = m;
            } else {
                lo = m;
            }
        }
        // 4 significant digits, rounded up, as the user will type it, and checked
        let decimals = (3 - hi.log10().floor() as i32).max(0) as usize;
        let unit = 10f64.powi(-(decimals as i32));
        let rounded: f64 = format!("{:.*}", decimals, (hi / unit).ceil() * unit)
            .parse()
            .unwrap_or(hi);
        Ok(Some(if plans(rounded)? { rounded } else { hi }))
    })();
    model.set_mu(original);
    result
}

/// The chart state of a measured start (Cayley chart centred at the measured orientation).
fn resumed_state(m: &Resume, nf: usize) -> Result<Vec<f64>, HandError> {
    if m.contacts.len() != nf {
        return Err(HandError::Trajectory(format!(
            "the measured state has {} contacts, the hand {nf} fingers",
            m.contacts.len()
        )));
    }
    let mut x = vec![0.0; 6 + 3 * nf];
    x[..3].copy_from_slice(&m.position);
    for (i, c) in m.contacts.iter().enumerate() {
        let s = Hand::finger_state(i);
        x[s..s + 2].copy_from_slice(c);
    }
    Ok(x)
}

/// Check every finger's links against the object (and each other) at `joints`, object pose
/// `(r, p)`; keep the least clearances seen; refuse a link inside the object or two fingers
/// touching.
fn check_clearance(
    model: &HandModel,
    joints: &[Vec<f64>],
    r: &Mat3,
    p: [f64; 3],
    when: &str,
    clearance: &mut [f64],
    finger_distance: &mut f64,
) -> Result<(), HandError> {
    for (i, th) in joints.iter().enumerate() {
        let (d, link) = model.clearance(i, th, r, p);
        if d <= 0.0 {
            return Err(HandError::Collision {
                finger: model.hand.fingers[i].name.clone(),
                link,
                depth: -d,
                what: format!("its fingertip {when}"),
            });
        }
        clearance[i] = clearance[i].min(d);
    }
    *finger_distance = finger_distance.min(model.fingers_apart(joints, when)?);
    Ok(())
}

fn plan_once(
    hand_planner: &HandPlanner,
    task: &Task,
    resume: Option<&Resume>,
    trace: bool,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<HandPlan, HandError> {
    let (model, layout) = (hand_planner.model(), hand_planner.layout());
    let (strata, ext) = hand_planner.systems();
    task.check()?;
    let mut min_psi = f64::INFINITY;
    let nf = model.hand.fingers.len();
    let params = model.params.clone();
    let psi = |x: &[f64]| model.psi(x);
    let cfg = model.stratified_config();
    let planner = StratifiedPlanner::new(strata, ext, layout, &params, cfg)
        .map_err(|e| HandError::Plan {
            subsegment: 0,
            source: e,
        })?
        .with_psi(&psi);
    let t_kin = Instant::now();
    let closure0 = model.closure_time();
    let mut kin_time = Duration::ZERO;
    let (mut r0, mut x, first) = match resume {
        None => (crate::rotation::IDENTITY, model.nominal_state()?, 0),
        Some(m) => (m.rotation, resumed_state(m, nf)?, m.subsegment),
    };
    let p0 = [x[0], x[1], x[2]];
    let mut joints: Vec<Vec<f64>> = Vec::new();
    for i in 0..nf {
        let target = model.tip_world(&x, &r0, i);
        joints.push(model.inverse_clear(i, target, &r0, p0, "its contact at the start")?);
    }
    let mut clearance = vec![f64::INFINITY; nf];
    let mut finger_distance = f64::INFINITY;
    check_clearance(
        model,
        &joints,
        &r0,
        p0,
        "at the start",
        &mut clearance,
        &mut finger_distance,
    )?;
    let mu0 = model.mu_star(&x).map_err(|e| HandError::Closure {
        when: "at the start".into(),
        source: e,
    })?;
    if mu0 >= model.planning_mu() {
        return Err(HandError::Friction {
            when: "at the start".into(),
            seen: mu0,
            mu: model.mu(),
            safety: model.hand.safety,
            least: None,
        });
    }
    kin_time += t_kin.elapsed();
    // the task is defined from the identity, wherever a re-plan starts
    let start_r = crate::rotation::IDENTITY;
    let mut frames = vec![Frame {
        t: 0.0,
        r: r0,
        p: p0,
        fingers: finger_coordinates(&x, nf),
        joints: joints.clone(),
        mu_star: mu0,
        forces: if trace {
            model.squeeze(&x).map_err(|e| HandError::Closure {
                when: "at the start".into(),
                source: e,
            })?
        } else {
            Vec::new()
        },
        stratum: layout.bottom,
    }];
    let mut segments = Vec::new();
    let mut charts = Vec::new();
    let mut chart_states = Vec::new();
    let mut pieces = Vec::new();
    let mut plan_time = Duration::ZERO;
    let mut t = 0.0;
    for k in first..task.subsegments {
        progress(k + 1, task.subsegments);
        let tk = Instant::now();
        let target_r = mul(
            &rodrigues(
                task.axis,
                task.angle * (k + 1) as f64 / task.subsegments as f64,
            ),
            &start_r,
        );
        // the chart is R = R_0 cay(q): q of R_0ᵀ R_target
        let rel = mul(&transpose(&r0), &target_r);
        let q = cayley_inv(&rel).ok_or_else(|| HandError::Plan {
            subsegment: k + 1,
            source: PlanError::Input(
                "a subsegment turns by half a turn or more: use more subsegments".into(),
            ),
        })?;
        let mut goal = x.clone();
        goal[..3].copy_from_slice(&[0.0; 3]);
        goal[3..6].copy_from_slice(&q);
        for i in 0..nf {
            let s = Hand::finger_state(i);
            let uv = model.nominal_contact(i, &target_r, Some([x[s], x[s + 1]]))?;
            goal[s] = uv[0];
            goal[s + 1] = uv[1];
            goal[s + 2] = 0.0;
        }
        kin_time += tk.elapsed();
        let tp = Instant::now();
        let c0 = model.closure_time();
        let plan: StratPlan = planner.plan(&x, &goal).map_err(|e| match e {
            PlanError::Unstable { psi, halvings, .. } => HandError::Friction {
                when: format!(
                    "in subsegment {} while a finger is lifted (even after {halvings} halvings of the step)",
                    k + 1
                ),
                seen: model.planning_mu() - psi,
                mu: model.mu(),
                safety: model.hand.safety,
                least: None,
            },
            e => HandError::Plan {
                subsegment: k + 1,
                source: e,
            },
        })?;
        plan_time += tp.elapsed() - (model.closure_time() - c0);
        charts.push(segments.len());
        chart_states.push(x.clone());
        // world frames after every segment, with inverse kinematics (warm-started) and the
        // exact μ*; without `trace`, reachability is checked where each subsegment ends
        let tk = Instant::now();
        let c0 = model.closure_time();
        let mut y = x.clone();
        if !trace {
            for (i, j) in joints.iter_mut().enumerate() {
                let target = model.tip_world(&plan.final_state, &r0, i);
                *j = model.inverse(
                    i,
                    target,
                    Some(j),
                    &format!("its fingertip after subsegment {}", k + 1),
                )?;
            }
            min_psi = min_psi.min(plan.min_psi);
            let y = &plan.final_state;
            check_clearance(
                model,
                &joints,
                &HandModel::orientation(y, &r0),
                [y[0], y[1], y[2]],
                &format!("after subsegment {}", k + 1),
                &mut clearance,
                &mut finger_distance,
            )?;
        }
        for seg in plan.segments.iter().filter(|_| trace) {
            let (y1, _) = planner
                .simulate(&y, std::slice::from_ref(seg))
                .map_err(|e| HandError::Plan {
                    subsegment: k + 1,
                    source: e,
                })?;
            y = y1;
            t += seg.duration;
            for (i, j) in joints.iter_mut().enumerate() {
                let target = model.tip_world(&y, &r0, i);
                *j = model.inverse(
                    i,
                    target,
                    Some(j),
                    &format!("its fingertip in subsegment {}", k + 1),
                )?;
            }
            check_clearance(
                model,
                &joints,
                &HandModel::orientation(&y, &r0),
                [y[0], y[1], y[2]],
                &format!("in subsegment {}", k + 1),
                &mut clearance,
                &mut finger_distance,
            )?;
            let mu = model.mu_star(&y).map_err(|e| HandError::Closure {
                when: format!("in subsegment {}", k + 1),
                source: e,
            })?;
            frames.push(Frame {
                t,
                r: HandModel::orientation(&y, &r0),
                p: [y[0], y[1], y[2]],
                fingers: finger_coordinates(&y, nf),
                joints: joints.clone(),
                mu_star: mu,
                forces: model.squeeze(&y).map_err(|e| HandError::Closure {
                    when: format!("in subsegment {}", k + 1),
                    source: e,
                })?,
                stratum: seg.stratum,
            });
        }
        kin_time += tk.elapsed() - (model.closure_time() - c0);
        pieces.push(PieceReport {
            iterations: plan.iterations,
            error: plan.error,
            lifts: plan.lifts,
            halvings: plan.halvings,
            conservative_step: plan.conservative_step,
            step: plan.step,
        });
        segments.extend(plan.segments);
        // re-centre the chart at the orientation reached
        r0 = HandModel::orientation(&plan.final_state, &r0);
        x = plan.final_state;
        x[3..6].copy_from_slice(&[0.0; 3]);
    }
    let goal_r = mul(&rodrigues(task.axis, task.angle), &start_r);
    let mut contact_error = 0.0f64;
    for i in 0..nf {
        let s = Hand::finger_state(i);
        let uv = model.nominal_contact(i, &goal_r, Some([x[s], x[s + 1]]))?;
        contact_error = contact_error
            .max((uv[0] - x[s]).abs())
            .max((uv[1] - x[s + 1]).abs())
            .max(x[s + 2].abs());
    }
    let mu_max = if trace {
        frames.iter().map(|f| f.mu_star).fold(0.0, f64::max)
    } else {
        model.planning_mu() - min_psi
    };
    let rotation_path = segments
        .iter()
        .filter(|s| s.stratum == layout.bottom)
        .map(|s| s.u[3..6].iter().map(|w| w * w).sum::<f64>().sqrt() * s.duration)
        .sum();
    Ok(HandPlan {
        clearance,
        finger_distance,
        rotation_path,
        segments,
        charts,
        chart_states,
        rotation_error: crate::rotation::distance(&r0, &goal_r),
        contact_error,
        mu_max,
        min_psi: model.planning_mu() - mu_max,
        traced: trace,
        frames,
        pieces,
        times: StageTimes {
            kinematics: kin_time,
            planning: plan_time,
            closure: model.closure_time() - closure0,
        },
    })
}
