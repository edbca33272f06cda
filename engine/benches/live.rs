//! Hot reload, measured: the time from a file write to the new generation
//! being live (debounce included), and what reading the live table costs a
//! sample. `cargo bench -p flexnav-engine --bench live` prints both.

use flexnav_engine::live::{self, LiveTable, Policy, Reload, DEBOUNCE};
use flexnav_engine::Scratch;
use std::hint::black_box;
use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

fn compile(text: &str) -> Result<flexnav_engine::Table, String> {
    flexnav_grammar::parse(text)
        .and_then(|f| flexnav_engine::compile_file(&f))
        .map(|c| c.table)
        .map_err(|d| format!("{d:?}"))
}

fn ruleset() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../rulesets/flexnav.fuzz"))
        .expect("rulesets/flexnav.fuzz")
}

fn per_sample_cost(live: &LiveTable) {
    const N: u32 = 5_000_000;
    let started = Instant::now();
    for _ in 0..N {
        black_box(live.load().number);
    }
    let load_ns = started.elapsed().as_nanos() as f64 / f64::from(N);
    let table = live.load_full();
    let mut scratch = Scratch::new(&table.table);
    let (inputs, mut out) = ([1.0, 0.02, 0.03, 0.04], [0.0; 2]);
    let evals = 1_000_000u32;
    let started = Instant::now();
    for _ in 0..evals {
        table
            .table
            .eval(black_box(&inputs), &mut out, &mut scratch)
            .unwrap();
    }
    let direct_ns = started.elapsed().as_nanos() as f64 / f64::from(evals);
    let started = Instant::now();
    for _ in 0..evals {
        let g = live.load();
        g.table
            .eval(black_box(&inputs), &mut out, &mut scratch)
            .unwrap();
    }
    let through_ns = started.elapsed().as_nanos() as f64 / f64::from(evals);
    println!("live table read (load + generation check): {load_ns:.1} ns per sample");
    println!("Table II eval: {direct_ns:.1} ns direct, {through_ns:.1} ns through the live table");
}

fn reload_latency() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("flexnav.fuzz");
    let text = ruleset();
    std::fs::write(&path, &text).unwrap();
    let live = Arc::new(LiveTable::new(compile(&text).unwrap()));
    let policy = Policy {
        compile: Box::new(|_: &Path, t: String| compile(&t)),
        accept: Box::new(|_| Ok(())),
        report: Box::new(|r: &Reload| {
            if let Reload::Rejected { diagnostics, .. } = r {
                eprintln!("{diagnostics}");
            }
        }),
    };
    let _watch = live::watch(&path, text.clone(), live.clone(), policy).unwrap();
    let mut latencies_ms = Vec::new();
    for k in 0..20 {
        let before = live.load().number;
        let edited = text.replace(
            "trapezoid(0, 0, 2, 5)",
            &format!("trapezoid(0, 0, 2, {})", 5 + k % 2 + 1),
        );
        let started = Instant::now();
        std::fs::write(&path, edited).unwrap();
        while live.load().number == before {
            assert!(started.elapsed() < Duration::from_secs(20), "no reload");
            std::thread::sleep(Duration::from_micros(200));
        }
        latencies_ms.push(started.elapsed().as_secs_f64() * 1e3);
        // Let the debouncer go quiet before the next save.
        std::thread::sleep(DEBOUNCE * 2);
    }
    latencies_ms.sort_by(f64::total_cmp);
    println!(
        "write -> live generation: median {:.0} ms, min {:.0} ms, max {:.0} ms over {} saves (debounce window {} ms)",
        latencies_ms[latencies_ms.len() / 2],
        latencies_ms[0],
        latencies_ms[latencies_ms.len() - 1],
        latencies_ms.len(),
        DEBOUNCE.as_millis()
    );
}

fn main() {
    // `cargo test --benches` runs this too; keep that quick.
    if std::env::args().any(|a| a == "--bench") {
        let text = ruleset();
        per_sample_cost(&LiveTable::new(compile(&text).unwrap()));
        reload_latency();
    }
}
