//! A live table: a rule file watched on disk, recompiled when it changes and
//! swapped in atomically, for a robot program that tunes its rules while it
//! runs. This is the one module of the engine that touches the file system.
//!
//! The directory is watched, not the file: editors save by writing a
//! temporary file and renaming it over the original, which a watch on the
//! file itself would lose. Events are debounced (notify-debouncer-full), the
//! file is read, compiled by the caller's function (so `.fll`/`.fcl` work
//! too), its signature checked by the caller, and a coarse grid evaluated:
//! every output must be finite and inside its range. Only then is the new
//! table published with the next generation number. Any failure keeps the
//! previous table and reports why.

pub use crate::smoke::{smoke_test, SmokeError, SMOKE_MAX_POINTS};
use crate::{Signature, Table};
use arc_swap::{ArcSwap, Guard};
use notify_debouncer_full::notify::{RecommendedWatcher, RecursiveMode};
use notify_debouncer_full::{new_debouncer, DebounceEventResult, Debouncer, RecommendedCache};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// One published table and its generation (1 for the first).
#[derive(Debug)]
pub struct Generation {
    /// The table.
    pub table: Table,
    /// Generation number.
    pub number: u64,
}

/// The table every sample reads: one atomic load, no lock.
#[derive(Debug)]
pub struct LiveTable {
    current: ArcSwap<Generation>,
}

impl LiveTable {
    /// Starts at generation 1 with `table`.
    pub fn new(table: Table) -> LiveTable {
        LiveTable {
            current: ArcSwap::from_pointee(Generation { table, number: 1 }),
        }
    }

    /// The current generation; hold it for one sample.
    pub fn load(&self) -> Guard<Arc<Generation>> {
        self.current.load()
    }

    /// The current generation, as an owned handle (to keep across samples).
    pub fn load_full(&self) -> Arc<Generation> {
        self.current.load_full()
    }

    fn publish(&self, table: Table) -> u64 {
        let number = self.current.load().number + 1;
        self.current.store(Arc::new(Generation { table, number }));
        number
    }
}

/// What a reload attempt did.
#[derive(Debug, Clone, PartialEq)]
pub enum Reload {
    /// A new generation is live.
    Reloaded {
        /// Its number.
        generation: u64,
        /// Read, compile, check and smoke test, ms.
        compile_ms: f64,
    },
    /// The edit was refused; the previous generation keeps running.
    Rejected {
        /// Why (rendered diagnostics, or the failed check).
        diagnostics: String,
        /// The generation still live.
        keeping: u64,
    },
}

/// Turns file text into a table, or rendered diagnostics.
pub type CompileFn = dyn Fn(&Path, String) -> Result<Table, String> + Send + Sync;
/// Says whether a table's signature fits the caller (names, units, ranges).
pub type AcceptFn = dyn Fn(&Signature) -> Result<(), String> + Send + Sync;

/// The caller's side of a watch.
pub struct Policy {
    /// Compiles the file's text.
    pub compile: Box<CompileFn>,
    /// Checks the new signature.
    pub accept: Box<AcceptFn>,
    /// Told of every attempt, from the watcher's thread.
    pub report: Box<dyn Fn(&Reload) + Send + Sync>,
}

impl std::fmt::Debug for Policy {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Policy")
    }
}

/// Keeps the watch alive; dropping it stops watching.
pub struct Watch {
    _debouncer: Debouncer<RecommendedWatcher, RecommendedCache>,
}

impl std::fmt::Debug for Watch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Watch")
    }
}

/// Debounce window: long enough to fold an editor's write-rename-chmod
/// burst (or ten quick saves) into one reload, short enough to feel live.
pub const DEBOUNCE: Duration = Duration::from_millis(150);

