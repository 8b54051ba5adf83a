//! Track alignment (paper Section 2.1): tangent run-in, transition curve with curvature and
//! superelevation linear in distance, circular curve of radius R_0. For any distance `s` along
//! the track it gives the curvature 1/R and its rate, the superelevation (cant) angle phi_se with
//! its first and second derivatives, and the motion of the *track frame* that each vehicle body
//! rides in (Eqs. 1–13): its yaw rate v/R, yaw acceleration v d(1/R)/dt, roll rate and roll
//! acceleration of the cant, and the acceleration of its origin (centripetal v^2/R, and the rise of
//! the track centre line as the outer rail is raised).
//!
//! Conventions (docs/model.md, "Coordinates and conventions"): x forward along the track, y lateral
//! positive to the right, z vertical positive down; angles right-handed about x (roll), y (pitch),
//! z (yaw). A curve to the right has positive curvature (centre at +y) and positive phi_se (the
//! left, outer rail is high: the track plane is rolled right side down).
//!
//! The track frame at distance s: origin on the track centre line midway between the nominal
//! contact points of the two rails, at rail level; x tangent to the (horizontal) centre line,
//! y in the canted track plane, z normal to it. The cant is made by raising the outer rail by h
//! with the inner rail kept at its level, so the frame origin rises by h / 2 and the frame rolls by
//! phi_se with sin phi_se = h / (2 a_0), 2 a_0 being the distance between the contact points over
//! which h is measured (`cant_base`).
//!
//! Ramp ends: the paper's ramps are linear, so d2(phi_se)/ds2 is a delta at their ends. Each end
//! is rounded over `curve.ramp_rounding` by a parabolic blend centred on it (the linear ramp is
//! unchanged outside the blends and its total change is kept), which keeps phi_se, its slope and
//! the curvature's slope continuous and d2(phi_se)/ds2 finite. With a zero rounding the ends are
//! sharp and the delta is ignored (derivatives are those of the linear pieces).

use crate::scenario::{Curve, Scenario};
use crate::ScenarioError;

/// Part of the alignment a point lies in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Zone {
    /// Straight track before the transition (s < tangent length).
    Tangent,
    /// Transition curve: curvature and superelevation ramp linearly from zero.
    Transition,
    /// Circular curve of radius R_0 with the full superelevation (and beyond its end).
    Circular,
}

impl Zone {
    /// The zone's name as used in result files.
    pub fn name(&self) -> &'static str {
        match self {
            Zone::Tangent => "tangent",
            Zone::Transition => "transition",
            Zone::Circular => "circular",
        }
    }
}

/// The alignment and the motion of the track frame at one distance along the track.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlignmentPoint {
    /// Distance along the track centre line from the start of the tangent, m.
    pub s: f64,
    /// Tangent, transition or circular curve.
    pub zone: Zone,
    /// Curvature 1/R, 1/m, signed: positive for a curve to the right (centre at +y).
    pub curvature: f64,
    /// d(1/R)/ds, 1/m^2.
    pub curvature_rate: f64,
    /// Heading of the track tangent from the initial tangent, rad (yaw, positive to the right).
    pub heading: f64,
    /// Superelevation: height of the outer rail above the inner one, m (always >= 0).
    pub superelevation: f64,
    /// phi_se, the roll of the track plane, rad, signed as the curvature (sin phi_se = h / (2 a_0)).
    pub phi_se: f64,
    /// d(phi_se)/ds, rad/m.
    pub dphi_se_ds: f64,
    /// d2(phi_se)/ds2, rad/m^2 (finite thanks to the ramp rounding; see the module doc).
    pub d2phi_se_ds2: f64,
    /// sin(phi_se), -.
    pub sin_phi: f64,
    /// cos(phi_se), -.
    pub cos_phi: f64,
    /// Rise of the track frame origin (centre line) above the level of the inner rail, m (h / 2).
    pub rise: f64,
    /// d(rise)/ds, -.
    pub drise_ds: f64,
    /// d2(rise)/ds2, 1/m.
    pub d2rise_ds2: f64,
    /// Yaw rate of the track frame v / R, rad/s.
    pub yaw_rate: f64,
    /// Yaw acceleration of the track frame v d(1/R)/dt = v^2 d(1/R)/ds, rad/s^2 (Eqs. 8, 12).
    pub yaw_acceleration: f64,
    /// Roll rate of the track frame d(phi_se)/dt = v d(phi_se)/ds, rad/s (Eq. 12).
    pub roll_rate: f64,
    /// Roll acceleration of the track frame d2(phi_se)/dt2 = v^2 d2(phi_se)/ds2, rad/s^2 (Eqs. 1–11).
    pub roll_acceleration: f64,
    /// Acceleration of the frame origin along the frame's y axis (centripetal v^2/R cos phi_se and the
    /// rise), m/s^2. Gravity not included.
    pub frame_acc_lateral: f64,
    /// Acceleration of the frame origin along the frame's z axis (-v^2/R sin phi_se and the rise),
    /// m/s^2. Gravity not included.
    pub frame_acc_vertical: f64,
    /// Gravity along the frame's y axis, g sin phi_se, m/s^2.
    pub gravity_lateral: f64,
    /// Gravity along the frame's z axis, g cos phi_se, m/s^2.
    pub gravity_vertical: f64,
    /// Lateral acceleration not compensated by the cant, v^2/R cos phi_se - g sin phi_se, m/s^2,
    /// signed along +y (positive on a right curve run faster than its balance speed).
    pub uncompensated_acc: f64,
    /// Cant deficiency, 2 a_0 * uncompensated_acc / g, m, positive when the cant is too small for
    /// the speed (on either hand of curve), negative for a cant excess.
    pub cant_deficiency: f64,
}

