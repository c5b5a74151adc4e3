//! `strata check`: the Lie algebra rank condition (smooth) or stratified manipulability
//! (stratified systems and hands) at a point.

use crate::common::*;
use lie_core::{Basis, BasisKind};
use serde_json::json;
use std::path::Path;

/// Result of `strata check`: the report text and whether every checked field set is controllable.
pub struct CheckOutcome {
    /// Text or JSON.
    pub text: String,
    /// Rank condition holds.
    pub controllable: bool,
}

/// `strata check`: the Lie algebra rank condition of each field set (the system's fields, or
/// each stratum's) at a point, raising the bracket degree until the rank is full.
pub fn check_output(
    sys: &lie_core::system::System,
    at: Option<&[f64]>,
    max_degree: usize,
    format: Format,
) -> Result<CheckOutcome, String> {
    use lie_core::field::{basis_fields, rank_at};
    let n = sys.states().len();
    let x: Vec<f64> = match at {
        Some(x) if x.len() != n => {
            return Err(format!(
                "--at has {} numbers but {} has {} states ({})",
                x.len(),
                sys.name(),
                n,
                sys.states().join(", ")
            ))
        }
        Some(x) => x.to_vec(),
        None => vec![0.0; n],
    };
    if max_degree == 0 {
        return Err("--degree must be at least 1".into());
    }
    if sys.is_stratified() {
        return stratified_check(sys, &x, max_degree, format);
    }
    let sets = vec![("fields".to_string(), sys.fields().to_vec())];
    // the degree from the one search; the spanning set at it from the symbolic fields
    let found = lie_core::controllability::least_controllable_degree(
        sys,
        std::slice::from_ref(&x),
        max_degree,
    )
    .map_err(|e| e.to_string())?;
    let mut sys = sys.clone();
    let params = sys.param_values();
    let mut all_ok = true;
    let mut text = format!(
        "# {} at ({})\n",
        sys.name(),
        x.iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let mut json_sets = Vec::new();
    for (label, fields) in sets {
        let vf: Vec<lie_core::field::VectorField> =
            fields.iter().map(|f| f.field.clone()).collect();
        let names: Vec<&str> = fields.iter().map(|f| f.name.as_str()).collect();
        let k = found.tried;
        let basis = Basis::new(BasisKind::Hall, vf.len(), k).map_err(|e| e.to_string())?;
        let bf = basis_fields(sys.pool_mut(), &vf, &basis).map_err(|e| e.to_string())?;
        let r = rank_at(sys.pool(), &bf, &x, &params, 1e-9);
        let rename = |e: usize| {
            let mut t = basis.tree(e).to_string();
            for (i, nm) in names.iter().enumerate().rev() {
                t = t.replace(&format!("g{}", i + 1), nm);
            }
            t
        };
        let ok = r.rank == n;
        all_ok &= ok;
        let brackets: Vec<String> = r.achieving.iter().map(|&e| rename(e)).collect();
        text.push_str(&format!(
            "{label}: rank {} of {n} with brackets up to degree {k} — {}\n  spanning set: {}\n  smallest singular value: {:.3e}\n",
            r.rank,
            if ok { "controllable (rank condition holds)" } else { "NOT controllable here" },
            brackets.join(", "),
            r.smallest_singular_value
        ));
        for m in &r.missing {
            let v: Vec<String> = m.iter().map(|c| format!("{c:.4}")).collect();
            text.push_str(&format!("  missing direction: ({})\n", v.join(", ")));
        }
        json_sets.push(json!({"set": label, "rank": r.rank, "dim": n, "degree": k, "controllable": ok,
            "brackets": brackets, "missing": r.missing, "smallest_singular_value": r.smallest_singular_value}));
    }
    let text = match format {
        Format::Json => {
            json!({"system": sys.name(), "at": x, "controllable": all_ok, "sets": json_sets})
                .to_string()
        }
        _ => text,
    };
    Ok(CheckOutcome {
        text,
        controllable: all_ok,
    })
}

/// `strata check` for a stratified spec: stratified manipulability on the bottom stratum (seed
/// §3) — the rank of the stratified extended system with brackets up to the least degree that
/// spans the bottom stratum's tangent space, its generators and how each was brought down.
fn stratified_check(
    sys: &lie_core::system::System,
    x: &[f64],
    max_degree: usize,
    format: Format,
) -> Result<CheckOutcome, String> {
    use lie_core::controllability::least_controllable_degree;
    use lie_core::stratified::StratifiedExtension;
    use planner::stratified::Layout;
    let ext = StratifiedExtension::new(sys, None).map_err(|e| e.to_string())?;
    let layout = Layout::new(sys, &ext);
    // the one degree search (the rank test of the stratified extended system at x)
    let found = least_controllable_degree(sys, &[x.to_vec()], max_degree.max(1))
        .map_err(|e| e.to_string())?;
    let k = found.tried;
    let m = found
        .reports
        .into_iter()
        .next()
        .ok_or_else(|| format!("a field of {} is not finite at {x:?}", sys.name()))?;
    let ok = m.rank == m.dim;
    let bottom = layout.contact_names(layout.bottom).join(", ");
    let mut text = format!(
        "# {} (stratified) at ({})\nbottom stratum [{bottom}] (dimension {}): rank {} with brackets up to degree {k} — {}\n",
        sys.name(),
        x.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(", "),
        m.dim,
        m.rank,
        if ok { "stratified manipulable" } else { "NOT stratified manipulable here" }
    );
    for g in &ext.generators {
        text += &format!(
            "  generator {} from stratum [{}]: {:?}\n",
            g.name,
            layout.contact_names(g.stratum).join(", "),
            g.transfer
        );
    }
    for e in &ext.excluded {
        text += &format!("  not used: {}: {}\n", e.name, e.reason);
    }
    for d in &m.missing {
        let v: Vec<String> = d.iter().map(|c| format!("{c:.4}")).collect();
        text += &format!("  missing direction: ({})\n", v.join(", "));
    }
    let text = match format {
        Format::Json => json!({"system": sys.name(), "at": x, "controllable": ok, "bottom": bottom,
            "dim": m.dim, "rank": m.rank, "degree": k, "missing": m.missing,
            "generators": ext.generators.iter().map(|g| json!({"field": g.name,
                "stratum": layout.contact_names(g.stratum), "transfer": format!("{:?}", g.transfer)})).collect::<Vec<_>>()})
        .to_string(),
        _ => text,
    };
    Ok(CheckOutcome {
        text,
        controllable: ok,
    })
}

/// `strata check`: every kind of spec through the one loader; a hand is checked at its nominal
/// grasp unless `--at` is given. Exit status 1 when the condition fails.
pub fn run(
    spec: &Path,
    at: Option<&str>,
    max_degree: usize,
    format: Format,
) -> Result<std::process::ExitCode, String> {
    let loaded = planner::spec::load(spec).map_err(|e| e.to_string())?;
    let sys = loaded.system().map_err(|e| e.to_string())?;
    let at = match (at, &loaded) {
        (Some(t), _) => Some(parse_numbers(t, "--at").map_err(|e| e.to_string())?),
        (None, planner::spec::Spec::Hand(h)) => Some(
            planner::hand::HandModel::from_spec(h)
                .nominal_state()
                .map_err(|e| e.to_string())?,
        ),
        (None, _) => None,
    };
    let out = check_output(&sys, at.as_deref(), max_degree, format)?;
    write_output(None, &out.text)?;
    Ok(if out.controllable {
        std::process::ExitCode::SUCCESS
    } else {
        std::process::ExitCode::from(1)
    })
}
