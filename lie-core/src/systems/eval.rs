//! The numeric interface of a system, shared by interpreted systems (tapes built from a spec at
//! run time) and generated ones (Rust emitted by `lie-codegen`), so the planner runs both alike.
//!
//! Matrices are column-major: column j of an `n × s` matrix is `out[j*n .. (j+1)*n]`.
//!
//! ```
//! use lie_core::eval::{InterpretedSystem, SystemEval};
//! use lie_core::system::SystemBuilder;
//! let sys = SystemBuilder::new("brockett").states(["x", "y", "z"])
//!     .field("g1", ["1", "0", "-y"]).field("g2", ["0", "1", "x"]).build().unwrap();
//! let s = InterpretedSystem::new(&sys, 2).unwrap();
//! let mut b = vec![0.0; s.dim() * s.extended_len()];
//! s.extended(&[0.0, 0.0, 0.0], &[], &mut b);
//! assert_eq!(&b[6..9], &[0.0, 0.0, 2.0]); // [g1, g2] = 2 ∂z
//! ```

use crate::basis::{Basis, BasisKind};
use crate::expr::Id;
use crate::field::{basis_fields, jacobian, VectorField};
use crate::system::System;
use crate::tape::Tape;
use crate::LieError;

/// Numeric evaluation of a system's fields, brackets, Jacobians and constraints.
pub trait SystemEval: Send + Sync {
    /// Name of the system.
    fn name(&self) -> &str;
    /// Number of states n.
    fn dim(&self) -> usize;
    /// Number of parameters.
    fn params(&self) -> usize;
    /// Number of fields m (all strata's fields, in declared order, for a stratified system).
    fn inputs(&self) -> usize;
    /// Number of extended fields s (Hall brackets of the fields up to the degree).
    fn extended_len(&self) -> usize;
    /// Number of constraints.
    fn constraints_len(&self) -> usize;
    /// The fields as an `n × m` matrix.
    fn fields(&self, x: &[f64], p: &[f64], out: &mut [f64]);
    /// The extended system `[b_1(x) … b_s(x)]` as an `n × s` matrix.
    fn extended(&self, x: &[f64], p: &[f64], out: &mut [f64]);
    /// The extended system at many states: `xs` holds `k` states of `n` numbers one after
    /// another, `out` receives `k` blocks of `n × s` (each as [`Self::extended`] writes it).
    /// The default calls `extended` per state; generated code evaluates four states per
    /// step, lane by lane in vector registers, with the same bits.
    ///
    /// # Panics
    /// When `xs` is not a whole number of states or `out` is shorter than `k` blocks.
    fn extended_batch(&self, xs: &[f64], p: &[f64], out: &mut [f64]) {
        let (n, len) = (self.dim(), self.dim() * self.extended_len());
        assert!(
            n > 0 && xs.len().is_multiple_of(n) && out.len() >= xs.len() / n * len,
            "extended_batch: {} numbers are not whole states of {n}, or {} outputs are fewer than {} blocks of {len}",
            xs.len(),
            out.len(),
            xs.len() / n.max(1)
        );
        for (x, o) in xs.chunks_exact(n).zip(out.chunks_exact_mut(len.max(1))) {
            self.extended(x, p, o);
        }
    }
    /// Jacobians `∂b_j/∂x` of the extended fields, `s` column-major `n × n` blocks.
    fn extended_jacobians(&self, x: &[f64], p: &[f64], out: &mut [f64]);
    /// Constraint values `Φ_i(x)`.
    fn constraints(&self, x: &[f64], p: &[f64], out: &mut [f64]);
    /// Constraint gradients `dΦ_i` as an `n × c` matrix.
    fn constraint_gradients(&self, x: &[f64], p: &[f64], out: &mut [f64]);
    /// Field `j` alone (`n` entries): what simulating a flow along one field needs. The
    /// default evaluates every field and copies column `j`.
    fn field(&self, j: usize, x: &[f64], p: &[f64], out: &mut [f64]) {
        let n = self.dim();
        let mut all = vec![0.0; n * self.inputs()];
        self.fields(x, p, &mut all);
        out[..n].copy_from_slice(&all[j * n..(j + 1) * n]);
    }
    /// Whether field `j` is constant (no component depends on a state), so that its flow is
    /// exactly `x + t g_j`. Known symbolically; the default `false` is always safe.
    fn field_is_constant(&self, j: usize) -> bool {
        let _ = j;
        false
    }
}

/// The most bracket fields an extended system may have (the car with two trailers has 373 at
/// degree 11, generated in about 6 s; the next degree doubles the count and quadruples the
/// time).
pub const MAX_EXTENDED_FIELDS: usize = 500;

/// All expressions a system exposes, in output order (shared by the interpreter and codegen).
#[derive(Clone, Debug)]
pub struct SystemOutputs {
    /// Basis whose elements define the extended fields.
    pub basis: Basis,
    /// Fields (n per field).
    pub fields: Vec<Id>,
    /// Extended fields (n per element of `basis`).
    pub extended: Vec<Id>,
    /// Jacobians of the extended fields (n·n per field, column-major).
    pub jacobians: Vec<Id>,
    /// Constraints.
    pub constraints: Vec<Id>,
    /// Constraint gradients (n per constraint).
    pub gradients: Vec<Id>,
    /// Which fields are constant (depend on no state), one flag per field.
    pub constant_fields: Vec<bool>,
}

