"""Sweeps on Dask (of any kind of point): a sweep of passages on a local cluster of 2
workers equals the same points run one by one; a sweep killed midway and run again gives the
same dataset, without running its finished points again; a failing point is recorded and the
others go on; a bad sweep file is refused with one line before anything runs."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import railcorr
import xarray as xr
from railcorr.errors import RailcorrError
from railcorr.sweep import load_sweep, sweep

# Six short passages (the bogie 1.25 -> 1.55 m: the leading wheelset 0.2 m into the wear zone
# of conftest.near_wear_zone), over a grid of two speeds (a range) and three zipped
# corrugations. A coarse contact-geometry table (31 shifts over ±6 mm, 3 yaws): the wheelsets
# stay within 0.1 mm of the centre on this tangent, and building it is most of a point's time.
SCENARIO = """preset = "jin2006"
[curve]
tangent_length = 0.5
[wear]
zone_start = 2.05
zone_length = 1.2
[numerics]
output_interval = 1e-4
output_interval_wear_zone = 1e-4
"""
SWEEP = """scenario = "near.toml"
kind = "passage"
[options]
start = 1.25
end = 1.55
table = [6e-3, 31, 10e-3, 3]
[grid]
"operation.speed" = {start = 20.0, stop = 22.0, num = 2}
[zip]
"corrugation.wavelength" = [0.03, 0.04, 0.05]
"corrugation.depth" = [0.5e-5, 1.0e-5, 2.0e-5]
"""


def _files(tmp_path, sweep_text=SWEEP):
    (tmp_path / "near.toml").write_text(SCENARIO)
    p = tmp_path / "sweep.toml"
    p.write_text(sweep_text)
    return p


def cli(*args, **kw):
    return subprocess.run(
        [sys.executable, "-m", "railcorr.cli", *args], capture_output=True, text=True, **kw
    )


ONE_BY_ONE = """
import sys, xarray as xr
sys.path.insert(0, sys.argv[2])
import railcorr
from conftest import near_wear_zone
from railcorr.sweep import KINDS
parts = []
for v in (20.0, 22.0):
    for lam, d in ((0.03, 0.5e-5), (0.04, 1.0e-5), (0.05, 2.0e-5)):
        sc = near_wear_zone(operation={"speed": v}, corrugation={"wavelength": lam, "depth": d})
        ds = railcorr.run(sc, start=1.25, end=1.55, table=(6e-3, 31, 10e-3, 3))
        parts.append(KINDS["passage"].reduce(ds).expand_dims(point=[len(parts)]))
xr.concat(parts, "point").to_netcdf(sys.argv[1], engine="h5netcdf")
"""


@pytest.fixture(scope="module")
def one_by_one(tmp_path_factory):
    """The six points run one after the other in a fresh process, reduced as the sweep does.
    One rayon thread there and on the sweep's workers: the engine's parallel parts do not yet
    give bitwise the same sums from run to run on several threads; on one
    thread they do, so the comparison can be exact."""
    f = tmp_path_factory.mktemp("one_by_one") / "points.nc"
    env = {**os.environ, "RAYON_NUM_THREADS": "1"}
    subprocess.run(
        [sys.executable, "-c", ONE_BY_ONE, str(f), str(Path(__file__).parent)],
        check=True,
        env=env,
    )
    ds = xr.open_dataset(f, engine="h5netcdf").load()
    keys = [(v, lam) for v in (20.0, 22.0) for lam in (0.03, 0.04, 0.05)]
    return {k: ds.sel(point=i, drop=True) for i, k in enumerate(keys)}


@pytest.fixture()
def one_rayon_thread(monkeypatch):
    """The sweep's worker processes (and subprocesses) inherit RAYON_NUM_THREADS=1."""
    monkeypatch.setenv("RAYON_NUM_THREADS", "1")


def _assert_equals_one_by_one(ds: xr.Dataset, ref) -> None:
    assert ds.attrs["kind"] == "sweep" and ds.attrs["sweep_kind"] == "passage"
    assert ds["normal_load_fluctuation"].dims == ("operation__speed", "case", "wheel")
    assert list(ds["operation__speed"].values) == [20.0, 22.0]
    assert list(ds["corrugation__wavelength"].values) == [0.03, 0.04, 0.05]
    assert (ds["error"].values == "").all()
    for (v, lam), r in ref.items():
        case = list(ds["corrugation__wavelength"].values).index(lam)
        point = ds.sel(operation__speed=v).isel(case=case)
        for name in r.data_vars:
            # Bitwise: the same engine on the same inputs, on one rayon thread.
            np.testing.assert_array_equal(point[name].values, r[name].values, err_msg=name)
    # The quantities are the physics: the fluctuation grows with the corrugation depth.
    fl = ds["normal_load_fluctuation"].sel(operation__speed=22.0, wheel=1).values
    assert fl[0] < fl[1] < fl[2]


