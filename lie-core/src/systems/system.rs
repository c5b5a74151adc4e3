//! Control systems: states, parameters, driftless fields (smooth systems) or constraints and
//! strata (stratified systems), read from the TOML of DESIGN.md §4 or built in Rust.
//!
//! Every error names where it is: file, field (or constraint / stratum), component and column,
//! and says how to fix it where the mistake is a known one.
//!
//! ```
//! use lie_core::system::System;
//! let spec = r#"
//! name = "unicycle"
//! states = ["x", "y", "theta"]
//! [[field]]
//! name = "drive"
//! components = ["cos(theta)", "sin(theta)", "0"]
//! [[field]]
//! name = "turn"
//! components = ["0", "0", "1"]
//! "#;
//! let sys = System::from_toml(spec, "unicycle.toml").unwrap();
//! assert_eq!(sys.fields().len(), 2);
//! let bad = spec.replace("sin(theta)", "sin(theta)^2");
//! let e = System::from_toml(&bad, "unicycle.toml").unwrap_err().to_string();
//! assert!(e.starts_with("unicycle.toml: field `drive`, component 2 (\"sin(theta)^2\"), column 11"), "{e}");
//! ```

use crate::expr::{Id, Pool};
use crate::field::VectorField;
use crate::parse::{parse_expr, ExprError};
use serde::Deserialize;
use std::collections::{BTreeMap, HashSet};
use std::fmt;

/// An error in a system spec, with its location.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SpecError {
    /// File (or other source label).
    pub file: String,
    /// Where in the file: `field \`drive\`, component 2 ("…")`, `states`, …
    pub location: String,
    /// What is wrong (with column and hint for expressions).
    pub message: String,
}

/// The text of a spec file and the label its errors name it by (its path); a file that
/// cannot be read is a [`SpecError`] naming it. Every spec loader reads through this.
pub fn read_spec(path: &std::path::Path) -> Result<(String, String), SpecError> {
    let label = path.display().to_string();
    let text =
        crate::input::read_text(path, crate::input::MAX_SPEC_BYTES).map_err(|e| SpecError {
            file: label.clone(),
            location: String::new(),
            message: format!("cannot read: {e}"),
        })?;
    Ok((text, label))
}

/// The longest TOML error message kept (a hostile file can make the parser's message as long
/// as the file).
const MAX_TOML_MESSAGE: usize = 300;

/// A TOML parse error on one line: `line L, column C: message`, the message's own lines
/// joined and clipped to a few hundred characters (the parser's multi-line display quotes the
/// source, which can be as long as the file).
pub fn toml_error(text: &str, e: &toml::de::Error) -> String {
    let message = one_line(e.message(), MAX_TOML_MESSAGE);
    match e.span() {
        Some(span) => {
            let mut end = span.start.min(text.len());
            while !text.is_char_boundary(end) {
                end -= 1;
            }
            let before = &text[..end];
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("line {line}, column {column}: {message}")
        }
        None => message,
    }
}

/// `text` on one line (every run of whitespace with a line break becomes one space), clipped
/// to `max` characters with an ellipsis.
pub fn one_line(text: &str, max: usize) -> String {
    let joined = text.split_whitespace().collect::<Vec<_>>().join(" ");
    if joined.chars().count() <= max {
        return joined;
    }
    let clipped: String = joined.chars().take(max).collect();
    format!("{clipped}… (clipped)")
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.location.is_empty() {
            write!(f, "{}: {}", self.file, self.message)
        } else {
            write!(f, "{}: {}, {}", self.file, self.location, self.message)
        }
    }
}

