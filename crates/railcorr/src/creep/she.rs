//! Shen, Hedrick & Elkins (1983), "A comparison of alternative creep force models for rail
//! vehicle dynamic analysis", Proc. 8th IAVSD Symposium, pp. 591–605 — the paper's creep-force
//! law (its ref. [29]): Kalker's linear theory ([`kalker_linear`]) saturated by
//! Johnson–Vermeulen's cubic. With `F' = |(Fx', Fy')|` and `u = F' / (mu N)`,
//! `F = mu N (u - u^2/3 + u^3/27)` for `u < 3`, `F = mu N` beyond, and every component (Fx, Fy
//! and the spin moment Mz) is scaled by `eps = F / F'`.

use crate::creep::patch::{kalker_linear, CreepForceLaw, CreepForces, CreepPatch};

/// The Shen–Hedrick–Elkins law (`contact.creep_model = "shen-hedrick-elkins"`, the default).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ShenHedrickElkins;

impl CreepForceLaw for ShenHedrickElkins {
    #[inline]
    fn forces(&self, p: &CreepPatch) -> CreepForces {
        let normal_load = p.normal_load;
        if normal_load <= 0.0 {
            return CreepForces::UNLOADED;
        }
        let (fx, fy, mz) = kalker_linear(p);
        let f_lin = fx.hypot(fy);
        let mun = p.friction * normal_load;
        let eps = if f_lin <= 1e-300 {
            1.0
        } else {
            let u = f_lin / mun;
            let f = if u < 3.0 {
                mun * (u - u * u / 3.0 + u * u * u / 27.0)
            } else {
                mun
            };
            f / f_lin
        };
        CreepForces {
            fx: eps * fx,
            fy: eps * fy,
            mz: eps * mz,
            saturation: eps,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rolling_contact::hertz;

    const G: f64 = 8.0e10;

    fn patch(creepage: [f64; 3], n: f64, a: f64, b: f64) -> CreepPatch {
        CreepPatch::checked(creepage, n, [a, b], G, 0.3, 0.3).unwrap()
    }

    #[test]
    fn small_creepage_is_kalker_linear() {
        let (a, b, n) = (6e-3, 4e-3, 5e4);
        let f = ShenHedrickElkins.forces(&patch([1e-6, 0.0, 0.0], n, a, b));
        let c = hertz::kalker_coefficients(a / b, 0.3).unwrap();
        let lin = -G * a * b * c[0] * 1e-6;
        assert!((f.fx / lin - 1.0).abs() < 1e-3, "{} {}", f.fx, lin);
    }

    #[test]
    fn saturates_to_mu_n() {
        let f = ShenHedrickElkins.forces(&patch([0.0, 0.5, 0.0], 5e4, 6e-3, 4e-3));
        assert!((f.fx.hypot(f.fy) - 0.3 * 5e4).abs() < 1e-9 * 5e4);
        assert!(f.fy < 0.0);
    }

    #[test]
    fn no_load_no_force() {
        let f = ShenHedrickElkins.forces(&patch([1e-3, 1e-3, 0.1], 0.0, 6e-3, 4e-3));
        assert_eq!(f, CreepForces::UNLOADED);
    }
}
