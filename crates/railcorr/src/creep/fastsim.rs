//! Kalker's FASTSIM on the Hertz ellipse in its time-loop form (`contact.creep_model =
//! "fastsim"`): the simplified theory of rolling contact with one flexibility per creepage.

use crate::creep::patch::{
    kalker_linear, saturation_ratio, CreepForceError, CreepForceLaw, CreepForces, CreepPatch,
};

/// Kalker's FASTSIM (Kalker, "A fast algorithm for the simplified theory of rolling contact",
/// Vehicle System Dynamics 11, 1982) in its time-loop form: the Hertz ellipse is cut into `my`
/// strips of equal width across (y), each strip into `mx` elements of equal length along the
/// rolling direction (Kalker's discretisation), and no arrays are kept — only the three totals.
///
/// Simplified theory: the tangential displacement difference is `u = L p` with one
/// flexibility per creepage, so that in adhesion, along a strip from its leading edge
/// `x_l(y) = a sqrt(1 - y^2/b^2)`, `p_x(x) = -∫_x^{x_l} (xi/L1 - phi y/L3) dx'` and
/// `p_y(x) = -∫_x^{x_l} (eta/L2 + phi x'/L3) dx'`; where `|p|` exceeds the parabolic traction
/// bound `g = mu p0 (1 - x^2/a^2 - y^2/b^2)` the traction is scaled back onto it (slip, in the
/// direction of the trial traction). Tractions are taken at the element centres (as in the grid
/// version, `crate::rolling_contact::fastsim`); forces and moment are their sums times the
/// element areas.
///
/// Kalker's flexibilities `L1 = 8a/(3 C11 G)`, `L2 = 8a/(3 C22 G)`, `L3 = pi a sqrt(a/b)/(4 C23 G)`
/// make the continuous simplified theory reproduce the linear theory (C11, C22, C23). Here the
/// constants 8/3 and pi/4 — the integrals over the ellipse behind them — are replaced by their
/// sums on this discretisation (`s1 = sum_j dY 2 (1 - Y_j^2)` → 8/3, `s3 = sum_j dY (2/3)
/// (1 - Y_j^2)^{3/2} (1 + 1/(2 mx^2))` → pi/4, with `Y = y/b`), and `p0` is set so that the sum
/// of the bound is `mu N`: the discrete FASTSIM then reproduces C11, C22 and C23 exactly at small
/// creepage and saturates at exactly `mu N`, for any mx, my. (FASTSIM's spin moment is not
/// Kalker's C33: a known limit of the simplified theory with one L per creepage.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fastsim {
    mx: usize,
    my: usize,
    /// Discrete counterparts of 8/3 and pi/4 (see above).
    s1: f64,
    s3: f64,
    /// sum_ij dX dY (A_j^2 - X_ij^2) over the element centres (-> pi/2): the bound's total.
    bound_sum: f64,
}

impl Fastsim {
    /// Elements along each strip and strips across the ellipse of the dynamics' FASTSIM (our
    /// choice, cost against accuracy: FASTSIM is first order in the element length; at 16 x 8
    /// its forces differ from the 400 x 400 discretisation by up to 4 % of mu N at large spin
    /// (24 x 12: 2.4 %, at 2.2 x the cost), less elsewhere — below the simplified theory's own
    /// error against the exact one; docs/validation.md "Creep forces", docs/performance.md).
    pub const MX: usize = 16;
    pub const MY: usize = 8;

