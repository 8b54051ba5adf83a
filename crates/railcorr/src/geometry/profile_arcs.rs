//! Profiles from arc-and-line definitions: a wheel or rail profile drawn as its design drawing
//! gives it — a chain of circular arcs (radius, centre) and straight pieces (slope), each ending
//! at a given lateral coordinate or at its tangent point with the next piece — sampled and handed
//! to the same [`Profile::from_points`] (interpolating spline, `geometry/profiles.rs`) that the file
//! readers use. The construction's tangency is checked: consecutive pieces must meet in the same
//! point (to [`POSITION_TOLERANCE`]) with the same tangent direction (to [`ANGLE_TOLERANCE`]),
//! unless the definition declares a corner there; a definition that fails is refused with one
//! line naming the piece, the mismatch and its unit.
//!
//! Coordinates of a definition (SI units, m): `y` lateral as in `geometry/profiles.rs` (flange / gauge side
//! at negative y); `h` the height *out of the material* — for a rail the height above its crown
//! (profile `z = -h`), for a wheel its radius minus the nominal rolling radius (profile `z = h`,
//! the SIMPACK radial convention). A *convex* arc has its centre inside the material (below the
//! surface, `h_centre < h`), a *concave* one outside. The chain runs one way in `y` (either way);
//! with `mirror` it is drawn from `y = 0` outwards and mirrored (a symmetric rail head).
//!
//! Built-in definitions (`docs/model.md`, "Wheel and rail profiles", for the sources and the
//! literature check): [`chn60`], the Chinese 60 kg/m rail head (the paper's rail, Section 2.1),
//! and [`lma`], the Chinese LMA worn-type wheel tread (closest public profile to the paper's LM).

use crate::geometry::profiles::{Profile, ProfileError, ProfileKind};

/// Largest position mismatch accepted at a junction, m: the arc data of the built-in profiles are
/// given to 1 µm (three decimals in mm) and their own rounding leaves up to 0.65 µm (CHN60 R80 /
/// R13). A mismatch within it is closed by moving the next piece along `h` (its slopes unchanged).
pub const POSITION_TOLERANCE: f64 = 1e-6;
/// Largest tangent-direction mismatch accepted at a junction, rad (0.5 mrad): three times the
/// largest the built-in data leave by rounding (0.15 mrad, LMA flank / R14), and small against the
/// contact angles the geometry resolves (a kink of 0.5 mrad is a contact-angle jump of 0.5 mrad).
pub const ANGLE_TOLERANCE: f64 = 5e-4;
/// Sample spacing along each piece, m: the spline through the samples (`geometry/profiles.rs`) then
/// reproduces a 13 mm arc to far below 1 nm between samples (interpolation error ~ h^4 / R^3).
pub const SAMPLE_STEP: f64 = 0.1e-3;

/// Where a piece ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum End {
    /// At this lateral coordinate, m.
    AtY(f64),
    /// At its tangent point with the next piece: arc → line where the arc's slope is the line's;
    /// arc → arc on the line through the two centres; line → arc at the foot of the
    /// perpendicular from the arc's centre. Whether the next piece then really touches there is
    /// checked like any junction.
    Tangent,
}

/// The geometry of a piece.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// Circular arc of `radius` (m) about `centre` (y, h) (m); `convex`: centre inside the material.
    Arc {
        /// Radius, m.
        radius: f64,
        /// Centre (y, h), m.
        centre: (f64, f64),
        /// Centre inside the material (below the surface).
        convex: bool,
    },
    /// Straight piece of slope `dh/dy` (-), starting where the previous piece ends.
    Line {
        /// Slope dh/dy, -.
        slope: f64,
    },
}

/// One piece of a definition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// Its geometry.
    pub shape: Shape,
    /// Where it ends.
    pub end: End,
    /// A corner of the design precedes it (its tangent direction may differ from the previous
    /// piece's; the position must still match).
    pub corner_before: bool,
}

