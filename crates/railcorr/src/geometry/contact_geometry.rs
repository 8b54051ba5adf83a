//! Contact geometry of a wheelset on its two rails, from the wheel and rail profiles (not a
//! cone): contact points, rolling radii, contact angles, principal curvatures, Hertz semi-axes
//! and normal gaps, for a lateral shift, yaw and roll of the wheelset; the "rigid" contact
//! constraint (roll and vertical position such that both wheels touch); and a table over
//! (lateral shift, yaw) for the time loop.
//!
//! Frames (SI units): track frame x forward, y to the RIGHT, z DOWN, origin on the track centre
//! line at the level of the rail tops. Wheelset centre at (0, y, z); roll `phi` about x
//! (positive: right wheel down), yaw `psi` about z (positive: nose turning right). Wheels and
//! rails: "left" (y < 0) and "right" (y > 0). In the default right-hand curve the left rail is
//! the high rail (wheels 1, 3 of the paper).
//!
//! Method (see `docs/model.md`, "Contact geometry"): the rail is prismatic along x, so a wheel
//! touches it where the wheel's surface normal has no x component. For a wheel of revolution
//! with profile radius r(u) this gives, on each circle of the profile, one point (angle
//! `cos(theta - theta0) = -r' cos(phi) sin(psi) / rho`), the "contact locus"; projected along x
//! on the (y, z) plane it is the silhouette of the yawed, rolled wheel. The vertical gap
//! `g = z_rail(Y) - Z_wheel` between the rail profile and the silhouette is minimised over the
//! wheel profile; at a minimum both have the same slope, which makes it the contact point
//! exactly (for rigid bodies). Each wheel has two candidate points: the minimum over the tread
//! zone and the minimum over the flange zone of the wheel profile (split where the wheel slope
//! first reaches 45 degrees); both are reported with their normal gaps, so the dynamics loads
//! each by its own Hertz spring (Eq. 19) and a two-point (tread + flange) contact is carried as
//! two contacts.

use crate::geometry::profiles::{Profile, ProfileError, ProfileKind};
use crate::rolling_contact::hertz;
use crate::Scenario;
use rayon::prelude::*;
use std::sync::Mutex;

/// Gauge is measured this far below the rail top (EN 13848-1; the benchmark's 14 mm).
pub const GAUGE_MEASURING_DEPTH: f64 = 0.014;
/// Lateral relative curvature floor, 1/m, for near-conformal contact (flange root), where the
/// sum of wheel and rail lateral curvatures is <= 0 and Hertz does not apply (see model.md).
pub const MIN_LATERAL_CURVATURE: f64 = 0.5;
/// Kalker's table covers a/b in [0.1, 10]; ellipses beyond are clamped to it for the coefficients.
const KALKER_RATIO_RANGE: (f64, f64) = (0.1, 10.0);
/// Step of the coarse search along the wheel profile (arc length), m.
const COARSE_STEP: f64 = 0.25e-3;

crate::error::input_error!(
    /// A contact geometry that cannot be set up or solved.
    GeometryError
);

impl From<ProfileError> for GeometryError {
    fn from(e: ProfileError) -> Self {
        Self { message: e.message }
    }
}

fn gerr(message: String) -> GeometryError {
    GeometryError { message }
}

/// One candidate contact point of a wheel on its rail. Lateral coordinates on the profiles are
/// in each profile's own frame (flange / gauge side negative, for both sides).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactPoint {
    /// Normal gap (undeformed distance along the contact normal), m; 0 at the rigid contact,
    /// negative = interpenetration.
    pub gap: f64,
    /// Lateral coordinate of the point on the wheel profile, m.
    pub wheel_y: f64,
    /// Lateral coordinate of the point on the rail profile (after inclination), m.
    pub rail_y: f64,
    /// Lateral position in the track frame (y right), m.
    pub track_y: f64,
    /// Vertical position in the track frame (z down, 0 = rail top level), m.
    pub track_z: f64,
    /// Longitudinal position ahead of the axle (non-zero with yaw), m.
    pub x: f64,
    /// Rolling radius: distance of the point from the axle, m.
    pub rolling_radius: f64,
    /// Contact angle, rad: angle of the common tangent to the horizontal, positive when the rail
    /// normal leans towards the track centre (flange side); the normal force on the wheel is
    /// `P (cos delta)` up and `P sin delta` towards the track centre (Eq. 20, Fig. 5).
    pub contact_angle: f64,
    /// Principal curvature of the wheel in the rolling direction, `cos(delta_w)/r`, 1/m.
    pub curv_wheel_x: f64,
    /// Lateral curvature of the wheel profile, 1/m (convex positive, concave tread negative).
    pub curv_wheel_y: f64,
    /// Lateral curvature of the rail profile, 1/m (convex positive); the rail is straight along x.
    pub curv_rail_y: f64,
    /// Hertz semi-axis along x at 1 N, m N^(-1/3): `a = a_unit N^(1/3)`.
    pub a_unit: f64,
    /// Hertz semi-axis across at 1 N, m N^(-1/3).
    pub b_unit: f64,
    /// Hertz constant `C_H` with `N = C_H delta^1.5`, N/m^1.5 (from the curvatures, `crate::rolling_contact::hertz`).
    pub hertz_constant: f64,
    /// Kalker's coefficients C11, C22, C23, C33 at this point's a/b (clamped to [0.1, 10]).
    pub kalker: [f64; 4],
}

const POINT_FIELDS: usize = 18;

impl ContactPoint {
    /// Hertz semi-axes (a, b), m, under the normal load `normal_load` (N, >= 0).
    #[inline]
    pub fn semi_axes(&self, normal_load: f64) -> (f64, f64) {
        let c = normal_load.max(0.0).cbrt();
        (self.a_unit * c, self.b_unit * c)
    }

    fn from_array(v: &[f64]) -> Self {
        ContactPoint {
            gap: v[0],
            wheel_y: v[1],
            rail_y: v[2],
            track_y: v[3],
            track_z: v[4],
            x: v[5],
            rolling_radius: v[6],
            contact_angle: v[7],
            curv_wheel_x: v[8],
            curv_wheel_y: v[9],
            curv_rail_y: v[10],
            a_unit: v[11],
            b_unit: v[12],
            hertz_constant: v[13],
            kalker: [v[14], v[15], v[16], v[17]],
        }
    }

    fn to_array(self) -> [f64; POINT_FIELDS] {
        let k = self.kalker;
        [
            self.gap,
            self.wheel_y,
            self.rail_y,
            self.track_y,
            self.track_z,
            self.x,
            self.rolling_radius,
            self.contact_angle,
            self.curv_wheel_x,
            self.curv_wheel_y,
            self.curv_rail_y,
            self.a_unit,
            self.b_unit,
            self.hertz_constant,
            k[0],
            k[1],
            k[2],
            k[3],
        ]
    }
}

/// The two candidate points of one wheel.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelContact {
    /// Minimum-gap point on the tread zone of the wheel profile.
    pub tread: ContactPoint,
    /// Minimum-gap point on the flange zone of the wheel profile.
    pub flange: ContactPoint,
}

impl WheelContact {
    /// The point with the smaller gap (the rigid contact point).
    #[inline]
    pub fn active(&self) -> &ContactPoint {
        if self.flange.gap < self.tread.gap {
            &self.flange
        } else {
            &self.tread
        }
    }

