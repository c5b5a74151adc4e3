//! Adaptive, error-controlled integrators: Dormand–Prince 5(4) with the standard step-size
//! controller (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4), used for the coordinate
//! ODE; and Gragg–Bulirsch–Stoer extrapolation ([`gbs`], [`Gbs`], §II.9), used to simulate
//! real inputs independently of the planner's own bookkeeping — high order makes the tight
//! tolerance cheap, and [`Gbs::integrate_hinted`] carries the step size from one segment of a
//! flow to the next.
//!
//! ```
//! use planner::integrate::{dopri5, Tolerances};
//! // ẏ = −y from 1 over [0, 2]: y = e^{-2}
//! let y = dopri5(|_, y, dy| dy[0] = -y[0], 0.0, 2.0, &[1.0], Tolerances::default()).unwrap();
//! assert!((y[0] - (-2.0f64).exp()).abs() < 1e-11);
//! ```

/// Relative and absolute tolerances, and a step budget.
#[derive(Clone, Copy, Debug)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Maximum number of steps.
    pub max_steps: usize,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            rtol: 1e-12,
            atol: 1e-13,
            max_steps: 1_000_000,
        }
    }
}

/// Why an integration failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IntegrateError {
    /// The step size collapsed (stiff or singular right-hand side).
    #[error("step size underflow at t = {0}")]
    StepUnderflow(f64),
    /// Too many steps.
    #[error("more than {0} steps")]
    TooManySteps(usize),
    /// The state became NaN or infinite.
    #[error("non-finite state at t = {0}")]
    NonFinite(f64),
}

const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Difference between the 5th-order weights (the last row of A) and the embedded 4th-order ones.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// The starting step of Hairer, Nørsett & Wanner (II.4): from the sizes of `y0`, `f(y0)` and
/// a difference quotient of `f` (`y1`, `f1` are scratch), so a step starts near what the
/// tolerance allows.
#[allow(clippy::too_many_arguments)]
fn initial_step<F: FnMut(f64, &[f64], &mut [f64])>(
    f: &mut F,
    t0: f64,
    y0: &[f64],
    f0: &[f64],
    dir: f64,
    tol: &Tolerances,
    y1: &mut [f64],
    f1: &mut [f64],
) -> f64 {
    let n = y0.len().max(1) as f64;
    let sc = |y: f64| tol.atol + tol.rtol * y.abs();
    let rms = |v: &mut dyn Iterator<Item = f64>| (v.map(|x| x * x).sum::<f64>() / n).sqrt();
    let d0 = rms(&mut y0.iter().map(|y| y / sc(*y)));
    let d1 = rms(&mut f0.iter().zip(y0).map(|(d, y)| d / sc(*y)));
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    for i in 0..y0.len() {
        y1[i] = y0[i] + dir * h0 * f0[i];
    }
    f(t0 + dir * h0, y1, f1);
    let d2 = rms(&mut f1
        .iter()
        .zip(f0)
        .zip(y0)
        .map(|((a, b), y)| (a - b) / sc(*y)))
        / h0;
    let m = d1.max(d2);
    let h1 = if m <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / m).powf(0.2)
    };
    (100.0 * h0).min(h1)
}

/// Integrate `ẏ = f(t, y)` from `t0` to `t1` (either direction) starting at `y0`.
pub fn dopri5<F: FnMut(f64, &[f64], &mut [f64])>(
    mut f: F,
    t0: f64,
    t1: f64,
    y0: &[f64],
    tol: Tolerances,
) -> Result<Vec<f64>, IntegrateError> {
    let n = y0.len();
    let mut y = y0.to_vec();
    if t1 == t0 {
        return Ok(y);
    }
    let dir = (t1 - t0).signum();
    let mut t = t0;
    // the seven stages k_0 … k_6, one after the other in one buffer
    let mut k = vec![0.0; 7 * n];
    let mut ytmp = vec![0.0; n];
    f(t, &y, &mut k[..n]);
    let (first, rest) = k.split_at_mut(n);
    let h0 = initial_step(&mut f, t0, &y, first, dir, &tol, &mut ytmp, &mut rest[..n]);
    let mut h = dir * h0.min((t1 - t0).abs());
    for _ in 0..tol.max_steps {
        if (t1 - t) * dir <= 0.0 {
            return Ok(y);
        }
        if (t + h - t1) * dir > 0.0 {
            h = t1 - t;
        }
        for s in 1..7 {
            ytmp.copy_from_slice(&y);
            for j in 0..s {
                let a = h * A[s][j];
                if a != 0.0 {
                    for (yt, kj) in ytmp.iter_mut().zip(&k[j * n..(j + 1) * n]) {
                        *yt += a * kj;
                    }
                }
            }
            let (_earlier, rest) = k.split_at_mut(s * n);
            f(t + C[s] * h, &ytmp, &mut rest[..n]);
        }
        // ytmp now holds the 5th-order solution (FSAL: k_6 = f(t+h, y_new))
        let mut err = 0.0f64;
        for i in 0..n {
            let mut e = 0.0;
            for (j, ej) in E.iter().enumerate() {
                e += ej * k[j * n + i];
            }
            let sc = tol.atol + tol.rtol * y[i].abs().max(ytmp[i].abs());
            err += (h * e / sc).powi(2);
        }
        let err = (err / n.max(1) as f64).sqrt();
        if !err.is_finite() {
            return Err(IntegrateError::NonFinite(t));
        }
        if err <= 1.0 {
            t += h;
            y.copy_from_slice(&ytmp);
            if y.iter().any(|v| !v.is_finite()) {
                return Err(IntegrateError::NonFinite(t));
            }
            k.copy_within(6 * n..7 * n, 0);
        }
        let factor = if err == 0.0 {
            5.0
        } else {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        };
        h *= factor;
        // a step far below the resolution of t (and below what is left to go) cannot progress
        if h.abs() < 1e-14 * t.abs().max(1.0) && h.abs() < (t1 - t).abs() {
            return Err(IntegrateError::StepUnderflow(t));
        }
    }
    Err(IntegrateError::TooManySteps(tol.max_steps))
}

