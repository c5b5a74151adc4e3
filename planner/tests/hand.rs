//! The finger-gaiting task of seed §5, verified by an independent simulation: the object is
//! integrated as a rotation matrix (`Ṙ = R ω̂`, body angular velocity, RK4), not in the
//! planner's Cayley chart, and every fingertip by its own field; contacts, sliding and force
//! closure are checked per segment. That simulation is of point fingers (the spec's fingertip
//! `radius` set to 0); the rolling of fingertips with a radius is checked on its own, against
//! the no-slip condition.

mod common;

use common::{egg_text, plan, point_egg, spec, with};
use nalgebra::Matrix3;
use planner::hand::{Hand, HandModel, HandPlan, HandSpec};
use planner::rotation::{distance, hat, rodrigues, Rotation};
use planner::stratified::Layout;

/// Re-simulate the plan's segments on the physical model: the object as a rotation matrix and
/// position, each finger's `(u, v, h)`; check contacts and sliding; return the final pose, the
/// largest μ* and the rotation path (the angle each segment turns the object by, summed).
fn verify(model: &HandModel, layout: &Layout, p: &HandPlan) -> (Rotation, f64, f64) {
    let nf = model.hand.fingers.len();
    let mut r = Matrix3::<f64>::identity();
    let mut pos = [0.0; 3];
    let mut f: Vec<[f64; 3]> = p.frames[0].fingers.clone();
    let mut worst_mu = 0.0f64;
    let mut path = 0.0;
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
            let r0 = r;
            // RK4 on Ṙ = ω̂ R
            let steps = 64;
            let h = seg.duration / steps as f64;
            let wh = hat(w);
            let d = |r: &Matrix3<f64>| r * wh;
            for _ in 0..steps {
                let add = |a: &Matrix3<f64>, b: &Matrix3<f64>, s: f64| a + b * s;
                let k1 = d(&r);
                let k2 = d(&add(&r, &k1, h / 2.0));
                let k3 = d(&add(&r, &k2, h / 2.0));
                let k4 = d(&add(&r, &k3, h));
                let mut s = add(&r, &k1, h / 6.0);
                s = add(&s, &k2, h / 3.0);
                s = add(&s, &k3, h / 3.0);
                r = add(&s, &k4, h / 6.0);
            }
            // the angle of Rᵀ_0 R (each segment turns by less than π here)
            let d = r0.transpose() * r;
            let tr = d.trace();
            path += (0.5 * (tr - 1.0)).clamp(-1.0, 1.0).acos();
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
        let mu = model
            .mu_star(&mut planner::hand::HandData::new(), &x)
            .unwrap();
        assert!(mu < model.hand.mu, "segment {k}: μ* = {mu}");
        worst_mu = worst_mu.max(mu);
    }
    (Rotation::from_matrix_unchecked(r), worst_mu, path)
}

#[test]
fn egg_full_turn_in_ten_subsegments() {
    let hand = HandSpec::from_toml(&point_egg(), "egg.toml").unwrap();
    let (planner, p) = plan(hand).unwrap();
    let (model, layout) = (planner.model(), planner.layout());
    let (r, worst_mu, path) = verify(model, layout, &p);
    // the object follows the task's turn, all rotation inputs at once (seed §5: no brackets
    // are needed, so the real inputs are the fictitious ones), not one axis at a time
    let turn = 2.0 * std::f64::consts::PI;
    assert!((path - turn).abs() < 1e-6, "rotation path {path}");
    assert!((p.rotation_path - path).abs() < 1e-6, "{}", p.rotation_path);
    // full turn: the object is back where it started
    assert!(distance(&r, &Rotation::identity()) < 1e-6, "{r:?}");
    assert!(
        distance(
            &r,
            &rodrigues([1.0 / 3f64.sqrt(); 3], 2.0 * std::f64::consts::PI)
        ) < 1e-6
    );
    assert!(p.contact_error < 1e-8, "{}", p.contact_error);
    assert!(worst_mu < model.hand.mu && p.min_psi > 0.0);
}

#[test]
fn a_second_hand_from_its_spec_alone() {
    // three soft fingers (spherical joint + prismatic link) on an ellipsoid
    let text = std::fs::read_to_string(spec("ellipsoid_hand")).unwrap();
    // point fingers for the independent simulation (the rolling is checked in robot.rs)
    let hand = with(&text, "radius = 0.02", "radius = 0.0");
    assert_eq!(hand.hand.fingers.len(), 3);
    let task = hand.hand.task.unwrap();
    let (planner, p) = plan(hand).unwrap();
    let (model, layout) = (planner.model(), planner.layout());
    let (r, worst_mu, _) = verify(model, layout, &p);
    let goal = rodrigues(task.axis, task.angle);
    assert!(distance(&r, &goal) < 1e-6, "{r:?}");
    assert!(p.contact_error < 1e-8);
    assert!(worst_mu < model.hand.mu);
    // while a finger is lifted only two soft fingers hold the object
    assert!(p
        .segments
        .iter()
        .any(|s| layout.strata[s.stratum].contacts.len() == 2));
}

