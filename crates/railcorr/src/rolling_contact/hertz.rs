//! Hertz theory of elliptic contact, for the whole project: semi-axes, maximum pressure,
//! approach and normal stiffness from the relative curvatures and the load; the inverse
//! (curvatures giving given semi-axes); and Kalker's linear creep coefficients.
//!
//! Conventions (SI units):
//! - the undeformed gap near the initial contact point is `h(x, y) = A x^2 + B y^2` with
//!   `A = curv_x / 2`, `B = curv_y / 2`, where `curv_x = 1/R_wx + 1/R_rx` and
//!   `curv_y = 1/R_wy + 1/R_ry` are the SUMS of the principal curvatures of wheel and rail
//!   (1/m; convex positive, a concave rail or wheel radius negative) in the rolling direction x
//!   and across y. The principal directions of both bodies are assumed aligned with x and y.
//! - `youngs_star` is Johnson's combined modulus `E*`, `1/E* = (1-nu_1^2)/E_1 + (1-nu_2^2)/E_2`
//!   (Johnson, *Contact Mechanics*, 1985, Eq. 4.22); for identical bodies `E* = G/(1-nu)`.
//!
//! Elliptic integrals are evaluated by Carlson's symmetric forms R_F and R_D with his
//! duplication algorithm (B. C. Carlson, "Numerical computation of real or complex elliptic
//! integrals", Numer. Algorithms 10, 1995; DLMF §19.36.1). With `k' = b/a <= 1`, DLMF 19.25.1
//! gives `K - E = (k^2/3) R_D(0, k'^2, 1)` and `E - k'^2 K = (k^2 k'^2 / 3) R_D(0, 1, k'^2)`,
//! so Johnson's Eqs. 3.63–3.64 for the ellipse become free of the cancellation `K - E` at
//! `k -> 0` (circular contact):
//! `A_big = P R_D(0, k'^2, 1) / (2 pi a^3 E*)`, `B_small = P R_D(0, 1, k'^2) / (2 pi a^3 E*)`,
//! `delta = p0 b K(k) / E*`, `p0 = 3 P / (2 pi a b)`, where `a` is the larger semi-axis.

use std::fmt;

/// A Hertzian elliptic contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzContact {
    /// Semi-axis in the rolling direction x, m.
    pub a: f64,
    /// Lateral semi-axis (along y), m.
    pub b: f64,
    /// Maximum pressure, Pa.
    pub p0: f64,
    /// Approach of distant points of the two bodies, m.
    pub approach: f64,
    /// Contact area `pi a b`, m^2.
    pub area: f64,
}

/// Bad input to the Hertz functions: names the argument, its value, its unit and what is allowed.
#[derive(Debug, Clone, PartialEq)]
pub struct HertzError {
    /// The one-line message for the user.
    pub message: String,
}

impl fmt::Display for HertzError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for HertzError {}

fn check_positive(name: &str, value: f64, unit: &str) -> Result<(), HertzError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(HertzError {
            message: format!("{name} = {value} {unit}: must be a finite number > 0"),
        })
    }
}

/// Carlson's R_F(x, y, z) (DLMF 19.16.1) by duplication (Carlson 1995, Alg. 1); relative error
/// below 1e-15 for the non-negative arguments used here (at most one of them zero).
pub fn carlson_rf(x: f64, y: f64, z: f64) -> f64 {
    let (mut x, mut y, mut z) = (x, y, z);
    for _ in 0..100 {
        let mu = (x + y + z) / 3.0;
        let dx = 1.0 - x / mu;
        let dy = 1.0 - y / mu;
        let dz = 1.0 - z / mu;
        if dx.abs().max(dy.abs()).max(dz.abs()) < 1e-4 {
            // Taylor series of Carlson (1995) Eq. 2.2, error ~ eps^6 / 4 < 1e-25.
            let e2 = dx * dy - dz * dz;
            let e3 = dx * dy * dz;
            return (1.0 - e2 / 10.0 + e3 / 14.0 + e2 * e2 / 24.0 - 3.0 * e2 * e3 / 44.0)
                / mu.sqrt();
        }
        let (sx, sy, sz) = (x.sqrt(), y.sqrt(), z.sqrt());
        let lam = sx * sy + sx * sz + sy * sz;
        x = 0.25 * (x + lam);
        y = 0.25 * (y + lam);
        z = 0.25 * (z + lam);
    }
    1.0 / ((x + y + z) / 3.0).sqrt()
}

