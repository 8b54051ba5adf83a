"""Benchmark of `railcorr.sweep`: what a sweep spends besides its points, and the speed-up of a
local cluster of 2 workers over 1, for a sweep of kind passage, evolution or growth.

The points are run one by one in this process, each reduced and its full results written as
the sweep writes them (the baseline, same run), then as a sweep on a local cluster of 1 worker
and of 2 workers (processes, one thread each; the engine's rayon pool inside each has the
machine's cores). Prints the wall times, the cluster start, the time outside the points per
point, the overhead per point of the sweep over the baseline: (sweep wall - cluster start -
baseline) / points, the speed-up of 2 workers over 1, and the load average (1 min) at the start
and end of each phase (the machine is shared).

``--kind passage`` (default): eight short passages (the bogie 1.25 -> 3.25 m on a 0.5 m
tangent, the wear zone at 2.55 m; contact-geometry table 31 x 3), the depth of the corrugation
swept. ``--kind evolution``: eight evolutions of 2 passages each (the bogie 98.5 -> 101.8 m
across a 0.25 m wear zone at 100 m; 20 track modes per direction, a 15 x 29 contact grid of
1.2 mm; contact table 61 x 5), the corrugation depth swept. ``--kind growth``: four growth
spectra of one seed (two 1-passage runs, +R and -R; the same track, zone and grid; bands 10 -
100 mm), the pad's vertical stiffness swept.

``--threads N``: the engine's rayon threads per process (default: the machine's cores; the
results are bitwise the same on any count).

Run: ``python benchmarks/bench_sweep.py [--kind passage|evolution|growth] [--threads N]``.
"""

import argparse
import os
import resource
import tempfile
import time
from pathlib import Path

import numpy as np
import railcorr
from railcorr.results import write_netcdf
from railcorr.sweep import KINDS, load_sweep, sweep

PASSAGE_SCENARIO = """preset = "jin2006"
[curve]
tangent_length = 0.5
[wear]
zone_start = 2.05
zone_length = 1.2
[numerics]
output_interval = 1e-4
output_interval_wear_zone = 1e-4
"""

# The evolution points' study: examples/growth/short_zone.toml's track, zone and grid (20 modes
# per direction, a 0.25 m wear zone at 100 m along the track, 10 m into the circle, a 15 x 29
# contact grid of 1.2 mm) on the preset's 30 mm corrugation, whose depth the sweep varies.
SMALL_SCENARIO = """preset = "jin2006"
[track_model]
modes_vertical = 20
modes_lateral = 20
modes_torsion = 20
[wear]
zone_start = 90.0
zone_length = 0.25
passages = 1
[contact]
grid_nx = 15
grid_ny = 29
grid_dx = 1.2e-3
grid_dy = 1.2e-3
"""

# The growth points' study: the small study of tests/test_growth.py, as the example file.
GROWTH_SCENARIO = (
    Path(__file__).resolve().parents[1] / "examples" / "growth" / "short_zone.toml"
).read_text()

CASES = {
    "passage": (
        PASSAGE_SCENARIO,
        """scenario = "case.toml"
kind = "passage"
[options]
start = 1.25
end = 3.25
table = [6e-3, 31, 10e-3, 3]
[grid]
"corrugation.depth" = {start = 0.2e-5, stop = 1.6e-5, num = 8}
""",
    ),
    "evolution": (
        SMALL_SCENARIO,
        """scenario = "case.toml"
kind = "evolution"
[options]
passages = 2
start = 98.5
end = 101.8
table = [12e-3, 61, 20e-3, 5]
[grid]
"corrugation.depth" = {start = 0.2e-5, stop = 1.6e-5, num = 8}
""",
    ),
    "growth": (
        GROWTH_SCENARIO,
        """scenario = "case.toml"
kind = "growth"
[options]
seeds = [1]
bands = [0.01, 0.1]
start = 98.5
end = 101.8
[grid]
"pad.stiffness_vertical" = {start = 5.0e7, stop = 1.2e8, num = 4}
""",
    ),
}


def load() -> float:
    """The 1-minute load average (runnable processes on the machine's cores)."""
    return os.getloadavg()[0]


def cpu() -> float:
    """CPU seconds (user + system) of this process and of its children that have ended (the
    workers of a local cluster, once it is closed)."""
    a, b = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return a.ru_utime + a.ru_stime + b.ru_utime + b.ru_stime


