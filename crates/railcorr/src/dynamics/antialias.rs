//! Anti-alias decimation of the time histories: the dynamics run at the integration step (4 µs,
//! 250 kHz) and hold content up to the highest rail mode kept (36 kHz for 100 modes on 12 m);
//! the results are sampled every 0.1–0.2 ms. Taking every n-th step folds everything above the
//! output's Nyquist frequency back into the band (the 741 Hz response of a 30 mm corrugation
//! sampled every 1 ms appears at 259 Hz). So each recorded channel is low-pass filtered at the
//! output bandwidth B before it is decimated.
//!
//! The filter: two linear-phase FIR stages (Kaiser-windowed sinc; Kaiser & Schafer 1980,
//! "On the use of the I0-sinh window for spectrum analysis", IEEE Trans. ASSP 28; the length
//! formula of Kaiser 1974, in Oppenheim & Schafer, *Discrete-Time Signal Processing*, 3rd ed.,
//! Eqs. 7.62–7.63), 60 dB stop-band attenuation:
//! 1. at the step rate, decimating by M1 to f1 = fs / M1 (f1 >= 10 B): flat to B, stop band from
//!    f1 − 1.25 B (what folds into [0, 1.25 B] at f1);
//! 2. at f1, evaluated only at the output instants: flat to B (ripple ~1e-3), stop band from
//!    1.25 B.
//!
//! Any output interval up to 1 / (2.5 B) is then free of aliasing (content above 1.25 B is
//! down by 60 dB before it can fold below it). Both stages are symmetric (linear phase), so every
//! frequency is delayed by exactly D steps, a whole number of stage-1 samples: a sample computed
//! at step n is the filtered value at step n − D, and is labelled so (the passage runs D steps
//! past its end to deliver its last samples). Before the first step the signal is taken as
//! constant (the run starts from an equilibrium). Cost per channel and step: L1 / M1 + L2 / N
//! multiply-adds, N the steps between outputs (about 8 for the default 2 kHz at 4 µs).

/// Stop-band attenuation of both stages, dB.
pub const ATTENUATION_DB: f64 = 60.0;
/// Stop band of the output, as a multiple of the bandwidth B.
pub const STOP_FACTOR: f64 = 1.25;

/// Modified Bessel function I0 by its power series (converges for all x; |x| <= 20 here).
fn bessel_i0(x: f64) -> f64 {
    let q = 0.25 * x * x;
    let (mut term, mut sum) = (1.0, 1.0);
    for k in 1..200 {
        term *= q / (k * k) as f64;
        sum += term;
        if term < 1e-17 * sum {
            break;
        }
    }
    sum
}

/// Kaiser-windowed sinc low-pass of odd length `n` (a multiple of `2 m + 1`... see the caller),
/// cut-off `fc` (Hz) at sample rate `fs`, normalised to unit DC gain.
fn lowpass_taps(n: usize, fc: f64, fs: f64, beta: f64) -> Vec<f64> {
    let mid = (n - 1) as f64 / 2.0;
    let w = 2.0 * fc / fs;
    let i0b = bessel_i0(beta);
    let mut h: Vec<f64> = (0..n)
        .map(|k| {
            let t = k as f64 - mid;
            let sinc = if t == 0.0 {
                w
            } else {
                (std::f64::consts::PI * w * t).sin() / (std::f64::consts::PI * t)
            };
            let r = if mid > 0.0 { t / mid } else { 0.0 };
            sinc * bessel_i0(beta * (1.0 - r * r).max(0.0).sqrt()) / i0b
        })
        .collect();
    let s: f64 = h.iter().sum();
    for v in &mut h {
        *v /= s;
    }
    h
}

/// Kaiser's estimate of the length of a low-pass with transition width `df` (Hz) at `fs`, for
/// `ATTENUATION_DB`, rounded up to an odd length whose half-length is a multiple of `m`.
fn kaiser_length(df: f64, fs: f64, m: usize) -> usize {
    let dw = 2.0 * std::f64::consts::PI * df / fs;
    let n = ((ATTENUATION_DB - 8.0) / (2.285 * dw)).ceil() as usize + 1;
    let half = n.div_ceil(2).div_ceil(m) * m;
    2 * half + 1
}

fn kaiser_beta() -> f64 {
    0.1102 * (ATTENUATION_DB - 8.7)
}

/// Greatest common divisor.
fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// The two-stage anti-alias decimator of `channels` parallel signals (module doc).
#[derive(Clone, Debug)]
pub struct AntiAlias {
    channels: usize,
    m1: usize,
    h1: Vec<f64>,
    h2: Vec<f64>,
    /// Ring buffers: the last L1 inputs and the last L2 stage-1 samples, each a row of
    /// `channels` values; `pos` is the slot of the newest row.
    ring1: Vec<f64>,
    pos1: usize,
    ring2: Vec<f64>,
    pos2: usize,
    steps: usize,
    /// Delay D of the whole filter, steps.
    pub delay_steps: usize,
    /// Bandwidth B, Hz.
    pub bandwidth: f64,
}

