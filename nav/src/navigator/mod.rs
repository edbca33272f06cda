//! The FLEXnav navigator: one call per sensor sample.
//!
//! Per sample: static calibration while the mission has not started, gyro
//! bias and Earth-rate compensation, the attitude stepped on SO(3) (Eq. 1-2
//! in exact form, or Eq. 3 in `flat2d`), the fuzzy inputs (Eq. 8-11, and
//! the gravity gap) evaluated by the compiled table, fusion as a rotation
//! toward the measured gravity (Eq. 12-17 on SO(3)), Rule 2 after several
//! still seconds, and the encoder distance projected with heading and
//! terrain pitch into a 3-D position. The table is passed in on
//! every call, so a caller may swap it between samples (hot reload) while
//! every bit of integrator state carries on.

mod bias;
mod binding;
mod fusion;
pub mod inputs;
pub mod mean_gravity;
mod still;
mod terrain;
mod types;

use bias::BiasFilter;
pub use bias::BiasModel;
pub use binding::{AccelInput, Binding};
pub use types::{Calibrated, Estimate, Mode};

use crate::attitude::{self, Orientation};
use crate::error::BindError;
use crate::log::Sample;
use crate::robot::{Platform, Robot};
use flexnav_engine::{Scratch, Table};
use mean_gravity::MeanGravity;
use still::{is_still, StillRun};

/// The navigator's state between samples.
#[derive(Debug, Clone)]
pub struct Navigator {
    robot: Robot,
    mode: Mode,
    binding: Option<Binding>,
    est: Estimate,
    /// The attitude itself; `est.attitude` is read off it after each sample.
    q: Orientation,
    /// The body direction whose horizontal direction tilt corrections keep.
    held: attitude::HeldDirection,
    bias: [f64; 3],
    /// What the bias estimate is worth, when the robot says how to learn it while driving.
    bias_filter: Option<BiasFilter>,
    calibration: Calibrated,
    calib_run: StillRun,
    rule2: StillRun,
    prev: Option<Previous>,
    /// Earth's rotation in nav, rad/s (a constant of the site).
    earth_nav: nalgebra::Vector3<f64>,
    velocity_filtered: f64,
    prev_velocity: f64,
    inputs: Vec<f64>,
    outputs: Vec<f64>,
    /// Whether this sample fed `inputs` to the table (see [`Navigator::table_inputs`]).
    fed: bool,
    /// β_IR as last chosen; `None` until an IR sensor first reads.
    ir_beta: Option<f64>,
    /// The ranges `est.ir` was computed from.
    ir_ranges: Option<(Option<f64>, Option<f64>)>,
    /// Time and value of the last encoder reading.
    last_odo: Option<(f64, f64)>,
    /// ‖f‖ when still, m/s²: an accelerometer's own gravity (its scale error
    /// included), measured at each calibration; the robot's `gravity_m_s2` until then.
    g_ref_m_s2: f64,
    /// ‖f‖ low-passed fast and slow (`F_NORM_FAST_S`, `F_NORM_SLOW_S`):
    /// stillness is a steady ‖f‖, i.e. the two agree.
    f_norm_lp: Option<(f64, f64)>,
    /// Samples the low-passes have seen.
    f_norm_count: f64,
    /// The rates' recent mean (`RATE_MEAN_S`) and the samples it has seen,
    /// while stillness needs it (see [`Navigator::rate_mean`]).
    rate_mean: Option<[f64; 3]>,
    rate_count: f64,
    /// The measured gravity's lean in nav, over seconds (`tilt_gap_mean`).
    mean_gravity: MeanGravity,
    /// How many times Rule 2 re-estimated the bias.
    pub bias_updates: usize,
    /// How many encoder readings were taken as a reset of the count (see
    /// `Limits::odo_speed_m_s`) rather than as motion.
    pub odometer_resets: usize,
    /// Samples whose table did not match the binding (see `binding.rs`).
    stale_table_samples: u64,
}

/// What the next sample needs of the last one (a whole `Sample` is a few
/// hundred bytes to copy every sample).
#[derive(Debug, Clone, Copy)]
struct Previous {
    t: f64,
    acc: [Option<f64>; 3],
}

impl From<&Sample> for Previous {
    fn from(s: &Sample) -> Previous {
        Previous { t: s.t, acc: s.acc }
    }
}

