//! The hash map of the algebra engine: rustc-hash's `FxHashMap` (the multiply-rotate hash
//! rustc uses), for integer keys — basis indices, offsets, word codes — never
//! attacker-controlled. Measured against the hand-written copy it replaced: BENCHMARKS.md.

pub use rustc_hash::FxHashMap;
