"""The wear of a single passage (paper Section 3.1, Figs. 14-17): `railcorr.run` of a passage in
which every wheel crosses the wear zone also gives the wear there, with the variables of an
evolution file (passage dimension of length 1), equal bitwise to the first passage of an
evolution; its time histories are bitwise those of the same run without wear (the wear of a
passage changes the rail only for later passages). A run that does not cross the zone computes
none and says why; `--no-wear` / `wear=False` opt out."""

import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import railcorr
import xarray as xr
from railcorr.evolution import PER_PASSAGE
from railcorr.summary import passage_summary

RANGE = {"start": 9.0, "end": 12.0}
"""The bogie from 9 m to 12 m: both wheelsets cross the 60 mm wear zone at 10.5-10.56 m."""

WALL = {"run_seconds", "start_seconds", "wear_seconds"}
"""Attributes of wall time."""


def small():
    # The engine's own small study (as tests/test_evolution_run.py): 20 modes per direction, a
    # 60 mm wear zone 0.5 m into the transition, 41 contact elements across, the 0.01 mm cosine
    # corrugation of the paper's Section 3.1.
    return railcorr.load_scenario("jin2006").replace(
        track_model={"modes_vertical": 20, "modes_lateral": 20, "modes_torsion": 20},
        wear={"zone_start": 0.5, "zone_length": 0.06},
    )


@pytest.fixture(scope="module")
def with_wear():
    return railcorr.run(small(), **RANGE)


@pytest.fixture(scope="module")
def without_wear():
    return railcorr.run(small(), **RANGE, wear=False)


@pytest.mark.slow
def test_the_histories_with_wear_are_bitwise_those_without(with_wear, without_wear):
    a, b = with_wear, without_wear
    assert a.attrs["kind"] == b.attrs["kind"] == "passage"
    assert a.attrs["wear"] == 1 and b.attrs["wear"] == 0
    assert "wear_depth" in a and "wear_depth" not in b
    for v in b.variables:
        assert a[v].dims == b[v].dims, v
        assert np.asarray(a[v]).tobytes() == np.asarray(b[v]).tobytes(), v
    for k in set(b.attrs) - WALL - {"wear", "wear_note"}:
        assert np.array_equal(np.asarray(a.attrs[k]), np.asarray(b.attrs[k])), k
    assert b.attrs["wear_note"].startswith("no wear computed: not asked for (wear=False")


@pytest.mark.slow
def test_the_wear_is_that_of_the_first_passage_of_an_evolution(with_wear):
    # The same variables, dimensions and numbers as an evolution file's first passage.
    evo = railcorr.evolve(small(), passages=1, **RANGE)
    ds = with_wear
    names = [v for v in PER_PASSAGE if v in evo and v != "normal_load"]
    assert {"wear_depth", "rail_profile_change", "stick_area", "slip_area", "frictional_work"} <= (
        set(names)
    )
    for v in names:
        assert ds[v].dims == evo[v].dims and ds[v].dims[0] == "passage", v
        assert np.asarray(ds[v]).tobytes() == np.asarray(evo[v]).tobytes(), v
    assert ds.sizes["passage"] == 1 and int(ds["passage"][0]) == 1
    # normal_load stays the passage's history, as without wear
    assert ds["normal_load"].dims == ("time", "wheel")
    assert float(ds["wear_depth"].max()) > 0.0
    # each rail's change is the sum of its wheels' wear
    for rail, wheels in ((1, [1, 3]), (2, [2, 4])):
        np.testing.assert_allclose(
            ds["rail_profile_change"].sel(rail=rail),
            ds["wear_depth"].sel(wheel=wheels).sum("wheel"),
            rtol=1e-12,
            atol=1e-18,
        )


@pytest.mark.slow
def test_the_summary_and_figures_hold_the_wear(with_wear):
    s = passage_summary(with_wear)
    text = "\n".join(s.text())
    assert "wear of each passage per wheel (nm)" in text
    assert "stick share of the contact area along the wear zone, wheels 1-4:" in text
    assert "undulatory wear of the leading over the trailing wheel" in text
    assert "material removed in the passage: high rail" in text
    # a short zone 0.5 m into the transition is not the paper's case: nothing set beside it
    assert "Figs. 14, 15" not in text and "Fig. 16" not in text
    from railcorr.plots import figures

    figs = figures(with_wear)
    drawn = [n for n, _ in figs.drawn]
    for name in ("wear_patterns", "undulatory_wear_patterns", "max_undulatory_wear"):
        assert name in drawn, (name, figs.skipped)
    assert "contact_along_zone" in drawn, figs.skipped
    assert "normal_loads" in drawn and "creepages" in drawn


