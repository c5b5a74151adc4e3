//! Vector-field brackets against hand-derived ones and against finite differences of the
//! numeric fields.

use lie_core::basis::{Basis, BasisKind};
use lie_core::field::{basis_fields, bracket, rank_at, VectorField};
use lie_core::system::{System, SystemBuilder};
use lie_core::tape::Tape;
use proptest::prelude::*;

fn eval(sys: &System, f: &VectorField, x: &[f64]) -> Vec<f64> {
    let tape = Tape::compile(sys.pool(), &f.0);
    let mut out = vec![0.0; f.0.len()];
    tape.eval(x, &sys.param_values(), &mut out);
    out
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| (x - y).abs() <= tol * (1.0 + y.abs()))
}

fn car() -> System {
    // kinematic car (x, y, θ, φ): g1 = (cos θ, sin θ, tan φ / l, 0), g2 = ∂φ
    SystemBuilder::new("car")
        .states(["x", "y", "theta", "phi"])
        .param("l", 2.0)
        .field("drive", ["cos(theta)", "sin(theta)", "tan(phi) / l", "0"])
        .field("steer", ["0", "0", "0", "1"])
        .build()
        .unwrap()
}

#[test]
fn hand_derived_brackets() {
    // unicycle: [drive, turn] = (sin θ, −cos θ, 0)
    let mut u = SystemBuilder::new("unicycle")
        .states(["x", "y", "theta"])
        .field("drive", ["cos(theta)", "sin(theta)", "0"])
        .field("turn", ["0", "0", "1"])
        .build()
        .unwrap();
    let (f, g) = (u.fields()[0].field.clone(), u.fields()[1].field.clone());
    let b = bracket(u.pool_mut(), &f, &g);
    let th: f64 = 0.7;
    assert!(close(
        &eval(&u, &b, &[1.0, 2.0, th]),
        &[th.sin(), -th.cos(), 0.0],
        1e-15
    ));

    // car: [drive, steer] = (0, 0, −1/(l cos²φ), 0); [drive, [drive, steer]] = (−sin θ, cos θ, 0, 0)/(l cos²φ)
    let mut c = car();
    let (f, g) = (c.fields()[0].field.clone(), c.fields()[1].field.clone());
    let b1 = bracket(c.pool_mut(), &f, &g);
    let b2 = bracket(c.pool_mut(), &f, &b1);
    let (th, phi, l) = (0.4f64, 0.3f64, 2.0);
    let k = 1.0 / (l * phi.cos().powi(2));
    assert!(close(
        &eval(&c, &b1, &[0.0, 0.0, th, phi]),
        &[0.0, 0.0, -k, 0.0],
        1e-14
    ));
    assert!(close(
        &eval(&c, &b2, &[0.0, 0.0, th, phi]),
        &[-k * th.sin(), k * th.cos(), 0.0, 0.0],
        1e-14
    ));

    // chained form (4 states): g1 = (1, 0, x2, x3), g2 = ∂2: [g1,g2] = −∂3, [g1,[g1,g2]] = ∂4
    let mut ch = SystemBuilder::new("chained")
        .states(["x1", "x2", "x3", "x4"])
        .field("g1", ["1", "0", "x2", "x3"])
        .field("g2", ["0", "1", "0", "0"])
        .build()
        .unwrap();
    let basis = Basis::new(BasisKind::Hall, 2, 3).unwrap();
    let fs: Vec<VectorField> = ch.fields().iter().map(|f| f.field.clone()).collect();
    let all = basis_fields(ch.pool_mut(), &fs, &basis).unwrap();
    let x = [0.1, 0.2, 0.3, 0.4];
    assert_eq!(eval(&ch, &all[2], &x), [0.0, 0.0, -1.0, 0.0]);
    assert_eq!(eval(&ch, &all[3], &x), [0.0, 0.0, 0.0, 1.0]);
    assert_eq!(eval(&ch, &all[4], &x), [0.0; 4]); // [g2,[g1,g2]] = 0
    let r = rank_at(ch.pool(), &all, &x, &[], 1e-10);
    assert_eq!((r.rank, r.achieving), (4, vec![0, 1, 2, 3]));
}

/// `[f, g](x) ≈ (Dg f − Df g)(x)` with central differences of the numeric fields.
fn fd_bracket(sys: &System, f: &VectorField, g: &VectorField, x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let (fx, gx) = (eval(sys, f, x), eval(sys, g, x));
    let mut out = vec![0.0; n];
    let h = 1e-6;
    for j in 0..n {
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[j] += h;
        xm[j] -= h;
        let (fp, fm, gp, gm) = (
            eval(sys, f, &xp),
            eval(sys, f, &xm),
            eval(sys, g, &xp),
            eval(sys, g, &xm),
        );
        for i in 0..n {
            let dg = (gp[i] - gm[i]) / (2.0 * h);
            let df = (fp[i] - fm[i]) / (2.0 * h);
            out[i] += dg * fx[j] - df * gx[j];
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn brackets_match_finite_differences(x in prop::collection::vec(-1.0f64..1.0, 4), which in 0usize..3) {
        let mut sys = SystemBuilder::new("mixed")
            .states(["a", "b", "c", "d"])
            .field("f", ["sin(b) * c", "a.powi(2) - d", "exp(a / 2)", "atan2(b, 2 + c)"])
            .field("g", ["sqrt(1 + a.powi(2))", "cos(c * d)", "b * d", "ln(2 + b)"])
            .field("h", ["1 / (2 + d)", "a * b * c", "tan(a / 3)", "abs(c) + 1"])
            .build()
            .unwrap();
        let fs: Vec<VectorField> = sys.fields().iter().map(|f| f.field.clone()).collect();
        let (f, g) = (&fs[which], &fs[(which + 1) % 3]);
        let b = bracket(sys.pool_mut(), f, g);
        let exact = eval(&sys, &b, &x);
        let fd = fd_bracket(&sys, f, g, &x);
        prop_assert!(close(&exact, &fd, 1e-6), "{:?} vs {:?}", exact, fd);
    }
}

#[test]
fn example_specs_parse_and_are_controllable() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/specs");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        if planner::hand::HandSpec::is_hand_spec(&text) {
            // a hand spec: its stratified system is tested in planner/tests/hand.rs
            planner::hand::HandSpec::from_toml(&text, "hand").unwrap();
            continue;
        }
        let mut sys = System::from_file(&path).unwrap();
        if sys.is_stratified() {
            continue;
        }
        let n = sys.states().len();
        let x: Vec<f64> = (0..n).map(|i| 0.1 * (i + 1) as f64).collect();
        let fs: Vec<VectorField> = sys.fields().iter().map(|f| f.field.clone()).collect();
        let basis = Basis::new(BasisKind::Hall, fs.len(), 5).unwrap();
        let all = basis_fields(sys.pool_mut(), &fs, &basis).unwrap();
        let r = rank_at(sys.pool(), &all, &x, &sys.param_values(), 1e-9);
        assert_eq!(r.rank, n, "{}", path.display());
        seen += 1;
    }
    assert!(seen >= 7);
}