/// Where the track frame of one body (a wheelset) lies relative to the track frame of another
/// (the bogie), in the axes of the latter: first order in the roll and yaw differences, exact in
/// the horizontal geometry. Needed because the suspension between bodies at different distances
/// along a curve sees the difference of their frames: the wheelsets of a bogie on a curve are
/// yawed by +-l_t/R and shifted l_t^2/(2R) towards the centre relative to the bogie's tangent.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct FrameOffset {
    /// Longitudinal position of the other frame's origin, m (about +-l_t).
    pub dx: f64,
    /// Lateral position of the other frame's origin, m.
    pub dy: f64,
    /// Vertical position of the other frame's origin (down positive), m.
    pub dz: f64,
    /// Roll of the other frame (about this frame's x axis), rad.
    pub droll: f64,
    /// Pitch of the other frame (about this frame's y axis), rad: the heading difference about the
    /// vertical seen in the canted frame has a component dheading sin(phi_se) about y.
    pub dpitch: f64,
    /// Yaw of the other frame about this frame's z axis (track-plane normal), rad:
    /// dheading cos(phi_se).
    pub dyaw: f64,
    /// Rates of the five quantities above, m/s and rad/s.
    pub dx_rate: f64,
    pub dy_rate: f64,
    pub dz_rate: f64,
    pub droll_rate: f64,
    pub dyaw_rate: f64,
}

/// The alignment at every body of the half car: what `Vehicle::accelerations` needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyAlignment {
    /// At the car body centre (the half car sits over its bogie: the same distance as the bogie).
    pub car: AlignmentPoint,
    /// At the bogie centre.
    pub bogie: AlignmentPoint,
    /// At wheelset 1 (leading, s_bogie + l_t) and 2 (trailing, s_bogie - l_t).
    pub wheelset: [AlignmentPoint; 2],
    /// The frames of wheelsets 1 and 2 relative to the bogie's frame.
    pub wheelset_offset: [FrameOffset; 2],
}

/// Track alignment built once from the scenario's `[curve]` section.
#[derive(Clone, Debug)]
pub struct Alignment {
    /// Start of the transition (= tangent length), m.
    s1: f64,
    /// End of the transition, start of the circular curve, m.
    s2: f64,
    /// Total length: tangent + transition + circular, m.
    total: f64,
    /// Rounding length of the ramp ends, m.
    rounding: f64,
    /// +1 for a curve to the right, -1 to the left.
    hand: f64,
    /// 1/R_0, 1/m.
    k0: f64,
    /// Full superelevation h_0, m.
    h0: f64,
    /// Distance 2 a_0 over which the superelevation is measured, m.
    cant_base: f64,
    /// Running speed v, m/s.
    speed: f64,
    /// Gravity g, m/s^2.
    gravity: f64,
}

