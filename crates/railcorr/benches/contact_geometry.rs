//! Contact geometry: time of one table lookup (the time loop's cost per wheelset and step)
//! against the direct rigid-contact solution it replaces, and against a baseline measured in
//! the same run (summing 72 doubles, the data a lookup moves), so that figures from a noisy
//! shared machine can be compared as ratios.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use railcorr::geometry::contact_geometry::{ContactTable, WheelsetContact, WheelsetGeometry};
use railcorr::Scenario;

fn bench(c: &mut Criterion) {
    let sc = Scenario::default();
    let geo = WheelsetGeometry::from_scenario(&sc).expect("default scenario geometry");
    let t0 = std::time::Instant::now();
    let table = ContactTable::new(&geo, 12e-3, 241, 0.02, 9).expect("table");
    println!(
        "contact table 241 x 9 built in {:.2} s",
        t0.elapsed().as_secs_f64()
    );
    let mut out = WheelsetContact::default();
    let mut k = 0u64;
    c.bench_function("contact_table_lookup", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let y = ((k % 997) as f64 / 997.0 - 0.5) * 0.02;
            let psi = ((k % 101) as f64 / 101.0 - 0.5) * 0.03;
            table.lookup(black_box(y), black_box(psi), &mut out);
            black_box(out.right.tread.gap)
        })
    });
    let data: Vec<f64> = (0..72).map(|i| i as f64).collect();
    c.bench_function("baseline_sum_72_doubles", |b| {
        b.iter(|| black_box(&data).iter().sum::<f64>())
    });
    c.bench_function("direct_rigid_contact_solve", |b| {
        b.iter(|| {
            geo.solve(black_box(3.1e-3), black_box(2e-3))
                .expect("solve")
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
