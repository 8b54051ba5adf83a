//! Evolution study: wall time of a first passage (from the start, saving the pre-zone state) and
//! of a later passage (restarted before the wear zone), against a baseline measured in the same
//! run (a 40 kflop dot product, as the passage bench), on the default scenario (S1002/UIC60,
//! zone 90 m into the curve, 3.2 m). Plain timing (a passage is seconds to minutes).
//!
//! `cargo bench -p railcorr --bench evolution [-- passages grid_ny zone_length lead_in]`
//! (`lead_in`, m: start the first passage with the leading wheelset this far before the zone
//! instead of at the start of the alignment; a quick first passage for profiling the later
//! ones).

use railcorr::wear::evolution::{Evolution, EvolutionOptions};
use railcorr::Scenario;
use std::hint::black_box;
use std::time::Instant;

/// CPU time of the whole process (all threads), s, from /proc/self/stat (utime + stime in
/// clock ticks of 1/100 s); NaN where not available.
fn process_cpu() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return f64::NAN;
    };
    // Fields after the command name (in parentheses): state is field 3, utime 14, stime 15.
    let rest = stat.rsplit_once(')').map_or("", |r| r.1);
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |k: usize| {
        f.get(k)
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(f64::NAN)
    };
    (tick(11) + tick(12)) / 100.0
}

/// CPU time of the calling thread, s, from /proc/thread-self/schedstat (ns on the CPU).
fn thread_cpu() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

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
    let mut opts = EvolutionOptions::default();
    if let Some(&d) = args.get(3) {
        let lt = sc.vehicle.half_wheelbase;
        opts.passage.start = Some(sc.curve.tangent_length + sc.wear.zone_start - lt - d);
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
    let mut e = match Evolution::new(&sc, opts) {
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
        let (c0, m0) = (process_cpu(), thread_cpu());
        match e.run_passage(&mut |_, _| true) {
            Ok(p) => {
                let w = t.elapsed().as_secs_f64();
                // CPU: this thread runs the dynamics, rayon's the solves.
                let (cpu, main_cpu) = (process_cpu() - c0, thread_cpu() - m0);
                let solve_cpu = cpu - main_cpu;
                // Mean elements in contact per solve and the share of patches solved per step.
                let g = &e.params.grid;
                let (mut elems, mut n) = (0.0, 0usize);
                for (a, t) in p.zone.contact_area.iter().zip(&p.zone.time) {
                    if t.is_finite() && *a > 0.0 {
                        elems += a / (g.dx * g.dy);
                        n += 1;
                    }
                }
                println!(
                    "passage {} ({}): {w:.1} s = {:.3e} baselines; dynamics {:.1} s ({} steps); {} solves ({} sequence starts), {:.1} s of solves summed over the threads = {:.2} ms per solve, {:.0} elements in contact per solve",
                    p.passage,
                    if p.reused { "later, reused" } else { "first" },
                    w / base,
                    p.dynamics_seconds,
                    p.record.steps,
                    p.solves,
                    p.starts,
                    p.wear_seconds,
                    1e3 * p.wear_seconds / p.solves.max(1) as f64,
                    elems / n.max(1) as f64,
                );
                println!(
                    "  CPU {cpu:.1} s: dynamics (this thread) {main_cpu:.1} s, solves (rayon's threads) {solve_cpu:.1} s = {:.2} ms per solve; {:.1} / {:.1} normal / tangential iterations per solve; wall on two free cores at least max(dynamics, CPU / 2) = {:.1} s",
                    1e3 * solve_cpu / p.solves.max(1) as f64,
                    p.iterations[0] as f64 / p.solves.max(1) as f64,
                    p.iterations[1] as f64 / p.solves.max(1) as f64,
                    main_cpu.max(0.5 * cpu),
                );
            }
            Err(err) => {
                eprintln!("{}", err.message);
                return;
            }
        }
    }
}
