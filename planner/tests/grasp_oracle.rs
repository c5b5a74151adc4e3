//! μ* checked against an independent oracle: a general conic solver (Clarabel, interior point)
//! deciding force closure at fixed μ by the largest cone margin of an internal force,
//!
//! ```text
//! max s  subject to  G f = 0,  Σ f_n,i = 1,  ‖(f_t,i, τ_i/γ)‖ + s ≤ μ f_n,i  (every contact),
//! ```
//!
//! (force closure at μ iff s* > 0), and bisection on μ. It shares nothing with
//! `planner::grasp` but the problem statement: its own grasp map, no scaling, no null space,
//! no duality. Every kind of grasp the issue names is drawn: 3–5 contacts, point and soft,
//! objects from 10⁻³ to 10³ in size and off the origin, coplanar contacts, antipodal pairs,
//! near-antipodal pairs (the optimum unloads the third finger), and the 81 grasps of the egg
//! plan with perturbations.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use planner::grasp::{least_friction_with, Contact, ContactModel, GraspError, Method};
use strata_tests::rng::SampleRng;

#[path = "../benches/data/egg_grasps.rs"]
mod egg_data;
use egg_data::egg_grasps;

/// The contacts' centroid and their largest distance from it.
fn centre_and_size(contacts: &[Contact]) -> ([f64; 3], f64) {
    let k = contacts.len() as f64;
    let centre = [0, 1, 2].map(|r| contacts.iter().map(|c| c.p[r]).sum::<f64>() / k);
    let size = contacts
        .iter()
        .map(|c| {
            (0..3)
                .map(|r| (c.p[r] - centre[r]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .fold(0.0, f64::max);
    (centre, size)
}

/// The largest least margin at μ (`None` if the solver fails). Moments are taken about the
/// contacts' centroid and divided by their largest distance from it (the solver's tolerances
/// are absolute), torsional moments likewise.
fn margin(contacts: &[Contact], torsion: Option<f64>, mu: f64) -> Option<f64> {
    solve(contacts, torsion, mu).map(|(s, _)| s)
}

/// A contact's force and torsional moment.
type Force = ([f64; 3], f64);

/// The solver's largest least margin at μ and its forces: per contact the force and the
/// torsional moment (unscaled).
fn solve(contacts: &[Contact], torsion: Option<f64>, mu: f64) -> Option<(f64, Vec<Force>)> {
    let k = contacts.len();
    let (centre, size) = centre_and_size(contacts);
    let contacts: Vec<Contact> = contacts
        .iter()
        .map(|c| Contact {
            p: [0, 1, 2].map(|r| (c.p[r] - centre[r]) / size),
            n: c.n,
        })
        .collect();
    let torsion = torsion.map(|g| g / size);
    let w = if torsion.is_some() { 4 } else { 3 };
    let nx = w * k + 1;
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut b = Vec::new();
    // G f = 0
    for r in 0..6 {
        let mut row = vec![0.0; nx];
        for (i, c) in contacts.iter().enumerate() {
            for j in 0..3 {
                let mut e = [0.0; 3];
                e[j] = 1.0;
                let m = cross(c.p, e);
                row[w * i + j] = if r < 3 { e[r] } else { m[r - 3] };
            }
            if w == 4 && r >= 3 {
                row[w * i + 3] = c.n[r - 3];
            }
        }
        rows.push(row);
        b.push(0.0);
    }
    // Σ f_n = 1
    let mut row = vec![0.0; nx];
    for (i, c) in contacts.iter().enumerate() {
        for j in 0..3 {
            row[w * i + j] = c.n[j];
        }
    }
    rows.push(row);
    b.push(1.0);
    let mut cones = vec![SupportedConeT::ZeroConeT(7)];
    for (i, c) in contacts.iter().enumerate() {
        // slack = (μ f_n − s, f − f_n n, τ/γ) = −A x
        let mut row = vec![0.0; nx];
        for j in 0..3 {
            row[w * i + j] = -mu * c.n[j];
        }
        row[nx - 1] = 1.0;
        rows.push(row);
        for r in 0..3 {
            let mut row = vec![0.0; nx];
            for j in 0..3 {
                let p = if r == j { 1.0 } else { 0.0 } - c.n[r] * c.n[j];
                row[w * i + j] = -p;
            }
            rows.push(row);
        }
        if let Some(g) = torsion {
            let mut row = vec![0.0; nx];
            row[w * i + 3] = -1.0 / g;
            rows.push(row);
        }
        b.extend(std::iter::repeat_n(0.0, 1 + w));
        cones.push(SupportedConeT::SecondOrderConeT(1 + w));
    }
    let a = CscMatrix::from(&rows);
    let p = CscMatrix::zeros((nx, nx));
    let mut q = vec![0.0; nx];
    q[nx - 1] = -1.0;
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-12)
        .tol_gap_rel(1e-12)
        .tol_feas(1e-12)
        .max_iter(200)
        .build()
        .unwrap();
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).ok()?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let x = &solver.solution.x;
            let forces = (0..k)
                .map(|i| {
                    let t = if w == 4 { x[w * i + 3] * size } else { 0.0 };
                    ([x[w * i], x[w * i + 1], x[w * i + 2]], t)
                })
                .collect();
            Some((x[nx - 1], forces))
        }
        _ => None,
    }
}

