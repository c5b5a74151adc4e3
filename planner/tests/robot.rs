//! From plan to robot: collision-free inverse kinematics branches, fingertips that roll, the
//! sampled joint trajectory with its commanded squeeze, and the MuJoCo export's checks.

mod common;

use common::{egg_text, plan, point_egg, with};
use planner::hand::{Hand, HandModel, HandPlanner, HandSpec};
use planner::rotation::rodrigues;

#[test]
fn the_inverse_kinematics_branch_keeps_every_link_out_of_the_object() {
    let text = egg_text();
    let (planner, p) = plan(HandSpec::from_toml(&text, "egg.toml").unwrap()).unwrap();
    let model = planner.model();
    // every frame's links clear the egg (checked again here, by the model's own distance)
    assert!(p.clearance.iter().all(|&c| c > 0.02), "{:?}", p.clearance);
    for f in &p.frames {
        for (i, th) in f.joints.iter().enumerate() {
            assert!(model.clearance(i, th, &f.r, f.p).0 >= p.clearance[i] - 1e-12);
        }
    }
    // the spec's guess alone leads Newton to the elbow-down branch: followed along the same
    // fingertip path, its second link passes through the egg (f1 and f2 at least)
    let state = |f: &planner::hand::Frame| {
        let mut x = vec![0.0; 6 + 3 * f.fingers.len()];
        x[..3].copy_from_slice(&f.p);
        for (i, u) in f.fingers.iter().enumerate() {
            x[Hand::finger_state(i)..Hand::finger_state(i) + 3].copy_from_slice(u);
        }
        x
    };
    for i in 0..2 {
        let mut th = model.hand.fingers[i].guess.clone().unwrap();
        let mut deepest = f64::INFINITY;
        for f in &p.frames {
            let target = model.tip_world(&state(f), &f.r, i);
            th = model.inverse(i, target, Some(&th), "test").unwrap();
            deepest = deepest.min(model.clearance(i, &th, &f.r, f.p).0);
        }
        assert!(
            deepest < -0.03,
            "finger {i}: elbow down clears by {deepest}"
        );
    }
    // limits that leave only the elbow-down branch (clear at the start, not along the motion):
    // refused, naming the finger, the link and where
    let joints = "joints = [\"t1\", \"t2\", \"t3\"]";
    let down = with(
        &text,
        joints,
        &format!("{joints}\nlimits = [[-3.2, 3.2], [0.5, 3.0], [0.5, 3.0]]"),
    );
    let Err(e) = plan(down).map(|_| ()) else {
        panic!("the elbow-down branch planned");
    };
    let e = e.to_string();
    assert!(
        e.contains("finger `f2`")
            && e.contains("in subsegment 2")
            && e.contains("link 2 inside the object"),
        "{e}"
    );
}

#[test]
fn fingers_that_touch_each_other_are_refused() {
    let text = egg_text();
    let plan_ok = plan(HandSpec::from_toml(&text, "egg.toml").unwrap())
        .unwrap()
        .1;
    // the egg's fingers stay well apart (their links, not just their tips)
    assert!(plan_ok.finger_distance > 1.0, "{}", plan_ok.finger_distance);
    // a second finger below the first, on the same ray: both tips on one point
    let f2 = "base = [-1.697056, 1.697056, -1.0]\nray = [-0.707107, 0.707107, 0.0]";
    assert!(text.contains(f2));
    let close = with(
        &text,
        f2,
        "base = [1.697056, 1.697056, -1.3]\nray = [0.707107, 0.707107, 0.0]",
    );
    let Err(e) = plan(close).map(|_| ()) else {
        panic!("two fingers on one point planned");
    };
    let e = e.to_string();
    assert!(
        e.contains("finger `f1` (tip) and finger `f2` (tip) touch at the start"),
        "{e}"
    );
}

