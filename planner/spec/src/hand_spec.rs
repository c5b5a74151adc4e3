//! Hand specs: an object given as a parametric surface `c(u, v)`, fingers given as kinematic
//! chains, a contact model and friction — and the stratified system they define (seed §5).
//!
//! **Coordinates.** The configuration is the object pose and every fingertip. The object is at
//! position `p` with orientation `R = R_0 cay(q)` (Cayley / Gibbs chart `q` around a base
//! orientation `R_0` that the planner re-centres between subsegments). Fingertip `i` is
//! written in the object's tubular chart, `c(u_i, v_i) + h_i n(u_i, v_i)` in the object frame
//! (`n` the outward unit normal), so the contact constraint is `Φ_i = h_i`, and "no sliding"
//! means `(u_i, v_i)` stay fixed while finger `i` is in contact. States:
//! `px py pz q1 q2 q3`, then `u_i v_i h_i` for every finger.
//!
//! **Strata.** The bottom stratum (all fingers in contact) carries the six object motions —
//! spatial translations `∂p` and rotations about the object's centre at the body angular
//! velocities `ω = e_1, e_2, e_3`, `q̇ = ½(ω + q × ω + (q·ω) q)` (`Ṙ = R ω̂`) — with every contact held (grasp
//! constraint, seed eq. 16: fingertip velocity = velocity of the object point it touches). Each
//! stratum with one finger out of contact adds that finger's free fingertip motion in the
//! tubular chart: `lift_i = ∂h_i` (the lift) and `slide_u_i = ∂u_i`, `slide_v_i = ∂v_i`. These
//! commute with the lift, so they decouple (seed eq. 11) — the seed's own simplification of
//! taking fingertip velocities as inputs, away from finger singularities. Joint angles follow
//! by inverse kinematics (`planner::hand::HandModel`), which also checks reachability.
//!
//! **Spec fields** (TOML; expressions in the syntax of `DESIGN.md` §4):
//!
//! | key | meaning |
//! |---|---|
//! | `name`, `parameters` | hand name; named constants usable in every expression |
//! | `[object] surface` | `c(u, v)`: three expressions over `u`, `v` and the parameters (object frame) |
//! | `[object] u` | `[low, high]`: the open range of `u` inside which the chart is regular (default ±1.5) |
//! | `[object] load` | optional constant external force on the object, world frame: the commanded finger forces balance it on top of the squeeze (default none) |
//! | `[object] mass`, `gravity` | optional, the object's weight ([`Weight`]): `mass` (> 0) and `gravity` (the acceleration in the hand's frame, default `[0, 0, -9.80665]`: palm up); the fingers carry `load + m (g − a)` at every sample, `a` the object's acceleration under the time law; the MuJoCo export gives the object this mass and gravity |
//! | `[object] max_curvature` | optional, the largest curvature (1 / length) a contact may sit at: an object with edges (a cube) is written as its smoothed surface (e.g. a radial superellipsoid `a d / (Σ d_i^10)^(1/10)`), and the plan is refused where a finger would touch a rounded edge (`examples/specs/cube_hand.toml`) |
//! | `[[kinematics]]` | `name`, `joints` (at least three for a fingertip to reach points in space), `tip` (fingertip in the base frame), optional `links` (intermediate points, drawn and checked against the object), optional `limits` (`[low, high]` per joint, radians or lengths: every planned configuration keeps them). Or as joints, URDF-style ([`crate::chain`]): `chain = [{ type = "revolute" \| "continuous" \| "prismatic" \| "fixed", origin = [x, y, z] (numbers or parameters), rpy = [r, p, y], axis = [x, y, z] }, …]` with `joints` naming those that move and `tip` the fingertip in the last link's frame; or `urdf = { file, base, tip }`: the chain between two links of a URDF file (relative to the spec), its joint names and limits with it |
//! | `[hand]` | optional, a whole hand from one URDF: `urdf` (file, relative to the spec), `palm` (the link every finger hangs from), `pose = { xyz, rpy }` (the palm link's frame relative to the object at rest); its fingers give `tip_link` instead of `kinematics` and `base` |
//! | `[[finger]]` | `name`, `kinematics`, `base` (world position), `yaw` (base rotation about z, radians) or `rpy` (roll, pitch, yaw: `R_z R_y R_x`); with `[hand]` (see `whole_hand`): `tip_link` (the finger's last link; its collision sphere gives the contact point and the fingertip radius) and optional `contact` (the contact point in that link); optional `radius` (this fingertip's radius, over the tip link's sphere and `[contact] radius`); `ray` (world direction from the object centre on which its nominal contact lies), optional `guess` (joint angles, radians, where inverse kinematics starts first). Of the branches (e.g. elbow up or down) the planner takes the one whose links clear the object most at the start and follows it continuously; a link inside the object anywhere refuses the plan; joint `limits` pin a branch |
//! | `[contact]` | `model = "point"` (point contact with friction) or `"soft"` with `torsion = γ` (a length); `mu` (> 0); `safety` (friction safety factor s ≥ 1, default 1.1: every grasp the plan visits holds with μ/s); `lift` (height ε of a finger lift, a length); `radius` (fingertip sphere radius of the fingers that give none, default 0: point fingers; a sphere rolls on the object as it turns); `squeeze` (total normal force the fingers press with, default 1) and `stiffness` (of a fingertip's position or impedance control, force per length, default 1000: the commanded tip penetration is force / stiffness) |
//! | `[task]` | optional: rotate by `angle` (radians) about `axis` in `subsegments` pieces (1 to 10 000) |
//! | `[motion]` | optional time law of the joint trajectory: `joint_speed` (rad/s, default 1), `joint_acceleration` (rad/s², default 4), `dwell` at every make and break of contact (s, default 0.1), `rate` of the sampled trajectory when the caller names none (per s, default 50) |
//! | `[servo]` | optional, the joints' position servos ([`Servo`]): `kp` (torque per radian), `kd` (default 0), `torque_limit` (default none), and the joints' own dynamics in the MuJoCo model, `armature` (rotor inertia, default 0.05) and `damping` (default 0.05) ([`crate::JointDynamics`]); `joints.csv` then carries each joint's servo target `q + τ / kp`, and the MuJoCo export drives fingers given as joints by a position servo per joint |
//!
//! Lengths are in the units of the surface expression. Each expression is at most
//! [`lie_core::parse::MAX_EXPR_LEN`] bytes and [`lie_core::parse::MAX_DEPTH`] levels deep.
//!
//! Every error names the file and the entry (`finger \`f2\``, `object surface, component 3`, …).
//!
//! ```toml
//! name = "egg_hand"
//! parameters = { l = 1.2 }
//! [object]
//! surface = ["(1 + u / PI) * cos(u) * cos(v)", "(1 + u / PI) * cos(u) * sin(v)", "1.5 * sin(u)"]
//! [[kinematics]]
//! name = "seed3"
//! joints = ["t1", "t2", "t3"]
//! tip = ["l * cos(t1) * (sin(t2) + sin(t2 - t3))", "l * sin(t1) * (sin(t2) + sin(t2 - t3))", "l * (cos(t2) + cos(t2 - t3))"]
//! links = [["l * cos(t1) * sin(t2)", "l * sin(t1) * sin(t2)", "l * cos(t2)"]]
//! [[finger]]
//! name = "f1"
//! kinematics = "seed3"
//! base = [1.8, 1.8, -1.0]
//! ray = [1.0, 1.0, 0.0]
//! [contact]
//! model = "point"
//! mu = 0.5
//! ```

