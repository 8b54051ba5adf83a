//! The tangential problem of transient rolling and shifts by an active-set Newton method with
//! conjugate gradients on FFT products.
//!
//! For transient rolling and shifts the tangential matrix `A = A(0)` is symmetric positive
//! definite, and the problem of [`super::tangential`] (`S = b + A p = 0` in stick,
//! `p = -g S/|S|` in slip, `|p| <= g`) is the minimisation of `f(p) = p.A p/2 + b.p` over the
//! discs `|p_e| <= g_e` (Kalker's variational principle for the transient problem, Kalker
//! 1990 §5.4; the bounds g are held, see [`super::tangential::solve_coulomb`]). The slip
//! condition says that the gradient S is anti-parallel to p on the bound: `S_e = -mu_e p_e`,
//! `mu_e >= 0`. As in Vollebregt's TangCG of CONTACT (a CG solver on a fixed element division
//! with an outer update of the division, after Polonsky & Keer's CG for the normal problem;
//! Vollebregt, J. Comput. Phys. 257, 2014, for the normal problem and the FFT products),
//! each outer iteration here fixes the partition (stick / slip) and solves the Newton system
//! of the Lagrangian `f + sum mu_e (|p_e|^2 - g_e^2)/2` on the tangent space: two unknowns per
//! stick element, one per slip element along the tangent `t_e` of its circle, with the
//! curvature term `mu_e` on the slip elements' diagonal; the system is SPD and is solved by
//! conjugate gradients with a Jacobi preconditioner and whole-grid FFT products
//! ([`super::influence::PairConvolver`]). After the step slip elements are put back on their
//! circle; stick elements beyond the bound start to slip (projected onto it); slip elements
//! whose multiplier turns negative (the element's stick traction lies inside the bound) stick.
//! Converged when the last step changed no traction by more than `tol mu max p` and the
//! partition no longer changes (the measure of the Gauss–Seidel solver). This is our scheme,
//! not a copy of CONTACT's (whose TangCG source we did not follow).

use super::influence::{apply_pair_spans, approximate_inverse, Kernel, RowSpans, WindowedPair};
use super::tangential::{Bounds, Stop, TangentialOutcome, Tractions, OUTSIDE, SLIP, STICK};

/// The products of the CG solver: `A(0)` and its FFT-based approximate inverse `M`
/// ([`approximate_inverse`], Vollebregt 2014, here of the 2 x 2 symbol), each restricted to the
/// rows of the contact area (direct) or over the contact area's bounding box (one complex FFT
/// pair, [`WindowedPair`]), whichever costs less.
pub struct TangentialOperator {
    a: [Kernel; 3],
    m: [Kernel; 3],
    fa: WindowedPair,
    fm: WindowedPair,
    /// Cost of an FFT product per point and log2(points), in multiply-adds of the direct
    /// product (per kernel).
    fft_cost_per_point_log: f64,
    /// The FFT product's cost on the present window.
    fft_cost: f64,
    c: RowSpans,
    /// Diagonal (A11(0), A22(0)) (m/Pa).
    pub d: [f64; 2],
}

impl TangentialOperator {
    /// `a`: (A11, A12, A22) at zero offset; `a_big`: the same on the grid one element larger
    /// each way (for the preconditioner); `fft_cost_per_point_log`: see the field.
    pub fn new(a: [Kernel; 3], a_big: [&Kernel; 3], fft_cost_per_point_log: f64) -> Self {
        let mut m = approximate_inverse(&a_big).into_iter();
        let m = [
            m.next().expect("three"),
            m.next().expect("three"),
            m.next().expect("three"),
        ];
        let d = [a[0].at(0, 0, 0, 0), a[2].at(0, 0, 0, 0)];
        TangentialOperator {
            c: RowSpans::new(a[0].ny),
            fa: WindowedPair::new(a.clone()),
            fm: WindowedPair::new(m.clone()),
            fft_cost_per_point_log,
            fft_cost: 0.0,
            a,
            m,
            d,
        }
    }

    /// The contact area of the following products (the elements with `pn > 0`).
    pub fn set_area(&mut self, pn: &[f64]) {
        let nx = self.a[0].nx;
        self.c.set(nx, |k| pn[k] > 0.0);
        let np = self.fa.set_window(&self.c);
        self.fm.set_window(&self.c);
        let np = np as f64;
        self.fft_cost = self.fft_cost_per_point_log * np * np.max(2.0).log2();
    }