#[test]
fn fingertips_with_a_radius_roll_without_slipping() {
    // a sphere of radius r touching at c(u, v) has its centre at c + r n; while the object
    // turns under it, the contact moves so that the centre keeps the velocity of the object's
    // material point at the contact (no slip) — checked by central differences of the
    // planner's own flow of the rotation fields, for each body axis
    let planner =
        HandPlanner::from_spec(&HandSpec::from_toml(&egg_text(), "egg.toml").unwrap()).unwrap();
    let model = planner.model();
    let r = model.hand.radius;
    assert_eq!(r, 0.02);
    let (strata, _) = planner.systems();
    let layout = planner.layout();
    let params: Vec<f64> = model.hand.params.iter().map(|p| p.1).collect();
    let x = model.nominal_state().unwrap();
    let r0 = rodrigues([0.6, 0.0, 0.8], 0.4);
    let nf = model.hand.fingers.len();
    let centre = |y: &[f64], i: usize| {
        let s = Hand::finger_state(i);
        let (c, n) = model.surface(y[s], y[s + 1]);
        let rot = planner::hand::HandModel::orientation(y, &r0);
        planner::rotation::apply(&rot, [0, 1, 2].map(|k| c[k] + r * n[k]))
    };
    let dt = 1e-5;
    for w in 0..3 {
        let flow = |sign: f64| {
            let mut u = vec![0.0; 6];
            u[3 + w] = sign;
            let seg = planner::stratified::StratSegment {
                stratum: layout.bottom,
                u,
                duration: dt,
                role: planner::stratified::Role::Flow,
            };
            planner::stratified::simulate_strata(strata, layout, &params, &x, &[seg], None, 0)
                .unwrap()
                .0
        };
        let (yp, ym) = (flow(1.0), flow(-1.0));
        let mut e = [0.0; 3];
        e[w] = 1.0;
        let omega = planner::rotation::apply(&r0, e); // world angular velocity
        let mut moved = 0.0f64;
        for i in 0..nf {
            let s = Hand::finger_state(i);
            let v: Vec<f64> = (0..3)
                .map(|k| (centre(&yp, i)[k] - centre(&ym, i)[k]) / (2.0 * dt))
                .collect();
            let (c, _) = model.surface(x[s], x[s + 1]);
            let material = planner::rotation::cross(omega, planner::rotation::apply(&r0, c));
            for k in 0..3 {
                assert!(
                    (v[k] - material[k]).abs() < 1e-7,
                    "finger {i}, axis {w}: centre {v:?} vs material point {material:?}"
                );
            }
            moved = moved.max(((yp[s] - ym[s]).abs() + (yp[s + 1] - ym[s + 1]).abs()) / dt);
        }
        // the contacts do move (by about r |ω| per unit time), unlike point fingers'
        assert!(moved > 0.1 * r, "axis {w}: {moved}");
    }
    // with r = 0 the rotation fields leave every contact where it is: point fingers exactly
    let point =
        HandPlanner::from_spec(&HandSpec::from_toml(&point_egg(), "egg.toml").unwrap()).unwrap();
    let mut g = vec![0.0; x.len() * point.systems().0.inputs()];
    point.systems().0.fields(&x, &params, &mut g);
    for (j, f) in g.chunks(x.len()).enumerate().skip(3).take(3) {
        for i in 0..nf {
            let s = Hand::finger_state(i);
            assert_eq!((f[s], f[s + 1], f[s + 2]), (0.0, 0.0, 0.0), "field {j}");
        }
    }
}

