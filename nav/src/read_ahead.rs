//! Reading a log on another thread while the navigator runs.
//!
//! Splitting and parsing the CSV costs about as much as navigating it, so a
//! replay of a file on two cores runs the [`LogReader`] on a second thread
//! and hands samples over in blocks of [`BLOCK`]. The blocks go round
//! between the two threads and are reused, so nothing is allocated per
//! sample, and at most [`BLOCKS`] of them exist: the reader never runs more
//! than that far ahead, and the log is still never held whole.
//!
//! The samples, their order, the rejected rows and `--strict`'s stop are
//! exactly the [`LogReader`]'s: the reader thread calls the same
//! `next_sample`, and [`ReadAhead::finish`] returns the reader with its
//! counts once the consumer is done. A live stream should not use this: a
//! block is handed over only when it is full, so a sample would wait for
//! the next [`BLOCK`] - 1 behind it. The thread is the reader's own
//! ([`ReadAhead::spawn`]) or shared with the trajectory writer
//! ([`crate::io_thread::spawn_pair`]).

use crate::io_thread::{pass_on_panic, start, Job, ReadEnds, Thread};
use crate::log::{LogError, LogReader, Sample};
use std::io::Read;
use std::sync::mpsc::{Receiver, SyncSender};

/// Samples per hand-over: large enough that the channel costs nothing per
/// sample, small enough that the blocks stay in cache (a sample is under
/// 250 bytes).
pub const BLOCK: usize = 256;

/// Blocks in circulation: one being filled, one being navigated, and one
/// spare each way so neither thread waits on a hand-over.
pub const BLOCKS: usize = 4;

/// One sample as the reader returned it, with the line it came from and
/// the rows the reader had rejected by then.
pub(crate) type Item = (Result<Sample, LogError>, usize, usize);

/// A block of samples in circulation. The navigator reads each sample
/// where it lies ([`ReadAhead::next_in_place`]) and writes nothing into
/// the block: a placeholder moved in would make the reader's core fetch
/// the line back from the navigator's before it fills it again, and each
/// move of a sample out of it was a 240-byte copy. The reader's thread
/// drops the samples when it refills the block.
pub(crate) type Block = Vec<Item>;

/// Where samples come from in a replay: a [`LogReader`] in this thread, or
/// a [`ReadAhead`] reading it in another.
pub trait SampleSource {
    /// The next sample, as [`LogReader::next_sample`].
    fn next_sample(&mut self, strict: bool) -> Option<Result<Sample, LogError>>;
    /// The line of the sample returned last, as [`LogReader::line`].
    fn line(&self) -> usize;
}

impl<R: Read> SampleSource for LogReader<R> {
    fn next_sample(&mut self, strict: bool) -> Option<Result<Sample, LogError>> {
        LogReader::next_sample(self, strict)
    }

    fn line(&self) -> usize {
        LogReader::line(self)
    }
}

/// A [`LogReader`] running ahead on another thread (module docs).
pub struct ReadAhead<R: Read> {
    jobs: SyncSender<Job>,
    full: Receiver<Block>,
    back: Receiver<LogReader<R>>,
    block: Block,
    /// The next sample of `block` to hand out.
    next: usize,
    line: usize,
    /// Rows the reader had rejected by the sample returned last.
    rejected: usize,
    /// Whether the log has ended (every sample read was taken).
    ended: bool,
    thread: Thread,
}

impl<R: Read> std::fmt::Debug for ReadAhead<R> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ReadAhead")
            .field("line", &self.line)
            .field("buffered", &(self.block.len() - self.next))
            .finish()
    }
}

impl<R: Read + Send + 'static> ReadAhead<R> {
    /// Starts reading `reader` on a new thread of its own; `strict` as for
    /// [`LogReader::next_sample`] (the reader stops after the first error).
    /// [`crate::io_thread::spawn_pair`] reads on the trajectory writer's.
    pub fn spawn(reader: LogReader<R>, strict: bool) -> std::io::Result<Self> {
        let s = start::<R, std::io::Sink>(Some((reader, strict)), None, "log reader")?;
        Ok(Self::from_parts(
            s.jobs,
            s.read.expect("asked for"),
            s.thread,
        ))
    }
}

