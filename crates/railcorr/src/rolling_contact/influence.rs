//! Half-space influence coefficients for piecewise-constant tractions on rectangles, and fast
//! products with them.
//!
//! The displacement difference at the centre of element I due to a unit traction on element J
//! (Kalker 1990, §5.2; Johnson 1985, Eqs. 3.19 and 3.86 integrated over a rectangle, Love 1929)
//! depends only on the offset between the centres, so each influence matrix is a block-Toeplitz
//! matrix stored as a kernel of (2 ny - 1) x (2 nx - 1) values. With `1/G = (1/G1 + 1/G2)/2`,
//! `nu/G = (nu1/G1 + nu2/G2)/2` (Kalker's combined constants) and the primitives
//! `phi1 = x asinh(y/|x|)` (d2/dxdy = y^2/r^3), `phi2 = y asinh(x/|y|)` (x^2/r^3),
//! `phi12 = -r` (x y / r^3), `phi13 = y ln r + x atan(y/x)` (x / r^2) evaluated at the four
//! corners of the rectangle:
//! - `A33 = (1 - nu)/(pi G) [phi1 + phi2]`      (normal pressure -> normal displacement)
//! - `A11 = 1/(pi G) [phi2 + (1 - nu) phi1]`    (x traction -> x displacement)
//! - `A22 = 1/(pi G) [phi1 + (1 - nu) phi2]`
//! - `A12 = A21 = nu/(pi G) [phi12]`
//! - `A13 = -K/(pi G) [phi13]`, `A23 = -K/(pi G) [phi23]` (`phi23(x, y) = phi13(y, x)`,
//!   d2/dxdy = y / r^2): the tangential displacement difference due to pressure, from the
//!   radial surface displacement of a point load, `-(1-2nu_i)/(4 pi G_i) P x/r^2` per body
//!   (Johnson 1985 Eq. 3.19a), differenced between the bodies; `K = (G/4) [(1-2nu1)/G1 -
//!   (1-2nu2)/G2]` vanishes for quasi-identical materials (a steel wheel on a steel rail).
//!   By reciprocity the whole matrix is symmetric, so the normal displacement due to
//!   tangential traction is `A31 = A13^T`; the kernel being odd, `A31 = -A13` (Kalker 1990
//!   §1.5), likewise `A32 = -A23`.
//!
//! An extra offset `shift_x` along x gives the coefficients needed for the previous step's
//! displacements at the particles' previous positions (transient rolling, Kalker 1990 §5.3).

use super::{Grid, Material};
use num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use std::f64::consts::PI;
use std::sync::Arc;

fn phi1(x: f64, y: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else {
        x * (y / x.abs()).asinh()
    }
}

fn phi2(x: f64, y: f64) -> f64 {
    phi1(y, x)
}

fn phi12(x: f64, y: f64) -> f64 {
    -(x * x + y * y).sqrt()
}

fn phi13(x: f64, y: f64) -> f64 {
    let r = (x * x + y * y).sqrt();
    let a = if r == 0.0 { 0.0 } else { y * r.ln() };
    let b = if x == 0.0 { 0.0 } else { x * (y / x).atan() };
    a + b
}

fn phi23(x: f64, y: f64) -> f64 {
    phi13(y, x)
}

/// Corner difference of a primitive over the rectangle of size (dx, dy) centred at offset (x, y).
fn corners(f: fn(f64, f64) -> f64, x: f64, y: f64, dx: f64, dy: f64) -> f64 {
    let (x1, x2, y1, y2) = (x - 0.5 * dx, x + 0.5 * dx, y - 0.5 * dy, y + 0.5 * dy);
    f(x2, y2) - f(x1, y2) - f(x2, y1) + f(x1, y1)
}

/// Which influence matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Component {
    /// Normal displacement due to pressure (m/Pa).
    A33,
    /// x displacement due to x traction.
    A11,
    /// y displacement due to y traction.
    A22,
    /// x displacement due to y traction (= y due to x).
    A12,
    /// x displacement difference due to pressure (coupling, dissimilar materials).
    A13,
    /// y displacement difference due to pressure (coupling, dissimilar materials).
    A23,
}

/// A block-Toeplitz influence matrix on an (nx, ny) grid, stored as its kernel (m/Pa).
#[derive(Debug, Clone)]
pub struct Kernel {
    pub nx: usize,
    pub ny: usize,
    /// Row stride of the kernel, 2 nx - 1.
    pub kw: usize,
    /// Values at offsets (di, dj) = (target - source): index (dj + ny - 1) kw + (di + nx - 1).
    pub values: Vec<f64>,
}

impl Kernel {
    /// The coefficients of `comp` on the grid's nx x ny elements of size (dx, dy) m (its
    /// origin is not used), for the material's shear modulus G (Pa), Poisson ratio nu and
    /// coupling K (-), with an extra target offset `shift_x` m along x.
    pub fn new(comp: Component, grid: &Grid, material: &Material, shift_x: f64) -> Kernel {
        let (nx, ny, dx, dy) = (grid.nx, grid.ny, grid.dx, grid.dy);
        let (g, nu, k) = (material.shear_modulus, material.poisson, material.coupling);
        let kw = 2 * nx - 1;
        let kh = 2 * ny - 1;
        let mut values = vec![0.0; kw * kh];
        for dj in 0..kh {
            let y = (dj as f64 - (ny as f64 - 1.0)) * dy;
            for di in 0..kw {
                let x = (di as f64 - (nx as f64 - 1.0)) * dx + shift_x;
                let v = match comp {
                    Component::A33 => {
                        (1.0 - nu) / (PI * g)
                            * (corners(phi1, x, y, dx, dy) + corners(phi2, x, y, dx, dy))
                    }
                    Component::A11 => {
                        (corners(phi2, x, y, dx, dy) + (1.0 - nu) * corners(phi1, x, y, dx, dy))
                            / (PI * g)
                    }
                    Component::A22 => {
                        (corners(phi1, x, y, dx, dy) + (1.0 - nu) * corners(phi2, x, y, dx, dy))
                            / (PI * g)
                    }
                    Component::A12 => nu / (PI * g) * corners(phi12, x, y, dx, dy),
                    Component::A13 => -k / (PI * g) * corners(phi13, x, y, dx, dy),
                    Component::A23 => -k / (PI * g) * corners(phi23, x, y, dx, dy),
                };
                values[dj * kw + di] = v;
            }
        }
        Kernel { nx, ny, kw, values }
    }

    /// Kernel value for target (it, jt) and source (is, js).
    #[inline]
    pub fn at(&self, it: usize, jt: usize, is: usize, js: usize) -> f64 {
        self.values[(jt + self.ny - 1 - js) * self.kw + (it + self.nx - 1 - is)]
    }

