//! The grasp files of `strata grasp` (`DESIGN.md` §4): the input
//! `{"model": "point"|"soft", "torsion": γ, "contacts": [{"p": [x, y, z], "n": [x, y, z]}, …]}`
//! with `n` the object's **outward** unit normal (the finger pushes along −n), and the report
//! `{"mu_star": μ*, "rank": r, "forces": [[fx, fy, fz], …], "force_closure": bool|null}`.

use super::{
    least_friction_bounds, rank, squeeze, Certificate, Contact, ContactModel, GraspError, Method,
};
use serde::{Deserialize, Serialize};

/// A grasp to analyse, as read from JSON.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspFile {
    /// `point` (default) or `soft`.
    #[serde(default)]
    pub model: ModelName,
    /// The soft-finger torsional coefficient γ (a length; soft only).
    pub torsion: Option<f64>,
    /// The contacts.
    pub contacts: Vec<ContactEntry>,
}

/// A contact model's name.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ModelName {
    /// Point contact with friction.
    #[default]
    Point,
    /// Soft finger.
    Soft,
}

/// One contact of a [`GraspFile`].
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactEntry {
    /// Contact point.
    pub p: [f64; 3],
    /// Outward unit normal of the object.
    pub n: [f64; 3],
}

/// What `strata grasp` reports.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct GraspReport {
    /// μ* (`null` where no friction gives force closure): force closure at every μ above it.
    pub mu_star: Option<f64>,
    /// A certified lower bound on μ* (no force closure at or below it): equal to `mu_star`
    /// for the exact searches, within a relative 1e-9 of it for the cone programs unless the
    /// solver could not resolve the optimum.
    pub mu_star_lower: Option<f64>,
    /// Rank of the grasp map.
    pub rank: usize,
    /// Per contact `[fx, fy, fz]` (soft: `[fx, fy, fz, τ]`), normal components summing to 1:
    /// with `--mu` the internal force with the largest least cone margin at μ (the
    /// certificate), without it a force attaining μ*.
    pub forces: Vec<Vec<f64>>,
    /// Per contact, `μ f_n − ‖(f_t, τ/γ)‖` for those forces.
    pub margins: Vec<f64>,
    /// `‖G f‖` of those forces (scale-free).
    pub residual: Option<f64>,
    /// Whether the grasp is force closure at `--mu` (`null` without it).
    pub force_closure: Option<bool>,
    /// Which search decided μ* (`primal` or `dual`).
    pub method: Option<&'static str>,
    /// Why there is no μ*, if there is none.
    pub reason: Option<String>,
}

