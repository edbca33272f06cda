//! Holder crate for the workspace-level integration tests in `tests/`.
//!
//! It has no code of its own: the tests exercise `flexnav-grammar` and
//! `flexnav-engine` through their public APIs, with the shipped rulesets.
#![deny(missing_docs)]