impl SystemOutputs {
    /// Build the expressions for `sys` with brackets up to `degree` (stratified systems: the
    /// extended fields are the fields themselves; their stratified extension is the planner's).
    pub fn new(sys: &mut System, degree: usize) -> Result<Self, LieError> {
        if degree == 0 {
            return Err(LieError::ZeroDegree);
        }
        let all: Vec<VectorField> = if sys.is_stratified() {
            sys.strata()
                .iter()
                .flat_map(|s| s.fields.iter().map(|f| f.field.clone()))
                .collect()
        } else {
            sys.fields().iter().map(|f| f.field.clone()).collect()
        };
        let n = sys.states().len();
        let degree = if sys.is_stratified() { 1 } else { degree };
        let size = crate::basis::truncated_dimension(all.len(), degree).unwrap_or(u128::MAX);
        if size > MAX_EXTENDED_FIELDS as u128 {
            return Err(LieError::TooManyBrackets {
                fields: all.len(),
                degree,
                brackets: size,
                limit: MAX_EXTENDED_FIELDS,
            });
        }
        let basis = Basis::new(BasisKind::Hall, all.len(), degree)?;
        let pool = sys.pool_mut();
        let ext = basis_fields(pool, &all, &basis)?;
        let mut jacobians = Vec::with_capacity(ext.len() * n * n);
        for f in &ext {
            let j = jacobian(pool, f);
            for c in 0..n {
                for row in &j {
                    jacobians.push(row[c]);
                }
            }
        }
        let phis: Vec<Id> = sys.constraints().iter().map(|c| c.phi).collect();
        let pool = sys.pool_mut();
        let gradients = phis
            .iter()
            .flat_map(|&phi| (0..n as u32).map(|i| pool.diff(phi, i)).collect::<Vec<_>>())
            .collect();
        if pool.exhausted() {
            return Err(LieError::Budget {
                what: format!("the Jacobians of the degree-{degree} extended system"),
                budget: pool.budget(),
            });
        }
        let constant_fields = all
            .iter()
            .map(|f| {
                let reached = pool.reachable(&f.0);
                !reached.iter().enumerate().any(|(id, &r)| {
                    r && matches!(pool.node(pool.id_at(id)), crate::expr::Node::State(_))
                })
            })
            .collect();
        Ok(SystemOutputs {
            basis,
            constant_fields,
            fields: all.iter().flat_map(|f| f.0.iter().copied()).collect(),
            extended: ext.iter().flat_map(|f| f.0.iter().copied()).collect(),
            jacobians,
            constraints: phis,
            gradients,
        })
    }
}

/// A system evaluated by compiled tapes (the interpreted path).
#[derive(Clone, Debug)]
pub struct InterpretedSystem {
    name: String,
    n: usize,
    np: usize,
    m: usize,
    s: usize,
    c: usize,
    tapes: [Tape; 5],
    /// one tape per field
    field_tapes: Vec<Tape>,
    constant_fields: Vec<bool>,
}

impl InterpretedSystem {
    /// Compile `sys` with brackets up to `degree`.
    pub fn new(sys: &System, degree: usize) -> Result<Self, LieError> {
        let mut sys = sys.clone();
        let o = SystemOutputs::new(&mut sys, degree)?;
        let n = sys.states().len();
        let pool = sys.pool();
        let tapes = [
            &o.fields,
            &o.extended,
            &o.jacobians,
            &o.constraints,
            &o.gradients,
        ]
        .map(|ids| Tape::compile(pool, ids));
        let field_tapes = o
            .fields
            .chunks(n.max(1))
            .map(|ids| Tape::compile(pool, ids))
            .collect();
        Ok(InterpretedSystem {
            name: sys.name().to_string(),
            n,
            np: sys.params().len(),
            m: o.fields.len() / n,
            s: o.extended.len() / n,
            c: o.constraints.len(),
            tapes,
            field_tapes,
            constant_fields: o.constant_fields,
        })
    }
}

impl SystemEval for InterpretedSystem {
    fn name(&self) -> &str {
        &self.name
    }
    fn dim(&self) -> usize {
        self.n
    }
    fn params(&self) -> usize {
        self.np
    }
    fn inputs(&self) -> usize {
        self.m
    }
    fn extended_len(&self) -> usize {
        self.s
    }
    fn constraints_len(&self) -> usize {
        self.c
    }
    fn fields(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        self.tapes[0].eval(x, p, out)
    }
    fn extended(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        self.tapes[1].eval(x, p, out)
    }
    fn extended_jacobians(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        self.tapes[2].eval(x, p, out)
    }
    fn constraints(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        self.tapes[3].eval(x, p, out)
    }
    fn constraint_gradients(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        self.tapes[4].eval(x, p, out)
    }
    fn field(&self, j: usize, x: &[f64], p: &[f64], out: &mut [f64]) {
        self.field_tapes[j].eval(x, p, out)
    }
    fn field_is_constant(&self, j: usize) -> bool {
        self.constant_fields.get(j).copied().unwrap_or(false)
    }
}
