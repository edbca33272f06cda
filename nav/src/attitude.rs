//! The attitude equations of the paper, in the conventions of
//! docs/conventions.md: nav x east, y north, z up; body x right, y forward, z up;
//! roll φ about body y, pitch θ about body x, yaw ψ about z, and
//! body -> nav rotation R = Rz(ψ)·Rx(θ)·Ry(φ).
//!
//! The paper writes the kinematics on Euler angles (Eq. 1) and blends Euler
//! angles (Eq. 12-13). Both are small-angle, slow-rate forms: Eq. 1 divides by
//! cos θ and explicit steps on it commute rotations that do not commute, and
//! a blend on angles wraps at roll ±180°. The navigator therefore keeps its
//! attitude on SO(3), as a unit quaternion ([`Orientation`]), steps it with
//! the exact exponential of each sample's rotation increment
//! ([`propagate`]), and corrects it by a rotation toward the measured
//! gravity ([`tilt_correction`]). Eq. 1 and Eq. 12-13 stay here as the
//! paper's forms, and the tests hold the SO(3) steps to them where they apply.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Body -> nav attitude on SO(3).
pub type Orientation = UnitQuaternion<f64>;

/// Earth's rotation rate, rad/s.
pub const EARTH_RATE_RAD_S: f64 = 7.292_115e-5;

/// Roll, pitch, yaw in rad.
pub type Euler = [f64; 3];

/// R = Rz(ψ)·Rx(θ)·Ry(φ), body -> nav.
pub fn rotation([roll, pitch, yaw]: Euler) -> Matrix3<f64> {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    let rz = Matrix3::new(cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0);
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cp, -sp, 0.0, sp, cp);
    let ry = Matrix3::new(cr, 0.0, sr, 0.0, 1.0, 0.0, -sr, 0.0, cr);
    rz * rx * ry
}

/// Eq. 1: Euler rates (φ̇, θ̇, ψ̇) from body rates (ωx, ωy, ωz).
pub fn euler_rates([roll, pitch, _]: Euler, [wx, wy, wz]: [f64; 3]) -> [f64; 3] {
    let (sr, cr) = roll.sin_cos();
    let (tp, cp) = (pitch.tan(), pitch.cos());
    let pitch_rate = cr * wx + sr * wz;
    let roll_rate = tp * sr * wx + wy - tp * cr * wz;
    let yaw_rate = (-sr * wx + cr * wz) / cp;
    [roll_rate, pitch_rate, yaw_rate]
}

/// The inverse of Eq. 1: body rates from Euler rates (used by the simulator).
pub fn body_rates(
    [roll, pitch, _]: Euler,
    [roll_rate, pitch_rate, yaw_rate]: [f64; 3],
) -> [f64; 3] {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    [
        pitch_rate * cr - yaw_rate * cp * sr,
        roll_rate + yaw_rate * sp,
        pitch_rate * sr + yaw_rate * cp * cr,
    ]
}

/// The specific force a still accelerometer reads: R^T (0, 0, g).
pub fn specific_force_at_rest(att: Euler, g: f64) -> [f64; 3] {
    let f = rotation(att).transpose() * Vector3::new(0.0, 0.0, g);
    [f.x, f.y, f.z]
}

/// Eq. 16-17 (Eq. 4-5 with the signs of docs/conventions.md): tilt from specific force.
/// `pitch_prev` is θ[k-1], as Eq. 17 uses; the arguments are clamped so a
/// jolt beyond 1 g never yields NaN.
pub fn accel_tilt(f_x: f64, f_y: f64, g: f64, pitch_prev: f64) -> (f64, f64) {
    let pitch = (f_y / g).clamp(-1.0, 1.0).asin();
    let roll = (-f_x / (g * pitch_prev.cos())).clamp(-1.0, 1.0).asin();
    (roll, pitch)
}

/// Tilt from a three-axis specific force, over the full range: roll in
/// (-π, π], pitch in [-π/2, π/2]. It equals Eq. 16-17 when ‖f‖ = g, but
/// needs no g (an accelerometer's scale error would push Eq. 16's asin past
/// 1) and does not fold a roll beyond 90° back into ±90°.
pub fn accel_tilt_3d([f_x, f_y, f_z]: [f64; 3]) -> (f64, f64) {
    let roll = (-f_x).atan2(f_z);
    let pitch = f_y.atan2(f_x.hypot(f_z));
    (roll, pitch)
}

/// Euler angles of a body -> nav rotation R = Rz(ψ)·Rx(θ)·Ry(φ).
///
/// At θ = ±90° (gimbal lock) only ψ ± φ is defined: roll is then taken as
/// 0 and the whole turn about the vertical goes into yaw, so the triple
/// still rebuilds R.
pub fn euler_of(r: &Matrix3<f64>) -> Euler {
    // A rotation matrix's entries are at most 1: no overflow for hypot to guard.
    let cos_pitch = (r[(2, 0)] * r[(2, 0)] + r[(2, 2)] * r[(2, 2)]).sqrt();
    let pitch = r[(2, 1)].atan2(cos_pitch);
    if cos_pitch < 1e-9 {
        return [0.0, pitch, r[(1, 0)].atan2(r[(0, 0)])];
    }
    let roll = (-r[(2, 0)]).atan2(r[(2, 2)]);
    let yaw = (-r[(0, 1)]).atan2(r[(1, 1)]);
    [roll, pitch, yaw]
}

/// The orientation with Euler angles `att` (R = Rz(ψ)·Rx(θ)·Ry(φ)).
pub fn orientation(att: Euler) -> Orientation {
    let [roll, pitch, yaw] = att;
    let (sz, cz) = (0.5 * yaw).sin_cos();
    let t = tilt_quaternion(roll, pitch);
    // qz = (cz, 0, 0, sz) times the tilt, written out.
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
        cz * t.w - sz * t.k,
        cz * t.i - sz * t.j,
        cz * t.j + sz * t.i,
        cz * t.k + sz * t.w,
    ))
}

