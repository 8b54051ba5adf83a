"""`railcorr run --passages N` on the engine's own evolution (`_core.Evolution`), in real
processes stopped by real signals: a kill -9 at any moment or a Ctrl-C inside a passage, then
`--resume`, gives results bitwise identical to an uninterrupted run; what the file holds is
consistent (each rail's accumulated change is the sum of its wheels' contributions)."""

import json
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import railcorr
import xarray as xr
from railcorr import checkpoint

pytestmark = pytest.mark.slow  # real evolutions in processes: 13-22 s a test

RANGE = ("--start", "9.0", "--end", "12.0")
"""The bogie from 9 m to 12 m: both wheelsets cross the 60 mm wear zone at 10.5-10.56 m."""


def cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "railcorr.cli", *args], capture_output=True, text=True
    )


def start(*args):
    return subprocess.Popen(
        [sys.executable, "-m", "railcorr.cli", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


@pytest.fixture(scope="module")
def scen(tmp_path_factory):
    # The engine's own small study (crates/railcorr/src/wear/evolution.rs tests): 20 modes per
    # direction, a 60 mm wear zone 0.5 m into the transition, 41 contact elements across
    # (S1002 on UIC60 is near-conformal), the paper's Eq. 30 initial corrugation.
    sc = railcorr.load_scenario("jin2006").replace(
        track_model={"modes_vertical": 20, "modes_lateral": 20, "modes_torsion": 20},
        wear={"zone_start": 0.5, "zone_length": 0.06, "passages": 3},
        contact={"grid_ny": 41},
        corrugation={"kind": "cosine2d", "depth": 5e-6, "wavelength": 0.03},
    )
    p = tmp_path_factory.mktemp("sc") / "evo.toml"
    p.write_text(sc.to_toml())
    return p


@pytest.fixture(scope="module")
def reference(scen, tmp_path_factory):
    out = tmp_path_factory.mktemp("ref") / "out"
    r = cli("run", str(scen), "-o", str(out), *RANGE)
    assert r.returncode == 0, r.stderr
    return out


def same(a, b):
    with xr.open_dataset(a, engine="h5netcdf") as x, xr.open_dataset(b, engine="h5netcdf") as y:
        assert set(x.variables) == set(y.variables)
        for v in x.variables:
            assert np.asarray(x[v]).tobytes() == np.asarray(y[v]).tobytes(), v


def wait_until(proc, cond, timeout=600.0):
    t0 = time.time()
    while not cond():
        assert proc.poll() is None, proc.communicate()
        assert time.time() - t0 < timeout
        time.sleep(0.05)


def done(out):
    try:
        ck = checkpoint.read(out)
    except railcorr.RailcorrError:
        return -1
    return -1 if ck is None else ck.passages_done


def test_the_evolution_file_is_consistent(reference):
    ds = railcorr.results.open_results(reference / "results.nc")
    assert ds.attrs["kind"] == "evolution" and ds.sizes["passage"] == 3
    w = ds["wear_depth"]
    assert float(w.max()) > 0.0
    # each rail's accumulated change: the sum of its wheels' contributions so far
    for rail, wheels in ((1, [1, 3]), (2, [2, 4])):
        acc = w.sel(wheel=wheels).sum("wheel").cumsum("passage")
        np.testing.assert_allclose(
            ds["rail_profile_change"].sel(rail=rail), acc, rtol=1e-9, atol=1e-15
        )
    for name in ("wear_patterns", "wave_over_passages", "contact_along_zone"):
        assert (reference / f"{name}.png").stat().st_size > 10_000
    # the surface the wear is added to: Eq. 30's corrugation on the wear grid, both rails,
    # w_30 = (d/4) (1 - sin(2 pi x / lambda)) (1 - sin(2 pi y / lambda_y)), x from the transition's
    # start (the engine's Excitation, written once per file)
    sc = json.loads(ds.attrs["scenario"])
    c, x0 = sc["corrugation"], sc["curve"]["tangent_length"]
    x, y = ds["x"].values[:, None], ds["y"].values[None, :]
    w30 = 0.25 * c["depth"] * (1 - np.sin(2 * np.pi * (x - x0) / c["wavelength"]))
    w30 = w30 * (1 - np.sin(2 * np.pi * y / c["lateral_wavelength"]))
    assert ds["rail_initial_depth"].dims == ("rail", "x", "y")
    for rail in (1, 2):
        np.testing.assert_allclose(ds["rail_initial_depth"].sel(rail=rail), w30, rtol=0, atol=1e-17)


@pytest.mark.parametrize("when", ["inside passage 2", "before the first checkpoint"])
def test_kill_9_at_any_moment_then_resume_is_bitwise_the_uninterrupted_run(
    scen, reference, tmp_path, when
):
    out = tmp_path / "out"
    p = start("run", str(scen), "-o", str(out), *RANGE)
    if when == "inside passage 2":
        wait_until(p, lambda: done(out) >= 1)
        time.sleep(0.5)
    else:
        wait_until(p, lambda: done(out) >= 0)
    p.kill()
    p.communicate(timeout=30)
    r = cli("run", "--resume", str(out))
    assert r.returncode == 0, r.stderr
    assert "resuming" in r.stdout
    same(reference / "results.nc", out / "results.nc")


def test_ctrl_c_inside_a_passage_keeps_the_passages_done_and_resume_continues(
    scen, reference, tmp_path
):
    out = tmp_path / "out"
    p = start("run", str(scen), "-o", str(out), *RANGE)
    wait_until(p, lambda: done(out) >= 1)
    time.sleep(0.5)
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=120)
    assert p.returncode == 130, (stdout, stderr)
    assert "interrupted by SIGINT" in stdout and "Traceback" not in stderr
    k = checkpoint.read(out).passages_done
    if k < 3:
        with xr.open_dataset(out / "results.nc", engine="h5netcdf") as ds:
            assert ds.attrs["interrupted"] == 1 and ds.sizes["passage"] == k
    r = cli("run", "--resume", str(out))
    assert r.returncode == 0, r.stderr
    assert f"continuing with passage {k + 1}" in r.stdout or k == 3
    same(reference / "results.nc", out / "results.nc")


def test_an_evolution_sweep_point_by_point(scen, tmp_path):
    # Two points differing in the wear coefficient C_w only: the leading wheels of a first
    # passage run on the initial surface, so their wear is exactly proportional to C_w (Eq. 25:
    # mass = C_w x frictional work) and their loads equal; the trailing wheels run on what the
    # leading ones wore in the same passage (~pm on a 5 um corrugation: measured 2.4e-7
    # relative), so theirs is proportional to 1e-5.
    sweep_file = tmp_path / "sweep.toml"
    sweep_file.write_text(
        f'scenario = "{scen}"\nkind = "evolution"\n[options]\npassages = 1\nstart = 9.0\n'
        'end = 12.0\n[grid]\n"wear.coefficient" = [1e-9, 2e-9]\n'
    )
    r = cli("sweep", str(sweep_file), "-o", str(tmp_path / "out"))
    assert r.returncode == 0, r.stderr
    ds = xr.open_dataset(tmp_path / "out" / "sweep.nc", engine="h5netcdf")
    assert ds.attrs["sweep_kind"] == "evolution" and not ds["error"].values.any()
    for v in ("undulatory_wear_first", "constant_wear_last"):
        a, b = np.asarray(ds[v]).reshape(2, -1)
        np.testing.assert_allclose(b[:2], 2 * a[:2], rtol=1e-9, err_msg=v)
        np.testing.assert_allclose(b[2:], 2 * a[2:], rtol=1e-5, err_msg=v)
    a, b = np.asarray(ds["wear_mass_total"]).reshape(2, -1)
    np.testing.assert_allclose(b, 2 * a, rtol=1e-5)
    a, b = np.asarray(ds["load_amplitude_first"]).reshape(2, -1)
    np.testing.assert_array_equal(a[:2], b[:2])
