//! Tests of the tabulated creep-force law: the table's machinery on small tables (cheap), and
//! the standard table against direct solves, Kalker's linear theory and full slip (the
//! validation, docs/validation.md "Creep forces").

use super::*;
use std::sync::OnceLock;

/// A small table (cheap to build) for the machinery tests.
fn small_spec() -> TableSpec {
    TableSpec {
        poisson: 0.3,
        resolution: (4, 8),
        nodes: [4, 5, 4, 5],
        tolerance: 1e-6,
    }
}

fn small_table() -> &'static CreepTable {
    static T: OnceLock<CreepTable> = OnceLock::new();
    T.get_or_init(|| CreepTable::build(&small_spec()).unwrap())
}

/// A fresh, empty directory under the system's temporary directory.
fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "railcorr-creep-table-{tag}-{}-{}",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .as_nanos()
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// a/b and physical creepages (reference patch) of the node (ia, ie, iz, it) of `table` (the
/// full-slip radius capped at 1e3).
fn node_creepage(
    table: &CreepTable,
    ia: usize,
    ie: usize,
    iz: usize,
    it: usize,
) -> (f64, [f64; 3]) {
    let [na, nt, nz, ne] = table.spec().nodes;
    let aob = aspect_node(ia, na);
    let beta = -FRAC_PI_2 + std::f64::consts::PI * ie as f64 / (ne - 1) as f64;
    let alpha = FRAC_PI_2 * iz as f64 / (nz - 1) as f64;
    let r = radius_at(2.0 * it as f64 / (nt - 1) as f64).min(1e3);
    let v = [
        r * beta.cos() * alpha.cos(),
        r * beta.cos() * alpha.sin(),
        r * beta.sin(),
    ];
    let k = table.coefficients(aob);
    (
        aob,
        Normalisation::new(&k, &Patch::reference(aob)).physical(v),
    )
}

/// The table's forces at the reference patch, and the direct solve's.
fn both(table: &CreepTable, aob: f64, cr: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let p = Patch::reference(aob);
    let c = hertz::kalker_coefficients(aob.clamp(0.1, 10.0), table.spec().poisson).unwrap();
    let f = table.forces(&CreepPatch {
        creepage: [cr[0], cr[1], cr[2]],
        normal_load: p.normal_load,
        semi_axes: [p.a, p.b],
        shear_modulus: p.shear_modulus,
        kalker: c,
        friction: p.friction,
    });
    let e = exact_forces(table.spec(), p, cr).unwrap();
    let (mun, mc) = (
        p.friction * p.normal_load,
        p.friction * p.normal_load * p.c(),
    );
    (
        [f.fx / mun, f.fy / mun, f.mz / mc],
        [e[0] / mun, e[1] / mun, e[2] / mc],
    )
}

#[test]
fn cubic_weights_reproduce_cubics_and_sum_to_one() {
    let n = 9;
    let f = |x: f64| 0.3 - 1.2 * x + 0.7 * x * x - 0.05 * x * x * x;
    for k in 0..=80 {
        let u = (n - 1) as f64 * k as f64 / 80.0;
        let (i0, w) = cubic(u, n);
        assert!(i0 + 3 < n);
        let s: f64 = w.iter().sum();
        assert!((s - 1.0).abs() < 1e-14);
        let v: f64 = (0..4).map(|d| w[d] * f((i0 + d) as f64)).sum();
        assert!((v - f(u)).abs() < 1e-12, "u {u}: {v} {}", f(u));
    }
}