/// Time constant of the low-pass on encoder speed before Eq. 11 differentiates
/// it: quantized counts at 100 Hz would otherwise make `ae` pure noise.
const VELOCITY_FILTER_S: f64 = 0.1;

/// Time constants of the ‖f‖ low-passes that stillness compares: the fast
/// one averages sensor noise away (a single noisy sample must not end a
/// still stretch), the slow one is the level it should stay at.
const F_NORM_FAST_S: f64 = 0.1;
const F_NORM_SLOW_S: f64 = 1.0;

/// Time constant of the rates' mean that a gyro at rest with an unknown
/// bias stays near: long against the noise (a hundred samples or more,
/// whose mean is the bias to a few hundredths of a deg/s), short against
/// the calibration window, so that it has settled on the bias in the
/// window's first seconds. Motion moves the rates off it within a second.
const RATE_MEAN_S: f64 = 1.0;

impl Navigator {
    /// A navigator for `robot` in `mode`. `signature` is the ruleset's, needed
    /// (and checked) in `flexnav` mode only.
    pub fn new(
        robot: Robot,
        mode: Mode,
        signature: Option<&flexnav_engine::Signature>,
    ) -> Result<Navigator, BindError> {
        let binding = match (mode, signature) {
            (Mode::Flexnav, Some(sig)) => Some(Binding::new(sig)?),
            (Mode::Flexnav, None) => return Err(BindError::NoRuleset),
            _ => None,
        };
        let heading = robot.site.initial_heading_deg.unwrap_or(0.0).to_radians();
        let robot_g = robot.site.gravity_m_s2;
        let bias_filter = robot.bias.map(BiasFilter::new);
        let earth_nav = attitude::earth_rate_nav(
            robot.site.latitude_deg.to_radians(),
            robot.site.initial_heading_deg.is_some(),
        );
        Ok(Navigator {
            robot,
            mode,
            binding,
            est: Estimate {
                attitude: [0.0, 0.0, heading],
                ..Estimate::default()
            },
            q: attitude::orientation([0.0, 0.0, heading]),
            held: attitude::HeldDirection::default(),
            bias: [0.0; 3],
            bias_filter,
            calibration: Calibrated::Pending,
            calib_run: StillRun::default(),
            rule2: StillRun::default(),
            prev: None,
            earth_nav,
            velocity_filtered: 0.0,
            prev_velocity: 0.0,
            inputs: Vec::new(),
            outputs: Vec::new(),
            fed: false,
            last_odo: None,
            ir_beta: None,
            ir_ranges: None,
            g_ref_m_s2: robot_g,
            f_norm_lp: None,
            f_norm_count: 0.0,
            rate_mean: None,
            rate_count: 0.0,
            mean_gravity: MeanGravity::default(),
            bias_updates: 0,
            odometer_resets: 0,
            stale_table_samples: 0,
        })
    }

    /// Checks that a (new) ruleset fits this navigator and binds it, e.g.
    /// before a hot reload; on an error the old binding stays. A table is
    /// evaluated only with its own binding, so after a successful rebind the
    /// old table counts as stale: swap both at once, as
    /// [`crate::session::Session::swap`] does.
    pub fn rebind(&mut self, signature: &flexnav_engine::Signature) -> Result<(), BindError> {
        if self.mode == Mode::Flexnav {
            self.binding = Some(Binding::new(signature)?);
        }
        Ok(())
    }

    /// The inputs the last sample fed to the table, in its signature's
    /// order, or `None` when that sample evaluated no table (the first
    /// sample, another mode, a stale table). Tools that ask what the rules
    /// saw on a log (`flexnav lint --log`: which rules never fire) read it
    /// after each step instead of recomputing Eq. 8-11 themselves.
    pub fn table_inputs(&self) -> Option<&[f64]> {
        self.fed.then_some(&self.inputs[..])
    }

    /// The mode it navigates in.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The static calibration's outcome so far.
    pub fn calibration(&self) -> Calibrated {
        self.calibration
    }

    /// The attitude on SO(3) (body -> nav).
    pub fn orientation(&self) -> Orientation {
        self.q
    }

    /// The current gyro bias estimate, rad/s.
    pub fn bias(&self) -> [f64; 3] {
        self.bias
    }

