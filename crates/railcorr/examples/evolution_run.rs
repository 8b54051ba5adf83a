//! A few passages of the evolution study of a scenario, with timings and the figures of
//! docs/validation.md ("Wear zone"): wear per wheel, its 30 mm harmonic, stick areas, loads.
//!
//! `cargo run --release -p railcorr --example evolution_run -- [passages] [grid_ny] [cosine2d]`

use railcorr::wear::evolution::{Evolution, EvolutionOptions};
use railcorr::Scenario;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let passages: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(2);
    let mut sc = Scenario::default();
    if let Some(ny) = args.get(1).and_then(|a| a.parse().ok()) {
        sc.contact.grid_ny = ny;
    }
    if args.iter().any(|a| a == "cosine2d") {
        // Preset jin2006-evolution (Eq. 30).
        sc.corrugation.kind = "cosine2d".into();
        sc.corrugation.depth = 5e-6;
    }
    let t = std::time::Instant::now();
    let mut evo = match Evolution::new(&sc, EvolutionOptions::default()) {
        Ok(e) => e,
        Err(e) => {
            eprintln!("{}", e.message);
            std::process::exit(1);
        }
    };
    eprintln!("set-up {:.1} s", t.elapsed().as_secs_f64());
    let wl = sc.corrugation.wavelength;
    for _ in 0..passages {
        let t = std::time::Instant::now();
        let pw = match evo.run_passage(&mut |_, _| true) {
            Ok(p) => p,
            Err(e) => {
                eprintln!("{}", e.message);
                std::process::exit(1);
            }
        };
        let g = &evo.surface().grid;
        println!(
            "passage {} (reused {}): {:.1} s, {} solves in {:.1} s (stepping {:.1} s), mass rail0 {:.4e} rail1 {:.4e} kg (C_w W {:.4e} {:.4e}), max depth change {:.3e} m",
            pw.passage,
            pw.reused,
            t.elapsed().as_secs_f64(),
            pw.solves,
            pw.wear_seconds,
            pw.record.seconds,
            pw.wear_mass[0],
            pw.wear_mass[1],
            pw.work_mass[0],
            pw.work_mass[1],
            pw.max_depth_change
        );
        let nk = pw.zone.nk;
        for w in 0..4 {
            // Wear per unit length along the rail (integral across), its mean and 30 mm harmonic.
            let f = &pw.wear_by_wheel[w];
            let line: Vec<f64> = (0..g.nx)
                .map(|i| {
                    (0..g.ny)
                        .map(|j| f[i * g.ny + j] * g.cell_area(j) / g.dx)
                        .sum()
                })
                .collect();
            let (mut m, mut c, mut s, mut n) = (0.0, 0.0, 0.0, 0.0);
            let (a, b) = (evo.params.zone[0] + 0.05, evo.params.zone[1] - 0.05);
            let mut dmax: f64 = 0.0;
            for i in 0..g.nx {
                let x = g.x(i);
                if x < a || x > b {
                    continue;
                }
                let k = 2.0 * std::f64::consts::PI * (x - sc.curve.tangent_length) / wl;
                m += line[i];
                c += line[i] * k.cos();
                s += line[i] * k.sin();
                n += 1.0;
                for j in 0..g.ny {
                    dmax = dmax.max(f[i * g.ny + j]);
                }
            }
            m /= n;
            let amp = 2.0 * (c * c + s * s).sqrt() / n;
            let (mut stick, mut slip, mut load, mut cnt) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
            for p in [2 * w, 2 * w + 1] {
                for k in 0..nk {
                    let i = p * nk + k;
                    if pw.zone.normal_load[i] > 0.0 {
                        stick += pw.zone.stick_area[i];
                        slip += pw.zone.slip_area[i];
                        load += pw.zone.normal_load[i];
                    }
                }
            }
            for k in 0..nk {
                if pw.zone.normal_load[2 * w * nk + k] > 0.0 {
                    cnt += 1.0;
                }
            }
            let (lo, hi) = (0..nk)
                .map(|k| {
                    pw.zone.normal_load[2 * w * nk + k] + pw.zone.normal_load[(2 * w + 1) * nk + k]
                })
                .filter(|v| *v > 0.0)
                .fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
            println!(
                "  wheel {}: wear/length mean {:.4e} m^2, {:.0} mm harmonic {:.1} % of mean, max depth {:.3e} m; stick/(stick+slip) {:.3}; mean load {:.0} N, range {:.0} N; tread steps {}",
                w + 1,
                m,
                wl * 1e3,
                100.0 * amp / m,
                dmax,
                stick / (stick + slip).max(1e-30),
                load / cnt.max(1.0),
                hi - lo,
                cnt
            );
        }
    }
}