def main(kind: str) -> None:
    scenario, sweep_text = CASES[kind]
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        (tmp / "case.toml").write_text(scenario)
        path = tmp / "sweep.toml"
        path.write_text(sweep_text)
        sw = load_sweep(path)
        k_ = KINDS[kind]
        n = len(sw.points)
        loads, cpus = {}, {}
        l0, c0 = load(), cpu()
        t0 = time.perf_counter()
        reduced = []
        for k, p in enumerate(sw.points):
            ds = k_.run(p.scenario, sw.options)
            reduced.append(k_.reduce(ds))
            write_netcdf(ds, tmp / "one-by-one" / f"{k}" / k_.file)  # as the sweep writes it
        base = time.perf_counter() - t0
        loads["baseline"] = (l0, load())
        cpus["baseline"] = (cpu() - c0, base)
        rows = []
        for workers in (1, 2):
            l0, c0 = load(), cpu()
            t0 = time.perf_counter()
            ds = sweep(path, tmp / f"out{workers}", workers=workers)
            wall = time.perf_counter() - t0
            loads[f"{workers} worker(s)"] = (l0, load())
            cpus[f"{workers} worker(s)"] = (cpu() - c0, wall)
            failed = [str(e) for e in ds["error"].values.ravel() if e]
            if failed:
                raise SystemExit(f"{workers} worker(s): {len(failed)} point(s) failed: {failed[0]}")
            # The gathering puts each point's quantities at its place: the same bits as the
            # baseline's (the engine is bitwise reproducible on any thread count).
            differ = [
                f"{v} at {p.changes}"
                for p, red in zip(sw.points, reduced, strict=True)
                for v in red.data_vars
                if not np.array_equal(ds[v].values[p.index], red[v].values, equal_nan=True)
            ]
            if differ:
                raise SystemExit(
                    f"{workers} worker(s): sweep.nc differs from the baseline: {differ}"
                )
            start = ds.attrs["cluster_start_seconds"]
            rows.append((workers, wall, start, float(ds["point_seconds"].sum())))
            secs = sorted(float(x) for x in ds["point_seconds"].values.ravel())
            print(f"{workers} worker(s): gathered quantities bitwise those of the baseline")
            print(f"{workers} worker(s): point times {', '.join(f'{x:.2f}' for x in secs)} s")
        print(
            f"{n} {kind} points; one by one in-process (baseline): {base:.2f} s "
            f"({base / n:.2f} s each)"
        )
        for workers, wall, start, inside in rows:
            print(
                f"{workers} worker(s): sweep {wall:.2f} s, of which cluster start {start:.2f} s; "
                f"the points' own time on the workers {inside:.2f} s"
            )
        (_, wall1, s1, inside1), (_, wall2, s2, _) = rows
        print(
            f"outside the points (scheduling, transfer, point.nc, gathering), 1 worker: "
            f"{(wall1 - s1 - inside1) / n:.3f} s per point"
        )
        print(
            f"overhead per point (1 worker, over the baseline, cluster start excluded): "
            f"{(wall1 - s1 - base) / n:+.3f} s, of which inside the points "
            f"{(inside1 - base) / n:+.3f} s (the first point's imports on a worker, contention)"
        )
        print(
            f"speed-up of 2 workers over 1: {wall1 / wall2:.2f} (with the cluster start), "
            f"{(wall1 - s1) / (wall2 - s2):.2f} (without)"
        )
        print(
            "CPU time per point, and the cores the phase had on average (CPU / wall): "
            + "; ".join(f"{k} {c / n:.2f} s, {c / w:.2f}" for k, (c, w) in cpus.items())
        )
        print(
            f"engine threads per process: {os.environ.get('RAYON_NUM_THREADS', 'all cores')}; "
            "load average (1 min) at start -> end: "
            + "; ".join(f"{name} {a:.1f} -> {b:.1f}" for name, (a, b) in loads.items())
        )


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--kind", choices=list(CASES), default="passage")
    parser.add_argument(
        "--threads",
        type=int,
        default=None,
        help="the engine's rayon threads per process (RAYON_NUM_THREADS, in this process and "
        "in each worker; default: the machine's cores)",
    )
    args = parser.parse_args()
    if args.threads is not None:
        # Read when the engine first uses rayon's pool; the workers inherit the environment.
        os.environ["RAYON_NUM_THREADS"] = str(args.threads)
    railcorr.load_scenario("jin2006")
    main(args.kind)
