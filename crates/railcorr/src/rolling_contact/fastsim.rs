//! Kalker's FASTSIM (Kalker, "A fast algorithm for the simplified theory of rolling contact",
//! Vehicle System Dynamics 11, 1982): the simplified theory `u = L p` with the flexibilities
//! `L1 = 8a/(3 C11 G)`, `L2 = 8a/(3 C22 G)`, `L3 = pi a sqrt(a/b)/(4 C23 G)` chosen to reproduce
//! Kalker's linear theory, and the parabolic traction bound
//! `g = mu 2N/(pi a b) (1 - x^2/a^2 - y^2/b^2)` of the same total load, integrated strip by strip
//! from the leading edge x = a sqrt(1 - y^2/b^2) (steady rolling only).

use super::tangential::{SLIP, STICK};

/// Inputs of one FASTSIM evaluation on the grid's element centres.
pub struct FastsimInput<'a> {
    pub nx: usize,
    pub ny: usize,
    /// Element centres (m), lengths nx and ny, relative to the ellipse centre.
    pub xc: &'a [f64],
    pub yc: &'a [f64],
    pub dx: f64,
    pub a: f64,
    pub b: f64,
    pub normal_load: f64,
    pub shear_modulus: f64,
    /// Kalker's [C11, C22, C23, C33].
    pub coefficients: [f64; 4],
    pub creepage: [f64; 3],
    pub mu: f64,
}

/// Fills pressure, tractions, slip (relative slip velocity, -) and state.
pub fn fastsim(
    inp: &FastsimInput,
    pn: &mut [f64],
    px: &mut [f64],
    py: &mut [f64],
    sx: &mut [f64],
    sy: &mut [f64],
    state: &mut [u8],
) {
    let FastsimInput {
        nx,
        ny,
        a,
        b,
        shear_modulus: g,
        ..
    } = *inp;
    let [c11, c22, c23, _] = inp.coefficients;
    let [xi, eta, phi] = inp.creepage;
    let l1 = 8.0 * a / (3.0 * c11 * g);
    let l2 = 8.0 * a / (3.0 * c22 * g);
    let l3 = std::f64::consts::PI * a * (a / b).sqrt() / (4.0 * c23 * g);
    // Kalker's (1982) weighted single flexibility, used for the slip of slipping elements.
    let cn = (xi * xi + eta * eta + a * b * phi * phi).sqrt();
    let lw = if cn > 0.0 {
        (l1 * xi.abs() + l2 * eta.abs() + l3 * (a * b).sqrt() * phi.abs()) / cn
    } else {
        l1
    };
    let pmax = 2.0 * inp.normal_load / (std::f64::consts::PI * a * b);
    for j in 0..ny {
        let y = inp.yc[j];
        let row = j * nx;
        let mut xprev = f64::NAN;
        let (mut qx, mut qy) = (0.0, 0.0);
        for i in (0..nx).rev() {
            let k = row + i;
            let x = inp.xc[i];
            let rho = 1.0 - (x / a).powi(2) - (y / b).powi(2);
            if rho <= 0.0 {
                pn[k] = 0.0;
                px[k] = 0.0;
                py[k] = 0.0;
                sx[k] = 0.0;
                sy[k] = 0.0;
                state[k] = 0;
                if x < 0.0 {
                    // past the trailing edge of this strip
                    xprev = f64::NAN;
                }
                continue;
            }
            if xprev.is_nan() {
                xprev = a * (1.0 - (y / b).powi(2)).max(0.0).sqrt();
                qx = 0.0;
                qy = 0.0;
            }
            let step = xprev - x;
            let xm = 0.5 * (xprev + x);
            let tx = qx - step * (xi / l1 - phi * y / l3);
            let ty = qy - step * (eta / l2 + phi * xm / l3);
            let bound = inp.mu * pmax * rho;
            let t = tx.hypot(ty);
            pn[k] = pmax * rho;
            if t > bound {
                let s = bound / t;
                qx = tx * s;
                qy = ty * s;
                // slip velocity/V = L (p - p_trial)/step, opposite to p
                sx[k] = lw * (qx - tx) / step;
                sy[k] = lw * (qy - ty) / step;
                state[k] = SLIP;
            } else {
                qx = tx;
                qy = ty;
                sx[k] = 0.0;
                sy[k] = 0.0;
                state[k] = STICK;
            }
            px[k] = qx;
            py[k] = qy;
            xprev = x;
        }
    }
}
