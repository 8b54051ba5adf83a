//! The moving track window (module doc of `crate::dynamics::passage`): the projection of the modal
//! coordinates onto the modes of the window moved one sleeper span forward, with the rear-end
//! blend and the front-end taper that keep the hinged sine series from ringing.

use crate::track::Track;
use std::f64::consts::PI;

/// T_jk = (2/l) int_0^{l - d} sin(j pi x / l) sin(k pi (x + d) / l) dx, j, k = 1..=m, row-major.
pub fn shift_matrix(l: f64, d: f64, m: usize) -> Vec<f64> {
    let lp = l - d;
    let mut t = vec![0.0; m * m];
    // sin A sin B = (cos(A - B) - cos(A + B)) / 2; int_0^L cos(a x + b) dx.
    let icos = |a: f64, b: f64| {
        if a.abs() < 1e-14 {
            lp * b.cos()
        } else {
            ((a * lp + b).sin() - b.sin()) / a
        }
    };
    for j in 1..=m {
        for k in 1..=m {
            let (jf, kf) = (j as f64, k as f64);
            let b = kf * PI * d / l;
            let v = 0.5 * (icos((jf - kf) * PI / l, -b) - icos((jf + kf) * PI / l, b));
            t[(j - 1) * m + (k - 1)] = 2.0 / l * v;
        }
    }
    t
}

/// Length over which the rail deflection at the window's new rear end is blended to zero at a
/// shift, m: two sleeper spans of the paper's window (module doc).
pub const REAR_BLEND_SPANS: f64 = 2.0;

/// Gauss–Legendre nodes and weights on [0, 1], n points (Newton on P_n; Abramowitz & Stegun
/// 25.4.29).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-15 {
                    break;
                }
            }
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            (0.5 * (1.0 - x), 0.5 * w)
        })
        .collect()
}

/// The C2 smoothstep taper from 1 at t = 0 to 0 at t = 1 (value, slope and curvature zero at
/// both ends): 1 - 10 t^3 + 15 t^4 - 6 t^5.
fn taper(t: f64) -> f64 {
    1.0 - t * t * t * (10.0 - 15.0 * t + 6.0 * t * t)
}

/// Length over which the field is tapered to zero at the window's new front end at a shift, m:
/// two sleeper spans (a taper over one span alone has content up to k ~ 100 itself).
pub const FRONT_BLEND_SPANS: f64 = 2.0;

/// The shift matrix with both ends made smooth.
///
/// Rear: after the shift, the field at the new rear hinge (old x = d) is w(d) = delta, which the
/// hinged modes cannot hold (their sine series of a jump rings along the whole window, Gibbs).
/// The field is first corrected by `-delta g(x')`, g = (1 + cos(pi x' / b)) / 2 on [0, b] (1 at the
/// hinge with zero slope, 0 and flat at b), which only changes the rear b of the window, far
/// behind the wheels: `T -= G s^T` with `s_k = sin(k pi d / l)` (delta / norm = s . q) and
/// `G_j = (2/l) int_0^b g(x) sin(j pi x / l) dx`.
///
/// Front: the old front hinge moves to x = l - d, where the field has w = 0 but a slope; setting
/// the new last span to zero would leave a kink there, whose sine series converges only as 1/k^2:
/// its truncated tail is content in the highest modes (k ~ 100, 36 kHz), a kick of the rail's
/// acceleration under the wheels at every shift (~100 g at the contact point with 100 modes). Instead the old series itself continues past its hinge (each mode is odd
/// about it: the continuation is the field's odd reflection, C2 for a hinged end's field,
/// w = w'' = 0), and the moved field is tapered to zero over the front `bf` of the new window
/// by the C2 smoothstep (`taper`), so that the new end is met smoothly:
/// `T_jk = (2/l) int_0^l sin(j pi x / l) sin(k pi (x + d) / l) tau(x) dx`, tau = 1 up to
/// l - bf, `taper((x - l + bf) / bf)` beyond; the untapered integral in closed form, the
/// taper's part by 96-point Gauss–Legendre (under 12 periods over bf).
pub fn shift_matrix_blended(l: f64, d: f64, m: usize, b: f64, bf: f64) -> Vec<f64> {
    // Closed form of the whole-window integral (the shifted series on [0, l]).
    let mut t = vec![0.0; m * m];
    let icos = |a: f64, c: f64| {
        if a.abs() < 1e-14 {
            l * c.cos()
        } else {
            ((a * l + c).sin() - c.sin()) / a
        }
    };
    for j in 1..=m {
        for k in 1..=m {
            let (jf, kf) = (j as f64, k as f64);
            let c = kf * PI * d / l;
            let v = 0.5 * (icos((jf - kf) * PI / l, -c) - icos((jf + kf) * PI / l, c));
            t[(j - 1) * m + (k - 1)] = 2.0 / l * v;
        }
    }
    let np = 4000;
    let h = b / np as f64;
    let nodes: Vec<(f64, f64)> = gauss_legendre(96)
        .iter()
        .map(|&(s, w)| (l - bf + s * bf, w * bf * (1.0 - taper(s))))
        .collect();
    for j in 1..=m {
        let gj: f64 = (0..np)
            .map(|i| {
                let x = (i as f64 + 0.5) * h;
                0.5 * (1.0 + (PI * x / b).cos()) * (j as f64 * PI * x / l).sin()
            })
            .sum::<f64>()
            * h
            * 2.0
            / l;
        let sj: Vec<f64> = nodes
            .iter()
            .map(|&(x, w)| w * (j as f64 * PI * x / l).sin())
            .collect();
        for k in 1..=m {
            let sk = (k as f64 * PI * d / l).sin();
            let cut: f64 = nodes
                .iter()
                .zip(&sj)
                .map(|(&(x, _), &a)| a * (k as f64 * PI * (x + d) / l).sin())
                .sum::<f64>()
                * 2.0
                / l;
            t[(j - 1) * m + (k - 1)] -= cut + gj * sk;
        }
    }
    t
}

