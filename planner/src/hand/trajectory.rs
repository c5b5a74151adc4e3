//! The joint trajectory of a hand plan: every finger's joint angles, fingertip and commanded
//! squeeze, sampled in time at a chosen rate, with the time law of the spec's `[motion]`.
//!
//! **Time law.** Segment `k` of the plan (frames `k → k+1`) is a rest-to-rest move of its
//! largest joint change at the joint speed and acceleration limits ([`super::Motion::move_time`],
//! a trapezoidal profile `s(t)` along the segment), preceded, for a lift, by a dwell in which the
//! squeeze is handed from the four-finger to the three-finger grasp (the finger is unloaded
//! before it leaves), and followed, for a placement, by a dwell in which the placed finger is
//! loaded again. Samples are taken at `rate` per second in each phase (at least one, the phase's
//! end among them), so every segment end is a sample.
//!
//! **Along a segment** the plan's inputs are constant: the state at fraction `s` is the flow of
//! the segment's fields for `s · duration` from its start (the Cayley chart re-centred there:
//! the rotation fields are `Ṙ = R ω̂` whatever the chart's centre, so this is exact), the joints come from inverse
//! kinematics warm-started at the previous sample (a continuous branch, within the spec's
//! joint limits) and every link is checked against the object ([`super::clearance`]; once all
//! samples are taken, in chunks of samples on every core (`trajectory/clearances.rs`), with the same least clearances, bit
//! for bit, and the same first collision as sample after sample); a sample with a link inside
//! it refuses the trajectory. A fingertip fixed to its distal link (a
//! `chain` or `urdf` finger) turns with the link, so its contact rolls further over the object
//! than the plan's translating fingertip's; each sample adds that roll to the plan's contact
//! coordinates ([`super::link_roll`]), and the sample's contacts, fingertips, joints and forces
//! are the rolled ones.
//!
//! **Squeeze.** Per finger in contact, the force it presses on the object (world frame). Without
//! a load: the certifying internal force of the grasp ([`HandModel::squeeze`], normal components
//! summing to one) times the spec's `squeeze` (`[contact]`, the total normal force),
//! interpolated linearly between the segment's end frames. With the object's `load` or weight
//! (`[object]`; plus the inertia of the time law), at every sample the loaded grasp of largest
//! friction margin that carries squeeze and load together ([`crate::grasp::loaded_squeeze`]),
//! blended between the fingers pressing at the segment's two ends so a lifting finger is
//! unloaded continuously (`hand/load.rs`); and the commanded tip target a position- or
//! impedance-controlled fingertip of stiffness `k` (`[contact] stiffness`) needs to press so:
//! the contact point moved into the object by `f / k`.

use super::hand_plan::{Frame, HandPlan};
use super::load::{acceleration, load_error, pressing, Blend, CarriedMemo};
use super::model::{HandError, HandModel};
use super::plan_rotation::HandSystems;
use super::Hand;
use crate::rotation::{apply, Rotation};
use crate::stratified::{simulate_strata, Role, StratSegment};
use nalgebra::Vector3;

mod clearances;
use clearances::{clearances, Partial};

/// One sample of a hand trajectory (world frame).
#[derive(Clone, Debug)]
pub struct Sample {
    /// Time (s) of the time law.
    pub time: f64,
    /// The plan's input time.
    pub t: f64,
    /// The segment being executed (`None` for the start).
    pub segment: Option<usize>,
    /// Object orientation.
    pub rotation: Rotation,
    /// Object position.
    pub position: [f64; 3],
    /// Every fingertip ([`HandModel::tip_object`] in the world: the contact point lifted by
    /// `h` along the normal, and by the fingertip radius).
    pub tips: Vec<[f64; 3]>,
    /// Every finger's `(u, v, h)` in the object's tubular chart.
    pub fingers: Vec<[f64; 3]>,
    /// The outward surface normal under every fingertip.
    pub normals: Vec<[f64; 3]>,
    /// Which fingers touch the object.
    pub contact: Vec<bool>,
    /// The force every finger presses on the object (zero while lifted).
    pub forces: Vec<[f64; 3]>,
    /// The commanded tip target of every finger: `tip + force / stiffness`.
    pub targets: Vec<[f64; 3]>,
    /// Every finger's joint angles.
    pub joints: Vec<Vec<f64>>,
    /// Every fingertip's orientation (world frame; the identity at the start): a touching
    /// fingertip spins with the object about the contact normal, at `(ω · n) n`, so a soft
    /// contact transmits torsion without slipping (see [`spin`]); otherwise it only translates.
    pub spins: Vec<Rotation>,
}

