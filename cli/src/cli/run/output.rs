//! Where `flexnav run` writes the trajectory: the output file or stdout,
//! directly (live use) or through the writer thread (a file replay).

use super::{cores, reads_ahead, Args, Rows};
use crate::cli::write_error as write_err;
use crate::cli::CliError;
use flexnav_nav::io_thread::spawn_pair;
use flexnav_nav::log::{LogReader, Sample};
use flexnav_nav::navigator::Estimate;
use flexnav_nav::read_ahead::ReadAhead;
use flexnav_nav::trajectory::{header, write_row_with};
use flexnav_nav::write_behind::WriteBehind;
use std::io::{BufWriter, Read, Write};
use std::path::Path;

/// Where the trajectory rows go: nowhere, straight to the output (live
/// use: each row flushed as soon as it exists), or through a writer thread
/// ([`WriteBehind`]) when the log is a file replayed as fast as it goes.
pub(in crate::cli) enum Trajectory {
    Nowhere,
    Direct {
        out: Box<dyn Write + Send>,
        flush_each: bool,
        /// The output's name in an error: its path, or `<stdout>`.
        shown: String,
    },
    Behind(WriteBehind, String),
}

/// How an error names the output `args` writes to.
fn shown(args: &Args) -> String {
    match args.output.as_deref() {
        Some(p) if p.as_os_str() != "-" => p.display().to_string(),
        _ => "<stdout>".to_string(),
    }
}

impl Trajectory {
    pub(in crate::cli) fn open(args: &Args) -> Result<Trajectory, CliError> {
        // A file replay writes megabytes through the writer thread: a big
        // buffer. Live use keeps the default, so rows do not wait long.
        let buffer = if reads_ahead(args) {
            REPLAY_BUFFER
        } else {
            LIVE_BUFFER
        };
        let Some(out) = open_with_header(args, buffer)? else {
            return Ok(Trajectory::Nowhere);
        };
        if reads_ahead(args) {
            let behind = WriteBehind::spawn(out).map_err(no_thread("trajectory writer"))?;
            return Ok(Trajectory::Behind(behind, shown(args)));
        }
        // A robot's stream may pause for any length of time after a row,
        // so live use flushes each (100 small writes a second at 100 Hz).
        let flush_each = args.watch || args.realtime;
        Ok(Trajectory::Direct {
            out,
            flush_each,
            shown: shown(args),
        })
    }

    /// [`Trajectory::open`] for a CSV log read ahead ([`reads_ahead`]). On
    /// two cores the log is read and the trajectory written on one thread
    /// (`flexnav_nav::io_thread`), so the navigator has the other core to
    /// itself; with more, each has a thread of its own (the navigator is
    /// then the slowest of the three). Without a trajectory the reader runs
    /// alone.
    pub(in crate::cli) fn open_reading<R: Read + Send + 'static>(
        args: &Args,
        reader: LogReader<R>,
    ) -> Result<(Trajectory, ReadAhead<R>), CliError> {
        let read_ahead =
            |reader| ReadAhead::spawn(reader, args.strict).map_err(no_thread("log reader"));
        let Some(out) = open_with_header(args, REPLAY_BUFFER)? else {
            return Ok((Trajectory::Nowhere, read_ahead(reader)?));
        };
        if cores() > 2 {
            let behind = WriteBehind::spawn(out).map_err(no_thread("trajectory writer"))?;
            return Ok((Trajectory::Behind(behind, shown(args)), read_ahead(reader)?));
        }
        let (ahead, behind) =
            spawn_pair(reader, args.strict, out).map_err(no_thread("replay i/o"))?;
        Ok((Trajectory::Behind(behind, shown(args)), ahead))
    }
}

/// The trajectory output with its header written, if there is one.
fn open_with_header(args: &Args, buffer: usize) -> Result<Option<Box<dyn Write + Send>>, CliError> {
    let Some(mut out) = open_output(args.output.as_deref(), buffer)? else {
        return Ok(None);
    };
    writeln!(out, "{}", header(args.header_units, args.with_truth))
        .map_err(|e| write_err(&shown(args), e))?;
    Ok(Some(out))
}

fn no_thread(which: &'static str) -> impl Fn(std::io::Error) -> CliError {
    move |e| CliError::Usage(format!("error: cannot start the {which} thread: {e}"))
}

impl Trajectory {
    fn write(
        &mut self,
        e: &Estimate,
        generation: u64,
        truth: Option<&Sample>,
    ) -> std::io::Result<()> {
        match self {
            Trajectory::Nowhere => Ok(()),
            Trajectory::Direct {
                out, flush_each, ..
            } => {
                write_row_with(out, e, generation, truth)?;
                if *flush_each {
                    out.flush()?;
                }
                Ok(())
            }
            Trajectory::Behind(behind, _) => behind.push(e, generation, truth),
        }
    }
}

impl Rows for Trajectory {
    fn row(
        &mut self,
        e: &Estimate,
        generation: u64,
        truth: Option<&Sample>,
    ) -> Result<(), CliError> {
        self.write(e, generation, truth)
            .map_err(|error| write_err(self.name(), error))
    }

    fn finish(self) -> Result<(), CliError> {
        let shown = self.name().to_string();
        match self {
            Trajectory::Nowhere => Ok(()),
            Trajectory::Direct { mut out, .. } => out.flush(),
            Trajectory::Behind(behind, _) => behind.finish(),
        }
        .map_err(|e| write_err(&shown, e))
    }
}

impl Trajectory {
    /// The output's name in an error.
    fn name(&self) -> &str {
        match self {
            Trajectory::Nowhere => "<trajectory>",
            Trajectory::Direct { shown, .. } | Trajectory::Behind(_, shown) => shown,
        }
    }
}

fn open_output(
    path: Option<&Path>,
    buffer: usize,
) -> Result<Option<Box<dyn Write + Send>>, CliError> {
    Ok(match path {
        None => None,
        Some(p) if p.as_os_str() == "-" => Some(Box::new(BufWriter::with_capacity(
            buffer,
            std::io::stdout(),
        ))),
        Some(p) => Some(Box::new(BufWriter::with_capacity(
            buffer,
            std::fs::File::create(p).map_err(|e| {
                CliError::Usage(format!("{}: error: cannot write: {e}", p.display()))
            })?,
        ))),
    })
}

/// The trajectory's write buffer in a file replay: with std's default
/// (8 KiB) the 10-minute simulated drive took 1 502 write calls, with this
/// 48.
const REPLAY_BUFFER: usize = 256 * 1024;

/// The write buffer otherwise (std's default): a row from a live stream
/// waits in it for at most about 40 more (0.4 s at 100 Hz) unless
/// `--realtime` or `--watch` flush each one.
const LIVE_BUFFER: usize = 8 * 1024;