#[test]
fn the_trajectory_commands_a_balanced_squeeze_and_its_penetration() {
    let planner =
        HandPlanner::from_spec(&HandSpec::from_toml(&egg_text(), "egg.toml").unwrap()).unwrap();
    let p = planner.plan(&planner.task().unwrap()).unwrap();
    let traj = planner.trajectory(&p, 20.0).unwrap();
    let h = &planner.model().hand;
    let (squeeze, k) = (h.squeeze, h.stiffness);
    assert_eq!((squeeze, k), (30.0, 200.0));
    // samples at 20/s at least, every segment end among them, time increasing
    let duration = traj.samples.last().unwrap().time;
    assert!(traj.samples.len() as f64 >= 20.0 * duration);
    assert!(traj.samples.windows(2).all(|w| w[1].time >= w[0].time));
    for (seg, f) in p.frames.iter().enumerate().skip(1) {
        let s = traj
            .samples
            .iter()
            .rev()
            .find(|s| s.segment == Some(seg - 1))
            .unwrap();
        // at every segment end the forces are the frame's certificate: internal (no net force
        // or moment on the object), normal components summing to the squeeze, zero on a lifted
        // finger, and the target is the contact pressed in by f / k
        let mut net = [0.0; 3];
        let mut moment = [0.0; 3];
        let mut normal = 0.0;
        for i in 0..s.forces.len() {
            let fi = s.forces[i];
            if f.forces[i].is_none() {
                assert_eq!(fi, [0.0; 3]);
            }
            // the force acts at the contact, r below the fingertip sphere's centre
            let r = h.fingers[i].radius;
            let arm = [0, 1, 2].map(|c| s.tips[i][c] - r * s.normals[i][c] - s.position[c]);
            let m = planner::rotation::cross(arm, fi);
            for c in 0..3 {
                net[c] += fi[c];
                moment[c] += m[c];
                assert!((s.targets[i][c] - (s.tips[i][c] + fi[c] / k)).abs() < 1e-12);
            }
            normal -= planner::rotation::dot(fi, s.normals[i]);
        }
        for c in 0..3 {
            assert!(
                net[c].abs() < 1e-6 * squeeze,
                "segment {seg}: net force {net:?}"
            );
            assert!(
                moment[c].abs() < 1e-6 * squeeze,
                "segment {seg}: moment {moment:?}"
            );
        }
        assert!(
            (normal - squeeze).abs() < 1e-6 * squeeze,
            "segment {seg}: {normal}"
        );
    }
}

#[test]
fn the_mujoco_export_refuses_a_concave_object() {
    // the egg is convex; a peanut (waist at the equator) is not, and MuJoCo would collide with
    // its hull: refused, saying so
    let egg = HandModel::from_spec(&HandSpec::from_toml(&egg_text(), "egg.toml").unwrap());
    assert!(planner::hand::mjcf::check_convex(&egg).is_ok());
    let peanut = egg_text()
        .replace(
            "(1 + u / PI) * cos(u) * cos(v)",
            "(1.2 - 0.6 * cos(2 * u)) * cos(u) * cos(v)",
        )
        .replace(
            "(1 + u / PI) * cos(u) * sin(v)",
            "(1.2 - 0.6 * cos(2 * u)) * cos(u) * sin(v)",
        );
    let model = HandModel::from_spec(&HandSpec::from_toml(&peanut, "peanut.toml").unwrap());
    let e = planner::hand::mjcf::check_convex(&model)
        .unwrap_err()
        .to_string();
    assert!(e.contains("not convex") && e.contains("decompose"), "{e}");
}

#[test]
fn a_load_beyond_the_friction_margin_is_refused_with_the_squeeze_it_needs() {
    // the egg under a load of 7 (23 % of its squeeze of 30): planned with the loaded margin
    // (the squeeze plus the least-norm share of the load it replaces needed a squeeze of 37)
    let text = egg_text();
    let heavy = |squeeze: f64, load: f64| {
        let t = text.replace("squeeze = 30", &format!("squeeze = {squeeze}"));
        with(
            &t,
            "[object]",
            &format!("[object]\nload = [0.0, 0.0, -{load}]"),
        )
    };
    let (hp, p) = plan(heavy(30.0, 7.0)).unwrap();
    let traj = hp.trajectory(&p, 20.0).unwrap();
    assert!(traj.cone_use <= 1.0 / 1.1, "{}", traj.cone_use);
    // a load of 13 no gait carries at μ / 1.1: refused while planning, with the least μ
    let e = plan(heavy(30.0, 13.0)).unwrap_err().to_string();
    assert!(
        e.contains("carrying the load [0.0, 0.0, -13.0] with squeeze 30")
            && e.contains("the least μ with which this task plans"),
        "{e}"
    );
    // planned with the loaded Ψ at a squeeze of 30, then sampled at 18: the trajectory's
    // loaded grasps are refused with the squeeze they need
    let at = |squeeze: f64| HandPlanner::from_spec(&heavy(squeeze, 7.0)).unwrap();
    let Err(e) = at(18.0).trajectory(&p, 20.0) else {
        panic!("a squeeze of 18 carried the load of 7");
    };
    let planner::hand::HandError::Load {
        least: Some(least),
        ref finger,
        ..
    } = e
    else {
        panic!("{e}");
    };
    assert!(
        e.to_string()
            .contains("would use more than 90.9 % of its friction cone")
            && e.to_string().contains(&format!("finger `{finger}`"))
            && least > 18.0
            && least <= 30.0,
        "{e}"
    );
    // with that squeeze every commanded force keeps the margin, just
    let traj = at(least * 1.001).trajectory(&p, 20.0).unwrap();
    assert!(
        traj.cone_use <= 1.0 / 1.1 && traj.cone_use > 0.85,
        "{}",
        traj.cone_use
    );
}

