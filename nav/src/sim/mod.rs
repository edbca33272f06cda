//! The simulator: seeded sensor logs with ground truth for the paper's
//! experiments, in the sensor-log schema (README.md, "Sensor log").
//!
//! Truth is generated sample by sample: the plan gives along-path distance,
//! heading and terrain pitch; the platform adds its balancing pitch; body
//! rates are the rotation vector of the attitude change over each sample,
//! over the sample interval (a gyro reports the mean rate over its sample),
//! plus Earth's rotation; the
//! specific force is R^T (a + g). Positions integrate the distance with the
//! mid-sample heading and terrain pitch, as the navigator does, so a
//! noise-free log replays onto its truth.

mod ir;
mod path;
mod rng;
mod sensors;

pub use ir::SIM_GEOMETRY;
pub use path::{Segment, Slope};
pub use sensors::{GyroGrade, Noise};

use crate::attitude::{self, Euler};
use crate::error::SimError;
use crate::robot::Platform;
use nalgebra::Vector3;
pub use rng::Rng;
use sensors::{Accelerometer, Encoder, Gyro, WheelYawRate};
use std::io::Write;

/// Sample rate of simulated logs, Hz (the paper's).
pub const RATE_HZ: f64 = 100.0;

/// What to simulate.
#[derive(Debug, Clone)]
pub struct Spec {
    /// Scenario name.
    pub scenario: String,
    /// Counter-clockwise loops (left turns) or clockwise.
    pub ccw: bool,
    /// Platform.
    pub platform: Platform,
    /// Seed.
    pub seed: u64,
    /// Sensor errors.
    pub noise: Noise,
    /// The gyros; a MEMS robot also logs its wheels' yaw rate.
    pub gyro: GyroGrade,
    /// Latitude, deg.
    pub latitude_deg: f64,
    /// Gravity, m/s².
    pub gravity_m_s2: f64,
}

impl Spec {
    /// A run at the default site (`Site::default()`'s latitude and gravity).
    pub fn new(scenario: &str, ccw: bool, platform: Platform, seed: u64, noise: Noise) -> Spec {
        let site = crate::robot::Site::default();
        Spec {
            scenario: scenario.to_string(),
            ccw,
            platform,
            seed,
            noise,
            gyro: GyroGrade::Fog,
            latitude_deg: site.latitude_deg,
            gravity_m_s2: site.gravity_m_s2,
        }
    }
}

/// A simulated run read back as samples, for replaying in memory.
pub fn samples(spec: &Spec) -> Result<Vec<crate::log::Sample>, SimError> {
    let mut log = Vec::new();
    simulate(spec, &mut log)?;
    Ok(crate::replay::read_all(&log)?)
}

/// Terrain roughness and wheel slip of a surface.
#[derive(Debug, Clone, Copy)]
struct Surface {
    bump_rad: f64,
    vibration_m_s2: f64,
    slip: f64,
    /// What the surface takes off an IR range (the beam stops at the pile or
    /// the grass tips, the wheels at the floor), m.
    ir_offset_m: f64,
}

const CARPET: Surface = Surface {
    bump_rad: 0.0,
    vibration_m_s2: 0.01,
    slip: 0.0005,
    ir_offset_m: 0.003,
};
const ASPHALT: Surface = Surface {
    bump_rad: 0.0015,
    vibration_m_s2: 0.03,
    slip: 0.001,
    ir_offset_m: 0.0,
};
const GRASS: Surface = Surface {
    bump_rad: 0.01,
    vibration_m_s2: 0.08,
    slip: 0.01,
    ir_offset_m: 0.03,
};

/// The scenario names.
pub const SCENARIOS: &[&str] = &[
    "carpet",
    "asphalt",
    "grass",
    "ramp-3",
    "ramp-6",
    "ramp-9",
    "ramp-laps",
    "pitch-in-place",
    "long-drive",
];

fn loop_plan(
    width: f64,
    height: f64,
    laps: usize,
    speed: f64,
    ccw: bool,
    ramp_leg: Option<Vec<Slope>>,
) -> Vec<Segment> {
    let turn = quarter_turn(ccw);
    let rate = 30f64.to_radians();
    let mut plan = vec![Segment::Pause(10.0)];
    for _ in 0..laps {
        // First leg north (the ramp leg), then around the rectangle.
        for (k, length) in [height, width, height, width].into_iter().enumerate() {
            let slopes = if k == 0 {
                ramp_leg.clone().unwrap_or_default()
            } else {
                Vec::new()
            };
            plan.push(Segment::Straight {
                distance: length,
                speed,
                slopes,
            });
            plan.push(Segment::Pause(0.5));
            plan.push(Segment::Turn { angle: turn, rate });
            plan.push(Segment::Pause(0.5));
        }
    }
    plan.push(Segment::Pause(3.0));
    plan
}