    /// Whether an IMU-only ruleset is bound (its acceleration input is `af`).
    pub fn needs_encoders(&self) -> bool {
        matches!(
            self.binding.and_then(|b| b.accel),
            Some(AccelInput::Encoder(_))
        )
    }

    /// Processes one sample. `rules` (the table and its scratch) is used in
    /// flexnav mode, and only if it is the table the navigator was bound to:
    /// any other counts as no table (gyro-only gains, and one more
    /// [`Navigator::stale_table_samples`]), never as wrong slots.
    /// A sample that is not later than the last one (a repeated or
    /// backward stamp, which the log readers never pass on) changes
    /// nothing: the estimate is returned as it was.
    pub fn step(&mut self, s: &Sample, rules: Option<(&Table, &mut Scratch)>) -> Estimate {
        self.fed = false;
        let g = self.g_ref_m_s2;
        let acc = [
            s.acc[0].unwrap_or(0.0),
            s.acc[1].unwrap_or(0.0),
            s.acc[2].unwrap_or(g),
        ];
        let f_norm = s.acc[2].map(|_| inputs::norm(acc));
        let Some(prev) = self.prev else {
            self.start(s, acc);
            return self.est;
        };
        let dt = s.t - prev.t;
        if dt.is_nan() || dt <= 0.0 {
            // No time to integrate over, and a rate over it would be 0/0.
            return self.est;
        }
        let odo_step = self.odometer_step(s);
        let speed = self.encoder_speed(odo_step);
        let f_lp = self.f_norm_filtered(f_norm, dt);
        // Still means not rotating, and the bias is no rotation: once it is
        // estimated, a gyro whose turn-on bias is near the threshold (MEMS
        // biases differ by tenths of a deg/s from one power-up to the next)
        // is judged on what it measures.
        let rates = self.corrected_rates(s.gyro);
        let rate_mean = self.rate_mean(rates, dt);
        let still = is_still(&self.robot.calibration, rates, rate_mean, f_lp, speed);
        let w = if self.calibration == Calibrated::Pending {
            self.calibrate(s, acc, still);
            // The calibration may have just found the bias (and the tilt).
            self.corrected_rates(s.gyro)
        } else {
            rates
        };
        let before = self.est.attitude;
        let predicted = self.predict(s, w, dt);
        let f = self.measured_gravity(acc, s.acc[2].is_some());
        // Computed once: the gap, the nav yaw rate (up · ω) and the
        // correction all need it.
        let up = attitude::body_up(&predicted.unwrap_or(self.q));
        let gap_mean_rad = match (predicted, self.binding.and_then(|b| b.tilt_gap_mean)) {
            (Some(q), Some(_)) => Some(self.mean_gravity.update(&q, &f, dt)),
            _ => None,
        };
        let cues = fusion::Cues {
            w,
            acc,
            prev_acc: [prev.acc[0].unwrap_or(acc[0]), prev.acc[1].unwrap_or(acc[1])],
            f_norm,
            up,
            // Only a ruleset that reads it pays for the gap's atan2.
            gap_rad: predicted
                .filter(|_| self.binding.is_some_and(|b| b.tilt_gap.is_some()))
                .map(|_| attitude::gravity_gap(&up, &f)),
            gap_mean_rad,
            yaw_rate_gyro: up.dot(&nalgebra::Vector3::from(w)),
            yaw_rate_wheel: s.wheel_yaw_rate,
            dt,
        };
        let rules = self.bound(rules);
        let gains = self.gains(&cues, rules);
        self.learn_bias(&cues, gains.bias);
        if let Some(q) = predicted {
            self.fuse(q, &up, &f, gains.roll, gains.pitch, dt);
        }
        self.rule2(s, acc, still);
        self.update_ir(s);
        self.integrate_position(odo_step.map(|(step, _)| step), before);
        self.est.t = s.t;
        self.prev = Some(Previous::from(s));
        self.est
    }

    fn start(&mut self, s: &Sample, acc: [f64; 3]) {
        self.est.t = s.t;
        self.last_odo = s.odo_dist.map(|d| (s.t, d));
        if self.mode != Mode::Flat2d && self.mode != Mode::Wheel {
            self.level_on(acc, s.acc[2].is_some());
        }
        let gap = self.robot.limits.max_time_step_s;
        self.calib_run.update(s.t, true, s.gyro, acc, gap);
        self.prev = Some(Previous::from(s));
    }