    /// The kernel slice over target i = 0..nx for target row jt and source (is, js).
    #[inline]
    pub fn row(&self, jt: usize, is: usize, js: usize) -> &[f64] {
        let start = (jt + self.ny - 1 - js) * self.kw + (self.nx - 1 - is);
        &self.values[start..start + self.nx]
    }

    /// The same kernel on a window of `wx x wy` elements (`wx <= nx`, `wy <= ny`): its values
    /// at the offsets within +-(wx - 1, wy - 1), those of the products between sources and
    /// targets inside one such window (the matrix is block Toeplitz: every window alike).
    pub fn window(&self, wx: usize, wy: usize) -> Kernel {
        assert!(wx >= 1 && wy >= 1 && wx <= self.nx && wy <= self.ny);
        let kw = 2 * wx - 1;
        let kh = 2 * wy - 1;
        let mut values = vec![0.0; kw * kh];
        for dj in 0..kh {
            // offset dj - (wy - 1) is row dj + ny - wy of self, column di + nx - wx
            let start = (dj + self.ny - wy) * self.kw + self.nx - wx;
            values[dj * kw..(dj + 1) * kw].copy_from_slice(&self.values[start..start + kw]);
        }
        Kernel {
            nx: wx,
            ny: wy,
            kw,
            values,
        }
    }

    /// `out += a * self - b * other` element-wise (combined kernels, e.g. steady rolling).
    pub fn combined(&self, other: &Kernel, b: f64) -> Kernel {
        let mut k = self.clone();
        for (v, o) in k.values.iter_mut().zip(&other.values) {
            *v -= b * o;
        }
        k
    }
}

/// Products `u = A v` with one influence kernel: direct (sparse in the nonzero sources) for
/// small grids, by zero-padded 2-D FFT for large ones. Owns its buffers: no allocation per call.
pub struct Convolver {
    nx: usize,
    ny: usize,
    /// Padded sizes (2 nx, 2 ny).
    px: usize,
    py: usize,
    fft_x: Arc<dyn Fft<f64>>,
    ifft_x: Arc<dyn Fft<f64>>,
    fft_y: Arc<dyn Fft<f64>>,
    ifft_y: Arc<dyn Fft<f64>>,
    /// Kernel spectrum in transposed layout (px rows of py), scaled by 1/(px py).
    spectrum: Vec<Complex64>,
    buf: Vec<Complex64>,
    buf_t: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

impl Convolver {
    /// Prepares the FFT of `kernel` (done once per mesh and material), padded to 2 nx x 2 ny
    /// (the line Gauss–Seidel path).
    pub fn new(kernel: &Kernel) -> Convolver {
        Convolver::padded(kernel, 2 * kernel.nx, 2 * kernel.ny)
    }

    /// As [`Convolver::new`] padded to the smallest sizes >= 2 n - 1 whose prime factors are
    /// 2, 3, 5 and 7 (a prime 2 n - 1 or n, e.g. 82 = 2 x 41, makes the FFT several times
    /// slower).
    pub fn fast(kernel: &Kernel) -> Convolver {
        Convolver::padded(
            kernel,
            fast_size(2 * kernel.nx - 1),
            fast_size(2 * kernel.ny - 1),
        )
    }

    fn padded(kernel: &Kernel, px: usize, py: usize) -> Convolver {
        let (nx, ny) = (kernel.nx, kernel.ny);
        let mut planner = FftPlanner::new();
        let fft_x = planner.plan_fft_forward(px);
        let ifft_x = planner.plan_fft_inverse(px);
        let fft_y = planner.plan_fft_forward(py);
        let ifft_y = planner.plan_fft_inverse(py);
        let nscr = [&fft_x, &ifft_x, &fft_y, &ifft_y]
            .iter()
            .map(|f| f.get_inplace_scratch_len())
            .max()
            .unwrap_or(0);
        let mut c = Convolver {
            nx,
            ny,
            px,
            py,
            fft_x,
            ifft_x,
            fft_y,
            ifft_y,
            spectrum: vec![Complex64::new(0.0, 0.0); px * py],
            buf: vec![Complex64::new(0.0, 0.0); px * py],
            buf_t: vec![Complex64::new(0.0, 0.0); px * py],
            scratch: vec![Complex64::new(0.0, 0.0); nscr],
        };
        // Circulant embedding: offset d in [-(n-1), n-1] goes to index d mod p.
        for b in c.buf.iter_mut() {
            *b = Complex64::new(0.0, 0.0);
        }
        for dj in 0..(2 * ny - 1) {
            let oj = dj as isize - (ny as isize - 1);
            let rj = oj.rem_euclid(py as isize) as usize;
            for di in 0..(2 * nx - 1) {
                let oi = di as isize - (nx as isize - 1);
                let ri = oi.rem_euclid(px as isize) as usize;
                c.buf[rj * px + ri] = Complex64::new(kernel.values[dj * kernel.kw + di], 0.0);
            }
        }
        c.forward();
        let scale = 1.0 / (px * py) as f64;
        for (s, b) in c.spectrum.iter_mut().zip(&c.buf_t) {
            *s = b * scale;
        }
        c
    }

    /// Forward 2-D FFT of `buf` (py rows of px) into `buf_t` (px rows of py).
    fn forward(&mut self) {
        self.fft_x
            .process_with_scratch(&mut self.buf, &mut self.scratch);
        transpose(&self.buf, &mut self.buf_t, self.px, self.py);
        self.fft_y
            .process_with_scratch(&mut self.buf_t, &mut self.scratch);
    }

    /// As [`Convolver::forward`] for data in the first ny rows of `buf` only (the padding rows
    /// are zero and not read): the row transforms of the zero rows are skipped.
    fn forward_data(&mut self) {
        let (ny, px, py) = (self.ny, self.px, self.py);
        self.fft_x
            .process_with_scratch(&mut self.buf[..ny * px], &mut self.scratch);
        transpose_part(&self.buf, &mut self.buf_t, px, ny, py);
        for i in 0..px {
            self.buf_t[i * py + ny..(i + 1) * py]
                .iter_mut()
                .for_each(|b| *b = Complex64::new(0.0, 0.0));
        }
        self.fft_y
            .process_with_scratch(&mut self.buf_t, &mut self.scratch);
    }

