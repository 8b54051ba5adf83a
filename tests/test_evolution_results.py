"""The evolution's results (railcorr.evolution, plots.evolution, summary.evolution_summary) on a
Dataset built to the documented schema with known wear: the undulatory part, its maximum
depth, its peak to trough and its shift along the rail are read back as built (closed forms);
every figure is drawn and labelled; `railcorr plot` chooses them by the file's kind.

(The same code on the engine's own passages: tests/test_evolution_run.py.)"""

import subprocess
import sys

import numpy as np
import pytest
import railcorr
import xarray as xr
from conftest import wear_fields
from railcorr import evolution, plots
from railcorr.errors import RailcorrError
from railcorr.results import write_netcdf
from railcorr.summary import evolution_summary

LAM = 0.03  # m, the corrugation's wavelength (preset jin2006-evolution)
SHIFT = {1: 0.4e-3, 2: -0.6e-3, 3: 0.0, 4: 0.1e-3}  # m per passage (+ forward)
AMP = {1: 2.0, 2: 1.6, 3: 1.0, 4: 0.8}  # µm: constant wear of the first passage per wheel
RIPPLE = 0.3  # undulatory / constant amplitude


def _passage(sc, k: int, wz0: float, wz1: float) -> xr.Dataset:
    """Passage k as the engine's dict would give it, turned into a Dataset by add_wear."""
    x = np.arange(wz0, wz1 + 1e-9, 0.4e-3)
    y = np.arange(-12e-3, 12.01e-3, 0.8e-3)
    band = np.exp(-(((y - 1.6e-3) / 4e-3) ** 2))  # peak 1 at y = 1.6 mm (a grid point)
    decay = 0.9 ** (k - 1)
    wear = np.zeros((4, x.size, y.size))
    for w in (1, 2, 3, 4):
        a = AMP[w] * 1e-6 * decay
        phase = 2 * np.pi * (x - wz0 - 7e-3 - SHIFT[w] * (k - 1)) / LAM
        wear[w - 1] = a * (1.0 + RIPPLE * np.cos(phase))[:, None] * band[None, :]
    acc = wear[[0, 2]].sum(0), wear[[1, 3]].sum(0)
    nk = 200
    zx = np.linspace(wz0, wz1, nk)
    t = np.linspace(0.0, 0.4, 4001)
    s_bogie = wz0 - 1.4 + 22.2 * t
    load = 56e3 + 4e3 * decay * np.sin(2 * np.pi * 740 * t)
    ds = xr.Dataset(
        {"normal_load": (("time", "wheel"), np.repeat(load[:, None], 4, axis=1))},
        coords={
            "time": ("time", t, {"units": "s"}),
            "distance": ("time", s_bogie, {"units": "m"}),
            "wheel": ("wheel", np.arange(1, 5)),
            "wheelset": ("wheelset", np.arange(1, 3)),
            "patch": ("patch", np.array(["tread", "flange"])),
        },
    )
    ds["normal_load"].attrs.update(units="N", long_name="normal load")
    ds["wheelset_distance"] = ds["distance"] + xr.DataArray([1.2, -1.2], dims="wheelset")
    ds["wheelset_distance"].attrs.update(units="m", long_name="wheelset centre distance")
    railcorr.results.stamp(ds, sc, "passage")
    ds.attrs.update(wear_zone_start=wz0, wear_zone_end=wz1, run_seconds=1.0, steps=10)
    patch = np.zeros((4, 2, nk))
    patch[:, 0, :] = 1e-5
    r = {
        "passage": k,
        "passages_per_step": 1,
        "wear_x": x,
        "wear_y": y,
        "zone_step_x": zx,
        **wear_fields(
            x.size,
            y.size,
            nk,
            wear_depth=wear,
            rail_profile_change=np.stack(acc) * k,
            zone_patch_normal_load=patch / 1e-5 * 56e3,
            patch_stick_area=patch * 0.3,
            patch_slip_area=patch * 0.7,
            patch_contact_area=patch,
            patch_frictional_work=patch * 2.0,
            wear_mass=np.array([1e-4, 5e-5]),
        ),
        "wear_seconds": 0.5,
    }
    return evolution.add_wear(ds, r)


@pytest.fixture(scope="module")
def evo():
    sc = railcorr.load_scenario("jin2006-evolution").replace(wear={"passages": 12})
    wz0 = sc["curve"]["tangent_length"] + sc["wear"]["zone_start"]
    parts = [_passage(sc, k, wz0, wz0 + 0.3) for k in range(1, 13)]
    return evolution.evolution_dataset(parts, sc)


def test_the_dataset_has_the_documented_variables(evo):
    ds = evo
    assert ds.attrs["kind"] == "evolution" and ds.attrs["passages_done"] == 12
    assert ds["wear_depth"].dims == ("passage", "wheel", "x", "y")
    assert ds["rail_profile_change"].dims == ("passage", "rail", "x", "y")
    for v in ("stick_area", "slip_area", "frictional_work", "zone_normal_load"):
        assert ds[v].dims == ("passage", "wheel", "zone_x"), v
    assert ds["normal_load"].dims == ("passage", "time", "wheel")
    for v in ds.data_vars:
        assert ds[v].attrs.get("units") and ds[v].attrs.get("long_name"), v
    # per wheel: the two patches summed
    np.testing.assert_array_equal(ds["stick_area"], ds["patch_stick_area"].sum("patch"))
    assert list(ds["passage"].values) == list(range(1, 13))


