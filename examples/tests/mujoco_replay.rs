//! The example hands' plans replayed in MuJoCo, open loop (`examples/replay/mujoco_replay.py`):
//! the generated planner writes the MJCF model and the actuator targets, the script runs the
//! physics with the spec's own μ and no gravity, and the object must follow the plan within 5°
//! at every subsegment end and at the end, never dropped — the egg (four point-contact
//! fingers), the ellipsoid (three soft fingers) and the egg on its URDF finger chains.
//!
//! Needs Python 3 with the `mujoco` package: the test finds it or provisions it itself (a venv
//! under `target/strata-venv/`, created once and reused; `strata_tests::python`). Set
//! `STRATA_SKIP_MUJOCO=1` to skip it on a machine without network access (it says so when it
//! does).

use std::path::PathBuf;
use std::process::Command;

/// The interpreter with MuJoCo, or `None` where the replay is skipped.
fn mujoco_python() -> Option<PathBuf> {
    if std::env::var_os("STRATA_SKIP_MUJOCO").is_some() {
        eprintln!("skipped: STRATA_SKIP_MUJOCO is set");
        return None;
    }
    match strata_tests::python::python_with(&[("mujoco", "mujoco")]) {
        Ok(p) => Some(p),
        Err(e) => panic!(
            "the physics replay needs python3 with mujoco: {e} (or set STRATA_SKIP_MUJOCO=1)"
        ),
    }
}

