//! Structure-aware URDF: documents built from the format's grammar — joints of every type,
//! names with dots, dashes, digits, duplicates and NaN-like words, origins, axes and limits
//! drawn from the numbers that break arithmetic (NaN, ±inf, denormals, 1e±300, 0), mimic
//! elements, links with two parents, cycles, and nesting thousands deep. The chain between two
//! links is read and built as expression nodes; every outcome is a chain whose numbers are all
//! finite and whose nodes build, or an error — never a panic, a stack overflow or a run that takes seconds.
#![no_main]

#[path = "cpu_clock.rs"]
mod cpu_clock;
use arbitrary::{Arbitrary, Unstructured};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
struct Num(u8, f64);

fn num(n: &Num) -> String {
    match n.0 % 12 {
        0 => "NaN".into(),
        1 => "inf".into(),
        2 => "-inf".into(),
        3 => "5e-324".into(),
        4 => "1e300".into(),
        5 => "-1e-300".into(),
        6 => "0".into(),
        7 => "1e400".into(),
        8 => "x".into(),
        _ => format!("{:?}", n.1),
    }
}

#[derive(Arbitrary, Debug)]
struct J {
    name: u8,
    kind: u8,
    parent: u8,
    child: u8,
    origin: Option<[Num; 3]>,
    rpy: Option<[Num; 3]>,
    axis: Option<[Num; 3]>,
    limit: Option<(Num, Num)>,
    mimic: bool,
}

#[derive(Arbitrary, Debug)]
struct Doc {
    joints: Vec<J>,
    depth: u16,
    base: u8,
    tip: u8,
}

const NAMES: [&str; 8] = ["j0", "joint_0.0", "joint-1", "1", "NaN", "sin", "名", "j0"];

fn link(i: u8) -> String {
    format!("l{}", i % 8)
}

fn render(d: &Doc) -> String {
    let mut s = String::from("<robot name=\"r\">");
    for i in 0..8u8 {
        s += &format!("<link name=\"{}\"/>", link(i));
    }
    for j in d.joints.iter().take(64) {
        let kind = ["revolute", "continuous", "prismatic", "fixed", "floating", ""][j.kind as usize % 6];
        s += &format!("<joint name=\"{}\" type=\"{kind}\">", NAMES[j.name as usize % 8]);
        s += &format!("<parent link=\"{}\"/><child link=\"{}\"/>", link(j.parent), link(j.child));
        if j.origin.is_some() || j.rpy.is_some() {
            s += "<origin";
            if let Some(o) = &j.origin {
                s += &format!(" xyz=\"{} {} {}\"", num(&o[0]), num(&o[1]), num(&o[2]));
            }
            if let Some(o) = &j.rpy {
                s += &format!(" rpy=\"{} {} {}\"", num(&o[0]), num(&o[1]), num(&o[2]));
            }
            s += "/>";
        }
        if let Some(a) = &j.axis {
            s += &format!("<axis xyz=\"{} {} {}\"/>", num(&a[0]), num(&a[1]), num(&a[2]));
        }
        if let Some((lo, hi)) = &j.limit {
            s += &format!("<limit lower=\"{}\" upper=\"{}\"/>", num(lo), num(hi));
        }
        if j.mimic {
            s += "<mimic joint=\"j0\"/>";
        }
        s += "</joint>";
    }
    // mostly shallow; one input in 64 nests up to 40 000 deep (past the limit of 256)
    let depth = if d.depth % 64 == 0 {
        (d.depth as usize * 7) % 40_000
    } else {
        d.depth as usize % 300
    };
    s += &"<g>".repeat(depth);
    s += &"</g>".repeat(depth);
    s + "</robot>"
}

fuzz_target!(|data: &[u8]| {
    let Ok(doc) = Doc::arbitrary(&mut Unstructured::new(data)) else {
        return;
    };
    let text = render(&doc);
    let t0 = cpu_clock::thread_seconds();
    if let Ok(chain) = planner::hand::chain::urdf_chain(&text, &link(doc.base), &link(doc.tip)) {
        for j in &chain.joints {
            assert!(j.rpy.iter().chain(&j.axis).all(|v| v.is_finite()), "{j:?}");
        }
        assert!(chain.limits.iter().flatten().all(|l| l[0].is_finite() && l[1].is_finite() && l[0] <= l[1]));
        let mut pool = lie_core::expr::Pool::new();
        let built = planner::hand::chain::chain_nodes(&mut pool, &chain.joints, &["0".into(), "0".into(), "0".into()], &[]);
        assert!(built.is_ok(), "a URDF chain's numbers always build: {built:?}");
    }
    let used = cpu_clock::thread_seconds() - t0;
    assert!(used < 10.0, "a URDF took {used:.2} s of CPU time");
});