impl<R: Read> ReadAhead<R> {
    /// The handle on a thread reading for it.
    pub(crate) fn from_parts(jobs: SyncSender<Job>, ends: ReadEnds<R>, thread: Thread) -> Self {
        ReadAhead {
            jobs,
            full: ends.full,
            back: ends.back,
            block: Block::new(),
            next: 0,
            line: 1,
            rejected: 0,
            ended: false,
            thread,
        }
    }

    /// Stops reading (if it has not ended) and returns the reader, with
    /// its rejected rows and counts as far as the samples taken from here:
    /// rows it rejected while reading ahead of a navigator that stopped
    /// early (on an error) are forgotten, as a reader in the navigator's
    /// thread would never have read them.
    pub fn finish(self) -> LogReader<R> {
        let _ = self.jobs.send(Job::EndRead);
        let mut reader = match self.back.recv() {
            Ok(reader) => reader,
            Err(_) => {
                pass_on_panic(&self.thread);
                panic!("the log reader thread ended without its reader")
            }
        };
        if !self.ended {
            reader.forget_rejections_after(self.rejected);
        }
        reader
    }
}

impl<R: Read> ReadAhead<R> {
    /// The next sample, as [`SampleSource::next_sample`] returns it, where
    /// it lies in its block: valid until the next call, and not copied.
    pub fn next_in_place(&mut self) -> Option<&Result<Sample, LogError>> {
        // Blocks are handed over with at least one sample; a loop all the
        // same, so an empty one could not end the log early.
        while self.next == self.block.len() {
            let used = std::mem::take(&mut self.block);
            self.next = 0;
            // Before the first block there is none to give back; after the
            // log has ended, a block given back is dropped there.
            if used.capacity() > 0 {
                let _ = self.jobs.send(Job::Fill(used));
            }
            // Closed when the log has ended (or the thread panicked, which
            // `finish` passes on).
            let Ok(block) = self.full.recv() else {
                self.ended = true;
                return None;
            };
            self.block = block;
        }
        let (item, line, rejected) = &self.block[self.next];
        self.next += 1;
        self.line = *line;
        self.rejected = *rejected;
        Some(item)
    }
}

impl<R: Read> SampleSource for ReadAhead<R> {
    fn next_sample(&mut self, _strict: bool) -> Option<Result<Sample, LogError>> {
        self.next_in_place().cloned()
    }

    fn line(&self) -> usize {
        self.line
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) fn log(rows: usize, bad_every: usize) -> String {
        let mut text = String::from("t,gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z\n");
        for i in 0..rows {
            let t = i as f64 * 0.01;
            if bad_every > 0 && i % bad_every == 3 {
                text.push_str(&format!("{t},x,0,0,0,0,9.8\n"));
            } else {
                text.push_str(&format!("{t},0.001,0,{},0,0,9.8\n", i as f64 * 1e-4));
            }
        }
        text
    }

    /// Each sample (an error rendered) with its line, until the source
    /// ends or, under `strict`, stops at an error.
    pub(crate) type Drained = Vec<(Result<Sample, String>, usize)>;

    pub(crate) fn drain(source: &mut impl SampleSource, strict: bool) -> Drained {
        let mut items = Vec::new();
        while let Some(item) = source.next_sample(strict) {
            let stop = strict && item.is_err();
            items.push((item.map_err(|e| e.render("error")), source.line()));
            if stop {
                break;
            }
        }
        items
    }

    pub(crate) fn direct(text: &str, strict: bool) -> (Drained, usize) {
        let mut reader = LogReader::new(text.as_bytes()).expect("header");
        (drain(&mut reader, strict), reader.rejected)
    }

    fn ahead(text: &str, strict: bool) -> (Drained, usize) {
        let reader = LogReader::new(std::io::Cursor::new(text.to_string())).expect("header");
        let mut ahead = ReadAhead::spawn(reader, strict).expect("thread");
        (drain(&mut ahead, strict), ahead.finish().rejected)
    }

