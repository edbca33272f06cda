//! The bag reader: a ROS 2 MCAP bag as the same [`Sample`]s the CSV reader
//! yields, streamed message by message (memory holds the current record or
//! chunk and at most `max_lag_s` of IMU samples, never the bag).
//!
//! One sample per IMU message, at its header stamp (not its receive time).
//! An IMU sample is held until the odometry and fix streams have been read
//! past its stamp (or lag it by more than `max_lag_s`, or the bag ends), so
//! the encoder distance can be interpolated at the stamp (`odometer.rs`)
//! and a fix attached to the first IMU sample at or after it (a fix that
//! another follows within one IMU period gives way to it). Per topic,
//! a stamp that does not increase is refused, as is a value that is not
//! finite or past its plausibility limit ([`Limits`]); the IMU stamps are
//! the samples' `t` and are held to the CSV log's whole rule (`timeline.rs`:
//! a stamp that jumps past `max_time_step_s` stands only if the next IMU
//! message follows it, so one stamp in the future costs its own message).
//! A refused message is reported with its topic, number and log time and
//! never reaches the estimate.

use super::config::RosConfig;
use super::error::{BagError, Rejection};
use super::geo::LocalPlane;
use super::msgs::{self, Imu, NavSatFix, Odometry};
use super::odometer::Odometer;
use crate::limits::Limits;
use crate::log::Sample;
use crate::timeline::{Step, Timeline, Words};
use std::collections::{HashMap, VecDeque};
use std::io::{BufReader, Read, Seek, SeekFrom};
use std::path::Path;
use std::sync::Arc;

/// The rejections listed one by one; the rest are counted by topic.
const LISTED: usize = 20;

/// The part a topic plays.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    Imu = 0,
    Odometry = 1,
    Fix = 2,
}

impl Role {
    fn key(self) -> &'static str {
        ["imu_topic", "odometry_topic", "fix_topic"][self as usize]
    }

    fn message_type(self) -> &'static str {
        [msgs::IMU, msgs::ODOMETRY, msgs::NAV_SAT_FIX][self as usize]
    }
}

/// What has been read of one topic.
#[derive(Debug, Clone, Copy, Default)]
struct Stream {
    /// Messages so far (the next one's number is this plus one).
    count: u64,
    /// The last accepted stamp, s.
    last_t: Option<f64>,
}

/// A fix waiting for its IMU sample.
#[derive(Debug, Clone, Copy)]
struct Fix {
    t: f64,
    lat_deg: f64,
    lon_deg: f64,
    index: u64,
    log_time_ns: u64,
}

/// What a refused message is blamed on: the field (if one) and why.
type Refusal = (Option<String>, String);

/// An IMU sample whose stamp is the first or jumps past `max_time_step_s`,
/// held until the next IMU message decides it (`timeline.rs`).
#[derive(Debug, Clone, Copy)]
struct HeldImu {
    sample: Sample,
    index: u64,
    log_time_ns: u64,
}

/// How a refusal of the IMU stamps' order names a message (`timeline.rs`).
const MESSAGE_WORDS: Words = Words {
    item: "message",
    time: "stamp",
};

/// A streaming reader of ROS 2 bags (see the module docs).
pub struct BagReader<R: Read> {
    messages: mcap::io::MessageReader<R>,
    config: RosConfig,
    limits: Limits,
    /// Every channel seen: its topic and type, and its part (if any).
    channels: HashMap<u16, (String, String, Option<Role>)>,
    streams: [Stream; 3],
    /// The IMU stamps' order, the CSV log's rule for `t`.
    imu_time: Timeline,
    /// An IMU sample waiting for the next one to confirm its stamp.
    held_imu: Option<HeldImu>,
    queue: VecDeque<Sample>,
    newest_imu_t: Option<f64>,
    odometer: Odometer,
    fixes: VecDeque<Fix>,
    plane: Option<LocalPlane>,
    last_emitted_t: Option<f64>,
    messages_read: u64,
    last_log_time_ns: u64,
    ended: bool,
    finished: bool,
    /// Messages refused so far.
    pub rejected: usize,
    /// The first few refusals, for the report.
    pub rejections: Vec<Rejection>,
    unlisted: Vec<(String, usize)>,
    /// Set when the bag ends in the middle of a record (a recorder that
    /// was killed): what was read before is replayed, this says what was lost.
    pub truncated: Option<String>,
}