    /// Both points within `tolerance` (m) of contact: a two-point (tread + flange) contact.
    #[inline]
    pub fn is_two_point(&self, tolerance: f64) -> bool {
        self.tread.gap <= tolerance && self.flange.gap <= tolerance
    }
}

/// Contact geometry of a wheelset in one position.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelsetContact {
    /// Lateral shift of the wheelset centre, m (y right).
    pub lateral_shift: f64,
    /// Yaw, rad.
    pub yaw: f64,
    /// Roll, rad (positive: right wheel down).
    pub roll: f64,
    /// Vertical position of the wheelset centre, m, z down, relative to `-r0` (the tape circles
    /// resting on the rail-top level).
    pub vertical: f64,
    /// Left wheel (y < 0).
    pub left: WheelContact,
    /// Right wheel (y > 0).
    pub right: WheelContact,
}

const WS_FIELDS: usize = 4 + 4 * POINT_FIELDS;

impl WheelsetContact {
    /// Rolling-radius difference `r_right - r_left` of the active points, m.
    pub fn rolling_radius_difference(&self) -> f64 {
        self.right.active().rolling_radius - self.left.active().rolling_radius
    }

    fn write_array(&self, out: &mut [f64; WS_FIELDS]) {
        out[0] = self.lateral_shift;
        out[1] = self.yaw;
        out[2] = self.roll;
        out[3] = self.vertical;
        for (k, p) in [
            &self.left.tread,
            &self.left.flange,
            &self.right.tread,
            &self.right.flange,
        ]
        .iter()
        .enumerate()
        {
            out[4 + k * POINT_FIELDS..4 + (k + 1) * POINT_FIELDS].copy_from_slice(&p.to_array());
        }
    }

    fn read_array(a: &[f64; WS_FIELDS], out: &mut Self) {
        out.lateral_shift = a[0];
        out.yaw = a[1];
        out.roll = a[2];
        out.vertical = a[3];
        let pts = [
            &mut out.left.tread,
            &mut out.left.flange,
            &mut out.right.tread,
            &mut out.right.flange,
        ];
        for (k, p) in pts.into_iter().enumerate() {
            *p = ContactPoint::from_array(&a[4 + k * POINT_FIELDS..4 + (k + 1) * POINT_FIELDS]);
        }
    }
}

/// Precomputed sample of the wheel profile.
#[derive(Debug, Clone, Copy)]
struct WheelSample {
    s: f64,
    y: f64,
    z: f64,
    slope: f64,
}

/// A wheelset on its two rails: profiles placed by gauge, inclination and back-to-back distance.
#[derive(Debug, Clone)]
pub struct WheelsetGeometry {
    wheel: Profile,
    rail: Profile,
    /// Nominal rolling radius r0 (tape circle), m.
    pub nominal_rolling_radius: f64,
    /// Track gauge, m.
    pub gauge: f64,
    /// Rail inclination applied, slope.
    pub rail_inclination: f64,
    /// Back-to-back distance, m.
    pub back_to_back: f64,
    /// Track y of the right rail's profile origin, m (left: mirrored).
    pub rail_origin_y: f64,
    /// Axle coordinate of the right wheel's profile origin (tape line), m (left: mirrored).
    pub wheel_origin_u: f64,
    /// Wheel-profile y separating the flange zone (below) from the tread zone, m.
    pub flange_zone_y: f64,
    youngs_star: f64,
    poisson: f64,
    samples: Vec<WheelSample>,
    /// First sample index of the tread zone.
    split_index: usize,
}

/// Where the profiles sit: the track's gauge and rail inclination, the wheelset's back-to-back
/// distance and nominal rolling radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelsetLayout {
    /// Track gauge, m (`curve.gauge`).
    pub gauge: f64,
    /// Rail inclination, a slope (`curve.rail_inclination`: 1/40).
    pub rail_inclination: f64,
    /// Back-to-back distance of the wheels, m (`vehicle.back_to_back`).
    pub back_to_back: f64,
    /// Nominal rolling radius, m (`vehicle.nominal_rolling_radius`).
    pub nominal_rolling_radius: f64,
}