#[test]
fn a_hand_that_cannot_reach_is_refused() {
    let hand = with(
        &egg_text(),
        "parameters = { l = 1.2 }",
        "parameters = { l = 0.5 }",
    );
    let e = plan(hand).unwrap_err().to_string();
    assert!(
        e.contains("finger `f1` cannot reach") && e.contains("distance"),
        "{e}"
    );
}

#[test]
fn a_task_that_loses_force_closure_names_the_least_mu_that_plans() {
    let hand = with(&point_egg(), "mu = 0.7", "mu = 0.5");
    let e = plan(hand).unwrap_err();
    let planner::hand::HandError::Friction {
        least: Some(least), ..
    } = e
    else {
        panic!("{e}");
    };
    let text = e.to_string();
    assert!(
        text.contains("force closure is lost")
            && text.contains(&format!(
                "the least μ with which this task plans with safety factor 1.1 is {least}"
            )),
        "{text}"
    );
    // with the suggested μ, as printed, the task plans (and keeps force closure throughout)
    let printed: f64 = format!("{least}").parse().unwrap();
    let hand = with(&point_egg(), "mu = 0.7", &format!("mu = {printed}"));
    let (planner, p) = plan(hand).unwrap();
    let (model, layout) = (planner.model(), planner.layout());
    let (_, worst_mu, _) = verify(model, layout, &p);
    // … and every grasp holds with μ / safety: the margin the plan keeps
    assert!(worst_mu * 1.1 < printed && p.min_psi > 0.0, "{worst_mu}");
    // 1 % less is refused, and asks for the same μ
    let hand = with(
        &point_egg(),
        "mu = 0.7",
        &format!("mu = {}", 0.99 * printed),
    );
    match plan(hand) {
        Err(planner::hand::HandError::Friction { least: l, .. }) => assert_eq!(l, Some(least)),
        other => panic!("{:?}", other.map(|_| ())),
    }
}

#[test]
fn too_little_friction_at_the_start_is_refused_with_the_least_mu() {
    let hand = with(&point_egg(), "mu = 0.7", "mu = 0.05");
    let e = plan(hand).unwrap_err().to_string();
    assert!(
        e.contains("force closure is lost at the start")
            && e.contains(
                "the least μ with which this task plans with safety factor 1.1 is 0.5246"
            ),
        "{e}"
    );
}

#[test]
fn every_grasp_keeps_the_friction_safety_factor() {
    // the default factor 1.1: every grasp visited holds with μ / 1.1 (checked independently)
    let hand = HandSpec::from_toml(&point_egg(), "egg.toml").unwrap();
    assert_eq!(hand.hand.safety, 1.1);
    let (planner, p) = plan(hand).unwrap();
    let (_, worst_mu, _) = verify(planner.model(), planner.layout(), &p);
    assert!(
        worst_mu < 0.7 / 1.1 && (p.mu_max - worst_mu).abs() < 1e-9,
        "{worst_mu}"
    );
    // with μ = 0.5 and no margin (safety = 1) the plan goes closer to the cone than μ / 1.1 …
    let mu = 0.5;
    let hand = with(
        &point_egg(),
        "mu = 0.7",
        &format!("mu = {mu}\nsafety = 1.0"),
    );
    let (planner, p) = plan(hand).unwrap();
    let (_, worst_mu, _) = verify(planner.model(), planner.layout(), &p);
    assert!(worst_mu > mu / 1.1 && worst_mu < mu, "{worst_mu}");
    // … which the margin refuses, naming the least μ that keeps it
    let hand = with(&point_egg(), "mu = 0.7", &format!("mu = {mu}"));
    let e = plan(hand).unwrap_err().to_string();
    assert!(
        e.contains("the least μ with which this task plans with safety factor 1.1 is 0.5246"),
        "{e}"
    );
    // and the error without a factor names the plain least μ
    let hand = with(&point_egg(), "mu = 0.7", "mu = 0.45\nsafety = 1.0");
    let e = plan(hand).unwrap_err().to_string();
    assert!(
        e.contains("the least μ with which this task plans is 0.4769"),
        "{e}"
    );
}