/// The quaternion of Rx(θ)·Ry(φ), the attitude without its yaw:
/// (cx·cy, sx·cy, cx·sy, sx·sy) with the half-angles' sines and cosines.
fn tilt_quaternion(roll: f64, pitch: f64) -> nalgebra::Quaternion<f64> {
    let (sy, cy) = (0.5 * roll).sin_cos();
    let (sx, cx) = (0.5 * pitch).sin_cos();
    nalgebra::Quaternion::new(cx * cy, sx * cy, cx * sy, sx * sy)
}

/// Euler angles of an orientation, for output and for the rules.
pub fn euler_of_orientation(q: &Orientation) -> Euler {
    euler_of(q.to_rotation_matrix().matrix())
}

/// One gyro sample on SO(3): `q[k] = q[k-1]·exp(ω dt)`, ω the body rate over
/// the sample (a gyro reports the mean rate over its sample interval, so
/// ω dt is the sample's rotation vector). Exact for any rate and any axis;
/// at small angles it is Eq. 1 to first order (see the tests).
pub fn propagate(q: &Orientation, w_rad_s: [f64; 3], dt_s: f64) -> Orientation {
    q * exp(&(Vector3::from(w_rad_s) * dt_s))
}

/// The rotation of rotation vector `v` (the exponential map), exact to
/// rounding. Below 1e-3 rad (every sample of a 100 Hz log turning under
/// 6 deg/s) the half-angle sine and cosine come from their series: the
/// first term left out is below 1e-22, far under f64's resolution, and the
/// sin/cos pair was a tenth of the per-sample cost.
pub fn exp(v: &Vector3<f64>) -> Orientation {
    let theta2 = v.norm_squared();
    if theta2 >= 1e-6 {
        return UnitQuaternion::from_scaled_axis(*v);
    }
    // x = θ/2: cos x = 1 - x²/2 + x⁴/24; sin x / θ = (1 - x²/6 + x⁴/120) / 2.
    let x2 = 0.25 * theta2;
    let w = 1.0 - x2 / 2.0 + x2 * x2 / 24.0;
    let k = 0.5 * (1.0 - x2 / 6.0 + x2 * x2 / 120.0);
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(w, k * v.x, k * v.y, k * v.z))
}

/// The body rate that carries attitude `from` into `to` in `dt_s` (the
/// logarithm of R_from^T R_to over dt): what a perfect gyro reads over that
/// sample, and so exactly what [`propagate`] undoes.
pub fn body_rate_between(from: Euler, to: Euler, dt_s: f64) -> [f64; 3] {
    let step = orientation(from).inverse() * orientation(to);
    let v = step.scaled_axis() / dt_s;
    [v.x, v.y, v.z]
}

/// Nav "up" seen in the body frame, R^T (0, 0, 1): where a still
/// accelerometer's specific force points if the attitude is right.
pub fn body_up(q: &Orientation) -> Vector3<f64> {
    q.inverse_transform_vector(&Vector3::z())
}

/// Angle between the gravity direction the attitude predicts (`up`, a unit
/// vector) and the measured specific force `f`, rad.
pub fn gravity_gap(up: &Vector3<f64>, f: &Vector3<f64>) -> f64 {
    up.cross(f).norm().atan2(up.dot(f))
}

/// The accelerometer correction as a rotation (Eq. 12-13 on SO(3)).
///
/// `e` is the body-frame rotation vector that turns the predicted up
/// direction `up` onto the measured `f`. A rotation about body x is pitch
/// and is observed through f_y (Eq. 16), so it takes `gain_x` (θ_τ); about
/// body y is roll, observed through f_x (Eq. 17), `gain_y` (φ_τ). A rotation
/// about body z moves gravity within the x-y plane, which both f_x and f_y
/// see, so it takes the smaller gain: it is only trusted when both axes
/// are. The result is kept perpendicular to `up`, i.e. horizontal in nav:
/// the accelerometers know nothing of heading, so their noise must not
/// move it. Returns the body rotation vector to apply with [`correct`].
///
/// With both gains 1 the corrected up is exactly `f`'s direction; at small
/// tilt the step equals Eq. 12-13 to first order.
pub fn tilt_correction(
    up: &Vector3<f64>,
    f: &Vector3<f64>,
    gain_x: f64,
    gain_y: f64,
) -> Vector3<f64> {
    let axis = up.cross(f);
    let sin = axis.norm();
    if sin < 1e-15 || (gain_x == 0.0 && gain_y == 0.0) {
        return Vector3::zeros();
    }
    let e = axis * (sin.atan2(up.dot(f)) / sin);
    let c = Vector3::new(gain_x * e.x, gain_y * e.y, gain_x.min(gain_y) * e.z);
    -(c - up * c.dot(up))
}

/// `after` turned about nav up so that the horizontal direction of the
/// body direction `held` is `before`'s.
///
/// A tilt correction is a rotation about a horizontal axis, which leaves
/// the heading alone only to first order: a sequence of them about varying
/// axes turns the body about the vertical by the solid angle the up
/// direction's path encloses. Sample after sample of accelerometer noise,
/// that is a random walk in heading the accelerometers have no right to
/// cause (on the Husky drive at a fixed gain of 1 it cost 31 m of track
/// against 2.8 m with the heading kept). Holding one body axis's
/// horizontal direction makes the heading a function of the current tilt,
/// so noise cannot wind it up. Which direction is held, see [`HeldDirection`].
pub fn keep_heading(before: &Orientation, after: &Orientation, held: HeldDirection) -> Orientation {
    let axis = held.vector();
    // The held direction's horizontal direction and its squared length.
    let horizontal = |q: &Orientation| {
        let a = q * axis;
        let n2 = a.x * a.x + a.y * a.y;
        (n2 >= MIN_HORIZONTAL * MIN_HORIZONTAL).then_some((a.x, a.y, n2))
    };
    // Near vertical (the estimate's up some 84° off the reference the held
    // direction is level against: a jolt at full gain), it points nowhere
    // to hold: this one sample goes as it is.
    let (Some(h0), Some(h1)) = (horizontal(before), horizontal(after)) else {
        return *after;
    };
    // The turn about z from h1 to h0, as a quaternion built from its cosine
    // and sine by the half-angle formulas (every sample: no atan2, sin, cos;
    // one square root normalises both directions).
    let n = (h0.2 * h1.2).sqrt();
    let cos = (h1.0 * h0.0 + h1.1 * h0.1) / n;
    let sin = (h1.0 * h0.1 - h1.1 * h0.0) / n;
    if cos <= -0.5 {
        // A turn past 120° is no tilt correction's doing; take the exact angle.
        return UnitQuaternion::from_axis_angle(&Vector3::z_axis(), sin.atan2(cos)) * after;
    }
    let w = (0.5 * (1.0 + cos)).sqrt();
    let turn = nalgebra::Quaternion::new(w, 0.0, 0.0, sin / (2.0 * w));
    UnitQuaternion::new_normalize(turn) * after
}