    /// FASTSIM with `mx` elements per strip and `my` strips (each 2 to 1000).
    pub fn new(mx: usize, my: usize) -> Result<Fastsim, CreepForceError> {
        for (name, n) in [("fastsim mx", mx), ("fastsim my", my)] {
            if !(2..=1000).contains(&n) {
                return Err(CreepForceError::new(format!(
                    "{name} = {n} elements: allowed 2 to 1000"
                )));
            }
        }
        let (dxi, dyi) = (2.0 / mx as f64, 2.0 / my as f64);
        let (mut s1, mut s3, mut bound_sum) = (0.0, 0.0, 0.0);
        for j in 0..my {
            let yj = -1.0 + (j as f64 + 0.5) * dyi;
            let a2 = 1.0 - yj * yj;
            s1 += dyi * 2.0 * a2;
            s3 += dyi * (2.0 / 3.0) * a2 * a2.sqrt() * (1.0 + 0.5 / (mx * mx) as f64);
            let aj = a2.sqrt();
            for i in 0..mx {
                let xi = aj * (1.0 - (i as f64 + 0.5) * dxi);
                bound_sum += dxi * aj * dyi * (a2 - xi * xi);
            }
        }
        Ok(Fastsim {
            mx,
            my,
            s1,
            s3,
            bound_sum,
        })
    }

    /// The discretisation (elements per strip, strips).
    pub fn elements(&self) -> (usize, usize) {
        (self.mx, self.my)
    }
}

