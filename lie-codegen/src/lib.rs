//! # lie-codegen (planned)
//!
//! Will emit specialised Rust source for a stratified system from `build.rs` (issue 4: symbolic
//! vector fields, system specs, codegen). Nothing is generated yet; this crate currently only
//! reserves its place in the workspace.