    /// Inverse 2-D FFT of `buf_t` into the first ny rows of `buf` (the only ones read).
    fn inverse_data(&mut self) {
        let (ny, px, py) = (self.ny, self.px, self.py);
        self.ifft_y
            .process_with_scratch(&mut self.buf_t, &mut self.scratch);
        // rows j < ny of buf: buf[j px + i] = buf_t[i py + j]
        const B: usize = 16;
        for ib in (0..px).step_by(B) {
            for jb in (0..ny).step_by(B) {
                for i in ib..(ib + B).min(px) {
                    for j in jb..(jb + B).min(ny) {
                        self.buf[j * px + i] = self.buf_t[i * py + j];
                    }
                }
            }
        }
        self.ifft_x
            .process_with_scratch(&mut self.buf[..ny * px], &mut self.scratch);
    }

    /// Puts `re + i im` into the data rows of `buf`, zero-padded: element (i, j) of the
    /// convolver's (nx, ny) grid is `re[off + j stride + i]` (a window of a wider grid).
    fn load(&mut self, re: &[f64], im: Option<&[f64]>, stride: usize, off: usize) {
        let (nx, ny, px) = (self.nx, self.ny, self.px);
        for j in 0..ny {
            let row = &mut self.buf[j * px..(j + 1) * px];
            let o = off + j * stride;
            match im {
                Some(v) => {
                    for i in 0..nx {
                        row[i] = Complex64::new(re[o + i], v[o + i]);
                    }
                }
                None => {
                    for i in 0..nx {
                        row[i] = Complex64::new(re[o + i], 0.0);
                    }
                }
            }
            row[nx..]
                .iter_mut()
                .for_each(|b| *b = Complex64::new(0.0, 0.0));
        }
    }

    /// `out = A v` (both (ny, nx) row-major), by FFT.
    pub fn apply(&mut self, v: &[f64], out: &mut [f64]) {
        let nx = self.nx;
        self.apply_window(v, out, nx, 0);
    }

    /// As [`Convolver::apply`] on a window of a wider grid: element (i, j) of this
    /// convolver's grid is index `off + j stride + i` of `v` and `out` (only the window's
    /// elements are read and written).
    pub fn apply_window(&mut self, v: &[f64], out: &mut [f64], stride: usize, off: usize) {
        let (nx, ny, px) = (self.nx, self.ny, self.px);
        self.load(v, None, stride, off);
        self.forward_data();
        for (b, s) in self.buf_t.iter_mut().zip(&self.spectrum) {
            *b *= s;
        }
        self.inverse_data();
        for j in 0..ny {
            let o = off + j * stride;
            for i in 0..nx {
                out[o + i] = self.buf[j * px + i].re;
            }
        }
    }

    /// Points of the padded grid (the FFT's size).
    pub fn points(&self) -> usize {
        self.px * self.py
    }
}

/// The window of a windowed FFT product ([`WindowedPair`], [`WindowedConv`]): the bounding
/// box of a set of elements, widened to the largest box with the same 7-smooth FFT sizes
/// (`>= 2 w - 1`, the linear convolution on the box), so that few sizes occur.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Window {
    /// Size (wx, wy) and first (column, row).
    w: (usize, usize),
    at: (usize, usize),
}

impl Window {
    fn bounding(c: &RowSpans, nx: usize, ny: usize) -> Window {
        let (mut i0, mut i1, mut j0, mut j1) = (nx, 0, ny, 0);
        for j in 0..ny {
            if c.lo[j] <= c.hi[j] {
                i0 = i0.min(c.lo[j]);
                i1 = i1.max(c.hi[j]);
                j0 = j0.min(j);
                j1 = j1.max(j);
            }
        }
        if i0 > i1 {
            (i0, i1, j0, j1) = (0, 0, 0, 0);
        }
        let widen = |w: usize, n: usize| fast_size(2 * w - 1).div_ceil(2).min(n);
        let (wx, wy) = (widen(i1 - i0 + 1, nx), widen(j1 - j0 + 1, ny));
        Window {
            w: (wx, wy),
            at: (i0.min(nx - wx), j0.min(ny - wy)),
        }
    }
}

/// Products `u = A v` of one kernel between sources and targets inside the bounding box of a
/// set of elements, by the FFT of the box only (see [`WindowedPair`]; the normal problem's
/// products on the CG path).
pub struct WindowedConv {
    k: Kernel,
    cache: Vec<((usize, usize), Convolver)>,
    win: Window,
}

impl WindowedConv {
    pub fn new(k: Kernel) -> Self {
        let w = (k.nx, k.ny);
        WindowedConv {
            k,
            cache: Vec::new(),
            win: Window { w, at: (0, 0) },
        }
    }

    /// Sets the window to the bounding box of the spans `c`; returns the points of its FFT.
    pub fn set_window(&mut self, c: &RowSpans) -> usize {
        self.win = Window::bounding(c, self.k.nx, self.k.ny);
        let w = self.win.w;
        if let Some((_, conv)) = self.cache.iter().find(|(s, _)| *s == w) {
            return conv.points();
        }
        let conv = Convolver::fast(&self.k.window(w.0, w.1));
        let np = conv.points();
        self.cache.push((w, conv));
        np
    }

    /// `out = A v` on the window (v taken as zero outside it; out outside it not written).
    pub fn apply(&mut self, v: &[f64], out: &mut [f64]) {
        let nx = self.k.nx;
        let Window { w, at } = self.win;
        let conv = &mut self
            .cache
            .iter_mut()
            .find(|(s, _)| *s == w)
            .expect("set_window builds it")
            .1;
        conv.apply_window(v, out, nx, at.1 * nx + at.0);
    }
}

/// The tangential products `(ux, uy) = (A11 px + A12 py, A12 px + A22 py)` by one complex 2-D
/// FFT pair: the tractions are packed as `z = px + i py`; the kernels being real, the spectra of
/// px and py follow from that of z as `Px(k) = (Z(k) + conj Z(-k))/2`,
/// `Py(k) = (Z(k) - conj Z(-k))/(2i)`, and `ux + i uy` is the inverse transform of
/// `(S11 Px + S12 Py) + i (S12 Px + S22 Py)`. Cost: two FFTs of the doubled grid instead of
/// eight for four separate products. Spectra computed once; no allocation per call.
pub struct PairConvolver {
    c: Convolver,
    s11: Vec<Complex64>,
    s12: Vec<Complex64>,
    s22: Vec<Complex64>,
    /// Index of -k for each k in the transposed layout (px rows of py).
    neg: Vec<usize>,
    /// The spectra's real parts when the three are real: kernels symmetric about the origin
    /// (A11, A22 even in x and in y, A12 odd in both; not the shifted kernels of the transient
    /// step), whose spectra are real and even, S(-k) = S(k). The product then needs a quarter
    /// of the multiplications.
    real: Option<[Vec<f64>; 3]>,
}