/// The window's projection: the blended shift matrix for the largest number of modes (its
/// leading sub-blocks serve the directions with fewer), computed once, and a scratch row.
#[derive(Clone, Debug)]
pub struct Window {
    shift: Vec<f64>,
    kmax: usize,
    tmp: Vec<f64>,
}

impl Window {
    pub fn new(track: &Track) -> Self {
        let kmax = track.p.modes.iter().copied().max().unwrap_or(1);
        Window {
            shift: shift_matrix_blended(
                track.p.length,
                track.p.spacing,
                kmax,
                REAR_BLEND_SPANS * track.p.spacing,
                FRONT_BLEND_SPANS * track.p.spacing,
            ),
            kmax,
            tmp: vec![0.0; kmax],
        }
    }

    /// Moves the window one span forward: projects the modal parts of each of `vecs` (track
    /// state vectors: displacements, velocities, previous accelerations) and shifts the
    /// supports by one index, the new ones at the front at rest.
    pub fn shift(&mut self, track: &Track, vecs: [&mut Vec<f64>; 3]) {
        let n = track.p.spans;
        let kmax = self.kmax;
        for v in vecs {
            for rail in 0..2 {
                for dir in 0..3 {
                    let m = track.p.modes[dir];
                    let o = track.modal_offset(rail, dir);
                    let q = &v[o..o + m];
                    for j in 0..m {
                        let row = &self.shift[j * kmax..j * kmax + m];
                        self.tmp[j] = row.iter().zip(q).map(|(a, b)| a * b).sum();
                    }
                    v[o..o + m].copy_from_slice(&self.tmp[..m]);
                }
            }
            let sb = track.sleeper_offset(0);
            v.copy_within(sb + 3..sb + 3 * n, sb);
            v[sb + 3 * (n - 1)..sb + 3 * n].fill(0.0);
            let bb = track.ballast_offset(0, 0);
            v.copy_within(bb + 2..bb + 2 * n, bb);
            v[bb + 2 * (n - 1)..bb + 2 * n].fill(0.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sine-series coefficients of `f` on the hinged window [0, l], midpoint rule on 4000 points.
    fn sine_coefficients(f: &dyn Fn(f64) -> f64, l: f64, m: usize) -> Vec<f64> {
        let np = 4000;
        let h = l / np as f64;
        (1..=m)
            .map(|k| {
                (0..np)
                    .map(|i| {
                        let x = (i as f64 + 0.5) * h;
                        f(x) * (k as f64 * PI * x / l).sin()
                    })
                    .sum::<f64>()
                    * h
                    * 2.0
                    / l
            })
            .collect()
    }

    /// The sine series with coefficients `q` at x.
    fn sine_series(q: &[f64], l: f64, x: f64) -> f64 {
        q.iter()
            .enumerate()
            .map(|(k, c)| c * ((k + 1) as f64 * PI * x / l).sin())
            .sum()
    }

    /// The square matrix `t` (row-major) times `q`.
    fn apply(t: &[f64], q: &[f64]) -> Vec<f64> {
        let m = q.len();
        (0..m)
            .map(|j| (0..m).map(|k| t[j * m + k] * q[k]).sum())
            .collect()
    }

    #[test]
    fn shift_matrix_moves_a_field_by_one_span() {
        // A rail deflection localised in the window (a Gaussian bump of 1 m width, as under a
        // wheel), projected on the modes, moved by T, must equal the field moved by one span.
        let (l, d, m) = (12.0, 0.6, 100);
        let t = shift_matrix(l, d, m);
        let bump = |x: f64| (-((x - 6.5) / 1.0f64).powi(2)).exp();
        let q = sine_coefficients(&bump, l, m);
        let w = |q: &[f64], x: f64| sine_series(q, l, x);
        let qn = apply(&t, &q);
        for &x in &[2.0, 4.0, 5.9, 7.5, 10.0] {
            let (a, b) = (w(&qn, x), bump(x + d));
            assert!((a - b).abs() < 1e-6, "x = {x}: {a} vs {b}");
        }
    }

    #[test]
    fn front_taper_matches_quadrature() {
        // The matrix against a midpoint rule of its defining integral (rear blend included).
        let (l, d, m, b, bf) = (12.0, 0.6, 30, 1.2, 1.2);
        let t0 = shift_matrix_blended(l, d, m, b, bf);
        let np = 60000;
        let tau = |x: f64| {
            if x < l - bf {
                1.0
            } else {
                taper((x - l + bf) / bf)
            }
        };
        let mut worst = 0.0f64;
        for j in 1..=m {
            for k in 1..=m {
                let (mut v, mut gj) = (0.0, 0.0);
                for i in 0..np {
                    let x = (i as f64 + 0.5) * l / np as f64;
                    v += (j as f64 * PI * x / l).sin()
                        * (k as f64 * PI * (x + d) / l).sin()
                        * tau(x)
                        * l
                        / np as f64;
                    if x < b {
                        gj += 0.5 * (1.0 + (PI * x / b).cos()) * (j as f64 * PI * x / l).sin() * l
                            / np as f64;
                    }
                }
                let sk = (k as f64 * PI * d / l).sin();
                let e = (v - gj * sk) * 2.0 / l;
                worst = worst.max((t0[(j - 1) * m + (k - 1)] - e).abs());
            }
        }
        assert!(worst < 1e-7, "{worst}");
    }

    #[test]
    fn front_continuation_keeps_the_highest_modes_quiet() {
        // A hinged end's field (w = w'' = 0, a slope) as the rail ahead of the leading wheel
        // has: moved by the plain projection it gains a kink at the old hinge and its highest
        // modes ring; with the smooth continuation their content is far smaller.
        let (l, d, m, b) = (12.0, 0.6, 100, 1.2);
        let field = |x: f64| (l - x) * (-((l - x) / 2.0).powi(2)).exp() * 1e-5;
        let q = sine_coefficients(&field, l, m);
        let tail = |t: &[f64]| -> f64 { apply(t, &q)[80..].iter().map(|c| c.abs()).sum() };
        let plain = tail(&shift_matrix(l, d, m));
        let smooth = tail(&shift_matrix_blended(l, d, m, b, 2.0 * d));
        eprintln!("modes 81-100 after the shift: plain {plain:.3e}, smooth {smooth:.3e}");
        assert!(smooth < 0.05 * plain, "{smooth} vs {plain}");
    }

    #[test]
    fn blended_shift_removes_the_rear_jump() {
        // A deflection still 0.2 at the old x = d: the blended shift puts the new rear hinge at
        // zero without ringing and keeps the field moved by one span beyond the blend length b.
        let (l, d, m, b) = (12.0, 0.6, 100, 1.2);
        let t = shift_matrix_blended(l, d, m, b, 2.0 * d);
        // Zero at the old hinge x = 0, 0.23 at x = d; a kink at 8 m (continuous).
        let bump = |x: f64| if x < 8.0 { (PI * x / 8.0).sin() } else { 0.0 };
        let q = sine_coefficients(&bump, l, m);
        let w = |q: &[f64], x: f64| sine_series(q, l, x);
        let qn = apply(&t, &q);
        assert!(bump(d) > 0.1);
        // The exact blended field: w(x + d) - w(d) g(x), continuous at the new hinge.
        let g = |x: f64| {
            if x < b {
                0.5 * (1.0 + (PI * x / b).cos())
            } else {
                0.0
            }
        };
        for &x in &[0.05, 0.3, 0.8, 1.5, 2.4, 4.0, 6.0, 9.0] {
            let (a, e) = (w(&qn, x), bump(x + d) - bump(d) * g(x));
            assert!((a - e).abs() < 1e-3, "x = {x}: {a} vs {e}");
        }
    }
}