impl WheelsetGeometry {
    /// Places the profiles by `layout`; `shear_modulus` (Pa) and `poisson` for the Hertz data.
    pub fn new(
        wheel: &Profile,
        rail: &Profile,
        layout: WheelsetLayout,
        shear_modulus: f64,
        poisson: f64,
    ) -> Result<Self, GeometryError> {
        let WheelsetLayout {
            gauge,
            rail_inclination,
            back_to_back,
            nominal_rolling_radius,
        } = layout;
        if wheel.kind != ProfileKind::Wheel || rail.kind != ProfileKind::Rail {
            return Err(gerr(
                "contact geometry: the wheel profile must be a wheel and the rail profile a rail"
                    .into(),
            ));
        }
        let pos = |name: &str, v: f64, unit: &str| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(gerr(format!("{name} = {v} {unit}: must be > 0")))
            }
        };
        pos("curve.gauge", gauge, "m")?;
        pos("vehicle.back_to_back", back_to_back, "m")?;
        pos(
            "vehicle.nominal_rolling_radius",
            nominal_rolling_radius,
            "m",
        )?;
        pos("contact.shear_modulus", shear_modulus, "Pa")?;
        if back_to_back >= gauge {
            return Err(gerr(format!(
                "vehicle.back_to_back = {back_to_back} m: must be less than the gauge ({gauge} m)"
            )));
        }
        // Cant the rail by what its points do not already carry.
        let extra = rail_inclination.atan() - rail.built_in_inclination.atan();
        let rail = if extra.abs() > 1e-12 {
            rail.rotated_towards_gauge(extra)?
        } else {
            rail.clone()
        };
        // Gauge point: on the gauge side (y < top), 14 mm below the top.
        let (ry, rz) = rail.points();
        let top =
            rz.iter().enumerate().fold(
                (0, f64::INFINITY),
                |acc, (i, &z)| if z < acc.1 { (i, z) } else { acc },
            );
        let depth = top.1 + GAUGE_MEASURING_DEPTH;
        let mut k = top.0;
        while k > 0 && rz[k] < depth {
            k -= 1;
        }
        if rz[k] < depth {
            return Err(gerr(format!(
                "rail profile {}: its gauge side does not reach {} mm below the top; the gauge point is undefined",
                rail.name,
                GAUGE_MEASURING_DEPTH * 1e3
            )));
        }
        // Refine between knots k and k+1 by bisection in y.
        let (mut lo, mut hi) = (ry[k], ry[k + 1]);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            let z = rail.at_y(mid).map_or(depth, |p| p.z);
            if z >= depth {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let gauge_y = 0.5 * (lo + hi);
        let rail_origin_y = 0.5 * gauge - gauge_y;
        let wheel_origin_u = 0.5 * back_to_back - wheel.flange_back_y;
        // Samples along the wheel, and the flange-zone boundary: first point, going from the
        // tape line towards the flange, where the slope reaches 45 degrees.
        let n = (wheel.arc_length() / COARSE_STEP).ceil() as usize + 1;
        let samples: Vec<WheelSample> = (0..n)
            .map(|i| {
                let s = wheel.arc_length() * i as f64 / (n - 1) as f64;
                let p = wheel.at_arc(s);
                WheelSample {
                    s,
                    y: p.y,
                    z: p.z,
                    slope: p.slope,
                }
            })
            .collect();
        let origin = samples.iter().position(|q| q.y >= 0.0).unwrap_or(0);
        let mut split = origin;
        while split > 0 && samples[split].slope > -1.0 {
            split -= 1;
        }
        if split == 0 {
            return Err(gerr(format!(
                "wheel profile {}: no flange found (the slope never reaches 45 degrees on the negative-y side)",
                wheel.name
            )));
        }
        let flange_zone_y = samples[split].y;
        Ok(Self {
            wheel: wheel.clone(),
            rail,
            nominal_rolling_radius,
            gauge,
            rail_inclination,
            back_to_back,
            rail_origin_y,
            wheel_origin_u,
            flange_zone_y,
            youngs_star: hertz::combined_modulus(shear_modulus, poisson),
            poisson,
            samples,
            split_index: split + 1,
        })
    }

    /// From the scenario: `vehicle.wheel_profile`, `rail.rail_profile`, `curve.gauge`,
    /// `curve.rail_inclination`, `vehicle.back_to_back`, `vehicle.nominal_rolling_radius`,
    /// `contact.shear_modulus`, `contact.poisson`.
    pub fn from_scenario(sc: &Scenario) -> Result<Self, GeometryError> {
        let w = Profile::load(&sc.vehicle.wheel_profile, ProfileKind::Wheel)
            .map_err(|e| gerr(format!("vehicle.wheel_profile: {}", e.message)))?;
        let r = Profile::load(&sc.rail.rail_profile, ProfileKind::Rail)
            .map_err(|e| gerr(format!("rail.rail_profile: {}", e.message)))?;
        let layout = WheelsetLayout {
            gauge: sc.curve.gauge,
            rail_inclination: sc.curve.rail_inclination,
            back_to_back: sc.vehicle.back_to_back,
            nominal_rolling_radius: sc.vehicle.nominal_rolling_radius,
        };
        Self::new(&w, &r, layout, sc.contact.shear_modulus, sc.contact.poisson)
    }

    /// The wheel profile.
    pub fn wheel_profile(&self) -> &Profile {
        &self.wheel
    }

    /// The rail profile as placed (inclined).
    pub fn rail_profile(&self) -> &Profile {
        &self.rail
    }

    /// Flange clearance at the centred position, m: how far the wheelset can shift before its
    /// flange touches, estimated as the smallest lateral shift with a zero flange-zone gap at
    /// zero yaw (by bisection on the rigid solution).
    pub fn flange_contact_onset(&self, side: f64) -> Result<f64, GeometryError> {
        let (mut lo, mut hi) = (0.0, 0.03);
        let flange_gap = |y: f64| -> Result<f64, GeometryError> {
            let c = self.solve(side * y, 0.0)?;
            let w = if side > 0.0 { c.right } else { c.left };
            Ok(w.flange.gap)
        };
        if flange_gap(hi)? > 1e-7 {
            return Err(gerr(
                "flange contact not reached within 30 mm of lateral shift".into(),
            ));
        }
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if flange_gap(mid)? > 1e-7 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(0.5 * (lo + hi))
    }

    /// Position of the rail's torsion centre O_r in the placed (inclined) rail profile's frame
    /// (y lateral, gauge side negative; z down from the rail top), m: on the rail's axis of
    /// symmetry, `head_height` (h_R, Table 2) below the crown point on that axis.
    ///
    /// Why: the eccentricity e of Eq. 17 (the arm of the vertical load about O_r) and the height
    /// of the lateral load above O_r are measured from the rail's centre line, not from the top
    /// of the canted profile (for UIC60 at 1:40 the highest point lies ~6.5 mm to the field
    /// side of the head's centre). The axis is found on the upright profile (the placed one
    /// turned back by the inclination) as the mean of the midpoints between the gauge and field
    /// faces at 20, 25 and 30 mm below its top (both faces of a rail head are symmetric about
    /// the axis); profiles whose head does not reach those depths on both sides are refused.
    pub fn rail_torsion_centre(&self, head_height: f64) -> Result<[f64; 2], GeometryError> {
        let th = self.rail.built_in_inclination.atan();
        let (c, s) = (th.cos(), th.sin());
        let (ry, rz) = self.rail.points();
        // Upright points: the inverse of `Profile::rotated_towards_gauge`.
        let up: Vec<(f64, f64)> = ry
            .iter()
            .zip(rz)
            .map(|(&y, &z)| (c * y - s * z, s * y + c * z))
            .collect();
        let (itop, ztop) =
            up.iter().enumerate().fold(
                (0, f64::INFINITY),
                |a, (i, p)| if p.1 < a.1 { (i, p.1) } else { a },
            );
        // Lateral position where the polyline crosses depth z, walking from the top outwards.
        let face = |z: f64, dir: isize| -> Option<f64> {
            let mut k = itop as isize;
            while k + dir >= 0 && ((k + dir) as usize) < up.len() {
                let (p, q) = (up[k as usize], up[(k + dir) as usize]);
                if (p.1 - z) * (q.1 - z) <= 0.0 && p.1 != q.1 {
                    return Some(p.0 + (z - p.1) / (q.1 - p.1) * (q.0 - p.0));
                }
                k += dir;
            }
            None
        };
        let mut sum = 0.0;
        for d in [0.020, 0.025, 0.030] {
            match (face(ztop + d, -1), face(ztop + d, 1)) {
                (Some(g), Some(f)) => sum += 0.5 * (g + f),
                _ => {
                    return Err(gerr(format!(
                        "rail profile {}: its head does not reach {:.0} mm below the top on both sides; the rail's centre line (for the eccentricity of Eq. 17) is undefined",
                        self.rail.name,
                        d * 1e3
                    )))
                }
            }
        }
        let y_axis = sum / 3.0;
        // Crown on the axis (linear between the points: they are dense near the top).
        let k = up
            .windows(2)
            .position(|w| (w[0].0 - y_axis) * (w[1].0 - y_axis) <= 0.0);
        let z_crown = match k {
            Some(k) => {
                let (p, q) = (up[k], up[k + 1]);
                p.1 + (y_axis - p.0) / (q.0 - p.0) * (q.1 - p.1)
            }
            None => ztop,
        };
        let (yo, zo) = (y_axis, z_crown + head_height);
        Ok([c * yo + s * zo, -s * yo + c * zo])
    }

    /// Silhouette point of wheel profile point (yp, zp, slope) on side `sd` (+1 right, -1 left)
    /// for the pose: returns (Y, Z, X, r, dr/du).
    #[inline]
    fn silhouette(
        &self,
        sd: f64,
        yp: f64,
        zp: f64,
        slope: f64,
        pose: &Pose,
    ) -> (f64, f64, f64, f64) {
        let r = self.nominal_rolling_radius + zp;
        let u = sd * (self.wheel_origin_u + yp);
        let drdu = sd * slope;
        // cos(theta) cos(psi) + sin(theta) sin(phi) sin(psi) + r' cos(phi) sin(psi) = 0
        let (cth, sth) = if pose.spsi == 0.0 {
            (0.0, 1.0)
        } else {
            let a = pose.cpsi;
            let b = pose.sphi * pose.spsi;
            let c0 = -drdu * pose.cphi * pose.spsi;
            let rho = (a * a + b * b).sqrt();
            let th = b.atan2(a) + (c0 / rho).clamp(-1.0, 1.0).acos();
            (th.cos(), th.sin())
        };
        // P = C + u a + r (cos(th) e1 + sin(th) e2)
        let x = u * pose.ax + r * (cth * pose.e1x + sth * pose.e2x);
        let y = pose.y + u * pose.ay + r * (cth * pose.e1y + sth * pose.e2y);
        let z = pose.z + u * pose.az + r * (cth * pose.e1z + sth * pose.e2z);
        (y, z, x, r)
    }

    /// Vertical gap at wheel sample (yp, zp, slope): rail z at the silhouette's Y minus its Z.
    #[inline]
    fn vertical_gap(&self, sd: f64, yp: f64, zp: f64, slope: f64, pose: &Pose) -> f64 {
        let (y, z, _, _) = self.silhouette(sd, yp, zp, slope, pose);
        // Beyond the ends of the rail profile the rail is taken at its end point (deep on the
        // gauge face or the field side): the gap stays finite and large there.
        let (lo, hi) = self.rail.y_range();
        let yr = (sd * y - self.rail_origin_y).clamp(lo, hi);
        self.rail.at_y(yr).map_or(f64::INFINITY, |p| p.z - z)
    }

    /// Minimum of the vertical gap over samples [i0, i1) then refined (golden section on the
    /// wheel's arc length); returns (s, gap).
    fn zone_minimum(&self, sd: f64, pose: &Pose, i0: usize, i1: usize) -> (f64, f64) {
        let mut best = [(f64::INFINITY, 0usize); 2];
        let gaps_at = |i: usize| {
            let q = &self.samples[i];
            self.vertical_gap(sd, q.y, q.z, q.slope, pose)
        };
        let mut prev = f64::INFINITY;
        let mut cur = gaps_at(i0);
        for i in i0..i1 {
            let next = if i + 1 < i1 {
                gaps_at(i + 1)
            } else {
                f64::INFINITY
            };
            if cur <= prev && cur <= next && cur.is_finite() {
                // a local minimum (or an end of the zone): keep the two lowest
                if cur < best[0].0 {
                    best[1] = best[0];
                    best[0] = (cur, i);
                } else if cur < best[1].0 {
                    best[1] = (cur, i);
                }
            }
            prev = cur;
            cur = next;
        }
        let mut result = (self.samples[i0].s, f64::INFINITY);
        for &(g, i) in best.iter() {
            if !g.is_finite() {
                continue;
            }
            let lo = self.samples[i.saturating_sub(1).max(i0)].s;
            let hi = self.samples[(i + 1).min(i1 - 1)].s;
            let (s, g) = self.golden(sd, pose, lo, hi);
            if g < result.1 {
                result = (s, g);
            }
        }
        result
    }

    fn gap_at_arc(&self, sd: f64, pose: &Pose, s: f64) -> f64 {
        let p = self.wheel.at_arc(s);
        self.vertical_gap(sd, p.y, p.z, p.slope, pose)
    }

    fn golden(&self, sd: f64, pose: &Pose, mut a: f64, mut b: f64) -> (f64, f64) {
        const R: f64 = 0.618_033_988_749_894_9;
        let mut c = b - R * (b - a);
        let mut d = a + R * (b - a);
        let mut fc = self.gap_at_arc(sd, pose, c);
        let mut fd = self.gap_at_arc(sd, pose, d);
        while b - a > 1e-9 {
            if fc < fd {
                b = d;
                d = c;
                fd = fc;
                c = b - R * (b - a);
                fc = self.gap_at_arc(sd, pose, c);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + R * (b - a);
                fd = self.gap_at_arc(sd, pose, d);
            }
        }
        if fc < fd {
            (c, fc)
        } else {
            (d, fd)
        }
    }

    /// Full description of the point at wheel arc length s.
    fn describe(&self, sd: f64, pose: &Pose, s: f64, vgap: f64) -> ContactPoint {
        let wp = self.wheel.at_arc(s);
        let (y, z, x, r) = self.silhouette(sd, wp.y, wp.z, wp.slope, pose);
        let (lo, hi) = self.rail.y_range();
        let yr = (sd * y - self.rail_origin_y).clamp(lo, hi);
        let rp = self
            .rail
            .at_y(yr)
            .unwrap_or(crate::geometry::profiles::ProfilePoint {
                y: yr,
                z: 0.0,
                slope: 0.0,
                curvature: 0.0,
            });
        // Contact angle from the rail slope in its own frame: gauge side (negative yr) descends.
        let delta = (-rp.slope).atan();
        let curv_wheel_x = 1.0 / (r * (1.0 + wp.slope * wp.slope).sqrt());
        let curv_wheel_y = -wp.curvature;
        let curv_rail_y = rp.curvature;
        let cy = (curv_wheel_y + curv_rail_y).max(MIN_LATERAL_CURVATURE);
        let (a_unit, b_unit, ch) =
            match hertz::hertz_from_curvatures(curv_wheel_x, cy, self.youngs_star, 1.0) {
                Ok(h) => (h.a, h.b, 1.0 / h.approach.powf(1.5)),
                Err(_) => (f64::NAN, f64::NAN, f64::NAN),
            };
        let ratio = (a_unit / b_unit).clamp(KALKER_RATIO_RANGE.0, KALKER_RATIO_RANGE.1);
        let k = hertz::kalker_coefficients(ratio, self.poisson).unwrap_or([f64::NAN; 4]);
        ContactPoint {
            gap: vgap * delta.cos(),
            wheel_y: wp.y,
            rail_y: yr,
            track_y: y,
            track_z: z,
            x,
            rolling_radius: r,
            contact_angle: delta,
            curv_wheel_x,
            curv_wheel_y,
            curv_rail_y,
            a_unit,
            b_unit,
            hertz_constant: ch,
            kalker: k,
        }
    }

    /// Vertical gaps (tread zone, flange zone) of one wheel at the pose, with their arc lengths.
    fn wheel_gaps(&self, sd: f64, pose: &Pose) -> ((f64, f64), (f64, f64)) {
        let n = self.samples.len();
        let flange = self.zone_minimum(sd, pose, 0, self.split_index);
        let tread = self.zone_minimum(sd, pose, self.split_index, n);
        (tread, flange)
    }

    /// The gap function for an imposed pose: lateral shift `y`, vertical position `vertical`
    /// (m, z down, relative to -r0), `roll`, `yaw` (rad). Gaps may be negative (penetration).
    pub fn contact_at(&self, y: f64, vertical: f64, roll: f64, yaw: f64) -> WheelsetContact {
        let pose = Pose::new(y, vertical - self.nominal_rolling_radius, roll, yaw);
        let mut out = WheelsetContact {
            lateral_shift: y,
            yaw,
            roll,
            vertical,
            ..Default::default()
        };
        for (sd, w) in [(-1.0, &mut out.left), (1.0, &mut out.right)] {
            let ((st, gt), (sf, gf)) = self.wheel_gaps(sd, &pose);
            w.tread = self.describe(sd, &pose, st, gt);
            w.flange = self.describe(sd, &pose, sf, gf);
        }
        out
    }

    /// The gap function for an imposed roll: the vertical position is the one at which the
    /// smaller of the two wheels' gaps is zero (the other wheel keeps its gap).
    pub fn contact_with_roll(&self, y: f64, roll: f64, yaw: f64) -> WheelsetContact {
        let (gl, gr) = self.min_gaps(y, -self.nominal_rolling_radius, roll, yaw);
        self.contact_at(y, gl.min(gr), roll, yaw)
    }

    /// Smallest vertical gap of each wheel (left, right) at the pose.
    fn min_gaps(&self, y: f64, zc: f64, roll: f64, yaw: f64) -> (f64, f64) {
        let pose = Pose::new(y, zc, roll, yaw);
        let ((_, lt), (_, lf)) = self.wheel_gaps(-1.0, &pose);
        let ((_, rt), (_, rf)) = self.wheel_gaps(1.0, &pose);
        (lt.min(lf), rt.min(rf))
    }

    /// The rigid contact constraint: roll and vertical position for which both wheels touch
    /// their rails (smallest gap zero on each), at lateral shift `y` (m) and yaw `yaw` (rad).
    /// Roll by the Illinois (regula falsi) method on `g_right - g_left` (monotone in roll), then
    /// the vertical position closes the common gap exactly (a vertical move shifts both
    /// vertical gaps equally).
    pub fn solve(&self, y: f64, yaw: f64) -> Result<WheelsetContact, GeometryError> {
        if !(y.is_finite() && yaw.is_finite() && yaw.abs() < 0.2) {
            return Err(gerr(format!(
                "lateral shift = {y} m, yaw = {yaw} rad: must be finite, |yaw| < 0.2 rad"
            )));
        }
        let z0 = -self.nominal_rolling_radius;
        let f = |roll: f64| {
            let (gl, gr) = self.min_gaps(y, z0, roll, yaw);
            gr - gl
        };
        let (mut a, mut b) = (-0.05, 0.05);
        let (mut fa, mut fb) = (f(a), f(b));
        if !(fa.is_finite() && fb.is_finite()) || fa * fb > 0.0 {
            return Err(gerr(format!(
                "lateral shift = {:.3} mm: no roll in +-0.05 rad puts both wheels on their rails (the wheel leaves the rail profile)",
                y * 1e3
            )));
        }
        let mut side = 0;
        let mut roll = 0.0;
        for _ in 0..100 {
            roll = (a * fb - b * fa) / (fb - fa);
            let fr = f(roll);
            if fr.abs() < 1e-12 || (b - a).abs() < 1e-13 {
                break;
            }
            if fr * fb > 0.0 {
                b = roll;
                fb = fr;
                if side == -1 {
                    fa *= 0.5;
                }
                side = -1;
            } else {
                a = roll;
                fa = fr;
                if side == 1 {
                    fb *= 0.5;
                }
                side = 1;
            }
        }
        let (gl, gr) = self.min_gaps(y, z0, roll, yaw);
        let vertical = 0.5 * (gl + gr);
        Ok(self.contact_at(y, vertical, roll, yaw))
    }
}

