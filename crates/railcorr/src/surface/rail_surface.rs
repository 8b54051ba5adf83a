//! The worn rail surface of the wear zone (paper Section 2.2.2, Eqs. 22 and 28, Fig. 9): per
//! rail, a grid along the rail (x, the distance `s` along the track) and across the head (y, the
//! rail profile's own lateral coordinate after inclination, gauge side negative), holding the
//! accumulated wear depth.
//!
//! Convention (docs/model.md, "Wear"): the stored quantity is the depth of material removed
//! NORMAL to the rail surface (m, positive = material missing), as Eq. 28 gives it (mass per
//! unit surface area over the density). Where a vertical depth is needed (the U_w of Eq. 19, the
//! vertical irregularity of the dynamics) it is `depth / cos(theta(y))`, theta the slope angle of
//! the rail profile at y: a surface receding by d along its normal is lower by d / cos(theta).
//!
//! Grid: nodes at `x0 + i dx` (i < nx) and `y0 + j dy` (j < ny), values bilinear between nodes,
//! zero outside. Node (i, j) represents the cell of `dx` along by `dy` across in the profile
//! coordinate, i.e. an area `dx dy / cos(theta_j)` of the curved surface. Material is deposited
//! with the bilinear weights (the adjoint of the interpolation), so that the removed volume
//! `sum depth A_cell` equals the deposited volume to rounding (the mass-balance test).
//!
//! No allocation after construction.

use crate::geometry::profiles::Profile;

/// The wear-depth grid of one quantity on both rails (or one rail, by index).
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceGrid {
    /// Position of node 0 along the track (m, s) and spacing (m).
    pub x0: f64,
    pub dx: f64,
    pub nx: usize,
    /// Lateral coordinate of node 0 on the rail profile (m) and spacing (m).
    pub y0: f64,
    pub dy: f64,
    pub ny: usize,
    /// cos(theta_j) of the rail profile's slope at each lateral node.
    pub cos_slope: Vec<f64>,
}

impl SurfaceGrid {
    /// A grid over [x_start, x_end] (m along the track) by `dx`, and over the rail profile's
    /// lateral extent by `dy` (m), for the profile `rail` (placed, after inclination).
    pub fn new(x_start: f64, x_end: f64, dx: f64, dy: f64, rail: &Profile) -> Self {
        let nx = ((x_end - x_start) / dx).ceil() as usize + 1;
        let (ylo, yhi) = rail.y_range();
        let y0 = (ylo / dy).ceil() * dy;
        let ny = ((yhi - y0) / dy).floor() as usize + 1;
        let cos_slope = (0..ny)
            .map(|j| {
                let y = y0 + j as f64 * dy;
                rail.at_y(y)
                    .map_or(1.0, |p| 1.0 / (1.0 + p.slope * p.slope).sqrt())
            })
            .collect();
        SurfaceGrid {
            x0: x_start,
            dx,
            nx,
            y0,
            dy,
            ny,
            cos_slope,
        }
    }

    /// Values per rail.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Node coordinates along (m, s) and across (m, profile y).
    pub fn x(&self, i: usize) -> f64 {
        self.x0 + i as f64 * self.dx
    }
    pub fn y(&self, j: usize) -> f64 {
        self.y0 + j as f64 * self.dy
    }

    /// The positions of the nodes along the track, m (`x(i)` for every i).
    pub fn xs(&self) -> Vec<f64> {
        (0..self.nx).map(|i| self.x(i)).collect()
    }

    /// The lateral coordinates of the nodes, m (`y(j)` for every j).
    pub fn ys(&self) -> Vec<f64> {
        (0..self.ny).map(|j| self.y(j)).collect()
    }

    /// Surface area of node (., j)'s cell, m^2.
    #[inline]
    pub fn cell_area(&self, j: usize) -> f64 {
        self.dx * self.dy / self.cos_slope[j]
    }

    /// The bilinear stencil at (s, y): the lower-left node and the fractions, or None outside.
    #[inline]
    fn stencil(&self, s: f64, y: f64) -> Option<(usize, usize, f64, f64)> {
        let u = (s - self.x0) / self.dx;
        let w = (y - self.y0) / self.dy;
        if !(u >= 0.0 && w >= 0.0) {
            return None;
        }
        let (i, j) = (u as usize, w as usize);
        if i + 1 >= self.nx || j + 1 >= self.ny {
            return None;
        }
        Some((i, j, u - i as f64, w - j as f64))
    }

    /// Bilinear value of `field` (one rail, nx x ny, index i ny + j) at (s, y), and its slope
    /// along s (1/m x unit); zero outside.
    #[inline]
    pub fn value(&self, field: &[f64], s: f64, y: f64) -> (f64, f64) {
        match self.stencil(s, y) {
            None => (0.0, 0.0),
            Some((i, j, fu, fw)) => {
                let k = i * self.ny + j;
                let (a, b, c, d) = (
                    field[k],
                    field[k + 1],
                    field[k + self.ny],
                    field[k + self.ny + 1],
                );
                let lo = a + fw * (b - a);
                let hi = c + fw * (d - c);
                (lo + fu * (hi - lo), (hi - lo) / self.dx)
            }
        }
    }