def test_undulatory_wear_depth_and_shift_are_read_back_as_built(evo):
    ds = evo
    # Wear of passage k by wheel w: A_w 0.9^(k-1) (1 + r cos(2 pi (x - x_k) / lam)) band(y):
    # the maximum undulatory depth along the rail is A r cos(...), peak to trough 2 A r.
    d = evolution.wave_depth(ds["wear_depth"])
    for w in (1, 2, 3, 4):
        for k in (1, 5, 12):
            want = 2 * AMP[w] * 1e-6 * 0.9 ** (k - 1) * RIPPLE
            assert float(d.sel(passage=k, wheel=w)) == pytest.approx(want, rel=2e-3)
    sh = evolution.wave_shift(ds)
    for w in (1, 2, 3, 4):
        np.testing.assert_allclose(
            sh.sel(wheel=w), SHIFT[w] * np.arange(12), atol=2e-6, err_msg=f"wheel {w}"
        )
    # the constant part taken off: no mean left along the rail at any y
    u = evolution.undulatory(ds["wear_depth"].isel(passage=0))
    assert float(np.abs(u.mean("x")).max()) < 1e-18


def test_passages_on_other_times_are_refused_in_one_line(evo):
    sc = railcorr.load_scenario("jin2006-evolution")
    a = _passage(sc, 1, 100.0, 100.3)
    b = _passage(sc, 2, 100.0, 100.3).isel(time=slice(0, 4000))
    with pytest.raises(RailcorrError, match="not at the times of passage 1"):
        evolution.evolution_dataset([a, b], sc)


def test_every_evolution_figure_is_drawn_with_units(evo):
    figs = plots.figures(evo)
    assert not figs.skipped, figs.skipped
    names = [n for n, _ in figs.drawn]
    assert names == [
        "wear_patterns",
        "undulatory_wear_patterns",
        "max_undulatory_wear",
        "contact_along_zone",
        "corrugation_evolution",
        "max_undulatory_wear_evolution",
        "accumulated_wear_last",
        "wave_over_passages",
        "normal_load_passages",
        "normal_load_spectra",
    ]
    for name, fig in figs.drawn:
        for ax in fig.axes:
            lab = ax.get_ylabel()
            if lab and ax.get_label() != "<colorbar>":
                assert "(" in lab and ")" in lab, (name, lab)
        assert figs.captions[name], name
    legend = [
        t.get_text()
        for t in dict(figs.drawn)["normal_load_passages"].axes[0].get_legend().get_texts()
    ]
    assert legend == ["passage 1", "passage 10", "passage 12"]


def test_the_summary_gives_the_wear_per_passage_and_the_load_first_and_last(evo):
    s = evolution_summary(evo)
    text = "\n".join(s.text())
    assert "12 of 12 passages done" in text
    wear = s.tables[0]
    assert [r[0] for r in wear.rows] == [
        "passage 1",
        "passage 2",
        "passage 3",
        "passage 10",
        "passage 12",
    ]
    # wheel 1 of passage 1: constant (deepest across the head, mean along) A, wave 2 A r
    mean1, wave1 = wear.rows[0][1][:2]
    assert mean1 == pytest.approx(AMP[1] * 1e3, rel=2e-3)
    assert wave1 == pytest.approx(2 * AMP[1] * RIPPLE * 1e3, rel=2e-3)
    load = s.tables[1]
    assert [r[0] for r in load.rows] == ["passage 1", "passage 12", "passage 12 / passage 1"]
    assert load.rows[2][1][0] == pytest.approx(0.9**11, rel=2e-3)
    assert "wheels 1-4: +4.4, -6.6, +0.0, +1.1 mm" in text
    # 12 passages of the paper's case: not the paper's 30, not set beside it
    assert "paper" not in text


@pytest.mark.slow
def test_plot_draws_an_evolution_file_by_its_kind(evo, tmp_path):
    p = write_netcdf(evo, tmp_path / "results.nc")
    r = subprocess.run(
        [sys.executable, "-m", "railcorr.cli", "plot", str(p), "-o", str(tmp_path / "f")],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    for name in ("wear_patterns", "wave_over_passages", "normal_load_spectra"):
        assert (tmp_path / "f" / f"{name}.png").stat().st_size > 10_000


@pytest.mark.slow
def test_the_report_of_an_evolution_holds_its_summary_tables_and_figures(evo, tmp_path):
    from railcorr.report import write_report

    p = write_report(evo, tmp_path / "report.html", "railcorr run jin2006-evolution")
    html = p.read_text()
    assert "railcorr evolution" in html and "wear of each passage per wheel" in html
    assert html.count('<img alt="') == 10
    assert "normal load in the wear zone, peak to trough (kN)" in html


def test_a_passage_file_of_an_evolution_also_gets_its_wear_figures():
    sc = railcorr.load_scenario("jin2006-evolution")
    one = _passage(sc, 1, 100.0, 100.3)
    from railcorr.plots.evolution import figures_of_one_passage

    figs = figures_of_one_passage(one)  # (plots.figures adds them to the passage figures)
    drawn = [n for n, _ in figs.drawn]
    for name in (
        "wear_patterns",
        "undulatory_wear_patterns",
        "max_undulatory_wear",
        "contact_along_zone",
    ):
        assert name in drawn, (name, figs.skipped)
