//! The thread that reads a replay's log ahead and writes its trajectory
//! behind, beside the navigator's.
//!
//! A replay's work is three jobs: reading the log, navigating, and writing
//! the trajectory. Navigating takes about as long as reading and writing
//! together, so on two cores the navigator gets one and the text work the
//! other. As three threads, the scheduler shared the two cores among all
//! three: the 10-minute simulated drive took 85.4 ms against 80.9 on two
//! (means of six alternating sets of ten), with twice the context
//! switches.
//!
//! The thread does what it is handed: fill a block of samples
//! ([`ReadAhead`] hands back the ones it has navigated) or write a block
//! of rows ([`WriteBehind`] hands over the ones it has queued, or their
//! text). Fills go first, writes wait in order (see `run`): the navigator
//! waits on its next samples, never on the rows behind it. Neither kind
//! of job waits on the navigator, and the blocks in
//! circulation are bounded (and fit the channels they go back through), so
//! the thread waits only on its next job and on the file it reads or
//! writes. On one thread the two halves wait on each other's I/O: a stalled
//! output holds up the reading too. [`ReadAhead::spawn`] and
//! [`WriteBehind::spawn`] each run a thread of their own doing only their
//! half; [`spawn_pair`] runs both halves on one.

use crate::log::LogReader;
use crate::read_ahead::{Block, ReadAhead, BLOCK, BLOCKS};
use crate::trajectory::Row;
use crate::write_behind::{WriteBehind, TEXTS};
use std::collections::VecDeque;
use std::io::{self, Read, Write};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender, TrySendError};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

/// What the thread is asked to do.
pub(crate) enum Job {
    /// Fill this (used) block with the next samples.
    Fill(Block),
    /// Reading is over: hand the reader back.
    EndRead,
    /// A job of the writing: these wait, in order, behind the fills.
    Write(WriteJob),
}

/// A job of the writing half.
pub(crate) enum WriteJob {
    /// Write these rows.
    Rows(Vec<Row>),
    /// Write these rows, already printed by the navigator's thread (when
    /// this one was behind: see [`WriteBehind::push`]).
    Text(Vec<u8>),
    /// Writing is over: flush and report.
    End,
}

/// The thread's handle, shared by the halves that use it: joined only to
/// pass on a panic (it ends by itself once both halves are done).
pub(crate) type Thread = Arc<Mutex<Option<JoinHandle<()>>>>;

/// Joins the thread after a channel closed without the answer it owes
/// (the reader handed back, the writing's verdict), which only a panic in
/// it does, and passes the panic on; returns if the other half has joined
/// it already. Not for a channel that closes in the normal course (the
/// filled blocks, at the end of the log): the thread may be alive then,
/// serving the other half, and the join would wait for it.
pub(crate) fn pass_on_panic(thread: &Thread) {
    let handle = thread.lock().map_or(None, |mut h| h.take());
    if let Some(Err(panic)) = handle.map(JoinHandle::join) {
        std::panic::resume_unwind(panic)
    }
}

/// The reading half in the thread.
struct Reading<R: Read> {
    reader: LogReader<R>,
    strict: bool,
    /// Filled blocks go here; dropped once the log has ended, which ends
    /// the navigator's [`ReadAhead`] after the last block.
    full: Option<SyncSender<Block>>,
    back: SyncSender<LogReader<R>>,
}

/// The writing half in the thread.
struct Writing<W: Write> {
    out: W,
    /// Written blocks go back here; dropped on the first write error, which
    /// [`WriteBehind::push`] notices.
    empty: Option<SyncSender<Vec<Row>>>,
    /// Written text buffers go back here.
    texts: SyncSender<Vec<u8>>,
    error: Option<io::Error>,
    done: SyncSender<io::Result<()>>,
}

/// The channels a [`ReadAhead`] handle holds.
pub(crate) struct ReadEnds<R: Read> {
    pub(crate) full: Receiver<Block>,
    pub(crate) back: Receiver<LogReader<R>>,
}

