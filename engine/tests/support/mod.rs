//! Helpers the engine's integration tests share (`mod support;` in each).
#![allow(dead_code)]

use flexnav_engine::{compile_source, Scratch, Table};

/// Compiles `source`, failing the test with the rendered diagnostics if it
/// does not compile.
pub fn table(source: &str) -> Table {
    match compile_source(source) {
        Ok(c) => c.table,
        Err(d) => panic!("{}", flexnav_grammar::render(&d, "test", source)),
    }
}

/// Every output at `inputs`, from a fresh state.
pub fn eval(t: &Table, inputs: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; t.signature().outputs.len()];
    t.eval(inputs, &mut out, &mut Scratch::new(t))
        .expect("eval");
    out
}