impl std::error::Error for SpecError {}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpec {
    name: String,
    states: Vec<String>,
    #[serde(default)]
    parameters: BTreeMap<String, f64>,
    #[serde(default)]
    field: Vec<RawField>,
    #[serde(default)]
    constraint: Vec<RawConstraint>,
    #[serde(default)]
    stratum: Vec<RawStratum>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawField {
    name: String,
    components: Vec<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConstraint {
    name: String,
    phi: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStratum {
    contacts: Vec<String>,
    #[serde(default)]
    field: Vec<RawField>,
}

/// A named vector field.
#[derive(Clone, Debug)]
pub struct NamedField {
    /// Name from the spec.
    pub name: String,
    /// Components over the states.
    pub field: VectorField,
}

/// A constraint `S_i = {φ_i = 0}`.
#[derive(Clone, Debug)]
pub struct Constraint {
    /// Name from the spec.
    pub name: String,
    /// `φ`.
    pub phi: Id,
}

/// A stratum: the constraints that hold on it and its fields.
#[derive(Clone, Debug)]
pub struct Stratum {
    /// Indices into [`System::constraints`].
    pub contacts: Vec<usize>,
    /// The fields on this stratum, in declared order.
    pub fields: Vec<NamedField>,
}

/// A parsed, checked system.
#[derive(Clone, Debug)]
pub struct System {
    name: String,
    states: Vec<String>,
    params: Vec<(String, f64)>,
    pool: Pool,
    fields: Vec<NamedField>,
    constraints: Vec<Constraint>,
    strata: Vec<Stratum>,
}

impl System {
    /// Read a system from TOML text; `file` labels errors.
    pub fn from_toml(text: &str, file: &str) -> Result<System, SpecError> {
        let raw: RawSpec = toml::from_str(text).map_err(|e| SpecError {
            file: file.into(),
            location: String::new(),
            message: format!("not a valid spec: {}", toml_error(text, &e)),
        })?;
        let mut b = SystemBuilder::new(&raw.name)
            .source(file)
            .states(raw.states);
        for (k, v) in raw.parameters {
            b = b.param(&k, v);
        }
        for f in raw.field {
            b = b.field(&f.name, f.components);
        }
        for c in raw.constraint {
            b = b.constraint(&c.name, &c.phi);
        }
        for s in raw.stratum {
            b = b.stratum(
                s.contacts,
                s.field
                    .into_iter()
                    .map(|f| (f.name, f.components))
                    .collect(),
            );
        }
        b.build()
    }

    /// Read a system from a file.
    pub fn from_file(path: &std::path::Path) -> Result<System, SpecError> {
        let (text, label) = read_spec(path)?;
        Self::from_toml(&text, &label)
    }

    /// Name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// State names.
    pub fn states(&self) -> &[String] {
        &self.states
    }
    /// Parameters with their default values.
    pub fn params(&self) -> &[(String, f64)] {
        &self.params
    }
    /// Default parameter values.
    pub fn param_values(&self) -> Vec<f64> {
        self.params.iter().map(|p| p.1).collect()
    }
    /// The expression pool.
    pub fn pool(&self) -> &Pool {
        &self.pool
    }
    /// The strata, mutably: a field's components may be replaced by other expressions of
    /// [`Self::pool`] (a hand adds the rolling of its fingertips this way).
    pub fn strata_mut(&mut self) -> &mut [Stratum] {
        &mut self.strata
    }
    /// The expression pool, mutably (for brackets and derivatives).
    pub fn pool_mut(&mut self) -> &mut Pool {
        &mut self.pool
    }
    /// Fields of a smooth system (empty for a stratified one).
    pub fn fields(&self) -> &[NamedField] {
        &self.fields
    }
    /// Constraints (stratified systems).
    pub fn constraints(&self) -> &[Constraint] {
        &self.constraints
    }
    /// Strata (stratified systems).
    pub fn strata(&self) -> &[Stratum] {
        &self.strata
    }
    /// Whether the system is stratified.
    pub fn is_stratified(&self) -> bool {
        !self.strata.is_empty()
    }
    /// State names as `&str`.
    pub fn state_names(&self) -> Vec<&str> {
        self.states.iter().map(String::as_str).collect()
    }

    /// A smooth system from fields already built in `pool` (used for derived systems such as
    /// the stratified extended system). Errors on mismatched dimensions or no fields.
    pub fn from_fields(
        name: &str,
        states: Vec<String>,
        params: Vec<(String, f64)>,
        pool: Pool,
        fields: Vec<NamedField>,
    ) -> Result<System, SpecError> {
        let err = |m: String| SpecError {
            file: name.into(),
            location: String::new(),
            message: m,
        };
        if fields.is_empty() {
            return Err(err("no fields".into()));
        }
        if let Some(f) = fields.iter().find(|f| f.field.0.len() != states.len()) {
            return Err(err(format!(
                "field `{}` has {} components for {} states",
                f.name,
                f.field.0.len(),
                states.len()
            )));
        }
        Ok(System {
            name: name.into(),
            states,
            params,
            pool,
            fields,
            constraints: Vec::new(),
            strata: Vec::new(),
        })
    }
}

/// Build a [`System`] in Rust; expressions use the same syntax and checks as the TOML spec.
///
/// ```
/// use lie_core::system::SystemBuilder;
/// let sys = SystemBuilder::new("brockett")
///     .states(["x", "y", "z"])
///     .field("g1", ["1", "0", "-y"])
///     .field("g2", ["0", "1", "x"])
///     .build()
///     .unwrap();
/// assert_eq!(sys.states().len(), 3);
/// ```
pub struct SystemBuilder {
    name: String,
    source: String,
    states: Vec<String>,
    params: Vec<(String, f64)>,
    fields: Vec<FieldText>,
    constraints: Vec<(String, String)>,
    strata: Vec<(Vec<String>, Vec<FieldText>)>,
}

/// A field as text: its name and one expression per state.
pub type FieldText = (String, Vec<String>);

impl SystemBuilder {
    /// A new system called `name`.
    pub fn new(name: &str) -> Self {
        SystemBuilder {
            name: name.into(),
            source: "<builder>".into(),
            states: vec![],
            params: vec![],
            fields: vec![],
            constraints: vec![],
            strata: vec![],
        }
    }
    /// Label for error messages (a file name).
    pub fn source(mut self, s: &str) -> Self {
        self.source = s.into();
        self
    }
    /// State names, in order.
    pub fn states<S: Into<String>>(mut self, s: impl IntoIterator<Item = S>) -> Self {
        self.states = s.into_iter().map(Into::into).collect();
        self
    }
    /// A parameter with its default value.
    pub fn param(mut self, name: &str, value: f64) -> Self {
        self.params.push((name.into(), value));
        self
    }
    /// A field of a smooth system.
    pub fn field<S: Into<String>>(
        mut self,
        name: &str,
        components: impl IntoIterator<Item = S>,
    ) -> Self {
        self.fields.push((
            name.into(),
            components.into_iter().map(Into::into).collect(),
        ));
        self
    }
    /// A constraint `φ = 0`.
    pub fn constraint(mut self, name: &str, phi: &str) -> Self {
        self.constraints.push((name.into(), phi.into()));
        self
    }
    /// A stratum with its contacts and fields.
    pub fn stratum(mut self, contacts: Vec<String>, fields: Vec<FieldText>) -> Self {
        self.strata.push((contacts, fields));
        self
    }

    fn error(&self, location: impl Into<String>, message: impl Into<String>) -> SpecError {
        SpecError {
            file: self.source.clone(),
            location: location.into(),
            message: message.into(),
        }
    }

    /// Names must be identifiers; states and parameters must also read as themselves inside
    /// an expression (`in_expressions`: not a Rust keyword such as `fn`).
    fn check_names(
        &self,
        what: &str,
        names: &[&str],
        in_expressions: bool,
    ) -> Result<(), SpecError> {
        let mut seen = HashSet::new();
        for n in names {
            if !is_identifier(n) {
                return Err(self.error(what, format!("`{n}` is not a valid name (letters, digits and _; not starting with a digit)")));
            }
            if in_expressions && !crate::parse::is_expression_name(n) {
                return Err(self.error(what, format!("`{n}` cannot name a state or parameter: inside an expression it reads as a keyword or constant; rename it")));
            }
            if !seen.insert(*n) {
                return Err(self.error(what, format!("duplicate name `{n}`")));
            }
        }
        Ok(())
    }

    fn parse_field(
        &self,
        pool: &mut Pool,
        name: &str,
        comps: &[String],
        params: &[String],
    ) -> Result<NamedField, SpecError> {
        if comps.len() != self.states.len() {
            return Err(self.error(
                format!("field `{name}`"),
                format!(
                    "has {} components but the system has {} states ({})",
                    comps.len(),
                    self.states.len(),
                    self.states.join(", ")
                ),
            ));
        }
        let mut ids = Vec::with_capacity(comps.len());
        for (i, c) in comps.iter().enumerate() {
            let id = parse_expr(pool, c, &self.states, params).map_err(|e: ExprError| {
                self.error(
                    format!(
                        "field `{name}`, component {} ({})",
                        i + 1,
                        crate::parse::quote(c)
                    ),
                    e.to_string(),
                )
            })?;
            ids.push(id);
        }
        Ok(NamedField {
            name: name.into(),
            field: VectorField(ids),
        })
    }

    /// Check everything and build.
    pub fn build(self) -> Result<System, SpecError> {
        let params = self.check_header()?;
        let mut pool = Pool::new();
        let fnames: Vec<&str> = self.fields.iter().map(|f| f.0.as_str()).collect();
        self.check_names("fields", &fnames, false)?;
        let mut fields = Vec::new();
        for (name, comps) in &self.fields {
            fields.push(self.parse_field(&mut pool, name, comps, &params)?);
        }
        let constraints = self.parse_constraints(&mut pool, &params)?;
        if !self.strata.is_empty() && self.strata.iter().all(|s| s.1.is_empty()) {
            return Err(self.error("", "no stratum has a [[stratum.field]]: nothing can move"));
        }
        if !self.strata.is_empty() && constraints.is_empty() {
            return Err(self.error("", "a stratified system needs [[constraint]] entries"));
        }
        let mut strata = Vec::new();
        for (k, (contacts, sfields)) in self.strata.iter().enumerate() {
            strata.push(self.parse_stratum(&mut pool, k, contacts, sfields, &params)?);
        }
        Ok(System {
            name: self.name,
            states: self.states,
            params: self.params,
            pool,
            fields,
            constraints,
            strata,
        })
    }

    /// Check the states, parameters and the kind of system (smooth or stratified); returns
    /// the parameters' names.
    fn check_header(&self) -> Result<Vec<String>, SpecError> {
        if self.states.is_empty() {
            return Err(self.error("states", "a system needs at least one state"));
        }
        let states: Vec<&str> = self.states.iter().map(String::as_str).collect();
        self.check_names("states", &states, true)?;
        let params: Vec<String> = self.params.iter().map(|p| p.0.clone()).collect();
        let all: Vec<&str> = states
            .iter()
            .copied()
            .chain(params.iter().map(String::as_str))
            .collect();
        self.check_names("states and parameters", &all, true)?;
        for (n, v) in &self.params {
            if !v.is_finite() {
                return Err(self.error(
                    format!("parameter `{n}`"),
                    format!("value {v} is not finite"),
                ));
            }
        }
        match (self.fields.is_empty(), self.strata.is_empty()) {
            (true, true) => Err(self.error("", "no fields: give [[field]] entries (smooth) or [[stratum]] entries (stratified)")),
            (false, false) => Err(self.error("", "give either top-level [[field]] entries (smooth system) or [[stratum]] entries (stratified), not both")),
            _ => Ok(params),
        }
    }

    /// The constraints `φ_j`, each of which must name a state.
    fn parse_constraints(
        &self,
        pool: &mut Pool,
        params: &[String],
    ) -> Result<Vec<Constraint>, SpecError> {
        let cnames: Vec<&str> = self.constraints.iter().map(|c| c.0.as_str()).collect();
        self.check_names("constraints", &cnames, false)?;
        let mut constraints = Vec::new();
        for (name, phi) in &self.constraints {
            let loc = || format!("constraint `{name}` ({})", crate::parse::quote(phi));
            let id = parse_expr(pool, phi, &self.states, params)
                .map_err(|e| self.error(loc(), e.to_string()))?;
            if !(0..self.states.len() as u32).any(|i| pool.depends_on(id, i)) {
                return Err(self.error(loc(), "names no state: φ must depend on the configuration"));
            }
            constraints.push(Constraint {
                name: name.clone(),
                phi: id,
            });
        }
        Ok(constraints)
    }

    /// Stratum `k`: its contacts (constraint names) and its fields.
    fn parse_stratum(
        &self,
        pool: &mut Pool,
        k: usize,
        contacts: &[String],
        sfields: &[(String, Vec<String>)],
        params: &[String],
    ) -> Result<Stratum, SpecError> {
        let cnames: Vec<&str> = self.constraints.iter().map(|c| c.0.as_str()).collect();
        let loc = format!("stratum {} (contacts {contacts:?})", k + 1);
        let mut idx = Vec::new();
        for c in contacts {
            let i = cnames.iter().position(|n| n == c).ok_or_else(|| {
                self.error(
                    &loc,
                    format!("unknown constraint `{c}`; known: {}", cnames.join(", ")),
                )
            })?;
            if idx.contains(&i) {
                return Err(self.error(&loc, format!("constraint `{c}` listed twice")));
            }
            idx.push(i);
        }
        let names: Vec<&str> = sfields.iter().map(|f| f.0.as_str()).collect();
        self.check_names(&format!("{loc} fields"), &names, false)?;
        let mut fs = Vec::new();
        for (name, comps) in sfields {
            fs.push(
                self.parse_field(pool, name, comps, params)
                    .map_err(|mut e| {
                        e.location = format!("{loc}, {}", e.location);
                        e
                    })?,
            );
        }
        Ok(Stratum {
            contacts: idx,
            fields: fs,
        })
    }
}

fn is_identifier(s: &str) -> bool {
    let mut c = s.chars();
    matches!(c.next(), Some(ch) if ch.is_alphabetic() || ch == '_')
        && c.all(|ch| ch.is_alphanumeric() || ch == '_')
}

#[cfg(test)]
mod tests;