#[test]
fn a_ray_that_misses_the_object_is_refused() {
    // a finger whose nominal ray points straight up meets the egg only at the chart's pole
    let text = egg_text();
    let hand = with(
        &text,
        "ray = [0.707107, 0.707107, 0.0]",
        "ray = [0.0, 0.0, 1.0]",
    );
    let e = plan(hand).unwrap_err().to_string();
    assert!(e.contains("ray of finger `f1`"), "{e}");
}

#[test]
fn hand_spec_errors_say_where() {
    let text = egg_text();
    let cases = [
        (
            "kinematics = \"seed3\"\nbase = [1.697056",
            "kinematics = \"seed4\"\nbase = [1.697056",
            "unknown kinematics `seed4`",
        ),
        (
            "model = \"point\"",
            "model = \"rolling\"",
            "unknown model `rolling`",
        ),
        (
            "\"1.5 * sin(u)\"]",
            "\"1.5 * sin(u)\", \"0\"]",
            "needs 3 components",
        ),
        (
            "\"1.5 * sin(u)\"]",
            "\"1.5 * sin(w)\"]",
            "object surface, component 3",
        ),
        ("mu = 0.7", "mu = -1.0", "contact mu"),
        (
            "mu = 0.7",
            "mu = 0.7\nsafety = 0.9",
            "contact safety, must be in [1, 100]",
        ),
        (
            "l * cos(t2) + l * cos(t2 - t3)",
            "l * cos(t2) + l * cos(t2 - t4)",
            "kinematics `seed3` tip, component 3",
        ),
    ];
    for (old, new, want) in cases {
        assert!(text.contains(old), "{old}");
        let e = HandSpec::from_toml(&text.replace(old, new), "egg.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("egg.toml: ") && e.contains(want),
            "{want}: {e}"
        );
    }
}

#[test]
fn bottom_stratum_motions_satisfy_the_grasp_constraint() {
    // seed eq. 16, J_h θ̇ = Gᵀ V: while all fingers touch, a rigid motion of the object moves
    // every fingertip with the contact point it touches (joint rates by finite differences of
    // the inverse kinematics; Gᵀ V from the grasp map)
    use planner::grasp::grasp_map;
    let hand = HandSpec::from_toml(&point_egg(), "egg.toml").unwrap();
    let model = HandModel::from_spec(&hand);
    let nf = model.hand.fingers.len();
    let mut x = vec![0.0; 6 + 3 * nf];
    for i in 0..nf {
        let uv = model
            .nominal_contact(i, &Rotation::identity(), None)
            .unwrap();
        let s = Hand::finger_state(i);
        x[s..s + 2].copy_from_slice(&uv);
    }
    let r0 = rodrigues([0.6, 0.0, 0.8], 0.4);
    // object body twist V = (v, ω); the state moves by the bottom-stratum fields: spatial
    // velocity R v, body angular velocity ω (R = R_0 cay(q))
    let (v, w): ([f64; 3], [f64; 3]) = ([0.1, -0.2, 0.05], [0.3, 0.1, -0.4]);
    let vs = planner::rotation::apply(&r0, v);
    let ws = w;
    let dt = 1e-6;
    let step = |sign: f64| {
        let mut y = x.clone();
        for k in 0..3 {
            y[k] += sign * dt * vs[k];
        }
        let q = planner::rotation::cayley_inv(&rodrigues(
            ws.map(|c| c / (ws[0] * ws[0] + ws[1] * ws[1] + ws[2] * ws[2]).sqrt()),
            sign * dt * (ws[0] * ws[0] + ws[1] * ws[1] + ws[2] * ws[2]).sqrt(),
        ))
        .unwrap();
        y[3..6].copy_from_slice(&q);
        y
    };
    let (xp, xm) = (step(1.0), step(-1.0));
    let contacts = model.contacts(&x);
    let g = grasp_map(&contacts);
    let twist = nalgebra::DVector::from_vec(vec![v[0], v[1], v[2], w[0], w[1], w[2]]);
    let gt_v = g.transpose() * twist; // contact-point velocities, object frame
    for i in 0..nf {
        let th = model
            .inverse(i, model.tip_world(&x, &r0, i), None, "test")
            .unwrap();
        let thp = model
            .inverse(i, model.tip_world(&xp, &r0, i), Some(&th), "test")
            .unwrap();
        let thm = model
            .inverse(i, model.tip_world(&xm, &r0, i), Some(&th), "test")
            .unwrap();
        let rate: Vec<f64> = thp
            .iter()
            .zip(&thm)
            .map(|(a, b)| (a - b) / (2.0 * dt))
            .collect();
        let jh = model.hand_jacobian(i, &th) * nalgebra::DVector::from_vec(rate);
        let expect = planner::rotation::apply(&r0, [gt_v[3 * i], gt_v[3 * i + 1], gt_v[3 * i + 2]]);
        for k in 0..3 {
            assert!(
                (jh[k] - expect[k]).abs() < 1e-6,
                "finger {i}: {jh:?} vs {expect:?}"
            );
        }
        // the contact frame is orthonormal with the outward normal last
        let (p, f) = model.contact_frame(&x, i);
        assert!((p[0] - contacts[i].p[0]).abs() < 1e-15);
        assert!((f[(0, 2)] + contacts[i].n[0]).abs() < 1e-12);
    }
}

