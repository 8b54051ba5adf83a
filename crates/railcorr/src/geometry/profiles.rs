//! Wheel and rail profiles: readers for SIMPACK profile files (`.prw` wheel, `.prr` rail) and
//! plain two-column text files, and their interpolation.
//!
//! Coordinates of a profile after reading (SI units, m): `y` lateral, with the flange of a wheel
//! and the gauge face of a rail towards NEGATIVE `y` (a right-hand wheel or rail seen from
//! behind, track `y` to the right), `z` positive DOWNWARDS (the SIMPACK convention). A wheel's
//! origin is its tape-line point (rolling radius `r0` there, radius `r0 + z` elsewhere); a rail's
//! origin is its highest point.
//!
//! Interpolation: an interpolating (not smoothing) natural cubic spline in chord length,
//! `y(s)`, `z(s)`, through the points as given. Why: the benchmark files are exact design
//! geometry (their header says `approx.smooth = 0`), so smoothing would only move the surface;
//! the spline is C2, so the curvature needed for the Hertz ellipse is continuous inside each arc
//! of the design and the near-vertical flanks (gauge face, flange back) stay representable
//! because the parameter is the arc length, not `y`. A monotone (Fritsch–Carlson) interpolant
//! was rejected: it is only C1, its curvature jumps at every point.
//!
//! Built-in profiles are embedded in the binary, so the engine needs no files at run time:
//! `"S1002"` and `"UIC60"` — the Manchester contact benchmark files from the open-source CONTACT
//! program (E.A.H. Vollebregt, Vtech CMCC; Apache License 2.0; see `data/profiles/README.md`) —
//! and `"LMA"` (wheel) and `"CHN60"` (rail), generated from their arcs by `geometry/profile_arcs.rs`
//! (`builtin.rs`: [`Profile::builtin`], [`Profile::load`]).

crate::error::input_error!(
    /// A profile that cannot be read or used: the message names the file or argument and the reason.
    ProfileError
);

fn perr(message: String) -> ProfileError {
    ProfileError { message }
}

/// Wheel or rail.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProfileKind {
    /// A wheel profile (SIMPACK `type = 1`).
    Wheel,
    /// A rail profile (SIMPACK `type = 0`).
    Rail,
}

/// A point of a profile with its local derivatives, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfilePoint {
    /// Lateral coordinate, m.
    pub y: f64,
    /// Vertical coordinate, positive down, m.
    pub z: f64,
    /// Slope dz/dy, -.
    pub slope: f64,
    /// Signed curvature of the curve in the (y, z-down) plane, 1/m: positive where `z(y)` is
    /// convex (z'' > 0), i.e. a convex rail head; a convex wheel tread has negative values.
    pub curvature: f64,
}

/// A point of a profile found along a tangent line ([`Profile::along_tangent`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TangentPoint {
    /// Normal distance from the line, m (z down: positive below it).
    pub normal: f64,
    /// Lateral coordinate, m, and slope dz/dy (-).
    pub y: f64,
    pub slope: f64,
    /// Spline (arc-length) parameter, m.
    pub s: f64,
}

/// A wheel or rail profile: points (m) and their interpolating parametric cubic spline.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Name: the built-in name or the file path.
    pub name: String,
    /// Where it comes from (file comment, attribution), for the results' attributes.
    pub source: String,
    /// Wheel or rail.
    pub kind: ProfileKind,
    /// Rail inclination (slope, -) already built into the points (the benchmark UIC60 file is
    /// canted 1:40); 0 for an upright rail and for wheels.
    pub built_in_inclination: f64,
    /// For a wheel: lateral coordinate of the flange back (inner face), m (S1002: -70 mm from
    /// the tape line, EN 13715); for files, the smallest `y` of the points.
    pub flange_back_y: f64,
    y: Vec<f64>,
    z: Vec<f64>,
    s: Vec<f64>,
    my: Vec<f64>,
    mz: Vec<f64>,
}