/// Integrate `ẏ = f(t, y)` from `t0` to `t1` by Gragg–Bulirsch–Stoer extrapolation: modified
/// midpoint steps with 2, 4, 6, … substeps extrapolated in `h²` (Aitken–Neville), the order
/// chosen by the first column whose estimate meets the tolerance (Hairer, Nørsett & Wanner
/// II.9). High order makes tight tolerances cheap on smooth fields.
pub fn gbs<F: FnMut(f64, &[f64], &mut [f64])>(
    f: F,
    t0: f64,
    t1: f64,
    y0: &[f64],
    tol: Tolerances,
) -> Result<Vec<f64>, IntegrateError> {
    let mut y = y0.to_vec();
    Gbs::new(y0.len()).integrate(f, t0, t1, &mut y, tol)?;
    Ok(y)
}

/// Columns of the extrapolation tableau (orders up to 16).
const COLUMNS: usize = 8;

/// A reusable [`gbs`] integrator: its workspace is allocated once, so integrating many short
/// pieces (the segments of a plan) allocates nothing.
#[derive(Clone, Debug)]
pub struct Gbs {
    work: Vec<f64>,
}

impl Gbs {
    /// Workspace for systems of dimension `n`.
    pub fn new(n: usize) -> Self {
        Gbs {
            work: vec![0.0; (COLUMNS + 4) * n],
        }
    }

    /// [`gbs`] in place: `y` (of the dimension given to [`Gbs::new`]) goes from `y(t0)` to
    /// `y(t1)`.
    pub fn integrate<F: FnMut(f64, &[f64], &mut [f64])>(
        &mut self,
        f: F,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        tol: Tolerances,
    ) -> Result<(), IntegrateError> {
        self.integrate_hinted(f, t0, t1, y, tol, &mut None)
    }

    /// [`Gbs::integrate`] starting from the step size `hint` (when `Some`) instead of the
    /// estimated one, and leaving in `hint` the step the controller proposes next: pieces of
    /// one flow integrated one after another start where the last one left off.
    pub fn integrate_hinted<F: FnMut(f64, &[f64], &mut [f64])>(
        &mut self,
        f: F,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        tol: Tolerances,
        hint: &mut Option<f64>,
    ) -> Result<(), IntegrateError> {
        if t1 == t0 {
            return Ok(());
        }
        assert_eq!(
            self.work.len(),
            (COLUMNS + 4) * y.len(),
            "Gbs workspace of another dimension"
        );
        gbs_steps(f, t0, t1, y, tol, &mut self.work, hint)
    }
}

