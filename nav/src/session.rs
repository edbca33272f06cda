//! One navigation session: the navigator with its table, binding and
//! scratch, and the one per-sample loop body every caller shares (`run`,
//! `calibrate-ir`, `experiments` through [`crate::replay`], the tests and
//! the bench).
//!
//! The invariant it keeps: **a table is never evaluated with another
//! table's binding or scratch**. A table changes only through
//! [`Session::swap`] (or a new generation of a live source), which rebinds
//! first and, when the new table does not fit, keeps the old one running
//! and says why.
//!
//! ```
//! use flexnav_nav::navigator::Mode;
//! use flexnav_nav::robot::{Platform, Robot};
//! use flexnav_nav::session::Session;
//! use flexnav_nav::sim::{self, Noise, Spec};
//! use std::sync::Arc;
//!
//! let rules = concat!(env!("CARGO_MANIFEST_DIR"), "/../rulesets/flexnav.fuzz");
//! let table = flexnav_engine::load::load(std::path::Path::new(rules)).unwrap().table;
//! let spec = Spec::new("asphalt", true, Platform::Segway, 1, Noise::Realistic);
//! let samples = sim::samples(&spec).unwrap();
//! let robot = Robot::default_for(Platform::Segway);
//! let mut session = Session::new(robot, Mode::Flexnav, Some(Arc::new(table))).unwrap();
//! let mut last = None;
//! for s in &samples {
//!     last = Some(session.step(s));
//! }
//! assert!(last.unwrap().position[0].is_finite());
//! assert_eq!(session.navigator().stale_table_samples(), 0);
//! ```

use crate::error::BindError;
use crate::log::Sample;
use crate::navigator::{Estimate, Mode, Navigator};
use crate::robot::Robot;
use flexnav_engine::live::{Generation, LiveTable};
use flexnav_engine::{Scratch, Table};
use std::sync::Arc;

/// Where new tables come from while a session runs (hot reload). The
/// session asks for [`TableSource::generation`] every sample, so it must be
/// cheap (one atomic load for [`LiveTable`]).
pub trait TableSource: Send + Sync {
    /// The number of the newest table.
    fn generation(&self) -> u64;
    /// The newest table.
    fn latest(&self) -> Arc<Generation>;
}

impl TableSource for LiveTable {
    fn generation(&self) -> u64 {
        self.load().number
    }

    fn latest(&self) -> Arc<Generation> {
        self.load_full()
    }
}

/// What a session did with a new generation of its live source.
#[derive(Debug, Clone, PartialEq)]
pub enum SwapEvent {
    /// The new generation is bound and runs from this sample on.
    Swapped {
        /// Its number.
        generation: u64,
    },
    /// The navigator refused the new generation; the old one keeps running.
    Refused {
        /// The refused generation.
        generation: u64,
        /// The generation still running.
        keeping: u64,
        /// Why it does not fit.
        error: BindError,
    },
}

/// Told of every [`SwapEvent`], on the thread that steps the session.
pub type SwapReport = Box<dyn FnMut(&SwapEvent) + Send>;

/// A table the session evaluates: its own, or a live source's generation.
#[derive(Debug)]
enum Current {
    Own(Arc<Table>),
    Live(Arc<Generation>),
}

impl Current {
    fn table(&self) -> &Table {
        match self {
            Current::Own(t) => t,
            Current::Live(g) => &g.table,
        }
    }
}

/// The table in use, with the scratch made for it.
#[derive(Debug)]
struct Rules {
    current: Current,
    scratch: Scratch,
    generation: u64,
}

impl Rules {
    fn new(current: Current, generation: u64) -> Rules {
        let scratch = Scratch::new(current.table());
        Rules {
            current,
            scratch,
            generation,
        }
    }
}

/// The live source and what the session has seen of it.
struct Live {
    source: Arc<dyn TableSource>,
    seen: u64,
    report: SwapReport,
}

/// The navigator, the table it evaluates (with binding and scratch), and
/// optionally a live source of new tables.
pub struct Session {
    nav: Navigator,
    rules: Option<Rules>,
    live: Option<Live>,
}

