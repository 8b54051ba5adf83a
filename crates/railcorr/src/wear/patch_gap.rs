//! The undeformed distance h of Eq. 22 on the potential contact area of one patch, from the two
//! PROFILES (paper Section 2.2.1: the non-Hertzian theory "does not include the radii of
//! curvature"), plus the initial irregularity w_30 and the accumulated wear w_3J^(m).
//!
//! The contact grid (Kalker's x along the rolling direction, y along the contact tangent, the
//! patch's creepage frame of `crate::dynamics::coupled`) has its origin at the patch's contact point. Across
//! (y), the rail and the wheel profiles are each written in the frame of their common tangent at
//! the contact point — the rail at its lateral coordinate `rail_y`, the wheel at `wheel_y`, each
//! profile in its own frame (both have the flange / gauge side negative and z down, so their
//! lateral axes run the same way) — and the gap of column j is the difference of the two
//! surfaces' normal distances from that tangent at the tangential coordinate t_j:
//! `h_lat(t) = n_rail(t) - n_wheel(t)`, exact for the profiles (no Hertz curvature), touching at
//! t = 0 with a common tangent (the wheelset's roll only turns the wheel frame, which the common
//! tangent absorbs). Along x the rail is prismatic and the wheel a body of revolution: the
//! wheel's curvature in the rolling direction `cos(delta) / r` gives `x^2 cos(delta) / (2 r)`.
//! The grid's +y is the track's +y side of the contact tangent (`crate::dynamics::coupled`, step 5): the
//! profile's increasing y on the right rail, decreasing on the left one.
//!
//! Each patch's potential contact area is its own zone of the wheel profile (tread or flange,
//! split where `crate::geometry::contact_geometry` splits them): the elements where the wheel point lies in
//! the other zone are outside it (the other patch is solved apart, with its own load of Eq. 19).
//!
//! Irregularity and wear: at each element, the initial vertical irregularity W at the element's
//! own point of the rail (s + x, y_rail(t)) is a vertical drop of the surface, seen along the
//! contact normal as `W cos(theta) / cos(theta - theta_c)` (theta the rail's local slope angle,
//! theta_c the contact tangent's); the accumulated wear is a depth d normal to the surface
//! (`crate::surface::rail_surface`), seen as `d / cos(theta - theta_c)`. Both increase h.
//!
//! No allocation after construction.

use crate::geometry::profiles::Profile;
use crate::rolling_contact::Grid;
use crate::surface::excitation::Excitation;
use crate::surface::rail_surface::SurfaceGrid;

/// Gap of a column that lies outside either profile (no contact possible there), m.
pub const OUTSIDE_GAP: f64 = 1e-2;

/// Where one patch is, as the dynamics give it (`crate::dynamics::coupled::PatchReport`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PatchPlace {
    /// Rail side (0 left, 1 right).
    pub side: usize,
    /// Distance of the contact point along the track, m.
    pub s: f64,
    /// Lateral coordinates of the contact point on the rail and wheel profiles, m.
    pub rail_y: f64,
    pub wheel_y: f64,
    /// Contact angle (rad) and rolling radius (m).
    pub contact_angle: f64,
    pub rolling_radius: f64,
    /// The patch: 0 tread, 1 flange (`crate::dynamics::coupled::PATCH_NAMES`).
    pub zone: usize,
}

/// The gap builder of one patch: profiles, grid, work arrays.
#[derive(Clone, Debug)]
pub struct PatchGap {
    wheel: Profile,
    rail: Profile,
    /// Wheel-profile y separating the flange zone (below) from the tread zone, m
    /// (`WheelsetGeometry::flange_zone_y`): each patch's potential contact area is its own
    /// zone of the wheel, the other patch is solved apart with its own load.
    flange_zone_y: f64,
    pub grid: Grid,
    /// The gap h (m), (ny, nx) row-major as the contact solver takes it.
    pub gap: Vec<f64>,
    /// Lateral coordinate on the rail profile of each column (m; NaN outside the profile).
    pub rail_y: Vec<f64>,
    /// 1 / cos(theta_j - theta_c) of each column (the normal of the contact plane against the
    /// rail's local normal).
    pub obliquity: Vec<f64>,
    /// cos(theta_j) of each column.
    pub cos_local: Vec<f64>,
}