/// Lateral step of the rolling-radius-difference samples for the equivalent conicity, m.
pub const CONICITY_STEP: f64 = 0.025e-3;

impl WheelsetGeometry {
    /// Equivalent conicity `tan(gamma_e)` (-) at the lateral amplitude `amplitude` (m; EN 15302
    /// and the TSI use 3 mm): the rolling-radius difference Δr(y) of the rigid contact at zero
    /// yaw is sampled every [`CONICITY_STEP`] on [0, amplitude] (in parallel) and handed to
    /// [`kinematic_equivalent_conicity`]. The wheelset is left-right mirror symmetric by
    /// construction (same profile, mirrored), so Δr is odd and only y >= 0 is solved.
    pub fn equivalent_conicity(&self, amplitude: f64) -> Result<f64, GeometryError> {
        if !(amplitude.is_finite() && amplitude > 0.0 && amplitude <= 0.02) {
            return Err(gerr(format!(
                "equivalent conicity: amplitude = {amplitude} m: must be > 0 and at most 0.02 m"
            )));
        }
        let n = ((amplitude / CONICITY_STEP).ceil() as usize).max(8);
        let ys: Vec<f64> = (0..=n).map(|i| amplitude * i as f64 / n as f64).collect();
        let dr: Result<Vec<f64>, GeometryError> = ys
            .par_iter()
            .map(|&y| Ok(self.solve(y, 0.0)?.rolling_radius_difference()))
            .collect();
        kinematic_equivalent_conicity(&ys, &dr?)
    }
}

