//! Section 3 in the step: the IR platform/terrain pitch, and the encoder
//! distance projected with heading and terrain pitch into 3-D.

use super::Navigator;
use crate::attitude::{self, Euler};
use crate::ir::IrPitch;
use crate::log::Sample;
use crate::robot::Terrain;

impl Navigator {
    /// β_R, β_F, β_RF of this sample and the chosen β_IR (held when neither
    /// sensor is in range).
    pub(super) fn update_ir(&mut self, s: &Sample) {
        if self.robot.terrain() != Terrain::Ir {
            return;
        }
        let ranges = (s.ir_rear, s.ir_front);
        // A GP2D12 updates every 38 ms and holds in between: same ranges, same β.
        if self.ir_ranges == Some(ranges) {
            return;
        }
        self.ir_ranges = Some(ranges);
        self.est.ir = IrPitch::new(&self.robot.geometry, s.ir_rear, s.ir_front);
        if let Some(b) = self.est.ir.choose(self.ir_beta.unwrap_or(0.0)) {
            self.ir_beta = Some(b);
        }
    }

    /// Projects the encoder increment with the heading and terrain pitch at
    /// the middle of the sample interval.
    pub(super) fn integrate_position(&mut self, odo_step: Option<f64>, before: Euler) {
        let Some(step) = odo_step else {
            return;
        };
        let now = self.est.attitude;
        let beta = self.ir_beta;
        let terrain = |a: Euler| match self.robot.terrain() {
            Terrain::Flat => 0.0,
            Terrain::Platform => a[1],
            // Eq. 24 in our signs; flat until the IR sensors have read once.
            Terrain::Ir => beta.map_or(0.0, |b| a[1] - b),
        };
        self.est.terrain_pitch = terrain(now);
        let yaw = before[2] + 0.5 * attitude::angle_difference(now[2], before[2]);
        let f = attitude::forward(yaw, 0.5 * (terrain(before) + terrain(now)));
        for (p, fk) in self.est.position.iter_mut().zip(f) {
            *p += step * fk;
        }
        self.est.distance += step.abs();
    }
}
