//! Every squeeze certificate `strata grasp --mu` prints verifies independently (issue 23):
//! over random grasps of 2–12 contacts, point and soft (torsion 1e-300 … 1e3), at scales
//! 1e-200 … 1e200 and off the origin, the report of [`GraspFile::analyse`] — the code path
//! the command prints — is checked by this file's own arithmetic: where it claims force
//! closure at μ, its forces balance (`Σ f = 0`, `Σ (p − o) × f + τ n = 0`, relative to the
//! forces and the grasp's size) and each lies strictly inside its cone
//! (`μ f_n > ‖(f_t, τ/γ)‖`); where it claims none, μ is at most the reported μ*. And μ* is
//! scale-invariant, and never larger for soft contacts than for point ones.

use planner::grasp::document::{GraspFile, GraspReport};
use proptest::prelude::*;

/// A contact: point and outward unit normal, as in the grasp file.
type Entry = ([f64; 3], [f64; 3]);

fn unit(theta: f64, phi: f64) -> [f64; 3] {
    [phi.sin() * theta.cos(), phi.sin() * theta.sin(), phi.cos()]
}

/// Contacts on an ellipsoid with axes `ax` (outward normals), moved by `offset`, times `scale`.
fn contacts(angles: &[(f64, f64)], ax: [f64; 3], scale: f64, offset: [f64; 3]) -> Vec<Entry> {
    angles
        .iter()
        .map(|&(t, p)| {
            let u = unit(t, p);
            let q = [0, 1, 2].map(|j| ax[j] * u[j]);
            let g = [0, 1, 2].map(|j| q[j] / (ax[j] * ax[j]));
            let l = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
            (
                [0, 1, 2].map(|j| scale * (q[j] + offset[j])),
                g.map(|v| v / l),
            )
        })
        .collect()
}

fn grasp_json(c: &[Entry], torsion: Option<f64>) -> String {
    let entries: Vec<String> = c
        .iter()
        .map(|(p, n)| {
            format!(
                "{{\"p\": [{:e}, {:e}, {:e}], \"n\": [{:e}, {:e}, {:e}]}}",
                p[0], p[1], p[2], n[0], n[1], n[2]
            )
        })
        .collect();
    let model = match torsion {
        Some(t) => format!("\"model\": \"soft\", \"torsion\": {t:e}"),
        None => "\"model\": \"point\"".into(),
    };
    format!("{{{model}, \"contacts\": [{}]}}", entries.join(", "))
}

