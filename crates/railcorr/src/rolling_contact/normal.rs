//! The normal contact problem (paper Eq. 22 with its normal part; Kalker 1990 §5.4): find the
//! pressure p >= 0 with deformed distance `e = h + A33 p - q >= 0` and `p e = 0`, for either a
//! prescribed total load `A0 sum p = N` (unknown approach q) or a prescribed approach q.
//!
//! Algorithm: the constrained conjugate-gradient method of Polonsky & Keer (Wear 231, 1999),
//! the active-set CG on which Vollebregt's NORM-CG solver in CONTACT builds (J. Comput. Phys.
//! 2014, "A new solver for the elastic normal contact problem using conjugate gradients,
//! deflation, and an FFT-based preconditioner"; the deflation and preconditioner are not
//! used here). Warm start: the previous pressure. Stop: relative L1 change of the pressure in
//! one iteration below the tolerance.

use super::influence::{
    add_direct, apply_spans, approximate_inverse, Convolver, InfluenceOperator, Kernel, RowSpans,
    WindowedConv,
};

/// Work arrays of the normal solver, owned by the contact solver (no allocation per solve).
pub struct NormalWorkspace {
    pub g: Vec<f64>,
    pub t: Vec<f64>,
    pub r: Vec<f64>,
    pub p_old: Vec<f64>,
    /// Incremental update: the change of the pressure off the CG step (clamped and entering
    /// elements).
    pub corr: Vec<f64>,
}

impl NormalWorkspace {
    pub fn new(n: usize) -> Self {
        NormalWorkspace {
            g: vec![0.0; n],
            t: vec![0.0; n],
            r: vec![0.0; n],
            p_old: vec![0.0; n],
            corr: vec![0.0; n],
        }
    }
}

/// What the normal problem prescribes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NormalCondition {
    /// Total normal load N (N).
    Load(f64),
    /// Approach q (m).
    Approach(f64),
}

/// One normal problem with its stop: the undeformed distance `h` (m), the element area
/// `area` (m^2), the prescribed load or approach, the tolerance (relative L1 change of the
/// pressure per iteration, -) and the iteration limit.
#[derive(Clone, Copy)]
pub struct NormalProblem<'a> {
    pub h: &'a [f64],
    pub area: f64,
    pub cond: NormalCondition,
    pub tol: f64,
    pub max_iter: usize,
}

/// Outcome of the normal solve.
#[derive(Debug, Clone, Copy)]
pub struct NormalOutcome {
    pub approach: f64,
    pub load: f64,
    pub iterations: usize,
    pub residual: f64,
    pub converged: bool,
}