fn gbs_steps<F: FnMut(f64, &[f64], &mut [f64])>(
    mut f: F,
    t0: f64,
    t1: f64,
    y: &mut [f64],
    tol: Tolerances,
    work: &mut [f64],
    hint: &mut Option<f64>,
) -> Result<(), IntegrateError> {
    let n = y.len();
    let dir = (t1 - t0).signum();
    let mut t = t0;
    // one workspace: f(y), the tableau row (table[k·n .. (k+1)·n] holds T_{j,k}), midpoint state
    let (f0, rest) = work.split_at_mut(n);
    let (table, rest) = rest.split_at_mut(COLUMNS * n);
    let (z0, rest) = rest.split_at_mut(n);
    let (z1, fz) = rest.split_at_mut(n);
    f(t, y, f0);
    let mut big = match *hint {
        Some(h) if h > 0.0 && h.is_finite() => h,
        _ => 20.0 * initial_step(&mut f, t0, y, f0, dir, &tol, z0, z1),
    };
    for _ in 0..tol.max_steps {
        if (t1 - t) * dir <= 0.0 {
            return Ok(());
        }
        let clipped = big > (t1 - t).abs();
        let big_h = dir * big.min((t1 - t).abs());
        let mut accepted = None;
        for j in 0..COLUMNS {
            let nj = 2 * (j + 1);
            let h = big_h / nj as f64;
            modified_midpoint(&mut f, t, h, nj, y, f0, [&mut *z0, &mut *z1, &mut *fz]);
            extrapolate(table, z1, fz, j);
            if j == 0 {
                continue;
            }
            let err = error_norm(table, y, j, &tol);
            if !err.is_finite() {
                return Err(IntegrateError::NonFinite(t));
            }
            if err <= 1.0 {
                accepted = Some((j, err));
                break;
            }
        }
        match accepted {
            Some((j, err)) => {
                t += big_h;
                y.copy_from_slice(&table[j * n..(j + 1) * n]);
                if y.iter().any(|v| !v.is_finite()) {
                    return Err(IntegrateError::NonFinite(t));
                }
                let proposed = next_step(big_h.abs(), err, j);
                // a step cut short by the end of the interval says little about the next one
                big = if clipped { proposed.max(big) } else { proposed };
                if (t1 - t) * dir <= 0.0 {
                    *hint = Some(big);
                    return Ok(()); // done: the next step's f(y) is not needed
                }
                f(t, y, f0);
            }
            None => big = big_h.abs() * 0.3,
        }
        if big < 1e-14 * t.abs().max(1.0) && big < (t1 - t).abs() {
            return Err(IntegrateError::StepUnderflow(t));
        }
    }
    Err(IntegrateError::TooManySteps(tol.max_steps))
}

/// The modified midpoint rule over `n_j` substeps of `h` from `(t, y)` (Hairer–Nørsett–Wanner
/// II.9, eq. 9.13): on return `z[1]` holds the estimate `T_{j,1}`; `z[0]` and `z[2]` are scratch.
#[allow(clippy::too_many_arguments)]
fn modified_midpoint<F: FnMut(f64, &[f64], &mut [f64])>(
    f: &mut F,
    t: f64,
    h: f64,
    nj: usize,
    y: &[f64],
    f0: &[f64],
    z: [&mut [f64]; 3],
) {
    let [z0, z1, fz] = z;
    z0.copy_from_slice(y);
    for ((a, &b), &d) in z1.iter_mut().zip(y).zip(f0) {
        *a = b + h * d;
    }
    for step in 1..nj {
        f(t + step as f64 * h, z1, fz);
        for ((a, b), &d) in z0.iter_mut().zip(z1.iter_mut()).zip(&*fz) {
            let z2 = *a + 2.0 * h * d;
            *a = *b;
            *b = z2;
        }
    }
}

/// Aitken–Neville extrapolation of row `j` in place: before, `table[k]` holds `T_{j−1,k}`;
/// after, `T_{j,k}` (`T_{j,k} = T_{j,k−1} + (T_{j,k−1} − T_{j−1,k−1}) / ((n_j/n_{j−k})² − 1)`,
/// `n_j = 2(j+1)`), from the midpoint estimate `t1` (`scratch`: one row).
fn extrapolate(table: &mut [f64], t1: &[f64], scratch: &mut [f64], j: usize) {
    let n = t1.len();
    let nj = 2 * (j + 1);
    scratch.copy_from_slice(t1); // scratch: T_{j,k−1}
    for k in 1..=j {
        let inv = 1.0 / ((nj as f64 / (2 * (j - k + 1)) as f64).powi(2) - 1.0);
        let row = &mut table[(k - 1) * n..k * n];
        for (r, z) in row.iter_mut().zip(scratch.iter_mut()) {
            let next = *z + (*z - *r) * inv;
            *r = *z;
            *z = next;
        }
    }
    table[j * n..(j + 1) * n].copy_from_slice(scratch);
}

/// The scaled RMS difference of the last two diagonal entries `T_{j,j}` and `T_{j−1,j−1}`.
fn error_norm(table: &[f64], y: &[f64], j: usize, tol: &Tolerances) -> f64 {
    let n = y.len();
    let mut err = 0.0f64;
    for i in 0..n {
        let (best, prev) = (table[j * n + i], table[(j - 1) * n + i]);
        let sc = tol.atol + tol.rtol * y[i].abs().max(best.abs());
        err += ((best - prev) / sc).powi(2);
    }
    (err / n.max(1) as f64).sqrt()
}