impl Piece {
    /// A convex arc (centre below the surface): radius (m), centre (y, h) (m).
    pub fn convex_arc(radius: f64, centre: (f64, f64), end: End) -> Self {
        Self {
            shape: Shape::Arc {
                radius,
                centre,
                convex: true,
            },
            end,
            corner_before: false,
        }
    }

    /// A concave arc (centre above the surface): radius (m), centre (y, h) (m).
    pub fn concave_arc(radius: f64, centre: (f64, f64), end: End) -> Self {
        Self {
            shape: Shape::Arc {
                radius,
                centre,
                convex: false,
            },
            end,
            corner_before: false,
        }
    }

    /// A straight piece of slope `dh/dy` (-).
    pub fn line(slope: f64, end: End) -> Self {
        Self {
            shape: Shape::Line { slope },
            end,
            corner_before: false,
        }
    }

    /// The same piece after a declared corner of the design.
    pub fn after_corner(mut self) -> Self {
        self.corner_before = true;
        self
    }

    fn label(&self) -> String {
        // mm, rounded to the nm so that 13e-3 m prints as 13
        let mm = |v: f64| (v * 1e9).round() / 1e6;
        match self.shape {
            Shape::Arc {
                radius,
                centre,
                convex,
            } => format!(
                "{} arc R{} mm about ({}, {}) mm",
                if convex { "convex" } else { "concave" },
                mm(radius),
                mm(centre.0),
                mm(centre.1)
            ),
            Shape::Line { slope } => format!("line of slope {slope}"),
        }
    }
}

/// Where the chain starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// On the first piece (an arc) at this lateral coordinate, m.
    Y(f64),
    /// At the point (y, h), m; a first arc must pass through it.
    Point(f64, f64),
}

/// A profile as a chain of arcs and lines.
#[derive(Debug, Clone, PartialEq)]
pub struct ArcDefinition {
    /// The profile's name.
    pub name: String,
    /// Where the definition comes from (carried into the profile's `source`).
    pub source: String,
    /// Wheel or rail (decides `z = h` or `z = -h`).
    pub kind: ProfileKind,
    /// Start of the chain.
    pub start: Start,
    /// The pieces in order along the chain.
    pub pieces: Vec<Piece>,
    /// Draw the chain from `y = 0` outwards and mirror it about `y = 0`.
    pub mirror: bool,
}

fn perr(message: String) -> ProfileError {
    ProfileError { message }
}

/// Tangent direction as an angle of `dh/dy`, wrapped into (-pi/2, pi/2] (a vertical tangent is
/// one direction, whichever sign it is computed with).
fn wrap(a: f64) -> f64 {
    let mut a = a;
    while a <= -std::f64::consts::FRAC_PI_2 {
        a += std::f64::consts::PI;
    }
    while a > std::f64::consts::FRAC_PI_2 {
        a -= std::f64::consts::PI;
    }
    a
}

/// Height and tangent angle of an arc's surface branch at `y`, or None outside its reach.
fn arc_at(radius: f64, centre: (f64, f64), convex: bool, y: f64) -> Option<(f64, f64)> {
    let u = y - centre.0;
    let d = radius * radius - u * u;
    if d < -1e-12 * radius * radius {
        return None;
    }
    let s = d.max(0.0).sqrt();
    // convex: h = hc + s, dh/dy = -u/s; concave: h = hc - s, dh/dy = u/s
    if convex {
        Some((centre.1 + s, (-u).atan2(s)))
    } else {
        Some((centre.1 - s, u.atan2(s)))
    }
}

impl ArcDefinition {
    fn err_at(&self, k: usize, what: String) -> ProfileError {
        perr(format!(
            "profile {}: piece {} ({}): {what}",
            self.name,
            k + 1,
            self.pieces[k].label()
        ))
    }