impl AntiAlias {
    /// A decimator for steps of `dt` (s), bandwidth `bandwidth` (Hz), outputs every
    /// `intervals` steps (each output interval used, in steps: the stage-1 decimation divides
    /// them all). Returns an error text when an interval is too long for the bandwidth.
    pub fn new(
        dt: f64,
        bandwidth: f64,
        intervals: &[usize],
        channels: usize,
    ) -> Result<Self, String> {
        let fs = 1.0 / dt;
        let stop = STOP_FACTOR * bandwidth;
        for &n in intervals {
            let fny = 0.5 / (n as f64 * dt);
            if fny < stop * (1.0 - 1e-9) {
                return Err(format!(
                    "an output interval of {n} steps ({:.4e} s) samples at {:.0} Hz, below the {:.0} Hz needed to keep a bandwidth of {bandwidth} Hz free of aliasing (the filter's stop band starts at {STOP_FACTOR} B); the interval must be at most {:.4e} s",
                    n as f64 * dt,
                    1.0 / (n as f64 * dt),
                    2.0 * stop,
                    1.0 / (2.0 * stop)
                ));
            }
        }
        let g = intervals.iter().fold(0, |a, &b| gcd(a, b)).max(1);
        let m_max = (fs / (10.0 * bandwidth)).floor().max(1.0) as usize;
        let m1 = (1..=g.min(m_max)).rev().find(|m| g % m == 0).unwrap_or(1);
        let beta = kaiser_beta();
        let f1 = fs / m1 as f64;
        let h1 = if m1 == 1 {
            vec![1.0]
        } else {
            let (pass, stop1) = (bandwidth, f1 - stop);
            let n = kaiser_length(stop1 - pass, fs, m1);
            lowpass_taps(n, 0.5 * (pass + stop1), fs, beta)
        };
        // Stage 2 at f1: its delay (L2 - 1) / 2 in stage-1 samples; no rounding constraint.
        let h2 = if stop >= 0.5 * f1 {
            vec![1.0]
        } else {
            let n = kaiser_length(stop - bandwidth, f1, 1);
            lowpass_taps(n, 0.5 * (bandwidth + stop), f1, beta)
        };
        let delay_steps = (h1.len() - 1) / 2 + m1 * ((h2.len() - 1) / 2);
        Ok(AntiAlias {
            channels,
            m1,
            ring1: vec![0.0; h1.len() * channels],
            ring2: vec![0.0; h2.len() * channels],
            h1,
            h2,
            pos1: 0,
            pos2: 0,
            steps: 0,
            delay_steps,
            bandwidth,
        })
    }

    /// Steps between stage-1 samples.
    pub fn stage1_interval(&self) -> usize {
        self.m1
    }

    /// Filter lengths (stage 1 in steps, stage 2 in stage-1 samples).
    pub fn lengths(&self) -> (usize, usize) {
        (self.h1.len(), self.h2.len())
    }

    /// Starts the filter on a signal that was constant at `row` before the first step (the
    /// value at step 0): both stages hold it, so their outputs are `row` exactly.
    pub fn prime(&mut self, row: &[f64]) {
        let c = self.channels;
        for k in 0..self.h1.len() {
            self.ring1[k * c..(k + 1) * c].copy_from_slice(row);
        }
        for k in 0..self.h2.len() {
            self.ring2[k * c..(k + 1) * c].copy_from_slice(row);
        }
        self.pos1 = 0;
        self.pos2 = 0;
        self.steps = 0;
    }

    /// Feeds the value at the next step; returns the step index n it belongs to and whether
    /// a stage-1 sample was completed at it (then [`AntiAlias::output`] gives the filtered value
    /// at step n − D).
    pub fn push(&mut self, row: &[f64]) -> (usize, bool) {
        let c = self.channels;
        let l1 = self.h1.len();
        self.steps += 1;
        self.pos1 = (self.pos1 + 1) % l1;
        self.ring1[self.pos1 * c..(self.pos1 + 1) * c].copy_from_slice(row);
        if !self.steps.is_multiple_of(self.m1) {
            return (self.steps, false);
        }
        // Stage 1: y1 = sum_k h1[k] x[n - k]; the newest row is x[n].
        let l2 = self.h2.len();
        self.pos2 = (self.pos2 + 1) % l2;
        let (ring1, ring2) = (&self.ring1, &mut self.ring2);
        let dst = &mut ring2[self.pos2 * c..(self.pos2 + 1) * c];
        dst.fill(0.0);
        for (k, &h) in self.h1.iter().enumerate() {
            let slot = (self.pos1 + l1 - k) % l1;
            let src = &ring1[slot * c..(slot + 1) * c];
            for (d, s) in dst.iter_mut().zip(src) {
                *d += h * s;
            }
        }
        (self.steps, true)
    }

