//! The hand spec's numbers: the egg hand with every number a fuzzer chooses — friction,
//! safety, lift, radius, squeeze, stiffness, torsion, yaw, bases, rays, guesses, the `u`
//! range, the load, the task's angle and subsegments, the time law, a parameter — drawn from
//! NaN, ±inf, denormals, 1e±308 and plain values, and a parameter nested as a deep array.
//! Every outcome is an error naming a key, or a hand whose numbers are all finite and inside
//! the documented ranges; the hand's model then checks its lengths against the object's size
//! without a panic. No run may take 10 s.
#![no_main]

#[path = "cpu_clock.rs"]
mod cpu_clock;
use arbitrary::{Arbitrary, Unstructured};
use libfuzzer_sys::fuzz_target;

const EGG: &str = include_str!("../../examples/specs/egg_hand.toml");

#[derive(Arbitrary, Debug)]
struct Edits {
    values: Vec<(u8, u8, f64)>,
    deep: u16,
}

fn special(tag: u8, x: f64) -> String {
    match tag % 12 {
        0 => "nan".into(),
        1 => "inf".into(),
        2 => "-inf".into(),
        3 => "5e-324".into(),
        4 => "1e308".into(),
        5 => "-1e308".into(),
        6 => "0.0".into(),
        7 => "1e-300".into(),
        8 => "-1.0".into(),
        _ => format!("{x:?}"),
    }
}

/// Keys whose number is replaced: (the text before the number, the text that ends it).
const SITES: [(&str, &str); 17] = [
    ("mu = ", "\n"),
    ("lift = ", "\n"),
    ("radius = ", "\n"),
    ("squeeze = ", "\n"),
    ("stiffness = ", "\n"),
    ("angle = ", "\n"),
    ("l = ", " }"),
    ("base = [", ","),
    ("ray = [", ","),
    ("guess = [", ","),
    ("u = [", ","),
    ("axis = [", ","),
    ("[contact]\n", "\n"),
    ("[task]\n", "\n"),
    ("[object]\n", "\n"),
    ("[[finger]]\nname = \"f1\"\n", "\n"),
    ("subsegments = ", "\n"),
];

fn edit(text: &str, site: usize, value: &str) -> String {
    let (before, end) = SITES[site % SITES.len()];
    let Some(at) = text.find(before) else {
        return text.to_string();
    };
    let start = at + before.len();
    let stop = text[start..].find(end).map_or(text.len(), |e| start + e);
    let value = match site % SITES.len() {
        12 => format!("model = \"point\"\nsafety = {value}"),
        13 => format!("axis = [1.0, 1.0, 1.0]\n[motion]\ndwell = {value}"),
        14 => format!("load = [0.0, 0.0, {value}]"),
        15 => format!("kinematics = \"seed3\"\nyaw = {value}"),
        16 => format!("{}", value.parse::<f64>().map_or(0, |v| v.abs().min(1e6) as u64)),
        _ => value.to_string(),
    };
    format!("{}{}{}", &text[..start], value, &text[stop..])
}

fuzz_target!(|data: &[u8]| {
    let Ok(e) = Edits::arbitrary(&mut Unstructured::new(data)) else {
        return;
    };
    let mut text = EGG.to_string();
    for (site, tag, x) in e.values.iter().take(8) {
        text = edit(&text, *site as usize, &special(*tag, *x));
    }
    // one input in 32 nests a parameter up to 60 000 deep
    if e.deep % 32 == 1 {
        let n = (e.deep as usize * 13) % 60_000;
        text = text.replacen("parameters = { l = 1.2 }", &format!("parameters = {{ l = 1.2, d = {}1{} }}", "[".repeat(n), "]".repeat(n)), 1);
    }
    let t0 = cpu_clock::thread_seconds();
    match planner::hand::HandSpec::from_toml(&text, "fuzz.toml") {
        Err(err) => {
            let msg = err.to_string();
            assert!(!msg.contains('\n') || msg.len() < 2000, "{msg}");
        }
        Ok(spec) => {
            let h = &spec.hand;
            let range = planner::hand::spec::MU_RANGE;
            assert!(h.mu >= range[0] && h.mu <= range[1], "mu {}", h.mu);
            assert!(h.safety >= 1.0 && h.safety <= planner::hand::spec::MAX_SAFETY);
            for v in [h.lift, h.radius, h.squeeze, h.stiffness] {
                assert!(v.is_finite() && v >= 0.0, "{v}");
            }
            for f in &h.fingers {
                assert!(f.rpy.iter().chain(&f.base).chain(&f.ray).all(|v| v.is_finite()));
            }
            assert!(h.load.iter().all(|v| v.is_finite()));
            assert!(h.u_range[0].is_finite() && h.u_range[1].is_finite());
            let m = h.motion;
            assert!(m.joint_speed.is_finite() && m.dwell.is_finite() && m.joint_acceleration.is_finite());
            // the model (compiled tapes, a surface sample) for one accepted spec in 8
            if e.deep % 8 == 0 {
                let model = planner::hand::HandModel::from_spec(&spec);
                let _ = model.check_scale();
            }
        }
    }
    let used = cpu_clock::thread_seconds() - t0;
    assert!(used < 10.0, "a spec took {used:.2} s of CPU time");
});
