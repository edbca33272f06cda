//! Evaluation speed of the shipped Table II ruleset and of the performance
//! anchor model (the `.fuzz` twin of shared/bench/flexnav-anchor.fll), at
//! centroid resolution 100 (fuzzylite's midpoint rule) and exact; plus the
//! compile time of rulesets/flexnav.fuzz; and `eval_batch` over the same
//! vectors (per-row time is the reported time / 1024).
//!
//! Run: `cargo bench -p flexnav-engine --bench eval`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use flexnav_engine::{compile_source, BatchScratch, Scratch, Table};
use std::hint::black_box;

const FLEXNAV: &str = include_str!("../../rulesets/flexnav.fuzz");
const ANCHOR: &str = include_str!("flexnav_anchor.fuzz");

/// The same rules with every output's defuzzifier replaced.
fn with_defuzzifier(source: &str, defuzzify: &str) -> String {
    source
        .lines()
        .map(|l| {
            if l.trim_start().starts_with("defuzzify ") {
                format!("  defuzzify {defuzzify}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn table(source: &str) -> Table {
    match compile_source(source) {
        Ok(c) => c.table,
        Err(d) => panic!("bench model does not compile: {d:?}"),
    }
}

/// 1024 input vectors spread over the ranges (xorshift, fixed seed).
fn vectors(table: &Table) -> Vec<Vec<f64>> {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..1024)
        .map(|_| {
            table
                .signature()
                .inputs
                .iter()
                .map(|p| p.min + (p.max - p.min) * next())
                .collect()
        })
        .collect()
}

fn bench_eval(c: &mut Criterion) {
    let mut group = c.benchmark_group("eval");
    for (name, source) in [("flexnav", FLEXNAV), ("anchor", ANCHOR)] {
        for (scheme, defuzzify) in [
            ("midpoint100", "centroid(midpoint, 100)"),
            ("exact", "centroid(exact)"),
        ] {
            let table = table(&with_defuzzifier(source, defuzzify));
            let inputs = vectors(&table);
            let mut scratch = Scratch::new(&table);
            let mut outputs = vec![0.0; table.signature().outputs.len()];
            let mut k = 0;
            group.bench_function(BenchmarkId::new(name, scheme), |b| {
                b.iter(|| {
                    k = (k + 1) & 1023;
                    let _ = table.eval(black_box(&inputs[k]), &mut outputs, &mut scratch);
                    black_box(&outputs);
                })
            });
        }
    }
    group.finish();
}

/// `eval_batch` over all 1024 vectors per iteration (throughput: rows).
fn bench_eval_batch(c: &mut Criterion) {
    let mut group = c.benchmark_group("eval_batch");
    group.throughput(criterion::Throughput::Elements(1024));
    for (name, source) in [("flexnav", FLEXNAV), ("anchor", ANCHOR)] {
        for (scheme, defuzzify) in [
            ("midpoint100", "centroid(midpoint, 100)"),
            ("exact", "centroid(exact)"),
        ] {
            let table = table(&with_defuzzifier(source, defuzzify));
            let rows: Vec<f64> = vectors(&table).concat();
            let mut scratch = BatchScratch::new(&table);
            let mut outputs = vec![0.0; 1024 * table.signature().outputs.len()];
            group.bench_function(BenchmarkId::new(name, scheme), |b| {
                b.iter(|| {
                    let _ = table.eval_batch(black_box(&rows), &mut outputs, &mut scratch);
                    black_box(&outputs);
                })
            });
        }
    }
    group.finish();
}

fn bench_compile(c: &mut Criterion) {
    c.bench_function("compile/flexnav.fuzz", |b| {
        b.iter(|| compile_source(black_box(FLEXNAV)))
    });
}

criterion_group!(benches, bench_eval, bench_eval_batch, bench_compile);
criterion_main!(benches);