/// Second derivatives of the natural cubic spline through (t_i, v_i) (Thomas algorithm).
fn natural_spline(t: &[f64], v: &[f64]) -> Vec<f64> {
    let n = t.len();
    let mut m = vec![0.0; n];
    if n < 3 {
        return m;
    }
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    for i in 1..n - 1 {
        let h0 = t[i] - t[i - 1];
        let h1 = t[i + 1] - t[i];
        let a = h0 / 6.0;
        let b = (h0 + h1) / 3.0;
        let cc = h1 / 6.0;
        let r = (v[i + 1] - v[i]) / h1 - (v[i] - v[i - 1]) / h0;
        let denom = b - a * c[i - 1];
        c[i] = cc / denom;
        d[i] = (r - a * d[i - 1]) / denom;
    }
    for i in (1..n - 1).rev() {
        m[i] = d[i] - c[i] * m[i + 1];
    }
    m
}

impl Profile {
    /// Builds a profile from points (m) in the conventions of the module doc; sorts them by `y`.
    pub fn from_points(
        name: &str,
        source: &str,
        kind: ProfileKind,
        points: &[(f64, f64)],
    ) -> Result<Self, ProfileError> {
        if points.len() < 4 {
            return Err(perr(format!(
                "profile {name}: {} points; at least 4 are needed",
                points.len()
            )));
        }
        if let Some((i, p)) = points
            .iter()
            .enumerate()
            .find(|(_, p)| !(p.0.is_finite() && p.1.is_finite()))
        {
            return Err(perr(format!(
                "profile {name}: point {} = ({}, {}) is not finite",
                i + 1,
                p.0,
                p.1
            )));
        }
        let mut pts = points.to_vec();
        if pts[0].0 > pts[pts.len() - 1].0 {
            pts.reverse();
        }
        // The contact search takes z as a function of y: the points must run one way in y.
        for w in pts.windows(2) {
            if w[1].0 <= w[0].0 {
                return Err(perr(format!(
                    "profile {name}: lateral coordinates are not strictly monotone near y = {:.4} mm \
                     (an overhanging or repeated point); the contact search needs z as a function of y",
                    w[0].0 * 1e3
                )));
            }
        }
        let y: Vec<f64> = pts.iter().map(|p| p.0).collect();
        let z: Vec<f64> = pts.iter().map(|p| p.1).collect();
        let mut s = Vec::with_capacity(y.len());
        s.push(0.0);
        for i in 1..y.len() {
            let ds = ((y[i] - y[i - 1]).powi(2) + (z[i] - z[i - 1]).powi(2)).sqrt();
            s.push(s[i - 1] + ds);
        }
        let my = natural_spline(&s, &y);
        let mz = natural_spline(&s, &z);
        let flange_back_y = y[0];
        Ok(Self {
            name: name.to_string(),
            source: source.to_string(),
            kind,
            built_in_inclination: 0.0,
            flange_back_y,
            y,
            z,
            s,
            my,
            mz,
        })
    }