impl<R: Read> std::fmt::Debug for BagReader<R> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BagReader")
            .field("imu_topic", &self.config.imu_topic)
            .field("messages_read", &self.messages_read)
            .field("rejected", &self.rejected)
            .finish_non_exhaustive()
    }
}

/// Opens a bag file: its summary (when it has one) is checked for the
/// configured topics and their types before any message is read.
pub fn open(
    path: &Path,
    config: RosConfig,
    limits: Limits,
) -> Result<BagReader<BufReader<std::fs::File>>, BagError> {
    let io = |e: std::io::Error| BagError::Io(e.to_string());
    let mut file = std::fs::File::open(path).map_err(io)?;
    let size = file.metadata().map_err(io)?.len();
    check_magic(&read_head(&mut file)?)?;
    file.seek(SeekFrom::Start(0)).map_err(io)?;
    if let Some(summary) = read_summary_sized(&mut file, Some(size)) {
        check_topics(&config, &summary)?;
    }
    file.seek(SeekFrom::Start(0)).map_err(io)?;
    Ok(BagReader::sized(
        BufReader::new(file),
        Some(size),
        config,
        limits,
    ))
}

/// The eight bytes every MCAP file starts with.
const MAGIC: &[u8] = b"\x89MCAP0\r\n";

/// The first bytes of `input`, as many as MCAP's magic has (fewer when
/// the input is shorter).
pub(crate) fn read_head<R: Read>(input: &mut R) -> Result<Vec<u8>, BagError> {
    let mut head = Vec::with_capacity(MAGIC.len());
    input
        .take(MAGIC.len() as u64)
        .read_to_end(&mut head)
        .map_err(|e| BagError::Io(e.to_string()))?;
    Ok(head)
}

/// Refuses an input whose first bytes (`head`, from [`read_head`]) are
/// not MCAP's magic, saying whether it is empty, cut inside the magic or
/// something else.
pub(crate) fn check_magic(head: &[u8]) -> Result<(), BagError> {
    let why = if head == MAGIC {
        return Ok(());
    } else if head.is_empty() {
        "the file is empty (0 bytes)".to_string()
    } else if MAGIC.starts_with(head) {
        format!(
            "the file ends after {} bytes, inside MCAP's {}-byte magic",
            head.len(),
            MAGIC.len()
        )
    } else {
        "its first bytes are not MCAP's magic (\\x89MCAP0\\r\\n): bad magic".to_string()
    };
    Err(BagError::NotMcap(why))
}

/// The longest record a reader of a bag of `size` bytes takes (a corrupt
/// length is then an error, not an allocation of exabytes that aborts the
/// process): the file, eight times over for a record inside a compressed
/// chunk (sensor messages compress less than that), and at least 64 MiB;
/// 256 MiB when the size is not known (a stream).
fn record_limit(size: Option<u64>) -> usize {
    const AT_LEAST: usize = 64 << 20;
    const UNSIZED: usize = 256 << 20;
    size.map_or(UNSIZED, |n| {
        usize::try_from(n.saturating_mul(8))
            .unwrap_or(usize::MAX)
            .max(AT_LEAST)
    })
}

/// A message reader over `input` whose records are held to
/// [`record_limit`].
pub(crate) fn message_reader<R: Read>(input: R, size: Option<u64>) -> mcap::io::MessageReader<R> {
    let options =
        mcap::sans_io::LinearReaderOptions::default().with_record_length_limit(record_limit(size));
    mcap::io::MessageReader::new_with_options(input, options)
}

