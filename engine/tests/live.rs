//! The live table against a real file-system watcher: every way an editor
//! (or a person) changes a rule file. Each test waits on the watcher's own
//! reports with a generous timeout; no test relies on a fixed sleep alone.

use flexnav_engine::live::{self, LiveTable, Policy, Reload, Watch};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{channel, Receiver};
use std::sync::Arc;
use std::time::Duration;

/// Generous: a loaded 2-core CI machine may take a while to deliver events.
const PATIENCE: Duration = Duration::from_secs(20);

fn source(version: u32, input_b: &str) -> String {
    format!(
        "system v{version}
input a [0, 1]
  LOW = triangle(0, 0, 1)
  HIGH = triangle(0, 1, 1)
input {input_b} [0, 1]
  LOW = triangle(0, 0, 1)
output y [0, 1]
  SMALL = triangle(0, 0, 1)
  BIG = triangle(0, 1, 1)
  defuzzify centroid(exact)
  no rule fired => 0
rules (aggregation: max)
  if a is LOW and {input_b} is LOW then y is SMALL
  if a is HIGH then y is BIG
"
    )
}

fn compile(text: &str) -> Result<flexnav_engine::Table, String> {
    flexnav_grammar::parse(text)
        .and_then(|f| flexnav_engine::compile_file(&f))
        .map(|c| c.table)
        .map_err(|d| flexnav_grammar::render(&d, "rules.fuzz", text))
}

struct Fixture {
    _dir: tempfile::TempDir,
    path: PathBuf,
    live: Arc<LiveTable>,
    reports: Receiver<Reload>,
    _watch: Watch,
}

fn start() -> Fixture {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("rules.fuzz");
    let text = source(1, "b");
    std::fs::write(&path, &text).expect("write");
    let live = Arc::new(LiveTable::new(compile(&text).expect("valid")));
    let (tx, reports) = channel();
    let tx = std::sync::Mutex::new(tx);
    let policy = Policy {
        compile: Box::new(|_: &Path, text: String| compile(&text)),
        accept: Box::new(|sig| match sig.input("b") {
            Some(_) => Ok(()),
            None => Err("the navigator needs input `b`".to_string()),
        }),
        report: Box::new(move |r: &Reload| {
            let _ = tx.lock().unwrap().send(r.clone());
        }),
    };
    let watch = live::watch(&path, text, live.clone(), policy).expect("watch");
    Fixture {
        _dir: dir,
        path,
        live,
        reports,
        _watch: watch,
    }
}

impl Fixture {
    fn next(&self) -> Reload {
        self.reports
            .recv_timeout(PATIENCE)
            .expect("the watcher reported nothing")
    }

    /// Waits for the report that makes `version` live.
    fn until_live(&self, version: u32) -> u64 {
        loop {
            if let Reload::Reloaded { generation, .. } = self.next() {
                if self.live.load().table.name() == format!("v{version}") {
                    return generation;
                }
            }
        }
    }

    fn name(&self) -> String {
        self.live.load().table.name().to_string()
    }

    fn rejected(&self) -> (String, u64) {
        match self.next() {
            Reload::Rejected {
                diagnostics,
                keeping,
            } => (diagnostics, keeping),
            other => panic!("expected a rejection, got {other:?}"),
        }
    }
}

#[test]
fn an_in_place_write_reloads() {
    let f = start();
    std::fs::write(&f.path, source(2, "b")).unwrap();
    assert_eq!(f.until_live(2), 2);
    assert_eq!(f.live.load().number, 2);
}

#[test]
fn write_temporary_then_rename_reloads() {
    let f = start();
    let tmp = f.path.with_extension("fuzz.swp");
    std::fs::write(&tmp, source(2, "b")).unwrap();
    std::fs::rename(&tmp, &f.path).unwrap();
    assert_eq!(f.until_live(2), 2);
}

#[test]
fn delete_then_recreate_reloads_once_it_is_back() {
    let f = start();
    std::fs::remove_file(&f.path).unwrap();
    std::fs::write(&f.path, source(2, "b")).unwrap();
    assert_eq!(f.until_live(2), 2);
}

#[test]
fn a_syntax_error_keeps_the_last_good_table() {
    let f = start();
    std::fs::write(&f.path, source(2, "b").replace("rules", "rulez if")).unwrap();
    let (why, keeping) = f.rejected();
    assert_eq!(keeping, 1);
    assert!(why.contains("rules.fuzz:"), "{why}");
    assert_eq!((f.name(), f.live.load().number), ("v1".to_string(), 1));
    std::fs::write(&f.path, source(3, "b")).unwrap();
    assert_eq!(
        f.until_live(3),
        2,
        "the next good edit is the next generation"
    );
}