    fn product(&mut self, precond: bool, vx: &[f64], vy: &[f64], ux: &mut [f64], uy: &mut [f64]) {
        let nc = self.c.covered() as f64;
        // the direct pair product costs three kernels' multiply-adds per source and target
        if 1.5 * nc * nc <= self.fft_cost {
            let k = if precond { &self.m } else { &self.a };
            apply_pair_spans([&k[0], &k[1], &k[2]], [vx, vy], [ux, uy], &self.c, &self.c);
        } else {
            let conv = if precond { &mut self.fm } else { &mut self.fa };
            conv.apply(vx, vy, ux, uy);
        }
    }

    /// `(ux, uy) = A (vx, vy)` on the contact area (v zero outside it).
    pub fn apply(&mut self, vx: &[f64], vy: &[f64], ux: &mut [f64], uy: &mut [f64]) {
        self.product(false, vx, vy, ux, uy);
    }
}

/// Work arrays of the CG solver (sized once for the grid).
pub struct CgWorkspace {
    rx: Vec<f64>,
    ry: Vec<f64>,
    zx: Vec<f64>,
    zy: Vec<f64>,
    dx: Vec<f64>,
    dy: Vec<f64>,
    qx: Vec<f64>,
    qy: Vec<f64>,
    ex: Vec<f64>,
    ey: Vec<f64>,
    /// Tangent of the circle of slip elements, multiplier, Jacobi preconditioner.
    tx: Vec<f64>,
    ty: Vec<f64>,
    mu: Vec<f64>,
    wx: Vec<f64>,
    wy: Vec<f64>,
    /// The elements in contact (pn > 0) of the present solve: the loops of the iterations
    /// run over them only (a third or less of the wear loop's grids).
    active: Vec<usize>,
}

impl CgWorkspace {
    pub fn new(n: usize) -> Self {
        let z = || vec![0.0; n];
        CgWorkspace {
            rx: z(),
            ry: z(),
            zx: z(),
            zy: z(),
            dx: z(),
            dy: z(),
            qx: z(),
            qy: z(),
            ex: z(),
            ey: z(),
            tx: z(),
            ty: z(),
            mu: z(),
            wx: z(),
            wy: z(),
            active: Vec::with_capacity(n),
        }
    }
}

/// The tangent space of one Newton step: the contact elements, their states, the tangent
/// (tx, ty) of the circle of each slip element (-) and its multiplier mu (m/Pa).
struct Tangent<'a> {
    active: &'a [usize],
    state: &'a [u8],
    tx: &'a [f64],
    ty: &'a [f64],
    mu: &'a [f64],
}

/// Applies the tangent-space operator `M v = P A v + mu v` (slip: along t only), `v = [vx,
/// vy]`, `out = [outx, outy]`.
fn apply_m(op: &mut TangentialOperator, tan: &Tangent, v: [&[f64]; 2], out: [&mut [f64]; 2]) {
    let Tangent {
        active,
        state,
        tx,
        ty,
        mu,
    } = *tan;
    let ([vx, vy], [outx, outy]) = (v, out);
    op.apply(vx, vy, outx, outy);
    // outside the contact area `out` is not read (v is zero there: see solve_tangential_cg)
    for &e in active {
        if state[e] == SLIP {
            let w = outx[e] * tx[e] + outy[e] * ty[e] + mu[e] * (vx[e] * tx[e] + vy[e] * ty[e]);
            outx[e] = w * tx[e];
            outy[e] = w * ty[e];
        }
    }
}

/// The preconditioner `z = S P M P S r`: `M` the approximate inverse of A (Vollebregt's
/// FFT-based one of the 2 x 2 symbol), P the projection of the slip elements onto their
/// circle's tangent, S = 1 on stick elements and `sqrt(a_t / (a_t + mu))` on slip elements
/// (`a_t` the tangential diagonal of A: the scaling accounts for the curvature term mu that M
/// does not see). Symmetric, and positive definite on the tangent space. `r = [rx, ry]`,
/// `z = [zx, zy]`, `w = [wx, wy]` (scratch).
fn precondition(
    op: &mut TangentialOperator,
    tan: &Tangent,
    r: [&[f64]; 2],
    z: [&mut [f64]; 2],
    w: [&mut [f64]; 2],
) {
    let Tangent {
        active,
        state,
        tx,
        ty,
        mu,
    } = *tan;
    let ([rx, ry], [zx, zy], [wx, wy]) = (r, z, w);
    let d = op.d;
    let scale = |e: usize| {
        let at = d[0] * tx[e] * tx[e] + d[1] * ty[e] * ty[e];
        (at / (at + mu[e])).sqrt()
    };
    // w is zero outside the contact area (set so at the start of the solve)
    for &e in active {
        if state[e] == SLIP {
            // r is along the tangent already
            let s = scale(e);
            wx[e] = s * rx[e];
            wy[e] = s * ry[e];
        } else {
            wx[e] = rx[e];
            wy[e] = ry[e];
        }
    }
    op.product(true, wx, wy, zx, zy);
    for &e in active {
        if state[e] == SLIP {
            let w = scale(e) * (zx[e] * tx[e] + zy[e] * ty[e]);
            zx[e] = w * tx[e];
            zy[e] = w * ty[e];
        }
    }
}