impl PairConvolver {
    pub fn new(k11: &Kernel, k12: &Kernel, k22: &Kernel) -> PairConvolver {
        let c11 = Convolver::fast(k11);
        let s12 = Convolver::fast(k12).spectrum;
        let s22 = Convolver::fast(k22).spectrum;
        let (px, py) = (c11.px, c11.py);
        let mut neg = vec![0; px * py];
        for i in 0..px {
            for j in 0..py {
                neg[i * py + j] = ((px - i) % px) * py + (py - j) % py;
            }
        }
        let s11 = c11.spectrum.clone();
        // real to rounding (the FFT of an even real sequence): then use the real parts
        let real = {
            let (mut re, mut im) = (0.0_f64, 0.0_f64);
            for v in s11.iter().chain(&s12).chain(&s22) {
                re = re.max(v.re.abs());
                im = im.max(v.im.abs());
            }
            let part = |s: &[Complex64]| s.iter().map(|v| v.re).collect::<Vec<f64>>();
            (im <= 1e-12 * re).then(|| [part(&s11), part(&s12), part(&s22)])
        };
        PairConvolver {
            s11,
            s12,
            s22,
            neg,
            real,
            c: c11,
        }
    }

    /// `(ux, uy) = A (px, py)` (all (ny, nx) row-major).
    pub fn apply(&mut self, vx: &[f64], vy: &[f64], ux: &mut [f64], uy: &mut [f64]) {
        let nx = self.c.nx;
        self.apply_window(vx, vy, ux, uy, nx, 0);
    }

    /// As [`PairConvolver::apply`] on a window of a wider grid: element (i, j) of this
    /// convolver's grid is index `off + j stride + i` of the four arrays (only the window's
    /// elements are read and written).
    pub fn apply_window(
        &mut self,
        vx: &[f64],
        vy: &[f64],
        ux: &mut [f64],
        uy: &mut [f64],
        stride: usize,
        off: usize,
    ) {
        let c = &mut self.c;
        let (nx, ny, px) = (c.nx, c.ny, c.px);
        c.load(vx, Some(vy), stride, off);
        c.forward_data();
        // per pair (k, -k): Px(k) = (Z(k) + conj Z(-k))/2, Py(k) = (Z(k) - conj Z(-k))/(2i),
        // and at -k their conjugates (px, py real); both outputs from the two inputs, in place
        match &self.real {
            Some([r11, r12, r22]) => multiply_real([r11, r12, r22], &self.neg, &mut c.buf_t),
            None => multiply_complex([&self.s11, &self.s12, &self.s22], &self.neg, &mut c.buf_t),
        }
        c.inverse_data();
        for j in 0..ny {
            let o = off + j * stride;
            for i in 0..nx {
                let w = c.buf[j * px + i];
                ux[o + i] = w.re;
                uy[o + i] = w.im;
            }
        }
    }

    /// Points of the padded grid (the FFT's size).
    pub fn points(&self) -> usize {
        self.c.px * self.c.py
    }
}

/// The spectral 2 x 2 product with real, even spectra (kernels symmetric about the origin):
/// per pair (k, -k), from `Z = F(vx + i vy)` to `F(ux + i uy)`, in place; the outputs at -k are
/// the conjugates of those at k.
fn multiply_real(r: [&[f64]; 3], neg: &[usize], buf_t: &mut [Complex64]) {
    let [r11, r12, r22] = r;
    let half = Complex64::new(0.5, 0.0);
    let mhalf_i = Complex64::new(0.0, -0.5);
    let iu = Complex64::new(0.0, 1.0);
    for k in 0..buf_t.len() {
        let nk = neg[k];
        if nk < k {
            continue;
        }
        let (zk, zn) = (buf_t[k], buf_t[nk]);
        let fx = (zk + zn.conj()) * half;
        let fy = (zk - zn.conj()) * mhalf_i;
        let u = fx * r11[k] + fy * r12[k];
        let v = fx * r12[k] + fy * r22[k];
        buf_t[k] = u + iu * v;
        if nk != k {
            buf_t[nk] = u.conj() + iu * v.conj();
        }
    }
}

/// The spectral 2 x 2 product with complex spectra (kernels not symmetric about the
/// origin): per pair (k, -k), from `Z = F(vx + i vy)` to `F(ux + i uy)`, in place.
fn multiply_complex(s: [&[Complex64]; 3], neg: &[usize], buf_t: &mut [Complex64]) {
    let [s11, s12, s22] = s;
    let half = Complex64::new(0.5, 0.0);
    let mhalf_i = Complex64::new(0.0, -0.5);
    let iu = Complex64::new(0.0, 1.0);
    for k in 0..buf_t.len() {
        let nk = neg[k];
        if nk < k {
            continue;
        }
        let (zk, zn) = (buf_t[k], buf_t[nk]);
        let fx = (zk + zn.conj()) * half;
        let fy = (zk - zn.conj()) * mhalf_i;
        let u = s11[k] * fx + s12[k] * fy;
        let v = s12[k] * fx + s22[k] * fy;
        buf_t[k] = u + iu * v;
        if nk != k {
            let (gx, gy) = (fx.conj(), fy.conj());
            let u = s11[nk] * gx + s12[nk] * gy;
            let v = s12[nk] * gx + s22[nk] * gy;
            buf_t[nk] = u + iu * v;
        }
    }
}

/// Tangential pair products between sources and targets inside the bounding box of a set of
/// elements (the contact area), by one complex FFT pair of the box padded to the next 7-smooth
/// sizes >= 2 w - 1 instead of the whole grid's: the same linear convolution (exact for
/// sources and targets in the box, the block-Toeplitz matrix being the same on every window),
/// on about half the points when the contact covers a third of the potential area.
/// The box is widened to the largest one with the same FFT sizes, so that few sizes occur; the
/// convolvers (spectra of the three kernels' windows) are built once per size and kept.
pub struct WindowedPair {
    k: [Kernel; 3],
    /// One convolver per window size (wx, wy).
    cache: Vec<((usize, usize), PairConvolver)>,
    win: Window,
}

impl WindowedPair {
    pub fn new(k: [Kernel; 3]) -> Self {
        let w = (k[0].nx, k[0].ny);
        WindowedPair {
            k,
            cache: Vec::new(),
            win: Window { w, at: (0, 0) },
        }
    }

    /// Sets the window to the bounding box of the spans `c` (widened, see the type); returns
    /// the number of points of its FFT.
    pub fn set_window(&mut self, c: &RowSpans) -> usize {
        self.win = Window::bounding(c, self.k[0].nx, self.k[0].ny);
        let (wx, wy) = self.win.w;
        if !self.cache.iter().any(|(s, _)| *s == (wx, wy)) {
            let k = &self.k;
            let conv = PairConvolver::new(
                &k[0].window(wx, wy),
                &k[1].window(wx, wy),
                &k[2].window(wx, wy),
            );
            self.cache.push(((wx, wy), conv));
        }
        self.convolver_points()
    }

