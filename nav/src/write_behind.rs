//! Writing the trajectory on another thread while the navigator runs.
//!
//! Printing a trajectory row (a dozen shortest round-trip numbers) costs
//! about as much as the navigator step that made it, so a replay can hand
//! its estimates to a writer thread in blocks of [`BLOCK`] and go on. As in
//! [`crate::read_ahead`], the blocks go round between the two threads and
//! are reused (nothing is allocated per row): at most [`BLOCKS`] blocks of
//! rows and [`TEXTS`] of rows printed here (see [`WriteBehind::push`]), so
//! the writer is never more than that far behind.
//!
//! The text is exactly [`crate::trajectory::write_row_with`]'s, row after row in order. A
//! write error (a closed pipe, a full disk) stops the writer; the next
//! [`WriteBehind::push`] or [`WriteBehind::finish`] returns it. Live use
//! should write directly: a row here waits until its block is full.

use crate::io_thread::{pass_on_panic, start, Job, Thread, WriteEnds, WriteJob};
use crate::log::Sample;
use crate::navigator::Estimate;
use crate::trajectory::Row;
use std::io::{self, Write};
use std::sync::mpsc::{Receiver, SyncSender, TryRecvError};

/// Rows per hand-over.
pub const BLOCK: usize = crate::read_ahead::BLOCK;

/// Blocks in circulation (see [`crate::read_ahead::BLOCKS`]).
pub const BLOCKS: usize = crate::read_ahead::BLOCKS;

/// Blocks of rows printed here rather than on the writing thread, at most
/// in circulation (see [`WriteBehind::push`]): one being written, one
/// being filled.
pub const TEXTS: usize = 2;

/// A trajectory writer on another thread (module docs).
pub struct WriteBehind {
    jobs: SyncSender<Job>,
    empty: Receiver<Vec<Row>>,
    texts: Receiver<Vec<u8>>,
    /// Text buffers made so far (at most [`TEXTS`]).
    made_texts: usize,
    /// Blocks printed on this thread (the writing thread was behind).
    printed_here: usize,
    done: Receiver<io::Result<()>>,
    block: Vec<Row>,
    /// Whether the end has been asked for (by `finish` or a failed push).
    ended: bool,
    thread: Thread,
}

impl std::fmt::Debug for WriteBehind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WriteBehind")
            .field("pending", &self.block.len())
            .finish()
    }
}

impl WriteBehind {
    /// Starts a thread of its own writing rows to `out` (which should be
    /// buffered), flushing it at the end. [`crate::io_thread::spawn_pair`]
    /// writes on the log reader's.
    pub fn spawn<W: Write + Send + 'static>(out: W) -> io::Result<Self> {
        let s = start::<std::io::Empty, W>(None, Some(out), "trajectory writer")?;
        Ok(Self::from_parts(
            s.jobs,
            s.write.expect("asked for"),
            s.thread,
        ))
    }

    /// The handle on a thread writing for it.
    pub(crate) fn from_parts(jobs: SyncSender<Job>, ends: WriteEnds, thread: Thread) -> Self {
        WriteBehind {
            jobs,
            empty: ends.empty,
            texts: ends.texts,
            made_texts: 0,
            printed_here: 0,
            done: ends.done,
            block: Vec::with_capacity(BLOCK),
            ended: false,
            thread,
        }
    }

    /// Queues one row, as [`crate::trajectory::write_row_with`] would write it; the writer's
    /// error, if it has stopped on one.
    pub fn push(
        &mut self,
        estimate: &Estimate,
        generation: u64,
        truth: Option<&Sample>,
    ) -> io::Result<()> {
        if self.ended {
            return Err(stopped());
        }
        self.block.push(Row::new(estimate, generation, truth));
        if self.block.len() < BLOCK {
            return Ok(());
        }
        // A free block means the writing keeps up: it prints this one. If
        // none is free, every other block is waiting to be written, and
        // rather than wait too, this thread prints the block itself, so on
        // a machine where the writing thread is the slower one the two
        // share the printing. The text is the same, in the same order.
        let job = match self.empty.try_recv() {
            Ok(next) => WriteJob::Rows(std::mem::replace(&mut self.block, next)),
            Err(TryRecvError::Empty) => WriteJob::Text(self.print_block()?),
            // No block comes back once a write has failed: the end says why.
            Err(TryRecvError::Disconnected) => return self.end(),
        };
        if self.jobs.send(Job::Write(job)).is_err() {
            return self.end();
        }
        Ok(())
    }

    /// The queued rows printed into a text buffer (one handed back by the
    /// writing thread, or a new one while fewer than [`TEXTS`] exist), and
    /// the queue emptied. A row with a non-finite number is its error.
    fn print_block(&mut self) -> io::Result<Vec<u8>> {
        let mut text = match self.texts.try_recv() {
            Ok(text) => text,
            Err(_) if self.made_texts < TEXTS => {
                self.made_texts += 1;
                Vec::with_capacity(BLOCK * 256)
            }
            Err(_) => match self.texts.recv() {
                Ok(text) => text,
                Err(_) => return Err(self.end().err().unwrap_or_else(stopped)),
            },
        };
        if let Err(e) = Row::write_all(&self.block, &mut text) {
            // As on the writing thread: the rows before it are written,
            // and the writing stops for good.
            self.block.clear();
            let _ = self.jobs.send(Job::Write(WriteJob::Text(text)));
            let _ = self.end();
            return Err(e);
        }
        self.block.clear();
        self.printed_here += 1;
        Ok(text)
    }

    /// Writes what is queued, flushes, and returns the first write error.
    pub fn finish(mut self) -> io::Result<()> {
        self.close()
    }

    /// Hands over the partial block and ends the writing.
    fn close(&mut self) -> io::Result<()> {
        let rest = std::mem::take(&mut self.block);
        if !rest.is_empty() {
            // A failed send means the thread is gone: `end` says why.
            let _ = self.jobs.send(Job::Write(WriteJob::Rows(rest)));
        }
        self.end()
    }

    /// Asks the thread to flush and waits for its verdict: the first write
    /// error, or the flush's.
    fn end(&mut self) -> io::Result<()> {
        if std::mem::replace(&mut self.ended, true) {
            return Err(stopped());
        }
        let _ = self.jobs.send(Job::Write(WriteJob::End));
        match self.done.recv() {
            Ok(result) => result,
            Err(_) => {
                pass_on_panic(&self.thread);
                Err(stopped())
            }
        }
    }
}

