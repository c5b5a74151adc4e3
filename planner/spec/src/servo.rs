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
/// per rad/s). Defaults: [`JointDynamics::ARMATURE`] and [`JointDynamics::DAMPING`],
/// placeholders of a generic geared finger. A real hand's are its maker's — give them here (a
/// URDF's `<dynamics>` is not read): a soft servo follows its targets only as fast as they
/// allow (BENCHMARKS.md, the Allegro on joint servos).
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

    /// The spec's `[servo] armature` and `damping` (defaults where `None`), or why one is
    /// refused: each must be 0 or lie in [`SERVO_RANGE`].
    pub fn new(armature: Option<f64>, damping: Option<f64>) -> Result<Self, (String, String)> {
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
            armature: check("armature", armature.unwrap_or(Self::ARMATURE))?,
            damping: check("damping", damping.unwrap_or(Self::DAMPING))?,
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