/// A sampled hand trajectory (see the module docs).
#[derive(Clone, Debug)]
pub struct Trajectory {
    /// Samples per second.
    pub rate: f64,
    /// The samples, in time order.
    pub samples: Vec<Sample>,
    /// Per finger, the least clearance of its links from the object over the samples.
    pub clearance: Vec<f64>,
    /// The least signed distance between two fingers' solids, or a finger's and the palm's,
    /// over the samples ([`HandModel::hand_distance`]).
    pub finger_distance: f64,
    /// The palm's least clearance from the object over the samples (infinite without a palm
    /// shape).
    pub palm_clearance: f64,
    /// The largest share of its friction cone a commanded force uses, `‖f_t‖ / (μ f_n)`, over
    /// the samples and the fingers pressing (above 1: some commanded force leaves its cone —
    /// raise the squeeze against the load). A finger unloaded to nothing before a lift uses none.
    pub cone_use: f64,
}

/// The chart state of a frame, with the Cayley chart centred at its own orientation (`q = 0`).
fn frame_state(f: &Frame) -> Vec<f64> {
    let mut x = vec![0.0; 6 + 3 * f.fingers.len()];
    x[..3].copy_from_slice(&f.p);
    for (i, u) in f.fingers.iter().enumerate() {
        let s = Hand::finger_state(i);
        x[s..s + 3].copy_from_slice(u);
    }
    x
}

/// Force per finger of a frame's squeeze (object frame, zero while lifted).
fn frame_forces(f: &Frame, nf: usize) -> Vec<[f64; 3]> {
    (0..nf)
        .map(|i| {
            f.forces
                .get(i)
                .copied()
                .flatten()
                .map_or([0.0; 3], |c| c.force)
        })
        .collect()
}

/// The fraction of a rest-to-rest move done at time `t` of `total` (trapezoidal speed
/// profile at speed `v` and acceleration `a` over the distance `d`; linear when `d = 0`).
pub fn profile(t: f64, total: f64, d: f64, v: f64, a: f64) -> f64 {
    if total <= 0.0 {
        return 1.0;
    }
    if d <= 0.0 {
        return (t / total).clamp(0.0, 1.0);
    }
    let t = t.clamp(0.0, total);
    let ta = if d >= v * v / a { v / a } else { 0.5 * total };
    let vmax = a * ta;
    let s = if t < ta {
        0.5 * a * t * t
    } else if t <= total - ta {
        0.5 * a * ta * ta + vmax * (t - ta)
    } else {
        d - 0.5 * a * (total - t) * (total - t)
    };
    (s / d).clamp(0.0, 1.0)
}

struct Sampler<'a> {
    model: &'a HandModel,
    /// `μ / s` of the plan.
    planning_mu: f64,
    joints: Vec<Vec<f64>>,
    out: Trajectory,
    /// The largest factor on the squeeze a sample needs to carry the load within the friction
    /// margin ([`crate::grasp::least_squeeze`]; `∞`: none does), with the finger and the
    /// segment.
    need: (f64, usize, Option<usize>),
    /// The contacts' offsets of fingertips fixed to their links ([`super::link_roll`]).
    roll: super::link_roll::LinkRoll,
    /// How many fingers of the sample being pushed have their joints, and its pose and
    /// segment (for the clearance checks owed when a later finger's inverse kinematics fails).
    solved: usize,
    at: (Rotation, [f64; 3], Option<usize>),
    /// The loaded grasps computed so far ([`CarriedMemo`]).
    carried: CarriedMemo,
}

