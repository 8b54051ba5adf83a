//! The wear loop's contact cost: a transient sequence over a corrugated gap whose
//! phase moves with every step, as the wear loop solves it (each step warm-started from the
//! previous one, the gap changing every step, spin, partial slip).
//!
//! Case (the issue's, plus spin): Hertzian gap a = 6 mm, b = 5 mm plus a 0.01 mm deep (peak to
//! trough) corrugation of wavelength 30 mm fixed on the rail, so that in the contact frame it
//! moves back by the rolling step 0.8 mm at every step; N = 56 kN, creepages (3e-4, 6e-4,
//! 0.3 1/m), f = 0.3, G = 78.125 GPa, nu = 0.3; the paper's 16.8 mm square potential contact
//! area in n x n elements (n = 21, 41, 81); relative tolerance 1e-6 and 1e-8 for both problems;
//! one thread. 20 steps from rest are run first, then the timed steps (100 by default).
//!
//! Same-run baselines: (1) each solver path of `Settings::solver` on the same sequence (the old
//! path is kept selectable), alternated; (2) a dense 441 x 441 matrix-vector product.
//!
//! Run: `cargo bench -p railcorr --bench contact_wear_sequence`; environment:
//! `RAILCORR_STEPS` (timed steps, default 100), `RAILCORR_GRIDS` (e.g. "21,41"),
//! `RAILCORR_TOLS` (e.g. "1e-6"), `RAILCORR_ROUNDS` (interleaved rounds per configuration,
//! the fastest reported; default 3), `RAILCORR_NEW_ONLY` (skip the old path),
//! `RAILCORR_FFT_COSTS` (e.g. "10,3": the default path again with these
//! `Settings::fft_cost`, the switch between the direct and the FFT products).

use criterion::black_box;
use railcorr::rolling_contact::*;
use std::time::Instant;

const G: f64 = 78.125e9;
const NU: f64 = 0.3;
const LOAD: f64 = 56e3;
const A: f64 = 6e-3;
const B: f64 = 5e-3;
const CREEP: [f64; 3] = [3e-4, 6e-4, 0.3];
const STEP: f64 = 0.8e-3;
const DEPTH: f64 = 0.01e-3;
const WAVELENGTH: f64 = 30e-3;
const WARMUP: usize = 20;

fn env_list<T: std::str::FromStr + Clone>(name: &str, default: &[T]) -> Vec<T> {
    match std::env::var(name) {
        Ok(v) => v.split(',').filter_map(|s| s.trim().parse().ok()).collect(),
        Err(_) => default.to_vec(),
    }
}

/// The gap of step k: Hertz + corrugation whose phase moved by k rolling steps (m).
fn gap(grid: &Grid, hertz: &[f64], k: usize, out: &mut [f64]) {
    let s = k as f64 * STEP;
    for j in 0..grid.ny {
        for i in 0..grid.nx {
            let x = grid.x(i) + s;
            out[j * grid.nx + i] = hertz[j * grid.nx + i]
                + 0.5 * DEPTH * (1.0 - (2.0 * std::f64::consts::PI * x / WAVELENGTH).cos());
        }
    }
}

struct Run {
    ms_per_step: f64,
    normal_it: f64,
    tangential_it: f64,
    converged: bool,
    forces: Vec<[f64; 3]>,
    work: Vec<f64>,
}

fn run(
    n: usize,
    tol: f64,
    solver: SolverPath,
    extrapolate: bool,
    fft_cost: f64,
    steps: usize,
) -> Run {
    let d = 16.8e-3 / n as f64;
    let grid = Grid::centred(n, n, d, d);
    let m = Material::identical(G, NU);
    let hertz = grid.hertz_gap(A, B, &m, LOAD).unwrap();
    let settings = Settings {
        tol_normal: tol,
        tol_tangential: tol,
        displacements: false,
        solver,
        extrapolate,
        fft_cost,
        ..Settings::default()
    };
    let mut s = ContactSolver::new(grid, m, settings).unwrap();
    let mut h = vec![0.0; grid.len()];
    let mut prev = ContactSolution::for_grid(&grid);
    let mut out = ContactSolution::for_grid(&grid);
    let motion = Motion::Transient {
        creepage: CREEP,
        rolling_step: STEP,
    };
    let mut first = true;
    let mut total = 0.0;
    let (mut itn, mut itt) = (0usize, 0usize);
    let mut converged = true;
    let mut forces = Vec::with_capacity(steps);
    let mut work = Vec::with_capacity(steps);
    for k in 0..WARMUP + steps {
        gap(&grid, &hertz, k, &mut h);
        let pb = ContactProblem {
            gap: &h,
            normal: NormalCondition::Load(LOAD),
            motion,
            friction: Friction::constant(0.3),
            method: Method::Kalker,
            ellipse: None,
        };
        let t = Instant::now();
        s.solve(&pb, if first { None } else { Some(&prev) }, &mut out)
            .unwrap();
        let dt = t.elapsed().as_secs_f64();
        first = false;
        if k >= WARMUP {
            total += dt;
            itn += out.iterations_normal;
            itt += out.iterations_tangential;
            converged &= out.converged;
            forces.push(out.force);
            work.push(out.frictional_work_total);
        }
        std::mem::swap(&mut prev, &mut out);
    }
    black_box(&prev);
    Run {
        ms_per_step: total / steps as f64 * 1e3,
        normal_it: itn as f64 / steps as f64,
        tangential_it: itt as f64 / steps as f64,
        converged,
        forces,
        work,
    }
}

