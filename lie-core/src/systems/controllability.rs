//! Controllability: the rank of a system's Hall brackets at a point (the Lie algebra rank
//! condition), stratified manipulability on the bottom stratum of a stratified system (seed
//! §3: the stratified extended system spans the bottom stratum's tangent space), and the least
//! bracket degree at which either holds — the one search every front door uses (`strata
//! check|plan|gen`, `lie_codegen::Config`, the planners).
//!
//! ```
//! use lie_core::controllability::least_controllable_degree;
//! use lie_core::system::SystemBuilder;
//! let unicycle = SystemBuilder::new("unicycle").states(["x", "y", "th"])
//!     .field("drive", ["cos(th)", "sin(th)", "0"]).field("turn", ["0", "0", "1"])
//!     .build().unwrap();
//! let found = least_controllable_degree(&unicycle, &[vec![0.0; 3]], 6).unwrap();
//! assert_eq!(found.degree, Some(2)); // [drive, turn] is the sideways motion
//! ```

use crate::eval::{InterpretedSystem, SystemEval};
use crate::stratified::StratifiedExtension;
use crate::system::System;
use crate::LieError;

/// The outcome of [`least_controllable_degree`].
#[derive(Clone, Debug)]
pub struct DegreeSearch {
    /// The least degree at which the rank condition (manipulability for a stratified system)
    /// holds at every point, or `None` if it does not up to the highest degree tried.
    pub degree: Option<usize>,
    /// The degree the reports are for: `degree`, or the highest tried.
    pub tried: usize,
    /// At every point, the rank test at `tried`.
    pub reports: Vec<Manipulability>,
}

/// Whether every extended field of `gen` is finite at `x`.
fn finite_at(gen: &dyn SystemEval, x: &[f64], p: &[f64]) -> bool {
    let mut b = vec![0.0; gen.dim() * gen.extended_len()];
    gen.extended(x, p, &mut b);
    x.iter().chain(&b).all(|v| v.is_finite())
}

/// The least bracket degree `k ≤ max_degree` at which the Hall brackets of `sys`'s fields span
/// the tangent space at every point of `points` — for a stratified system, at which its
/// stratified extended system on the bottom stratum spans that stratum's tangent space (the
/// points must lie on the bottom stratum). Points where a field is not finite are skipped.
pub fn least_controllable_degree(
    sys: &System,
    points: &[Vec<f64>],
    max_degree: usize,
) -> Result<DegreeSearch, LieError> {
    let n = sys.states().len();
    if let Some(x) = points.iter().find(|x| x.len() != n) {
        return Err(LieError::Dimension(format!(
            "a point has {} numbers but `{}` has {n} states ({})",
            x.len(),
            sys.name(),
            sys.states().join(", ")
        )));
    }
    let (base, extension, bottom) = if sys.is_stratified() {
        let ext = StratifiedExtension::new(sys, None)?;
        let bottom = ext.bottom_contacts.clone();
        (sys, Some(ext), bottom)
    } else {
        (sys, None, Vec::new())
    };
    let strata = InterpretedSystem::new(base, 1)?;
    let params = base.param_values();
    let (gen_sys, ext_params) = match &extension {
        Some(e) => (&e.system, e.system.param_values()),
        None => (base, params.clone()),
    };
    let mut last = None;
    for k in 1..=max_degree.max(1) {
        let gen = InterpretedSystem::new(gen_sys, k)?;
        let reports: Vec<Manipulability> = points
            .iter()
            .filter(|x| finite_at(&gen, x, &ext_params))
            .map(|x| manipulability(&strata, &gen, &bottom, &params, &ext_params, x))
            .collect();
        let ok = reports.iter().all(|m| m.rank == m.dim);
        last = Some((k, reports));
        if ok {
            let (k, reports) = last.expect("just set");
            return Ok(DegreeSearch {
                degree: Some(k),
                tried: k,
                reports,
            });
        }
    }
    let (tried, reports) = last.expect("max_degree >= 1");
    Ok(DegreeSearch {
        degree: None,
        tried,
        reports,
    })
}

