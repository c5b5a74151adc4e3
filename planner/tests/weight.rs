//! The object's weight (issue 26, item 1): `[object] mass` and `gravity` in the spec; the
//! fingers carry `load + m (g − a)` at every sample of the trajectory, `a` the object's
//! acceleration under the time law; the MuJoCo export gives the object that mass and gravity.

mod common;

use common::{egg_text, plan, with};
use planner::hand::{HandSpec, Weight};

fn egg_with_object(keys: &str) -> HandSpec {
    with(&egg_text(), "[object]", &format!("[object]\n{keys}"))
}

fn spec_error(keys: &str) -> String {
    let text = egg_text().replace("[object]", &format!("[object]\n{keys}"));
    match HandSpec::from_toml(&text, "weight.toml") {
        Ok(_) => panic!("`{keys}` was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_weight_needs_a_positive_mass_and_finite_gravity() {
    let e = spec_error("gravity = [0.0, 0.0, -9.81]");
    assert!(
        e.contains("object gravity") && e.contains("needs `mass`"),
        "{e}"
    );
    for bad in ["0.0", "-1.0", "nan", "inf"] {
        let e = spec_error(&format!("mass = {bad}"));
        assert!(
            e.contains("object mass") && e.contains("positive finite"),
            "{e}"
        );
    }
    let e = spec_error("mass = 1.0\ngravity = [0.0, inf, 0.0]");
    assert!(e.contains("object gravity") && e.contains("finite"), "{e}");
    // a mass alone falls along −z at standard gravity
    let h = egg_with_object("mass = 0.5").hand;
    let w = h.weight.unwrap();
    assert_eq!(
        w.gravity,
        [0.0, 0.0, -planner::hand::spec::STANDARD_GRAVITY]
    );
    assert_eq!(h.static_load(), [0.0, 0.0, -0.5 * 9.806_65]);
}

#[test]
fn the_load_of_weight_and_inertia_is_m_times_g_minus_a() {
    let w = Weight {
        mass: 2.0,
        gravity: [0.0, 0.0, -10.0],
    };
    assert_eq!(w.force(), [0.0, 0.0, -20.0]);
    assert_eq!(w.load_at([1.0, 0.0, -10.0]), [-2.0, 0.0, 0.0]);
    // the backward second difference is exact on a parabola, spaced evenly or not
    use planner::hand::acceleration;
    let x = |t: f64| [1.5 * t * t, -t * t + 3.0 * t, 7.0];
    for t in [[0.0, 0.1, 0.2], [0.3, 0.35, 0.5]] {
        let a = acceleration(t, t.map(x));
        for (got, want) in a.iter().zip([3.0, -2.0, 0.0]) {
            assert!((got - want).abs() < 1e-9, "{a:?}");
        }
    }
    assert_eq!(
        acceleration([0.0, 0.0, 1.0], [[0.0; 3], [1.0; 3], [2.0; 3]]),
        [0.0; 3]
    );
}

#[test]
fn the_fingers_carry_the_weight_and_the_inertia_at_every_sample() {
    let (m, g) = (0.3, [0.0, -2.0, -9.0]);
    let keys = format!("mass = {m}\ngravity = {g:?}");
    let (planner, p) = plan(egg_with_object(&keys)).unwrap();
    let traj = planner.trajectory(&p, 20.0).unwrap();
    let h = &planner.model().hand;
    assert_eq!(
        h.weight,
        Some(Weight {
            mass: m,
            gravity: g
        })
    );
    let s = &traj.samples;
    let mut largest_inertia = 0.0f64;
    for k in 0..s.len() {
        // the commanded forces of the held fingers: internal (summing to zero) plus the load
        let net = (0..s[k].forces.len()).fold([0.0; 3], |acc, i| {
            [0, 1, 2].map(|c| acc[c] + s[k].forces[i][c])
        });
        // the object's acceleration from the samples, as the time law moves it
        let a = if k >= 2 {
            let (h1, h2) = (s[k - 1].time - s[k - 2].time, s[k].time - s[k - 1].time);
            [0, 1, 2].map(|c| {
                let v1 = (s[k - 1].position[c] - s[k - 2].position[c]) / h1;
                let v2 = (s[k].position[c] - s[k - 1].position[c]) / h2;
                2.0 * (v2 - v1) / (h1 + h2)
            })
        } else {
            [0.0; 3]
        };
        largest_inertia = largest_inertia.max(a.iter().fold(0.0f64, |x, v| x.max(v.abs())) * m);
        for c in 0..3 {
            let load = m * (g[c] - a[c]);
            assert!(
                (net[c] + load).abs() < 1e-9 * h.squeeze,
                "sample {k}: net finger force {net:?} against the load {load} (component {c})"
            );
        }
    }
    // the egg's centre barely moves: its inertia is a small part of the load here
    assert!(largest_inertia < 0.05 * m * 9.0, "{largest_inertia}");
}

#[test]
fn a_weight_the_squeeze_cannot_carry_is_refused_with_the_squeeze_that_would() {
    // 0.8 × 9.80665 ≈ 7.8 (26 % of the squeeze of 30): planned with the loaded margin, every
    // commanded force within it
    let (planner, p) = plan(egg_with_object("mass = 0.8")).unwrap();
    let traj = planner.trajectory(&p, 20.0).unwrap();
    assert!(traj.cone_use <= 1.0 / 1.1, "{}", traj.cone_use);
    // the same plan sampled with a squeeze of 18: refused, naming the weight and the squeeze
    let weak = egg_with_object("mass = 0.8");
    let text = egg_text().replace("squeeze = 30", "squeeze = 18");
    let weak18 = HandSpec::from_toml(
        &text.replace("[object]", "[object]\nmass = 0.8"),
        "weight.toml",
    )
    .unwrap();
    assert_eq!(weak.hand.weight, weak18.hand.weight);
    let planner18 = planner::hand::HandPlanner::from_spec(&weak18).unwrap();
    let Err(e) = planner18.trajectory(&p, 20.0) else {
        panic!("a squeeze of 18 carried a weight of 7.8");
    };
    let planner::hand::HandError::Load {
        least: Some(least),
        load,
        ..
    } = e
    else {
        panic!("{e}");
    };
    assert_eq!(load, [0.0, 0.0, -0.8 * 9.806_65]);
    assert!(least > 18.0 && least <= 30.0, "{e}");
    // a weight of 2 (65 %) no gait carries: refused while planning, with the least μ
    let e = plan(egg_with_object("mass = 2.0")).unwrap_err().to_string();
    assert!(
        e.contains("carrying the load") && e.contains("the least μ with which this task plans"),
        "{e}"
    );
}

#[test]
fn the_mujoco_model_gives_the_object_its_mass_and_gravity() {
    let keys = "mass = 0.25\ngravity = [0.0, 0.0, -9.8]\nload = [0.5, 0.0, 0.0]";
    let (planner, p) = plan(egg_with_object(keys)).unwrap();
    let traj = planner.trajectory(&p, 20.0).unwrap();
    let xml = planner::hand::mjcf::model_xml(planner.model(), &traj).unwrap();
    // the external load rides on gravity: m (g + load / m) = m g + load
    assert!(
        xml.contains("gravity=\"2.000000000 0.000000000 -9.800000000\""),
        "{}",
        &xml[..600]
    );
    let object = xml
        .lines()
        .find(|l| l.contains("<geom name=\"object\""))
        .unwrap();
    assert!(object.contains("mass=\"0.250000000\""), "{object}");
}

/// Σ f_i and Σ r_i × f_i of sample `s`'s forces (world), `r_i` the contacts from the centre.
fn net_wrench(planner: &planner::hand::HandPlanner, s: &planner::hand::Sample) -> [f64; 6] {
    let mut w = [0.0; 6];
    for (i, f) in s.forces.iter().enumerate() {
        let lift = s.fingers[i][2] + planner.model().hand.fingers[i].radius;
        let r: [f64; 3] = [0, 1, 2].map(|c| s.tips[i][c] - s.normals[i][c] * lift - s.position[c]);
        let m = [
            r[1] * f[2] - r[2] * f[1],
            r[2] * f[0] - r[0] * f[2],
            r[0] * f[1] - r[1] * f[0],
        ];
        for c in 0..3 {
            w[c] += f[c];
            w[c + 3] += m[c];
        }
    }
    w
}

#[test]
fn an_unplanned_load_is_carried_on_top_of_the_planned_forces_in_proportion_to_the_squeeze() {
    let (planner, p) = plan(egg_with_object("mass = 0.3")).unwrap();
    let traj = planner.trajectory(&p, 20.0).unwrap();
    let extra = [0.2, -0.1, -1.5]; // half the weight more, and a sideways push
    let stiffness = planner.model().hand.stiffness;
    let (mut lifted, mut sets) = (0, std::collections::BTreeSet::new());
    for s in &traj.samples {
        let c = planner.carrying(s, extra).unwrap();
        let (before, after) = (net_wrench(&planner, s), net_wrench(&planner, &c));
        // the extra force is balanced, and no moment is added about the centre
        for k in 0..6 {
            let want = before[k] - if k < 3 { extra[k] } else { 0.0 };
            assert!(
                (after[k] - want).abs() < 1e-9,
                "{k}: {after:?} against {before:?}"
            );
        }
        let pressing: Vec<bool> = s
            .forces
            .iter()
            .map(|f| f.iter().any(|v| *v != 0.0))
            .collect();
        sets.insert(pressing.clone());
        for (i, presses) in pressing.iter().enumerate() {
            let moved = [0, 1, 2].map(|k| c.forces[i][k] - s.forces[i][k]);
            if !presses {
                // a finger that carries no share of the squeeze carries none of the extra load
                assert_eq!(moved, [0.0; 3], "finger {i} at t = {}", s.time);
                lifted += 1;
            }
            for (k, d) in moved.iter().enumerate() {
                let target = s.targets[i][k] + d / stiffness;
                assert!((c.targets[i][k] - target).abs() < 1e-15);
            }
        }
        assert_eq!(planner.carrying(s, [0.0; 3]).unwrap().forces, s.forces);
    }
    let refused = planner.carrying(&traj.samples[0], [0.0, f64::NAN, 0.0]);
    assert!(
        refused.is_err_and(|e| e.to_string().contains("must be finite")),
        "a NaN load is refused"
    );
    // the gait's three- and four-finger grasps were both met
    assert!(lifted > 0 && sets.len() > 1, "{sets:?}");
}