    fn convolver_points(&self) -> usize {
        self.cache
            .iter()
            .find(|(s, _)| *s == self.win.w)
            .map_or(0, |(_, c)| c.points())
    }

    /// `(ux, uy) = A (vx, vy)` on the window (v taken as zero outside it; u outside it is
    /// not written).
    pub fn apply(&mut self, vx: &[f64], vy: &[f64], ux: &mut [f64], uy: &mut [f64]) {
        let nx = self.k[0].nx;
        let Window { w, at } = self.win;
        let off = at.1 * nx + at.0;
        let conv = &mut self
            .cache
            .iter_mut()
            .find(|(s, _)| *s == w)
            .expect("set_window builds it")
            .1;
        conv.apply_window(vx, vy, ux, uy, nx, off);
    }
}

/// The smallest m' >= m with no prime factor above 7.
fn fast_size(m: usize) -> usize {
    (m.max(1)..)
        .find(|&v| {
            let mut r = v;
            for f in [2, 3, 5, 7] {
                while r % f == 0 {
                    r /= f;
                }
            }
            r == 1
        })
        .expect("there is always a larger 7-smooth number")
}

/// `dst[i stride + j] = src[j cols + i]` for the first `rows` rows of `src` (rows of `cols`).
fn transpose_part(
    src: &[Complex64],
    dst: &mut [Complex64],
    cols: usize,
    rows: usize,
    stride: usize,
) {
    const B: usize = 16;
    for jb in (0..rows).step_by(B) {
        for ib in (0..cols).step_by(B) {
            for j in jb..(jb + B).min(rows) {
                for i in ib..(ib + B).min(cols) {
                    dst[i * stride + j] = src[j * cols + i];
                }
            }
        }
    }
}

/// `dst` (cols rows of `rows`) = transpose of `src` (rows rows of cols).
fn transpose(src: &[Complex64], dst: &mut [Complex64], cols: usize, rows: usize) {
    // src is `rows` rows of length `cols`.
    const B: usize = 16;
    for jb in (0..rows).step_by(B) {
        for ib in (0..cols).step_by(B) {
            for j in jb..(jb + B).min(rows) {
                for i in ib..(ib + B).min(cols) {
                    dst[i * rows + j] = src[j * cols + i];
                }
            }
        }
    }
}

/// `out = A v` directly, skipping zero sources: cost (nonzero sources) x nx x ny.
pub fn apply_direct(kernel: &Kernel, v: &[f64], out: &mut [f64]) {
    let (nx, ny) = (kernel.nx, kernel.ny);
    out.iter_mut().for_each(|o| *o = 0.0);
    for js in 0..ny {
        for is in 0..nx {
            let s = v[js * nx + is];
            if s == 0.0 {
                continue;
            }
            for jt in 0..ny {
                let k = kernel.row(jt, is, js);
                let o = &mut out[jt * nx..(jt + 1) * nx];
                for (oi, ki) in o.iter_mut().zip(k) {
                    *oi += s * ki;
                }
            }
        }
    }
}

/// `out += A v` directly, skipping zero sources.
pub fn add_direct(kernel: &Kernel, v: &[f64], out: &mut [f64]) {
    let (nx, ny) = (kernel.nx, kernel.ny);
    for js in 0..ny {
        for is in 0..nx {
            let s = v[js * nx + is];
            if s == 0.0 {
                continue;
            }
            for jt in 0..ny {
                let k = kernel.row(jt, is, js);
                let o = &mut out[jt * nx..(jt + 1) * nx];
                for (oi, ki) in o.iter_mut().zip(k) {
                    *oi += s * ki;
                }
            }
        }
    }
}

/// Row spans (inclusive bounds per grid row; a row with `lo > hi` is empty) of a set of
/// elements: the hull, row by row, of the sources or targets of a restricted product.
#[derive(Debug, Clone)]
pub struct RowSpans {
    pub lo: Vec<usize>,
    pub hi: Vec<usize>,
}

impl RowSpans {
    /// All rows empty.
    pub fn new(ny: usize) -> Self {
        RowSpans {
            lo: vec![1; ny],
            hi: vec![0; ny],
        }
    }
    /// The row hulls of `{k : member(k)}` on a grid `nx` wide.
    pub fn set(&mut self, nx: usize, member: impl Fn(usize) -> bool) {
        for j in 0..self.lo.len() {
            let lo = (0..nx).find(|&i| member(j * nx + i));
            let hi = (0..nx).rev().find(|&i| member(j * nx + i));
            match (lo, hi) {
                (Some(a), Some(b)) => {
                    self.lo[j] = a;
                    self.hi[j] = b;
                }
                _ => {
                    self.lo[j] = 1;
                    self.hi[j] = 0;
                }
            }
        }
    }
    /// Number of elements covered by the spans.
    pub fn covered(&self) -> usize {
        self.lo
            .iter()
            .zip(&self.hi)
            .map(|(a, b)| if a <= b { b - a + 1 } else { 0 })
            .sum()
    }
    /// Widens row `j` to contain element `i`.
    pub fn include(&mut self, j: usize, i: usize) {
        if self.lo[j] > self.hi[j] {
            self.lo[j] = i;
            self.hi[j] = i;
        } else {
            self.lo[j] = self.lo[j].min(i);
            self.hi[j] = self.hi[j].max(i);
        }
    }
}

/// `out = A v` on the target spans only (elsewhere `out` is left as it is), from the sources
/// in the source spans (v is taken as zero outside them). Cost: (sources) x (targets), the
/// innermost loop running along a kernel row (contiguous, vectorised). For the small grids of
/// the wear loop's patches, where the contact covers a third of the potential area, this is
/// cheaper than the whole-grid FFT product.
pub fn apply_spans(kernel: &Kernel, v: &[f64], out: &mut [f64], src: &RowSpans, tgt: &RowSpans) {
    let (nx, ny) = (kernel.nx, kernel.ny);
    for jt in 0..ny {
        let (a, b) = (tgt.lo[jt], tgt.hi[jt]);
        if a <= b {
            out[jt * nx + a..=jt * nx + b]
                .iter_mut()
                .for_each(|o| *o = 0.0);
        }
    }
    for js in 0..ny {
        let (sa, sb) = (src.lo[js], src.hi[js]);
        if sa > sb {
            continue;
        }
        for is in sa..=sb {
            let s = v[js * nx + is];
            if s == 0.0 {
                continue;
            }
            for jt in 0..ny {
                let (a, b) = (tgt.lo[jt], tgt.hi[jt]);
                if a > b {
                    continue;
                }
                let k = &kernel.row(jt, is, js)[a..=b];
                let o = &mut out[jt * nx + a..=jt * nx + b];
                for (oi, ki) in o.iter_mut().zip(k) {
                    *oi += s * ki;
                }
            }
        }
    }
}