impl Sampler<'_> {
    /// Record the state `y` (chart at `r0`) at `time`, with the squeeze `blend`.
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        time: f64,
        t: f64,
        segment: Option<usize>,
        y: &[f64],
        r0: &Rotation,
        blend: &Blend<'_>,
    ) -> Result<(), HandError> {
        let model: &HandModel = self.model;
        let nf = model.hand.fingers.len();
        // the plan's contacts moved as fingertips fixed to their links roll
        let mut rolled = y.to_vec();
        self.roll.adjust(model, &mut rolled);
        let y = &rolled[..];
        let r = HandModel::orientation(y, r0);
        let p = [y[0], y[1], y[2]];
        self.solved = 0;
        let contact = model.in_contact(y);
        let tips: Vec<[f64; 3]> = (0..nf).map(|i| model.tip_world(y, r0, i)).collect();
        // the outward normal under every finger, world frame
        let normals: Vec<[f64; 3]> = (0..nf)
            .map(|i| {
                let s = Hand::finger_state(i);
                apply(&r, model.surface(y[s], y[s + 1]).1)
            })
            .collect();
        // the load in the object frame (Rᵀ load), carried with the squeeze
        let load = apply(&r.transpose(), self.load_at(time, p));
        let press = pressing(
            model,
            y,
            &contact,
            blend,
            load,
            self.planning_mu,
            &mut self.carried,
        )?;
        if press.need > self.need.0 {
            self.need = (press.need, press.finger, segment);
        }
        let mut forces = Vec::with_capacity(nf);
        let mut targets = Vec::with_capacity(nf);
        self.at = (r, p, segment);
        let what = sample_what(segment);
        for (i, fi) in press.forces.iter().enumerate() {
            let (tip, n) = (tips[i], normals[i]);
            let fw = apply(&r, *fi);
            // the joints from the last ones (the clearances are checked after, in parallel:
            // `clearances`)
            self.joints[i] = model.inverse(i, tip, Some(&self.joints[i]), &what)?;
            self.solved = i + 1;
            targets.push((Vector3::from(tip) + Vector3::from(fw) / model.hand.stiffness).into());
            if contact[i] {
                self.note_cone_use(fw, n);
            }
            forces.push(fw);
        }
        self.roll
            .advance(model, &self.joints, y, &r, &normals, &contact);
        self.out.samples.push(Sample {
            time,
            t,
            segment,
            rotation: r,
            position: p,
            tips,
            normals,
            contact,
            forces,
            targets,
            joints: self.joints.clone(),
            spins: Vec::new(),
            fingers: (0..nf)
                .map(|i| {
                    let s = Hand::finger_state(i);
                    [y[s], y[s + 1], y[s + 2]]
                })
                .collect(),
        });
        Ok(())
    }

    /// Sample segment `k` of `plan` from `time` (the time law's dwell before a lift, the move,
    /// the dwell after a placement); returns the time at its end.
    fn sample_segment(
        &mut self,
        sys: HandSystems<'_>,
        plan: &HandPlan,
        k: usize,
        mut time: f64,
    ) -> Result<f64, HandError> {
        let (motion, rate) = (self.model.hand.motion, self.out.rate);
        let nf = self.model.hand.fingers.len();
        let seg = &plan.segments[k];
        let (a, b) = (&plan.frames[k], &plan.frames[k + 1]);
        let (x0, r0) = (frame_state(a), a.r);
        let (fa, fb) = (frame_forces(a, nf), frame_forces(b, nf));
        let mix = |w: f64| Blend {
            from: &fa,
            to: &fb,
            w,
        };
        let delta = joint_delta(a, b);
        let total = motion.move_time(delta);
        let steps = |d: f64| ((d * rate).ceil() as usize).max(1);
        let (dwell_before, dwell_after) = match seg.role {
            Role::Lift => (motion.dwell, 0.0),
            Role::Place => (0.0, motion.dwell),
            Role::Flow => (0.0, 0.0),
        };
        // unload the finger about to lift: the squeeze goes over to the three-finger grasp
        if dwell_before > 0.0 {
            let n = steps(dwell_before);
            for j in 1..=n {
                let w = j as f64 / n as f64;
                self.push(time + w * dwell_before, a.t, Some(k), &x0, &r0, &mix(w))?;
            }
            time += dwell_before;
        }
        let n = steps(total);
        for j in 1..=n {
            let tj = total * j as f64 / n as f64;
            let frac = profile(
                tj,
                total,
                delta,
                motion.joint_speed,
                motion.joint_acceleration,
            );
            let y = self.flow_part(sys, seg, frac, &x0, k)?;
            let w = match seg.role {
                Role::Flow => frac,
                Role::Lift => 1.0,
                Role::Place => 0.0,
            };
            self.push(
                time + tj,
                a.t + seg.duration * frac,
                Some(k),
                &y,
                &r0,
                &mix(w),
            )?;
        }
        time += total;
        // load the placed finger again
        if dwell_after > 0.0 {
            let y = frame_state(b);
            let n = steps(dwell_after);
            for j in 1..=n {
                let w = j as f64 / n as f64;
                self.push(time + w * dwell_after, b.t, Some(k), &y, &b.r, &mix(w))?;
            }
            time += dwell_after;
        }
        Ok(time)
    }

    /// The state after the fraction `frac` of segment `seg` (number `k`) from `x0`.
    fn flow_part(
        &self,
        sys: HandSystems<'_>,
        seg: &StratSegment,
        frac: f64,
        x0: &[f64],
        k: usize,
    ) -> Result<Vec<f64>, HandError> {
        let part = StratSegment {
            duration: seg.duration * frac,
            ..seg.clone()
        };
        let (y, _) = simulate_strata(
            sys.strata,
            sys.layout,
            self.model.surface.params(),
            x0,
            std::slice::from_ref(&part),
            None,
            0,
        )
        .map_err(|e| HandError::Trajectory(format!("segment {}: {e}", k + 1)))?;
        Ok(y)
    }

    /// The load on the object at `time` with its centre at `p`: `[object] load` plus, with a
    /// mass, `m (g − a)` ([`strata_spec::Weight::load_at`]), `a` the backward second
    /// difference of the centre over this and the last two samples (zero before there are
    /// two).
    fn load_at(&self, time: f64, p: [f64; 3]) -> [f64; 3] {
        let hand = &self.model.hand;
        let Some(w) = hand.weight else {
            return hand.load;
        };
        let n = self.out.samples.len();
        let a = match (n.checked_sub(2), n.checked_sub(1)) {
            (Some(i), Some(j)) => {
                let (s0, s1) = (&self.out.samples[i], &self.out.samples[j]);
                acceleration([s0.time, s1.time, time], [s0.position, s1.position, p])
            }
            _ => [0.0; 3],
        };
        let wl = w.load_at(a);
        (Vector3::from(hand.load) + Vector3::from(wl)).into()
    }

    /// Record how much of its friction cone a held finger's force `fw` uses (normal `n`).
    fn note_cone_use(&mut self, fw: [f64; 3], n: [f64; 3]) {
        let hand = &self.model.hand;
        let fn_ = -crate::rotation::dot(fw, n);
        let ft = (Vector3::from(fw) + Vector3::from(n) * fn_).norm();
        if fn_ > 1e-9 * hand.squeeze || ft > 1e-9 * hand.squeeze {
            let used = ft / (hand.mu * fn_.max(0.0));
            self.out.cone_use = self.out.cone_use.max(used);
        }
    }
}

