//! The joint-space trajectory (issue 26, item 3): feed-forward torques `τ = Jᵀ f`, joint
//! velocities and the position-servo targets `q + τ / kp` of `joints.csv`, checked against
//! forward kinematics (virtual work) and the servo's own law.

mod common;

use common::{egg_text, plan, with};
use planner::hand::{joint_space, HandSpec};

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
