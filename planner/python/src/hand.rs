//! Hands: a spec's hand planned (`Hand.plan`), its plan as data, the joint trajectory sampled at
//! a rate, the usual outputs and the MuJoCo model written, and the two calls of a control loop —
//! fingertip targets re-anchored on a measured object pose (`targets_at`) and the rest of the
//! task re-planned from a measured state (`replan`).

use planner::hand::report::{write_plan, ReportOptions};
use planner::hand::{HandData, HandPlan, HandPlanner, HandSpec, Resume, Task, Trajectory};
use pyo3::prelude::*;
use std::sync::Arc;

use crate::error;

type Mat3 = [[f64; 3]; 3];

/// A task from Python: `(axis, angle, subsegments)`.
type TaskArgs = ([f64; 3], f64, usize);

fn rows(r: &planner::rotation::Rotation) -> Mat3 {
    let m = r.matrix();
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[(i, j)]))
}

fn rotation(r: Mat3) -> PyResult<planner::rotation::Rotation> {
    let m = nalgebra::Matrix3::from_fn(|i, j| r[i][j]);
    let ortho = (m.transpose() * m - nalgebra::Matrix3::identity()).norm();
    if !(ortho < 1e-6 && m.determinant() > 0.0) {
        return Err(error(format!(
            "rotation {r:?} is not a rotation matrix (|RᵀR − I| = {ortho:.3e})"
        )));
    }
    Ok(planner::rotation::Rotation::from_matrix_unchecked(m))
}

/// A hand of a spec, ready to plan (immutable; plans run with the GIL released).
#[pyclass(frozen, module = "strata._strata")]
pub struct Hand {
    planner: Arc<HandPlanner>,
}

#[pymethods]
impl Hand {
    /// The hand of the spec file `path` (TOML; URDF and mesh paths relative to it).
    #[staticmethod]
    fn from_spec(path: std::path::PathBuf) -> PyResult<Hand> {
        let spec = HandSpec::from_file(&path).map_err(error)?;
        Self::of(&spec)
    }

    /// The hand of spec text `text`, read as if from the file `name` (relative paths from its
    /// folder).
    #[staticmethod]
    #[pyo3(signature = (text, name = "spec.toml"))]
    fn from_toml(text: &str, name: &str) -> PyResult<Hand> {
        let spec = HandSpec::from_toml(text, name).map_err(error)?;
        Self::of(&spec)
    }

    /// The hand's name.
    #[getter]
    fn name(&self) -> String {
        self.planner.model().hand.name.clone()
    }

    /// The fingers' names.
    #[getter]
    fn fingers(&self) -> Vec<String> {
        self.planner
            .model()
            .hand
            .fingers
            .iter()
            .map(|f| f.name.clone())
            .collect()
    }

    /// Whether its MuJoCo model drives the fingers at their joints (every finger a chain and
    /// the spec's `[servo]`): the control loop then sends `feedback_joint_targets`.
    #[getter]
    fn joint_servos(&self) -> bool {
        planner::hand::mjcf::drives_joints(self.planner.model())
    }

    /// Per finger, its joints' names.
    #[getter]
    fn joints(&self) -> Vec<Vec<String>> {
        let h = &self.planner.model().hand;
        h.fingers
            .iter()
            .map(|f| h.kinematics[f.kinematics].joints.clone())
            .collect()
    }

    /// Plan `task` — `(axis, angle, subsegments)`, by default the spec's `[task]` (traced; a
    /// lost grasp is explained with the least μ that plans).
    #[pyo3(signature = (task = None))]
    fn plan(&self, py: Python<'_>, task: Option<TaskArgs>) -> PyResult<Plan> {
        self.timed(py, task, |planner, task| {
            let (settings, mut data) = (planner.settings(), HandData::new());
            planner
                .plan_with(task, &settings, &mut data, &mut |_, _| {})
                .map_err(|e| planner.explain(e, task, &settings, &mut data))
        })
    }