    /// Reads a SIMPACK profile file's text (`.prw`/`.prr`): header `type`, then in
    /// `spline.begin` the processing flags applied in SIMPACK's numbered order — shift.y/z (2),
    /// rotate (3), bound.y/z (4, when min < max), mirror.y/z (5), inversion (6, order only),
    /// units.len.f / units.ang.f (7, user units per m / per rad) — and the points between
    /// `point.begin` and `point.end` (y, z[, weight]; `!` starts a comment).
    pub fn from_simpack_str(name: &str, text: &str) -> Result<Self, ProfileError> {
        let mut kind = None;
        let mut comment = String::new();
        let mut flags: Vec<(String, f64)> = Vec::new();
        let mut pts = Vec::new();
        let mut in_points = false;
        for (lineno, raw) in text.lines().enumerate() {
            let line = raw.split('!').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            if line.starts_with("point.begin") {
                in_points = true;
                continue;
            }
            if line.starts_with("point.end") {
                in_points = false;
                continue;
            }
            if in_points {
                let mut it = line
                    .split(|c: char| c.is_whitespace() || c == ',')
                    .filter(|t| !t.is_empty());
                let (a, b) = (it.next(), it.next());
                let parse = |t: Option<&str>| t.and_then(|t| t.parse::<f64>().ok());
                match (parse(a), parse(b)) {
                    (Some(y), Some(z)) => pts.push((y, z)),
                    _ => {
                        return Err(perr(format!(
                            "profile {name}, line {}: \"{line}\" is not a point (two numbers y z)",
                            lineno + 1
                        )))
                    }
                }
                continue;
            }
            if let Some((k, v)) = line.split_once('=') {
                let k = k.trim();
                let v = v.trim();
                if k == "comment" {
                    comment = v.trim_matches('\'').trim().to_string();
                } else if k == "type" && kind.is_none() {
                    kind = match v.parse::<i64>() {
                        Ok(0) => Some(ProfileKind::Rail),
                        Ok(1) => Some(ProfileKind::Wheel),
                        _ => {
                            return Err(perr(format!(
                            "profile {name}, line {}: type = {v}: must be 0 (rail) or 1 (wheel)",
                            lineno + 1
                        )))
                        }
                    };
                } else if let Ok(x) = v.trim_matches('\'').parse::<f64>() {
                    flags.push((k.to_string(), x));
                }
            }
        }
        let kind = kind.ok_or_else(|| {
            perr(format!(
                "profile {name}: no header `type = 0|1` (rail|wheel); not a SIMPACK profile"
            ))
        })?;
        if pts.is_empty() {
            return Err(perr(format!(
                "profile {name}: no points between point.begin and point.end"
            )));
        }
        let get = |k: &str, d: f64| {
            flags
                .iter()
                .rev()
                .find(|(n, _)| n == k)
                .map_or(d, |(_, v)| *v)
        };
        let len_f = get("units.len.f", 1.0);
        let ang_f = get("units.ang.f", 1.0);
        let unit_ok = |f: f64| f.is_finite() && f > 0.0;
        if !unit_ok(len_f) || !unit_ok(ang_f) {
            return Err(perr(format!(
                "profile {name}: units.len.f = {len_f}, units.ang.f = {ang_f}: must be > 0 (user units per m, per rad)"
            )));
        }
        let (sy, sz) = (get("shift.y", 0.0), get("shift.z", 0.0));
        let rot = get("rotate", 0.0) / ang_f;
        let (bymin, bymax) = (get("bound.y.min", 1.0), get("bound.y.max", 0.0));
        let (bzmin, bzmax) = (get("bound.z.min", 1.0), get("bound.z.max", 0.0));
        let (mir_y, mir_z) = (get("mirror.y", 0.0) != 0.0, get("mirror.z", 0.0) != 0.0);
        let (cr, sr) = (rot.cos(), rot.sin());
        let mut out = Vec::with_capacity(pts.len());
        for &(y0, z0) in &pts {
            let (y1, z1) = (y0 + sy, z0 + sz);
            let (y2, z2) = (cr * y1 - sr * z1, sr * y1 + cr * z1);
            if bymin < bymax && !(bymin..=bymax).contains(&y2) {
                continue;
            }
            if bzmin < bzmax && !(bzmin..=bzmax).contains(&z2) {
                continue;
            }
            let y3 = if mir_y { -y2 } else { y2 };
            let z3 = if mir_z { -z2 } else { z2 };
            out.push((y3 / len_f, z3 / len_f));
        }
        let smooth = get("approx.smooth", 0.0);
        let mut source = if comment.is_empty() {
            format!("SIMPACK file {name}")
        } else {
            comment
        };
        if smooth != 0.0 {
            source.push_str(&format!(
                " (approx.smooth = {smooth} in the file is not applied: railcorr interpolates)"
            ));
        }
        Self::from_points(name, &source, kind, &out)
    }

    /// Reads a plain two-column text file's content: `y z` per line in mm (separated by spaces,
    /// tabs, commas or semicolons), in the conventions of the module doc (flange / gauge side at
    /// negative y, z down); lines starting with `#`, `!` or `%` and non-numeric header lines
    /// before the first point are skipped.
    pub fn from_two_columns_str(
        name: &str,
        kind: ProfileKind,
        text: &str,
    ) -> Result<Self, ProfileError> {
        let mut pts = Vec::new();
        for (lineno, raw) in text.lines().enumerate() {
            let line = raw.trim();
            if line.is_empty()
                || line.starts_with('#')
                || line.starts_with('!')
                || line.starts_with('%')
            {
                continue;
            }
            let toks: Vec<&str> = line
                .split(|c: char| c.is_whitespace() || c == ',' || c == ';')
                .filter(|t| !t.is_empty())
                .collect();
            let nums: Vec<Option<f64>> = toks.iter().map(|t| t.parse::<f64>().ok()).collect();
            match (
                nums.first().copied().flatten(),
                nums.get(1).copied().flatten(),
            ) {
                (Some(y), Some(z)) => pts.push((y * 1e-3, z * 1e-3)),
                _ if pts.is_empty() => continue, // a header line
                _ => {
                    return Err(perr(format!(
                    "profile {name}, line {}: \"{line}\" is not a point (two numbers y z in mm)",
                    lineno + 1
                )))
                }
            }
        }
        Self::from_points(name, &format!("two-column file {name} (mm)"), kind, &pts)
    }