/// Equivalent conicity (-) of an odd rolling-radius-difference function Δr(y), sampled at
/// `y[0] = 0 < y[1] < … < y[n] = ŷ` (m; Δr in m, linear between the samples), for the
/// amplitude ŷ: the method of EN 15302:2008+A1:2010, Annex B (and UIC 519), "integration of the
/// nonlinear differential equation". The equivalent conicity is that of the conical wheelset
/// whose kinematic (Klingel) oscillation has the same wavelength: the kinematic motion of the
/// real wheelset obeys `y'' = -Δr(y) / (2 e0 r0)` (x along the track), whose first integral
/// `y'^2 = (S(ŷ) - S(y)) / (e0 r0)`, `S(y) = ∫_0^y Δr`, gives the wavelength
/// `λ = 4 sqrt(e0 r0) ∫_0^ŷ dy / sqrt(S(ŷ) - S(y))`; Klingel's cone, `λ = 2π sqrt(e0 r0 / tanγ)`,
/// then gives `tanγe = π² / (4 I²)` with `I` the integral — e0 r0 cancels. Exact for a cone
/// (Δr = 2γy gives γ). The integral is taken with `y = ŷ sin θ`, which removes the inverse
/// square-root singularity at the turning point, by the midpoint rule in θ (4096 nodes).
/// Refused when Δr does not restore (`S(ŷ) - S(y) <= 0` somewhere): no oscillation of that
/// amplitude exists.
pub fn kinematic_equivalent_conicity(y: &[f64], delta_r: &[f64]) -> Result<f64, GeometryError> {
    let n = y.len();
    if n < 2
        || delta_r.len() != n
        || y[0] != 0.0
        || y.windows(2)
            .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
    {
        return Err(gerr(
            "equivalent conicity: need >= 2 lateral shifts from 0, increasing, one Δr each".into(),
        ));
    }
    if delta_r.iter().any(|v| !v.is_finite()) {
        return Err(gerr(
            "equivalent conicity: the rolling-radius difference is not finite".into(),
        ));
    }
    // cumulative S(y_k) by the trapezoid rule (exact for the piecewise-linear Δr)
    let mut cum = vec![0.0; n];
    for k in 1..n {
        cum[k] = cum[k - 1] + 0.5 * (delta_r[k] + delta_r[k - 1]) * (y[k] - y[k - 1]);
    }
    let amp = y[n - 1];
    let s_top = cum[n - 1];
    // S(ŷ) - S(v) for v in [0, ŷ], from the interval holding v
    let potential = |v: f64| {
        let k = match y.binary_search_by(|a| a.total_cmp(&v)) {
            Ok(k) => k.min(n - 2),
            Err(k) => k.saturating_sub(1).min(n - 2),
        };
        let t = (v - y[k]) / (y[k + 1] - y[k]);
        let dr_v = delta_r[k] + t * (delta_r[k + 1] - delta_r[k]);
        s_top - cum[k] - 0.5 * (delta_r[k] + dr_v) * (v - y[k])
    };
    const NODES: usize = 4096;
    let h = std::f64::consts::FRAC_PI_2 / NODES as f64;
    let mut integral = 0.0;
    for i in 0..NODES {
        let th = (i as f64 + 0.5) * h;
        let p = potential(amp * th.sin());
        if p.is_nan() || p <= 0.0 {
            return Err(gerr(format!(
                "equivalent conicity at amplitude {:.3} mm: the rolling-radius difference does not restore the wheelset (∫Δr from {:.3} mm to the amplitude is {:.3e} m^2 <= 0); no kinematic oscillation of that amplitude",
                amp * 1e3,
                amp * th.sin() * 1e3,
                p
            )));
        }
        integral += amp * th.cos() / p.sqrt() * h;
    }
    Ok(std::f64::consts::PI.powi(2) / (4.0 * integral * integral))
}