    /// The same as a vertical depth: each node's normal depth over cos(theta_j).
    #[inline]
    pub fn vertical(&self, field: &[f64], s: f64, y: f64) -> (f64, f64) {
        match self.stencil(s, y) {
            None => (0.0, 0.0),
            Some((i, j, fu, fw)) => {
                let k = i * self.ny + j;
                let (c0, c1) = (self.cos_slope[j], self.cos_slope[j + 1]);
                let (a, b, c, d) = (
                    field[k] / c0,
                    field[k + 1] / c1,
                    field[k + self.ny] / c0,
                    field[k + self.ny + 1] / c1,
                );
                let lo = a + fw * (b - a);
                let hi = c + fw * (d - c);
                (lo + fu * (hi - lo), (hi - lo) / self.dx)
            }
        }
    }

    /// Adds a removed `volume` (m^3) at (s, y) to `field`, spread with the bilinear weights over
    /// the four nodes around it, each as a depth over its cell area. Returns the volume that
    /// fell outside the grid (0 inside).
    #[inline]
    pub fn deposit(&self, field: &mut [f64], s: f64, y: f64, volume: f64) -> f64 {
        match self.stencil(s, y) {
            None => volume,
            Some((i, j, fu, fw)) => {
                let k = i * self.ny + j;
                let (a0, a1) = (self.cell_area(j), self.cell_area(j + 1));
                field[k] += (1.0 - fu) * (1.0 - fw) * volume / a0;
                field[k + 1] += (1.0 - fu) * fw * volume / a1;
                field[k + self.ny] += fu * (1.0 - fw) * volume / a0;
                field[k + self.ny + 1] += fu * fw * volume / a1;
                0.0
            }
        }
    }

    /// The volume held by `field` (one rail), m^3: sum of depth x cell area.
    pub fn volume(&self, field: &[f64]) -> f64 {
        let mut v = 0.0;
        for i in 0..self.nx {
            for j in 0..self.ny {
                v += field[i * self.ny + j] * self.cell_area(j);
            }
        }
        v
    }
}

/// The accumulated surface change of both rails, as the dynamics read it (shared by the
/// excitation of the coupled system: `crate::surface::excitation::Excitation::with_wear`).
#[derive(Clone, Debug, PartialEq)]
pub struct RailSurface {
    pub grid: SurfaceGrid,
    /// Normal wear depth of rail 0 (left) and rail 1 (right), m, (nx, ny) each.
    pub depth: [Vec<f64>; 2],
}

impl RailSurface {
    /// An unworn surface on `grid`.
    pub fn new(grid: SurfaceGrid) -> Self {
        let n = grid.len();
        RailSurface {
            grid,
            depth: [vec![0.0; n], vec![0.0; n]],
        }
    }

    /// Vertical depth (m, the U_w of Eq. 19) and its slope along s at (rail, s, y).
    #[inline]
    pub fn vertical(&self, rail: usize, s: f64, y: f64) -> (f64, f64) {
        self.grid.vertical(&self.depth[rail], s, y)
    }

    /// Normal depth (m) at (rail, s, y).
    #[inline]
    pub fn normal(&self, rail: usize, s: f64, y: f64) -> f64 {
        self.grid.value(&self.depth[rail], s, y).0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> SurfaceGrid {
        let rail = Profile::builtin("UIC60").unwrap();
        SurfaceGrid::new(100.0, 100.1, 0.8e-3, 0.8e-3, &rail)
    }

    #[test]
    fn bilinear_lookup_reproduces_a_bilinear_field() {
        // A field linear in s and y is reproduced exactly between nodes (bilinear
        // interpolation is exact for it), with its slope along s; zero outside.
        let g = grid();
        let mut f = vec![0.0; g.len()];
        for i in 0..g.nx {
            for j in 0..g.ny {
                f[i * g.ny + j] = 2.0 * (g.x(i) - 100.0) + 3.0 * g.y(j) + 1.0;
            }
        }
        for &(s, y) in &[(100.0123, 0.0031), (100.05, -0.0101), (100.0999, 0.02)] {
            let (v, d) = g.value(&f, s, y);
            let expect = 2.0 * (s - 100.0) + 3.0 * y + 1.0;
            assert!((v - expect).abs() < 1e-12, "{v} vs {expect}");
            assert!((d - 2.0).abs() < 1e-9);
        }
        assert_eq!(g.value(&f, 99.9, 0.0), (0.0, 0.0));
        assert_eq!(g.value(&f, 100.0, 1.0), (0.0, 0.0));
    }

    #[test]
    fn deposits_conserve_volume_and_vertical_is_normal_over_cos() {
        // Every deposited volume is found again in sum(depth x cell area), to rounding; a
        // uniform normal depth d reads as d / cos(theta) vertically (theta from the profile).
        let g = grid();
        let mut f = vec![0.0; g.len()];
        let mut total = 0.0;
        for k in 0..500 {
            let s = 100.001 + (k as f64 * 0.6180339) % 0.09;
            let y = -0.02 + (k as f64 * 0.4142135) % 0.04;
            let v = 1e-12 * (1.0 + (k % 7) as f64);
            assert_eq!(g.deposit(&mut f, s, y, v), 0.0);
            total += v;
        }
        let back = g.volume(&f);
        assert!((back - total).abs() < 1e-13 * total, "{back} vs {total}");
        let rail = Profile::builtin("UIC60").unwrap();
        let u = vec![1e-6; g.len()];
        let y = -0.025;
        let p = rail.at_y(y).unwrap();
        let c = 1.0 / (1.0 + p.slope * p.slope).sqrt();
        let j = ((y - g.y0) / g.dy).round() as usize;
        let (v, _) = g.vertical(&u, 100.05, g.y(j));
        let cj = g.cos_slope[j];
        assert!((v - 1e-6 / cj).abs() < 1e-18);
        assert!((cj - c).abs() < 0.05, "{cj} vs {c}");
    }
}
