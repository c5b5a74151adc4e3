//! A rotation task (`[task]` in the hand spec, or built in code): the object turned by an
//! angle about an axis in subsegments; checked on construction.

/// The most subsegments a task may have.
pub const MAX_SUBSEGMENTS: usize = 10_000;

/// A rotation task: turn the object by `angle` about `axis` in `subsegments` pieces.
///
/// ```
/// use strata_spec::Task;
/// let seed = Task::default(); // seed §5: 2π about (1, 1, 1)/√3 in 10 pieces
/// assert_eq!(seed.subsegments, 10);
/// let quarter = Task::new([0.0, 0.0, 2.0], std::f64::consts::FRAC_PI_2, 2).unwrap();
/// assert_eq!(quarter.axis, [0.0, 0.0, 1.0]);
/// assert!(Task::new([0.0; 3], 1.0, 2).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Task {
    /// Unit axis (world).
    pub axis: [f64; 3],
    /// Angle (rad).
    pub angle: f64,
    /// Number of subsegments.
    pub subsegments: usize,
}

/// Why a [`Task`] is refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TaskError {
    /// Zero or non-finite axis, non-finite angle, or no subsegments.
    #[error("a task needs a nonzero finite axis, a finite angle and subsegments ≥ 1 (got axis {axis:?}, angle {angle}, subsegments {subsegments})")]
    Invalid {
        /// The axis given.
        axis: [f64; 3],
        /// The angle given.
        angle: f64,
        /// The subsegments given.
        subsegments: usize,
    },
    /// A subsegment would turn by more than π (a rotation by more is ambiguous to the chart).
    #[error("an angle of {angle:e} rad in {subsegments} subsegments turns more than π per subsegment; use at least {need} subsegments")]
    TooLarge {
        /// The angle given.
        angle: f64,
        /// The subsegments given.
        subsegments: usize,
        /// The least number of subsegments that keeps each within π.
        need: f64,
    },
    /// Too many subsegments.
    #[error("{0} subsegments is over the limit of {MAX_SUBSEGMENTS} (each is a stratified plan of its own, about 1 ms; a full turn needs 10)")]
    TooManySubsegments(usize),
}

impl Task {
    /// The task with `axis` normalised, checked.
    pub fn new(axis: [f64; 3], angle: f64, subsegments: usize) -> Result<Task, TaskError> {
        let n = axis.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !(n > 0.0 && n.is_finite() && angle.is_finite()) || subsegments == 0 {
            return Err(TaskError::Invalid {
                axis,
                angle,
                subsegments,
            });
        }
        if subsegments > MAX_SUBSEGMENTS {
            return Err(TaskError::TooManySubsegments(subsegments));
        }
        if angle.abs() > std::f64::consts::PI * subsegments as f64 {
            return Err(TaskError::TooLarge {
                angle,
                subsegments,
                need: (angle.abs() / std::f64::consts::PI).ceil(),
            });
        }
        Ok(Task {
            axis: axis.map(|v| v / n),
            angle,
            subsegments,
        })
    }

    /// Check a task built field by field (the fields are public).
    pub fn check(&self) -> Result<(), TaskError> {
        let t = Task::new(self.axis, self.angle, self.subsegments)?;
        if (0..3).any(|k| (t.axis[k] - self.axis[k]).abs() > 1e-12) {
            return Err(TaskError::Invalid {
                axis: self.axis,
                angle: self.angle,
                subsegments: self.subsegments,
            });
        }
        Ok(())
    }
}

impl Default for Task {
    /// The seed's task (§5): a full turn about `(1, 1, 1)/√3` in 10 subsegments.
    fn default() -> Task {
        let a = 1.0 / 3f64.sqrt();
        Task {
            axis: [a, a, a],
            angle: 2.0 * std::f64::consts::PI,
            subsegments: 10,
        }
    }
}