/// Orientation data of a pose.
#[derive(Debug, Clone, Copy)]
struct Pose {
    y: f64,
    z: f64,
    cpsi: f64,
    spsi: f64,
    cphi: f64,
    sphi: f64,
    ax: f64,
    ay: f64,
    az: f64,
    e1x: f64,
    e1y: f64,
    e1z: f64,
    e2x: f64,
    e2y: f64,
    e2z: f64,
}

impl Pose {
    /// R = Rz(psi) Rx(phi): axle a = R e_y, e1 = R e_x, e2 = R e_z (z down).
    fn new(y: f64, z: f64, roll: f64, yaw: f64) -> Self {
        let (sphi, cphi) = roll.sin_cos();
        let (spsi, cpsi) = yaw.sin_cos();
        Self {
            y,
            z,
            cpsi,
            spsi,
            cphi,
            sphi,
            ax: -cphi * spsi,
            ay: cphi * cpsi,
            az: sphi,
            e1x: cpsi,
            e1y: spsi,
            e1z: 0.0,
            e2x: sphi * spsi,
            e2y: -sphi * cpsi,
            e2z: cphi,
        }
    }
}

/// Extent and resolution of the contact table of the dynamics (the one place of its defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableOptions {
    /// Half range of the lateral shift, m.
    pub y_max: f64,
    /// Points over the lateral shift.
    pub ny: usize,
    /// Half range of the yaw, rad.
    pub yaw_max: f64,
    /// Points over the yaw (1: yaw 0 only).
    pub npsi: usize,
}

impl Default for TableOptions {
    /// +-12 mm in 0.1 mm (241 points; flange contact of S1002/UIC60 starts at 10.7 mm) and
    /// +-20 mrad in 5 mrad (the leading wheelset yaws 5.7 mrad in the circle); docs/model.md.
    fn default() -> Self {
        TableOptions {
            y_max: 12e-3,
            ny: 241,
            yaw_max: 20e-3,
            npsi: 9,
        }
    }
}

/// What a contact table depends on, exactly (`ContactTable::shared`): the bits of the numbers
/// (both profiles' points, the placement, the Hertz constants, the options) and the profiles'
/// names and sources (the table's description).
#[derive(Debug, PartialEq)]
struct TableKey {
    bits: Vec<u64>,
    names: String,
}

impl TableKey {
    fn new(g: &WheelsetGeometry, o: &TableOptions) -> Self {
        let mut bits = Vec::new();
        for p in [&g.wheel, &g.rail] {
            let (y, z) = p.points();
            bits.push(y.len() as u64);
            bits.extend(y.iter().chain(z).map(|v| v.to_bits()));
        }
        bits.extend(
            [
                g.nominal_rolling_radius,
                g.gauge,
                g.rail_inclination,
                g.back_to_back,
                g.rail_origin_y,
                g.wheel_origin_u,
                g.flange_zone_y,
                g.youngs_star,
                g.poisson,
                o.y_max,
                o.yaw_max,
            ]
            .iter()
            .map(|v| v.to_bits()),
        );
        bits.extend([o.ny as u64, o.npsi as u64, g.split_index as u64]);
        let names = format!(
            "{}|{}|{}|{}",
            g.wheel.name, g.wheel.source, g.rail.name, g.rail.source
        );
        TableKey { bits, names }
    }
}

/// Rigid contact geometry tabulated over lateral shift and yaw, built once, for the time loop.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactTable {
    y0: f64,
    dy: f64,
    ny: usize,
    psi0: f64,
    dpsi: f64,
    npsi: usize,
    data: Vec<[f64; WS_FIELDS]>,
    /// Wheel profile name and rail profile name and their sources.
    pub description: String,
}

impl ContactTable {
    /// Tabulates `geometry.solve` on y in [-y_max, y_max] with `ny` points and yaw in
    /// [-yaw_max, yaw_max] with `npsi` points (`npsi = 1`: yaw 0 only). In parallel (rayon).
    pub fn new(
        geometry: &WheelsetGeometry,
        y_max: f64,
        ny: usize,
        yaw_max: f64,
        npsi: usize,
    ) -> Result<Self, GeometryError> {
        if !(y_max.is_finite() && y_max > 0.0) || ny < 2 {
            return Err(gerr(format!(
                "contact table: y_max = {y_max} m, ny = {ny}: need y_max > 0 and ny >= 2"
            )));
        }
        if !(yaw_max.is_finite() && yaw_max >= 0.0) || npsi == 0 || (npsi > 1 && yaw_max == 0.0) {
            return Err(gerr(format!("contact table: yaw_max = {yaw_max} rad, npsi = {npsi}: need yaw_max > 0 when npsi > 1")));
        }
        let dy = 2.0 * y_max / (ny - 1) as f64;
        let dpsi = if npsi > 1 {
            2.0 * yaw_max / (npsi - 1) as f64
        } else {
            1.0
        };
        let psi0 = if npsi > 1 { -yaw_max } else { 0.0 };
        let nodes: Vec<(usize, usize)> = (0..npsi)
            .flat_map(|j| (0..ny).map(move |i| (i, j)))
            .collect();
        let data: Result<Vec<[f64; WS_FIELDS]>, GeometryError> = nodes
            .par_iter()
            .map(|&(i, j)| {
                let c = geometry.solve(-y_max + dy * i as f64, psi0 + dpsi * j as f64)?;
                let mut a = [0.0; WS_FIELDS];
                c.write_array(&mut a);
                Ok(a)
            })
            .collect();
        Ok(Self {
            y0: -y_max,
            dy,
            ny,
            psi0,
            dpsi,
            npsi,
            data: data?,
            description: format!(
                "wheel {} on rail {}: {}",
                geometry.wheel.name, geometry.rail.name, geometry.wheel.source
            ),
        })
    }

    /// The table of `geometry` over `options`, built once per process and reused by every
    /// engine of the same wheel, rail and options (the growth spectrum's +R / -R runs and seeds,
    /// the points of a sweep on one worker; the default table takes 6-8 s of a 2-core machine).
    /// Keyed by everything the table depends on — the bits of both profiles' points, the
    /// placement, the Hertz constants and the options, and the profiles' names and sources —
    /// compared in full (no hash); the last `TABLES_KEPT` are kept. A table is a deterministic
    /// function of its key, so a reused one is bitwise the one a build would give. Two engines
    /// asking at once for the same table: one builds it, the other waits for it.
    pub fn shared(
        geometry: &WheelsetGeometry,
        options: &TableOptions,
    ) -> Result<Self, GeometryError> {
        const TABLES_KEPT: usize = 4;
        static KEPT: Mutex<Vec<(TableKey, ContactTable)>> = Mutex::new(Vec::new());
        let key = TableKey::new(geometry, options);
        // a panic while building leaves nothing half-made in the list: carry on with it
        let mut kept = KEPT.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(i) = kept.iter().position(|(k, _)| *k == key) {
            let entry = kept.remove(i);
            let table = entry.1.clone();
            kept.push(entry); // the most recently used last
            return Ok(table);
        }
        let o = options;
        let table = Self::new(geometry, o.y_max, o.ny, o.yaw_max, o.npsi)?;
        if kept.len() >= TABLES_KEPT {
            kept.remove(0);
        }
        kept.push((key, table.clone()));
        Ok(table)
    }