/// The rounded ramp rho(u) = max(u, 0) with its corner replaced by a parabola on |u| < L/2, and
/// its integral and two derivatives: (P, rho, rho', rho'').
#[inline]
fn rounded_ramp(u: f64, l: f64) -> (f64, f64, f64, f64) {
    let b = 0.5 * l;
    if l > 0.0 && u.abs() < b {
        let w = u + b;
        (w * w * w / (6.0 * l), w * w / (2.0 * l), w / l, 1.0 / l)
    } else if u > 0.0 {
        (0.5 * u * u + l * l / 24.0, u, 1.0, 0.0)
    } else {
        (0.0, 0.0, 0.0, 0.0)
    }
}

impl Alignment {
    /// The alignment of `curve`, run at `speed` (m/s) under `gravity` (m/s^2), with the
    /// superelevation measured over `cant_base` (m; the distance 2 a_0 between the nominal contact
    /// points, see docs/model.md "Alignment").
    pub fn new(
        curve: &Curve,
        speed: f64,
        gravity: f64,
        cant_base: f64,
    ) -> Result<Self, ScenarioError> {
        let hand = match curve.direction.as_str() {
            "right" => 1.0,
            "left" => -1.0,
            other => {
                return Err(ScenarioError::value(
                    "curve.direction",
                    &format!("\"{other}\""),
                    "-",
                    "must be one of \"right\", \"left\"",
                ))
            }
        };
        let pos = |key: &str, x: f64, unit: &str| -> Result<(), ScenarioError> {
            if x.is_finite() && x >= 0.0 {
                Ok(())
            } else {
                Err(ScenarioError::value(
                    key,
                    &format!("{x}"),
                    unit,
                    "must be >= 0",
                ))
            }
        };
        pos("curve.tangent_length", curve.tangent_length, "m")?;
        pos("curve.transition_length", curve.transition_length, "m")?;
        pos("curve.circular_length", curve.circular_length, "m")?;
        pos("curve.superelevation", curve.superelevation, "m")?;
        pos("curve.ramp_rounding", curve.ramp_rounding, "m")?;
        if !(curve.radius.is_finite() && curve.radius > 0.0) {
            return Err(ScenarioError::value(
                "curve.radius",
                &format!("{}", curve.radius),
                "m",
                "must be > 0",
            ));
        }
        if !(cant_base.is_finite() && cant_base > 0.0) {
            return Err(ScenarioError::value(
                "vehicle.half_rolling_circle_distance",
                &format!("{}", cant_base / 2.0),
                "m",
                "must be > 0",
            ));
        }
        if curve.superelevation >= cant_base {
            return Err(ScenarioError::value(
                "curve.superelevation",
                &format!("{}", curve.superelevation),
                "m",
                &format!("must be less than the distance 2 a_0 = {cant_base} m over which it is measured"),
            ));
        }
        if !(speed.is_finite() && speed > 0.0) {
            return Err(ScenarioError::value(
                "operation.speed",
                &format!("{speed}"),
                "m/s",
                "must be > 0",
            ));
        }
        if !(gravity.is_finite() && gravity > 0.0) {
            return Err(ScenarioError::value(
                "operation.gravity",
                &format!("{gravity}"),
                "m/s^2",
                "must be > 0",
            ));
        }
        let s1 = curve.tangent_length;
        let s2 = s1 + curve.transition_length;
        Ok(Self {
            s1,
            s2,
            total: s2 + curve.circular_length,
            rounding: curve.ramp_rounding,
            hand,
            k0: 1.0 / curve.radius,
            h0: curve.superelevation,
            cant_base,
            speed,
            gravity,
        })
    }

    /// The alignment of a scenario: its `[curve]`, its speed and gravity, the superelevation
    /// measured over 2 a_0 (`vehicle.half_rolling_circle_distance`).
    pub fn from_scenario(sc: &Scenario) -> Result<Self, ScenarioError> {
        Self::new(
            &sc.curve,
            sc.operation.speed,
            sc.operation.gravity,
            2.0 * sc.vehicle.half_rolling_circle_distance,
        )
    }

    /// Total length of the alignment (tangent + transition + circular), m. Beyond it the circular
    /// curve continues; before s = 0 the tangent does.
    pub fn total_length(&self) -> f64 {
        self.total
    }

    /// Start and end of the transition curve, m from the start of the tangent.
    pub fn transition_bounds(&self) -> (f64, f64) {
        (self.s1, self.s2)
    }

