//! The stratified extended system (seed §3, DESIGN.md §3 step 2): the fields of higher strata
//! brought down to the bottom stratum `S_B`, so that the smooth Lafferriere–Sussmann machinery
//! can plan on `S_B` with all of them.
//!
//! For a higher stratum `S ⊃ S_B` (its contacts are a subset of the bottom's), the constraints
//! it releases are `R = C_B ∖ C_S`. Its fields split into
//! - **lift fields** `ℓ`, those with `L_ℓ Φ_j ≢ 0` for some released `j` — flowing `ℓ` for the
//!   lift height `ε` takes the system off `S_B` onto `S` (the *lift*), flowing `−ℓ` for `ε`
//!   brings it back (the *place*);
//! - the other fields `g`, which become generators on `S_B`:
//!   - **direct** when `[ℓ, g] = 0` for every lift field (seed eq. 11, checked symbolically):
//!     the flows commute, so lift ∘ flow g ∘ place is exactly the flow of `g` on `S_B`
//!     (seed eqs. 12–13);
//!   - **pulled back** otherwise: with `φ` the lift (the lift flows composed, in closed form by
//!     their Lie series), lift ∘ flow g ∘ place is exactly the flow of `φ^* g`
//!     (`φ^* g = (Dφ)^{-1} g∘φ`, seed §3), which depends on `ε` (the parameter
//!     [`LIFT_PARAM`] of the extended system).
//!
//! Every generator must be tangent to `S_B` (seed eq. 14: `⟨dΦ_j, b⟩ = 0` on `S_B` for the
//! bottom's constraints): where `⟨dΦ_j, b⟩` is identically zero that is proven here; otherwise
//! the expression is kept in [`Generator::tangency`] for a numeric check on the path.
//!
//! ```
//! use lie_core::stratified::{StratifiedExtension, Transfer};
//! use lie_core::system::System;
//! let spec = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/specs/walker.toml")).unwrap();
//! let sys = System::from_toml(&spec, "walker.toml").unwrap();
//! let ext = StratifiedExtension::new(&sys, None).unwrap();
//! let names: Vec<&str> = ext.generators.iter().map(|g| g.name.as_str()).collect();
//! assert_eq!(names, ["push", "swing1", "swing2"]);
//! assert_eq!(ext.generators[1].transfer, Transfer::Direct); // [lift1, swing1] = 0
//! assert_eq!(ext.codimension(), 2);
//! ```

use crate::expr::{Id, Pool};
use crate::field::{bracket, lie_derivative, pull_back, VectorField};
use crate::system::{NamedField, Stratum, System};
use crate::LieError;

/// Name of the lift-height parameter appended to the extended system's parameters.
pub const LIFT_PARAM: &str = "lift_height";

/// Default lift height `ε`.
pub const DEFAULT_LIFT: f64 = 0.05;

/// How a generator of the extended system relates to its stratum's field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transfer {
    /// A field of the bottom stratum itself.
    Bottom,
    /// A higher-stratum field that commutes with the lift (seed eq. 11): used as it is.
    Direct,
    /// A higher-stratum field pulled back by the lift diffeomorphism (seed §3).
    PullBack,
}

/// One generator of the stratified extended system.
#[derive(Clone, Debug)]
pub struct Generator {
    /// The field's name in the spec.
    pub name: String,
    /// Index of its stratum in [`System::strata`].
    pub stratum: usize,
    /// Index of the field within its stratum.
    pub field: usize,
    /// How it was brought to the bottom stratum.
    pub transfer: Transfer,
    /// `⟨dΦ_j, b⟩` for the bottom's constraints `j` where not identically zero: `(j, expr)`.
    pub tangency: Vec<(usize, Id)>,
}

/// A field left out of the extended system, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Excluded {
    /// Field (or stratum) name.
    pub name: String,
    /// Why.
    pub reason: String,
}

/// The stratified extended system on the bottom stratum.
#[derive(Clone, Debug)]
pub struct StratifiedExtension {
    /// Index of the bottom stratum in [`System::strata`].
    pub bottom: usize,
    /// Generators in order: the bottom's fields, then each higher stratum's in declared order.
    pub generators: Vec<Generator>,
    /// For every stratum, the indices of its lift fields (empty for the bottom).
    pub lifts: Vec<Vec<usize>>,
    /// Fields and strata not used, with the reason.
    pub excluded: Vec<Excluded>,
    /// The generators as a smooth system (parameters: the original ones, then [`LIFT_PARAM`]).
    pub system: System,
    /// Offset of each stratum's first field in the concatenated field list of all strata.
    pub field_offsets: Vec<usize>,
    /// The constraints that hold on the bottom stratum.
    pub bottom_contacts: Vec<usize>,
}

fn is_zero(pool: &Pool, id: Id) -> bool {
    pool.as_num(id).is_some_and(|r| r.is_zero())
}