    /// The filtered value (stage 2) at the newest stage-1 sample: the signal at step n − D.
    pub fn output(&self, out: &mut [f64]) {
        let c = self.channels;
        let l2 = self.h2.len();
        out.fill(0.0);
        for (k, &h) in self.h2.iter().enumerate() {
            let slot = (self.pos2 + l2 - k) % l2;
            let src = &self.ring2[slot * c..(slot + 1) * c];
            for (d, s) in out.iter_mut().zip(src) {
                *d += h * s;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Runs a signal through the decimator with outputs every `every` steps; returns
    /// (label step, value) pairs.
    fn run(
        aa: &mut AntiAlias,
        f: &dyn Fn(f64) -> f64,
        dt: f64,
        steps: usize,
        every: usize,
    ) -> Vec<(usize, f64)> {
        aa.prime(&[f(0.0)]);
        let mut out = vec![];
        let mut o = [0.0];
        for n in 1..=steps {
            let (k, done) = aa.push(&[f(n as f64 * dt)]);
            assert_eq!(k, n);
            if done && n >= aa.delay_steps && (n - aa.delay_steps).is_multiple_of(every) {
                aa.output(&mut o);
                out.push((n - aa.delay_steps, o[0]));
            }
        }
        out
    }

    #[test]
    fn passband_is_flat_and_delay_exact() {
        // A 741 Hz sine (the paper's passing frequency) and a 1.9 kHz one, B = 2 kHz, dt = 4 us,
        // outputs every 0.2 ms: each output equals the sine at its label time within 2e-3 of
        // its amplitude (the Kaiser design's passband ripple for 60 dB is ~1e-3).
        let dt = 4e-6;
        for f0 in [741.0, 1900.0] {
            let mut aa = AntiAlias::new(dt, 2000.0, &[50, 25], 1).unwrap();
            let s = |t: f64| (2.0 * PI * f0 * t).sin();
            let out = run(&mut aa, &s, dt, 60_000, 50);
            let mut worst: f64 = 0.0;
            for &(k, v) in out.iter().filter(|p| p.0 > aa.delay_steps) {
                worst = worst.max((v - s(k as f64 * dt)).abs());
            }
            assert!(worst < 2e-3, "{f0} Hz: worst {worst}");
        }
    }

    #[test]
    fn what_would_alias_is_removed() {
        // 4.259 kHz sampled every 0.2 ms (5 kHz) would appear at 741 Hz undecimated; filtered it
        // is down by the design's 60 dB (1e-3) — and 36 kHz (the highest rail mode) too.
        let dt = 4e-6;
        for f0 in [4259.0, 2600.0, 36_000.0] {
            let mut aa = AntiAlias::new(dt, 2000.0, &[50, 25], 1).unwrap();
            let s = |t: f64| (2.0 * PI * f0 * t).sin();
            let out = run(&mut aa, &s, dt, 60_000, 50);
            let worst = out
                .iter()
                .filter(|p| p.0 > aa.delay_steps)
                .fold(0.0f64, |m, p| m.max(p.1.abs()));
            assert!(worst < 1.2e-3, "{f0} Hz leaks {worst}");
        }
    }

    #[test]
    fn constant_and_ramp_are_exact() {
        // Unit DC gain and symmetry: a constant passes unchanged, a ramp is delayed exactly.
        let dt = 4e-6;
        let mut aa = AntiAlias::new(dt, 2000.0, &[50], 1).unwrap();
        let out = run(&mut aa, &|_| 3.25, dt, 20_000, 50);
        assert!(out.iter().all(|p| (p.1 - 3.25).abs() < 1e-12));
        let mut aa = AntiAlias::new(dt, 2000.0, &[50], 1).unwrap();
        let ramp = |t: f64| 100.0 + 22.2 * t;
        let out = run(&mut aa, &ramp, dt, 40_000, 50);
        for &(k, v) in out.iter().filter(|p| p.0 > aa.delay_steps) {
            assert!((v - ramp(k as f64 * dt)).abs() < 1e-10, "{k}: {v}");
        }
    }

    #[test]
    fn too_long_an_interval_is_refused() {
        let e = AntiAlias::new(4e-6, 2000.0, &[250], 1).unwrap_err();
        assert!(e.contains("at most 2.0000e-4 s"), "{e}");
    }
}
