"""What a growth-rate spectrum's summary and figures say (summary.growth_summary,
plots.growth), on a growth Dataset built to the schema with known rates: no "fastest-growing
band" when every rate is negative, one scale with its unit in the tables and the figures, the
caveat on a coarse receptance's pinned-pinned frequency, and the track's marks in colours none
of the wheels' curves has."""

import json

import numpy as np
import pytest
import railcorr
import xarray as xr
from matplotlib.colors import to_rgba
from railcorr.plots import growth as gplots
from railcorr.summary import growth_summary

BANDS = np.array([0.01, 0.0126, 0.0158, 0.02, 0.0251])
V = 22.22


def _growth(rates: np.ndarray, pinned_pinned: float = 1169.0) -> xr.Dataset:
    """A growth file of one passage and two seeds: per wheel the rates (wheel, band); the seeds
    at +-10 % of them; the rails the means of their wheels; the receptance's pinned-pinned
    frequency `pinned_pinned` beside the closed form 1456 Hz."""
    seeds = np.stack([rates * 0.9, rates * 1.1])[:, None]  # (seed, passage, wheel, band)
    rail = np.stack([seeds[:, :, [0, 2]].mean(2), seeds[:, :, [1, 3]].mean(2)], axis=2)
    d = ("passage", "wheel", "band")
    dr = ("passage", "rail", "band")
    sc = railcorr.load_scenario("jin2006").replace(receptance={"spans": 8, "modes_vertical": 20})
    return xr.Dataset(
        {
            "growth": (("seed", *d), seeds),
            "growth_mean": (d, seeds.mean(0)),
            "growth_std": (d, seeds.std(0)),
            "growth_rail": (("seed", *dr), rail),
            "growth_rail_mean": (dr, rail.mean(0)),
            "growth_rail_std": (dr, rail.std(0)),
            "phase_pooled": (d, np.zeros((1, 4, BANDS.size))),
            "resolvable": ("band", np.ones(BANDS.size, dtype=bool)),
            "unresolved_because": ("band", np.array([""] * BANDS.size)),
            "passing_frequency": ("band", V / BANDS),
        },
        coords={
            "seed": [1, 2],
            "passage": [1],
            "wheel": [1, 2, 3, 4],
            "rail": [1, 2],
            "band": BANDS,
        },
        attrs={
            "scenario": json.dumps(sc.to_dict()),
            "speed": V,
            "seeds": "1, 2",
            "method": "antisymmetric",
            "definition": "growth = ...",
            "resolution": "a band is resolvable if ...",
            "sleeper_passing_hz": 37.0,
            "pinned_pinned_vertical_hz": pinned_pinned,
            "pinned_pinned_closed_form_vertical_hz": 1456.4,
            "coupled_resonances_hz": np.array([950.0, 1050.0]),
        },
    )


NEGATIVE = -np.array([150, 200, 154, 121, 76.8]) * 1e-6 * np.array([[1.0], [0.7], [0.1], [0.2]])


def test_nothing_grows_is_said_when_every_rate_is_negative():
    text = growth_summary(_growth(NEGATIVE)).text()
    assert not [x for x in text if "fastest-growing" in x]
    for w, slowest in zip((1, 2, 3, 4), NEGATIVE.max(axis=1), strict=True):
        line = next(x for x in text if x.startswith(f"wheel {w}: "))
        assert line.startswith(f"wheel {w}: nothing grows (every resolvable band's rate is neg")
        assert f"the slowest decay {slowest * 1e6:.3g}e-6 per passage at 25.1 mm (885 Hz)" in line
    # one band of wheel 3 grows: it alone names a fastest-growing band
    rates = NEGATIVE.copy()
    rates[2, 1] = 40e-6
    text = growth_summary(_growth(rates)).text()
    grows = [x for x in text if "fastest-growing" in x]
    assert grows == ["wheel 3: fastest-growing band 12.6 mm (1763 Hz), growth 40e-6 per passage"]


def test_the_tables_and_the_figures_show_one_scale_with_its_unit():
    ds = _growth(NEGATIVE)
    s = growth_summary(ds)
    wheel, rail = s.tables
    assert wheel.caption.startswith("growth rate per wheel, in 1e-6 per passage")
    assert rail.caption.startswith("growth rate per rail, in 1e-6 per passage")
    np.testing.assert_allclose(dict(wheel.rows)["wheel 1 mean"], NEGATIVE[0] * 1e6, rtol=1e-12)
    text = "\n".join(s.text())
    assert "x 1e9" not in text and "e+0" not in text
    for draw in (gplots.growth_wavelength, gplots.growth_rail_frequency):
        ax = draw(ds).axes[0]
        assert ax.get_ylabel() == "growth rate, in 1e-6 per passage"
    ax = gplots.growth_wavelength(ds).axes[0]
    first = next(line for line in ax.get_lines() if line.get_label().startswith("wheel 1"))
    np.testing.assert_allclose(first.get_ydata(), NEGATIVE[0] * 1e6, rtol=1e-12)


def test_a_coarse_receptances_pinned_pinned_frequency_carries_its_caveat():
    text = growth_summary(_growth(NEGATIVE)).text()
    line = next(x for x in text if x.startswith("vertical pinned-pinned: "))
    assert line.startswith("vertical pinned-pinned: 1169 Hz (from the receptance; 20 % below")
    assert "coarse receptance (spans = 8, modes_vertical = 20" in line
    assert "docs/validation.md" in line
    ax = gplots.growth_frequency(_growth(NEGATIVE)).axes[0]
    assert any("coarse" in t.get_text() for t in ax.get_legend().get_texts())
    # a receptance that meets the closed form: no caveat
    text = growth_summary(_growth(NEGATIVE, pinned_pinned=1459.9)).text()
    assert next(x for x in text if x.startswith("vertical pinned-pinned: ")) == (
        "vertical pinned-pinned: 1460 Hz"
    )


@pytest.mark.parametrize("draw", [gplots.growth_wavelength, gplots.growth_frequency])
def test_the_track_marks_share_no_colour_with_a_wheel(draw):
    ax = draw(_growth(NEGATIVE)).axes[0]
    lines = ax.get_lines()
    curves = {to_rgba(x.get_color()) for x in lines if x.get_label().startswith("wheel")}
    marks = [x for x in lines if x.get_label().split(":")[0] in {m[1] for m in gplots.MARKS}]
    assert len(curves) == 4 and marks
    for m in marks:
        assert to_rgba(m.get_color()) not in curves, m.get_label()