/// The summary section, if the bag has a readable one (a truncated bag
/// has none; its topics are then checked as they appear).
pub fn read_summary<F: Read + Seek>(file: &mut F) -> Option<mcap::Summary> {
    let size = file.seek(SeekFrom::End(0)).ok();
    file.seek(SeekFrom::Start(0)).ok()?;
    read_summary_sized(file, size)
}

/// [`read_summary`] of a file of `size` bytes: no summary record is
/// longer than the file (a corrupt footer is then no summary, not an
/// allocation that aborts).
fn read_summary_sized<F: Read + Seek>(file: &mut F, size: Option<u64>) -> Option<mcap::Summary> {
    use mcap::sans_io::{SummaryReadEvent, SummaryReader, SummaryReaderOptions};
    let mut reader = SummaryReader::new_with_options(SummaryReaderOptions {
        file_size: size,
        record_length_limit: size.and_then(|n| usize::try_from(n).ok()),
    });
    while let Some(event) = reader.next_event() {
        match event.ok()? {
            SummaryReadEvent::ReadRequest(need) => {
                let n = file.read(reader.insert(need)).ok()?;
                reader.notify_read(n);
            }
            SummaryReadEvent::SeekRequest(to) => {
                let pos = file.seek(to).ok()?;
                reader.notify_seeked(pos);
            }
        }
    }
    reader.finish()
}

fn check_topics(config: &RosConfig, summary: &mcap::Summary) -> Result<(), BagError> {
    let channels: Vec<&Arc<mcap::Channel>> = summary.channels.values().collect();
    for (role, topic) in roles(config) {
        let found = channels.iter().find(|c| c.topic == topic);
        match found {
            None => {
                let available = channels
                    .iter()
                    .map(|c| (c.topic.clone(), schema_name(c)))
                    .collect::<Vec<_>>();
                return Err(missing(role, topic, &available));
            }
            Some(c) => check_channel(role, c)?,
        }
    }
    Ok(())
}

fn roles(config: &RosConfig) -> Vec<(Role, &str)> {
    let mut roles = vec![(Role::Imu, config.imu_topic.as_str())];
    if let Some(t) = &config.odometry_topic {
        roles.push((Role::Odometry, t));
    }
    if let Some(t) = &config.fix_topic {
        roles.push((Role::Fix, t));
    }
    roles
}

fn schema_name(c: &mcap::Channel) -> String {
    c.schema
        .as_ref()
        .map_or_else(|| "no schema".to_string(), |s| s.name.clone())
}

fn missing(role: Role, topic: &str, available: &[(String, String)]) -> BagError {
    let mut listed: Vec<String> = available
        .iter()
        .map(|(t, ty)| format!("{t} ({ty})"))
        .collect();
    listed.sort();
    BagError::MissingTopic {
        key: role.key(),
        topic: topic.to_string(),
        available: if listed.is_empty() {
            "no topics".into()
        } else {
            listed.join(", ")
        },
    }
}

fn check_channel(role: Role, c: &mcap::Channel) -> Result<(), BagError> {
    let found = schema_name(c);
    if found != role.message_type() {
        return Err(BagError::WrongType {
            key: role.key(),
            topic: c.topic.clone(),
            found,
            expected: role.message_type(),
        });
    }
    if c.message_encoding != "cdr" {
        return Err(BagError::WrongEncoding {
            topic: c.topic.clone(),
            found: c.message_encoding.clone(),
        });
    }
    Ok(())
}

impl<R: Read> BagReader<R> {
    /// A reader over any byte stream (no summary check: topics are checked
    /// as their channels appear, and a configured topic that never does is
    /// an error at the end).
    pub fn new(input: R, config: RosConfig, limits: Limits) -> BagReader<R> {
        BagReader::sized(input, None, config, limits)
    }