/// The next step after one of size `h` accepted in column `j` with error `err`, biased to
/// columns 4–6: grow while converging early, shrink when late.
fn next_step(h: f64, err: f64, j: usize) -> f64 {
    let grow = if err == 0.0 {
        4.0
    } else {
        (0.94 * (0.65 / err).powf(1.0 / (2 * j + 1) as f64)).clamp(0.2, 4.0)
    };
    let bias = if j < 4 {
        1.5
    } else if j > 6 {
        0.7
    } else {
        1.0
    };
    h * grow * bias
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hinted_pieces_are_as_accurate_and_cheaper() {
        // ten pieces of the pendulum-like flow ẏ = (y₁, −sin y₀): the hinted run starts each
        // piece from the step the last one proposed, and ends where the exact flow does
        let f = |calls: &mut usize, y: &[f64], d: &mut [f64]| {
            *calls += 1;
            d[0] = y[1];
            d[1] = -y[0].sin();
        };
        let whole = gbs(
            |_, y, d| f(&mut 0, y, d),
            0.0,
            3.0,
            &[1.0, 0.0],
            Tolerances::default(),
        )
        .unwrap();
        let mut g = Gbs::new(2);
        let (mut plain, mut hinted) = ([1.0, 0.0], [1.0, 0.0]);
        let (mut c_plain, mut c_hinted) = (0usize, 0usize);
        let mut hint = None;
        for _ in 0..10 {
            g.integrate(
                |_, y, d| f(&mut c_plain, y, d),
                0.0,
                0.3,
                &mut plain,
                Tolerances::default(),
            )
            .unwrap();
            g.integrate_hinted(
                |_, y, d| f(&mut c_hinted, y, d),
                0.0,
                0.3,
                &mut hinted,
                Tolerances::default(),
                &mut hint,
            )
            .unwrap();
        }
        for y in [plain, hinted] {
            assert!((y[0] - whole[0]).abs() < 1e-11 && (y[1] - whole[1]).abs() < 1e-11);
        }
        assert!(
            hint.is_some() && c_hinted < c_plain,
            "{c_hinted} vs {c_plain}"
        );
    }

    #[test]
    fn harmonic_oscillator_and_backwards() {
        let f = |_: f64, y: &[f64], d: &mut [f64]| {
            d[0] = y[1];
            d[1] = -y[0];
        };
        let t = 10.0f64;
        let y = dopri5(f, 0.0, t, &[1.0, 0.0], Tolerances::default()).unwrap();
        assert!((y[0] - t.cos()).abs() < 1e-10 && (y[1] + t.sin()).abs() < 1e-10);
        let back = dopri5(f, t, 0.0, &y, Tolerances::default()).unwrap();
        assert!((back[0] - 1.0).abs() < 1e-10 && back[1].abs() < 1e-10);
    }

    #[test]
    fn extrapolation_matches_the_oscillator_both_ways() {
        let f = |_: f64, y: &[f64], d: &mut [f64]| {
            d[0] = y[1];
            d[1] = -y[0];
        };
        let t = 10.0f64;
        let y = gbs(f, 0.0, t, &[1.0, 0.0], Tolerances::default()).unwrap();
        assert!(
            (y[0] - t.cos()).abs() < 1e-10 && (y[1] + t.sin()).abs() < 1e-10,
            "{y:?}"
        );
        let back = gbs(f, t, 0.0, &y, Tolerances::default()).unwrap();
        assert!((back[0] - 1.0).abs() < 1e-10 && back[1].abs() < 1e-10);
        // a stiff-ish nonlinear case against DOPRI5
        let g = |_: f64, y: &[f64], d: &mut [f64]| {
            d[0] = y[1].sin() + 0.3 * y[0];
            d[1] = -y[0] * y[1].cos();
        };
        let a = gbs(g, 0.0, 2.0, &[0.4, -0.2], Tolerances::default()).unwrap();
        let b = dopri5(g, 0.0, 2.0, &[0.4, -0.2], Tolerances::default()).unwrap();
        assert!((a[0] - b[0]).abs() < 1e-10 && (a[1] - b[1]).abs() < 1e-10);
        assert!(gbs(
            |_, y, d| d[0] = y[0] * y[0],
            0.0,
            2.0,
            &[1.0],
            Tolerances::default()
        )
        .is_err());
    }

    #[test]
    fn tiny_intervals_are_fine() {
        let y = dopri5(
            |_, y, d| d[0] = y[0],
            0.0,
            1e-18,
            &[1.0],
            Tolerances::default(),
        )
        .unwrap();
        assert_eq!(y[0], 1.0 + 1e-18);
    }

    #[test]
    fn blow_up_is_an_error() {
        let r = dopri5(
            |_, y, d| d[0] = y[0] * y[0],
            0.0,
            2.0,
            &[1.0],
            Tolerances::default(),
        );
        assert!(r.is_err());
    }
}
