//! Vehicle model: time of one evaluation of the 18 accelerations (the time loop's vehicle cost
//! per step) and of the alignment at the four bodies, against a baseline measured in the same
//! run (an 18 x 18 dense matrix–vector product, the cost of a linear vehicle model written as
//! a matrix), so that figures from a noisy shared machine can be compared as ratios.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use railcorr::track::alignment::Alignment;
use railcorr::vehicle::Vehicle;
use railcorr::Scenario;

fn bench(c: &mut Criterion) {
    let sc = Scenario::default();
    let veh = Vehicle::new(&sc).expect("default vehicle");
    let al = Alignment::from_scenario(&sc).expect("default alignment");
    let mut x = [0.0; 18];
    let mut v = [0.0; 18];
    for k in 0..18 {
        x[k] = 1e-4 * (k as f64 + 1.0);
        v[k] = 1e-3 * (k as f64 - 9.0);
    }
    let wheels = veh.nominal_wheel_forces([veh.static_wheel_load(); 4]);
    let bodies = al.bodies(50.0, veh.half_wheelbase());
    let mut acc = [0.0; 18];
    c.bench_function("baseline_matvec_18x18", |b| {
        let m: Vec<f64> = (0..324).map(|i| (i as f64).sin()).collect();
        let mut y = [0.0; 18];
        b.iter(|| {
            let xx = black_box(&x);
            for r in 0..18 {
                let mut s = 0.0;
                for k in 0..18 {
                    s += m[r * 18 + k] * xx[k];
                }
                y[r] = s;
            }
            black_box(y[17])
        })
    });
    c.bench_function("vehicle_accelerations", |b| {
        b.iter(|| {
            veh.accelerations(
                black_box(&x),
                black_box(&v),
                black_box(&bodies),
                black_box(&wheels),
                &mut acc,
            );
            black_box(acc[17])
        })
    });
    let mut s = 40.0;
    c.bench_function("alignment_bodies", |b| {
        b.iter(|| {
            s = if s > 150.0 { 40.0 } else { s + 0.0889 };
            black_box(al.bodies(black_box(s), 1.2))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