/// The horizontal length of the held unit vector (the cosine of its tilt)
/// below which a sample's heading is not held: a tilt above about 84°.
const MIN_HORIZONTAL: f64 = 0.1;

/// The body direction whose horizontal direction the tilt corrections
/// hold: a level one, kept level as the body turns.
///
/// Which direction is held matters at first order: a correction by ε
/// about a horizontal axis turns the horizontal direction of a vector
/// tilted by α by up to ε·tan α, and holding that vector turns the whole
/// body back by as much, into heading error. Body y alone (the Euler yaw)
/// is right for a robot, whose forward axis stays level, but an IMU held
/// at 45° turned its heading by a part of every correction, and one on its
/// side (body y vertical) had no heading kept at all.
///
/// So the held direction starts as body y made level, and is made level
/// again at every sample (projected onto the horizontal plane, which keeps
/// where it points): the coupling is then only what the estimate's up
/// jitters by against that plane, second order. Levelling moves nothing;
/// it only changes what the corrections hold. But it must not follow the
/// jitter itself: levelling against every jump of the estimate (at a gain
/// of 1, the `accel` mode, the estimate is the raw specific force) lets the
/// solid angle of each circle it makes into the heading, as no hold does.
/// So the plane is that of a reference up direction carried along by each
/// sample's gyro step, which is how the body really turns, and pulled
/// toward the estimate's up over [`HELD_UP_MEAN_S`], which only has to
/// follow the slow corrections of the gyros' drift: the swing of a hand or
/// of a robot's bumps and starts, back and forth within a second or two,
/// averages out of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldDirection {
    /// Unit body vector, perpendicular to `up_ref`.
    body: Vector3<f64>,
    /// The reference up direction, body coordinates; NaN before the first sample.
    up_ref: Vector3<f64>,
}

impl Default for HeldDirection {
    fn default() -> Self {
        HeldDirection {
            body: Vector3::y(),
            up_ref: Vector3::repeat(f64::NAN),
        }
    }
}

/// Time constant over which the held direction's reference up follows the
/// estimate's, s: several periods of a hand's or a robot's sway, as the
/// mean gravity of the rules' `tilt_gap_mean` is.
pub const HELD_UP_MEAN_S: f64 = 5.0;

impl HeldDirection {
    /// The direction to hold after a sample `dt` seconds after the last,
    /// whose gyro step (the body's turn since the last sample) is `step`,
    /// where the estimated nav up direction is `up` (body coordinates).
    pub fn follow(self, step: &Orientation, up: &Vector3<f64>, dt: f64) -> HeldDirection {
        let up_ref = if self.up_ref.x.is_nan() {
            *up
        } else {
            let carried = step.inverse_transform_vector(&self.up_ref);
            (carried + (up - carried) * (dt / HELD_UP_MEAN_S).clamp(0.0, 1.0)).normalize()
        };
        HeldDirection {
            body: level(self.body, &up_ref),
            up_ref,
        }
    }

    /// The held direction, a unit body vector.
    pub fn vector(self) -> Vector3<f64> {
        self.body
    }
}

/// `v` projected onto the plane perpendicular to `up` and normalised; for
/// a `v` too near `up` (body y at the first sample of an IMU on its side),
/// the most level body axis.
fn level(v: Vector3<f64>, up: &Vector3<f64>) -> Vector3<f64> {
    let flat = |v: Vector3<f64>| v - up * v.dot(up);
    let projected = flat(v);
    if projected.norm() > 0.1 {
        return projected.normalize();
    }
    let axis = [Vector3::x(), Vector3::y(), Vector3::z()]
        .into_iter()
        .min_by(|a, b| a.dot(up).abs().total_cmp(&b.dot(up).abs()))
        .unwrap_or_else(Vector3::y);
    flat(axis).normalize()
}

/// Applies a correction from [`tilt_correction`].
pub fn correct(q: &Orientation, c: &Vector3<f64>) -> Orientation {
    q * exp(c)
}

/// Eq. 12-13: blend gyro and accelerometer angles with gain `tau` (0 = gyro).
/// The difference is taken on the circle, so a roll near ±180° blends the
/// short way round.
pub fn blend(gyro: f64, accel: f64, tau: f64) -> f64 {
    angle_difference(gyro + angle_difference(accel, gyro) * tau, 0.0)
}

/// The robot's forward direction in nav for heading ψ and terrain pitch Θ.
pub fn forward(yaw: f64, terrain_pitch: f64) -> [f64; 3] {
    let (sy, cy) = yaw.sin_cos();
    let (st, ct) = terrain_pitch.sin_cos();
    [-sy * ct, cy * ct, st]
}

/// Earth's rotation as body rates at attitude `q` and `latitude` (rad).
pub fn earth_rate_body(q: &Orientation, latitude: f64) -> [f64; 3] {
    earth_rate_in_body(q, &earth_rate_nav(latitude, true))
}

