//! `flexnav inspect BAG.mcap`: the topics a bag holds, to write its robot
//! file's `[ros]` section from.

use super::CliError;
use flexnav_nav::ros::inspect::{inspect, TopicStats};
use flexnav_nav::ros::BagError;
use std::path::Path;

pub fn run(path: &Path) -> Result<u8, CliError> {
    let name = path.display().to_string();
    let file = crate::cli::open_file(path)?;
    let found = inspect(std::io::BufReader::new(file)).map_err(|e| match e {
        BagError::Io(_) => CliError::Usage(format!("{name}: error: {e}")),
        _ => CliError::Invalid(format!("{name}: error: {e}")),
    })?;
    let total: u64 = found.topics.iter().map(|t| t.count).sum();
    outln!("{name}: {total} messages on {} topics", found.topics.len());
    let width = found
        .topics
        .iter()
        .map(|t| t.topic.len())
        .max()
        .unwrap_or(5)
        .max(5);
    let type_width = found
        .topics
        .iter()
        .map(|t| t.message_type.len())
        .max()
        .unwrap_or(4)
        .max(4);
    outln!(
        "{:width$}  {:type_width$}  {:>8}  {:>10}  {:>9}  {:>18}  {:>18}",
        "topic",
        "type",
        "count",
        "rate Hz",
        "span s",
        "first s",
        "last s"
    );
    for t in &found.topics {
        outln!("{}", row(t, width, type_width));
    }
    outln!("(times are header stamps where the type has one, * marks log times)");
    if let Some(why) = &found.truncated {
        eprintln!("{name}: warning: {why}");
    }
    Ok(0)
}

fn row(t: &TopicStats, width: usize, type_width: usize) -> String {
    let (span, mark) = match t.stamp_span_s {
        Some(s) => (s, ""),
        None => (t.log_span_s, "*"),
    };
    let rate = t.rate_hz().map_or("-".to_string(), |r| format!("{r:.3}"));
    let encoding = if t.encoding == "cdr" {
        String::new()
    } else {
        format!("  ({} encoding)", t.encoding)
    };
    let row = format!(
        "{:width$}  {:type_width$}  {:>8}  {:>10}  {:>9.3}  {:>17.6}{mark:1}  {:>17.6}{mark}{encoding}",
        t.topic,
        t.message_type,
        t.count,
        rate,
        span.1 - span.0,
        span.0,
        span.1
    );
    row.trim_end().to_string()
}
