//! The time law of a hand's joint trajectory (`[motion]` in the hand spec).

/// How fast the hand's joints may move: the time law of its joint trajectory (`[motion]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// Largest joint speed (rad/s, or length/s for prismatic joints).
    pub joint_speed: f64,
    /// Largest joint acceleration (rad/s², or length/s²).
    pub joint_acceleration: f64,
    /// Rest at every make and break of contact (s).
    pub dwell: f64,
    /// Samples per second of the joint trajectory (`joints.csv`, the MuJoCo targets) where the
    /// caller names none.
    pub rate: f64,
}

/// The default of [`Motion::rate`] (per second).
pub const DEFAULT_RATE: f64 = 50.0;

/// The largest [`Motion::rate`] (per second).
pub const MAX_RATE: f64 = 10_000.0;

impl Default for Motion {
    /// 1 rad/s, 4 rad/s², 0.1 s: a slow, safe first setting for a real hand; 50 samples a
    /// second.
    fn default() -> Motion {
        Motion {
            joint_speed: 1.0,
            joint_acceleration: 4.0,
            dwell: 0.1,
            rate: DEFAULT_RATE,
        }
    }
}

/// The range of `joint_speed` and `joint_acceleration`.
pub const RATE_RANGE: [f64; 2] = [1e-6, 1e6];

/// The longest dwell (s).
pub const MAX_DWELL: f64 = 3600.0;

/// The `[motion]` table of a hand spec, as written.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMotion {
    joint_speed: Option<f64>,
    joint_acceleration: Option<f64>,
    dwell: Option<f64>,
    rate: Option<f64>,
}

impl Motion {
    /// The time law a spec's `[motion]` sets (defaults for what it leaves out), or the key that
    /// is out of range and why.
    pub(crate) fn from_raw(m: &RawMotion) -> Result<Motion, (String, &'static str)> {
        let mut motion = Motion::default();
        for (key, given, slot) in [
            ("joint_speed", m.joint_speed, &mut motion.joint_speed),
            (
                "joint_acceleration",
                m.joint_acceleration,
                &mut motion.joint_acceleration,
            ),
        ] {
            if let Some(v) = given {
                if !(RATE_RANGE[0]..=RATE_RANGE[1]).contains(&v) {
                    return Err((
                        format!("motion {key}"),
                        "must be in [1e-6, 1e6] (per second, or per second squared)",
                    ));
                }
                *slot = v;
            }
        }
        if let Some(v) = m.dwell {
            if !(0.0..=MAX_DWELL).contains(&v) {
                return Err(("motion dwell".into(), "must be in [0, 3600] seconds"));
            }
            motion.dwell = v;
        }
        if let Some(v) = m.rate {
            if !(v > 0.0 && v <= MAX_RATE) {
                return Err((
                    "motion rate".into(),
                    "must be in (0, 10000] samples per second",
                ));
            }
            motion.rate = v;
        }
        Ok(motion)
    }

    /// The time a rest-to-rest move by `delta` takes at these limits (trapezoidal speed
    /// profile; triangular when the top speed is not reached).
    ///
    /// ```
    /// let m = strata_spec::Motion::default();
    /// assert_eq!(m.move_time(0.0), 0.0);
    /// assert!((m.move_time(0.25) - 0.5).abs() < 1e-12); // triangular: 2 √(0.25 / 4)
    /// assert!((m.move_time(2.0) - 2.25).abs() < 1e-12); // 2 / 1 + 1 / 4
    /// ```
    pub fn move_time(&self, delta: f64) -> f64 {
        let (v, a, d) = (self.joint_speed, self.joint_acceleration, delta.abs());
        if d >= v * v / a {
            d / v + v / a
        } else {
            2.0 * (d / a).sqrt()
        }
    }
}
