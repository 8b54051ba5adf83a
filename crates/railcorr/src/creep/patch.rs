//! One loaded contact patch as the creep-force laws of the dynamics see it, and what they
//! return.
//!
//! Sign conventions (Kalker's, as CONTACT's): x is the rolling direction, y lateral, z the
//! contact normal; creepages are the rigid slip of the wheel relative to the rail divided by
//! the rolling speed: longitudinal `xi`, lateral `eta` (-), spin `phi` (1/m); forces and moment
//! act ON THE WHEEL, so positive creepage gives negative force. Linear theory (Kalker 1967):
//! `Fx' = -G a b C11 xi`, `Fy' = -G a b C22 eta - G (ab)^1.5 C23 phi`,
//! `Mz' = G (ab)^1.5 C23 eta - G (ab)^2 C33 phi`, with Kalker's coefficients from
//! [`hertz::kalker_coefficients`] at a/b.

use crate::rolling_contact::hertz;

crate::error::input_error!(
    /// Bad input to the creep-force law: names the argument, value, unit and what is allowed.
    CreepForceError
);

/// Creep forces on the wheel: longitudinal `fx`, lateral `fy` (N) and spin moment `mz` (N m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CreepForces {
    /// Longitudinal force on the wheel, N.
    pub fx: f64,
    /// Lateral force on the wheel, N.
    pub fy: f64,
    /// Spin moment on the wheel about the contact normal, N m.
    pub mz: f64,
    /// Saturation factor eps = F / F' applied to the linear forces (1 at zero creepage).
    pub saturation: f64,
}

impl CreepForces {
    /// No load, no forces (saturation 1).
    pub const UNLOADED: CreepForces = CreepForces {
        fx: 0.0,
        fy: 0.0,
        mz: 0.0,
        saturation: 1.0,
    };
}

/// One loaded contact patch: what every creep-force law takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CreepPatch {
    /// Creepages `[xi, eta, phi]`: longitudinal, lateral (-), spin (1/m), Kalker's convention.
    pub creepage: [f64; 3],
    /// Normal load, N (<= 0: no forces).
    pub normal_load: f64,
    /// Hertz semi-axes `[a, b]`: along the rolling direction and across it, m.
    pub semi_axes: [f64; 2],
    /// Combined shear modulus of wheel and rail G, Pa.
    pub shear_modulus: f64,
    /// Kalker's coefficients `[C11, C22, C23, C33]` at a/b for the materials' Poisson's ratio
    /// ([`hertz::kalker_coefficients`]).
    pub kalker: [f64; 4],
    /// Coefficient of friction mu, -.
    pub friction: f64,
}

impl CreepPatch {
    /// A patch from arguments a user gave: each one checked (one line naming the bad one), and
    /// Kalker's coefficients taken at a/b (clamped to Kalker's table, 0.1..10, as the contact
    /// geometry does) for Poisson's ratio `poisson`.
    pub fn checked(
        creepage: [f64; 3],
        normal_load: f64,
        semi_axes: [f64; 2],
        shear_modulus: f64,
        poisson: f64,
        friction: f64,
    ) -> Result<CreepPatch, CreepForceError> {
        let bad = |name: &str, v: f64, unit: &str, rule: &str| {
            Err(CreepForceError {
                message: format!("{name} = {v} {unit}: {rule}"),
            })
        };
        let [xi, eta, phi] = creepage;
        let [a, b] = semi_axes;
        for (n, v, u) in [
            ("xi (longitudinal creepage)", xi, "-"),
            ("eta (lateral creepage)", eta, "-"),
            ("phi (spin creepage)", phi, "1/m"),
        ] {
            if !v.is_finite() {
                return bad(n, v, u, "must be finite");
            }
        }
        if !(normal_load.is_finite() && normal_load >= 0.0) {
            return bad("normal_load", normal_load, "N", "must be finite and >= 0");
        }
        if !(a.is_finite() && a > 0.0) {
            return bad("a (semi-axis along x)", a, "m", "must be > 0");
        }
        if !(b.is_finite() && b > 0.0) {
            return bad("b (lateral semi-axis)", b, "m", "must be > 0");
        }
        if !(shear_modulus.is_finite() && shear_modulus > 0.0) {
            return bad("shear_modulus", shear_modulus, "Pa", "must be > 0");
        }
        if !(friction.is_finite() && friction > 0.0) {
            return bad("friction", friction, "-", "must be > 0");
        }
        Ok(CreepPatch {
            creepage,
            normal_load,
            semi_axes,
            shear_modulus,
            kalker: kalker_coefficients_clamped(a / b, poisson)?,
            friction,
        })
    }

    /// The same patch with other creepages.
    pub fn with_creepage(self, creepage: [f64; 3]) -> CreepPatch {
        CreepPatch { creepage, ..self }
    }
}

/// A creep-force law of the dynamics: the tangential forces and spin moment on the wheel at one
/// loaded patch. Called once per loaded patch per time step: no allocation, deterministic.
pub trait CreepForceLaw {
    /// Forces on the wheel at `patch` ([`CreepForces::UNLOADED`] when it carries no load).
    fn forces(&self, patch: &CreepPatch) -> CreepForces;
}

/// Kalker's linear forces (Fx', Fy', Mz') of a patch (N, N, N m).
#[inline]
pub fn kalker_linear(p: &CreepPatch) -> (f64, f64, f64) {
    let [xi, eta, phi] = p.creepage;
    let [a, b] = p.semi_axes;
    let c = &p.kalker;
    let ab = a * b;
    let sab = ab.sqrt();
    let g = p.shear_modulus;
    let fx = -g * ab * c[0] * xi;
    let fy = -g * ab * (c[1] * eta + sab * c[2] * phi);
    let mz = g * ab * sab * (c[2] * eta - sab * c[3] * phi);
    (fx, fy, mz)
}

/// Kalker's coefficients as the dynamics has them (`contact_geometry`): Table E3 at a/b clamped
/// to the table's range 0.1..10.
pub fn kalker_coefficients_clamped(
    a_over_b: f64,
    poisson: f64,
) -> Result<[f64; 4], CreepForceError> {
    hertz::kalker_coefficients(a_over_b.clamp(0.1, 10.0), poisson)
        .map_err(|e| CreepForceError { message: e.message })
}

/// The saturation reported by the laws that do not scale the linear theory: the ratio of the
/// tangential force |(fx, fy)| to Kalker's linear |(Fx', Fy')| (1 when both vanish).
#[inline]
pub(crate) fn saturation_ratio(fx: f64, fy: f64, linear: (f64, f64, f64)) -> f64 {
    let lin = linear.0.hypot(linear.1);
    if lin <= 1e-300 {
        1.0
    } else {
        fx.hypot(fy) / lin
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_input_is_named() {
        let e = CreepPatch::checked([0.0; 3], -1.0, [1e-3, 1e-3], 8e10, 0.3, 0.3).unwrap_err();
        assert!(e.message.starts_with("normal_load = -1 N"), "{}", e.message);
        let e = CreepPatch::checked([f64::NAN, 0.0, 0.0], 1.0, [1e-3, 1e-3], 8e10, 0.3, 0.3)
            .unwrap_err();
        assert!(
            e.message.starts_with("xi (longitudinal creepage) = NaN -"),
            "{}",
            e.message
        );
        let e = CreepPatch::checked([0.0; 3], 1.0, [1e-3, 0.0], 8e10, 0.3, 0.3).unwrap_err();
        assert!(
            e.message.starts_with("b (lateral semi-axis) = 0 m"),
            "{}",
            e.message
        );
    }
}