/// Replay the planner's task (its trajectory sampled at the spec's `[motion] rate`); the
/// script's report.
fn replay(
    python: &std::path::Path,
    planner: &planner::hand::HandPlanner,
    name: &str,
) -> serde_json::Value {
    let dir = std::env::temp_dir().join(format!("strata_replay_{name}_{}", std::process::id()));
    let opts = planner::hand::report::ReportOptions {
        mjcf: Some(&dir),
        ..Default::default()
    };
    planner::hand::report::run_hand(planner, &opts, &mut |_, _| {}).unwrap();
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/replay/mujoco_replay.py");
    let out = Command::new(python).arg(script).arg(&dir).output().unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let report = String::from_utf8_lossy(&out.stdout);
    // exit 1 means "not within 5°": the caller judges; anything else is a failure to run
    assert!(
        out.status.code().is_some_and(|c| c <= 1) && !report.is_empty(),
        "{report}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_str(&report).unwrap()
}

/// The egg with its fingers read from `examples/specs/seed3_finger.urdf`, `extra` (spec
/// sections) inserted before its `[task]`.
fn egg_on_urdf_chains(extra: &str) -> planner::hand::HandSpec {
    let specs = concat!(env!("CARGO_MANIFEST_DIR"), "/specs");
    let text = std::fs::read_to_string(format!("{specs}/egg_hand.toml"))
        .unwrap()
        .replace("[task]", &format!("{extra}[task]"));
    let (a, b) = (
        text.find("[[kinematics]]").unwrap(),
        text.find("[[finger]]").unwrap(),
    );
    let spec = format!(
        "{}[[kinematics]]\nname = \"seed3\"\nurdf = {{ file = \"seed3_finger.urdf\", base = \"base\", tip = \"tip\" }}\n\n{}",
        &text[..a],
        &text[b..]
    );
    planner::hand::HandSpec::from_toml(&spec, &format!("{specs}/egg_urdf.toml")).unwrap()
}

fn assert_held(v: &serde_json::Value, subsegments: usize) {
    let ends = v["subsegment_errors_deg"].as_array().unwrap();
    assert_eq!(ends.len(), subsegments, "{v}");
    assert!(ends.iter().all(|e| e.as_f64().unwrap() < 5.0), "{v}");
    assert!(v["final_error_deg"].as_f64().unwrap() < 5.0, "{v}");
    assert_eq!(v["dropped"], false, "{v}");
}

#[test]
fn the_egg_is_held_through_its_full_turn_in_mujoco() {
    if let Some(py) = mujoco_python() {
        assert_held(
            &replay(&py, &strata_examples::egg_hand::planner(), "egg"),
            10,
        );
    }
}

#[test]
fn the_ellipsoid_is_held_through_its_turn_in_mujoco() {
    if let Some(py) = mujoco_python() {
        assert_held(
            &replay(
                &py,
                &strata_examples::ellipsoid_hand::planner(),
                "ellipsoid",
            ),
            6,
        );
    }
}

#[test]
fn the_egg_on_its_urdf_finger_chains_is_held_in_mujoco() {
    // the same egg with its fingers read from examples/specs/seed3_finger.urdf: the MJCF model
    // has the finger chains (links colliding with the egg, fingertip servos through the
    // chain) instead of Cartesian fingertips. Measured 0.07–0.27° at the subsegment ends
    // (0.03–0.07° on Cartesian fingertips; BENCHMARKS.md, "A finer mesh for every other object")
    let Some(py) = mujoco_python() else {
        return;
    };
    let planner = planner::hand::HandPlanner::from_spec(&egg_on_urdf_chains("")).unwrap();
    let v = replay(&py, &planner, "egg_urdf");
    assert_held(&v, 10);
}

#[test]
fn the_egg_on_joint_position_servos_is_held_in_mujoco() {
    // the egg on its URDF finger chains with `[servo] kp = 150, kd = 3`: the MJCF drives every
    // joint with a position servo of those gains, sent q + τ / kp (targets.csv, as joints.csv).
    // Measured: held within 0.45–0.99° at every subsegment end, no contact missing, now that
    // the trajectory rolls each link-fixed fingertip's contact with its link
    // (planner/src/hand/link_roll.rs); without that roll the error grew to 2.39° at the end
    // (BENCHMARKS.md). kp 1000, or kp 300 with kd 1, drop it. Tested: every subsegment end
    // reached within 1.5°, the egg never dropped.
    let Some(py) = mujoco_python() else {
        return;
    };
    let hand = egg_on_urdf_chains("[servo]\nkp = 150\nkd = 3\n\n");
    let planner = planner::hand::HandPlanner::from_spec(&hand).unwrap();
    let v = replay(&py, &planner, "egg_servo");
    let ends = v["subsegment_errors_deg"].as_array().unwrap();
    assert_eq!(ends.len(), 10, "{v}");
    assert_eq!(v["dropped"], false, "{v}");
    assert!(
        ends.iter().all(|e| e.as_f64().unwrap() < 1.5),
        "an error past 1.5° at a subsegment end: {v}"
    );
}

/// The Allegro example's sphere spec turned by `angle` in `subsegments`, `edit` applied to its
/// text (read as a spec beside the example's URDF).
fn allegro_sphere(
    angle: f64,
    subsegments: usize,
    edit: &dyn Fn(String) -> String,
) -> planner::hand::HandSpec {
    let hands = concat!(env!("CARGO_MANIFEST_DIR"), "/hands/allegro");
    let text = std::fs::read_to_string(format!("{hands}/sphere.toml"))
        .unwrap()
        .replace("angle = 6.283185307179586", &format!("angle = {angle:?}"))
        .replace("subsegments = 20", &format!("subsegments = {subsegments}"));
    planner::hand::HandSpec::from_toml(&edit(text), &format!("{hands}/sphere_variant.toml"))
        .unwrap()
}

#[test]
fn the_allegro_model_has_its_urdf_links_masses_shapes_and_palm() {
    // the real hand's MJCF (issue 26, item 4): every link body carries the URDF's <inertial>,
    // its <collision> boxes as geoms (the tip link's sphere is the fingertip geom), the palm's
    // box fixed in the world, joint position servos with gravity compensation through them;
    // read back by MuJoCo itself
    let Some(py) = mujoco_python() else {
        return;
    };
    let spec = allegro_sphere(0.3, 1, &|t| {
        t.replace("[object]", "[object]\nmass = 0.05")
            .replace("squeeze = 4", "squeeze = 8")
            + "\n[servo]\nkp = 0.75\nkd = 0.019\n"
    });
    let want: f64 = spec
        .hand
        .fingers
        .iter()
        .flat_map(|f| &spec.hand.kinematics[f.kinematics].inertials)
        .map(|i| i.inertial.mass)
        .sum();
    let planner = planner::hand::HandPlanner::from_spec(&spec).unwrap();
    let dir = std::env::temp_dir().join(format!("strata_allegro_mjcf_{}", std::process::id()));
    let opts = planner::hand::report::ReportOptions {
        mjcf: Some(&dir),
        ..Default::default()
    };
    planner::hand::report::run_hand(&planner, &opts, &mut |_, _| {}).unwrap();
    let probe = r#"
import sys, mujoco, json
m = mujoco.MjModel.from_xml_path(sys.argv[1])
obj = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "object")
links = sum(float(m.body_mass[b]) for b in range(1, m.nbody) if b != obj)
print(json.dumps({
  "links": links,
  "object": float(m.body_mass[obj]),
  "hand_geoms": int(sum(1 for g in range(m.ngeom) if m.geom_contype[g] == 2)),
  "palm_geoms": int(sum(1 for g in range(m.ngeom) if m.geom_bodyid[g] == 0 and m.geom_contype[g] == 2)),
  "gravcomp_joints": int(sum(m.jnt_actgravcomp)),
  "actuators": int(m.nu),
  "gravity": [float(v) for v in m.opt.gravity],
}))
"#;
    let out = Command::new(&py)
        .args(["-c", probe])
        .arg(dir.join("hand.xml"))
        .output()
        .unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let links = v["links"].as_f64().unwrap();
    assert!((links - want).abs() < 1e-9 && want > 0.1, "{v} vs {want}");
    assert!((v["object"].as_f64().unwrap() - 0.05).abs() < 1e-12, "{v}");
    // four links with a box each per finger (the tip link's sphere is the fingertip's geom)
    // and the palm's box
    assert_eq!(v["palm_geoms"], 1, "{v}");
    assert_eq!(v["hand_geoms"], 4 * 4 + 1, "{v}");
    assert_eq!(v["gravcomp_joints"], 16, "{v}");
    assert_eq!(v["actuators"], 16, "{v}");
    assert_eq!(v["gravity"][2].as_f64().unwrap(), -9.80665, "{v}");
}

