//! Errors of the algebra engine. Each says what is wrong and, where it helps, how to fix it.

/// An error from lie-core.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LieError {
    /// A degree of 0 was asked for.
    #[error("degree must be at least 1 (got 0)")]
    ZeroDegree,
    /// Zero generators.
    #[error("the number of generators must be at least 1 (got 0)")]
    NoGenerators,
    /// More generators than letters can name.
    #[error("at most 255 generators are supported (got {0})")]
    TooManyGenerators(usize),
    /// Unknown basis name.
    #[error("unknown basis {0:?}: expected \"hall\" or \"lyndon\"")]
    UnknownBasis(String),
    /// Refused up front because it would not fit in memory.
    #[error("{what}: {elements} basis elements need an estimated {} MiB, over the {} MiB limit; lower the degree or the number of generators", bytes / (1 << 20), limit / (1 << 20))]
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
    #[error("the extended system of {fields} fields to bracket degree {degree} has {brackets} brackets, over the limit of {limit}; use a lower degree (planning needs only the least degree at which the rank condition holds: `strata check` finds it)")]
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
    #[error("symbolic work ran out of its budget of {budget} expression nodes (or met an exact constant over 4096 bits) computing {what}; try a lower bracket degree (or raise STRATA_NODE_BUDGET)")]
    Budget {
        /// What was being computed (a field and its bracket degree).
        what: String,
        /// The budget.
        budget: usize,
    },
    /// Text that does not parse.
    #[error("parse error: {0}")]
    Parse(String),
    /// Dimensions or arguments that do not fit together.
    #[error("dimension mismatch: {0}")]
    Dimension(String),
    /// An element that is not a Lie polynomial where one was required.
    #[error("not a Lie element: {0}")]
    NotLie(String),
    /// A numeric input that is NaN or infinite.
    #[error("non-finite input: {0}")]
    NonFinite(String),
    /// An iterative solve that did not converge.
    #[error("did not converge: {0}")]
    NoConvergence(String),
}