/// The 2 x 2 tangential product `(ux, uy) = (A11 vx + A12 vy, A12 vx + A22 vy)` restricted
/// like [`apply_spans`]; `k = [A11, A12, A22]`, `v = [vx, vy]`, `u = [ux, uy]`.
pub fn apply_pair_spans(
    k: [&Kernel; 3],
    v: [&[f64]; 2],
    u: [&mut [f64]; 2],
    src: &RowSpans,
    tgt: &RowSpans,
) {
    let ([k11, k12, k22], [vx, vy], [ux, uy]) = (k, v, u);
    let (nx, ny) = (k11.nx, k11.ny);
    for jt in 0..ny {
        let (a, b) = (tgt.lo[jt], tgt.hi[jt]);
        if a <= b {
            ux[jt * nx + a..=jt * nx + b]
                .iter_mut()
                .for_each(|o| *o = 0.0);
            uy[jt * nx + a..=jt * nx + b]
                .iter_mut()
                .for_each(|o| *o = 0.0);
        }
    }
    for js in 0..ny {
        let (sa, sb) = (src.lo[js], src.hi[js]);
        if sa > sb {
            continue;
        }
        for is in sa..=sb {
            let (sx, sy) = (vx[js * nx + is], vy[js * nx + is]);
            if sx == 0.0 && sy == 0.0 {
                continue;
            }
            for jt in 0..ny {
                let (a, b) = (tgt.lo[jt], tgt.hi[jt]);
                if a > b {
                    continue;
                }
                let r11 = &k11.row(jt, is, js)[a..=b];
                let r12 = &k12.row(jt, is, js)[a..=b];
                let r22 = &k22.row(jt, is, js)[a..=b];
                let ox = &mut ux[jt * nx + a..=jt * nx + b];
                for ((o, c11), c12) in ox.iter_mut().zip(r11).zip(r12) {
                    *o += c11 * sx + c12 * sy;
                }
                let oy = &mut uy[jt * nx + a..=jt * nx + b];
                for ((o, c12), c22) in oy.iter_mut().zip(r12).zip(r22) {
                    *o += c12 * sx + c22 * sy;
                }
            }
        }
    }
}

/// A 2 x 2 tangential product `(A11 vx + A12 vy, A12 vx + A22 vy)` from given sources to given
/// targets by the cheaper of the restricted direct product ([`apply_pair_spans`]) and the FFT
/// pair on the bounding box of the sources and targets ([`WindowedPair`]; the whole grid when
/// the targets are all of it). The transient step's product of the previous tractions by the
/// shifted kernels, to the present contact area (instead of a whole-grid FFT per step).
pub struct PairOperator {
    k: [Kernel; 3],
    fft: WindowedPair,
    /// Cost of an FFT product per point and log2(points), in multiply-adds of the direct
    /// product (`Settings::fft_cost`).
    fft_cost_per_point_log: f64,
    /// The union of sources and targets (work array).
    both: RowSpans,
}

impl PairOperator {
    pub fn new(k: [Kernel; 3], fft_cost_per_point_log: f64) -> Self {
        PairOperator {
            both: RowSpans::new(k[0].ny),
            fft: WindowedPair::new(k.clone()),
            k,
            fft_cost_per_point_log,
        }
    }
    /// `u = A v` on the targets `tgt` from the sources in `src` (v zero outside them); u is
    /// written on the targets and may be written elsewhere.
    pub fn apply(
        &mut self,
        vx: &[f64],
        vy: &[f64],
        ux: &mut [f64],
        uy: &mut [f64],
        src: &RowSpans,
        tgt: &RowSpans,
    ) {
        let direct = 1.5 * src.covered() as f64 * tgt.covered() as f64;
        self.both.lo.copy_from_slice(&src.lo);
        self.both.hi.copy_from_slice(&src.hi);
        for j in 0..tgt.lo.len() {
            if tgt.lo[j] <= tgt.hi[j] {
                self.both.include(j, tgt.lo[j]);
                self.both.include(j, tgt.hi[j]);
            }
        }
        let np = self.fft.set_window(&self.both) as f64;
        if direct <= self.fft_cost_per_point_log * np * np.max(2.0).log2() {
            let k = &self.k;
            apply_pair_spans([&k[0], &k[1], &k[2]], [vx, vy], [ux, uy], src, tgt);
        } else {
            self.fft.apply(vx, vy, ux, uy);
        }
    }
}