/// A left (counter-clockwise) or right quarter turn, rad.
fn quarter_turn(ccw: bool) -> f64 {
    if ccw {
        std::f64::consts::FRAC_PI_2
    } else {
        -std::f64::consts::FRAC_PI_2
    }
}

fn long_drive(ccw: bool) -> Vec<Segment> {
    let angle = quarter_turn(ccw);
    let mut plan = vec![Segment::Pause(10.0)];
    for _ in 0..4 {
        for length in [22.5, 40.0, 22.5, 40.0] {
            plan.push(Segment::Straight {
                distance: length,
                speed: 1.0,
                slopes: Vec::new(),
            });
            plan.push(Segment::Turn {
                angle,
                rate: 30f64.to_radians(),
            });
        }
    }
    plan
}

fn ramp_plan(degrees: f64) -> Vec<Segment> {
    let angle = degrees.to_radians();
    let slopes = vec![Slope {
        from: 1.5,
        to: 4.5,
        angle,
    }];
    vec![
        Segment::Pause(10.0),
        Segment::Straight {
            distance: 5.5,
            speed: 0.3,
            slopes: slopes.clone(),
        },
        Segment::Pause(2.0),
        Segment::Straight {
            distance: -5.5,
            speed: 0.3,
            slopes: slopes
                .iter()
                .map(|s| Slope {
                    from: s.from - 5.5,
                    to: s.to - 5.5,
                    angle: s.angle,
                })
                .collect(),
        },
        Segment::Pause(3.0),
    ]
}

/// The plan and surface of a scenario, or `None` for an unknown name.
fn scenario(name: &str, ccw: bool) -> Option<(Vec<Segment>, Surface)> {
    Some(match name {
        // The paper's speeds and distances: 0.4 m/s, ~85 m; 0.6 m/s, ~250 m; 0.5 m/s, ~55 m.
        "carpet" => (loop_plan(12.0, 9.25, 2, 0.4, ccw, None), CARPET),
        "asphalt" => (loop_plan(40.0, 22.5, 2, 0.6, ccw, None), ASPHALT),
        "grass" => (loop_plan(8.0, 5.75, 2, 0.5, ccw, None), GRASS),
        "ramp-3" => (ramp_plan(3.0), CARPET),
        "ramp-6" => (ramp_plan(6.0), CARPET),
        "ramp-9" => (ramp_plan(9.0), CARPET),
        // Four laps with a double-sided 9 deg ramp on the north leg.
        "ramp-laps" => {
            let a = 9f64.to_radians();
            let ramp = vec![
                Slope {
                    from: 2.0,
                    to: 3.5,
                    angle: a,
                },
                Slope {
                    from: 4.3,
                    to: 5.8,
                    angle: -a,
                },
            ];
            (loop_plan(10.0, 8.0, 4, 0.4, ccw, Some(ramp)), CARPET)
        }
        // Ten minutes around a 40 x 22.5 m block at 1 m/s, turning at the
        // corners without stopping: only the start is still.
        "long-drive" => (long_drive(ccw), ASPHALT),
        "pitch-in-place" => (
            vec![
                Segment::Pause(10.0),
                Segment::Rock {
                    seconds: 60.0,
                    amplitude: 8f64.to_radians(),
                    frequency: 0.2,
                },
                Segment::Pause(3.0),
            ],
            CARPET,
        ),
        _ => return None,
    })
}

/// Header of simulated logs.
pub const HEADER: &str = "t,gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,odo_dist,ir_front,ir_rear,true_x,true_y,true_z,true_roll,true_pitch,true_yaw,true_terrain_pitch";

/// Truth at one sample.
#[derive(Debug, Clone, Copy, Default)]
struct Truth {
    t: f64,
    distance: f64,
    speed: f64,
    accel: f64,
    attitude: Euler,
    terrain_pitch: f64,
    position: [f64; 3],
}

/// Balancing pitch of a Segway: it leans into acceleration and sways.
fn segway_lean(t: f64, accel: f64, phase: f64) -> f64 {
    0.02 * accel + 0.3f64.to_radians() * (std::f64::consts::TAU * 1.2 * t + phase).sin()
}