impl CgWorkspace {
    /// The residual of the Newton system on the tangent space at the present tractions `p`
    /// (Pa) and slip `s` (m), `ps = [px, py, sx, sy]`: in stick `r = -S` (m), in slip the
    /// tangential part of -S along the circle's tangent t with the multiplier mu = -(S . n)/g
    /// (m/Pa), with its Jacobi-preconditioned `z` and a zero Newton step `e`. `d` is the
    /// diagonal (A11(0), A22(0)) (m/Pa). Returns `|r|^2` (m^2).
    fn newton_residual(
        &mut self,
        state: &[u8],
        bound: &[f64],
        ps: [&[f64]; 4],
        d: [f64; 2],
    ) -> f64 {
        let [px, py, sx, sy] = ps;
        let CgWorkspace {
            rx,
            ry,
            zx,
            zy,
            ex,
            ey,
            tx,
            ty,
            mu,
            active,
            ..
        } = self;
        let active = &active[..];
        let mut rr0 = 0.0;
        for &e in active {
            ex[e] = 0.0;
            ey[e] = 0.0;
            match state[e] {
                STICK => {
                    rx[e] = -sx[e];
                    ry[e] = -sy[e];
                    zx[e] = rx[e] / d[0];
                    zy[e] = ry[e] / d[1];
                }
                SLIP => {
                    let g = bound[e];
                    let (nx, ny) = (px[e] / g, py[e] / g);
                    tx[e] = -ny;
                    ty[e] = nx;
                    // S = -mu p: mu = -(S . n)/g, >= 0 here (the partition update before
                    // turned the slip elements with a negative multiplier to stick)
                    mu[e] = (-(sx[e] * nx + sy[e] * ny) / g).max(0.0);
                    let w = -(sx[e] * tx[e] + sy[e] * ty[e]);
                    rx[e] = w * tx[e];
                    ry[e] = w * ty[e];
                    let diag = d[0] * tx[e] * tx[e] + d[1] * ty[e] * ty[e] + mu[e];
                    zx[e] = rx[e] / diag;
                    zy[e] = ry[e] / diag;
                }
                _ => {
                    rx[e] = 0.0;
                    ry[e] = 0.0;
                    zx[e] = 0.0;
                    zy[e] = 0.0;
                }
            }
            rr0 += rx[e] * rx[e] + ry[e] * ry[e];
        }
        rr0
    }

    /// The Newton step `e` (Pa) on the tangent space: preconditioned CG on `M e = r`
    /// ([`apply_m`], [`precondition`]) from the residual of [`CgWorkspace::newton_residual`]
    /// (`rr0 = |r|^2`, m^2) until `|r|^2 <= target`, 200 iterations, or `products` (the count
    /// of operator products, updated) reaches `max_iter`.
    fn newton_direction(
        &mut self,
        op: &mut TangentialOperator,
        state: &[u8],
        rr0: f64,
        target: f64,
        products: &mut usize,
        max_iter: usize,
    ) {
        let CgWorkspace {
            rx,
            ry,
            zx,
            zy,
            dx,
            dy,
            qx,
            qy,
            ex,
            ey,
            tx,
            ty,
            mu,
            wx,
            wy,
            active,
        } = self;
        let active = &active[..];
        let tan = Tangent {
            active,
            state,
            tx,
            ty,
            mu,
        };
        precondition(op, &tan, [rx, ry], [zx, zy], [wx, wy]);
        *products += 1;
        let mut rz = 0.0;
        for &e in active {
            rz += rx[e] * zx[e] + ry[e] * zy[e];
            dx[e] = zx[e];
            dy[e] = zy[e];
        }
        let mut rr = rr0;
        let mut inner = 0usize;
        while rr > target && *products < max_iter && inner < 200 {
            inner += 1;
            apply_m(op, &tan, [dx, dy], [qx, qy]);
            *products += 1;
            let dq: f64 = active.iter().map(|&e| dx[e] * qx[e] + dy[e] * qy[e]).sum();
            if dq <= 0.0 {
                break;
            }
            let alpha = rz / dq;
            let (mut rz_new, mut rr_new) = (0.0, 0.0);
            for &e in active {
                ex[e] += alpha * dx[e];
                ey[e] += alpha * dy[e];
                rx[e] -= alpha * qx[e];
                ry[e] -= alpha * qy[e];
                rr_new += rx[e] * rx[e] + ry[e] * ry[e];
            }
            if rr_new <= target {
                break;
            }
            precondition(op, &tan, [rx, ry], [zx, zy], [wx, wy]);
            *products += 1;
            for &e in active {
                rz_new += rx[e] * zx[e] + ry[e] * zy[e];
            }
            let beta = rz_new / rz;
            rz = rz_new;
            rr = rr_new;
            for &e in active {
                dx[e] = zx[e] + beta * dx[e];
                dy[e] = zy[e] + beta * dy[e];
            }
        }
    }
}