/// Solves for `p` (in: the initial guess, >= 0; out: the pressure, Pa) given the gap `pb.h`
/// (m), element area `pb.area` (m^2); `u` receives the normal displacement difference A33 p
/// (m).
/// `incremental`: one product per iteration instead of two: `u = A p` is carried
/// as `u - tau A t` plus the direct product of the few elements the projection clamped or
/// let in, recomputed in full every 8 iterations against the drift of round-off.
pub fn solve_normal(
    op: &mut InfluenceOperator,
    pb: &NormalProblem,
    p: &mut [f64],
    u: &mut [f64],
    ws: &mut NormalWorkspace,
    incremental: bool,
) -> NormalOutcome {
    let NormalProblem {
        h,
        area,
        cond,
        tol,
        max_iter,
    } = *pb;
    let n = h.len();
    if let Some(out) = initial_guess(h, area, cond, p, u) {
        return out;
    }
    let (load_target, q_fixed) = match cond {
        NormalCondition::Load(nl) => (nl, None),
        NormalCondition::Approach(q) => (f64::NAN, Some(q)),
    };

    let mut g_old = 1.0;
    let mut delta = 0.0;
    let mut approach = q_fixed.unwrap_or(0.0);
    let mut residual = f64::INFINITY;
    let mut iterations = 0;
    let mut converged = false;
    ws.t.iter_mut().for_each(|x| *x = 0.0);
    for it in 0..max_iter {
        iterations = it + 1;
        let nnz = p.iter().filter(|x| **x > 0.0).count();
        if !incremental || it % 8 == 0 {
            op.apply(p, u, nnz);
        }
        // g = u + h - q on the contact set
        let mut gbar = 0.0;
        for k in 0..n {
            ws.g[k] = u[k] + h[k];
            if p[k] > 0.0 {
                gbar += ws.g[k];
            }
        }
        let q = match q_fixed {
            Some(q) => q,
            None => gbar / nnz.max(1) as f64,
        };
        approach = q;
        let mut gg = 0.0;
        for k in 0..n {
            ws.g[k] -= q;
            if p[k] > 0.0 {
                gg += ws.g[k] * ws.g[k];
            }
        }
        for k in 0..n {
            ws.t[k] = if p[k] > 0.0 {
                ws.g[k] + delta * (gg / g_old) * ws.t[k]
            } else {
                0.0
            };
        }
        g_old = gg;
        op.apply(&ws.t, &mut ws.r, nnz);
        let mut rbar = 0.0;
        if q_fixed.is_none() {
            for k in 0..n {
                if p[k] > 0.0 {
                    rbar += ws.r[k];
                }
            }
            rbar /= nnz.max(1) as f64;
        }
        let (mut num, mut den) = (0.0, 0.0);
        for k in 0..n {
            if p[k] > 0.0 {
                num += ws.g[k] * ws.t[k];
                den += (ws.r[k] - rbar) * ws.t[k];
            }
        }
        let tau = if den > 0.0 { num / den } else { 0.0 };
        ws.p_old.copy_from_slice(p);
        let (ncorr, overlap) = project(p, ws, tau);
        if incremental {
            // u = A p_new = A p_old - tau A t + A corr
            for k in 0..n {
                u[k] -= tau * ws.r[k];
            }
            if ncorr > 0 {
                add_direct(&op.kernel, &ws.corr, u);
            }
        }
        delta = if overlap { 0.0 } else { 1.0 };
        let total: f64 = p.iter().sum::<f64>() * area;
        if q_fixed.is_none() {
            if total <= 0.0 {
                break;
            }
            let s = load_target / total;
            p.iter_mut().for_each(|x| *x *= s);
            if incremental {
                u.iter_mut().for_each(|x| *x *= s);
            }
        }
        let scale = match q_fixed {
            None => load_target / area,
            Some(_) => p.iter().sum::<f64>().max(f64::MIN_POSITIVE),
        };
        residual = relative_change(p, &ws.p_old, scale);
        if residual < tol {
            converged = true;
            break;
        }
        if q_fixed.is_some() && p.iter().all(|x| *x == 0.0) {
            converged = true;
            break;
        }
    }
    let nnz = p.iter().filter(|x| **x > 0.0).count();
    op.apply(p, u, nnz);
    if q_fixed.is_none() {
        if let Some(q) = mean_approach(p, u, h) {
            approach = q;
        }
    }
    NormalOutcome {
        approach,
        load: p.iter().sum::<f64>() * area,
        iterations,
        residual,
        converged,
    }
}