/// Vollebregt's FFT-based approximate inverse (J. Comput. Phys. 257, 2014, §4; CONTACT's
/// `fft_makePrec`, src/m_aijpj.f90): the circulant embedding (period 2 nx x 2 ny) of the
/// block-Toeplitz matrix is inverted exactly in Fourier space, and its coefficients over the
/// offsets of the potential contact area are used as a Toeplitz preconditioner `M ~ A^-1`
/// (Pa/m), applied to the residual restricted to the contact area. The n x n Toeplitz section
/// of a 2n-periodic circulant is a principal submatrix of it, so M and every restriction of it
/// to a contact area are symmetric positive definite when the circulant is: the embedding
/// therefore uses the kernel's own values at the offsets +-n (the kernels passed are those of
/// the grid one element larger each way, `(nx + 1, ny + 1)`), and a non-positive symbol (none
/// is expected for these kernels) is clamped to a small positive one. `kernels` holds one
/// kernel (the normal problem) or three (A11, A12, A22: the tangential problem, whose
/// symmetric 2 x 2 symbol is inverted per frequency); returns the kernels of M on the
/// `(nx, ny)` grid in the same order.
pub fn approximate_inverse(kernels: &[&Kernel]) -> Vec<Kernel> {
    let (nx, ny) = (kernels[0].nx - 1, kernels[0].ny - 1);
    let (px, py) = (2 * nx, 2 * ny);
    let np = px * py;
    let mut planner = FftPlanner::new();
    let fx = planner.plan_fft_forward(px);
    let fy = planner.plan_fft_forward(py);
    let ix = planner.plan_fft_inverse(px);
    let iy = planner.plan_fft_inverse(py);
    // 2-D transform of a (py rows of px) array in place
    let fft2 = |buf: &mut Vec<Complex64>, rows: &Arc<dyn Fft<f64>>, cols: &Arc<dyn Fft<f64>>| {
        rows.process(buf);
        let mut t = vec![Complex64::new(0.0, 0.0); np];
        transpose(buf, &mut t, px, py);
        cols.process(&mut t);
        transpose(&t, buf, py, px);
    };
    let spectra: Vec<Vec<Complex64>> = kernels
        .iter()
        .map(|k| {
            let mut buf = vec![Complex64::new(0.0, 0.0); np];
            for oj in -(ny as isize)..(ny as isize) {
                let rj = oj.rem_euclid(py as isize) as usize;
                let dj = (oj + k.ny as isize - 1) as usize;
                for oi in -(nx as isize)..(nx as isize) {
                    let ri = oi.rem_euclid(px as isize) as usize;
                    let di = (oi + k.nx as isize - 1) as usize;
                    buf[rj * px + ri] = Complex64::new(k.values[dj * k.kw + di], 0.0);
                }
            }
            fft2(&mut buf, &fx, &fy);
            buf
        })
        .collect();
    let smax = spectra[0]
        .iter()
        .chain(spectra.last().expect("one kernel at least"))
        .fold(0.0_f64, |m, z| m.max(z.re));
    let floor = 1e-12 * smax;
    let mut inv: Vec<Vec<Complex64>> = vec![vec![Complex64::new(0.0, 0.0); np]; kernels.len()];
    for k in 0..np {
        // the kernels are even: real symbols (imaginary parts are round-off)
        if kernels.len() == 1 {
            inv[0][k] = Complex64::new(1.0 / spectra[0][k].re.max(floor), 0.0);
        } else {
            let (a, b, d) = (spectra[0][k].re, spectra[1][k].re, spectra[2][k].re);
            let det = a * d - b * b;
            if a > floor && d > floor && det > floor * floor {
                inv[0][k] = Complex64::new(d / det, 0.0);
                inv[1][k] = Complex64::new(-b / det, 0.0);
                inv[2][k] = Complex64::new(a / det, 0.0);
            } else {
                inv[0][k] = Complex64::new(1.0 / a.max(floor), 0.0);
                inv[2][k] = Complex64::new(1.0 / d.max(floor), 0.0);
            }
        }
    }
    let (kw, kh) = (2 * nx - 1, 2 * ny - 1);
    inv.into_iter()
        .map(|mut spec| {
            fft2(&mut spec, &ix, &iy);
            let mut values = vec![0.0; kw * kh];
            for dj in 0..kh {
                let oj = dj as isize - (ny as isize - 1);
                let rj = oj.rem_euclid(py as isize) as usize;
                for di in 0..kw {
                    let oi = di as isize - (nx as isize - 1);
                    let ri = oi.rem_euclid(px as isize) as usize;
                    values[dj * kw + di] = spec[rj * px + ri].re / np as f64;
                }
            }
            Kernel { nx, ny, kw, values }
        })
        .collect()
}

/// A product operator that picks the direct or the FFT product by the number of nonzeros.
pub struct InfluenceOperator {
    pub kernel: Kernel,
    fft: Option<Convolver>,
}

impl InfluenceOperator {
    /// Grids of at least `fft_threshold` elements get an FFT product.
    pub fn new(kernel: Kernel, fft_threshold: usize) -> InfluenceOperator {
        let fft = if kernel.nx * kernel.ny >= fft_threshold {
            Some(Convolver::new(&kernel))
        } else {
            None
        };
        InfluenceOperator { kernel, fft }
    }

