use lie_core::eval::SystemEval;
use lie_core::system::System;
use planner::plan::{Planner, PlannerConfig};
use std::cell::Cell;
use strata_examples::generated_systems;

struct Count<'a>(&'a dyn SystemEval, Cell<usize>);
impl SystemEval for Count<'_> {
    fn name(&self) -> &str {
        self.0.name()
    }
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn params(&self) -> usize {
        self.0.params()
    }
    fn inputs(&self) -> usize {
        self.0.inputs()
    }
    fn extended_len(&self) -> usize {
        self.0.extended_len()
    }
    fn constraints_len(&self) -> usize {
        self.0.constraints_len()
    }
    fn fields(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        self.1.set(self.1.get() + 1);
        self.0.fields(x, p, out)
    }
    fn extended(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        self.0.extended(x, p, out)
    }
    fn extended_jacobians(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        self.0.extended_jacobians(x, p, out)
    }
    fn constraints(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        self.0.constraints(x, p, out)
    }
    fn constraint_gradients(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        self.0.constraint_gradients(x, p, out)
    }
    fn field_is_constant(&self, j: usize) -> bool {
        self.0.field_is_constant(j)
    }
}

fn main() {
    let spec = "specs/car_two_trailers.toml";
    let (_, generated) = generated_systems()
        .into_iter()
        .find(|(s, _)| *s == spec)
        .unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let sys = System::from_file(&root.join(spec)).unwrap();
    let p = sys.param_values();
    let goal = [0.2, 0.1, 0.1, 0.05, 0.0];
    let c = Count(generated.as_ref(), Cell::new(0));
    let config = PlannerConfig {
        segments: 24,
        ..Default::default()
    };
    let planner = Planner::new(&c, &p, config).unwrap();
    let plan = planner.plan(&[0.0; 5], &goal).unwrap();
    let mut hist = std::collections::BTreeMap::new();
    let mut x = vec![0.0; 5];
    for seg in &plan.segments {
        if seg.u[0] == 0.0 {
            x = planner::plan::simulate(&c, &p, &x, std::slice::from_ref(seg)).unwrap();
            continue;
        }
        let before = c.1.get();
        x = planner::plan::simulate(&c, &p, &x, std::slice::from_ref(seg)).unwrap();
        let k = c.1.get() - before;
        let e = hist.entry(k).or_insert((0, 0.0f64, f64::INFINITY));
        e.0 += 1;
        e.1 = e.1.max(seg.duration);
        e.2 = e.2.min(seg.duration);
    }
    println!("evals per drive segment: count, max duration, min duration {hist:?}");
    let drive = plan.segments.iter().filter(|s| s.u[0] != 0.0).count();
    let dur: f64 = plan
        .segments
        .iter()
        .filter(|s| s.u[0] != 0.0)
        .map(|s| s.duration)
        .sum();
    println!("field evals {}, segments {}, drive segments {drive}, evals per drive segment {:.1}, mean drive duration {:.3}", c.1.get(), plan.segments.len(), c.1.get() as f64 / drive as f64, dur / drive as f64);
}
