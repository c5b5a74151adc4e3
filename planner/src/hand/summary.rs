//! [`PlanSummary`]: the text a hand plan is reported by (what `strata hand` and the egg
//! example print): segments, rotation path, errors, μ* against μ, clearances, commanded forces,
//! the joint trajectory, step control and time.

use super::hand_plan::HandPlan;
use super::model::HandModel;
use super::trajectory::Trajectory;
use super::Task;
use std::fmt;

/// A plan and its trajectory as the report's text (`Display`).
pub struct PlanSummary<'a> {
    /// The hand.
    pub model: &'a HandModel,
    /// The task planned.
    pub task: &'a Task,
    /// The plan.
    pub plan: &'a HandPlan,
    /// Its joint trajectory.
    pub trajectory: &'a Trajectory,
    /// The wall time of the plan, where measured.
    pub elapsed: Option<std::time::Duration>,
}

impl fmt::Display for PlanSummary<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text())
    }
}

impl PlanSummary<'_> {
    /// The task, the segments, the orientation error and force closure.
    fn plan_lines(&self) -> String {
        let (model, task, plan) = (self.model, self.task, self.plan);
        let mu = plan.settings.mu;
        let lifts: usize = plan.pieces.iter().map(|p| p.lifts).sum();
        let passes: Vec<String> = plan
            .pieces
            .iter()
            .map(|p| p.iterations.to_string())
            .collect();
        let mut s = format!(
            "# {}: rotate by {:.4} rad about ({:.4}, {:.4}, {:.4}) in {} subsegments, {} fingers\n",
            model.hand.name,
            task.angle,
            task.axis[0],
            task.axis[1],
            task.axis[2],
            task.subsegments,
            model.hand.fingers.len()
        );
        s += &format!(
            "segments: {} ({lifts} finger lifts), total input time {:.4}\n",
            plan.segments.len(),
            plan.frames.last().map_or(0.0, |f| f.t)
        );
        s += &format!(
            "object rotation path: {:.4} rad for a turn of {:.4} rad\n",
            plan.rotation_path,
            task.angle.abs()
        );
        s += &format!("passes per subsegment: {}\n", passes.join(" "));
        s += &format!(
        "final orientation error: {:.3e} (max |R - R_goal|); fingers off their nominal contacts by {:.3e}\n",
        plan.rotation_error, plan.contact_error
    );
        // below 1e-9 μ* is zero to rounding: opposing normals balance without friction
        let margin = if plan.mu_max > 1e-9 {
            format!("friction margin mu / max mu* = {:.3}", mu / plan.mu_max)
        } else {
            "friction margin unbounded (opposing normals balance without friction)".into()
        };
        s += &format!(
            "force closure: max mu* = {:.4} along the motion (every stratum visited), mu = {}, {margin} (safety factor {})\n",
            plan.mu_max, mu, plan.settings.safety
        );
        s += &fitted_tips_line(model);
        if let Some(max) = self.model.hand.max_curvature {
            s += &format!(
                "contacts: at a curvature of at most {:.4} (max_curvature {max}: the fingers stay off the edges)\n",
                plan.contact_curvature
            );
        }
        s
    }

    /// Clearance, posture, commanded forces and the time law.
    fn trajectory_lines(&self) -> String {
        let (model, traj) = (self.model, self.trajectory);
        let mut s = String::new();
        let per: Vec<String> = model
            .hand
            .fingers
            .iter()
            .zip(&traj.clearance)
            .map(|(f, c)| format!("{} {c:.3}", f.name))
            .collect();
        let palm = match traj.palm_clearance {
            c if c.is_finite() => format!("; the palm outside it by at least {c:.3}"),
            _ => String::new(),
        };
        s += &format!(
        "clearance: every link outside the object by at least {:.3} ({}){palm}; fingers at least {:.3} apart\n",
        traj.clearance.iter().copied().fold(f64::INFINITY, f64::min),
        per.join(", "),
        traj.finger_distance
    );
        s += &posture_line(model, traj);
        s += &format!(
        "commanded forces: squeeze {} against a load of {:?}, using at most {:.1} % of a friction cone (|f_t| / mu f_n)\n",
        model.hand.squeeze,
        model.hand.static_load(),
        100.0 * traj.cone_use
    );
        s += &format!(
        "joint trajectory: {} samples at {}/s over {:.2} s (joint speed {}, acceleration {}, dwell {} s at every lift and placement)\n",
        traj.samples.len(),
        traj.rate,
        traj.samples.last().map_or(0.0, |x| x.time),
        model.hand.motion.joint_speed,
        model.hand.motion.joint_acceleration,
        model.hand.motion.dwell
    );
        s
    }

    /// Step control: halvings and the conservative step of seed eq. 15.
    fn step_line(&self) -> String {
        let plan = self.plan;
        let halvings: usize = plan.pieces.iter().map(|p| p.halvings).sum();
        let cons = plan
            .pieces
            .iter()
            .map(|p| p.conservative_step)
            .fold(f64::INFINITY, f64::min);
        let largest = plan.pieces.iter().map(|p| p.step).fold(0.0, f64::max);
        if cons.is_finite() {
            format!(
            "step control: {halvings} halvings; conservative step of seed eq. 15: {cons:.3e} (steps taken up to {largest:.3})\n"
        )
        } else {
            // eq. 15 bounds the step by Ψ over its rate of change; where Ψ does not change along
            // the motion (no turn, or nothing that moves the grasp) there is no bound to report
            format!(
            "step control: {halvings} halvings; seed eq. 15 sets no bound here (Ψ does not change along the motion; steps taken up to {largest:.3})\n"
        )
        }
    }

    fn text(&self) -> String {
        let plan = self.plan;
        let mut s = self.plan_lines() + &self.trajectory_lines() + &self.step_line();
        if let Some(elapsed) = self.elapsed {
            s += &format!(
                "time: {:.1} ms (kinematics {:.1} ms, planning {:.1} ms, force closure {:.1} ms)\n",
                elapsed.as_secs_f64() * 1e3,
                plan.times.kinematics.as_secs_f64() * 1e3,
                plan.times.planning.as_secs_f64() * 1e3,
                plan.times.closure.as_secs_f64() * 1e3
            );
        }
        s
    }
}

