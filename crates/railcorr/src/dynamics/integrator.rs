//! Zhai's explicit two-step integration method (W. Zhai, "Two simple fast integration methods
//! for large-scale dynamic problems in engineering", Int. J. Numer. Meth. Eng. 39 (1996)
//! 4199–4214; the paper's Ref. [30]):
//!
//! ```text
//! x_{n+1} = x_n + v_n dt + (1/2 + psi) a_n dt^2 - psi a_{n-1} dt^2
//! v_{n+1} = v_n + (1 + phi) a_n dt - phi a_{n-1} dt
//! ```
//!
//! with psi = phi = 1/2 recommended by Zhai; at the first step psi = phi = 0 (no a_{-1}).
//! Explicit: a_{n+1} is then evaluated from (x_{n+1}, v_{n+1}), so each step costs one force
//! evaluation and no solve.

/// Zhai's method with its two parameters and the time step (s).
#[derive(Clone, Copy, Debug)]
pub struct Zhai {
    pub dt: f64,
    pub psi: f64,
    pub phi: f64,
}

impl Zhai {
    pub fn new(dt: f64, psi: f64, phi: f64) -> Self {
        Zhai { dt, psi, phi }
    }

    /// Advances `x`, `v` by one step given the accelerations at this step `a` and at the
    /// previous one `a_prev` (`None` at the first step). Vectorisable, no allocation.
    pub fn step(&self, x: &mut [f64], v: &mut [f64], a: &[f64], a_prev: Option<&[f64]>) {
        let h = self.dt;
        match a_prev {
            None => {
                for i in 0..x.len() {
                    x[i] += v[i] * h + 0.5 * a[i] * h * h;
                    v[i] += a[i] * h;
                }
            }
            Some(ap) => {
                let (c1, c2) = ((0.5 + self.psi) * h * h, self.psi * h * h);
                let (d1, d2) = ((1.0 + self.phi) * h, self.phi * h);
                for i in 0..x.len() {
                    x[i] += v[i] * h + c1 * a[i] - c2 * ap[i];
                    v[i] += d1 * a[i] - d2 * ap[i];
                }
            }
        }
    }

    /// Amplification matrix of the method for an undamped oscillator of circular frequency
    /// omega, acting on (x_n, v_n dt, a_{n-1} dt^2).
    fn amplification(&self, omega: f64) -> [[f64; 3]; 3] {
        let w2 = (omega * self.dt).powi(2);
        let (p, f) = (self.psi, self.phi);
        // a_n dt^2 = -w2 x_n.
        [
            [1.0 - (0.5 + p) * w2, 1.0, -p],
            [-(1.0 + f) * w2, 1.0, -f],
            [-w2, 0.0, 0.0],
        ]
    }

    /// Spectral radius of the amplification matrix at omega dt; stable where <= 1.
    pub fn spectral_radius(&self, omega: f64) -> f64 {
        let a = self.amplification(omega);
        // Characteristic polynomial lambda^3 - t lambda^2 + s lambda - d, roots by companion
        // power iteration are fragile; use the closed-form cubic via numerical roots.
        let t = a[0][0] + a[1][1] + a[2][2];
        let s = a[0][0] * a[1][1] - a[0][1] * a[1][0] + a[0][0] * a[2][2] - a[0][2] * a[2][0]
            + a[1][1] * a[2][2]
            - a[1][2] * a[2][1];
        let d = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
        cubic_max_modulus(-t, s, -d)
    }

    /// The largest omega dt (to 1e-6) for which the method is stable, found by bisection on the
    /// spectral radius (for psi = phi = 1/2 this is about 1.0; see docs/model.md).
    pub fn stability_limit(psi: f64, phi: f64) -> f64 {
        let m = Zhai { dt: 1.0, psi, phi };
        let stable = |w: f64| m.spectral_radius(w) <= 1.0 + 1e-9;
        let (mut lo, mut hi) = (1e-3, 4.0);
        if stable(hi) {
            return hi;
        }
        // Scan first so that an unstable pocket below the first crossing is not missed.
        let mut w = lo;
        while w < hi {
            if !stable(w) {
                hi = w;
                break;
            }
            lo = w;
            w += 1e-3;
        }
        while hi - lo > 1e-7 {
            let mid = 0.5 * (lo + hi);
            if stable(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }
}

/// Largest root modulus of z^3 + a z^2 + b z + c (Durand–Kerner iteration).
fn cubic_max_modulus(a: f64, b: f64, c: f64) -> f64 {
    use num_complex::Complex64 as C;
    let f = |z: C| ((z + a) * z + b) * z + c;
    let mut r = [
        C::new(0.4, 0.9),
        C::new(0.4, 0.9).powu(2),
        C::new(0.4, 0.9).powu(3),
    ];
    for _ in 0..500 {
        let mut delta = 0.0f64;
        for i in 0..3 {
            let mut den = C::new(1.0, 0.0);
            for j in 0..3 {
                if i != j {
                    den *= r[i] - r[j];
                }
            }
            if den.norm() < 1e-300 {
                den = C::new(1e-300, 0.0);
            }
            let step = f(r[i]) / den;
            r[i] -= step;
            delta = delta.max(step.norm());
        }
        if delta < 1e-15 {
            break;
        }
    }
    r.iter().map(|z| z.norm()).fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_an_oscillator_to_second_order() {
        // x'' = -x from x=1, v=0: x(t) = cos t. Error should fall ~4x when dt halves.
        let err = |dt: f64| {
            let z = Zhai::new(dt, 0.5, 0.5);
            let (mut x, mut v) = ([1.0], [0.0]);
            let mut a = [-1.0];
            let mut ap: Option<[f64; 1]> = None;
            let steps = (2.0 / dt).round() as usize;
            for _ in 0..steps {
                z.step(&mut x, &mut v, &a, ap.as_ref().map(|p| &p[..]));
                ap = Some(a);
                a = [-x[0]];
            }
            (x[0] - (steps as f64 * dt).cos()).abs()
        };
        let (e1, e2) = (err(0.01), err(0.005));
        assert!(e1 < 1e-3, "{e1}");
        assert!(e1 / e2 > 3.0, "order: {}", e1 / e2);
    }

    #[test]
    fn stability_limit_matches_the_oscillator() {
        let lim = Zhai::stability_limit(0.5, 0.5);
        // Simulate the undamped oscillator just below and above the limit.
        let grows = |w: f64| {
            let z = Zhai::new(1.0, 0.5, 0.5);
            let (mut x, mut v) = ([1.0], [0.0]);
            let mut a = [-w * w];
            let mut ap: Option<[f64; 1]> = None;
            for _ in 0..20_000 {
                z.step(&mut x, &mut v, &a, ap.as_ref().map(|p| &p[..]));
                ap = Some(a);
                a = [-w * w * x[0]];
            }
            x[0].is_nan() || x[0].abs() > 10.0 // NaN after an overflow counts as growth
        };
        assert!(!grows(0.99 * lim) && grows(1.01 * lim), "limit {lim}");
        assert!(
            (lim - 2.0).abs() < 1e-3,
            "psi = phi = 1/2 is stable up to omega dt = 2: {lim}"
        );
        let z = Zhai::new(1.0, 0.5, 0.5);
        assert!(z.spectral_radius(0.99 * lim) <= 1.0 + 1e-9);
        assert!(z.spectral_radius(1.01 * lim) > 1.0);
    }
}