    /// Lateral coordinate where piece `k` ends, the chain being at (y, h) at its start.
    fn end_y(&self, k: usize, y: f64, h: f64) -> Result<f64, ProfileError> {
        let p = &self.pieces[k];
        match p.end {
            End::AtY(v) => Ok(v),
            End::Tangent => {
                let next = self.pieces.get(k + 1).ok_or_else(|| {
                    self.err_at(
                        k,
                        "ends at its tangent point with the next piece, but it is the last piece"
                            .into(),
                    )
                })?;
                match (p.shape, next.shape) {
                    (
                        Shape::Arc {
                            radius,
                            centre,
                            convex,
                            ..
                        },
                        Shape::Line { slope },
                    ) => {
                        // the point of the branch where dh/dy = slope
                        let u = slope * radius / (1.0 + slope * slope).sqrt();
                        Ok(centre.0 + if convex { -u } else { u })
                    }
                    (
                        Shape::Arc {
                            radius: r1,
                            centre: c1,
                            convex: v1,
                        },
                        Shape::Arc {
                            radius: r2,
                            centre: c2,
                            convex: v2,
                        },
                    ) => {
                        let (dy, dh) = (c2.0 - c1.0, c2.1 - c1.1);
                        let d = (dy * dy + dh * dh).sqrt();
                        if d == 0.0 {
                            return Err(self.err_at(
                                k,
                                "has the same centre as the next arc: no tangent point".into(),
                            ));
                        }
                        // same side of the surface: internal tangency, the point on the bigger
                        // circle through the smaller one's centre; opposite sides: external.
                        let t = if v1 != v2 || r1 >= r2 {
                            r1 / d
                        } else {
                            1.0 - r2 / d
                        };
                        Ok(c1.0 + t * dy)
                    }
                    (Shape::Line { slope }, Shape::Arc { centre, .. }) => {
                        let n2 = 1.0 + slope * slope;
                        let t = ((centre.0 - y) + slope * (centre.1 - h)) / n2;
                        Ok(y + t)
                    }
                    (Shape::Line { .. }, Shape::Line { .. }) => Err(self.err_at(
                        k,
                        "ends at its tangent point with the next piece, but two lines have none"
                            .into(),
                    )),
                }
            }
        }
    }

    /// Samples the chain, checks its junctions and builds the profile (spline of `geometry/profiles.rs`).
    pub fn build(&self) -> Result<Profile, ProfileError> {
        let (pts, _) = self.chain()?;
        let zsign = match self.kind {
            ProfileKind::Rail => -1.0,
            ProfileKind::Wheel => 1.0,
        };
        let points: Vec<(f64, f64)> = pts.iter().map(|&(y, h)| (y, zsign * h)).collect();
        Profile::from_points(&self.name, &self.source, self.kind, &points)
    }

    /// The end points (y, h) (m) of the pieces, in chain order (before mirroring), as built.
    pub fn junctions(&self) -> Result<Vec<(f64, f64)>, ProfileError> {
        Ok(self.chain()?.1)
    }

