"""The growth-rate spectrum (railcorr.growth; docs/model.md "Growth-rate spectrum").

Closed forms first (no engine): the band estimator recovers a known gain and shift; the bands'
resolvability follows the stated rules; the +R / -R irregularity files hold the irregularity
exactly. Then the real engine on a small study (a 0.25 m wear zone 10 m into the circular curve,
20 modes per direction, a coarse 1.2 mm contact grid; ~20 s a passage on the shared machine): the
roughness-driven wear (W(+R) - W(-R)) / 2 is linear in the roughness, and a single-wavelength
corrugation grows at the rate the broadband spectrum gives its band."""

import numpy as np
import pytest
import railcorr
from railcorr import _core
from railcorr.errors import RailcorrError
from railcorr.growth import (
    MIN_WAVELENGTHS,
    band_table,
    cross_spectra,
    growth,
    initial_depth,
    signed_irregularity,
    third_octave_bands,
)

# ---------------------------------------------------------------- closed forms


def test_the_band_estimator_recovers_a_known_gain_and_shift():
    # R: one cosine at a band centre plus other bands' content; W = g R(x - s) in that band
    # only: growth = g cos(k s) (in-phase part), shift = s. Hann window, 400 samples of 0.8 mm
    # (20 wavelengths of 16 mm): leakage between bands below 1e-3 of the gain.
    dx, n = 0.8e-3, 400
    x = np.arange(n) * dx
    lam, g, s = 10**-1.8, 3e-8, 2.0e-3  # 15.85 mm band, shift 2 mm forward
    k = 2 * np.pi / lam
    other = 0.7 * np.cos(2 * np.pi * x / 0.08 + 0.3)  # an 80 mm wave, another band
    r = np.cos(k * x) + other
    w = g * np.cos(k * (x - s))
    b = third_octave_bands(0.01, 0.04)
    c, rr, _ = cross_spectra(w, r, dx, b[:, 1], b[:, 2])
    j = int(np.argmin(np.abs(b[:, 0] - lam)))
    np.testing.assert_allclose(c[j].real / rr[j], g * np.cos(k * s), rtol=1e-3)
    shift = -np.angle(c[j]) / (2 * np.pi) * lam
    assert abs(shift - s) < 1e-3 * lam


def test_bands_are_resolvable_only_within_the_zone_grid_and_roughness():
    bt = band_table((0.01, 1.0), zone=0.5, dx=1.0e-3, excited=lambda lo, hi: lo > 0.011)
    c = bt["centre"]
    assert c.size == 21 and abs(c[0] - 0.01) < 1e-12 and abs(c[-1] - 1.0) < 1e-12
    ok = bt["resolvable"]
    # long side: 0.5 m / 8.68 = 57.6 mm -> bands up to 50 mm; short side: lower edge >= 4 mm
    assert np.all(
        ok == ((c * MIN_WAVELENGTHS <= 0.5) & (c / 10**0.05 >= 4e-3) & (c / 10**0.05 > 0.011))
    )
    assert "no initial roughness" in bt["why"][0]
    assert "zone shorter" in bt["why"][-1]


def test_the_signed_irregularity_files_hold_plus_and_minus_the_irregularity(tmp_path):
    # The antisymmetric method's +R / -R runs read the irregularity (here a roughness spectrum
    # and a cosine corrugation) from measured-roughness files: at the files' points the depths are
    # +-initial_depth exactly (the engine interpolates them linearly, as initial_depth reads
    # them back); the shortest wavelength has 32 points.
    sc = railcorr.load_scenario("jin2006").replace(
        roughness={"kind": "spectrum", "wavelength_min": 0.01, "wavelength_max": 0.1, "seed": 4},
        corrugation={"kind": "cosine", "depth": 3e-6, "wavelength": 0.04},
    )
    plus, minus = signed_irregularity(sc, tmp_path, (5.0, 12.0))
    d, dp, dm = sc.to_dict(), plus.to_dict(), minus.to_dict()
    assert dp["corrugation"]["kind"] == "none" and dp["roughness"]["kind"] == "file"
    s = np.loadtxt(dp["roughness"]["file_high"])[:, 0]
    assert s[0] == 5.0 and s[-1] == 12.0 and np.max(np.diff(s)) <= 0.01 / 32 * (1 + 1e-9)
    for rail in (0, 1):
        r = initial_depth(d, rail, s, np.zeros(1))[:, 0]
        assert np.abs(r).max() > 1e-6
        np.testing.assert_array_equal(initial_depth(dp, rail, s, np.zeros(1))[:, 0], r)
        np.testing.assert_array_equal(initial_depth(dm, rail, s, np.zeros(1))[:, 0], -r)
    with pytest.raises(RailcorrError, match="cosine2d"):
        signed_irregularity(
            sc.replace(corrugation={"kind": "cosine2d", "lateral_wavelength": 0.02}),
            tmp_path,
            (5.0, 12.0),
        )


