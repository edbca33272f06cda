//! What can be wrong with a bag: a message refused (the counterpart of a
//! bad CSV row, named by topic, message number and log time instead of line
//! and column) or the bag itself.

use std::fmt;

/// A message the reader refused; the run goes on without it.
#[derive(Debug, Clone, PartialEq)]
pub struct Rejection {
    /// Its topic.
    pub topic: String,
    /// 1-based number of the message on its topic, in the bag's order.
    pub index: u64,
    /// Its MCAP log time, ns.
    pub log_time_ns: u64,
    /// The message field to blame, when one is (`angular_velocity.x`).
    pub field: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for Rejection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} message {} (log time {:.6} s)",
            self.topic,
            self.index,
            self.log_time_ns as f64 * 1e-9
        )?;
        match &self.field {
            Some(field) => write!(f, ": field `{field}`: {}", self.message),
            None => write!(f, ": {}", self.message),
        }
    }
}

/// Why a bag cannot be replayed (or, under `strict`, a refused message).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BagError {
    /// The file cannot be opened or read.
    #[error("cannot read: {0}")]
    Io(String),
    /// The file is no MCAP file at all: empty, or its first bytes are not
    /// MCAP's magic (the mcap reader took an empty file for a bag cut
    /// short before its first message, and `inspect` listed nothing, exit 0).
    #[error("not an MCAP bag: {0}")]
    NotMcap(String),
    /// Not a readable MCAP file (bad magic, a CRC mismatch, a bad record).
    #[error("not a readable MCAP bag ({message}) after {messages} messages")]
    Format {
        /// The MCAP reader's account.
        message: String,
        /// Messages read before it.
        messages: u64,
    },
    /// The file ends in the middle of a record (`strict` only; otherwise a warning).
    #[error("{0}")]
    Truncated(String),
    /// A topic the robot file names is not in the bag.
    #[error("[ros] {key} = \"{topic}\": no such topic in the bag (it has {available})")]
    MissingTopic {
        /// The `[ros]` key.
        key: &'static str,
        /// The topic.
        topic: String,
        /// The bag's topics with their types.
        available: String,
    },
    /// A topic carries another message type than its part needs.
    #[error("[ros] {key} = \"{topic}\": the topic carries `{found}`, expected `{expected}`")]
    WrongType {
        /// The `[ros]` key.
        key: &'static str,
        /// The topic.
        topic: String,
        /// Its schema name.
        found: String,
        /// The type its part needs.
        expected: &'static str,
    },
    /// A topic is not CDR-encoded.
    #[error("topic \"{topic}\" is `{found}`-encoded; only ROS 2's `cdr` is read")]
    WrongEncoding {
        /// The topic.
        topic: String,
        /// Its message encoding.
        found: String,
    },
    /// A refused message, under `strict`.
    #[error("{0}")]
    Message(Rejection),
}
