//! The joint servos a real hand is driven by (`[servo]`): every joint a position servo of
//! stiffness `kp` and damping `kd`, its torque bounded by `torque_limit` — what `joints.csv`'s
//! servo targets are computed for (`q* = q + K⁻¹ Jᵀ f`: the squeeze reaches the object through
//! the servos' own stiffness, anisotropy included). The joints' own dynamics — the motor's
//! inertia seen at the joint (`armature`) and its viscous friction (`damping`) — are what the
//! MuJoCo model gives every joint: they decide how closely a soft servo follows its targets.
//!
//! ```
//! use strata_spec::{JointDynamics, Servo};
//! let s = Servo::new(2.0, Some(0.05), Some(0.7), JointDynamics::default()).unwrap();
//! assert_eq!(s.target(0.3, 0.1), 0.35); // 0.1 N·m more through kp = 2 N·m/rad
//! assert!(Servo::new(-1.0, None, None, JointDynamics::default()).is_err());
//! let slow = JointDynamics::new(Some(3e-4), Some(0.01)).unwrap();
//! assert_eq!((slow.armature, slow.damping), (3e-4, 0.01));
//! ```

/// A joint position servo (the same for every joint of the hand).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Servo {
    /// Stiffness (torque per radian, or force per length for a prismatic joint).
    pub kp: f64,
    /// Damping (torque per radian per second).
    pub kd: f64,
    /// The largest torque (or force) a joint's servo delivers; `None`: unbounded.
    pub torque_limit: Option<f64>,
    /// The joints' own dynamics (what the MuJoCo model gives each joint).
    pub dynamics: JointDynamics,
}

/// A joint's own dynamics besides its servo: the rotor inertia reflected through the gears
/// (`armature`, kg·m² — or kg for a prismatic joint) and viscous friction (`damping`, torque
/// per rad/s). Defaults: for a hand whose URDF gives its links' masses, the scale of its own
/// fingers ([`JointDynamics::of_links`]); otherwise [`JointDynamics::ARMATURE`] and
/// [`JointDynamics::DAMPING`], placeholders of a generic geared finger. A real hand's are its
/// maker's — give them in `[servo]` (a URDF's `<dynamics>` is not read): a soft servo follows
/// its targets only as fast as they allow (BENCHMARKS.md, the Allegro on joint servos).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointDynamics {
    /// Rotor inertia at the joint.
    pub armature: f64,
    /// Viscous friction at the joint.
    pub damping: f64,
}

impl JointDynamics {
    /// The default armature (kg·m²).
    pub const ARMATURE: f64 = 0.05;
    /// The default damping (N·m·s/rad).
    pub const DAMPING: f64 = 0.05;

    /// The spec's `[servo] armature` and `damping` (the generic defaults where `None`), or
    /// why one is refused: each must be 0 or lie in [`SERVO_RANGE`].
    pub fn new(armature: Option<f64>, damping: Option<f64>) -> Result<Self, (String, String)> {
        Self::new_or(armature, damping, Self::default())
    }

    /// The default of a hand with these chains: where their URDF links carry masses, the
    /// armature is the largest inertia a joint moves — its links' masses at their centres of
    /// mass about the joint's origin, the fingers straight (all joints at zero) — as if each
    /// motor's reflected inertia were that of its load, and the damping that armature per
    /// second (the ratio of the generic [`ARMATURE`](Self::ARMATURE) and
    /// [`DAMPING`](Self::DAMPING)); so a 10 cm, 0.13 kg finger gets about 4·10⁻⁴ kg·m², not
    /// the generic 0.05, which would make its fingertip weigh 20 kg at a servo. Chains without
    /// masses (tip expressions, URDFs without `<inertial>`): the generic defaults.
    ///
    /// ```
    /// use strata_spec::JointDynamics;
    /// assert_eq!(JointDynamics::of_links(&[]), JointDynamics::default());
    /// ```
    pub fn of_links(kinematics: &[crate::Kinematics]) -> Self {
        let largest = kinematics.iter().map(load_inertia).fold(0.0, f64::max);
        if largest > 0.0 && largest.is_finite() {
            JointDynamics {
                armature: largest,
                damping: largest * Self::DAMPING / Self::ARMATURE,
            }
        } else {
            Self::default()
        }
    }