/// The error for a writer that has stopped without saying why.
fn stopped() -> io::Error {
    io::Error::other("the trajectory writer stopped")
}

/// Dropped without [`WriteBehind::finish`] (a run that stops on an error),
/// the rows queued so far are still written, as a direct writer would have
/// written them, and the error, if any, is dropped with it.
impl Drop for WriteBehind {
    fn drop(&mut self) {
        if !self.ended {
            let _ = self.close();
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::trajectory::write_row_with;
    use std::sync::{Arc, Mutex};
    use std::time::Duration;

    /// A writer into a shared buffer that fails after `limit` bytes.
    #[derive(Clone)]
    pub(crate) struct Shared(pub(crate) Arc<Mutex<Vec<u8>>>, pub(crate) usize);

    impl Write for Shared {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            let mut v = self.0.lock().expect("lock");
            if v.len() + buf.len() > self.1 {
                return Err(io::Error::new(io::ErrorKind::BrokenPipe, "closed"));
            }
            v.extend_from_slice(buf);
            Ok(buf.len())
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    pub(crate) fn estimates(n: usize) -> Vec<(Estimate, Option<Sample>)> {
        (0..n)
            .map(|i| {
                let t = i as f64 * 0.01;
                let e = Estimate {
                    t,
                    position: [t.sin(), t.cos() * 3.0, 1e-9 * t],
                    ..Estimate::default()
                };
                let s = Sample {
                    t,
                    true_pos: (i % 3 == 0).then_some([t, -t, 0.5]),
                    ..Sample::default()
                };
                (e, (i % 2 == 0).then_some(s))
            })
            .collect()
    }

    #[test]
    fn writing_behind_writes_what_writing_directly_writes() {
        for n in [0, 1, BLOCK - 1, BLOCK, BLOCK + 1, 9 * BLOCK + 5] {
            let rows = estimates(n);
            let mut direct = Vec::new();
            for (k, (e, s)) in rows.iter().enumerate() {
                write_row_with(&mut direct, e, k as u64 / 100, s.as_ref()).expect("write");
            }
            let shared = Shared(Arc::new(Mutex::new(Vec::new())), usize::MAX);
            let mut behind = WriteBehind::spawn(shared.clone()).expect("thread");
            for (k, (e, s)) in rows.iter().enumerate() {
                behind.push(e, k as u64 / 100, s.as_ref()).expect("push");
            }
            behind.finish().expect("finish");
            assert_eq!(*shared.0.lock().expect("lock"), direct, "{n} rows");
        }
    }

    /// Opened to let a [`Gated`] writer write.
    type Gate = Arc<(Mutex<bool>, std::sync::Condvar)>;

    /// A writer whose writes wait until its gate is opened, or with a time
    /// limit, until that has passed (then the gate opens by itself).
    #[derive(Clone)]
    struct Gated(Shared, Gate, Option<Duration>);

    fn gated(limit: Option<Duration>) -> (Gated, Shared, Gate) {
        let shared = Shared(Arc::new(Mutex::new(Vec::new())), usize::MAX);
        let gate: Gate = Arc::new((Mutex::new(false), std::sync::Condvar::new()));
        (Gated(shared.clone(), gate.clone(), limit), shared, gate)
    }

    fn open(gate: &Gate) {
        *gate.0.lock().expect("lock") = true;
        gate.1.notify_all();
    }

    impl Write for Gated {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            let (open, opened) = &*self.1;
            let mut open = open.lock().expect("lock");
            match self.2 {
                None => {
                    while !*open {
                        open = opened.wait(open).expect("lock");
                    }
                }
                Some(limit) => {
                    (open, _) = opened
                        .wait_timeout_while(open, limit, |o| !*o)
                        .expect("lock");
                    *open = true;
                }
            }
            drop(open);
            self.0.write(buf)
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn rows_the_writer_is_behind_on_are_printed_here_in_order() {
        let (writer, shared, gate) = gated(None);
        let mut behind = WriteBehind::spawn(writer).expect("thread");
        let rows = estimates(12 * BLOCK + 9);
        let mut direct = Vec::new();
        for (k, (e, s)) in rows.iter().enumerate() {
            if k == (BLOCKS - 1 + TEXTS) * BLOCK {
                // The blocks the writer had free are queued (the first stuck
                // at the gate), the next ones printed here, and both texts
                // are out: open the gate, or the next block waits forever.
                assert_eq!(behind.printed_here, TEXTS);
                open(&gate);
            }
            behind.push(e, 2, s.as_ref()).expect("push");
            write_row_with(&mut direct, e, 2, s.as_ref()).expect("write");
        }
        behind.finish().expect("finish");
        assert_eq!(*shared.0.lock().expect("lock"), direct);
    }

    #[test]
    fn a_bad_row_printed_here_stops_the_writing_as_on_the_writer() {
        // The writer is stuck on its first block for half a second, long
        // after the bad row's block is printed here; that push then waits
        // for the writing to end, and says why it stopped.
        let (writer, shared, _) = gated(Some(Duration::from_millis(500)));
        let mut behind = WriteBehind::spawn(writer).expect("thread");
        let mut rows = estimates(8 * BLOCK);
        let bad = (BLOCKS - 1) * BLOCK + 5;
        rows[bad].0.position[1] = f64::NAN;
        // Every row before the bad one is written, none after.
        let mut direct = Vec::new();
        for (e, s) in &rows[..bad] {
            write_row_with(&mut direct, e, 2, s.as_ref()).expect("write");
        }
        let mut failed = None;
        for (k, (e, s)) in rows.iter().enumerate() {
            if let Err(err) = behind.push(e, 2, s.as_ref()) {
                failed.get_or_insert((k, err.kind()));
            }
        }
        let first = Some((BLOCKS * BLOCK - 1, io::ErrorKind::InvalidData));
        assert_eq!(failed, first);
        assert!(behind.finish().is_err());
        assert_eq!(*shared.0.lock().expect("lock"), direct);
    }

    #[test]
    fn rows_queued_before_a_drop_are_written() {
        let shared = Shared(Arc::new(Mutex::new(Vec::new())), usize::MAX);
        let mut behind = WriteBehind::spawn(shared.clone()).expect("thread");
        let rows = estimates(BLOCK + 10);
        let mut direct = Vec::new();
        for (e, s) in &rows {
            behind.push(e, 1, s.as_ref()).expect("push");
            write_row_with(&mut direct, e, 1, s.as_ref()).expect("write");
        }
        drop(behind);
        assert_eq!(*shared.0.lock().expect("lock"), direct);
    }

    #[test]
    fn a_write_error_comes_back_to_the_caller() {
        let shared = Shared(Arc::new(Mutex::new(Vec::new())), 10_000);
        let mut behind = WriteBehind::spawn(shared).expect("thread");
        let mut failed = None;
        for (e, s) in estimates(50 * BLOCK) {
            if let Err(err) = behind.push(&e, 1, s.as_ref()) {
                failed = Some(err);
                break;
            }
        }
        let err = failed.expect("the writer stopped");
        assert_eq!(err.kind(), io::ErrorKind::BrokenPipe, "{err}");
    }
}
