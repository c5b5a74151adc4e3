//! Simulating piecewise-constant inputs: the flows of the real fields, one segment after another
//! (constant fields flow exactly), and sampled trajectories for plots and CSV.

use super::*;

/// Simulate segments (`ẋ = Σ_j u_j g_j(x)` for each duration) with the adaptive
/// Gragg–Bulirsch–Stoer integrator (tolerances 1e-12 relative, 1e-13 absolute). A segment
/// whose active fields are all constant ([`SystemEval::field_is_constant`]) is the exact
/// flow `x + t Σ_j u_j g_j`.
pub fn simulate(
    sys: &dyn SystemEval,
    params: &[f64],
    x0: &[f64],
    segments: &[Segment],
) -> Result<Vec<f64>, PlanError> {
    let mut x = x0.to_vec();
    let mut sim = Simulator::new(sys, params);
    for seg in segments {
        sim.run(&mut x, seg)?;
    }
    Ok(x)
}

/// [`simulate`] one segment at a time, keeping what carries from one segment to the next: the
/// integrator's workspace and, per field, the step its last one-hot segment proposed.
pub struct Simulator<'a> {
    sys: &'a dyn SystemEval,
    params: &'a [f64],
    gbs: Gbs,
    hints: Vec<Option<f64>>,
    constant: Vec<bool>,
    g: Vec<f64>,
    dx: Vec<f64>,
}

impl<'a> Simulator<'a> {
    /// A simulator of `sys`'s fields with parameter values `params`.
    pub fn new(sys: &'a dyn SystemEval, params: &'a [f64]) -> Self {
        let (n, m) = (sys.dim(), sys.inputs());
        Simulator {
            sys,
            params,
            gbs: Gbs::new(n),
            hints: vec![None; m],
            constant: (0..m).map(|j| sys.field_is_constant(j)).collect(),
            g: vec![0.0; n * m],
            dx: vec![0.0; n],
        }
    }

    /// Flow `x` (of the system's dimension) along one segment.
    pub fn run(&mut self, x: &mut [f64], seg: &Segment) -> Result<(), PlanError> {
        let (sys, params) = (self.sys, self.params);
        let (n, m) = (sys.dim(), sys.inputs());
        if seg.u.len() != m || seg.duration.is_nan() || seg.duration < 0.0 {
            return Err(PlanError::Input(format!(
                "segment with {} inputs and duration {}",
                seg.u.len(),
                seg.duration
            )));
        }
        let active = || (0..m).filter(|&j| seg.u[j] != 0.0);
        let one_hot = match (active().next(), active().nth(1)) {
            (Some(j), None) => Some(j),
            _ => None,
        };
        let g = &mut self.g;
        let mut velocity = |x: &[f64], dx: &mut [f64]| {
            if let Some(j) = one_hot {
                // one field (the usual one-hot segment): evaluate just that one
                sys.field(j, x, params, dx);
                dx.iter_mut().for_each(|d| *d *= seg.u[j]);
                return;
            }
            sys.fields(x, params, g);
            dx.iter_mut().for_each(|d| *d = 0.0);
            for j in active() {
                for (d, gj) in dx.iter_mut().zip(&g[j * n..(j + 1) * n]) {
                    *d += seg.u[j] * gj;
                }
            }
        };
        if active().all(|j| self.constant[j]) {
            velocity(x, &mut self.dx);
            x.iter_mut()
                .zip(&self.dx)
                .for_each(|(a, d)| *a += seg.duration * d);
            if x.iter().any(|v| !v.is_finite()) {
                return Err(IntegrateError::NonFinite(seg.duration).into());
            }
            return Ok(());
        }
        // one-hot segments on the same field start from the step its last segment proposed
        let mut fresh = None;
        let hint = match one_hot {
            Some(j) => &mut self.hints[j],
            None => &mut fresh,
        };
        self.gbs.integrate_hinted(
            |_, x, dx| velocity(x, dx),
            0.0,
            seg.duration,
            x,
            Tolerances::default(),
            hint,
        )?;
        Ok(())
    }
}

/// One sample of a simulated trajectory.
#[derive(Clone, Debug)]
pub struct Sample {
    /// Time.
    pub t: f64,
    /// State.
    pub x: Vec<f64>,
    /// Inputs in force.
    pub u: Vec<f64>,
}

/// Simulate `segments` from `x0`, recording `per_segment` samples in each.
pub fn sample_trajectory(
    sys: &dyn SystemEval,
    params: &[f64],
    x0: &[f64],
    segments: &[Segment],
    per_segment: usize,
) -> Result<Vec<Sample>, PlanError> {
    let mut out = vec![Sample {
        t: 0.0,
        x: x0.to_vec(),
        u: vec![0.0; sys.inputs()],
    }];
    let (mut t, mut x) = (0.0, x0.to_vec());
    for seg in segments {
        let k = per_segment.max(1);
        for _ in 0..k {
            let piece = Segment {
                u: seg.u.clone(),
                duration: seg.duration / k as f64,
            };
            x = simulate(sys, params, &x, std::slice::from_ref(&piece))?;
            t += piece.duration;
            out.push(Sample {
                t,
                x: x.clone(),
                u: seg.u.clone(),
            });
        }
    }
    Ok(out)
}