fn main() {
    let steps: usize = std::env::var("RAILCORR_STEPS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100);
    let grids: Vec<usize> = env_list("RAILCORR_GRIDS", &[21, 41, 81]);
    let tols: Vec<f64> = env_list("RAILCORR_TOLS", &[1e-6, 1e-8]);
    let nb = 441;
    let mat: Vec<f64> = (0..nb * nb)
        .map(|k| 1.0 / (1.0 + (k % 97) as f64))
        .collect();
    let v: Vec<f64> = (0..nb).map(|k| k as f64).collect();
    let mut w = vec![0.0; nb];
    let t = Instant::now();
    for _ in 0..200 {
        for (i, wi) in w.iter_mut().enumerate() {
            *wi = mat[i * nb..(i + 1) * nb]
                .iter()
                .zip(&v)
                .map(|(a, b)| a * b)
                .sum();
        }
        black_box(&w);
    }
    let base = t.elapsed().as_secs_f64() / 200.0;
    println!("baseline dense 441x441 matvec: {:.1} us", base * 1e6);
    println!(
        "| grid | tol | path | ms/step | normal it./step | tangential it./step | converged | \
         step / baseline | max |dF|/(fN) vs first path | max rel. d(work) |"
    );
    // the old path first (the reference), then the new one without and with the extrapolated
    // warm start
    let fft = Settings::default().fft_cost;
    let mut paths: Vec<(String, SolverPath, bool, f64)> = vec![
        (
            "old (line Gauss-Seidel)".into(),
            SolverPath::LineGaussSeidel,
            false,
            fft,
        ),
        (
            "new, warm start p'".into(),
            SolverPath::ConjugateGradient,
            false,
            fft,
        ),
        (
            "new (default)".into(),
            SolverPath::ConjugateGradient,
            true,
            fft,
        ),
    ];
    // RAILCORR_NEW_ONLY: skip the old path (quick growth measurements; the ratio columns are
    // then against the first new configuration)
    if std::env::var("RAILCORR_NEW_ONLY").is_ok() {
        paths.remove(0);
    }
    // RAILCORR_FFT_COSTS: the default path again with other switches between the direct and
    // the FFT products (Settings::fft_cost), in the same run
    for c in env_list("RAILCORR_FFT_COSTS", &[]) {
        paths.push((
            format!("new, fft_cost {c}"),
            SolverPath::ConjugateGradient,
            true,
            c,
        ));
    }
    // rounds: each configuration is run `rounds` times, the rounds interleaved, and its
    // fastest round is reported (the machine is shared: the minimum is the least disturbed
    // estimate of each configuration's own cost, and interleaving exposes all of them to the
    // same load)
    let rounds: usize = std::env::var("RAILCORR_ROUNDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3);
    let mut newest: Vec<(usize, f64, f64)> = Vec::new();
    for &n in &grids {
        for &tol in &tols {
            let mut best: Vec<Option<Run>> = paths.iter().map(|_| None).collect();
            for _ in 0..rounds {
                for (slot, (_, path, extrapolate, fft_cost)) in best.iter_mut().zip(&paths) {
                    let r = run(n, tol, *path, *extrapolate, *fft_cost, steps);
                    if slot.as_ref().is_none_or(|b| r.ms_per_step < b.ms_per_step) {
                        *slot = Some(r);
                    }
                }
            }
            let best: Vec<Run> = best.into_iter().map(|r| r.expect("one round")).collect();
            let r0 = &best[0];
            for ((label, _, _, _), r) in paths.iter().zip(&best) {
                let mut df: f64 = 0.0;
                let mut dw: f64 = 0.0;
                for (a, b) in r.forces.iter().zip(&r0.forces) {
                    df = df.max((a[0] - b[0]).abs()).max((a[1] - b[1]).abs());
                }
                for (a, b) in r.work.iter().zip(&r0.work) {
                    dw = dw.max((a - b).abs() / b.abs().max(1e-300));
                }
                println!(
                    "| {n}x{n} | {tol:.0e} | {label} | {:.3} | {:.1} | {:.1} | {} | {:.1} | \
                     {:.1e} | {:.1e} |",
                    r.ms_per_step,
                    r.normal_it,
                    r.tangential_it,
                    r.converged,
                    r.ms_per_step * 1e-3 / base,
                    df / (0.3 * LOAD),
                    dw
                );
            }
            for ((label, _, _, _), r) in paths.iter().zip(&best).skip(1) {
                println!(
                    "speed-up {n}x{n} tol {tol:.0e}: old / {label} = {:.2}",
                    r0.ms_per_step / r.ms_per_step
                );
            }
            let default = paths
                .iter()
                .position(|p| p.0 == "new (default)")
                .expect("the default path");
            newest.push((n, tol, best[default].ms_per_step));
        }
    }
    // growth of the default path's step with the grid (aim: 81 x 81 <= 30 x 21 x 21)
    for &(n, tol, ms) in &newest {
        if let Some(&(n0, _, ms0)) = newest.iter().find(|(m, t, _)| *m == grids[0] && *t == tol) {
            if n != n0 {
                println!(
                    "growth new (default) tol {tol:.0e}: {n}x{n} / {n0}x{n0} = {:.1}",
                    ms / ms0
                );
            }
        }
    }
}