/// The warm start onto the bounds (Pa): tractions outside the contact 0 (state OUTSIDE), a
/// new contact element in stick, a traction beyond its bound onto it (slip), a slip element
/// inside its bound out onto it (or stick at zero traction).
fn onto_bounds(pn: &[f64], bound: &[f64], px: &mut [f64], py: &mut [f64], state: &mut [u8]) {
    let n = pn.len();
    for e in 0..n {
        if pn[e] <= 0.0 {
            state[e] = OUTSIDE;
            px[e] = 0.0;
            py[e] = 0.0;
        } else {
            if state[e] == OUTSIDE {
                state[e] = STICK;
            }
            let t = px[e].hypot(py[e]);
            if t > bound[e] {
                // a warm start beyond the (new) bound: onto it, slipping
                let f = if t > 0.0 { bound[e] / t } else { 0.0 };
                px[e] *= f;
                py[e] *= f;
                state[e] = SLIP;
            } else if state[e] == SLIP && t < bound[e] {
                if t > 0.0 {
                    px[e] *= bound[e] / t;
                    py[e] *= bound[e] / t;
                } else {
                    state[e] = STICK;
                }
            }
        }
    }
}

/// The Newton step `e = [ex, ey]` (Pa) taken from `p = [px, py]`, and the tractions back onto
/// the circles of their bounds (Pa) where they slip or go beyond it (a stick element beyond
/// its bound starts to slip). Returns the number of elements that started to slip.
fn step_onto_circles(
    active: &[usize],
    bound: &[f64],
    e: [&[f64]; 2],
    p: [&mut [f64]; 2],
    state: &mut [u8],
) -> usize {
    let ([ex, ey], [px, py]) = (e, p);
    let mut changed = 0usize;
    for &e in active {
        let (mut ux, mut uy) = (px[e] + ex[e], py[e] + ey[e]);
        let t = ux.hypot(uy);
        let g = bound[e];
        if state[e] == SLIP || t > g * (1.0 + 1e-12) {
            if state[e] == STICK {
                state[e] = SLIP;
                changed += 1;
            }
            if t > 0.0 {
                ux *= g / t;
                uy *= g / t;
            }
        }
        px[e] = ux;
        py[e] = uy;
    }
    changed
}

/// The traction-equivalent residual (Pa) of the iterate `ps = [px, py, sx, sy]` (Pa, m) and
/// the number of slip elements whose multiplier has turned negative; `d` the diagonal
/// (A11(0), A22(0)) (m/Pa).
fn iterate_residual(
    active: &[usize],
    state: &[u8],
    bound: &[f64],
    ps: [&[f64]; 4],
    d: [f64; 2],
) -> (f64, usize) {
    let [px, py, sx, sy] = ps;
    // the traction-equivalent residual of the new iterate: the change a Gauss-Seidel
    // update of each element alone would make (|S|/d in stick, the tangential part of S
    // over its diagonal in slip), the measure of the line solver; a slip element whose
    // multiplier has turned negative would stick: not converged
    let mut rmax: f64 = 0.0;
    let mut flips = 0usize;
    for &e in active {
        match state[e] {
            STICK => {
                rmax = rmax.max((sx[e] / d[0]).abs()).max((sy[e] / d[1]).abs());
            }
            SLIP => {
                let g = bound[e];
                let (nx, ny) = (px[e] / g, py[e] / g);
                let st = -(sx[e] * -ny + sy[e] * nx);
                let diag = d[0] * ny * ny + d[1] * nx * nx;
                rmax = rmax.max((st / diag).abs());
                if sx[e] * nx + sy[e] * ny > 0.0 {
                    flips += 1;
                }
            }
            _ => {}
        }
    }
    (rmax, flips)
}