/// The channels a [`WriteBehind`] handle holds.
pub(crate) struct WriteEnds {
    pub(crate) empty: Receiver<Vec<Row>>,
    pub(crate) texts: Receiver<Vec<u8>>,
    pub(crate) done: Receiver<io::Result<()>>,
}

/// A started thread: where its jobs go, the ends of the halves it runs,
/// and its handle.
pub(crate) struct Started<R: Read> {
    pub(crate) jobs: SyncSender<Job>,
    pub(crate) read: Option<ReadEnds<R>>,
    pub(crate) write: Option<WriteEnds>,
    pub(crate) thread: Thread,
}

/// Starts one thread for `reading` (a reader, and whether it stops at the
/// first error), `writing` (where rows go), or both, named `name`.
pub(crate) fn start<R, W>(
    reading: Option<(LogReader<R>, bool)>,
    writing: Option<W>,
    name: &str,
) -> io::Result<Started<R>>
where
    R: Read + Send + 'static,
    W: Write + Send + 'static,
{
    // Every block and text there is, and both ends, fit: a send never waits
    // long.
    let (jobs, job_rx) = sync_channel(2 * BLOCKS + TEXTS + 2);
    let (read, read_ends) = match reading {
        Some((reader, strict)) => {
            let (full, full_rx) = sync_channel(BLOCKS);
            let (back, back_rx) = sync_channel(1);
            for _ in 0..BLOCKS {
                jobs.send(Job::Fill(Block::with_capacity(BLOCK)))
                    .expect("the receiver is still here");
            }
            let reading = Reading {
                reader,
                strict,
                full: Some(full),
                back,
            };
            let ends = ReadEnds {
                full: full_rx,
                back: back_rx,
            };
            (Some(reading), Some(ends))
        }
        None => (None, None),
    };
    let (write, write_ends) = match writing {
        Some(out) => {
            let (empty, empty_rx) = sync_channel(BLOCKS);
            let (texts, texts_rx) = sync_channel(TEXTS);
            let (done, done_rx) = sync_channel(1);
            // The handle starts with one block of its own.
            for _ in 0..BLOCKS - 1 {
                empty
                    .send(Vec::with_capacity(BLOCK))
                    .expect("the receiver is still here");
            }
            let writing = Writing {
                out,
                empty: Some(empty),
                texts,
                error: None,
                done,
            };
            let ends = WriteEnds {
                empty: empty_rx,
                texts: texts_rx,
                done: done_rx,
            };
            (Some(writing), Some(ends))
        }
        None => (None, None),
    };
    let handle = std::thread::Builder::new()
        .name(name.into())
        .spawn(move || run(read, write, &job_rx))?;
    Ok(Started {
        jobs,
        read: read_ends,
        write: write_ends,
        thread: Arc::new(Mutex::new(Some(handle))),
    })
}

/// Reads `reader` ahead and writes rows to `out` (which should be
/// buffered) on one thread: the navigator's source of samples and its
/// sink of rows (module docs). Both handles are for the one thread that
/// navigates: the worker writes while no fill is asked for, so a reader
/// on another thread that always had a fill waiting would hold the rows
/// back until the log ends.
pub fn spawn_pair<R, W>(
    reader: LogReader<R>,
    strict: bool,
    out: W,
) -> io::Result<(ReadAhead<R>, WriteBehind)>
where
    R: Read + Send + 'static,
    W: Write + Send + 'static,
{
    let s = start(Some((reader, strict)), Some(out), "replay i/o")?;
    let (read, write) = (s.read.expect("asked for"), s.write.expect("asked for"));
    Ok((
        ReadAhead::from_parts(s.jobs.clone(), read, s.thread.clone()),
        WriteBehind::from_parts(s.jobs, write, s.thread),
    ))
}