#[test]
fn closed_loop_replans_from_the_measured_object_and_reanchors_the_fingertips() {
    use planner::hand::Resume;
    let planner =
        HandPlanner::from_spec(&HandSpec::from_toml(&egg_text(), "egg.toml").unwrap()).unwrap();
    let task = planner.task().unwrap();
    let p = planner.plan(&task).unwrap();
    // re-anchoring: at the planned pose the targets are the plan's; at another pose they move
    // with the object
    let traj = planner.trajectory(&p, 10.0).unwrap();
    let s = &traj.samples[traj.samples.len() / 2];
    let same = planner.targets_at(s, &s.rotation, s.position);
    for (a, b) in same.iter().zip(&s.targets) {
        assert!(
            (0..3).all(|c| (a[c] - b[c]).abs() < 1e-12),
            "{a:?} vs {b:?}"
        );
    }
    let turn = rodrigues([0.0, 0.0, 1.0], 0.02);
    let moved = planner.targets_at(
        s,
        &planner::rotation::mul(&turn, &s.rotation),
        [0.01, 0.0, 0.0],
    );
    for (a, b) in moved.iter().zip(&s.targets) {
        let c = planner::rotation::apply(
            &turn,
            [
                b[0] - s.position[0],
                b[1] - s.position[1],
                b[2] - s.position[2],
            ],
        );
        assert!((0..3).all(|k| (a[k] - (c[k] + [0.01, 0.0, 0.0][k])).abs() < 1e-12));
    }
    // re-planning: the object measured 1° and 0.01 off where subsegment 5 should start, the
    // contacts 0.01 off theirs; the rest of the task still ends on the task's goal
    let start = &p.frames[p.charts[4]];
    let resume = Resume {
        subsegment: 4,
        rotation: planner::rotation::mul(&rodrigues([1.0, 0.0, 0.0], 1f64.to_radians()), &start.r),
        position: [0.01, -0.01, 0.0],
        contacts: start
            .fingers
            .iter()
            .map(|f| [f[0] + 0.01, f[1] - 0.01])
            .collect(),
        joints: None,
    };
    let (settings, mut data) = (planner.settings(), planner::hand::HandData::new());
    let rest = planner
        .replan(&task, &resume, &settings, &mut data)
        .unwrap();
    assert_eq!(rest.pieces.len(), 6);
    assert!(rest.rotation_error < 1e-9, "{}", rest.rotation_error);
    assert!(rest.contact_error < 1e-8, "{}", rest.contact_error);
    assert!(rest.mu_max * planner.model().hand.safety < planner.model().hand.mu);
    // a measured state with the wrong number of fingers is refused
    let bad = Resume {
        contacts: vec![[0.0, 0.0]],
        ..resume.clone()
    };
    let e = planner
        .replan(&task, &bad, &settings, &mut data)
        .unwrap_err()
        .to_string();
    assert!(e.contains("1 contacts, the hand 4 fingers"), "{e}");
    // the measured joints: inverse kinematics goes on from them (here the plan's own)
    let measured = Resume {
        joints: Some(start.joints.clone()),
        ..resume.clone()
    };
    let again = planner
        .replan(&task, &measured, &settings, &mut data)
        .unwrap();
    assert!(again.rotation_error < 1e-9, "{}", again.rotation_error);
    for (a, b) in again.frames[0].joints.iter().zip(&start.joints) {
        assert!(
            a.iter().zip(b).all(|(x, y)| (x - y).abs() < 0.1),
            "{a:?} {b:?}"
        );
    }
    let wrong = Resume {
        joints: Some(vec![vec![0.0; 2]; 4]),
        ..resume
    };
    let e = planner
        .replan(&task, &wrong, &settings, &mut data)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("the measured joints have [2, 2, 2, 2]") && e.contains("[3, 3, 3, 3] joints"),
        "{e}"
    );
}

