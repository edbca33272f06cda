//! The `.fuzz` rule language: text -> typed AST, diagnostics, canonical formatting.
//!
//! This crate knows nothing about evaluation. [`parse`] turns source text into
//! an [`ast::File`] whose every node carries a [`Span`]; the engine's checker
//! resolves names and reports semantic problems with the same [`Diagnostic`]
//! type, and [`render()`] prints them the way rustc does. pest is an
//! implementation detail: no pest type appears in this crate's API.
#![deny(missing_docs)]

pub mod ast;
mod depth;
mod diagnostic;
mod fcl;
mod fll;
mod format;
mod names;
mod parser;
mod render;
mod shift;
mod span;

pub use depth::{nesting_errors, MAX_NESTING};
pub use diagnostic::{did_you_mean, has_errors, Diagnostic, Severity};
pub use fcl::import_fcl;
pub use fll::import_fll;
pub use format::{format, format_f64, formula as format_formula};
pub use names::{is_identifier, sanitize_names};
pub use parser::parse;
pub use render::{render, render_short};
pub use span::{LineIndex, Span};