/// The thread: every job in turn, until both halves are done or nobody is
/// left to ask, the reading first. A job of the writing waits in
/// `writes` (in order) while a fill is asked for: the navigator waits on
/// its next block of samples, and never on rows that are written behind
/// it. The rows wait instead, and when none of their blocks is free the
/// navigator prints the next itself ([`WriteBehind::push`]), so on two
/// cores the two threads share the printing and neither waits on the
/// other. Bounded: the writing has at most every block and text there is
/// in circulation.
fn run<R: Read, W: Write>(
    mut read: Option<Reading<R>>,
    mut write: Option<Writing<W>>,
    jobs: &Receiver<Job>,
) {
    let mut writes = VecDeque::with_capacity(BLOCKS + TEXTS + 1);
    while read.is_some() || write.is_some() {
        let job = if writes.is_empty() {
            match jobs.recv() {
                Ok(job) => job,
                Err(_) => break,
            }
        } else {
            match jobs.try_recv() {
                Ok(job) => job,
                // Nothing to read ahead for now (or nobody left to ask):
                // the oldest waiting write.
                Err(_) => {
                    if let Some(job) = writes.pop_front() {
                        do_write(&mut write, job);
                    }
                    continue;
                }
            }
        };
        match job {
            Job::Fill(block) => {
                if let Some(r) = &mut read {
                    r.fill(block);
                }
            }
            Job::EndRead => {
                if let Some(r) = read.take() {
                    let _ = r.back.try_send(r.reader);
                }
            }
            Job::Write(job) => {
                // Sized for every row block, text and end there can be: a
                // push never allocates.
                debug_assert!(writes.len() < writes.capacity(), "more writes than exist");
                writes.push_back(job);
            }
        }
    }
    // Handles dropped without ending: what was written is flushed.
    if let Some(w) = write {
        w.end();
    }
}

/// One job of the writing half.
fn do_write<W: Write>(write: &mut Option<Writing<W>>, job: WriteJob) {
    match job {
        WriteJob::Rows(block) => {
            if let Some(w) = write {
                w.write(block);
            }
        }
        WriteJob::Text(text) => {
            if let Some(w) = write {
                w.write_text(text);
            }
        }
        WriteJob::End => {
            if let Some(w) = write.take() {
                w.end();
            }
        }
    }
}

/// Hands `block` back through `to`; `false` if the handle that takes it is
/// gone. Never full: each channel holds every block of its kind there is.
fn hand_back<T>(to: &SyncSender<T>, block: T) -> bool {
    match to.try_send(block) {
        Ok(()) => true,
        Err(TrySendError::Disconnected(_)) => false,
        Err(TrySendError::Full(_)) => unreachable!("more blocks than their channel holds"),
    }
}

impl<R: Read> Reading<R> {
    /// Fills `block` with the next samples (to the end of the log, or the
    /// first error under `strict`) and hands it over.
    fn fill(&mut self, mut block: Block) {
        let Some(full) = &self.full else { return };
        block.clear();
        let mut ended = false;
        while block.len() < BLOCK {
            match self.reader.next_sample(self.strict) {
                Some(item) => {
                    let stop = self.strict && item.is_err();
                    block.push((item, self.reader.line(), self.reader.rejected));
                    if stop {
                        ended = true;
                        break;
                    }
                }
                None => {
                    ended = true;
                    break;
                }
            }
        }
        // The navigator may have stopped reading: then the block is not
        // wanted, and there is nothing more to do for it.
        let gone = !block.is_empty() && !hand_back(full, block);
        if ended || gone {
            self.full = None;
        }
    }
}

impl<W: Write> Writing<W> {
    /// Writes `block` (unless an earlier write failed) and hands it back.
    fn write(&mut self, mut block: Vec<Row>) {
        self.attempt(|out| Row::write_all(&block, out));
        block.clear();
        if let Some(empty) = &self.empty {
            hand_back(empty, block);
        }
    }

    /// Writes `text` (unless an earlier write failed) and hands it back.
    fn write_text(&mut self, mut text: Vec<u8>) {
        self.attempt(|out| out.write_all(&text));
        text.clear();
        hand_back(&self.texts, text);
    }