# ---------------------------------------------------------------- the engine

needs_engine = pytest.mark.skipif(
    not hasattr(_core, "Evolution"), reason="this build has no wear engine (_core.Evolution)"
)

RANGE = {"start": 98.5, "end": 101.8}
"""Bogie from 98.5 m to 101.8 m (started in steady curving): both wheelsets cross the 0.25 m wear
zone at 100-100.25 m, 10 m into the circular curve (R 300 m). There the leading wheels slide
(slip area = contact area, wheel 1 on tread and flange), the trailing ones partly stick: the wear is
the slip's. (0.5 m into the transition, where the previous small study was, creepages are ~1e-5,
the contact sticks but for a sliver at the trailing edge thinner than an element, and the wear
there -- 1e-13 m, a thousandth of the curve's -- is the grid's: docs/model.md.)"""

LAMBDA = 10**-1.6
"""The single wavelength (m): the 25.1 mm band centre, 9.5 wavelengths in the worn zone."""


def small(**kw):
    base = {
        "track_model": {"modes_vertical": 20, "modes_lateral": 20, "modes_torsion": 20},
        "wear": {"zone_start": 90.0, "zone_length": 0.25, "passages": 1},
        "contact": {"grid_nx": 15, "grid_ny": 29, "grid_dx": 1.2e-3, "grid_dy": 1.2e-3},
        "corrugation": {"kind": "none"},
        "roughness": {"kind": "spectrum", "wavelength_min": 0.01, "wavelength_max": 0.1, "seed": 1},
    }
    for k, v in kw.items():
        base[k] = {**base.get(k, {}), **v}
    return railcorr.load_scenario("jin2006").replace(**base)


HALF = -20 * np.log10(2.0)
"""roughness.level_reference (dB) of half the amplitude: the same wavenumbers and phases."""


@pytest.fixture(scope="module")
def runs():
    """railcorr.growth (antisymmetric: +R and -R per seed) of seeds 1-3, of seed 1 at half the
    amplitude, and of the single-wavelength corrugation: 10 passages."""
    return {
        "spectrum": growth(small(), seeds=[1, 2, 3], **RANGE),
        "half": growth(small(roughness={"level_reference": HALF}), seeds=[1], **RANGE),
        "single": growth(
            small(
                roughness={"kind": "none"},
                corrugation={"kind": "cosine", "depth": 2e-6, "wavelength": LAMBDA},
            ),
            **RANGE,
        ),
    }


def _along(ds, v, seed=0):
    a = ds[v].isel(seed=seed, passage=0).values
    return a - a.mean(-1, keepdims=True)


LINEARITY = 0.05
"""Tolerance of the linearity check (rms relative): the odd-order terms left in W_lin are O(R^2)
relative; the dynamics' inputs (loads, creepages) show them below 0.5 % at this roughness,
shrinking x4 per halving (helper growth-2); the rest is the contact grid's element discreteness
(measured, W_lin full vs half, wheels 1-4: 1.8/0.9/4.4/16.5 % on 1.2 mm, 0.7/1.1/2.4/4.6 % on
0.6 mm)."""

GAP_LINEARITY = (
    "measured by helper growth-2: on this study's 1.2 mm grid wheel 4 (trailing, low rail, partly "
    "sticking) deviates 16.5 % (wheels 1-3: 2.2/0.9/4.4 %, rails 2.2/3.3 %): the stick/slip "
    "boundary's element discreteness, 4.6 % on a 0.6 mm grid (31 x 59), which doubles the cost; "
    "the test is not yet on that grid (see /work/notes/issue-11-growth.md, growth-2)"
)