    /// Whether (y, psi) is inside the table (outside, `lookup` clamps to its edge).
    pub fn covers(&self, y: f64, psi: f64) -> bool {
        let ymax = self.y0 + self.dy * (self.ny - 1) as f64;
        let pmax = self.psi0 + self.dpsi * (self.npsi - 1) as f64;
        y >= self.y0 && y <= ymax && (self.npsi == 1 || (psi >= self.psi0 && psi <= pmax))
    }

    /// Bilinear interpolation at lateral shift `y` (m) and yaw `psi` (rad), clamped to the
    /// table; O(1), no allocation.
    #[inline]
    pub fn lookup(&self, y: f64, psi: f64, out: &mut WheelsetContact) {
        let ty = ((y - self.y0) / self.dy).clamp(0.0, (self.ny - 1) as f64);
        let iy = (ty as usize).min(self.ny - 2);
        let fy = ty - iy as f64;
        let (jp, fp) = if self.npsi > 1 {
            let tp = ((psi - self.psi0) / self.dpsi).clamp(0.0, (self.npsi - 1) as f64);
            let jp = (tp as usize).min(self.npsi - 2);
            (jp, tp - jp as f64)
        } else {
            (0, 0.0)
        };
        let n00 = &self.data[jp * self.ny + iy];
        let n10 = &self.data[jp * self.ny + iy + 1];
        let mut acc = [0.0; WS_FIELDS];
        if self.npsi > 1 {
            let n01 = &self.data[(jp + 1) * self.ny + iy];
            let n11 = &self.data[(jp + 1) * self.ny + iy + 1];
            let (w00, w10, w01, w11) = (
                (1.0 - fy) * (1.0 - fp),
                fy * (1.0 - fp),
                (1.0 - fy) * fp,
                fy * fp,
            );
            for k in 0..WS_FIELDS {
                acc[k] = w00 * n00[k] + w10 * n10[k] + w01 * n01[k] + w11 * n11[k];
            }
        } else {
            for k in 0..WS_FIELDS {
                acc[k] = (1.0 - fy) * n00[k] + fy * n10[k];
            }
        }
        WheelsetContact::read_array(&acc, out);
        out.lateral_shift = y;
        out.yaw = psi;
    }
}

/// One candidate point of one wheel from the table, with the rigid pose it belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TablePoint {
    /// The candidate point (tread or flange zone of the wheel on `side`).
    pub point: ContactPoint,
    /// Roll of the rigid pose, rad (positive: right wheel down).
    pub roll: f64,
    /// Vertical position of the wheelset centre of the rigid pose, m, z down, relative to -r0.
    pub vertical: f64,
}

impl ContactTable {
    /// Zone index of the tread candidate in [`ContactTable::lookup_point`].
    pub const TREAD: usize = 0;
    /// Zone index of the flange candidate.
    pub const FLANGE: usize = 1;

    /// Bilinear interpolation of one candidate point only — wheel `side` (0 left, 1 right),
    /// `zone` (`TREAD`, `FLANGE`) — and of the rigid pose (roll, vertical), at lateral shift `y`
    /// (m) and yaw `psi` (rad): what [`ContactTable::lookup`] gives for that point, at a
    /// quarter of the cost, so that each wheel (and each of its points) can be looked up at its
    /// own rail's relative position. Same arithmetic as `lookup` on the fields it reads.
    #[inline]
    pub fn lookup_point(&self, y: f64, psi: f64, side: usize, zone: usize) -> TablePoint {
        let ty = ((y - self.y0) / self.dy).clamp(0.0, (self.ny - 1) as f64);
        let iy = (ty as usize).min(self.ny - 2);
        let fy = ty - iy as f64;
        let (jp, fp) = if self.npsi > 1 {
            let tp = ((psi - self.psi0) / self.dpsi).clamp(0.0, (self.npsi - 1) as f64);
            let jp = (tp as usize).min(self.npsi - 2);
            (jp, tp - jp as f64)
        } else {
            (0, 0.0)
        };
        let o = 4 + (2 * side.min(1) + zone.min(1)) * POINT_FIELDS;
        let n00 = &self.data[jp * self.ny + iy];
        let n10 = &self.data[jp * self.ny + iy + 1];
        let mut pose = [0.0; 2];
        let mut acc = [0.0; POINT_FIELDS];
        if self.npsi > 1 {
            let n01 = &self.data[(jp + 1) * self.ny + iy];
            let n11 = &self.data[(jp + 1) * self.ny + iy + 1];
            let (w00, w10, w01, w11) = (
                (1.0 - fy) * (1.0 - fp),
                fy * (1.0 - fp),
                (1.0 - fy) * fp,
                fy * fp,
            );
            for k in 0..2 {
                pose[k] = w00 * n00[2 + k] + w10 * n10[2 + k] + w01 * n01[2 + k] + w11 * n11[2 + k];
            }
            for k in 0..POINT_FIELDS {
                acc[k] = w00 * n00[o + k] + w10 * n10[o + k] + w01 * n01[o + k] + w11 * n11[o + k];
            }
        } else {
            for k in 0..2 {
                pose[k] = (1.0 - fy) * n00[2 + k] + fy * n10[2 + k];
            }
            for k in 0..POINT_FIELDS {
                acc[k] = (1.0 - fy) * n00[o + k] + fy * n10[o + k];
            }
        }
        TablePoint {
            point: ContactPoint::from_array(&acc),
            roll: pose[0],
            vertical: pose[1],
        }
    }
}

#[cfg(test)]
mod tests {
    /// The benchmark's layout with gauge `gauge` (m): 1:40, back-to-back 1.360 m, r0 0.460 m.
    fn layout(gauge: f64) -> WheelsetLayout {
        WheelsetLayout {
            gauge,
            rail_inclination: 1.0 / 40.0,
            back_to_back: 1.360,
            nominal_rolling_radius: 0.460,
        }
    }

    use super::*;

    fn bench_geometry() -> WheelsetGeometry {
        // Manchester benchmark: S1002 / UIC60 1:40, gauge 1435 mm, back-to-back 1360 mm, r0 460 mm.
        let w = Profile::builtin("S1002").unwrap();
        let r = Profile::builtin("UIC60").unwrap();
        WheelsetGeometry::new(&w, &r, layout(1.435), 8.2e10, 0.28).unwrap()
    }

    #[test]
    fn placement_matches_benchmark_layout() {
        let g = bench_geometry();
        // tape circles 1500 mm apart: 1360/2 + 70 mm
        assert!((g.wheel_origin_u - 0.750).abs() < 1e-12);
        // CONTACT places the rail so that its profile y = -8.66 mm is at track y = 751.87 mm
        // (mbench_a22_right.ref_out, case 1): rail origin at 760.53 mm.
        assert!(
            (g.rail_origin_y - 0.76053).abs() < 0.05e-3,
            "{}",
            g.rail_origin_y
        );
    }