/// The egg with its fingers given otherwise: `chain` (URDF-style joints in the spec) or
/// `urdf` (the same finger read from examples/specs/seed3_finger.urdf).
fn egg_with_kinematics(kinematics: &str) -> HandSpec {
    common::with_kinematics(&egg_text(), kinematics)
}

#[test]
fn a_finger_given_as_joints_or_as_a_urdf_chain_is_the_same_finger() {
    let chain = r#"[[kinematics]]
name = "seed3"
joints = ["t1", "t2", "t3"]
chain = [
    { type = "revolute", axis = [0.0, 0.0, 1.0] },
    { type = "revolute", axis = [0.0, 1.0, 0.0] },
    { type = "revolute", origin = [0.0, 0.0, "l"], axis = [0.0, -1.0, 0.0] },
]
tip = ["0", "0", "l"]"#;
    let urdf = r#"[[kinematics]]
name = "seed3"
urdf = { file = "seed3_finger.urdf", base = "base", tip = "tip" }"#;
    let tips = HandModel::from_spec(&HandSpec::from_toml(&egg_text(), "egg.toml").unwrap());
    for (what, spec) in [
        ("chain", egg_with_kinematics(chain)),
        ("urdf", egg_with_kinematics(urdf)),
    ] {
        let model = HandModel::from_spec(&spec);
        assert_eq!(spec.hand.kinematics[0].joints, ["t1", "t2", "t3"], "{what}");
        // same tip, links and hand Jacobian as the spec's expressions, at a few configurations
        for th in [[0.3, 0.5, -0.7], [-2.0, 1.7, 1.5], [1.0, -0.2, 2.5]] {
            let (a, b) = (model.forward(0, &th), tips.forward(0, &th));
            assert_eq!(a.len(), b.len(), "{what}");
            for (p, q) in a.iter().zip(&b) {
                assert!(
                    (0..3).all(|k| (p[k] - q[k]).abs() < 1e-14),
                    "{what}: {p:?} vs {q:?}"
                );
            }
            let (ja, jb) = (model.hand_jacobian(0, &th), tips.hand_jacobian(0, &th));
            assert!((ja - jb).amax() < 1e-14, "{what}");
        }
        // and the egg plans the same
        let planner = HandPlanner::from_spec(&spec).unwrap();
        let p = planner.plan(&planner.task().unwrap()).unwrap();
        assert!(p.rotation_error < 1e-12 && p.mu_max < 0.7 / 1.1, "{what}");
    }
    // the URDF's limits come with it
    let spec = egg_with_kinematics(urdf);
    assert_eq!(
        spec.hand.kinematics[0].limits.as_deref(),
        Some(&[[-3.2, 3.2], [-1.5, 3.0], [-3.0, 3.0]][..])
    );
    // errors say where
    for (bad, says) in [
        (
            chain.replace(
                "\"revolute\", axis = [0.0, 0.0, 1.0]",
                "\"screw\", axis = [0.0, 0.0, 1.0]",
            ),
            "unknown joint type `screw`",
        ),
        (
            chain.replace("axis = [0.0, 1.0, 0.0]", "axis = [0.0, 0.0, 0.0]"),
            "chain, joint 2, needs a nonzero finite `axis`",
        ),
        (
            chain.replace(
                "joints = [\"t1\", \"t2\", \"t3\"]",
                "joints = [\"t1\", \"t2\"]",
            ),
            "the chain has 3 that move",
        ),
        (
            urdf.replace("tip = \"tip\"", "tip = \"palm\""),
            "no joint has link `palm` as its child",
        ),
        (
            urdf.replace("seed3_finger.urdf", "missing.urdf"),
            "cannot read",
        ),
        // a hostile path is read only so far
        (
            urdf.replace("seed3_finger.urdf", "/dev/zero"),
            "is a character device, not a regular file",
        ),
    ] {
        let text = egg_text();
        let a = text.find("[[kinematics]]").unwrap();
        let b = text.find("[[finger]]").unwrap();
        let spec = format!("{}{bad}\n\n{}", &text[..a], &text[b..]);
        let label = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../examples/specs/egg_variant.toml"
        );
        let e = HandSpec::from_toml(&spec, label).unwrap_err().to_string();
        assert!(e.contains(says) && e.contains("kinematics `seed3`"), "{e}");
    }
}