    /// The running speed the time derivatives are taken at, m/s.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// The zone s lies in.
    pub fn zone(&self, s: f64) -> Zone {
        if s < self.s1 {
            Zone::Tangent
        } else if s < self.s2 {
            Zone::Transition
        } else {
            Zone::Circular
        }
    }

    /// The ramp shape f(s) from 0 (tangent) to 1 (circular curve), with its integral and two
    /// derivatives: (F, f, f', f''). Curvature = hand k0 f, superelevation = h0 f.
    #[inline]
    fn ramp(&self, s: f64) -> (f64, f64, f64, f64) {
        let lt = self.s2 - self.s1;
        if lt <= 0.0 {
            // No transition: curvature and cant jump at s1 (their delta derivatives are ignored).
            return if s >= self.s1 {
                (s - self.s1, 1.0, 0.0, 0.0)
            } else {
                (0.0, 0.0, 0.0, 0.0)
            };
        }
        let m = 1.0 / lt;
        let a = rounded_ramp(s - self.s1, self.rounding);
        let b = rounded_ramp(s - self.s2, self.rounding);
        (
            m * (a.0 - b.0),
            m * (a.1 - b.1),
            m * (a.2 - b.2),
            m * (a.3 - b.3),
        )
    }

    /// Heading of the tangent at s, rad (integral of the curvature).
    #[inline]
    fn heading(&self, s: f64) -> f64 {
        self.hand * self.k0 * self.ramp(s).0
    }

    /// The alignment and the track frame's motion at distance s (m from the start of the tangent).
    pub fn at(&self, s: f64) -> AlignmentPoint {
        let (big_f, f, df, d2f) = self.ramp(s);
        let v = self.speed;
        let hand = self.hand;
        let curvature = hand * self.k0 * f;
        let curvature_rate = hand * self.k0 * df;
        let h = self.h0 * f;
        let u = h / self.cant_base;
        let du = self.h0 * df / self.cant_base;
        let d2u = self.h0 * d2f / self.cant_base;
        let cos_abs = (1.0 - u * u).sqrt();
        let phi_abs = u.asin();
        let dphi_abs = du / cos_abs;
        let d2phi_abs = d2u / cos_abs + u * du * du / (cos_abs * cos_abs * cos_abs);
        let phi_se = hand * phi_abs;
        let sin_phi = hand * u;
        let cos_phi = cos_abs;
        let rise = 0.5 * h;
        let drise = 0.5 * self.h0 * df;
        let d2rise = 0.5 * self.h0 * d2f;
        // Origin acceleration in ground axes: horizontal towards +y_h (v^2 k) and vertical, down
        // positive (the rise is upward: -v^2 rise''); then projected on the rolled frame axes
        // y' = cos y_h + sin Z, z' = -sin y_h + cos Z.
        let a_h = v * v * curvature;
        let a_zg = -v * v * d2rise;
        let frame_acc_lateral = cos_phi * a_h + sin_phi * a_zg;
        let frame_acc_vertical = -sin_phi * a_h + cos_phi * a_zg;
        let gravity_lateral = self.gravity * sin_phi;
        let gravity_vertical = self.gravity * cos_phi;
        let uncompensated_acc = v * v * curvature * cos_phi - gravity_lateral;
        let sense = if curvature != 0.0 { hand } else { 0.0 };
        AlignmentPoint {
            s,
            zone: self.zone(s),
            curvature,
            curvature_rate,
            heading: hand * self.k0 * big_f,
            superelevation: h,
            phi_se,
            dphi_se_ds: hand * dphi_abs,
            d2phi_se_ds2: hand * d2phi_abs,
            sin_phi,
            cos_phi,
            rise,
            drise_ds: drise,
            d2rise_ds2: d2rise,
            yaw_rate: v * curvature,
            yaw_acceleration: v * v * curvature_rate,
            roll_rate: v * hand * dphi_abs,
            roll_acceleration: v * v * hand * d2phi_abs,
            frame_acc_lateral,
            frame_acc_vertical,
            gravity_lateral,
            gravity_vertical,
            uncompensated_acc,
            cant_deficiency: sense * self.cant_base * uncompensated_acc / self.gravity,
        }
    }

    /// The track frame at `s_to` seen from the track frame at `s_from` (module doc; FrameOffset).
    /// The horizontal offsets are integrals of cos and sin of the heading difference, by Simpson's
    /// rule on 8 intervals (the heading is a smooth quadratic or cubic in s: error below 1e-12 m
    /// for bogie-sized distances).
    pub fn frame_offset(&self, s_from: f64, s_to: f64) -> FrameOffset {
        self.offset_between(&self.at(s_from), &self.at(s_to))
    }