/// Earth's rotation in the nav frame (east, north, up) at `latitude` (rad),
/// rad/s: a constant of the site, computed once by the navigator.
///
/// Its horizontal part, Ω·cos(latitude) toward north, can only be placed
/// where the nav frame's north is known (`north_known`: the robot file
/// gives the start heading). Without it, only the vertical part Ω·sin(lat)
/// is returned: it is the same whatever the heading. Removing the
/// horizontal part along a guessed north errs by 2·sin(Δψ/2) of it for a
/// guess Δψ off, up to twice the part itself and 4/π of it on average over
/// headings; leaving it in errs by the part itself at most. The static
/// calibration takes what is left in into the bias at the start attitude,
/// so it shows only as the body turns: some 0.003 deg/s at mid-latitudes,
/// which the accelerometers correct in tilt.
pub fn earth_rate_nav(latitude: f64, north_known: bool) -> Vector3<f64> {
    let (s, c) = latitude.sin_cos();
    let north = if north_known { c } else { 0.0 };
    Vector3::new(0.0, north, s) * EARTH_RATE_RAD_S
}

/// The nav-frame Earth rate `earth_nav` seen in the body at attitude `q`.
pub fn earth_rate_in_body(q: &Orientation, earth_nav: &Vector3<f64>) -> [f64; 3] {
    let b = q.inverse_transform_vector(earth_nav);
    [b.x, b.y, b.z]
}

/// The accelerometer correction applied: `q` turned so that its up
/// direction `up` moves toward the measured `f` by the gains (see
/// [`tilt_correction`]), the horizontal direction of `held` kept (see
/// [`keep_heading`]).
pub fn turn_toward(
    q: &Orientation,
    up: &Vector3<f64>,
    f: &Vector3<f64>,
    gain_x: f64,
    gain_y: f64,
    held: HeldDirection,
) -> Orientation {
    let c = tilt_correction(up, f, gain_x, gain_y);
    if c == Vector3::zeros() {
        // Gains of 0 (the gyro modes, and every GYRO sample): nothing to turn.
        return *q;
    }
    keep_heading(q, &correct(q, &c), held)
}

/// How far an estimated attitude is from the true one, split as the BROAD
/// benchmark splits it: the error rotation in the nav frame,
/// `q_est · q_true⁻¹`, is a turn about the vertical (the heading error)
/// and a turn about a horizontal axis (the inclination error: the angle
/// between the true and estimated up directions). Both are properties of
/// the two rotations, not of their Euler angles, so they mean the same
/// however the IMU is mounted, at pitch ±90° too, where the difference of
/// Euler yaws means nothing. Returns `(inclination, heading)`, rad; the
/// heading error is estimate minus truth, in (-π, π].
pub fn attitude_error(estimate: Euler, truth: Euler) -> (f64, f64) {
    // q_est·q_true⁻¹ = Rz(ψe)·(Te·Ttᵀ)·Rz(-ψt) with T the tilts: the turns
    // about z on either side change neither the swing's angle nor, but by
    // ψe - ψt, the twist's. So four half-angle sines a sample, not six.
    let e =
        tilt_quaternion(estimate[0], estimate[1]) * tilt_quaternion(truth[0], truth[1]).conjugate();
    let (w, x, y, z) = (e.w, e.i, e.j, e.k);
    // e = twist(z) · swing: the twist is (w, 0, 0, z) normalised, the
    // swing's half-angle has sine |(x, y)| (a unit quaternion's parts, so
    // no hypot is needed; asin is exact where it matters, at small angles).
    let inclination = 2.0 * (x * x + y * y).sqrt().min(1.0).asin();
    let heading = angle_difference(2.0 * z.atan2(w) + estimate[2], truth[2]);
    (inclination, heading)
}

/// `a - b` wrapped into (-π, π].
///
/// Past one turn the whole turns are taken off by rounding `(a - b) / 2π`
/// rather than by `rem_euclid`, whose `fmod` (a software loop of some 75
/// instructions) ran twice a sample in the summary of a log whose truth
/// yaw is unwrapped. One turn off the result is exact (`d ∓ 2π` loses
/// nothing there, where `rem_euclid`'s sum rounded negative differences);
/// past it, within 2e-10 rad of the exact remainder
/// (`ROUNDED_TURNS_UP_TO`).
pub fn angle_difference(a: f64, b: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let d = a - b;
    // The common case, every sample: already in range, no division.
    if d > -PI && d <= PI {
        return d;
    }
    if d.abs() < ROUNDED_TURNS_UP_TO {
        let r = d - (d / TAU).round() * TAU;
        return if r > PI {
            r - TAU
        } else if r <= -PI {
            r + TAU
        } else {
            r
        };
    }
    // The exact remainder (and NaN for a NaN or an infinity).
    let r = d.rem_euclid(TAU);
    if r > PI {
        r - TAU
    } else {
        r
    }
}

/// Up to this |a - b| (rad, some 160 000 turns: a robot turning at 1 rad/s
/// for eleven days) [`angle_difference`] takes the turns off by a rounded
/// product, which is then within 2e-10 rad of the exact remainder; past it
/// the rounding error of the product grows with the difference (at 2^53
/// turns it is larger than a turn), and the exact remainder is taken.
const ROUNDED_TURNS_UP_TO: f64 = 1e6;

#[cfg(test)]
mod tests {
    use super::*;

    const ATT: Euler = [0.1, -0.2, 0.7];