/// Writes a simulated log; returns the number of rows.
pub fn simulate(spec: &Spec, out: &mut impl Write) -> Result<usize, SimError> {
    let (plan, surface) =
        scenario(&spec.scenario, spec.ccw).ok_or_else(|| SimError::UnknownScenario {
            name: spec.scenario.clone(),
        })?;
    let mut rng = Rng::new(spec.seed);
    let samples: f64 = plan.iter().map(|s| s.duration() * RATE_HZ).sum();
    let mut sensors = Sensors::new(&mut rng, surface, spec.gyro, samples);
    match spec.gyro {
        GyroGrade::Fog => writeln!(out, "{HEADER}"),
        GyroGrade::Mems => writeln!(out, "{HEADER},wheel_yaw_rate"),
    }?;
    let dt = 1.0 / RATE_HZ;
    let lat = spec.latitude_deg.to_radians();
    let phase = rng.uniform() * std::f64::consts::TAU;
    let mut prev = Truth::default();
    let mut bump = [0.0f64; 2];
    let (mut yaw0, mut dist0) = (0.0, 0.0);
    let mut k = 0usize;
    for seg in &plan {
        let steps = (seg.duration() * RATE_HZ).round().max(1.0) as usize;
        for i in 1..=steps {
            let m = seg.at(i as f64 * dt);
            let t = k as f64 * dt + dt;
            let moving = m.accel != 0.0 || !matches!(seg, Segment::Pause(_));
            if surface.bump_rad > 0.0
                && moving
                && matches!(seg, Segment::Straight { .. })
                && spec.noise == Noise::Realistic
            {
                // Band-limited roughness: a first-order filtered random walk in roll and pitch.
                for b in &mut bump {
                    *b += 0.05 * (surface.bump_rad * rng.normal() - *b);
                }
            }
            let distance = dist0 + m.distance;
            let speed = (distance - prev.distance) / dt;
            let terrain_pitch = m.terrain_pitch + bump[1];
            let lean = match spec.platform {
                Platform::Segway => segway_lean(t, m.accel, phase),
                Platform::Rigid => 0.0,
            };
            let attitude = [bump[0], terrain_pitch + lean + m.rock, yaw0 + m.yaw];
            let truth = Truth {
                t,
                distance,
                speed,
                accel: m.accel,
                attitude,
                terrain_pitch,
                position: prev.position,
            }
            .moved_from(&prev);
            let mut row = sensors.read(&mut rng, spec, &prev, &truth, lat, surface, dt);
            let slopes = match seg {
                Segment::Straight { slopes, .. } => slopes.as_slice(),
                _ => &[],
            };
            let (rear, front) = ir::true_ranges(
                &SIM_GEOMETRY,
                slopes,
                bump[1],
                m.distance,
                attitude[1],
                surface.ir_offset_m,
            );
            let ideal = spec.noise == Noise::None;
            row.ir_rear = sensors.ir[0].read(&mut rng, rear, dt, ideal);
            row.ir_front = sensors.ir[1].read(&mut rng, front, dt, ideal);
            write_row(out, &row, &truth)?;
            prev = truth;
            k += 1;
        }
        let end = seg.at(seg.duration());
        yaw0 += end.yaw;
        dist0 += end.distance;
    }
    Ok(k)
}

impl Truth {
    /// The position after the distance since `prev`, projected with the
    /// mid-sample heading and terrain pitch, as the navigator integrates it.
    fn moved_from(mut self, prev: &Truth) -> Truth {
        let step = self.distance - prev.distance;
        let yaw_change = attitude::angle_difference(self.attitude[2], prev.attitude[2]);
        let yaw = prev.attitude[2] + 0.5 * yaw_change;
        let f = attitude::forward(yaw, 0.5 * (prev.terrain_pitch + self.terrain_pitch));
        for (p, fk) in self.position.iter_mut().zip(f) {
            *p += step * fk;
        }
        self
    }
}

/// One row of readings.
struct Row {
    gyro: [f64; 3],
    acc: [f64; 3],
    odo: f64,
    ir_rear: Option<f64>,
    ir_front: Option<f64>,
    wheel_yaw_rate: Option<f64>,
}

struct Sensors {
    gyro: [Gyro; 3],
    wheels: Option<WheelYawRate>,
    acc: [Accelerometer; 3],
    encoder: Encoder,
    /// Rear, front.
    ir: [ir::IrSensor; 2],
}

