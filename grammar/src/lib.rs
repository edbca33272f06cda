//! The `.fuzz` rule language: text -> typed AST, diagnostics, canonical formatting.
//!
//! This crate knows nothing about evaluation. [`parse`] turns source text into
//! an [`ast::File`] whose every node carries a [`Span`]; the engine's checker
//! resolves names and reports semantic problems with the same [`Diagnostic`]
//! type, and [`render()`] prints them the way rustc does. pest is an
//! implementation detail: no pest type appears in this crate's API.
//!
//! ```
//! let source = "system s\ninput x [0, 1]\n  LOW = ramp(1, 0)\noutput y [0, 1]\n  \
//!               A = triangle(0, 0, 1)\n  defuzzify centroid\nrules (aggregation: max)\n  if x is LOW then y is A\n";
//! let file = flexnav_grammar::parse(source).expect("parses");
//! // The canonical layout (comments re-attached from the source) parses back
//! // to the same tree, spans aside.
//! let formatted = flexnav_grammar::format(&file, source);
//! assert_eq!(flexnav_grammar::parse(&formatted).expect("reparses"), file);
//!
//! // Errors are data, rendered the way rustc renders them.
//! let errors = flexnav_grammar::parse("input x [0, 1]\n  LOW = ramp(1 0)\n").unwrap_err();
//! let text = flexnav_grammar::render(&errors, "bad.fuzz", "input x [0, 1]\n  LOW = ramp(1 0)\n");
//! assert!(text.contains("bad.fuzz:2:"), "{text}");
//! ```
#![deny(missing_docs)]

pub mod ast;
mod depth;
mod diagnostic;
mod fcl;
mod fis;
mod fll;
mod format;
mod names;
pub mod number;
mod parser;
mod render;
mod shift;
mod span;
pub mod text;

pub use depth::{nesting_errors, MAX_NESTING};
pub use diagnostic::{did_you_mean, has_errors, Diagnostic, Severity};
pub use fcl::import_fcl;
pub use fis::{import_fis, FisImport, FisReading, FUZZYLITE_RESOLUTION, MATLAB_POINTS};
pub use fll::import_fll;
pub use format::{format, format_f64, formula as format_formula, line};
pub use names::{is_identifier, sanitize_names};
pub use parser::parse;
pub use render::{render, render_short};
pub use span::{LineIndex, Span};