    #[test]
    fn eq1_by_hand() {
        // φ = 30°, θ = 45°, ω = (0.1, 0.2, 0.3) rad/s, row by row of C_b^ε:
        // θ̇ = cos φ ωx + sin φ ωz = 0.0866025 + 0.15 = 0.2366025
        // φ̇ = tan θ sin φ ωx + ωy − tan θ cos φ ωz = 0.05 + 0.2 − 0.2598076 = −0.0098076
        // ψ̇ = (−sin φ ωx + cos φ ωz) / cos θ = 0.2098076 / 0.7071068 = 0.2967128
        let [roll_rate, pitch_rate, yaw_rate] = euler_rates(
            [30f64.to_radians(), 45f64.to_radians(), 1.0],
            [0.1, 0.2, 0.3],
        );
        assert!((pitch_rate - 0.236_602_5).abs() < 1e-7, "{pitch_rate}");
        assert!((roll_rate + 0.009_807_6).abs() < 1e-7, "{roll_rate}");
        assert!((yaw_rate - 0.296_712_8).abs() < 1e-7, "{yaw_rate}");
    }

    #[test]
    fn eq3_is_eq1_on_level_ground() {
        let rates = euler_rates([0.0, 0.0, 2.0], [0.1, 0.2, 0.3]);
        assert_eq!(rates, [0.2, 0.1, 0.3]);
    }

    #[test]
    fn eq16_17_by_hand() {
        // f_y = 1.0, g = 9.81: θ_a = asin(0.1019368) = 0.1021142 rad;
        // f_x = -0.5 with θ[k-1] = 0.1: φ_a = asin(0.5 / (9.81 cos 0.1))
        //     = asin(0.0512243) = 0.0512467 rad.
        let (roll, pitch) = accel_tilt(-0.5, 1.0, 9.81, 0.1);
        assert!((pitch - 0.102_114_2).abs() < 1e-7, "{pitch}");
        assert!((roll - 0.051_246_7).abs() < 1e-7, "{roll}");
        // A jolt beyond 1 g saturates instead of giving NaN.
        assert_eq!(
            accel_tilt(0.0, 20.0, 9.81, 0.0).1,
            std::f64::consts::FRAC_PI_2
        );
    }

    #[test]
    fn eq12_13_by_hand() {
        // θ = θ_g + (θ_a − θ_g) θ_τ = 0.10 + (0.20 − 0.10) · 0.25 = 0.125
        assert!((blend(0.10, 0.20, 0.25) - 0.125).abs() < 1e-15);
        assert_eq!(blend(0.10, 0.20, 0.0), 0.10);
    }

    #[test]
    fn euler_angles_read_back_from_the_rotation() {
        for att in [ATT, [3.0, 1.2, -2.5], [-2.9, -0.4, 0.1]] {
            let back = euler_of(&rotation(att));
            for k in 0..3 {
                assert!(
                    angle_difference(back[k], att[k]).abs() < 1e-12,
                    "{att:?} -> {back:?}"
                );
            }
        }
    }

    #[test]
    fn full_range_accel_tilt_inverts_the_specific_force() {
        for att in [ATT, [2.5, 0.3, 0.0], [-3.0, -1.3, 1.0]] {
            let f = specific_force_at_rest(att, 9.93);
            let (roll, pitch) = accel_tilt_3d(f);
            assert!(angle_difference(roll, att[0]).abs() < 1e-12);
            assert!((pitch - att[1]).abs() < 1e-12);
        }
    }

    /// Euler angles of the SO(3) step against one explicit Eq. 1 step: equal
    /// to first order, the difference shrinking as dt².
    #[test]
    fn so3_step_is_eq1_to_first_order() {
        let w = [0.3, -0.2, 0.5];
        let rates = euler_rates(ATT, w);
        let mut last = f64::INFINITY;
        for dt in [1e-2, 1e-3, 1e-4] {
            let stepped = euler_of_orientation(&propagate(&orientation(ATT), w, dt));
            let worst = (0..3)
                .map(|k| angle_difference(stepped[k], ATT[k] + rates[k] * dt).abs())
                .fold(0.0, f64::max);
            assert!(worst < 2.0 * dt * dt, "dt {dt}: {worst}");
            assert!(worst < last / 50.0, "second order: {worst} after {last}");
            last = worst;
        }
    }

