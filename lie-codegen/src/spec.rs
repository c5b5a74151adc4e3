//! Specs for the generator: [`load`] (the spec layer's one loader) reads every kind (smooth,
//! stratified, hand),
//! [`resolve_degree`] finds the least bracket degree that works (or checks the one asked for),
//! and [`generate_spec`] emits the complete module a program plans with.

use crate::system::{render, system_items};
use crate::{hand, type_name, CodegenError, OpCount};
use lie_core::stratified::StratifiedExtension;
use lie_core::system::System;
use proc_macro2::Literal;
use quote::{format_ident, quote};
use std::path::Path;
use std::sync::Arc;
use strata_spec::{DegreeError, TapeGeometry};

pub use strata_spec::Spec;

/// Read any spec ([`strata_spec::load`], the one loader; re-exported for `build.rs`).
pub fn load(path: &Path) -> Result<Spec, CodegenError> {
    Ok(strata_spec::load(path)?)
}

/// Points at which a smooth system's rank condition is tested: the origin and two generic
/// points (a system singular at one of them, e.g. at the origin, is still found controllable
/// at the degree where it holds at the others only if it holds at all three).
fn test_points(sys: &System) -> Vec<Vec<f64>> {
    let n = sys.states().len();
    if sys.is_stratified() {
        // on the bottom stratum: the constraints of the specs are coordinates, zero at the origin
        return vec![vec![0.0; n]];
    }
    vec![
        vec![0.0; n],
        (0..n).map(|i| 0.31 + 0.07 * i as f64).collect(),
        (0..n).map(|i| 0.62 - 0.11 * i as f64).collect(),
    ]
}

/// The bracket degree to generate `spec` with: the least at which the rank condition holds
/// (stratified manipulability on the bottom stratum for stratified systems, at the nominal
/// grasp for hands) when `asked` is `None`; otherwise `asked`, checked — below the least degree
/// is an error naming it, and so is any other degree than the least for a hand.
pub fn resolve_degree(
    spec: &Spec,
    file: &str,
    asked: Option<usize>,
) -> Result<usize, CodegenError> {
    let found = match spec {
        Spec::Hand(h) => strata_spec::hand_degree(&h.hand, Arc::new(TapeGeometry::new(h))),
        Spec::System(sys) => strata_spec::least_degree(sys, &test_points(sys)),
    };
    let least = found.map_err(|e| degree_error(file, e))?;
    match (spec, asked) {
        (_, None) => Ok(least),
        (Spec::Hand(_), Some(k)) if k != least => Err(CodegenError::Degree {
            file: file.into(),
            asked: k,
            least,
            reason: format!(
                "is not the degree a hand plans at: it is stratified manipulable from degree {least}, and the finger-gaiting planner plans on exactly that extended system"
            ),
        }),
        (Spec::System(_), Some(k)) if k < least => Err(CodegenError::Degree {
            file: file.into(),
            asked: k,
            least,
            reason: "is too low: the brackets up to it do not span the tangent space (the rank condition fails)".into(),
        }),
        (_, Some(k)) => Ok(k),
    }
}

/// A failed degree search as the generator reports it (naming the file).
fn degree_error(file: &str, e: DegreeError) -> CodegenError {
    match e {
        DegreeError::NotControllable(f) => CodegenError::NotControllable {
            file: file.into(),
            what: format!("{} ({})", f.what, f.why),
            degree: f.degree,
            rank: f.rank,
            dim: f.dim,
            missing: strata_spec::degree::directions(&f.missing),
        },
        DegreeError::Lie(e) => CodegenError::Lie(e),
        DegreeError::Spec(e) => CodegenError::Spec(e),
        ray => CodegenError::Hand {
            file: file.into(),
            source: Box::new(ray),
        },
    }
}

/// The complete module of one spec.
#[derive(Clone, Debug)]
pub struct GeneratedSpec {
    /// The file stem (module and file name).
    pub stem: String,
    /// The formatted source.
    pub source: String,
    /// The degree used.
    pub degree: usize,
    /// Op counts per function, in emission order (prefixed by the part they belong to).
    pub ops: Vec<(String, OpCount)>,
}