@pytest.mark.slow
def test_sweep_on_two_workers_equals_the_points_run_one_by_one(
    tmp_path, one_by_one, one_rayon_thread
):
    path = _files(tmp_path)
    calls = []
    ds = sweep(path, tmp_path / "out", workers=2, progress=lambda n, t: calls.append((n, t)))
    assert ds.sizes["operation__speed"] * ds.sizes["case"] == 6
    _assert_equals_one_by_one(ds, one_by_one)
    # One progress call per finished point (and one at the start), none per line of output.
    assert calls[0] == (0, 6) and calls[-1] == (6, 6) and len(calls) == 7
    # Each point's files, and sweep.nc equal to what was returned.
    points = sorted((tmp_path / "out" / "points").iterdir())
    assert len(points) == 6
    assert all((p / "results.nc").exists() and (p / "point.nc").exists() for p in points)
    back = railcorr.results.open_results(tmp_path / "out" / "sweep.nc")
    np.testing.assert_array_equal(
        back["table3_acceleration"].values, ds["table3_acceleration"].values
    )
    # `railcorr plot` draws a sweep file (it was "not a railcorr results file").
    r = cli("plot", str(tmp_path / "out" / "sweep.nc"), "-o", str(tmp_path / "figs"))
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "figs" / "sweep_normal_load_fluctuation.png").stat().st_size > 10_000