/// The oracle's μ*: the least μ with a margin above 1e-12, by bisection, refined by a secant
/// (`None`: not force closure at μ = 10⁴).
fn oracle(contacts: &[Contact], torsion: Option<f64>) -> Option<f64> {
    let closure = |mu: f64| margin(contacts, torsion, mu).is_some_and(|s| s > 1e-12);
    let mut hi = 1.0;
    while !closure(hi) {
        hi *= 4.0;
        if hi > 1e4 {
            return None;
        }
    }
    let mut lo = 0.0;
    while hi - lo > 1e-10 * hi {
        let m = 0.5 * (lo + hi);
        if closure(m) {
            hi = m;
        } else {
            lo = m;
        }
    }
    // the margin grows linearly past μ* (where it is regular): the secant through two
    // certified points above removes the threshold's bias
    let (a, b) = (hi, hi * (1.0 + 1e-6));
    let (Some(sa), Some(sb)) = (margin(contacts, torsion, a), margin(contacts, torsion, b)) else {
        return Some(hi);
    };
    let root = a - sa * (b - a) / (sb - sa);
    Some(
        if root.is_finite() && root <= hi && root >= lo * (1.0 - 1e-9) {
            root
        } else {
            hi
        },
    )
}

/// Whether `planner::grasp::squeeze` at μ returns a force that this test's own arithmetic
/// confirms internal and strictly inside every cone (margins far above its residual): a
/// certificate of force closure at μ.
fn certified(contacts: &[Contact], model: ContactModel, torsion: Option<f64>, mu: f64) -> bool {
    let Ok(cert) = planner::grasp::squeeze(contacts, model, mu) else {
        return false;
    };
    let forces: Vec<Force> = cert.forces.iter().map(|f| (f.force, f.torsion)).collect();
    certifies(contacts, torsion, mu, &forces)
}

/// Whether internal forces `(force, torsional moment)` per contact, checked by this test's
/// own arithmetic, certify force closure at μ: every least cone margin above 100 times the
/// residual `‖G f‖` (moments about the centroid over the contacts' radius).
fn certifies(
    contacts: &[Contact],
    torsion: Option<f64>,
    mu: f64,
    forces: &[([f64; 3], f64)],
) -> bool {
    let (centre, size) = centre_and_size(contacts);
    let mut wrench = [0.0; 6];
    let mut least = f64::INFINITY;
    for (c, &(f, t)) in contacts.iter().zip(forces) {
        let p = [0, 1, 2].map(|r| (c.p[r] - centre[r]) / size);
        let m = [
            p[1] * f[2] - p[2] * f[1],
            p[2] * f[0] - p[0] * f[2],
            p[0] * f[1] - p[1] * f[0],
        ];
        for r in 0..3 {
            wrench[r] += f[r];
            wrench[3 + r] += m[r] + t * c.n[r] / size;
        }
        let fnrm: f64 = (0..3).map(|r| f[r] * c.n[r]).sum();
        let ft2: f64 = (0..3).map(|r| (f[r] - fnrm * c.n[r]).powi(2)).sum();
        let tau = torsion.map_or(0.0, |g| t / g);
        least = least.min(mu * fnrm - (ft2 + tau * tau).sqrt());
    }
    let residual = wrench.iter().map(|x| x * x).sum::<f64>().sqrt();
    least > 100.0 * residual.max(1e-17)
}