    /// [`BagReader::new`] over `size` bytes, when known: no record is read
    /// longer than [`record_limit`] of it.
    fn sized(input: R, size: Option<u64>, config: RosConfig, limits: Limits) -> BagReader<R> {
        BagReader {
            messages: message_reader(input, size),
            odometer: Odometer::new(config.odometry_gap_s),
            config,
            limits,
            channels: HashMap::new(),
            streams: [Stream::default(); 3],
            imu_time: Timeline::new(limits.max_time_step_s),
            held_imu: None,
            queue: VecDeque::new(),
            newest_imu_t: None,
            fixes: VecDeque::new(),
            plane: None,
            last_emitted_t: None,
            messages_read: 0,
            last_log_time_ns: 0,
            ended: false,
            finished: false,
            rejected: 0,
            rejections: Vec::new(),
            unlisted: Vec::new(),
            truncated: None,
        }
    }

    /// Whether the samples carry encoder distances (an odometry topic is configured).
    pub fn has_encoders(&self) -> bool {
        self.config.odometry_topic.is_some()
    }

    /// Messages read from the bag so far, on every topic.
    pub fn messages_read(&self) -> u64 {
        self.messages_read
    }

    /// Messages rejected on the IMU topic (each would have been a sample),
    /// listed or not.
    pub fn rejected_imu(&self) -> usize {
        let imu = &self.config.imu_topic;
        let listed = self.rejections.iter().filter(|r| &r.topic == imu).count();
        let unlisted = self.unlisted.iter().filter(|(t, _)| t == imu);
        listed + unlisted.map(|(_, n)| n).sum::<usize>()
    }

    /// The line closing a report of the listed rejections, when there were
    /// more: `... and N more rejected messages (by topic: /imu/data 3, ...)`.
    pub fn unlisted_summary(&self) -> Option<String> {
        let more = self.rejected - self.rejections.len();
        crate::log::more_rejected(more, &self.unlisted, "messages", "topic")
    }

    /// The next IMU sample; refused messages are counted and skipped, or
    /// returned as errors when `strict`. `None` at the end of the bag.
    pub fn next_sample(&mut self, strict: bool) -> Option<Result<Sample, BagError>> {
        loop {
            if let Some(s) = self.ready() {
                return Some(Ok(s));
            }
            if self.ended {
                return self.end_check().map(Err);
            }
            if let Err(e) = self.read_one(strict) {
                self.ended = true;
                self.finished = true;
                return Some(Err(e));
            }
        }
    }

    /// Once, at the end: a configured topic that never appeared.
    fn end_check(&mut self) -> Option<BagError> {
        if std::mem::replace(&mut self.finished, true) {
            return None;
        }
        let config = self.config.clone();
        let role = roles(&config)
            .into_iter()
            .find(|(role, _)| self.streams[*role as usize].count == 0)?;
        let available: Vec<(String, String)> = self
            .channels
            .values()
            .map(|(t, ty, _)| (t.clone(), ty.clone()))
            .collect();
        Some(missing(role.0, role.1, &available))
    }

    fn read_one(&mut self, strict: bool) -> Result<(), BagError> {
        match self.messages.next() {
            None => {
                self.ended = true;
                self.judge_held(None, strict)?;
            }
            Some(Err(mcap::McapError::UnexpectedEof | mcap::McapError::UnexpectedEoc)) => {
                self.ended = true;
                let message = format!(
                    "the bag ends in the middle of a record after {} messages (last log time {:.6} s): truncated; what follows is lost",
                    self.messages_read,
                    self.last_log_time_ns as f64 * 1e-9
                );
                if strict {
                    return Err(BagError::Truncated(message));
                }
                self.truncated = Some(message);
                self.judge_held(None, strict)?;
            }
            Some(Err(e)) => {
                return Err(BagError::Format {
                    message: e.to_string(),
                    messages: self.messages_read,
                })
            }
            Some(Ok(m)) => {
                self.messages_read += 1;
                self.last_log_time_ns = m.log_time;
                self.dispatch(&m, strict)?;
            }
        }
        Ok(())
    }