@pytest.mark.slow
def test_a_killed_sweep_run_again_gives_the_same_dataset(tmp_path, one_by_one, one_rayon_thread):
    path = _files(tmp_path)
    out = tmp_path / "out"
    args = [sys.executable, "-m", "railcorr.cli", "sweep", str(path), "-o", str(out)]
    proc = subprocess.Popen(
        [*args, "--workers", "1"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,  # its own process group: the Dask workers die with it
    )
    t0 = time.time()
    done = []
    while time.time() - t0 < 300:
        done = list(out.glob("points/*/point.nc"))
        if len(done) >= 2 or proc.poll() is not None:
            break
        time.sleep(0.1)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    done = {p: p.stat().st_mtime_ns for p in out.glob("points/*/point.nc")}
    assert 2 <= len(done) < 6, "the sweep was not killed midway"
    assert not (out / "sweep.nc").exists()
    r = cli("sweep", str(path), "-o", str(out), "--workers", "1")
    assert r.returncode == 0, r.stderr
    assert f"{len(done)} points were already done" in r.stdout
    for p, mtime in done.items():
        assert p.stat().st_mtime_ns == mtime, f"{p} was run again"
    assert not list(out.glob("points/*/*.part"))
    ds = railcorr.results.open_results(out / "sweep.nc")
    _assert_equals_one_by_one(ds, one_by_one)
    assert (out / "report.html").exists()


@pytest.mark.filterwarnings("ignore:Port .* is already in use:UserWarning")
def test_a_failing_point_is_recorded_and_the_others_go_on(tmp_path):
    # A time step too large for the track's highest mode is refused by the engine when the
    # point runs (a scenario check cannot know it). Run on a Dask scheduler of its own, as
    # `--scheduler ADDRESS` does.
    import logging

    from dask.distributed import LocalCluster

    text = SWEEP.split("[grid]")[0] + '[zip]\n"numerics.time_step" = [4e-6, 2e-5]\n'
    path = _files(tmp_path, text)
    with LocalCluster(
        n_workers=1, threads_per_worker=1, dashboard_address=None, silence_logs=logging.ERROR
    ) as cluster:
        ds = sweep(path, tmp_path / "out", scheduler=cluster.scheduler_address)
    err = ds["error"].values
    assert err[0] == "" and "numerics.time_step = 2e-5 s: too large" in err[1]
    assert np.isfinite(ds["normal_load_fluctuation"].values[0, :2]).all()  # wheels 1, 2
    assert np.isnan(ds["normal_load_fluctuation"].values[1]).all()
    failed = tmp_path / "out" / "points" / ds["point_id"].values[1] / "error.txt"
    assert "too large" in failed.read_text()
    assert ds.attrs["points_failed"] == 1


@pytest.mark.parametrize(
    "grid,words",
    [
        ('[grid]\n"pad.stifness_vertical" = [1e8]\n', 'did you mean "stiffness_vertical"'),
        (
            '[grid]\n"pad.stiffness_vertical" = [7.8e7, -1.0]\n',
            "sweep point (pad.stiffness_vertical = -1.0): pad.stiffness_vertical = -1 N/m",
        ),
        ("[grid]\n", "the sweep is empty"),
        ('[grid]\n"pad.stiffness_vertical" = []\n', "must be a non-empty list"),
    ],
)
def test_a_bad_sweep_file_is_refused_with_one_line_before_anything_runs(tmp_path, grid, words):
    p = tmp_path / "bad.toml"
    p.write_text('kind = "receptance"\n' + grid)
    out = tmp_path / "o"
    r = cli("sweep", str(p), "-o", str(out))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert words in r.stderr, r.stderr
    assert r.stderr.strip().count("\n") == 0
    assert not out.exists()  # nothing ran, nothing was written


@pytest.mark.parametrize(
    "text,words",
    [
        ('kind = "growht"\n[grid]\n"pad.damping_vertical" = [1.0]\n', 'kind = "growht"'),
        ('colour = 1\n[grid]\n"pad.damping_vertical" = [1.0]\n', "unknown key(s) colour"),
        (
            '[zip]\n"pad.damping_vertical" = [1.0, 2.0]\n"sleeper.mass" = [300.0]\n',
            "[zip] lists must have one length",
        ),
        (
            'kind = "passage"\n[options]\nstrat = 1.0\n[grid]\n"pad.damping_vertical" = [1.0]\n',
            'strat: unknown for kind = "passage"',
        ),
        (
            'kind = "passage"\n[options]\nstart = 5.0\nend = 2.0\n[grid]\n"sleeper.mass" = [1.0]',
            "options.end = 2.0 m: must be greater than options.start",
        ),
        ('[grid]\n"sleeper.mass" = {start = 300.0, stop = 200.0, step = 10.0}\n', "step = 10.0"),
        ("[grid]\nmass = [300.0]\n", 'must be "section.key"'),
    ],
)
def test_more_bad_sweep_files(tmp_path, text, words):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises((RailcorrError, railcorr.ScenarioError)) as e:
        load_sweep(p)
    assert words in str(e.value) and "\n" not in str(e.value)


def test_ranges_and_zips_make_the_points():
    sw = load_sweep(
        {
            "kind": "receptance",
            "grid": {"sleeper.spacing": {"start": 0.55, "stop": 0.65, "step": 0.05}},
            "zip": {"pad.stiffness_vertical": [5e7, 1e8], "pad.damping_vertical": [4e4, 6e4]},
        }
    )
    assert [d for d, _ in sw.dims] == ["sleeper__spacing", "case"]
    assert len(sw.points) == 6
    spacings = sorted({round(p.scenario["sleeper"]["spacing"], 12) for p in sw.points})
    assert spacings == [0.55, 0.6, 0.65]
    pairs = {
        (p.changes["pad.stiffness_vertical"], p.changes["pad.damping_vertical"]) for p in sw.points
    }
    assert pairs == {(5e7, 4e4), (1e8, 6e4)}
    assert len({p.id for p in sw.points}) == 6


# The default 35-span track, only the band of the vertical pinned-pinned resonance.
SMALL = """preset = "jin2006"
[receptance]
frequency_min = 800.0
frequency_max = 2000.0
frequency_step = 2.0
"""


@pytest.mark.slow
def test_receptance_sweep_matches_single_runs_and_the_pinned_pinned_scaling(tmp_path):
    (tmp_path / "small.toml").write_text(SMALL)
    p = tmp_path / "sweep.toml"
    p.write_text(
        'scenario = "small.toml"\nkind = "receptance"\n[grid]\n'
        '"pad.stiffness_vertical" = [5.0e7, 1.2e8]\n"sleeper.spacing" = [0.6, 0.7]\n'
    )
    ds = sweep(p, None, workers=2)
    assert ds["receptance_magnitude"].dims[:2] == ("pad__stiffness_vertical", "sleeper__spacing")
    # One grid point equals the same scenario run on its own.
    single = railcorr.receptance(
        railcorr.load_scenario(tmp_path / "small.toml").replace(
            pad={"stiffness_vertical": 1.2e8}, sleeper={"spacing": 0.7}
        )
    )
    got = ds["receptance_magnitude"].sel(pad__stiffness_vertical=1.2e8, sleeper__spacing=0.7)
    np.testing.assert_array_equal(got.values, single["receptance_magnitude"].values)
    # Pinned-pinned frequency of vertical bending: pi / (2 l_s^2) sqrt(EI / m) for both pad
    # stiffnesses within 1 % (Euler beam; the pads hardly move it), so it scales as 1 / l_s^2.
    r = railcorr.load_scenario("jin2006")["rail"]
    ei_m = r["youngs_modulus"] * r["second_moment_vertical"] / r["mass_per_length"]
    pp = ds["pinned_pinned_vertical"]
    for ls in (0.6, 0.7):
        closed = np.pi / (2 * ls**2) * np.sqrt(ei_m)
        np.testing.assert_allclose(pp.sel(sleeper__spacing=ls).values, closed, rtol=0.01)


@pytest.mark.parametrize(
    "path",
    sorted((Path(__file__).resolve().parents[1] / "examples" / "sweep").glob("*.toml")),
    ids=lambda p: p.name,
)
def test_example_sweep_files_are_valid(path):
    sw = load_sweep(path)
    assert len(sw.points) >= 3