/// The initial pressure of both normal solvers: the given p if it has any support, scaled to
/// the load; otherwise uniform where the gap lies in the lower quarter of its range (a rough
/// Hertzian footprint). Returns the outcome when there is no contact at all.
fn initial_guess(
    h: &[f64],
    area: f64,
    cond: NormalCondition,
    p: &mut [f64],
    u: &mut [f64],
) -> Option<NormalOutcome> {
    let hmin = h.iter().cloned().fold(f64::INFINITY, f64::min);
    // Initial guess: the given p if it has any support; otherwise uniform where the gap is
    // within the lower half of its range near the minimum (a rough Hertzian footprint).
    let (load_target, q_fixed) = match cond {
        NormalCondition::Load(nl) => (nl, None),
        NormalCondition::Approach(q) => (f64::NAN, Some(q)),
    };
    let mut sum: f64 = p.iter().sum();
    if sum <= 0.0 || !sum.is_finite() {
        let guess_q = match q_fixed {
            Some(q) => q,
            None => {
                let hmax = h.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
                hmin + 0.25 * (hmax - hmin)
            }
        };
        for (pi, hi) in p.iter_mut().zip(h) {
            *pi = if *hi <= guess_q.max(hmin) { 1.0 } else { 0.0 };
        }
        sum = p.iter().sum();
        if sum == 0.0 {
            // The approach does not reach the closest point: no contact.
            for ui in u.iter_mut() {
                *ui = 0.0;
            }
            return Some(NormalOutcome {
                approach: q_fixed.unwrap_or(0.0),
                load: 0.0,
                iterations: 0,
                residual: 0.0,
                converged: true,
            });
        }
        if q_fixed.is_some() {
            // scale the guess to a small positive pressure; CG fixes the magnitude
            let s = 1e6;
            p.iter_mut().for_each(|x| *x *= s);
            sum *= s;
        }
    }
    if let Some(nl) = Some(load_target).filter(|x| x.is_finite()) {
        let s = nl / (area * sum);
        p.iter_mut().for_each(|x| *x *= s);
    }

    None
}

/// Polonsky & Keer's step with its projection: `p -= tau t` (Pa) on the contact set, clamped
/// at 0, and the penetrating elements outside it (`g < 0`, m) entering it (step 6 of their
/// algorithm); `ws.corr` receives the change of the pressure off the CG step. Returns the
/// number of corrected elements and whether any entered (the conjugation restarts).
fn project(p: &mut [f64], ws: &mut NormalWorkspace, tau: f64) -> (usize, bool) {
    let mut overlap = false;
    let mut ncorr = 0usize;
    for k in 0..p.len() {
        ws.corr[k] = 0.0;
        if p[k] > 0.0 {
            let v = p[k] - tau * ws.t[k];
            if v < 0.0 {
                ws.corr[k] = -v;
                ncorr += 1;
            }
            p[k] = v.max(0.0);
        } else if ws.g[k] < 0.0 {
            // penetration outside the contact set: enter it (Polonsky & Keer step 6)
            p[k] -= tau * ws.g[k];
            ws.corr[k] = -tau * ws.g[k];
            ncorr += 1;
            overlap = true;
        }
    }
    (ncorr, overlap)
}

/// The relative L1 change `sum |p - p_old| / scale` (-) of the pressure in one iteration, the
/// stop criterion of both normal solvers.
fn relative_change(p: &[f64], p_old: &[f64], scale: f64) -> f64 {
    p.iter().zip(p_old).map(|(a, b)| (a - b).abs()).sum::<f64>() / scale
}

/// The approach under a prescribed load (m): the mean of `h + u` over the contact area (the
/// deformed distance is then zero on average there); None without contact.
fn mean_approach(p: &[f64], u: &[f64], h: &[f64]) -> Option<f64> {
    let (mut s, mut c) = (0.0, 0usize);
    for k in 0..p.len() {
        if p[k] > 0.0 {
            s += u[k] + h[k];
            c += 1;
        }
    }
    (c > 0).then(|| s / c as f64)
}

/// The normal solver of the CG path: Vollebregt's NORM-CG in its essentials
/// (J. Comput. Phys. 257, 2014: conjugate gradients on the contact area with the FFT-based
/// approximate inverse as preconditioner, Polak–Ribière+ conjugation, the active set updated
/// from the signs of the pressure and of the deformed distance; CONTACT's `normcg`,
/// src/m_solvpn.f90, read, not copied). Deflation is not used. The normal displacement
/// `u = A p` is carried on a target set T (the contact area plus every element whose
/// undeformed distance lies below the approach, the only ones that can penetrate since
/// `u > 0`), updated with the product of each CG direction, so that the active set is
/// checked at every iteration without an extra product; refreshed every 8 iterations against
/// round-off. Products: restricted to the row spans of the contact area and of T when that is
/// cheaper than the whole-grid FFT product (small grids), else by FFT. The stop is the old
/// solver's: relative L1 change of the pressure in one iteration below the tolerance, with no
/// change of the active set.
pub struct NormalPcg {
    a: Kernel,
    m: Kernel,
    /// Whole-grid FFT product (the final displacements).
    fa: Convolver,
    /// FFT products of A and M on the bounding box of the targets.
    wa: WindowedConv,
    wm: WindowedConv,
    /// FFT product cost per point and log2(points) in multiply-adds of the direct product.
    fft_cost_per_point_log: f64,
    /// Whole-grid and present-window FFT product costs (multiply-adds of the direct product).
    fft_cost: f64,
    win_cost: f64,
    c: RowSpans,
    t: RowSpans,
    /// The whole grid (the final product).
    all: RowSpans,
    member: Vec<bool>,
    target: Vec<bool>,
    r: Vec<f64>,
    r_prev: Vec<f64>,
    z: Vec<f64>,
    v: Vec<f64>,
    q: Vec<f64>,
    p_old: Vec<f64>,
    corr: Vec<f64>,
}