/// What a sample's errors say where it is.
fn sample_what(segment: Option<usize>) -> String {
    match segment {
        Some(k) => format!("its fingertip during segment {}", k + 1),
        None => "its fingertip at the start".into(),
    }
}

/// The highest sample rate (per second): a servo loop's rate, not more.
pub const MAX_RATE: f64 = strata_spec::MAX_RATE;

/// The most samples of a joint trajectory (each is a simulation and an inverse kinematics
/// solve: about a minute of work, some hundreds of MB of output).
pub const MAX_SAMPLES: usize = 1_000_000;

/// The largest joint change between two frames (what the time law moves by).
fn joint_delta(a: &super::Frame, b: &super::Frame) -> f64 {
    a.joints
        .iter()
        .flatten()
        .zip(b.joints.iter().flatten())
        .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()))
}

/// How many samples [`trajectory`] takes for `plan` at `rate`, counted before any sampling
/// work from the time law alone (dwells and move times).
fn sample_count(plan: &HandPlan, motion: &super::Motion, rate: f64) -> f64 {
    let steps = |d: f64| (d * rate).ceil().max(1.0);
    let mut n = 1.0;
    for (k, seg) in plan.segments.iter().enumerate() {
        let (a, b) = (&plan.frames[k], &plan.frames[k + 1]);
        let delta = joint_delta(a, b);
        n += steps(motion.move_time(delta));
        if seg.role != Role::Flow && motion.dwell > 0.0 {
            n += steps(motion.dwell);
        }
    }
    n
}

/// Refuse a sample rate outside `(0, MAX_RATE]` (before any planning work).
pub fn check_rate(rate: f64) -> Result<(), HandError> {
    if rate > 0.0 && rate <= MAX_RATE {
        return Ok(());
    }
    Err(HandError::Trajectory(format!(
        "the sample rate (--rate) must be in (0, {MAX_RATE}] per second, got {rate:e}"
    )))
}