/// 64-bit FNV-1a of the spec text: the generated module's `FINGERPRINT`.
pub fn fingerprint(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Generate the complete module for the spec at `path` — for a smooth system its
/// `SystemEval` and `planner()`, for a stratified one also the extended system and its layout,
/// for a hand also the surface and chains, the hand's data and its task — at `degree` (or the
/// least that works).
pub fn generate_spec(path: &Path, degree: Option<usize>) -> Result<GeneratedSpec, CodegenError> {
    let (text, label) = lie_core::system::read_spec(path)?;
    let spec = strata_spec::parse(&text, &label)?;
    let file = path
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    let degree = resolve_degree(&spec, &label, degree)?;
    let sys = spec.system()?;
    let stem = path
        .file_stem()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_else(|| sys.name().into());
    let mut ops: Vec<(String, OpCount)> = Vec::new();
    let mut push = |part: &str, o: Vec<(&'static str, OpCount)>| {
        ops.extend(o.into_iter().map(|(f, c)| (format!("{part} {f}"), c)));
    };
    let ty = format_ident!("{}", type_name(sys.name()));
    let fp = Literal::u64_suffixed(fingerprint(&text));
    let dl = Literal::usize_unsuffixed(degree);
    let mut items = quote! {
        /// The bracket degree this module was generated with.
        pub const DEGREE: usize = #dl;
        /// FNV-1a fingerprint of the spec text it was generated from.
        pub const FINGERPRINT: u64 = #fp;
    };
    let kind;
    if !sys.is_stratified() {
        kind = "smooth system";
        let (t, o) = system_items(&sys, degree)?;
        push("system", o);
        items.extend(t);
        items.extend(quote! {
            /// The planner of this system (Lafferriere–Sussmann on the generated extended
            /// system, default settings).
            pub fn planner() -> ::planner::SystemPlanner {
                ::planner::SystemPlanner::generated(Box::new(#ty), #ty::PARAM_DEFAULTS.to_vec(), DEGREE)
            }
        });
    } else {
        let ext = StratifiedExtension::new(&sys, None)?;
        let (t, o) = system_items(&sys, 1)?;
        push("strata", o);
        items.extend(t);
        let (t, o) = system_items(&ext.system, degree)?;
        push("extended", o);
        items.extend(t);
        let ety = format_ident!("{}", type_name(ext.system.name()));
        items.extend(hand::layout_fn(&strata_spec::Layout::new(&sys, &ext)));
        let states = sys.states();
        match &spec {
            Spec::Hand(h) => {
                kind = "hand";
                let (t, o) = hand::hand_items(h.as_ref(), &ty, &ety, states);
                push("geometry", o);
                items.extend(t);
            }
            Spec::System(_) => {
                kind = "stratified system";
                items.extend(quote! {
                    /// The planner of this stratified system (gaits on the generated extended
                    /// system, default settings).
                    pub fn planner() -> ::planner::StratifiedSystemPlanner {
                        ::planner::StratifiedSystemPlanner::generated(Box::new(#ty), Box::new(#ety), layout(), #ty::PARAM_DEFAULTS.to_vec(), DEGREE)
                    }
                });
            }
        }
    }
    let flat: Vec<(&'static str, OpCount)> = Vec::new();
    let mut source = render(
        &file,
        &format!(
            "{kind}, degree {degree}, fingerprint {:#018x}",
            fingerprint(&text)
        ),
        items,
        &flat,
    )?;
    // op counts after the banner line
    let nl = source.find('\n').map_or(source.len(), |i| i + 1);
    let counts: String = ops.iter().map(|(f, c)| format!("// {f}: {c}\n")).collect();
    source.insert_str(nl, &counts);
    Ok(GeneratedSpec {
        stem,
        source,
        degree,
        ops,
    })
}
