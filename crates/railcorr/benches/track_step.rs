//! Benchmark of the track's time step (issue: track model): accelerations of the whole track
//! window (20 spans, 100 modes per direction and rail, the paper's) under four moving point
//! loads on each rail, plus the Zhai update. Baseline in the same run: a 40 000-flop dot
//! product (the step's arithmetic is about that), so the ratio says how far the step is from
//! streaming arithmetic on this machine. `cargo bench -p railcorr --bench track_step`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use railcorr::dynamics::integrator::Zhai;
use railcorr::track::{RailLoad, Track};
use railcorr::Scenario;
use std::time::Instant;

fn bench(c: &mut Criterion) {
    let sc = Scenario::default();
    let track = Track::from_scenario(&sc);
    let n = track.n_state();
    let (mut x, mut v) = (vec![0.0; n], vec![0.0; n]);
    let (mut a, mut ap) = (vec![0.0; n], vec![0.0; n]);
    let mut work = track.work();
    let dt = sc.numerics.time_step;
    let z = Zhai::new(dt, 0.5, 0.5);
    let speed = sc.operation.speed;
    let mut step = 0usize;
    let mut loads = [RailLoad::default(); 8];
    let mut run_step = || {
        let t = step as f64 * dt;
        for (j, ld) in loads.iter_mut().enumerate() {
            let rail = j % 2;
            let axle = (j / 2) as f64;
            *ld = RailLoad::at_head(
                &track,
                rail,
                4.0 + 1.2 * axle + (speed * t) % 0.6,
                5e3,
                56e3,
                0.0,
            );
        }
        track.accelerations(&x, &v, &loads, &mut a, &mut work);
        z.step(&mut x, &mut v, &a, if step == 0 { None } else { Some(&ap) });
        std::mem::swap(&mut a, &mut ap);
        step += 1;
    };
    let mut g = c.benchmark_group("track");
    g.bench_function("step_20spans_100modes_8loads", |b| b.iter(&mut run_step));
    let p: Vec<f64> = (0..20_000).map(|i| (i as f64).sin()).collect();
    let q: Vec<f64> = (0..20_000).map(|i| (i as f64).cos()).collect();
    g.bench_function("baseline_dot_40kflop", |b| {
        b.iter(|| {
            black_box(&p)
                .iter()
                .zip(black_box(&q))
                .map(|(a, b)| a * b)
                .sum::<f64>()
        })
    });
    g.finish();

    // Plain figures for docs/performance.md, measured here in the same run.
    let reps = 20_000;
    let t0 = Instant::now();
    for _ in 0..reps {
        run_step();
    }
    let per_step = t0.elapsed().as_secs_f64() / reps as f64;
    let t1 = Instant::now();
    let mut s = 0.0;
    for _ in 0..reps {
        s += black_box(&p)
            .iter()
            .zip(black_box(&q))
            .map(|(a, b)| a * b)
            .sum::<f64>();
    }
    black_box(s);
    let base = t1.elapsed().as_secs_f64() / reps as f64;
    println!(
        "track step: {:.2} us per step, {:.2} s per simulated second at dt = {dt:e} s; \
         baseline 40 kflop dot product {:.2} us; ratio {:.2}",
        per_step * 1e6,
        per_step / dt,
        base * 1e6,
        per_step / base
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
