"""`railcorr plot` draws what a results file holds, or says in one line why not; every file
railcorr writes says what it holds (`kind`)."""

import subprocess
import sys

import numpy as np
import pytest
import railcorr
import xarray as xr
from conftest import SMALL_TABLE, near_wear_zone
from railcorr import plots
from railcorr.results import KINDS, write_netcdf


def cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "railcorr.cli", *args], capture_output=True, text=True
    )


@pytest.mark.slow
def test_plot_a_run_that_ends_before_the_trailing_wheelset_reaches_the_wear_zone(
    leading_only_passage, tmp_path
):
    # Such a run once ended in a traceback ("zero-size array to reduction operation fmin"):
    # the leading wheelset in the wear zone, the trailing one not.
    ds = leading_only_passage
    assert ds.attrs["kind"] == "passage"
    assert bool(railcorr.passage.wear_zone_mask(ds, 1).any())
    assert not bool(railcorr.passage.wear_zone_mask(ds, 2).any())
    p = write_netcdf(ds, tmp_path / "results.nc")
    r = cli("plot", str(p), "-o", str(tmp_path / "figs"))
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr
    for name in (
        "normal_loads",
        "wear_zone_normal_loads",
        "creepages",
        "curving",
        "accelerations",
        "normal_load_spectrum",
    ):
        assert (tmp_path / "figs" / f"{name}.png").stat().st_size > 10_000, name
    # The Table-3 quantities of the trailing wheelset are blank, not zero.
    tab = railcorr.passage.acceleration_table(ds)
    assert np.isfinite(tab["vertical"][0]) and np.isnan(tab["vertical"][1])


@pytest.mark.slow
def test_a_run_outside_the_wear_zone_draws_what_it_holds_and_says_why_not_the_rest(tmp_path):
    ds = railcorr.run(near_wear_zone(), start=0.3, end=0.5, table=SMALL_TABLE)
    figs = plots.figures(ds)
    drawn = [n for n, _ in figs.drawn]
    assert {"normal_loads", "creepages", "curving"} <= set(drawn)
    skipped = dict(figs.skipped)
    assert set(skipped) == {"wear_zone_normal_loads", "accelerations", "normal_load_spectrum"}
    for why in skipped.values():
        assert "outside the wear zone (2.55–3.75 m)" in why and "\n" not in why
    p = write_netcdf(ds, tmp_path / "results.nc")
    r = cli("plot", str(p), "-o", str(tmp_path / "figs"))
    assert r.returncode == 0 and "Traceback" not in r.stderr
    assert "not drawn, accelerations: the leading wheelset runs" in r.stdout


def test_plot_refuses_a_file_railcorr_did_not_write_with_one_line(tmp_path):
    p = tmp_path / "other.nc"
    xr.Dataset({"a": ("x", [1.0, 2.0])}, attrs={"title": "something else"}).to_netcdf(
        p, engine="h5netcdf"
    )
    r = cli("plot", str(p))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "not a railcorr results file" in r.stderr
    assert r.stderr.strip().count("\n") == 0
    r = cli("plot", str(tmp_path / "missing.nc"))
    assert r.returncode == 2 and "no such results file" in r.stderr


@pytest.mark.slow
def test_every_file_railcorr_writes_says_its_kind_and_plot_draws_it(tmp_path):
    # contact.nc (and sweep.nc: tests/test_sweep.py) were "not a railcorr results file".
    case = tmp_path / "case.toml"
    case.write_text(
        "[normal]\nload = 56e3\n[gap]\nhertz = [6e-3, 5e-3]\n"
        "[tangential]\ncreepage = [1e-3, 0, 0]\n"
    )
    r = cli("contact", str(case), "-o", str(tmp_path / "c"))
    assert r.returncode == 0, r.stderr
    scen = tmp_path / "small.toml"
    scen.write_text(
        'preset = "jin2006"\n[receptance]\nspans = 6\nmodes_vertical = 10\nmodes_lateral = 10\n'
        "modes_torsion = 20\nmodes_natural = 10\nfrequency_step = 100.0\n"
    )
    assert cli("receptance", str(scen), "-o", str(tmp_path / "r")).returncode == 0
    for f, kind, first in (
        (tmp_path / "c" / "contact.nc", "contact", "pressure.png"),
        (tmp_path / "r" / "receptance.nc", "receptance", "receptance_vertical.png"),
    ):
        ds = railcorr.results.open_results(f)
        assert ds.attrs["kind"] == kind and kind in KINDS
        assert ds.attrs["railcorr_version"] == railcorr.__version__
        r = cli("plot", str(f), "-o", str(tmp_path / f"plot-{kind}"))
        assert r.returncode == 0, r.stderr
        assert (tmp_path / f"plot-{kind}" / first).stat().st_size > 10_000


def test_passage_figures_say_where_the_zones_are_and_which_sleeper(leading_only_passage):
    figs = dict(plots.figures(leading_only_passage).drawn)
    texts = [t.get_text() for ax in figs["normal_loads"].axes for t in ax.texts]
    assert "tangent" in texts and "transition" in texts and " wear zone" in texts
    acc = figs["accelerations"]
    titles = " ".join(ax.get_title() for ax in acc.axes)
    assert "the sleeper closest to the leading wheelset" in titles
    labels = [ax.get_ylabel() for ax in acc.axes]
    assert all(lab == "acceleration (g)" for lab in labels)
    assert "distance" in acc.axes[-1].get_xlabel()


def test_receptance_marks_are_named_in_the_legend_never_as_text_on_the_plot():
    # Names of close natural / pinned-pinned frequencies written on the plot would overlap.
    ds = railcorr.receptance(
        "jin2006",
        frequencies=np.arange(50.0, 2000.0, 50.0),
        spans=6,
        modes=(10, 10, 20),
        modes_natural=10,
    )
    figs = dict(plots.figures(ds).drawn)
    for name in ("receptance_vertical", "receptance_lateral"):
        fig = figs[name]
        assert all(not ax.texts for ax in fig.axes), name
        legend = " ".join(t.get_text() for t in fig.axes[0].get_legend().get_texts())
        assert "pinned-pinned" in legend and "natural frequencies" in legend


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_every_kind_has_a_figure_module_and_a_title(kind):
    import importlib

    module = importlib.import_module(KINDS[kind].figures)
    assert callable(module.figures), kind
    assert KINDS[kind].title.startswith("railcorr "), kind


def test_every_figure_module_serves_a_kind():
    # a module of railcorr/plots that no kind names cannot be reached by `railcorr plot` or
    # the report
    import pathlib

    names = {p.stem for p in pathlib.Path(plots.__file__).parent.glob("*.py")}
    served = {KINDS[k].figures.rsplit(".", 1)[1] for k in KINDS}
    assert names - {"__init__", "base"} == served