    #[test]
    fn centred_wheelset_is_symmetric() {
        let g = bench_geometry();
        let c = g.solve(0.0, 0.0).unwrap();
        assert!(c.roll.abs() < 1e-9, "roll {}", c.roll);
        assert!(c.rolling_radius_difference().abs() < 1e-9);
        assert!(c.left.active().gap.abs() < 1e-9 && c.right.active().gap.abs() < 1e-9);
    }

    #[test]
    fn mirror_symmetry_of_left_and_right() {
        let g = bench_geometry();
        let a = g.solve(3e-3, 4e-3).unwrap();
        let b = g.solve(-3e-3, -4e-3).unwrap();
        assert!((a.roll + b.roll).abs() < 1e-8);
        let (p, q) = (a.right.active(), b.left.active());
        assert!((p.rolling_radius - q.rolling_radius).abs() < 1e-8);
        assert!((p.contact_angle - q.contact_angle).abs() < 1e-6);
        assert!((p.track_y + q.track_y).abs() < 1e-7);
    }

    #[test]
    fn a_shared_table_is_the_one_a_build_gives_and_is_kept_per_geometry_and_options() {
        // ContactTable::shared reuses a table only for the same profiles, placement, Hertz
        // constants and options: bitwise the table `new` builds, for each of them
        let g = bench_geometry();
        let o = TableOptions {
            y_max: 4e-3,
            ny: 21,
            yaw_max: 10e-3,
            npsi: 3,
        };
        let built = ContactTable::new(&g, o.y_max, o.ny, o.yaw_max, o.npsi).unwrap();
        assert_eq!(ContactTable::shared(&g, &o).unwrap(), built);
        assert_eq!(ContactTable::shared(&g, &o).unwrap(), built); // the kept one
        let narrower = TableOptions { y_max: 3e-3, ..o };
        let t = ContactTable::shared(&g, &narrower).unwrap();
        assert_eq!(t, ContactTable::new(&g, 3e-3, 21, 10e-3, 3).unwrap());
        assert_ne!(t, built);
        // another gauge: another placement, another table
        let w = Profile::builtin("S1002").unwrap();
        let r = Profile::builtin("UIC60").unwrap();
        let g2 = WheelsetGeometry::new(&w, &r, layout(1.437), 8.2e10, 0.28).unwrap();
        let t2 = ContactTable::shared(&g2, &o).unwrap();
        assert_eq!(
            t2,
            ContactTable::new(&g2, o.y_max, o.ny, o.yaw_max, o.npsi).unwrap()
        );
        assert_ne!(t2, built);
        assert_eq!(ContactTable::shared(&g, &o).unwrap(), built);
    }

    #[test]
    fn table_interpolates_direct_solution() {
        let g = bench_geometry();
        let t = ContactTable::new(&g, 4e-3, 81, 0.0, 1).unwrap();
        let mut out = WheelsetContact::default();
        t.lookup(2.03e-3, 0.0, &mut out);
        let d = g.solve(2.03e-3, 0.0).unwrap();
        assert!((out.rolling_radius_difference() - d.rolling_radius_difference()).abs() < 2e-5);
        assert!((out.roll - d.roll).abs() < 1e-5);
    }
    #[test]
    fn equivalent_conicity_of_a_cone_is_its_slope() {
        // Klingel: a cone of slope gamma has delta_r = 2 gamma y and tan(gamma_e) = gamma exactly
        for gamma in [0.025, 0.1, 0.4] {
            let ys: Vec<f64> = (0..=30).map(|i| i as f64 * 1e-4).collect();
            let dr: Vec<f64> = ys.iter().map(|y| 2.0 * gamma * y).collect();
            let c = kinematic_equivalent_conicity(&ys, &dr).unwrap();
            assert!((c - gamma).abs() < 1e-12 * gamma, "{c} vs {gamma}");
        }
        // not restoring: refused with one line
        let e =
            kinematic_equivalent_conicity(&[0.0, 1e-3, 2e-3], &[0.0, -1e-4, -2e-4]).unwrap_err();
        assert!(e.message.contains("does not restore") && !e.message.contains('\n'));
    }

    #[test]
    fn equivalent_conicity_with_a_jump_matches_its_closed_form() {
        // delta_r = 2 g y + J (y > 0), a jump J at the centre (as S1002/UIC60 at 1435/1360 mm
        // nearly has): for y > 0 the motion is harmonic about -J/(2g) with omega^2 = g/(e0 r0),
        // so the quarter wavelength is acos(J/(2 g A + J))/omega and
        // tan(gamma_e) = g pi^2 / (4 acos^2(J / (2 g A + J))).
        let (g, jump, amp) = (0.05, 0.3e-3, 3e-3);
        let mut ys = vec![0.0];
        let mut dr = vec![0.0];
        for i in 0..=3000 {
            let y = 1e-10 + (amp - 1e-10) * i as f64 / 3000.0;
            ys.push(y);
            dr.push(2.0 * g * y + jump);
        }
        let q = kinematic_equivalent_conicity(&ys, &dr).unwrap();
        let closed = g * std::f64::consts::PI.powi(2)
            / (4.0 * (jump / (2.0 * g * amp + jump)).acos().powi(2));
        assert!((q - closed).abs() < 1e-6 * closed, "{q} vs {closed}");
        assert!(q > 1.5 * g, "the jump stiffens the oscillation: {q}");
    }

    #[test]
    fn equivalent_conicity_of_a_cubic_matches_its_wavelength() {
        // delta_r = 2 (g y + c y^3): the period of y'' = -(g y + c y^3) / (e0 r0) from y = A,
        // y' = 0, integrated here by RK4 (independent of the quadrature), gives
        // tan(gamma_e) = e0 r0 (2 pi / lambda)^2.
        let (g, c, amp, e0r0) = (0.05, 2.0e3, 3e-3, 0.75 * 0.46);
        let ys: Vec<f64> = (0..=3000).map(|i| amp * i as f64 / 3000.0).collect();
        let dr: Vec<f64> = ys.iter().map(|y| 2.0 * (g * y + c * y * y * y)).collect();
        let q = kinematic_equivalent_conicity(&ys, &dr).unwrap();
        let f = |y: f64| -(g * y + c * y * y * y) / e0r0;
        let (mut x, mut y, mut v, dx) = (0.0, amp, 0.0, 1e-3);
        // integrate to the first crossing of y = 0 with v < 0: a quarter wavelength
        loop {
            let (k1y, k1v) = (v, f(y));
            let (k2y, k2v) = (v + 0.5 * dx * k1v, f(y + 0.5 * dx * k1y));
            let (k3y, k3v) = (v + 0.5 * dx * k2v, f(y + 0.5 * dx * k2y));
            let (k4y, k4v) = (v + dx * k3v, f(y + dx * k3y));
            let yn = y + dx / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y);
            let vn = v + dx / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            if yn <= 0.0 {
                x += dx * y / (y - yn);
                break;
            }
            (x, y, v) = (x + dx, yn, vn);
        }
        let lambda = 4.0 * x;
        let reference = e0r0 * (2.0 * std::f64::consts::PI / lambda).powi(2);
        assert!(
            (q - reference).abs() < 1e-5 * reference,
            "{q} vs {reference}"
        );
        // and it lies between the small- and the large-amplitude slopes
        assert!(q > g && q < g + c * amp * amp);
    }
}