#[test]
fn the_allegro_sphere_is_held_on_its_chains() {
    // the Allegro example (its URDF's chains, fingertip servos through them, the joints'
    // dynamics of the hand's own scale, no gravity), a quarter of its turn: within 5° at every
    // subsegment end (the full turn, and its closed loop, in BENCHMARKS.md and the pytest)
    let Some(py) = mujoco_python() else {
        return;
    };
    let spec = allegro_sphere(std::f64::consts::FRAC_PI_2, 5, &|t| t);
    let planner = planner::hand::HandPlanner::from_spec(&spec).unwrap();
    assert_held(&replay(&py, &planner, "allegro_quarter"), 5);
}

#[test]
fn the_allegro_sphere_on_its_makers_servos_is_held_open_loop() {
    // sphere_servo.toml: every joint on the maker's position servos (kp 0.75 N·m/rad), the
    // ball's 50 g under gravity, palm up, the full 2π, open loop (targets.csv alone, sampled
    // 100 times a second, the spec's `[motion] rate`): held, every planned contact kept, within
    // the issue's 5° at every subsegment end and at the end. Measured 0.11–1.26° (1.05° at the
    // end) with the ball as MuJoCo's sphere, at 50, 100 and 200 samples a second alike; as the
    // inscribed mesh it was exported as before, 3.4–6.1° at the end (BENCHMARKS.md, "The ball
    // as MuJoCo's sphere"; before the torques were taken at the contact, 41.7°)
    let Some(py) = mujoco_python() else {
        return;
    };
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/hands/allegro/sphere_servo.toml"
    );
    let spec = planner::hand::HandSpec::from_file(path.as_ref()).unwrap();
    let planner = planner::hand::HandPlanner::from_spec(&spec).unwrap();
    assert_eq!(planner.model().hand.motion.rate, 100.0);
    let v = replay(&py, &planner, "allegro_servo");
    let ends = v["subsegment_errors_deg"].as_array().unwrap();
    assert_eq!(ends.len(), 20, "{v}");
    assert_eq!(v["dropped"], false, "{v}");
    assert!(ends.iter().all(|e| e.as_f64().unwrap() < 5.0), "{v}");
    assert!(v["final_error_deg"].as_f64().unwrap() < 5.0, "{v}");
    assert!(
        v["max_position_drift"].as_f64().unwrap() < 0.002,
        "the ball sank (measured 1.5 mm): {v}"
    );
    assert_eq!(
        v["contacts_missing_at_subsegment_ends"],
        serde_json::json!([]),
        "{v}"
    );
}