    #[test]
    fn a_navigator_that_stops_early_is_told_only_the_rejections_before_it() {
        // A bad row every 7: the reader is blocks ahead (it fills every
        // block there is before it hands itself back), yet the rejections
        // are those a reader in the navigator's thread would have met.
        let text = log(6 * BLOCK, 7);
        for taken in [0, 1, 5, 60, BLOCK, 2 * BLOCK + 3] {
            let mut direct = LogReader::new(text.as_bytes()).expect("header");
            let reader = LogReader::new(std::io::Cursor::new(text.clone())).expect("header");
            let mut ahead = ReadAhead::spawn(reader, false).expect("thread");
            for _ in 0..taken {
                assert!(direct.next_sample(false).is_some());
                assert!(ahead.next_sample(false).is_some());
            }
            let back = ahead.finish();
            assert!(back.line() > direct.line(), "{taken}: it read ahead");
            let lines = |r: &[LogError]| r.iter().map(|e| e.line).collect::<Vec<_>>();
            assert_eq!(back.rejected, direct.rejected, "{taken}");
            assert_eq!(
                lines(&back.rejections),
                lines(&direct.rejections),
                "{taken}"
            );
            // Past the listed ones the count stays, without the columns.
            let more = direct.rejected.saturating_sub(crate::log::LISTED);
            let expected = (more > 0).then(|| format!("... and {more} more rejected rows"));
            assert_eq!(back.unlisted_summary(), expected, "{taken}");
        }
        // Taken to the end, nothing is forgotten.
        let reader = LogReader::new(std::io::Cursor::new(text.clone())).expect("header");
        let mut ahead = ReadAhead::spawn(reader, false).expect("thread");
        drain(&mut ahead, false);
        let back = ahead.finish();
        let mut direct = LogReader::new(text.as_bytes()).expect("header");
        drain(&mut direct, false);
        assert_eq!(
            (back.rejected, back.unlisted_summary()),
            (direct.rejected, direct.unlisted_summary())
        );
    }

    #[test]
    fn reading_ahead_gives_the_readers_samples_lines_and_rejections() {
        // Across block edges, with bad rows skipped and with a strict stop.
        for rows in [0, 1, BLOCK - 1, BLOCK, BLOCK + 1, 5 * BLOCK + 17] {
            for bad_every in [0, 7, 300] {
                let text = log(rows, bad_every);
                for strict in [false, true] {
                    assert_eq!(
                        direct(&text, strict),
                        ahead(&text, strict),
                        "{rows} rows, bad every {bad_every}, strict {strict}"
                    );
                }
            }
        }
    }

    #[test]
    fn after_the_end_of_the_log_it_stays_ended() {
        for rows in [0, 3, BLOCK] {
            let reader = LogReader::new(std::io::Cursor::new(log(rows, 0))).expect("header");
            let mut ahead = ReadAhead::spawn(reader, false).expect("thread");
            let mut taken = 0;
            while ahead.next_in_place().is_some() {
                taken += 1;
            }
            assert_eq!(taken, rows);
            // As a reader in this thread: asked again, still nothing, and
            // nothing is left buffered.
            assert!(ahead.next_in_place().is_none());
            assert!(ahead.next_sample(false).is_none());
            assert!(format!("{ahead:?}").contains("buffered: 0"), "{ahead:?}");
            assert_eq!(ahead.finish().line(), rows + 1);
        }
    }

    #[test]
    fn a_consumer_that_stops_early_gets_the_reader_back() {
        let text = log(20 * BLOCK, 0);
        let reader = LogReader::new(std::io::Cursor::new(text)).expect("header");
        let mut ahead = ReadAhead::spawn(reader, false).expect("thread");
        for _ in 0..10 {
            assert!(matches!(ahead.next_sample(false), Some(Ok(_))));
        }
        let reader = ahead.finish();
        // It read ahead, but no further than the blocks in circulation.
        assert!(reader.line() > 10 && reader.line() <= 1 + (BLOCKS + 2) * BLOCK);
    }
}
