//! Evolution study: wall time of a first passage (from the start, saving the pre-zone state) and
//! of a later passage (restarted before the wear zone), against a baseline measured in the same
//! run (a 40 kflop dot product, as the passage bench), on the default scenario (S1002/UIC60,
//! zone 90 m into the curve, 3.2 m). Plain timing (a passage is seconds to minutes).
//!
//! `cargo bench -p railcorr --bench evolution [-- passages grid_ny zone_length]`

use railcorr::evolution::{Evolution, EvolutionOptions};
use railcorr::Scenario;
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let passages = args.first().copied().unwrap_or(2.0) as usize;
    let mut sc = Scenario::default();
    if let Some(&ny) = args.get(1) {
        sc.contact.grid_ny = ny as usize;
    }
    if let Some(&l) = args.get(2) {
        sc.wear.zone_length = l;
    }
    let pd: Vec<f64> = (0..20_000).map(|i| (i as f64).sin()).collect();
    let qd: Vec<f64> = (0..20_000).map(|i| (i as f64).cos()).collect();
    let reps = 20_000;
    let t0 = Instant::now();
    let mut sink = 0.0;
    for _ in 0..reps {
        sink += black_box(&pd)
            .iter()
            .zip(black_box(&qd))
            .map(|(a, b)| a * b)
            .sum::<f64>();
    }
    black_box(sink);
    let base = t0.elapsed().as_secs_f64() / reps as f64;
    let t = Instant::now();
    let mut e = match Evolution::new(&sc, EvolutionOptions::default()) {
        Ok(e) => e,
        Err(err) => {
            eprintln!("{}", err.message);
            return;
        }
    };
    let setup = t.elapsed().as_secs_f64();
    println!("set-up {setup:.2} s; baseline {:.2} us", base * 1e6);
    for _ in 0..passages {
        let t = Instant::now();
        match e.run_passage(&mut |_, _| true) {
            Ok(p) => {
                let w = t.elapsed().as_secs_f64();
                println!(
                    "passage {} ({}): {w:.1} s = {:.3e} baselines; {} solves, {:.1} s of solves (both threads' wall time), {:.2} ms per solve",
                    p.passage,
                    if p.reused { "later, reused" } else { "first" },
                    w / base,
                    p.solves,
                    p.wear_seconds,
                    1e3 * p.wear_seconds / p.solves.max(1) as f64
                );
            }
            Err(err) => {
                eprintln!("{}", err.message);
                return;
            }
        }
    }
}