    /// Every finger's contact `(u, v)` measured from its fingertip sphere's centre `tips` (world,
    /// F × 3) with the object at `rotation`, `position`, from `guess` (the plan's contacts).
    fn contacts_at(
        &self,
        tips: Vec<[f64; 3]>,
        rotation: Mat3,
        position: [f64; 3],
        guess: Vec<[f64; 2]>,
    ) -> PyResult<Vec<[f64; 2]>> {
        let r = self::rotation(rotation)?;
        self.planner
            .contacts_at(&tips, &r, position, &guess)
            .map_err(error)
    }

    /// Re-plan the rest of `task` (default: the spec's) from a measured state: from
    /// `subsegment` (0-based) on, the object at `rotation` (3 × 3) and `position`, every
    /// finger's contact `(u, v)` on it and, where given, the hand's joint angles per finger
    /// (inverse kinematics goes on from them).
    #[pyo3(signature = (subsegment, rotation, position, contacts, joints = None, task = None))]
    #[allow(clippy::too_many_arguments)]
    fn replan(
        &self,
        py: Python<'_>,
        subsegment: usize,
        rotation: Mat3,
        position: [f64; 3],
        contacts: Vec<[f64; 2]>,
        joints: Option<Vec<Vec<f64>>>,
        task: Option<TaskArgs>,
    ) -> PyResult<Plan> {
        let resume = Resume {
            subsegment,
            rotation: self::rotation(rotation)?,
            position,
            contacts,
            joints,
        };
        self.timed(py, task, |planner, task| {
            planner.replan(task, &resume, &planner.settings(), &mut HandData::new())
        })
    }
}

impl Hand {
    /// Run `plan` on `task` (default: the spec's) with the GIL released, timed: the [`Plan`].
    fn timed(
        &self,
        py: Python<'_>,
        task: Option<TaskArgs>,
        plan: impl FnOnce(&HandPlanner, &Task) -> Result<HandPlan, planner::hand::HandError> + Send,
    ) -> PyResult<Plan> {
        let planner = self.planner.clone();
        let task = match task {
            Some((axis, angle, subsegments)) => {
                Task::new(axis, angle, subsegments).map_err(error)?
            }
            None => planner.task().ok_or_else(|| {
                error("the spec has no [task]: pass task=(axis, angle, subsegments)")
            })?,
        };
        let (plan, seconds) = py.detach(|| {
            let t0 = std::time::Instant::now();
            let p = plan(&planner, &task);
            (p, t0.elapsed().as_secs_f64())
        });
        Ok(Plan {
            planner,
            task,
            plan: plan.map_err(error)?,
            seconds,
        })
    }

    fn of(spec: &HandSpec) -> PyResult<Hand> {
        let planner = HandPlanner::from_spec(spec).map_err(error)?;
        Ok(Hand {
            planner: Arc::new(planner),
        })
    }
}

/// A hand plan: its segments and traced frames, and what can be made of it.
#[pyclass(frozen, module = "strata._strata")]
pub struct Plan {
    planner: Arc<HandPlanner>,
    task: Task,
    plan: HandPlan,
    seconds: f64,
}

/// The segments: durations, strata, roles (`lift`, `flow`, `place`) and inputs.
type Segments = (Vec<f64>, Vec<usize>, Vec<String>, Vec<Vec<f64>>);

/// The frames: times, rotations, positions, per finger `(u, v, h)`, joints, μ*.
type Frames = (
    Vec<f64>,
    Vec<Mat3>,
    Vec<[f64; 3]>,
    Vec<Vec<[f64; 3]>>,
    Vec<Vec<Vec<f64>>>,
    Vec<f64>,
);

#[pymethods]
impl Plan {
    /// Wall time of the plan (seconds).
    #[getter]
    fn seconds(&self) -> f64 {
        self.seconds
    }

    /// The task's subsegments.
    #[getter]
    fn subsegments(&self) -> usize {
        self.task.subsegments
    }

    /// The largest μ* met along the plan.
    #[getter]
    fn mu_max(&self) -> f64 {
        self.plan.mu_max
    }

    /// The segments (durations, strata, roles, inputs).
    fn segments(&self) -> Segments {
        let s = &self.plan.segments;
        (
            s.iter().map(|x| x.duration).collect(),
            s.iter().map(|x| x.stratum).collect(),
            s.iter().map(|x| x.role.as_str().to_string()).collect(),
            s.iter().map(|x| x.u.clone()).collect(),
        )
    }