/// Sample a traced hand plan at `rate` per second (see the module docs). The rate must be
/// positive and at most [`MAX_RATE`], and the samples (counted first) at most [`MAX_SAMPLES`].
pub fn trajectory(
    model: &HandModel,
    sys: HandSystems<'_>,
    plan: &HandPlan,
    rate: f64,
) -> Result<Trajectory, HandError> {
    if !plan.traced {
        return Err(HandError::Trajectory(
            "the plan was made without tracing (HandPlanner::plan_with(.., true, ..) traces)"
                .into(),
        ));
    }
    check_rate(rate)?;
    let motion = model.hand.motion;
    let count = sample_count(plan, &motion, rate);
    if count > MAX_SAMPLES as f64 {
        return Err(HandError::Trajectory(format!(
            "{count:.3e} samples at {rate}/s (joint speed {}, dwell {} s) is over the limit of {MAX_SAMPLES}: lower --rate, shorten [motion] dwell or raise joint_speed",
            motion.joint_speed, motion.dwell
        )));
    }
    let nf = model.hand.fingers.len();
    let mut s = Sampler {
        model,
        planning_mu: plan.settings.planning_mu(),
        joints: plan.frames[0].joints.clone(),
        out: Trajectory {
            rate,
            samples: Vec::new(),
            clearance: vec![f64::INFINITY; nf],
            finger_distance: f64::INFINITY,
            palm_clearance: f64::INFINITY,
            cone_use: 0.0,
        },
        need: (1.0, 0, None),
        roll: super::link_roll::LinkRoll::new(nf),
        solved: 0,
        at: (Rotation::identity(), [0.0; 3], None),
        carried: CarriedMemo::default(),
    };
    let f0 = &plan.frames[0];
    let forces0 = frame_forces(f0, nf);
    let blend0 = Blend {
        from: &forces0,
        to: &forces0,
        w: 0.0,
    };
    let sampled = s
        .push(0.0, 0.0, None, &frame_state(f0), &f0.r, &blend0)
        .and_then(|()| {
            let mut time = 0.0;
            for k in 0..plan.segments.len() {
                time = s.sample_segment(sys, plan, k, time)?;
            }
            Ok(())
        });
    // the clearances of every sample taken; where sampling stopped, first those of the
    // fingers it had solved there — an earlier collision is reported before the failure
    if let Err(e) = sampled {
        let partial = Partial {
            joints: &s.joints[..s.solved],
            rotation: s.at.0,
            position: s.at.1,
            segment: s.at.2,
        };
        clearances(model, &mut s.out, Some(partial), &plan.link_allowance)?;
        return Err(e);
    }
    clearances(model, &mut s.out, None, &plan.link_allowance)?;
    let (need, finger, segment) = s.need;
    if need > 1.0 + 1e-9 {
        return Err(load_error(model, need, finger, segment));
    }
    let mut out = s.out;
    spin(&mut out.samples);
    check_torques(model, &out)?;
    Ok(out)
}

/// Refuse a trajectory whose feed-forward torques pass the spec's servo torque limit, naming
/// the finger, the joint, the time and the torque.
pub fn check_torques(model: &HandModel, traj: &Trajectory) -> Result<(), HandError> {
    let Some(limit) = model.hand.servo.and_then(|s| s.torque_limit) else {
        return Ok(());
    };
    for x in &traj.samples {
        for (i, f) in model.hand.fingers.iter().enumerate() {
            let taus = model.joint_torques(i, &x.joints[i], x.forces[i], x.normals[i]);
            if let Some((j, t)) = taus.iter().enumerate().find(|(_, t)| t.abs() > limit) {
                return Err(HandError::TorqueLimit {
                    finger: f.name.clone(),
                    joint: model.hand.kinematics[f.kinematics].joints[j].clone(),
                    time: x.time,
                    torque: *t,
                    limit,
                });
            }
        }
    }
    Ok(())
}

/// Integrate every fingertip's spin (see [`Sample::spins`]): between consecutive samples the
/// object turns by the rotation vector `θ` of `R_{k+1} R_kᵀ` (world frame), and a fingertip in
/// contact at both turns by `(θ · n) n` about its contact normal. Spinning about the normal
/// through the contact leaves the material velocity at the contact unchanged, so the rolling
/// of [`super::hand_system`] still holds.
pub fn spin(samples: &mut [Sample]) {
    use nalgebra::{Rotation3, Vector3};
    let nf = samples.first().map_or(0, |s| s.tips.len());
    let mut tips = vec![Rotation3::<f64>::identity(); nf];
    for k in 0..samples.len() {
        if k > 0 {
            let step = samples[k].rotation * samples[k - 1].rotation.inverse();
            // through the quaternion: robust where the step is (nearly) the identity
            let theta = nalgebra::UnitQuaternion::from_rotation_matrix(&step).scaled_axis();
            for (i, tip) in tips.iter_mut().enumerate() {
                if samples[k].contact[i] && samples[k - 1].contact[i] {
                    let n = Vector3::from(samples[k].normals[i]);
                    *tip = Rotation3::new(n * theta.dot(&n)) * *tip;
                }
            }
        }
        samples[k].spins = tips.clone();
    }
}