#[test]
fn eight_larger_steps_would_drag_a_link_into_the_egg_and_are_refused() {
    // 45° per subsegment: the fingers ride the egg so far from their nominal contacts that
    // f4's second link would enter it — the clearance check refuses the plan, saying where
    // (with 7 or fewer, a fingertip rides out of its finger's reach, refused likewise)
    let hand = with(&point_egg(), "subsegments = 10", "subsegments = 8");
    let e = plan(hand).unwrap_err().to_string();
    assert!(
        e.contains("finger `f4`")
            && e.contains("in subsegment 2")
            && e.contains("link 2 inside the object"),
        "{e}"
    );
}

#[test]
fn joint_limits_are_kept_or_the_plan_is_refused_naming_the_joint() {
    let text = egg_text();
    let joints = "joints = [\"t1\", \"t2\", \"t3\"]";
    // generous limits: the egg plans, and every configuration of its joint trajectory keeps them
    let wide = with(
        &text,
        joints,
        &format!("{joints}\nlimits = [[-3.2, 3.2], [-0.5, 3.0], [-3.0, 0.5]]"),
    );
    let (planner, p) = plan(wide).unwrap();
    let traj = planner.trajectory(&p, 50.0).unwrap();
    let csv = planner::hand::report::joints_csv(&planner, &p, &traj);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), traj.samples.len() + 1);
    assert!(
        lines[0].starts_with("time,t,segment,stratum,role,f1.t1,f1.t2,f1.t3,f2.t1"),
        "{}",
        lines[0]
    );
    // the time law: rest-to-rest moves at 1 rad/s and 4 rad/s², 0.1 s at every lift and place
    let times: Vec<f64> = lines[1..]
        .iter()
        .map(|r| r.split(',').next().unwrap().parse().unwrap())
        .collect();
    let rests = p
        .segments
        .iter()
        .filter(|s| s.role != planner::stratified::Role::Flow)
        .count();
    assert!(times.windows(2).all(|w| w[1] >= w[0]));
    assert!(times[times.len() - 1] >= 0.1 * rests as f64);
    // every segment end is a sample, with the frame's joints
    for (k, f) in p.frames.iter().enumerate().skip(1) {
        let last = traj
            .samples
            .iter()
            .rev()
            .find(|s| s.segment == Some(k - 1))
            .unwrap();
        for (a, b) in last.joints.iter().flatten().zip(f.joints.iter().flatten()) {
            assert!((a - b).abs() < 1e-7, "segment {k}: {a} vs {b}");
        }
    }
    // the joint columns (velocities, torques and servo targets follow them)
    let joint_columns: usize = p.frames[0].joints.iter().map(Vec::len).sum();
    for row in &lines[1..] {
        for (k, v) in row.split(',').skip(5).take(joint_columns).enumerate() {
            let v: f64 = v.parse().unwrap();
            let (lo, hi) = [(-3.2, 3.2), (-0.5, 3.0), (-3.0, 0.5)][k % 3];
            assert!(lo <= v && v <= hi, "{row}");
        }
    }
    // limits the egg's elbows leave (|t3| reaches 1.54 at the start): refused, naming the joint
    let tight = with(
        &text,
        joints,
        &format!("{joints}\nlimits = [[-3.2, 3.2], [-0.5, 3.0], [-1.0, 1.0]]"),
    );
    let e = plan(tight).unwrap_err().to_string();
    assert!(
        e.contains("joint `t3`") && e.contains("outside its limits [-1, 1]"),
        "{e}"
    );
    // and malformed limits are spec errors that say where
    for (bad, says) in [
        (
            "limits = [[0.0, 1.0]]",
            "needs one [low, high] per joint (3), got 1",
        ),
        (
            "limits = [[1.0, 0.0], [0.0, 1.0], [0.0, 1.0]]",
            "limits of `t1`",
        ),
    ] {
        let e = HandSpec::from_toml(
            &text.replace(joints, &format!("{joints}\n{bad}")),
            "egg.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains(says) && e.contains("kinematics `seed3`"), "{e}");
    }
}
