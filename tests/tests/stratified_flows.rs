//! Symbolic against numeric flows for the stratified extended system: the flow of a pulled-back
//! generator equals the real gait lift – flow – place, integrated numerically on the stratum's
//! own fields (seed §3: the flow of the pull-back is the pull-back of the flow).

use lie_core::stratified::{StratifiedExtension, Transfer};
use lie_core::system::{System, SystemBuilder};
use proptest::prelude::*;

fn rk4(sys: &System, field: &lie_core::field::VectorField, p: &[f64], x: &mut [f64], t: f64) {
    let f = |x: &[f64]| -> Vec<f64> { field.0.iter().map(|&c| sys.pool().eval(c, x, p)).collect() };
    let steps = 400;
    let h = t / steps as f64;
    for _ in 0..steps {
        let k1 = f(x);
        let y: Vec<f64> = x.iter().zip(&k1).map(|(a, b)| a + 0.5 * h * b).collect();
        let k2 = f(&y);
        let y: Vec<f64> = x.iter().zip(&k2).map(|(a, b)| a + 0.5 * h * b).collect();
        let k3 = f(&y);
        let y: Vec<f64> = x.iter().zip(&k3).map(|(a, b)| a + h * b).collect();
        let k4 = f(&y);
        for i in 0..x.len() {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn pulled_back_flow_equals_lift_flow_place(
        c in proptest::collection::vec(-1.0f64..1.0, 5),
        alpha in -1.0f64..1.0,
        eps in 0.01f64..0.3,
        t in -0.5f64..0.5,
        x0 in -0.5f64..0.5,
        a0 in -0.5f64..0.5,
    ) {
        // states (x, a, h); contact h = 0. The lift ℓ = α a ∂x + ∂h leaves it; the stratum's
        // other field g depends on h, so [ℓ, g] ≠ 0 and g must be pulled back.
        let g = [
            format!("{} + {} * h + {} * a * h + {} * h * h", c[0], c[1], c[2], c[3]),
            format!("1 + {} * h", c[4]),
            "0".to_string(),
        ];
        let sys = SystemBuilder::new("lifted")
            .states(["x", "a", "h"])
            .constraint("down", "h")
            .stratum(vec!["down".into()], vec![])
            .stratum(vec![], vec![
                ("lift".into(), vec![format!("{alpha} * a"), "0".into(), "1".into()]),
                ("g".into(), g.to_vec()),
            ])
            .build()
            .unwrap();
        let ext = StratifiedExtension::new(&sys, None).unwrap();
        prop_assert_eq!(ext.generators.len(), 1);
        prop_assume!(ext.generators[0].transfer == Transfer::PullBack);
        prop_assert!(ext.generators[0].tangency.is_empty());
        let p = [eps];
        // symbolic: flow the pulled-back generator
        let mut y = vec![x0, a0, 0.0];
        rk4(&ext.system, &ext.system.fields()[0].field, &p, &mut y, t);
        // numeric: lift for ε, flow g for t, place (−ℓ) for ε, on the stratum's fields
        let st = &sys.strata()[1];
        let mut z = vec![x0, a0, 0.0];
        rk4(&sys, &st.fields[0].field, &[], &mut z, eps);
        rk4(&sys, &st.fields[1].field, &[], &mut z, t);
        rk4(&sys, &st.fields[0].field, &[], &mut z, -eps);
        for i in 0..3 {
            prop_assert!((y[i] - z[i]).abs() < 1e-9, "{:?} vs {:?}", y, z);
        }
        prop_assert!(z[2].abs() < 1e-12, "placed back on the bottom stratum");
    }
}
