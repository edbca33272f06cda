//! Replay throughput of the whole per-sample pipeline: CSV row parsing, the
//! navigator step (calibration, Eq. 1-2, accelerometer tilt, the compiled
//! Table II evaluated every sample, fusion, Rule 2, position) and the
//! trajectory row written. Prints samples per second; the target is
//! 2 million (a 10-minute mission at 100 Hz in under 30 ms).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use flexnav_engine::{Scratch, Table};
use flexnav_nav::log::{LogReader, Sample};
use flexnav_nav::navigator::{Mode, Navigator};
use flexnav_nav::robot::{Platform, Robot};
use flexnav_nav::sim::{simulate, Noise, Spec};
use flexnav_nav::trajectory::write_row;
use std::hint::black_box;
use std::path::Path;

fn mission_log() -> Vec<u8> {
    let spec = Spec::new("asphalt", true, Platform::Segway, 1, Noise::Realistic);
    let mut log = Vec::new();
    simulate(&spec, &mut log).expect("simulate");
    log
}

fn table() -> Table {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../rulesets/flexnav.fuzz");
    flexnav_nav::rulefile::load(&path).expect("ruleset").table
}

fn navigator(table: &Table, mode: Mode) -> Navigator {
    Navigator::new(
        Robot::default_for(Platform::Segway),
        mode,
        Some(table.signature()),
    )
    .unwrap()
}

fn bench(c: &mut Criterion) {
    let log = mission_log();
    let table = table();
    let samples: Vec<Sample> = {
        let mut r = LogReader::new(log.as_slice()).unwrap();
        std::iter::from_fn(|| r.next_sample(true))
            .map(Result::unwrap)
            .collect()
    };
    let mut group = c.benchmark_group("replay");
    group.sample_size(20);
    group.throughput(Throughput::Elements(samples.len() as u64));
    for mode in [Mode::Flexnav, Mode::Gyro3d] {
        group.bench_function(format!("navigator_{}", mode.name()), |b| {
            let mut scratch = Scratch::new(&table);
            b.iter(|| {
                let mut nav = navigator(&table, mode);
                for s in &samples {
                    black_box(nav.step(s, Some((&table, &mut scratch))));
                }
            })
        });
    }
    group.bench_function("csv_in_navigator_csv_out", |b| {
        let mut scratch = Scratch::new(&table);
        let mut out = Vec::with_capacity(log.len() * 2);
        b.iter(|| {
            out.clear();
            let mut nav = navigator(&table, Mode::Flexnav);
            let mut reader = LogReader::new(log.as_slice()).unwrap();
            while let Some(s) = reader.next_sample(true) {
                let e = nav.step(&s.unwrap(), Some((&table, &mut scratch)));
                write_row(&mut out, &e, 1).unwrap();
            }
            black_box(out.len())
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