    /// Runs `write` unless an earlier write failed; its error stops the
    /// writing: no block goes back, which [`WriteBehind::push`] notices.
    fn attempt(&mut self, write: impl FnOnce(&mut W) -> io::Result<()>) {
        if self.error.is_none() {
            if let Err(e) = write(&mut self.out) {
                self.error = Some(e);
                self.empty = None;
            }
        }
    }

    /// Flushes, closes the output, and reports the first error: when
    /// [`WriteBehind::finish`] returns, the output has been dropped.
    fn end(mut self) {
        let result = match self.error.take() {
            Some(e) => Err(e),
            None => self.out.flush(),
        };
        let Writing { out, done, .. } = self;
        drop(out);
        let _ = done.try_send(result);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::read_ahead::tests::{direct, drain, log};
    use crate::read_ahead::SampleSource;
    use crate::trajectory::write_row_with;
    use crate::write_behind::tests::{estimates, Shared};

    /// Reads `text` and writes `rows` rows on one thread, a row after each
    /// sample (and the rest after the log): what was read, what the reader
    /// counted, what was written, and the writing's verdict.
    fn pair(
        text: &str,
        strict: bool,
        rows: usize,
        limit: usize,
    ) -> (Drained, usize, Vec<u8>, bool) {
        let reader = LogReader::new(std::io::Cursor::new(text.to_string())).expect("header");
        let shared = Shared(Arc::new(Mutex::new(Vec::new())), limit);
        let (mut ahead, mut behind) = spawn_pair(reader, strict, shared.clone()).expect("thread");
        let mut queued = estimates(rows).into_iter();
        let mut pushed = true;
        let mut read = Vec::new();
        while let Some(item) = ahead.next_sample(strict) {
            let stop = strict && item.is_err();
            read.push((item.map_err(|e| e.render("error")), ahead.line()));
            if let Some((e, s)) = queued.next() {
                pushed &= behind.push(&e, 3, s.as_ref()).is_ok();
            }
            if stop {
                break;
            }
        }
        for (e, s) in queued {
            pushed &= behind.push(&e, 3, s.as_ref()).is_ok();
        }
        let written_ok = pushed && behind.finish().is_ok();
        let rejected = ahead.finish().rejected;
        let written = shared.0.lock().expect("lock").clone();
        (read, rejected, written, written_ok)
    }

    type Drained = crate::read_ahead::tests::Drained;

    fn written_directly(rows: usize) -> Vec<u8> {
        let mut out = Vec::new();
        for (e, s) in estimates(rows) {
            write_row_with(&mut out, &e, 3, s.as_ref()).expect("a Vec");
        }
        out
    }

    #[test]
    fn one_thread_reads_and_writes_what_two_would() {
        for (samples, rows) in [
            (0, 0),
            (1, 0),
            (0, 5),
            (BLOCK + 1, 3 * BLOCK + 7),
            (5 * BLOCK, 17),
        ] {
            for bad_every in [0, 7] {
                let text = log(samples, bad_every);
                for strict in [false, true] {
                    let (read, rejected, written, ok) = pair(&text, strict, rows, usize::MAX);
                    assert_eq!(
                        (read, rejected),
                        direct(&text, strict),
                        "{samples} samples, bad every {bad_every}, strict {strict}"
                    );
                    assert!(ok);
                    assert_eq!(written, written_directly(rows), "{rows} rows");
                }
            }
        }
    }

    #[test]
    fn a_write_error_stops_the_writing_and_not_the_reading() {
        let text = log(20 * BLOCK, 0);
        let (read, rejected, written, ok) = pair(&text, false, 20 * BLOCK, 10_000);
        assert!(!ok && written.len() <= 10_000);
        assert_eq!((read, rejected), direct(&text, false));
    }

    #[test]
    fn rows_queued_before_both_halves_are_dropped_are_written() {
        let text = log(3 * BLOCK, 0);
        let reader = LogReader::new(std::io::Cursor::new(text)).expect("header");
        let shared = Shared(Arc::new(Mutex::new(Vec::new())), usize::MAX);
        let (mut ahead, mut behind) = spawn_pair(reader, false, shared.clone()).expect("thread");
        for (e, s) in estimates(BLOCK + 10) {
            assert!(ahead.next_sample(false).is_some());
            behind.push(&e, 3, s.as_ref()).expect("push");
        }
        drop(ahead);
        drop(behind);
        assert_eq!(
            *shared.0.lock().expect("lock"),
            written_directly(BLOCK + 10)
        );
    }

    /// What a [`Journal`] saw: a read of the log or a write of rows.
    #[derive(Debug, Clone, Copy, PartialEq)]
    enum Event {
        Read,
        Write,
    }

    /// A log source or a trajectory sink that notes each call in order.
    #[derive(Clone)]
    struct Journal(Arc<Mutex<Vec<Event>>>, Arc<Mutex<std::io::Cursor<Vec<u8>>>>);

    impl Read for Journal {
        fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
            self.0.lock().expect("lock").push(Event::Read);
            // A few hundred bytes per call, so that a fill reads many times.
            let n = buf.len().min(300);
            self.1.lock().expect("lock").read(&mut buf[..n])
        }
    }