/// Watches `path` (through its directory) and reloads `live` on every
/// change of its contents. `loaded` is the text generation 1 came from, so
/// an event that leaves the contents as they were reloads nothing.
pub fn watch(
    path: &Path,
    loaded: String,
    live: Arc<LiveTable>,
    policy: Policy,
) -> Result<Watch, WatchError> {
    let path = std::path::absolute(path).map_err(|error| WatchError::Path {
        path: path.to_path_buf(),
        error,
    })?;
    let dir = path
        .parent()
        .ok_or_else(|| WatchError::NoParent { path: path.clone() })?
        .to_path_buf();
    let last = Mutex::new(Some(loaded));
    let target = path.clone();
    let handler = move |result: DebounceEventResult| {
        let Ok(events) = result else { return };
        // Reading the file ourselves raises access events: only changes
        // count. The watch is on this one directory, so the name decides.
        let ours = events
            .iter()
            .filter(|e| !e.kind.is_access())
            .any(|e| e.paths.iter().any(|p| p.file_name() == target.file_name()));
        if ours {
            attempt(&target, &last, &live, &policy);
        }
    };
    let cannot = |error| WatchError::Watch {
        dir: dir.clone(),
        error,
    };
    let mut debouncer = new_debouncer(DEBOUNCE, None, handler).map_err(cannot)?;
    debouncer
        .watch(&dir, RecursiveMode::NonRecursive)
        .map_err(cannot)?;
    Ok(Watch {
        _debouncer: debouncer,
    })
}

/// Why a rule file cannot be watched.
#[derive(Debug, thiserror::Error)]
pub enum WatchError {
    /// The path cannot be made absolute.
    #[error("{}: {error}", .path.display())]
    Path {
        /// The path given.
        path: PathBuf,
        /// What the OS said.
        #[source]
        error: std::io::Error,
    },
    /// The path has no directory to watch.
    #[error("{}: no parent directory to watch", .path.display())]
    NoParent {
        /// The path given.
        path: PathBuf,
    },
    /// The file-system watcher refused.
    #[error("{}: cannot watch: {error}", .dir.display())]
    Watch {
        /// The directory.
        dir: PathBuf,
        /// What notify said.
        #[source]
        error: notify_debouncer_full::notify::Error,
    },
}

/// One reload attempt. A missing file (deleted, mid-rename) is not an edit:
/// the next event, when it is back, is. Text equal to the last attempt
/// (accepted or not) is not an edit either.
fn attempt(path: &Path, last: &Mutex<Option<String>>, live: &LiveTable, policy: &Policy) {
    let started = Instant::now();
    let bytes = match std::fs::read(path) {
        Ok(bytes) => bytes,
        Err(_) if !path.exists() => return,
        Err(e) => return reject(path, live, policy, format!("cannot read the edit: {e}")),
    };
    let (text, unreadable) = match flexnav_grammar::text::utf8(bytes) {
        Ok(text) => (text, None),
        Err(e) => (e.lossy.clone(), Some(e)),
    };
    let mut last = last.lock().unwrap_or_else(|p| p.into_inner());
    if last.as_deref() == Some(text.as_str()) {
        return;
    }
    *last = Some(text.clone());
    if let Some(e) = unreadable {
        // An edit all the same, said as one, not dropped in silence.
        let why = format!(
            "{}:{}: error: the edit is not UTF-8 text (a byte that is not, here)",
            e.line, e.column
        );
        return reject(path, live, policy, why);
    }
    let result = (policy.compile)(path, text)
        .and_then(|t| (policy.accept)(t.signature()).map(|()| t))
        .and_then(|t| smoke_test(&t).map(|()| t).map_err(|e| e.to_string()));
    let report = match result {
        Ok(table) => Reload::Reloaded {
            generation: live.publish(table),
            compile_ms: started.elapsed().as_secs_f64() * 1e3,
        },
        Err(diagnostics) => Reload::Rejected {
            diagnostics,
            keeping: live.load().number,
        },
    };
    (policy.report)(&report);
}

/// Reports an edit that could not even be compiled, keeping the live table.
fn reject(path: &Path, live: &LiveTable, policy: &Policy, why: String) {
    let report = Reload::Rejected {
        diagnostics: format!("{}:{why}\n", path.display()),
        keeping: live.load().number,
    };
    (policy.report)(&report);
}