/// An edit that is not UTF-8 text is rejected with where, not dropped in
/// silence (the watcher returned on a failed read as on a missing file).
#[test]
fn an_edit_that_is_not_text_is_rejected_with_its_position() {
    let f = start();
    let mut bytes = source(2, "b").into_bytes();
    let at = bytes.iter().position(|&b| b == b'\n').expect("a line") + 3;
    bytes[at] = 0xff;
    std::fs::write(&f.path, &bytes).unwrap();
    let (why, keeping) = f.rejected();
    assert!(
        why.contains("rules.fuzz:2:3: error: the edit is not UTF-8 text"),
        "{why}"
    );
    assert_eq!((keeping, f.name()), (1, "v1".to_string()));
    std::fs::write(&f.path, source(3, "b")).unwrap();
    assert_eq!(f.until_live(3), 2);
}

#[test]
fn a_semantic_error_is_rejected_with_its_diagnostic() {
    let f = start();
    std::fs::write(&f.path, source(2, "b").replace("y is BIG", "y is HUGE")).unwrap();
    let (why, keeping) = f.rejected();
    assert!(why.contains("HUGE"), "{why}");
    assert_eq!((keeping, f.name()), (1, "v1".to_string()));
}

#[test]
fn a_deeply_nested_edit_is_rejected_with_the_limit() {
    // The watcher runs on a spawned thread with the default 2 MiB stack:
    // before the nesting limit this edit overflowed it and aborted the robot.
    let f = start();
    let deep = 100_000;
    let condition = format!("{}a is HIGH{}", "(".repeat(deep), ")".repeat(deep));
    std::fs::write(&f.path, source(2, "b").replace("a is HIGH", &condition)).unwrap();
    let (why, keeping) = f.rejected();
    let limit = format!("limit is {}", flexnav_grammar::MAX_NESTING);
    assert!(why.contains(&limit), "{}", &why[..why.len().min(300)]);
    assert_eq!((keeping, f.name()), (1, "v1".to_string()));
    std::fs::write(&f.path, source(3, "b")).unwrap();
    f.until_live(3);
}

#[test]
fn a_signature_change_is_rejected() {
    let f = start();
    std::fs::write(&f.path, source(2, "c")).unwrap();
    let (why, _) = f.rejected();
    assert!(why.contains("needs input `b`"), "{why}");
    assert_eq!(f.name(), "v1");
}

#[test]
fn an_empty_file_is_rejected() {
    let f = start();
    std::fs::write(&f.path, "").unwrap();
    f.rejected();
    assert_eq!(f.name(), "v1");
}

#[test]
fn a_half_written_file_then_the_whole_one() {
    let f = start();
    let full = source(2, "b");
    std::fs::write(&f.path, &full[..full.len() / 2]).unwrap();
    std::fs::write(&f.path, &full).unwrap();
    // The half may be seen (and rejected) or debounced away; either way the
    // whole file ends up live and nothing half-written ever was.
    loop {
        match f.next() {
            Reload::Reloaded { .. } => break,
            Reload::Rejected { keeping, .. } => assert_eq!(keeping, 1),
        }
    }
    assert_eq!(f.name(), "v2");
}

#[test]
fn ten_saves_within_the_debounce_window_end_on_the_last() {
    let f = start();
    for v in 2..=11 {
        std::fs::write(&f.path, source(v, "b")).unwrap();
    }
    let generation = f.until_live(11);
    assert!((2..=11).contains(&generation), "{generation}");
}

#[test]
fn other_files_in_the_directory_are_ignored() {
    let f = start();
    let dir = f.path.parent().unwrap();
    for k in 0..5 {
        std::fs::write(dir.join(format!("notes{k}.txt")), "x").unwrap();
        std::fs::write(dir.join("other.fuzz"), source(9, "zz")).unwrap();
    }
    std::fs::write(&f.path, source(2, "b")).unwrap();
    // The first report is about our file's edit, not the others.
    match f.next() {
        Reload::Reloaded { generation, .. } => assert_eq!(generation, 2),
        other => panic!("{other:?}"),
    }
    assert_eq!(f.name(), "v2");
}

#[test]
fn the_smoke_test_refuses_outputs_outside_their_range() {
    let bad = source(2, "b").replace("no rule fired => 0", "no rule fired => nan");
    let table = compile(&bad).unwrap();
    let err = live::smoke_test(&table).unwrap_err();
    assert!(
        matches!(&err, live::SmokeError::OutOfRange { output, value, .. } if output == "y" && value.is_nan()),
        "{err:?}"
    );
    let err = err.to_string();
    assert!(err.contains("output `y` is NaN"), "{err}");
    assert!(live::smoke_test(&compile(&source(1, "b")).unwrap()).is_ok());
}