    impl Write for Journal {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            self.0.lock().expect("lock").push(Event::Write);
            Ok(buf.len())
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn fills_asked_for_go_before_rows_waiting_to_be_written() {
        // Rows handed over first, then two fills: the fills are done first,
        // so a navigator waiting on samples never waits on the writing.
        let text = log(2 * BLOCK, 0).into_bytes();
        let events = Arc::new(Mutex::new(Vec::new()));
        let source = Journal(
            events.clone(),
            Arc::new(Mutex::new(std::io::Cursor::new(text))),
        );
        let reader = LogReader::new(source.clone()).expect("header");
        events.lock().expect("lock").clear();
        let (full, full_rx) = sync_channel(BLOCKS);
        let (back, _back_rx) = sync_channel(1);
        let (empty, _empty_rx) = sync_channel(BLOCKS);
        let (texts, _texts_rx) = sync_channel(TEXTS);
        let (done, done_rx) = sync_channel(1);
        let reading = Reading {
            reader,
            strict: false,
            full: Some(full),
            back,
        };
        let writing = Writing {
            out: source,
            empty: Some(empty),
            texts,
            error: None,
            done,
        };
        let (jobs, job_rx) = sync_channel(8);
        let rows = estimates(BLOCK)
            .iter()
            .map(|(e, s)| Row::new(e, 3, s.as_ref()))
            .collect();
        jobs.send(Job::Write(WriteJob::Rows(rows))).expect("room");
        for _ in 0..2 {
            jobs.send(Job::Fill(Block::with_capacity(BLOCK)))
                .expect("room");
        }
        jobs.send(Job::EndRead).expect("room");
        jobs.send(Job::Write(WriteJob::End)).expect("room");
        drop(jobs);
        run(Some(reading), Some(writing), &job_rx);
        let events = events.lock().expect("lock").clone();
        let first_write = events.iter().position(|&e| e == Event::Write);
        let last_read = events.iter().rposition(|&e| e == Event::Read);
        assert!(
            matches!((first_write, last_read), (Some(w), Some(r)) if w > r),
            "{events:?}"
        );
        assert_eq!(
            full_rx.try_iter().map(|b| b.len()).sum::<usize>(),
            2 * BLOCK
        );
        assert!(matches!(done_rx.try_recv(), Ok(Ok(()))));
    }

    #[test]
    fn a_reader_alone_runs_on_the_same_worker() {
        // `ReadAhead::spawn` and `WriteBehind::spawn` start this worker with
        // one half; their own modules test them fully.
        let text = log(BLOCK + 3, 5);
        let reader = LogReader::new(std::io::Cursor::new(text.clone())).expect("header");
        let mut ahead = ReadAhead::spawn(reader, false).expect("thread");
        let read = drain(&mut ahead, false);
        assert_eq!((read, ahead.finish().rejected), direct(&text, false));
    }
}