    /// The points (m), sorted by increasing y.
    pub fn points(&self) -> (&[f64], &[f64]) {
        (&self.y, &self.z)
    }

    /// Lateral extent (y_min, y_max), m.
    pub fn y_range(&self) -> (f64, f64) {
        (self.y[0], self.y[self.y.len() - 1])
    }

    /// Total arc length of the spline parameter, m.
    pub fn arc_length(&self) -> f64 {
        self.s[self.s.len() - 1]
    }

    /// Spline values and first and second derivatives in s on segment i at s.
    #[inline]
    fn seg_eval(&self, i: usize, s: f64) -> [f64; 6] {
        let h = self.s[i + 1] - self.s[i];
        let a = (self.s[i + 1] - s) / h;
        let b = (s - self.s[i]) / h;
        let f = |v: &[f64], m: &[f64]| {
            let val = a * v[i]
                + b * v[i + 1]
                + ((a * a * a - a) * m[i] + (b * b * b - b) * m[i + 1]) * h * h / 6.0;
            let d1 = (v[i + 1] - v[i]) / h - (3.0 * a * a - 1.0) / 6.0 * h * m[i]
                + (3.0 * b * b - 1.0) / 6.0 * h * m[i + 1];
            let d2 = a * m[i] + b * m[i + 1];
            (val, d1, d2)
        };
        let (y, y1, y2) = f(&self.y, &self.my);
        let (z, z1, z2) = f(&self.z, &self.mz);
        [y, y1, y2, z, z1, z2]
    }

    fn point_from(&self, e: [f64; 6]) -> ProfilePoint {
        let [y, y1, y2, z, z1, z2] = e;
        let q = (y1 * y1 + z1 * z1).sqrt();
        ProfilePoint {
            y,
            z,
            slope: z1 / y1,
            curvature: (y1 * z2 - z1 * y2) / (q * q * q),
        }
    }

    /// The point at arc-length parameter `s` (m, clamped to [0, arc_length]).
    pub fn at_arc(&self, s: f64) -> ProfilePoint {
        let s = s.clamp(0.0, self.arc_length());
        let i = match self.s.binary_search_by(|v| v.total_cmp(&s)) {
            Ok(i) => i.min(self.s.len() - 2),
            Err(i) => i.saturating_sub(1).min(self.s.len() - 2),
        };
        self.point_from(self.seg_eval(i, s))
    }

    /// The point at lateral coordinate `y` (m), or None outside the profile: solves y(s) = y on
    /// the knot interval holding y (Newton safeguarded by bisection).
    pub fn at_y(&self, y: f64) -> Option<ProfilePoint> {
        self.locate_y(y).map(|(_, e)| self.point_from(e))
    }

    /// The point at lateral coordinate `y` (as [`Profile::at_y`]) and its arc-length
    /// parameter (m), or None outside the profile.
    pub fn at_y_with_arc(&self, y: f64) -> Option<(ProfilePoint, f64)> {
        self.locate_y(y).map(|(s, e)| (self.point_from(e), s))
    }

    /// The spline parameter s and the spline values at lateral coordinate y (see `at_y`).
    fn locate_y(&self, y: f64) -> Option<(f64, [f64; 6])> {
        let n = self.y.len();
        if !(y >= self.y[0] && y <= self.y[n - 1]) {
            return None;
        }
        let i = match self.y.binary_search_by(|v| v.total_cmp(&y)) {
            Ok(i) => i.min(n - 2),
            Err(i) => i.saturating_sub(1).min(n - 2),
        };
        let (mut lo, mut hi) = (self.s[i], self.s[i + 1]);
        let mut s = lo + (hi - lo) * (y - self.y[i]) / (self.y[i + 1] - self.y[i]);
        let mut e = self.seg_eval(i, s);
        for _ in 0..60 {
            let f = e[0] - y;
            if f.abs() < 1e-13 {
                break;
            }
            if f > 0.0 {
                hi = s;
            } else {
                lo = s;
            }
            let mut next = s - f / e[1];
            let inside = next > lo && next < hi;
            if !inside {
                next = 0.5 * (lo + hi);
            }
            s = next;
            e = self.seg_eval(i, s);
        }
        Some((s, e))
    }

