//! The time-order rule a sensor stream is held to (README.md, "Sensor
//! log"), written once for the CSV log's `t` and a bag's IMU stamps: the
//! two are the same stream of samples, so a stamp in the future must cost
//! one sample in either, not the rest of the log.
//!
//! A sample at most `max_time_step_s` after the last accepted one follows
//! it. The first sample, and one that jumps more than a step ahead, cannot
//! be judged by the past (there is none, or the past says only "a jump"):
//! the next sample decides. A jump stands only if the next one follows it
//! within (0, `max_time_step_s`], as rows at the sensor's rate follow a
//! real dropout; otherwise it is the outlier (a corrupt stamp), and the
//! next sample is judged against the last accepted one instead. The first
//! sample is the outlier when the next is more than a step away from it,
//! ahead (a first stamp of 0 before a clock was set to Unix time) or
//! behind; within a step it stands, and a next sample at or before it is
//! the one that does not increase (a repeated stamp costs the repeat). A
//! jump with no sample after it is refused (nothing confirms it); a lone
//! first sample stands (nothing contradicts it). Holding one sample ahead is all
//! this costs; its price is that a second sample which is itself the
//! outlier (0, 1e6, 0.02, ...) takes the first with it, two rows where a
//! second look ahead would lose one.

use std::fmt;

/// Where a sample's stamp stands against the last accepted one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Step {
    /// At or before the last accepted stamp (that stamp): refused, and the
    /// stream's reader words why in its own terms.
    Back(f64),
    /// Within (0, `max_time_step_s`] after it: accepted.
    Within,
    /// The first sample, or a jump past a step: the next sample decides
    /// ([`Timeline::verdict`]).
    Judge,
}

/// Why a sample sent to judgement is the outlier; the numbers only, so a
/// verdict allocates nothing until a refusal is worded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Fault {
    /// The first sample, and the next does not follow it within a step.
    First { t: f64, next_t: f64, max_step: f64 },
    /// A jump past a step that the next sample (if any) does not confirm.
    Jump {
        t: f64,
        last: f64,
        next_t: Option<f64>,
        max_step: f64,
    },
}

/// How a stream names its samples in a refusal.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Words {
    /// A sample: `row`, `message`.
    pub item: &'static str,
    /// Its time: `time`, `stamp`.
    pub time: &'static str,
}

impl Fault {
    /// The refusal, in the stream's `words`, with `next_at` saying where
    /// the next sample is (`line 42`, `message 118`).
    pub(crate) fn message(&self, words: Words, next_at: &dyn fmt::Display) -> String {
        let Words { item, time } = words;
        let next = |next_t: f64| format!("the next {item} ({next_at}, {time} {next_t})");
        match *self {
            Fault::First {
                t,
                next_t,
                max_step,
            } => {
                let how = if next_t > t {
                    format!("is {} s ahead of it, more than max_time_step_s = {max_step}: a first {time} from another clock", next_t - t)
                } else {
                    format!("is more than max_time_step_s = {max_step} behind it")
                };
                format!(
                    "{time} {t} of the first {item} is an outlier: {} {how}",
                    next(next_t)
                )
            }
            Fault::Jump {
                t,
                last,
                next_t,
                max_step,
            } => {
                let jump = format!("{time} {t} is {} s after the last accepted {item} ({last}), more than max_time_step_s = {max_step}", t - last);
                match next_t {
                    Some(n) => format!(
                        "{jump}, and {} does not follow it within a step: an outlier",
                        next(n)
                    ),
                    None => format!("{jump}, and no {item} follows to confirm it"),
                }
            }
        }
    }
}

/// The last accepted stamp of a stream and the step it is held to.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Timeline {
    max_step: f64,
    last: Option<f64>,
}

impl Timeline {
    /// A stream with nothing accepted yet, held to steps of `max_step_s`.
    pub(crate) fn new(max_step_s: f64) -> Timeline {
        Timeline {
            max_step: max_step_s,
            last: None,
        }
    }

    /// Records `t` as accepted.
    pub(crate) fn accept(&mut self, t: f64) {
        self.last = Some(t);
    }

    /// Where `t` stands against the last accepted stamp.
    pub(crate) fn step(&self, t: f64) -> Step {
        match self.last {
            Some(last) if t <= last => Step::Back(last),
            Some(last) if t - last <= self.max_step => Step::Within,
            _ => Step::Judge,
        }
    }

    /// The verdict on `t`, which [`Timeline::step`] sent to judgement,
    /// given the next sample's stamp (`None`: the stream ended).
    pub(crate) fn verdict(&self, t: f64, next_t: Option<f64>) -> Result<(), Fault> {
        let max_step = self.max_step;
        let follows = |n: f64| n > t && n - t <= max_step;
        match (self.last, next_t) {
            (_, Some(n)) if follows(n) => Ok(()),
            (None, Some(next_t)) if (next_t - t).abs() > max_step => Err(Fault::First {
                t,
                next_t,
                max_step,
            }),
            (None, _) => Ok(()),
            (Some(last), next_t) => Err(Fault::Jump {
                t,
                last,
                next_t,
                max_step,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CSV: Words = Words {
        item: "row",
        time: "time",
    };

    #[test]
    fn a_first_stamp_far_behind_its_successor_is_the_outlier() {
        let line = Timeline::new(1.0);
        assert_eq!(line.step(0.0), Step::Judge);
        let fault = line.verdict(0.0, Some(1.4e9)).expect_err("an outlier");
        let text = fault.message(CSV, &"line 3");
        assert!(
            text.contains("first row is an outlier") && text.contains("ahead of it"),
            "{text}"
        );
        assert!(line.verdict(1e6, Some(0.01)).is_err());
        assert_eq!(line.verdict(0.0, Some(0.01)), Ok(()));
        assert_eq!(
            line.verdict(0.0, Some(0.0)),
            Ok(()),
            "the repeat is refused"
        );
        assert_eq!(line.verdict(0.0, None), Ok(()));
    }

    #[test]
    fn a_jump_stands_only_when_the_next_stamp_follows_it() {
        let mut line = Timeline::new(1.0);
        line.accept(10.0);
        assert_eq!(line.step(10.5), Step::Within);
        assert_eq!(line.step(10.0), Step::Back(10.0));
        assert_eq!(line.step(15.0), Step::Judge);
        assert_eq!(line.verdict(15.0, Some(15.01)), Ok(()));
        let back = line.verdict(1010.0, Some(10.02)).expect_err("an outlier");
        assert!(back.message(CSV, &"line 9").contains("an outlier"));
        let end = line.verdict(15.0, None).expect_err("unconfirmed");
        assert!(end.message(CSV, &"").contains("no row follows"));
    }
}
