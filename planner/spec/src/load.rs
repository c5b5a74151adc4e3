//! One loader for every spec: [`load`] reads a smooth or stratified system spec (DESIGN.md §4)
//! or a hand spec (one with an `[object]` table, [`crate::hand_spec`]) through the one reader
//! of inputs (`lie_core::input`: regular files only, size-limited, recorded). The generator
//! (`lie-codegen`) and every front door (the `strata` program, the examples, the tests) load
//! through it.
//!
//! ```
//! let spec = strata_spec::load("../../examples/specs/egg_hand.toml".as_ref()).unwrap();
//! assert!(matches!(spec, strata_spec::Spec::Hand(_)));
//! ```

use crate::hand_spec::HandSpec;
use lie_core::system::{SpecError, System};
use std::path::Path;

/// A parsed spec of any kind.
#[derive(Clone, Debug)]
pub enum Spec {
    /// A smooth or stratified system (DESIGN.md §4).
    System(Box<System>),
    /// A hand (an `[object]` table: [`crate::hand_spec`]).
    Hand(Box<HandSpec>),
}

impl Spec {
    /// The system the spec defines (for a hand, its stratified system).
    pub fn system(&self) -> Result<System, SpecError> {
        match self {
            Spec::System(s) => Ok((**s).clone()),
            Spec::Hand(h) => h.hand.system(),
        }
    }
}

/// Read any spec: a hand spec when it has an `[object]` table, a system spec otherwise. Errors
/// name the file; an unknown key lists the keys of the kind it was read as.
pub fn load(path: &Path) -> Result<Spec, SpecError> {
    let (text, label) = lie_core::system::read_spec(path)?;
    parse(&text, &label)
}

/// [`load`] from text already read (`label` names it in errors).
pub fn parse(text: &str, label: &str) -> Result<Spec, SpecError> {
    if HandSpec::is_hand_spec(text) {
        Ok(Spec::Hand(Box::new(HandSpec::from_toml(text, label)?)))
    } else {
        Ok(Spec::System(Box::new(System::from_toml(text, label)?)))
    }
}