    /// The sampled chain (y, h) (m, mirrored if asked, sorted by y when mirrored) and the piece
    /// ends; checks every junction.
    #[allow(clippy::type_complexity)]
    fn chain(&self) -> Result<(Vec<(f64, f64)>, Vec<(f64, f64)>), ProfileError> {
        if self.pieces.is_empty() {
            return Err(perr(format!("profile {}: no pieces", self.name)));
        }
        let mm = |v: f64| v * 1e3;
        // state of the chain: (y, h, tangent angle), and the sampled points (y, h)
        let (mut y, mut h, mut angle, has_state) = match self.start {
            Start::Point(y0, h0) => (y0, h0, f64::NAN, true),
            Start::Y(y0) => match self.pieces[0].shape {
                Shape::Arc {
                    radius,
                    centre,
                    convex,
                } => {
                    let (h0, a0) = arc_at(radius, centre, convex, y0).ok_or_else(|| {
                        self.err_at(
                            0,
                            format!("the start y = {:.4} mm is outside the arc's reach", mm(y0)),
                        )
                    })?;
                    (y0, h0, a0, false)
                }
                Shape::Line { .. } => {
                    return Err(self.err_at(
                        0,
                        "a chain starting with a line needs a start point (y, h)".into(),
                    ))
                }
            },
        };
        let mut pts = vec![(y, h)];
        let mut ends = Vec::with_capacity(self.pieces.len());
        let mut dir = 0.0;
        for (k, p) in self.pieces.iter().enumerate() {
            // the piece's own height and direction at the junction, and the move along h that
            // makes it pass through the chain's current point
            let (own_h, own_angle) = match p.shape {
                Shape::Arc {
                    radius,
                    centre,
                    convex,
                } => arc_at(radius, centre, convex, y).ok_or_else(|| {
                    self.err_at(
                        k,
                        format!(
                            "does not reach y = {:.4} mm, where the previous piece ends",
                            mm(y)
                        ),
                    )
                })?,
                Shape::Line { slope } => (h, slope.atan()),
            };
            if k > 0 || has_state {
                let dpos = own_h - h;
                if dpos.abs() > POSITION_TOLERANCE {
                    return Err(self.err_at(
                        k,
                        format!(
                            "does not join {} at y = {:.4} mm: position differs by {:.3} µm (allowed {} µm)",
                            if k == 0 { "the start point".to_string() } else { format!("piece {}", k) },
                            mm(y),
                            dpos * 1e6,
                            POSITION_TOLERANCE * 1e6
                        ),
                    ));
                }
                if k > 0 && !p.corner_before {
                    let dang = wrap(own_angle - angle);
                    if dang.abs() > ANGLE_TOLERANCE {
                        return Err(self.err_at(
                            k,
                            format!(
                                "does not join piece {} smoothly at y = {:.4} mm: slope angle differs by {:.3} mrad (allowed {} mrad; declare a corner if the design has one)",
                                k,
                                mm(y),
                                dang * 1e3,
                                ANGLE_TOLERANCE * 1e3
                            ),
                        ));
                    }
                }
            }
            let offset = h - own_h;
            let y1 = self.end_y(k, y, h)?;
            let step = y1 - y;
            if !(step.is_finite() && step != 0.0) || (dir != 0.0 && step * dir < 0.0) {
                return Err(self.err_at(
                    k,
                    format!(
                        "ends at y = {:.4} mm, not beyond its start y = {:.4} mm in the chain's direction",
                        mm(y1),
                        mm(y)
                    ),
                ));
            }
            dir = step.signum();
            match p.shape {
                Shape::Arc {
                    radius,
                    centre,
                    convex,
                } => {
                    if arc_at(radius, centre, convex, y1).is_none() {
                        return Err(self.err_at(
                            k,
                            format!("its end y = {:.4} mm is outside the arc's reach", mm(y1)),
                        ));
                    }
                    // uniform in the angle a with y = yc + R sin a, h = hc +- R cos a
                    let a0 = ((y - centre.0) / radius).clamp(-1.0, 1.0).asin();
                    let a1 = ((y1 - centre.0) / radius).clamp(-1.0, 1.0).asin();
                    let n = ((radius * (a1 - a0).abs() / SAMPLE_STEP).ceil() as usize).max(1);
                    let sign = if convex { 1.0 } else { -1.0 };
                    for i in 1..=n {
                        let a = a0 + (a1 - a0) * i as f64 / n as f64;
                        let yi = if i == n {
                            y1
                        } else {
                            centre.0 + radius * a.sin()
                        };
                        pts.push((yi, centre.1 + sign * radius * a.cos() + offset));
                    }
                    let (h1, ang1) = arc_at(radius, centre, convex, y1).unwrap_or((h, angle));
                    h = h1 + offset;
                    angle = ang1;
                }
                Shape::Line { slope } => {
                    let len = step.abs() * (1.0 + slope * slope).sqrt();
                    let n = ((len / SAMPLE_STEP).ceil() as usize).max(1);
                    for i in 1..=n {
                        let yi = if i == n {
                            y1
                        } else {
                            y + step * i as f64 / n as f64
                        };
                        pts.push((yi, h + slope * (yi - y)));
                    }
                    h += slope * step;
                    angle = slope.atan();
                }
            }
            y = y1;
            ends.push((y, h));
        }
        if self.mirror {
            let (y0, h0) = pts[0];
            let (_, a0) = match self.pieces[0].shape {
                Shape::Arc {
                    radius,
                    centre,
                    convex,
                } => arc_at(radius, centre, convex, y0).unwrap_or((h0, f64::NAN)),
                Shape::Line { slope } => (h0, slope.atan()),
            };
            if y0 != 0.0 || a0.is_nan() || a0.abs() > ANGLE_TOLERANCE {
                return Err(perr(format!(
                    "profile {}: a mirrored chain must start on y = 0 with a horizontal tangent (starts at y = {:.4} mm, slope angle {:.3} mrad)",
                    self.name,
                    mm(y0),
                    a0 * 1e3
                )));
            }
            let mirrored: Vec<(f64, f64)> = pts[1..].iter().map(|&(y, h)| (-y, h)).collect();
            pts.extend(mirrored);
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        Ok((pts, ends))
    }
}

/// Millimetres to metres.
const MM: f64 = 1e-3;

/// Source of the CHN60 arcs, written into results.
pub const CHN60_SOURCE: &str = "Chinese 60 kg/m rail head (CHN60; the paper's rail, Section 2.1), \
generated by railcorr from its arcs: crown R300 about the rail axis, R80 about (+-7.344, -80.123) mm, \
R13 about (+-22.409, -14.838) mm, tangent points computed, then the 1:20 side down to the 73 mm head \
width; arc data as facts of the point table Profile_file/rail_fade.txt of the public repository \
2099193635/VTCM_simulation (no licence stated; the table itself is not used); upright, canted by \
curve.rail_inclination";

/// Source of the LMA arcs, written into results.
pub const LMA_SOURCE: &str = "LMA wheel (Chinese worn-type tread, CRH2/CRH380A EMUs), generated by \
railcorr from its arcs: R25, R12, R15 (convex), 70 degree flank, R14, R90, R450 (concave), 1:40 to \
30 mm, 1:15 to 60 mm, 45 degree chamfer to 65 mm; arc data as facts of standard_profiles/LMA.txt of \
the public repository Legend19960404/Wheel-Rail-Interaction-Dataset (no licence stated; the table \
itself is not used); stands in for the paper's LM wheel, which has no public coordinate definition";

/// Chinese 60 kg/m rail head, upright, origin on the crown (rail axis), `y` from the rail axis:
/// crown R300 about (0, -300) mm, R80 about (±7.344, -80.123) mm, R13 about (±22.409, -14.838)
/// mm, each to its tangent point with the next (|y| = 10.015, 25.332, 35.393 mm; the last 14.189
/// mm below the crown, head width 70.79 mm), then the 1:20 side down to |y| = 36.5 mm (head width
/// 73 mm, 36.33 mm below the crown: deeper than a 28 mm flange reaches).
pub fn chn60() -> ArcDefinition {
    ArcDefinition {
        name: "CHN60".into(),
        source: CHN60_SOURCE.into(),
        kind: ProfileKind::Rail,
        start: Start::Y(0.0),
        pieces: vec![
            Piece::convex_arc(300.0 * MM, (0.0, -300.0 * MM), End::Tangent),
            Piece::convex_arc(80.0 * MM, (-7.344 * MM, -80.123 * MM), End::Tangent),
            Piece::convex_arc(13.0 * MM, (-22.409 * MM, -14.838 * MM), End::Tangent),
            // the gauge side, drawn outwards (towards -y) and down: dh/dy = +20
            Piece::line(20.0, End::AtY(-36.5 * MM)),
        ],
        mirror: true,
    }
}

/// LMA wheel, `y` from the nominal rolling circle (flange back at -70 mm), `h` = radius - r0:
/// R25 about (-45, 6.619) mm from the flange back, R12 about (-54, 16) mm over the flange top
/// (28 mm), R15 about (-54.361, 13.022) mm, the 70° flank, the R14 root about (-24.898, 16.863)
/// mm, R90 about (-5.5, 90.346) mm, R450 about (15.5, 449.733) mm through the rolling circle, each
/// to its tangent point with the next, then 1:40 to 30 mm, 1:15 to 60 mm and a 45° chamfer to 65
/// mm (two corners of the design).
pub fn lma() -> ArcDefinition {
    let flank = -(70.0_f64.to_radians().tan());
    ArcDefinition {
        name: "LMA".into(),
        source: LMA_SOURCE.into(),
        kind: ProfileKind::Wheel,
        start: Start::Y(-70.0 * MM),
        pieces: vec![
            Piece::convex_arc(25.0 * MM, (-45.0 * MM, 6.619 * MM), End::Tangent),
            Piece::convex_arc(12.0 * MM, (-54.0 * MM, 16.0 * MM), End::Tangent),
            Piece::convex_arc(15.0 * MM, (-54.361 * MM, 13.022 * MM), End::Tangent),
            Piece::line(flank, End::Tangent),
            Piece::concave_arc(14.0 * MM, (-24.898 * MM, 16.863 * MM), End::Tangent),
            Piece::concave_arc(90.0 * MM, (-5.5 * MM, 90.346 * MM), End::Tangent),
            Piece::concave_arc(450.0 * MM, (15.5 * MM, 449.733 * MM), End::Tangent),
            Piece::line(-1.0 / 40.0, End::AtY(30.0 * MM)),
            Piece::line(-1.0 / 15.0, End::AtY(60.0 * MM)).after_corner(),
            Piece::line(-1.0, End::AtY(65.0 * MM)).after_corner(),
        ],
        mirror: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rail(pieces: Vec<Piece>, start: Start) -> ArcDefinition {
        ArcDefinition {
            name: "test".into(),
            source: "test".into(),
            kind: ProfileKind::Rail,
            start,
            pieces,
            mirror: false,
        }
    }

    #[test]
    fn a_circle_is_reproduced() {
        // R = 13 mm convex arc over +-10 mm: between the samples the spline stays on the circle
        // (interpolation error ~ h^4/R^3 ~ 1e-13 m inside; the natural end conditions act only
        // within a few samples of the ends).
        let (r, c) = (13.0 * MM, (0.0, -13.0 * MM));
        let p = rail(
            vec![Piece::convex_arc(r, c, End::AtY(10.0 * MM))],
            Start::Y(-10.0 * MM),
        )
        .build()
        .unwrap();
        let mut worst: f64 = 0.0;
        let mut worst_k: f64 = 0.0;
        for i in 0..=400 {
            let y = (-8.0 + 16.0 * i as f64 / 400.0) * MM + 0.0123 * MM;
            let q = p.at_y(y).unwrap();
            let exact = -(c.1 + (r * r - y * y).sqrt()); // z = -h
            worst = worst.max((q.z - exact).abs());
            worst_k = worst_k.max((q.curvature * r - 1.0).abs());
        }
        assert!(worst < 1e-9, "circle: max |dz| = {worst} m");
        assert!(
            worst_k < 1e-4,
            "circle: max relative curvature error {worst_k}"
        );
    }

    #[test]
    fn a_line_is_reproduced() {
        let p = rail(
            vec![Piece::line(0.1, End::AtY(20.0 * MM))],
            Start::Point(-20.0 * MM, 1.0 * MM),
        )
        .build()
        .unwrap();
        for i in 0..=100 {
            let y = (-19.9 + 39.8 * i as f64 / 100.0) * MM;
            let q = p.at_y(y).unwrap();
            let exact = -(1.0 * MM + 0.1 * (y + 20.0 * MM));
            assert!(
                (q.z - exact).abs() < 1e-13,
                "line at {y}: {} vs {exact}",
                q.z
            );
            assert!(q.curvature.abs() < 1e-9 && (q.slope + 0.1).abs() < 1e-12);
        }
    }

    #[test]
    fn a_kink_or_a_gap_is_refused_with_one_line() {
        // R300 then R80, internally tangent at y = 5 mm (R80's centre 220 mm from R300's along
        // the normal there) ...
        let n = (5.0 / 300.0, (1.0 - (5.0f64 / 300.0).powi(2)).sqrt());
        let ok = |dh: f64| {
            rail(
                vec![
                    Piece::convex_arc(300.0 * MM, (0.0, -300.0 * MM), End::AtY(5.0 * MM)),
                    Piece::convex_arc(
                        80.0 * MM,
                        (220.0 * n.0 * MM, (-300.0 + 220.0 * n.1) * MM + dh),
                        End::AtY(15.0 * MM),
                    ),
                ],
                Start::Y(-5.0 * MM),
            )
            .build()
        };
        // ... exact: accepted
        ok(0.0).unwrap();
        // moved up 5 µm: a position mismatch of 5 µm at the junction, refused
        let e = ok(5e-6).unwrap_err().message;
        assert!(
            e.starts_with("profile test: piece 2 (convex arc R80 mm about (3.666667, -80.0")
                && e.contains("does not join piece 1 at y = 5.0000 mm")
                && e.contains("position differs by 5.000 µm (allowed 1 µm)")
                && !e.contains('\n'),
            "{e}"
        );
        // a 1:20 side started at the rounded junction y = 35.39 mm of the issue instead of the
        // R13 tangent point (35.393 mm): a kink of 4.1 mrad, refused
        let mut d = chn60();
        d.pieces[2].end = End::AtY(-35.39 * MM);
        let e = d.build().unwrap_err().message;
        assert!(
            e.starts_with("profile CHN60: piece 4 (line of slope 20)")
                && e.contains("does not join piece 3 smoothly at y = -35.3900 mm")
                && e.contains("4.1")
                && e.contains("mrad"),
            "{e}"
        );
        // the same kink declared as a corner of the design is accepted
        d.pieces[3] = d.pieces[3].after_corner();
        d.build().unwrap();
    }

    #[test]
    fn chn60_junctions_widths_and_radii() {
        let r = chn60().build().unwrap();
        assert_eq!(r.kind, ProfileKind::Rail);
        // the tangent points computed from the centres are the junctions (10.01, 25.33,
        // 35.39 mm at 14.19 mm below the crown), to the 0.01 mm they are given to
        let ends = chn60().junctions().unwrap();
        for (&(y, h), (gy, gh)) in
            ends.iter()
                .zip([(-10.01, -0.167), (-25.33, -2.17), (-35.39, -14.19)])
        {
            assert!(
                (y - gy * MM).abs() < 5e-6 && (h - gh * MM).abs() < 5e-6,
                "junction {gy}: {y} {h}"
            );
        }
        let half_width_at = |depth: f64| {
            // lateral position of the gauge side at `depth` below the crown, by bisection
            let (mut lo, mut hi) = (-36.5 * MM, 0.0);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if r.at_y(mid).unwrap().z > depth {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            -0.5 * (lo + hi)
        };
        // the crown, R80 and R13 zones have their radii (curvature 1/R, z down: convex > 0)
        for (y, radius) in [(0.0, 300.0), (5.0, 300.0), (18.0, 80.0), (30.0, 13.0)] {
            for s in [-1.0, 1.0] {
                let k = r.at_y(s * y * MM).unwrap().curvature;
                assert!(
                    (k * radius * MM - 1.0).abs() < 1e-4,
                    "R at {} mm: {}",
                    s * y,
                    1.0 / k
                );
            }
        }
        // start of the 1:20 side: 14.189 mm below the crown, width 70.786 mm (the issue: 70.79)
        let side_depth = 14.838 - 13.0 * 0.05 / (1.0f64 + 0.0025).sqrt();
        let side_half = 22.409 + 13.0 / (1.0f64 + 0.0025).sqrt();
        assert!((side_depth - 14.19).abs() < 0.005 && (2.0 * side_half - 70.79).abs() < 0.005);
        let w = 2.0 * half_width_at(side_depth * MM);
        assert!(
            (w - 2.0 * side_half * MM).abs() < 1e-7,
            "width at the side start {w}"
        );
        // below it the side widens 1:20 per side; at 14 mm (gauge point, EN 13848-1) the R13 arc:
        let w14 = 2.0 * (22.409 + (169.0f64 - (14.838f64 - 14.0).powi(2)).sqrt());
        assert!(
            (2.0 * half_width_at(14.0 * MM) - w14 * MM).abs() < 1e-7,
            "width at 14 mm"
        );
        assert!((w14 - 70.764).abs() < 5e-4);
        // at 16 mm (the Chinese gauge point) on the side: 70.786 + 2 (16 - 14.189)/20
        let w16 = 2.0 * side_half + 2.0 * (16.0 - side_depth) / 20.0;
        assert!(
            (2.0 * half_width_at(16.0 * MM) - w16 * MM).abs() < 1e-7,
            "width at 16 mm"
        );
        // the deepest point: 73 mm wide
        let (y0, y1) = r.y_range();
        assert!((y0 + 36.5 * MM).abs() < 1e-12 && (y1 - 36.5 * MM).abs() < 1e-12);
        // symmetric, top on the axis at z = 0
        let (ys, zs) = r.points();
        let zmin = zs.iter().cloned().fold(f64::INFINITY, f64::min);
        assert_eq!(zmin, 0.0);
        for k in (0..ys.len()).step_by(53) {
            let m = r.at_y(-ys[k]).unwrap().z;
            assert!((m - zs[k]).abs() < 1e-12, "symmetry at {}", ys[k]);
        }
    }

    #[test]
    fn lma_junctions_flange_and_tread() {
        let w = lma().build().unwrap();
        assert_eq!(w.kind, ProfileKind::Wheel);
        assert!((w.flange_back_y + 0.070).abs() < 1e-15);
        // tread datum: z(0) = 0 at the nominal rolling circle (the arc data give 0.05 µm)
        assert!(w.at_y(0.0).unwrap().z.abs() < 1e-6);
        // flange height 28.0 mm: the top of R12 (16 + 12 mm)
        assert!(
            (w.flange_height() - 28.0 * MM).abs() < 1e-6,
            "{}",
            w.flange_height()
        );
        // flange thickness at 12 mm above the tread datum: on the R14 root,
        // 70 - (24.898 + sqrt(14^2 - (16.863 - 12)^2)) = 31.974 mm
        let closed = 70.0 - (24.898 + (196.0f64 - (16.863f64 - 12.0).powi(2)).sqrt());
        let t = w.flange_thickness(12.0 * MM).unwrap();
        assert!(
            (t - closed * MM).abs() < 1e-6,
            "flange thickness {t} vs {closed} mm"
        );
        // tread slopes: 1:40 between the R450 tangent point (4.2535 mm) and 30 mm, 1:15 beyond
        assert!((w.at_y(15.0 * MM).unwrap().slope + 1.0 / 40.0).abs() < 1e-9);
        assert!((w.at_y(45.0 * MM).unwrap().slope + 1.0 / 15.0).abs() < 1e-9);
        // the tangent points computed from the centres are the junctions, to 2 µm (centres
        // and junctions are both given to 1 µm; on the 70 degree flank a 1 µm shift of the line
        // normal to itself moves its ends by 1 µm / sin 70 deg laterally)
        let ends = lma().junctions().unwrap();
        let given = [
            -62.308, -52.557, -40.265, -38.053, -28.471, -10.75, 4.2535, 30.0, 60.0, 65.0,
        ];
        assert_eq!(ends.len(), given.len());
        for (&(y, _), g) in ends.iter().zip(given) {
            assert!(
                (y - g * MM).abs() < 2e-6,
                "junction {g} mm: built at {} mm",
                y / MM
            );
        }
        let (ys, zs) = w.points();
        assert!(ys.len() > 1000 && zs.len() == ys.len());
    }
}