impl NormalPcg {
    /// Prepares the preconditioner for the kernel A33 `a` (once per grid and material) from
    /// `a_big`, the same kernel on the grid one element larger each way (see
    /// [`approximate_inverse`]); `fft_cost_per_point_log` is the cost of an FFT product per
    /// point and log2(points) of its padded grid, in direct multiply-adds (0: always FFT,
    /// infinity: always direct).
    pub fn new(a: &Kernel, a_big: &Kernel, fft_cost_per_point_log: f64) -> Self {
        let n = a.nx * a.ny;
        let m = approximate_inverse(&[a_big]).pop().expect("one kernel");
        let fa = Convolver::fast(a);
        let cost = |np: usize| {
            let np = np as f64;
            if fft_cost_per_point_log == 0.0 {
                0.0
            } else {
                fft_cost_per_point_log * np * np.max(2.0).log2()
            }
        };
        NormalPcg {
            fft_cost: cost(fa.points()),
            win_cost: 0.0,
            fa,
            wa: WindowedConv::new(a.clone()),
            wm: WindowedConv::new(m.clone()),
            fft_cost_per_point_log,
            c: RowSpans::new(a.ny),
            t: RowSpans::new(a.ny),
            all: {
                let mut all = RowSpans::new(a.ny);
                all.set(a.nx, |_| true);
                all
            },
            member: vec![false; n],
            target: vec![false; n],
            r: vec![0.0; n],
            r_prev: vec![0.0; n],
            z: vec![0.0; n],
            v: vec![0.0; n],
            q: vec![0.0; n],
            p_old: vec![0.0; n],
            corr: vec![0.0; n],
            m,
            a: a.clone(),
        }
    }

    /// `out = K v` on the targets `tgt` from the sources `src` (K = A or, `precond`, M), by the
    /// cheaper of the restricted direct product and the whole-grid FFT.
    fn product(&mut self, precond: bool, v: &[f64], out: &mut [f64], tgt_is_c: bool) {
        let tgt = if tgt_is_c { &self.c } else { &self.t };
        let direct = self.c.covered() as f64 * tgt.covered() as f64;
        if direct <= self.win_cost {
            let k = if precond { &self.m } else { &self.a };
            apply_spans(k, v, out, &self.c, tgt);
        } else {
            // the window (the targets' bounding box) holds the sources C (within T) and the
            // targets
            let conv = if precond { &mut self.wm } else { &mut self.wa };
            conv.apply(v, out);
        }
    }

    /// The FFT window of the products: the bounding box of the targets T (C lies within).
    fn set_window(&mut self) {
        let np = self.wa.set_window(&self.t);
        self.wm.set_window(&self.t);
        let np = np as f64;
        self.win_cost = if self.fft_cost_per_point_log == 0.0 {
            0.0
        } else {
            self.fft_cost_per_point_log * np * np.max(2.0).log2()
        };
    }