    /// The traced frames at every segment end (times, rotations, positions, fingers, joints, μ*).
    fn frames(&self) -> Frames {
        let f = &self.plan.frames;
        (
            f.iter().map(|x| x.t).collect(),
            f.iter().map(|x| rows(&x.r)).collect(),
            f.iter().map(|x| x.p).collect(),
            f.iter().map(|x| x.fingers.clone()).collect(),
            f.iter().map(|x| x.joints.clone()).collect(),
            f.iter().map(|x| x.mu_star).collect(),
        )
    }

    /// The joint trajectory sampled at `rate` per second (default: the spec's `[motion] rate`)
    /// with the spec's time law.
    #[pyo3(signature = (rate = None))]
    fn trajectory(&self, py: Python<'_>, rate: Option<f64>) -> PyResult<HandTrajectory> {
        let rate = rate.unwrap_or(self.planner.model().hand.motion.rate);
        let traj = py
            .detach(|| self.planner.trajectory(&self.plan, rate))
            .map_err(error)?;
        let sub = traj
            .samples
            .iter()
            .map(|x| {
                x.segment
                    .map_or(0, |k| self.plan.charts.iter().filter(|&&c| c <= k).count())
            })
            .collect();
        Ok(HandTrajectory {
            planner: self.planner.clone(),
            traj,
            subsegment: sub,
        })
    }

    /// Write the usual outputs into `dir` (`plan.json`, `joints.csv`, the figures) and, with
    /// `mjcf`, the MuJoCo model and targets there; the text summary.
    #[pyo3(signature = (dir, rate = None, mjcf = None))]
    fn write(
        &self,
        py: Python<'_>,
        dir: std::path::PathBuf,
        rate: Option<f64>,
        mjcf: Option<std::path::PathBuf>,
    ) -> PyResult<String> {
        let opts = ReportOptions {
            out: Some(&dir),
            rate,
            mjcf: mjcf.as_deref(),
            ..Default::default()
        };
        let elapsed = Some(std::time::Duration::from_secs_f64(self.seconds));
        py.detach(|| write_plan(&self.planner, &self.task, &self.plan, elapsed, &opts))
            .map_err(error)
    }

    /// Write the MuJoCo model (`hand.xml`) and actuator targets (`targets.csv`) into `dir`,
    /// sampled `rate` times a second (default: the spec's `[motion] rate`).
    #[pyo3(signature = (dir, rate = None))]
    fn mjcf(&self, py: Python<'_>, dir: std::path::PathBuf, rate: Option<f64>) -> PyResult<String> {
        let opts = ReportOptions {
            rate,
            mjcf: Some(&dir),
            ..Default::default()
        };
        py.detach(|| write_plan(&self.planner, &self.task, &self.plan, None, &opts))
            .map_err(error)
    }

    /// The text summary (as `strata hand` prints it).
    fn summary(&self, py: Python<'_>) -> PyResult<String> {
        let opts = ReportOptions::default();
        let elapsed = Some(std::time::Duration::from_secs_f64(self.seconds));
        py.detach(|| write_plan(&self.planner, &self.task, &self.plan, elapsed, &opts))
            .map_err(error)
    }
}

/// A sampled joint trajectory.
#[pyclass(frozen, module = "strata._strata")]
pub struct HandTrajectory {
    planner: Arc<HandPlanner>,
    traj: Trajectory,
    subsegment: Vec<usize>,
}

/// Per sample: time, subsegment, rotation, position, tips, normals, contact, forces, targets,
/// joints (per finger).
type Samples = (
    Vec<f64>,
    Vec<usize>,
    Vec<Mat3>,
    Vec<[f64; 3]>,
    Vec<Vec<[f64; 3]>>,
    Vec<Vec<[f64; 3]>>,
    Vec<Vec<bool>>,
    Vec<Vec<[f64; 3]>>,
    Vec<Vec<[f64; 3]>>,
    Vec<Vec<Vec<f64>>>,
);

#[pymethods]
impl HandTrajectory {
    fn __len__(&self) -> usize {
        self.traj.samples.len()
    }

    /// Samples per second.
    #[getter]
    fn rate(&self) -> f64 {
        self.traj.rate
    }

