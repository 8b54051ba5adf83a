//! Cost of one call of each tangential-force model of the dynamics (`contact.creep_model`):
//! Shen–Hedrick–Elkins (the baseline, the paper's model), FASTSIM (`Fastsim::MX` x
//! `Fastsim::MY` elements) and the Kalker table (4-D cubic lookup), at three patches of the
//! default passage — tread (a/b 2, small spin), gauge corner (a/b 2.7, spin 1 1/m, saturated)
//! and flange (a/b 23, spin 1.9 1/m) — cycling through them with slightly varied creepages, as
//! the time loop calls them. The table is read from the cache ($RAILCORR_CACHE or
//! ~/.cache/railcorr), built first if absent. Run: `cargo bench -p railcorr --bench
//! creep_forces` (criterion, then a plain timing loop with the ratios to SHE in the same run).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use railcorr::creep::fastsim::Fastsim;
use railcorr::creep::{CreepForceLaw, CreepModel, CreepPatch};
use railcorr::rolling_contact::hertz::kalker_coefficients;
use std::time::Instant;

const G: f64 = 7.8125e10;
const MU: f64 = 0.3;

/// One patch: creepages xi, eta (-), phi (1/m), N (N), a, b (m), Kalker's C at a/b.
type Patch = (f64, f64, f64, f64, f64, f64, [f64; 4]);

/// The three patches.
fn patches() -> Vec<Patch> {
    let p = |xi, eta, phi, n: f64, au: f64, bu: f64| {
        let (a, b) = (au * n.cbrt(), bu * n.cbrt());
        let c = kalker_coefficients((a / b).clamp(0.1, 10.0), 0.3).unwrap();
        (xi, eta, phi, n, a, b, c)
    };
    vec![
        p(1.0e-3, -5.0e-4, 0.02, 5.6e4, 1.70e-4, 8.6e-5),
        p(-2.7e-3, 5.0e-3, 1.06, 6.26e4, 1.897e-4, 7.16e-5),
        p(-1.0e-3, 1.7e-2, 1.94, 1.12e4, 3.30e-4, 1.43e-5),
    ]
}

fn models() -> Vec<(&'static str, CreepModel)> {
    let t = Instant::now();
    let table = CreepModel::from_name("kalker-table", 0.3).expect("kalker table");
    eprintln!(
        "kalker-table ready in {:.2} s: {}",
        t.elapsed().as_secs_f64(),
        table.describe()
    );
    vec![
        ("shen-hedrick-elkins", CreepModel::ShenHedrickElkins),
        (
            "fastsim",
            CreepModel::Fastsim(Fastsim::new(Fastsim::MX, Fastsim::MY).unwrap()),
        ),
        ("kalker-table", table),
    ]
}

/// Calls the model `reps` times over the three patches; returns seconds per call.
fn per_call(model: &CreepModel, reps: usize) -> f64 {
    let ps = patches();
    let mut sink = 0.0;
    let t0 = Instant::now();
    for i in 0..reps {
        let (xi, eta, phi, n, a, b, c) = ps[i % 3];
        let d = 1.0 + 1e-6 * (i % 97) as f64;
        let f = model.forces(&CreepPatch {
            creepage: [black_box(xi * d), black_box(eta * d), black_box(phi)],
            normal_load: n,
            semi_axes: [a, b],
            shear_modulus: G,
            kalker: c,
            friction: MU,
        });
        sink += f.fx + f.fy + f.mz;
    }
    let dt = t0.elapsed().as_secs_f64() / reps as f64;
    black_box(sink);
    dt
}

fn bench(c: &mut Criterion) {
    let models = models();
    let ps = patches();
    for (name, m) in &models {
        let mut i = 0usize;
        c.bench_function(&format!("creep_forces/{name}"), |bch| {
            bch.iter(|| {
                i += 1;
                let (xi, eta, phi, n, a, b, cc) = ps[i % 3];
                black_box(m.forces(&CreepPatch {
                    creepage: [black_box(xi), eta, phi],
                    normal_load: n,
                    semi_axes: [a, b],
                    shear_modulus: G,
                    kalker: cc,
                    friction: MU,
                }))
            })
        });
    }
    // plain loop, same run: SHE first as the baseline, each model twice to see the noise
    let reps = 200_000;
    let mut she = per_call(&models[0].1, reps);
    for round in 0..2 {
        for (name, m) in &models {
            let t = per_call(m, reps);
            if *name == "shen-hedrick-elkins" {
                she = t;
            }
            println!(
                "round {round}: {name}: {:.1} ns per call ({:.1} x SHE); 8 patches per step: \
                 {:.2} us per step",
                t * 1e9,
                t / she,
                8.0 * t * 1e6
            );
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
