//! The fuzzy rule engine: checked model, flat table, allocation-free evaluator.
//!
//! Pipeline: [`flexnav_grammar::parse`] gives an AST; [`check()`] resolves it
//! into a [`Model`] (collecting every diagnostic); [`compile()`] lowers the
//! model into an immutable [`Table`]; [`Table::eval`] runs the table on one
//! input vector with a caller-owned [`Scratch`]. [`compile_source`] does all
//! of it for a source text. The engine does no I/O outside [`live`] (the
//! hot-reload watcher) and [`load`] (a rule file of any format).
//!
//! ```
//! use flexnav_engine::{compile_source, Scratch};
//!
//! let table = compile_source(
//!     r#"
//! system fan "a fan from the temperature"
//! input temperature [0, 40] degC
//!   COLD = ramp(20, 10)
//!   HOT  = ramp(20, 30)
//! output speed [0, 100] %
//!   SLOW = triangle(0, 0, 50)
//!   FAST = triangle(50, 100, 100)
//!   defuzzify centroid
//! rules (and: min, or: max, implication: min, aggregation: max)
//!   if temperature is COLD then speed is SLOW
//!   if temperature is HOT then speed is FAST
//! "#,
//! )
//! .expect("compiles")
//! .table;
//! let sig = table.signature();
//! let (t, speed) = (sig.input("temperature").unwrap(), sig.output("speed").unwrap());
//! let mut inputs = vec![0.0; sig.inputs.len()];
//! let mut outputs = vec![0.0; sig.outputs.len()];
//! let mut scratch = Scratch::new(&table); // once; eval allocates nothing
//! inputs[t.index()] = 35.0;
//! table.eval(&inputs, &mut outputs, &mut scratch).unwrap();
//! let hot = outputs[speed.index()];
//! inputs[t.index()] = 5.0;
//! table.eval(&inputs, &mut outputs, &mut scratch).unwrap();
//! assert!(hot > 50.0 && outputs[speed.index()] < 50.0);
//! ```
#![deny(missing_docs)]

mod batch;
mod check;
mod compile;
mod defuzz;
pub mod diff;
mod eval;
pub mod export;
mod grid;
pub mod lint;
pub mod live;
pub mod load;
pub mod tunable;
// Internals, public only under the `unstable` feature (see Cargo.toml).
#[cfg(feature = "unstable")]
pub mod formula;
#[cfg(not(feature = "unstable"))]
mod formula;
#[cfg(feature = "unstable")]
pub mod model;
#[cfg(not(feature = "unstable"))]
mod model;
#[cfg(feature = "unstable")]
pub mod ops;
#[cfg(not(feature = "unstable"))]
mod ops;
mod sampled;
#[cfg(feature = "unstable")]
pub mod shape;
#[cfg(not(feature = "unstable"))]
mod shape;
mod smoke;
pub mod snapshot;
mod surface;
mod table;
#[cfg(test)]
mod test_rng;
mod trace;
pub mod view;

pub use batch::{same_bits, BatchScratch, LANES};
pub use check::{check, Checked};
pub use compile::compile;
pub use eval::{EvalError, Scratch};
pub use grid::even_fractions;
pub use model::{Model, RESOLUTIONS};
pub use surface::{surface, Surface, SurfaceSpec};
pub use table::{describe_defuzz, InputId, OutputId, Port, RuleId, Signature, Table};
pub use trace::{InputTrace, OutputTrace, RuleTrace, Trace};

use flexnav_grammar::{has_errors, Diagnostic};

/// A source text compiled: the table and the warnings that came with it.
#[derive(Debug, Clone)]
pub struct Compiled {
    /// The table.
    pub table: Table,
    /// Warnings (never errors).
    pub warnings: Vec<Diagnostic>,
}

/// Parses, checks and compiles a `.fuzz` text. On failure, every diagnostic
/// (errors and warnings, in source order).
pub fn compile_source(source: &str) -> Result<Compiled, Vec<Diagnostic>> {
    let file = flexnav_grammar::parse(source)?;
    compile_file(&file)
}

/// Checks and compiles a parsed file.
pub fn compile_file(file: &flexnav_grammar::ast::File) -> Result<Compiled, Vec<Diagnostic>> {
    let checked = check(file);
    match checked.model {
        Some(model) if !has_errors(&checked.diagnostics) => Ok(Compiled {
            table: compile(&model),
            warnings: checked.diagnostics,
        }),
        _ => Err(checked.diagnostics),
    }
}
