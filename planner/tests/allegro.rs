//! The Allegro hand from its URDF (issue 25): the whole hand from one file
//! (examples/hands/allegro), palm up, turning a sphere of radius 0.035 m by 2π about the palm
//! normal.

use planner::hand::{HandPlanner, HandSpec};

fn allegro(spec: &str) -> HandSpec {
    let path = format!(
        "{}/../examples/hands/allegro/{spec}",
        env!("CARGO_MANIFEST_DIR")
    );
    HandSpec::from_file(path.as_ref()).unwrap()
}

#[test]
fn the_whole_hand_comes_from_one_urdf() {
    let spec = allegro("sphere.toml");
    let h = &spec.hand;
    let joints: Vec<&str> = h
        .kinematics
        .iter()
        .flat_map(|k| k.joints.iter().map(String::as_str))
        .collect();
    let want: Vec<String> = (0..16).map(|j| format!("joint_{j}.0")).collect();
    assert_eq!(joints, want.iter().map(String::as_str).collect::<Vec<_>>());
    // limits, tip radius and contact point from the URDF; every base is the palm's pose
    assert_eq!(h.kinematics[0].limits.as_ref().unwrap()[1], [-0.196, 1.61]);
    assert!(h.fingers.iter().all(|f| f.radius == 0.012));
    for f in &h.fingers {
        assert_eq!(f.base, [0.05, 0.0, -0.065]);
        assert_eq!(f.rpy, [0.0, -std::f64::consts::FRAC_PI_2, 0.0]);
    }
}

#[test]
fn the_allegro_turns_a_sphere_by_two_pi() {
    let planner = HandPlanner::from_spec(&allegro("sphere.toml")).unwrap();
    let task = planner.task().unwrap();
    assert!((task.angle - 2.0 * std::f64::consts::PI).abs() < 1e-15);
    let plan = planner.plan(&task).unwrap();
    let hand = &planner.model().hand;
    assert!(plan.rotation_error < 1e-9, "{}", plan.rotation_error);
    assert!(plan.mu_max * hand.safety <= hand.mu);
    // every link's collision box clears the sphere (by under a millimetre: the fingertips
    // touch it, and the distal boxes end at the tip spheres' centres), the fingers (on one
    // palm) clear each other
    let least = plan.clearance.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(least > 0.0005, "clearance {least}");
    for f in &plan.frames {
        assert!(planner
            .model()
            .fingers_apart(&f.joints, "in the test")
            .is_ok());
        for (i, th) in f.joints.iter().enumerate() {
            let k = &hand.kinematics[hand.fingers[i].kinematics];
            for (q, l) in th.iter().zip(k.limits.as_ref().unwrap()) {
                assert!(l[0] <= *q && *q <= l[1], "{}: {q} outside {l:?}", k.name);
            }
            // four joints for a three-dimensional contact: inverse kinematics spends the spare
            // one keeping the posture off its limits (toward their centre), and the finger
            // stays away from singular postures
            let (limit, manipulability) = planner.model().posture(i, th);
            assert!(limit > 0.1, "{}: {limit} from a limit", k.name);
            assert!(
                manipulability > 1e-5,
                "{}: manipulability {manipulability}",
                k.name
            );
        }
    }
}

#[test]
fn link_shapes_ride_the_chain() {
    let planner = HandPlanner::from_spec(&allegro("sphere.toml")).unwrap();
    let model = planner.model();
    let mut rng = strata_tests::rng::SampleRng::seeded(25);
    for i in 0..4 {
        let k = &model.hand.kinematics[model.hand.fingers[i].kinematics];
        // every link of the URDF chain carries its collision shape (a box per link, the tip
        // link its sphere)
        assert_eq!(k.shapes.len(), 5, "{}", k.name);
        for _ in 0..20 {
            let th: Vec<f64> = k
                .limits
                .as_ref()
                .unwrap()
                .iter()
                .map(|[lo, hi]| lo + (hi - lo) * rng.next())
                .collect();
            // the tip link's sphere sits where the chain's expressions put the fingertip
            let poses = model.solid_poses(i, &th);
            let (link, tip) = poses.last().unwrap();
            assert!(link.ends_with("_tip"), "{link}");
            let want = model.forward(i, &th).pop().unwrap();
            let d = (tip.translation.vector - nalgebra::Vector3::from(want)).norm();
            assert!(d < 1e-12, "{}: {d}", k.name);
        }
    }
}