    fn role_of(&mut self, channel: &mcap::Channel) -> Result<Option<Role>, BagError> {
        if let Some((_, _, role)) = self.channels.get(&channel.id) {
            return Ok(*role);
        }
        let role = roles(&self.config)
            .into_iter()
            .find(|(_, topic)| *topic == channel.topic)
            .map(|(role, _)| role);
        if let Some(role) = role {
            check_channel(role, channel)?;
        }
        let entry = (channel.topic.clone(), schema_name(channel), role);
        self.channels.insert(channel.id, entry);
        Ok(role)
    }

    fn dispatch(&mut self, m: &mcap::Message, strict: bool) -> Result<(), BagError> {
        let Some(role) = self.role_of(&m.channel)? else {
            return Ok(());
        };
        let stream = &mut self.streams[role as usize];
        stream.count += 1;
        let index = stream.count;
        let result = match role {
            Role::Imu => match self.imu(&m.data) {
                Ok(s) => {
                    self.judge_held(Some((s.t, index)), strict)?;
                    self.order_imu(s, index, m.log_time)
                }
                Err(e) => Err(e),
            },
            Role::Odometry => self.odometry(&m.data),
            Role::Fix => self.fix(&m.data, index, m.log_time),
        };
        let Err((field, message)) = result else {
            return Ok(());
        };
        let r = Rejection {
            topic: m.channel.topic.clone(),
            index,
            log_time_ns: m.log_time,
            field,
            message,
        };
        self.refuse(r, strict)
    }

    /// A refusal: the error under `strict`, else counted and skipped.
    fn refuse(&mut self, r: Rejection, strict: bool) -> Result<(), BagError> {
        if strict {
            return Err(BagError::Message(r));
        }
        self.reject(r);
        Ok(())
    }

    /// The held IMU sample's verdict, now that the next IMU message's
    /// stamp and number are known (`None`: the bag ended).
    fn judge_held(&mut self, next: Option<(f64, u64)>, strict: bool) -> Result<(), BagError> {
        let Some(held) = self.held_imu.take() else {
            return Ok(());
        };
        let Err(fault) = self.imu_time.verdict(held.sample.t, next.map(|(t, _)| t)) else {
            self.accept_imu(held.sample);
            return Ok(());
        };
        let at = format_args!("message {}", next.map_or(0, |(_, n)| n));
        let r = Rejection {
            topic: self.config.imu_topic.clone(),
            index: held.index,
            log_time_ns: held.log_time_ns,
            field: Some("header.stamp".into()),
            message: fault.message(MESSAGE_WORDS, &at),
        };
        self.refuse(r, strict)
    }

    /// An IMU sample that decoded and is plausible, held to the time
    /// order: accepted, refused, or held for the next one to decide.
    fn order_imu(&mut self, s: Sample, index: u64, log_time_ns: u64) -> Result<(), Refusal> {
        match self.imu_time.step(s.t) {
            Step::Back(last) => Err(not_after(s.t, last)),
            Step::Within => {
                self.accept_imu(s);
                Ok(())
            }
            Step::Judge => {
                self.held_imu = Some(HeldImu {
                    sample: s,
                    index,
                    log_time_ns,
                });
                Ok(())
            }
        }
    }

    fn accept_imu(&mut self, s: Sample) {
        self.imu_time.accept(s.t);
        self.streams[Role::Imu as usize].last_t = Some(s.t);
        self.newest_imu_t = Some(s.t);
        self.queue.push_back(s);
    }

    fn reject(&mut self, r: Rejection) {
        self.rejected += 1;
        if self.rejections.len() < LISTED {
            self.rejections.push(r);
            return;
        }
        match self.unlisted.iter_mut().find(|(t, _)| *t == r.topic) {
            Some((_, n)) => *n += 1,
            None => self.unlisted.push((r.topic, 1)),
        }
    }