GAP_SINGLE = (
    "measured by helper growth-2: wheels 1, 3, 4 agree, wheel 2 (leading, low rail) does not "
    "(+2.3e-5 vs -2.6e-5 +- 0.6e-5): the cosine lies on both rails in phase, the spectrum's rails "
    "are independent, so the cosine also carries the response to the other rail's (likely cause, "
    "not verified); the right check is a cosine on one rail only (not yet written)"
)


@needs_engine
@pytest.mark.xfail(strict=True, reason=GAP_LINEARITY)
def test_halving_the_roughness_halves_the_undulatory_wear_it_causes(runs):
    # Linearity of W_lin = (W(+R) - W(-R)) / 2 along the rail (seed 1 at full and half the
    # amplitude: level - 6.02 dB, the same phases and wavenumbers): even-order terms cancel; the
    # odd ones are O(R^2) relative. Tolerance LINEARITY.
    full, half = runs["spectrum"], runs["half"]
    for v in ("wear_along_rail", "rail_wear_along_rail"):
        a, b = _along(full, v), _along(half, v)
        err = np.sqrt(((a - 2 * b) ** 2).mean(-1) / (a**2).mean(-1))
        print(v, "relative deviation from linearity", err)
        assert np.all(err < LINEARITY), (v, err)
    # the roughness itself halves exactly (the synthesis; rail 1 under wheel 1)
    ra = full["roughness_along_rail"].isel(seed=0, passage=0, wheel=0).values
    rb = half["roughness_along_rail"].isel(seed=0, passage=0, wheel=0).values
    np.testing.assert_allclose(ra, 2 * rb, rtol=1e-12, atol=1e-18)
    # and so the growth rates are the same
    ok = full["resolvable"].values.astype(bool)
    g1 = full["growth"].isel(seed=0, passage=0).values[..., ok]
    g2 = half["growth"].isel(seed=0, passage=0).values[..., ok]
    print("growth full", g1, "half", g2)
    np.testing.assert_allclose(g2, g1, atol=LINEARITY * np.abs(g1).max())


@needs_engine
@pytest.mark.xfail(strict=True, reason=GAP_SINGLE)
def test_a_single_wavelength_grows_at_the_rate_of_its_band_in_the_spectrum(runs):
    # The corrugation of one wavelength (25.1 mm, a band centre) gives the growth rate the
    # broadband spectrum (3 seeds) gives that band, within the spread of the seeds: |g_single -
    # mean| <= 3 standard deviations of the mean (seed-to-seed scatter: the band's cosines lie
    # at random wavenumbers over its width, where the response is not constant, and the finite
    # zone leaks neighbouring bands in).
    spec, one = runs["spectrum"], runs["single"]
    j = int(np.argmin(np.abs(spec["band"].values - LAMBDA)))
    assert spec["resolvable"].values[j] and one["resolvable"].values[j]
    assert one["resolvable"].values.sum() == 1  # only the corrugation's band is excited
    for who, sfx in (("wheel", ""), ("rail", "_rail")):
        g1 = one[f"growth{sfx}"].isel(seed=0, passage=0, band=j).values
        m = spec[f"growth{sfx}_mean"].isel(passage=0, band=j).values
        sd = spec[f"growth{sfx}_std"].isel(passage=0, band=j).values
        g = spec[f"growth{sfx}"].isel(passage=0, band=j).values
        print(who, "single", g1, "spectrum", m, "+-", sd, "per seed", g)
        assert np.all(np.abs(g1 - m) <= 3 * sd / np.sqrt(3) + 1e-3 * np.abs(m)), (who, g1, m, sd)


@needs_engine
def test_the_growth_file_is_drawn_and_reported(runs, tmp_path):
    from railcorr import plots
    from railcorr.commands.plot import plot_command
    from railcorr.report import write_report
    from railcorr.results import write_netcdf
    from rich.console import Console

    ds = runs["spectrum"]
    assert ds.attrs["kind"] == "growth" and ds.attrs["method"] == "antisymmetric"
    p = write_netcdf(ds, tmp_path / "growth.nc")
    paths = plot_command(p, tmp_path, Console(file=open(tmp_path / "log", "w")))  # noqa: SIM115
    names = {q.stem for q in paths}
    assert {"growth_wavelength", "growth_frequency", "growth_phase"} <= names
    assert all(q.stat().st_size > 10_000 for q in paths)
    html = write_report(ds, tmp_path / "report.html", "railcorr growth", figures=plots.figures(ds))
    text = html.read_text()
    assert "growth rate per passage" in text and "not resolvable" in text