    /// Solves like [`solve_normal`] (same arguments and outcome); `everywhere`: the
    /// displacement `u` on the whole grid, else on the targets only (the contact area and the
    /// elements below the approach; NaN elsewhere).
    pub fn solve(
        &mut self,
        pb: &NormalProblem,
        p: &mut [f64],
        u: &mut [f64],
        everywhere: bool,
    ) -> NormalOutcome {
        let NormalProblem {
            h,
            area,
            cond,
            tol,
            max_iter,
        } = *pb;
        let n = h.len();
        if let Some(out) = initial_guess(h, area, cond, p, u) {
            return out;
        }
        let (load_target, q_fixed) = match cond {
            NormalCondition::Load(nl) => (nl, None),
            NormalCondition::Approach(q) => (f64::NAN, Some(q)),
        };
        let load = q_fixed.is_none();
        let mut ncon = self.start_sets(p);
        let mut refresh = true;
        let mut approach = q_fixed.unwrap_or(0.0);
        let mut residual = f64::INFINITY;
        let mut iterations = 0;
        let mut converged = false;
        let mut rz_old = 0.0;
        let mut restart = true;
        self.v.iter_mut().for_each(|x| *x = 0.0);
        for it in 0..max_iter {
            if refresh || it % 8 == 0 {
                // u on T from p, widening T to the elements below the approach
                self.displacement_on_targets(p, u);
                refresh = false;
            }
            // the approach of this iterate and the deformed distance on the contact area
            let q = match q_fixed {
                Some(q) => q,
                None => {
                    let s: f64 = (0..n)
                        .filter(|&k| self.member[k])
                        .map(|k| h[k] + u[k])
                        .sum();
                    s / ncon.max(1) as f64
                }
            };
            approach = q;
            if self.widen_targets(h, q) {
                self.set_window();
                self.displacement_on_targets(p, u);
            }
            // active set: penetrating exterior elements enter (with zero pressure)
            let entering = self.enter_penetrating(h, u, q);
            ncon += entering;
            let entered = entering > 0;
            if entered {
                restart = true;
            }
            iterations = it + 1;
            rz_old = self.search_direction(h, u, q, restart, rz_old, load.then_some(ncon));
            restart = false;
            let nclamp = self.step(p, u, load, &mut ncon);
            if nclamp > 0 {
                restart = true;
                if !self.after_clamp(p, u, area, load.then_some(load_target)) {
                    break;
                }
            }
            let scale = if load {
                load_target / area
            } else {
                p.iter().sum::<f64>().max(f64::MIN_POSITIVE)
            };
            residual = relative_change(p, &self.p_old, scale);
            if residual < tol && !entered && nclamp == 0 {
                converged = true;
                break;
            }
            if !load && ncon == 0 {
                converged = true;
                break;
            }
        }
        self.final_displacement(p, u, everywhere);
        if load {
            if let Some(q) = mean_approach(p, u, h) {
                approach = q;
            }
        }
        NormalOutcome {
            approach,
            load: p.iter().sum::<f64>() * area,
            iterations,
            residual,
            converged,
        }
    }

    /// The contact area C (the elements of positive pressure `p`, Pa) and the first targets
    /// T = C, with their row spans and FFT window. Returns the number of contact elements.
    fn start_sets(&mut self, p: &[f64]) -> usize {
        let n = p.len();
        let nx = self.a.nx;
        for k in 0..n {
            self.member[k] = p[k] > 0.0;
        }
        // targets: the contact area and the elements below the approach (estimated below)
        let ncon = self.member.iter().filter(|m| **m).count();
        self.target.copy_from_slice(&self.member);
        let member = &self.member;
        self.c.set(nx, |k| member[k]);
        self.t.lo.copy_from_slice(&self.c.lo);
        self.t.hi.copy_from_slice(&self.c.hi);
        self.set_window();
        ncon
    }

    /// `u = A p` (m) on the targets T from the pressure `p` (Pa) on the contact area.
    fn displacement_on_targets(&mut self, p: &[f64], u: &mut [f64]) {
        let mut ptmp = std::mem::take(&mut self.p_old);
        ptmp.copy_from_slice(p);
        self.product(false, &ptmp, u, false);
        self.p_old = ptmp;
    }