    /// A stamp within the time limit and after the topic's last accepted one.
    fn check_stamp(&self, role: Role, t: f64) -> Result<(), Refusal> {
        self.check_time_limit(t)?;
        match self.streams[role as usize].last_t {
            Some(last) if t <= last => Err(not_after(t, last)),
            _ => Ok(()),
        }
    }

    fn check_time_limit(&self, t: f64) -> Result<(), Refusal> {
        if t.abs() <= self.limits.time_s {
            return Ok(());
        }
        Err((
            Some("header.stamp".to_string()),
            format!(
                "{t} s is past the plausible limit ±{} ([limits] time_s)",
                self.limits.time_s
            ),
        ))
    }

    /// An IMU message as a sample, if it decodes and its numbers are
    /// plausible; its stamp's order is `order_imu`'s.
    fn imu(&self, data: &[u8]) -> Result<Sample, Refusal> {
        let msg: Imu = msgs::decode(data).map_err(|e| (None, e))?;
        let t = msg.header.stamp.seconds();
        self.check_time_limit(t)?;
        let gyro = msg.angular_velocity.array();
        let acc = msg.linear_acceleration.array();
        check_vector(
            "angular_velocity",
            gyro,
            self.limits.gyro_rad_s,
            "gyro_rad_s",
        )?;
        check_vector("linear_acceleration", acc, self.limits.acc_m_s2, "acc_m_s2")?;
        let mount = self.config.imu_mounting;
        Ok(Sample {
            t,
            gyro: mount.to_body(gyro),
            acc: mount.to_body(acc).map(Some),
            ..Sample::default()
        })
    }

    fn odometry(&mut self, data: &[u8]) -> Result<(), Refusal> {
        let msg: Odometry = msgs::decode(data).map_err(|e| (None, e))?;
        let t = msg.header.stamp.seconds();
        self.check_stamp(Role::Odometry, t)?;
        let twist = msg.twist.twist;
        let (speed, yaw_rate) = (twist.linear.x, twist.angular.z);
        let l = &self.limits;
        check_value("twist.twist.linear.x", speed, f64::MAX, "")?;
        check_value(
            "twist.twist.angular.z",
            yaw_rate,
            l.wheel_yaw_rate_rad_s,
            "wheel_yaw_rate_rad_s",
        )?;
        let step = self.odometer.step_to(t, speed);
        // Across a gap the step is no jump between neighbours: checking it
        // would refuse every message after one long dropout.
        if step.abs() > l.odo_step_m && !self.odometer.after_gap(t) {
            return Err((
                Some("twist.twist.linear.x".into()),
                format!("{speed} m/s integrates to {step} m since the last reading, more than odo_step_m = {} m", l.odo_step_m),
            ));
        }
        self.streams[Role::Odometry as usize].last_t = Some(t);
        self.odometer.push(t, speed, yaw_rate);
        Ok(())
    }

    fn fix(&mut self, data: &[u8], index: u64, log_time_ns: u64) -> Result<(), Refusal> {
        let msg: NavSatFix = msgs::decode(data).map_err(|e| (None, e))?;
        let t = msg.header.stamp.seconds();
        self.check_stamp(Role::Fix, t)?;
        // The stream has been read to here whatever the fix's quality.
        self.streams[Role::Fix as usize].last_t = Some(t);
        if msg.status.status < 0 {
            return Err((
                Some("status.status".into()),
                format!("{}: no fix", msg.status.status),
            ));
        }
        check_value("latitude", msg.latitude, 90.0, "")?;
        check_value("longitude", msg.longitude, 180.0, "")?;
        self.fixes.push_back(Fix {
            t,
            lat_deg: msg.latitude,
            lon_deg: msg.longitude,
            index,
            log_time_ns,
        });
        Ok(())
    }