    #[test]
    fn orientation_is_the_euler_rotation() {
        for att in [ATT, [3.0, 1.2, -2.5], [-2.9, -0.4, 0.1]] {
            let q = orientation(att);
            assert!((q.to_rotation_matrix().matrix() - rotation(att)).norm() < 1e-14);
            let back = euler_of_orientation(&q);
            for k in 0..3 {
                assert!(angle_difference(back[k], att[k]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn euler_angles_at_gimbal_lock_still_rebuild_the_rotation() {
        let h = std::f64::consts::FRAC_PI_2;
        for att in [[0.4, h, 1.0], [-2.0, -h, 0.3]] {
            let r = rotation(att);
            let back = euler_of(&r);
            assert!((rotation(back) - r).norm() < 1e-12, "{att:?} -> {back:?}");
        }
    }

    #[test]
    fn body_rate_between_is_undone_by_the_step() {
        let (from, to) = ([0.4, 1.5, -3.0], [-2.8, 1.2, 2.9]);
        let w = body_rate_between(from, to, 0.01);
        let q = propagate(&orientation(from), w, 0.01);
        assert!(q.angle_to(&orientation(to)) < 1e-12);
    }

    /// The rotation correction at small tilt is Eq. 12-13 with the
    /// full-range accelerometer angles: per axis, to second order.
    #[test]
    fn tilt_correction_is_eq12_13_at_small_tilt() {
        let g = 9.81;
        for scale in [1e-2, 1e-3] {
            let gyro: Euler = [0.7 * scale, -0.4 * scale, 1.3];
            let accel_att: Euler = [-0.2 * scale, 0.9 * scale, 1.3];
            let f = Vector3::from(specific_force_at_rest(accel_att, g * 1.01));
            let (roll_a, pitch_a) = accel_tilt_3d([f.x, f.y, f.z]);
            let (tau_roll, tau_pitch) = (0.3, 0.05);
            let q = orientation(gyro);
            let c = tilt_correction(&body_up(&q), &f, tau_pitch, tau_roll);
            let fused = euler_of_orientation(&correct(&q, &c));
            let roll = blend(gyro[0], roll_a, tau_roll);
            let pitch = blend(gyro[1], pitch_a, tau_pitch);
            let tol = 5.0 * scale * scale;
            assert!(
                (fused[0] - roll).abs() < tol,
                "{scale}: roll {} vs {roll}",
                fused[0]
            );
            assert!(
                (fused[1] - pitch).abs() < tol,
                "{scale}: pitch {} vs {pitch}",
                fused[1]
            );
            assert!((fused[2] - gyro[2]).abs() < tol, "{scale}: yaw moved");
        }
    }

    /// A held direction along `v`, its reference up `up`.
    fn held(v: Vector3<f64>, up: Vector3<f64>) -> HeldDirection {
        HeldDirection {
            body: v.normalize(),
            up_ref: up,
        }
    }

    #[test]
    fn keeping_the_heading_keeps_the_tilt() {
        let h = std::f64::consts::FRAC_PI_2;
        for (before, after, axis) in [
            ([0.05, -0.08, 1.0], [0.3, 0.2, 1.02], Vector3::y()),
            ([0.0, h, 0.4], [0.1, h - 0.05, 0.3], Vector3::x()),
        ] {
            let (before, after) = (orientation(before), orientation(after));
            let kept = keep_heading(&before, &after, held(axis, body_up(&before)));
            assert!(gravity_gap(&body_up(&kept), &body_up(&after)) < 1e-12);
            let (a, b) = (before * axis, kept * axis);
            assert!((a.y.atan2(a.x) - b.y.atan2(b.x)).abs() < 1e-12, "{a} {b}");
        }
    }

    /// The held direction stays level through turns of the body, pointing
    /// the way it did; a jump of the up estimate without the gyros turning
    /// (accelerometer jitter at a high gain) moves it by only dt/5 s of it.
    #[test]
    fn the_held_direction_follows_the_gyros_not_the_jitter() {
        let turn = |deg: f64| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), deg.to_radians());
        let dt = 0.01;
        let start = HeldDirection::default().follow(&turn(0.0), &Vector3::z(), dt);
        assert_eq!(start.vector(), Vector3::y());
        // Pitched up by 25° and then 50° more, body y tilts; the held
        // direction is level at each step, still forward in the body's y-z plane.
        let (mut up, mut h) = (Vector3::z(), start);
        for deg in [25.0, 50.0] {
            up = turn(deg).inverse_transform_vector(&up);
            h = h.follow(&turn(deg), &up, dt);
            assert!(
                h.vector().dot(&up).abs() < 1e-12,
                "after {deg}°: {}",
                h.vector()
            );
            assert!(h.vector().x.abs() < 1e-12 && h.vector().y > 0.0);
        }
        // A jump of the estimate alone by 40°, held for one sample.
        let jumped = turn(40.0).inverse_transform_vector(&Vector3::z());
        let moved = start
            .follow(&turn(0.0), &jumped, dt)
            .vector()
            .angle(&start.vector());
        assert!(
            moved < 40f64.to_radians() * dt / HELD_UP_MEAN_S * 1.01,
            "{moved}"
        );
        // Starting on its side (body y up), the held direction is level at once.
        let side = HeldDirection::default().follow(&turn(0.0), &Vector3::y(), dt);
        assert!(
            side.vector().dot(&Vector3::y()).abs() < 1e-12,
            "{}",
            side.vector()
        );
    }

    /// Whatever the steps and the estimate do (a flip of the up direction
    /// half-way followed, a gap of seconds, a NaN), the held direction is a
    /// unit vector again by the next sample, and keep_heading never makes
    /// a NaN of a finite attitude.
    #[test]
    fn the_held_direction_survives_any_sample() {
        let z = Vector3::z();
        let flip = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
        let start = HeldDirection::default().follow(&Orientation::identity(), &z, 0.01);
        let cases: [(Orientation, Vector3<f64>, f64); 4] = [
            (Orientation::identity(), -z, 2.5),
            (flip, z, 0.01),
            (Orientation::identity(), Vector3::repeat(f64::NAN), 0.01),
            (Orientation::identity(), z, f64::INFINITY),
        ];
        let q = orientation([0.3, 0.2, 1.0]);
        for (step, up, dt) in cases {
            let odd = start.follow(&step, &up, dt);
            let kept = keep_heading(&q, &orientation([0.31, 0.21, 1.0]), odd);
            assert!(kept.coords.iter().all(|c| c.is_finite()), "{odd:?}");
            let next = odd.follow(&Orientation::identity(), &z, 0.01).vector();
            assert!((next.norm() - 1.0).abs() < 1e-12, "{odd:?} -> {next}");
        }
    }

    /// A correction of ε about a horizontal axis is turned by the heading
    /// hold by only ε² at any attitude, once the held direction is level
    /// (an IMU on its side, pitch 90°, where body y, the Euler yaw's axis,
    /// is vertical, too), and by ε·tan α for one tilted by α: what body y
    /// alone did, pitched.
    #[test]
    fn the_heading_hold_turns_a_small_correction_by_the_held_tilt_only() {
        let h = std::f64::consts::FRAC_PI_2;
        let n = Vector3::new(0.6, 0.8, 0.0);
        let mut pitched = 0.0f64;
        for att in [
            [0.0, 0.0, 0.3],
            [0.0, 0.8, 0.3],
            [0.6, 0.7, 2.0],
            [0.2, h, 0.0],
            [-2.4, -0.9, 1.0],
        ] {
            let q = orientation(att);
            let up = body_up(&q);
            let levelled = HeldDirection::default().follow(&Orientation::identity(), &up, 0.01);
            let body_y = held(Vector3::y(), up);
            let alpha = Vector3::y().dot(&up).abs().asin();
            for eps in [1e-3, 1e-4] {
                let minimal = correct(&q, &q.inverse_transform_vector(&(n * eps)));
                let turned = keep_heading(&q, &minimal, levelled).angle_to(&minimal);
                assert!(turned <= eps * eps, "{att:?} {eps}: {turned}");
                if alpha < 1.4 {
                    let turned = keep_heading(&q, &minimal, body_y).angle_to(&minimal);
                    assert!(
                        turned <= eps * alpha.tan() + eps * eps,
                        "{att:?} {eps}: {turned}"
                    );
                    pitched = pitched.max(turned / eps);
                }
            }
        }
        // Body y pitched does turn the heading at first order.
        assert!(pitched > 0.3, "{pitched}");
    }

    /// Gravity measured circling the true up direction (a vibration whose
    /// axes are out of phase) encloses a solid angle per turn, which
    /// minimal corrections at full gain turn into heading, turn after
    /// turn. Held, the heading stays within the circle's size, here on an
    /// IMU on its side, whose Euler yaw is undefined.
    #[test]
    fn circling_gravity_does_not_wind_up_the_heading() {
        let truth = orientation([0.3, std::f64::consts::FRAC_PI_2, 1.0]);
        let up = body_up(&truth);
        let u = up.cross(&Vector3::x()).normalize();
        let v = up.cross(&u);
        let radius = 0.05;
        let gravity = |k: usize| {
            let phase = k as f64 * std::f64::consts::TAU / 20.0;
            (up + (u * phase.cos() + v * phase.sin()) * radius) * 9.81
        };
        let (mut held_q, mut held, mut minimal) = (truth, HeldDirection::default(), truth);
        for k in 0..20_000 {
            let up = body_up(&held_q);
            held = held.follow(&Orientation::identity(), &up, 0.01);
            held_q = turn_toward(&held_q, &up, &gravity(k), 1.0, 1.0, held);
            let c = tilt_correction(&body_up(&minimal), &gravity(k), 1.0, 1.0);
            minimal = correct(&minimal, &c);
        }
        assert!(
            held_q.angle_to(&truth) < 2.0 * radius,
            "{}",
            held_q.angle_to(&truth)
        );
        let unheld = minimal.angle_to(&truth);
        assert!(unheld > 1.0, "the unheld walk: {unheld}");
    }

    /// Full gains put the up direction exactly on the measured one, at any
    /// attitude, pitch ±90° and roll ±180° included; the correction is
    /// always horizontal in nav, so it never turns the heading.
    #[test]
    fn full_correction_lands_on_the_measured_gravity_anywhere() {
        let h = std::f64::consts::FRAC_PI_2;
        let cases: [(Euler, Euler); 4] = [
            ([0.1, h, 0.3], [0.2, h - 0.05, 0.3]),
            ([3.1, 0.2, -1.0], [-3.1, 0.25, -1.0]),
            ([0.0, -h, 2.0], [0.3, -h + 0.1, 2.0]),
            ([2.0, 1.0, 0.0], [-2.5, -0.5, 1.0]),
        ];
        for (estimate, truth) in cases {
            let f = Vector3::from(specific_force_at_rest(truth, 9.8));
            let q = orientation(estimate);
            let c = tilt_correction(&body_up(&q), &f, 1.0, 1.0);
            let up = body_up(&correct(&q, &c));
            assert!(gravity_gap(&up, &f) < 1e-12, "{estimate:?}");
            assert!(
                (q * c).z.abs() < 1e-12,
                "correction not horizontal: {estimate:?}"
            );
            // Partial gains move part of the way, never past the measurement.
            let c = tilt_correction(&body_up(&q), &f, 0.25, 0.25);
            let gap = gravity_gap(&body_up(&correct(&q, &c)), &f);
            assert!(gap < gravity_gap(&body_up(&q), &f) && gap.is_finite());
        }
    }

    #[test]
    fn blending_takes_the_short_way_round() {
        let b = blend(3.1, -3.1, 0.5);
        assert!(
            angle_difference(b, std::f64::consts::PI).abs() < 1e-12,
            "{b}"
        );
        assert!((blend(0.1, 0.3, 0.5) - 0.2).abs() < 1e-15);
    }

    #[test]
    fn forward_vector_is_the_rotated_body_y_axis() {
        let f = rotation(ATT) * Vector3::y();
        let mine = forward(ATT[2], ATT[1]);
        for k in 0..3 {
            assert!((f[k] - mine[k]).abs() < 1e-15);
        }
    }

    #[test]
    fn specific_force_matches_the_design_formula() {
        let g = 9.81;
        let [r, p, _] = ATT;
        let f = specific_force_at_rest(ATT, g);
        let expected = [-g * r.sin() * p.cos(), g * p.sin(), g * r.cos() * p.cos()];
        for k in 0..3 {
            assert!((f[k] - expected[k]).abs() < 1e-12, "{f:?} {expected:?}");
        }
        let (roll, pitch) = accel_tilt(f[0], f[1], g, p);
        assert!((roll - r).abs() < 1e-12 && (pitch - p).abs() < 1e-12);
    }

    #[test]
    fn eq1_inverts_body_rates() {
        let rates = [0.03, -0.02, 0.5];
        let w = body_rates(ATT, rates);
        let back = euler_rates(ATT, w);
        for k in 0..3 {
            assert!((back[k] - rates[k]).abs() < 1e-14);
        }
    }

    /// Eq. 1 is the kinematics of R = Rz Rx Ry: the skew matrix R^T Ṙ holds
    /// the body rates.
    #[test]
    fn eq1_is_the_kinematics_of_the_rotation_sequence() {
        let rates = [0.03, -0.02, 0.5];
        let h = 1e-6;
        let ahead = [
            ATT[0] + rates[0] * h,
            ATT[1] + rates[1] * h,
            ATT[2] + rates[2] * h,
        ];
        let behind = [
            ATT[0] - rates[0] * h,
            ATT[1] - rates[1] * h,
            ATT[2] - rates[2] * h,
        ];
        let rdot = (rotation(ahead) - rotation(behind)) / (2.0 * h);
        let skew = rotation(ATT).transpose() * rdot;
        let w = [skew[(2, 1)], skew[(0, 2)], skew[(1, 0)]];
        let expected = body_rates(ATT, rates);
        for k in 0..3 {
            assert!((w[k] - expected[k]).abs() < 1e-8, "{w:?} {expected:?}");
        }
    }

    #[test]
    fn hand_values() {
        // Level and still: pure yaw rate passes straight through (Eq. 3).
        assert_eq!(
            euler_rates([0.0, 0.0, 1.0], [0.0, 0.0, 0.2]),
            [0.0, 0.0, 0.2]
        );
        // Pitched 30 deg, a body z rate splits into yaw (1/cos) and roll (-tan).
        let r = euler_rates([0.0, std::f64::consts::FRAC_PI_6, 0.0], [0.0, 0.0, 1.0]);
        assert!((r[2] - 1.0 / (3f64.sqrt() / 2.0)).abs() < 1e-12);
        assert!((r[0] + (1.0 / 3f64.sqrt())).abs() < 1e-12);
        assert_eq!(blend(1.0, 3.0, 0.25), 1.5);
        assert!((angle_difference(3.1, -3.1) - (6.2 - std::f64::consts::TAU)).abs() < 1e-12);
    }

    /// The split of the error rotation: inclination is the angle between
    /// the up directions, a turn about nav z is all heading, and neither
    /// changes when the body frame is turned (a mounting), pitch 90° too.
    #[test]
    fn attitude_error_splits_the_error_rotation() {
        let h = std::f64::consts::FRAC_PI_2;
        let mount = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 1.1)
            * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -0.4);
        for (truth, est) in [
            (ATT, [0.31, -0.18, 1.1]),
            ([0.3, h, 1.0], [0.25, h - 0.02, 1.3]),
            ([3.0, -1.2, -2.5], [-3.1, -1.25, -2.2]),
        ] {
            let (inc, head) = attitude_error(est, truth);
            let (qe, qt) = (orientation(est), orientation(truth));
            let between = body_up(&qe).angle(&body_up(&qt));
            assert!((inc - between).abs() < 1e-12, "{inc} {between}");
            // The same two attitudes of a body frame turned by `mount`.
            let turned = |q: Orientation| euler_of_orientation(&(q * mount.inverse()));
            let (inc2, head2) = attitude_error(turned(qe), turned(qt));
            assert!((inc2 - inc).abs() < 1e-9 && (head2 - head).abs() < 1e-9);
            // A pure turn about the vertical is heading error only.
            for d in [0.3, -2.0] {
                let yawed = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), d) * qt;
                let (inc, head) = attitude_error(euler_of_orientation(&yawed), truth);
                assert!(
                    inc < 1e-12 && (head - d).abs() < 1e-12,
                    "{truth:?} {d}: {inc} {head}"
                );
            }
        }
        // Level, the heading error is the difference of the yaws.
        let (inc, head) = attitude_error([0.0, 0.1, 0.5], [0.0, 0.0, 0.2]);
        assert!(
            (inc - 0.1).abs() < 1e-12 && (head - 0.3).abs() < 1e-12,
            "{inc} {head}"
        );
    }

    /// The remainder as `rem_euclid` defines it, wrapped into (-π, π].
    fn exact_wrap(d: f64) -> f64 {
        use std::f64::consts::{PI, TAU};
        let r = d.rem_euclid(TAU);
        if r > PI {
            r - TAU
        } else {
            r
        }
    }

    #[test]
    fn differences_past_a_turn_wrap_to_the_remainder() {
        use std::f64::consts::PI;
        // In range and one turn off the wrap is exact; over many turns (an
        // unwrapped truth yaw after hours of loops) within rounding of
        // `rem_euclid`'s, and always in range.
        for i in 0..20_000 {
            let d = -400.0 + 0.04 * i as f64 + 1e-7 * (i % 7) as f64;
            let (got, exact) = (angle_difference(d, 0.0), exact_wrap(d));
            assert!(got > -PI && got <= PI, "{d}: {got}");
            if d > -PI && d <= PI {
                assert_eq!(got.to_bits(), d.to_bits(), "{d}");
            } else if d.abs() < 3.0 * PI {
                // One turn off, exactly (Sterbenz: no rounding in d - 2π).
                let one_turn = d - std::f64::consts::TAU.copysign(d);
                assert_eq!(got.to_bits(), one_turn.to_bits(), "{d}");
            } else {
                assert!(
                    angle_difference(got, exact).abs() < 1e-12,
                    "{d}: {got} {exact}"
                );
            }
        }
        for d in [PI, -PI, 3.0 * PI, -3.0 * PI, 2.0 * PI, 999_999.9] {
            let got = angle_difference(d, 0.0);
            assert!(got > -PI && got <= PI, "{d}: {got}");
            assert!(
                angle_difference(got, exact_wrap(d)).abs() < 1e-9,
                "{d}: {got}"
            );
        }
        // Far out a rounded product is no use: the exact remainder, here
        // worked out in integers (2π is an integer times 2^-50).
        let tau_units = (std::f64::consts::TAU * 2f64.powi(50)) as u128;
        for n in [1_000_000u64, 123_456_789, 100_000_000_000_000_000] {
            let units = (u128::from(n) << 50) % tau_units;
            let r = units as f64 * 2f64.powi(-50);
            let exact = if r > PI { r - std::f64::consts::TAU } else { r };
            let got = angle_difference(n as f64, 0.0);
            assert_eq!(got.to_bits(), exact.to_bits(), "{n}: {got} {exact}");
        }
        for d in [-1e300, f64::MAX] {
            let got = angle_difference(d, 0.0);
            assert!(got > -PI && got <= PI, "{d}: {got}");
        }
        assert!(angle_difference(f64::INFINITY, 0.0).is_nan());
        assert!(angle_difference(f64::NAN, 0.0).is_nan());
    }
}