/// The egg's first subsegment planned on the egg's own systems with its Ψ, the gait's two
/// choices on or off; the plan and the planning μ.
fn first_subsegment(order_strata: bool, aim_visits: bool) -> (planner::stratified::StratPlan, f64) {
    use planner::rotation::cayley_inv;
    use planner::stratified::{StratifiedConfig, StratifiedPlanner};
    let hp =
        HandPlanner::from_spec(&HandSpec::from_toml(&egg_text(), "egg.toml").unwrap()).unwrap();
    let (m, task) = (hp.model(), hp.task().unwrap());
    let (strata, ext) = hp.systems();
    let x = m.nominal_state().unwrap();
    let r1 = rodrigues(task.axis, task.angle / task.subsegments as f64);
    let mut goal = x.clone();
    goal[3..6].copy_from_slice(&cayley_inv(&r1).unwrap());
    for i in 0..4 {
        let s = Hand::finger_state(i);
        let uv = m.nominal_contact(i, &r1, Some([x[s], x[s + 1]])).unwrap();
        goal[s..s + 2].copy_from_slice(&uv);
    }
    let settings = hp.settings();
    let data = std::cell::RefCell::new(planner::hand::HandData::new());
    let psi = |y: &[f64]| m.psi(&mut data.borrow_mut(), y, settings.planning_mu());
    let params: Vec<f64> = m.hand.params.iter().map(|p| p.1).collect();
    // the task's own settings, without halvings, the two gait choices as asked
    let cfg = StratifiedConfig {
        max_halvings: 0,
        order_strata,
        aim_visits,
        ..settings.stratified.clone()
    };
    let plan = StratifiedPlanner::new(strata, ext, hp.layout(), &params, cfg)
        .unwrap()
        .with_psi(&psi)
        .plan(&x, &goal)
        .unwrap();
    assert!(plan.error < 1e-11);
    (plan, settings.planning_mu())
}

#[test]
fn the_fingers_are_lifted_in_the_order_that_needs_the_least_friction() {
    // lifted in the declared order (f1, f2, f3, f4) the fingers need μ* = 0.594 while one is
    // lifted (the others partly on their old contacts, partly on their new ones); in the order
    // the planner chooses, 0.430 — what the three-finger grasps on the new contacts need
    use planner::stratified::{Role, StratPlan};
    let (declared, mu) = first_subsegment(false, true);
    let (chosen, _) = first_subsegment(true, true);
    let first_lift = |p: &StratPlan| {
        p.segments
            .iter()
            .find(|s| s.role == Role::Lift)
            .unwrap()
            .stratum
    };
    assert_eq!(first_lift(&declared), 1, "f1's stratum first");
    assert_ne!(first_lift(&chosen), 1);
    assert!(mu - declared.min_psi > 0.59, "{}", mu - declared.min_psi);
    assert!(mu - chosen.min_psi < 0.431, "{}", mu - chosen.min_psi);
}

#[test]
fn every_finger_is_aimed_from_where_the_fingers_before_it_left_the_object() {
    // the rolling fingertips move with the egg's own flow, a little differently from the
    // step's linear prediction: fingers aimed from the step's start miss their contacts by
    // the remainder and a second pass lifts all four again; aimed from where they are, every
    // finger lands in the first pass (four lifts in all)
    use planner::stratified::Role;
    let lifts = |p: &planner::stratified::StratPlan| {
        p.segments.iter().filter(|s| s.role == Role::Lift).count()
    };
    let (from_start, _) = first_subsegment(true, false);
    let (aimed, _) = first_subsegment(true, true);
    assert_eq!((from_start.iterations, lifts(&from_start)), (2, 8));
    assert_eq!((aimed.iterations, lifts(&aimed)), (1, 4));
}
