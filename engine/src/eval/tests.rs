//! The evaluator's fast paths held to its general ones, to the bit: a
//! `plain_max` block of literal rules fired and recorded in one pass, with
//! its literals padded or not, against the same block run rule by rule
//! (`fire_rules`, then `record_plain_max`), on Table II and variants of it
//! (`hold`, term heights, weights, a rule of five literals), with inputs
//! inside, outside and NaN.

use crate::table::Table;
use crate::test_rng::Rng;
use crate::Scratch;

const TABLE_II: &str = include_str!("../../../rulesets/flexnav.fuzz");

fn compile(source: &str) -> Table {
    crate::compile_source(source).expect("compiles").table
}

/// The same table evaluated without the literal lists: every rule through
/// its conjunction, the conclusions recorded afterwards.
fn general(table: &Table) -> Table {
    let mut general = table.clone();
    for block in &mut general.blocks {
        block.literal_rules = None;
    }
    general
}

/// The same table with the literal lists kept and their padding dropped.
fn unpadded(table: &Table) -> Table {
    let mut unpadded = table.clone();
    for lr in unpadded
        .blocks
        .iter_mut()
        .filter_map(|b| b.literal_rules.as_mut())
    {
        lr.width = 0;
        lr.padded.clear();
    }
    unpadded
}

/// Input rows over and past every input's range (a fifth of a range on
/// each side), one value in 25 NaN, from a fixed seed.
fn rows(table: &Table, count: usize) -> Vec<Vec<f64>> {
    let mut rng = Rng(0x5EED_F1E8);
    let mut next = move || rng.next();
    (0..count)
        .map(|_| {
            let ports = &table.signature.inputs;
            ports
                .iter()
                .map(|p| {
                    if next() < 0.04 {
                        f64::NAN
                    } else {
                        p.min + (p.max - p.min) * (1.4 * next() - 0.2)
                    }
                })
                .collect()
        })
        .collect()
}

/// Every output and rule degree of a sequence of evaluations, as bits
/// (one scratch for the sequence, so `hold` sees the row before).
fn bits(table: &Table, rows: &[Vec<f64>]) -> Vec<u64> {
    let mut scratch = Scratch::new(table);
    let mut outputs = vec![0.0; table.signature.outputs.len()];
    let mut out = Vec::new();
    for row in rows {
        table
            .eval(row, &mut outputs, &mut scratch)
            .expect("evaluates");
        out.extend(outputs.iter().map(|v| v.to_bits()));
        out.extend(scratch.rule_degrees().iter().map(|v| v.to_bits()));
    }
    out
}

fn assert_paths_agree(source: &str, what: &str) {
    let table = compile(source);
    assert!(
        table
            .blocks
            .iter()
            .all(|b| b.plain_max && b.literal_rules.is_some()),
        "{what}: not a plain_max literal table"
    );
    let rows = rows(&table, 4000);
    let fast = bits(&table, &rows);
    assert_eq!(fast, bits(&general(&table), &rows), "{what}: padded");
    assert_eq!(fast, bits(&unpadded(&table), &rows), "{what}: unpadded");
}

#[test]
fn table_ii_fires_alike_on_every_path() {
    let table = compile(TABLE_II);
    let lr = table.blocks[0]
        .literal_rules
        .as_ref()
        .expect("literal rules");
    assert_eq!(lr.width, 3, "Table II's widest rule has three literals");
    assert_paths_agree(TABLE_II, "Table II");
}

#[test]
fn variants_fire_alike_on_every_path() {
    let hold = TABLE_II.replace("no rule fired => 0", "no rule fired => hold else 0");
    assert_ne!(hold, TABLE_II);
    assert_paths_agree(&hold, "hold");
    let heights = TABLE_II
        .replace(
            "MED  = triangle(0.05, 0.15, 0.3)",
            "MED  = triangle(0.05, 0.15, 0.3) height 0.6",
        )
        .replace(
            "BOTH  = triangle(0.002, 0.006, 0.01)",
            "BOTH  = triangle(0.002, 0.006, 0.01) height 0.4",
        );
    assert_ne!(heights, TABLE_II);
    assert_paths_agree(&heights, "heights");
    let weights = TABLE_II
        .replace("then phi_tau is ACCEL", "then phi_tau is ACCEL with 0.5")
        .replace("then theta_tau is BOTH", "then theta_tau is BOTH with 0.25");
    assert_ne!(weights, TABLE_II);
    assert_paths_agree(&weights, "weights");
}

/// A rule wider than `PADDED_WIDTH` leaves the block unpadded, on the
/// varying-length loop.
#[test]
fn a_wide_rule_takes_the_unpadded_loop() {
    let wide = TABLE_II.replace(
        "R5: if omega_t is SLOW and dax is LOW and ae is LOW",
        "R5: if omega_t is SLOW and dax is LOW and day is not HIGH and ae is LOW and dax is not MED",
    );
    let table = compile(&wide);
    let lr = table.blocks[0]
        .literal_rules
        .as_ref()
        .expect("literal rules");
    assert_eq!((lr.width, lr.padded.len()), (0, 0));
    assert_paths_agree(&wide, "wide");
}