    /// Turns the attitude (by the smallest rotation) so that its up
    /// direction is the specific force `f` of a still accelerometer.
    fn level_on(&mut self, f: [f64; 3], has_z: bool) {
        let f = self.measured_gravity(f, has_z);
        let c = attitude::tilt_correction(&attitude::body_up(&self.q), &f, 1.0, 1.0);
        self.q = attitude::correct(&self.q, &c);
        self.est.attitude = attitude::euler_of_orientation(&self.q);
    }

    /// The measured specific force as a body vector. A two-axis log (the
    /// paper's Segway) has no f_z: it is taken as the positive root that
    /// makes ‖f‖ = g, which is what Eq. 16-17 assume (|roll| below 90°); a
    /// jolt with f_x² + f_y² above g² leaves f horizontal.
    fn measured_gravity(&self, acc: [f64; 3], has_z: bool) -> nalgebra::Vector3<f64> {
        let z = if has_z {
            acc[2]
        } else {
            let g = self.g_ref_m_s2;
            (g * g - acc[0] * acc[0] - acc[1] * acc[1]).max(0.0).sqrt()
        };
        nalgebra::Vector3::new(acc[0], acc[1], z)
    }

    /// Both low-passes start as the running mean (gain 1/n) until their own
    /// gain takes over, so one noisy first sample cannot hold the slow one
    /// away from the fast one and make a still start look like motion.
    fn f_norm_filtered(&mut self, f_norm: Option<f64>, dt: f64) -> Option<(f64, f64)> {
        let f = f_norm?;
        self.f_norm_count += 1.0;
        let warm = 1.0 / self.f_norm_count;
        let (fast, slow) = self.f_norm_lp.get_or_insert((f, f));
        *fast += (dt / F_NORM_FAST_S).max(warm).min(1.0) * (f - *fast);
        *slow += (dt / F_NORM_SLOW_S).max(warm).min(1.0) * (f - *slow);
        Some((*fast, *slow))
    }

    /// The rates' recent mean, for judging stillness before the bias is
    /// known (`still::rates_still`); `None` once it is, and for a robot
    /// whose turn-on bias bound is no wider than its rest threshold (the
    /// raw rates are judged then). Starts as the running mean, as the ‖f‖
    /// low-passes do.
    fn rate_mean(&mut self, rates: [f64; 3], dt: f64) -> Option<[f64; 3]> {
        let c = &self.robot.calibration;
        c.turn_on_bias_deg_s
            .filter(|&bound| bound > c.still_rate_deg_s)?;
        if matches!(
            self.calibration,
            Calibrated::Done(_) | Calibrated::Late { .. }
        ) {
            return None;
        }
        self.rate_count += 1.0;
        let gain = (dt / RATE_MEAN_S).max(1.0 / self.rate_count).min(1.0);
        let mean = self.rate_mean.get_or_insert(rates);
        for (m, w) in mean.iter_mut().zip(rates) {
            *m += gain * (w - *m);
        }
        Some(*mean)
    }

    /// The encoder increment since its last reading and the time it took:
    /// an empty cell is no reading, and the distance it covered arrives
    /// with the next one. An increment faster than any ground robot moves
    /// is a reset of the count, not motion: none this sample, and the count
    /// goes on from the new reading (the robot does not jump by the old
    /// total).
    fn odometer_step(&mut self, s: &Sample) -> Option<(f64, f64)> {
        let d = s.odo_dist?;
        let last = self.last_odo.replace((s.t, d));
        let (t0, d0) = last?;
        let (step, dt) = (d - d0, s.t - t0);
        if step.abs() > self.robot.limits.odo_speed_m_s * dt {
            self.odometer_resets += 1;
            return None;
        }
        Some((step, dt))
    }

    fn encoder_speed(&mut self, odo_step: Option<(f64, f64)>) -> Option<f64> {
        let (step, dt) = odo_step?;
        let v = step / dt;
        let a = (dt / VELOCITY_FILTER_S).min(1.0);
        self.prev_velocity = self.velocity_filtered;
        self.velocity_filtered += a * (v - self.velocity_filtered);
        Some(v)
    }