    /// `armature` and `damping` where given, else `fallback`'s, each checked as in
    /// [`new`](Self::new).
    pub fn new_or(
        armature: Option<f64>,
        damping: Option<f64>,
        fallback: JointDynamics,
    ) -> Result<Self, (String, String)> {
        let check = |key: &str, v: f64| {
            if v == 0.0 || (SERVO_RANGE[0]..=SERVO_RANGE[1]).contains(&v) {
                Ok(v)
            } else {
                Err((
                    format!("servo {key}"),
                    format!(
                        "must be 0 or lie in [{:e}, {:e}], got {v}",
                        SERVO_RANGE[0], SERVO_RANGE[1]
                    ),
                ))
            }
        };
        Ok(JointDynamics {
            armature: check("armature", armature.unwrap_or(fallback.armature))?,
            damping: check("damping", damping.unwrap_or(fallback.damping))?,
        })
    }
}

impl Default for JointDynamics {
    fn default() -> Self {
        JointDynamics {
            armature: Self::ARMATURE,
            damping: Self::DAMPING,
        }
    }
}

/// The largest inertia one moving joint of a URDF chain carries, its links' masses taken at
/// their centres of mass about the joint's origin, every joint at zero (0 without masses).
fn load_inertia(k: &crate::Kinematics) -> f64 {
    let Some((joints, _)) = &k.chain else {
        return 0.0;
    };
    // the child frame of every joint at the zero posture: rotation and origin
    let mut frames = Vec::with_capacity(joints.len());
    let (mut r, mut o) = (
        nalgebra::Matrix3::<f64>::identity(),
        nalgebra::Vector3::zeros(),
    );
    for j in joints {
        let xyz = j.origin.clone().map(|s| s.parse::<f64>().unwrap_or(0.0));
        o += r * nalgebra::Vector3::from(xyz);
        r *= nalgebra::Matrix3::from_fn(|a, b| crate::chain::rpy_matrix(j.rpy)[a][b]);
        frames.push((r, o));
    }
    let coms: Vec<(usize, f64, nalgebra::Vector3<f64>)> = k
        .inertials
        .iter()
        .filter_map(|l| {
            let (r, o) = frames.get(l.joint)?;
            Some((
                l.joint,
                l.inertial.mass,
                o + r * nalgebra::Vector3::from(l.inertial.xyz),
            ))
        })
        .collect();
    joints
        .iter()
        .enumerate()
        .filter(|(_, j)| j.kind != crate::chain::JointKind::Fixed)
        .map(|(i, _)| {
            let origin = frames[i].1;
            coms.iter()
                .filter(|(at, _, _)| *at >= i)
                .map(|(_, m, c)| m * (c - origin).norm_squared())
                .sum::<f64>()
        })
        .fold(0.0, f64::max)
}

/// Servo gains and torque limits accepted: twelve orders of magnitude either way.
pub const SERVO_RANGE: [f64; 2] = [1e-12, 1e12];

impl Servo {
    /// A servo, or why its numbers are refused (the key and the range).
    pub fn new(
        kp: f64,
        kd: Option<f64>,
        torque_limit: Option<f64>,
        dynamics: JointDynamics,
    ) -> Result<Servo, (String, String)> {
        let ok = |v: f64| (SERVO_RANGE[0]..=SERVO_RANGE[1]).contains(&v);
        let range = format!("[{:e}, {:e}]", SERVO_RANGE[0], SERVO_RANGE[1]);
        if !ok(kp) {
            return Err(("servo kp".into(), format!("must lie in {range}, got {kp}")));
        }
        let kd = kd.unwrap_or(0.0);
        if kd != 0.0 && !ok(kd) {
            return Err((
                "servo kd".into(),
                format!("must be 0 or lie in {range}, got {kd}"),
            ));
        }
        if let Some(t) = torque_limit.filter(|t| !ok(*t)) {
            return Err((
                "servo torque_limit".into(),
                format!("must lie in {range}, got {t}"),
            ));
        }
        Ok(Servo {
            kp,
            kd,
            torque_limit,
            dynamics,
        })
    }

    /// The position a servo at `q` is sent so that it applies `tau` there: `q + tau / kp`.
    pub fn target(&self, q: f64, tau: f64) -> f64 {
        q + tau / self.kp
    }
}

impl crate::Hand {
    /// The joints' own dynamics the hand is simulated with: its servo's, else the default of
    /// its chains ([`JointDynamics::of_links`]).
    pub fn joint_dynamics(&self) -> JointDynamics {
        self.servo
            .map_or_else(|| JointDynamics::of_links(&self.kinematics), |s| s.dynamics)
    }
}