pub use crate::contact_model::ContactModel;
use crate::motion::Motion;
use crate::servo::Servo;
use crate::task::Task;
use lie_core::expr::{Id, Pool};
use lie_core::parse::parse_expr;
use lie_core::system::SpecError;
use serde::Deserialize;
use std::collections::BTreeMap;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHand {
    name: String,
    #[serde(default)]
    parameters: BTreeMap<String, f64>,
    object: RawObject,
    #[serde(default)]
    hand: Option<whole_hand::RawWholeHand>,
    #[serde(default)]
    kinematics: Vec<RawKinematics>,
    finger: Vec<RawFinger>,
    contact: contact::RawContact,
    #[serde(default)]
    task: Option<RawTask>,
    #[serde(default)]
    motion: Option<crate::motion::RawMotion>,
    #[serde(default)]
    servo: Option<RawServo>,
}

/// `[servo]`: every joint's position servo.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawServo {
    kp: f64,
    #[serde(default)]
    kd: Option<f64>,
    #[serde(default)]
    torque_limit: Option<f64>,
    #[serde(default)]
    armature: Option<f64>,
    #[serde(default)]
    damping: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObject {
    surface: Vec<String>,
    #[serde(default = "default_u")]
    u: [f64; 2],
    #[serde(default)]
    load: Option<[f64; 3]>,
    #[serde(default)]
    mass: Option<f64>,
    #[serde(default)]
    gravity: Option<[f64; 3]>,
    #[serde(default)]
    max_curvature: Option<f64>,
}