    /// Every sample's values (see `Samples`).
    fn samples(&self) -> Samples {
        let s = &self.traj.samples;
        (
            s.iter().map(|x| x.time).collect(),
            self.subsegment.clone(),
            s.iter().map(|x| rows(&x.rotation)).collect(),
            s.iter().map(|x| x.position).collect(),
            s.iter().map(|x| x.tips.clone()).collect(),
            s.iter().map(|x| x.normals.clone()).collect(),
            s.iter().map(|x| x.contact.clone()).collect(),
            s.iter().map(|x| x.forces.clone()).collect(),
            s.iter().map(|x| x.targets.clone()).collect(),
            s.iter().map(|x| x.joints.clone()).collect(),
        )
    }

    /// Every finger's contact `(u, v)` on the object at sample `index`.
    fn contacts(&self, index: usize) -> PyResult<Vec<[f64; 2]>> {
        let s = self.sample(index)?;
        Ok(s.fingers.iter().map(|f| [f[0], f[1]]).collect())
    }

    /// The fingertip targets of sample `index` re-anchored on the measured object pose
    /// (`rotation` 3 × 3, `position`): the plan's contacts and squeeze carried rigidly with the
    /// object (at the planned pose they are the sample's targets).
    fn targets_at(
        &self,
        index: usize,
        rotation: Mat3,
        position: [f64; 3],
    ) -> PyResult<Vec<[f64; 3]>> {
        let s = self.sample(index)?;
        let r = self::rotation(rotation)?;
        Ok(self.planner.targets_at(s, &r, position))
    }

    /// The fingertip targets of sample `index` under object-pose feedback of `gain` (the
    /// library's `feedback_targets`: the grasp at the planned pose corrected past it by `gain`
    /// times the measured error; 0 is open loop), with `load` (world force, N) carried on top
    /// of the planned forces where given (the library's `carrying`).
    #[pyo3(signature = (index, rotation, position, gain = 1.0, load = None))]
    fn feedback_targets(
        &self,
        index: usize,
        rotation: Mat3,
        position: [f64; 3],
        gain: f64,
        load: Option<[f64; 3]>,
    ) -> PyResult<Vec<[f64; 3]>> {
        let s = self.loaded_sample(index, load)?;
        let r = self::rotation(rotation)?;
        Ok(self.planner.feedback_targets(&s, &r, position, gain))
    }

    /// The joint-servo targets of sample `index` under object-pose feedback of `gain` (hands
    /// with `[servo]`): per finger, `q + τ / kp` for the fingertip on the plan's contact at the
    /// corrected pose, with `load` (world force, N) carried on top of the planned forces where
    /// given.
    #[pyo3(signature = (index, rotation, position, gain = 1.0, load = None))]
    fn feedback_joint_targets(
        &self,
        py: Python<'_>,
        index: usize,
        rotation: Mat3,
        position: [f64; 3],
        gain: f64,
        load: Option<[f64; 3]>,
    ) -> PyResult<Vec<Vec<f64>>> {
        let s = self.loaded_sample(index, load)?;
        let r = self::rotation(rotation)?;
        py.detach(|| self.planner.feedback_joint_targets(&s, &r, position, gain))
            .map_err(error)
    }
}

impl HandTrajectory {
    /// Sample `index`, with `load` carried on top of its planned forces where given (the library
    /// refuses a non-finite one).
    fn loaded_sample(
        &self,
        index: usize,
        load: Option<[f64; 3]>,
    ) -> PyResult<std::borrow::Cow<'_, planner::hand::Sample>> {
        let s = self.sample(index)?;
        match load {
            None => Ok(std::borrow::Cow::Borrowed(s)),
            Some(l) => self
                .planner
                .carrying(s, l)
                .map(std::borrow::Cow::Owned)
                .map_err(error),
        }
    }

    fn sample(&self, index: usize) -> PyResult<&planner::hand::Sample> {
        self.traj.samples.get(index).ok_or_else(|| {
            error(format!(
                "sample {index} is past the trajectory's {} samples",
                self.traj.samples.len()
            ))
        })
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Hand>()?;
    m.add_class::<Plan>()?;
    m.add_class::<HandTrajectory>()?;
    Ok(())
}