    /// The front IMU sample, once the slower streams have been read past
    /// it (or lag it by more than `max_lag_s`, or the bag ended).
    fn ready(&mut self) -> Option<Sample> {
        let t = self.queue.front()?.t;
        let behind = |role: Role| self.streams[role as usize].last_t.is_none_or(|s| s < t);
        let waits_for = |role: Role, configured: bool| configured && behind(role);
        let in_lag = self
            .newest_imu_t
            .is_some_and(|n| n - t <= self.config.max_lag_s);
        let waiting = waits_for(Role::Odometry, self.config.odometry_topic.is_some())
            || waits_for(Role::Fix, self.config.fix_topic.is_some());
        if !self.ended && in_lag && waiting {
            return None;
        }
        let mut s = self.queue.pop_front()?;
        if let Some(o) = self.odometer.at(s.t) {
            s.odo_dist = Some(o.dist_m);
            s.wheel_yaw_rate = Some(o.yaw_rate_rad_s);
        }
        self.odometer.prune(s.t);
        s.true_pos = self.truth_at(s.t);
        self.last_emitted_t = Some(s.t);
        Some(s)
    }

    /// The newest fix at or before `t` not yet used, in metres east and
    /// north of the first fix used (z unknown: GNSS height is too poor to
    /// score). A fix at or before the previous sample arrived after its
    /// sample was replayed (it lagged more than `max_lag_s`): it is
    /// reported, not used; so is one long before the first IMU sample.
    fn truth_at(&mut self, t: f64) -> Option<[f64; 3]> {
        let mut chosen = None;
        while let Some(f) = self.fixes.front().copied() {
            if f.t > t {
                break;
            }
            self.fixes.pop_front();
            let why = match self.last_emitted_t {
                Some(prev) if f.t <= prev => format!(
                    "stamp {:.9} s arrived after the IMU samples around it were replayed (it lags more than max_lag_s = {} s): too late to score",
                    f.t, self.config.max_lag_s
                ),
                None if t - f.t > self.config.max_lag_s => format!(
                    "stamp {:.9} s is more than max_lag_s = {} s before the first IMU sample ({t:.9} s)",
                    f.t, self.config.max_lag_s
                ),
                _ => {
                    chosen = Some(f);
                    continue;
                }
            };
            self.reject(Rejection {
                topic: self.config.fix_topic.clone().unwrap_or_default(),
                index: f.index,
                log_time_ns: f.log_time_ns,
                field: Some("header.stamp".into()),
                message: why,
            });
        }
        let f = chosen?;
        let plane = *self
            .plane
            .get_or_insert_with(|| LocalPlane::at(f.lat_deg, f.lon_deg));
        let [east, north] = plane.east_north(f.lat_deg, f.lon_deg);
        Some([east, north, f64::NAN])
    }
}

/// A stamp at or before its topic's last accepted one.
fn not_after(t: f64, last: f64) -> Refusal {
    let field = Some("header.stamp".to_string());
    if t == last {
        return (
            field,
            format!("stamp {t:.9} s repeats the last accepted one on this topic"),
        );
    }
    (
        field,
        format!("stamp {t:.9} s is before the last accepted one on this topic ({last:.9} s): out of order"),
    )
}

fn check_value(field: &str, v: f64, max_abs: f64, key: &str) -> Result<(), Refusal> {
    if !v.is_finite() {
        return Err((Some(field.into()), format!("{v} is not finite")));
    }
    if v.abs() > max_abs {
        let limit = if key.is_empty() {
            String::new()
        } else {
            format!(" ([limits] {key})")
        };
        return Err((
            Some(field.into()),
            format!("{v} is past the plausible limit ±{max_abs}{limit}"),
        ));
    }
    Ok(())
}

fn check_vector(field: &str, v: [f64; 3], max_abs: f64, key: &str) -> Result<(), Refusal> {
    for (axis, value) in ["x", "y", "z"].iter().zip(v) {
        check_value(&format!("{field}.{axis}"), value, max_abs, key)?;
    }
    Ok(())
}
