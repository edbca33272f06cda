//! The IMU's mounting: which IMU axis each body axis is, written as three
//! signed axis names, body x first. `["x", "-z", "y"]` says body x (right)
//! is the IMU's x, body y (forward) is the IMU's -z, body z (up) is the
//! IMU's y: an IMU mounted y-up with forward along its -z.
//!
//! Axis names rather than angles: a mounting is almost always a right-angle
//! one, the names read off a drawing of the sensor, and they cannot carry a
//! rounding error. Each axis must appear once and the three must form a
//! proper rotation (determinant +1): a mirror image (`["x", "y", "-z"]`)
//! is refused, since no physical mounting produces it.
//!
//! The default is REP-103's `base_link` (x forward, y left, z up), the frame
//! a ROS driver usually reports an IMU in once its transform is applied:
//! body x (right) = -y, body y (forward) = x, body z (up) = z, i.e.
//! `["-y", "x", "z"]`.

use serde::Deserialize;
use std::fmt;

/// IMU -> body rotation as signed axis permutations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(try_from = "Vec<String>")]
pub struct Mounting {
    /// For each body axis, the IMU axis (0 = x, 1 = y, 2 = z) it reads.
    axis: [usize; 3],
    /// For each body axis, +1 or -1.
    sign: [i8; 3],
}

impl Default for Mounting {
    fn default() -> Self {
        Mounting::REP103
    }
}

impl Mounting {
    /// REP-103 `base_link` (x forward, y left, z up): `["-y", "x", "z"]`.
    pub const REP103: Mounting = Mounting {
        axis: [1, 0, 2],
        sign: [-1, 1, 1],
    };

    /// The mounting named by three signed axes, body x first.
    pub fn parse(names: &[&str]) -> Result<Mounting, String> {
        if names.len() != 3 {
            return Err(format!(
                "imu_mounting needs three axes (body x, y, z), got {}",
                names.len()
            ));
        }
        let mut m = Mounting {
            axis: [0; 3],
            sign: [1; 3],
        };
        for (k, name) in names.iter().enumerate() {
            (m.sign[k], m.axis[k]) = axis(name)?;
        }
        m.check()?;
        Ok(m)
    }

    fn check(&self) -> Result<(), String> {
        let mut seen = [false; 3];
        for &a in &self.axis {
            if std::mem::replace(&mut seen[a], true) {
                return Err(format!(
                    "imu_mounting {self} names the IMU's {} axis twice",
                    ["x", "y", "z"][a]
                ));
            }
        }
        if self.determinant() != 1 {
            return Err(format!(
                "imu_mounting {self} is a mirror image, not a rotation (determinant -1): flip the sign of one axis"
            ));
        }
        Ok(())
    }

    /// The matrix's determinant: the permutation's parity times the signs.
    fn determinant(&self) -> i8 {
        let [a, b, c] = self.axis;
        let even = matches!((a, b, c), (0, 1, 2) | (1, 2, 0) | (2, 0, 1));
        let parity = if even { 1 } else { -1 };
        parity * self.sign.iter().product::<i8>()
    }

    /// A vector in IMU axes, in body axes.
    pub fn to_body(&self, v: [f64; 3]) -> [f64; 3] {
        std::array::from_fn(|k| f64::from(self.sign[k]) * v[self.axis[k]])
    }
}

fn axis(name: &str) -> Result<(i8, usize), String> {
    let (sign, letter) = match name.trim().as_bytes() {
        [b'-', l] => (-1, *l),
        [b'+', l] | [l] => (1, *l),
        _ => (0, 0),
    };
    match letter.to_ascii_lowercase() {
        b'x' if sign != 0 => Ok((sign, 0)),
        b'y' if sign != 0 => Ok((sign, 1)),
        b'z' if sign != 0 => Ok((sign, 2)),
        _ => Err(format!(
            "imu_mounting axis `{name}` is not one of x, y, z, -x, -y, -z"
        )),
    }
}

impl TryFrom<Vec<String>> for Mounting {
    type Error = String;

    fn try_from(names: Vec<String>) -> Result<Self, String> {
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        Mounting::parse(&names)
    }
}

impl fmt::Display for Mounting {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<String> = (0..3)
            .map(|k| {
                let sign = if self.sign[k] < 0 { "-" } else { "" };
                format!("\"{sign}{}\"", ["x", "y", "z"][self.axis[k]])
            })
            .collect();
        write!(f, "[{}]", names.join(", "))
    }
}
