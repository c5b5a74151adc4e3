//! The joint-space trajectory (issue 26, item 3): feed-forward torques `τ = J_cᵀ f`, joint
//! velocities and the position-servo targets `q + τ / kp` of `joints.csv`, checked against
//! forward kinematics (virtual work) and the servo's own law.

mod common;

use common::{egg_text, plan, with};
use planner::hand::{joint_space, HandPlanner, HandSpec};

fn egg_with_servo(servo: &str) -> HandSpec {
    with(&egg_text(), "[task]", &format!("{servo}\n\n[task]"))
}

#[test]
fn torques_are_the_virtual_work_of_the_contact_forces() {
    let (planner, p) = plan(egg_with_servo("[servo]\nkp = 50\nkd = 1")).unwrap();
    let traj = planner.trajectory(&p, 20.0).unwrap();
    let model = planner.model();
    let js = joint_space(model, &traj);
    let h = 1e-6;
    let mut checked = 0;
    for (x, j) in traj.samples.iter().zip(&js).step_by(37) {
        for i in 0..x.joints.len() {
            for k in 0..x.joints[i].len() {
                // f · ∂tip/∂θ_k by central differences of the forward kinematics
                let mut a = x.joints[i].clone();
                let mut b = a.clone();
                a[k] -= h;
                b[k] += h;
                let (ta, tb) = (
                    *model.forward(i, &a).last().unwrap(),
                    *model.forward(i, &b).last().unwrap(),
                );
                let work: f64 = (0..3)
                    .map(|r| x.forces[i][r] * (tb[r] - ta[r]) / (2.0 * h))
                    .sum();
                let scale = 1.0 + x.forces[i].iter().map(|v| v.abs()).sum::<f64>();
                assert!(
                    (work - j.torque[i][k]).abs() < 1e-6 * scale,
                    "{work} vs {}",
                    j.torque[i][k]
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 100);
    // joints.csv carries q, velocity, torque and the servo target q + τ / kp
    let csv = planner::hand::report::joints_csv(&planner, &p, &traj);
    let lines: Vec<&str> = csv.lines().collect();
    let header: Vec<&str> = lines[0].split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (q, v, t, s) = (
        col("f2.t3"),
        col("f2.t3.velocity"),
        col("f2.t3.torque"),
        col("f2.t3.target"),
    );
    for row in lines[1..].iter().step_by(50) {
        let r: Vec<f64> = row
            .split(',')
            .enumerate()
            .filter(|(k, _)| *k != 3 && *k != 4)
            .map(|(_, x)| x.parse().unwrap())
            .collect();
        let at = |c: usize| r[c - 2 * usize::from(c > 4)];
        assert!((at(s) - (at(q) + at(t) / 50.0)).abs() < 1e-12, "{row}");
        assert!(at(v).is_finite());
    }
}

#[test]
fn a_torque_past_the_servo_limit_is_refused_naming_the_joint() {
    let (planner, p) = plan(egg_with_servo("[servo]\nkp = 50\ntorque_limit = 1e-3")).unwrap();
    let e = planner.trajectory(&p, 20.0).unwrap_err().to_string();
    assert!(
        e.contains("past the servo's torque_limit 0.001") && e.contains("joint `t"),
        "{e}"
    );
    // and bad servo numbers are refused by key
    let text = egg_text().replace("[task]", "[servo]\nkp = -5\n\n[task]");
    let e = HandSpec::from_toml(&text, "egg.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("servo kp") && e.contains("-5"), "{e}");
}

/// The egg on its URDF finger chains (`examples/specs/seed3_finger.urdf`) with joint servos.
fn egg_on_urdf_chains_with_servo(servo: &str) -> HandSpec {
    let text = egg_text().replace("[task]", &format!("{servo}\n\n[task]"));
    common::with_kinematics(
        &text,
        "[[kinematics]]\nname = \"seed3\"\nurdf = { file = \"seed3_finger.urdf\", base = \"base\", tip = \"tip\" }",
    )
}

#[test]
fn with_servos_the_mujoco_chains_are_driven_at_their_joints_by_the_servo_targets() {
    let spec = egg_on_urdf_chains_with_servo("[servo]\nkp = 300\nkd = 5\ntorque_limit = 80");
    let (planner, p) = plan(spec).unwrap();
    let traj = planner.trajectory(&p, 20.0).unwrap();
    let model = planner.model();
    let xml = planner::hand::mjcf::model_xml(model, &traj).unwrap();
    // one position servo per joint with the spec's gains and torque limit, none on the tips
    let servos: Vec<&str> = xml.lines().filter(|l| l.contains("<position ")).collect();
    assert_eq!(servos.len(), 12, "{servos:?}");
    assert!(
        servos[0]
            .contains("name=\"f1.t1\" joint=\"f1.t1\" kp=\"300.000000000\" kv=\"5.000000000\"")
            && servos[0].contains("forcerange=\"-80.000000000 80.000000000\""),
        "{}",
        servos[0]
    );
    assert!(
        !xml.contains("site=\"f1_tip\" refsite"),
        "a Cartesian tip servo is left"
    );
    assert!(
        xml.contains("finger chains on joint position servos"),
        "{}",
        &xml[..300]
    );
    // targets.csv drives each joint servo with q + τ / kp, the column joints.csv writes too
    let csv = planner::hand::mjcf::targets_csv(model, &p, &traj);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let js = joint_space(model, &traj);
    let servo = model.hand.servo.unwrap();
    for (k, line) in lines.enumerate() {
        let row: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        for (i, f) in model.hand.fingers.iter().enumerate() {
            for (j, name) in model.hand.kinematics[f.kinematics]
                .joints
                .iter()
                .enumerate()
            {
                let (q, tau) = (traj.samples[k].joints[i][j], js[k].torque[i][j]);
                let want = q + tau / 300.0;
                assert_eq!(servo.target(q, tau), want);
                let got = row[col(&format!("{}.{name}", f.name))];
                assert!(
                    (got - want).abs() <= 1e-12 * want.abs().max(1.0),
                    "{got} {want}"
                );
            }
        }
    }
}

#[test]
fn the_joints_own_armature_and_damping_reach_the_mujoco_model() {
    let spec = egg_on_urdf_chains_with_servo("[servo]\nkp = 300\narmature = 3e-4\ndamping = 0.01");
    let (planner, p) = plan(spec).unwrap();
    let traj = planner.trajectory(&p, 20.0).unwrap();
    let xml = planner::hand::mjcf::model_xml(planner.model(), &traj).unwrap();
    let joints: Vec<&str> = xml
        .lines()
        .filter(|l| l.contains("<joint name=\"f"))
        .collect();
    assert_eq!(joints.len(), 12, "{joints:?}");
    for j in &joints {
        assert!(
            j.contains("armature=\"0.000300000\" damping=\"0.010000000\""),
            "{j}"
        );
    }
    // without them, the documented defaults
    let (planner, p) = plan(egg_on_urdf_chains_with_servo("[servo]\nkp = 300")).unwrap();
    let traj = planner.trajectory(&p, 20.0).unwrap();
    let xml = planner::hand::mjcf::model_xml(planner.model(), &traj).unwrap();
    let d = planner::hand::JointDynamics::default();
    assert_eq!((d.armature, d.damping), (0.05, 0.05));
    assert!(xml.contains("armature=\"0.050000000\" damping=\"0.050000000\""));
    // a negative or non-finite value is refused by its key
    for (key, bad) in [
        ("armature", "-1e-3"),
        ("damping", "nan"),
        ("damping", "inf"),
    ] {
        let text = egg_text().replace(
            "[task]",
            &format!("[servo]\nkp = 5\n{key} = {bad}\n\n[task]"),
        );
        let e = HandSpec::from_toml(&text, "egg.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains(&format!("servo {key}")), "{e}");
    }
}

/// A fingertip fixed to its distal link turns with it; the trajectory moves its contact so it
/// rolls on the object without slipping (`planner/src/hand/link_roll.rs`). Checked sample to
/// sample on the egg's URDF chains: the tip's material point at the contact moves with the
/// object's material point there, to a small fraction of the slip `r |θ_l × n|` a translating
/// fingertip's contact would have.
#[test]
fn a_fingertip_fixed_to_its_link_rolls_on_the_object_without_slipping() {
    use nalgebra::{UnitQuaternion, Vector3};
    let (planner, p) = plan(egg_on_urdf_chains_with_servo("[servo]\nkp = 150")).unwrap();
    let traj = planner.trajectory(&p, 50.0).unwrap();
    let model = planner.model();
    let (mut slip, mut uncorrected, mut pairs) = (0.0, 0.0, 0);
    for w in traj.samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        for i in 0..model.hand.fingers.len() {
            if !(a.contact[i] && b.contact[i]) {
                continue;
            }
            let r = model.hand.fingers[i].radius;
            let (la, lb) = (
                model.distal_orientation(i, &a.joints[i]).unwrap(),
                model.distal_orientation(i, &b.joints[i]).unwrap(),
            );
            let theta = UnitQuaternion::from_rotation_matrix(&(lb * la.inverse())).scaled_axis();
            let n = Vector3::from(a.normals[i]);
            let contact = Vector3::from(a.tips[i]) - n * r;
            // the tip's material point at the contact, and the object's, over the step
            let tip_moves =
                Vector3::from(b.tips[i]) - Vector3::from(a.tips[i]) - theta.cross(&n) * r;
            let turn = b.rotation * a.rotation.inverse();
            let object_moves =
                Vector3::from(b.position) + turn * (contact - Vector3::from(a.position)) - contact;
            slip += (tip_moves - object_moves).norm();
            uncorrected += (theta.cross(&n) * r).norm();
            pairs += 1;
        }
    }
    eprintln!("slip {slip} of {uncorrected} over {pairs} steps");
    assert!(pairs > 1000, "{pairs}");
    assert!(uncorrected > 0.0);
    assert!(
        slip < 0.05 * uncorrected,
        "slip {slip} against {uncorrected} without the roll"
    );
}

/// The material point of finger `i`'s fingertip at `theta` that sits at `contact` at `theta0`:
/// it moves with the tip's centre and turns with the distal link.
fn tip_point(
    model: &planner::hand::HandModel,
    i: usize,
    theta0: &[f64],
    contact: [f64; 3],
    theta: &[f64],
) -> [f64; 3] {
    let (t0, t) = (
        *model.forward(i, theta0).last().unwrap(),
        *model.forward(i, theta).last().unwrap(),
    );
    let (r0, r) = (
        model.distal_orientation(i, theta0).unwrap(),
        model.distal_orientation(i, theta).unwrap(),
    );
    let arm = nalgebra::Vector3::from(contact) - nalgebra::Vector3::from(t0);
    let moved = r * r0.inverse() * arm;
    [0, 1, 2].map(|k| t[k] + moved[k])
}

#[test]
fn a_link_fixed_fingertip_presses_at_its_contact() {
    // the Allegro on its servos: the torques are the virtual work of the contact force on the
    // fingertip's material point at the contact (centre − r n), which turns with the distal
    // link — not on the tip's centre: the force's tangential part has a moment about it
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/hands/allegro/sphere_servo.toml"
    );
    let (planner, p) = plan(HandSpec::from_file(path.as_ref()).unwrap()).unwrap();
    let traj = planner.trajectory(&p, 10.0).unwrap();
    let model = planner.model();
    let js = joint_space(model, &traj);
    let h = 1e-6;
    let (mut checked, mut moment) = (0, 0.0f64);
    for (x, j) in traj.samples.iter().zip(&js).step_by(53) {
        for i in 0..x.joints.len() {
            let r = model.hand.fingers[i].radius;
            let contact = [0, 1, 2].map(|k| x.tips[i][k] - r * x.normals[i][k]);
            let centre_only = model.joint_torques(i, &x.joints[i], x.forces[i], [0.0; 3]);
            for k in 0..x.joints[i].len() {
                let (mut a, mut b) = (x.joints[i].clone(), x.joints[i].clone());
                a[k] -= h;
                b[k] += h;
                let (pa, pb) = (
                    tip_point(model, i, &x.joints[i], contact, &a),
                    tip_point(model, i, &x.joints[i], contact, &b),
                );
                let work: f64 = (0..3)
                    .map(|r| x.forces[i][r] * (pb[r] - pa[r]) / (2.0 * h))
                    .sum();
                assert!(
                    (work - j.torque[i][k]).abs() < 1e-8,
                    "finger {i} joint {k}: {work} vs {}",
                    j.torque[i][k]
                );
                moment = moment.max((j.torque[i][k] - centre_only[k]).abs());
                checked += 1;
            }
        }
    }
    assert!(checked > 100, "{checked}");
    // the moment term is not negligible on this hand (of the order of 10⁻³ N·m against
    // torques of 10⁻¹)
    assert!(moment > 1e-4, "{moment}");
}

#[test]
fn the_angular_jacobian_is_the_distal_links_turn_per_joint() {
    // central differences of the distal orientation, on the Allegro's fingers and on a finger
    // whose last joint mimics the second (multiplier −0.8, offset 0.1)
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/hands/allegro/sphere.toml"
    );
    let allegro = HandPlanner::from_spec(&HandSpec::from_file(path.as_ref()).unwrap()).unwrap();
    let urdf = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/specs/seed3_finger.urdf"
    ))
    .unwrap()
    .replacen(
        "<axis xyz=\"0 -1 0\"/>",
        "<axis xyz=\"0 -1 0\"/>\n    <mimic joint=\"t2\" multiplier=\"-0.8\" offset=\"0.1\"/>",
        1,
    );
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("angular_jacobian");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("mimic.urdf");
    std::fs::write(&file, urdf).unwrap();
    let text = egg_text();
    let (a, b) = (
        text.find("[[kinematics]]").unwrap(),
        text.find("[[finger]]").unwrap(),
    );
    let kin = format!(
        "[[kinematics]]\nname = \"seed3\"\nurdf = {{ file = {:?}, base = \"base\", tip = \"tip\" }}\n\n",
        file.display().to_string()
    );
    // two joints now: the three-joint guesses go
    let fingers: String = text[b..]
        .lines()
        .filter(|l| !l.trim_start().starts_with("guess"))
        .map(|l| format!("{l}\n"))
        .collect();
    let spec = format!("{}{kin}{fingers}", &text[..a]);
    let mimic = HandPlanner::from_spec(&HandSpec::from_toml(&spec, "mimic.toml").unwrap()).unwrap();
    let h = 1e-6;
    for (planner, thetas) in [
        (
            &allegro,
            vec![vec![0.1, 0.4, 0.7, 0.5], vec![-0.3, 1.0, 0.2, 1.2]],
        ),
        (&mimic, vec![vec![0.3, 0.5], vec![-0.7, 1.1]]),
    ] {
        let model = planner.model();
        for th in &thetas {
            let omega = model.angular_jacobian(0, th).unwrap();
            assert_eq!(omega.len(), th.len());
            for k in 0..th.len() {
                let (mut a, mut b) = (th.clone(), th.clone());
                a[k] -= h;
                b[k] += h;
                let (ra, rb) = (
                    model.distal_orientation(0, &a).unwrap(),
                    model.distal_orientation(0, &b).unwrap(),
                );
                // ω̂ = Ṙ Rᵀ (the rotation's own axis-angle is too coarse at this step)
                let r = model.distal_orientation(0, th).unwrap();
                let d = (rb.matrix() - ra.matrix()) / (2.0 * h) * r.matrix().transpose();
                let turn = [d[(2, 1)], d[(0, 2)], d[(1, 0)]];
                for r in 0..3 {
                    assert!(
                        (turn[r] - omega[k][r]).abs() < 1e-7,
                        "joint {k}: {turn:?} vs {:?}",
                        omega[k]
                    );
                }
            }
        }
    }
}