/// The flow of `f` for time `eps` applied to the coordinates, `x ↦ Σ_k eps^k/k! L_f^k x`, when
/// the Lie series terminates (within 8 terms); `None` otherwise.
pub fn closed_form_flow(pool: &mut Pool, f: &VectorField, eps: Id) -> Option<Vec<Id>> {
    let n = f.0.len();
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut term = pool.state(i as u32);
        let mut acc = vec![term];
        let mut coeff = pool.int(1);
        let mut done = false;
        for k in 1..=8i64 {
            term = lie_derivative(pool, term, f);
            if is_zero(pool, term) {
                done = true;
                break;
            }
            let inv_k = pool.num(crate::rational::Rational::new(1, k));
            let c = pool.mul(coeff, eps);
            coeff = pool.mul(c, inv_k);
            acc.push(pool.mul(coeff, term));
        }
        if !done {
            return None;
        }
        out.push(pool.sum(&acc));
    }
    Some(out)
}

impl StratifiedExtension {
    /// Build the extended system of a stratified `sys` on its bottom stratum: the stratum with
    /// the given contacts, or (for `None`) the one with the most contacts.
    pub fn new(sys: &System, bottom_contacts: Option<&[usize]>) -> Result<Self, LieError> {
        if !sys.is_stratified() {
            return Err(LieError::Dimension(format!(
                "`{}` is a smooth system: it has no strata",
                sys.name()
            )));
        }
        let bottom = bottom_stratum(sys, bottom_contacts)?;
        if sys.params().iter().any(|p| p.0 == LIFT_PARAM) {
            return Err(LieError::Dimension(format!(
                "the parameter name `{LIFT_PARAM}` is reserved for the lift height"
            )));
        }
        let mut sys = sys.clone();
        let strata = sys.strata().to_vec();
        let phis = sys.constraints().iter().map(|c| c.phi).collect();
        let names = sys.constraints().iter().map(|c| c.name.clone()).collect();
        let (n, np) = (sys.states().len(), sys.params().len());
        let pool = sys.pool_mut();
        let mut ctx = Extending {
            phis,
            names,
            bottom,
            bottom_c: strata[bottom].contacts.clone(),
            n,
            eps: pool.param(np as u32),
            generators: Vec::new(),
            fields: Vec::new(),
        };
        let mut lifts = vec![Vec::new(); strata.len()];
        let mut excluded = Vec::new();
        let mut field_offsets = Vec::new();
        let mut offset = 0;
        for (k, s) in strata.iter().enumerate() {
            field_offsets.push(offset);
            offset += s.fields.len();
            let label = format!(
                "stratum {} ({})",
                k + 1,
                contacts_text(&ctx.names, &s.contacts)
            );
            if k != bottom && !s.contacts.iter().all(|c| ctx.bottom_c.contains(c)) {
                excluded.push(Excluded {
                    name: label,
                    reason: "not a higher stratum of the bottom stratum (it holds a constraint the bottom does not)".into(),
                });
                continue;
            }
            lifts[k] = ctx.extend_by(pool, k, s, &label)?;
        }
        let Extending {
            generators,
            fields,
            bottom_c,
            ..
        } = ctx;
        let system = extended_system(&sys, fields)?;
        Ok(StratifiedExtension {
            bottom,
            generators,
            lifts,
            excluded,
            system,
            field_offsets,
            bottom_contacts: bottom_c,
        })
    }

    /// Number of constraints that hold on the bottom stratum (its codimension).
    pub fn codimension(&self) -> usize {
        self.bottom_contacts.len()
    }
}

/// The bottom stratum: the one with exactly the given contacts, or the one with the most.
fn bottom_stratum(sys: &System, contacts: Option<&[usize]>) -> Result<usize, LieError> {
    let strata = sys.strata();
    let Some(c) = contacts else {
        return Ok((0..strata.len())
            .max_by_key(|&k| (strata[k].contacts.len(), std::cmp::Reverse(k)))
            .unwrap_or(0));
    };
    let mut want = c.to_vec();
    want.sort_unstable();
    strata
        .iter()
        .position(|s| {
            let mut have = s.contacts.clone();
            have.sort_unstable();
            have == want
        })
        .ok_or_else(|| {
            LieError::Dimension(format!(
                "no stratum has exactly the contacts {:?}",
                want.iter()
                    .map(|&j| sys.constraints()[j].name.as_str())
                    .collect::<Vec<_>>()
            ))
        })
}

/// The generators as a smooth system, with [`LIFT_PARAM`] appended to the parameters.
fn extended_system(sys: &System, fields: Vec<NamedField>) -> Result<System, LieError> {
    if fields.is_empty() {
        return Err(LieError::Dimension(
            "no field of any stratum can be used on the bottom stratum".into(),
        ));
    }
    let mut params = sys.params().to_vec();
    params.push((LIFT_PARAM.into(), DEFAULT_LIFT));
    let states = sys.states().to_vec();
    let name = format!("{}_extended", sys.name());
    let pool = sys.pool().clone();
    if pool.exhausted() {
        return Err(LieError::Budget {
            what: "the stratified extended system".into(),
            budget: pool.budget(),
        });
    }
    System::from_fields(&name, states, params, pool, fields)
        .map_err(|e| LieError::Dimension(e.to_string()))
}