    /// The knot interval holding arc-length parameter s (clamped to the profile), starting the
    /// search at interval `i` (the previous one: the solves along a patch move little).
    fn segment_near(&self, mut i: usize, s: f64) -> usize {
        let last = self.s.len() - 2;
        i = i.min(last);
        while i > 0 && s < self.s[i] {
            i -= 1;
        }
        while i < last && s > self.s[i + 1] {
            i += 1;
        }
        i
    }

    /// The point of the profile at tangential distance `t` (m) along the line through the
    /// profile point `(yc, zc)` with unit tangent `(cos th, sin th)`: solves
    /// `(q(s) - q_c) . T = t` for the spline parameter s by Newton's method from `s_guess`
    /// (m; e.g. the solution of a neighbouring t). Returns the point's normal distance from
    /// the line `(q - q_c) . N`, N = (-sin th, cos th) (z down: positive below it), its y, its
    /// slope dz/dy and its parameter s; None when the point lies beyond the profile's ends or
    /// the profile runs along the normal there. The parameter is the arc length of the
    /// spline, so `dF/ds = q'(s) . T` is the cosine between the two tangents: one Newton
    /// iteration per digit pair, no inner solve for y (`crate::wear::patch_gap`).
    pub fn along_tangent(
        &self,
        (yc, zc): (f64, f64),
        th: f64,
        t: f64,
        s_guess: f64,
    ) -> Option<TangentPoint> {
        let (sn, cs) = th.sin_cos();
        let end = self.arc_length();
        let mut s = s_guess.clamp(0.0, end);
        let mut i = self.segment_near(self.s.partition_point(|v| *v < s).saturating_sub(1), s);
        let mut e = self.seg_eval(i, s);
        for _ in 0..30 {
            let f = (e[0] - yc) * cs + (e[3] - zc) * sn - t;
            let d = e[1] * cs + e[4] * sn;
            if d.abs() < 1e-6 * e[1].hypot(e[4]) {
                return None;
            }
            let step = f / d;
            let next = s - step;
            if !(0.0..=end).contains(&next) {
                // the root lies beyond an end (F is monotone near it: the tangents agree)
                if s == 0.0 || s == end {
                    return None;
                }
                s = next.clamp(0.0, end);
            } else {
                s = next;
            }
            i = self.segment_near(i, s);
            e = self.seg_eval(i, s);
            if step.abs() < 1e-12 {
                break;
            }
        }
        Some(TangentPoint {
            normal: -(e[0] - yc) * sn + (e[3] - zc) * cs,
            y: e[0],
            slope: e[4] / e[1],
            s,
        })
    }

    /// A wheel's flange height, m: the largest `z` (radius above the tape circle), refined on the
    /// spline around the highest point (S1002, LMA: 28 mm).
    pub fn flange_height(&self) -> f64 {
        let k = (0..self.z.len())
            .max_by(|&a, &b| self.z[a].total_cmp(&self.z[b]))
            .unwrap_or(0);
        let (mut a, mut b) = (
            self.s[k.saturating_sub(1)],
            self.s[(k + 1).min(self.s.len() - 1)],
        );
        // golden section on -z(s) over the two knot intervals around the highest point
        const R: f64 = 0.618_033_988_749_894_9;
        while b - a > 1e-12 {
            let (c, d) = (b - R * (b - a), a + R * (b - a));
            if self.at_arc(c).z > self.at_arc(d).z {
                b = d;
            } else {
                a = c;
            }
        }
        self.at_arc(0.5 * (a + b)).z.max(self.z[k])
    }