impl Sensors {
    fn new(rng: &mut Rng, surface: Surface, grade: GyroGrade, samples: f64) -> Sensors {
        let (gyro, wheels) = match grade {
            GyroGrade::Fog => (
                [
                    Gyro::new(rng, false, RATE_HZ),
                    Gyro::new(rng, false, RATE_HZ),
                    Gyro::new(rng, true, RATE_HZ),
                ],
                None,
            ),
            // Tilt axes get a bias too: the static calibration removes it and
            // the accelerometers hold the tilt; the yaw axis is the test.
            GyroGrade::Mems => (
                [
                    Gyro::mems(rng, 0.3, -0.1, samples, RATE_HZ),
                    Gyro::mems(rng, -0.2, 0.1, samples, RATE_HZ),
                    Gyro::mems(rng, 0.2, 0.1, samples, RATE_HZ),
                ],
                Some(WheelYawRate::new(rng, 0.55, RATE_HZ)),
            ),
        };
        Sensors {
            gyro,
            wheels,
            acc: [
                Accelerometer::new(rng, 50.0),
                Accelerometer::new(rng, 50.0),
                Accelerometer::new(rng, 50.0),
            ],
            encoder: Encoder::new(rng, 0.0002, surface.slip),
            ir: [ir::IrSensor::new(rng), ir::IrSensor::new(rng)],
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn read(
        &mut self,
        rng: &mut Rng,
        spec: &Spec,
        prev: &Truth,
        truth: &Truth,
        lat: f64,
        surface: Surface,
        dt: f64,
    ) -> Row {
        // Mean body rate over the sample: the rotation vector of the attitude
        // change, over dt (what the navigator's SO(3) step undoes exactly).
        let body = attitude::body_rate_between(prev.attitude, truth.attitude, dt);
        let earth = attitude::earth_rate_body(&attitude::orientation(prev.attitude), lat);
        let w = [body[0] + earth[0], body[1] + earth[1], body[2] + earth[2]];
        // Specific force: R^T (a + g), a along the path direction.
        let fwd = attitude::forward(truth.attitude[2], truth.terrain_pitch);
        let a_nav = Vector3::new(fwd[0], fwd[1], fwd[2]) * truth.accel
            + Vector3::new(0.0, 0.0, spec.gravity_m_s2);
        let f = attitude::rotation(truth.attitude).transpose() * a_nav;
        let f = [f.x, f.y, f.z];
        let yaw_rate = attitude::angle_difference(truth.attitude[2], prev.attitude[2]) / dt;
        match spec.noise {
            Noise::None => Row {
                gyro: w,
                acc: f,
                odo: truth.distance,
                ir_rear: None,
                ir_front: None,
                wheel_yaw_rate: self.wheels.as_ref().map(|_| yaw_rate),
            },
            Noise::Realistic => {
                let moving = truth.speed.abs() > 1e-6;
                let vib = |rng: &mut Rng| {
                    if moving {
                        surface.vibration_m_s2 * rng.normal()
                    } else {
                        0.0
                    }
                };
                let gyro = [
                    self.gyro[0].read(rng, w[0]),
                    self.gyro[1].read(rng, w[1]),
                    self.gyro[2].read(rng, w[2]),
                ];
                let acc = [0, 1, 2].map(|k| {
                    let v = vib(rng);
                    self.acc[k].read(rng, f[k], v)
                });
                let wheel_yaw_rate = self
                    .wheels
                    .as_mut()
                    .map(|wheels| wheels.read(rng, yaw_rate, truth.speed));
                Row {
                    gyro,
                    acc,
                    odo: self.encoder.read(rng, truth.distance),
                    ir_rear: None,
                    ir_front: None,
                    wheel_yaw_rate,
                }
            }
        }
    }
}

fn write_row(out: &mut impl Write, r: &Row, t: &Truth) -> std::io::Result<()> {
    let [x, y, z] = t.position;
    let [roll, pitch, yaw] = t.attitude;
    write!(
        out,
        "{:.6},{},{},{},{},{},{},{},",
        t.t, r.gyro[0], r.gyro[1], r.gyro[2], r.acc[0], r.acc[1], r.acc[2], r.odo
    )?;
    for range in [r.ir_front, r.ir_rear] {
        if let Some(v) = range {
            write!(out, "{v}")?;
        }
        out.write_all(b",")?;
    }
    write!(out, "{x},{y},{z},{roll},{pitch},{yaw},{}", t.terrain_pitch)?;
    if let Some(w) = r.wheel_yaw_rate {
        write!(out, ",{w}")?;
    }
    writeln!(out)
}