/// Carlson's R_D(x, y, z) (DLMF 19.16.5) by duplication (Carlson 1995, Alg. 4).
pub fn carlson_rd(x: f64, y: f64, z: f64) -> f64 {
    let (mut x, mut y, mut z) = (x, y, z);
    let mut sum = 0.0;
    let mut fac = 1.0;
    for _ in 0..100 {
        let mu = (x + y + 3.0 * z) / 5.0;
        let dx = 1.0 - x / mu;
        let dy = 1.0 - y / mu;
        let dz = 1.0 - z / mu;
        if dx.abs().max(dy.abs()).max(dz.abs()) < 1e-4 {
            let ea = dx * dy;
            let eb = dz * dz;
            let ec = ea - eb;
            let ed = ea - 6.0 * eb;
            let ee = ed + ec + ec;
            // Series of Carlson (1995) Eq. 2.29 in the Numerical Recipes arrangement.
            let c1 = 3.0 / 14.0;
            let c2 = 1.0 / 6.0;
            let c3 = 9.0 / 22.0;
            let c4 = 3.0 / 26.0;
            let c5 = 0.25 * c3;
            let c6 = 1.5 * c4;
            let s = 1.0
                + ed * (-c1 + c5 * ed - c6 * dz * ee)
                + dz * (c2 * ee + dz * (-c3 * ec + dz * c4 * ea));
            return 3.0 * sum + fac * s / (mu * mu.sqrt());
        }
        let (sx, sy, sz) = (x.sqrt(), y.sqrt(), z.sqrt());
        let lam = sx * sy + sx * sz + sy * sz;
        sum += fac / (sz * (z + lam));
        fac *= 0.25;
        x = 0.25 * (x + lam);
        y = 0.25 * (y + lam);
        z = 0.25 * (z + lam);
    }
    let mu = (x + y + 3.0 * z) / 5.0;
    3.0 * sum + fac / (mu * mu.sqrt())
}

/// Complete elliptic integrals (K(m), E(m)) of parameter `m = k^2` in [0, 1) (DLMF 19.25.1).
pub fn elliptic_ke(m: f64) -> (f64, f64) {
    let kp2 = 1.0 - m;
    let k = carlson_rf(0.0, kp2, 1.0);
    let e = k - m / 3.0 * carlson_rd(0.0, kp2, 1.0);
    (k, e)
}

/// E* = G / (1 - nu), Pa: Johnson's combined modulus for two bodies of the same steel
/// (shear modulus G in Pa, Poisson's ratio nu), since `E = 2 G (1 + nu)` and
/// `E* = E / (2 (1 - nu^2))`.
pub fn combined_modulus(shear_modulus: f64, poisson: f64) -> f64 {
    shear_modulus / (1.0 - poisson)
}

/// The ratio `B/A` of the curvature coefficients of the larger and smaller semi-axis directions
/// for axis ratio `kp = small/large` in (0, 1]: `R_D(0,1,k'^2) / R_D(0,k'^2,1)` (>= 1).
fn curvature_ratio(kp: f64) -> f64 {
    let kp2 = kp * kp;
    carlson_rd(0.0, 1.0, kp2) / carlson_rd(0.0, kp2, 1.0)
}