/// The fingertip spheres fitted to their tip links' collision shapes (none: no line).
fn fitted_tips_line(model: &HandModel) -> String {
    let per: Vec<String> = model
        .hand
        .fingers
        .iter()
        .filter_map(|f| {
            let t = f.tip_fit.as_ref()?;
            Some(format!(
                "{} radius {:.4} at [{:.4}, {:.4}, {:.4}], within {:.4} of its shapes",
                f.name, t.radius, t.centre[0], t.centre[1], t.centre[2], t.deviation
            ))
        })
        .collect();
    if per.is_empty() {
        return String::new();
    }
    format!(
        "fingertips fitted to the tip links' collision shapes (contact point in the link's frame): {}\n",
        per.join("; ")
    )
}

/// Per finger over the trajectory: the least distance to a joint limit and the least
/// manipulability ([`HandModel::posture`]).
fn posture_line(model: &HandModel, traj: &Trajectory) -> String {
    let per: Vec<String> = (0..model.hand.fingers.len())
        .map(|i| {
            let (limit, manip) = traj
                .samples
                .iter()
                .map(|x| model.posture(i, &x.joints[i]))
                .fold((f64::INFINITY, f64::INFINITY), |(a, b), (c, d)| {
                    (a.min(c), b.min(d))
                });
            let limit = if limit.is_finite() {
                format!("{limit:.3}")
            } else {
                "no limits".into()
            };
            format!("{} {limit} / {manip:.2e}", model.hand.fingers[i].name)
        })
        .collect();
    format!(
        "posture: least distance to a joint limit / least manipulability sqrt(det(J J^T)) along the trajectory: {}\n",
        per.join(", ")
    )
}
