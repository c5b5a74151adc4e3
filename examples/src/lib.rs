//! Example systems for strata. The systems and their generated planners arrive with the codegen
//! and planner issues; for now see `strata hall`, `strata bch` in the README.