    /// Adds to the targets T the elements whose undeformed distance `h` (m) lies below the
    /// approach `q` (m) (direct, few); returns whether T grew.
    fn widen_targets(&mut self, h: &[f64], q: f64) -> bool {
        let nx = self.a.nx;
        // elements below the approach not yet targets: include (direct, few)
        let mut widened = false;
        for k in 0..h.len() {
            if !self.target[k] && h[k] < q {
                self.target[k] = true;
                self.t.include(k / nx, k % nx);
                widened = true;
            }
        }
        widened
    }

    /// The active set's growth: target elements outside the contact area with a negative
    /// deformed distance `h + u - q` (m) enter it (with zero pressure). Returns their number.
    fn enter_penetrating(&mut self, h: &[f64], u: &[f64], q: f64) -> usize {
        let nx = self.a.nx;
        let mut entering = 0usize;
        for k in 0..h.len() {
            if self.target[k] && !self.member[k] && h[k] + u[k] - q < 0.0 {
                self.member[k] = true;
                self.c.include(k / nx, k % nx);
                entering += 1;
            }
        }
        entering
    }

    /// The CG direction v (Pa): the residual `r = -(h + u - q)` (m) on the contact area, its
    /// preconditioned `z = M r` (Pa), mean-free on the contact area under a prescribed load
    /// (`mean_over` = the number of contact elements), and the Polak–Ribière+ conjugation
    /// `v = z + beta v` (`restart`: beta = 0). Returns `r . z`, the next `rz_old`.
    fn search_direction(
        &mut self,
        h: &[f64],
        u: &[f64],
        q: f64,
        restart: bool,
        rz_old: f64,
        mean_over: Option<usize>,
    ) -> f64 {
        let n = h.len();
        // residual -g on the contact area
        for k in 0..n {
            self.r[k] = if self.member[k] {
                -(h[k] + u[k] - q)
            } else {
                0.0
            };
        }
        // preconditioned residual, mean-free on the contact area under a prescribed load
        let rtmp = std::mem::take(&mut self.r);
        let mut ztmp = std::mem::take(&mut self.z);
        self.product(true, &rtmp, &mut ztmp, true);
        let mut zbar = 0.0;
        for k in 0..n {
            if self.member[k] {
                zbar += ztmp[k];
            } else {
                ztmp[k] = 0.0;
            }
        }
        zbar = match mean_over {
            Some(ncon) => zbar / ncon.max(1) as f64,
            None => 0.0,
        };
        let (mut rz, mut zrp) = (0.0, 0.0);
        for k in 0..n {
            if self.member[k] {
                ztmp[k] -= zbar;
                rz += ztmp[k] * rtmp[k];
                zrp += ztmp[k] * self.r_prev[k];
            }
        }
        let beta = if restart || rz_old <= 0.0 {
            0.0
        } else {
            ((rz - zrp) / rz_old).max(0.0)
        };
        for k in 0..n {
            self.v[k] = if self.member[k] {
                ztmp[k] + beta * self.v[k]
            } else {
                0.0
            };
        }
        self.r_prev.copy_from_slice(&rtmp);
        self.r = rtmp;
        self.z = ztmp;
        rz
    }

