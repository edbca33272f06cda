//! `flexnav inspect`'s facts about a bag: per topic its type, encoding,
//! message count, time span and rate, read in one streaming pass (a bag
//! written without a summary, or cut short, has them too).

use super::error::BagError;
use super::msgs::{self, Header};
use std::collections::BTreeMap;
use std::io::Read;

/// One topic of a bag.
#[derive(Debug, Clone, PartialEq)]
pub struct TopicStats {
    /// Topic name.
    pub topic: String,
    /// Schema name (message type).
    pub message_type: String,
    /// Message encoding.
    pub encoding: String,
    /// Messages.
    pub count: u64,
    /// First and last log time, s.
    pub log_span_s: (f64, f64),
    /// First and last header stamp, s, for the types read here (Imu,
    /// Odometry, NavSatFix), which lead with a std_msgs/Header.
    pub stamp_span_s: Option<(f64, f64)>,
}

impl TopicStats {
    /// Mean rate over the span (header stamps where known), Hz.
    pub fn rate_hz(&self) -> Option<f64> {
        let (a, b) = self.stamp_span_s.unwrap_or(self.log_span_s);
        (self.count > 1 && b > a).then(|| (self.count - 1) as f64 / (b - a))
    }
}

/// What `inspect` found.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Inspection {
    /// Topics in name order.
    pub topics: Vec<TopicStats>,
    /// Set when the bag ends in the middle of a record.
    pub truncated: Option<String>,
}

/// Reads the whole bag once; input that is no MCAP file (empty, or
/// without MCAP's magic) is an error, not a bag of no topics.
pub fn inspect<R: Read>(mut input: R) -> Result<Inspection, BagError> {
    let head = super::bag::read_head(&mut input)?;
    super::bag::check_magic(&head)?;
    let input = std::io::Cursor::new(head).chain(input);
    let mut topics: BTreeMap<u16, TopicStats> = BTreeMap::new();
    let mut truncated = None;
    for (read, m) in super::bag::message_reader(input, None).enumerate() {
        let m = match m {
            Ok(m) => m,
            Err(mcap::McapError::UnexpectedEof | mcap::McapError::UnexpectedEoc) => {
                truncated = Some(format!(
                    "the bag ends in the middle of a record after {read} messages: truncated"
                ));
                break;
            }
            Err(e) => {
                return Err(BagError::Format {
                    message: e.to_string(),
                    messages: read as u64,
                })
            }
        };
        let t = m.log_time as f64 * 1e-9;
        let entry = topics.entry(m.channel.id).or_insert_with(|| TopicStats {
            topic: m.channel.topic.clone(),
            message_type: m
                .channel
                .schema
                .as_ref()
                .map_or_else(|| "(no schema)".into(), |s| s.name.clone()),
            encoding: m.channel.message_encoding.clone(),
            count: 0,
            log_span_s: (t, t),
            stamp_span_s: None,
        });
        entry.count += 1;
        entry.log_span_s = (entry.log_span_s.0.min(t), entry.log_span_s.1.max(t));
        if let Some(s) = stamp(entry, &m.data) {
            let (a, b) = entry.stamp_span_s.unwrap_or((s, s));
            entry.stamp_span_s = Some((a.min(s), b.max(s)));
        }
    }
    let mut topics: Vec<TopicStats> = topics.into_values().collect();
    topics.sort_by(|a, b| a.topic.cmp(&b.topic));
    Ok(Inspection { topics, truncated })
}

/// The header stamp of a message of a type that starts with one.
fn stamp(t: &TopicStats, data: &[u8]) -> Option<f64> {
    let known = [msgs::IMU, msgs::ODOMETRY, msgs::NAV_SAT_FIX];
    if t.encoding != "cdr" || !known.contains(&t.message_type.as_str()) {
        return None;
    }
    // Every one of them leads with a Header, and serde stops after it.
    msgs::decode::<Header>(data).ok().map(|h| h.stamp.seconds())
}
