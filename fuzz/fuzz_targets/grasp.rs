//! Structure-aware grasp files: 2–8 contacts, point or soft, with points and torsions drawn
//! from every scale f64 holds (1e-320 … 1e300, NaN, ±inf, denormals) and normals of any
//! length, read as `strata grasp` reads them and analysed at a friction coefficient (the
//! whole report for one input in 32, the squeeze certificate alone for the rest). Every
//! outcome is an error or a result; and a report or certificate that claims force closure
//! carries forces that this target's own arithmetic accepts: balanced (`Σ f`, `Σ (p − o) × f + τ n` small
//! against the forces and the grasp's size) and each strictly inside its cone. μ*'s bounds are
//! ordered. No run may take 10 s.
#![no_main]

#[path = "cpu_clock.rs"]
mod cpu_clock;
use arbitrary::{Arbitrary, Unstructured};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
struct Grasp {
    soft: Option<(u8, f64)>,
    scale: i16,
    offset: [i8; 3],
    mu: u8,
    contacts: Vec<([i8; 3], [i8; 3], u8)>,
}

fn special(tag: u8, x: f64) -> f64 {
    match tag % 10 {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => 5e-324,
        3 => 1e300,
        4 => 0.0,
        _ => x,
    }
}

fn render(g: &Grasp) -> Option<(String, Vec<([f64; 3], [f64; 3])>, Option<f64>, f64)> {
    let k = g.contacts.len().clamp(0, 8);
    let scale = 10f64.powi(i32::from(g.scale % 320));
    let mut entries = Vec::new();
    let mut contacts = Vec::new();
    for (p, n, tag) in g.contacts.iter().take(k) {
        let p = [0, 1, 2].map(|r| scale * (f64::from(p[r]) / 16.0 + f64::from(g.offset[r])));
        let mut n = n.map(f64::from);
        let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if tag % 4 != 0 && l > 0.0 {
            n = n.map(|v| v / l);
        }
        let p = if tag % 7 == 0 { p.map(|v| special(*tag, v)) } else { p };
        entries.push(format!(
            "{{\"p\": [{:e}, {:e}, {:e}], \"n\": [{:e}, {:e}, {:e}]}}",
            p[0], p[1], p[2], n[0], n[1], n[2]
        ));
        contacts.push((p, n));
    }
    let torsion = g.soft.map(|(t, x)| special(t, x.abs() * scale));
    let model = match torsion {
        Some(t) => format!("\"model\": \"soft\", \"torsion\": {t:e}"),
        None => "\"model\": \"point\"".into(),
    };
    let text = format!("{{{model}, \"contacts\": [{}]}}", entries.join(", "));
    Some((text, contacts, torsion, 0.05 + f64::from(g.mu) / 64.0))
}

fn verify(
    c: &[([f64; 3], [f64; 3])],
    torsion: Option<f64>,
    mu: f64,
    forces: &[Vec<f64>],
) -> Result<(), String> {
    let k = c.len() as f64;
    let o = [0, 1, 2].map(|r| c.iter().map(|(p, _)| p[r] / k).sum::<f64>());
    let size = c
        .iter()
        .map(|(p, _)| (p[0] - o[0]).hypot(p[1] - o[1]).hypot(p[2] - o[2]))
        .fold(0.0, f64::max);
    let (mut force, mut moment, mut total) = ([0.0f64; 3], [0.0f64; 3], 0.0);
    for ((p, n_out), f) in c.iter().zip(forces) {
        let fv = [f[0], f[1], f[2]];
        let tau = f.get(3).copied().unwrap_or(0.0);
        let n = n_out.map(|v| -v);
        let fn_ = fv[0] * n[0] + fv[1] * n[1] + fv[2] * n[2];
        let ft = [0, 1, 2].map(|r| fv[r] - fn_ * n[r]);
        let ft = ft[0].hypot(ft[1]).hypot(ft[2]);
        let used = ft.hypot(torsion.map_or(0.0, |g| tau / g));
        if !(fn_ > 0.0 && mu * fn_ > used) {
            return Err(format!("outside its cone: {fn_} {used} at μ {mu}"));
        }
        let q = [0, 1, 2].map(|r| (p[r] - o[r]) / size);
        let arm = [
            q[1] * fv[2] - q[2] * fv[1],
            q[2] * fv[0] - q[0] * fv[2],
            q[0] * fv[1] - q[1] * fv[0],
        ];
        for r in 0..3 {
            force[r] += fv[r];
            moment[r] += arm[r] + tau / size * n[r];
        }
        total += fv[0].hypot(fv[1]).hypot(fv[2]) + tau.abs() / size;
    }
    let norm = |v: [f64; 3]| v[0].hypot(v[1]).hypot(v[2]);
    if norm(force) <= 1e-9 * total && norm(moment) <= 1e-9 * total {
        Ok(())
    } else {
        Err(format!("unbalanced {force:?} {moment:?}"))
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(g) = Grasp::arbitrary(&mut Unstructured::new(data)) else {
        return;
    };
    let Some((text, contacts, torsion, mu)) = render(&g) else {
        return;
    };
    let t0 = cpu_clock::thread_seconds();
    let Ok(file) = planner::grasp::document::GraspFile::parse(&text) else {
        return;
    };
    if g.mu % 32 == 0 {
        // the whole report, μ* included (10–30 cone programs), for one input in 32
        if let Ok(report) = file.analyse(Some(mu)) {
            if let (Some(lo), Some(hi)) = (report.mu_star_lower, report.mu_star) {
                assert!(lo <= hi && lo >= 0.0, "{lo} {hi}");
            }
            if report.force_closure == Some(true) {
                let checked = verify(&contacts, torsion, mu, &report.forces);
                assert!(checked.is_ok(), "{checked:?}\n{text}\n{report:?}");
            }
        }
    } else if let Ok((cs, model)) = file.contacts() {
        // the certificate alone: the squeeze at μ, checked where it claims closure
        if let Ok(cert) = planner::grasp::squeeze(&cs, model, mu) {
            if cert.holds() {
                let forces: Vec<Vec<f64>> = cert
                    .forces
                    .iter()
                    .map(|f| {
                        let mut v = f.force.to_vec();
                        if torsion.is_some() {
                            v.push(f.torsion);
                        }
                        v
                    })
                    .collect();
                let checked = verify(&contacts, torsion, mu, &forces);
                assert!(checked.is_ok(), "{checked:?}\n{text}\n{cert:?}");
            }
        }
    }
    let used = cpu_clock::thread_seconds() - t0;
    assert!(used < 10.0, "a grasp took {used:.2} s of CPU time");
});
