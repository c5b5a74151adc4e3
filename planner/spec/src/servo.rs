//! The joint servos a real hand is driven by (`[servo]`): every joint a position servo of
//! stiffness `kp` and damping `kd`, its torque bounded by `torque_limit` — what `joints.csv`'s
//! servo targets are computed for (`q* = q + K⁻¹ Jᵀ f`: the squeeze reaches the object through
//! the servos' own stiffness, anisotropy included).
//!
//! ```
//! let s = strata_spec::Servo::new(2.0, Some(0.05), Some(0.7)).unwrap();
//! assert_eq!(s.target(0.3, 0.1), 0.35); // 0.1 N·m more through kp = 2 N·m/rad
//! assert!(strata_spec::Servo::new(-1.0, None, None).is_err());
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
}

/// Servo gains and torque limits accepted: twelve orders of magnitude either way.
pub const SERVO_RANGE: [f64; 2] = [1e-12, 1e12];

impl Servo {
    /// A servo, or why its numbers are refused (the key and the range).
    pub fn new(
        kp: f64,
        kd: Option<f64>,
        torque_limit: Option<f64>,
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
        })
    }

    /// The position a servo at `q` is sent so that it applies `tau` there: `q + tau / kp`.
    pub fn target(&self, q: f64, tau: f64) -> f64 {
        q + tau / self.kp
    }
}