    /// The CG step along v: `q = A v` (m/Pa times Pa) on T, the step length (under a
    /// prescribed load with the mean of q removed: the load is held), `p += alpha v` (Pa)
    /// with the elements of negative pressure clamped to 0 and leaving the contact area
    /// (their correction in `corr`, `ncon` reduced), and `u += alpha q` (m) on T. Keeps the
    /// pressure before the step in `p_old`. Returns the number of clamped elements.
    fn step(&mut self, p: &mut [f64], u: &mut [f64], load: bool, ncon: &mut usize) -> usize {
        let n = p.len();
        // q = A v on T; step along v
        let vtmp = std::mem::take(&mut self.v);
        let mut qtmp = std::mem::take(&mut self.q);
        self.product(false, &vtmp, &mut qtmp, false);
        let (mut num, mut den) = (0.0, 0.0);
        let mut qbar = 0.0;
        if load {
            for k in 0..n {
                if self.member[k] {
                    qbar += qtmp[k];
                }
            }
            qbar /= (*ncon).max(1) as f64;
        }
        for k in 0..n {
            if self.member[k] {
                num += self.r[k] * vtmp[k];
                den += (qtmp[k] - qbar) * vtmp[k];
            }
        }
        let alpha = if den > 0.0 { num / den } else { 0.0 };
        self.p_old.copy_from_slice(p);
        let mut nclamp = 0usize;
        for k in 0..n {
            self.corr[k] = 0.0;
            if self.member[k] {
                let pk = p[k] + alpha * vtmp[k];
                if pk < 0.0 {
                    // negative pressure: leaves the contact area
                    self.corr[k] = -pk;
                    nclamp += 1;
                    p[k] = 0.0;
                    self.member[k] = false;
                    *ncon -= 1;
                } else {
                    p[k] = pk;
                }
            }
            if self.target[k] {
                u[k] += alpha * qtmp[k];
            }
        }
        self.v = vtmp;
        self.q = qtmp;
        nclamp
    }

    /// After a step that clamped elements: `u += A corr` (m) on T, under a prescribed load
    /// `load_target` (N) the pressure (Pa) and `u` rescaled to it (element area `area`, m^2),
    /// and the contact area's row spans updated. Returns false when no pressure is left
    /// under a prescribed load (the iteration stops).
    fn after_clamp(
        &mut self,
        p: &mut [f64],
        u: &mut [f64],
        area: f64,
        load_target: Option<f64>,
    ) -> bool {
        let (n, nx) = (p.len(), self.a.nx);
        // u += A corr on T (the clamped elements only)
        let t = &self.t;
        add_spans_sparse(&self.a, &self.corr, u, t);
        if let Some(load_target) = load_target {
            let total: f64 = p.iter().sum::<f64>() * area;
            if total <= 0.0 {
                return false;
            }
            let s = load_target / total;
            p.iter_mut().for_each(|x| *x *= s);
            for k in 0..n {
                if self.target[k] {
                    u[k] *= s;
                }
            }
        }
        let member = &self.member;
        self.c.set(nx, |k| member[k]);
        true
    }

    /// The displacement `u = A p` (m) of the solution: everywhere, or on the targets T only
    /// (the contact area and the elements below the approach; NaN elsewhere) — the products
    /// on T's bounding box instead of the whole grid (the wear loop reads none of it).
    fn final_displacement(&mut self, p: &[f64], u: &mut [f64], everywhere: bool) {
        let (n, nx) = (p.len(), self.a.nx);
        let member = &self.member;
        self.c.set(nx, |k| member[k] && p[k] > 0.0);
        if everywhere {
            let direct = self.c.covered() as f64 * n as f64;
            if direct <= self.fft_cost {
                apply_spans(&self.a, p, u, &self.c, &self.all);
            } else {
                self.fa.apply(p, u);
            }
        } else {
            self.product(false, p, u, false);
            for (uk, t) in u.iter_mut().zip(&self.target) {
                if !t {
                    *uk = f64::NAN;
                }
            }
        }
    }
}