fn analyse(c: &[Entry], torsion: Option<f64>, mu: Option<f64>) -> Option<GraspReport> {
    let file = GraspFile::parse(&grasp_json(c, torsion)).unwrap();
    file.analyse(mu).ok()
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(v: [f64; 3]) -> f64 {
    v[0].hypot(v[1]).hypot(v[2])
}

/// This test's own check of a certificate: balance relative to the forces' size (and the
/// grasp's for moments), every force strictly inside its cone. `Err` says what fails.
fn verify(c: &[Entry], torsion: Option<f64>, mu: f64, forces: &[Vec<f64>]) -> Result<(), String> {
    let k = c.len() as f64;
    let o = [0, 1, 2].map(|r| c.iter().map(|(p, _)| p[r] / k).sum::<f64>());
    let size = c
        .iter()
        .map(|(p, _)| norm([0, 1, 2].map(|r| p[r] - o[r])))
        .fold(0.0, f64::max);
    let (mut force, mut moment, mut total) = ([0.0; 3], [0.0; 3], 0.0);
    for (i, ((p, n_out), f)) in c.iter().zip(forces).enumerate() {
        let fv = [f[0], f[1], f[2]];
        let tau = f.get(3).copied().unwrap_or(0.0);
        let n_in = n_out.map(|v| -v);
        let fn_ = fv[0] * n_in[0] + fv[1] * n_in[1] + fv[2] * n_in[2];
        let ft = norm([0, 1, 2].map(|r| fv[r] - fn_ * n_in[r]));
        let twist = torsion.map_or(0.0, |g| tau / g);
        let used = ft.hypot(twist);
        if !(fn_ > 0.0 && mu * fn_ > used) {
            return Err(format!(
                "contact {}: f_n {fn_:e}, |(f_t, τ/γ)| {used:e}, μ f_n {:e}",
                i + 1,
                mu * fn_
            ));
        }
        let arm = cross([0, 1, 2].map(|r| (p[r] - o[r]) / size), fv);
        for r in 0..3 {
            force[r] += fv[r];
            moment[r] += arm[r] + tau / size * n_in[r];
        }
        total += norm(fv) + tau.abs() / size;
    }
    if norm(force) > 1e-9 * total || norm(moment) > 1e-9 * total {
        return Err(format!(
            "unbalanced: force {force:?}, moment {moment:?} of {total:e}"
        ));
    }
    Ok(())
}

/// Contact angles on the ellipsoid, its axes, the decimal exponent of the scale, the offset.
type Drawn = (Vec<(f64, f64)>, [f64; 3], f64, [f64; 3]);

fn grasp_strategy() -> impl Strategy<Value = Drawn> {
    (
        prop::collection::vec((0.0..std::f64::consts::TAU, 0.15..2.99f64), 2..12),
        [0.3..1.5f64, 0.3..1.5f64, 0.3..1.5f64],
        -200.0..200.0f64,
        [-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64],
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 160, .. ProptestConfig::default() })]

    #[test]
    fn every_printed_certificate_verifies(
        (angles, ax, exp, offset) in grasp_strategy(),
        soft in prop::option::of(-300.0..3.0f64),
        mu in 0.05..2.0f64,
    ) {
        let scale = 10f64.powf(exp);
        let torsion = soft.map(|e| 10f64.powf(e) * scale);
        let c = contacts(&angles, ax, scale, offset);
        let Some(r) = analyse(&c, torsion, Some(mu)) else { return Ok(()) };
        match r.force_closure {
            Some(true) => {
                prop_assert!(verify(&c, torsion, mu, &r.forces).is_ok(),
                    "{:?}", verify(&c, torsion, mu, &r.forces));
                // closure claimed at μ: μ* must not say otherwise
                prop_assert!(r.mu_star.is_some_and(|m| m <= mu * (1.0 + 1e-9)), "{:?}", r.mu_star);
            }
            _ => {
                // no closure claimed: μ is at most μ* (up to the bracket's width)
                if let Some(m) = r.mu_star {
                    prop_assert!(mu <= m * (1.0 + 1e-6), "μ {mu} above μ* {m} without a certificate");
                }
            }
        }
    }

    #[test]
    fn mu_star_is_scale_free_and_soft_never_needs_more(
        (angles, ax, exp, offset) in grasp_strategy(),
        t in -300.0..3.0f64,
    ) {
        let scale = 10f64.powf(exp);
        let at_one = analyse(&contacts(&angles, ax, 1.0, offset), None, None);
        let scaled = analyse(&contacts(&angles, ax, scale, offset), None, None);
        let (Some(a), Some(b)) = (at_one, scaled) else { return Ok(()) };
        // the same μ* at every scale, as certified brackets: they overlap, and where both are
        // resolved to 1e-9 they agree to 1e-6
        let bracket = |r: &GraspReport| Some((r.mu_star_lower?, r.mu_star?));
        match (bracket(&a), bracket(&b)) {
            (Some((la, ha)), Some((lb, hb))) => {
                prop_assert!(la <= hb * (1.0 + 1e-9) && lb <= ha * (1.0 + 1e-9),
                    "[{la}, {ha}] vs [{lb}, {hb}] at scale {scale:e}");
                if ha - la <= 1e-9 * ha && hb - lb <= 1e-9 * hb {
                    prop_assert!((ha - hb).abs() <= 1e-6 * ha.max(1e-9), "{ha} vs {hb} at scale {scale:e}");
                }
            }
            (x, y) => prop_assert_eq!(x.is_some(), y.is_some()),
        }
        let soft = analyse(&contacts(&angles, ax, scale, offset), Some(10f64.powf(t) * scale), None);
        // μ*(soft) ≤ μ*(point), as certified brackets: the soft lower end never above the
        // point's μ*, and a soft bracket resolved to 1e-9 below it too
        let soft = soft.and_then(|s| Some((s.mu_star_lower?, s.mu_star?)));
        if let (Some(p), Some((lo, hi))) = (b.mu_star, soft) {
            prop_assert!(lo <= p * (1.0 + 1e-9), "soft bracket [{lo}, {hi}] above point {p}");
            if hi - lo <= 1e-9 * hi {
                prop_assert!(hi <= p * (1.0 + 1e-7), "soft {hi} above point {p}");
            }
        }
    }
}

#[test]
fn soft_mu_star_falls_as_the_torsion_grows() {
    // a whole-hand grasp: six contacts in three patches of an ellipsoid
    let angles: Vec<(f64, f64)> = (0..6)
        .map(|i| (2.1 * (i % 3) as f64 + 0.2 * i as f64, 1.2 + 0.15 * i as f64))
        .collect();
    let c = contacts(&angles, [1.0, 0.6, 0.4], 1.0, [0.1, 0.1, 0.1]);
    let point = analyse(&c, None, None).unwrap().mu_star.unwrap();
    let mut last = point * (1.0 + 1e-9);
    for e in [
        -300, -200, -100, -50, -20, -12, -8, -5, -3, -2, -1, 0, 1, 2, 3,
    ] {
        let t = 10f64.powi(e);
        let m = analyse(&c, Some(t), None).unwrap().mu_star.unwrap();
        assert!(
            m > 0.0 && m <= last * (1.0 + 1e-7),
            "torsion {t:e}: {m} after {last}"
        );
        last = m;
    }
    // at 5e-324 (the least f64) too
    let m = analyse(&c, Some(5e-324), None).unwrap().mu_star.unwrap();
    assert!(m > 0.0 && m <= point * (1.0 + 1e-9), "{m} vs {point}");
}