    /// A wheel's flange thickness, m, at `height` (m) above the tape circle: from the flange back
    /// (`flange_back_y`) to the flange face at that height, between the flange top and the tape
    /// line. None where the face does not reach `height`. Conventions: EN 15313 measures S1002 at
    /// 10 mm (nominal 32.5 mm); the Chinese LM / LMA treads at 12 mm.
    pub fn flange_thickness(&self, height: f64) -> Option<f64> {
        let top = (0..self.z.len()).max_by(|&a, &b| self.z[a].total_cmp(&self.z[b]))?;
        let (mut lo, mut hi) = (self.y[top], 0.0);
        let z_at = |y: f64| self.at_y(y).map(|p| p.z);
        if !(height > z_at(hi)? && height <= z_at(lo)?) {
            return None;
        }
        // z falls from the flange top to the tape line: bisection in y
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if z_at(mid)? >= height {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(0.5 * (lo + hi) - self.flange_back_y)
    }

    /// The profile rotated by `angle` (rad) about its origin so that its surface normal turns
    /// towards negative y (a rail canted towards the track centre), then shifted vertically so
    /// that its highest point is at z = 0.
    pub fn rotated_towards_gauge(&self, angle: f64) -> Result<Self, ProfileError> {
        let (c, s) = (angle.cos(), angle.sin());
        let pts: Vec<(f64, f64)> = self
            .y
            .iter()
            .zip(&self.z)
            .map(|(&y, &z)| (c * y + s * z, -s * y + c * z))
            .collect();
        let zmin = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        let pts: Vec<(f64, f64)> = pts.iter().map(|p| (p.0, p.1 - zmin)).collect();
        let mut p = Self::from_points(&self.name, &self.source, self.kind, &pts)?;
        p.built_in_inclination = self.built_in_inclination + angle.tan();
        p.flange_back_y = self.flange_back_y;
        Ok(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtins_read_with_header_flags() {
        let w = Profile::builtin("S1002").unwrap();
        assert_eq!(w.kind, ProfileKind::Wheel);
        let (y0, y1) = w.y_range();
        // mirror.y = 1: the flange (28 mm high, EN 13715) at negative y, within 70 mm of the tape line.
        assert!(
            (y0 + 0.0696).abs() < 1e-4 && (y1 - 0.060).abs() < 1e-4,
            "{y0} {y1}"
        );
        let tip = w.points().1.iter().cloned().fold(f64::MIN, f64::max);
        assert!((tip - 0.0277).abs() < 5e-4, "flange height {tip}");
        // EN 13715 S1002: flange height 28 mm, flange thickness 32.5 mm measured 10 mm above the
        // tape circle from the flange back (EN 15313's convention)
        assert!(
            (w.flange_height() - 0.028).abs() < 1e-5,
            "{}",
            w.flange_height()
        );
        let t = w.flange_thickness(0.010).unwrap();
        assert!((t - 0.0325).abs() < 1e-5, "flange thickness {t}");
        assert!(w.flange_thickness(0.030).is_none() && w.flange_thickness(-0.001).is_none());
        let r = Profile::builtin("uic60").unwrap();
        assert_eq!(r.kind, ProfileKind::Rail);
        let p = r.at_y(0.0).unwrap();
        assert!(p.z.abs() < 1e-5);
    }

    #[test]
    fn spline_reproduces_points_and_crown_radius() {
        let r = Profile::builtin("UIC60").unwrap();
        let (ys, zs) = r.points();
        for k in (0..ys.len()).step_by(37) {
            let p = r.at_y(ys[k]).unwrap();
            assert!((p.z - zs[k]).abs() < 1e-9);
        }
        // UIC60 (EN 13674-1) crown radius 300 mm at the top of the head.
        let c = r.at_y(0.0).unwrap().curvature;
        assert!((1.0 / c - 0.300).abs() < 0.01, "crown radius {}", 1.0 / c);
    }

    #[test]
    fn two_column_and_errors() {
        let txt = "# y z\ny z\n-10 1\n0 0\n10 1\n20 4\n";
        let p = Profile::from_two_columns_str("t", ProfileKind::Rail, txt).unwrap();
        assert!((p.at_y(0.005).unwrap().z - 0.00025).abs() < 1e-4);
        let e = Profile::from_two_columns_str("t", ProfileKind::Rail, "0 0\n1 1\n1 2\n3 3\n")
            .unwrap_err();
        assert!(e.message.contains("monotone"), "{}", e.message);
        let e = Profile::load("/nonexistent/x.prw", ProfileKind::Wheel).unwrap_err();
        assert!(e.message.contains("cannot be read"), "{}", e.message);
        let e = Profile::load("UIC60", ProfileKind::Wheel).unwrap_err();
        assert!(e.message.contains("rail profile"), "{}", e.message);
    }
}