    /// Section 2.3: average the gyros while still before the mission. A
    /// still start that ends before the window is full is still taken if it
    /// lasted Rule 2's window: mid-mission, Rule 2 trusts that long a
    /// stretch for the bias, and the start's is no worse.
    fn calibrate(&mut self, s: &Sample, acc: [f64; 3], still: bool) {
        let window = self.robot.calibration.still_window_s;
        let gap = self.robot.limits.max_time_step_s;
        let run = self.calib_run;
        if !self.calib_run.update(s.t, still, s.gyro, acc, gap) {
            let over = run.length();
            self.calibration = if over > 0.0 && over >= self.robot.calibration.rule2_window_s {
                self.settle_on(run);
                Calibrated::Done(over)
            } else {
                Calibrated::SkippedMoving
            };
            return;
        }
        let elapsed = self.calib_run.duration(s.t);
        if elapsed >= window {
            self.settle_on(self.calib_run);
            self.calibration = Calibrated::Done(elapsed);
        }
    }

    /// Takes the bias (and, outside the flat modes, the tilt) from a still
    /// stretch: the static calibration, and Rule 2's reset.
    fn settle_on(&mut self, run: StillRun) {
        let f = run.mean_acc();
        let has_z = self.prev.is_some_and(|p| p.acc[2].is_some());
        if has_z {
            self.g_ref_m_s2 = inputs::norm(f);
        }
        if !matches!(self.mode, Mode::Flat2d | Mode::Wheel) {
            self.level_on(f, has_z);
        }
        let earth = self.earth_rate_body();
        let mean = match self.robot.platform {
            Platform::Segway => run.swaying_bias(),
            Platform::Rigid => run.mean_gyro(),
        };
        self.bias = [mean[0] - earth[0], mean[1] - earth[1], mean[2] - earth[2]];
        if let Some(f) = &mut self.bias_filter {
            f.calibrated();
        }
    }

    /// Earth's rotation in the body frame at the current attitude, rad/s.
    fn earth_rate_body(&self) -> [f64; 3] {
        attitude::earth_rate_in_body(&self.q, &self.earth_nav)
    }

    /// Moves the gyro bias toward what the wheels say, by the Kalman gain of
    /// the robot's `[bias]` model and the rules' trust: the yaw-rate
    /// difference is a bias about nav up, i.e. along the body's up
    /// direction. Not before the static calibration has had its chance.
    fn learn_bias(&mut self, cues: &fusion::Cues, trust: f64) {
        let Some(filter) = &mut self.bias_filter else {
            return;
        };
        // No wheels, or the calibration still to come: the variance grows
        // by the drift, and nothing is measured (a gain taken here would
        // shrink it for an update never applied).
        let wheel = cues
            .yaw_rate_wheel
            .filter(|_| self.calibration != Calibrated::Pending);
        let gain = filter.gain(if wheel.is_some() { trust } else { 0.0 }, cues.dt);
        let Some(wheel) = wheel.filter(|_| gain > 0.0) else {
            return;
        };
        let step = cues.up * (gain * (cues.yaw_rate_gyro - wheel));
        for (b, d) in self.bias.iter_mut().zip(step.iter()) {
            *b += d;
        }
    }

    fn corrected_rates(&self, raw: [f64; 3]) -> [f64; 3] {
        let earth = self.earth_rate_body();
        [
            raw[0] - self.bias[0] - earth[0],
            raw[1] - self.bias[1] - earth[1],
            raw[2] - self.bias[2] - earth[2],
        ]
    }

    /// Rule 2: after several still seconds, re-estimate the bias and reset
    /// the tilt toward the accelerometers.
    fn rule2(&mut self, s: &Sample, acc: [f64; 3], still: bool) {
        if self.calibration == Calibrated::Pending {
            return;
        }
        let gap = self.robot.limits.max_time_step_s;
        let still = self.rule2.update(s.t, still, s.gyro, acc, gap);
        let uses_rule2 = matches!(self.mode, Mode::Flexnav | Mode::Complementary);
        let skipped_needs_bias =
            self.calibration == Calibrated::SkippedMoving && self.mode != Mode::Wheel;
        if still
            && (uses_rule2 || skipped_needs_bias)
            && self.rule2.duration(s.t) >= self.robot.calibration.rule2_window_s
        {
            self.settle_on(self.rule2);
            if self.calibration == Calibrated::SkippedMoving {
                self.calibration = Calibrated::Late {
                    at_s: s.t,
                    over_s: self.rule2.duration(s.t),
                };
            }
            self.bias_updates += 1;
            self.rule2 = StillRun::default();
        }
    }
}