    /// `out = A v`; `nonzeros` is the number of nonzero entries of v (a hint).
    pub fn apply(&mut self, v: &[f64], out: &mut [f64], nonzeros: usize) {
        let n = self.kernel.nx * self.kernel.ny;
        match &mut self.fft {
            // The direct product costs nonzeros * n; the FFT about 40 n log2(4 n) flops.
            Some(c) if (nonzeros as f64) > 40.0 * ((4 * n) as f64).log2() / 2.0 => c.apply(v, out),
            _ => apply_direct(&self.kernel, v, out),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_centre_coefficient_is_closed_form() {
        // Centre of a uniformly loaded square of side c on a half-space (Johnson 1985 §3.2,
        // Love 1929): u = 4 ln(1 + sqrt 2) c p (1 - nu^2)/(pi E) per body. With our combined
        // constants, A33(0) = (1-nu)/(pi G) * 4 c ln(1 + sqrt 2).
        let (g, nu, c) = (8e10, 0.28, 1e-3);
        let k = Kernel::new(
            Component::A33,
            &Grid::centred(3, 3, c, c),
            &Material {
                shear_modulus: g,
                poisson: nu,
                coupling: 0.0,
            },
            0.0,
        );
        let expect = (1.0 - nu) / (PI * g) * 4.0 * c * (1.0 + 2f64.sqrt()).ln();
        assert!((k.at(1, 1, 1, 1) / expect - 1.0).abs() < 1e-13);
        // Far field: like a point force (1-nu)/(pi G r) times the area.
        let k = Kernel::new(
            Component::A33,
            &Grid::centred(40, 1, c, c),
            &Material {
                shear_modulus: g,
                poisson: nu,
                coupling: 0.0,
            },
            0.0,
        );
        let r = 39.0 * c;
        let far = (1.0 - nu) / (PI * g * r) * c * c;
        assert!((k.at(39, 0, 0, 0) / far - 1.0).abs() < 1e-3);
    }

    #[test]
    fn tangential_far_field_and_symmetry() {
        // Point tangential force (Johnson 1985 Eq. 3.86a), two bodies: u_x = Q/(pi G)
        // [(1-nu)/r + nu x^2/r^3], u_y = Q/(pi G) nu x y / r^3.
        let (g, nu, c) = (8e10, 0.3, 1e-3);
        let n = 30;
        let k11 = Kernel::new(
            Component::A11,
            &Grid::centred(n, n, c, c),
            &Material {
                shear_modulus: g,
                poisson: nu,
                coupling: 0.0,
            },
            0.0,
        );
        let k12 = Kernel::new(
            Component::A12,
            &Grid::centred(n, n, c, c),
            &Material {
                shear_modulus: g,
                poisson: nu,
                coupling: 0.0,
            },
            0.0,
        );
        let (x, y) = (20.0 * c, 13.0 * c);
        let r = (x * x + y * y).sqrt();
        let ux = c * c / (PI * g) * ((1.0 - nu) / r + nu * x * x / r.powi(3));
        let uy = c * c / (PI * g) * nu * x * y / r.powi(3);
        assert!((k11.at(20, 13, 0, 0) / ux - 1.0).abs() < 2e-3);
        assert!((k12.at(20, 13, 0, 0) / uy - 1.0).abs() < 2e-3);
        // reciprocity and evenness
        assert!((k11.at(3, 4, 7, 9) / k11.at(7, 9, 3, 4) - 1.0).abs() < 1e-12);
        assert!((k12.at(1, 1, 0, 0) + k12.at(1, 0, 0, 1)).abs() < 1e-30);
    }

    #[test]
    fn coupling_far_field_is_the_point_load_solution() {
        // Johnson 1985 Eq. 3.19a: a point load P gives the surface a radial displacement
        // -(1-2nu_i)/(4 pi G_i) P x/r^2 in body i; the difference of the two bodies is
        // -(K/(pi G)) P x/r^2 with Kalker's K and combined G.
        let (g1, nu1, g2, nu2) = (8e10, 0.28, 2.6e10, 0.33);
        let g = 2.0 / (1.0 / g1 + 1.0 / g2);
        let k = 0.25 * g * ((1.0 - 2.0 * nu1) / g1 - (1.0 - 2.0 * nu2) / g2);
        let c = 1e-3;
        let n = 30;
        let k13 = Kernel::new(
            Component::A13,
            &Grid::centred(n, n, c, c),
            &Material {
                shear_modulus: g,
                poisson: 0.3,
                coupling: k,
            },
            0.0,
        );
        let k23 = Kernel::new(
            Component::A23,
            &Grid::centred(n, n, c, c),
            &Material {
                shear_modulus: g,
                poisson: 0.3,
                coupling: k,
            },
            0.0,
        );
        let (x, y) = (20.0 * c, 13.0 * c);
        let r2 = x * x + y * y;
        let per_body = |gi: f64, nui: f64| -(1.0 - 2.0 * nui) / (4.0 * PI * gi) * c * c / r2;
        let diff = per_body(g1, nu1) - per_body(g2, nu2);
        assert!((k13.at(20, 13, 0, 0) / (diff * x) - 1.0).abs() < 2e-3);
        assert!((k23.at(20, 13, 0, 0) / (diff * y) - 1.0).abs() < 2e-3);
        // odd kernels: A13(-x) = -A13(x), zero on the own element
        assert!((k13.at(0, 13, 20, 0) + k13.at(20, 13, 0, 0)).abs() < 1e-12 * diff.abs() * x);
        assert!(k13.at(4, 4, 4, 4).abs() < 1e-25);
    }

    #[test]
    fn pair_product_equals_direct_products() {
        // shifted kernels (the transient step's, complex spectra) and unshifted ones (real,
        // even spectra: the real product path)
        for (shift, real) in [(0.4e-3, false), (0.0, true)] {
            let (nx, ny) = (13, 9);
            let mk = |c| {
                Kernel::new(
                    c,
                    &Grid::centred(nx, ny, 1e-3, 0.7e-3),
                    &Material {
                        shear_modulus: 8e10,
                        poisson: 0.3,
                        coupling: 0.0,
                    },
                    shift,
                )
            };
            let (k11, k12, k22) = (mk(Component::A11), mk(Component::A12), mk(Component::A22));
            let vx: Vec<f64> = (0..nx * ny).map(|i| ((i * 37 % 11) as f64) - 5.0).collect();
            let vy: Vec<f64> = (0..nx * ny).map(|i| ((i * 17 % 7) as f64) - 2.0).collect();
            let n = nx * ny;
            let (mut a, mut b, mut t) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            apply_direct(&k11, &vx, &mut a);
            apply_direct(&k12, &vy, &mut t);
            a.iter_mut().zip(&t).for_each(|(x, y)| *x += y);
            apply_direct(&k12, &vx, &mut b);
            apply_direct(&k22, &vy, &mut t);
            b.iter_mut().zip(&t).for_each(|(x, y)| *x += y);
            let (mut ux, mut uy) = (vec![0.0; n], vec![0.0; n]);
            let mut conv = PairConvolver::new(&k11, &k12, &k22);
            assert_eq!(conv.real.is_some(), real, "shift {shift}");
            conv.apply(&vx, &vy, &mut ux, &mut uy);
            let m = a.iter().chain(&b).fold(0.0_f64, |m, x| m.max(x.abs()));
            for k in 0..n {
                assert!((a[k] - ux[k]).abs() < 1e-12 * m && (b[k] - uy[k]).abs() < 1e-12 * m);
            }
            // restricted to all rows: the same
            let mut all = RowSpans::new(ny);
            all.set(nx, |_| true);
            apply_pair_spans(
                [&k11, &k12, &k22],
                [&vx, &vy],
                [&mut ux, &mut uy],
                &all,
                &all,
            );
            for k in 0..n {
                assert!((a[k] - ux[k]).abs() < 1e-12 * m && (b[k] - uy[k]).abs() < 1e-12 * m);
            }
        }
    }

    #[test]
    fn fft_product_equals_direct_product() {
        let (nx, ny) = (13, 9);
        let k = Kernel::new(
            Component::A11,
            &Grid::centred(nx, ny, 1e-3, 0.7e-3),
            &Material {
                shear_modulus: 8e10,
                poisson: 0.3,
                coupling: 0.0,
            },
            0.4e-3,
        );
        let v: Vec<f64> = (0..nx * ny).map(|i| ((i * 37 % 11) as f64) - 5.0).collect();
        let mut a = vec![0.0; nx * ny];
        let mut b = vec![0.0; nx * ny];
        apply_direct(&k, &v, &mut a);
        let m = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        // padded to 2 n and to the 7-smooth sizes >= 2 n - 1 (here 25 x 18)
        for mut c in [Convolver::new(&k), Convolver::fast(&k)] {
            c.apply(&v, &mut b);
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() < 1e-12 * m);
            }
        }
        // the restricted product equals the full one on its targets
        let mut src = RowSpans::new(ny);
        src.set(nx, |e| (e * 7) % 5 != 0 && e % nx > 2);
        let mut tgt = RowSpans::new(ny);
        tgt.set(nx, |e| e / nx > 1 && e % nx < 10);
        let vs: Vec<f64> = (0..nx * ny)
            .map(|e| {
                let (i, j) = (e % nx, e / nx);
                if src.lo[j] <= i && i <= src.hi[j] {
                    v[e]
                } else {
                    0.0
                }
            })
            .collect();
        apply_direct(&k, &vs, &mut a);
        apply_spans(&k, &vs, &mut b, &src, &tgt);
        for e in 0..nx * ny {
            let (i, j) = (e % nx, e / nx);
            if tgt.lo[j] <= i && i <= tgt.hi[j] {
                assert!((a[e] - b[e]).abs() < 1e-12 * m);
            }
        }
    }
}