fn normalise(v: [f64; 3]) -> [f64; 3] {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|x| x / l)
}

/// A contact at `p` whose normal is the inward direction `inward` tilted by up to `tilt`.
fn tilted(rng: &mut SampleRng, p: [f64; 3], inward: [f64; 3], tilt: f64) -> Contact {
    let e = rng.unit();
    let t = tilt * rng.next();
    Contact {
        p,
        n: normalise([0, 1, 2].map(|r| inward[r] + t * e[r])),
    }
}

/// The grasp families of the issue, drawn in turn.
fn grasp(rng: &mut SampleRng, family: usize, k: usize, egg: &[Vec<Contact>]) -> Vec<Contact> {
    let axes = [1.0 + rng.next(), 1.0 + rng.next(), 0.5 + rng.next()];
    let on_ellipsoid = |d: [f64; 3]| {
        let s = (0..3).map(|r| (d[r] / axes[r]).powi(2)).sum::<f64>().sqrt();
        let p = d.map(|x| x / s);
        (p, normalise([0, 1, 2].map(|r| -p[r] / (axes[r] * axes[r]))))
    };
    let mut c: Vec<Contact> = match family {
        // contacts anywhere on an ellipsoid, normals tilted
        0 => (0..k)
            .map(|_| {
                let (p, n) = on_ellipsoid(rng.unit());
                tilted(rng, p, n, 1.0)
            })
            .collect(),
        // coplanar contacts (z = 0), normals tilted out of the plane
        1 => (0..k)
            .map(|_| {
                let a = 2.0 * std::f64::consts::PI * rng.next();
                let (p, n) = on_ellipsoid([a.cos(), a.sin(), 0.0]);
                tilted(rng, p, n, 0.8)
            })
            .collect(),
        // an exactly antipodal pair plus others
        2 => {
            let d = rng.unit();
            let mut v = vec![
                Contact {
                    p: d,
                    n: d.map(|x| -x),
                },
                Contact {
                    p: d.map(|x| -x),
                    n: d,
                },
            ];
            v.extend((2..k).map(|_| {
                let p = rng.unit();
                tilted(rng, p, p.map(|x| -x), 1.2)
            }));
            v
        }
        // a near-antipodal pair with narrow needs and a third finger almost in their plane:
        // the optimum loads the third finger little or not at all
        3 => {
            let d = rng.unit();
            let mut v = vec![
                tilted(rng, d, d.map(|x| -x), 0.3),
                tilted(rng, d.map(|x| -x), d, 0.3),
            ];
            v.extend((2..k).map(|_| {
                let p = rng.unit();
                tilted(rng, p, p.map(|x| -x), 1.5)
            }));
            v
        }
        // the egg plan's grasps, perturbed
        _ => {
            let g = &egg[(rng.next() * egg.len() as f64) as usize];
            let eps = [0.0, 1e-6, 1e-3, 0.05][(rng.next() * 4.0) as usize];
            g.iter()
                .map(|c| {
                    let e = rng.unit();
                    Contact {
                        p: [0, 1, 2].map(|r| c.p[r] + eps * e[r]),
                        n: normalise([0, 1, 2].map(|r| c.n[r] - eps * e[r])),
                    }
                })
                .collect()
        }
    };
    // any size, anywhere
    let scale = 10f64.powf(6.0 * rng.next() - 3.0);
    let shift = rng.unit().map(|x| 3.0 * scale * x);
    for ci in &mut c {
        ci.p = [0, 1, 2].map(|r| scale * ci.p[r] + shift[r]);
    }
    c
}

/// One drawn grasp: its trial number, family, contacts and contact model.
struct Trial {
    trial: usize,
    family: usize,
    contacts: Vec<Contact>,
    model: ContactModel,
}

