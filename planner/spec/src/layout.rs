//! The shape of a stratified system as plain data: strata, their fields and lifts, and how
//! each generator of the extended system was brought to the bottom stratum (generated as
//! `layout()` by lie-codegen, or built from the symbolic extension at run time).

use lie_core::stratified::{StratifiedExtension, Transfer};
use lie_core::system::System;

/// The shape of a stratified system, as the planner needs it.
#[derive(Clone, Debug)]
pub struct Layout {
    /// Constraint names.
    pub constraints: Vec<String>,
    /// For every stratum: its contacts (constraint indices), field names, lift field indices.
    pub strata: Vec<StratumLayout>,
    /// Index of the bottom stratum.
    pub bottom: usize,
    /// Generators `(stratum, field, transfer)` of the extended system, in order.
    pub generators: Vec<(usize, usize, Transfer)>,
    /// Pairs `(i, j)` (generator, constraint) where `⟨dΦ_j, b_i⟩` is not identically zero
    /// (seed eq. 14), checked numerically on the path from the constraint gradients and the
    /// generator fields.
    pub tangency: Vec<(usize, usize)>,
}

/// One stratum of a [`Layout`].
#[derive(Clone, Debug)]
pub struct StratumLayout {
    /// Constraint indices that hold on it.
    pub contacts: Vec<usize>,
    /// Its fields' names, in declared order.
    pub fields: Vec<String>,
    /// Indices of its lift fields.
    pub lifts: Vec<usize>,
    /// Offset of its first field among all strata's fields.
    pub offset: usize,
}

impl Layout {
    /// The layout of `sys` with its extended system `ext`.
    pub fn new(sys: &System, ext: &StratifiedExtension) -> Layout {
        let constraints: Vec<String> = sys.constraints().iter().map(|c| c.name.clone()).collect();
        let strata = sys
            .strata()
            .iter()
            .enumerate()
            .map(|(k, s)| StratumLayout {
                contacts: s.contacts.clone(),
                fields: s.fields.iter().map(|f| f.name.clone()).collect(),
                lifts: ext.lifts[k].clone(),
                offset: ext.field_offsets[k],
            })
            .collect();
        let pairs: Vec<(usize, usize)> = ext
            .generators
            .iter()
            .enumerate()
            .flat_map(|(i, g)| g.tangency.iter().map(move |&(j, _)| (i, j)))
            .collect();
        Layout {
            constraints,
            strata,
            bottom: ext.bottom,
            generators: ext
                .generators
                .iter()
                .map(|g| (g.stratum, g.field, g.transfer))
                .collect(),
            tangency: pairs,
        }
    }

    /// Contact names of stratum `k`.
    pub fn contact_names(&self, k: usize) -> Vec<String> {
        self.strata[k]
            .contacts
            .iter()
            .map(|&j| self.constraints[j].clone())
            .collect()
    }

    /// Total number of fields over all strata.
    pub fn total_fields(&self) -> usize {
        self.strata.iter().map(|s| s.fields.len()).sum()
    }
}