/// The table reproduces its nodes (each a cold solve, as the direct one), and the symmetries
/// of the Hertz problem (module doc) hold for the direct solves and the folded lookup:
/// (-xi, eta, phi) -> (-Fx, Fy, Mz) and (xi, -eta, -phi) -> (Fx, -Fy, -Mz).
#[test]
fn nodes_and_symmetries() {
    let t = small_table();
    for (ia, ie, iz, it) in [(1, 1, 2, 2), (2, 3, 1, 3), (3, 2, 4, 1), (1, 4, 0, 3)] {
        let (aob, cr) = node_creepage(t, ia, ie, iz, it);
        let (tab, direct) = both(t, aob, cr);
        for k in 0..3 {
            assert!(
                (tab[k] - direct[k]).abs() < 1e-5,
                "node {cr:?}: {tab:?} {direct:?}"
            );
        }
        let (tmx, mx) = both(t, aob, [-cr[0], cr[1], cr[2]]);
        let (tmy, my) = both(t, aob, [cr[0], -cr[1], -cr[2]]);
        for k in 0..3 {
            let sx = if k == 0 { -1.0 } else { 1.0 };
            let sy = if k == 0 { 1.0 } else { -1.0 };
            assert!(
                (mx[k] - sx * direct[k]).abs() < 1e-5,
                "{cr:?}: {mx:?} {direct:?}"
            );
            assert!(
                (my[k] - sy * direct[k]).abs() < 1e-5,
                "{cr:?}: {my:?} {direct:?}"
            );
            assert!((tmx[k] - sx * tab[k]).abs() < 1e-12);
            assert!((tmy[k] - sy * tab[k]).abs() < 1e-12);
        }
    }
}

/// USETAB's premise: the normalised results depend on a/b, nu and the normalised creepages only
/// (Kalker 1996), not on the load, the size of the ellipse, the friction or the modulus.
#[test]
fn normalised_results_do_not_depend_on_the_scales() {
    let spec = small_spec();
    for (aob, v) in [(0.5, [0.3, 0.2, 0.5]), (2.0, [0.8, -0.4, -1.5])] {
        let c = hertz::kalker_coefficients(aob, spec.poisson).unwrap();
        let normalised = |p: Patch| {
            // USETAB's normalised creepages to physical ones for this patch
            let s = 3.0 * p.friction * p.normal_load / (p.shear_modulus * p.c() * p.c());
            let cr = [
                v[0] * s / c[0],
                v[1] * s / c[1],
                v[2] * s / (3.0 * p.c() * c[2]),
            ];
            let f = exact_forces(&spec, p, cr).unwrap();
            let mun = p.friction * p.normal_load;
            [f[0] / mun, f[1] / mun, f[2] / (mun * p.c())]
        };
        let a = normalised(Patch::reference(aob));
        let b = normalised(Patch {
            a: 2e-3 * aob.sqrt(),
            b: 2e-3 / aob.sqrt(),
            normal_load: 1.2e5,
            shear_modulus: 2.1e11,
            friction: 0.12,
        });
        for k in 0..3 {
            assert!((a[k] - b[k]).abs() < 2e-5, "{aob} {v:?}: {a:?} vs {b:?}");
        }
    }
}

/// Bitwise the same table on one thread and on two (each node a cold solve, jobs independent).
#[test]
fn build_is_the_same_on_any_thread_count() {
    let spec = TableSpec {
        nodes: [4, 4, 4, 4],
        ..small_spec()
    };
    let build = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| CreepTable::build(&spec).unwrap())
    };
    let (one, two) = (build(1), build(2));
    let bits = |t: &CreepTable| t.values().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&one), bits(&two));
}

/// The cache: written atomically with its header, read back bitwise; a corrupt, truncated or
/// foreign file is rebuilt (and replaced), never trusted.
#[test]
fn cache_round_trip_and_rejects_bad_files() {
    let spec = TableSpec {
        nodes: [4, 4, 4, 4],
        ..small_spec()
    };
    let dir = temp_dir("cache");
    let first = CreepTable::cached_in(&spec, Some(&dir)).unwrap();
    assert!(
        matches!(first.source(), TableSource::Built { cache, .. } if cache.starts_with("cached at")),
        "{:?}",
        first.source()
    );
    let path = dir.join(spec.file_name());
    let bytes = std::fs::read(&path).unwrap();
    let head = String::from_utf8_lossy(&bytes[..400]).to_string();
    assert!(
        head.starts_with("railcorr creep-force table\nformat = 1\n"),
        "{head}"
    );
    // no temporary file left behind
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");

    let second = CreepTable::cached_in(&spec, Some(&dir)).unwrap();
    assert!(matches!(second.source(), TableSource::Loaded { .. }));
    assert_eq!(first.values(), second.values());
    assert_eq!(first.stalls(), second.stalls());

    // corrupt one value byte: the checksum fails; rebuilt and rewritten
    let mut bad = bytes.clone();
    let n = bad.len();
    bad[n - 3] ^= 0x40;
    std::fs::write(&path, &bad).unwrap();
    assert!(CreepTable::read(&spec, &path).is_none());
    let third = CreepTable::cached_in(&spec, Some(&dir)).unwrap();
    assert!(matches!(third.source(), TableSource::Built { .. }));
    assert!(CreepTable::read(&spec, &path).is_some());

    // truncated
    std::fs::write(&path, &bytes[..bytes.len() - 8]).unwrap();
    assert!(CreepTable::read(&spec, &path).is_none());
    // foreign: another nu's table under this name, and garbage
    let other = TableSpec {
        poisson: 0.25,
        ..spec
    };
    let odir = temp_dir("foreign");
    CreepTable::cached_in(&other, Some(&odir)).unwrap();
    std::fs::copy(odir.join(other.file_name()), &path).unwrap();
    assert!(CreepTable::read(&spec, &path).is_none());
    std::fs::write(&path, b"not a table").unwrap();
    assert!(CreepTable::read(&spec, &path).is_none());
    let fourth = CreepTable::cached_in(&spec, Some(&dir)).unwrap();
    assert_eq!(first.values(), fourth.values());
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&odir);
}