/// What one trial found (each has passed its own assertions).
enum Outcome {
    /// μ* (near) 0, within the oracle's resolution.
    NearZero,
    /// Compared with the oracle: the agreement level (0: the bisection to 1e-7; 1/2/3:
    /// confirmed directly at ±1e-7/1e-5/1e-3; `None`: a μ* of 10³ or more, equal to 1e-7),
    /// the relative difference where level 0, and whether it was coarser than 1e-7 where the
    /// cone programs' bracket does not hold the oracle's μ*.
    Compared {
        level: Option<usize>,
        rel: Option<f64>,
        coarse: Option<f64>,
    },
    /// No closure, as the oracle finds too.
    NoClosure,
}

/// The 6 000 grasps, drawn in order from one seed (the draw is sequential; the checks are not).
fn trials() -> Vec<Trial> {
    let egg = egg_grasps();
    let mut rng = SampleRng::seeded(2026);
    (0..6000)
        .map(|trial| {
            let family = trial % 5;
            let k = 3 + (trial / 5) % 3;
            let soft = (trial / 15) % 2 == 1;
            let contacts = grasp(&mut rng, family, k, &egg);
            let torsion = soft.then(|| 0.05 + 0.3 * rng.next());
            let model = torsion.map_or(ContactModel::Point, |t| ContactModel::Soft {
                torsion: t * (contacts.iter().map(|c| c.p[0].abs()).fold(0.0, f64::max) + 1e-3),
            });
            Trial {
                trial,
                family,
                contacts,
                model,
            }
        })
        .collect()
}

/// The least bracket ±tol about μ* that the solver confirms (closure above, none below);
/// above, where the solver's margin is under its tolerance, planner::grasp's squeeze force
/// checked by this test's own arithmetic counts too; below, a closure the solver claims
/// counts only if its forces pass the same check (a margin below the solver's own residual
/// is not evidence).
fn confirmed_bracket(t: &Trial, torsion: Option<f64>, mu: f64, tol: f64) -> bool {
    let contacts = &t.contacts;
    let at = mu * (1.0 + tol);
    let above = margin(contacts, torsion, at).is_some_and(|s| s > 1e-13)
        || certified(contacts, t.model, torsion, at);
    let at = mu * (1.0 - tol);
    let below = solve(contacts, torsion, at)
        .is_some_and(|(s, f)| s <= 1e-12 || !certifies(contacts, torsion, at, &f));
    above && below
}

/// Check one trial against the oracle.
fn check(t: &Trial) -> Outcome {
    let (trial, family, contacts, model) = (t.trial, t.family, &t.contacts, t.model);
    let k = contacts.len();
    let torsion = match model {
        ContactModel::Soft { torsion } => Some(torsion),
        ContactModel::Point => None,
    };
    let fast = least_friction_with(contacts, model);
    let truth = oracle(contacts, torsion);
    match (fast, truth) {
        (Ok((mu, method)), Some(t)) if t < 1e-3 => {
            // μ* (near) 0, e.g. an exact antipodal pair: the margin grows like μ², so the
            // oracle resolves μ* only to ~1e-4; its answer is still an upper bound. The
            // exact searches are at least as good; the cone programs certify their upper
            // bound with a projected force, so they too resolve it only to ~1e-4 there
            let resolution = if method == Method::Conic { 1e-4 } else { 0.0 };
            assert!(
                mu <= t.max(resolution),
                "trial {trial}: μ* {mu} ({method:?}) above the oracle's bound {t}"
            );
            Outcome::NearZero
        }
        (Ok((mu, _)), Some(tr)) if mu < 1e3 => {
            let rel = (mu - tr) / tr;
            // where the margin grows slowly past μ* the bisection resolves μ* only to the
            // solver's tolerance over that slope; then the solver is asked directly whether
            // 1e-7 above μ* is force closure and 1e-7 below is not
            let confirmed = if rel.abs() <= 1e-7 {
                Some(0)
            } else {
                (0..3)
                    .find(|&e| confirmed_bracket(t, torsion, mu, [1e-7, 1e-5, 1e-3][e]))
                    .map(|e| e + 1)
            };
            assert!(
                confirmed.is_some(),
                "trial {trial} (family {family}, {k} contacts, {model:?}): μ* {mu} vs oracle {tr}\n{contacts:?}"
            );
            // the cone programs certify a bracket on both sides (a force above, a twist
            // below); where it holds the oracle's μ* (to the 1e-7 this test asks of the oracle
            // everywhere) and is narrow, the two agree to that bracket, which is what the
            // report states
            let bracketed = || {
                planner::grasp::least_friction_bounds(contacts, model).is_ok_and(|b| {
                    b.method == Method::Conic
                        && b.lower <= tr * (1.0 + 1e-7)
                        && tr <= b.upper * (1.0 + 1e-7)
                        && b.upper - b.lower <= 1e-6 * b.upper
                })
            };
            let coarse = (confirmed > Some(1) && !bracketed()).then_some(mu);
            Outcome::Compared {
                level: confirmed,
                rel: (confirmed == Some(0)).then_some(rel),
                coarse,
            }
        }
        (Ok((mu, _)), None) => {
            assert!(
                mu > 1e3,
                "trial {trial}: μ* {mu} but the oracle finds no closure at 10⁴: {:?} {:?} {contacts:?}",
                planner::grasp::rank(contacts, model),
                margin(contacts, torsion, 1.0)
            );
            Outcome::NoClosure
        }
        (Err(GraspError::NoSqueeze | GraspError::RankDeficient(_)), None) => Outcome::NoClosure,
        (Ok((mu, _)), Some(t)) => {
            assert!((mu - t).abs() <= 1e-7 * t, "trial {trial}: {mu} vs {t}");
            Outcome::Compared {
                level: None,
                rel: None,
                coarse: None,
            }
        }
        (f, t) => panic!("trial {trial}: fast {f:?}, oracle {t:?}\n{model:?} {contacts:?}"),
    }
}

