//! Benchmark of one coupled step of the passage: the coupled accelerations (alignment,
//! rail motion under the wheels, contact table lookups, Eq. 19 normal loads, creepages, SHE,
//! vehicle, track with the moving loads) plus the two Zhai updates, on the paper's track window
//! (20 spans, 100 modes per direction and rail) with the vehicle in the circular curve. Breakdown
//! by part (track, contact geometry, creep forces, vehicle) and a baseline measured in the same
//! run: a 40 000-flop dot product; and the cost per step of a whole run (`Passage::run` over
//! 1.2 m in the circle: the step plus the recording of every output at every step, the
//! anti-alias filter and the window shifts). `cargo bench -p railcorr --bench passage`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use railcorr::creep::she::ShenHedrickElkins;
use railcorr::creep::{CreepForceLaw, CreepPatch};
use railcorr::dynamics::passage::{Passage, PassageOptions};
use railcorr::geometry::contact_geometry::{ContactTable, TableOptions};
use railcorr::track::RailLoad;
use railcorr::vehicle::WheelForce;
use railcorr::Scenario;
use std::time::Instant;

fn time_per<F: FnMut()>(reps: usize, mut f: F) -> f64 {
    let t0 = Instant::now();
    for _ in 0..reps {
        f();
    }
    t0.elapsed().as_secs_f64() / reps as f64
}

fn bench(c: &mut Criterion) {
    let sc = Scenario::default();
    let opts = PassageOptions {
        table: TableOptions {
            ny: 61,
            npsi: 5,
            ..TableOptions::default()
        },
        ..PassageOptions::default()
    };
    let mut p = Passage::new(&sc, opts).expect("default scenario");
    let s0 = 150.0;
    // A whole run over 1.2 m (about 13 500 steps), timed by its own clock, before the step bench.
    p.options.start = Some(s0);
    p.options.end = Some(s0 + 1.2);
    let rec = p.run(&mut |_, _| true).expect("run");
    let t_run_step = rec.seconds / rec.steps as f64;
    let sys = &p.system;
    let (mut st, _) = p.initial_state(s0).expect("start");
    let nt = st.xt.len();
    let mut work = sys.work();
    let (mut av, mut avp) = ([0.0; 18], [0.0; 18]);
    let (mut at, mut atp) = (vec![0.0; nt], vec![0.0; nt]);
    let z = p.zhai;
    let v = sys.speed;
    let mut step = 0usize;
    let mut coupled_step = || {
        sys.accelerations(&st, &mut av, &mut at, &mut work);
        let first = step == 0;
        z.step(
            &mut st.xv,
            &mut st.vv,
            &av,
            if first { None } else { Some(&avp) },
        );
        z.step(
            &mut st.xt,
            &mut st.vt,
            &at,
            if first { None } else { Some(&atp) },
        );
        avp = av;
        std::mem::swap(&mut at, &mut atp);
        // Stay within one span (no window shift in the bench): wrap the distance.
        step += 1;
        st.s_bogie = s0 + ((step as f64 * z.dt * v) % 0.6);
    };
    let mut g = c.benchmark_group("passage");
    g.bench_function("coupled_step", |b| b.iter(&mut coupled_step));
    let pd: Vec<f64> = (0..20_000).map(|i| (i as f64).sin()).collect();
    let qd: Vec<f64> = (0..20_000).map(|i| (i as f64).cos()).collect();
    let dot = || {
        black_box(&pd)
            .iter()
            .zip(black_box(&qd))
            .map(|(a, b)| a * b)
            .sum::<f64>()
    };
    g.bench_function("baseline_dot_40kflop", |b| b.iter(dot));
    g.finish();

    // Plain figures with the breakdown, in the same run.
    let reps = 20_000;
    let per_step = time_per(reps, &mut coupled_step);
    let mut sink = 0.0;
    let base = time_per(reps, || sink += dot());
    let loads: Vec<RailLoad> = (0..4)
        .map(|j| {
            RailLoad::at_head(
                &sys.track,
                j % 2,
                4.8 + 2.4 * (j / 2) as f64,
                5e3,
                56e3,
                0.0,
            )
        })
        .collect();
    let mut tw = sys.track.work();
    let mut a_tr = vec![0.0; nt];
    let t_track = time_per(reps, || {
        sys.track
            .accelerations(&st.xt, &st.vt, &loads, &mut a_tr, &mut tw)
    });
    let mut k = 0.0f64;
    let mut last = sys.table.lookup_point(0.0, 0.0, 0, 0);
    // Per step: each of the 8 patches is looked up twice (its wheel's rail, then its own point).
    let t_geo = time_per(reps, || {
        k += 1e-7;
        for q in 0..16 {
            last = sys
                .table
                .lookup_point(black_box(3e-3 + k % 1e-3), 2e-3, q % 2, (q / 2) % 2);
        }
    });
    let cp = last.point;
    let _ = ContactTable::TREAD;
    let t_creep = time_per(reps, || {
        for j in 0..4 {
            let (a, b) = cp.semi_axes(56e3);
            let f = ShenHedrickElkins.forces(&CreepPatch {
                creepage: [black_box(1e-3 * j as f64), 2e-3, 0.1],
                normal_load: 56e3,
                semi_axes: [a, b],
                shear_modulus: sys.contact.shear_modulus,
                kalker: cp.kalker,
                friction: 0.3,
            });
            sink += f.fx;
        }
    });
    let wheels = [WheelForce {
        vertical: 56e3,
        rolling_radius: 0.4575,
        ..WheelForce::default()
    }; 4];
    let al = sys.alignment.bodies(s0, sys.vehicle.half_wheelbase());
    let mut acc = [0.0; 18];
    let t_vehicle = time_per(reps, || {
        sys.vehicle
            .accelerations(&st.xv, &st.vv, black_box(&al), &wheels, &mut acc)
    });
    let t_align = time_per(reps, || {
        black_box(sys.alignment.bodies(black_box(s0), 1.2));
    });
    black_box(sink);
    let steps_passage = 190.0 / (v * z.dt);
    println!(
        "run: {:.2} us per step ({:.1} s per 190 m passage), of which the coupled step {:.2} us; track {:.2} us, contact geometry (16 point lookups) {:.3} us, creep forces (4 SHE) {:.3} us, vehicle {:.3} us, alignment {:.3} us; rest of the step {:.2} us; recording, filter, shifts {:.2} us; baseline 40 kflop dot {:.2} us; step / baseline = {:.2}, run step / baseline = {:.2}",
        t_run_step * 1e6,
        t_run_step * steps_passage,
        per_step * 1e6,
        t_track * 1e6,
        t_geo * 1e6,
        t_creep * 1e6,
        t_vehicle * 1e6,
        t_align * 1e6,
        (per_step - t_track - t_geo - t_creep - t_vehicle - t_align) * 1e6,
        (t_run_step - per_step) * 1e6,
        base * 1e6,
        per_step / base,
        t_run_step / base
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