#[test]
fn bad_specs_are_refused_with_a_named_value() {
    let e = CreepTable::build(&TableSpec {
        poisson: 0.6,
        ..small_spec()
    })
    .unwrap_err();
    assert!(
        e.message.starts_with("contact.poisson = 0.6 (-)"),
        "{}",
        e.message
    );
    let e = CreepTable::build(&TableSpec {
        resolution: (8, 8),
        ..small_spec()
    })
    .unwrap_err();
    assert!(e.message.contains("resolution = (8, 8)"), "{}", e.message);
}

// ---- the standard table (the dynamics' "kalker-table"): validation ----

/// The standard table for nu = 0.3 (the scenario's), from the disk cache or built once (about a
/// minute on two cores; docs/performance.md "Creep forces").
fn standard() -> &'static CreepTable {
    static T: OnceLock<CreepTable> = OnceLock::new();
    T.get_or_init(|| {
        let t = CreepTable::cached(0.3).unwrap();
        eprintln!("standard table: {}", t.describe());
        t
    })
}

/// Deterministic uniform numbers in [0, 1) (splitmix64).
struct Uniform(u64);
impl Uniform {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The table against direct solves (the same Richardson-extrapolated solves as its nodes) at
/// random points: a/b log-uniform over the table's range, |v| by t uniform on [0, 1.96],
/// directions uniform on the sphere of v. The error is the interpolation's (the direct solves'
/// own discretisation error is the same for both). Tolerances: the design target of the table,
/// docs/validation.md "Creep forces" (RMS 0.5 % of mu N, max 3 % of mu N; moment per mu N c:
/// RMS 1 %, max 6 %, the moment arm of a/b = 30 being 5.5 c).
#[test]
fn standard_table_matches_direct_solves_at_random_points() {
    let t = standard();
    let spec = *t.spec();
    let mut rng = Uniform(20_261_212);
    let (g, n, mu, c) = (7.8125e10, 4.1e4, 0.3, 4e-3);
    let npts = 80;
    let (mut max, mut sum2) = ([0.0f64; 3], [0.0f64; 3]);
    for _ in 0..npts {
        let aob = (ASPECT_RANGE.0.ln() + rng.next() * (ASPECT_RANGE.1 / ASPECT_RANGE.0).ln()).exp();
        let r = radius_at(1.96 * rng.next());
        let z = 2.0 * rng.next() - 1.0;
        let ph = 2.0 * std::f64::consts::PI * rng.next();
        let q = (1.0 - z * z).sqrt();
        let v = [r * q * ph.cos(), r * q * ph.sin(), r * z];
        let patch = Patch {
            a: c * aob.sqrt(),
            b: c / aob.sqrt(),
            normal_load: n,
            shear_modulus: g,
            friction: mu,
        };
        let cr = Normalisation::new(&t.coefficients(aob), &patch).physical(v);
        let exact = exact_forces(&spec, patch, cr).unwrap();
        let kc = hertz::kalker_coefficients(aob.clamp(0.1, 10.0), 0.3).unwrap();
        let f = t.forces(&CreepPatch {
            creepage: [cr[0], cr[1], cr[2]],
            normal_load: n,
            semi_axes: [patch.a, patch.b],
            shear_modulus: g,
            kalker: kc,
            friction: mu,
        });
        for (k, (u, e)) in [f.fx, f.fy, f.mz].iter().zip(exact).enumerate() {
            let scale = if k == 2 { mu * n * c } else { mu * n };
            let d = (u - e).abs() / scale;
            max[k] = max[k].max(d);
            sum2[k] += d * d;
        }
    }
    let rms = sum2.map(|s| (s / npts as f64).sqrt());
    eprintln!(
        "table vs direct solves, {npts} random points: max |error| (Fx, Fy)/(mu N) {:.4} {:.4}, \
         Mz/(mu N c) {:.4}; RMS {:.4} {:.4} {:.4}",
        max[0], max[1], max[2], rms[0], rms[1], rms[2]
    );
    assert!(
        rms[0] < 0.005 && rms[1] < 0.005 && rms[2] < 0.01,
        "RMS {rms:?}"
    );
    assert!(
        max[0] < 0.03 && max[1] < 0.03 && max[2] < 0.06,
        "max {max:?}"
    );
}

/// At small creepage the table is the linear theory of its solver (its own K_ij: the t = 0
/// nodes hold it) and, within the solver's resolution error, Kalker's (Kalker 1990 Table E3
/// through `hertz::kalker_coefficients`, nu = 0.3).
/// Tolerances: against its own K, 1e-6 at the a/b nodes; between them 0.5 % for C23 (the
/// lateral force of spin, -3 v_spin/w, interpolates 1/w of the nodes, the normalisation uses w
/// of the interpolated K). Against Table E3: the solver's own linear coefficients at 10/20
/// elements (Richardson) scatter by +-2-4 % with the resolution (first-order extrapolation of
/// a discretisation whose error oscillates with the element count, docs/validation.md). The
/// bounds are the measured resolution error of the standard table (not a design target):
/// 3 % (C11, C22) and 6 % (C23) for 0.5 <= a/b <= 3; 6 % and 15 % at a/b = 0.1 ... 0.3 and
/// 5 ... 10 (measured 5 % and 11 %; at a/b = 7 Table E3's linear interpolation in g = b/a is
/// itself ~10 % high in C23, which goes as g^-1.5 there).
#[test]
fn standard_table_small_creepage_is_kalker_linear() {
    let t = standard();
    let (g, n, mu, c) = (7.8125e10, 4.1e4, 0.3, 4e-3);
    let na = t.spec().nodes[0];
    let linear_at = |aob: f64| {
        let (a, b) = (c * aob.sqrt(), c / aob.sqrt());
        let kc = hertz::kalker_coefficients(aob.clamp(0.1, 10.0), 0.3).unwrap();
        let k = t.coefficients(aob);
        let tiny = 1e-9 * 3.0 * mu * n / (g * c * c);
        let fx = t
            .forces(&CreepPatch {
                creepage: [tiny / kc[0], 0.0, 0.0],
                normal_load: n,
                semi_axes: [a, b],
                shear_modulus: g,
                kalker: kc,
                friction: mu,
            })
            .fx;
        let fy = t
            .forces(&CreepPatch {
                creepage: [0.0, tiny / kc[1], 0.0],
                normal_load: n,
                semi_axes: [a, b],
                shear_modulus: g,
                kalker: kc,
                friction: mu,
            })
            .fy;
        let phi = tiny / (c * kc[2]);
        let fs = t
            .forces(&CreepPatch {
                creepage: [0.0, 0.0, phi],
                normal_load: n,
                semi_axes: [a, b],
                shear_modulus: g,
                kalker: kc,
                friction: mu,
            })
            .fy;
        let table = [
            -fx / (g * a * b * tiny / kc[0]),
            -fy / (g * a * b * tiny / kc[1]),
            -fs / (g * a * b * c * phi),
        ];
        (table, [k[0], k[1], k[2]], [kc[0], kc[1], kc[2]])
    };
    for ia in 0..na {
        let (table, own, _) = linear_at(aspect_node(ia, na));
        for i in 0..3 {
            assert!(
                (table[i] / own[i] - 1.0).abs() < 1e-6,
                "node {ia}: {table:?} {own:?}"
            );
        }
    }
    for aob in [0.07, 0.23, 0.8, 1.3, 5.5, 17.0] {
        let (table, own, _) = linear_at(aob);
        for i in 0..3 {
            let tol = if i == 2 { 5e-3 } else { 1e-6 };
            assert!(
                (table[i] / own[i] - 1.0).abs() < tol,
                "a/b {aob}: {table:?} {own:?}"
            );
        }
    }
    let mut worst = [0.0f64; 3];
    for aob in [0.1, 0.2, 0.3, 0.5, 1.0, 2.0, 3.0, 5.0, 7.0, 10.0] {
        let (table, _, kalker) = linear_at(aob);
        let dev = [0, 1, 2].map(|i| table[i] / kalker[i] - 1.0);
        eprintln!(
            "a/b {aob}: table C11 {:.3} C22 {:.3} C23 {:.3}, Table E3 {:.3} {:.3} {:.3} \
             ({:+.3} {:+.3} {:+.3})",
            table[0], table[1], table[2], kalker[0], kalker[1], kalker[2], dev[0], dev[1], dev[2]
        );
        let tol = if (0.5..=3.0).contains(&aob) {
            [0.03, 0.03, 0.06]
        } else {
            [0.06, 0.06, 0.15]
        };
        for i in 0..3 {
            worst[i] = worst[i].max(dev[i].abs());
            assert!(dev[i].abs() < tol[i], "a/b {aob}: {table:?} vs {kalker:?}");
        }
    }
    eprintln!(
        "largest deviation from Table E3: C11 {:.3} C22 {:.3} C23 {:.3}",
        worst[0], worst[1], worst[2]
    );
}

/// Full slip: |F| -> mu N at large creepage without spin (Kalker 1990 §2.3; the slip directions
/// deviate from the rigid slip by the nu-coupling, 1e-4), and |F| <= mu N with spin; the
/// forces oppose the creepage; the table is exactly odd in the creepages.
#[test]
fn standard_table_saturates_and_is_odd() {
    let t = standard();
    let (g, n, mu) = (7.8125e10, 4.1e4, 0.3);
    for aob in [0.05, 0.3, 1.0, 3.0, 20.0] {
        let (a, b) = (4e-3 * f64::sqrt(aob), 4e-3 / f64::sqrt(aob));
        let kc = hertz::kalker_coefficients(aob.clamp(0.1, 10.0), 0.3).unwrap();
        for cr in [
            [0.5, 0.0, 0.0],
            [0.0, -0.5, 0.0],
            [0.3, 0.4, 0.0],
            [3.0, -4.0, 0.0],
        ] {
            let f = t.forces(&CreepPatch {
                creepage: [cr[0], cr[1], cr[2]],
                normal_load: n,
                semi_axes: [a, b],
                shear_modulus: g,
                kalker: kc,
                friction: mu,
            });
            let u = f.fx.hypot(f.fy) / (mu * n);
            assert!((u - 1.0).abs() < 2e-3, "a/b {aob} {cr:?}: |F|/mu N = {u}");
            assert!(f.fx * cr[0] + f.fy * cr[1] < 0.0);
        }
        for cr in [[0.5, 0.0, 20.0], [2e-3, 5e-3, 1.0], [0.0, 0.0, 100.0]] {
            let f = t.forces(&CreepPatch {
                creepage: [cr[0], cr[1], cr[2]],
                normal_load: n,
                semi_axes: [a, b],
                shear_modulus: g,
                kalker: kc,
                friction: mu,
            });
            assert!(
                f.fx.hypot(f.fy) <= mu * n * (1.0 + 2e-3),
                "a/b {aob} {cr:?}: {f:?}"
            );
            let m = t.forces(&CreepPatch {
                creepage: [-cr[0], -cr[1], -cr[2]],
                normal_load: n,
                semi_axes: [a, b],
                shear_modulus: g,
                kalker: kc,
                friction: mu,
            });
            assert_eq!((m.fx, m.fy, m.mz), (-f.fx, -f.fy, -f.mz));
        }
    }
}