    /// `frame_offset` for two points already evaluated.
    fn offset_between(&self, from: &AlignmentPoint, to: &AlignmentPoint) -> FrameOffset {
        let (s_from, s_to) = (from.s, to.s);
        let ds = s_to - s_from;
        const N: usize = 8;
        let h = ds / N as f64;
        let (mut cx, mut sy) = (0.0, 0.0);
        for k in 0..=N {
            let w = if k == 0 || k == N {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let dth = self.heading(s_from + k as f64 * h) - from.heading;
            cx += w * dth.cos();
            sy += w * dth.sin();
        }
        let x = cx * h / 3.0;
        let e = sy * h / 3.0;
        let v = self.speed;
        let dhead = to.heading - from.heading;
        // Time derivatives at fixed separation, both frames moving at v.
        let x_rate = v * ((dhead.cos() - 1.0) + from.curvature * e);
        let e_rate = v * (dhead.sin() - from.curvature * x);
        let dhead_rate = to.yaw_rate - from.yaw_rate;
        // Vertical (down positive) offset of the origins in ground axes and its rate.
        let dz0 = -(to.rise - from.rise);
        let dz0_rate = -v * (to.drise_ds - from.drise_ds);
        let (s, c) = (from.sin_phi, from.cos_phi);
        let dy = c * e + s * dz0;
        let dz = -s * e + c * dz0;
        FrameOffset {
            dx: x,
            dy,
            dz,
            droll: to.phi_se - from.phi_se,
            dpitch: dhead * s,
            dyaw: dhead * c,
            dx_rate: x_rate,
            dy_rate: c * e_rate + s * dz0_rate + from.roll_rate * dz,
            dz_rate: -s * e_rate + c * dz0_rate - from.roll_rate * dy,
            droll_rate: to.roll_rate - from.roll_rate,
            dyaw_rate: dhead_rate * c - dhead * s * from.roll_rate,
        }
    }

    /// The alignment at every body of the half car with its bogie centre at `s_bogie` (m): the car
    /// body over the bogie, wheelset 1 at s_bogie + l_t, wheelset 2 at s_bogie - l_t.
    pub fn bodies(&self, s_bogie: f64, half_wheelbase: f64) -> BodyAlignment {
        let bogie = self.at(s_bogie);
        let w = [
            self.at(s_bogie + half_wheelbase),
            self.at(s_bogie - half_wheelbase),
        ];
        BodyAlignment {
            car: bogie,
            bogie,
            wheelset: w,
            wheelset_offset: [
                self.offset_between(&bogie, &w[0]),
                self.offset_between(&bogie, &w[1]),
            ],
        }
    }
}

impl BodyAlignment {
    /// Straight level track (every body on the tangent), wheelsets at +-`half_wheelbase`, speed v.
    pub fn straight(speed: f64, gravity: f64, half_wheelbase: f64) -> Self {
        // A tangent that never ends (no validation needed: nothing here can be out of range).
        let al = Alignment {
            s1: 1e300,
            s2: 1e300,
            total: 1e300,
            rounding: 0.0,
            hand: 1.0,
            k0: 0.0,
            h0: 0.0,
            cant_base: 1.0,
            speed,
            gravity,
        };
        al.bodies(0.0, half_wheelbase)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn default_alignment() -> Alignment {
        Alignment::from_scenario(&Scenario::default()).unwrap()
    }

    fn sharp(rounding: f64) -> Alignment {
        let mut sc = Scenario::default();
        sc.curve.ramp_rounding = rounding;
        Alignment::from_scenario(&sc).unwrap()
    }

    /// Paper Section 2.1: 10 m tangent (our run-in) + 80 m transition + 100 m circular curve.
    #[test]
    fn total_length_and_zones_of_the_paper_alignment() {
        let al = default_alignment();
        assert_eq!(al.total_length(), 190.0);
        assert_eq!(al.transition_bounds(), (10.0, 90.0));
        assert_eq!(al.at(5.0).zone, Zone::Tangent);
        assert_eq!(al.at(50.0).zone, Zone::Transition);
        assert_eq!(al.at(150.0).zone, Zone::Circular);
    }

    /// Exact values on the linear ramps and the circle: k = s'/(L R_0), h = h_0 s'/L,
    /// sin phi = h / (2 a_0), 2 a_0 = 1.493 m (Table 2).
    #[test]
    fn exact_values_on_the_ramps_and_the_circle() {
        let al = default_alignment();
        let base = 2.0 * 0.7465;
        for &(s, frac) in &[(10.0 + 20.0, 0.25), (50.0, 0.5), (10.0 + 70.0, 0.875)] {
            let p = al.at(s);
            assert!(
                (p.curvature - frac / 300.0).abs() < 1e-15,
                "{s}: {}",
                p.curvature
            );
            assert!((p.curvature_rate - 1.0 / (80.0 * 300.0)).abs() < 1e-15);
            assert!((p.superelevation - 0.1 * frac).abs() < 1e-15);
            assert!((p.phi_se - (0.1 * frac / base).asin()).abs() < 1e-15);
            let dphi = 0.1 / 80.0 / base / (1.0 - (0.1 * frac / base).powi(2)).sqrt();
            assert!((p.dphi_se_ds - dphi).abs() < 1e-15);
            // Heading: integral of the curvature, exact for the rounded ramp too (equal areas).
            let th =
                (s - 10.0).powi(2) / (2.0 * 80.0 * 300.0) + 2.0f64.powi(2) / (24.0 * 80.0 * 300.0);
            assert!((p.heading - th).abs() < 1e-14, "{} {}", p.heading, th);
        }
        let p = al.at(140.0);
        assert_eq!(p.curvature, 1.0 / 300.0);
        assert_eq!(p.curvature_rate, 0.0);
        assert!((p.phi_se - (0.1f64 / base).asin()).abs() < 1e-15);
        assert!((p.phi_se - 0.067_029).abs() < 1e-6);
        assert_eq!(p.d2phi_se_ds2, 0.0);
        let v = 80.0 / 3.6;
        assert!(
            (p.uncompensated_acc - (v * v / 300.0 * p.cos_phi - 9.81 * p.sin_phi)).abs() < 1e-14
        );
        // 0.986 m/s^2 not compensated, cant deficiency ~150 mm (equilibrium cant 11.8 v^2/R = 252 mm).
        assert!(
            (p.uncompensated_acc - 0.9856).abs() < 1e-3,
            "{}",
            p.uncompensated_acc
        );
        assert!(
            (p.cant_deficiency - 0.150).abs() < 1e-3,
            "{}",
            p.cant_deficiency
        );
        let t = al.at(3.0);
        assert_eq!(
            (t.curvature, t.phi_se, t.heading, t.superelevation),
            (0.0, 0.0, 0.0, 0.0)
        );
    }

    /// Continuity: no jumps in curvature, phi_se or their slopes (the rounding makes the slopes
    /// continuous); the rounding keeps the total change of slope (integral of phi'' = phi' jump).
    #[test]
    fn continuity_and_rounding_preserve_the_ramp() {
        let al = default_alignment();
        let ds = 1e-3;
        let mut prev = al.at(0.0);
        let (mut int_k, mut int_phi2) = (0.0, 0.0);
        let mut s = 0.0;
        for n in 1..=190_000 {
            s = n as f64 * ds;
            let p = al.at(s);
            assert!((p.curvature - prev.curvature).abs() <= 1.01 * ds / (80.0 * 300.0));
            assert!((p.phi_se - prev.phi_se).abs() <= 1.01 * ds * 0.1 / 80.0 / 1.49);
            assert!(
                (p.curvature_rate - prev.curvature_rate).abs() <= 1.01 * ds / (80.0 * 300.0) / 2.0
            );
            assert!((p.dphi_se_ds - prev.dphi_se_ds).abs() < 1e-6);
            int_k += 0.5 * (p.curvature + prev.curvature) * ds;
            int_phi2 += 0.5 * (p.d2phi_se_ds2 + prev.d2phi_se_ds2) * ds;
            prev = p;
        }
        assert!(
            (int_k - al.at(s).heading).abs() < 1e-9,
            "{int_k} {}",
            al.at(s).heading
        );
        // phi' rises from 0 and falls back to 0 (apart from the small nonlinearity of asin).
        assert!(int_phi2.abs() < 1e-6, "{int_phi2}");
        let mid = al.at(10.0);
        assert!(
            (mid.d2phi_se_ds2 - 0.1 / 80.0 / 1.493 / 2.0).abs() < 1e-9,
            "{}",
            mid.d2phi_se_ds2
        );
        // With sharp ends the second derivative is zero everywhere (the delta ignored).
        let sh = sharp(0.0);
        assert_eq!(sh.at(10.0).d2phi_se_ds2, 0.0);
        assert!((sh.at(10.0 + 1e-9).dphi_se_ds - 0.1 / 80.0 / 1.493).abs() < 1e-6);
    }

    /// A left curve mirrors a right one.
    #[test]
    fn left_curve_is_the_mirror_image() {
        let mut sc = Scenario::default();
        sc.curve.direction = "left".into();
        let l = Alignment::from_scenario(&sc).unwrap();
        let r = default_alignment();
        for &s in &[5.0, 11.0, 40.0, 89.5, 120.0] {
            let (a, b) = (l.at(s), r.at(s));
            assert_eq!(a.curvature, -b.curvature);
            assert_eq!(a.phi_se, -b.phi_se);
            assert_eq!(a.frame_acc_lateral, -b.frame_acc_lateral);
            assert_eq!(a.frame_acc_vertical, b.frame_acc_vertical);
            assert_eq!(a.cant_deficiency, b.cant_deficiency);
            assert_eq!(a.rise, b.rise);
        }
    }

    /// On the circle, the frame 1.2 m ahead is yawed by l/R and lies R (1 - cos(l/R)) towards the
    /// centre, R sin(l/R) ahead (exact circle geometry).
    #[test]
    fn frame_offset_on_the_circle_is_the_chord_geometry() {
        let al = default_alignment();
        let (r, l) = (300.0, 1.2);
        for &sign in &[1.0, -1.0] {
            let o = al.frame_offset(150.0, 150.0 + sign * l);
            let (c, s) = (al.at(150.0).cos_phi, al.at(150.0).sin_phi);
            assert!((o.dyaw - sign * c * l / r).abs() < 1e-15);
            assert!((o.dpitch - sign * s * l / r).abs() < 1e-15);
            let e = r * (1.0 - (l / r).cos());
            assert!((o.dx - sign * r * (l / r).sin()).abs() < 1e-12);
            assert!((o.dy - c * e).abs() < 1e-12, "{} {}", o.dy, c * e);
            assert!((o.dz + s * e).abs() < 1e-12);
            assert_eq!(o.droll, 0.0);
            assert!(o.dyaw_rate.abs() < 1e-15 && o.dy_rate.abs() < 1e-12);
        }
        // In the transition the yaw offset grows: its rate is v (k_to - k_from) = v l / (L R).
        let o = al.frame_offset(50.0, 51.2);
        let p = al.at(50.0);
        let want = al.speed() * 1.2 / (80.0 * 300.0) * p.cos_phi
            - (al.at(51.2).heading - p.heading) * p.sin_phi * p.roll_rate;
        assert!((o.dyaw_rate - want).abs() < 1e-15);
        assert!((o.droll - (al.at(51.2).phi_se - al.at(50.0).phi_se)).abs() < 1e-15);
    }

    /// The rise of the centre line is h / 2 (rotation about the inner rail) and the frame origin's
    /// vertical acceleration on the rounded ramp end is -v^2 h_0 / (2 L_t L_r) cos phi.
    #[test]
    fn rise_of_the_centre_line() {
        let al = default_alignment();
        let p = al.at(120.0);
        assert!((p.rise - 0.05).abs() < 1e-15);
        let q = al.at(10.0);
        let v = al.speed();
        assert!(
            (q.frame_acc_vertical
                - (-v * v * 0.1 / (2.0 * 80.0 * 2.0) * q.cos_phi
                    - v * v * q.curvature * q.sin_phi))
                .abs()
                < 1e-12
        );
    }

    #[test]
    fn bad_input_is_named() {
        let c = Curve {
            direction: "up".into(),
            ..Curve::default()
        };
        let e = Alignment::new(&c, 20.0, 9.81, 1.493).unwrap_err();
        assert_eq!(e.key, "curve.direction");
        let c = Curve {
            superelevation: 1.6,
            ..Curve::default()
        };
        let e = Alignment::new(&c, 20.0, 9.81, 1.493).unwrap_err();
        assert_eq!(e.key, "curve.superelevation");
        assert!(e.message.contains("1.493"), "{}", e.message);
    }
}