def test_a_run_that_does_not_cross_the_zone_computes_none_and_says_why(leading_only_passage):
    ds = leading_only_passage
    assert ds.attrs["wear"] == 0 and "wear_depth" not in ds
    note = ds.attrs["wear_note"]
    assert note.startswith("no wear computed: the run ends with the trailing wheelset at")
    assert "not every wheel crosses all of it" in note
    assert note in passage_summary(ds).lines
    from railcorr.passage import crosses_wear_zone

    sc = small()  # zone 10.5-10.56 m, half wheelbase 1.2 m, half contact grid 8.4 mm
    assert "ends before the wear zone (10.5–10.56 m)" in crosses_wear_zone(sc, 5.0, 9.0)
    assert "starts after the wear zone" in crosses_wear_zone(sc, 12.0, 14.0)
    assert "starts with the leading wheelset at 10.5 m" in crosses_wear_zone(sc, 9.3, 12.0)
    assert crosses_wear_zone(sc, 9.29, 12.0) is None
    assert crosses_wear_zone(sc, 9.0, 11.77) is None
    assert "ends with the trailing wheelset" in crosses_wear_zone(sc, 9.0, 11.75)
    assert crosses_wear_zone(sc) is None  # the whole track


def cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "railcorr.cli", *args], capture_output=True, text=True
    )


ARGS = ("--start", "9.0", "--end", "12.0")


@pytest.fixture(scope="module")
def scen(tmp_path_factory):
    p = tmp_path_factory.mktemp("sc") / "small.toml"
    p.write_text(small().to_toml())
    return p


@pytest.fixture(scope="module")
def command_run(scen, tmp_path_factory):
    out = tmp_path_factory.mktemp("w") / "out"
    r = cli("run", str(scen), "-o", str(out), *ARGS)
    assert r.returncode == 0, r.stderr
    return out, r.stdout


@pytest.mark.slow
def test_the_command_writes_the_wear_and_no_wear_opts_out(scen, command_run, tmp_path):
    out, stdout = command_run
    assert "stick share of the contact area" in stdout
    ds = railcorr.results.open_results(out / "results.nc")
    assert ds.attrs["kind"] == "passage" and ds["wear_depth"].dims == ("passage", "wheel", "x", "y")
    for name in ("wear_patterns", "contact_along_zone", "max_undulatory_wear"):
        assert (out / f"{name}.png").stat().st_size > 10_000
    # A complete run's resume with another wear option is refused in one line, nothing changed.
    r = cli("run", "--resume", str(out), "--no-wear")
    assert r.returncode == 2 and "was made with wear, not --no-wear" in r.stderr, r.stderr
    r = cli("run", str(scen), "-o", str(tmp_path / "n"), *ARGS, "--no-wear")
    assert r.returncode == 0, r.stderr
    assert "no wear computed: not asked for" in r.stdout
    assert not (tmp_path / "n" / "wear_patterns.png").exists()
    r = cli("run", str(scen), "-o", str(tmp_path / "e"), "--passages", "2", "--no-wear")
    assert r.returncode == 2
    assert "--no-wear with --passages = 2: an evolution is the wear of its passages" in r.stderr


@pytest.mark.slow
def test_ctrl_c_inside_the_passage_then_resume_gives_the_uninterrupted_run(
    scen, command_run, tmp_path
):
    out = tmp_path / "b"
    p = subprocess.Popen(
        [sys.executable, "-m", "railcorr.cli", "run", str(scen), "-o", str(out), *ARGS],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    t0 = time.time()
    while not (out / "checkpoint.bin").exists():  # written just before the passage starts
        assert p.poll() is None, p.communicate()
        assert time.time() - t0 < 300
        time.sleep(0.05)
    # the checkpoint is written once the run's set-up is checked and its contact table built:
    # the passage then takes about a second; the signal comes in its first part
    time.sleep(0.2)
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=300)
    assert p.returncode == 130, (stdout, stderr)
    assert "interrupted" in stdout and "railcorr run --resume" in stdout
    part = railcorr.results.open_results(out / "results.nc")
    assert int(part.attrs["interrupted"]) == 1 and "wear_depth" not in part
    r = cli("run", "--resume", str(out))
    assert r.returncode == 0, r.stderr
    assert "it runs again from its start" in r.stdout
    ref = command_run[0] / "results.nc"
    with (
        xr.open_dataset(ref, engine="h5netcdf") as a,
        xr.open_dataset(out / "results.nc", engine="h5netcdf") as b,
    ):
        assert set(a.variables) == set(b.variables)
        for v in a.variables:
            assert np.asarray(a[v]).tobytes() == np.asarray(b[v]).tobytes(), v
        for k in set(a.attrs) - WALL:
            assert np.array_equal(np.asarray(a.attrs[k]), np.asarray(b.attrs.get(k))), k