fn default_u() -> [f64; 2] {
    [-1.5, 1.5]
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawKinematics {
    name: String,
    #[serde(default)]
    joints: Vec<String>,
    #[serde(default)]
    tip: Option<Vec<String>>,
    #[serde(default)]
    links: Vec<Vec<String>>,
    #[serde(default)]
    limits: Option<Vec<[f64; 2]>>,
    #[serde(default)]
    chain: Option<Vec<chain_spec::RawJoint>>,
    #[serde(default)]
    urdf: Option<chain_spec::RawUrdf>,
}

mod chain_spec;
mod weight;
pub use weight::{Weight, STANDARD_GRAVITY};
mod checks;
mod contact;
mod fingers;
mod whole_hand;
pub use contact::{DEFAULT_SAFETY, FORCE_RANGE, MAX_SAFETY, MU_RANGE};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFinger {
    name: String,
    #[serde(default)]
    kinematics: Option<String>,
    #[serde(default)]
    base: Option<[f64; 3]>,
    #[serde(default)]
    yaw: Option<f64>,
    #[serde(default)]
    rpy: Option<[f64; 3]>,
    /// With `[hand] urdf`: the finger's tip link, and the contact point in it.
    #[serde(default)]
    tip_link: Option<String>,
    #[serde(default)]
    contact: Option<[f64; 3]>,
    /// The fingertip radius (default: the tip link's sphere, else `[contact] radius`).
    #[serde(default)]
    radius: Option<f64>,
    ray: [f64; 3],
    #[serde(default)]
    guess: Option<Vec<f64>>,
    /// The fingertip sphere fitted to the tip link (set while the hand is expanded).
    #[serde(skip)]
    tip_fit: Option<crate::tip_sphere::TipFit>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTask {
    axis: [f64; 3],
    angle: f64,
    #[serde(default = "default_subsegments")]
    subsegments: usize,
}

fn default_subsegments() -> usize {
    10
}

/// A finger's kinematic chain as the planner sees it: its joints and how many intermediate
/// link points it has (evaluated by a [`crate::HandGeometry`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Kinematics {
    /// Name.
    pub name: String,
    /// Joint names.
    pub joints: Vec<String>,
    /// Number of intermediate link points, base to tip.
    pub links: usize,
    /// Joint limits `[low, high]` per joint (radians, or lengths for prismatic joints), if
    /// the spec gives them: every planned configuration must keep them.
    pub limits: Option<Vec<[f64; 2]>>,
    /// The chain as joints, when the spec gives it so (`chain` or `urdf`): origins evaluated
    /// with the spec's parameters, and the fingertip in the last link's frame — what the
    /// MuJoCo export builds the finger from (`planner::hand::mjcf`).
    pub chain: Option<(Vec<crate::chain::Joint>, [f64; 3])>,
    /// The links' collision shapes (a URDF chain's `<collision>` elements; none otherwise):
    /// what the planner checks against the object and the other fingers.
    pub shapes: Vec<crate::collision::LinkShape>,
    /// The links' masses and inertias (a URDF chain's `<inertial>` elements; none otherwise):
    /// what the MuJoCo export gives the finger's bodies.
    pub inertials: Vec<crate::inertial::LinkInertial>,
}

/// A kinematic chain's expressions: fingertip and link points over the joints and the hand's
/// parameters (in the finger's base frame).
#[derive(Clone, Debug)]
pub struct ChainExprs {
    /// Expression pool over the joints (its states) and parameters.
    pub pool: Pool,
    /// Fingertip position.
    pub tip: [Id; 3],
    /// Intermediate link points, base to tip (for drawing and clearance).
    pub links: Vec<[Id; 3]>,
}

impl ChainExprs {
    /// What a [`crate::HandGeometry`] evaluates, in one pool: the points (every link point,
    /// then the tip) and the tip's Jacobian `∂tip/∂θ_j` for `joints` joints (3 × joints,
    /// column-major).
    pub fn points_and_jacobian(&self, joints: usize) -> (Pool, Vec<Id>, Vec<Id>) {
        let mut pool = self.pool.clone();
        let points = self
            .links
            .iter()
            .flatten()
            .chain(self.tip.iter())
            .copied()
            .collect();
        let jacobian = (0..joints as u32)
            .flat_map(|j| self.tip.map(|t| (t, j)))
            .map(|(t, j)| pool.diff(t, j))
            .collect();
        (pool, points, jacobian)
    }
}

/// A finger: a kinematic chain at a base pose, with its nominal contact ray.
#[derive(Clone, Debug, PartialEq)]
pub struct Finger {
    /// Name.
    pub name: String,
    /// Index into [`Hand::kinematics`].
    pub kinematics: usize,
    /// Base position (world: relative to the object at rest).
    pub base: [f64; 3],
    /// Base rotation, roll, pitch, yaw: `R_z(yaw) R_y(pitch) R_x(roll)` (URDF's convention).
    pub rpy: [f64; 3],
    /// Direction (world, from the object centre) on which its nominal contact lies.
    pub ray: [f64; 3],
    /// Initial joint guess for inverse kinematics.
    pub guess: Option<Vec<f64>>,
    /// Fingertip radius `r ≥ 0` ([`Hand::radius`] unless the finger or its tip link gives one).
    pub radius: f64,
    /// Where the fingertip sphere was fitted to the tip link's collision shapes (a URDF tip
    /// link without a sphere, [`crate::tip_sphere`]): the fit, whose centre is the contact
    /// point and whose radius is `radius` unless the finger gives one.
    pub tip_fit: Option<crate::tip_sphere::TipFit>,
}

/// A parsed, checked hand spec: the numeric [`Hand`] and the expressions of its surface and
/// chains.
#[derive(Clone, Debug)]
pub struct HandSpec {
    /// Everything but the expressions.
    pub hand: Hand,
    /// Surface pool over `u, v` and the parameters.
    pub surface_pool: Pool,
    /// `c(u, v)` and its partial derivatives `c_u`, `c_v`.
    pub surface: [[Id; 3]; 3],
    /// The expressions of every chain, in the order of [`Hand::kinematics`].
    pub chains: Vec<ChainExprs>,
}

/// A hand: what planning needs besides the evaluation of its surface and chains (a
/// [`crate::HandGeometry`]) — names, parameters, fingers, contact model, friction, task.
#[derive(Clone, Debug, PartialEq)]
pub struct Hand {
    /// Name.
    pub name: String,
    /// Parameters and values.
    pub params: Vec<(String, f64)>,
    /// The object surface `c(u, v)`: three expressions over `u`, `v` and the parameters.
    pub surface: [String; 3],
    /// Range of `u` (open) inside which the chart is used.
    pub u_range: [f64; 2],
    /// A constant external force on the object (world frame; default zero): the fingers'
    /// commanded forces balance it on top of the squeeze.
    pub load: [f64; 3],
    /// The object's mass and gravity (`[object] mass`, `gravity`), if given: its weight and
    /// inertia are carried on top of `load`.
    pub weight: Option<Weight>,
    /// Kinematic chains.
    pub kinematics: Vec<Kinematics>,
    /// Fingers.
    pub fingers: Vec<Finger>,
    /// Contact model.
    pub model: ContactModel,
    /// Friction coefficient.
    pub mu: f64,
    /// Friction safety factor `s ≥ 1`: every grasp the plan visits keeps `μ* ≤ μ / s`
    /// ([`DEFAULT_SAFETY`] unless the spec sets `safety`).
    pub safety: f64,
    /// Total normal force of the squeeze the fingers press with (force units; default 1).
    pub squeeze: f64,
    /// Stiffness of a fingertip's position or impedance control (force per length; default
    /// 1000): a finger commanded `f / stiffness` into the object presses with `f`.
    pub stiffness: f64,
    /// The default fingertip radius `r ≥ 0` (`[contact] radius`) of the fingers that give none
    /// ([`Finger::radius`]): fingertips are spheres whose centre is `c + r n`, rolling on the
    /// object ([`crate::hand_system`]); 0 is a point finger.
    pub radius: f64,
    /// Lift height.
    pub lift: f64,
    /// The task, if the spec has one.
    pub task: Option<Task>,
    /// The time law of the joint trajectory.
    pub motion: Motion,
    /// The joints' position servos (`[servo]`), when the spec gives them.
    pub servo: Option<Servo>,
    /// The largest curvature (1 / length) a contact may sit at (`[object] max_curvature`): an
    /// object with edges is planned as its smoothed surface, its fingers kept on the faces.
    pub max_curvature: Option<f64>,
    /// The palm's collision shapes in the world frame (relative to the object at rest): a
    /// whole-hand URDF's palm link's (`[hand] palm`), none otherwise.
    pub palm: Vec<crate::collision::Shape>,
}

/// The most fingers a hand spec may have (a human hand has five; see the refusal's message
/// for how the cost grows).
pub const MAX_FINGERS: usize = 8;

fn err(file: &str, loc: impl Into<String>, msg: impl Into<String>) -> SpecError {
    SpecError {
        file: file.into(),
        location: loc.into(),
        message: msg.into(),
    }
}

fn three(
    pool: &mut Pool,
    comps: &[String],
    states: &[String],
    params: &[String],
    file: &str,
    loc: &str,
) -> Result<[Id; 3], SpecError> {
    if comps.len() != 3 {
        return Err(err(
            file,
            loc,
            format!("needs 3 components (x, y, z), got {}", comps.len()),
        ));
    }
    let mut out = Vec::with_capacity(3);
    for (k, c) in comps.iter().enumerate() {
        out.push(parse_expr(pool, c, states, params).map_err(|e| {
            err(
                file,
                format!("{loc}, component {} ({})", k + 1, lie_core::parse::quote(c)),
                e.to_string(),
            )
        })?);
    }
    Ok([out[0], out[1], out[2]])
}

/// A `[[kinematics]]` entry whose `tip` and `links` are expressions over its joints: parsed,
/// with the joint names as the states (so they must be expression names, none a parameter).
fn parsed_chain(
    k: &chain_spec::Resolved,
    pnames: &[String],
    file: &str,
    loc: &str,
) -> Result<ChainExprs, SpecError> {
    if let Some(j) = k.joints.iter().find(|j| pnames.contains(j)) {
        return Err(err(file, loc, format!("joint `{j}` is also a parameter")));
    }
    checks::expression_joint_names(&k.joints, file, loc)?;
    let mut pool = Pool::new();
    let tip = three(
        &mut pool,
        &k.tip,
        &k.joints,
        pnames,
        file,
        &format!("{loc} tip"),
    )?;
    let mut links = Vec::new();
    for (i, l) in k.links.iter().enumerate() {
        let what = format!("{loc} link {}", i + 1);
        links.push(three(&mut pool, l, &k.joints, pnames, file, &what)?);
    }
    Ok(ChainExprs { pool, tip, links })
}

/// The object's chart `c(u, v)` and its derivatives `c_u`, `c_v`, in one pool.
fn object_surface(
    object: &RawObject,
    pnames: &[String],
    file: &str,
) -> Result<(Pool, [[Id; 3]; 3]), SpecError> {
    let uv = vec!["u".to_string(), "v".to_string()];
    if let Some(p) = pnames.iter().find(|p| uv.contains(p)) {
        return Err(err(
            file,
            format!("parameter `{p}`"),
            "`u` and `v` are the surface coordinates",
        ));
    }
    let mut pool = Pool::new();
    let c = three(
        &mut pool,
        &object.surface,
        &uv,
        pnames,
        file,
        "object surface",
    )?;
    let cu = c.map(|id| pool.diff(id, 0));
    let cv = c.map(|id| pool.diff(id, 1));
    checks::u_range(object.u, file)?;
    Ok((pool, [c, cu, cv]))
}

/// Every `[[kinematics]]` entry as the planner's [`Kinematics`] and its expressions.
fn kinematics_of(
    raw: &[RawKinematics],
    params: &[(String, f64)],
    file: &str,
) -> Result<(Vec<Kinematics>, Vec<ChainExprs>), SpecError> {
    checks::unique_kinematics(raw.iter().map(|k| k.name.as_str()), file)?;
    let pnames: Vec<String> = params.iter().map(|p| p.0.clone()).collect();
    let (mut kinematics, mut chains) = (Vec::new(), Vec::new());
    for raw_k in raw {
        let k = chain_spec::resolve(raw_k, file, params)?;
        let loc = format!("kinematics `{}`", raw_k.name);
        if k.joints.is_empty() {
            return Err(err(file, &loc, "needs at least one joint"));
        }
        let exprs = match &k.exprs {
            Some(e) => e.clone(),
            None => parsed_chain(&k, &pnames, file, &loc)?,
        };
        checks::unique_joints(&k.joints, file, &loc)?;
        if let Some(l) = &k.limits {
            checks::limits(l, &k.joints, file, &loc)?;
        }
        kinematics.push(Kinematics {
            name: raw_k.name.clone(),
            joints: k.joints,
            links: exprs.links.len(),
            limits: k.limits,
            chain: k.chain,
            shapes: k.shapes,
            inertials: k.inertials,
        });
        chains.push(exprs);
    }
    Ok((kinematics, chains))
}

impl HandSpec {
    /// Read a hand from TOML text; `file` labels errors: the whole-hand URDF expanded
    /// (`whole_hand.rs`), then the parameters, the surface, the chains, the fingers and the
    /// contact, task and motion tables, each checked where it is read.
    pub fn from_toml(text: &str, file: &str) -> Result<HandSpec, SpecError> {
        let mut raw: RawHand = toml::from_str(text).map_err(|e| {
            let why = lie_core::system::toml_error(text, &e);
            err(file, "", format!("not a valid hand spec: {why}"))
        })?;
        let whole = whole_hand::expand(&mut raw, file)?;
        let params: Vec<(String, f64)> = std::mem::take(&mut raw.parameters).into_iter().collect();
        let pnames: Vec<String> = params.iter().map(|p| p.0.clone()).collect();
        checks::parameters(&params, file)?;
        let (surface_pool, surface) = object_surface(&raw.object, &pnames, file)?;
        let (kinematics, chains) = kinematics_of(&raw.kinematics, &params, file)?;
        let contact::Contact {
            model,
            mu,
            safety,
            squeeze,
            stiffness,
            radius,
            lift,
        } = contact::contact(&raw.contact, file)?;
        let fingers = fingers::fingers_of(&raw.finger, &kinematics, radius, file)?;
        let load = raw.object.load.unwrap_or([0.0; 3]);
        if load.iter().any(|v| !v.is_finite()) {
            return Err(err(file, "object load", "must be three finite numbers"));
        }
        let weight = weight::weight(&raw.object, file)?;
        let max_curvature = raw.object.max_curvature;
        if max_curvature.is_some_and(|k| !(k > 0.0 && k.is_finite())) {
            return Err(err(
                file,
                "object max_curvature",
                "must be a positive number (1 / length)",
            ));
        }
        let task = raw
            .task
            .map(|t| Task::new(t.axis, t.angle, t.subsegments))
            .transpose()
            .map_err(|e| err(file, "task", e.to_string()))?;
        let motion = match &raw.motion {
            Some(m) => Motion::from_raw(m).map_err(|(key, msg)| err(file, key, msg))?,
            None => Motion::default(),
        };
        let servo = raw
            .servo
            .as_ref()
            .map(|s| {
                let dynamics = crate::servo::JointDynamics::new_or(
                    s.armature,
                    s.damping,
                    crate::servo::JointDynamics::of_links(&kinematics),
                )?;
                Servo::new(s.kp, s.kd, s.torque_limit, dynamics)
            })
            .transpose()
            .map_err(|(key, msg)| err(file, key, msg))?;
        let hand = Hand {
            max_curvature,
            palm: whole.palm,
            servo,
            motion,
            name: raw.name,
            params,
            surface: [0, 1, 2].map(|k| raw.object.surface[k].clone()),
            u_range: raw.object.u,
            load,
            weight,
            kinematics,
            fingers,
            model,
            mu,
            safety,
            squeeze,
            stiffness,
            radius,
            lift,
            task,
        };
        Ok(HandSpec {
            hand,
            surface_pool,
            surface,
            chains,
        })
    }

    /// Read a hand from a file.
    pub fn from_file(path: &std::path::Path) -> Result<HandSpec, SpecError> {
        let (text, label) = lie_core::system::read_spec(path)?;
        Self::from_toml(&text, &label)
    }

    /// Whether TOML text is a hand spec (it has an `[object]` table).
    pub fn is_hand_spec(text: &str) -> bool {
        toml::from_str::<toml::Table>(text).is_ok_and(|t| t.contains_key("object"))
    }
}
