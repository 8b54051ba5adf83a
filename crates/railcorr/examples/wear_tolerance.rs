//! The wear loop's contact settings chosen by measurement: the same passage (the
//! dynamics restarted from the state saved before the zone, so bitwise the same loads and
//! creepages every time, on an unworn surface) solved with each tolerance of both problems and
//! with the previous solver path (line Gauss-Seidel, the same-run baseline), against the
//! reference tolerance 1e-8: the wear of each wheel and its variation along the rail.
//!
//! `cargo run --release -p railcorr --example wear_tolerance -- [zone_length m] [lead_in m]
//! [grid_ny] [tolerances, comma separated]` (defaults 0.2, 2, 41, "1e-6,1e-5,1e-4,1e-3").
//!
//! Per row: solve time per solve (summed over the threads), the wear's largest difference from
//! the reference (normal depth, over the largest depth of the wheel), and the largest
//! difference of the wear per unit length along the rail (integrated across the head) over its
//! peak-to-trough range, which is what the evolution accumulates (the undulation).

use railcorr::rolling_contact::{Settings, SolverPath};
use railcorr::surface::rail_surface::RailSurface;
use railcorr::wear::evolution::{Evolution, EvolutionOptions, PassageWear};
use railcorr::Scenario;

fn line(pw: &PassageWear, e: &Evolution, wheel: usize) -> Vec<f64> {
    let g = &e.surface().grid;
    let f = &pw.wear_by_wheel[wheel];
    (0..g.nx)
        .map(|i| {
            (0..g.ny)
                .map(|j| f[i * g.ny + j] * g.cell_area(j) / g.dx)
                .sum()
        })
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let num = |k: usize, d: f64| args.get(k).and_then(|a| a.parse().ok()).unwrap_or(d);
    let (zone, lead_in, ny) = (num(0, 0.2), num(1, 2.0), num(2, 41.0) as usize);
    let tols: Vec<f64> = args
        .get(3)
        .map(|a| a.split(',').filter_map(|t| t.parse().ok()).collect())
        .unwrap_or_else(|| vec![1e-6, 1e-5, 1e-4, 1e-3]);
    let mut sc = Scenario::default();
    sc.wear.zone_length = zone;
    sc.contact.grid_ny = ny;
    let mut opts = EvolutionOptions::default();
    let lt = sc.vehicle.half_wheelbase;
    opts.passage.start = Some(sc.curve.tangent_length + sc.wear.zone_start - lt - lead_in);
    let mut e = match Evolution::new(&sc, opts) {
        Ok(e) => e,
        Err(err) => {
            eprintln!("{}", err.message);
            std::process::exit(1);
        }
    };
    let fresh = RailSurface::new(e.surface().grid.clone());
    let base = e.params.settings;
    let run = |e: &mut Evolution, s: Settings| {
        e.params.settings = s;
        e.set_surface(fresh.clone());
        match e.run_passage(&mut |_, _| true) {
            Ok(p) => p,
            Err(err) => {
                eprintln!("{}", err.message);
                std::process::exit(1);
            }
        }
    };
    let with_tol = |t: f64| Settings {
        tol_normal: t,
        tol_tangential: t,
        ..base
    };
    let reference = run(&mut e, with_tol(1e-8));
    let ref_lines: Vec<Vec<f64>> = (0..4).map(|w| line(&reference, &e, w)).collect();
    println!(
        "zone {zone} m, grid 21 x {ny}; reference tol 1e-8: {} solves, {:.2} ms per solve, {:.1} / {:.1} iterations per solve",
        reference.solves,
        1e3 * reference.wear_seconds / reference.solves as f64,
        reference.iterations[0] as f64 / reference.solves as f64,
        reference.iterations[1] as f64 / reference.solves as f64
    );
    println!(
        "| solver, tolerance | ms per solve | normal / tangential iterations per solve | max |dw| / max w (wheels 1-4) | max |d line| / line range (wheels 1-4) |"
    );
    println!("|---|---|---|---|---|");
    let mut rows: Vec<(String, Settings)> = tols
        .iter()
        .map(|&t| (format!("CG {t:e}"), with_tol(t)))
        .collect();
    rows.push((
        "line GS 1e-6".into(),
        Settings {
            solver: SolverPath::LineGaussSeidel,
            ..with_tol(1e-6)
        },
    ));
    for (name, s) in rows {
        let p = run(&mut e, s);
        let mut dw = Vec::new();
        let mut dl = Vec::new();
        for w in 0..4 {
            let (a, b) = (&p.wear_by_wheel[w], &reference.wear_by_wheel[w]);
            let peak = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let d = a
                .iter()
                .zip(b)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            dw.push(d / peak);
            let la = line(&p, &e, w);
            let lr = &ref_lines[w];
            // The range over the zone's interior (the ends carry the entry transient).
            let n = lr.len();
            let inner = n / 10..n - n / 10;
            let hi = lr[inner.clone()].iter().fold(f64::MIN, |m, v| m.max(*v));
            let lo = lr[inner.clone()].iter().fold(f64::MAX, |m, v| m.min(*v));
            let d = inner.map(|i| (la[i] - lr[i]).abs()).fold(0.0f64, f64::max);
            dl.push(d / (hi - lo));
        }
        let f = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:.1e}"))
                .collect::<Vec<_>>()
                .join(" / ")
        };
        println!(
            "| {name} | {:.2} | {:.1} / {:.1} | {} | {} |",
            1e3 * p.wear_seconds / p.solves as f64,
            p.iterations[0] as f64 / p.solves as f64,
            p.iterations[1] as f64 / p.solves as f64,
            f(&dw),
            f(&dl)
        );
    }
}