/// Every trial checked, on as many threads as the machine has (the trials are independent;
/// a failing trial's panic fails the test).
fn check_all(trials: &[Trial]) -> Vec<Outcome> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut out: Vec<Option<Outcome>> = (0..trials.len()).map(|_| None).collect();
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|w| {
                scope.spawn(move || {
                    (w..trials.len())
                        .step_by(threads)
                        .map(|i| (i, check(&trials[i])))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        for h in handles {
            let done = h.join().unwrap_or_else(|e| std::panic::resume_unwind(e));
            for (i, o) in done {
                out[i] = Some(o);
            }
        }
    });
    out.into_iter()
        .map(|o| o.expect("every trial checked"))
        .collect()
}

#[test]
fn least_friction_agrees_with_the_conic_oracle() {
    let trials = trials();
    let outcomes = check_all(&trials);
    let (mut compared, mut no_closure, mut near_zero) = (0, 0, 0);
    // agreement: 0 with the bisection to 1e-7, 1/2/3 confirmed directly at ±1e-7/1e-5/1e-3
    let mut by_level = [0usize; 4];
    let mut coarse = Vec::new();
    let (mut worst_low, mut worst_high) = (0.0f64, 0.0f64);
    let mut by_family = [0usize; 5];
    for (t, o) in trials.iter().zip(&outcomes) {
        match *o {
            Outcome::NearZero => near_zero += 1,
            Outcome::NoClosure => no_closure += 1,
            Outcome::Compared {
                level,
                rel,
                coarse: c,
            } => {
                compared += 1;
                if let Some(level) = level {
                    by_level[level] += 1;
                    by_family[t.family] += 1;
                }
                if let Some(rel) = rel {
                    worst_low = worst_low.max(-rel);
                    worst_high = worst_high.max(rel);
                }
                if let Some(mu) = c {
                    coarse.push((t.trial, t.family, t.contacts.len(), mu));
                }
            }
        }
    }
    eprintln!(
        "oracle: {compared} grasps compared (per family {by_family:?}), {near_zero} with μ* ≈ 0, \
         {no_closure} without closure; largest relative difference to the bisection below \
         {worst_low:.2e}, above {worst_high:.2e}; agreement [bisection 1e-7, direct ±1e-7, \
         ±1e-5, ±1e-3]: {by_level:?}; coarser than 1e-7 (trial, family, contacts, μ*): {coarse:?}"
    );
    // only grasps whose margins are below every tolerance, i.e. μ* tiny, may be resolved
    // more coarsely than 1e-7, and few
    assert!(coarse.len() * 100 <= compared, "{coarse:?}");
    assert!(coarse.iter().all(|c| c.3 < 0.01), "{coarse:?}");
    assert!(compared >= 5000, "{compared}");
}