/// Solves the tangential problem with fixed bounds `b.bound` (Pa). `base = [bx, by]` (m) is
/// the part of the slip independent of the present tractions; on return `t.sx, t.sy` hold the
/// slip `b + A p` of the solution. `d` is the diagonal (A11(0), A22(0)) (m/Pa); other
/// arguments as [`super::tangential::solve_tangential`].
pub fn solve_tangential_cg(
    op: &mut TangentialOperator,
    b: &Bounds,
    base: [&[f64]; 2],
    t: &mut Tractions,
    state: &mut [u8],
    ws: &mut CgWorkspace,
    stop: Stop,
) -> TangentialOutcome {
    let Bounds {
        pn,
        bound,
        mu_scale,
    } = *b;
    let [bx, by] = base;
    let (px, py, sx, sy) = (&mut *t.px, &mut *t.py, &mut *t.sx, &mut *t.sy);
    let Stop { tol, max_iter } = stop;
    let n = pn.len();
    let d = op.d;
    op.set_area(pn);
    let pmax = pn.iter().cloned().fold(0.0, f64::max);
    let scale = mu_scale * pmax;
    onto_bounds(pn, bound, px, py, state);
    // the contact elements; every vector that enters a product is zero elsewhere (set here
    // once, the iterations then write on the contact elements only)
    ws.active.clear();
    ws.active.extend((0..n).filter(|&e| pn[e] > 0.0));
    for v in [&mut ws.dx, &mut ws.dy, &mut ws.wx, &mut ws.wy] {
        v.iter_mut().for_each(|x| *x = 0.0);
    }
    if scale <= 0.0 {
        sx.copy_from_slice(bx);
        sy.copy_from_slice(by);
        return TangentialOutcome {
            iterations: 0,
            residual: 0.0,
            converged: true,
        };
    }
    let slip_of =
        |op: &mut TangentialOperator, px: &[f64], py: &[f64], sx: &mut [f64], sy: &mut [f64]| {
            op.apply(px, py, sx, sy);
            for e in 0..px.len() {
                sx[e] += bx[e];
                sy[e] += by[e];
            }
        };
    slip_of(op, px, py, sx, sy);
    let mut products = 1usize;
    let mut residual = f64::INFINITY;
    let mut converged = false;
    let mut outer = 0usize;
    while products < max_iter {
        outer += 1;
        // ---- partition update from the slip S of the present tractions ----
        let mut changed = 0usize;
        for &e in &ws.active {
            if state[e] == SLIP {
                // the element's stick traction with the others held: inside the bound
                // means the multiplier is negative: stick
                let (qx, qy) = (px[e] - sx[e] / d[0], py[e] - sy[e] / d[1]);
                if qx.hypot(qy) < bound[e] * (1.0 - 1e-12) {
                    state[e] = STICK;
                    changed += 1;
                }
            }
        }
        // ---- the Newton system on the tangent space ----
        let rr0 = ws.newton_residual(state, bound, [px, py, sx, sy], d);
        // inner CG (inexact Newton): to 1e-2 of the initial residual, or to a
        // traction-equivalent residual below half the tolerance, whichever comes first
        let target = (1e-4 * rr0).max((0.5 * tol * scale * d[0].min(d[1])).powi(2));
        ws.newton_direction(op, state, rr0, target, &mut products, max_iter);
        // ---- the step, back onto the circles, new slip elements ----
        changed += step_onto_circles(&ws.active, bound, [&ws.ex, &ws.ey], [px, py], state);
        slip_of(op, px, py, sx, sy);
        products += 1;
        let (rmax, flips) = iterate_residual(&ws.active, state, bound, [px, py, sx, sy], d);
        residual = rmax / scale;
        if residual < tol && changed == 0 && flips == 0 {
            converged = true;
            break;
        }
        if outer > max_iter {
            break;
        }
    }
    TangentialOutcome {
        iterations: products,
        residual,
        converged,
    }
}