/// Why a grasp file cannot be analysed.
#[derive(Debug, thiserror::Error)]
pub enum GraspFileError {
    /// Not valid JSON or not the format.
    #[error("{0} (expected {{\"model\": \"point\"|\"soft\", \"torsion\": γ, \"contacts\": [{{\"p\": [x, y, z], \"n\": [x, y, z]}}, …]}})")]
    Format(#[from] serde_json::Error),
    /// A torsional coefficient where it does not belong, or none where it does.
    #[error("{0}")]
    Model(&'static str),
    /// Bad contact data.
    #[error(transparent)]
    Grasp(#[from] GraspError),
    /// A bad `--mu`.
    #[error("--mu must be a positive number, got {0}")]
    Mu(f64),
}

impl GraspFile {
    /// Parse a grasp file.
    pub fn parse(text: &str) -> Result<GraspFile, GraspFileError> {
        Ok(serde_json::from_str(text)?)
    }

    /// The contacts with inward normals, and the contact model.
    pub fn contacts(&self) -> Result<(Vec<Contact>, ContactModel), GraspFileError> {
        let model = match (self.model, self.torsion) {
            (ModelName::Point, None) => ContactModel::Point,
            (ModelName::Point, Some(_)) => {
                return Err(GraspFileError::Model(
                    "`torsion` belongs to \"model\": \"soft\"",
                ))
            }
            (ModelName::Soft, Some(t)) => ContactModel::Soft { torsion: t },
            (ModelName::Soft, None) => {
                return Err(GraspFileError::Model(
                    "\"model\": \"soft\" needs `torsion` (γ, a length)",
                ))
            }
        };
        for (i, c) in self.contacts.iter().enumerate() {
            if c.n.iter().all(|v| v.is_finite()) {
                super::check_unit(i + 1, c.n)?;
            }
        }
        let contacts = self
            .contacts
            .iter()
            .map(|c| Contact {
                p: c.p,
                n: c.n.map(|v| -v),
            })
            .collect();
        Ok((contacts, model))
    }

    /// Analyse: μ*, the rank, the forces (see [`GraspReport`]), force closure at `mu`.
    pub fn analyse(&self, mu: Option<f64>) -> Result<GraspReport, GraspFileError> {
        if let Some(m) = mu.filter(|m| !(m.is_finite() && *m > 0.0)) {
            return Err(GraspFileError::Mu(m));
        }
        let (contacts, model) = self.contacts()?;
        let r = rank(&contacts, model)?;
        let (bounds, reason) = match least_friction_bounds(&contacts, model) {
            Ok(b) => (Some(b), None),
            Err(e @ (GraspError::RankDeficient(_) | GraspError::NoSqueeze)) => {
                (None, Some(e.to_string()))
            }
            Err(e) => return Err(e.into()),
        };
        let mu_star = bounds.map(|b| b.upper);
        let method = bounds.map(|b| b.method);
        let at = mu.or(mu_star);
        let cert: Option<Certificate> = match (at, mu_star) {
            (Some(at), Some(_)) => Some(squeeze(&contacts, model, at)?),
            _ => None,
        };
        let soft = matches!(model, ContactModel::Soft { .. });
        let forces = cert.iter().flat_map(|c| &c.forces).map(|f| {
            let mut v = f.force.to_vec();
            if soft {
                v.push(f.torsion);
            }
            v
        });
        Ok(GraspReport {
            mu_star,
            mu_star_lower: bounds.map(|b| b.lower),
            rank: r,
            forces: forces.collect(),
            margins: cert
                .iter()
                .flat_map(|c| c.forces.iter().map(|f| f.margin))
                .collect(),
            residual: cert.as_ref().map(|c| c.residual),
            // closure is claimed only with a certificate: an internal force strictly inside
            // every cone at μ, checked by its own margins
            force_closure: mu.map(|_| cert.as_ref().is_some_and(Certificate::holds)),
            method: method.map(|m| match m {
                Method::Primal => "primal",
                Method::Dual => "dual",
                Method::Conic => "conic",
            }),
            reason,
        })
    }
}

/// A number to nine decimals, or in scientific notation where that would hide its digits.
fn num(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        format!("{x:.9}")
    } else {
        format!("{x:.9e}")
    }
}

impl GraspReport {
    /// The report as text.
    pub fn text(&self, mu: Option<f64>) -> String {
        let mut out = format!(
            "contacts: {}, rank of the grasp map: {}\n",
            self.forces.len().max(self.margins.len()),
            self.rank
        );
        match (self.mu_star, &self.reason) {
            (Some(m), _) => {
                out += &format!("mu* = {} (force closure for every mu > mu*)", num(m));
                match self.mu_star_lower {
                    Some(l) if l < m * (1.0 - 1e-9) => {
                        out += &format!(
                        "; certified only to [{}, {}]: the optimum is finer than f64 resolves\n",
                        num(l),
                        num(m)
                    )
                    }
                    _ => out += "\n",
                }
            }
            (None, Some(r)) => out += &format!("mu* = none: {r}\n"),
            (None, None) => {}
        }
        if let (Some(m), Some(fc)) = (mu, self.force_closure) {
            out += &format!(
                "force closure at mu = {m}: {}\n",
                if fc { "yes" } else { "no" }
            );
        }
        if !self.forces.is_empty() {
            out += &format!(
                "{} (normal components sum to 1; residual |Gf| = {:.1e}):\n",
                if mu.is_some() {
                    "internal force with the largest cone margin at mu"
                } else {
                    "internal force attaining mu*"
                },
                self.residual.unwrap_or(0.0)
            );
            for (i, (f, m)) in self.forces.iter().zip(&self.margins).enumerate() {
                let fs: Vec<String> = f.iter().map(|x| format!("{x:.6}")).collect();
                out += &format!(
                    "  contact {}: f = ({})  margin {m:.3e}\n",
                    i + 1,
                    fs.join(", ")
                );
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_and_reports_the_design_format() {
        // three contacts on the unit sphere at polar angle β: μ* = cot β
        let beta = 1.2f64;
        let contacts: Vec<String> = (0..3)
            .map(|k| {
                let a = k as f64 * 2.0 * std::f64::consts::PI / 3.0;
                let p = [beta.sin() * a.cos(), beta.sin() * a.sin(), beta.cos()];
                format!("{{\"p\": {p:?}, \"n\": {p:?}}}")
            })
            .collect();
        let text = format!(
            "{{\"model\": \"point\", \"contacts\": [{}]}}",
            contacts.join(",")
        );
        let file = GraspFile::parse(&text).unwrap();
        let r = file.analyse(Some(0.5)).unwrap();
        assert!((r.mu_star.unwrap() - 1.0 / beta.tan()).abs() < 1e-9);
        assert_eq!(r.rank, 6);
        assert_eq!(r.force_closure, Some(true));
        assert_eq!(r.forces.len(), 3);
        assert!(r.margins.iter().all(|&m| m > 0.0));
        let json = serde_json::to_value(&r).unwrap();
        for key in ["mu_star", "rank", "forces", "force_closure"] {
            assert!(json.get(key).is_some(), "{key}");
        }
        assert_eq!(file.analyse(Some(0.3)).unwrap().force_closure, Some(false));
        assert_eq!(file.analyse(None).unwrap().force_closure, None);
    }

    #[test]
    fn bad_files_are_clear_errors() {
        let e = |t: &str| {
            GraspFile::parse(t)
                .and_then(|f| f.analyse(None))
                .unwrap_err()
                .to_string()
        };
        assert!(e("{\"contacts\": [{\"p\": [0,0,0], \"n\": [0,0,1]}]}")
            .contains("at least two contacts"));
        assert!(e(
            "{\"contacts\": [{\"p\": [0,0,0], \"n\": [0,0,0]}, {\"p\": [1,0,0], \"n\": [0,0,1]}]}"
        )
        .contains("contact 1: the normal has length 0"));
        assert!(e(
            "{\"contacts\": [{\"p\": [0,0,0], \"n\": [0,0,2]}, {\"p\": [1,0,0], \"n\": [0,0,1]}]}"
        )
        .contains("did you mean [0.000000, 0.000000, 1.000000]"));
        assert!(
            e("{\"contacts\": [{\"p\": [0,0,0], \"q\": [0,0,1]}]}").contains("unknown field `q`")
        );
        assert!(e("{\"model\": \"soft\", \"contacts\": []}").contains("needs `torsion`"));
        assert!(e("{\"model\": \"hard\", \"contacts\": []}").contains("unknown variant"));
        assert!(e("{\"contacts\": [{\"p\": [0,0,\"x\"], \"n\": [0,0,1]}]}").contains("line 1"));
        let two = "{\"contacts\": [{\"p\": [1,0,0], \"n\": [1,0,0]}, {\"p\": [-1,0,0], \"n\": [-1,0,0]}]}";
        let r = GraspFile::parse(two).unwrap().analyse(Some(1.0)).unwrap();
        assert_eq!((r.rank, r.mu_star, r.force_closure), (5, None, Some(false)));
    }
}