#[test]
fn under_feedback_a_target_past_a_joint_limit_stops_the_joint_at_its_limit() {
    let planner = HandPlanner::from_spec(&allegro("sphere.toml")).unwrap();
    let model = planner.model();
    // the index finger with its abduction joint 0.13 rad past its lower limit −0.47: the tip
    // there is out of reach within the limits (no other joint moves it sideways)
    let outside = [-0.6, 0.4, 0.6, 0.5];
    let target = *model.forward(0, &outside).last().unwrap();
    let e = model
        .inverse(0, target, Some(&outside), "test")
        .unwrap_err();
    assert!(e.to_string().contains("joint_0.0"), "{e}");
    let q = model
        .inverse_within_limits(0, target, &outside, "test")
        .unwrap();
    let limits = model.hand.kinematics[0].limits.as_ref().unwrap();
    for (v, l) in q.iter().zip(limits) {
        assert!(*v >= l[0] && *v <= l[1], "{q:?}");
    }
    assert_eq!(q[0], -0.47, "the abduction joint stops at its limit: {q:?}");
    // and the tip comes no farther from the target than clamping the joints alone would put it
    let miss = |th: &[f64]| {
        let t = *model.forward(0, th).last().unwrap();
        (0..3)
            .map(|k| (t[k] - target[k]).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let clamped = [-0.47, 0.4, 0.6, 0.5];
    assert!(
        miss(&q) <= miss(&clamped) + 1e-12,
        "{} {}",
        miss(&q),
        miss(&clamped)
    );
    // a reachable target is solved exactly, as by `inverse`
    let inside = [-0.3, 0.4, 0.6, 0.5];
    let t2 = *model.forward(0, &inside).last().unwrap();
    let q2 = model.inverse_within_limits(0, t2, &inside, "test").unwrap();
    assert!(miss_to(model, &q2, t2) < 1e-9);
}

fn miss_to(model: &planner::hand::HandModel, th: &[f64], target: [f64; 3]) -> f64 {
    let t = *model.forward(0, th).last().unwrap();
    (0..3)
        .map(|k| (t[k] - target[k]).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn the_allegro_on_its_servos_plans_within_its_torque_limit() {
    // sphere_servo.toml: the ball's weight, the maker's servo gains and torque limit, the
    // joints' estimated dynamics — the spec BENCHMARKS.md's MuJoCo runs are made from
    let spec = allegro("sphere_servo.toml");
    let servo = spec.hand.servo.expect("[servo]");
    assert_eq!(
        (servo.kp, servo.kd, servo.torque_limit),
        (0.75, 0.019, Some(0.7))
    );
    assert_eq!(
        (servo.dynamics.armature, servo.dynamics.damping),
        (3e-4, 0.01)
    );
    assert_eq!(spec.hand.weight.map(|w| w.mass), Some(0.05));
    let planner = HandPlanner::from_spec(&spec).unwrap();
    let plan = planner.plan(&planner.task().unwrap()).unwrap();
    // every joint's feed-forward torque within the servo's limit, every held finger within
    // its friction cone
    let traj = planner.trajectory(&plan, 50.0).unwrap();
    planner::hand::check_torques(planner.model(), &traj).unwrap();
    assert!(traj.cone_use < 1.0, "{}", traj.cone_use);
}

#[test]
fn the_trajectorys_clearances_checked_in_parallel_are_those_sample_by_sample() {
    // the trajectory checks its samples' clearances in chunks on every core, each chunk with
    // its own least values: the least clearances are bit for bit those of every sample
    // checked on its own, in order
    let planner = HandPlanner::from_spec(&allegro("sphere.toml")).unwrap();
    let plan = planner.plan(&planner.task().unwrap()).unwrap();
    let traj = planner.trajectory(&plan, 50.0).unwrap();
    let model = planner.model();
    let nf = model.hand.fingers.len();
    let (mut links, mut apart, mut palm) = (vec![f64::INFINITY; nf], f64::INFINITY, f64::INFINITY);
    for x in traj.samples.iter().step_by(3).chain(traj.samples.last()) {
        for (i, th) in x.joints.iter().enumerate() {
            links[i] = links[i].min(model.clearance(i, th, &x.rotation, x.position).0);
        }
        apart = apart.min(model.fingers_apart(&x.joints, "test").unwrap());
        palm = palm.min(model.palm_clearance(&x.rotation, x.position));
    }
    // every third sample: a bound of the least (equal where the least is among them)
    for (got, sampled) in traj.clearance.iter().zip(&links) {
        assert!(got <= sampled, "{got} {sampled}");
    }
    assert!(traj.finger_distance <= apart && traj.palm_clearance <= palm);
    // all samples: the same bits
    for x in &traj.samples {
        for (i, th) in x.joints.iter().enumerate() {
            links[i] = links[i].min(model.clearance(i, th, &x.rotation, x.position).0);
        }
        apart = apart.min(model.fingers_apart(&x.joints, "test").unwrap());
        palm = palm.min(model.palm_clearance(&x.rotation, x.position));
    }
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&traj.clearance), bits(&links));
    assert_eq!(traj.finger_distance.to_bits(), apart.to_bits());
    assert_eq!(traj.palm_clearance.to_bits(), palm.to_bits());
}

#[test]
fn the_joints_default_dynamics_are_the_fingers_own_scale() {
    // sphere.toml gives no [servo]: its joints' armature is the largest inertia a joint
    // moves (its links' masses about its origin, straight fingers), not the generic 0.05
    let spec = allegro("sphere.toml");
    let index = planner::hand::JointDynamics::of_links(&spec.hand.kinematics[..1]);
    // joint_0.0 carries link_0.0 (0.01 kg, its centre 0.0082 out), link_1.0 (0.05, 0.0164 +
    // 0.027), link_2.0 (0.04, 0.0704 + 0.0192), link_3.0 (0.03, 0.1088 + 0.01335) and the tip
    // (0.01, 0.1355): the URDF's own numbers
    let want = 0.01 * 0.0082f64.powi(2)
        + 0.05 * 0.0434f64.powi(2)
        + 0.04 * 0.0896f64.powi(2)
        + 0.03 * 0.12215f64.powi(2)
        + 0.01 * 0.1355f64.powi(2);
    assert!(
        (index.armature - want).abs() < 1e-12 * want,
        "{index:?} against {want}"
    );
    assert_eq!(index.damping, index.armature);
    let hand = spec.hand.joint_dynamics();
    assert!(
        hand.armature >= index.armature && hand.armature < 2e-3,
        "{hand:?}"
    );
    // the MuJoCo model's joints have it
    let p = HandPlanner::from_spec(&spec).unwrap();
    let plan = p.plan(&p.task().unwrap()).unwrap();
    let xml =
        planner::hand::mjcf::model_xml(p.model(), &p.trajectory(&plan, 5.0).unwrap()).unwrap();
    assert!(
        xml.contains(&format!("armature=\"{:.9}\"", hand.armature)),
        "armature"
    );
    // a chain without masses keeps the generic placeholders
    let egg = strata_spec::load("../examples/specs/egg_hand.toml".as_ref()).unwrap();
    let strata_spec::Spec::Hand(egg) = egg else {
        panic!("a hand spec")
    };
    assert_eq!(
        egg.hand.joint_dynamics(),
        planner::hand::JointDynamics::default()
    );
}

#[test]
fn a_resumed_plan_accepts_a_link_touching_as_measured() {
    // a closed loop measures the index's distal box already in the ball (MuJoCo's soft
    // contacts): the rest of the task is planned from there — that link may stay as deep as
    // twice the measured depth, every other as deep as a hundredth of the ball's size — where
    // a fresh plan refuses any link inside
    let spec = allegro("sphere.toml");
    let p = HandPlanner::from_spec(&spec).unwrap();
    let task = p.task().unwrap();
    let plan = p.plan(&task).unwrap();
    assert!(plan.link_allowance.iter().all(|a| *a == 0.0));
    let start = &plan.frames[plan.charts[1]];
    // every resumed plan allows a hundredth of the ball's size; one touching, more
    let floor = planner::hand::RESUMED_LINK_FLOOR * p.model().size();
    // the index's contact slid over the ball until its distal box enters it (README: at the
    // ball's sides it does)
    let mut touched = None;
    'search: for dir in [[0.0, -1.0], [-1.0, 0.0], [1.0, 0.0], [0.0, 1.0]] {
        for k in 1..40 {
            let d = 0.01 * k as f64;
            let resume = planner::hand::Resume {
                subsegment: 1,
                rotation: start.r,
                position: start.p,
                contacts: start
                    .fingers
                    .iter()
                    .enumerate()
                    .map(|(i, f)| match i {
                        0 => [f[0] + d * dir[0], f[1] + d * dir[1]],
                        _ => [f[0], f[1]],
                    })
                    .collect(),
                joints: Some(start.joints.clone()),
            };
            let data = &mut planner::hand::HandData::new();
            match p.replan(&task, &resume, &p.settings(), data) {
                Ok(rest) if rest.link_allowance[0] > floor => {
                    touched = Some(rest);
                    break 'search;
                }
                Ok(_) => continue,
                // out of reach or limits this way: the next direction
                Err(_) => continue 'search,
            }
        }
    }
    let rest = touched.expect("the index's box enters the ball somewhere");
    assert!(rest.link_allowance[1..].iter().all(|a| *a == floor));
    assert!(rest.clearance[0] < 0.0 && rest.clearance[0] >= -rest.link_allowance[0]);
    assert!(rest.rotation_error < 1e-9, "{}", rest.rotation_error);
    // and its trajectory is checked with the same allowance
    let traj = p.trajectory(&rest, 20.0).unwrap();
    assert!(traj.clearance[0] >= -rest.link_allowance[0]);
}
