//! Replay throughput of the whole per-sample pipeline: CSV row parsing, the
//! navigator step (calibration, Eq. 1-2, accelerometer tilt, the compiled
//! Table II evaluated every sample, fusion, Rule 2, position) and the
//! trajectory row written, through the `Session` every caller uses. Prints
//! samples per second; the target is
//! 2 million (a 10-minute mission at 100 Hz in under 30 ms).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use flexnav_engine::Table;
use flexnav_nav::io_thread::spawn_pair;
use flexnav_nav::log::{LogReader, Sample};
use flexnav_nav::navigator::Mode;
use flexnav_nav::read_ahead::ReadAhead;
use flexnav_nav::robot::{Platform, Robot};
use flexnav_nav::session::Session;
use flexnav_nav::sim::{simulate, Noise, Spec};
use flexnav_nav::trajectory::write_row;
use std::hint::black_box;
use std::path::Path;
use std::sync::Arc;

fn mission_log() -> Vec<u8> {
    let spec = Spec::new("asphalt", true, Platform::Segway, 1, Noise::Realistic);
    let mut log = Vec::new();
    simulate(&spec, &mut log).expect("simulate");
    log
}

fn table() -> Arc<Table> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../rulesets/flexnav.fuzz");
    Arc::new(flexnav_engine::load::load(&path).expect("ruleset").table)
}

/// A fresh session per iteration, as a fresh navigator was before: the
/// table is shared, the scratch (a few small buffers) made once per mission.
fn session(table: &Arc<Table>, mode: Mode) -> Session {
    Session::new(
        Robot::default_for(Platform::Segway),
        mode,
        Some(table.clone()),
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
            b.iter(|| {
                let mut session = session(&table, mode);
                for s in &samples {
                    black_box(session.step(s));
                }
            })
        });
    }
    // The text I/O alone (issue 13 item 3): the reader with every rejection
    // rule, and the trajectory writer, on the same mission.
    group.bench_function("log_read", |b| {
        b.iter(|| {
            let mut reader = LogReader::new(log.as_slice()).unwrap();
            let mut n = 0usize;
            while let Some(s) = reader.next_sample(true) {
                black_box(s.unwrap());
                n += 1;
            }
            n
        })
    });
    let estimates: Vec<_> = {
        let mut session = session(&table, Mode::Flexnav);
        samples.iter().map(|s| session.step(s)).collect()
    };
    group.bench_function("trajectory_write", |b| {
        let mut out = Vec::with_capacity(log.len());
        b.iter(|| {
            out.clear();
            for e in &estimates {
                write_row(&mut out, e, 1).unwrap();
            }
            black_box(out.len())
        })
    });
    group.bench_function("csv_in_navigator_csv_out", |b| {
        let mut out = Vec::with_capacity(log.len() * 2);
        b.iter(|| {
            out.clear();
            let mut session = session(&table, Mode::Flexnav);
            let mut reader = LogReader::new(log.as_slice()).unwrap();
            while let Some(s) = reader.next_sample(true) {
                let e = session.step(&s.unwrap());
                write_row(&mut out, &e, 1).unwrap();
            }
            black_box(out.len())
        })
    });
    // The same with the log read on a second thread, as `flexnav run` does
    // for a file on a machine with two cores or more.
    group.bench_function("csv_in_navigator_csv_out_read_ahead", |b| {
        let mut out = Vec::with_capacity(log.len() * 2);
        let shared: Arc<[u8]> = log.clone().into();
        b.iter(|| {
            out.clear();
            let mut session = session(&table, Mode::Flexnav);
            let reader = LogReader::new(ArcBytes(shared.clone(), 0)).unwrap();
            let mut ahead = ReadAhead::spawn(reader, true).unwrap();
            while let Some(s) = ahead.next_in_place() {
                let e = session.step(s.as_ref().unwrap());
                write_row(&mut out, &e, 1).unwrap();
            }
            black_box(out.len())
        })
    });
    // The same with the trajectory written behind on the reader's thread,
    // as `flexnav run LOG -o TRAJ` does on two cores.
    group.bench_function("csv_in_navigator_csv_out_one_io_thread", |b| {
        let shared: Arc<[u8]> = log.clone().into();
        b.iter(|| {
            let mut session = session(&table, Mode::Flexnav);
            let reader = LogReader::new(ArcBytes(shared.clone(), 0)).unwrap();
            let out = Vec::with_capacity(shared.len() * 2);
            let (mut ahead, mut behind) = spawn_pair(reader, true, out).unwrap();
            while let Some(s) = ahead.next_in_place() {
                let e = session.step(s.as_ref().unwrap());
                behind.push(&e, 1, None).unwrap();
            }
            behind.finish().unwrap();
            black_box(ahead.finish().line())
        })
    });
    group.finish();
}

/// The log's bytes, shared with the reader thread without a copy per run.
struct ArcBytes(Arc<[u8]>, usize);

impl std::io::Read for ArcBytes {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = (&self.0[self.1..]).read(buf)?;
        self.1 += n;
        Ok(n)
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
