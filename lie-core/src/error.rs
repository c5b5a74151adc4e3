//! Errors of the algebra engine. Each says what is wrong and, where it helps, how to fix it.

/// An error from lie-core.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LieError {
    /// A degree of 0 was asked for.
    ZeroDegree,
    /// Zero generators.
    NoGenerators,
    /// More generators than letters can name.
    TooManyGenerators(usize),
    /// Unknown basis name.
    UnknownBasis(String),
    /// Refused up front because it would not fit in memory.
    TooLarge {
        /// What was asked.
        what: String,
        /// Number of basis elements.
        elements: u128,
        /// Estimated bytes.
        bytes: u128,
        /// Limit in bytes.
        limit: u128,
    },
    /// An extended system with more brackets than symbolic work can bound.
    TooManyBrackets {
        /// Number of fields.
        fields: usize,
        /// Bracket degree asked for.
        degree: usize,
        /// Brackets it would have.
        brackets: u128,
        /// The limit.
        limit: usize,
    },
    /// Symbolic work ran past the expression pool's budget.
    Budget {
        /// What was being computed (a field and its bracket degree).
        what: String,
        /// The budget.
        budget: usize,
    },
    /// Text that does not parse.
    Parse(String),
    /// Dimensions or arguments that do not fit together.
    Dimension(String),
    /// An element that is not a Lie polynomial where one was required.
    NotLie(String),
    /// A numeric input that is NaN or infinite.
    NonFinite(String),
    /// An iterative solve that did not converge.
    NoConvergence(String),
}

// Display by hand, not thiserror: the algebra core compiles no proc-macro (syn) without the
// `systems` feature.
impl std::fmt::Display for LieError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LieError::ZeroDegree => write!(f, "degree must be at least 1 (got 0)"),
            LieError::NoGenerators => write!(f, "the number of generators must be at least 1 (got 0)"),
            LieError::TooManyGenerators(v0) => write!(f, "at most 255 generators are supported (got {v0})"),
            LieError::UnknownBasis(v0) => write!(f, "unknown basis {v0:?}: expected \"hall\" or \"lyndon\""),
            LieError::TooLarge { what, elements, bytes, limit } => write!(f, "{what}: {elements} basis elements need an estimated {} MiB, over the {} MiB limit; lower the degree or the number of generators", bytes / (1 << 20), limit / (1 << 20)),
            LieError::TooManyBrackets { fields, degree, brackets, limit } => write!(f, "the extended system of {fields} fields to bracket degree {degree} has {brackets} brackets, over the limit of {limit}; use a lower degree (planning needs only the least degree at which the rank condition holds: `strata check` finds it)"),
            LieError::Budget { what, budget } => write!(f, "symbolic work ran out of its budget of {budget} expression nodes (or met an exact constant over 4096 bits) computing {what}; try a lower bracket degree (or raise STRATA_NODE_BUDGET)"),
            LieError::Parse(v0) => write!(f, "parse error: {v0}"),
            LieError::Dimension(v0) => write!(f, "dimension mismatch: {v0}"),
            LieError::NotLie(v0) => write!(f, "not a Lie element: {v0}"),
            LieError::NonFinite(v0) => write!(f, "non-finite input: {v0}"),
            LieError::NoConvergence(v0) => write!(f, "did not converge: {v0}"),
        }
    }
}

impl std::error::Error for LieError {}