impl std::fmt::Debug for Session {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Session")
            .field("generation", &self.generation())
            .field("live", &self.live.is_some())
            .finish_non_exhaustive()
    }
}

impl Session {
    /// A fresh navigator for `robot` in `mode`, bound to `table` (needed in
    /// `flexnav` mode, ignored in the others).
    pub fn new(robot: Robot, mode: Mode, table: Option<Arc<Table>>) -> Result<Session, BindError> {
        let table = table.filter(|_| mode == Mode::Flexnav);
        let nav = Navigator::new(robot, mode, table.as_deref().map(Table::signature))?;
        Ok(Session {
            nav,
            rules: table.map(|t| Rules::new(Current::Own(t), 1)),
            live: None,
        })
    }

    /// A `flexnav` session on a live source: it starts on the source's
    /// current generation and swaps to each new one at the next sample.
    /// `report` hears of every swap and every refusal.
    pub fn live(
        robot: Robot,
        source: Arc<dyn TableSource>,
        report: SwapReport,
    ) -> Result<Session, BindError> {
        let first = source.latest();
        let nav = Navigator::new(robot, Mode::Flexnav, Some(first.table.signature()))?;
        let generation = first.number;
        Ok(Session {
            nav,
            rules: Some(Rules::new(Current::Live(first), generation)),
            live: Some(Live {
                source,
                seen: generation,
                report,
            }),
        })
    }

    /// The per-sample loop body: picks up a new live generation, then steps
    /// the navigator with the current table. Allocation-free unless a new
    /// table arrives.
    pub fn step(&mut self, s: &Sample) -> Estimate {
        self.poll_live();
        let rules = self
            .rules
            .as_mut()
            .map(|r| (r.current.table(), &mut r.scratch));
        self.nav.step(s, rules)
    }

    /// Swaps in `table` from the next sample on, with a binding and a
    /// scratch of its own; the navigator's state carries on. A table that
    /// does not fit is refused and the current one keeps running.
    pub fn swap(&mut self, table: Arc<Table>) -> Result<(), BindError> {
        self.install(Current::Own(table), None)
    }

    fn install(&mut self, current: Current, number: Option<u64>) -> Result<(), BindError> {
        let Some(rules) = &mut self.rules else {
            return Err(BindError::NoRules {
                mode: self.nav.mode().name(),
            });
        };
        self.nav.rebind(current.table().signature())?;
        let generation = number.unwrap_or(rules.generation + 1);
        *rules = Rules::new(current, generation);
        Ok(())
    }

    /// One atomic load per sample; on a new generation, a swap or a refusal,
    /// reported either way.
    fn poll_live(&mut self) {
        let Some(live) = &mut self.live else { return };
        if live.source.generation() == live.seen {
            return;
        }
        let latest = live.source.latest();
        live.seen = latest.number;
        let generation = latest.number;
        let keeping = self.generation();
        let event = match self.install(Current::Live(latest), Some(generation)) {
            Ok(()) => SwapEvent::Swapped { generation },
            Err(error) => SwapEvent::Refused {
                generation,
                keeping,
                error,
            },
        };
        if let Some(live) = &mut self.live {
            (live.report)(&event);
        }
    }

    /// The navigator (calibration, bias, stale-table count).
    pub fn navigator(&self) -> &Navigator {
        &self.nav
    }

    /// The generation of the table running (1 for the first; 1 without a table).
    pub fn generation(&self) -> u64 {
        self.rules.as_ref().map_or(1, |r| r.generation)
    }

    /// The inputs the last [`Session::step`] fed to the table (signature
    /// order), or `None` if it evaluated none: the hook for tools that
    /// watch what the rules saw, see [`Navigator::table_inputs`].
    pub fn table_inputs(&self) -> Option<&[f64]> {
        self.nav.table_inputs()
    }

    /// The table running, if any.
    pub fn table(&self) -> Option<&Table> {
        self.rules.as_ref().map(|r| r.current.table())
    }
}