impl CreepForceLaw for Fastsim {
    /// FASTSIM forces on the wheel (C33 unused). No allocation: `mx my` element updates.
    #[inline]
    fn forces(&self, p: &CreepPatch) -> CreepForces {
        let normal_load = p.normal_load;
        if normal_load <= 0.0 {
            return CreepForces::UNLOADED;
        }
        let [xi, eta, phi] = p.creepage;
        let [a, b] = p.semi_axes;
        let (shear_modulus, friction, c) = (p.shear_modulus, p.friction, &p.kalker);
        let g = shear_modulus;
        // Rigid slip per unit length rolled, divided by the flexibility: the adhesion traction
        // gradient (Pa/m) along x, dp/dx = (xi/L1 - phi y/L3, eta/L2 + phi x/L3).
        let kx = xi * g * c[0] / (a * self.s1);
        let ky = eta * g * c[1] / (a * self.s1);
        let ks = phi * g * c[2] / (a * (a / b).sqrt() * self.s3);
        // Parabolic bound, mu p0 (1 - X^2 - Y^2), normalised so that its element sum is mu N.
        let dxn = 2.0 / self.mx as f64;
        let dyn_ = 2.0 / self.my as f64;
        let mu_p0 = friction * normal_load / (a * b * self.bound_sum);
        let (mut fx, mut fy, mut mz) = (0.0, 0.0, 0.0);
        // Four strips at a time: each strip's recursion is a serial chain (sqrt, division in
        // slip), four independent chains keep the pipeline busy. The bound is applied without
        // a branch, s = min(1, g/|p|) (s = 1 exactly in adhesion; a padded lane with g = p = 0
        // gives 0/0, and f64::min returns 1).
        const LANES: usize = 4;
        for j0 in (0..self.my).step_by(LANES) {
            let (mut a2, mut an, mut y, mut cx) =
                ([0.0; LANES], [0.0; LANES], [0.0; LANES], [0.0; LANES]);
            for l in 0..LANES {
                if j0 + l < self.my {
                    let yn = -1.0 + ((j0 + l) as f64 + 0.5) * dyn_;
                    a2[l] = 1.0 - yn * yn;
                    an[l] = a2[l].sqrt();
                    y[l] = b * yn;
                    cx[l] = kx - ks * y[l];
                }
            }
            let (mut px, mut py) = ([0.0; LANES], [0.0; LANES]);
            let (mut sx, mut sy, mut sm) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
            // from the leading edge to the first centre (half an element), then element to
            // element; the x-term of the spin slip integrated exactly (midpoint of the step)
            let mut x_prev = an.map(|v| a * v);
            for i in 0..self.mx {
                let fi = 1.0 - (i as f64 + 0.5) * dxn;
                for l in 0..LANES {
                    let xn = an[l] * fi;
                    let x = a * xn;
                    let step = x_prev[l] - x;
                    let xm = 0.5 * (x_prev[l] + x);
                    px[l] -= step * cx[l];
                    py[l] -= step * (ky + ks * xm);
                    let bound = mu_p0 * (a2[l] - xn * xn);
                    let s = (bound / (px[l] * px[l] + py[l] * py[l]).sqrt()).min(1.0);
                    px[l] *= s;
                    py[l] *= s;
                    sx[l] += px[l];
                    sy[l] += py[l];
                    sm[l] += x * py[l];
                    x_prev[l] = x;
                }
            }
            for l in 0..LANES {
                let da = a * an[l] * dxn * b * dyn_;
                fx += sx[l] * da;
                fy += sy[l] * da;
                mz += (sm[l] - y[l] * sx[l]) * da;
            }
        }
        let lin = kalker_linear(p);
        CreepForces {
            fx,
            fy,
            mz,
            saturation: saturation_ratio(fx, fy, lin),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rolling_contact::hertz;

    const G: f64 = 8.0e10;

    /// A patch of load `n` (N), semi-axes a, b (m), friction `mu` and Kalker's coefficients `c`.
    fn pt(creepage: [f64; 3], n: f64, a: f64, b: f64, mu: f64, c: &[f64; 4]) -> CreepPatch {
        CreepPatch {
            creepage,
            normal_load: n,
            semi_axes: [a, b],
            shear_modulus: G,
            kalker: *c,
            friction: mu,
        }
    }

    /// FASTSIM at small creepage is Kalker's linear theory in C11, C22 (Fx, Fy) and C23 (Fy
    /// from spin) exactly, by the choice of its discrete flexibilities (Kalker 1982; Kalker 1990
    /// Table E3 through `hertz::kalker_coefficients`), for any discretisation.
    #[test]
    fn fastsim_small_creepage_is_kalker_linear() {
        for (a, b) in [(6e-3, 4e-3), (2e-3, 9e-3), (9e-3, 2.5e-3)] {
            let c = hertz::kalker_coefficients(a / b, 0.3).unwrap();
            for (mx, my) in [(Fastsim::MX, Fastsim::MY), (5, 3), (40, 40)] {
                let fs = Fastsim::new(mx, my).unwrap();
                let (n, mu, tiny) = (5e4, 0.3, 1e-9);
                let f = fs.forces(&pt([tiny, 0.0, 0.0], n, a, b, mu, &c));
                let lin = kalker_linear(&pt([tiny, 0.0, 0.0], 1.0, a, b, 0.3, &c));
                assert!(
                    (f.fx / lin.0 - 1.0).abs() < 1e-9,
                    "C11 {mx}x{my}: {} {}",
                    f.fx,
                    lin.0
                );
                assert!((f.saturation - 1.0).abs() < 1e-9);
                let f = fs.forces(&pt([0.0, tiny, 0.0], n, a, b, mu, &c));
                let lin = kalker_linear(&pt([0.0, tiny, 0.0], 1.0, a, b, 0.3, &c));
                assert!((f.fy / lin.1 - 1.0).abs() < 1e-9, "C22 {mx}x{my}");
                let f = fs.forces(&pt([0.0, 0.0, 100.0 * tiny], n, a, b, mu, &c));
                let lin = kalker_linear(&pt([0.0, 0.0, 100.0 * tiny], 1.0, a, b, 0.3, &c));
                assert!((f.fy / lin.1 - 1.0).abs() < 1e-9, "C23 {mx}x{my}");
                assert!(f.fx.abs() < 1e-12 * lin.1.abs());
            }
        }
    }

    /// FASTSIM saturates at exactly mu N (Kalker 1982: the parabolic traction bound has the
    /// total mu N; here its discrete sum is normalised to it), in the direction of the trial
    /// traction -(xi/L1, eta/L2), i.e. -(C11 xi, C22 eta) — not exactly opposite to the
    /// creepage when C11 != C22, a property of the simplified theory with one flexibility per
    /// direction — and is odd in the creepages.
    #[test]
    fn fastsim_saturates_and_is_odd() {
        let (a, b, n, mu) = (6e-3, 4e-3, 5e4, 0.3);
        let c = hertz::kalker_coefficients(a / b, 0.3).unwrap();
        let fs = Fastsim::new(Fastsim::MX, Fastsim::MY).unwrap();
        for cr in [[0.5, 0.0, 0.0], [0.3, -0.4, 0.0], [1e3, 2e3, 0.5]] {
            let f = fs.forces(&pt([cr[0], cr[1], cr[2]], n, a, b, mu, &c));
            assert!(
                (f.fx.hypot(f.fy) / (mu * n) - 1.0).abs() < 1e-9,
                "{cr:?}: {f:?}"
            );
            let (tx, ty) = (c[0] * cr[0], c[1] * cr[1]);
            let d = (f.fx * tx + f.fy * ty) / (f.fx.hypot(f.fy) * tx.hypot(ty));
            assert!(d < -1.0 + 1e-6, "{cr:?}: direction cosine {d}");
        }
        for cr in [[2e-3, -1e-3, 0.8], [-1e-3, 1.7e-2, 2.5], [0.0, 0.0, 3.0]] {
            let p = fs.forces(&pt([cr[0], cr[1], cr[2]], n, a, b, mu, &c));
            let m = fs.forces(&pt([-cr[0], -cr[1], -cr[2]], n, a, b, mu, &c));
            for (u, v) in [(p.fx, m.fx), (p.fy, m.fy), (p.mz, m.mz)] {
                assert!((u + v).abs() <= 1e-12 * mu * n, "{cr:?}: {u} {v}");
            }
        }
    }

    /// The time-loop FASTSIM on Kalker's strip discretisation converges to the grid version
    /// (`rolling_contact::fastsim` on a fine rectangular grid): the same simplified theory.
    #[test]
    fn fastsim_strips_converge_to_the_grid_version() {
        use crate::rolling_contact::{
            ContactProblem, ContactSolution, ContactSolver, Friction, Grid, Material, Method,
            Motion, NormalCondition, Settings,
        };
        let (a, b, n, mu, nu) = (6e-3, 4e-3, 4.1e4, 0.3, 0.3);
        let c = hertz::kalker_coefficients(a / b, nu).unwrap();
        let ng = 301;
        let grid = Grid::centred(ng, ng, 2.0002 * a / ng as f64, 2.0002 * b / ng as f64);
        let mut solver = ContactSolver::new(
            grid,
            Material::identical(G, nu),
            Settings {
                displacements: false,
                ..Settings::default()
            },
        )
        .unwrap();
        let gap = vec![0.0; grid.len()];
        let mut out = ContactSolution::for_grid(&grid);
        let fs = Fastsim::new(300, 300).unwrap();
        for cr in [[1e-3, 1e-3, 0.0], [2e-3, 5e-3, 1.0], [-1e-3, 1.7e-2, 2.5]] {
            let pb = ContactProblem {
                gap: &gap,
                normal: NormalCondition::Load(n),
                motion: Motion::Steady { creepage: cr },
                friction: Friction::constant(mu),
                method: Method::Fastsim,
                ellipse: Some((a, b)),
            };
            solver.solve(&pb, None, &mut out).unwrap();
            let f = fs.forces(&pt([cr[0], cr[1], cr[2]], n, a, b, mu, &c));
            let mun = mu * n;
            // both are first order in the element size; at 300 elements they agree to 0.3 %
            // of mu N (forces) and of mu N sqrt(ab) (moment)
            assert!(
                (f.fx - out.force[0]).abs() < 3e-3 * mun,
                "{cr:?} fx {} {}",
                f.fx,
                out.force[0]
            );
            assert!(
                (f.fy - out.force[1]).abs() < 3e-3 * mun,
                "{cr:?} fy {} {}",
                f.fy,
                out.force[1]
            );
            assert!(
                (f.mz - out.spin_moment).abs() < 3e-3 * mun * (a * b).sqrt(),
                "{cr:?} mz {} {}",
                f.mz,
                out.spin_moment
            );
        }
    }
}