/// The Hertz contact from the curvature sums `curv_x`, `curv_y` (1/m, see the module
/// documentation), the combined modulus `youngs_star` (Pa) and the normal load (N).
pub fn hertz_from_curvatures(
    curv_x: f64,
    curv_y: f64,
    youngs_star: f64,
    normal_load: f64,
) -> Result<HertzContact, HertzError> {
    check_positive(
        "curv_x (curvature sum in the rolling direction)",
        curv_x,
        "1/m",
    )?;
    check_positive("curv_y (lateral curvature sum)", curv_y, "1/m")?;
    check_positive("youngs_star (combined modulus E*)", youngs_star, "Pa")?;
    check_positive("normal_load", normal_load, "N")?;
    let (a_coef, b_coef) = (0.5 * curv_x, 0.5 * curv_y);
    // The semi-axis is larger in the direction of the smaller curvature.
    let (c_small, c_large) = if a_coef <= b_coef {
        (a_coef, b_coef)
    } else {
        (b_coef, a_coef)
    };
    let target = c_large / c_small;
    if target > 1e8 {
        return Err(HertzError {
            message: format!(
                "curvature ratio {target:.3e} (curv_x = {curv_x} 1/m, curv_y = {curv_y} 1/m): \
                 allowed at most 1e8 (semi-axis ratio above ~1e5)"
            ),
        });
    }
    // Solve curvature_ratio(kp) = target for kp = small/large semi-axis by bisection in
    // log kp (the ratio is monotone decreasing in kp, 1 at kp = 1).
    let kp = if target - 1.0 < 1e-15 {
        1.0
    } else {
        let (mut lo, mut hi) = (1e-8_f64.ln(), 0.0_f64);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if curvature_ratio(mid.exp()) > target {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-15 {
                break;
            }
        }
        (0.5 * (lo + hi)).exp()
    };
    let kp2 = kp * kp;
    let big = (normal_load * carlson_rd(0.0, kp2, 1.0)
        / (2.0 * std::f64::consts::PI * c_small * youngs_star))
        .cbrt();
    let small = kp * big;
    let p0 = 3.0 * normal_load / (2.0 * std::f64::consts::PI * big * small);
    let approach = p0 * small * carlson_rf(0.0, kp2, 1.0) / youngs_star;
    let (a, b) = if a_coef <= b_coef {
        (big, small)
    } else {
        (small, big)
    };
    Ok(HertzContact {
        a,
        b,
        p0,
        approach,
        area: std::f64::consts::PI * a * b,
    })
}

/// The curvature sums `(curv_x, curv_y)` (1/m) whose Hertz contact under `normal_load` (N)
/// with modulus `youngs_star` (Pa) has the semi-axes `a` (along x) and `b` (along y), m.
pub fn curvatures_from_semi_axes(
    a: f64,
    b: f64,
    youngs_star: f64,
    normal_load: f64,
) -> Result<(f64, f64), HertzError> {
    check_positive("a (semi-axis in the rolling direction)", a, "m")?;
    check_positive("b (lateral semi-axis)", b, "m")?;
    check_positive("youngs_star (combined modulus E*)", youngs_star, "Pa")?;
    check_positive("normal_load", normal_load, "N")?;
    let (big, small) = if a >= b { (a, b) } else { (b, a) };
    let kp2 = (small / big).powi(2);
    let f = normal_load / (2.0 * std::f64::consts::PI * big.powi(3) * youngs_star);
    let c_big_dir = f * carlson_rd(0.0, kp2, 1.0);
    let c_small_dir = f * carlson_rd(0.0, 1.0, kp2);
    let (ax, by) = if a >= b {
        (c_big_dir, c_small_dir)
    } else {
        (c_small_dir, c_big_dir)
    };
    Ok((2.0 * ax, 2.0 * by))
}

/// Hertz normal stiffness constant `C_H` (N/m^1.5) with `N = C_H delta^1.5`, for the given
/// curvature sums (1/m) and modulus (Pa); it does not depend on the load (Johnson §4.2).
pub fn hertz_constant(curv_x: f64, curv_y: f64, youngs_star: f64) -> Result<f64, HertzError> {
    let h = hertz_from_curvatures(curv_x, curv_y, youngs_star, 1.0)?;
    Ok(1.0 / h.approach.powf(1.5))
}

/// Tangent normal stiffness `dN/d delta = 1.5 C_H delta^0.5` (N/m) at the given load (N).
pub fn hertz_normal_stiffness(
    curv_x: f64,
    curv_y: f64,
    youngs_star: f64,
    normal_load: f64,
) -> Result<f64, HertzError> {
    let h = hertz_from_curvatures(curv_x, curv_y, youngs_star, normal_load)?;
    Ok(1.5 * normal_load / h.approach)
}