/// `out += A v` on the target spans for the (few) nonzero entries of v.
fn add_spans_sparse(kernel: &Kernel, v: &[f64], out: &mut [f64], tgt: &RowSpans) {
    let (nx, ny) = (kernel.nx, kernel.ny);
    for (e, &s) in v.iter().enumerate() {
        if s == 0.0 {
            continue;
        }
        let (is, js) = (e % nx, e / nx);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rolling_contact::influence::Component;
    use crate::rolling_contact::{Grid, Material};

    /// A Hertzian gap h = x^2/(2 R1) + y^2/(2 R2) on an n x n grid (m), with its A33 kernels.
    fn case(n: usize) -> (Vec<f64>, Kernel, Kernel, f64) {
        let d = 0.4e-3;
        let (g, nu) = (78.125e9, 0.28);
        let k = Kernel::new(
            Component::A33,
            &Grid::centred(n, n, d, d),
            &Material {
                shear_modulus: g,
                poisson: nu,
                coupling: 0.0,
            },
            0.0,
        );
        let kb = Kernel::new(
            Component::A33,
            &Grid::centred(n + 1, n + 1, d, d),
            &Material {
                shear_modulus: g,
                poisson: nu,
                coupling: 0.0,
            },
            0.0,
        );
        let mut h = vec![0.0; n * n];
        for j in 0..n {
            for i in 0..n {
                let (x, y) = (
                    (i as f64 + 0.5 - n as f64 / 2.0) * d,
                    (j as f64 + 0.5 - n as f64 / 2.0) * d,
                );
                h[j * n + i] = x * x / (2.0 * 0.3) + y * y / (2.0 * 0.5);
            }
        }
        (h, k, kb, d * d)
    }

    #[test]
    fn approximate_inverse_inverts_the_interior() {
        // M A e ~ e for a unit pressure on an element far from the edges: the circulant
        // embedding is inverted exactly, only the truncation to the grid's offsets remains
        let n = 31;
        let (_, k, kb, _) = case(n);
        let m = approximate_inverse(&[&kb]).pop().unwrap();
        let mut e = vec![0.0; n * n];
        let c = (n / 2) * n + n / 2;
        e[c] = 1.0;
        let (mut u, mut z) = (vec![0.0; n * n], vec![0.0; n * n]);
        crate::rolling_contact::influence::apply_direct(&k, &e, &mut u);
        crate::rolling_contact::influence::apply_direct(&m, &u, &mut z);
        assert!((z[c] - 1.0).abs() < 1e-2, "centre {}", z[c]);
        let off = (0..n * n)
            .filter(|&i| i != c)
            .map(|i| z[i].abs())
            .fold(0.0, f64::max);
        assert!(off < 2e-2, "largest off-centre value {off}");
    }

    #[test]
    fn preconditioned_cg_equals_polonsky_keer_in_fewer_iterations() {
        // Both solvers to 1e-10 from a cold start, load and approach prescribed: the same
        // pressure (to 1e-8 of its sum), and the preconditioned CG in at most half the
        // iterations (Vollebregt 2014 reports iteration counts nearly independent of the grid)
        for n in [24, 40] {
            let (h, k, kb, area) = case(n);
            let nn = n * n;
            for cond in [NormalCondition::Load(5e4), NormalCondition::Approach(6e-5)] {
                let mut op = InfluenceOperator::new(k.clone(), 0);
                let mut ws = NormalWorkspace::new(nn);
                let (mut p1, mut u1) = (vec![0.0; nn], vec![0.0; nn]);
                let pb = NormalProblem {
                    h: &h,
                    area,
                    cond,
                    tol: 1e-10,
                    max_iter: 500,
                };
                let o1 = solve_normal(&mut op, &pb, &mut p1, &mut u1, &mut ws, false);
                for fft in [0.0, f64::INFINITY] {
                    let mut pcg = NormalPcg::new(&k, &kb, fft);
                    let (mut p2, mut u2) = (vec![0.0; nn], vec![0.0; nn]);
                    let o2 = pcg.solve(&pb, &mut p2, &mut u2, true);
                    assert!(o1.converged && o2.converged);
                    let sum: f64 = p1.iter().sum();
                    let diff: f64 = p1.iter().zip(&p2).map(|(a, b)| (a - b).abs()).sum();
                    assert!(
                        diff < 1e-8 * sum,
                        "n {n} {cond:?}: L1 difference {}",
                        diff / sum
                    );
                    assert!((o1.approach - o2.approach).abs() < 1e-8 * o1.approach.abs());
                    let umax = u1.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
                    for (a, b) in u1.iter().zip(&u2) {
                        assert!((a - b).abs() < 1e-8 * umax);
                    }
                    assert!(
                        2 * o2.iterations <= o1.iterations,
                        "n {n} {cond:?}: {} vs {} iterations",
                        o2.iterations,
                        o1.iterations
                    );
                }
            }
        }
    }
}