/// What the extension keeps while it walks the strata.
struct Extending {
    phis: Vec<Id>,
    names: Vec<String>,
    bottom: usize,
    bottom_c: Vec<usize>,
    n: usize,
    eps: Id,
    generators: Vec<Generator>,
    fields: Vec<NamedField>,
}

impl Extending {
    /// Bring stratum `k`'s non-lift fields down to the bottom stratum; returns its lift fields.
    fn extend_by(
        &mut self,
        pool: &mut Pool,
        k: usize,
        s: &Stratum,
        label: &str,
    ) -> Result<Vec<usize>, LieError> {
        let released: Vec<usize> = (self.bottom_c.iter().copied())
            .filter(|c| !s.contacts.contains(c))
            .collect();
        let lift_ids = self.lift_fields(pool, s, &released, label)?;
        // the lift diffeomorphism φ (lift fields flown for ε in declared order), built once
        let mut phi: Option<Vec<Id>> = None;
        for (fi, f) in s.fields.iter().enumerate() {
            if lift_ids.contains(&fi) {
                continue;
            }
            let decoupled = lift_ids.iter().all(|&li| {
                let b = bracket(pool, &s.fields[li].field, &f.field);
                b.0.iter().all(|&c| is_zero(pool, c))
            });
            let (field, transfer) = if k == self.bottom {
                (f.field.clone(), Transfer::Bottom)
            } else if decoupled {
                (f.field.clone(), Transfer::Direct)
            } else {
                if phi.is_none() {
                    phi = Some(lift_map(
                        pool, &s.fields, &lift_ids, self.eps, self.n, label,
                    )?);
                }
                (
                    pulled_back(pool, f, phi.as_deref().expect("just built"))?,
                    Transfer::PullBack,
                )
            };
            let tangency = self.tangency(pool, &field);
            let name = f.name.clone();
            self.generators.push(Generator {
                name: name.clone(),
                stratum: k,
                field: fi,
                transfer,
                tangency,
            });
            self.fields.push(NamedField { name, field });
        }
        Ok(lift_ids)
    }

    /// The lift fields of a stratum: those with `L_ℓ Φ_j ≢ 0` for a released constraint `j`;
    /// an error when some released constraint has none.
    fn lift_fields(
        &self,
        pool: &mut Pool,
        s: &Stratum,
        released: &[usize],
        label: &str,
    ) -> Result<Vec<usize>, LieError> {
        let leaves = |pool: &mut Pool, j: usize, f: &NamedField| {
            let d = lie_derivative(pool, self.phis[j], &f.field);
            !is_zero(pool, d)
        };
        let lift_ids: Vec<usize> = (0..s.fields.len())
            .filter(|&fi| released.iter().any(|&j| leaves(pool, j, &s.fields[fi])))
            .collect();
        for &j in released {
            if !lift_ids.iter().any(|&fi| leaves(pool, j, &s.fields[fi])) {
                return Err(LieError::Dimension(format!(
                    "{label}: no field leaves the constraint `{}`, so the stratum cannot be reached from the bottom stratum",
                    self.names[j]
                )));
            }
        }
        Ok(lift_ids)
    }

    /// `⟨dΦ_j, b⟩` for the bottom's constraints where not identically zero (seed eq. 14).
    fn tangency(&self, pool: &mut Pool, field: &VectorField) -> Vec<(usize, Id)> {
        let mut out = Vec::new();
        for &j in &self.bottom_c {
            let d = lie_derivative(pool, self.phis[j], field);
            if !is_zero(pool, d) {
                out.push((j, d));
            }
        }
        out
    }
}

/// `φ^* g = (Dφ)^{-1} g∘φ` (seed §3), refused when the pool's budget ran out.
fn pulled_back(pool: &mut Pool, f: &NamedField, phi: &[Id]) -> Result<VectorField, LieError> {
    let pulled = pull_back(pool, &f.field, phi)?;
    if pool.exhausted() {
        return Err(LieError::Budget {
            what: format!("the pull-back of `{}` along the lift", f.name),
            budget: pool.budget(),
        });
    }
    Ok(pulled)
}

fn contacts_text(names: &[String], c: &[usize]) -> String {
    if c.is_empty() {
        "no contacts".into()
    } else {
        c.iter()
            .map(|&j| names[j].as_str())
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The lift map `φ`: the lift fields flown for `ε` in declared order, in closed form.
fn lift_map(
    pool: &mut Pool,
    fields: &[NamedField],
    lift_ids: &[usize],
    eps: Id,
    n: usize,
    label: &str,
) -> Result<Vec<Id>, LieError> {
    let mut map: Vec<Id> = (0..n as u32).map(|i| pool.state(i)).collect();
    for &li in lift_ids {
        let step = closed_form_flow(pool, &fields[li].field, eps).ok_or_else(|| {
            LieError::Dimension(format!(
                "{label}: the flow of the lift field `{}` has no closed form (its Lie series does not terminate), so higher-stratum fields that do not commute with it cannot be pulled back",
                fields[li].name
            ))
        })?;
        // φ_new = step ∘ φ: apply φ first, then this lift
        map = step.iter().map(|&c| pool.substitute(c, &map)).collect();
    }
    Ok(map)
}
