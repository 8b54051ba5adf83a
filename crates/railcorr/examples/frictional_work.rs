//! The frictional-work study of docs/validation.md ("Frictional work"): a transient sequence
//! over a corrugated gap (Hertz a = 6 mm, b = 5 mm under N = 56 kN, plus a 0.01 mm deep, 30 mm
//! cosine moving with the rail; xi = 3e-4, eta = 6e-4, f = 0.3; rolling steps of one element),
//! by both definitions of the work of a step:
//! - "paper": Eq. 26, |S . p| with the present traction (as CONTACT);
//! - "trapezoidal": the solver's `frictional_work`, |S . (p + p')/2|, p' the traction of the same
//!   particle at the previous step, with the particles that leave the contact in the step.
//!
//! Against the creep-force work -(Fx xi + Fy eta) dq, and refined dx = dq = 0.8, 0.4, 0.2 mm
//! over the same potential area and rolled distance.
//!
//! `cargo run --release -p railcorr --example frictional_work [-- 0.8 0.4 0.2]`

use railcorr::rolling_contact::{
    ContactProblem, ContactSolution, ContactSolver, Friction, Grid, Material, Method, Motion,
    NormalCondition, Settings,
};
use std::f64::consts::PI;

struct Study {
    dx: f64,
    steps: usize,
    /// Per-step means over the second half: paper, trapezoidal, creep-force work (J/step).
    paper: f64,
    trap: f64,
    creep: f64,
    /// Accumulated work per unit rail length (J/m) at rail positions (m).
    x: Vec<f64>,
    w_paper: Vec<f64>,
    w_trap: Vec<f64>,
}

fn run(dx: f64, length: f64, rest: bool) -> Study {
    let side = 16.8e-3;
    let n = (side / dx).round() as usize;
    let grid = Grid::centred(n, n, dx, dx);
    let mat = Material::identical(7.8125e10, 0.3);
    let settings = Settings {
        tol_normal: 1e-8,
        tol_tangential: 1e-8,
        displacements: false,
        ..Settings::default()
    };
    let mut solver = ContactSolver::new(grid, mat, settings).unwrap();
    let load = 56e3;
    let hertz = grid.hertz_gap(6e-3, 5e-3, &mat, load).unwrap();
    let (depth, wl) = (1e-5, 30e-3);
    let creep = [3e-4, 6e-4, 0.0];
    let steps = (length / dx).round() as usize;
    let mut gap = vec![0.0; grid.len()];
    let mut sol = [
        ContactSolution::for_grid(&grid),
        ContactSolution::for_grid(&grid),
    ];
    // Rail positions: element centres X = X_n + x_i, on a grid of dx.
    let nrail = steps + n + 1;
    let x0 = grid.x(0);
    let (mut w_paper, mut w_trap) = (vec![0.0; nrail], vec![0.0; nrail]);
    let (mut sp, mut st, mut sc, mut cnt) = (0.0, 0.0, 0.0, 0);
    let area = dx * dx;
    for step in 0..steps {
        let xn = step as f64 * dx;
        for j in 0..grid.ny {
            for i in 0..grid.nx {
                let k = j * grid.nx + i;
                let xr = xn + grid.x(i);
                gap[k] = hertz[k] + 0.5 * depth * (1.0 - (2.0 * PI * xr / wl).cos());
            }
        }
        let pb = ContactProblem {
            gap: &gap,
            normal: NormalCondition::Load(load),
            motion: if step == 0 && !rest {
                Motion::Steady { creepage: creep }
            } else {
                Motion::Transient {
                    creepage: creep,
                    rolling_step: dx,
                }
            },
            friction: Friction::constant(0.3),
            method: Method::Kalker,
            ellipse: None,
        };
        let (a, b) = sol.split_at_mut(1);
        let (prev, out) = if step % 2 == 1 {
            (&a[0], &mut b[0])
        } else {
            (&b[0], &mut a[0])
        };
        solver
            .solve(&pb, if step == 0 { None } else { Some(prev) }, out)
            .unwrap();
        if step == 0 && !rest {
            continue;
        }
        let (mut wp, mut wt) = (0.0, 0.0);
        for j in 0..grid.ny {
            for i in 0..grid.nx {
                let k = j * grid.nx + i;
                let p = (out.shift_x[k] * out.traction_x[k] + out.shift_y[k] * out.traction_y[k])
                    .abs()
                    * area;
                let t = out.frictional_work[k] * area;
                wp += p;
                wt += t;
                // Rail position index of element i at this step.
                let r = step + i;
                w_paper[r] += p / dx;
                w_trap[r] += t / dx;
            }
        }
        let wc = -(out.force[0] * creep[0] + out.force[1] * creep[1]) * dx;
        if rest || step >= steps / 2 {
            sp += wp;
            st += wt;
            sc += wc;
            cnt += 1;
        }
    }
    let x = (0..nrail).map(|r| x0 + r as f64 * dx).collect();
    let c = cnt as f64;
    Study {
        dx,
        steps,
        paper: sp / c,
        trap: st / c,
        creep: sc / c,
        x,
        w_paper,
        w_trap,
    }
}