impl PatchGap {
    /// For the wheel profile and the PLACED rail profile (after inclination,
    /// `WheelsetGeometry::rail_profile`), on a contact grid centred on the contact point.
    pub fn new(wheel: &Profile, rail: &Profile, flange_zone_y: f64, grid: Grid) -> Self {
        let n = grid.len();
        PatchGap {
            wheel: wheel.clone(),
            rail: rail.clone(),
            flange_zone_y,
            gap: vec![0.0; n],
            rail_y: vec![f64::NAN; grid.ny],
            obliquity: vec![1.0; grid.ny],
            cos_local: vec![1.0; grid.ny],
            grid,
        }
    }

    /// Builds the gap of a patch at `place`: profiles, plus the initial irregularity of
    /// `excitation` (its `initial`, without wear) and the normal wear depth of the `wear` fields
    /// (each on `surface`, summed with its weight). Returns false when the contact point itself lies outside a
    /// profile.
    pub fn fill(
        &mut self,
        place: &PatchPlace,
        excitation: &Excitation,
        surface: &SurfaceGrid,
        wear: &[(&[f64], f64)],
    ) -> bool {
        let g = self.grid;
        let Some((rc, sr0)) = self.rail.at_y_with_arc(place.rail_y) else {
            return false;
        };
        let Some((wc, sw0)) = self.wheel.at_y_with_arc(place.wheel_y) else {
            return false;
        };
        let th_r = rc.slope.atan();
        let th_w = wc.slope.atan();
        // Grid +y along the profile's increasing y on the right rail, decreasing on the left.
        let sigma = if place.side == 1 { 1.0 } else { -1.0 };
        let kx = place.contact_angle.cos() / place.rolling_radius;
        // Each column's profile points by Newton along the contact tangent, started from the
        // neighbouring column's (the arc length advances about as the tangent coordinate).
        let (mut sr, mut sw, mut t_prev) = (sr0, sw0, 0.0);
        for j in 0..g.ny {
            let t = sigma * g.y(j);
            let r = self
                .rail
                .along_tangent((place.rail_y, rc.z), th_r, t, sr + (t - t_prev));
            let w = self
                .wheel
                .along_tangent((place.wheel_y, wc.z), th_w, t, sw + (t - t_prev));
            if let (Some(r), Some(w)) = (r, w) {
                (sr, sw, t_prev) = (r.s, w.s, t);
            }
            let row = &mut self.gap[j * g.nx..(j + 1) * g.nx];
            let own_zone = |u: f64| (u < self.flange_zone_y) == (place.zone == 1);
            match (r, w) {
                (Some(r), Some(w)) if own_zone(w.y) => {
                    let (nr, yr, nw) = (r.normal, r.y, w.normal);
                    let th = r.slope.atan();
                    let obl = 1.0 / (th - th_r).cos();
                    self.rail_y[j] = yr;
                    self.obliquity[j] = obl;
                    self.cos_local[j] = th.cos();
                    let lat = nr - nw;
                    for (i, h) in row.iter_mut().enumerate() {
                        let x = g.x(i);
                        let s = place.s + x;
                        let w0 = excitation.initial(place.side, s, yr).vertical;
                        let mut d = 0.0;
                        for &(f, weight) in wear {
                            d += weight * surface.value(f, s, yr).0;
                        }
                        *h = lat + 0.5 * kx * x * x + (w0 * th.cos() + d) * obl;
                    }
                }
                _ => {
                    self.rail_y[j] = f64::NAN;
                    self.obliquity[j] = 1.0;
                    self.cos_local[j] = 1.0;
                    row.iter_mut().for_each(|h| *h = OUTSIDE_GAP);
                }
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::contact_geometry::WheelsetGeometry;
    use crate::Scenario;

    #[test]
    fn gap_of_the_profiles_matches_the_hertz_curvatures_near_the_contact() {
        // Reference: the contact geometry's own principal curvatures at the tread contact of
        // the centred S1002 / UIC60 wheelset (`ContactPoint::curv_*`): near the contact point
        // the lateral gap is (k_rail + k_wheel) t^2 / 2 and the longitudinal one
        // cos(delta) / r x^2 / 2, to O(t^3). Checked at t = +-1.6 mm, to 5 %.
        let sc = Scenario::default();
        let geo = WheelsetGeometry::from_scenario(&sc).unwrap();
        let c = geo.solve(0.0, 0.0).unwrap();
        let cp = c.right.tread;
        let grid = Grid::centred(21, 21, 0.8e-3, 0.8e-3);
        let mut pg = PatchGap::new(
            geo.wheel_profile(),
            geo.rail_profile(),
            geo.flange_zone_y,
            grid,
        );
        let place = PatchPlace {
            side: 1,
            s: 10.0,
            rail_y: cp.rail_y,
            wheel_y: cp.wheel_y,
            contact_angle: cp.contact_angle,
            rolling_radius: cp.rolling_radius,
            zone: 0,
        };
        let surf = SurfaceGrid::new(0.0, 1.0, 0.8e-3, 0.8e-3, geo.rail_profile());
        assert!(pg.fill(&place, &Excitation::smooth(), &surf, &[]));
        let ky = cp.curv_rail_y + cp.curv_wheel_y;
        eprintln!(
            "curvatures: rail {} wheel {} 1/m; contact angle {}",
            cp.curv_rail_y, cp.curv_wheel_y, cp.contact_angle
        );
        // Centre column/row: element (10, 10) is the contact point.
        assert!(pg.gap[10 * 21 + 10].abs() < 1e-15);
        // The mean of +-t cancels the t^3 term (the curvatures vary across the head).
        for dj in [1usize, 2] {
            let t = grid.y(10 + dj);
            let h = 0.5 * (pg.gap[(10 + dj) * 21 + 10] + pg.gap[(10 - dj) * 21 + 10]);
            let expect = 0.5 * ky * t * t;
            eprintln!(
                "t = {t}: {:.4e} {:.4e} mean {h:.4e} vs {expect:.4e}",
                pg.gap[(10 + dj) * 21 + 10],
                pg.gap[(10 - dj) * 21 + 10]
            );
            assert!(
                (h - expect).abs() < 0.05 * expect.abs(),
                "t = {t}: {h} vs {expect}"
            );
        }
        let kx = cp.curv_wheel_x;
        let x = grid.x(12);
        let h = pg.gap[10 * 21 + 12];
        assert!(
            (h - 0.5 * kx * x * x).abs() < 0.02 * h,
            "{h} vs {}",
            0.5 * kx * x * x
        );
    }

    #[test]
    fn irregularity_and_wear_raise_the_gap_where_they_are() {
        // A cosine corrugation (Eq. 29) of depth 0.01 mm: the gap difference over the grid is
        // the vertical depth at each element's own point x (seen along the contact normal,
        // cos(delta) on a tread contact); a uniform normal wear depth d adds d / cos(theta -
        // theta_c) (1 at the contact column).
        let mut sc = Scenario::default();
        sc.corrugation.kind = "cosine".into();
        sc.corrugation.depth = 1e-5;
        sc.corrugation.wavelength = 0.03;
        let geo = WheelsetGeometry::from_scenario(&sc).unwrap();
        let exc = Excitation::from_scenario(&sc).unwrap();
        let c = geo.solve(0.0, 0.0).unwrap();
        let cp = c.left.tread;
        let grid = Grid::centred(21, 21, 0.8e-3, 0.8e-3);
        let mut pg = PatchGap::new(
            geo.wheel_profile(),
            geo.rail_profile(),
            geo.flange_zone_y,
            grid,
        );
        let s0 = sc.curve.tangent_length + 50.0123;
        let place = PatchPlace {
            side: 0,
            s: s0,
            rail_y: cp.rail_y,
            wheel_y: cp.wheel_y,
            contact_angle: cp.contact_angle,
            rolling_radius: cp.rolling_radius,
            zone: 0,
        };
        let surf = SurfaceGrid::new(s0 - 0.1, s0 + 0.1, 0.8e-3, 0.8e-3, geo.rail_profile());
        assert!(pg.fill(&place, &Excitation::smooth(), &surf, &[]));
        let smooth = pg.gap.clone();
        assert!(pg.fill(&place, &exc, &surf, &[]));
        for i in [0usize, 7, 10, 20] {
            let x = grid.x(i);
            let w = exc.at(0, s0 + x, cp.rail_y).vertical;
            let d = pg.gap[10 * 21 + i] - smooth[10 * 21 + i];
            let th = pg.cos_local[10];
            assert!((d - w * th).abs() < 1e-12, "x = {x}: {d} vs {w}");
        }
        let wear = vec![2e-6; surf.len()];
        assert!(pg.fill(&place, &Excitation::smooth(), &surf, &[(&wear, 1.0)]));
        let d = pg.gap[10 * 21 + 3] - smooth[10 * 21 + 3];
        assert!((d - 2e-6).abs() < 1e-12, "{d}");
        let d = pg.gap[15 * 21 + 3] - smooth[15 * 21 + 3];
        assert!(
            (d - 2e-6 * pg.obliquity[15]).abs() < 1e-12 && d >= 2e-6,
            "{d}"
        );
    }
}
