//! What the CLI tests share: the binary run from the repository root, with
//! arguments and optionally a stdin to stream, and CSV text built from rows
//! (the nav tests' own helper).

#![allow(dead_code)] // each test crate uses its own subset

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::thread::JoinHandle;

pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

pub fn flexnav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_flexnav"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("run flexnav")
}

/// The binary started with `args` (any `OsStr`s), every pipe captured, and
/// `stdin` written from a thread: a child that streams its output while it
/// reads would otherwise fill the stdout pipe and wait on us forever.
/// Returns the child (to read its pipes as it runs) and the writer.
pub fn spawn_streaming<I, S>(args: I, stdin: &str) -> (Child, JoinHandle<()>)
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_flexnav"))
        .args(args)
        .current_dir(root())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn flexnav");
    let mut pipe = child.stdin.take().expect("stdin");
    let input = stdin.to_string();
    let writer = std::thread::spawn(move || {
        // The child may stop reading early (an error, or killed): that is
        // its answer, not ours.
        let _ = pipe.write_all(input.as_bytes());
    });
    (child, writer)
}

/// The binary run to its end on `args` with `stdin` streamed in.
pub fn flexnav_stdin(args: &[&str], stdin: &str) -> Output {
    let (child, writer) = spawn_streaming(args, stdin);
    let out = child.wait_with_output().expect("wait");
    writer.join().expect("writer thread");
    out
}

pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[path = "../../../nav/tests/support/mod.rs"]
mod rows;
#[allow(unused_imports)] // not every CLI test builds a log
pub use rows::csv;

/// The CSV without the columns whose header `drop` picks (a log made to
/// lack its truth, its IR ranges or its encoders).
pub fn drop_columns(csv: &str, drop: impl Fn(&str) -> bool) -> String {
    let header: Vec<&str> = csv.lines().next().unwrap_or("").split(',').collect();
    let keep: Vec<usize> = (0..header.len()).filter(|&i| !drop(header[i])).collect();
    csv.lines()
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            keep.iter()
                .filter_map(|&i| cells.get(i).copied())
                .collect::<Vec<_>>()
                .join(",")
                + "\n"
        })
        .collect()
}

/// The binary run in `dir` instead of the repository root.
pub fn flexnav_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_flexnav"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run flexnav")
}