/// Kalker's Table E3 (Kalker, *Three-Dimensional Elastic Bodies in Rolling Contact*, 1990,
/// Appendix E, Table E3; first published in Kalker 1967): creep coefficients for
/// g = 0.1, 0.2, ..., 1.0, columns (C11, C22, C23, C33) each at nu = 0, 0.25, 0.5.
/// Rows of `TABLE_A_LT_B` are a/b = g (a < b), rows of `TABLE_A_GT_B` are b/a = g (a > b).
/// C23 at a/b = 0.8, nu = 0.25 is 1.25 (the table; some transcriptions read 1.15, which breaks
/// the monotone sequence 1.03, 1.14, 1.25, 1.36).
#[allow(clippy::approx_constant)] // 3.14 is a table entry, not pi
const TABLE_A_LT_B: [[[f64; 3]; 4]; 10] = [
    [
        [2.51, 3.31, 4.85],
        [2.51, 2.52, 2.53],
        [0.334, 0.473, 0.731],
        [6.42, 8.28, 11.7],
    ],
    [
        [2.59, 3.37, 4.81],
        [2.59, 2.63, 2.66],
        [0.483, 0.603, 0.809],
        [3.46, 4.27, 5.66],
    ],
    [
        [2.68, 3.44, 4.80],
        [2.68, 2.75, 2.81],
        [0.607, 0.715, 0.889],
        [2.49, 2.96, 3.72],
    ],
    [
        [2.78, 3.53, 4.82],
        [2.78, 2.88, 2.98],
        [0.720, 0.823, 0.977],
        [2.02, 2.32, 2.77],
    ],
    [
        [2.88, 3.62, 4.83],
        [2.88, 3.01, 3.14],
        [0.827, 0.929, 1.07],
        [1.74, 1.93, 2.22],
    ],
    [
        [2.98, 3.72, 4.91],
        [2.98, 3.14, 3.31],
        [0.930, 1.03, 1.18],
        [1.56, 1.68, 1.86],
    ],
    [
        [3.09, 3.81, 4.97],
        [3.09, 3.28, 3.48],
        [1.03, 1.14, 1.29],
        [1.43, 1.50, 1.60],
    ],
    [
        [3.19, 3.91, 5.05],
        [3.19, 3.41, 3.65],
        [1.13, 1.25, 1.40],
        [1.34, 1.37, 1.42],
    ],
    [
        [3.29, 4.01, 5.12],
        [3.29, 3.54, 3.82],
        [1.23, 1.36, 1.51],
        [1.27, 1.27, 1.27],
    ],
    [
        [3.40, 4.12, 5.20],
        [3.40, 3.67, 3.98],
        [1.33, 1.47, 1.63],
        [1.21, 1.19, 1.16],
    ],
];
#[allow(clippy::approx_constant)]
const TABLE_A_GT_B: [[[f64; 3]; 4]; 10] = [
    [
        [10.7, 11.7, 12.9],
        [10.7, 12.8, 16.0],
        [12.2, 14.6, 18.0],
        [0.795, 0.526, 0.228],
    ],
    [
        [6.96, 7.78, 8.82],
        [6.96, 8.14, 9.79],
        [5.72, 6.63, 7.89],
        [0.828, 0.601, 0.341],
    ],
    [
        [5.57, 6.34, 7.34],
        [5.57, 6.40, 7.51],
        [3.79, 4.32, 5.01],
        [0.868, 0.674, 0.446],
    ],
    [
        [4.84, 5.57, 6.57],
        [4.84, 5.48, 6.31],
        [2.88, 3.24, 3.70],
        [0.912, 0.747, 0.549],
    ],
    [
        [4.37, 5.10, 6.11],
        [4.37, 4.90, 5.56],
        [2.35, 2.62, 2.96],
        [0.958, 0.819, 0.650],
    ],
    [
        [4.06, 4.78, 5.80],
        [4.06, 4.50, 5.04],
        [2.01, 2.23, 2.50],
        [1.01, 0.892, 0.751],
    ],
    [
        [3.82, 4.54, 5.58],
        [3.82, 4.21, 4.67],
        [1.76, 1.95, 2.18],
        [1.05, 0.965, 0.852],
    ],
    [
        [3.65, 4.36, 5.42],
        [3.65, 3.99, 4.39],
        [1.58, 1.75, 1.94],
        [1.10, 1.04, 0.954],
    ],
    [
        [3.51, 4.22, 5.30],
        [3.51, 3.81, 4.16],
        [1.44, 1.59, 1.77],
        [1.16, 1.11, 1.06],
    ],
    [
        [3.40, 4.12, 5.20],
        [3.40, 3.67, 3.98],
        [1.33, 1.47, 1.63],
        [1.21, 1.19, 1.16],
    ],
];