/// Stratified manipulability at a point (seed §3): whether the stratified extended system spans
/// the tangent space of the bottom stratum.
#[derive(Clone, Debug)]
pub struct Manipulability {
    /// Dimension of the bottom stratum, `n − c`.
    pub dim: usize,
    /// Rank of the extended system there.
    pub rank: usize,
    /// Orthonormal directions of the bottom stratum's tangent space that no field reaches.
    pub missing: Vec<Vec<f64>>,
}

/// [`Manipulability`] at `x` of the extended system `ext` (its extended fields: the Hall
/// brackets of the generators) on the submanifold where the constraints `bottom` of `strata`
/// vanish — for a smooth system (no constraints) the Lie algebra rank condition itself.
pub fn manipulability(
    strata: &dyn SystemEval,
    ext: &dyn SystemEval,
    bottom: &[usize],
    params: &[f64],
    ext_params: &[f64],
    x: &[f64],
) -> Manipulability {
    use nalgebra::DMatrix;
    let n = strata.dim();
    let c = strata.constraints_len();
    let mut grad = vec![0.0; n * c];
    strata.constraint_gradients(x, params, &mut grad);
    // orthonormal basis of ker dΦ_B (the tangent space), from the SVD of the gradients
    let d = DMatrix::from_fn(n, bottom.len(), |i, j| grad[bottom[j] * n + i]);
    let tangent = complement(&d, n);
    let s = ext.extended_len();
    let mut b = vec![0.0; n * s];
    ext.extended(x, ext_params, &mut b);
    let bm = DMatrix::from_column_slice(n, s, &b);
    let scale = bm.iter().fold(1.0f64, |a, v| a.max(v.abs()));
    // the span of the fields, then what of the tangent space lies outside it
    let svd = bm.clone().svd(true, false);
    let u = svd.u.expect("computed");
    let span: Vec<usize> = (0..svd.singular_values.len())
        .filter(|&i| svd.singular_values[i] > 1e-9 * scale)
        .collect();
    let us = DMatrix::from_fn(n, span.len(), |i, j| u[(i, span[j])]);
    let rest = &tangent - &us * (us.transpose() * &tangent);
    let rsvd = rest.svd(true, false);
    let ru = rsvd.u.expect("computed");
    let missing: Vec<Vec<f64>> = (0..rsvd.singular_values.len())
        .filter(|&i| rsvd.singular_values[i] > 1e-6)
        .map(|i| ru.column(i).iter().copied().collect())
        .collect();
    Manipulability {
        dim: tangent.ncols(),
        rank: tangent.ncols() - missing.len(),
        missing,
    }
}

/// Orthonormal basis (columns) of the orthogonal complement of the columns of `d` in `Rⁿ`.
fn complement(d: &nalgebra::DMatrix<f64>, n: usize) -> nalgebra::DMatrix<f64> {
    let mut ortho: Vec<Vec<f64>> = Vec::new();
    for c in d.column_iter() {
        push_orthonormal(&mut ortho, c.iter().copied().collect(), 1e-12);
    }
    let spanned = ortho.len();
    for k in 0..n {
        let mut e = vec![0.0; n];
        e[k] = 1.0;
        push_orthonormal(&mut ortho, e, 1e-8);
    }
    let basis = &ortho[spanned..];
    nalgebra::DMatrix::from_fn(n, basis.len(), |i, j| basis[j][i])
}

/// Gram–Schmidt: add `v`, orthogonalised against `ortho`, when what is left exceeds `tol`.
fn push_orthonormal(ortho: &mut Vec<Vec<f64>>, mut v: Vec<f64>, tol: f64) {
    for q in ortho.iter() {
        let t: f64 = v.iter().zip(q).map(|(a, b)| a * b).sum();
        v.iter_mut().zip(q).for_each(|(a, b)| *a -= t * b);
    }
    let nv = v.iter().map(|a| a * a).sum::<f64>().sqrt();
    if nv > tol {
        v.iter_mut().for_each(|a| *a /= nv);
        ortho.push(v);
    }
}
