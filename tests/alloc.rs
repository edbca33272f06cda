//! Evaluation allocates nothing: a counting global allocator proves it for
#![allow(unsafe_code)] // a global allocator is unsafe by nature
//! every shipped ruleset and every integration scheme.

mod common;

use flexnav_engine::Scratch;
#[path = "support/counting_alloc.rs"]
mod counting_alloc;

use counting_alloc::allocations;

fn variants(source: &str) -> Vec<String> {
    let schemes = [
        "centroid(exact)",
        "centroid(midpoint, 100)",
        "bisector(endpoint, 51)",
        "mean_of_maximum(exact)",
        "bisector(exact)",
    ];
    let mut out = vec![source.to_string()];
    if source.contains("defuzzify centroid(exact)") {
        for s in schemes {
            out.push(source.replace("defuzzify centroid(exact)", &format!("defuzzify {s}")));
        }
    }
    out
}

#[test]
fn evaluation_allocates_nothing() {
    for path in common::shipped_rulesets() {
        let source = std::fs::read_to_string(&path).expect("read");
        for variant in variants(&source) {
            let table = common::compile_text(&variant, &path.display().to_string());
            let sig = table.signature();
            let mut scratch = Scratch::new(&table);
            let mut outputs = vec![0.0; sig.outputs.len()];
            let grid: Vec<Vec<f64>> = (0..64)
                .map(|k| {
                    sig.inputs
                        .iter()
                        .enumerate()
                        .map(|(i, p)| {
                            p.min + (p.max - p.min) * (((k * 7 + i * 3) % 17) as f64 / 16.0)
                        })
                        .collect()
                })
                .collect();
            let before = allocations();
            for inputs in &grid {
                table
                    .eval(inputs, &mut outputs, &mut scratch)
                    .expect("eval");
            }
            let after = allocations();
            assert_eq!(
                after - before,
                0,
                "{} allocated during evaluation",
                path.display()
            );
        }
    }
}

#[test]
fn batch_evaluation_allocates_nothing() {
    for path in common::shipped_rulesets() {
        let source = std::fs::read_to_string(&path).expect("read");
        for variant in variants(&source) {
            let table = common::compile_text(&variant, &path.display().to_string());
            let sig = table.signature();
            let mut scratch = flexnav_engine::BatchScratch::new(&table);
            // 37 rows: whole lane groups and a partial one.
            let rows = 37;
            let inputs: Vec<f64> = (0..rows * sig.inputs.len())
                .map(|k| {
                    let p = &sig.inputs[k % sig.inputs.len()];
                    p.min + (p.max - p.min) * ((k * 7 % 17) as f64 / 16.0)
                })
                .collect();
            let mut outputs = vec![0.0; rows * sig.outputs.len()];
            let before = allocations();
            for _ in 0..4 {
                table
                    .eval_batch(&inputs, &mut outputs, &mut scratch)
                    .expect("eval_batch");
            }
            let after = allocations();
            assert_eq!(
                after - before,
                0,
                "{} allocated during batch evaluation",
                path.display()
            );
        }
    }
}
