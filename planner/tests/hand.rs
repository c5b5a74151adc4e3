//! The finger-gaiting task of seed §5, verified by an independent simulation: the object is
//! integrated as a rotation matrix (`Ṙ = ω̂ R`, RK4), not in the planner's Cayley chart, and
//! every fingertip by its own field; contacts, sliding and force closure are checked per segment.

use lie_core::eval::InterpretedSystem;
use lie_core::hand::Hand;
use lie_core::stratified::StratifiedExtension;
use planner::hand::{plan_rotation, HandModel, HandPlan};
use planner::rotation::{distance, hat, mul, rodrigues, Mat3, IDENTITY};
use planner::stratified::Layout;

fn spec(name: &str) -> String {
    format!(
        "{}/../examples/specs/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn plan(hand: Hand) -> Result<(HandModel, HandPlan, Layout), planner::hand::HandError> {
    let sys = hand.system().unwrap();
    let ext = StratifiedExtension::new(&sys, None).unwrap();
    let strata = InterpretedSystem::new(&sys, 1).unwrap();
    let gen = InterpretedSystem::new(&ext.system, 1).unwrap();
    let layout = Layout::new(&sys, &ext);
    let model = HandModel::new(hand);
    let p = plan_rotation(&model, &strata, &gen, &layout, true, &mut |_, _| {})?;
    Ok((model, p, layout))
}

/// Re-simulate the plan's segments on the physical model: the object as a rotation matrix and
/// position, each finger's `(u, v, h)`; check contacts and sliding; return the final pose.
fn verify(model: &HandModel, layout: &Layout, p: &HandPlan) -> (Mat3, f64) {
    let nf = model.hand.fingers.len();
    let mut r = IDENTITY;
    let mut pos = [0.0; 3];
    let mut f: Vec<[f64; 3]> = p.frames[0].fingers.clone();
    let mut worst_mu = 0.0f64;
    for (k, seg) in p.segments.iter().enumerate() {
        let st = &layout.strata[seg.stratum];
        let name = |j: usize| st.fields[j].as_str();
        let before = f.clone();
        // the stratum's fields act on the physical state
        let mut w = [0.0; 3];
        for (j, &u) in seg.u.iter().enumerate() {
            let fld = name(j);
            match fld {
                "tx" | "ty" | "tz" => pos[(fld.as_bytes()[1] - b'x') as usize] += u * seg.duration,
                "rx" | "ry" | "rz" => w[(fld.as_bytes()[1] - b'x') as usize] += u,
                _ => {
                    let i = model
                        .hand
                        .fingers
                        .iter()
                        .position(|g| fld.ends_with(&format!("_{}", g.name)))
                        .unwrap();
                    let c = if fld.starts_with("lift") {
                        2
                    } else if fld.starts_with("slide_u") {
                        0
                    } else {
                        1
                    };
                    f[i][c] += u * seg.duration;
                }
            }
        }
        if w != [0.0; 3] {
            // RK4 on Ṙ = ω̂ R
            let steps = 64;
            let h = seg.duration / steps as f64;
            let wh = hat(w);
            let d = |r: &Mat3| mul(&wh, r);
            for _ in 0..steps {
                let add = |a: &Mat3, b: &Mat3, s: f64| {
                    let mut c = *a;
                    (0..9).for_each(|q| c[q / 3][q % 3] += s * b[q / 3][q % 3]);
                    c
                };
                let k1 = d(&r);
                let k2 = d(&add(&r, &k1, h / 2.0));
                let k3 = d(&add(&r, &k2, h / 2.0));
                let k4 = d(&add(&r, &k3, h));
                let mut s = add(&r, &k1, h / 6.0);
                s = add(&s, &k2, h / 3.0);
                s = add(&s, &k3, h / 3.0);
                r = add(&s, &k4, h / 6.0);
            }
        }
        // the stratum's contacts hold and do not slide
        for &c in &st.contacts {
            let i = c; // constraint i is finger i's contact
            assert!(
                f[i][2].abs() <= 1e-9,
                "segment {k}: finger {i} off the surface: h = {}",
                f[i][2]
            );
            assert_eq!(f[i][..2], before[i][..2], "segment {k}: finger {i} slides");
        }
        // force closure of the stratum's contacts with the chosen μ
        let mut x = vec![0.0; 6 + 3 * nf];
        for (i, fi) in f.iter().enumerate() {
            let s = Hand::finger_state(i);
            x[s..s + 3].copy_from_slice(fi);
            if !st.contacts.contains(&i) {
                x[s + 2] = 1.0; // out of contact
            }
        }
        let mu = model.mu_star(&x).unwrap();
        assert!(mu < model.hand.mu, "segment {k}: μ* = {mu}");
        worst_mu = worst_mu.max(mu);
    }
    (r, worst_mu)
}

#[test]
fn egg_full_turn_in_ten_subsegments() {
    let hand = Hand::from_file(std::path::Path::new(&spec("egg_hand"))).unwrap();
    let (model, p, layout) = plan(hand).unwrap();
    eprintln!(
        "segments {} lifts {} rot err {:e} contact err {:e} mu_max {} times {:?}",
        p.segments.len(),
        p.pieces.iter().map(|q| q.lifts).sum::<usize>(),
        p.rotation_error,
        p.contact_error,
        p.mu_max,
        p.times
    );
    for q in &p.pieces {
        eprintln!("{q:?}");
    }
    let (r, worst_mu) = verify(&model, &layout, &p);
    // full turn: the object is back where it started
    assert!(distance(&r, &IDENTITY) < 1e-6, "{r:?}");
    assert!(
        distance(
            &r,
            &rodrigues([1.0 / 3f64.sqrt(); 3], 2.0 * std::f64::consts::PI)
        ) < 1e-6
    );
    assert!(p.contact_error < 1e-8, "{}", p.contact_error);
    assert!(worst_mu < model.hand.mu && p.min_psi > 0.0);
}