/// Kalker's linear creep coefficients `[C11, C22, C23, C33]` for the semi-axis ratio `a/b`
/// (a along the rolling direction) in [0.1, 10] and Poisson's ratio in [0, 0.5], by linear
/// interpolation in g = min(a/b, b/a) between the rows of Table E3 (Kalker 1990) and
/// quadratic interpolation of the compliances 1/C_ij through nu = 0, 0.25, 0.5 (the scheme of
/// Vollebregt's CONTACT, routine `linrol`). The creep forces of the linear theory are
/// `Fx = -G a b C11 xi`, `Fy = -G a b (C22 eta + sqrt(a b) C23 phi)`,
/// `Mz = -G (a b)^1.5 (-C23 eta + sqrt(a b) C33 phi)` (Kalker 1990 §E; Johnson §8.3).
pub fn kalker_coefficients(a_over_b: f64, poisson: f64) -> Result<[f64; 4], HertzError> {
    if !(a_over_b.is_finite() && (0.1 - 1e-12..=10.0 + 1e-9).contains(&a_over_b)) {
        return Err(HertzError {
            message: format!(
                "a_over_b = {a_over_b} (-): Kalker's table covers 0.1 to 10 (semi-axis ratio a/b)"
            ),
        });
    }
    if !(poisson.is_finite() && (0.0..=0.5).contains(&poisson)) {
        return Err(HertzError {
            message: format!("poisson = {poisson} (-): must be in [0, 0.5]"),
        });
    }
    let (table, g) = if a_over_b <= 1.0 {
        (&TABLE_A_LT_B, a_over_b)
    } else {
        (&TABLE_A_GT_B, 1.0 / a_over_b)
    };
    let t = (10.0 * g - 1.0).clamp(0.0, 9.0);
    let i0 = (t.floor() as usize).min(8);
    let w = t - i0 as f64;
    let mut out = [0.0; 4];
    for (c, o) in out.iter_mut().enumerate() {
        // Lagrange weights of nu = 0, 0.25, 0.5 at `poisson`.
        let nu = poisson;
        let lw = [
            (nu - 0.25) * (nu - 0.5) * 8.0,
            -nu * (nu - 0.5) * 16.0,
            nu * (nu - 0.25) * 8.0,
        ];
        let mut inv = 0.0;
        for (k, lk) in lw.iter().enumerate() {
            let cij = (1.0 - w) * table[i0][c][k] + w * table[i0 + 1][c][k];
            inv += lk / cij;
        }
        *o = 1.0 / inv;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn elliptic_integrals_match_tabulated_values() {
        // Abramowitz & Stegun Table 17.1 / DLMF: K(0.5) = 1.854074677301372,
        // E(0.5) = 1.350643881047675; K(0.9) = 2.578092113348173, E(0.9) = 1.104774732704073.
        let (k, e) = elliptic_ke(0.5);
        assert!((k - 1.854_074_677_301_372).abs() < 1e-13);
        assert!((e - 1.350_643_881_047_675).abs() < 1e-13);
        let (k, e) = elliptic_ke(0.9);
        assert!((k - 2.578_092_113_348_173).abs() < 1e-13);
        assert!((e - 1.104_774_732_704_073).abs() < 1e-13);
        let (k, e) = elliptic_ke(0.0);
        assert!((k - PI / 2.0).abs() < 1e-14 && (e - PI / 2.0).abs() < 1e-14);
    }

    #[test]
    fn circular_contact_is_classical_hertz() {
        // Johnson (1985) Eqs. 4.22-4.24, 1/R = curv sum: a^3 = 3PR/(4E*), p0 = 3P/(2 pi a^2), delta = a^2/R.
        let (r, es, p) = (0.3, 1.1e11, 5.0e4);
        let h = hertz_from_curvatures(1.0 / r, 1.0 / r, es, p).unwrap();
        let a = (3.0 * p * r / 4.0 / es).cbrt();
        assert!((h.a / a - 1.0).abs() < 1e-12 && (h.b / a - 1.0).abs() < 1e-12);
        assert!((h.p0 / (1.5 * p / (PI * a * a)) - 1.0).abs() < 1e-12);
        assert!((h.approach / (a * a / r) - 1.0).abs() < 1e-12);
        let c = hertz_constant(1.0 / r, 1.0 / r, es).unwrap();
        assert!((c * h.approach.powf(1.5) / p - 1.0).abs() < 1e-12);
    }

    #[test]
    fn elliptic_contact_matches_johnson_fig_4_4_relations() {
        // Direct check of Johnson Eqs. 3.63-3.64 with K, E: B/A = ((a/b)^2 E - K)/(K - E)
        // for a > b along x, and a round trip through curvatures_from_semi_axes.
        for &(a, b) in &[(6e-3, 5e-3), (8e-3, 2e-3), (2e-3, 9e-3), (5e-3, 1e-3)] {
            let es = 1.1e11;
            let p = 7e4;
            let (cx, cy) = curvatures_from_semi_axes(a, b, es, p).unwrap();
            let h = hertz_from_curvatures(cx, cy, es, p).unwrap();
            assert!((h.a / a - 1.0).abs() < 1e-9, "{} {}", h.a, a);
            assert!((h.b / b - 1.0).abs() < 1e-9);
            let (big, small) = if a > b { (a, b) } else { (b, a) };
            let m = 1.0 - (small / big).powi(2);
            let (kk, ee) = elliptic_ke(m);
            let ratio = ((big / small).powi(2) * ee - kk) / (kk - ee);
            let got = if a > b { cy / cx } else { cx / cy };
            assert!((got / ratio - 1.0).abs() < 1e-9);
            // approach: delta = p0 b K(e) / E* with b the smaller semi-axis (Johnson Eq. 3.63).
            let d = h.p0 * small * kk / es;
            assert!((h.approach / d - 1.0).abs() < 1e-9);
        }
    }

    #[test]
    fn kalker_table_nodes_and_interpolation() {
        let c = kalker_coefficients(1.0, 0.25).unwrap();
        assert!((c[0] - 4.12).abs() < 1e-12 && (c[1] - 3.67).abs() < 1e-12);
        assert!((c[2] - 1.47).abs() < 1e-12 && (c[3] - 1.19).abs() < 1e-12);
        let c = kalker_coefficients(0.5, 0.5).unwrap();
        assert!((c[0] - 4.83).abs() < 1e-12);
        let c = kalker_coefficients(2.0, 0.0).unwrap(); // b/a = 0.5
        assert!((c[0] - 4.37).abs() < 1e-12 && (c[2] - 2.35).abs() < 1e-12);
        let c3 = kalker_coefficients(1.0, 0.3).unwrap();
        assert!(c3[0] > 4.12 && c3[0] < 5.20);
        assert!(kalker_coefficients(0.05, 0.3).is_err());
        assert!(kalker_coefficients(1.0, 0.6).is_err());
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(hertz_from_curvatures(-1.0, 1.0, 1e11, 1e4).is_err());
        assert!(hertz_from_curvatures(1.0, 1.0, 1e11, f64::NAN).is_err());
        let e = hertz_from_curvatures(1.0, 1.0, 1e11, -5.0).unwrap_err();
        assert!(e.message.contains("normal_load"));
        assert!(curvatures_from_semi_axes(0.0, 1e-3, 1e11, 1e4).is_err());
    }
}