/// Mean, relative amplitude and phase (deg, + = after the gap's cosine, i.e. the maximum at
/// larger x than the gap's maximum) of the 30 mm harmonic over [a, b] (least squares).
fn harmonic(x: &[f64], w: &[f64], a: f64, b: f64, wl: f64) -> (f64, f64, f64) {
    // Fit w = m + c cos(kx) + s sin(kx).
    let k = 2.0 * PI / wl;
    let mut ata = [[0.0; 3]; 3];
    let mut atb = [0.0; 3];
    for (&xi, &wi) in x.iter().zip(w) {
        if xi < a || xi > b {
            continue;
        }
        let r = [1.0, (k * xi).cos(), (k * xi).sin()];
        for p in 0..3 {
            for q in 0..3 {
                ata[p][q] += r[p] * r[q];
            }
            atb[p] += r[p] * wi;
        }
    }
    // Solve 3x3 by Cramer.
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&ata);
    let mut sol = [0.0; 3];
    for c in 0..3 {
        let mut m = ata;
        for r in 0..3 {
            m[r][c] = atb[r];
        }
        sol[c] = det(&m) / d;
    }
    let (m, c, s) = (sol[0], sol[1], sol[2]);
    // The gap's depth is 1 - cos(kx): its maximum where cos = -1. Wear maximum where
    // c cos + s sin is largest: at phase atan2(s, c); relative to the gap's maximum at pi.
    let amp = (c * c + s * s).sqrt();
    let ph = s.atan2(c);
    let mut after = (ph - PI).to_degrees();
    while after > 180.0 {
        after -= 360.0;
    }
    while after < -180.0 {
        after += 360.0;
    }
    (m, amp / m, after)
}

fn main() {
    // "rest": start from rest (no steady first step) and average over all steps.
    let rest = std::env::args().any(|a| a == "rest");
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let dxs = if args.is_empty() {
        vec![0.8, 0.4]
    } else {
        args
    };
    let length = 80e-3;
    let mut studies = vec![];
    for &d in &dxs {
        let t = std::time::Instant::now();
        let s = run(d * 1e-3, if rest { 80e-3 } else { length }, rest);
        eprintln!(
            "dx = {d} mm: {} steps in {:.1} s",
            s.steps,
            t.elapsed().as_secs_f64()
        );
        studies.push(s);
    }
    println!("| dx = dq (mm) | steps | |S.p| (paper) J/step | trapezoidal J/step | creep-force work J/step | paper / creep | trapezoidal / creep | 30 mm harmonic paper (% of mean, phase deg after cos(kx) of the gap) | trapezoidal |");
    println!("|---|---|---|---|---|---|---|---|---|");
    // Same window for all: rail positions fully crossed by the patch in the second part.
    let (a, b) = (30e-3, length - 10e-3);
    for s in &studies {
        // Per 0.8 mm of rolling, to compare across dx.
        let f = 0.8e-3 / s.dx;
        let hp = harmonic(&s.x, &s.w_paper, a, b, 0.03);
        let ht = harmonic(&s.x, &s.w_trap, a, b, 0.03);
        // Phase also given relative to cos(kx) of the gap (the gap's maximum is at cos = -1).
        println!(
            "| {:.1} | {} | {:.4e} | {:.4e} | {:.4e} | {:.3} | {:.3} | {:.1} %, {:+.1} | {:.1} %, {:+.1} |",
            s.dx * 1e3,
            s.steps,
            s.paper * f,
            s.trap * f,
            s.creep * f,
            s.paper / s.creep,
            s.trap / s.creep,
            100.0 * hp.1,
            hp.2 + 180.0,
            100.0 * ht.1,
            ht.2 + 180.0
        );
    }
    // Local convergence: the accumulated work per unit rail length on the finest grid's
    // positions, each coarser one interpolated there; max difference relative to the mean.
    if let Some(fine) = studies.last() {
        for s in &studies[..studies.len() - 1] {
            for (name, wc, wf) in [
                ("paper", &s.w_paper, &fine.w_paper),
                ("trapezoidal", &s.w_trap, &fine.w_trap),
            ] {
                let (mut dmax, mut mean, mut cnt) = (0.0f64, 0.0, 0);
                for (r, &xf) in fine.x.iter().enumerate() {
                    if xf < a || xf > b {
                        continue;
                    }
                    let u = (xf - s.x[0]) / s.dx;
                    let i = u.floor() as usize;
                    let t = u - i as f64;
                    let v = wc[i] * (1.0 - t) + wc[i + 1] * t;
                    dmax = dmax.max((v - wf[r]).abs());
                    mean += wf[r];
                    cnt += 1;
                }
                mean /= cnt as f64;
                println!(
                    "local work {name}: dx {:.1} mm vs {:.1} mm: max difference {:.2} % of the mean ({:.4e} J/m)",
                    s.dx * 1e3,
                    fine.dx * 1e3,
                    100.0 * dmax / mean,
                    mean
                );
            }
        }
    }
}
